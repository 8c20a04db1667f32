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

// parameter value types
typedef enum qw_ptype { QW_P_DOUBLE, QW_P_ANGLE, QW_P_INT, QW_P_BOOL, QW_P_ENUM } qw_ptype;

// one named parameter of qw_model
typedef struct qw_param {
  const char* key;         // dotted key, e.g. "vehicle.mass"
  qw_ptype type;
  size_t offset;           // into qw_model
  int count;               // number of values (arrays: 3 or 4)
  const char* const* names;  // enum names, NULL-terminated (QW_P_ENUM)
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

// reset d to the scenario's initial state, RNG seeded with seed
void qw_reset(const qw_model* m, qw_data* d, uint64_t seed);

// advance one step of m->scn.dt; returns QW_OK or a QW_DIV_* code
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

// ---- wind (docs/wind.md)

// the paper's wind (shear, one gust, dryden-paper turbulence from 10 s) and the
// defaults of everything else in the wind
qw_wind qw_wind_default(void);

// validate m->wind and fill its derived fields (called by qw_model_compile);
// 0 on success, else -1 with the offending key and a message
int qw_wind_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz);

// horizontal mean-wind speed at height h (m) by the shear's profile: log law (0 for
// h <= Z0) or power law (0 for h <= 0); the vertical component is not included
double qw_shear_speed(const qw_shear* s, double h);

// 1-cosine gust speed at time t (s), time-domain form (t_m), with its hold and fall
double qw_gust_speed(const qw_gust* g, double t);

// the gust's shape at x since its start (x: s for form time, m for form distance)
double qw_gust_shape(const qw_gust* g, double x);

// the wind's V at the start of a step (d->turb_v) from d->body.vel and d->wind, and the
// height d->turb_h from d->body.pos; call before the body moves
void qw_wind_prepare(const qw_model* m, qw_data* d);

// advance the wind over the step that ended at d->time (distance-domain gusts, turbulence
// filters or their onset) and refresh d->turb_state
void qw_wind_advance(const qw_model* m, qw_data* d);

// the full wind at time t at position pos (earth NED); turbulence and distance-domain
// gusts from d's state
void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w);

// ---- turbulence

// name of a turbulence model ("dryden-paper", "dryden-mil-f-8785c", ...)
const char* qw_turb_model_name(qw_turb_model model);

// turbulence filter V for airspeed relative to the mean wind (m/s)
double qw_turb_speed_of(const qw_turbulence* tb, double v_rel);

// one exact step of the paper's filters of length dt at speed v (explicit sigma, length)
void qw_turb_advance(const qw_model* m, double v, double dt, double state[3], qw_rng* r);

// stationary variance of each axis of the paper's Dryden filters, (m/s)^2
void qw_turb_variance(const qw_turbulence* tb, double var[3]);

// start the turbulence if it is enabled and due at d->time (stationary draw)
void qw_turb_start_if_due(const qw_model* m, qw_data* d);

// build the normalised filter of channel ch (0 u, 1 v, 2 w, 3 p) of a standard model;
// beta: the rate filter's span ratio (4b/(pi L_w) for w, 3b/(pi L_v) for v), 0 for none
void qw_turb_filter_build(qw_turb_model model, int ch, double beta, qw_turb_filter* f);

// intensities (m/s) and filter lengths (MIL-F-8785C form, m) of the model at height h (m)
// by m->wind.turb.params; the p intensity (rad/s) in *sigma_p if not NULL
void qw_turb_params_at(const qw_model* m, double h, double sigma[3], double length[3],
                       double* sigma_p);

// MIL low-altitude rules (h < 1000 ft), h in ft: sigma per W20 (any speed unit) and
// lengths in ft, MIL-F-8785C form (L_u = L_v, L_w = h)
void qw_turb_low_altitude(double h_ft, double w20, double sigma[3], double length_ft[3]);

// probability-of-exceedance sigma (ft/s) at h (ft) for level 1..7; NaN if out of range
double qw_turb_poe_sigma(int level, double h_ft);

// analytic one-sided PSD ((m/s)^2 per rad/s, per unit of one-sided white noise) of axis
// i (0 u, 1 v, 2 w) of the model's filter, sigma (m/s), length L (model's convention, m),
// speed V (m/s), at omega (rad/s)
double qw_turb_psd(qw_turb_model model, int i, double sigma, double L, double V, double omega);

// the exact von Karman spectra (MIL-F-8785C form), same units
double qw_von_karman_psd_exact(int i, double sigma, double L, double V, double omega);

// E = exp(A) for an n x n row-major matrix (n <= 8): Taylor series with scaling and squaring
void qw_expm(int n, const double* a, double* e);

// Van Loan: for dx = A x dt + B dW with E[dW dW^T] = W dt, the step dt's transition
// phi = exp(A dt) and noise covariance qd = int_0^dt exp(A s) B W B^T exp(A^T s) ds;
// bwb = B W B^T (n x n, n <= 4)
void qw_van_loan(int n, const double* a, const double* bwb, double dt, double* phi, double* qd);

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
