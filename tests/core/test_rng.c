// Seeded RNG: uniform on [0, 1) with mean 1/2 and variance 1/12; normals with
// mean 0, variance 1, the normal's 1-sigma mass and fourth moment 3; seeding.
#include "test_util.h"

#define N 2000000

static void test_rng_uniform_moments(void** state) {
  (void)state;
  qw_rng r;
  qw_rng_seed(&r, 2024);
  double s = 0.0, s2 = 0.0, lo = 1.0, hi = 0.0;
  long below_quarter = 0;
  for (long i = 0; i < N; i++) {
    double u = qw_rng_uniform(&r);
    assert_true(u >= 0.0 && u < 1.0);
    s += u;
    if (u < lo) lo = u;
    if (u > hi) hi = u;
    below_quarter += u < 0.25;
  }
  double mean = s / N;
  qw_rng_seed(&r, 2024);
  for (long i = 0; i < N; i++) {
    double e = qw_rng_uniform(&r) - mean;
    s2 += e * e;
  }
  double var = s2 / (N - 1);
  // sd of the mean sqrt(1/12/N); of the variance sqrt((1/80 - 1/144)/N)
  assert_near(mean, 0.5, 5.0 * sqrt(1.0 / 12.0 / N));
  assert_near(var, 1.0 / 12.0, 5.0 * sqrt((1.0 / 80.0 - 1.0 / 144.0) / N));
  assert_near((double)below_quarter / N, 0.25, 5.0 * sqrt(0.25 * 0.75 / N));
  assert_true(lo < 1e-5 && hi > 1.0 - 1e-5);
}

static void test_rng_normal_moments(void** state) {
  (void)state;
  qw_rng r;
  qw_rng_seed(&r, 99);
  double s = 0.0, s2 = 0.0, s4 = 0.0;
  long in1 = 0;
  for (long i = 0; i < N; i++) {
    double z = qw_rng_normal(&r);
    assert_true(isfinite(z));
    s += z;
    s2 += z * z;
    s4 += z * z * z * z;
    in1 += fabs(z) < 1.0;
  }
  double mean = s / N, var = s2 / N - mean * mean, m4 = s4 / N;
  assert_near(mean, 0.0, 5.0 * sqrt(1.0 / N));
  assert_near(var, 1.0, 5.0 * sqrt(2.0 / N));
  assert_near(m4, 3.0, 5.0 * sqrt(96.0 / N));  // var(z^4) = 105 - 9
  double p1 = erf(1.0 / sqrt(2.0));            // 0.6827
  assert_near((double)in1 / N, p1, 5.0 * sqrt(p1 * (1.0 - p1) / N));
}

// consecutive normals are uncorrelated (the polar method hands out pairs)
static void test_rng_normal_pairs_uncorrelated(void** state) {
  (void)state;
  qw_rng r;
  qw_rng_seed(&r, 5);
  double c = 0.0;
  for (long i = 0; i < N / 2; i++) {
    double a = qw_rng_normal(&r), b = qw_rng_normal(&r);
    c += a * b;
  }
  assert_near(c / (N / 2), 0.0, 5.0 / sqrt(N / 2));
}

static void test_rng_seeding(void** state) {
  (void)state;
  qw_rng a, b, c;
  qw_rng_seed(&a, 1);
  qw_rng_seed(&b, 1);
  qw_rng_seed(&c, 2);
  int same_c = 0;
  for (int i = 0; i < 1000; i++) {
    uint64_t x = qw_rng_next(&a), y = qw_rng_next(&b), z = qw_rng_next(&c);
    assert_true(x == y);
    same_c += x == z;
  }
  assert_int_equal(same_c, 0);
  // reseeding restarts the sequence, normals included (no stale spare)
  qw_rng_seed(&a, 11);
  double z0 = qw_rng_normal(&a);
  (void)qw_rng_normal(&a);
  (void)qw_rng_normal(&a);  // leaves a spare behind
  qw_rng_seed(&a, 11);
  assert_true(qw_rng_normal(&a) == z0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rng_uniform_moments),
      cmocka_unit_test(test_rng_normal_moments),
      cmocka_unit_test(test_rng_normal_pairs_uncorrelated),
      cmocka_unit_test(test_rng_seeding),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
