// `quadwind plot`: figures and the report of a run or study folder (plot library).
#include <stdio.h>

#include "cmd.h"
#include "quadwind/plot.h"
#include "quadwind/viewer.h"
#include "qwio_util.h"

static const char* const usage_plot =
    "usage: quadwind plot DIR\n"
    "\n"
    "Draws the figures of a run folder (from quadwind run) or of a study folder\n"
    "(from quadwind paper) into DIR/figures/, with the gnuplot script of each\n"
    "figure beside it, and writes DIR/report.html and DIR/report.md. Needs gnuplot\n"
    "(apt-get install gnuplot-nox). docs/figures.md describes the figures.\n";

int qwt_cmd_plot(int argc, char** argv) {
  qwt_args a;
  int rc = qwt_args_get(argc, argv, "plot", "DIR", usage_plot, NULL, &a);
  if (rc >= 0) return rc;
  if (!a.file) {
    fprintf(stderr, "quadwind plot: one run, study or campaign folder is needed (see quadwind help plot)\n");
    return 2;
  }
  const char* dir = a.file;
  char err[1024];
  rc = qwp_plot_dir(dir, err, sizeof err);
  if (rc != 0) {
    fprintf(stderr, "quadwind plot: %s\n", err);
    return 2;
  }
  if (qwp_report_write(dir, QW_VERSION_STRING, err, sizeof err)) {
    fprintf(stderr, "quadwind plot: report: %s\n", err);
    return 2;
  }
  char viewer[QWIO_PATH];
  const int has_viewer = qwio_join(viewer, sizeof viewer, dir, QWP_VIEWER_PAGE) == 0 &&
                         qwio_exists(viewer);
  printf("figures in %s/figures/, report in %s/report.html%s%s\n", dir, dir,
         has_viewer ? ", viewer in " : "", has_viewer ? viewer : "");
  return 0;
}
