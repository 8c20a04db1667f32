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

int qwio_alias_apply(const qwio_alias* a, qw_model* m, const char* value) {
  (void)a;  // the one alias: aero.case
  return qw_aero_set_case(&m->aero, value) ? -1 : 0;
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
