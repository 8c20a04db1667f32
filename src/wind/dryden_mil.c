// Dryden turbulence of MIL-F-8785C (and MIL-HDBK-1797, whose half lengths give the same
// filters), docs/wind.md "dryden-mil-f-8785c". With T = L/V:
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + T_u s)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) T_v s) / (1 + T_v s)^2   (w alike)
//   H_p(s) = sigma_p sqrt(2 T_p / pi) / (1 + T_p s),  T_p = 4b / (pi V)
// In z = T s the filters are V-free: H(s) = sigma sqrt(T) k N(z) / D(z).
#include <math.h>

#include "wind/wind_internal.h"

qw_tf qw_dryden_mil_tf(int ch) {
  qw_tf t = {0, {0}, {0}, 0.0};
  if (ch == 1 || ch == 2) {
    t.n = 2;
    t.k = sqrt(1.0 / QW_PI);
    t.num[0] = 1.0;
    t.num[1] = sqrt(3.0);
    t.den[0] = 1.0;
    t.den[1] = 2.0;
    t.den[2] = 1.0;
  } else {  // u and p
    t.n = 1;
    t.k = sqrt(2.0 / QW_PI);
    t.num[0] = 1.0;
    t.den[0] = 1.0;
    t.den[1] = 1.0;
  }
  return t;
}

// one-sided PSD of axis i (0 u, 1 v, 2 w) with the MIL-F-8785C filter length L
double qw_dryden_mil_psd(int i, double sigma, double L, double V, double omega) {
  double x = L * omega / V, x2 = x * x;
  if (i == 0) return sigma * sigma * 2.0 * L / (QW_PI * V) / (1.0 + x2);
  return sigma * sigma * L / (QW_PI * V) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
}
