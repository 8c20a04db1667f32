// quadwind plot: the study report, report.html (static, relative links, no
// network) and report.md side by side, from paper_table.csv, each run's
// summary.json and scenario.cfg, and the figures that exist (docs/figures.md).
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/plot.h"
#include "qwio_util.h"
#include "quadwind/viewer.h"

#define QWP_PATH QWIO_PATH

static const char* const k_paper_title =
    "Analysis of Motion Characteristics of Quadcopters in Complex Wind Field Environments";

// both outputs, written side by side
typedef struct qwp_rep {
  FILE* h;           // report.html
  FILE* m;           // report.md
  const char* base;  // the folder the report is in; links are relative to it
} qwp_rep;

// ---------------------------------------------------------------- escaping

static void h_esc(FILE* f, const char* s) {
  for (; *s; s++) {
    switch (*s) {
      case '<': fputs("&lt;", f); break;
      case '>': fputs("&gt;", f); break;
      case '&': fputs("&amp;", f); break;
      case '"': fputs("&quot;", f); break;
      default: fputc(*s, f);
    }
  }
}

// a markdown table cell or inline text: no pipes or line breaks
static void m_esc(FILE* f, const char* s) {
  for (; *s; s++) {
    if (*s == '|') fputs("\\|", f);
    else if (*s == '\n' || *s == '\r') fputc(' ', f);
    else fputc(*s, f);
  }
}

// fmt into f with each %s replaced by its argument through esc, each %S by its
// argument as it is, each %d by an int and %% by %
static void esc_vprintf(FILE* f, void (*esc)(FILE*, const char*), const char* fmt, va_list ap) {
  for (const char* p = fmt; *p; p++) {
    if (*p != '%' || !p[1]) {
      fputc(*p, f);
      continue;
    }
    switch (*++p) {
      case 's': esc(f, va_arg(ap, const char*)); break;
      case 'S': fputs(va_arg(ap, const char*), f); break;
      case 'd': fprintf(f, "%d", va_arg(ap, int)); break;
      default: fputc(*p, f);
    }
  }
}

// the HTML side (%s escaped for HTML)
static void h_out(const qwp_rep* r, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  esc_vprintf(r->h, h_esc, fmt, ap);
  va_end(ap);
}

// the markdown side (%s escaped for markdown)
static void m_out(const qwp_rep* r, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  esc_vprintf(r->m, m_esc, fmt, ap);
  va_end(ap);
}

// ---------------------------------------------------------------- numbers

// below this (absolute; every number the report shows is in m, deg or s) a
// value is rounding noise, shown as 0 (docs/figures.md, "The report")
#define QWP_REPORT_FLOOR 1e-9

// v as shown: "0" for a number below the floor (6.79642e-18, -4.08549e-31), another number
// at 4 significant digits (the CSV files keep every digit), else v itself
static const char* shown(const char* v, char* buf, size_t sz) {
  char* end = NULL;
  double x = strtod(v, &end);
  if (end == v || *end || !isfinite(x)) return v;
  snprintf(buf, sz, "%.4g", fabs(x) < QWP_REPORT_FLOOR ? 0.0 : x);
  return buf;
}

// ---------------------------------------------------------------- files

// rel = prefix/name (prefix "" for the report's own folder)
static void rel_path(char* out, size_t sz, const char* prefix, const char* name) {
  int n = prefix[0] ? snprintf(out, sz, "%s/%s", prefix, name) : snprintf(out, sz, "%s", name);
  if (n < 0 || (size_t)n >= sz) out[0] = '\0';  // too long: links nothing
}

// 1 if base/rel is a non-empty file
static int rel_exists(const qwp_rep* r, const char* rel) {
  char p[QWP_PATH];
  if (snprintf(p, sizeof p, "%s/%s", r->base, rel) >= (int)sizeof p) return 0;
  return qwio_file_nonempty(p);
}

// base/rel as JSON, NULL if absent or not JSON (caller json_decref's)
static json_t* rel_json(const qwp_rep* r, const char* rel) {
  char p[QWP_PATH];
  if (snprintf(p, sizeof p, "%s/%s", r->base, rel) >= (int)sizeof p) return NULL;
  return qwio_file_nonempty(p) ? qwio_json_load(p, NULL, 0) : NULL;
}

// read base/rel, NULL if absent (caller frees)
static char* rel_read(const qwp_rep* r, const char* rel) {
  char p[QWP_PATH];
  char* text = NULL;
  if (snprintf(p, sizeof p, "%s/%s", r->base, rel) >= (int)sizeof p) return NULL;
  if (!qwio_file_nonempty(p) || qwio_read_text(p, &text, NULL, NULL, 0) != 0) return NULL;
  return text;
}

// links to the files of a list that exist: "a · b · c"
static void file_links(const qwp_rep* r, const char* prefix, const char* const* names, int n) {
  int first = 1;
  for (int i = 0; i < n; i++) {
    char rel[QWP_PATH];
    rel_path(rel, sizeof rel, prefix, names[i]);
    if (!rel_exists(r, rel)) continue;
    h_out(r, "%S<a href=\"%s\"><code>%s</code></a>", first ? "<p class=\"files\">files: " : " · ",
          rel, names[i]);
    m_out(r, "%S[`%S`](%S)", first ? "files: " : " · ", names[i], rel);
    first = 0;
  }
  if (!first) {
    fprintf(r->h, "</p>\n");
    fprintf(r->m, "\n\n");
  }
}

// ---------------------------------------------------------------- the table

// paper_table.csv, read by io's CSV reader
typedef qwio_csv_table qwp_table;

static int table_col(const qwp_table* t, const char* name) { return qwio_csv_col(t, name); }

// the study table: ours beside the paper's
static int write_table(qwp_rep* r, const qwp_table* t, const char* path, char* err, size_t err_sz) {
  enum { SCN, CASE, SX, SY, SZ, SP, SR, MAXE, PX, PY, PZ, PP, NCOL };
  static const char* const names[NCOL] = {
      "scenario", "case", "pos_std_x_m", "pos_std_y_m", "pos_std_z_m", "pitch_std_deg",
      "roll_std_deg", "max_err_m", "paper_pos_std_x_m", "paper_pos_std_y_m", "paper_pos_std_z_m",
      "paper_pitch_std_deg"};
  int ix[NCOL];
  for (int i = 0; i < NCOL; i++)
    if ((ix[i] = table_col(t, names[i])) < 0) {
      qwio_set_err(err, err_sz, "%s has no column %s", path, names[i]);
      return -1;
    }
  fprintf(r->h,
          "<table class=\"study\">\n<thead>\n<tr><th rowspan=\"2\">scenario</th>"
          "<th rowspan=\"2\">case</th><th colspan=\"2\">std x [m]</th>"
          "<th colspan=\"2\">std y [m]</th><th colspan=\"2\">std z [m]</th>"
          "<th colspan=\"2\">std pitch [°]</th><th rowspan=\"2\">std roll [°]</th>"
          "<th rowspan=\"2\">max |error| [m]</th></tr>\n<tr>");
  for (int i = 0; i < 4; i++) fprintf(r->h, "<th>quadwind</th><th class=\"paper\">paper</th>");
  fprintf(r->h, "</tr>\n</thead>\n<tbody>\n");
  fprintf(r->m, "| scenario | case | std x [m] | paper | std y [m] | paper | std z [m] | paper "
                "| std pitch [°] | paper | std roll [°] | max \\|error\\| [m] |\n");
  fprintf(r->m, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  static const int order[10] = {SCN, CASE, SX, PX, SY, PY, SZ, PZ, SP, PP};
  for (long row = 0; row < t->rows; row++) {
    fprintf(r->h, "<tr>");
    fprintf(r->m, "|");
    for (int k = 0; k < 12; k++) {
      int col = k < 10 ? order[k] : (k == 10 ? SR : MAXE);
      char b0[32];
      int paper = col >= PX;  // the paper's figures as the paper prints them
      const char* cell = qwio_csv_cell(t, row, ix[col]);
      const char* v = paper ? cell : shown(cell, b0, sizeof b0);
      if (paper && !v[0]) v = "–";
      h_out(r, "<td%S>%s</td>", k < 2 ? "" : paper ? " class=\"num paper\"" : " class=\"num\"", v);
      m_out(r, " %s |", v);
    }
    fprintf(r->h, "</tr>\n");
    fprintf(r->m, "\n");
  }
  fprintf(r->h, "</tbody>\n</table>\n");
  fprintf(r->m, "\n");
  return 0;
}

// ---------------------------------------------------------------- one run

// the summary.json numbers, as written there
static void write_summary(qwp_rep* r, const json_t* js) {
  static const struct {
    const char* label;
    const char* key;
    const char* sub[3];
  } rows[] = {
      {"position std [m]", "position_std_m", {"x", "y", "z"}},
      {"position mean error [m]", "position_mean_error_m", {"x", "y", "z"}},
      {"attitude mean [°]", "attitude_mean_deg", {"roll", "pitch", "yaw"}},
      {"attitude std [°]", "attitude_std_deg", {"roll", "pitch", "yaw"}},
  };
  char v[128], path[128];
  fprintf(r->h, "<table class=\"summary\">\n<tr><th>summary.json</th><th>x / roll</th>"
                "<th>y / pitch</th><th>z / yaw</th></tr>\n");
  fprintf(r->m, "| summary.json | x / roll | y / pitch | z / yaw |\n|---|---:|---:|---:|\n");
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    h_out(r, "<tr><td>%S</td>", rows[i].label);
    m_out(r, "| %S |", rows[i].label);
    for (int k = 0; k < 3; k++) {
      snprintf(path, sizeof path, "%s.%s", rows[i].key, rows[i].sub[k]);
      if (qwio_json_text(js, path, v, sizeof v) != 0) snprintf(v, sizeof v, "–");
      char b0[32];
      h_out(r, "<td class=\"num\">%s</td>", shown(v, b0, sizeof b0));
      m_out(r, " %s |", shown(v, b0, sizeof b0));
    }
    fprintf(r->h, "</tr>\n");
    fprintf(r->m, "\n");
  }
  fprintf(r->h, "</table>\n");
  fprintf(r->m, "\n");
  static const struct {
    const char* label;
    const char* key;
  } facts[] = {
      {"seed", "seed"},
      {"statistics window [s]", "window_s"},
      {"samples", "samples"},
      {"max |position error| [m]", "max_position_error_m"},
      {"wind onset [s]", "wind_onset_s"},
      {"diverged", "diverged"},
      {"divergence at [s]", "divergence.time_s"},
      {"divergence", "divergence.reason"},
      {"duration [s]", "duration_s"},
      {"steps", "steps"},
      {"wall time [s]", "wall_time_s"},
      {"quadwind version", "quadwind_version"},
  };
  fprintf(r->h, "<p class=\"facts\">");
  int first = 1;
  for (size_t i = 0; i < sizeof facts / sizeof facts[0]; i++) {
    if (qwio_json_text(js, facts[i].key, v, sizeof v) != 0) continue;
    char b0[32];
    const char* sv = strcmp(facts[i].key, "max_position_error_m") ? v : shown(v, b0, sizeof b0);
    h_out(r, "%S%S: <b>%s</b>", first ? "" : " · ", facts[i].label, sv);
    m_out(r, "%S%S: **%s**", first ? "" : " · ", facts[i].label, sv);
    first = 0;
  }
  fprintf(r->h, "</p>\n");
  fprintf(r->m, "\n\n");
}

// the figures of a list that exist under prefix/figures; returns how many
static int write_figures(qwp_rep* r, const char* prefix, const qwp_figure* figs, int n) {
  char figdir[QWP_PATH];
  rel_path(figdir, sizeof figdir, prefix, "figures");
  int shown = 0;
  for (int i = 0; i < n; i++) {
    char png[QWP_PATH], gp[QWP_PATH], file[80];
    snprintf(file, sizeof file, "%s.png", figs[i].name);
    rel_path(png, sizeof png, figdir, file);
    if (!rel_exists(r, png)) continue;
    snprintf(file, sizeof file, "%s.gp", figs[i].name);
    rel_path(gp, sizeof gp, figdir, file);
    int has_gp = rel_exists(r, gp);
    const char* cap = figs[i].caption;
    h_out(r, "<figure><a href=\"%s\"><img src=\"%s\" width=\"%d\" height=\"%d\" loading=\"lazy\" "
          "alt=\"%s\"></a><figcaption>%s", png, png, figs[i].width, figs[i].height, cap, cap);
    if (has_gp) h_out(r, " (script: <a href=\"%s\"><code>%S.gp</code></a>)", gp, figs[i].name);
    h_out(r, "</figcaption></figure>\n");
    m_out(r, "![%s](%S)\n\n*%s", cap, png, cap);
    if (has_gp) m_out(r, " (script: [`%S.gp`](%S))", figs[i].name, gp);
    m_out(r, "*\n\n");
    shown++;
  }
  return shown;
}

static void no_figures_note(qwp_rep* r, const char* dir) {
  h_out(r, "<p class=\"note\">No figures here: they were skipped or not made yet. Install "
        "gnuplot (<code>apt-get install gnuplot-nox</code>) and run <code>quadwind plot %s</code>, "
        "then write the report again.</p>\n", dir);
  m_out(r, "*No figures here: they were skipped or not made yet. Install gnuplot "
        "(`apt-get install gnuplot-nox`) and run `quadwind plot %S`, then write the report "
        "again.*\n\n", dir);
}

// scenario.cfg, shown in full
static void write_cfg(qwp_rep* r, const char* prefix, const char* label) {
  char rel[QWP_PATH];
  rel_path(rel, sizeof rel, prefix, "scenario.cfg");
  char* cfg = rel_read(r, rel);
  if (!cfg) {
    h_out(r, "<p class=\"note\">No <code>scenario.cfg</code> in %s.</p>\n", label);
    m_out(r, "*No `scenario.cfg` in %S.*\n\n", label);
    return;
  }
  h_out(r, "<details><summary>%s: <a href=\"%s\"><code>scenario.cfg</code></a></summary>\n"
        "<pre>%s</pre></details>\n", label, rel, cfg);
  const char* fence = strstr(cfg, "```") ? "~~~~" : "```";
  size_t len = strlen(cfg);
  fprintf(r->m, "%s: [`scenario.cfg`](%s)\n\n%s\n%s%s%s\n\n", label, rel, fence, cfg,
          len && cfg[len - 1] == '\n' ? "" : "\n", fence);
  free(cfg);
}

// one run folder's section: summary, files, figures; returns figures shown
static int write_run(qwp_rep* r, const char* prefix, const char* heading, const char* id,
                     int level) {
  char rel[QWP_PATH];
  h_out(r, "<section id=\"%S\">\n<h%d>%s</h%d>\n", id, level, heading, level);
  m_out(r, "%S %s\n\n", &"######"[6 - level], heading);
  rel_path(rel, sizeof rel, prefix, "summary.json");
  json_t* js = rel_json(r, rel);
  if (js) {
    write_summary(r, js);
    json_decref(js);
  } else {
    fprintf(r->h, "<p class=\"note\">No <code>summary.json</code>: the run did not finish.</p>\n");
    fprintf(r->m, "*No `summary.json`: the run did not finish.*\n\n");
  }
  static const char* const files[] = {"summary.json", "timeseries.csv", "scenario.cfg"};
  file_links(r, prefix, files, 3);
  qwp_viewer_run_section(r->h, r->m, r->base, prefix);  // the 3D replay (plot/viewer.c)
  int n;
  const qwp_figure* figs = qwp_plot_run_figures(&n);
  int shown = write_figures(r, prefix, figs, n);
  if (shown == 0) no_figures_note(r, prefix[0] ? prefix : ".");
  fprintf(r->h, "</section>\n");
  return shown;
}

// ---------------------------------------------------------------- page

static const char* const k_css =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;"
    "max-width:1240px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.45}"
    "h1{margin-bottom:.2em}h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:2em}"
    "table{border-collapse:collapse;margin:.8em 0;display:block;overflow-x:auto;max-width:100%}th,td{border:1px solid #ccc;padding:.25em .6em}"
    "th{background:#f4f4f4}td.num{text-align:right;font-variant-numeric:tabular-nums}"
    ".paper{background:#fff7e6}figure{margin:1em 0}figure img{max-width:100%;height:auto;"
    "border:1px solid #eee}figcaption{color:#555;font-size:.92em}"
    "pre{background:#f7f7f7;padding:.8em;overflow-x:auto;font-size:.85em}"
    ".note{color:#8a4b00}.meta{color:#555}.files code{font-size:.9em}"
    "details{margin:.4em 0}summary{cursor:pointer}nav a{margin-right:1em}";

static void page_start(qwp_rep* r, const char* title) {
  h_out(r, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        "<title>%s</title>\n<style>%S</style>\n</head>\n<body>\n<h1>%s</h1>\n", title, k_css,
        title);
  m_out(r, "# %s\n\n", title);
}

static void page_end(qwp_rep* r) { fprintf(r->h, "</body>\n</html>\n"); }

// one value of every run's summary.json: "1" if all agree, else "varies"
static void common_token(const qwp_rep* r, const char* key, char* out, size_t sz) {
  int any = 0, same = 1;
  out[0] = '\0';
  for (int s = 0; s < 2; s++)
    for (int c = 0; c < 4; c++) {
      char rel[256], v[128];
      snprintf(rel, sizeof rel, "%s/%s/summary.json", qwp_study_scenarios[s], qwp_study_cases[c]);
      json_t* js = rel_json(r, rel);
      if (!js) continue;
      if (qwio_json_text(js, key, v, sizeof v) == 0) {
        if (!any) snprintf(out, sz, "%s", v);
        else if (strcmp(out, v) != 0) same = 0;
        any = 1;
      }
      json_decref(js);
    }
  if (!any) snprintf(out, sz, "unknown");
  else if (!same) snprintf(out, sz, "varies by run (see each run)");
}

static void write_meta(qwp_rep* r, const char* version, const char* seed, const char* window,
                       const char* run_version) {
  h_out(r, "<p class=\"meta\">quadwind <b>%s</b> · seed <b>%s</b> · statistics window "
        "<b>%s</b> s", version, seed, window);
  m_out(r, "quadwind **%s** · seed **%s** · statistics window **%s** s", version, seed, window);
  if (run_version[0] && strcmp(run_version, version) != 0) {
    h_out(r, " · runs made with quadwind <b>%s</b>", run_version);
    m_out(r, " · runs made with quadwind **%s**", run_version);
  }
  fprintf(r->h, "<br>The paper: <i>%s</i>.</p>\n", k_paper_title);
  fprintf(r->m, "  \nThe paper: *%s*.\n\n", k_paper_title);
}

// hover, both effects: ours against the paper's, and why Y and Z differ
static void write_comparison(qwp_rep* r, const qwp_table* t) {
  const char* note =
      "Standard deviations over the statistics window, at every control step. Values below "
      "1e-9 (rounding noise: in hover, case none, without aerodynamic forces the wind does "
      "not reach the vehicle) are shown as 0. The paper publishes numbers for hover with both effects only (0.0241, "
      "0.0508, 0.0011 m and 0.4842°); – marks none.";
  fprintf(r->h, "<p>%s</p>\n", note);
  fprintf(r->m, "%s\n\n", note);
  int cs = table_col(t, "scenario"), cc = table_col(t, "case");
  int cy = table_col(t, "pos_std_y_m"), cz = table_col(t, "pos_std_z_m");
  int cx = table_col(t, "pos_std_x_m"), cp = table_col(t, "pitch_std_deg");
  double x = NAN, y = NAN, z = NAN, pt = NAN;
  for (long row = 0; row < t->rows && cs >= 0 && cc >= 0; row++)
    if (!strcmp(qwio_csv_cell(t, row, cs), "hover") && !strcmp(qwio_csv_cell(t, row, cc), "both")) {
      if (cx >= 0) x = strtod(qwio_csv_cell(t, row, cx), NULL);
      if (cy >= 0) y = strtod(qwio_csv_cell(t, row, cy), NULL);
      if (cz >= 0) z = strtod(qwio_csv_cell(t, row, cz), NULL);
      if (cp >= 0) pt = strtod(qwio_csv_cell(t, row, cp), NULL);
    }
  char ratios[512];
  if (y > 0 && z > 0)
    snprintf(ratios, sizeof ratios, "Here (hover, both effects) X is %.4g m against the paper's "
             "0.0241 m and the pitch std %.3g° against 0.4842°: of the paper's size. Y is %.4g m "
             "against 0.0508 m, %.1f times smaller, and Z %.2g m against 0.0011 m, %.0f times "
             "smaller.", x, pt, y, 0.0508 / y, z, 0.0011 / z);
  else
    snprintf(ratios, sizeof ratios, "With the defaults (seed 1) X and the pitch std are of the "
             "paper's size, Y about 3 times and Z about 14 times smaller than the paper's.");
  const char* why =
      "The paper does not give what decides these: the turbulence intensities and scale "
      "lengths, the wind's direction, the speed V of its Dryden filters at hover, the white "
      "noise's power, the units of the controller's outputs, or the window of its statistics. "
      "Our choices are documented defaults, not fitted to the paper: MIL low-altitude sigma "
      "and L at 5 m with W20 = 5 m/s, the wind toward north, V relative to the mean wind. "
      "The paper's Y above its X fits a wind with a component along y (a wind toward the east "
      "gives Y above X here too). Z stays far below the paper's whatever the wind: the "
      "vertical loop (Z velocity kp = 100) is stiff, flapping has no vertical force and drag "
      "on S_z is small at hover.";
  const char* link = "The explanation, with the effect of each choice on the same seed, is in "
                     "docs/model.md of the quadwind source, section \"Against the paper's "
                     "figures\".";
  fprintf(r->h, "<h3 id=\"against\">Our figures beside the paper's: why Y and Z differ</h3>\n");
  fprintf(r->m, "### Our figures beside the paper's: why Y and Z differ\n\n");
  h_out(r, "<p>%s</p>\n<p>%s</p>\n<p>%s</p>\n", ratios, why, link);
  m_out(r, "%S\n\n%S\n\n%S\n\n", ratios, why, link);
}

static int write_study(qwp_rep* r, const char* version, char* err, size_t err_sz) {
  char path[QWP_PATH];
  snprintf(path, sizeof path, "%s/paper_table.csv", r->base);
  qwp_table table, *t = &table;
  if (qwio_csv_load(path, 0, t, err, err_sz) != 0) return -1;
  char seed[128], window[128], run_version[128];
  common_token(r, "seed", seed, sizeof seed);
  common_token(r, "window_s", window, sizeof window);
  common_token(r, "quadwind_version", run_version, sizeof run_version);
  if (strcmp(run_version, "unknown") == 0) run_version[0] = '\0';
  page_start(r, "quadwind: the paper's study");
  write_meta(r, version, seed, window, run_version);
  fprintf(r->h, "<nav><a href=\"#table\">table</a><a href=\"#overlays\">four cases</a>"
                "<a href=\"#runs\">runs</a><a href=\"#parameters\">parameters</a></nav>\n");

  fprintf(r->h, "<h2 id=\"table\">Our figures beside the paper's</h2>\n");
  fprintf(r->m, "## Our figures beside the paper's\n\n");
  int rc = write_table(r, t, path, err, err_sz);
  if (rc == 0) write_comparison(r, t);
  qwio_csv_free(t);
  if (rc != 0) return -1;
  static const char* const tables[] = {"paper_table.csv", "paper_table.md"};
  file_links(r, "", tables, 2);

  fprintf(r->h, "<h2 id=\"overlays\">The four aero cases</h2>\n");
  fprintf(r->m, "## The four aero cases\n\n");
  int n;
  const qwp_figure* sf = qwp_plot_study_figures(&n);
  if (write_figures(r, "", sf, n) == 0) no_figures_note(r, ".");

  fprintf(r->h, "<h2 id=\"runs\">Runs</h2>\n");
  fprintf(r->m, "## Runs\n\n");
  for (int s = 0; s < 2; s++)
    for (int c = 0; c < 4; c++) {
      char prefix[64], heading[96], id[64];
      snprintf(prefix, sizeof prefix, "%s/%s", qwp_study_scenarios[s], qwp_study_cases[c]);
      snprintf(heading, sizeof heading, "%s, aero case %s", qwp_study_scenarios[s],
               qwp_study_cases[c]);
      snprintf(id, sizeof id, "run-%s-%s", qwp_study_scenarios[s], qwp_study_cases[c]);
      write_run(r, prefix, heading, id, 3);
    }

  fprintf(r->h, "<h2 id=\"parameters\">Scenario parameters</h2>\n"
                "<p>Each run's full resolved parameter set (libconfig syntax).</p>\n");
  fprintf(r->m, "## Scenario parameters\n\nEach run's full resolved parameter set "
                "(libconfig syntax).\n\n");
  for (int s = 0; s < 2; s++)
    for (int c = 0; c < 4; c++) {
      char prefix[64];
      snprintf(prefix, sizeof prefix, "%s/%s", qwp_study_scenarios[s], qwp_study_cases[c]);
      write_cfg(r, prefix, prefix);
    }
  page_end(r);
  return 0;
}

static int write_single(qwp_rep* r, const char* version) {
  json_t* js = rel_json(r, "summary.json");
  char scn[64] = "run", acase[64] = "", seed[64] = "unknown", window[64] = "unknown",
       run_version[64] = "";
  if (js) {
    qwio_json_text(js, "scenario", scn, sizeof scn);
    qwio_json_text(js, "case", acase, sizeof acase);
    qwio_json_text(js, "seed", seed, sizeof seed);
    qwio_json_text(js, "window_s", window, sizeof window);
    qwio_json_text(js, "quadwind_version", run_version, sizeof run_version);
    json_decref(js);
  }
  char title[160];
  snprintf(title, sizeof title, "quadwind: %s%s%s", scn, acase[0] ? ", aero case " : "", acase);
  page_start(r, title);
  write_meta(r, version, seed, window, run_version);
  write_run(r, "", "Run", "run", 2);
  fprintf(r->h, "<h2 id=\"parameters\">Scenario parameters</h2>\n");
  fprintf(r->m, "## Scenario parameters\n\n");
  write_cfg(r, "", "this run");
  page_end(r);
  return 0;
}

// close and rename onto the report file; 0, or -1 with the message
static int finish(qwio_atomic* a, char* err, size_t err_sz) {
  int rc = qwio_atomic_commit(a, NULL, 0);
  if (rc == -1) qwio_set_err(err, err_sz, "write error on %s", a->tmp);
  if (rc == -2)
    qwio_set_err(err, err_sz, "cannot rename %s to %s: %s", a->tmp, a->path, strerror(errno));
  return rc ? -1 : 0;
}

// open path.tmp; 0, or -1 with the message
static int start(qwio_atomic* a, const char* path, char* err, size_t err_sz) {
  if (qwio_atomic_open(a, path, NULL, 0) == 0) return 0;
  qwio_set_err(err, err_sz, "cannot write %s: %s", a->tmp, strerror(errno));
  return -1;
}

int qwp_report_write(const char* study_dir, const char* version, char* err, size_t err_sz) {
  char p[QWP_PATH], h_fin[QWP_PATH], m_fin[QWP_PATH];
  if (qwio_join(h_fin, sizeof h_fin - 4, study_dir, "report.html") ||
      qwio_join(m_fin, sizeof m_fin - 4, study_dir, "report.md") ||
      qwio_join(p, sizeof p, study_dir, "paper_table.csv")) {
    qwio_set_err(err, err_sz, "path too long: %s", study_dir);
    return -1;
  }
  int study = qwio_file_nonempty(p);
  qwio_join(p, sizeof p, study_dir, "summary.json");
  if (!study && !qwio_file_nonempty(p) && qwp_viewer_is_campaign(study_dir))
    return qwp_viewer_campaign_page(study_dir, version, err, err_sz);  // plot/viewer.c
  if (!study && !qwio_file_nonempty(p)) {
    qwio_set_err(err, err_sz, "%s is neither a study folder (paper_table.csv) nor a run folder "
                 "(summary.json)", study_dir);
    return -1;
  }
  qwio_atomic h, m;
  if (start(&h, h_fin, err, err_sz)) return -1;
  if (start(&m, m_fin, err, err_sz)) {
    qwio_atomic_abort(&h);
    return -1;
  }
  qwp_rep r = {h.f, m.f, study_dir};
  int rc = study ? write_study(&r, version ? version : "?", err, err_sz)
                 : write_single(&r, version ? version : "?");
  if (rc != 0) {
    qwio_atomic_abort(&h);
    qwio_atomic_abort(&m);
    return -1;
  }
  int rh = finish(&h, err, err_sz);
  int rm = finish(&m, rh == 0 ? err : NULL, rh == 0 ? err_sz : 0);
  return rh == 0 && rm == 0 ? 0 : -1;
}
