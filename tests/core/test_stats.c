// Window statistics (Welford): sample mean and std of position - command and of the
// Euler angles, only for samples inside [stats_t0, stats_t1].
#include "test_util.h"

static void test_stats_known_sequence(void** state) {
  (void)state;
  const char* sets[] = {"scenario.stats_t0=1", "scenario.stats_t1=3", NULL};
  qw_model m = qwt_model(sets);  // hover at (0, 0, -5)
  qw_data d;
  qw_reset(&m, &d, 1);
  qw_stats st;
  qw_stats_init(&st);
  const double t[6] = {0.5, 1.0, 2.0, 3.0, 3.5, 10.0};
  const double x[6] = {100.0, 1.0, 2.0, 4.0, -100.0, 50.0};  // outside the window: 100, -100, 50
  for (int k = 0; k < 6; k++) {
    d.time = t[k];
    d.body.pos[0] = x[k];
    d.body.pos[1] = 2.0 * x[k];
    d.body.pos[2] = -5.0;
    d.euler[1] = 0.1 * x[k];
    qw_stats_add(&m, &d, &st);
  }
  // in the window: 1, 2, 4: mean 7/3, sample variance ((4/3)^2 + (1/3)^2 + (5/3)^2) / 2 = 7/3
  assert_near(st.pos_err[0].n, 3.0, 0.0);
  assert_near(st.pos_err[0].mean, 7.0 / 3.0, 1e-15);
  assert_near(qw_stat_std(&st.pos_err[0]), sqrt(7.0 / 3.0), 1e-15);
  assert_near(qw_stat_std(&st.pos_err[1]), 2.0 * sqrt(7.0 / 3.0), 1e-14);
  assert_near(qw_stat_std(&st.pos_err[2]), 0.0, 0.0);
  assert_near(qw_stat_std(&st.euler[1]), 0.1 * sqrt(7.0 / 3.0), 1e-15);
  assert_near(st.pos_err[0].min, 1.0, 0.0);
  assert_near(st.pos_err[0].max, 4.0, 0.0);
  // |error| = sqrt(5) x
  assert_near(st.err_norm.max, 4.0 * sqrt(5.0), 1e-14);
  assert_near(st.t0, 1.0, 0.0);
  assert_near(st.t1, 3.0, 0.0);
  // one sample: std 0 (not NaN); none: NaN (not a perfect hold)
  qw_stats one;
  qw_stats_init(&one);
  assert_true(isnan(qw_stat_std(&one.pos_err[0])));
  d.time = 2.0;
  qw_stats_add(&m, &d, &one);
  assert_true(qw_stat_std(&one.pos_err[0]) == 0.0);
}

// the error is taken against the command at the sample's time (tracking sine)
static void test_stats_track_reference(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  qw_scenario_set_track(&m);
  const char* sets[] = {"scenario.stats_t0=0", NULL};
  qwt_apply(&m, sets);
  qwt_compile(&m);
  qw_data d;
  qw_reset(&m, &d, 1);
  qw_stats st;
  qw_stats_init(&st);
  for (int k = 0; k < 100; k++) {
    d.time = 0.37 * k;
    double s = sin(0.2094 * d.time);
    d.body.pos[0] = s + 0.5;  // always 0.5 m north of the command
    d.body.pos[1] = s;
    d.body.pos[2] = -5.0 - s;  // h = 5 + sin
    qw_stats_add(&m, &d, &st);
  }
  assert_near(st.pos_err[0].mean, 0.5, 1e-12);
  assert_near(qw_stat_std(&st.pos_err[0]), 0.0, 1e-12);
  assert_near(st.pos_err[1].max, 0.0, 1e-12);
  assert_near(st.pos_err[2].max, 0.0, 1e-12);
}

// large offsets: Welford keeps the digits a naive sum of squares loses
static void test_stats_large_offset(void** state) {
  (void)state;
  const char* sets[] = {"scenario.stats_t0=0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  qw_stats st;
  qw_stats_init(&st);
  for (int k = 0; k < 1000; k++) {
    d.time = k;
    d.body.pos[0] = 1e8 + (k % 2 ? 1e-3 : -1e-3);
    qw_stats_add(&m, &d, &st);
  }
  // +-h alternating, n = 1000: sample std h sqrt(1000/999), h the half difference of
  // the two doubles actually stored (1e8 +- 1e-3 is not exact: ulp(1e8) = 1.5e-8)
  double hi = 1e8 + 1e-3, lo = 1e8 - 1e-3, h = 0.5 * (hi - lo);
  assert_rel(qw_stat_std(&st.pos_err[0]), h * sqrt(1000.0 / 999.0), 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stats_known_sequence),
      cmocka_unit_test(test_stats_track_reference),
      cmocka_unit_test(test_stats_large_offset),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
