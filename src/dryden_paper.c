// The paper's Dryden turbulence: first-order filters G_x, G_y, G_z driven by
// white noise of one-sided PSD 1, discretised exactly (docs/wind.md, "Turbulence").
#include <math.h>

#include "internal.h"

// time constant T_i of axis i at speed v
static double dryden_paper_tau(const qw_turbulence* tb, int i, double v) {
  return (i == 0 ? 1.0 : 2.0 / 3.0) * tb->length[i] / v;
}

void qw_turb_variance(const qw_turbulence* tb, double var[3]) {
  // K^2 pi / (2 T): sigma^2/2 for x, 3 sigma^2/4 for y and z, whatever V
  var[0] = 0.5 * tb->sigma[0] * tb->sigma[0];
  var[1] = 0.75 * tb->sigma[1] * tb->sigma[1];
  var[2] = 0.75 * tb->sigma[2] * tb->sigma[2];
}

double qw_turb_speed_of(const qw_turbulence* tb, double v_rel) {
  if (tb->speed == QW_TURB_V_FIXED) return tb->v_fixed;
  return v_rel > tb->v_floor ? v_rel : tb->v_floor;
}

void qw_turb_advance(const qw_model* m, double v, double dt, double x[3], qw_rng* r) {
  const qw_turbulence* tb = &m->wind.turb;
  for (int i = 0; i < 3; i++) {
    double a = exp(-dt / dryden_paper_tau(tb, i, v));
    double sd = sqrt(m->der.turb_var[i] * (1.0 - a * a));
    x[i] = a * x[i] + sd * qw_rng_normal(r);
  }
}
