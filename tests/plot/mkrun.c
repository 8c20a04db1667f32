// qwp_mkrun: sample run and study folders, and the plot/report calls, by hand
// (the real tool is `quadwind`; this is for developing and checking the figures).
//   qwp_mkrun run DIR hover|track none|flapping|drag|both [duration_s] [seed]
//   qwp_mkrun study DIR [duration_s] [seed]
//   qwp_mkrun plot DIR        (qwp_plot_dir: a run or a study folder)
//   qwp_mkrun report DIR      (qwp_report_write)
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/plot.h"
#include "quadwind/quadwind.h"
#include "sample.h"

int main(int argc, char** argv) {
  char err[1024] = "";
  int rc = 1;
  if (argc >= 5 && strcmp(argv[1], "run") == 0) {
    double dur = argc > 5 ? atof(argv[5]) : 60.0;
    unsigned long long seed = argc > 6 ? strtoull(argv[6], NULL, 10) : 1;
    rc = qwp_sample_run(argv[2], argv[3], argv[4], dur, seed, err, sizeof err) == 0 ? 0 : 1;
  } else if (argc >= 3 && strcmp(argv[1], "study") == 0) {
    double dur = argc > 3 ? atof(argv[3]) : 60.0;
    unsigned long long seed = argc > 4 ? strtoull(argv[4], NULL, 10) : 1;
    rc = qwp_sample_study(argv[2], dur, seed, err, sizeof err) == 0 ? 0 : 1;
  } else if (argc == 3 && strcmp(argv[1], "plot") == 0) {
    int r = qwp_plot_dir(argv[2], err, sizeof err);
    rc = r == 0 ? 0 : r == QWP_PLOT_NO_GNUPLOT ? 2 : 1;
  } else if (argc == 3 && strcmp(argv[1], "report") == 0) {
    rc = qwp_report_write(argv[2], QW_VERSION_STRING, err, sizeof err) == 0 ? 0 : 1;
  } else {
    fprintf(stderr, "usage: qwp_mkrun run DIR SCENARIO CASE [duration] [seed]\n"
                    "       qwp_mkrun study DIR [duration] [seed]\n"
                    "       qwp_mkrun plot DIR | report DIR\n");
    return 2;
  }
  if (rc != 0) fprintf(stderr, "qwp_mkrun: %s\n", err);
  return rc;
}
