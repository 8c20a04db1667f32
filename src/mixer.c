// The mixer (docs/model.md, "Rotors and mixer"): the saturation of a command some rotor
// cannot follow, by priority, one vehicle at a time (the stage qs_mixer, src/mixer.h, hands
// such vehicles here), and the scalar entry point.
#include <math.h>

#include "mixer.h"

// largest s in [0, 1] with lo <= base + s dir <= hi for every rotor (base inside)
static double fraction(int n, const double* base, const double* dir, const double* lo,
                       const double* hi) {
  double s = 1.0;
  for (int i = 0; i < n; i++) {
    double e = base[i] + s * dir[i];
    if (e > hi[i]) s = (hi[i] - base[i]) / dir[i];
    else if (e < lo[i]) s = (lo[i] - base[i]) / dir[i];
  }
  return s > 0.0 ? s : 0.0;
}

static int inside(int n, const double* w2, const double* lo, const double* hi) {
  int ok = 1;
  for (int i = 0; i < n; i++) ok &= (w2[i] >= lo[i]) & (w2[i] <= hi[i]);
  return ok;
}

// keep thrust and roll/pitch, give up yaw first by the largest feasible fraction; if that is
// not enough, no yaw and the largest fraction of roll/pitch; a thrust no rotor set can give
// is clamped rotor by rotor
void qw_mixer_saturate(const qw_step_par* p, int n, const double u[4], double* omega) {
  const double *lo = p->w2_lo, *hi = p->w2_hi;
  double t[QW_ROTOR_MAX], rp[QW_ROTOR_MAX], y[QW_ROTOR_MAX], base[QW_ROTOR_MAX], w2[QW_ROTOR_MAX];
  for (int i = 0; i < n; i++) {
    t[i] = p->unmix[i][0] * u[0];
    rp[i] = p->unmix[i][1] * u[1] + p->unmix[i][2] * u[2];
    y[i] = p->unmix[i][3] * u[3];
    base[i] = t[i] + rp[i];
  }
  if (inside(n, base, lo, hi)) {
    double s = fraction(n, base, y, lo, hi);
    for (int i = 0; i < n; i++) w2[i] = base[i] + s * y[i];
  } else {
    for (int i = 0; i < n; i++) t[i] = qw_clamp(t[i], lo[i], hi[i]);
    double s = fraction(n, t, rp, lo, hi);
    for (int i = 0; i < n; i++) w2[i] = t[i] + s * rp[i];
  }
  for (int i = 0; i < n; i++) omega[i] = sqrt(qw_clamp(w2[i], lo[i], hi[i]));  // clamp: rounding
}

void qw_mixer_solve(const qw_model* m, const double u[4], double* omega) {
  const qs_ctx c = QS_CTX1(m);
  const double uc[4] = {u[0], u[1], u[2], u[3]};  // omega may alias u
  qs_mixer(&c, uc, omega);
}
