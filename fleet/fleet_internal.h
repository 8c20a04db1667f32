// quadwind fleet, what its files share: one run alone, a batch to its end, a block of runs
// grouped into batches (flight.c), used by the streams (stream.c) and, for the lane policy,
// by the fleet in memory (lockstep.c).
#ifndef QUADWIND_FLEET_INTERNAL_H
#define QUADWIND_FLEET_INTERNAL_H

#include "quadwind/fleet.h"
#include "quadwind/quadwind.h"

// 1 if the runs fly on the batched step (a width asked, or the lanes on within their cap)
int qf_batched(const qw_fleet_options* o);
// the lane width of a batch of n
int qf_width(const qw_fleet_options* o, int n);
// steps of m's whole flight (scenario.duration / dt, as qwio_run counts them)
uint64_t qf_steps(const qw_model* m);
// 1 once *stop is set (stop may be NULL)
int qf_stopping(atomic_int* stop);

// one run alone with qw_step, as qwio_run flies it; 0, or 1 if *stop was set (r incomplete)
int qf_fly_one(const qw_model* m, uint64_t seed, atomic_int* stop, qw_fleet_result* r);
// every vehicle of b from seeds to the end; r[j] vehicle j's result; 0, or 1 if stopped
int qf_fly_batch(qw_batch* b, const uint64_t* seeds, atomic_int* stop, qw_fleet_result* r);

// a thread's room for a block of up to cap runs
typedef struct qf_scratch {
  int cap;
  int* cls;              // run -> the first run of its class
  uint64_t* key;         // run -> its model's qw_batch_key (first runs of a class)
  int* order;            // one class's runs, in block order
  const qw_model** ms;   // their models
  uint64_t* seeds;       // their seeds
  qw_fleet_result* cres; // their results
  qw_fleet_result* res;  // the block's results, run by run
} qf_scratch;

int qf_scratch_init(qf_scratch* s, int cap);  // 0, or -1 out of memory
void qf_scratch_free(qf_scratch* s);

// the k runs of a block to their ends into s->res: each class of runs that can share a
// batch (one model, or compatible models) as one batch where batched (a class the batched
// step refuses run by run), else each run alone; 0, or 1 if stopped
int qf_fly_block(const qw_fleet_options* o, int batched, qf_scratch* s, const qw_fleet_run* runs,
                 int k);

#endif
