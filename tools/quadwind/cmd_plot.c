// `quadwind plot`: figures and the report of a run or study folder (plot library).
#include <stdio.h>

#include "cmd.h"
#include "plot.h"

static const char* const usage_plot =
    "usage: quadwind plot DIR\n"
    "\n"
    "Draws the figures of a run folder (from quadwind run) or of a study folder\n"
    "(from quadwind paper) into DIR/figures/, with the gnuplot script of each\n"
    "figure beside it, and writes DIR/report.html and DIR/report.md. Needs gnuplot\n"
    "(apt-get install gnuplot-nox). docs/figures.md describes the figures.\n";

int qwc_cmd_plot(int argc, char** argv) {
  if (argc > 2 && qwc_is_help(argv[2])) return fputs(usage_plot, stdout), 0;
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
