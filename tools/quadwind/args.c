// quadwind: the one option parser of every command, and the model the options
// describe. Every option of every command is in k_opts below; a command names
// the ones it takes. docs/cli.md documents them once.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "qwio_util.h"

int qwt_is_help(const char* a) { return !strcmp(a, "--help") || !strcmp(a, "-h"); }

int qwt_parse_seed(const char* s, uint64_t* out) {
  char* end = NULL;
  errno = 0;
  if (!s || !*s || *s == '-') return -1;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return -1;
  *out = (uint64_t)v;
  return 0;
}

static int quiet;  // no messages (the MPI ranks other than 0)

void qwt_args_quiet(int q) { quiet = q; }

#define SAY(...) (quiet ? (void)0 : (void)fprintf(stderr, __VA_ARGS__))

// ---------------------------------------------------------------- the options

// what an option's value must be
typedef enum vkind { V_NONE, V_TEXT, V_SEED, V_JOBS, V_POSITIVE, V_NONNEG, V_VEC3, V_SIZE } vkind;

typedef enum oid {
  O_SET, O_SEED, O_OUT, O_PRESET, O_CASE, O_NO_PLOTS, O_MAX_OUTPUT, O_JOBS, O_RESUME, O_FORCE,
  O_DRY_RUN, O_FORMAT, O_DURATION, O_DT, O_RATE, O_AT, O_VEL, O_PATH, O_JSON, O_ADDRESS, O_PORT,
  O_N
} oid;

static const struct opt {
  const char* name;
  const char* alias;  // a short form, or NULL
  vkind kind;
  const char* want;   // what the value must be, for messages
} k_opts[O_N] = {
    [O_SET] = {"--set", NULL, V_TEXT, "KEY=VALUE"},
    [O_SEED] = {"--seed", NULL, V_SEED, "a non-negative integer"},
    [O_OUT] = {"--out", NULL, V_TEXT, "a folder"},
    [O_PRESET] = {"--preset", NULL, V_TEXT, "hover or track"},
    [O_CASE] = {"--case", NULL, V_TEXT, "none, flapping, drag or both"},
    [O_NO_PLOTS] = {"--no-plots", NULL, V_NONE, NULL},
    [O_MAX_OUTPUT] = {"--max-output", NULL, V_SIZE,
                      "a size in bytes, with k, M, G or T (powers of 1000), or none"},
    [O_JOBS] = {"--jobs", "-j", V_JOBS, "a whole number from 1 to 4096"},
    [O_RESUME] = {"--resume", NULL, V_NONE, NULL},
    [O_FORCE] = {"--force", NULL, V_NONE, NULL},
    [O_DRY_RUN] = {"--dry-run", NULL, V_NONE, NULL},
    [O_FORMAT] = {"--format", NULL, V_TEXT, "csv, hdf5 or both"},
    [O_DURATION] = {"--duration", NULL, V_POSITIVE, "a number of seconds above 0"},
    [O_DT] = {"--dt", NULL, V_POSITIVE, "a step in seconds above 0"},
    [O_RATE] = {"--rate", NULL, V_NONNEG, "rows per second, 0 or more"},
    [O_AT] = {"--at", NULL, V_VEC3, "X,Y,Z (three numbers)"},
    [O_VEL] = {"--vel", NULL, V_VEC3, "VX,VY,VZ (three numbers)"},
    [O_PATH] = {"--path", NULL, V_TEXT, "a CSV file"},
    [O_JSON] = {"--json", NULL, V_NONE, NULL},
    [O_ADDRESS] = {"--address", NULL, V_TEXT, "a numeric IPv4 or IPv6 address"},
    [O_PORT] = {"--port", NULL, V_TEXT, "a port number from 1 to 65535"},
};

// 1 if the space-separated list `allowed` holds the word w
static int allows(const char* allowed, const char* w) {
  size_t n = strlen(w);
  for (const char* p = allowed; (p = strstr(p, w)) != NULL; p += n)
    if ((p == allowed || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
  return 0;
}

static int find_opt(const char* name) {
  for (int i = 0; i < O_N; i++)
    if (!strcmp(name, k_opts[i].name) || (k_opts[i].alias && !strcmp(name, k_opts[i].alias)))
      return i;
  return -1;
}

static int parse_num(const char* s, double* v) {
  char* end = NULL;
  errno = 0;
  *v = strtod(s, &end);
  return (end == s || *end || errno || !isfinite(*v)) ? -1 : 0;
}

static int parse_vec3(const char* s, double v[3]) {
  char* end = NULL;
  for (int i = 0; i < 3; i++) {
    errno = 0;
    v[i] = strtod(s, &end);
    if (end == s || errno || !isfinite(v[i])) return -1;
    s = end;
    if (i < 2) {
      if (*s != ',') return -1;
      s++;
    }
  }
  return *s ? -1 : 0;
}

// the value of option o; 0, or -1 if it is not valid
static int take(qwt_args* a, int o, const char* val) {
  double x;
  switch (k_opts[o].kind) {
    case V_SEED:
      if (qwt_parse_seed(val, &a->seed)) return -1;
      a->has_seed = 1;
      return 0;
    case V_JOBS: {
      char* end = NULL;
      errno = 0;
      long v = strtol(val, &end, 10);
      if (end == val || *end || errno || v < 1 || v > 4096) return -1;
      a->jobs = (int)v;
      return 0;
    }
    case V_POSITIVE:
    case V_NONNEG:
      if (parse_num(val, &x) || (k_opts[o].kind == V_POSITIVE ? !(x > 0.0) : x < 0.0)) return -1;
      if (o == O_DURATION) a->duration = x;
      else if (o == O_DT) a->dt = x;
      else a->rate = x;
      return 0;
    case V_VEC3:
      if (o == O_AT) {
        a->has_at = 1;
        return parse_vec3(val, a->at);
      }
      a->has_vel = 1;
      return parse_vec3(val, a->vel);
    case V_SIZE:
      if (qwio_parse_size(val, &x)) return -1;
      a->max_output = val;
      return 0;
    default: break;
  }
  switch (o) {
    case O_SET:
      if (a->n_sets >= QWT_MAX_SETS) return -1;
      a->sets[a->n_sets++] = val;
      return 0;
    case O_OUT: a->out = val; return *val ? 0 : -1;
    case O_PRESET: a->preset = val; return 0;
    case O_CASE: a->aero_case = val; return 0;
    case O_PATH: a->path_file = val; return 0;
    case O_ADDRESS: a->address = val; return *val ? 0 : -1;
    case O_PORT: a->port = val; return 0;
    case O_FORMAT:
      a->format = val;
      return strcmp(val, "csv") && strcmp(val, "hdf5") && strcmp(val, "both") ? -1 : 0;
    default: return -1;
  }
}

static void flag(qwt_args* a, int o) {
  switch (o) {
    case O_NO_PLOTS: a->no_plots = 1; break;
    case O_RESUME: a->resume = 1; break;
    case O_FORCE: a->force = 1; break;
    case O_DRY_RUN: a->dry = 1; break;
    default: a->json = 1; break;  // O_JSON
  }
}

// an option the command does not take: the likely one it meant, or a word on
// the command that takes it
static void unknown_option(const char* cmd, const char* allowed, const char* name) {
  const char* cands[O_N * 2];
  int n = 0;
  for (int i = 0; i < O_N; i++)
    if (allows(allowed, k_opts[i].name)) cands[n++] = k_opts[i].name;
  cands[n++] = "--help";
  int o = find_opt(name);
  const char* best = o >= 0 ? NULL : qwio_suggest(name, cands, n);
  if (o >= 0)
    SAY("quadwind %s: %s is not an option of %s (see quadwind help %s)\n", cmd, name, cmd, cmd);
  else if (best)
    SAY("quadwind %s: unknown option '%s'; did you mean '%s'? (see quadwind help %s)\n", cmd,
        name, best, cmd);
  else
    SAY("quadwind %s: unknown option '%s' (see quadwind help %s)\n", cmd, name, cmd);
}

// returns 0, 1 for --help, -1 after a message
static int parse(int argc, char** argv, const char* cmd, const char* allowed, qwt_args* a) {
  for (int i = 2; i < argc; i++) {
    const char* s = argv[i];
    if (qwt_is_help(s)) return 1;
    if (s[0] != '-' || !strcmp(s, "-")) {
      // the positional argument: FILE (or DIR)
      if (a->file || !(allows(allowed, "FILE") || allows(allowed, "DIR"))) {
        if (a->file)
          SAY("quadwind %s: unexpected argument '%s' ('%s' is given already; see quadwind help "
              "%s)\n", cmd, s, a->file, cmd);
        else
          SAY("quadwind %s: unexpected argument '%s' (%s takes no file; see quadwind help %s)\n",
              cmd, s, cmd, cmd);
        return -1;
      }
      a->file = s;
      continue;
    }
    // --name or --name=value
    char name[64];
    const char* eq = strncmp(s, "--", 2) == 0 ? strchr(s, '=') : NULL;
    size_t nl = eq ? (size_t)(eq - s) : strlen(s);
    if (nl >= sizeof name) nl = sizeof name - 1;
    memcpy(name, s, nl);
    name[nl] = '\0';
    int o = find_opt(name);
    if (o < 0 || !allows(allowed, k_opts[o].name)) {
      unknown_option(cmd, allowed, name);
      return -1;
    }
    if (k_opts[o].kind == V_NONE) {
      if (eq) {
        SAY("quadwind %s: %s takes no value\n", cmd, k_opts[o].name);
        return -1;
      }
      flag(a, o);
      continue;
    }
    const char* val = eq ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
    if (!val) {
      SAY("quadwind %s: %s needs a value: %s\n", cmd, k_opts[o].name, k_opts[o].want);
      return -1;
    }
    if (take(a, o, val)) {
      if (o == O_SET)
        SAY("quadwind %s: more than %d --set options\n", cmd, QWT_MAX_SETS);
      else if (o == O_SEED)
        SAY("quadwind %s: --seed '%s' is not a non-negative integer\n", cmd, val);
      else
        SAY("quadwind %s: %s '%s': expected %s\n", cmd, k_opts[o].name, val, k_opts[o].want);
      return -1;
    }
  }
  return 0;
}

int qwt_args_get(int argc, char** argv, const char* cmd, const char* allowed, const char* usage,
                 const char* out, qwt_args* a) {
  memset(a, 0, sizeof *a);
  a->seed = 1;
  a->out = out;
  a->duration = a->dt = a->rate = -1.0;
  int p = parse(argc, argv, cmd, allowed, a);
  if (p == 1 && !quiet) fputs(usage, stdout);
  if (p == 0 && a->max_output) {
    // one mechanism: the option sets what the environment variable sets (io/run.c reads it)
    setenv("QUADWIND_MAX_OUTPUT", a->max_output, 1);
  }
  return p == 0 ? -1 : p == 1 ? 0 : 2;
}

// ---------------------------------------------------------------- the model

int qwt_model_begin(const qwt_args* a, const char* cmd, qw_model* m, qwio_origin* o) {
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

int qwt_model_build(const qwt_args* a, const char* cmd, qw_model* m) {
  char err[1024];
  qwio_origin* o = calloc(1, sizeof *o);
  if (!o) return -1;
  int rc = qwt_model_begin(a, cmd, m, o);
  if (rc == 0 && qwio_compile(m, o, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    rc = -1;
  }
  free(o);
  return rc;
}

// ---------------------------------------------------------------- the output size

int qwt_output_check(const qw_model* m, const char* cmd, int say) {
  char err[1024];
  if (qwio_check_output(m, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    return -1;
  }
  double b = qwio_series_bytes(m);
  if (say && b > QWT_NOTICE_BYTES)
    fprintf(stderr, "quadwind %s: timeseries.csv will take up to %.3g GB (scenario.log_rate = "
            "%g Hz over scenario.duration = %g s)\n", cmd, b / 1e9, m->scenario.log_rate,
            m->scenario.duration);
  return 0;
}

// ---------------------------------------------------------------- the output folder

int qwt_folder_check(const char* dir, qwt_folder kind, int force, const char* cmd, int say) {
  static const char* const run_files[] = {"summary.json", "timeseries.csv", "model.json",
                                          "sitl.json", NULL};
  static const char* const campaign_files[] = {"campaign.json", "runs.csv", "runs.h5",
                                               "checkpoint", "aggregate.csv", NULL};
  const char* const* other = kind == QWT_FOLDER_RUN ? campaign_files : run_files;
  if (force || !dir) return 0;
  char path[QWIO_PATH];
  for (int i = 0; other[i]; i++) {
    if (qwio_join(path, sizeof path, dir, other[i]) || !qwio_exists(path)) continue;
    if (say)
      fprintf(stderr, "quadwind %s: '%s' holds %s's files (%s): %s's would mix with them; use "
              "another --out, or --force to write there anyway\n", cmd, dir,
              kind == QWT_FOLDER_RUN ? "a campaign" : "a run", other[i],
              kind == QWT_FOLDER_RUN ? "a run" : "a campaign");
    return -1;
  }
  return 0;
}
