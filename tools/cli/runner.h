// Run one flight and write its folder: timeseries.csv, scenario.cfg, summary.json.
#ifndef QUADWIND_CLI_RUNNER_H
#define QUADWIND_CLI_RUNNER_H

#include <stddef.h>
#include <stdint.h>

#include "quadwind/quadwind.h"

typedef struct qwc_result {
  qw_stats stats;
  int diverged;        // QW_OK or a QW_DIV_* code
  double t_end;        // s
  uint64_t steps;
  double wall_s;
  char state[256];     // the state at divergence, for the message
} qwc_result;

// make a folder and its parents; 0 or -1 with a message
int qwc_mkdir_p(const char* path, char* err, size_t err_sz);

// fly m; out_dir NULL: statistics only, nothing written
int qwc_run(const qw_model* m, uint64_t seed, const char* out_dir, qwc_result* r, char* err,
            size_t err_sz);

// the wind onset: the earliest start of an enabled wind component (0 if none)
double qwc_wind_onset(const qw_model* m);

// write summary.json atomically (tmp + rename)
int qwc_write_summary(const char* dir, const qw_model* m, uint64_t seed, const qwc_result* r,
                      char* err, size_t err_sz);

// name of the scenario kind
const char* qwc_scenario_name(const qw_model* m);

// degrees
#define QWC_DEG 57.29577951308232
#endif
