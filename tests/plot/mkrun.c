// qwc_mkrun: write sample run or study folders for trying the plots by hand.
//   qwc_mkrun run DIR hover|track none|flapping|drag|both [duration_s] [seed]
//   qwc_mkrun study DIR [duration_s] [seed]
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sample.h"

int main(int argc, char** argv) {
  char err[512] = "";
  if (argc >= 5 && strcmp(argv[1], "run") == 0) {
    double dur = argc > 5 ? atof(argv[5]) : 60.0;
    unsigned long long seed = argc > 6 ? strtoull(argv[6], NULL, 10) : 1;
    if (qwc_sample_run(argv[2], argv[3], argv[4], dur, seed, err, sizeof err) == 0) return 0;
  } else if (argc >= 3 && strcmp(argv[1], "study") == 0) {
    double dur = argc > 3 ? atof(argv[3]) : 60.0;
    unsigned long long seed = argc > 4 ? strtoull(argv[4], NULL, 10) : 1;
    if (qwc_sample_study(argv[2], dur, seed, err, sizeof err) == 0) return 0;
  } else {
    fprintf(stderr, "usage: qwc_mkrun run DIR SCENARIO CASE [duration] [seed]\n"
                    "       qwc_mkrun study DIR [duration] [seed]\n");
    return 2;
  }
  fprintf(stderr, "qwc_mkrun: %s\n", err);
  return 1;
}
