// Analytic turbulence spectra written out from the standards (independent of the
// library's filters), the aliasing of a sampled spectrum, and Welch's PSD estimate.
// One-sided PSDs: per rad/s for the analytic ones (integral over [0, inf) = variance),
// per Hz for the estimates (integral over [0, fs/2] = variance).
#ifndef QW_WIND_SPECTRA_H
#define QW_WIND_SPECTRA_H

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef QW_TEST_HAVE_FFTW
#include <fftw3.h>
#endif

#define SP_PI 3.14159265358979323846

// the model's kind, with filter lengths (MIL-F-8785C form: MIL-HDBK-1797's v, w doubled)
enum { SP_PAPER, SP_MIL, SP_VK };

typedef struct sp_turb {
  int kind;
  double sigma[3], L[3];  // filter lengths, m
  double V;               // m/s
  double b;               // span for the rates, m
} sp_turb;

// |N(jx)/D(jx)|^2 for ascending real coefficients
static inline double sp_ratio2(const double* num, int nn, const double* den, int nd, double x) {
  double complex z = I * x, n = 0.0, d = 0.0, zk = 1.0;
  for (int k = 0; k < nd; k++) {
    if (k < nn) n += num[k] * zk;
    d += den[k] * zk;
    zk *= z;
  }
  double r = cabs(n / d);
  return r * r;
}

// velocity axis i (0 u, 1 v, 2 w) at omega, (m/s)^2 per rad/s
static inline double sp_velocity(const sp_turb* t, int i, double omega) {
  double s = t->sigma[i], L = t->L[i], V = t->V, x = L * omega / V;
  switch (t->kind) {
    case SP_PAPER: {  // G = K/(T s + 1), K^2 = sigma^2 L/(pi V), T = L/V or 2L/(3V)
      double T = (i == 0 ? 1.0 : 2.0 / 3.0) * L / V;
      return s * s * L / (SP_PI * V) / (1.0 + T * T * omega * omega);
    }
    case SP_MIL:
      if (i == 0) return s * s * 2.0 * L / (SP_PI * V) / (1.0 + x * x);
      return s * s * L / (SP_PI * V) * (1.0 + 3.0 * x * x) / ((1.0 + x * x) * (1.0 + x * x));
    default: {
      static const double nu[2] = {1.0, 0.25}, du[3] = {1.0, 1.357, 0.1987};
      static const double nv[3] = {1.0, 2.7478, 0.3398}, dv[4] = {1.0, 2.9958, 1.9754, 0.1539};
      if (i == 0) return s * s * 2.0 * L / (SP_PI * V) * sp_ratio2(nu, 2, du, 3, x);
      return s * s * L / (SP_PI * V) * sp_ratio2(nv, 3, dv, 4, x);
    }
  }
}

// angular rates j (0 p, 1 q, 2 r), (rad/s)^2 per rad/s (MIL-F-8785C forms)
static inline double sp_rate(const sp_turb* t, int j, double omega) {
  double V = t->V, b = t->b;
  if (j == 0) {
    double tp = 4.0 * b / (SP_PI * V);
    return t->sigma[2] * t->sigma[2] * 0.8 / V * cbrt(SP_PI / (4.0 * b)) /
           cbrt(t->L[2] * t->L[2]) / (1.0 + tp * tp * omega * omega);
  }
  double tr = (j == 1 ? 4.0 : 3.0) * b / (SP_PI * V);
  double g = (omega / V) * (omega / V) / (1.0 + tr * tr * omega * omega);
  return g * sp_velocity(t, j == 1 ? 2 : 1, omega);
}

typedef double (*sp_fn)(const sp_turb*, int, double);

// integral over omega in [0, inf) (log-spaced trapezoid in omega L/V, tails closed)
static inline double sp_variance(sp_fn f, const sp_turb* t, int i) {
  double scale = t->V / t->L[0];
  double lo = -10.0, hi = 10.0, h = 1e-3, sum = 0.0;
  double prev = 0.0;
  for (double e = lo; e <= hi + 1e-12; e += h) {
    double w = scale * pow(10.0, e);
    double y = f(t, i, w) * w * log(10.0);  // d omega = omega ln10 de
    if (e > lo) sum += 0.5 * h * (y + prev);
    prev = y;
  }
  // tail beyond the top: the spectra fall as omega^-2 there
  double wt = scale * pow(10.0, hi);
  sum += f(t, i, wt) * wt;
  return sum;
}

// one-sided per-Hz spectrum of the sampled process (step dt) at f: the aliases of the
// continuous one folded onto [0, fs/2]
static inline double sp_aliased_hz(sp_fn fn, const sp_turb* t, int i, double f, double dt) {
  double fs = 1.0 / dt, sum = 0.0;
  const int K = 400;
  for (int k = -K; k <= K; k++) {
    double fk = fabs(f + k * fs);
    sum += 2.0 * SP_PI * fn(t, i, 2.0 * SP_PI * fk);
  }
  // omega^-2 tail: sum over |k| > K of A / (k fs)^2, A = P(K fs) (K fs)^2
  double fK = K * fs, A = 2.0 * SP_PI * fn(t, i, 2.0 * SP_PI * fK) * fK * fK;
  sum += 2.0 * A / (fs * fs * K);
  return sum;
}

// continuous one-sided spectrum per Hz
static inline double sp_hz(sp_fn fn, const sp_turb* t, int i, double f) {
  return 2.0 * SP_PI * fn(t, i, 2.0 * SP_PI * f);
}

#ifdef QW_TEST_HAVE_FFTW
// Welch: Hann segments of nseg samples, half overlap; psd[k] at k fs/nseg, k = 0..nseg/2,
// one-sided per Hz
static inline void sp_welch(const double* x, size_t n, int nseg, double dt, double* psd) {
  double* w = malloc(sizeof(double) * (size_t)nseg);
  double* in = fftw_malloc(sizeof(double) * (size_t)nseg);
  fftw_complex* out = fftw_malloc(sizeof(fftw_complex) * (size_t)(nseg / 2 + 1));
  fftw_plan plan = fftw_plan_dft_r2c_1d(nseg, in, out, FFTW_ESTIMATE);
  double wss = 0.0, mean = 0.0;
  for (size_t k = 0; k < n; k++) mean += x[k];
  mean /= (double)n;
  for (int k = 0; k < nseg; k++) {
    w[k] = 0.5 - 0.5 * cos(2.0 * SP_PI * k / nseg);
    wss += w[k] * w[k];
  }
  memset(psd, 0, sizeof(double) * (size_t)(nseg / 2 + 1));
  int segs = 0;
  for (size_t s = 0; s + (size_t)nseg <= n; s += (size_t)nseg / 2, segs++) {
    for (int k = 0; k < nseg; k++) in[k] = (x[s + (size_t)k] - mean) * w[k];
    fftw_execute(plan);
    const double* o = (const double*)out;  // re, im pairs (fftw_complex may be C99 complex)
    for (int k = 0; k <= nseg / 2; k++) psd[k] += o[2 * k] * o[2 * k] + o[2 * k + 1] * o[2 * k + 1];
  }
  for (int k = 0; k <= nseg / 2; k++) {
    psd[k] *= dt / (wss * segs);
    if (k > 0 && k < nseg / 2) psd[k] *= 2.0;
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  free(w);
}
#endif

#endif
