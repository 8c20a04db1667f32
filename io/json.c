// quadwind io: JSON, as the tool writes it (summary.json, aggregate.json) and a
// small lookup by dotted path for reading it back (the figures and the report).
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwio_util.h"

void qwio_json_num(FILE* f, double v) {
  if (isfinite(v))
    fprintf(f, "%.9g", v);
  else
    fputs("null", f);
}

// ---------------------------------------------------------------- lookup

const char* qwio_json_ws(const char* p) {
  while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
  return p;
}

// p at '"': pointer after the closing quote, or NULL
static const char* js_string_end(const char* p) {
  for (p++; *p; p++) {
    if (*p == '\\') {
      if (!*++p) return NULL;
    } else if (*p == '"') {
      return p + 1;
    }
  }
  return NULL;
}

// pointer after the value at p, or NULL
static const char* js_skip(const char* p, int depth) {
  p = qwio_json_ws(p);
  if (depth > 64) return NULL;
  if (*p == '"') return js_string_end(p);
  if (*p == '{' || *p == '[') {
    char close = *p == '{' ? '}' : ']';
    p = qwio_json_ws(p + 1);
    if (*p == close) return p + 1;
    for (;;) {
      if (close == '}') {
        if (*p != '"' || !(p = js_string_end(p))) return NULL;
        p = qwio_json_ws(p);
        if (*p++ != ':') return NULL;
      }
      if (!(p = js_skip(p, depth + 1))) return NULL;
      p = qwio_json_ws(p);
      if (*p == close) return p + 1;
      if (*p++ != ',') return NULL;
      p = qwio_json_ws(p);
    }
  }
  const char* s = p;
  while (*p && !strchr(",}] \t\r\n", *p)) p++;
  return p > s ? p : NULL;
}

// the value of member key (len bytes) of the object at p, or NULL
static const char* js_member(const char* p, const char* key, size_t len) {
  p = qwio_json_ws(p);
  if (*p != '{') return NULL;
  p = qwio_json_ws(p + 1);
  while (*p == '"') {
    const char* k = p + 1;
    const char* e = js_string_end(p);
    if (!e) return NULL;
    p = qwio_json_ws(e);
    if (*p++ != ':') return NULL;
    p = qwio_json_ws(p);
    if ((size_t)(e - 1 - k) == len && memcmp(k, key, len) == 0) return p;
    if (!(p = js_skip(p, 0))) return NULL;
    p = qwio_json_ws(p);
    if (*p != ',') return NULL;
    p = qwio_json_ws(p + 1);
  }
  return NULL;
}

const char* qwio_json_find(const char* json, const char* path) {
  const char* v = json;
  while (v && *path) {
    const char* dot = strchr(path, '.');
    size_t len = dot ? (size_t)(dot - path) : strlen(path);
    v = js_member(v, path, len);
    path += len + (dot ? 1 : 0);
  }
  return v ? qwio_json_ws(v) : NULL;
}

int qwio_json_number(const char* json, const char* path, double* v) {
  const char* p = qwio_json_find(json, path);
  if (!p || !(*p == '-' || (*p >= '0' && *p <= '9'))) return -1;
  char* end;
  errno = 0;
  double x = strtod(p, &end);
  if (end == p || errno == ERANGE) return -1;
  *v = x;
  return 0;
}

int qwio_json_string(const char* json, const char* path, char* out, size_t out_sz) {
  const char* p = qwio_json_find(json, path);
  if (!p || *p != '"' || out_sz == 0) return -1;
  size_t n = 0;
  for (p++; *p && *p != '"'; p++) {
    char c = *p;
    if (c == '\\') {
      c = *++p;
      if (!c) return -1;
      if (c == 'n') c = '\n';
      else if (c == 't') c = '\t';
      else if (c == 'u') {  // keep \uXXXX as '?': the tool writes none
        for (int i = 0; i < 4 && p[1]; i++) p++;
        c = '?';
      }
    }
    if (n + 1 < out_sz) out[n++] = c;
  }
  out[n] = '\0';
  return *p == '"' ? 0 : -1;
}

int qwio_json_token(const char* json, const char* path, char* out, size_t out_sz) {
  const char* p = qwio_json_find(json, path);
  if (!p || out_sz == 0) return -1;
  if (*p == '"') return qwio_json_string(json, path, out, out_sz);
  const char* e = js_skip(p, 0);
  if (!e) return -1;
  snprintf(out, out_sz, "%.*s", (int)(e - p), p);
  return 0;
}
