// quadwind: the options the commands share, and the model they describe.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"

int qwc_is_help(const char* a) { return !strcmp(a, "--help") || !strcmp(a, "-h"); }

int qwc_parse_seed(const char* s, uint64_t* out) {
  char* end = NULL;
  errno = 0;
  if (!s || !*s || *s == '-') return -1;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return -1;
  *out = (uint64_t)v;
  return 0;
}

// one option that takes a value (val; NULL when it is missing); 0, or -1 after a message
static int take_value(const char* s, const char* val, const char* cmd, qwc_args* a) {
  if (!val) {
    fprintf(stderr, "quadwind %s: %s needs a value\n", cmd, s);
    return -1;
  }
  if (!strcmp(s, "--set")) {
    if (a->n_sets >= QWC_MAX_SETS) {
      fprintf(stderr, "quadwind %s: more than %d --set options\n", cmd, QWC_MAX_SETS);
      return -1;
    }
    a->sets[a->n_sets++] = val;
  } else if (!strcmp(s, "--seed")) {
    if (qwc_parse_seed(val, &a->seed)) {
      fprintf(stderr, "quadwind %s: --seed '%s' is not a non-negative integer\n", cmd, val);
      return -1;
    }
  } else if (!strcmp(s, "--out")) {
    a->out = val;
  } else if (!strcmp(s, "--preset")) {
    a->preset = val;
  } else {
    a->aero_case = val;  // --case
  }
  return 0;
}

// returns 0, 1 for --help, -1 on error
static int parse(int argc, char** argv, const char* cmd, const char* allowed, qwc_args* a) {
  static const char* const valued[] = {"--set", "--seed", "--out", "--preset", "--case"};
  for (int i = 2; i < argc; i++) {
    const char* s = argv[i];
    if (qwc_is_help(s)) return 1;
    int v = 0;
    while (v < 5 && strcmp(s, valued[v]) != 0) v++;
    if (v < 5 && strstr(allowed, s)) {
      if (take_value(s, i + 1 < argc ? argv[i + 1] : NULL, cmd, a)) return -1;
      i++;
    } else if (v == 5 && !strcmp(s, "--no-plots") && strstr(allowed, "--no-plots")) {
      a->no_plots = 1;
    } else if (v == 5 && s[0] != '-' && !a->file && strstr(allowed, "FILE")) {
      a->file = s;
    } else {
      fprintf(stderr, "quadwind %s: unexpected argument '%s' (see quadwind %s --help)\n", cmd, s,
              cmd);
      return -1;
    }
  }
  return 0;
}

int qwc_args_get(int argc, char** argv, const char* cmd, const char* allowed, const char* usage,
                 const char* out, qwc_args* a) {
  memset(a, 0, sizeof *a);
  a->seed = 1;
  a->out = out;
  int p = parse(argc, argv, cmd, allowed, a);
  if (p == 1) fputs(usage, stdout);
  return p == 0 ? -1 : p == 1 ? 0 : 2;
}

int qwc_model_begin(const qwc_args* a, const char* cmd, qw_model* m, qwio_origin* o) {
  char err[1024];
  *m = qw_model_default();
  if (a->preset) {
    if (!strcmp(a->preset, "track"))
      qw_scenario_set_track(m);
    else if (strcmp(a->preset, "hover")) {
      fprintf(stderr, "quadwind %s: --preset '%s': expected hover or track\n", cmd, a->preset);
      return -1;
    }
  }
  if (a->file && qwio_load_file(a->file, m, o, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    return -1;
  }
  if (a->aero_case && qw_aero_set_case(&m->aero, a->aero_case)) {
    fprintf(stderr, "quadwind %s: --case '%s': expected none, flapping, drag or both\n", cmd,
            a->aero_case);
    return -1;
  }
  for (int i = 0; i < a->n_sets; i++)
    if (qwio_apply_set(a->sets[i], m, o, err, sizeof err)) {
      fprintf(stderr, "quadwind %s: %s\n", cmd, err);
      return -1;
    }
  return 0;
}

int qwc_model_build(const qwc_args* a, const char* cmd, qw_model* m) {
  char err[1024];
  qwio_origin* o = calloc(1, sizeof *o);
  if (!o) return -1;
  int rc = qwc_model_begin(a, cmd, m, o);
  if (rc == 0 && qwio_compile(m, o, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    rc = -1;
  }
  free(o);
  return rc;
}
