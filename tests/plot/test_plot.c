// Tests of the figures and the report (plot/figures.c, plot/report.c) on sample
// run folders simulated with the library (sample.c). Needs gnuplot on the PATH
// except where a test takes it away. QWP_KEEP_TEST_DIR=1 keeps the folders.
#define _XOPEN_SOURCE 700  // nftw
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "quadwind/plot.h"
#include "qwio_util.h"
#include "png_check.h"
#include "sample.h"

#define DUR 12.0  // s: wind from 10 s, so every figure shows it

static char g_root[512];      // temp folder of this test run
static char g_hover[600];     // a hover run folder
static char g_track[600];     // a track run folder
static char g_study[600];     // a study folder
static char g_path0[8192];    // PATH at start

// the figures a run folder must get, and their pixel sizes (docs/figures.md)
static const struct {
  const char* name;
  int w, h;
} k_run[] = {{"position", 1000, 900}, {"attitude", 1000, 900}, {"wind", 1000, 1100},
             {"rotors", 1000, 500},   {"error", 1000, 700},    {"path", 800, 800}};
static const struct {
  const char* name;
  int w, h;
} k_study[] = {{"hover_position", 1000, 900}, {"hover_attitude", 1000, 900},
               {"track_position", 1000, 900}, {"track_attitude", 1000, 900}};
static const char* const k_scn[2] = {"hover", "track"};
static const char* const k_case[4] = {"none", "flapping", "drag", "both"};

// ---------------------------------------------------------------- helpers

static char* slurp(const char* path) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) s[n] = '\0';
  fclose(f);
  return s;
}

static int exists(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

static int rm_entry(const char* p, const struct stat* st, int flag, struct FTW* ftw) {
  (void)st, (void)flag, (void)ftw;
  return remove(p);
}

static void rm_tree(const char* dir) { nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS); }

static void write_text(const char* path, const char* text) {
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  assert_true(fputs(text, f) >= 0);
  assert_int_equal(fclose(f), 0);
}

// copy file a to b
static void copy_file(const char* a, const char* b) {
  char* s = slurp(a);
  assert_non_null(s);
  write_text(b, s);
  free(s);
}

// expect dir/figures/<name>.png valid, of size w x h, with data drawn in colour
// (if colour: flat curves, as in the aero case none, overlap into grey), and
// <name>.gp beside it
static void expect_figure_c(const char* dir, const char* name, int w, int h, int colour) {
  char png[1024], gp[1024], why[512];
  snprintf(png, sizeof png, "%s/figures/%s.png", dir, name);
  snprintf(gp, sizeof gp, "%s/figures/%s.gp", dir, name);
  qwp_png_info info;
  if (qwp_png_check(png, &info, why, sizeof why) != 0) fail_msg("%s", why);
  if (info.width != w || info.height != h)
    fail_msg("%s is %dx%d, expected %dx%d", png, info.width, info.height, w, h);
  // curves are drawn in colour; axes, grid, text and the window shading are grey
  if (colour && info.colourful < 400) fail_msg("%s: only %ld coloured pixels: no data drawn?", png, info.colourful);
  if (!exists(gp)) fail_msg("no script %s beside the figure", gp);
}

static void expect_figure(const char* dir, const char* name, int w, int h) {
  expect_figure_c(dir, name, w, h, 1);
}

static void expect_run_figures_c(const char* dir, int colour) {
  for (size_t i = 0; i < sizeof k_run / sizeof k_run[0]; i++)
    expect_figure_c(dir, k_run[i].name, k_run[i].w, k_run[i].h, colour);
}

static void expect_run_figures(const char* dir) { expect_run_figures_c(dir, 1); }

// ---------------------------------------------------------------- fixtures

static int setup(void** state) {
  (void)state;
  const char* tmp = getenv("TMPDIR");
  snprintf(g_root, sizeof g_root, "%s/qwp_plot_XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(g_root)) return -1;
  snprintf(g_hover, sizeof g_hover, "%s/hover_run", g_root);
  snprintf(g_track, sizeof g_track, "%s/track_run", g_root);
  snprintf(g_study, sizeof g_study, "%s/study", g_root);
  const char* p = getenv("PATH");
  snprintf(g_path0, sizeof g_path0, "%s", p ? p : "/usr/bin:/bin");
  char err[512];
  if (qwp_sample_run(g_hover, "hover", "both", DUR, 1, err, sizeof err) != 0 ||
      qwp_sample_run(g_track, "track", "both", DUR, 1, err, sizeof err) != 0 ||
      qwp_sample_study(g_study, DUR, 7, err, sizeof err) != 0) {
    fprintf(stderr, "sample folders: %s\n", err);
    return -1;
  }
  return 0;
}

static int teardown(void** state) {
  (void)state;
  setenv("PATH", g_path0, 1);
  if (getenv("QWP_KEEP_TEST_DIR")) fprintf(stderr, "kept %s\n", g_root);
  else rm_tree(g_root);
  return 0;
}

// ---------------------------------------------------------------- plotting

static void test_plot_hover_run(void** state) {
  (void)state;
  char err[1024] = "";
  int rc = qwp_plot_run(g_hover, err, sizeof err);
  if (rc != 0) fail_msg("qwp_plot_run: %d %s", rc, err);
  expect_run_figures(g_hover);
}

static void test_plot_track_run(void** state) {
  (void)state;
  char err[1024] = "";
  int rc = qwp_plot_run(g_track, err, sizeof err);
  if (rc != 0) fail_msg("qwp_plot_run: %d %s", rc, err);
  expect_run_figures(g_track);
}

// every script stands alone: run it by hand in the figures folder
static void test_scripts_stand_alone(void** state) {
  (void)state;
  char err[1024] = "";
  assert_int_equal(qwp_plot_run(g_track, err, sizeof err), 0);
  for (size_t i = 0; i < sizeof k_run / sizeof k_run[0]; i++) {
    char png[1024], cmd[2048];
    snprintf(png, sizeof png, "%s/figures/%s.png", g_track, k_run[i].name);
    assert_int_equal(remove(png), 0);
    snprintf(cmd, sizeof cmd, "cd '%s/figures' && gnuplot %s.gp 2>/dev/null", g_track,
             k_run[i].name);
    if (system(cmd) != 0) fail_msg("`%s` failed", cmd);
    expect_figure(g_track, k_run[i].name, k_run[i].w, k_run[i].h);
  }
}

// the scripts read the wind onset from summary.json (fallback 10 s)
static void test_onset_from_summary(void** state) {
  (void)state;
  char dir[700], path[800], err[1024] = "";
  snprintf(dir, sizeof dir, "%s/onset_run", g_root);
  assert_int_equal(qwp_sample_run(dir, "hover", "drag", DUR, 3, err, sizeof err), 0);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  char* js = slurp(path);
  assert_non_null(js);
  char* k = strstr(js, "\"wind_onset_s\": 10.0");
  assert_non_null(k);
  memcpy(k, "\"wind_onset_s\": 7.00", 20);  // same length
  write_text(path, js);
  assert_int_equal(qwp_plot_run(dir, err, sizeof err), 0);
  snprintf(path, sizeof path, "%s/figures/attitude.gp", dir);
  char* gp = slurp(path);
  assert_non_null(gp);
  assert_non_null(strstr(gp, "onset = 7 "));
  free(gp);
  // without the key: 10 s
  char* q = strstr(js, "\"wind_onset_s\"");
  memcpy(q, "\"wind_onset_x\"", 14);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  write_text(path, js);
  free(js);
  assert_int_equal(qwp_plot_run(dir, err, sizeof err), 0);
  snprintf(path, sizeof path, "%s/figures/attitude.gp", dir);
  gp = slurp(path);
  assert_non_null(gp);
  assert_non_null(strstr(gp, "onset = 10 "));
  free(gp);
}

static void test_no_gnuplot(void** state) {
  (void)state;
  char empty[700], err[1024] = "";
  snprintf(empty, sizeof empty, "%s/empty_bin", g_root);
  assert_int_equal(mkdir(empty, 0777), 0);
  setenv("PATH", empty, 1);
  int rc = qwp_plot_run(g_hover, err, sizeof err);
  int rs = qwp_plot_study(g_study, err + 512, sizeof err - 512);
  setenv("PATH", g_path0, 1);
  assert_int_equal(rc, QWP_PLOT_NO_GNUPLOT);
  assert_non_null(strstr(err, "gnuplot"));
  assert_non_null(strstr(err, "skipped"));
  assert_non_null(strstr(err, "apt-get install gnuplot-nox"));
  assert_int_equal(rs, QWP_PLOT_NO_GNUPLOT);
  assert_non_null(strstr(err + 512, "apt-get install gnuplot-nox"));
  // the scripts are there to run later; no stale figures
  char p[800];
  snprintf(p, sizeof p, "%s/figures/position.gp", g_hover);
  assert_true(exists(p));
  snprintf(p, sizeof p, "%s/figures/position.png", g_hover);
  assert_false(exists(p));
}

// a gnuplot that fails: -1 with what it said
static void test_gnuplot_fails(void** state) {
  (void)state;
  char bin[700], fake[800], err[1024] = "";
  snprintf(bin, sizeof bin, "%s/fake_bin", g_root);
  assert_int_equal(mkdir(bin, 0777), 0);
  snprintf(fake, sizeof fake, "%s/gnuplot", bin);
  write_text(fake, "#!/bin/sh\necho 'line 3: fake gnuplot error' >&2\nexit 1\n");
  assert_int_equal(chmod(fake, 0755), 0);
  setenv("PATH", bin, 1);
  int rc = qwp_plot_run(g_hover, err, sizeof err);
  setenv("PATH", g_path0, 1);
  assert_int_equal(rc, -1);
  assert_non_null(strstr(err, "fake gnuplot error"));
}

static void test_bad_run_folders(void** state) {
  (void)state;
  char dir[700], p[800], q[800], err[1024];
  // no such folder
  snprintf(dir, sizeof dir, "%s/nothing_here", g_root);
  err[0] = '\0';
  assert_int_equal(qwp_plot_run(dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "summary.json"));
  // a column missing
  snprintf(dir, sizeof dir, "%s/bad_cols", g_root);
  assert_int_equal(mkdir(dir, 0777), 0);
  snprintf(p, sizeof p, "%s/summary.json", g_hover);
  snprintf(q, sizeof q, "%s/summary.json", dir);
  copy_file(p, q);
  snprintf(q, sizeof q, "%s/timeseries.csv", dir);
  write_text(q, "t_s,x_m\n0,0\n0.01,0\n");
  err[0] = '\0';
  assert_int_equal(qwp_plot_run(dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "no column y_m"));
  // the header only
  snprintf(p, sizeof p, "%s/timeseries.csv", g_hover);
  char* csv = slurp(p);
  assert_non_null(csv);
  *(strchr(csv, '\n') + 1) = '\0';
  write_text(q, csv);
  free(csv);
  err[0] = '\0';
  assert_int_equal(qwp_plot_run(dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "nothing to plot"));
}

static void test_plot_study(void** state) {
  (void)state;
  char err[1024] = "";
  int rc = qwp_plot_study(g_study, err, sizeof err);
  if (rc != 0) fail_msg("qwp_plot_study: %d %s", rc, err);
  for (int s = 0; s < 2; s++)
    for (int c = 0; c < 4; c++) {
      char dir[800];
      snprintf(dir, sizeof dir, "%s/%s/%s", g_study, k_scn[s], k_case[c]);
      expect_run_figures_c(dir, c == 3);  // case none: the wind has no effect, flat curves
    }
  for (size_t i = 0; i < sizeof k_study / sizeof k_study[0]; i++)
    expect_figure(g_study, k_study[i].name, k_study[i].w, k_study[i].h);
  // the overlays draw all four cases
  char gp[800];
  snprintf(gp, sizeof gp, "%s/figures/hover_attitude.gp", g_study);
  char* s = slurp(gp);
  assert_non_null(s);
  for (int c = 0; c < 4; c++) {
    char want[64];
    snprintf(want, sizeof want, "../hover/%s/timeseries.csv", k_case[c]);
    if (!strstr(s, want)) fail_msg("%s does not read %s", gp, want);
  }
  free(s);
}

// ---------------------------------------------------------------- report

// every href/src (html) and ](...) (md) is relative and names a file that
// exists, or an id of the page; returns the number of links
static int check_links(const char* base, const char* text, int md) {
  int n = 0;
  const char* pats[2] = {md ? "](" : "href=\"", md ? NULL : "src=\""};
  for (int k = 0; k < 2 && pats[k]; k++) {
    for (const char* p = strstr(text, pats[k]); p; p = strstr(p + 1, pats[k])) {
      p += strlen(pats[k]);
      const char* e = strchr(p, md ? ')' : '"');
      assert_non_null(e);
      char link[1024];
      snprintf(link, sizeof link, "%.*s", (int)(e - p), p);
      n++;
      if (strstr(link, "://") || link[0] == '/' || strncmp(link, "data:", 5) == 0)
        fail_msg("not a relative link: %s", link);
      if (link[0] == '#') {
        char id[1100];
        snprintf(id, sizeof id, "id=\"%s\"", link + 1);
        if (!strstr(text, id)) fail_msg("no %s on the page", id);
        continue;
      }
      char path[2048];
      snprintf(path, sizeof path, "%s/%s", base, link);
      if (!exists(path)) fail_msg("link to a missing file: %s", link);
    }
  }
  return n;
}

static int count(const char* text, const char* what) {
  int n = 0;
  for (const char* p = strstr(text, what); p; p = strstr(p + 1, what)) n++;
  return n;
}

static void test_report_links(void** state) {
  (void)state;
  char err[1024] = "", p[800];
  assert_int_equal(qwp_plot_study(g_study, err, sizeof err), 0);
  // take one figure away: the report must not show it
  snprintf(p, sizeof p, "%s/track/drag/figures/wind.png", g_study);
  assert_int_equal(remove(p), 0);
  int rc = qwp_report_write(g_study, "0.1.0-test", err, sizeof err);
  if (rc != 0) fail_msg("qwp_report_write: %s", err);
  snprintf(p, sizeof p, "%s/report.html", g_study);
  char* html = slurp(p);
  snprintf(p, sizeof p, "%s/report.md", g_study);
  char* md = slurp(p);
  assert_non_null(html);
  assert_non_null(md);
  assert_true(check_links(g_study, html, 0) > 60);
  assert_true(check_links(g_study, md, 1) > 60);
  assert_null(strstr(html, "track/drag/figures/wind.png"));
  assert_null(strstr(md, "track/drag/figures/wind.png"));
  // every other figure is shown: 8 runs x 6 - 1, plus the 4 overlays
  assert_int_equal(count(html, "<img "), 8 * 6 - 1 + 4);
  assert_int_equal(count(md, "!["), 8 * 6 - 1 + 4);
  assert_non_null(strstr(html, "src=\"track/drag/figures/rotors.png\""));
  assert_non_null(strstr(html, "src=\"figures/hover_attitude.png\""));
  // static: no scripts, nothing fetched
  assert_null(strstr(html, "<script"));
  assert_null(strstr(html, "http"));
  free(html);
  free(md);
}

// a number from summary.json by object and member ("position_std_m", "x")
static double summary_num(const char* js, const char* key, const char* sub) {
  char pat[96];
  snprintf(pat, sizeof pat, "\"%s\"", key);
  const char* p = strstr(js, pat);
  assert_non_null(p);
  if (sub) {
    snprintf(pat, sizeof pat, "\"%s\":", sub);
    p = strstr(p, pat);
    assert_non_null(p);
  }
  p = strchr(p, ':');
  return strtod(p + 1, NULL);
}

// the raw text of summary.json's key.sub number
static void summary_tok(const char* js, const char* key, const char* sub, char* out, size_t sz) {
  char pat[96];
  snprintf(pat, sizeof pat, "\"%s\"", key);
  const char* p = strstr(js, pat);
  assert_non_null(p);
  snprintf(pat, sizeof pat, "\"%s\":", sub);
  p = strstr(p, pat);
  assert_non_null(p);
  p = strchr(p, ':') + 1;
  while (*p == ' ') p++;
  size_t n = strcspn(p, ",}");
  snprintf(out, sz, "%.*s", (int)n, p);
}

static void expect_close(double table, double summary, const char* what) {
  double tol = 1e-5 * fabs(summary) + 1e-300;
  if (!(fabs(table - summary) <= tol)) fail_msg("%s: table %.9g, summary.json %.9g", what, table, summary);
}

static void test_report_numbers(void** state) {
  (void)state;
  char err[1024] = "", p[800];
  assert_int_equal(qwp_report_write(g_study, "9.8.7", err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/report.html", g_study);
  char* html = slurp(p);
  snprintf(p, sizeof p, "%s/report.md", g_study);
  char* md = slurp(p);
  snprintf(p, sizeof p, "%s/paper_table.csv", g_study);
  char* csv = slurp(p);
  assert_non_null(html);
  assert_non_null(md);
  assert_non_null(csv);
  int rows = 0;
  char* save = NULL;
  strtok_r(csv, "\n", &save);  // the header
  for (char* line = strtok_r(NULL, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    // scenario,case,sx,sy,sz,pitch,roll,max,psx,psy,psz,ppitch
    char f[12][64];
    int n = 0;
    for (char* q = line; n < 12; n++) {
      size_t len = strcspn(q, ",");
      snprintf(f[n], sizeof f[n], "%.*s", (int)len, q);
      q += len;
      if (*q == ',') q++;
    }
    // the html row, cell by cell: ours beside the paper's (as the paper prints them);
    // ours at 4 significant digits, below the report's floor (1e-9: rounding noise) as 0
    char g[12][64];
    for (int k = 0; k < 12; k++) {
      char* end = NULL;
      double x = strtod(f[k], &end);
      if (k >= 2 && k < 8 && end != f[k] && !*end) snprintf(g[k], sizeof g[k], "%.4g", fabs(x) < 1e-9 ? 0.0 : x);
      else snprintf(g[k], sizeof g[k], "%s", f[k]);
    }
    const char* order[12] = {g[0], g[1], g[2], g[8], g[3], g[9], g[4], g[10], g[5], g[11], g[6], g[7]};
    char row[2048];
    int len = snprintf(row, sizeof row, "<tr>");
    for (int k = 0; k < 12; k++) {
      const char* cls = k < 2 ? "" : (k >= 2 && k <= 9 && k % 2 == 1) ? " class=\"num paper\"" : " class=\"num\"";
      len += snprintf(row + len, sizeof row - (size_t)len, "<td%s>%s</td>", cls,
                      order[k][0] ? order[k] : "–");
    }
    snprintf(row + len, sizeof row - (size_t)len, "</tr>");
    if (!strstr(html, row)) fail_msg("report.html has no row %s", row);
    char mrow[2048];
    len = snprintf(mrow, sizeof mrow, "|");
    for (int k = 0; k < 12; k++)
      len += snprintf(mrow + len, sizeof mrow - (size_t)len, " %s |", order[k][0] ? order[k] : "–");
    if (!strstr(md, mrow)) fail_msg("report.md has no row %s", mrow);
    // the table's numbers are summary.json's
    char sp[900];
    snprintf(sp, sizeof sp, "%s/%s/%s/summary.json", g_study, f[0], f[1]);
    char* js = slurp(sp);
    assert_non_null(js);
    expect_close(atof(f[2]), summary_num(js, "position_std_m", "x"), "std x");
    expect_close(atof(f[3]), summary_num(js, "position_std_m", "y"), "std y");
    expect_close(atof(f[4]), summary_num(js, "position_std_m", "z"), "std z");
    expect_close(atof(f[5]), summary_num(js, "attitude_std_deg", "pitch"), "std pitch");
    expect_close(atof(f[6]), summary_num(js, "attitude_std_deg", "roll"), "std roll");
    expect_close(atof(f[7]), summary_num(js, "max_position_error_m", NULL), "max error");
    // and each run's section shows summary.json's own numbers at 4 significant digits
    static const char* const subs[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; k++) {
      char tok[64], cell[96];
      summary_tok(js, "position_std_m", subs[k], tok, sizeof tok);
      double x = atof(tok);
      snprintf(tok, sizeof tok, "%.4g", fabs(x) < 1e-9 ? 0.0 : x);  // 4 digits, the floor
      snprintf(cell, sizeof cell, "<td class=\"num\">%s</td>", tok);
      if (!strstr(html, cell)) fail_msg("report.html lacks %s of %s", cell, sp);
      snprintf(cell, sizeof cell, "| %s |", tok);
      if (!strstr(md, cell)) fail_msg("report.md lacks %s of %s", cell, sp);
    }
    free(js);
    // the paper's figures: hover/both only
    int paper = strcmp(f[0], "hover") == 0 && strcmp(f[1], "both") == 0;
    assert_int_equal(f[8][0] != '\0', paper);
    rows++;
  }
  assert_int_equal(rows, 8);
  // no rounding noise printed as data (case none: 1e-17 and below)
  for (const char* q = html; (q = strstr(q, "<td class=\"num\">")) != NULL; q++) {
    double x = atof(q + strlen("<td class=\"num\">"));
    if (x != 0.0 && fabs(x) < 1e-9) fail_msg("report.html shows noise: %.60s", q);
  }
  // why our Y and Z differ from the paper's, with the ratios and where it is explained
  assert_non_null(strstr(html, "why Y and Z differ"));
  assert_non_null(strstr(md, "### Our figures beside the paper's: why Y and Z differ"));
  assert_non_null(strstr(html, "times smaller"));
  assert_non_null(strstr(html, "docs/model.md"));
  assert_non_null(strstr(html, "<td class=\"num paper\">0.0241</td>"));
  assert_non_null(strstr(html, "<td class=\"num paper\">0.4842</td>"));
  // seed, version, parameters
  assert_non_null(strstr(html, "quadwind <b>9.8.7</b>"));
  assert_non_null(strstr(html, "seed <b>7</b>"));
  assert_non_null(strstr(md, "quadwind **9.8.7**"));
  assert_non_null(strstr(md, "seed **7**"));
  assert_int_equal(count(html, "mass = 1.45;"), 8);  // every run's scenario.cfg
  assert_int_equal(count(md, "mass = 1.45;"), 8);
  free(html);
  free(md);
  free(csv);
}

// without figures the report says how to get them and links none
static void test_report_without_figures(void** state) {
  (void)state;
  char dir[700], err[1024] = "", p[800];
  snprintf(dir, sizeof dir, "%s/study_nofig", g_root);
  assert_int_equal(qwp_sample_study(dir, 11.0, 2, err, sizeof err), 0);
  assert_int_equal(qwp_report_write(dir, "0.1.0", err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/report.html", dir);
  char* html = slurp(p);
  assert_non_null(html);
  assert_int_equal(count(html, "<img "), 0);
  assert_non_null(strstr(html, "apt-get install gnuplot-nox"));
  check_links(dir, html, 0);
  free(html);
}

static void test_report_single_run(void** state) {
  (void)state;
  char err[1024] = "", p[800];
  assert_int_equal(qwp_plot_run(g_hover, err, sizeof err), 0);
  int rc = qwp_report_write(g_hover, "0.1.0", err, sizeof err);
  if (rc != 0) fail_msg("%s", err);
  snprintf(p, sizeof p, "%s/report.html", g_hover);
  char* html = slurp(p);
  assert_non_null(html);
  check_links(g_hover, html, 0);
  assert_int_equal(count(html, "<img "), 6);
  assert_non_null(strstr(html, "mass = 1.45;"));
  free(html);
  // neither a study nor a run
  char dir[700];
  snprintf(dir, sizeof dir, "%s/empty_bin_r", g_root);
  assert_int_equal(mkdir(dir, 0777), 0);
  assert_int_equal(qwp_report_write(dir, "0.1.0", err, sizeof err), -1);
}

// ---------------------------------------------------------------- campaign folders

// a campaign folder as quadwind sweep writes it (docs/campaigns.md): two sweeps,
// one numeric with its unit, one by name; 3 seeds; one diverged run
static void make_campaign(const char* dir) {
  char p[1024];
  assert_int_equal(qwio_mkdir_p(dir, NULL, 0), 0);
  snprintf(p, sizeof p, "%s/campaign.json", dir);
  write_text(p, "{\n  \"campaign\": \"fake\",\n  \"seeds\": 3,\n  \"points\": 4,\n  \"runs\": 12,\n"
                "  \"sweep\": [\n    {\"key\": \"wind.shear.v_ref\", \"column\": \"wind.shear.v_ref [m/s]\", "
                "\"unit\": \"m/s\", \"values\": [2, 5]},\n    {\"key\": \"aero.case\", \"column\": "
                "\"aero.case\", \"unit\": \"\", \"values\": [\"drag\", \"both\"]}\n  ],\n"
                "  \"statistics\": [\"position_std_x_m\", \"attitude_std_pitch_deg\"]\n}\n");
  FILE* r = NULL;
  snprintf(p, sizeof p, "%s/runs.csv", dir);
  r = fopen(p, "w");
  assert_non_null(r);
  fputs("run,point,seed_index,seed,wind.shear.v_ref [m/s],aero.case,diverged,divergence,"
        "divergence_time_s,position_std_x_m,attitude_std_pitch_deg\n", r);
  snprintf(p, sizeof p, "%s/aggregate.csv", dir);
  FILE* a = fopen(p, "w");
  assert_non_null(a);
  fputs("point,wind.shear.v_ref [m/s],aero.case,runs,diverged,diverged_share,diverged_share_ci95_lo,"
        "diverged_share_ci95_hi,divergence_time_mean_s,divergence_time_min_s,n,"
        "position_std_x_m_mean,position_std_x_m_std,position_std_x_m_ci95_lo,position_std_x_m_ci95_hi,"
        "attitude_std_pitch_deg_mean,attitude_std_pitch_deg_std,attitude_std_pitch_deg_ci95_lo,"
        "attitude_std_pitch_deg_ci95_hi\n", a);
  static const double vref[4] = {2, 2, 5, 5};
  static const char* const cs[4] = {"drag", "both", "drag", "both"};
  int run = 0;
  for (int pt = 0; pt < 4; pt++) {
    double base = 0.01 * vref[pt] * (pt % 2 ? 2.0 : 1.0);
    for (int k = 0; k < 3; k++, run++) {
      int div = pt == 3 && k == 2;
      fprintf(r, "%d,%d,%d,%d,%g,%s,%d,%s,%s,%.6g,%.6g\n", run, pt, k, 100 + run, vref[pt], cs[pt],
              div, div ? "tilt" : "", div ? "3.5" : "", base * (1.0 + 0.1 * k), 10 * base * (1.0 + 0.05 * k));
    }
    fprintf(a, "%d,%g,%s,3,%d,%g,0,0.5,,,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", pt, vref[pt],
            cs[pt], pt == 3, pt == 3 ? 1.0 / 3 : 0.0, pt == 3 ? 2 : 3, base * 1.1, base * 0.1,
            base * 0.9, base * 1.3, 10 * base * 1.05, base * 0.5, 10 * base * 0.95, 10 * base * 1.15);
  }
  assert_int_equal(fclose(r), 0);
  assert_int_equal(fclose(a), 0);
}

static void test_plot_campaign(void** state) {
  (void)state;
  char dir[700], err[1024] = "", p[1024];
  snprintf(dir, sizeof dir, "%s/campaign", g_root);
  make_campaign(dir);
  if (qwp_plot_dir(dir, err, sizeof err) != 0) fail_msg("plot campaign: %s", err);
  // each statistic (and the diverged share) against each swept parameter, and the histograms
  expect_figure(dir, "campaign_vs_wind_shear_v_ref", 1200, 310);
  expect_figure(dir, "campaign_vs_aero_case", 1200, 310);
  expect_figure(dir, "campaign_histograms", 1200, 310);
  // the data beside the script: means with their interval, by group, in x order
  snprintf(p, sizeof p, "%s/figures/campaign_vs_wind_shear_v_ref.dat", dir);
  char* dat = slurp(p);
  assert_non_null(dat);
  assert_non_null(strstr(dat, "# aero.case = drag\n 2 0 0 0.5 0.022 0.018 0.026 0.21 0.19 0.23\n 5 0 0 0.5"));
  assert_non_null(strstr(dat, "# aero.case = both\n"));
  free(dat);
  snprintf(p, sizeof p, "%s/figures/campaign_vs_aero_case.gp", dir);
  char* gp = slurp(p);
  assert_non_null(gp);
  assert_non_null(strstr(gp, "set xtics ('drag' 0, 'both' 1)"));  // by name
  assert_non_null(strstr(gp, "with yerrorlines"));
  free(gp);
  // the histogram leaves the diverged run out: point 3 has 2 runs
  snprintf(p, sizeof p, "%s/figures/campaign_histograms.dat", dir);
  dat = slurp(p);
  assert_non_null(dat);
  const char* p3 = strstr(dat, "# point 3:");
  assert_non_null(p3);
  long total = 0;
  for (const char* q = strchr(p3, '\n') + 1; *q && *q != '\n'; q = strchr(q, '\n') + 1) {
    double c1, x1;
    if (sscanf(q, " %lf %lf", &x1, &c1) == 2) total += (long)c1;
  }
  assert_int_equal(total, 2);
  free(dat);
  // the campaign page shows them
  if (qwp_report_write(dir, "9.8.7", err, sizeof err) != 0) fail_msg("report: %s", err);
  snprintf(p, sizeof p, "%s/report.html", dir);
  char* html = slurp(p);
  assert_non_null(html);
  assert_non_null(strstr(html, "<img src=\"figures/campaign_vs_wind_shear_v_ref.png\""));
  assert_non_null(strstr(html, "<img src=\"figures/campaign_vs_aero_case.png\""));
  assert_non_null(strstr(html, "<img src=\"figures/campaign_histograms.png\""));
  free(html);
  // without gnuplot: the scripts and data, and the message
  setenv("PATH", "/nonexistent", 1);
  snprintf(dir, sizeof dir, "%s/campaign_nognuplot", g_root);
  make_campaign(dir);
  int rc = qwp_plot_dir(dir, err, sizeof err);
  setenv("PATH", g_path0, 1);
  assert_int_equal(rc, QWP_PLOT_NO_GNUPLOT);
  assert_non_null(strstr(err, "gnuplot not found"));
  snprintf(p, sizeof p, "%s/figures/campaign_histograms.gp", dir);
  assert_true(exists(p));
}

// case none: the deviations are rounding noise; the panels keep a minimum span
static void test_none_min_span(void** state) {
  (void)state;
  char dir[700], err[1024] = "", p[1024];
  snprintf(dir, sizeof dir, "%s/none_run", g_root);
  assert_int_equal(qwp_sample_run(dir, "hover", "none", DUR, 1, err, sizeof err), 0);
  if (qwp_plot_run(dir, err, sizeof err) != 0) fail_msg("plot: %s", err);
  expect_run_figures_c(dir, 0);
  snprintf(p, sizeof p, "%s/figures/position.gp", dir);
  char* gp = slurp(p);
  assert_non_null(gp);
  assert_non_null(strstr(gp, "min_span = 0.002"));
  assert_non_null(strstr(gp, "set yrange [(ylo + yhi - min_span) / 2 : (ylo + yhi + min_span) / 2]"));
  free(gp);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plot_hover_run),
      cmocka_unit_test(test_plot_track_run),
      cmocka_unit_test(test_scripts_stand_alone),
      cmocka_unit_test(test_onset_from_summary),
      cmocka_unit_test(test_no_gnuplot),
      cmocka_unit_test(test_gnuplot_fails),
      cmocka_unit_test(test_bad_run_folders),
      cmocka_unit_test(test_plot_study),
      cmocka_unit_test(test_report_links),
      cmocka_unit_test(test_report_numbers),
      cmocka_unit_test(test_report_without_figures),
      cmocka_unit_test(test_report_single_run),
      cmocka_unit_test(test_plot_campaign),
      cmocka_unit_test(test_none_min_span),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
