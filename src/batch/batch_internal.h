// The batched step's internals (src/batch/batch.c, src/batch/batch_kernel.h): the structure of arrays
// and what the kernels of each width share. Not installed.
#ifndef QUADWIND_BATCH_INTERNAL_H
#define QUADWIND_BATCH_INTERNAL_H

#include <string.h>

#include "internal.h"
#include "quadwind/batch.h"
#include "wind/wind_stage.h"

// the rows of the structure of arrays, each b->np doubles (vehicle j at row[j]), as
// X(name, rows): a group's rows are the fields of its stage struct (src/stage.h) in order,
// so a chunk loads a group into the struct row by row
#define QB_ROW_LIST(X)                                                                       \
  X(BODY, 13)               /* qs_body: position, velocity (earth NED), quaternion, rates */ \
  X(OMEGA, QW_ROTOR_MAX)    /* rotor speeds applied, rad/s */                                \
  X(OMEGA_CMD, QW_ROTOR_MAX)  /* commanded (after the delay), rad/s */                       \
  X(OMEGA_CTRL, QW_ROTOR_MAX) /* the controller's, rad/s */                                  \
  X(EULER, 3)               /* roll, pitch, yaw, rad */                                      \
  X(VPID, 9)                /* qs_pid x 3: velocity PIDs */                                  \
  X(RPID, 9)                /* qs_pid x 3: rate PIDs */                                      \
  X(TRACE, 13)              /* qs_trace: the loops' commands */                              \
  X(INDI, 12)               /* qs_indi: INDI filters */                                      \
  X(SENSE, 16)              /* sensors on: what the controller sees, qs_sensed's first 16 */ \
  X(CMD, QW_CMD_MAX)        /* the last instant's command as checked (qw_data.cmd.v) */     \
  X(VPREV, 3)               /* the velocity at the last step's start (the accelerometer's) */ \
  X(SHEAR, 3)               /* outputs of the last step: shear, earth NED, m/s */            \
  X(GUST, 3)                /* gusts, earth NED, m/s */                                      \
  X(FIELD, 3)               /* the gridded field's wind, earth NED, m/s */                   \
  X(HELD, 3)                /* the wind held over a step, earth NED, m/s */                  \
  X(SPEED, 1)               /* V of the turbulence filters this step, m/s */                 \
  X(H, 1)                   /* height at the step's start, m */                              \
  X(LOGH, 3)                /* the shear's log cache: h0, 1/h0, ln h0 */                     \
  X(GDIST, QW_GUST_MAX)     /* distance flown since each gust of the schedule began, m */    \
  X(TURB, 3)                /* turbulence in its axes (u, v, w), m/s */                      \
  X(TEARTH, 3)              /* turbulence in earth NED, m/s */                               \
  X(ST, 28)                 /* statistics: 7 x (mean, m2, min, max) (qs_stat_sample) */      \
  X(RNG, 6)                 /* qw_rng: s[0..3] (their bits), spare, has_spare (1 or 0) */    \
  X(ALIVE, 1)               /* 1 flying, 0 diverged */                                       \
  X(DELAY, 0)               /* the delay line: controller.delay x QW_ROTOR_MAX */

#define QB_ROW_ENUM_(name, n) QB_##name, QB_##name##_LAST_ = QB_##name + (n) - 1,
enum { QB_ROW_LIST(QB_ROW_ENUM_) QB_FIELDS = QB_DELAY };
#undef QB_ROW_ENUM_

// the batch
struct qw_batch {
  qw_model m;             // the batch's own copy of its first vehicle's model: what every
                          // vehicle shares is read from it (qw_batch_compatible)
  qw_model* models;       // the distinct models, copied (models[0] is m)
  qw_data* inits;         // each one's start from seed 0: a benign state for a lane that
                          // does not fly (diverged, or padding)
  int nmodels;
  int* mi;                // per vehicle: its model, models[mi[j]]
  double* par;            // many models at a width over 1: each chunk's lanes' values (qs_par
                          // with lanes, src/stage.h), a block a chunk; else NULL (the models'
                          // own derived.par, read as they are)
  int par_each;           // the lanes read b->par
  size_t par_step;        // doubles from a chunk's block to the next's (0: one block for all)
  int n, np, width;       // vehicles, rows' length (n rounded up to 8), lane width
  int stride;             // doubles from a row to the next: np, or np + 8 where np's lines are
                          // even (an odd count of cache lines: a chunk's rows fill every set)
  int nrows;              // rows allocated
  double* soa;            // nrows x stride
  qw_data* lane;          // per vehicle: its cold state (turbulence filters, counters; its
                          // generator is in the rows) and, once it diverged, its state there
  qw_batch_result* res;   // per vehicle
  // shared by every vehicle (lockstep)
  uint64_t step;
  double time;
  int ctrl_count, ctrl_due;
  int vpid_primed, rpid_primed, indi_primed;  // the loops hold a previous measurement
  int turb_started;       // the turbulence has begun (at the step's start)
  int turb_live_end;      // it has by the step's end
  int held_live;          // the held wind is live
  int mean_final;         // the mean wind changes no more (qs_mean_final)
  int vector_turb;        // the paper's Dryden with explicit parameters: in the kernel
  int lane_sense;         // sensors on: each vehicle's sensors step by step (src/sensors.c)
  int delay_head;
  int alive;              // vehicles still flying
  double ref_pos[3], ref_vel[3], ref_acc[3];  // the reference at the step's start, earth NED
  qw_cmd_level cmd_level;  // the last instant's command's (its values: QB_CMD)
  qs_wplan plan;          // the mean wind at the step's stage times (qs_wind_plan)
  double gust_end[3];     // the time-domain gusts at the step's end, earth NED, m/s
  // statistics: the window's samples so far (the same for every vehicle flying)
  double stats_n, stats_t0, stats_t1;
  int stats_due;          // this step's end is in the window
  double stats_n_next;    // stats_n after this step's sample
  double stats_ref[3];    // the reference at the step's end, earth NED, m
};

// vehicle j's model (j < n), or the first (padding)
static inline const qw_model* qb_model_of(const qw_batch* b, int j) {
  return j < b->n ? &b->models[b->mi[j]] : &b->m;
}

static inline double* qb_row(const qw_batch* b, int f) { return b->soa + (size_t)f * (size_t)b->stride; }

// vehicle j's generator from its rows, and into them
static inline void qb_rng_get(const qw_batch* b, int j, qw_rng* r) {
  for (int k = 0; k < 4; k++) memcpy(&r->s[k], qb_row(b, QB_RNG + k) + j, sizeof r->s[k]);
  r->spare = qb_row(b, QB_RNG + 4)[j];
  r->has_spare = qb_row(b, QB_RNG + 5)[j] != 0.0;
}
static inline void qb_rng_put(qw_batch* b, int j, const qw_rng* r) {
  for (int k = 0; k < 4; k++) memcpy(qb_row(b, QB_RNG + k) + j, &r->s[k], sizeof r->s[k]);
  qb_row(b, QB_RNG + 4)[j] = r->spare;
  qb_row(b, QB_RNG + 5)[j] = r->has_spare ? 1.0 : 0.0;
}

// what the kernel is asked: the command level and values (NULL: the built-in controller)
typedef struct qb_cmd {
  const double* v;
  size_t stride;
  qw_cmd_level level;
} qb_cmd;

// the kernels: one step of vehicles [j0, j1) (multiples of the width); shared state is
// read from b and updated by the caller (src/batch/batch.c)
void qb_step_w1(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w2(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w4(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w8(qw_batch* b, int j0, int j1, const qb_cmd* c);
// the same with each lane its own values (a batch of many models, qs_par's lanes in b->par)
void qb_step_w2_lanes(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w4_lanes(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w8_lanes(qw_batch* b, int j0, int j1, const qb_cmd* c);

// per-vehicle work the kernels hand to scalar code (src/batch/batch.c)
void qb_lane_turb(qw_batch* b, int j);                        // turbulence step or onset
int qb_lane_check(qw_batch* b, int j, qw_command* c);         // the command check
void qb_lane_benign(const qw_batch* b, int j, qw_cmd_level level, qw_command* q);
// end vehicle j's flight with code after `steps` steps (its lane then flies on masked)
void qb_lane_diverged(qw_batch* b, int j, int code, uint64_t steps);
// vehicle values p into lane `lane` of a block of qs_par at `width` (src/batch/batch_params.c)
void qb_params_fill(const qw_step_par* p, double* block, int lane, int width);
// the lanes' own values, lane by lane (qs_ctx.lp) for the chunk at j
void qb_lane_pars(const qw_batch* b, int j, int width, const qw_step_par** lp);

#endif
