// The mixer (docs/model.md, "Rotors and mixer"): rotor speeds for a commanded thrust and
// moments through the allocation of B ([U1 U2 U3 U4] = B omega^2, src/model.c), with
// saturation handled by priority.
#include <math.h>

#include "internal.h"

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

// a command some rotor cannot follow: keep thrust and roll/pitch, give up yaw first by the
// largest feasible fraction; if that is not enough, no yaw and the largest fraction of
// roll/pitch; a thrust no rotor set can give is clamped rotor by rotor
static void saturate(const qw_derived* der, const double u[4], double* w2) {
  const int n = der->n_rotor;
  const double *lo = der->rotor_w2_lo, *hi = der->rotor_w2_hi;
  double t[QW_ROTOR_MAX], rp[QW_ROTOR_MAX], y[QW_ROTOR_MAX], base[QW_ROTOR_MAX];
  for (int i = 0; i < n; i++) {
    t[i] = der->unmix[i][0] * u[0];
    rp[i] = der->unmix[i][1] * u[1] + der->unmix[i][2] * u[2];
    y[i] = der->unmix[i][3] * u[3];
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
  for (int i = 0; i < n; i++) w2[i] = qw_clamp(w2[i], lo[i], hi[i]);  // rounding
}

void qw_mixer_solve(const qw_model* m, const double u[4], double* omega) {
  const qw_derived* der = &m->der;
  const double(*A)[4] = (const double(*)[4])der->unmix;
  const double *lo = der->rotor_w2_lo, *hi = der->rotor_w2_hi;
  double w2[QW_ROTOR_MAX];
  int ok = 1;
  if (der->n_rotor == 4) {  // fixed trip count: the quad's loop unrolled
    for (int i = 0; i < 4; i++) {
      w2[i] = A[i][0] * u[0] + A[i][1] * u[1] + A[i][2] * u[2] + A[i][3] * u[3];
      ok &= (w2[i] >= lo[i]) & (w2[i] <= hi[i]);
    }
  } else {
    for (int i = 0; i < der->n_rotor; i++) {
      w2[i] = A[i][0] * u[0] + A[i][1] * u[1] + A[i][2] * u[2] + A[i][3] * u[3];
      ok &= (w2[i] >= lo[i]) & (w2[i] <= hi[i]);
    }
  }
  if (!ok) saturate(der, u, w2);
  for (int i = 0; i < der->n_rotor; i++) omega[i] = sqrt(w2[i]);
}
