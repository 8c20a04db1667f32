// quadwind io: JSON through jansson. Every key, string and number of the tool's
// JSON files is encoded by jansson (its one string escaper); the writer here only
// lays the members out, one a line where a container asks for it, so that
// aggregate.json can be streamed and each number keep its own precision. The
// reader loads a file with jansson and looks values up by dotted path.
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwio_util.h"

// ---------------------------------------------------------------- numbers

json_t* qwio_json_real(double v) { return isfinite(v) ? json_real(v + 0.0) : json_null(); }

json_t* qwio_json_text_of(const char* s) {
  if (!s) s = "";
  json_t* j = json_string(s);
  if (j) return j;
  // not UTF-8: every byte past ASCII as '?'
  char* t = strdup(s);
  if (!t) return NULL;
  for (char* p = t; *p; p++)
    if ((unsigned char)*p >= 0x80) *p = '?';
  j = json_string(t);
  free(t);
  return j;
}

// the fewest significant digits (1..17) whose %g text reads back to v, and more
// where that keeps an exponent away (10, not 1e1)
static int shortest_digits(double v) {
  char b[40];
  int p = 1;
  for (; p < 17; p++) {
    snprintf(b, sizeof b, "%.*g", p, v);
    if (strtod(b, NULL) == v) break;
  }
  for (int q = p; q <= 17; q++) {
    snprintf(b, sizeof b, "%.*g", q, v);
    if (!strchr(b, 'e')) return q;
  }
  return p;
}

// digits for a real v: the fewest that read back (other values have none to choose)
static int digits_of(const json_t* v) {
  return json_is_real(v) ? shortest_digits(json_real_value(v)) : 1;
}

// ---------------------------------------------------------------- writing

void qwio_json_begin(qwio_json_out* o, FILE* f) {
  memset(o, 0, sizeof *o);
  o->f = f;
}

void qwio_json_resume(qwio_json_out* o, FILE* f, const char* kinds, long n) {
  qwio_json_begin(o, f);
  for (const char* k = kinds; *k && o->depth < QWIO_JSON_DEPTH; k++) {
    o->kind[o->depth] = *k;
    o->multi[o->depth] = 1;
    o->n[o->depth] = 1;  // the outer containers have members before this one
    o->depth++;
  }
  if (o->depth) o->n[o->depth - 1] = n;
  o->opened = 1;
}

// jansson's text of v (taken) to the file, reals at digits (0: the shortest)
static void dump(qwio_json_out* o, json_t* v, int digits) {
  if (!v) {
    o->failed = 1;
    return;
  }
  size_t flags = JSON_ENCODE_ANY | o->flags;
  flags |= (size_t)JSON_REAL_PRECISION(digits > 0 ? digits : digits_of(v));
  if (json_dumpf(v, o->f, flags) != 0) o->failed = 1;
  json_decref(v);
}

// the separator and key before a member of the innermost container
static void member_start(qwio_json_out* o, const char* key) {
  if (o->depth == 0) {
    if (o->opened) o->failed = 1;  // one value at the top
    o->opened = 1;
    return;
  }
  int d = o->depth - 1;
  if (o->multi[d])
    fprintf(o->f, "%s\n%*s", o->n[d] ? "," : "", 2 * o->depth, "");
  else if (o->n[d])
    fputs(", ", o->f);
  o->n[d]++;
  if (o->kind[d] == '{') {
    dump(o, qwio_json_text_of(key), 1);
    fputs(": ", o->f);
  }
}

void qwio_json_open(qwio_json_out* o, const char* key, char kind, int one_a_line) {
  member_start(o, key);
  if (o->depth >= QWIO_JSON_DEPTH) {
    o->failed = 1;
    return;
  }
  fputc(kind == '[' ? '[' : '{', o->f);
  // inside a container on one line, everything stays on it
  int inline_parent = o->depth > 0 && !o->multi[o->depth - 1];
  o->kind[o->depth] = kind == '[' ? '[' : '{';
  o->multi[o->depth] = one_a_line && !inline_parent;
  o->n[o->depth] = 0;
  o->depth++;
}

void qwio_json_close(qwio_json_out* o) {
  if (o->depth == 0) {
    o->failed = 1;
    return;
  }
  int d = --o->depth;
  if (o->multi[d] && o->n[d]) fprintf(o->f, "\n%*s", 2 * d, "");
  fputc(o->kind[d] == '[' ? ']' : '}', o->f);
}

void qwio_json_put(qwio_json_out* o, const char* key, json_t* v, int digits) {
  if (digits == 0 && (json_is_array(v) || json_is_object(v))) {
    // each number of a list or an object the fewest digits it needs, on one line
    qwio_json_open(o, key, json_is_array(v) ? '[' : '{', 0);
    for (size_t i = 0; i < json_array_size(v); i++)
      qwio_json_put(o, NULL, json_incref(json_array_get(v, i)), 0);
    for (void* it = json_object_iter(v); it; it = json_object_iter_next(v, it))
      qwio_json_put(o, json_object_iter_key(it), json_incref(json_object_iter_value(it)), 0);
    qwio_json_close(o);
    json_decref(v);
    return;
  }
  member_start(o, key);
  dump(o, v, digits);
}

void qwio_json_num(qwio_json_out* o, const char* key, double v, int digits) {
  qwio_json_put(o, key, qwio_json_real(v), digits);
}

void qwio_json_str(qwio_json_out* o, const char* key, const char* s) {
  qwio_json_put(o, key, qwio_json_text_of(s), 1);
}

void qwio_json_int(qwio_json_out* o, const char* key, long long v) {
  qwio_json_put(o, key, json_integer(v), 1);
}

void qwio_json_u64(qwio_json_out* o, const char* key, uint64_t v) {
  if (v <= (uint64_t)INT64_MAX) {
    qwio_json_int(o, key, (long long)v);
    return;
  }
  // jansson's integers are signed 64-bit: a seed above 2^63 - 1 as its digits
  member_start(o, key);
  fprintf(o->f, "%" PRIu64, v);
}

void qwio_json_bool(qwio_json_out* o, const char* key, int v) {
  qwio_json_put(o, key, json_boolean(v), 1);
}

int qwio_json_end(qwio_json_out* o) {
  if (o->depth != 0) o->failed = 1;
  fputc('\n', o->f);
  return o->failed || ferror(o->f) ? -1 : 0;
}

int qwio_json_dump_tree(FILE* f, json_t* v, size_t flags) {
  int rc = v && json_dumpf(v, f, JSON_ENCODE_ANY | flags) == 0 ? 0 : -1;
  json_decref(v);
  return rc;
}

// ---------------------------------------------------------------- reading

json_t* qwio_json_load(const char* path, char* err, size_t err_sz) {
  json_error_t e;
  json_t* root = json_load_file(path, 0, &e);
  if (!root && strstr(e.text, "too big integer"))
    root = json_load_file(path, JSON_DECODE_INT_AS_REAL, &e);  // a seed above 2^63 - 1
  if (!root) {
    if (e.line > 0)
      qwio_set_err(err, err_sz, "%s:%d: %s", path, e.line, e.text);
    else
      qwio_set_err(err, err_sz, "%s: %s", path, e.text);
  }
  return root;
}

json_t* qwio_json_at(const json_t* root, const char* path) {
  const json_t* v = root;
  while (v && *path) {
    const char* dot = strchr(path, '.');
    size_t len = dot ? (size_t)(dot - path) : strlen(path);
    v = json_is_object(v) ? json_object_getn(v, path, len) : NULL;
    path += len + (dot ? 1 : 0);
  }
  return (json_t*)v;
}

int qwio_json_number(const json_t* root, const char* path, double* v) {
  const json_t* x = qwio_json_at(root, path);
  if (!json_is_number(x)) return -1;
  *v = json_number_value(x);
  return 0;
}

int qwio_json_string(const json_t* root, const char* path, char* out, size_t out_sz) {
  const json_t* x = qwio_json_at(root, path);
  if (!json_is_string(x) || out_sz == 0) return -1;
  snprintf(out, out_sz, "%s", json_string_value(x));
  return 0;
}

int qwio_json_text(const json_t* root, const char* path, char* out, size_t out_sz) {
  const json_t* x = qwio_json_at(root, path);
  if (!x || out_sz == 0) return -1;
  if (json_is_string(x)) return qwio_json_string(root, path, out, out_sz);
  // the files' reals have 9 digits; an integer past jansson's (a seed above 2^63 - 1,
  // read as a real) at 17, not to be taken for a rounded 9-digit number
  double v = json_is_real(x) ? fabs(json_real_value(x)) : 0.0;
  int digits = v >= 9007199254740992.0 && v == floor(v) ? 17 : 9;
  char* s = json_dumps(x, (size_t)(JSON_ENCODE_ANY | JSON_REAL_PRECISION(digits)));
  if (!s) return -1;
  snprintf(out, out_sz, "%s", s);
  free(s);
  return 0;
}
