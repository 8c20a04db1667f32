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
static void saturate(const qw_derived* der, const double u[4], double* omega) {
  const int n = der->n_rotor;
  const double *lo = der->rotor_w2_lo, *hi = der->rotor_w2_hi;
  double t[QW_ROTOR_MAX], rp[QW_ROTOR_MAX], y[QW_ROTOR_MAX], base[QW_ROTOR_MAX], w2[QW_ROTOR_MAX];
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
  for (int i = 0; i < n; i++) omega[i] = sqrt(qw_clamp(w2[i], lo[i], hi[i]));  // clamp: rounding
}

void qw_mixer_solve(const qw_model* m, const double u[4], double* omega) {
  const qw_derived* der = &m->derived;
  const double(*A)[4] = (const double(*)[4])der->unmix;
  const double u0 = u[0], u1 = u[1], u2 = u[2], u3 = u[3];  // omega may not alias u
  if (der->mixer_quad) {
    // four rotors with shared limits: the smallest and largest w^2 (a pairwise tree)
    // against them, the loops unrolled
    double w2[4];
    for (int i = 0; i < 4; i++) w2[i] = A[i][0] * u0 + A[i][1] * u1 + A[i][2] * u2 + A[i][3] * u3;
    double mn = w2[0] < w2[1] ? w2[0] : w2[1], mx = w2[0] < w2[1] ? w2[1] : w2[0];
    double mn2 = w2[2] < w2[3] ? w2[2] : w2[3], mx2 = w2[2] < w2[3] ? w2[3] : w2[2];
    if ((mn < mn2 ? mn : mn2) >= der->rotor_w2_lo[0] && (mx > mx2 ? mx : mx2) <= der->rotor_w2_hi[0]) {
      for (int i = 0; i < 4; i++) omega[i] = sqrt(w2[i]);
      return;
    }
  } else {
    const double *lo = der->rotor_w2_lo, *hi = der->rotor_w2_hi;
    double w2[QW_ROTOR_MAX];
    int ok = 1;
    for (int i = 0; i < der->n_rotor; i++) {
      w2[i] = A[i][0] * u0 + A[i][1] * u1 + A[i][2] * u2 + A[i][3] * u3;
      ok &= (w2[i] >= lo[i]) & (w2[i] <= hi[i]);
    }
    if (ok) {
      for (int i = 0; i < der->n_rotor; i++) omega[i] = sqrt(w2[i]);
      return;
    }
  }
  saturate(der, u, omega);
}
