// `quadwind paper`: both scenarios in the four aero cases, with the table of our
// figures beside the paper's published ones (hover, both effects).
#include "paper.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot.h"
#include "runner.h"

static const char* const cases[4] = {"none", "flapping", "drag", "both"};
static const char* const scenarios[2] = {"hover", "track"};

// the paper's figures: hover, flapping and drag together
static const double paper_std[3] = {0.0241, 0.0508, 0.0011};
static const double paper_pitch_std = 0.4842;

typedef struct row {
  double std[3], pitch_std, roll_std, max_err;
  int diverged;
} row;

static int write_tables(const char* dir, row rows[2][4], FILE* out, char* err, size_t err_sz) {
  char p_md[1100], p_csv[1100], tmp[1100];
  snprintf(p_md, sizeof p_md, "%s/paper_table.md", dir);
  snprintf(p_csv, sizeof p_csv, "%s/paper_table.csv", dir);
  snprintf(tmp, sizeof tmp, "%s/paper_table.csv.tmp", dir);
  FILE* c = fopen(tmp, "w");
  if (!c) {
    snprintf(err, err_sz, "cannot write '%s': %s", tmp, strerror(errno));
    return -1;
  }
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
  if (fclose(c) != 0 || rename(tmp, p_csv) != 0) {
    snprintf(err, err_sz, "cannot write '%s': %s", p_csv, strerror(errno));
    return -1;
  }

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
  FILE* f = fopen(p_md, "w");
  if (!f || fputs(md, f) < 0 || fclose(f) != 0) {
    snprintf(err, err_sz, "cannot write '%s': %s", p_md, strerror(errno));
    return -1;
  }
  fputs(md, out);
  return 0;
}

int qwc_paper(const qwc_paper_opts* o, FILE* out) {
  char err[1024];
  row rows[2][4];
  memset(rows, 0, sizeof rows);
  if (qwc_mkdir_p(o->out_dir, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: %s\n", err);
    return 2;
  }
  int any_div = 0;
  for (int s = 0; s < 2; s++)
    for (int k = 0; k < 4; k++) {
      qw_model m = qw_model_default();
      if (s == 1) qw_scenario_set_track(&m);
      qw_aero_set_case(&m.aero, cases[k]);
      qwc_origin orig;
      memset(&orig, 0, sizeof orig);
      for (int i = 0; i < o->n_sets; i++)
        if (qwc_apply_set(o->sets[i], &m, &orig, err, sizeof err)) {
          fprintf(stderr, "quadwind paper: %s\n", err);
          return 2;
        }
      // the case is what this run is about: --set cannot change it
      qw_aero_set_case(&m.aero, cases[k]);
      if (qwc_compile(&m, &orig, err, sizeof err)) {
        fprintf(stderr, "quadwind paper: %s\n", err);
        return 2;
      }
      char dir[1100];
      snprintf(dir, sizeof dir, "%s/%s/%s", o->out_dir, scenarios[s], cases[k]);
      qwc_result r;
      if (qwc_run(&m, o->seed, dir, &r, err, sizeof err)) {
        fprintf(stderr, "quadwind paper: %s\n", err);
        return 2;
      }
      row* w = &rows[s][k];
      for (int i = 0; i < 3; i++) w->std[i] = qw_stat_std(&r.stats.pos_err[i]);
      w->roll_std = qw_stat_std(&r.stats.euler[0]) * QWC_DEG;
      w->pitch_std = qw_stat_std(&r.stats.euler[1]) * QWC_DEG;
      w->max_err = r.stats.err_norm.n > 0 ? r.stats.err_norm.max : NAN;
      w->diverged = r.diverged != 0;
      if (r.diverged) {
        any_div = 1;
        fprintf(stderr, "quadwind paper: %s/%s diverged at t = %.3f s: %s; %s\n", scenarios[s],
                cases[k], r.t_end, qw_divergence_name(r.diverged), r.state);
      }
    }
  if (write_tables(o->out_dir, rows, out, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: %s\n", err);
    return 2;
  }
  if (o->plots) {
    int pr = qwc_plot_study(o->out_dir, err, sizeof err);
    if (pr == QWC_PLOT_NO_GNUPLOT)
      fprintf(stderr, "quadwind paper: %s\n", err);
    else if (pr != 0) {
      fprintf(stderr, "quadwind paper: figures: %s\n", err);
      return 2;
    }
  }
  if (qwc_report_write(o->out_dir, QW_VERSION_STRING, err, sizeof err)) {
    fprintf(stderr, "quadwind paper: report: %s\n", err);
    return 2;
  }
  fprintf(out, "\nresults in %s/: report.html, report.md, paper_table.md, paper_table.csv, %s"
          "hover/<case>/, track/<case>/\n", o->out_dir, o->plots ? "figures/, " : "");
  return any_div ? 3 : 0;
}
