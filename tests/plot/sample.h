// Sample run and study folders for the plot/report tests: a real simulation
// with the library, written by the io library's run output (qwio_run), as the
// tool writes them.
#ifndef QWP_SAMPLE_H
#define QWP_SAMPLE_H

#include <stddef.h>
#include <stdint.h>

// simulate scenario ("hover" or "track") with aero case ("none", "flapping",
// "drag", "both") for duration s and write dir/timeseries.csv, summary.json and
// scenario.cfg (dir is created); 0 on success, else -1 with a message
int qwp_sample_run(const char* dir, const char* scenario, const char* aero_case,
                   double duration, uint64_t seed, char* err, size_t err_sz);

// the eight runs dir/{hover,track}/{none,flapping,drag,both}/ plus
// dir/paper_table.csv and dir/paper_table.md; 0 on success
int qwp_sample_study(const char* dir, double duration, uint64_t seed, char* err, size_t err_sz);

#endif
