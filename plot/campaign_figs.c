// quadwind plot: the figures of a campaign folder (quadwind sweep): each
// collected statistic against each swept parameter, its mean over the seeds with
// the 95 % interval as error bars (aggregate.csv), and the histograms of each
// statistic over the seeds (runs.csv). The numbers are binned and grouped here
// and written beside each script as a .dat file; gnuplot only draws them.
// docs/figures.md, "Campaign figures".
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "quadwind/plot.h"
#include "plot_internal.h"
#include "qwio_util.h"

#define QWP_CAMP_GROUPS 8   // most lines per panel
#define QWP_CAMP_BINS 20    // histogram bins
#define QWP_CAMP_COLS 3     // panels per row
#define QWP_CAMP_MAX_FIGS (QWP_SWEEP_AXES_MAX + 1)
#define QWP_SWEEP_AXES_MAX 16

// ---------------------------------------------------------------- the tables

// the folder's tables are read with io's CSV reader; a table being written (a
// campaign still running) ends at its last whole line
#define cell qwio_csv_cell
#define head(t, col) qwio_csv_cell(t, -1, col)

static int as_num(const char* s, double* v) {
  return s && *s && qwio_csv_number(s, v) == 0 ? 0 : -1;
}

// ---------------------------------------------------------------- gnuplot text

// a gnuplot string in single quotes
static void gq(FILE* f, const char* s) {
  fputc('\'', f);
  for (; *s; s++) {
    if (*s == '\'') fputc('\'', f);
    if ((unsigned char)*s >= 0x20) fputc(*s, f);
  }
  fputc('\'', f);
}

static void dnum(FILE* f, double v) {
  if (isfinite(v)) fprintf(f, " %.9g", v);
  else fputs(" NaN", f);
}

// a file-name part from a key: letters, digits and _
static void slug(char* out, size_t sz, const char* key) {
  size_t n = 0;
  for (const char* s = key; *s && n + 1 < sz; s++) {
    if (*s == ' ') break;  // before " [unit]"
    out[n++] = (char)((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9')
                          ? *s : '_');
  }
  out[n] = '\0';
}

static void gp_head(FILE* f, const char* name, const char* what, int w, int h, const char* title) {
  fprintf(f, "# quadwind campaign figure %s.png: %s\n", name, what);
  fprintf(f, "# data: %s.dat beside this script (from aggregate.csv and runs.csv; docs/figures.md)\n"
             "# regenerate: run `gnuplot %s.gp` in this folder; `quadwind plot DIR` rewrites it\n",
          name, name);
  fprintf(f, "reset\n# ---- settings\nwidth = %d; height = %d  # pixels\nfnt = 'Sans,10'\n", w, h);
  fprintf(f, "array C[8] = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', "
             "'#000000', '#F0E442']  # line colours\n");
  fprintf(f, "ttl = ");
  gq(f, title);
  fprintf(f, "\n# ---- output\nset encoding utf8\n"
             "set terminal pngcairo size width,height font fnt noenhanced\n"
             "set output '%s.png'\nset grid lc rgb '#dddddd'\n", name);
}

// ---------------------------------------------------------------- the figures

typedef struct camp {
  qwio_csv_table agg, runs;
  int naxes;
  int axis_col[QWP_SWEEP_AXES_MAX];    // in aggregate.csv
  int axis_numeric[QWP_SWEEP_AXES_MAX];
  int nstat;
  const char* stat[64];                // statistic names (aggregate.csv: NAME_mean ...)
  int mean_col[64], lo_col[64], hi_col[64];
  int run_col[64];                     // in runs.csv (-1: none)
  const char* title;                   // the campaign's name
} camp;

// what a point is: "KEY = VALUE, ..." of the axes but skip (-1: none)
static void point_label(const camp* c, long row, int skip, char* out, size_t sz) {
  size_t n = 0;
  out[0] = '\0';
  for (int k = 0; k < c->naxes && n + 1 < sz; k++) {
    if (k == skip) continue;
    int w = snprintf(out + n, sz - n, "%s%s = %s", n ? ", " : "", head(&c->agg, c->axis_col[k]),
                     cell(&c->agg, row, c->axis_col[k]));
    if (w < 0) break;
    n += (size_t)w;
    if (n >= sz) n = sz - 1;
  }
}

static int panel_rows(int n) { return (n + QWP_CAMP_COLS - 1) / QWP_CAMP_COLS; }

// figure 1's rows against sweep k: each row's x (the value, or its category's index)
// and its line (the other axes' values; -1 past the first QWP_CAMP_GROUPS)
typedef struct vs_fig {
  int k;
  long rows;
  double* x;
  int* grp;
  long* order;
  char (*glabel)[256];
  const char* cats[256];
  int ncat, ngrp, dropped;
} vs_fig;

static void vs_free(vs_fig* v) {
  free(v->x), free(v->grp), free(v->glabel), free(v->order);
}

static int vs_group(const camp* c, int k, vs_fig* v) {
  memset(v, 0, sizeof *v);
  v->k = k;
  v->rows = c->agg.rows;
  v->x = calloc((size_t)v->rows + 1, sizeof *v->x);
  v->grp = calloc((size_t)v->rows + 1, sizeof *v->grp);
  v->order = calloc((size_t)v->rows + 1, sizeof *v->order);
  v->glabel = calloc(QWP_CAMP_GROUPS, sizeof *v->glabel);
  if (!v->x || !v->grp || !v->glabel || !v->order) return -1;
  for (long r = 0; r < v->rows; r++) {
    const char* val = cell(&c->agg, r, c->axis_col[k]);
    if (c->axis_numeric[k]) {
      as_num(val, &v->x[r]);
    } else {
      int i = 0;
      while (i < v->ncat && strcmp(v->cats[i], val)) i++;
      if (i == v->ncat && v->ncat < 256) v->cats[v->ncat++] = val;
      v->x[r] = i;
    }
    char lab[256];
    point_label(c, r, k, lab, sizeof lab);
    int g = 0;
    while (g < v->ngrp && strcmp(v->glabel[g], lab)) g++;
    if (g == v->ngrp) {
      if (v->ngrp < QWP_CAMP_GROUPS) snprintf(v->glabel[v->ngrp++], sizeof v->glabel[0], "%s", lab);
      else g = -1, v->dropped = 1;
    }
    v->grp[r] = g;
  }
  return 0;
}

// the .dat of figure 1: one block per line (two blank lines between), rows in x order,
// each row x, then mean ci95_lo ci95_hi of the diverged share and of every statistic
static void vs_data(const camp* c, vs_fig* v, FILE* d) {
  fprintf(d, "# x, then mean ci95_lo ci95_hi of: diverged_share");
  for (int s = 0; s < c->nstat; s++) fprintf(d, " %s", c->stat[s]);
  fputc('\n', d);
  int dc = qwio_csv_col(&c->agg, "diverged_share");
  for (int g = 0; g < v->ngrp; g++) {
    if (g) fputs("\n\n", d);
    fprintf(d, "# %s\n", v->glabel[g][0] ? v->glabel[g] : "all");
    // the line's rows in x order (insertion sort: the points are few)
    long m = 0;
    for (long r = 0; r < v->rows; r++) {
      if (v->grp[r] != g) continue;
      long j = m++;
      while (j > 0 && v->x[v->order[j - 1]] > v->x[r]) v->order[j] = v->order[j - 1], j--;
      v->order[j] = r;
    }
    for (long oi = 0; oi < m; oi++) {
      long best = v->order[oi];
      dnum(d, v->x[best]);
      double val;
      for (int s = -1; s < c->nstat; s++) {
        int cols[3] = {s < 0 ? dc : c->mean_col[s], s < 0 ? dc + 1 : c->lo_col[s],
                       s < 0 ? dc + 2 : c->hi_col[s]};
        for (int j = 0; j < 3; j++)
          dnum(d, cols[0] >= 0 && as_num(cell(&c->agg, best, cols[j]), &val) == 0 ? val : NAN);
      }
      fputc('\n', d);
    }
  }
}

// the .gp of figure 1: a panel per statistic, a line per combination of the others
static void vs_script(const camp* c, const vs_fig* v, const char* name, FILE* f) {
  const char* axis = head(&c->agg, c->axis_col[v->k]);
  int np = c->nstat + 1;
  char title[512];
  snprintf(title, sizeof title, "quadwind campaign %s: mean over the seeds and 95 %% interval "
           "against %s%s", c->title, axis,
           v->dropped ? " (the first 8 combinations of the other parameters)" : "");
  gp_head(f, name, "each statistic against one swept parameter", 1200, 60 + 250 * panel_rows(np),
          title);
  fprintf(f, "array T[%d]\n", v->ngrp > 0 ? v->ngrp : 1);
  for (int g = 0; g < v->ngrp; g++) {
    fprintf(f, "T[%d] = ", g + 1);
    gq(f, v->glabel[g][0] ? v->glabel[g] : "mean, 95 % interval");
    fputc('\n', f);
  }
  fprintf(f, "set multiplot layout %d,%d title ttl\n", panel_rows(np), QWP_CAMP_COLS);
  fprintf(f, "set xlabel ");
  gq(f, axis);
  fputc('\n', f);
  if (!c->axis_numeric[v->k]) {
    fprintf(f, "set xtics (");
    for (int i = 0; i < v->ncat; i++) {
      if (i) fputs(", ", f);
      gq(f, v->cats[i]);
      fprintf(f, " %d", i);
    }
    fprintf(f, ")\nset xrange [-0.5:%d.5]\n", v->ncat - 1);
  } else {
    fprintf(f, "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n");
  }
  fprintf(f, "set key top left samplen 1 font ',8'\n");
  for (int s = -1; s < c->nstat; s++) {
    int col = 2 + 3 * (s + 1);
    fprintf(f, "set title ");
    gq(f, s < 0 ? "diverged share (Wilson 95 %)" : c->stat[s]);
    fprintf(f, "\n%s", s < 0 ? "" : "unset key\n");
    fprintf(f, "plot for [g=1:%d] '%s.dat' index (g - 1) using 1:%d:%d:%d with yerrorlines "
               "lc rgb C[(g - 1) %% 8 + 1] pt 7 ps 0.6 title T[g]\n",
            v->ngrp > 0 ? v->ngrp : 1, name, col, col + 1, col + 2);
  }
  fprintf(f, "unset multiplot\n");
}

// figdir/name.ext written by fn(c, arg, name, f); 0, or -1 with a message
static int write_fig_file(const char* figdir, const char* name, const char* ext,
                          void (*fn)(const camp*, void*, const char*, FILE*), const camp* c,
                          void* arg, char* err, size_t err_sz) {
  char path[QWIO_PATH];
  snprintf(path, sizeof path, "%s/%s.%s", figdir, name, ext);
  FILE* f = fopen(path, "w");
  if (!f) {
    qwio_set_err(err, err_sz, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  fn(c, arg, name, f);
  int bad = ferror(f) != 0;
  if (fclose(f) != 0 || bad) {
    qwio_set_err(err, err_sz, "cannot write %s", path);
    return -1;
  }
  return 0;
}

static void vs_data_fn(const camp* c, void* v, const char* name, FILE* f) {
  (void)name;
  vs_data(c, v, f);
}
static void vs_script_fn(const camp* c, void* v, const char* name, FILE* f) {
  vs_script(c, v, name, f);
}

// figure 1: every statistic against sweep k; lines: the other axes' values
static int fig_vs(const camp* c, int k, const char* figdir, char* name, size_t name_sz,
                  char* err, size_t err_sz) {
  char sl[96];
  slug(sl, sizeof sl, head(&c->agg, c->axis_col[k]));
  snprintf(name, name_sz, "campaign_vs_%s", sl);
  vs_fig v;
  int rc = vs_group(c, k, &v);
  if (rc) qwio_set_err(err, err_sz, "out of memory");
  if (rc == 0) rc = write_fig_file(figdir, name, "dat", vs_data_fn, c, &v, err, err_sz);
  if (rc == 0) rc = write_fig_file(figdir, name, "gp", vs_script_fn, c, &v, err, err_sz);
  vs_free(&v);
  return rc;
}

// figure 2's points: at most 8, spread over the list, and each statistic's bins (its
// range over every run that did not diverge)
typedef struct hist_fig {
  int np;
  long pt[QWP_CAMP_GROUPS];
  int pcol, dcol;
  double lo[64], hi[64];
  long count[64][QWP_CAMP_BINS];
} hist_fig;

// the value of statistic s in run row r, if it did not diverge and has one
static int run_value(const camp* c, const hist_fig* h, long r, int s, double* v) {
  return strcmp(cell(&c->runs, r, h->dcol), "0") == 0 && c->run_col[s] >= 0 &&
         as_num(cell(&c->runs, r, c->run_col[s]), v) == 0 && isfinite(*v);
}

static void hist_ranges(const camp* c, hist_fig* h) {
  long points = c->agg.rows;
  h->np = points < QWP_CAMP_GROUPS ? (int)points : QWP_CAMP_GROUPS;
  for (int i = 0; i < h->np; i++)
    h->pt[i] = h->np > 1 ? (long)llround((double)i * (double)(points - 1) / (double)(h->np - 1)) : 0;
  for (int s = 0; s < c->nstat; s++) h->lo[s] = HUGE_VAL, h->hi[s] = -HUGE_VAL;
  for (long r = 0; r < c->runs.rows; r++)
    for (int s = 0; s < c->nstat; s++) {
      double v;
      if (!run_value(c, h, r, s, &v)) continue;
      if (v < h->lo[s]) h->lo[s] = v;
      if (v > h->hi[s]) h->hi[s] = v;
    }
}

// the runs of point pt[i] in each statistic's bins
static void hist_count(const camp* c, hist_fig* h, int i) {
  memset(h->count, 0, sizeof h->count);
  char want[32];
  snprintf(want, sizeof want, "%ld", h->pt[i]);
  for (long r = 0; r < c->runs.rows; r++) {
    if (strcmp(cell(&c->runs, r, h->pcol), want)) continue;
    for (int s = 0; s < c->nstat; s++) {
      double v;
      if (!run_value(c, h, r, s, &v)) continue;
      double w = h->hi[s] > h->lo[s] ? (h->hi[s] - h->lo[s]) / QWP_CAMP_BINS : 1.0;
      long b = (long)floor((v - h->lo[s]) / w);
      if (b >= QWP_CAMP_BINS) b = QWP_CAMP_BINS - 1;
      if (b < 0) b = 0;
      h->count[s][b]++;
    }
  }
}

// the .dat of figure 2: a block per point, a row per bin: each statistic's bin centre
// and runs in it
static void hist_data(const camp* c, void* arg, const char* name, FILE* d) {
  (void)name;
  hist_fig* h = arg;
  fprintf(d, "# per point: for each statistic, bin centre and runs in the bin:");
  for (int s = 0; s < c->nstat; s++) fprintf(d, " %s", c->stat[s]);
  fputc('\n', d);
  for (int i = 0; i < h->np; i++) {
    hist_count(c, h, i);
    if (i) fputs("\n\n", d);
    char lab[256];
    point_label(c, h->pt[i], -1, lab, sizeof lab);
    fprintf(d, "# point %ld: %s\n", h->pt[i], lab);
    for (int b = 0; b < QWP_CAMP_BINS; b++) {
      for (int s = 0; s < c->nstat; s++) {
        double w = h->hi[s] > h->lo[s] ? (h->hi[s] - h->lo[s]) / QWP_CAMP_BINS : 0.0;
        dnum(d, isfinite(h->lo[s]) ? h->lo[s] + ((double)b + 0.5) * w : NAN);
        fprintf(d, " %ld", h->count[s][b]);
      }
      fputc('\n', d);
    }
  }
}

// the .gp of figure 2: a panel per statistic, a line per point
static void hist_script(const camp* c, void* arg, const char* name, FILE* f) {
  const hist_fig* h = arg;
  char title[512];
  snprintf(title, sizeof title, "quadwind campaign %s: each statistic over the seeds "
           "(runs that did not diverge)%s", c->title,
           c->agg.rows > h->np ? ", 8 of the parameter points" : "");
  gp_head(f, name, "histograms of each statistic over the seeds", 1200,
          60 + 250 * panel_rows(c->nstat), title);
  fprintf(f, "array T[%d]\n", h->np > 0 ? h->np : 1);
  for (int i = 0; i < h->np; i++) {
    char lab[256];
    point_label(c, h->pt[i], -1, lab, sizeof lab);
    fprintf(f, "T[%d] = ", i + 1);
    gq(f, lab[0] ? lab : "all runs");
    fputc('\n', f);
  }
  fprintf(f, "set multiplot layout %d,%d title ttl\n", panel_rows(c->nstat), QWP_CAMP_COLS);
  fprintf(f, "set ylabel 'runs'\nset key top right samplen 1 font ',8'\nset yrange [0:*]\n"
             "set xtics rotate by 30 right font ',8'\n");
  for (int s = 0; s < c->nstat; s++) {
    fprintf(f, "set xlabel ");
    gq(f, c->stat[s]);
    // the first panel's key (up to 8 lines): the top half kept for it above the bars
    fprintf(f, "\n%s", s ? "unset key\nset offsets 0, 0, 0, 0\n" : "set offsets 0, 0, graph 1.0, 0\n");
    fprintf(f, "plot for [g=1:%d] '%s.dat' index (g - 1) using %d:%d with histeps "
               "lc rgb C[(g - 1) %% 8 + 1] lw 1.5 title T[g]\n",
            h->np > 0 ? h->np : 1, name, 1 + 2 * s, 2 + 2 * s);
  }
  fprintf(f, "unset multiplot\n");
}

// figure 2: the histogram of each statistic over the seeds, one line per point
// (at most 8 points, spread over the list); diverged runs left out
static int fig_hist(const camp* c, const char* figdir, const char* name, char* err,
                    size_t err_sz) {
  hist_fig* h = calloc(1, sizeof *h);
  if (!h) return qwio_set_err(err, err_sz, "out of memory"), -1;
  h->pcol = qwio_csv_col(&c->runs, "point");
  h->dcol = qwio_csv_col(&c->runs, "diverged");
  int rc = -1;
  if (h->pcol < 0 || h->dcol < 0) {
    qwio_set_err(err, err_sz, "runs.csv has no point or diverged column");
  } else {
    hist_ranges(c, h);
    rc = write_fig_file(figdir, name, "dat", hist_data, c, h, err, err_sz);
    if (rc == 0) rc = write_fig_file(figdir, name, "gp", hist_script, c, h, err, err_sz);
  }
  free(h);
  return rc;
}

// the columns of the folder's tables; 0, or -1
static int camp_load(const char* dir, camp* c, char* err, size_t err_sz) {
  memset(c, 0, sizeof *c);
  char p[QWIO_PATH];
  if (qwio_join(p, sizeof p, dir, "aggregate.csv") ||
      qwio_csv_load(p, QWIO_CSV_DROP_CUT, &c->agg, err, err_sz))
    return -1;
  if (qwio_join(p, sizeof p, dir, "runs.csv") ||
      qwio_csv_load(p, QWIO_CSV_DROP_CUT, &c->runs, err, err_sz))
    return -1;
  int runs_col = qwio_csv_col(&c->agg, "runs");
  if (runs_col < 1 || c->agg.rows < 1) {
    qwio_set_err(err, err_sz, "%s/aggregate.csv: not a campaign's table", dir);
    return -1;
  }
  for (int k = 1; k < runs_col && c->naxes < QWP_SWEEP_AXES_MAX; k++) {
    c->axis_col[c->naxes] = k;
    int numeric = 1;
    for (long r = 0; r < c->agg.rows; r++) {
      double v;
      if (as_num(cell(&c->agg, r, k), &v)) numeric = 0;
    }
    c->axis_numeric[c->naxes++] = numeric;
  }
  for (int k = 0; k < c->agg.cols && c->nstat < 64; k++) {
    const char* h = head(&c->agg, k);
    size_t n = strlen(h);
    if (n < 6 || strcmp(h + n - 5, "_mean") || !strncmp(h, "divergence_time", 15)) continue;
    char base[128], nm[160];
    snprintf(base, sizeof base, "%.*s", (int)(n - 5), h);
    int s = c->nstat;
    c->mean_col[s] = k;
    snprintf(nm, sizeof nm, "%s_ci95_lo", base);
    c->lo_col[s] = qwio_csv_col(&c->agg, nm);
    snprintf(nm, sizeof nm, "%s_ci95_hi", base);
    c->hi_col[s] = qwio_csv_col(&c->agg, nm);
    c->run_col[s] = qwio_csv_col(&c->runs, base);
    if (c->lo_col[s] < 0 || c->hi_col[s] < 0) continue;
    c->stat[s] = head(&c->agg, k);  // NAME_mean: cut below
    c->nstat++;
  }
  return 0;
}

int qwp_plot_campaign(const char* dir, char* err, size_t err_sz) {
  camp* c = calloc(1, sizeof *c);
  if (!c) return qwio_set_err(err, err_sz, "out of memory"), -1;
  int rc = -1;
  char figdir[QWIO_PATH], names[QWP_CAMP_MAX_FIGS + 1][160], stat_names[64][128];
  const char* scripts[QWP_CAMP_MAX_FIGS + 2];
  int n = 0;
  if (camp_load(dir, c, err, err_sz)) goto done;
  for (int s = 0; s < c->nstat; s++) {
    snprintf(stat_names[s], sizeof stat_names[s], "%.*s", (int)strlen(c->stat[s]) - 5, c->stat[s]);
    c->stat[s] = stat_names[s];
  }
  char cname[128] = "";
  json_t* man = qwio_join(figdir, sizeof figdir, dir, "campaign.json") == 0
                    ? qwio_json_load(figdir, NULL, 0) : NULL;
  qwio_json_string(man, "campaign", cname, sizeof cname);
  json_decref(man);
  c->title = cname;
  if (qwio_join(figdir, sizeof figdir, dir, "figures") || qwio_mkdir_p(figdir, err, err_sz))
    goto done;
  for (int k = 0; k < c->naxes; k++) {
    if (fig_vs(c, k, figdir, names[n], sizeof names[n], err, err_sz)) goto done;
    n++;
  }
  snprintf(names[n], sizeof names[n], "campaign_histograms");
  if (fig_hist(c, figdir, names[n], err, err_sz)) goto done;
  n++;
  char gp[QWIO_PATH];
  if (qwp_find_gnuplot(gp, sizeof gp)) {
    qwio_set_err(err, err_sz, "gnuplot not found on the PATH: campaign figures skipped (the "
                 "scripts are in %s). To get them: apt-get install gnuplot-nox, then run "
                 "`quadwind plot %s`", figdir, dir);
    rc = QWP_PLOT_NO_GNUPLOT;
    goto done;
  }
  char file[QWP_CAMP_MAX_FIGS + 1][176];
  for (int i = 0; i < n; i++) {
    snprintf(file[i], sizeof file[i], "%s.gp", names[i]);
    scripts[i] = file[i];
  }
  rc = qwp_run_gnuplot(gp, figdir, scripts, n, err, err_sz);
  for (int i = 0; rc == 0 && i < n; i++) {
    char png[QWIO_PATH];
    snprintf(file[i], sizeof file[i], "%s.png", names[i]);
    if (qwio_join(png, sizeof png, figdir, file[i]) || !qwio_file_nonempty(png)) {
      qwio_set_err(err, err_sz, "gnuplot did not write %s/%s", figdir, file[i]);
      rc = -1;
    }
  }
done:
  qwio_csv_free(&c->agg);
  qwio_csv_free(&c->runs);
  free(c);
  return rc;
}

int qwp_campaign_figures(const char* dir, char (*names)[160], int max) {
  // the figures that exist, by the same names as qwp_plot_campaign: the
  // campaign_vs_*.png in the order of aggregate.csv's columns, then the histograms
  qwio_csv_table t;
  char p[QWIO_PATH];
  int n = 0;
  if (qwio_join(p, sizeof p, dir, "aggregate.csv") || qwio_csv_load(p, QWIO_CSV_DROP_CUT, &t, NULL, 0)) return 0;
  int runs_col = qwio_csv_col(&t, "runs");
  for (int k = 1; k < runs_col && n < max; k++) {
    char sl[96];
    slug(sl, sizeof sl, head(&t, k));
    snprintf(names[n], 160, "campaign_vs_%s", sl);
    char png[QWIO_PATH], f[200];
    snprintf(f, sizeof f, "figures/%s.png", names[n]);
    if (qwio_join(png, sizeof png, dir, f) == 0 && qwio_file_nonempty(png)) n++;
  }
  qwio_csv_free(&t);
  if (n < max) {
    snprintf(names[n], 160, "campaign_histograms");
    char png[QWIO_PATH];
    if (qwio_join(png, sizeof png, dir, "figures/campaign_histograms.png") == 0 &&
        qwio_file_nonempty(png))
      n++;
  }
  return n;
}
