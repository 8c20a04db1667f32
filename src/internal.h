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

// a hot helper inlined at every call (the stages of a step)
// (a function of another file too: then hidden, so that the shared library's copy cannot
// be replaced at link time, and inlined by the link-time optimiser)
#if defined(__clang__)
#define QW_ALWAYS_INLINE __attribute__((always_inline))
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden")))
#elif defined(__GNUC__)  // gcc wants always_inline on an inline definition (here external)
#define QW_ALWAYS_INLINE __attribute__((always_inline))
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden"))) inline
#else
#define QW_ALWAYS_INLINE
#define QW_HOT_EXTERN
#endif

#define QW_PI 3.14159265358979323846
#define QW_DEG (QW_PI / 180.0)

static inline double qw_clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

static inline double qw_sq(double x) { return x * x; }

// y = R x
static inline void qw_mat_vec(const double R[3][3], const double x[3], double y[3]) {
  y[0] = R[0][0] * x[0] + R[0][1] * x[1] + R[0][2] * x[2];
  y[1] = R[1][0] * x[0] + R[1][1] * x[1] + R[1][2] * x[2];
  y[2] = R[2][0] * x[0] + R[2][1] * x[1] + R[2][2] * x[2];
}

// y = R^T x
static inline void qw_mat_tvec(const double R[3][3], const double x[3], double y[3]) {
  y[0] = R[0][0] * x[0] + R[1][0] * x[1] + R[2][0] * x[2];
  y[1] = R[0][1] * x[0] + R[1][1] * x[1] + R[2][1] * x[2];
  y[2] = R[0][2] * x[0] + R[1][2] * x[1] + R[2][2] * x[2];
}

// R_e^b of the unit quaternion q (w, x, y, z): qw_quat_to_dcm, inline for the stages
static inline void qw_dcm_of_quat(const double q[4], double R[3][3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0][0] = 1.0 - 2.0 * (y * y + z * z);
  R[0][1] = 2.0 * (x * y - w * z);
  R[0][2] = 2.0 * (x * z + w * y);
  R[1][0] = 2.0 * (x * y + w * z);
  R[1][1] = 1.0 - 2.0 * (x * x + z * z);
  R[1][2] = 2.0 * (y * z - w * x);
  R[2][0] = 2.0 * (x * z - w * y);
  R[2][1] = 2.0 * (y * z + w * x);
  R[2][2] = 1.0 - 2.0 * (x * x + y * y);
}

// roll, pitch, yaw (ZYX) of the unit quaternion q: qw_quat_to_euler, inline for the step's
// outputs
static inline void qw_euler_of_quat(const double q[4], double e[3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  e[0] = atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  e[1] = asin(qw_clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  e[2] = atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

// ---------------------------------------------------------------- engine stages
// (called in the order of qw_step, src/sim.c; tests call them one by one)

// state derivative of the rigid body for the derived.n_rotor rotor speeds omega and wind w
void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db);

// forces (earth NED, N) and moments (body FRD, N m) of flapping and drag
void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double airspeed[3],
                    double force_e[3], double moment_b[3]);
// the same with the drag constants of the compiled model (derived.drag_k): the stages'
void qw_aero_stage(const qw_model* m, const double R_be[3][3], const double airspeed[3],
                   double force_e[3], double moment_b[3]);

// derived.n_rotor rotor speeds for thrust U1 and moments U2..U4 within the rotors' limits
// (saturation: yaw given up first, then roll/pitch; docs/model.md, "Rotors and mixer")
void qw_mixer_solve(const qw_model* m, const double u[4], double* omega);

// the model's own controller from the true state and the reference at d->time to
// d->omega_cmd, in one call (the sensors' true-state path; tests)
void qw_controller_update(const qw_model* m, qw_data* d);

// the paper's cascade, loop by loop (src/controller.c); in and out are command values
// (qw_cmd_level) of the loop's input and output level; they may alias
void qw_cascade_position(const qw_model* m, qw_data* d, const double* in, double* out);
void qw_cascade_velocity(const qw_model* m, qw_data* d, const double* in, double* out);
void qw_cascade_attitude(const qw_model* m, qw_data* d, const double* in, double* out);
void qw_cascade_rates(const qw_model* m, qw_data* d, const double* in, double* out);

// INDI rate loop (src/control_indi.c): thrust and body rates to thrust and moments
void qw_indi_rates(const qw_model* m, qw_data* d, const double* in, double* out);
// its filter's transition over h seconds (natural frequency f_cut Hz, damping zeta)
void qw_indi_filter_phi(double f_cut, double zeta, double h, double phi[2][2]);

// geometric SE(3) tracking (src/control_se3.c): the reference at d->time to a wrench
void qw_se3_update(const qw_model* m, qw_data* d, double wrench[4]);

// control interface (src/control.c): at an instant, check cmd and close it to
// d->omega_ctrl (QW_OK or QW_DIV_COMMAND); then every step, d->omega_cmd through the delay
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

// rotor thrust U1 and moments U2..U4 for the derived.n_rotor rotor speeds omega
void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]);

// qw_body_deriv with the rotor wrench U given
void qw_body_deriv_u(const qw_model* m, const qw_body* b, const double U[4],
                     const double wind[3], qw_body* db);

// the mean wind's time-dependent parts over stage times t0..t1 of one step, when none of
// them changes inside (src/wind.c): the shear on or off, each started time-domain gust's
// v dir (its value the same at every stage time)
typedef struct qw_wind_plan {
  int fixed;                    // 1: what follows holds at every time in [t0, t1]
  int shear;                    // the shear blows
  int n_gust;                   // started time-domain gusts
  double gust[QW_GUST_MAX][3];  // their v dir, in schedule order
} qw_wind_plan;
void qw_wind_plan_step(const qw_model* m, double t0, double t1, qw_wind_plan* p);
// qw_wind_stage at a time the plan covers (p->fixed), bit for bit
void qw_wind_stage_planned(const qw_model* m, const qw_data* d, const qw_wind_plan* p, double h,
                           double out[3]);

// integrate the rigid body over one step of m->scenario.dt with the derived.n_rotor rotor speeds omega
void qw_integrate(const qw_model* m, const qw_data* d, const double* omega, qw_body* b);

#endif
