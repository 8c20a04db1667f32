// Incremental nonlinear dynamic inversion of the angular acceleration (Smeur, Chu and
// de Croon 2016; docs/controllers.md, "INDI"): the filter's transition, and the scalar entry
// point of the stage qs_indi_rates (src/control_indi.h).
#include <math.h>

#include "control_indi.h"

// transition phi = exp(A h) of the filter x' = A x + B u, A = [0 1; -wn^2 -2 zeta wn]
// (closed form for every zeta; series near zeta = 1)
void qw_indi_filter_phi(double f_cut, double zeta, double h, double phi[2][2]) {
  const double wn = 2.0 * QW_PI * f_cut, sg = zeta * wn;
  const double q = (1.0 - zeta * zeta) * wn * wn * h * h;  // (damped frequency h)^2, signed
  double c, s;                                             // exp(A h) = e (c I + s (A + sg I))
  if (fabs(q) < 1e-3) {
    c = 1.0 - q / 2.0 * (1.0 - q / 12.0 * (1.0 - q / 30.0 * (1.0 - q / 56.0)));
    s = h * (1.0 - q / 6.0 * (1.0 - q / 20.0 * (1.0 - q / 42.0 * (1.0 - q / 72.0))));
  } else if (q > 0.0) {
    double r = sqrt(q);
    c = cos(r);
    s = h * sin(r) / r;
  } else {
    double r = sqrt(-q);
    c = cosh(r);
    s = h * sinh(r) / r;
  }
  const double e = exp(-sg * h);
  phi[0][0] = e * (c + sg * s);
  phi[0][1] = e * s;
  phi[1][0] = -e * wn * wn * s;
  phi[1][1] = e * (c - sg * s);
}

void qw_indi_rates(const qw_model* m, qw_data* d, const double* in, double* out) {
  const qs_ctx c = QS_CTX1(m);
  const qs_loops L = {&d->sensed, d->vel_pid, d->rate_pid, &d->indi, &d->trace, 1, 1, d->indi.primed};
  qs_indi_rates(&c, &L, in, out);
  d->indi.primed = 1;
}
