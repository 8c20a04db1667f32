// quadwind internal helpers (not installed)
#ifndef QUADWIND_INTERNAL_H
#define QUADWIND_INTERNAL_H

#include <math.h>
#include <stdio.h>

#include "quadwind/quadwind.h"
#include "quadwind/util.h"
#include "quadwind/wind.h"  // the wind pipeline (src/wind.c)

// in a compile function with (key, key_sz, err, err_sz): name the key, format the
// message, return -1
#define QW_FAIL(k, ...)                                    \
  do {                                                     \
    if (key) snprintf(key, key_sz, "%s", k);               \
    if (err) snprintf(err, err_sz, __VA_ARGS__);           \
    return -1;                                             \
  } while (0)

// a function of another file that the single step inlines (the link-time optimiser does): hidden,
// so that the shared library's copy cannot be replaced at link time
#if defined(__clang__)
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden")))
#elif defined(__GNUC__)  // gcc wants always_inline on an inline definition (here external)
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden"))) inline
#else
#define QW_HOT_EXTERN
#endif

#define QW_PI 3.14159265358979323846
#define QW_DEG (QW_PI / 180.0)

static inline double qw_clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

static inline double qw_sq(double x) { return x * x; }

// ---------------------------------------------------------------- scalar entry points
// (the stages themselves are static inline functions over lanes, src/stage.h; these are
// their single-vehicle entry points and the per-vehicle work beside them; tests call them)

// state derivative of the rigid body for the derived.n_rotor rotor speeds omega and wind w
void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db);

// forces (earth NED, N) and moments (body FRD, N m) of flapping and drag
void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double airspeed[3],
                    double force_e[3], double moment_b[3]);

// rotor thrust U1 and moments U2..U4 for the derived.n_rotor rotor speeds omega
void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]);

// derived.n_rotor rotor speeds for thrust U1 and moments U2..U4 within the rotors' limits
// (saturation: yaw given up first, then roll/pitch; docs/model.md, "Rotors and mixer")
void qw_mixer_solve(const qw_model* m, const double u[4], double* omega);

// INDI rate loop (src/control_indi.c): thrust and body rates to thrust and moments
void qw_indi_rates(const qw_model* m, qw_data* d, const double* in, double* out);
// its filter's transition over h seconds (natural frequency f_cut Hz, damping zeta)
void qw_indi_filter_phi(double f_cut, double zeta, double h, double phi[2][2]);

// geometric SE(3) tracking (src/control_se3.c): the reference at d->time to a wrench
void qw_se3_update(const qw_model* m, qw_data* d, double wrench[4]);

// the reference's acceleration at t, earth NED, m/s^2 (src/reference.c)
void qw_reference_acc(const qw_scenario* s, double t, double acc[3]);

// control interface (src/control.c): at an instant, the command (the model's own for cmd
// NULL, or cmd) checked and closed to d->omega_ctrl (QW_OK or QW_DIV_COMMAND); then every
// step, d->omega_cmd through the delay
int qw_control_run(const qw_model* m, qw_data* d, const qw_command* cmd);
int qw_control_apply(const qw_model* m, qw_data* d, const qw_command* cmd);
// the check of qw_control_apply alone: c's values finite, then within the vehicle's limits
// (clamped and counted in d, or QW_DIV_COMMAND with the fault in d)
int qw_control_check(const qw_model* m, qw_data* d, qw_command* c);
void qw_control_delay(const qw_model* m, qw_data* d);

// sensors (src/sensors.c): reset with the run's seed; d->sensed from the state at d->time;
// the true-state path alone
void qw_sensors_reset(const qw_model* m, qw_data* d, uint64_t seed);
void qw_sensors_update(const qw_model* m, qw_data* d);
void qw_sensors_truth(const qw_model* m, qw_data* d);

#endif
