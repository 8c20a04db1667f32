// The paper's study: hover and tracking, four aero cases each.
#ifndef QUADWIND_CLI_PAPER_H
#define QUADWIND_CLI_PAPER_H
#include <stdint.h>
#include <stdio.h>

#include "config.h"

typedef struct qwc_paper_opts {
  const char* out_dir;
  uint64_t seed;
  const char* const* sets;  // --set overrides applied to every run
  int n_sets;
  int plots;                // make figures and the report
} qwc_paper_opts;

// run the study; returns the process exit code
int qwc_paper(const qwc_paper_opts* o, FILE* out);
#endif
