// quadwind fleet: many flights on threads, the one executor of the campaigns (quadwind
// sweep, on threads and MPI ranks) and of the Python package (Batch, sweep). Runs whose models
// can share the batched step (include/quadwind/batch.h: one model, or compatible models) fly
// in it; the others, and every run where the lanes are off, alone with qw_step.
//
// No run's arithmetic depends on the thread count, on the blocks the runs are taken in or on
// which runs fly beside it: whether the runs are batched is decided once for all of them (the
// options, and for a list the list itself), and a batched vehicle's bits are those of its
// lane width's class (widths 2, 4 and 8 give the same bits; width 1 gives qw_step's).
//
// Two forms:
//  - a stream of runs, each flown to its scenario's end with a result (qw_fleet_fly for a
//    list, qw_fleet_stream_start for runs handed out by the caller, block by block);
//  - a fleet of vehicles kept in memory (qw_fleet_new): stepped together n steps at a time,
//    with the models' own controllers or the caller's commands, read, reset.
// Link: -lquadwind_fleet -lquadwind -lpthread -lm.
#ifndef QUADWIND_FLEET_H
#define QUADWIND_FLEET_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "quadwind/batch.h"
#include "quadwind/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QW_FLEET_LANES 8          // options.lanes: the widest there is (no cap)
#define QW_FLEET_BLOCK 64         // a stream's runs a thread takes at once
#define QW_FLEET_THREADS_MAX 256

typedef struct qw_fleet_options {
  int threads;       // worker threads, 1 .. QW_FLEET_THREADS_MAX
  int lanes;         // the widest lane width: QW_FLEET_LANES the best the processor runs,
                     // 2 or 4 a cap; 0 or 1: every run alone with qw_step (width 1 is
                     // qw_step's bits, and slower)
  int width;         // 0: the width qw_batch_width_for picks within lanes; 1, 2, 4 or 8:
                     // that width, lanes aside (the processor must run it: qw_batch_widths)
  int block;         // a stream: the most runs a thread takes at once (0: QW_FLEET_BLOCK)
  atomic_int* stop;  // a stream: set non-zero to stop it (blocks in flight are dropped); NULL
} qw_fleet_options;

// threads 1, lanes QW_FLEET_LANES, width 0, block QW_FLEET_BLOCK, stop NULL
qw_fleet_options qw_fleet_defaults(void);

// the lane policy of a program's setting (quadwind reads QUADWIND_LANES): NULL or empty,
// QW_FLEET_LANES; else the number it starts with (0 where there is none), 0 for <= 1
int qw_fleet_lanes_parse(const char* text);

// what one run gave: QW_OK or the QW_DIV_* code that ended it, its steps, its time (where it
// diverged, for a diverged run), the command values clamped, its statistics (qw_stats_add
// after every step, as qwio_run adds them)
typedef qw_batch_result qw_fleet_result;

// ---------------------------------------------------------------- streams

// one run: a compiled model (runs of one model give the same pointer: they share a batch's
// copy) and a seed; id is the caller's
typedef struct qw_fleet_run {
  const qw_model* model;
  uint64_t seed;
  int64_t id;
} qw_fleet_run;

// 1 if some runs of the list would fly together: two of one model, or of two compatible
// models (qw_batch_compatible); 0 where every batch would hold one run (qw_fleet_fly then
// flies them alone: the same arithmetic as a batch of one at width 1, and sooner); -1 out of
// memory
int qw_fleet_gains(const qw_fleet_run* runs, int64_t n);

// fly runs[0..n-1] to their ends on o->threads threads; out[j] is run j's result. Batched
// where o allows it and qw_fleet_gains says so; runs whose models the batched step refuses
// (qw_batch_new) fly alone with qw_step. 0, 1 if o->stop stopped it (out incomplete), or -1
// with the reason in err (out of memory, a model not compiled).
int qw_fleet_fly(const qw_fleet_options* o, const qw_fleet_run* runs, int64_t n,
                 qw_fleet_result* out, char* err, size_t err_sz);

// runs handed out by the caller, block by block, on the stream's threads. Each callback is
// called on the thread named by `thread` (0 .. threads - 1), never two at once on one thread.
typedef struct qw_fleet_feed {
  // up to max runs into runs (their models valid until this thread's next take); the count,
  // or 0 when there are none left (the thread ends)
  int (*take)(void* ctx, int thread, qw_fleet_run* runs, int max);
  // a block's results, res[j] for runs[j]; non-zero ends the thread
  int (*done)(void* ctx, int thread, const qw_fleet_run* runs, const qw_fleet_result* res, int n);
  // the thread cannot fly (err says why: no memory for its blocks): it ends; may be NULL
  void (*fail)(void* ctx, int thread, const char* err);
  // the thread is done, whatever the reason; may be NULL
  void (*leave)(void* ctx, int thread);
  void* ctx;
} qw_fleet_feed;

typedef struct qw_fleet_stream qw_fleet_stream;

// start o->threads threads flying what feed hands out; the runs are batched where o allows
// (o->lanes >= 2 or o->width: the caller that knows no two runs will share a batch sets lanes
// 0), the runs of a block whose models the batched step refuses alone. *started: the threads
// that run. NULL with err if none could start.
qw_fleet_stream* qw_fleet_stream_start(const qw_fleet_options* o, const qw_fleet_feed* feed,
                                       int* started, char* err, size_t err_sz);
// wait for the threads and free the stream: 0, 1 if stopped, -1 with err if a thread failed
int qw_fleet_stream_join(qw_fleet_stream* s, char* err, size_t err_sz);

// ---------------------------------------------------------------- a fleet in memory

typedef struct qw_fleet qw_fleet;

// n vehicles, vehicle i of the compiled model ms[i] (copied; consecutive vehicles given the
// same pointer share one copy), reset from seeds (NULL: vehicle i from seed 1 + i). Where o
// allows it (o->lanes >= 2 or o->width) and every model is qw_batch_compatible with ms[0],
// each thread flies its share of the vehicles (consecutive ones) on the batched step while
// every vehicle is at the same step: "in lockstep" (where the batched step refuses the
// models, or has no memory, they fly alone). NULL with err (a model not compiled, out of
// memory).
qw_fleet* qw_fleet_new(const qw_model* const* ms, int n, const uint64_t* seeds,
                       const qw_fleet_options* o, char* err, size_t err_sz);
void qw_fleet_free(qw_fleet* f);

int qw_fleet_size(const qw_fleet* f);
const qw_model* qw_fleet_model_of(const qw_fleet* f, int i);  // NULL for i out of range
uint64_t qw_fleet_end(const qw_fleet* f, int i);  // vehicle i's scenario's steps
int qw_fleet_threads(const qw_fleet* f);
// the thread count from the next step on (vehicles in lockstep leave it: they fly on alone);
// 0, or -1 out of range
int qw_fleet_set_threads(qw_fleet* f, int threads);
// the lane width of the batched step in lockstep; 0 while the vehicles fly alone
int qw_fleet_width(const qw_fleet* f);

// reset from seeds[0..n-1]: every vehicle (mask NULL, which starts the lockstep again) or
// those with mask[i] non-zero (the others go on; all then fly alone). 0
int qw_fleet_reset(qw_fleet* f, const uint64_t* seeds, const unsigned char* mask);

// nsteps steps of every vehicle still flying and short of its scenario's end, with the
// models' own controllers (cmd NULL) or the caller's commands at `level`: n rows of `stride`
// doubles (at least qw_cmd_level_values), read at controller instants. 0
int qw_fleet_step(qw_fleet* f, int64_t nsteps, qw_cmd_level level, const double* cmd,
                  size_t stride);
// every vehicle to its end, on the models' own controllers. 0
int qw_fleet_finish(qw_fleet* f);

// Between steps each vehicle stands after the coming step's qw_step1: its sensed values,
// reference and ctrl_due are what that step's controller sees (the first half of qw_step;
// qw_step2 then flies it on). A diverged vehicle stands where it diverged.

// vehicle i as a qw_data (qw_batch_get's fields, then that qw_step1); QW_OK or -1
int qw_fleet_get(const qw_fleet* f, int i, qw_data* d);
// what vehicle i's flight gave so far; QW_OK or -1
int qw_fleet_result_of(const qw_fleet* f, int i, qw_fleet_result* r);

// every vehicle at once, into the arrays given (NULL: not wanted), row i for vehicle i
typedef struct qw_fleet_view {
  double* body;      // n x 13: position, velocity (earth NED, m, m/s), quaternion, body rates
  double* wind;      // n x 3: the wind at the vehicle, earth NED, m/s
  double* ref_pos;   // n x 3: the coming step's reference position, m
  double* ref_vel;   // n x 3: and velocity, m/s
  double* sensed;    // n x 13: what the coming step's controller senses (the body's order)
  double* time;      // n: s
  uint64_t* steps;   // n
  int32_t* code;     // n: 0, or the divergence code
  uint8_t* ended;    // n: 1 if diverged or at the scenario's end
} qw_fleet_view;

void qw_fleet_read(const qw_fleet* f, const qw_fleet_view* v);

#ifdef __cplusplus
}
#endif
#endif
