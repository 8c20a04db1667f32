// quadwind command-line tool: figures (gnuplot) and the study report.
// See docs/figures.md. Reads the run folder files of docs/output.md.
#ifndef QWC_PLOT_H
#define QWC_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// returned when gnuplot is not on the PATH (the scripts are still written)
#define QWC_PLOT_NO_GNUPLOT 1

// Plot one run folder: reads run_dir/timeseries.csv and run_dir/summary.json,
// writes run_dir/figures/<name>.png and, beside each, <name>.gp (one gnuplot
// process runs them all). 0 on success; QWC_PLOT_NO_GNUPLOT with a message in
// err if gnuplot is not on the PATH; -1 with a message on other errors.
int qwc_plot_run(const char* run_dir, char* err, size_t err_sz);

// Plot the paper study folder: every run folder study_dir/{hover,track}/
// {none,flapping,drag,both}/ (as qwc_plot_run) and the four-case overlays into
// study_dir/figures/. Runs the gnuplot processes in parallel (one per run
// folder, one per scenario's overlays). Missing run folders are skipped and
// reported as an error (-1) after the rest is plotted. Returns as qwc_plot_run.
int qwc_plot_study(const char* study_dir, char* err, size_t err_sz);

// qwc_plot_study if dir is a study folder (has paper_table.csv or hover/ or
// track/), else qwc_plot_run. Returns as they do.
int qwc_plot_dir(const char* dir, char* err, size_t err_sz);

// Write study_dir/report.html (static, relative links only) and report.md: the
// study table beside the paper's figures, every figure that exists, each run's
// summary, scenario parameters (scenario.cfg), seed and version. A run folder
// (summary.json, no paper_table.csv) gets a single-run report. 0 on success,
// else -1 with a message in err.
int qwc_report_write(const char* study_dir, const char* version, char* err, size_t err_sz);

// ---------------------------------------------------------------- figure lists

// one figure: dir/figures/<name>.png, made by dir/figures/<name>.gp
typedef struct qwc_figure {
  const char* name;     // file stem
  int width, height;    // pixels
  const char* caption;  // one line, for the report
} qwc_figure;

// the figures of a run folder, and of a study folder's own figures/ (overlays)
const qwc_figure* qwc_plot_run_figures(int* count);
const qwc_figure* qwc_plot_study_figures(int* count);

// the study's scenarios and aero cases, in folder order
extern const char* const qwc_study_scenarios[2];  // "hover", "track"
extern const char* const qwc_study_cases[4];      // "none", "flapping", "drag", "both"

// ---------------------------------------------------------------- helpers (plot.c)
// shared by plot.c and report.c

// full path of the gnuplot executable on the PATH into out; 0 if found
int qwc_find_gnuplot(char* out, size_t out_sz);

// read a whole file into a new NUL-terminated buffer (*text, caller frees);
// 0 on success, else -1 with a message
int qwc_read_text(const char* path, char** text, size_t* len, char* err, size_t err_sz);

// 1 if path is a regular file of at least one byte
int qwc_file_nonempty(const char* path);

// JSON lookup by dotted path ("position_std_m.x") in an object text.
// qwc_json_number: 0 and *v for a number; qwc_json_string: 0 and the unescaped
// string; qwc_json_token: 0 and the raw text of the value (a number as
// written, true, null, [20, 60]; a string unescaped, without its quotes). Else -1.
int qwc_json_number(const char* json, const char* path, double* v);
int qwc_json_string(const char* json, const char* path, char* out, size_t out_sz);
int qwc_json_token(const char* json, const char* path, char* out, size_t out_sz);

#ifdef __cplusplus
}
#endif
#endif
