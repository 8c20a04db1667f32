// quadwind plot: figures (gnuplot) and the study report, the library
// quadwind_plot on top of quadwind_io (plot/figures.c, plot/report.c).
// See docs/figures.md. Reads the run folder files of docs/output.md.
#ifndef QWP_PLOT_H
#define QWP_PLOT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// returned when gnuplot is not on the PATH (the scripts are still written)
#define QWP_PLOT_NO_GNUPLOT 1

// Plot one run folder: reads run_dir/timeseries.csv and run_dir/summary.json,
// writes run_dir/figures/<name>.png and, beside each, <name>.gp (one gnuplot
// process runs them all). 0 on success; QWP_PLOT_NO_GNUPLOT with a message in
// err if gnuplot is not on the PATH; -1 with a message on other errors.
int qwp_plot_run(const char* run_dir, char* err, size_t err_sz);

// Plot the paper study folder: every run folder study_dir/{hover,track}/
// {none,flapping,drag,both}/ (as qwp_plot_run) and the four-case overlays into
// study_dir/figures/. Runs the gnuplot processes in parallel (one per run
// folder, one per scenario's overlays). Missing run folders are skipped and
// reported as an error (-1) after the rest is plotted. Returns as qwp_plot_run.
int qwp_plot_study(const char* study_dir, char* err, size_t err_sz);

// qwp_plot_study if dir is a study folder (has paper_table.csv or hover/ or
// track/), else qwp_plot_run. Returns as they do.
int qwp_plot_dir(const char* dir, char* err, size_t err_sz);

// Write study_dir/report.html (static, relative links only) and report.md: the
// study table beside the paper's figures, every figure that exists, each run's
// summary, scenario parameters (scenario.cfg), seed and version. A run folder
// (summary.json, no paper_table.csv) gets a single-run report. 0 on success,
// else -1 with a message in err.
int qwp_report_write(const char* study_dir, const char* version, char* err, size_t err_sz);

// ---------------------------------------------------------------- figure lists

// one figure: dir/figures/<name>.png, made by dir/figures/<name>.gp
typedef struct qwp_figure {
  const char* name;     // file stem
  int width, height;    // pixels
  const char* caption;  // one line, for the report
} qwp_figure;

// the figures of a run folder, and of a study folder's own figures/ (overlays)
const qwp_figure* qwp_plot_run_figures(int* count);
const qwp_figure* qwp_plot_study_figures(int* count);

// the study's scenarios and aero cases, in folder order
extern const char* const qwp_study_scenarios[2];  // "hover", "track"
extern const char* const qwp_study_cases[4];      // "none", "flapping", "drag", "both"

#ifdef __cplusplus
}
#endif
#endif
