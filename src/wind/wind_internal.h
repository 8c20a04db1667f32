// The wind's internals: shared by the wind sources (src/wind/wind.c, shear.c, gust.c,
// turbulence.c and the models) and included by the wind tests; not installed.
#ifndef QUADWIND_WIND_INTERNAL_H
#define QUADWIND_WIND_INTERNAL_H

#include "internal.h"
#include "quadwind/mil.h"
#include "quadwind/wind.h"

#define QW_FT 0.3048   // m per ft
#define QW_KT 0.514444 // m/s per knot (1852 m / 3600 s)

// qw_wind_eval without the gridded field, inlined into the single step's outputs (src/sim.c)
void qw_wind_outputs(const qw_model* m, const qw_data* d, double t, const double pos[3],
                     qw_wind_sample* w);
// the gridded field's part of w at t and pos (wind.field on: w->field, added to w->total);
// 1 if pos or t was beyond the field, else 0
int qw_wind_field_outputs(const qw_model* m, double t, const double pos[3], qw_wind_sample* w);

// ---------------------------------------------------------------- turbulence

// normalised transfer function of channel ch of a standard model: H(z) = k N(z) / D(z)
// with z = (L/V) s, ascending coefficients, D[0] = 1; returns the order (deg D)
typedef struct qw_tf {
  int n;           // deg D
  double num[4];   // N, deg < n
  double den[4];   // D
  double k;        // gain
} qw_tf;

// MIL-F-8785C Dryden channels 0 u, 1 v, 2 w, 3 p (src/wind/dryden_mil.c)
qw_tf qw_dryden_mil_tf(int ch);
double qw_dryden_mil_psd(int i, double sigma, double L, double V, double omega);

// von Karman rational approximations, channels 0 u, 1 v, 2 w, 3 p (src/wind/von_karman.c)
qw_tf qw_von_karman_tf(int ch);
double qw_von_karman_psd_rational(int i, double sigma, double L, double V, double omega);

// the paper's filters with the run's sigma and length (src/wind/dryden_paper.c): the
// stationary draw at the onset, and one exact step of dt at speed v (ts->uvw are the states)
void qw_dryden_paper_start(qw_turb_state* ts, qw_rng* r);
void qw_dryden_paper_step(qw_turb_state* ts, double v, double dt, qw_rng* r);
double qw_dryden_paper_psd(int i, double sigma, double L, double V, double omega);

// one exact step of the paper's filters of length dt at speed v with the compiled
// (explicit) sigma and length: the core's step, bit for bit (src/wind/dryden_paper.c)
void qw_turb_advance(const qw_model* m, double v, double dt, double state[3], qw_rng* r);

// stationary variance of each axis of the paper's Dryden filters, (m/s)^2
void qw_turb_variance(const qw_turbulence* tb, double var[3]);

// turbulence filter V (m/s) for airspeed v_rel relative to the mean wind (m/s)
double qw_turb_speed_of(const qw_turbulence* tb, double v_rel);

// the filter lengths of a standard model from lengths given in its own convention
// (MIL-HDBK-1797: v and w doubled); the paper's lengths unchanged (src/wind/turb_params.c)
void qw_turb_filter_lengths(qw_turb_model model, const double given[3], double out[3]);

// the p intensity (rad/s) for sigma_w (m/s), filter length L_w (m), span b (m)
double qw_turb_sigma_p(double sigma_w, double L_w, double b);

// the rate filters' span ratios for span b (m) at filter lengths length (m):
// beta_u = 0, beta_v = 3b/(pi L_v), beta_w = 4b/(pi L_w) (src/wind/turbulence.c)
void qw_turb_rate_betas(double b, const double length[3], double beta[3]);

// build the normalised filter of channel ch (0 u, 1 v, 2 w, 3 p) of a standard model;
// beta: the rate filter's span ratio (qw_turb_rate_betas), 0 for none
void qw_turb_filter_build(qw_turb_model model, int ch, double beta, qw_turb_filter* f);

// the turbulence's derived fields of m->derived (called by qw_wind_compile)
void qw_turb_compile(qw_model* m);

// start the turbulence at height h (m) with a stationary draw from r; the caller (the
// wind pipeline) decides when it is due
void qw_turb_start(const qw_model* m, qw_turb_state* ts, double h, qw_rng* r);

// advance the started turbulence over one step of dt (s) at speed v (m/s), parameters
// at height h (m)
void qw_turb_step(const qw_model* m, qw_turb_state* ts, double h, double v, double dt,
                  qw_rng* r);

// a standard normal deviate from the run's stream, ziggurat method (src/wind/turb_noise.c):
// the rectangle test inline (about 99 % of the draws), the wedges and the tail out of line
extern const double qw_zig_x[129], qw_zig_r[128];
double qw_turb_normal_slow(qw_rng* r, double u, int i);
static inline double qw_turb_normal(qw_rng* r) {
  uint64_t b = qw_rng_next(r);
  double u = 2.0 * ((double)(b >> 11) * 0x1.0p-53) - 1.0;
  int i = (int)(b & 0x7F);
  if (fabs(u) < qw_zig_r[i]) return u * qw_zig_x[i];
  return qw_turb_normal_slow(r, u, i);
}

#endif
