// Shared by the wind sources (shear, gusts, turbulence); not installed.
#ifndef QUADWIND_WIND_INTERNAL_H
#define QUADWIND_WIND_INTERNAL_H

#include "internal.h"

#define QW_FT 0.3048   // m per ft
#define QW_KT 0.514444 // m/s per knot (1852 m / 3600 s)

// normalised transfer function of channel ch of a standard model: H(z) = k N(z) / D(z)
// with z = (L/V) s, ascending coefficients, D[0] = 1; returns the order (deg D)
typedef struct qw_tf {
  int n;           // deg D
  double num[4];   // N, deg < n
  double den[4];   // D
  double k;        // gain
} qw_tf;

// MIL-F-8785C Dryden channels 0 u, 1 v, 2 w, 3 p (src/dryden_mil.c)
qw_tf qw_dryden_mil_tf(int ch);
double qw_dryden_mil_psd(int i, double sigma, double L, double V, double omega);

// von Karman rational approximations, channels 0 u, 1 v, 2 w, 3 p (src/von_karman.c)
qw_tf qw_von_karman_tf(int ch);
double qw_von_karman_psd_rational(int i, double sigma, double L, double V, double omega);

// the paper's filters with the run's sigma and length (src/dryden_paper.c)
void qw_dryden_paper_start(const qw_model* m, qw_data* d);
void qw_dryden_paper_step(const qw_model* m, qw_data* d, double v, double dt);
double qw_dryden_paper_psd(int i, double sigma, double L, double V, double omega);

// the filter lengths of a standard model from lengths given in its own convention
// (MIL-HDBK-1797: v and w doubled); the paper's lengths unchanged
void qw_turb_filter_lengths(qw_turb_model model, const double given[3], double out[3]);

// the p intensity (rad/s) for sigma_w (m/s), filter length L_w (m), span b (m)
double qw_turb_sigma_p(double sigma_w, double L_w, double b);

// set d->turb_state from the turbulence and the distance-domain gusts (src/wind.c)
void qw_wind_hold(const qw_model* m, qw_data* d);

// advance the started turbulence over one step of dt at speed v (src/turbulence.c)
void qw_turb_step(const qw_model* m, qw_data* d, double v, double dt);

// a standard normal deviate from the run's stream, ziggurat method (src/turb_noise.c):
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


// the 1-cosine gust profile at x (time or distance since its start): rise over
// `rise`, hold at v_peak, optional 1-cosine fall over `decay` (0: none)
static inline double qw_one_cosine(double v_peak, double rise, double hold, double decay, double x) {
  if (x < 0.0) return 0.0;
  if (x <= rise) return 0.5 * v_peak * (1.0 - cos(QW_PI * x / rise));
  if (decay <= 0.0) return v_peak;
  double y = x - rise - hold;
  if (y <= 0.0) return v_peak;
  if (y >= decay) return 0.0;
  return 0.5 * v_peak * (1.0 + cos(QW_PI * y / decay));
}

#endif
