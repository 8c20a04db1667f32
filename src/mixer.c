// Rotor geometry and the mixer: [U1 U2 U3 U4] = mix * omega^2 (docs/model.md, "Rotors and mixer").
#include <math.h>

#include "internal.h"

void qw_mixer_solve(const qw_model* m, const double u[4], double omega[4]) {
  const qw_derived* der = &m->der;
  double lo = m->vehicle.omega_min * m->vehicle.omega_min;
  double hi = m->vehicle.omega_max * m->vehicle.omega_max;
  for (int i = 0; i < 4; i++) {
    double w2 = der->unmix[i][0] * u[0] + der->unmix[i][1] * u[1] + der->unmix[i][2] * u[2] +
                der->unmix[i][3] * u[3];
    omega[i] = sqrt(qw_clamp(w2, lo, hi));
  }
}
