// Figures of a run folder and of the paper study: generated gnuplot scripts,
// one gnuplot process per folder (docs/figures.md).
#include "quadwind/plot.h"
#include "plot_internal.h"
#include "qwio_util.h"
#include "quadwind/viewer.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define QWP_PATH QWIO_PATH
#define QWP_MAX_POINTS 2000  // most samples drawn per curve (every step-th row): 2-3 per pixel
#define QWP_MAX_JOBS 16

const char* const qwp_study_scenarios[2] = {"hover", "track"};
const char* const qwp_study_cases[4] = {"none", "flapping", "drag", "both"};

static const qwp_figure k_run_figures[] = {
    {"position", 1000, 900, "Position x, y, z against time with the command"},
    {"attitude", 1000, 900, "Attitude roll, pitch, yaw against time with the command"},
    {"wind", 1000, 1100, "Wind per axis (shear, gust, turbulence, total) and the airspeed"},
    {"rotors", 1000, 500, "Rotor speeds"},
    {"error", 1000, 700, "Position error (position - command) per axis and its magnitude"},
    {"path", 800, 800, "Plan view of the flown path against the command"},
};
#define QWP_N_RUN_FIGS ((int)(sizeof k_run_figures / sizeof k_run_figures[0]))

static const qwp_figure k_study_figures[] = {
    {"hover_position", 1000, 900, "Hover: position deviation, the four aero cases"},
    {"hover_attitude", 1000, 900, "Hover: attitude, the four aero cases"},
    {"track_position", 1000, 900, "Tracking: tracking error, the four aero cases"},
    {"track_attitude", 1000, 900, "Tracking: attitude, the four aero cases"},
};
#define QWP_N_STUDY_FIGS ((int)(sizeof k_study_figures / sizeof k_study_figures[0]))

const qwp_figure* qwp_plot_run_figures(int* count) {
  if (count) *count = QWP_N_RUN_FIGS;
  return k_run_figures;
}

const qwp_figure* qwp_plot_study_figures(int* count) {
  if (count) *count = QWP_N_STUDY_FIGS;
  return k_study_figures;
}

// most rotor speed columns (QW_ROTOR_MAX of quadwind/types.h)
#define QWP_ROTOR_MAX 8
// rotor speeds every run figure has (the rotors figure draws at least four)
#define QWP_ROTORS_NEEDED 4

// the timeseries.csv columns the scripts use, by io's ids (docs/output.md)
static const int k_cols[] = {
    QWIO_COL_T, QWIO_COL_X, QWIO_COL_Y, QWIO_COL_Z, QWIO_COL_ROLL, QWIO_COL_PITCH,
    QWIO_COL_YAW, QWIO_COL_X_CMD, QWIO_COL_Y_CMD, QWIO_COL_Z_CMD, QWIO_COL_ROLL_CMD,
    QWIO_COL_PITCH_CMD, QWIO_COL_YAW_CMD, QWIO_COL_SHEAR_X, QWIO_COL_SHEAR_Y, QWIO_COL_SHEAR_Z,
    QWIO_COL_GUST_X, QWIO_COL_GUST_Y, QWIO_COL_GUST_Z, QWIO_COL_TURB_X, QWIO_COL_TURB_Y,
    QWIO_COL_TURB_Z, QWIO_COL_WIND_X, QWIO_COL_WIND_Y, QWIO_COL_WIND_Z, QWIO_COL_AIRSPEED_X,
    QWIO_COL_AIRSPEED_Y, QWIO_COL_AIRSPEED_Z};
#define QWP_NCOLS ((int)(sizeof k_cols / sizeof k_cols[0]))

// what the scripts need to know about one run folder
typedef struct qwp_run_info {
  char scenario[32], acase[32], seed[32], version[32];
  int hover;              // hover: deviation from the set point
  double onset;           // wind onset, s
  double w0, w1;          // statistics window, s
  int have_window;
  int diverged;
  double div_t;
  char div_reason[160];
  int n_rotor;            // rotor speed columns omega1_radps .. omegaN_radps
  int rotor_col[QWP_ROTOR_MAX];  // their column numbers
  long rows;              // data rows
  double dt_log;          // time between rows, s
  int step;               // draw every step-th row
  int col[QWP_NCOLS];     // 1-based column numbers
} qwp_run_info;

// ---------------------------------------------------------------- small helpers

// figdir, made if missing; "cannot create P: reason" on failure
static int make_dir(const char* path, char* err, size_t err_sz) {
  if (qwio_mkdir_p(path, NULL, 0) == 0) return 0;
  qwio_set_err(err, err_sz, "cannot create %s: %s", path, strerror(errno));
  return -1;
}

// full path of the gnuplot executable on the PATH into out; 0 if found
static int find_gnuplot(char* out, size_t out_sz) {
  const char* path = getenv("PATH");
  if (!path) path = "/usr/local/bin:/usr/bin:/bin";
  while (*path) {
    const char* end = strchr(path, ':');
    size_t len = end ? (size_t)(end - path) : strlen(path);
    if (len > 0) {
      int n = snprintf(out, out_sz, "%.*s/gnuplot", (int)len, path);
      struct stat st;
      if (n > 0 && (size_t)n < out_sz && stat(out, &st) == 0 && S_ISREG(st.st_mode) &&
          access(out, X_OK) == 0)
        return 0;
    }
    if (!end) break;
    path = end + 1;
  }
  if (out_sz) out[0] = '\0';
  return -1;
}

// ---------------------------------------------------------------- the run folder

static int col_index(const char* name) {
  for (int i = 0; i < QWP_NCOLS; i++)
    if (strcmp(qwio_series_col_name(k_cols[i]), name) == 0) return i;
  return -1;
}

// the header of timeseries.csv: the columns the scripts use, 1-based, and the rotors'
static int header_columns(const qwio_csv_row* h, const char* path, qwp_run_info* ri, char* err,
                          size_t err_sz) {
  for (int c = 0; c < h->n; c++) {
    int k = col_index(h->f[c]), r = 0;
    if (k >= 0 && ri->col[k] == 0) ri->col[k] = c + 1;
    if (sscanf(h->f[c], QWIO_SERIES_ROTOR_FMT, &r) == 1 && r >= 1 && r <= QWP_ROTOR_MAX) {
      ri->rotor_col[r - 1] = c + 1;
      if (r > ri->n_rotor) ri->n_rotor = r;
    }
  }
  for (int i = 0; i < QWP_NCOLS + QWP_ROTORS_NEEDED; i++) {
    if (i < QWP_NCOLS ? ri->col[i] : ri->rotor_col[i - QWP_NCOLS]) continue;
    char rotor[32];
    snprintf(rotor, sizeof rotor, QWIO_SERIES_ROTOR_FMT, i - QWP_NCOLS + 1);
    qwio_set_err(err, err_sz, "%s has no column %s (docs/output.md)", path,
                 i < QWP_NCOLS ? qwio_series_col_name(k_cols[i]) : rotor);
    return -1;
  }
  return 0;
}

// header columns, row count and the log interval of timeseries.csv
static int read_csv_shape(const char* path, qwp_run_info* ri, char* err, size_t err_sz) {
  qwio_csv_reader r;
  if (qwio_csv_open(&r, path, err, err_sz)) return -1;
  int got = qwio_csv_next(&r, err, err_sz), rc = got > 0 ? 0 : -1;
  if (got == 0) qwio_set_err(err, err_sz, "%s is empty", path);
  if (rc == 0) rc = header_columns(&r.row, path, ri, err, err_sz);
  // the first two times give the log interval; then count the rows
  double t[2] = {0.0, 0.0};
  long rows = 0;
  while (rc == 0 && (got = qwio_csv_next(&r, err, err_sz)) > 0) {
    if (rows < 2 && (qwio_csv_number(r.row.f[0], &t[rows]) || !isfinite(t[rows]))) {
      qwio_set_err(err, err_sz, "%s:%ld: the row does not start with a time", path, r.row.line);
      rc = -1;
    }
    rows++;
  }
  if (got < 0) rc = -1;
  qwio_csv_close(&r);
  if (rc == 0 && rows < 2) {
    qwio_set_err(err, err_sz, "%s has %ld data rows: nothing to plot (scenario.log_rate 0?)", path, rows);
    rc = -1;
  }
  if (rc == 0) {
    ri->rows = rows;
    ri->dt_log = t[1] - t[0] > 0.0 ? t[1] - t[0] : 0.01;
    ri->step = rows > QWP_MAX_POINTS ? (int)((rows + QWP_MAX_POINTS - 1) / QWP_MAX_POINTS) : 1;
  }
  return rc;
}

static void copy_clean(char* dst, size_t sz, const char* src) {
  size_t n = 0;
  for (; *src && n + 1 < sz; src++)
    dst[n++] = (*src == '\n' || *src == '\r' || *src == '\t') ? ' ' : *src;
  dst[n] = '\0';
}

// a string of summary.json, cleaned of line breaks, or dflt
static void summary_text(const json_t* js, const char* key, const char* dflt, char* out,
                         size_t sz) {
  char tmp[160];
  if (qwio_json_text(js, key, tmp, sizeof tmp) != 0) snprintf(tmp, sizeof tmp, "%s", dflt);
  copy_clean(out, sz, tmp);
}

// what the scripts take from summary.json
static void summary_facts(const json_t* js, qwp_run_info* ri) {
  char tmp[160];
  qwio_json_string(js, "scenario", tmp, sizeof tmp);
  copy_clean(ri->scenario, sizeof ri->scenario, tmp);
  ri->hover = strcmp(tmp, "hover") == 0;
  summary_text(js, "case", "?", ri->acase, sizeof ri->acase);
  summary_text(js, "seed", "?", ri->seed, sizeof ri->seed);
  summary_text(js, "quadwind_version", "?", ri->version, sizeof ri->version);
  if (qwio_json_number(js, "wind_onset_s", &ri->onset) != 0) ri->onset = 10.0;
  const json_t* w = qwio_json_at(js, "window_s");  // [t0, t1]
  if (json_is_number(json_array_get(w, 0)) && json_is_number(json_array_get(w, 1))) {
    ri->w0 = json_number_value(json_array_get(w, 0));
    ri->w1 = json_number_value(json_array_get(w, 1));
    ri->have_window = ri->w1 > ri->w0;
  }
  ri->diverged = json_is_true(qwio_json_at(js, "diverged"));
  if (ri->diverged) {
    if (qwio_json_number(js, "divergence.time_s", &ri->div_t) != 0) ri->div_t = NAN;
    summary_text(js, "divergence.reason", "", ri->div_reason, sizeof ri->div_reason);
  }
}

// summary.json and the timeseries.csv shape of run folder dir
static int load_run(const char* dir, qwp_run_info* ri, char* err, size_t err_sz) {
  memset(ri, 0, sizeof *ri);
  char path[QWP_PATH];
  if (qwio_join(path, sizeof path, dir, "summary.json") != 0) {
    qwio_set_err(err, err_sz, "path too long: %s", dir);
    return -1;
  }
  json_t* js = qwio_json_load(path, err, err_sz);
  if (!js) return -1;
  if (!json_is_string(qwio_json_at(js, "scenario"))) {
    qwio_set_err(err, err_sz, "%s: no \"scenario\" (not a quadwind summary?)", path);
    json_decref(js);
    return -1;
  }
  summary_facts(js, ri);
  json_decref(js);
  if (qwio_join(path, sizeof path, dir, "timeseries.csv") != 0) {
    qwio_set_err(err, err_sz, "path too long: %s", dir);
    return -1;
  }
  return read_csv_shape(path, ri, err, err_sz);
}

// ---------------------------------------------------------------- script text

// a gnuplot single-quoted string ('' is a quote); a newline becomes "\n"
static void gp_str(FILE* f, const char* s) {
  fputc('\'', f);
  for (; *s; s++) {
    if (*s == '\n') {
      fputs("' . \"\\n\" . '", f);
      continue;
    }
    if (*s == '\'') fputc('\'', f);
    fputc(*s, f);
  }
  fputc('\'', f);
}

static FILE* gp_open(const char* figdir, const char* name, char* path, size_t path_sz, char* err,
                     size_t err_sz) {
  char file[64];
  snprintf(file, sizeof file, "%s.gp", name);
  if (qwio_join(path, path_sz, figdir, file) != 0) {
    qwio_set_err(err, err_sz, "path too long: %s", figdir);
    return NULL;
  }
  FILE* f = fopen(path, "w");
  if (!f) qwio_set_err(err, err_sz, "cannot write %s: %s", path, strerror(errno));
  return f;
}

static int gp_close(FILE* f, const char* path, char* err, size_t err_sz) {
  int bad = ferror(f) != 0;
  if (fclose(f) != 0) bad = 1;
  if (bad) qwio_set_err(err, err_sz, "write error on %s", path);
  return bad ? -1 : 0;
}

static const qwp_figure* fig_named(const qwp_figure* figs, int n, const char* name) {
  for (int i = 0; i < n; i++)
    if (strcmp(figs[i].name, name) == 0) return &figs[i];
  return NULL;
}

// screen fractions of the plot area: fixed pixel margins, so panels line up
// and the legends sit in the right margin, off the data
typedef struct gp_box {
  double l, r, b, t, gap, key_x;
} gp_box;

static gp_box gp_box_of(const qwp_figure* fig) {
  gp_box b;
  b.l = 108.0 / fig->width;  // tic labels like -0.0007 and the y label
  b.r = 1.0 - 225.0 / fig->width;
  b.b = 62.0 / fig->height;
  b.t = 1.0 - 56.0 / fig->height;  // room for a two-line title
  b.gap = 34.0 / fig->height;
  b.key_x = b.r + 14.0 / fig->width;
  return b;
}

// one settings line, its comment aligned
static void gp_setting(FILE* f, const char* comment, const char* fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fprintf(f, "%-32s # %s\n", buf, comment);
}

// the top of every script: what it is, the settings to restyle, the terminal,
// the columns, the wind onset line and the statistics window
static void gp_preamble(FILE* f, const qwp_figure* fig, const qwp_run_info* ri,
                        const char* source, const char* title) {
  gp_box b = gp_box_of(fig);
  fprintf(f, "# quadwind figure %s.png: %s\n", fig->name, fig->caption);
  fprintf(f, "# data: %s (columns: docs/output.md); settings from summary.json\n", source);
  fprintf(f, "# regenerate: run `gnuplot %s.gp` in this folder; `quadwind plot DIR`\n"
             "#   rewrites this script. Restyle: edit the settings below (docs/figures.md).\n",
          fig->name);
  fprintf(f, "reset\n");
  fprintf(f, "# ---- settings\n");
  gp_setting(f, "pixels", "width = %d; height = %d", fig->width, fig->height);
  gp_setting(f, "font, size", "fnt = 'Sans,11'");
  gp_setting(f, "data line width", "lw_data = 1.2");
  char what[96];
  snprintf(what, sizeof what, "draw every step-th sample (1: all %ld rows)", ri->rows);
  gp_setting(f, what, "step = %d", ri->step);
  gp_setting(f, "wind onset, s (summary.json wind_onset_s)", "onset = %.9g", ri->onset);
  if (ri->have_window)
    gp_setting(f, "statistics window, s (summary.json window_s)", "w0 = %.9g; w1 = %.9g", ri->w0,
               ri->w1);
  gp_setting(f, "plot area and legend, screen fractions",
             "m_l = %.4f; m_r = %.4f; m_b = %.4f; m_t = %.4f; m_gap = %.4f; key_x = %.4f", b.l,
             b.r, b.b, b.t, b.gap, b.key_x);
  fprintf(f, "c_x = '#0072B2'; c_y = '#D55E00'; c_z = '#009E73'; c_n = '#000000'\n");
  fprintf(f, "c_cmd = '#000000'; c_cmd_att = '#999999'\n");
  fprintf(f, "c_shear = '#0072B2'; c_gust = '#E69F00'; c_turb = '#009E73'; c_total = '#000000'\n");
  fprintf(f, "c_rotor1 = '#0072B2'; c_rotor2 = '#D55E00'; c_rotor3 = '#009E73'; c_rotor4 = '#CC79A7'\n");
  fprintf(f, "c_rotor5 = '#E69F00'; c_rotor6 = '#56B4E9'; c_rotor7 = '#000000'; c_rotor8 = '#F0E442'\n");
  fprintf(f, "c_none = '#888888'; c_flapping = '#0072B2'; c_drag = '#009E73'; c_both = '#D55E00'\n");
  fprintf(f, "c_onset = '#777777'; c_window = '#f0f0f0'; c_grid = '#dddddd'\n");
  fprintf(f, "ttl = ");
  gp_str(f, title);
  fprintf(f, "\n# ---- output\n");
  fprintf(f, "set encoding utf8\n");
  fprintf(f, "set terminal pngcairo size width,height font fnt noenhanced\n");
  fprintf(f, "set output '%s.png'\n", fig->name);
  fprintf(f, "set datafile separator comma columnheaders\n");
  fprintf(f, "# columns of timeseries.csv, numbered from its header\n");
  for (int i = 0; i < QWP_NCOLS; i++)
    fprintf(f, "%s = %d%s", qwio_series_col_name(k_cols[i]), ri->col[i],
            (i % 6 == 5 || i + 1 == QWP_NCOLS) ? "\n" : "; ");
  for (int i = 0; i < ri->n_rotor; i++) {
    fprintf(f, QWIO_SERIES_ROTOR_FMT, i + 1);
    fprintf(f, " = %d%s", ri->rotor_col[i], i + 1 == ri->n_rotor || i % 6 == 5 ? "\n" : "; ");
  }
  fprintf(f, "# ---- the figure\n");
  fprintf(f, "set grid lc rgb c_grid\n");
  fprintf(f, "set key at screen key_x, graph 1 left top Left reverse samplen 2 spacing 1.1\n");
  fprintf(f, "set autoscale xfix\n");
  if (ri->have_window)
    fprintf(f, "set object 1 rect from w0, graph 0 to w1, graph 1 behind fc rgb c_window "
               "fs solid noborder\n");
  fprintf(f, "set arrow 1 from onset, graph 0 to onset, graph 1 nohead lc rgb c_onset dt 2 lw 1.5\n");
}

// legend entries for the onset line and the window (top panel)
static void gp_marks(FILE* f, const qwp_run_info* ri) {
  fprintf(f, ", \\\n     keyentry with lines lc rgb c_onset dt 2 lw 1.5 "
             "title sprintf('wind onset %%g s', onset)");
  if (ri->have_window)
    fprintf(f, ", \\\n     keyentry with boxes fc rgb c_window fs solid border lc rgb '#bbbbbb' "
               "title 'statistics window'");
}

static void gp_multiplot(FILE* f, int rows) {
  fprintf(f, "set multiplot layout %d,1 title ttl margins m_l, m_r, m_b, m_t spacing 0, m_gap\n",
          rows);
}

static void gp_single(FILE* f) {
  fprintf(f, "set title ttl\n");
  fprintf(f, "set lmargin at screen m_l; set rmargin at screen m_r\n");
  fprintf(f, "set bmargin at screen m_b; set tmargin at screen m_t\n");
}

static void gp_xaxis(FILE* f, int bottom) {
  fprintf(f, "%s", bottom ? "set format x '%g'; set xlabel 'time [s]'\n"
                          : "set format x ''; unset xlabel\n");
}

// copy columns of data (every step-th row) into a datablock: gnuplot then
// splits the wide CSV once, not once per curve
static void gp_table(FILE* f, const char* block, const char* comment, const char* src,
                     const char* cols) {
  fprintf(f, "# %s: %s\n", block, comment);
  fprintf(f, "set table %s separator comma\n", block);
  fprintf(f, "plot %s using %s every step with table\n", src, cols);
  fprintf(f, "unset table\n");
}

// $qw_pos, shared by position, error and path (made once per gnuplot process)
static void gp_pos_table(FILE* f) {
  fprintf(f, "# $qw_pos: 1 t, 2-4 x y z, 5-7 command x y z, 8-10 position - command,\n"
             "#   11 |position - command|; made once per gnuplot process\n");
  fprintf(f, "if (!exists('qw_pos_key') || qw_pos_key ne sprintf('%%s %%d', data, step)) {\n");
  fprintf(f, "  set table $qw_pos separator comma\n");
  fprintf(f, "  plot data using t_s:x_m:y_m:z_m:x_cmd_m:y_cmd_m:z_cmd_m:"
             "(ex = column(x_m) - column(x_cmd_m)):(ey = column(y_m) - column(y_cmd_m)):"
             "(ez = column(z_m) - column(z_cmd_m)):(sqrt(ex*ex + ey*ey + ez*ez)) "
             "every step with table\n");
  fprintf(f, "  unset table\n");
  fprintf(f, "  qw_pos_key = sprintf('%%s %%d', data, step)\n");
  fprintf(f, "}\n");
}

static void gp_tables_done(FILE* f) {
  fprintf(f, "set datafile nocolumnheaders  # the tables have no header\n");
}

// the smallest y span of this figure's panels, in the unit of their axis: a
// panel whose data span less (case none's y and z: rounding noise of 1e-17)
// is drawn over this span around its data instead of scaled up to the noise
static void gp_min_span(FILE* f, double span, const char* unit) {
  fprintf(f, "min_span = %g  # setting: smallest y span of a panel, %s (docs/figures.md)\n", span,
          unit);
}

// before a panel of block's columns cols[0..n-1]: autoscale y, or min_span
// around the data when it spans less
static void gp_yspan(FILE* f, const char* block, const int* cols, int n) {
  fprintf(f, "set autoscale y; ylo = 1e300; yhi = -1e300\n");
  for (int i = 0; i < n; i++)
    fprintf(f, "stats %s using %d nooutput prefix 'S'; "
               "if (S_records > 0) { ylo = S_min < ylo ? S_min : ylo; yhi = S_max > yhi ? S_max : yhi }\n",
            block, cols[i]);
  fprintf(f, "if (yhi >= ylo && yhi - ylo < min_span) "
             "{ set yrange [(ylo + yhi - min_span) / 2 : (ylo + yhi + min_span) / 2] }\n");
}

static void gp_title(char* out, size_t sz, const qwp_run_info* ri, const char* what) {
  int n = snprintf(out, sz, "quadwind %s, %s / %s, seed %s: %s", ri->version, ri->scenario,
                   ri->acase, ri->seed, what);
  if (ri->diverged && n > 0 && (size_t)n < sz)
    snprintf(out + n, sz - (size_t)n, "\ndiverged at %.4g s: %s", ri->div_t, ri->div_reason);
}

static const char* const k_ax[3] = {"x", "y", "z"};
static const char* const k_dir[3] = {"north", "east", "down"};
static const char* const k_ang[3] = {"roll", "pitch", "yaw"};
static const char* const k_sym[3] = {"γ", "θ", "ψ"};

static void fig_position(FILE* f, const qwp_run_info* ri) {
  gp_pos_table(f);
  gp_tables_done(f);
  gp_min_span(f, 0.002, "m");
  gp_multiplot(f, 3);
  for (int i = 0; i < 3; i++) {
    gp_xaxis(f, i == 2);
    int cols[2] = {ri->hover ? i + 8 : i + 2, i + 5};
    gp_yspan(f, "$qw_pos", cols, ri->hover ? 1 : 2);
    if (ri->hover) {
      fprintf(f, "set ylabel '%s − %s_c [m] (%s)'\n", k_ax[i], k_ax[i], k_dir[i]);
      fprintf(f, "plot $qw_pos using 1:%d with lines lc rgb c_%s lw lw_data "
                 "title '%s − %s_c', \\\n"
                 "     0 with lines lc rgb c_cmd dt 3 title 'set point'",
              i + 8, k_ax[i], k_ax[i], k_ax[i]);
    } else {
      fprintf(f, "set ylabel '%s [m] (%s)'\n", k_ax[i], k_dir[i]);
      fprintf(f, "plot $qw_pos using 1:%d with lines lc rgb c_%s lw lw_data title '%s', \\\n"
                 "     $qw_pos using 1:%d with lines lc rgb c_cmd dt 2 lw 1.2 title '%s_c command'",
              i + 2, k_ax[i], k_ax[i], i + 5, k_ax[i]);
    }
    if (i == 0) gp_marks(f, ri);
    fprintf(f, "\n");
  }
  fprintf(f, "unset multiplot\n");
}

static void fig_attitude(FILE* f, const qwp_run_info* ri) {
  static const char* const col[3] = {"c_x", "c_y", "c_z"};
  gp_table(f, "$qw_att", "1 t, 2-4 roll pitch yaw, 5-7 their commands", "data",
           "t_s:roll_deg:pitch_deg:yaw_deg:roll_cmd_deg:pitch_cmd_deg:yaw_cmd_deg");
  gp_tables_done(f);
  gp_min_span(f, 0.02, "deg");
  gp_multiplot(f, 3);
  for (int i = 0; i < 3; i++) {
    gp_xaxis(f, i == 2);
    int cols[2] = {i + 2, i + 5};
    gp_yspan(f, "$qw_att", cols, 2);
    fprintf(f, "set ylabel '%s %s [°]'\n", k_ang[i], k_sym[i]);
    fprintf(f, "plot $qw_att using 1:%d with lines lc rgb c_cmd_att lw 1 title '%s command', \\\n"
               "     $qw_att using 1:%d with lines lc rgb %s lw lw_data title '%s'",
            i + 5, k_ang[i], i + 2, col[i], k_ang[i]);
    if (i == 0) gp_marks(f, ri);
    fprintf(f, "\n");
  }
  fprintf(f, "unset multiplot\n");
}

static void fig_wind(FILE* f, const qwp_run_info* ri) {
  // (a using spec takes at most 14 columns)
  gp_table(f, "$qw_wind", "1 t, 2-4 shear x y z, 5-7 gust, 8-10 turbulence, 11-13 total", "data",
           "t_s:shear_x_mps:shear_y_mps:shear_z_mps:gust_x_mps:gust_y_mps:gust_z_mps:"
           "turb_x_mps:turb_y_mps:turb_z_mps:wind_x_mps:wind_y_mps:wind_z_mps");
  gp_table(f, "$qw_air", "1 t, 2-4 airspeed x y z", "data",
           "t_s:airspeed_x_mps:airspeed_y_mps:airspeed_z_mps");
  gp_tables_done(f);
  gp_min_span(f, 0.1, "m/s");
  gp_multiplot(f, 4);
  gp_xaxis(f, 0);
  for (int i = 0; i < 3; i++) {
    int cols[4] = {i + 11, i + 2, i + 5, i + 8};
    gp_yspan(f, "$qw_wind", cols, 4);
    fprintf(f, "set ylabel 'wind %s (%s) [m/s]'\n", k_ax[i], k_dir[i]);
    fprintf(f, "%s", i == 0 ? "set key\n" : "unset key  # as in the top panel\n");
    // the total first and wider, so a component equal to it stays visible on top
    fprintf(f, "plot $qw_wind using 1:%d with lines lc rgb c_total lw 2.5 title 'total', \\\n"
               "     $qw_wind using 1:%d with lines lc rgb c_shear lw lw_data title 'shear', \\\n"
               "     $qw_wind using 1:%d with lines lc rgb c_gust lw lw_data title 'gust', \\\n"
               "     $qw_wind using 1:%d with lines lc rgb c_turb lw 1 title 'turbulence'",
            i + 11, i + 2, i + 5, i + 8);
    if (i == 0) gp_marks(f, ri);
    fprintf(f, "\n");
  }
  gp_xaxis(f, 1);
  static const int air[3] = {2, 3, 4};
  gp_yspan(f, "$qw_air", air, 3);
  fprintf(f, "set key\nset ylabel 'airspeed V_k [m/s]'\n");
  fprintf(f, "plot $qw_air using 1:2 with lines lc rgb c_x lw lw_data title 'airspeed x', \\\n"
             "     $qw_air using 1:3 with lines lc rgb c_y lw lw_data title 'airspeed y', \\\n"
             "     $qw_air using 1:4 with lines lc rgb c_z lw lw_data title 'airspeed z'\n");
  fprintf(f, "unset multiplot\n");
}

static void fig_rotors(FILE* f, const qwp_run_info* ri) {
  int n = ri->n_rotor >= 4 ? ri->n_rotor : 4;
  char cols[32 + 16 * QWP_ROTOR_MAX], what[48];
  int k = snprintf(cols, sizeof cols, "t_s");
  for (int i = 1; i <= n; i++) {
    char r[32];
    snprintf(r, sizeof r, QWIO_SERIES_ROTOR_FMT, i);
    k += snprintf(cols + k, sizeof cols - (size_t)k, ":%s", r);
  }
  snprintf(what, sizeof what, "1 t, 2-%d rotor speeds 1-%d", n + 1, n);
  gp_table(f, "$qw_rot", what, "data", cols);
  gp_tables_done(f);
  gp_min_span(f, 1.0, "rad/s");
  int rc[QWP_ROTOR_MAX];
  for (int i = 0; i < n && i < QWP_ROTOR_MAX; i++) rc[i] = i + 2;
  gp_yspan(f, "$qw_rot", rc, n < QWP_ROTOR_MAX ? n : QWP_ROTOR_MAX);
  gp_single(f);
  fprintf(f, "set xlabel 'time [s]'\nset ylabel 'rotor speed ω [rad/s]'\n");
  fprintf(f, "plot ");
  for (int i = 1; i <= n; i++)
    fprintf(f, "%s$qw_rot using 1:%d with lines lc rgb c_rotor%d lw 1 title 'rotor %d'",
            i > 1 ? ", \\\n     " : "", i + 1, i, i);
  gp_marks(f, ri);
  fprintf(f, "\n");
}

static void fig_error(FILE* f, const qwp_run_info* ri) {
  gp_pos_table(f);
  gp_tables_done(f);
  gp_min_span(f, 0.002, "m");
  gp_multiplot(f, 2);
  gp_xaxis(f, 0);
  static const int ec[3] = {8, 9, 10}, nc[1] = {11};
  gp_yspan(f, "$qw_pos", ec, 3);
  fprintf(f, "set ylabel 'error [m]'\n");
  fprintf(f, "plot $qw_pos using 1:8 with lines lc rgb c_x lw lw_data title 'x − x_c', \\\n"
             "     $qw_pos using 1:9 with lines lc rgb c_y lw lw_data title 'y − y_c', \\\n"
             "     $qw_pos using 1:10 with lines lc rgb c_z lw lw_data title 'z − z_c'");
  gp_marks(f, ri);
  fprintf(f, "\n");
  gp_xaxis(f, 1);
  gp_yspan(f, "$qw_pos", nc, 1);
  fprintf(f, "set ylabel '|error| [m]'\n");
  fprintf(f, "plot $qw_pos using 1:11 with lines lc rgb c_n lw lw_data "
             "title '|position − command|'\n");
  fprintf(f, "unset multiplot\n");
}

static void fig_path(FILE* f, const qwp_run_info* ri) {
  long onset_row = ri->dt_log > 0.0 ? lround(ri->onset / ri->dt_log) / ri->step : -1;
  gp_pos_table(f);
  gp_tables_done(f);
  fprintf(f, "unset arrow 1; unset object 1\n");
  fprintf(f, "# a square view around the flown path and the command, same scale on both axes\n");
  fprintf(f, "stats $qw_pos using 3:2 nooutput prefix 'P'\n");
  fprintf(f, "stats $qw_pos using 6:5 nooutput prefix 'C'\n");
  fprintf(f, "lo_e = P_min_x < C_min_x ? P_min_x : C_min_x; hi_e = P_max_x > C_max_x ? P_max_x : C_max_x\n");
  fprintf(f, "lo_n = P_min_y < C_min_y ? P_min_y : C_min_y; hi_n = P_max_y > C_max_y ? P_max_y : C_max_y\n");
  fprintf(f, "span = 1.1 * (hi_e - lo_e > hi_n - lo_n ? hi_e - lo_e : hi_n - lo_n)\n");
  fprintf(f, "min_span = 0.01  # setting: smallest span of the view, m (docs/figures.md)\n");
  fprintf(f, "if (span < min_span) span = min_span\n");
  fprintf(f, "set xrange [(lo_e + hi_e - span) / 2 : (lo_e + hi_e + span) / 2]\n");
  fprintf(f, "set yrange [(lo_n + hi_n - span) / 2 : (lo_n + hi_n + span) / 2]\n");
  fprintf(f, "set size ratio -1\n");
  fprintf(f, "set title ttl\n");
  fprintf(f, "set key outside below horizontal Left reverse samplen 2 maxrows 2\n");
  fprintf(f, "set xlabel 'y east [m]'\nset ylabel 'x north [m]'\n");
  fprintf(f, "set palette defined (0 '#440154', 0.33 '#31688e', 0.66 '#35b779', 1 '#fde725')\n");
  fprintf(f, "set cblabel 'time [s]'\n");
  fprintf(f, "plot $qw_pos using 3:2:1 with lines lc palette lw 1.5 "
             "title 'flown path (colour: time)', \\\n");
  if (ri->hover)
    fprintf(f, "     $qw_pos using 6:5 every ::0::0 with points pt 6 ps 3 lw 2 lc rgb c_cmd "
               "title 'set point', \\\n");
  else
    fprintf(f, "     $qw_pos using 6:5 with lines lc rgb c_cmd dt 2 lw 1.5 title 'command', \\\n");
  fprintf(f, "     $qw_pos using 3:2 every ::0::0 with points pt 7 ps 1.5 lc rgb c_cmd title 'start'");
  if (onset_row >= 0 && onset_row * ri->step < ri->rows)
    fprintf(f, ", \\\n     $qw_pos using 3:2 every ::%ld::%ld with points pt 5 ps 1.5 "
               "lc rgb c_onset title sprintf('at the wind onset (%%g s)', onset)",
            onset_row, onset_row);
  fprintf(f, "\n");
}

// write every run figure script into figdir
static int write_run_scripts(const char* figdir, const qwp_run_info* ri, char* err, size_t err_sz) {
  static const struct {
    const char* name;
    const char* what_hover;
    const char* what_track;
    void (*body)(FILE*, const qwp_run_info*);
  } figs[QWP_N_RUN_FIGS] = {
      {"position", "position deviation from the set point", "position and command", fig_position},
      {"attitude", "attitude", "attitude", fig_attitude},
      {"wind", "wind (air velocity, earth NED) and airspeed",
       "wind (air velocity, earth NED) and airspeed", fig_wind},
      {"rotors", "rotor speeds", "rotor speeds", fig_rotors},
      {"error", "position error (position − set point)", "tracking error (position − command)",
       fig_error},
      {"path", "plan view", "plan view", fig_path},
  };
  for (int i = 0; i < QWP_N_RUN_FIGS; i++) {
    const qwp_figure* fig = fig_named(k_run_figures, QWP_N_RUN_FIGS, figs[i].name);
    char path[QWP_PATH], title[512];
    FILE* f = gp_open(figdir, fig->name, path, sizeof path, err, err_sz);
    if (!f) return -1;
    gp_title(title, sizeof title, ri, ri->hover ? figs[i].what_hover : figs[i].what_track);
    gp_preamble(f, fig, ri, "../timeseries.csv", title);
    fprintf(f, "data = '../timeseries.csv'\n");
    figs[i].body(f, ri);
    fprintf(f, "unset output\n");
    if (gp_close(f, path, err, err_sz) != 0) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- study overlays

// the four-case overlays of one scenario; have[c]: case folder present
static int write_overlay_scripts(const char* figdir, const char* scn, const int have[4],
                                 const qwp_run_info* ri, char* err, size_t err_sz) {
  int hover = strcmp(scn, "hover") == 0;
  for (int k = 0; k < 2; k++) {
    char name[64], path[QWP_PATH], title[512];
    snprintf(name, sizeof name, "%s_%s", scn, k == 0 ? "position" : "attitude");
    const qwp_figure* fig = fig_named(k_study_figures, QWP_N_STUDY_FIGS, name);
    FILE* f = gp_open(figdir, name, path, sizeof path, err, err_sz);
    if (!f) return -1;
    snprintf(title, sizeof title, "quadwind %s, %s, seed %s, the four aero cases: %s", ri->version,
             scn, ri->seed,
             k == 1 ? "attitude"
             : hover ? "position deviation from the set point"
                     : "tracking error (position − command)");
    char source[128];
    snprintf(source, sizeof source, "../%s/{none,flapping,drag,both}/timeseries.csv", scn);
    gp_preamble(f, fig, ri, source, title);
    for (int c = 0; c < 4; c++) {
      if (!have[c]) continue;
      const char* cs = qwp_study_cases[c];
      char block[32], src[32];
      fprintf(f, "data_%s = '../%s/%s/timeseries.csv'\n", cs, scn, cs);
      snprintf(src, sizeof src, "data_%s", cs);
      if (k == 0) {
        snprintf(block, sizeof block, "$pos_%s", cs);
        gp_table(f, block, "1 t, 2-4 position - command x y z", src,
                 "t_s:(column(x_m) - column(x_cmd_m)):(column(y_m) - column(y_cmd_m)):"
                 "(column(z_m) - column(z_cmd_m))");
      } else {
        snprintf(block, sizeof block, "$att_%s", cs);
        gp_table(f, block, "1 t, 2-4 roll pitch yaw", src, "t_s:roll_deg:pitch_deg:yaw_deg");
      }
    }
    gp_tables_done(f);
    gp_multiplot(f, 3);
    for (int i = 0; i < 3; i++) {
      gp_xaxis(f, i == 2);
      if (k == 0)
        fprintf(f, "set ylabel '%s − %s_c [m] (%s)'\n", k_ax[i], k_ax[i], k_dir[i]);
      else
        fprintf(f, "set ylabel '%s %s [°]'\n", k_ang[i], k_sym[i]);
      fprintf(f, "%s", i == 0 ? "set key\n" : "unset key  # as in the top panel\n");
      fprintf(f, "plot ");
      int first = 1;
      for (int c = 0; c < 4; c++) {
        if (!have[c]) continue;
        const char* cs = qwp_study_cases[c];
        fprintf(f, "%s$%s_%s using 1:%d with lines lc rgb c_%s lw 1 title '%s'",
                first ? "" : ", \\\n     ", k == 0 ? "pos" : "att", cs, i + 2, cs, cs);
        first = 0;
      }
      if (i == 0) gp_marks(f, ri);
      fprintf(f, "\n");
    }
    fprintf(f, "unset multiplot\nunset output\n");
    if (gp_close(f, path, err, err_sz) != 0) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- running gnuplot

typedef struct qwp_job {
  char dir[QWP_PATH];        // the figures folder gnuplot runs in
  const qwp_figure* figs;    // the figures its scripts make
  int n_figs;
  int first_fig;             // figs[first_fig .. first_fig + n_figs - 1]
  pid_t pid;
} qwp_job;

// in a forked child: run gnuplot with argv in dir, its output to dir/gnuplot.log, no input
static _Noreturn void exec_gnuplot(const char* dir, const char* gnuplot, const char** argv) {
  if (chdir(dir) != 0) _exit(126);
  int fd = open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  int in = open("/dev/null", O_RDONLY);
  if (in >= 0) {
    dup2(in, STDIN_FILENO);
    close(in);
  }
  execv(gnuplot, (char* const*)argv);
  _exit(127);
}

static pid_t job_start(const char* gnuplot, const qwp_job* j) {
  const char* argv[QWP_N_RUN_FIGS + 2];
  char names[QWP_N_RUN_FIGS][64];
  int n = 0;
  argv[n++] = "gnuplot";
  for (int i = 0; i < j->n_figs && i < QWP_N_RUN_FIGS; i++) {
    snprintf(names[i], sizeof names[i], "%s.gp", j->figs[j->first_fig + i].name);
    argv[n++] = names[i];
  }
  argv[n] = NULL;
  pid_t pid = fork();
  if (pid != 0) return pid;  // parent (or -1)
  exec_gnuplot(j->dir, gnuplot, argv);  // child
}

// after gnuplot exited: 0 if it succeeded and made every figure
static int job_check(const qwp_job* j, int status, char* err, size_t err_sz) {
  char log[QWP_PATH];
  if (qwio_join(log, sizeof log, j->dir, "gnuplot.log") != 0) log[0] = '\0';
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    char* text = NULL;
    char msg[600] = "";
    if (log[0] && qwio_read_text(log, &text, NULL, NULL, 0) == 0) {
      size_t n = strlen(text), from = n > 500 ? n - 500 : 0;
      copy_clean(msg, sizeof msg, text + from);
      free(text);
    }
    if (WIFEXITED(status))
      qwio_set_err(err, err_sz, "gnuplot failed in %s (exit %d; see gnuplot.log there): %s", j->dir,
              WEXITSTATUS(status), msg);
    else
      qwio_set_err(err, err_sz, "gnuplot was killed in %s (signal %d)", j->dir,
              WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    for (int i = 0; i < j->n_figs; i++) {  // drop the figure it was writing
      char png[QWP_PATH], file[80];
      snprintf(file, sizeof file, "%s.png", j->figs[j->first_fig + i].name);
      if (qwio_join(png, sizeof png, j->dir, file) == 0 && !qwio_file_nonempty(png)) unlink(png);
    }
    return -1;
  }
  for (int i = 0; i < j->n_figs; i++) {
    char png[QWP_PATH], file[80];
    snprintf(file, sizeof file, "%s.png", j->figs[j->first_fig + i].name);
    if (qwio_join(png, sizeof png, j->dir, file) != 0 || !qwio_file_nonempty(png)) {
      qwio_set_err(err, err_sz, "gnuplot did not write %s/%s", j->dir, file);
      return -1;
    }
  }
  if (log[0] && !qwio_file_nonempty(log)) unlink(log);  // keep warnings, drop empty logs
  return 0;
}

// run the jobs, at most `parallel` at once; 0 if all succeeded, else -1 with
// the first failure in err (the others still run to the end)
static int run_jobs(const char* gnuplot, qwp_job* jobs, int n, int parallel, char* err,
                    size_t err_sz) {
  int next = 0, running = 0, rc = 0;
  for (int i = 0; i < n; i++) jobs[i].pid = 0;
  while (next < n || running > 0) {
    while (running < parallel && next < n) {
      pid_t pid = job_start(gnuplot, &jobs[next]);
      if (pid < 0) {
        if (rc == 0) qwio_set_err(err, err_sz, "cannot start gnuplot: %s", strerror(errno));
        rc = -1;
        next = n;
        break;
      }
      jobs[next++].pid = pid;
      running++;
    }
    int reaped = 0;
    for (int i = 0; i < next; i++) {
      if (jobs[i].pid <= 0) continue;
      int status;
      pid_t r = waitpid(jobs[i].pid, &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) continue;
      jobs[i].pid = -1;
      running--;
      reaped = 1;
      if (r < 0) {
        if (rc == 0) qwio_set_err(err, err_sz, "waiting for gnuplot: %s", strerror(errno));
        rc = -1;
      } else if (job_check(&jobs[i], status, rc == 0 ? err : NULL, rc == 0 ? err_sz : 0) != 0) {
        rc = -1;
      }
    }
    if (!reaped && running > 0) {
      struct timespec ts = {0, 2000000};  // 2 ms
      nanosleep(&ts, NULL);
    }
  }
  return rc;
}

static int n_parallel(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : n > 8 ? 8 : (int)n;
}

static void remove_pngs(const char* figdir, const qwp_figure* figs, int n) {
  for (int i = 0; i < n; i++) {
    char png[QWP_PATH], file[80];
    snprintf(file, sizeof file, "%s.png", figs[i].name);
    if (qwio_join(png, sizeof png, figdir, file) == 0) unlink(png);
  }
}

static void no_gnuplot_msg(char* err, size_t err_sz, const char* dir) {
  qwio_set_err(err, err_sz,
          "gnuplot not found on the PATH: figures skipped (the scripts are in %s/figures). "
          "To get them: apt-get install gnuplot-nox, then run `quadwind plot %s`",
          dir, dir);
}

// scripts of one run folder, and its job; 0 on success
static int prepare_run(const char* run_dir, qwp_job* job, qwp_run_info* ri, char* err,
                       size_t err_sz) {
  if (load_run(run_dir, ri, err, err_sz) != 0) return -1;
  char figdir[QWP_PATH];
  if (qwio_join(figdir, sizeof figdir, run_dir, "figures") != 0) {
    qwio_set_err(err, err_sz, "path too long: %s", run_dir);
    return -1;
  }
  if (make_dir(figdir, err, err_sz) != 0) return -1;
  remove_pngs(figdir, k_run_figures, QWP_N_RUN_FIGS);
  if (write_run_scripts(figdir, ri, err, err_sz) != 0) return -1;
  snprintf(job->dir, sizeof job->dir, "%s", figdir);
  job->figs = k_run_figures;
  job->first_fig = 0;
  job->n_figs = QWP_N_RUN_FIGS;
  return 0;
}

int qwp_plot_run(const char* run_dir, char* err, size_t err_sz) {
  qwp_job job;
  qwp_run_info ri;
  if (prepare_run(run_dir, &job, &ri, err, err_sz) != 0) return -1;
  char gp[QWP_PATH];
  if (find_gnuplot(gp, sizeof gp) != 0) {
    no_gnuplot_msg(err, err_sz, run_dir);
    return QWP_PLOT_NO_GNUPLOT;
  }
  return run_jobs(gp, &job, 1, 1, err, err_sz);
}

int qwp_plot_study(const char* study_dir, char* err, size_t err_sz) {
  qwp_job jobs[QWP_MAX_JOBS];
  int n = 0, rc = 0;
  char missing[512] = "";
  char figdir[QWP_PATH];
  if (qwio_join(figdir, sizeof figdir, study_dir, "figures") != 0) {
    qwio_set_err(err, err_sz, "path too long: %s", study_dir);
    return -1;
  }
  for (int s = 0; s < 2 && rc == 0; s++) {
    int have[4] = {0, 0, 0, 0}, any = 0;
    qwp_run_info first;
    memset(&first, 0, sizeof first);
    for (int c = 0; c < 4; c++) {
      char run[QWP_PATH], probe[QWP_PATH];
      if (snprintf(run, sizeof run, "%s/%s/%s", study_dir, qwp_study_scenarios[s],
                   qwp_study_cases[c]) >= (int)sizeof run ||
          qwio_join(probe, sizeof probe, run, "timeseries.csv") != 0) {
        qwio_set_err(err, err_sz, "path too long: %s", study_dir);
        return -1;
      }
      if (!qwio_file_nonempty(probe)) {
        size_t len = strlen(missing);
        snprintf(missing + len, sizeof missing - len, "%s%s/%s", len ? ", " : "",
                 qwp_study_scenarios[s], qwp_study_cases[c]);
        continue;
      }
      qwp_run_info ri;
      if (prepare_run(run, &jobs[n], &ri, err, err_sz) != 0) {
        rc = -1;
        break;
      }
      if (any && memcmp(ri.col, first.col, sizeof ri.col) != 0) {
        qwio_set_err(err, err_sz, "%s: timeseries.csv columns differ from the other cases", run);
        rc = -1;
        break;
      }
      if (!any) first = ri;
      if (ri.step > first.step) first.step = ri.step;
      have[c] = 1;
      any = 1;
      n++;
    }
    if (rc == 0 && any) {
      if (make_dir(figdir, err, err_sz) != 0) return -1;
      remove_pngs(figdir, k_study_figures + 2 * s, 2);
      if (write_overlay_scripts(figdir, qwp_study_scenarios[s], have, &first, err, err_sz) != 0)
        return -1;
      snprintf(jobs[n].dir, sizeof jobs[n].dir, "%s", figdir);
      jobs[n].figs = k_study_figures;
      jobs[n].first_fig = 2 * s;
      jobs[n].n_figs = 2;
      n++;
    }
  }
  if (rc != 0) return -1;
  if (n == 0) {
    qwio_set_err(err, err_sz, "%s has no run folders (hover/none ... track/both)", study_dir);
    return -1;
  }
  char gp[QWP_PATH];
  if (find_gnuplot(gp, sizeof gp) != 0) {
    if (missing[0]) {
      qwio_set_err(err, err_sz, "%s: missing run folders: %s; and gnuplot is not on the PATH", study_dir,
              missing);
      return -1;
    }
    no_gnuplot_msg(err, err_sz, study_dir);
    return QWP_PLOT_NO_GNUPLOT;
  }
  if (run_jobs(gp, jobs, n, n_parallel(), err, err_sz) != 0) return -1;
  if (missing[0]) {
    qwio_set_err(err, err_sz, "%s: plotted the rest; missing run folders: %s", study_dir, missing);
    return -1;
  }
  return 0;
}

int qwp_find_gnuplot(char* out, size_t out_sz) { return find_gnuplot(out, out_sz); }

int qwp_run_gnuplot(const char* gnuplot, const char* dir, const char* const* scripts, int n,
                    char* err, size_t err_sz) {
  const char* argv[34];
  int k = 0;
  argv[k++] = "gnuplot";
  for (int i = 0; i < n && k < 33; i++) argv[k++] = scripts[i];
  argv[k] = NULL;
  pid_t pid = fork();
  if (pid < 0) {
    qwio_set_err(err, err_sz, "cannot start gnuplot: %s", strerror(errno));
    return -1;
  }
  if (pid == 0) exec_gnuplot(dir, gnuplot, argv);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      qwio_set_err(err, err_sz, "waiting for gnuplot: %s", strerror(errno));
      return -1;
    }
  }
  qwp_job j;
  memset(&j, 0, sizeof j);
  snprintf(j.dir, sizeof j.dir, "%s", dir);
  j.figs = NULL;
  j.n_figs = 0;  // the caller checks its figures
  return job_check(&j, status, err, err_sz);
}

int qwp_plot_dir(const char* dir, char* err, size_t err_sz) {
  char p[QWP_PATH];
  int study = (qwio_join(p, sizeof p, dir, "paper_table.csv") == 0 && qwio_file_nonempty(p)) ||
              (qwio_join(p, sizeof p, dir, "hover") == 0 && qwio_is_dir(p)) ||
              (qwio_join(p, sizeof p, dir, "track") == 0 && qwio_is_dir(p));
  if (!study && qwp_viewer_is_campaign(dir)) return qwp_plot_campaign(dir, err, err_sz);
  return study ? qwp_plot_study(dir, err, err_sz) : qwp_plot_run(dir, err, err_sz);
}
