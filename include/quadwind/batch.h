// quadwind batched step: many vehicles of one model flown together, in lockstep, as lanes
// of 8 (AVX-512), 4 (AVX2), 2 (SSE2 or NEON, every 64-bit target) or 1 double (scalar), the
// width chosen at run time from what the processor offers (docs/performance.md, "Batched
// step"). Each vehicle has its own seed
// and state; every vehicle's flight equals the same seed flown alone with qw_step (to the
// vector maths' error bound at widths 4 and 8, bit for bit at width 1). A vehicle that
// diverges stops alone: its result and state are kept and its lane flies on masked.
// The batch allocates once, in qw_batch_new; nothing is allocated by a step.
#ifndef QUADWIND_BATCH_H
#define QUADWIND_BATCH_H

#include <stddef.h>
#include <stdint.h>

#include "quadwind/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct qw_batch qw_batch;

// lane widths this build and this processor can run, as a bit set (bit w: width w); the
// environment is not read (a program may cap the width it asks for, as quadwind does with
// QUADWIND_LANES)
int qw_batch_widths(void);
// the widest of them
int qw_batch_best_width(void);
// the width that flies n vehicles soonest (a chunk of lanes costs the same however few of
// its lanes fly), from the widths' measured speeds; only among the vector widths the
// processor has, up to max_width (0: no cap), so that the choice never changes a result
// (widths 2, 4 and 8 give the same bits; width 1 gives qw_step's). qw_batch_new's width 0 is
// qw_batch_width_for(n, 0). 1 only where no vector width runs within the cap (max_width 1):
// flying one by one with qw_step is then the same and sooner.
int qw_batch_width_for(int n, int max_width);

// n vehicles of the compiled model m (copied: the caller's model may change or go) at lane
// width `width` (0: qw_batch_width_for(n); else 1, 2, 4 or 8, which the processor must
// support). NULL on failure, with the reason in err (a model not compiled, a width the
// processor lacks, out of memory). Every controller flies in the batch, in the vector
// kernel (the cascade, SE(3), INDI); with the sensors on, the sensors run vehicle by vehicle
// through the scalar code and the kernel's controller reads their readings.
qw_batch* qw_batch_new(const qw_model* m, int n, int width, char* err, size_t err_sz);
// n vehicles each of its own compiled model, ms[j] for vehicle j (the same pointer may be
// given to many; each distinct one is copied): the points of a sweep flown together. Every
// model must be qw_batch_compatible with ms[0]; each vehicle's flight is then the one it has
// in a batch of its model alone, bit for bit at the same width. NULL on failure, as
// qw_batch_new, naming the first vehicle whose model does not fit.
qw_batch* qw_batch_new_each(const qw_model* const* ms, int n, int width, char* err, size_t err_sz);
// 1 if vehicles of the compiled models a and b can fly in one batch: they differ only in
// values each vehicle may have of its own (docs/performance.md, "Parameter points in a
// batch": the vehicle's mass, inertia, arm, rotor constants and limits, flapping and drag;
// air density and gravity; the shear's speed, height, roughness, direction, exponent and
// vertical wind; the turbulence's intensities, lengths, severity and speed bounds; every
// controller gain and limit; the yaw command, initial state and divergence bounds; the
// sensors' noise). The rest (the scenario's timing and reference, the gust schedule, which
// models and controller are on, the rotor layout, the delay) must be the same. 0 otherwise.
int qw_batch_compatible(const qw_model* a, const qw_model* b);
// of two compiled models, the key of the first parameter they must share and do not (as
// qw_params names it; "vehicle.motor_tau" where one has a rotor lag and the other none), or
// NULL where they may fly in one batch
const char* qw_batch_difference(const qw_model* a, const qw_model* b);
// a 64-bit digest of what qw_batch_compatible compares: compatible models have equal keys
// (models with equal keys still need qw_batch_compatible), for grouping many points quickly
uint64_t qw_batch_key(const qw_model* m);
void qw_batch_free(qw_batch* b);

int qw_batch_size(const qw_batch* b);   // n
int qw_batch_width(const qw_batch* b);  // the lane width in use
const qw_model* qw_batch_model(const qw_batch* b);  // vehicle 0's
// vehicle i's model (NULL for an i out of range)
const qw_model* qw_batch_model_of(const qw_batch* b, int i);
// memory per vehicle: its rows, its cold state (a qw_data), its result and, in a batch of
// many models, its parameters, bytes; constant in the flight's duration. Each distinct model
// adds a qw_model and a qw_data once.
size_t qw_batch_bytes_per_vehicle(const qw_batch* b);

// every vehicle to its start from seeds[0..n-1] (qw_reset's state for each seed); the
// statistics restart. QW_OK.
int qw_batch_reset(qw_batch* b, const uint64_t* seeds);

// one step of every vehicle still flying, with the model's own controller; returns the
// number still flying after it
int qw_batch_step(qw_batch* b);

// 1 if the next step is a controller instant (the command given to qw_batch_step_cmd is
// read only then)
int qw_batch_ctrl_due(const qw_batch* b);

// one step with the vehicles' own commands at one level (qw_cmd_level): cmd holds n rows of
// `stride` doubles (stride >= the level's values; QW_CMD_MAX for qw_command.v), read at
// controller instants, checked as qw_step2 checks a command (a value not finite, or past a
// limit with controller.on_limit stop, ends that vehicle's flight with QW_DIV_COMMAND).
// Returns the number still flying.
int qw_batch_step_cmd(qw_batch* b, qw_cmd_level level, const double* cmd, size_t stride);

// time and steps of the batch (every vehicle still flying is at them)
double qw_batch_time(const qw_batch* b);
uint64_t qw_batch_steps(const qw_batch* b);

// the state of vehicle i as a qw_data: its state now, or where it diverged. The fields the
// step keeps (body, rotors, controller memory, wind state, outputs euler, wind and airspeed)
// are filled; d->sensed is what the controller saw at the last step's start, as qw_step's
// (the true state and its specific force, or with sensors.enabled the vehicle's own
// readings); d->cmd is the last instant's command as qw_step keeps it (the model's own, or
// the one given to qw_batch_step_cmd, as checked). A vehicle so taken flies on with qw_step
// exactly as it would have alone. QW_OK, or -1 for an i out of range.
int qw_batch_get(const qw_batch* b, int i, qw_data* d);

// what one vehicle's flight gave so far
typedef struct qw_batch_result {
  int diverged;     // QW_OK, or the QW_DIV_* code that ended its flight
  uint64_t steps;   // steps flown
  double time;      // s (where it diverged, for a diverged vehicle)
  uint64_t n_clamped;  // command values clamped to the vehicle's limits
  qw_stats stats;   // qw_stats_add after every step, as a campaign's flight adds them
} qw_batch_result;

int qw_batch_result_of(const qw_batch* b, int i, qw_batch_result* r);

// the state of every vehicle as structure-of-arrays rows of at least n doubles, for
// readers that want all vehicles at once (the Python package): row k of field f at
// qw_batch_row(b, f, k), NULL for a k out of range. Valid until qw_batch_free; read between
// steps only. A diverged vehicle's entries are its lane's, not its state (qw_batch_get).
typedef enum qw_batch_field {
  QW_BF_POS = 0,    // 3 rows: earth NED, m
  QW_BF_VEL,        // 3 rows: earth NED, m/s
  QW_BF_QUAT,       // 4 rows: body to earth (w, x, y, z)
  QW_BF_RATE,       // 3 rows: body FRD, rad/s
  QW_BF_OMEGA,      // n_rotor rows: rad/s
  QW_BF_EULER,      // 3 rows: roll, pitch, yaw, rad
  QW_BF_ALIVE,      // 1 row: 1 while flying, 0 once diverged
  QW_BF_SHEAR,      // 3 rows: wind shear at the last step's end, earth NED, m/s
  QW_BF_GUST,       // 3 rows: gusts, earth NED, m/s
  QW_BF_TURB,       // 3 rows: turbulence, earth NED, m/s (0 before its onset); the wind is
                    // shear + gust + turb, added in that order
  QW_BF_COUNT
} qw_batch_field;

const double* qw_batch_row(const qw_batch* b, qw_batch_field f, int k);

#ifdef __cplusplus
}
#endif
#endif
