// The paper's Dryden turbulence: first-order filters G_x, G_y, G_z driven by
// white noise of one-sided PSD 1, discretised exactly (docs/wind.md, "dryden-paper").
//   G_x = K_x / (T_x s + 1), K = sigma sqrt(L / (pi V)), T_x = L/V, T_y = T_z = 2L/(3V)
// Stationary variance K^2 pi / (2T): sigma^2/2 (x), 3 sigma^2/4 (y, z), whatever V.
// Exact step: x <- a x + sqrt(var (1 - a^2)) eta, a = exp(-dt/T) (qs_dryden_paper,
// src/wind/wind_stage.h, the step's stage for one vehicle and the batch).
#include <math.h>

#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

// T_i V of axis i for scale length L: L (x), 2L/3 (y, z)
static double dryden_paper_tau_l(double length, int i) { return (i == 0 ? 1.0 : 2.0 / 3.0) * length; }

// stationary variance of axis i for intensity sigma
static double dryden_paper_var(int i, double sigma) {
  return (i == 0 ? 0.5 : 0.75) * sigma * sigma;
}

void qw_turb_variance(const qw_turbulence* tb, double var[3]) {
  for (int i = 0; i < 3; i++) var[i] = dryden_paper_var(i, tb->sigma[i]);
}

double qw_turb_speed_of(const qw_turbulence* tb, double v_rel) {
  if (tb->speed == QW_TURB_V_FIXED) return tb->v_fixed;
  return v_rel > tb->v_floor ? v_rel : tb->v_floor;
}

// the stage with three normals of r: the paper's polar-method normals, axis by axis
static void step3(const double tau_l[3], const double var[3], double v, double dt, double x[3],
                  qw_rng* r) {
  double eta[3];
  for (int i = 0; i < 3; i++) eta[i] = qw_rng_normal(r);
  qs_dryden_paper(tau_l, var, v, dt, eta, x);
}

void qw_turb_advance(const qw_model* m, double v, double dt, double x[3], qw_rng* r) {
  step3(m->derived.par.turb_tau_l, m->derived.par.turb_var, v, dt, x, r);
}

// the same with the run's sigma and length (which the MIL parameters may vary with height);
// the state is the output, ts->uvw
void qw_dryden_paper_step(qw_turb_state* ts, double v, double dt, qw_rng* r) {
  double tau_l[3], var[3];
  for (int i = 0; i < 3; i++) {
    tau_l[i] = dryden_paper_tau_l(ts->length[i], i);
    var[i] = dryden_paper_var(i, ts->sigma[i]);
  }
  step3(tau_l, var, v, dt, ts->uvw, r);
}

// the stationary draw at the onset
void qw_dryden_paper_start(qw_turb_state* ts, qw_rng* r) {
  for (int i = 0; i < 3; i++) ts->uvw[i] = sqrt(dryden_paper_var(i, ts->sigma[i])) * qw_rng_normal(r);
}

// |G_i(j omega)|^2, (m/s)^2 per rad/s
double qw_dryden_paper_psd(int i, double sigma, double L, double V, double omega) {
  double T = dryden_paper_tau_l(L, i) / V;
  return sigma * sigma * L / (QW_PI * V) / (1.0 + T * T * omega * omega);
}
