// Campaign aggregation and file-format unit tests: the Student-t quantile, the
// confidence interval and its 1/sqrt(seeds) shrinkage on synthetic data, the
// Wilson interval, seed derivation, sweep values, and runs.csv rows that read
// back bit for bit.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "quadwind/quadwind.h"
#include "quadwind/util.h"
#include "quadwind/campaign.h"
#include "qwio_util.h"

#define NEAR(a, b, tol)                                                                    \
  do {                                                                                     \
    double a_ = (a), b_ = (b);                                                             \
    if (!(fabs(a_ - b_) <= (tol))) fail_msg("%s = %.12g, expected %.12g (tol %g)", #a, a_, b_, \
                                            (double)(tol));                                \
  } while (0)

static void t_quantiles(void** st) {
  (void)st;
  // t(0.975, df) to 17 digits (mpmath: betainc root, 30 digits)
  NEAR(qwc_t975(1), 12.706204736174704, 1e-11);
  NEAR(qwc_t975(2), 4.3026527297494637, 1e-12);
  NEAR(qwc_t975(4), 2.7764451051977943, 1e-12);
  NEAR(qwc_t975(9), 2.2621571627982055, 1e-12);
  NEAR(qwc_t975(19), 2.0930240544083097, 1e-12);
  NEAR(qwc_t975(29), 2.0452296421327043, 1e-12);
  NEAR(qwc_t975(99), 1.9842169515864175, 1e-12);
  NEAR(qwc_t975(999), 1.9623414611334500, 1e-12);
  NEAR(qwc_t975(1000), 1.9623390808264085, 1e-12);
  NEAR(qwc_t975(1001), 1.9623367052808799, 1e-12);
  NEAR(qwc_t975(5000), 1.9604385517065079, 1e-12);
  NEAR(qwc_t975(100000), 1.9599877075346096, 1e-12);
  NEAR(qwc_t975(100000000), 1.9599640082627668, 1e-12);
  assert_true(isnan(qwc_t975(0)));
  // falls with df, also across the switch to the expansion at 1000
  for (int df = 1; df < 1200; df++) assert_true(qwc_t975(df + 1) < qwc_t975(df));
}

static void aggregate_exact(void** st) {
  (void)st;
  double x[5] = {1, 2, 3, 4, 5};
  qwc_agg a;
  qwc_aggregate(x, 5, 1, &a);
  assert_int_equal(a.n, 5);
  NEAR(a.mean, 3.0, 1e-15);
  NEAR(a.std, sqrt(2.5), 1e-15);
  double half = 2.7764451051977943 * sqrt(2.5) / sqrt(5.0);
  NEAR(a.ci_lo, 3.0 - half, 1e-9);
  NEAR(a.ci_hi, 3.0 + half, 1e-9);
  // NaN values are left out; a stride picks one column of a table
  double y[8] = {1, 99, NAN, 99, 3, 99, 5, 99};
  qwc_aggregate(y, 4, 2, &a);
  assert_int_equal(a.n, 3);
  NEAR(a.mean, 3.0, 1e-15);
  NEAR(a.std, 2.0, 1e-15);
  // one value: a mean, no spread; none: nothing
  qwc_aggregate(x, 1, 1, &a);
  assert_int_equal(a.n, 1);
  NEAR(a.mean, 1.0, 0);
  assert_true(isnan(a.std) && isnan(a.ci_lo) && isnan(a.ci_hi));
  qwc_aggregate(x, 0, 1, &a);
  assert_int_equal(a.n, 0);
  assert_true(isnan(a.mean));
}

// synthetic normal samples, sigma 2, mean 10
static void fill(qw_rng* r, double* x, int n) {
  for (int i = 0; i < n; i++) x[i] = 10.0 + 2.0 * qw_rng_normal(r);
}

static void ci_shrinks_as_inv_sqrt_n(void** st) {
  (void)st;
  enum { REPS = 400, NMAX = 4096 };
  double* x = malloc(NMAX * sizeof *x);
  assert_non_null(x);
  qw_rng r;
  qw_rng_seed(&r, 12345);
  double hw[6];
  int ns[6] = {16, 64, 256, 1024, 4096, 0};
  for (int k = 0; ns[k]; k++) {
    double sum = 0.0;
    for (int rep = 0; rep < REPS; rep++) {
      fill(&r, x, ns[k]);
      qwc_agg a;
      qwc_aggregate(x, ns[k], 1, &a);
      sum += 0.5 * (a.ci_hi - a.ci_lo);
    }
    hw[k] = sum / REPS;
    // half width * sqrt(n) / t = E[s], close to sigma (c4 > 0.98 for n >= 16)
    double scaled = hw[k] * sqrt((double)ns[k]) / qwc_t975(ns[k] - 1);
    NEAR(scaled, 2.0, 0.04);
    print_message("seeds %5d: mean 95%% half width %.5f, x sqrt(seeds) %.4f\n", ns[k], hw[k],
                  hw[k] * sqrt((double)ns[k]));
  }
  // four times the seeds: half the width
  for (int k = 1; ns[k]; k++) NEAR(hw[k - 1] / hw[k], 2.0 * qwc_t975(ns[k - 1] - 1) /
                                                          qwc_t975(ns[k] - 1), 0.06);
  for (int k = 2; ns[k]; k++) NEAR(hw[k - 1] / hw[k], 2.0, 0.06);
  free(x);
}

static void ci_coverage_is_95(void** st) {
  (void)st;
  // with 5 seeds the Student interval covers the true mean 95% of the time
  // (a normal-quantile interval would cover about 88%)
  enum { REPS = 20000, N = 5 };
  qw_rng r;
  qw_rng_seed(&r, 777);
  double x[N];
  int hit = 0;
  for (int rep = 0; rep < REPS; rep++) {
    fill(&r, x, N);
    qwc_agg a;
    qwc_aggregate(x, N, 1, &a);
    hit += a.ci_lo <= 10.0 && 10.0 <= a.ci_hi;
  }
  double cov = (double)hit / REPS;
  print_message("coverage with %d seeds: %.4f\n", N, cov);
  NEAR(cov, 0.95, 0.008);
}

static void wilson(void** st) {
  (void)st;
  double lo, hi;
  qwc_wilson95(0, 10, &lo, &hi);
  NEAR(lo, 0.0, 1e-12);
  NEAR(hi, 0.27753279986288, 1e-9);
  qwc_wilson95(5, 10, &lo, &hi);
  NEAR(lo, 0.23659309051, 1e-9);
  NEAR(hi, 0.76340690949, 1e-9);
  qwc_wilson95(10, 10, &lo, &hi);
  NEAR(hi, 1.0, 1e-12);
}

static void seeds(void** st) {
  (void)st;
  // splitmix64 from state 0: the reference first outputs
  assert_true(qwc_derive_seed(0, 0) == 0xE220A8397B1DCDAFULL);
  assert_true(qwc_derive_seed(0, 1) == 0x6E789E6AA1B965F4ULL);
  assert_true(qwc_derive_seed(0, 2) == 0x06C45D188009454FULL);
  assert_true(qwc_derive_seed(1, 0) != qwc_derive_seed(2, 0));
}

static uint64_t bits(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

static const char* const text =
    "name = \"unit\";\nseed = 3;\nseeds = 4;\n"
    "base = { scenario = { duration = 2.0; stats_t0 = 0.5; }; };\n"
    "sweep = ( { key = \"wind.shear.v_ref\"; from = 0.1; to = 0.3; step = 0.1; },\n"
    "          { key = \"controller.att_kp\"; values = ([5.0, 5.0, 2.0], [4.0, 4.0, 2.0]); },\n"
    "          { key = \"controller.att_kp[2]\"; values = [2.0]; } );\n";

static void sweep_values(void** st) {
  (void)st;
  qwc_campaign* c = NULL;
  char err[1024] = "";
  // one parameter twice (the whole array and an element): refused
  int rc = qwc_campaign_load_string(text, "unit.cfg", ".", 0, &c, err, sizeof err);
  assert_int_equal(rc, -1);
  assert_non_null(strstr(err, "unit.cfg:7: controller.att_kp[2]: swept twice"));
  char t2[1024];
  snprintf(t2, sizeof t2, "%s", text);
  char* p = strstr(t2, ",\n          { key = \"controller.att_kp[2]\"");
  assert_non_null(p);
  strcpy(p, " );\n");
  rc = qwc_campaign_load_string(t2, "unit.cfg", ".", 0, &c, err, sizeof err);
  if (rc) fail_msg("%s", err);
  assert_int_equal(qwc_campaign_points(c), 6);
  assert_int_equal(qwc_campaign_runs(c), 24);
  char buf[1024];
  // point 5 = v_ref 0.3 (not 0.30000000000000004), second gain vector; run 21 = seed index 1
  qwc_campaign_row_prefix(c, 21, buf, sizeof buf);
  char want[256];
  snprintf(want, sizeof want, "21,5,1,%llu,0.3,\"[4,4,2]\",",
           (unsigned long long)qwc_derive_seed(3, 21));
  assert_string_equal(buf, want);
  qw_model m;
  assert_int_equal(qwc_campaign_model(c, 5, &m, err, sizeof err), 0);
  assert_true(m.wind.shear.v_ref == 0.3);
  assert_true(m.controller.att_kp[0] == 4.0 && m.controller.att_kp[2] == 2.0);
  assert_true(m.scenario.duration == 2.0);

  // a row reads back bit for bit
  qwc_rec r;
  memset(&r, 0, sizeof r);
  r.run = 21;
  r.diverged = QW_DIV_TILT;
  r.t_div = 1.234567890123456789;
  for (int k = 0; k < QWC_NSTAT; k++) r.v[k] = k == 3 ? NAN : 1.0 / (k + 3.0) - 0.01 * k;
  size_t n = qwc_campaign_format_row(c, &r, buf, sizeof buf);
  assert_true(n > 0 && buf[n - 1] == '\n');
  char* f[64];
  int nf = qwio_csv_split(buf, f, 64);
  qwc_rec b;
  assert_int_equal(qwc_campaign_parse_row(c, (const char* const*)f, nf, &b), 0);
  assert_int_equal(b.run, r.run);
  assert_int_equal(b.diverged, r.diverged);
  assert_true(b.t_div == r.t_div);
  for (int k = 0; k < QWC_NSTAT; k++)
    assert_true(k == 3 ? isnan(b.v[k]) : bits(b.v[k]) == bits(r.v[k]));
  // a damaged row, or one of another run or point, is refused
  static const char* const bad[] = {
      "21,5,1,%llu,0.3,\"[4,4,2]\",0,tilt,,1,1,1,1,1,1,1,1,1,1,1,1,1",
      "21,5,1,%llu,0.3,\"[4,4,2]\",1,tilt,2.0,1,2",
      "21,5,1,%llu,0.3,\"[4,4,3]\",0,,,1,1,1,1,1,1,1,1,1,1,1,1,1",
      "21,4,1,%llu,0.3,\"[4,4,2]\",0,,,1,1,1,1,1,1,1,1,1,1,1,1,1",
      "21,5,1,%llu,0.3,\"[4,4,2]\",0,,,1,1,1,1,1,1,1,1,1,1,1,1,x",
      "21,5,1,%llu,0.3,\"[4,4,2]\",1,unknown,2.0,1,1,1,1,1,1,1,1,1,1,1,1,1"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(buf, sizeof buf, bad[i], (unsigned long long)qwc_derive_seed(3, 21));
    nf = qwio_csv_split(buf, f, 64);
    if (qwc_campaign_parse_row(c, (const char* const*)f, nf, &b) != -1) fail_msg("accepted: %s", bad[i]);
  }
  // the good row again with its fields: a well-formed row is read
  snprintf(buf, sizeof buf, "21,5,1,%llu,0.3,\"[4,4,2]\",0,,,1,1,1,1,1,1,1,1,1,1,1,1,1",
           (unsigned long long)qwc_derive_seed(3, 21));
  nf = qwio_csv_split(buf, f, 64);
  assert_int_equal(qwc_campaign_parse_row(c, (const char* const*)f, nf, &b), 0);
  qwc_campaign_free(c);

  // zip: side by side
  const char* z =
      "seeds = 2;\ncombine = \"zip\";\n"
      "sweep = ( { key = \"vehicle.mass\"; values = [1.4, 1.5, 1.6]; },\n"
      "          { key = \"aero.case\"; values = [\"none\", \"drag\", \"both\"]; } );\n";
  rc = qwc_campaign_load_string(z, "zip.cfg", ".", 0, &c, err, sizeof err);
  if (rc) fail_msg("%s", err);
  assert_int_equal(qwc_campaign_points(c), 3);
  qwc_campaign_row_prefix(c, 5, buf, sizeof buf);
  snprintf(want, sizeof want, "5,2,1,%llu,1.6,both,", (unsigned long long)qwc_derive_seed(1, 5));
  assert_string_equal(buf, want);
  qwc_campaign_free(c);
}

// qwc_fmt17 is printf's %.17g, byte for byte: random bit patterns, every
// decade, numbers near powers of ten and of two, subnormals, whole numbers
static void fmt17_is_printf(void** st) {
  (void)st;
  uint64_t x = 0x9E3779B97F4A7C15ULL;
  char a[64], b[64];
  long fast = 0;
  for (long i = 0; i < 3000000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    switch (i % 6) {
      case 0: memcpy(&v, &x, sizeof v); break;                          // any bits
      case 1: v = ldexp((double)(x >> 11), (int)(x % 200) - 150); break;  // 2^-150 .. 2^102
      case 2: v = (double)(x >> 11) * 0x1p-53 * pow(10.0, (double)(int)(x % 40) - 20); break;
      case 3: v = pow(10.0, (double)(int)(x % 600) - 300) * (1.0 + ((double)(x >> 40) - 8e6) * 1e-17); break;
      case 4: v = (double)(int64_t)(x >> 20) / (double)(1 + (x & 0xffff)); break;
      default: memcpy(&v, &x, sizeof v); v = ldexp(v, 0) * ((x & 1) ? 1e-300 : 1.0); break;
    }
    if (!isfinite(v)) continue;
    size_t n = qwc_fmt17(a, sizeof a, v);
    snprintf(b, sizeof b, "%.17g", v);
    if (strcmp(a, b) || n != strlen(b)) fail_msg("%%.17g of %a: '%s', qwc_fmt17 '%s'", v, b, a);
    fast++;
  }
  static const double edge[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1e16, 1e17, 9.999999999999999e16,
                                1e-5, 1e-4, 0.0001, 1e22, 1e23, 5e-324, 2.2250738585072014e-308,
                                1.7976931348623157e308, 123456789012345678.0, 0.3, 2.0 / 3.0,
                                100.0, 1234.5, 9007199254740993.0, 4.35e-5, 99999999999999999.0};
  for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++) {
    qwc_fmt17(a, sizeof a, edge[i]);
    snprintf(b, sizeof b, "%.17g", edge[i]);
    if (strcmp(a, b)) fail_msg("%%.17g of %a: '%s', qwc_fmt17 '%s'", edge[i], b, a);
  }
  print_message("qwc_fmt17 = %%.17g on %ld values\n", fast);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(t_quantiles),
      cmocka_unit_test(aggregate_exact),
      cmocka_unit_test(ci_shrinks_as_inv_sqrt_n),
      cmocka_unit_test(ci_coverage_is_95),
      cmocka_unit_test(wilson),
      cmocka_unit_test(seeds),
      cmocka_unit_test(sweep_values),
      cmocka_unit_test(fmt17_is_printf),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
