// wind_spectrum: the table of docs/wind.md. For each turbulence model at 1 ms and 20 ms,
// 2^21 steps at V = 50 m/s (the parameters of test_turb_spectra.c): the sample variance
// against the analytic one, and Welch's PSD of u, v, w in bands of 1/10 decade at five
// frequencies against the analytic spectrum of the sampled process (aliases folded in)
// and the continuous spectrum, in dB. Markdown on standard output.
//   wind_spectrum             u, v, w of every model
//   wind_spectrum --rates     p, q, r (dryden-mil-f-8785c and von-karman)
//   wind_spectrum --von-karman  the rational approximations against the exact spectra
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/quadwind.h"
#include "wind/wind_internal.h"  // qw_turb_filter_build (src/)
#include "spectra.h"

#define NSAMP (1u << 21)
#define NSEG 4096

static const char* const models[4] = {"dryden-paper", "dryden-mil-f-8785c",
                                      "dryden-mil-hdbk-1797", "von-karman"};

static int generate(int k, double dt, int rates, double* x[6], sp_turb* an) {
  double V = 50.0, fN = 0.5 / dt, fc = fN / (dt < 5e-3 ? 30.0 : 15.0);
  double Lu = V / (2.0 * SP_PI * fc), given[3] = {Lu, 0.7 * Lu, 0.45 * Lu};
  double b = 20.0 * V / (8.0 * fN);
  char s[6][128];
  snprintf(s[0], sizeof s[0], "wind.turbulence.model=%s", models[k]);
  snprintf(s[1], sizeof s[1], "scenario.dt=%.17g", dt);
  snprintf(s[2], sizeof s[2], "wind.turbulence.length=%.17g,%.17g,%.17g", given[0], given[1],
           given[2]);
  snprintf(s[3], sizeof s[3], "wind.turbulence.span=%.17g", b);
  snprintf(s[4], sizeof s[4], "wind.turbulence.rates=%s", rates ? "true" : "false");
  snprintf(s[5], sizeof s[5], "wind.turbulence.v_fixed=%.17g", V);
  const char* fixed[] = {"scenario.duration=100000", "scenario.log_rate=0", "scenario.stats_t0=0",
                         "wind.shear.enabled=false", "wind.gust.enabled=false",
                         "wind.turbulence.t_start=0", "wind.turbulence.speed=fixed",
                         "wind.turbulence.sigma=1.2,0.9,0.6", "wind.turbulence.axes=earth", NULL};
  qw_model m = qw_model_default();
  char err[256], key[96];
  for (int i = 0; i < 6; i++)
    if (qw_param_apply(&m, s[i], err, sizeof err)) return fprintf(stderr, "%s\n", err), -1;
  for (int i = 0; fixed[i]; i++)
    if (qw_param_apply(&m, fixed[i], err, sizeof err)) return fprintf(stderr, "%s\n", err), -1;
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) return fprintf(stderr, "%s\n", err), -1;
  qw_data* d = calloc(1, sizeof *d);
  if (!d) return -1;
  qw_reset(&m, d, 7 + (uint64_t)k + (dt < 5e-3 ? 0 : 100));  // as the test
  for (size_t n = 0; n < NSAMP; n++) {
    qw_wind_prepare(&m, d);
    d->step++;
    d->time = (double)d->step * dt;
    qw_wind_advance(&m, d);
    for (int c = 0; c < 3; c++) {
      x[c][n] = d->wind_state.turb.uvw[c];
      x[3 + c][n] = d->wind_state.turb.pqr[c];
    }
  }
  free(d);
  an->kind = k == 0 ? SP_PAPER : (k == 3 ? SP_VK : SP_MIL);
  for (int i = 0; i < 3; i++) {
    an->sigma[i] = i == 0 ? 1.2 : (i == 1 ? 0.9 : 0.6);
    an->L[i] = given[i] * (k == 2 && i > 0 ? 2.0 : 1.0);
  }
  an->V = V;
  an->b = b;
  return 0;
}

// the von Karman rational filters against the exact spectra, in omega L / V
static int von_karman_table(void) {
  printf("| omega L / V | u: rational / exact, dB | v, w: rational / exact, dB |\n|---|---|---|\n");
  const double xs[] = {0.01, 0.1, 0.3, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0, 1000.0};
  for (size_t j = 0; j < sizeof xs / sizeof xs[0]; j++) {
    double r[2];
    for (int i = 0; i < 2; i++)
      r[i] = 10.0 * log10(qw_turb_psd(QW_TURB_VON_KARMAN, i, 1.0, 1.0, 1.0, xs[j]) /
                          qw_von_karman_psd_exact(i, 1.0, 1.0, 1.0, xs[j]));
    printf("| %g | %+.3f | %+.3f |\n", xs[j], r[0], r[1]);
  }
  double var[3];
  for (int ch = 0; ch < 3; ch++) {
    qw_turb_filter f;
    qw_turb_filter_build(QW_TURB_VON_KARMAN, ch, 0.0, &f);
    var[ch] = f.var[0];
  }
  printf("\nVariance of the rational filters: u %.4f sigma^2, v and w %.4f sigma^2.\n", var[0],
         var[1]);
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && !strcmp(argv[1], "--von-karman")) return von_karman_table();
  int rates = argc > 1 && !strcmp(argv[1], "--rates");
  double* x[6];
  for (int c = 0; c < 6; c++) x[c] = malloc(sizeof(double) * NSAMP);
  static double psd[NSEG / 2 + 1];
  const double fr[5] = {0.01, 0.03, 0.1, 0.3, 0.9};  // band centres / fN
  const char* axes = rates ? "pqr" : "uvw";
  printf("| model | dt | axis | variance / analytic |");
  for (int j = 0; j < 5; j++) printf(" %g fN |", fr[j]);
  printf("\n|---|---|---|---|");
  for (int j = 0; j < 5; j++) printf("---|");
  printf("\n");
  for (int k = rates ? 1 : 0; k < 4; k += rates ? 2 : 1)
    for (int di = 0; di < 2; di++) {
      double dt = di ? 0.02 : 0.001, fs = 1.0 / dt, fN = 0.5 * fs, df = fs / NSEG;
      sp_turb an;
      if (generate(k, dt, rates, x, &an)) return 1;
      for (int c = 0; c < 3; c++) {
        int ch = rates ? 3 + c : c;
        sp_fn fn = rates ? sp_rate : sp_velocity;
        double mean = 0.0, m2 = 0.0;
        for (size_t n = 0; n < NSAMP; n++) mean += x[ch][n];
        mean /= NSAMP;
        for (size_t n = 0; n < NSAMP; n++) m2 += (x[ch][n] - mean) * (x[ch][n] - mean);
        double var = m2 / (NSAMP - 1), want = sp_variance(fn, &an, c);
        sp_welch(x[ch], NSAMP, NSEG, dt, psd);
        printf("| %s | %g ms | %c | %.4f |", models[k], dt * 1e3, axes[c], var / want);
        for (int j = 0; j < 5; j++) {
          double f0 = fN * fr[j] * pow(10.0, -0.05), f1 = fN * fr[j] * pow(10.0, 0.05);
          if (f1 > fN) f1 = fN;
          double meas = 0.0, sa = 0.0, sc = 0.0;
          for (int kk = (int)ceil(f0 / df); kk * df < f1 && kk < NSEG / 2; kk++) {
            meas += psd[kk];
            sa += sp_aliased_hz(fn, &an, c, kk * df, dt);
            sc += sp_hz(fn, &an, c, kk * df);
          }
          printf(" %+.2f / %+.2f |", 10.0 * log10(meas / sa), 10.0 * log10(meas / sc));
        }
        printf("\n");
      }
    }
  printf("\nEach frequency cell: measured against the sampled spectrum / against the "
         "continuous spectrum, dB (Welch, Hann, %d-sample segments, half overlap, %u steps; "
         "bands of 1/10 decade).\n", NSEG, NSAMP);
  for (int c = 0; c < 6; c++) free(x[c]);
  return 0;
}
