// von Karman turbulence by the common rational approximations of its spectra
// (docs/wind.md, "von-karman"). With T = L/V:
//   H_u(s) = sigma_u sqrt(2 L_u/(pi V)) (1 + 0.25 T_u s) / (1 + 1.357 T_u s + 0.1987 T_u^2 s^2)
//   H_v(s) = sigma_v sqrt(L_v/(pi V)) (1 + 2.7478 T_v s + 0.3398 T_v^2 s^2)
//            / (1 + 2.9958 T_v s + 1.9754 T_v^2 s^2 + 0.1539 T_v^3 s^3)      (w alike)
//   p: as the Dryden p (MIL-F-8785C form).
// The exact spectra, for comparison:
//   Phi_u = sigma^2 (2L/pi) / (1 + (1.339 L Omega)^2)^(5/6)
//   Phi_v = sigma^2 (L/pi) (1 + 8/3 (1.339 L Omega)^2) / (1 + (1.339 L Omega)^2)^(11/6)
#include <complex.h>
#include <math.h>

#include "wind/wind_internal.h"

qw_tf qw_von_karman_tf(int ch) {
  qw_tf t = {0, {0}, {0}, 0.0};
  if (ch == 0) {
    t.n = 2;
    t.k = sqrt(2.0 / QW_PI);
    t.num[0] = 1.0;
    t.num[1] = 0.25;
    t.den[0] = 1.0;
    t.den[1] = 1.357;
    t.den[2] = 0.1987;
  } else if (ch == 1 || ch == 2) {
    t.n = 3;
    t.k = sqrt(1.0 / QW_PI);
    t.num[0] = 1.0;
    t.num[1] = 2.7478;
    t.num[2] = 0.3398;
    t.den[0] = 1.0;
    t.den[1] = 2.9958;
    t.den[2] = 1.9754;
    t.den[3] = 0.1539;
  } else {
    t = qw_dryden_mil_tf(3);
  }
  return t;
}

// |H_i(j omega)|^2 of the rational approximation
double qw_von_karman_psd_rational(int i, double sigma, double L, double V, double omega) {
  qw_tf t = qw_von_karman_tf(i);
  double complex z = I * (L * omega / V), n = 0.0, d = 0.0, zk = 1.0;
  for (int k = 0; k <= t.n; k++) {
    n += t.num[k] * zk;
    d += t.den[k] * zk;
    zk *= z;
  }
  double h = cabs(n / d);
  return sigma * sigma * L / V * t.k * t.k * h * h;
}

double qw_von_karman_psd_exact(int i, double sigma, double L, double V, double omega) {
  double a = 1.339 * L * omega / V, a2 = a * a;
  if (i == 0) return sigma * sigma * 2.0 * L / (QW_PI * V) / pow(1.0 + a2, 5.0 / 6.0);
  return sigma * sigma * L / (QW_PI * V) * (1.0 + 8.0 / 3.0 * a2) / pow(1.0 + a2, 11.0 / 6.0);
}
