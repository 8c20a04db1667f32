// The paper's Dryden turbulence: G_i(s) = K_i / (T_i s + 1) driven by white noise
// of one-sided PSD 1 (per rad/s), i.e. autocorrelation R_n(tau) = pi delta(tau).
//
// Stationary variance, derived here (not taken from the library):
//   var_i = int_0^inf |G_i(j w)|^2 * 1 dw = K_i^2 int_0^inf dw / (1 + (w T_i)^2)
//         = K_i^2 pi / (2 T_i).
//   x: K^2 = sigma^2 L / (pi V), T = L / V       ->  var_x = sigma_x^2 / 2
//   y, z: same K^2, T = 2 L / (3 V)              ->  var   = 3 sigma^2 / 4
// whatever V. The output is an Ornstein-Uhlenbeck process, so sampled every dt
// its lag-1 autocorrelation is exp(-dt / T_i), and its one-sided PSD per rad/s is
// K_i^2 / (1 + (w T_i)^2).
#include <stdlib.h>

#include "test_util.h"
#include "wind/wind_internal.h"  // qw_turb_advance, qw_turb_variance (src/)
#ifdef QW_TEST_HAVE_FFTW
#include <fftw3.h>
#endif

// K_i and T_i straight from the paper's formulas
static void paper_k_t(const qw_turbulence* tb, double v, double K[3], double T[3]) {
  for (int i = 0; i < 3; i++) {
    K[i] = tb->sigma[i] * sqrt(tb->length[i] / (QWT_PI * v));
    T[i] = (i == 0 ? 1.0 : 2.0 / 3.0) * tb->length[i] / v;
  }
}

static qw_model turb_model(void) {
  const char* sets[] = {"wind.turbulence.enabled=true", NULL};
  return qwt_model(sets);
}

// run n steps of qw_turb_advance at fixed v, dt after a burn-in; store the samples
static double* run_filter(const qw_model* m, double v, double dt, long n, uint64_t seed) {
  double* x = malloc(sizeof(double) * 3 * (size_t)n);
  assert_non_null(x);
  qw_rng r;
  qw_rng_seed(&r, seed);
  double s[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 20000; i++) qw_turb_advance(m, v, dt, s, &r);  // burn-in
  for (long k = 0; k < n; k++) {
    qw_turb_advance(m, v, dt, s, &r);
    for (int i = 0; i < 3; i++) x[3 * k + i] = s[i];
  }
  return x;
}

// the library's variance equals K^2 pi / (2 T) computed from the paper's K and T,
// and sigma^2/2, 3 sigma^2/4, 3 sigma^2/4, at any V
static void test_turb_variance_formula(void** state) {
  (void)state;
  qw_model m = turb_model();
  double var[3];
  qw_turb_variance(&m.wind.turb, var);
  const double* sg = m.wind.turb.sigma;
  assert_rel(var[0], 0.5 * sg[0] * sg[0], 1e-14);
  assert_rel(var[1], 0.75 * sg[1] * sg[1], 1e-14);
  assert_rel(var[2], 0.75 * sg[2] * sg[2], 1e-14);
  const double vs[] = {0.5, 1.0, 5.0, 9.57, 73.2, 300.0};
  for (size_t j = 0; j < sizeof vs / sizeof vs[0]; j++) {
    double K[3], T[3];
    paper_k_t(&m.wind.turb, vs[j], K, T);
    for (int i = 0; i < 3; i++) assert_rel(var[i], K[i] * K[i] * QWT_PI / (2.0 * T[i]), 1e-13);
  }
  // compile caches the same numbers
  for (int i = 0; i < 3; i++) assert_rel(m.derived.par.turb_var[i], var[i], 1e-15);
}

// long run: sample variance within 3% of the analytic one, lag-1 autocorrelation
// exp(-dt/T), at two speeds (the variance must not depend on V)
static void check_long_run(double v, double dt, uint64_t seed) {
  qw_model m = turb_model();
  const long n = 2000000;
  double* x = run_filter(&m, v, dt, n, seed);
  double K[3], T[3];
  paper_k_t(&m.wind.turb, v, K, T);
  for (int i = 0; i < 3; i++) {
    double want = K[i] * K[i] * QWT_PI / (2.0 * T[i]);
    double sum = 0.0;
    for (long k = 0; k < n; k++) sum += x[3 * k + i];
    double mean = sum / (double)n;
    double s2 = 0.0, c1 = 0.0;
    for (long k = 0; k < n; k++) {
      double e = x[3 * k + i] - mean;
      s2 += e * e;
      if (k + 1 < n) c1 += e * (x[3 * (k + 1) + i] - mean);
    }
    double var = s2 / (double)(n - 1);
    double rho = c1 / s2;
    double a = exp(-dt / T[i]);
    // the mean of an OU process over n samples: sd = sqrt(var (1+a)/(1-a) / n)
    double sd_mean = sqrt(want * (1.0 + a) / (1.0 - a) / (double)n);
    // lag-1 estimator sd ~ sqrt((1 - a^2) / n)
    double sd_rho = sqrt((1.0 - a * a) / (double)n);
    print_message("V %.1f dt %.3g axis %d: var %.6g (analytic %.6g, rel %.4f), rho %.6f (exp(-dt/T) "
                  "%.6f), mean %.3g\n", v, dt, i, var, want, var / want - 1.0, rho, a, mean);
    assert_rel(var, want, 0.03);
    assert_near(rho, a, 5.0 * sd_rho);
    assert_near(mean, 0.0, 5.0 * sd_mean);
  }
  free(x);
}

static void test_turb_long_run_fast(void** state) {
  (void)state;
  check_long_run(73.2, 0.1, 12345);  // T_x = 5 dt, T_z = 0.46 dt
}

static void test_turb_long_run_slow(void** state) {
  (void)state;
  check_long_run(20.0, 0.5, 54321);  // T_x = 3.66 dt, T_z = 0.33 dt
}

// same seed: the identical sequence; another seed: a different one
static void test_turb_seed_reproducible(void** state) {
  (void)state;
  qw_model m = turb_model();
  const long n = 20000;
  double* a = run_filter(&m, 5.0, 0.001, n, 42);
  double* b = run_filter(&m, 5.0, 0.001, n, 42);
  double* c = run_filter(&m, 5.0, 0.001, n, 43);
  assert_memory_equal(a, b, sizeof(double) * 3 * (size_t)n);
  long differ = 0;
  for (long k = 0; k < 3 * n; k++) differ += a[k] != c[k];
  assert_true(differ == 3 * n);  // every sample differs
  free(a);
  free(b);
  free(c);

  // the same through the simulator: bit-identical flights for one seed
  qw_model full = qw_model_default();
  const char* sets[] = {"scenario.duration=12", "scenario.stats_t0=0", NULL};
  qwt_apply(&full, sets);
  qwt_compile(&full);
  qw_data d1, d2, d3;
  assert_int_equal(qwt_run(&full, 7, &d1, NULL), QW_OK);
  assert_int_equal(qwt_run(&full, 7, &d2, NULL), QW_OK);
  assert_int_equal(qwt_run(&full, 8, &d3, NULL), QW_OK);
  assert_memory_equal(&d1.body, &d2.body, sizeof d1.body);
  assert_memory_equal(d1.wind.turb, d2.wind.turb, sizeof d1.wind.turb);
  assert_true(d1.body.pos[0] != d3.body.pos[0] && d1.body.pos[1] != d3.body.pos[1]);
  assert_true(d1.wind.turb[0] != d3.wind.turb[0]);
}

// the simulator: no turbulence before t_start, a stationary draw at the onset,
// and V = |V_e - (V_wq + V_wt)| floored at v_floor (or v_fixed)
static void test_turb_onset_and_speed(void** state) {
  (void)state;
  qw_turbulence tb = {.enabled = 1, .model = QW_TURB_DRYDEN_PAPER, .sigma = {1, 1, 1},
                      .length = {1, 1, 1}, .speed = QW_TURB_V_RELATIVE, .v_floor = 1.5,
                      .v_fixed = 7.0};
  assert_near(qw_turb_speed_of(&tb, 4.0), 4.0, 0.0);
  assert_near(qw_turb_speed_of(&tb, 0.2), 1.5, 0.0);
  assert_near(qw_turb_speed_of(&tb, 0.0), 1.5, 0.0);
  tb.speed = QW_TURB_V_FIXED;
  assert_near(qw_turb_speed_of(&tb, 4.0), 7.0, 0.0);

  const char* sets[] = {"scenario.duration=11", "scenario.stats_t0=0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 3);
  while (d.time < 9.9985) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    for (int i = 0; i < 3; i++) assert_true(d.wind.turb[i] == 0.0);
  }
  for (int k = 0; k < 1000; k++) {
    double vr2 = 0.0;
    for (int i = 0; i < 3; i++) {
      double e = d.body.vel[i] - d.wind.shear[i] - d.wind.gust[i];
      vr2 += e * e;
    }
    assert_int_equal(qw_step(&m, &d), QW_OK);
    if (k > 0) assert_near(d.wind_state.speed, fmax(sqrt(vr2), m.wind.turb.v_floor), 1e-12);
  }
  for (int i = 0; i < 3; i++) {
    assert_true(d.wind.turb[i] != 0.0);
    assert_near(d.wind.total[i], d.wind.shear[i] + d.wind.gust[i] + d.wind.turb[i], 1e-15);
  }
}

// the same statistics for the turbulence the simulator puts into the wind (d->wind.turb),
// through qw_step: open loop at the hover speeds with no aero coupling (the vehicle
// floats, the wind does not act on it), the largest dt 0.1 s, V fixed at 183 m/s
// (T_x = 2 dt), 2e5 steps
static void test_turb_in_simulator(void** state) {
  (void)state;
  const char* sets[] = {"scenario.kind=open-loop", "aero.flapping=false", "aero.drag=false",
                        "scenario.dt=0.1", "scenario.duration=20000", "scenario.stats_t0=0",
                        "scenario.log_rate=0", "wind.turbulence.t_start=0",
                        "wind.turbulence.speed=fixed", "wind.turbulence.v_fixed=183",
                        "scenario.ground_h=-1e9", NULL};
  qw_model m = qwt_model(sets);
  const long n = 200000;
  double K[3], T[3];
  paper_k_t(&m.wind.turb, 183.0, K, T);
  qw_data d;
  qw_reset(&m, &d, 2468);
  double s2[3] = {0, 0, 0}, c1[3] = {0, 0, 0}, prev[3];
  for (int i = 0; i < 3; i++) prev[i] = d.wind.turb[i];
  for (long k = 0; k < n; k++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    for (int i = 0; i < 3; i++) {
      double x = d.wind.turb[i];
      s2[i] += x * x;
      c1[i] += x * prev[i];
      prev[i] = x;
    }
  }
  for (int i = 0; i < 3; i++) {
    double want = K[i] * K[i] * QWT_PI / (2.0 * T[i]), a = exp(-0.1 / T[i]);
    double var = s2[i] / (double)n, rho = c1[i] / s2[i];
    print_message("simulator axis %d: var %.5f (analytic %.5f), rho %.5f (exp(-dt/T) %.5f)\n", i,
                  var, want, rho, a);
    assert_rel(var, want, 0.03);
    assert_near(rho, a, 5.0 * sqrt((1.0 - a * a) / (double)n) + 2e-3);
  }
}

// at the onset the filters start from the stationary distribution (no transient):
// over many seeds the first state has the stationary variance on each axis
static void test_turb_onset_stationary(void** state) {
  (void)state;
  const char* sets[] = {"wind.turbulence.t_start=0", NULL};
  qw_model m = qwt_model(sets);
  const int n = 4000;
  double s2[3] = {0, 0, 0};
  for (int k = 0; k < n; k++) {
    qw_data d;
    qw_reset(&m, &d, (uint64_t)(1000 + k));
    for (int i = 0; i < 3; i++) s2[i] += d.wind.turb[i] * d.wind.turb[i];
  }
  for (int i = 0; i < 3; i++) {
    double var = s2[i] / n;
    print_message("onset axis %d: variance %.4f, stationary %.4f\n", i, var, m.derived.par.turb_var[i]);
    assert_rel(var, m.derived.par.turb_var[i], 5.0 * sqrt(2.0 / n));  // 5 sd of a chi^2_n / n
  }
}

#ifdef QW_TEST_HAVE_FFTW
// Welch PSD (Hann, 50% overlap), one-sided per rad/s, against K^2 / (1 + (w T)^2)
// within 1 dB in log bands over two decades, w_N/300 .. w_N/3 (higher, aliasing of
// the sampled continuous spectrum exceeds a few tenths of a dB: at w_N/3 the images
// add ~8%), and against the exact spectrum of the sampled process up to 0.9 w_N.
static void test_turb_psd_welch(void** state) {
  (void)state;
  qw_model m = turb_model();
  const double v = 115.6, dt = 0.01;  // corners 1/T_x = 3.2 rad/s .. 1/T_z = 35 rad/s
  const long n = 2000000;
  const int N = 8192;
  double* x = run_filter(&m, v, dt, n, 777);
  double K[3], T[3];
  paper_k_t(&m.wind.turb, v, K, T);
  double* in = fftw_malloc(sizeof(double) * (size_t)N);
  fftw_complex* out = fftw_malloc(sizeof(fftw_complex) * (size_t)(N / 2 + 1));
  fftw_plan plan = fftw_plan_dft_r2c_1d(N, in, out, FFTW_ESTIMATE);
  double* psd = calloc((size_t)(N / 2 + 1), sizeof(double));
  double win[8192], wsum2 = 0.0;
  for (int j = 0; j < N; j++) {
    win[j] = 0.5 * (1.0 - cos(2.0 * QWT_PI * j / N));
    wsum2 += win[j] * win[j];
  }
  const double wn = QWT_PI / dt, dw = 2.0 * QWT_PI / (N * dt);
  for (int i = 0; i < 3; i++) {
    for (int k = 0; k <= N / 2; k++) psd[k] = 0.0;
    int segs = 0;
    for (long s0 = 0; s0 + N <= n; s0 += N / 2, segs++) {
      double mean = 0.0;
      for (int j = 0; j < N; j++) mean += x[3 * (s0 + j) + i];
      mean /= N;
      for (int j = 0; j < N; j++) in[j] = win[j] * (x[3 * (s0 + j) + i] - mean);
      fftw_execute(plan);
      for (int k = 1; k < N / 2; k++)
        psd[k] += (out[k][0] * out[k][0] + out[k][1] * out[k][1]) * dt / (QWT_PI * wsum2);
    }
    for (int k = 1; k < N / 2; k++) psd[k] /= segs;

    // continuous form, 20 log bands over w_N/300 .. w_N/3
    const int nb = 20;
    double lo = wn / 300.0, hi = wn / 3.0, worst = 0.0;
    for (int b = 0; b < nb; b++) {
      double w0 = lo * pow(hi / lo, (double)b / nb), w1 = lo * pow(hi / lo, (double)(b + 1) / nb);
      double meas = 0.0, want = 0.0;
      int cnt = 0;
      for (int k = (int)ceil(w0 / dw); k * dw < w1; k++, cnt++) {
        double w = k * dw;
        meas += psd[k];
        want += K[i] * K[i] / (1.0 + w * T[i] * w * T[i]);
      }
      assert_true(cnt >= 2);
      double db = 10.0 * log10(meas / want);
      if (fabs(db) > fabs(worst)) worst = db;
      if (fabs(db) > 1.0)
        print_error("axis %d band %.3g..%.3g rad/s: %.3f dB off K^2/(1+(wT)^2)\n", i, w0, w1, db);
      assert_true(fabs(db) <= 1.0);
    }
    // exact sampled-OU spectrum: (dt/pi) var (1 - a^2) / (1 - 2 a cos(w dt) + a^2)
    double a = exp(-dt / T[i]), var = K[i] * K[i] * QWT_PI / (2.0 * T[i]), worst_d = 0.0;
    for (int b = 0; b < nb; b++) {
      double w0 = lo * pow(0.9 * wn / lo, (double)b / nb);
      double w1 = lo * pow(0.9 * wn / lo, (double)(b + 1) / nb);
      double meas = 0.0, want = 0.0;
      for (int k = (int)ceil(w0 / dw); k * dw < w1; k++) {
        meas += psd[k];
        want += dt / QWT_PI * var * (1.0 - a * a) / (1.0 - 2.0 * a * cos(k * dw * dt) + a * a);
      }
      double db = 10.0 * log10(meas / want);
      if (fabs(db) > fabs(worst_d)) worst_d = db;
      assert_true(fabs(db) <= 1.0);
    }
    print_message("axis %d: %d segments, worst band %.3f dB (continuous), %.3f dB (sampled)\n", i,
                  segs, worst, worst_d);
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  free(psd);
  free(x);
}
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_turb_variance_formula),
      cmocka_unit_test(test_turb_long_run_fast),
      cmocka_unit_test(test_turb_long_run_slow),
      cmocka_unit_test(test_turb_seed_reproducible),
      cmocka_unit_test(test_turb_onset_and_speed),
      cmocka_unit_test(test_turb_onset_stationary),
      cmocka_unit_test(test_turb_in_simulator),
#ifdef QW_TEST_HAVE_FFTW
      cmocka_unit_test(test_turb_psd_welch),
#endif
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
