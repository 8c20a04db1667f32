// `quadwind paper`: the paper's study, both scenarios in the four aero cases,
// with the table of our figures beside the paper's published ones (hover, both
// effects), the figures and the report. The study lives in this file: the runs
// go through io (qwio_run), the figures and the report through plot.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "quadwind/plot.h"
#include "qwio_util.h"

static const char* const usage_paper =
    "usage: quadwind paper [--out DIR] [--seed N] [--set KEY=VALUE]... [--no-plots]\n"
    "                      [--max-output SIZE]\n"
    "\n"
    "Runs the paper's point hover and sinusoidal tracking, each in the aero cases\n"
    "none, flapping, drag and both, on the built-in defaults. Writes each run's folder\n"
    "(DIR/hover/CASE/, DIR/track/CASE/) and DIR/paper_table.md, DIR/paper_table.csv:\n"
    "our figures beside the paper's published ones.\n"
    "  --out DIR         output folder (default results/paper)\n"
    "  --seed N          turbulence seed (default 1)\n"
    "  --set KEY=VALUE   override a parameter in every run (not the aero case)\n"
    "  --no-plots        skip the figures (the report is still written)\n"
    "  --max-output SIZE refuse runs whose time series is larger (as quadwind run)\n";

// the study's folders, in the order of the plot library's figures
static const char* const* const cases = qwp_study_cases;
static const char* const* const scenarios = qwp_study_scenarios;

// the paper's figures: hover, flapping and drag together
static const double paper_std[3] = {0.0241, 0.0508, 0.0011};
static const double paper_pitch_std = 0.4842;

typedef struct row {
  double std[3], pitch_std, roll_std, max_err;
  int diverged;
} row;

// ---------------------------------------------------------------- the tables

static int write_csv(const char* dir, row rows[2][4], char* err, size_t err_sz) {
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, dir, "paper_table.csv");
  qwio_atomic a;
  if (qwio_atomic_open(&a, path, err, err_sz)) return -1;
  FILE* c = a.f;
  fputs("scenario,case,pos_std_x_m,pos_std_y_m,pos_std_z_m,pitch_std_deg,roll_std_deg,max_err_m,"
        "paper_pos_std_x_m,paper_pos_std_y_m,paper_pos_std_z_m,paper_pitch_std_deg\n", c);
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 4; k++) {
      row* r = &rows[s][k];
      fprintf(c, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,", scenarios[s], cases[k], r->std[0],
              r->std[1], r->std[2], r->pitch_std, r->roll_std, r->max_err);
      if (s == 0 && k == 3)
        fprintf(c, "%g,%g,%g,%g\n", paper_std[0], paper_std[1], paper_std[2], paper_pitch_std);
      else
        fputs(",,,\n", c);
    }
  return qwio_atomic_commit(&a, err, err_sz) ? -1 : 0;
}

// paper_table.md, and the same text on out
static int write_md(const char* dir, row rows[2][4], FILE* out, char* err, size_t err_sz) {
  char md[8192];
  size_t n = 0;
  n += (size_t)snprintf(md + n, sizeof md - n,
                        "| scenario | case | pos std X (m) | pos std Y (m) | pos std Z (m) | "
                        "pitch std (deg) | roll std (deg) | max error (m) |\n"
                        "|---|---|---|---|---|---|---|---|\n");
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 4; k++) {
      row* r = &rows[s][k];
      n += (size_t)snprintf(md + n, sizeof md - n,
                            "| %s | %s%s | %.4f | %.4f | %.5f | %.4f | %.4f | %.4f |\n",
                            scenarios[s], cases[k], r->diverged ? " (diverged)" : "", r->std[0],
                            r->std[1], r->std[2], r->pitch_std, r->roll_std, r->max_err);
      if (s == 0 && k == 3)
        n += (size_t)snprintf(md + n, sizeof md - n,
                              "| hover | both (paper) | %.4f | %.4f | %.4f | %.4f | | |\n",
                              paper_std[0], paper_std[1], paper_std[2], paper_pitch_std);
    }
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, dir, "paper_table.md");
  FILE* f = fopen(path, "w");
  if (!f || fputs(md, f) < 0 || fclose(f) != 0) {
    qwio_set_err(err, err_sz, "cannot write '%s': %s", path, strerror(errno));
    return -1;
  }
  fputs(md, out);
  return 0;
}

// ---------------------------------------------------------------- the runs

typedef struct study {
  const char* out_dir;
  uint64_t seed;
  const char* const* sets;  // --set overrides applied to every run
  int n_sets;
} study;

// one run of the study into its folder and its row; 0, -1 with a message in err, or -2
// after a message on stderr
static int fly_case(const study* st, int s, int k, row* w, char* err, size_t err_sz) {
  qw_model m = qw_model_default();
  if (s == 1) qw_scenario_set_track(&m);
  qw_aero_set_case(&m.aero, cases[k]);
  qwio_origin orig;
  memset(&orig, 0, sizeof orig);
  for (int i = 0; i < st->n_sets; i++)
    if (qwio_apply_set(st->sets[i], &m, &orig, err, err_sz)) return -1;
  // the case is what this run is about: --set cannot change it
  qw_aero_set_case(&m.aero, cases[k]);
  if (qwio_compile(&m, &orig, err, err_sz)) return -1;
  if (s == 0 && k == 0 && qwt_output_check(&m, "paper", 1)) return -2;  // said already
  char dir[1100];
  snprintf(dir, sizeof dir, "%s/%s/%s", st->out_dir, scenarios[s], cases[k]);
  qwio_result r;
  if (qwio_run(&m, st->seed, dir, &r, err, err_sz)) return -1;
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];  // summary.json's numbers
  qwio_summary(&m, st->seed, &r, f);
  for (int i = 0; i < 3; i++) w->std[i] = f[QWIO_SUMMARY_POS_STD].v[i];
  w->roll_std = f[QWIO_SUMMARY_ATT_STD].v[0];
  w->pitch_std = f[QWIO_SUMMARY_ATT_STD].v[1];
  w->max_err = f[QWIO_SUMMARY_MAX_ERROR].v[0];
  w->diverged = r.diverged != 0;
  if (r.diverged)
    fprintf(stderr, "quadwind paper: %s/%s diverged at t = %.3f s: %s; %s\n", scenarios[s],
            cases[k], r.t_end, qw_divergence_name(r.diverged), r.state);
  return 0;
}

// the figures (unless no_plots) and the report; 0, or the exit code after a message
static int figures_and_report(const char* dir, int plots) {
  char err[1024];
  if (plots) {
    int pr = qwp_plot_study(dir, err, sizeof err);
    if (pr == QWP_PLOT_NO_GNUPLOT)
      fprintf(stderr, "quadwind paper: %s\n", err);
    else if (pr != 0) {
      fprintf(stderr, "quadwind paper: figures: %s\n", err);
      return 2;
    }
  }
  if (qwp_report_write(dir, QW_VERSION_STRING, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: report: %s\n", err);
    return 2;
  }
  return 0;
}

int qwt_cmd_paper(int argc, char** argv) {
  qwt_args a;
  int rc = qwt_args_get(argc, argv, "paper", "--set --seed --out --no-plots --max-output", usage_paper,
                        "results/paper", &a);
  if (rc >= 0) return rc;
  study st = {a.out, a.seed, a.sets, a.n_sets};
  char err[1024];
  row rows[2][4];
  memset(rows, 0, sizeof rows);
  if (qwio_mkdir_p(st.out_dir, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: %s\n", err);
    return 2;
  }
  int any_div = 0;
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 4; k++) {
      int fr = fly_case(&st, s, k, &rows[s][k], err, sizeof err);
      if (fr) {
        if (fr == -1) fprintf(stderr, "quadwind paper: %s\n", err);
        return 2;
      }
      any_div |= rows[s][k].diverged;
    }
  if (write_csv(st.out_dir, rows, err, sizeof err) ||
      write_md(st.out_dir, rows, stdout, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: %s\n", err);
    return 2;
  }
  if ((rc = figures_and_report(st.out_dir, !a.no_plots)) != 0) return rc;
  printf("\nresults in %s/: report.html, report.md, paper_table.md, paper_table.csv, %s"
         "hover/<case>/, track/<case>/\n", st.out_dir, a.no_plots ? "" : "figures/, ");
  return any_div ? 3 : 0;
}
