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

// validate m and fill m->der; 0 on success, else -1 with the offending key
// (dotted, as in qw_param_set) and a message in err
int qw_model_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz);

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

// apply "key=value" (value may be "a,b,c" or "[a,b,c]" for arrays); 0 on success
int qw_param_apply(qw_model* m, const char* assignment, char* err, size_t err_sz);

// ---------------------------------------------------------------- simulation

// the scenario's reference at time t (s): position (earth NED, m) and, if vel is not
// NULL, velocity (earth NED, m/s)
void qw_reference(const qw_scenario* s, double t, double pos[3], double vel[3]);

// reset d to the scenario's initial state, RNG seeded with seed; QW_OK, or
// QW_ERR_NOT_COMPILED if m has not been compiled (d is then zeroed and qw_step refuses it)
int qw_reset(const qw_model* m, qw_data* d, uint64_t seed);

// advance one step of m->scn.dt (d reset by qw_reset on this m); returns QW_OK, a QW_DIV_*
// code (the run has ended), or QW_ERR_NOT_COMPILED
int qw_step(const qw_model* m, qw_data* d);

// describe a divergence code
const char* qw_divergence_name(int code);

// ---------------------------------------------------------------- statistics

void qw_stats_init(qw_stats* s);

// add the current sample of d if it lies in the model's window
void qw_stats_add(const qw_model* m, const qw_data* d, qw_stats* s);

double qw_stat_std(const qw_stat* s);  // sample standard deviation

// ---------------------------------------------------------------- building blocks
// (exposed for tests and for users who embed single models)

// the wind field: quadwind/wind.h; the MIL turbulence tables: quadwind/mil.h

// random numbers
void qw_rng_seed(qw_rng* r, uint64_t seed);
uint64_t qw_rng_next(qw_rng* r);
double qw_rng_uniform(qw_rng* r);   // [0, 1)
double qw_rng_normal(qw_rng* r);    // N(0, 1)

// rotation: paper's R_b^e (earth to body) from roll, pitch, yaw
void qw_dcm_earth_to_body(double roll, double pitch, double yaw, double R[3][3]);
void qw_quat_from_euler(double roll, double pitch, double yaw, double q[4]);
void qw_quat_to_euler(const double q[4], double euler[3]);
void qw_quat_to_dcm(const double q[4], double R[3][3]);  // body to earth

// state derivative of the rigid body for the der.n_rotor rotor speeds omega and wind w
void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db);

// forces (earth NED, N) and moments (body FRD, N m) of flapping and drag
void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double airspeed[3],
                    double force_e[3], double moment_b[3]);

// der.n_rotor rotor speeds for thrust U1 and moments U2..U4 within the rotors' limits
// (saturation: yaw given up first, then roll/pitch; docs/model.md, "Rotors and mixer")
void qw_mixer_solve(const qw_model* m, const double u[4], double* omega);

// controller: from state and reference to rotor speed commands
void qw_controller_update(const qw_model* m, qw_data* d);

#ifdef __cplusplus
}
#endif
#endif
