// quadwind: quadcopter flight in wind shear, gusts and turbulence.
// Public API. Depends on libm only. Nothing here allocates inside a step.
#ifndef QUADWIND_H
#define QUADWIND_H

#include <stddef.h>
#include <stdint.h>

#include "quadwind/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QW_VERSION_STRING "0.1.0"

// ---------------------------------------------------------------- model

// the paper's vehicle, wind, controller and point-hover scenario
qw_model qw_model_default(void);

// set the paper's trajectory-tracking scenario on m
void qw_scenario_set_track(qw_model* m);

// set one of the paper's aero cases: "none", "flapping", "drag", "both"; 0 on success
int qw_aero_set_case(qw_aero* a, const char* name);

// name of the aero case a is in ("none", "flapping", "drag", "both")
const char* qw_aero_case_name(const qw_aero* a);

// validate m and fill m->derived; 0 on success, else -1 with the offending key
// (dotted, as in qw_param_set) and a message in err
int qw_model_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz);

// hand m the gridded wind field f (include/quadwind/field.h; not copied: it must outlive m
// and its copies) and turn wind.field on, or (f NULL) take it away and turn it off; f is
// checked first (qw_field_check). 0, or -1 with a message (m unchanged). Compile m after.
int qw_model_set_field(qw_model* m, const qw_field* f, char* err, size_t err_sz);

// ---------------------------------------------------------------- parameters by name

// parameter value types; QW_P_FLAGS: a choice by name whose index i is stored as its
// bits over consecutive int fields from offset (aero.case: bit 0 aero.flapping, bit 1 aero.drag)
typedef enum qw_ptype { QW_P_DOUBLE, QW_P_ANGLE, QW_P_INT, QW_P_BOOL, QW_P_ENUM, QW_P_FLAGS } qw_ptype;

// one named parameter of qw_model
typedef struct qw_param {
  const char* key;         // dotted key, e.g. "vehicle.mass"
  qw_ptype type;
  size_t offset;           // into qw_model
  int count;               // number of values (arrays: 3 or 4)
  const char* const* names;  // choice names, NULL-terminated (QW_P_ENUM, QW_P_FLAGS, QW_P_BOOL)
  const char* unit;        // unit at the edges (degrees for angles)
  double lo, hi;           // allowed range, in unit (checked by qw_model_compile)
  int lo_open;             // 1: value must be > lo, 0: >= lo
  const char* help;
  int own;                 // 1: the vehicles of a batch may each have their own value
                           // (qw_batch_compatible); 0: they share it
} qw_param;

// the table of all parameters, and its length
const qw_param* qw_params(int* count);

// find a parameter by key; NULL if unknown
const qw_param* qw_param_find(const char* key);

// set element idx of p from text (numbers in the unit p->unit, enums by name,
// bool as true/false/1/0); 0 on success, else -1 with a message
int qw_param_set_text(qw_model* m, const qw_param* p, int idx, const char* text,
                      char* err, size_t err_sz);

// set from a number given in p->unit (degrees for angles)
int qw_param_set_number(qw_model* m, const qw_param* p, int idx, double value,
                        char* err, size_t err_sz);

// read element idx of p as a number in p->unit (enums: their index)
double qw_param_get_number(const qw_model* m, const qw_param* p, int idx);

// p's values in m against the table's range of p (finite; a choice among its names; within
// lo and hi): the check qw_model_compile makes first, with its message; 0 or -1
int qw_param_check(const qw_model* m, const qw_param* p, char* err, size_t err_sz);

// apply "key=value" (value may be "a,b,c" or "[a,b,c]" for arrays); 0 on success
int qw_param_apply(qw_model* m, const char* assignment, char* err, size_t err_sz);

// ---------------------------------------------------------------- simulation

// the scenario's reference at time t (s): position (earth NED, m) and, if vel is not
// NULL, velocity (earth NED, m/s)
void qw_reference(const qw_scenario* s, double t, double pos[3], double vel[3]);
// its acceleration at t, earth NED, m/s^2 (what the SE(3) controller feeds forward)
void qw_reference_acc(const qw_scenario* s, double t, double acc[3]);

// reset d to the scenario's initial state, RNG seeded with seed; QW_OK, or
// QW_ERR_NOT_COMPILED if m has not been compiled (d is then zeroed and qw_step refuses it)
int qw_reset(const qw_model* m, qw_data* d, uint64_t seed);

// advance one step of m->scenario.dt (d reset by qw_reset on this m) with the model's own
// controller (controller.type); returns QW_OK, a QW_DIV_* code (the run has ended), or
// QW_ERR_NOT_COMPILED. The same as qw_step1, qw_control_builtin, qw_step2.
int qw_step(const qw_model* m, qw_data* d);

// ---------------------------------------------------------------- flying your own controller
// (docs/controllers.md). The model stays const: a controller's state lives with the caller
// or in d.

// first half of a step: the sensors (d->sensed), the scenario's reference (d->ref_pos,
// d->ref_vel) at d->time, and whether this step is a controller instant (d->ctrl_due);
// returns d->diverged
int qw_step1(const qw_model* m, qw_data* d);

// second half: at a controller instant, cmd (NULL: the model's own controller) is closed by
// the built-in loops below its level to rotor speeds, checked against the vehicle's limits
// and sent through controller.delay; between instants the last one is held (cmd unread).
// Then the rotors, the integration, the wind and the divergence checks. Returns as qw_step.
int qw_step2(const qw_model* m, qw_data* d, const qw_command* cmd);

// a controller: fill cmd (it arrives holding the last instant's command, d->cmd) from what d holds
// after qw_step1 (d->sensed, d->ref_pos, d->ref_vel, d->time);
// return 0, or non-zero to end the run (QW_DIV_COMMAND)
typedef int (*qw_control_fn)(const qw_model* m, qw_data* d, qw_command* cmd, void* user);

// one step flown by fn (called at controller instants only, with user)
int qw_step_with(const qw_model* m, qw_data* d, qw_control_fn fn, void* user);

// the model's own controller at this instant: cascade and indi give the scenario's reference as
// a position command; se3 gives a wrench; an open-loop scenario gives its rotor speeds.
// Call after qw_step1 at an instant; 0 on success
int qw_control_builtin(const qw_model* m, qw_data* d, qw_command* cmd);

// close cmd by the built-in loops from its level down to level `to` (<= cmd->level), on
// d->sensed; updates the loops' memory in d (call once per instant); 0, or -1 if cmd->level
// or `to` is out of range. out may be cmd.
int qw_control_lower(const qw_model* m, qw_data* d, const qw_command* cmd, qw_cmd_level to,
                     qw_command* out);

// name of a command level ("rotor", "wrench", "rates", "attitude", "velocity", "position";
// "unknown" out of range), and the level of a name (-1 if none): QW_CMD_LEVEL_LIST
const char* qw_cmd_level_name(qw_cmd_level level);
int qw_cmd_level_parse(const char* name);
// the count of values a command of `level` carries for the compiled model m (rotor: its
// rotor count; position: 7; the others: 4); 0 for a level out of range
int qw_cmd_level_values(const qw_model* m, qw_cmd_level level);

// describe a divergence code (QW_DIVERGENCE_LIST; "unknown" for a code not in it)
const char* qw_divergence_name(int code);
// a divergence code's name in the files ("" for QW_OK, "tilt", ...; NULL for a code not in
// the list), and the code of such a name (-1 if none)
const char* qw_divergence_code_name(int code);
int qw_divergence_parse(const char* name);

// the blade-flapping (flap) and drag parts of the aerodynamic force (0..2: earth NED, N) and
// moment (3..5: body FRD, N m) at d's state and airspeed (what timeseries.csv logs); zero for
// an effect that is off
void qw_aero_parts(const qw_model* m, const qw_data* d, double flap[6], double drag[6]);

// ---------------------------------------------------------------- statistics

void qw_stats_init(qw_stats* s);

// add the current sample of d if it lies in the model's window
void qw_stats_add(const qw_model* m, const qw_data* d, qw_stats* s);

double qw_stat_std(const qw_stat* s);  // sample standard deviation (one sample: 0; none: NaN)

// ---------------------------------------------------------------- more headers
// quadwind/wind.h   the wind field on its own (shear, gusts, turbulence, spectra)
// quadwind/mil.h    the MIL turbulence tables and formulas
// quadwind/util.h   random numbers, rotations, small dense linear algebra

#ifdef __cplusplus
}
#endif
#endif
