// Every turbulence model at two steps (1 ms and 20 ms): the sample variance within 3% of
// the model's analytic variance, and the Welch PSD within 1 dB of the analytic spectrum
// over the two decades below the Nyquist frequency fN: against the spectrum of the sampled
// process (the continuous one with its aliases folded in, which is what an exact
// discretisation must give) up to fN, and against the continuous spectrum itself up to
// where the folding reaches 0.5 dB. The filter corners sit inside the band, so it holds
// both the flat part and the roll-off. The same for the angular rates p, q, r.
#include "wind_test.h"
#include "spectra.h"

#define NSAMP (1u << 21)
#define NSEG 4096

static const char* const models[4] = {"dryden-paper", "dryden-mil-f-8785c",
                                      "dryden-mil-hdbk-1797", "von-karman"};

typedef struct series {
  double* x[6];  // u v w p q r
  sp_turb an;    // the analytic description
} series;

// generate NSAMP steps of model k at step dt (V fixed), collecting the turbulence axes;
// the u corner V/(2 pi L_u) at fN/30 (1 ms: V dt/L_u = 0.10) or fN/15 (20 ms: 0.21), the
// rate-filter corners V/(8b) near fN/20
static void generate(int k, double dt, int rates, series* s) {
  double V = 50.0, fN = 0.5 / dt, fc = fN / (dt < 5e-3 ? 30.0 : 15.0);
  double Lu = V / (2.0 * WT_PI * fc);
  double given[3] = {Lu, 0.7 * Lu, 0.45 * Lu};
  double b = 20.0 * V / (8.0 * fN);
  char s_model[96], s_dt[64], s_len[128], s_b[64];
  snprintf(s_model, sizeof s_model, "wind.turbulence.model=%s", models[k]);
  snprintf(s_dt, sizeof s_dt, "scenario.dt=%.17g", dt);
  snprintf(s_len, sizeof s_len, "wind.turbulence.length=%.17g,%.17g,%.17g", given[0], given[1],
           given[2]);
  snprintf(s_b, sizeof s_b, "wind.turbulence.span=%.17g", b);
  const char* sets[] = {s_model, s_dt, s_len, s_b,
                        "scenario.duration=100000", "scenario.log_rate=0",
                        "wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.t_start=0", "wind.turbulence.speed=fixed",
                        "wind.turbulence.v_fixed=50", "wind.turbulence.sigma=1.2,0.9,0.6",
                        "wind.turbulence.axes=earth",
                        rates ? "wind.turbulence.rates=true" : "wind.turbulence.rates=false",
                        NULL};
  qw_model m = wt_model(sets);
  qw_data* d = wt_data();
  qw_reset(&m, d, 7 + (uint64_t)k + (dt < 5e-3 ? 0 : 100));
  double pos[3] = {0.0, 0.0, -5.0}, vel[3] = {0.0, 0.0, 0.0};
  for (int c = 0; c < 6; c++) s->x[c] = malloc(sizeof(double) * NSAMP);
  for (size_t n = 0; n < NSAMP; n++) {
    wt_wind_step(&m, d, pos, vel);
    for (int c = 0; c < 3; c++) {
      s->x[c][n] = d->wind.turb_uvw[c];
      s->x[3 + c][n] = d->wind.turb_pqr[c];
    }
  }
  free(d);
  s->an.kind = k == 0 ? SP_PAPER : (k == 3 ? SP_VK : SP_MIL);
  for (int i = 0; i < 3; i++) {
    s->an.sigma[i] = i == 0 ? 1.2 : (i == 1 ? 0.9 : 0.6);
    s->an.L[i] = given[i] * (k == 2 && i > 0 ? 2.0 : 1.0);  // MIL-HDBK-1797 half lengths
  }
  s->an.V = V;
  s->an.b = b;
}

static void series_free(series* s) {
  for (int c = 0; c < 6; c++) free(s->x[c]);
}

static double sample_var(const double* x, size_t n) {
  double mean = 0.0, m2 = 0.0;
  for (size_t i = 0; i < n; i++) {
    double dlt = x[i] - mean;
    mean += dlt / (double)(i + 1);
    m2 += dlt * (x[i] - mean);
  }
  return m2 / (double)(n - 1);
}

// compare the Welch PSD of x with fn over [fN/100, f_hi] in bands of 1/10 decade;
// aliased: against the sampled spectrum, else against the continuous one up to where
// aliasing reaches 0.5 dB (the top of the last band compared in *f_reached); returns the
// worst dB
static double worst_db(const double* x, double dt, sp_fn fn, const sp_turb* an, int i,
                       int aliased, double f_hi, const char* what, double* f_reached) {
  static double psd[NSEG / 2 + 1];
  sp_welch(x, NSAMP, NSEG, dt, psd);
  double fs = 1.0 / dt, fN = 0.5 * fs, df = fs / NSEG, worst = 0.0;
  for (double e = -2.0; e < -1e-9; e += 0.1) {
    double f0 = fN * pow(10.0, e), f1 = fN * pow(10.0, e + 0.1);
    if (f0 >= f_hi) break;
    if (f1 > f_hi) f1 = f_hi;
    double meas = 0.0, ana = 0.0;
    int cnt = 0;
    for (int kk = (int)ceil(f0 / df); kk * df < f1 && kk < NSEG / 2; kk++, cnt++) {
      meas += psd[kk];
      ana += aliased ? sp_aliased_hz(fn, an, i, kk * df, dt) : sp_hz(fn, an, i, kk * df);
    }
    if (cnt == 0) continue;
    if (!aliased) {
      // the continuous spectrum only where sampling folds less than 0.5 dB onto it
      double fm = 0.5 * (f0 + f1);
      if (10.0 * log10(sp_aliased_hz(fn, an, i, fm, dt) / sp_hz(fn, an, i, fm)) > 0.5) break;
      *f_reached = f1;
    }
    double db = 10.0 * log10(meas / ana);
    if (fabs(db) > fabs(worst)) worst = db;
    if (fabs(db) > 1.0)
      print_error("%s: %.4g-%.4g Hz: measured %.4g, analytic %.4g (%+.2f dB)\n", what, f0, f1,
                  meas / cnt, ana / cnt, db);
  }
  return worst;
}

static void check_model(int k, double dt, int rates) {
  series s;
  generate(k, dt, rates, &s);
  double fN = 0.5 / dt;
  int bad = 0;
  for (int c = 0; c < (rates ? 6 : 3); c++) {
    sp_fn fn = c < 3 ? sp_velocity : sp_rate;
    int i = c % 3;
    char what[128];
    snprintf(what, sizeof what, "%s dt %g %s", models[k], dt, (const char*[]){"u", "v", "w", "p", "q", "r"}[c]);
    double var = sample_var(s.x[c], NSAMP), want = sp_variance(fn, &s.an, i);
    double f_top = 0.0, f_cont = 0.0;
    double a = worst_db(s.x[c], dt, fn, &s.an, i, 1, fN, what, &f_top);
    double b = worst_db(s.x[c], dt, fn, &s.an, i, 0, fN, what, &f_cont);
    printf("  %-30s variance %.5f / analytic %.5f = %.4f; worst %+.2f dB (sampled, to fN), "
           "%+.2f dB (continuous, to %.2g fN)\n", what, var, want, var / want, a, b, f_cont / fN);
    if (!(fabs(var / want - 1.0) <= 0.03)) {
      print_error("%s: variance %.6g, analytic %.6g\n", what, var, want);
      bad = 1;
    }
    if (!(fabs(a) <= 1.0 && fabs(b) <= 1.0)) bad = 1;
  }
  series_free(&s);
  assert_false(bad);
}

static void test_dryden_paper(void** st) {
  (void)st;
  check_model(0, 1e-3, 0);
  check_model(0, 2e-2, 0);
}
static void test_dryden_8785c(void** st) {
  (void)st;
  check_model(1, 1e-3, 0);
  check_model(1, 2e-2, 0);
}
static void test_dryden_1797(void** st) {
  (void)st;
  check_model(2, 1e-3, 0);
  check_model(2, 2e-2, 0);
}
static void test_von_karman(void** st) {
  (void)st;
  check_model(3, 1e-3, 0);
  check_model(3, 2e-2, 0);
}
// p, q, r (MIL-F-8785C forms) with the Dryden and von Karman velocity filters
static void test_rates(void** st) {
  (void)st;
  check_model(1, 1e-3, 1);
  check_model(1, 2e-2, 1);
  check_model(3, 1e-3, 1);
  check_model(3, 2e-2, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dryden_paper), cmocka_unit_test(test_dryden_8785c),
      cmocka_unit_test(test_dryden_1797),  cmocka_unit_test(test_von_karman),
      cmocka_unit_test(test_rates),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
