// quadwind io: time, error messages, and the command line's parameter aliases.
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "qwio_util.h"

double qwio_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// ---------------------------------------------------------------- error messages

void qwio_set_err(char* err, size_t err_sz, const char* fmt, ...) {
  if (!err || err_sz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, err_sz, fmt, ap);
  va_end(ap);
}

void qwio_err_at(char* err, size_t err_sz, const char* file, int line, const char* fmt, ...) {
  if (!err || err_sz == 0) return;
  int n = snprintf(err, err_sz, "%s:%d: ", file, line);
  if (n > 0 && (size_t)n < err_sz) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + n, err_sz - (size_t)n, fmt, ap);
    va_end(ap);
  }
}

const char* qwio_after_key(const char* msg, const char* key) {
  size_t n = strlen(key);
  if (strncmp(msg, key, n) == 0 && msg[n] == ':' && msg[n + 1] == ' ') return msg + n + 2;
  return msg;
}

void qwio_key_msg(char* out, size_t sz, const char* key, const char* msg) {
  size_t kl = strlen(key);
  if (strncmp(msg, key, kl) == 0 &&
      (msg[kl] == ' ' || msg[kl] == '[' || msg[kl] == '=' || msg[kl] == ':'))
    snprintf(out, sz, "%s", msg);
  else
    snprintf(out, sz, "%s: %s", key, msg);
}

// ---------------------------------------------------------------- parameter aliases

static const qwio_alias k_aliases[] = {
    {"aero.case", {"aero.flapping", "aero.drag"}, "both",
     "sets aero.flapping and aero.drag: none, flapping, drag, both", "none, flapping, drag or both",
     "\"none\", \"flapping\", \"drag\" or \"both\""},
    {"wind.field.file", {"wind.field.enabled", NULL}, "",
     "the gridded field's file: NetCDF or a CSV series (docs/wind-fields.md)", "a file's path",
     "a file's path in quotes"},
};
#define QWIO_N_ALIASES ((int)(sizeof k_aliases / sizeof k_aliases[0]))

const qwio_alias* qwio_aliases(int* n) {
  if (n) *n = QWIO_N_ALIASES;
  return k_aliases;
}

const qwio_alias* qwio_alias_find(const char* key) {
  for (int i = 0; i < QWIO_N_ALIASES; i++)
    if (strcmp(k_aliases[i].key, key) == 0) return &k_aliases[i];
  return NULL;
}

int qwio_alias_apply(const qwio_alias* a, qw_model* m, const char* value, const char* base_file,
                     char* err, size_t err_sz) {
  if (strcmp(a->key, "wind.field.file") == 0)
    return qwio_model_field_file(m, value, base_file, err, err_sz);
  if (qw_aero_set_case(&m->aero, value) == 0) return 0;
  qwio_set_err(err, err_sz, "%s: expected %s", a->key, a->expect);
  return -1;
}

int qwio_alias_sets(const qwio_alias* a, const char* key) {
  for (int i = 0; i < 2; i++)
    if (a->sets[i] && strcmp(a->sets[i], key) == 0) return 1;
  return 0;
}

void qwio_alias_note(const qwio_alias* a, qwio_origin* o, int line) {
  for (int i = 0; i < 2; i++)
    if (a->sets[i]) qwio_origin_note(o, a->sets[i], line);
}

// ---------------------------------------------------------------- suggestions

int qwio_edit_distance(const char* a, const char* b) {
  // optimal string alignment (Levenshtein plus adjacent swaps), two rows back
  size_t la = strlen(a), lb = strlen(b);
  if (la > 127 || lb > 127) return 1000;
  int r0[128], r1[128], r2[128];
  int *pp = r0, *prev = r1, *cur = r2;
  for (size_t j = 0; j <= lb; j++) prev[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    cur[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int cost = a[i - 1] != b[j - 1];
      int v = prev[j] + 1;
      if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
      if (prev[j - 1] + cost < v) v = prev[j - 1] + cost;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && pp[j - 2] + 1 < v)
        v = pp[j - 2] + 1;
      cur[j] = v;
    }
    int* t = pp;
    pp = prev;
    prev = cur;
    cur = t;
  }
  return prev[lb];
}

// the most edits a word may be away from a suggestion: a third of its length, at least 1
static int close_enough(const char* word, int d) {
  int lim = (int)strlen(word) / 3;
  return d <= (lim < 1 ? 1 : lim);
}

const char* qwio_suggest(const char* word, const char* const* cands, int n) {
  const char* best = NULL;
  int bd = 1 << 20;
  for (int i = 0; i < n; i++) {
    if (!cands[i]) continue;
    int d = qwio_edit_distance(word, cands[i]);
    if (d < bd) bd = d, best = cands[i];
  }
  return best && bd > 0 && close_enough(word, bd) ? best : NULL;
}

// the part after the last '.'
static const char* leaf(const char* key) {
  const char* d = strrchr(key, '.');
  return d ? d + 1 : key;
}

const char* qwio_suggest_key(const char* key) {
  int n, na;
  const qw_param* t = qw_params(&n);
  const qwio_alias* al = qwio_aliases(&na);
  const char* best = NULL;
  int bd = 1 << 20;
  for (int i = 0; i < n + na; i++) {
    const char* k = i < n ? t[i].key : al[i - n].key;
    if (!k) continue;
    int d = qwio_edit_distance(key, k);
    if (d < bd) bd = d, best = k;
  }
  if (best && bd > 0 && close_enough(key, bd)) return best;
  // the right name in the wrong group (or no group): the first key of that leaf
  const char* lk = leaf(key);
  for (int i = 0; i < n + na; i++) {
    const char* k = i < n ? t[i].key : al[i - n].key;
    if (k && strcmp(k, key) != 0 && strlen(lk) >= 3 && strcmp(lk, leaf(k)) == 0) return k;
  }
  return NULL;
}

const char* qwio_did_you_mean(char* buf, size_t sz, const char* best) {
  if (!best) snprintf(buf, sz, "%s", "");
  else snprintf(buf, sz, "; did you mean '%s'?", best);
  return buf;
}
