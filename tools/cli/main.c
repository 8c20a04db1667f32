// quadwind: the command-line tool.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "paper.h"
#include "plot.h"
#include "runner.h"
#include "sweep.h"
#include "wind_cmd.h"

#define MAX_SETS 256

static const char* const usage_main =
    "quadwind %s: quadcopter flight in wind shear, gusts and turbulence\n"
    "\n"
    "usage: quadwind COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  run [FILE]     fly one scenario (FILE, or the paper's hover by default)\n"
    "  paper          the paper's study: hover and tracking in four aero cases\n"
    "  plot DIR       figures and a report of a run or study folder\n"
    "  check FILE     validate a scenario file and its overrides, fly nothing\n"
    "  sweep FILE     a campaign: Monte Carlo seeds and parameter sweeps, all cores\n"
    "  wind [FILE]    export the wind alone, at a point or along a path\n"
    "  params         list every parameter key with its unit and default\n"
    "  version        print the version\n"
    "\n"
    "'quadwind COMMAND --help' describes each command. Exit codes: 0 success,\n"
    "2 bad input or usage, 3 the simulation diverged.\n";

static const char* const usage_run =
    "usage: quadwind run [FILE] [--set KEY=VALUE]... [--seed N] [--out DIR]\n"
    "                    [--preset hover|track] [--case none|flapping|drag|both]\n"
    "\n"
    "Flies one scenario and writes DIR/timeseries.csv, DIR/scenario.cfg (every\n"
    "parameter used) and DIR/summary.json (docs/output.md).\n"
    "  FILE              scenario file (libconfig syntax); without it the paper's defaults\n"
    "  --preset NAME     start from the paper's hover (default) or track scenario\n"
    "  --case NAME       aero case: none, flapping, drag, both (default: both)\n"
    "  --set KEY=VALUE   override any parameter (quadwind params lists them)\n"
    "  --seed N          turbulence seed (default 1)\n"
    "  --out DIR         output folder (default results/run)\n";

static const char* const usage_paper =
    "usage: quadwind paper [--out DIR] [--seed N] [--set KEY=VALUE]... [--no-plots]\n"
    "\n"
    "Runs the paper's point hover and sinusoidal tracking, each in the aero cases\n"
    "none, flapping, drag and both, on the built-in defaults. Writes each run's folder\n"
    "(DIR/hover/CASE/, DIR/track/CASE/) and DIR/paper_table.md, DIR/paper_table.csv:\n"
    "our figures beside the paper's published ones.\n"
    "  --out DIR         output folder (default results/paper)\n"
    "  --seed N          turbulence seed (default 1)\n"
    "  --set KEY=VALUE   override a parameter in every run (not the aero case)\n"
    "  --no-plots        skip the figures (the report is still written)\n";

static const char* const usage_plot =
    "usage: quadwind plot DIR\n"
    "\n"
    "Draws the figures of a run folder (from quadwind run) or of a study folder\n"
    "(from quadwind paper) into DIR/figures/, with the gnuplot script of each\n"
    "figure beside it, and writes DIR/report.html and DIR/report.md. Needs gnuplot\n"
    "(apt-get install gnuplot-nox). docs/figures.md describes the figures.\n";

static const char* const usage_check =
    "usage: quadwind check FILE [--set KEY=VALUE]...\n"
    "\n"
    "Loads and validates FILE and the overrides; prints 'ok' or the first problem\n"
    "(file:line: key: message) and exits 2.\n";

static const char* const usage_params =
    "usage: quadwind params\n"
    "\n"
    "Lists every parameter key, its unit, its default and what it is.\n";

static int is_help(const char* a) { return !strcmp(a, "--help") || !strcmp(a, "-h"); }

static int parse_seed(const char* s, uint64_t* out) {
  char* end = NULL;
  errno = 0;
  if (!s || !*s || *s == '-') return -1;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || *end) return -1;
  *out = (uint64_t)v;
  return 0;
}

typedef struct args {
  const char* file;
  const char* out;
  const char* preset;
  const char* aero_case;
  const char* sets[MAX_SETS];
  int n_sets;
  uint64_t seed;
  int no_plots;
} args;

// parse the options shared by the commands; returns 0, 1 for --help, -1 on error
static int parse(int argc, char** argv, const char* cmd, const char* allowed, args* a) {
  for (int i = 2; i < argc; i++) {
    const char* s = argv[i];
    const char* val = i + 1 < argc ? argv[i + 1] : NULL;
#define NEEDS(opt)                                                                  \
  if (!strstr(allowed, opt)) goto bad;                                              \
  if (!val) {                                                                       \
    fprintf(stderr, "quadwind %s: %s needs a value\n", cmd, opt);                   \
    return -1;                                                                      \
  }                                                                                 \
  i++;
    if (is_help(s)) return 1;
    if (!strcmp(s, "--set")) {
      NEEDS("--set");
      if (a->n_sets >= MAX_SETS) {
        fprintf(stderr, "quadwind %s: more than %d --set options\n", cmd, MAX_SETS);
        return -1;
      }
      a->sets[a->n_sets++] = val;
    } else if (!strcmp(s, "--seed")) {
      NEEDS("--seed");
      if (parse_seed(val, &a->seed)) {
        fprintf(stderr, "quadwind %s: --seed '%s' is not a non-negative integer\n", cmd, val);
        return -1;
      }
    } else if (!strcmp(s, "--out")) {
      NEEDS("--out");
      a->out = val;
    } else if (!strcmp(s, "--preset")) {
      NEEDS("--preset");
      a->preset = val;
    } else if (!strcmp(s, "--case")) {
      NEEDS("--case");
      a->aero_case = val;
    } else if (!strcmp(s, "--no-plots") && strstr(allowed, "--no-plots")) {
      a->no_plots = 1;
    } else if (s[0] != '-' && !a->file && strstr(allowed, "FILE")) {
      a->file = s;
    } else {
      goto bad;
    }
    continue;
  bad:
    fprintf(stderr, "quadwind %s: unexpected argument '%s' (see quadwind %s --help)\n", cmd, s, cmd);
    return -1;
#undef NEEDS
  }
  return 0;
}

// defaults, preset, file, case, --set, compile
static int build_model(const args* a, const char* cmd, qw_model* m) {
  char err[1024];
  qwc_origin* o = calloc(1, sizeof *o);
  if (!o) return -1;
  *m = qw_model_default();
  int rc = -1;
  if (a->preset) {
    if (!strcmp(a->preset, "track"))
      qw_scenario_set_track(m);
    else if (strcmp(a->preset, "hover")) {
      fprintf(stderr, "quadwind %s: --preset '%s': expected hover or track\n", cmd, a->preset);
      goto done;
    }
  }
  if (a->file && qwc_load_file(a->file, m, o, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    goto done;
  }
  if (a->aero_case && qw_aero_set_case(&m->aero, a->aero_case)) {
    fprintf(stderr, "quadwind %s: --case '%s': expected none, flapping, drag or both\n", cmd,
            a->aero_case);
    goto done;
  }
  for (int i = 0; i < a->n_sets; i++)
    if (qwc_apply_set(a->sets[i], m, o, err, sizeof err)) {
      fprintf(stderr, "quadwind %s: %s\n", cmd, err);
      goto done;
    }
  if (qwc_compile(m, o, err, sizeof err)) {
    fprintf(stderr, "quadwind %s: %s\n", cmd, err);
    goto done;
  }
  rc = 0;
done:
  free(o);
  return rc;
}

static int cmd_run(int argc, char** argv) {
  args a;
  memset(&a, 0, sizeof a);
  a.seed = 1;
  a.out = "results/run";
  int p = parse(argc, argv, "run", "FILE --set --seed --out --preset --case", &a);
  if (p == 1) return fputs(usage_run, stdout), 0;
  if (p < 0) return 2;
  qw_model m;
  if (build_model(&a, "run", &m)) return 2;
  char err[1024];
  qwc_result r;
  if (qwc_run(&m, a.seed, a.out, &r, err, sizeof err)) {
    fprintf(stderr, "quadwind run: %s\n", err);
    return 2;
  }
  if (r.diverged) {
    fprintf(stderr, "quadwind run: diverged at t = %.4f s: %s; %s\n", r.t_end,
            qw_divergence_name(r.diverged), r.state);
    if (m.scn.log_rate > 0.0)
      fprintf(stderr, "quadwind run: the time series up to then is in %s/timeseries.csv\n", a.out);
    return 3;
  }
  printf("%s, case %s, seed %llu: %.0f s in %.3f s; position std x %.4f y %.4f z %.5f m, "
         "pitch std %.4f deg\nresults in %s/\n",
         qwc_scenario_name(&m), qw_aero_case_name(&m.aero), (unsigned long long)a.seed,
         m.scn.duration, r.wall_s, qw_stat_std(&r.stats.pos_err[0]),
         qw_stat_std(&r.stats.pos_err[1]), qw_stat_std(&r.stats.pos_err[2]),
         qw_stat_std(&r.stats.euler[1]) * QWC_DEG, a.out);
  return 0;
}

static int cmd_paper(int argc, char** argv) {
  args a;
  memset(&a, 0, sizeof a);
  a.seed = 1;
  a.out = "results/paper";
  int p = parse(argc, argv, "paper", "--set --seed --out --no-plots", &a);
  if (p == 1) return fputs(usage_paper, stdout), 0;
  if (p < 0) return 2;
  qwc_paper_opts o = {a.out, a.seed, a.sets, a.n_sets, !a.no_plots};
  return qwc_paper(&o, stdout);
}

static int cmd_check(int argc, char** argv) {
  args a;
  memset(&a, 0, sizeof a);
  int p = parse(argc, argv, "check", "FILE --set", &a);
  if (p == 1) return fputs(usage_check, stdout), 0;
  if (p < 0) return 2;
  if (!a.file) {
    fprintf(stderr, "quadwind check: a scenario FILE is needed (see quadwind check --help)\n");
    return 2;
  }
  qw_model m;
  if (build_model(&a, "check", &m)) return 2;
  printf("ok\n");
  return 0;
}

static int cmd_plot(int argc, char** argv) {
  if (argc > 2 && is_help(argv[2])) return fputs(usage_plot, stdout), 0;
  if (argc != 3 || argv[2][0] == '-') {
    fprintf(stderr, "quadwind plot: one run or study folder is needed (see quadwind plot --help)\n");
    return 2;
  }
  char err[1024];
  int rc = qwc_plot_dir(argv[2], err, sizeof err);
  if (rc != 0) {
    fprintf(stderr, "quadwind plot: %s\n", err);
    return 2;
  }
  if (qwc_report_write(argv[2], QW_VERSION_STRING, err, sizeof err)) {
    fprintf(stderr, "quadwind plot: report: %s\n", err);
    return 2;
  }
  printf("figures in %s/figures/, report in %s/report.html\n", argv[2], argv[2]);
  return 0;
}

static int cmd_params(int argc, char** argv) {
  if (argc > 2 && is_help(argv[2])) return fputs(usage_params, stdout), 0;
  if (argc > 2) {
    fprintf(stderr, "quadwind params: unexpected argument '%s'\n", argv[2]);
    return 2;
  }
  qw_model m = qw_model_default();
  int n;
  const qw_param* t = qw_params(&n);
  printf("%-34s %-14s %-28s %s\n", "key", "unit", "default", "meaning");
  for (int i = 0; i < n; i++) {
    char def[128] = "";
    size_t k = 0;
    for (int j = 0; j < t[i].count; j++) {
      double v = qw_param_get_number(&m, &t[i], j);
      if (t[i].type == QW_P_ENUM || t[i].type == QW_P_BOOL)
        k += (size_t)snprintf(def + k, sizeof def - k, "%s", t[i].names[(int)v]);
      else
        k += (size_t)snprintf(def + k, sizeof def - k, "%s%.6g", j ? "," : "", v);
    }
    printf("%-34s %-14s %-28s %s\n", t[i].key, t[i].unit, def, t[i].help);
  }
  printf("%-34s %-14s %-28s %s\n", "aero.case", "", "both",
         "sets aero.flapping and aero.drag: none, flapping, drag, both");
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 2 || is_help(argv[1])) {
    printf(usage_main, QW_VERSION_STRING);
    return argc < 2 ? 2 : 0;
  }
  const char* c = argv[1];
  if (!strcmp(c, "run")) return cmd_run(argc, argv);
  if (!strcmp(c, "paper")) return cmd_paper(argc, argv);
  if (!strcmp(c, "check")) return cmd_check(argc, argv);
  if (!strcmp(c, "plot")) return cmd_plot(argc, argv);
  if (!strcmp(c, "sweep")) return qwc_cmd_sweep(argc, argv);
  if (!strcmp(c, "wind")) return qwc_cmd_wind(argc, argv);
  if (!strcmp(c, "params")) return cmd_params(argc, argv);
  if (!strcmp(c, "version") || !strcmp(c, "--version")) {
    printf("quadwind %s\n", QW_VERSION_STRING);
    return 0;
  }
  fprintf(stderr, "quadwind: unknown command '%s' (see quadwind --help)\n", c);
  return 2;
}
