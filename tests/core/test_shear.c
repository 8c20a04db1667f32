// Log-law wind shear V_wq = V' ln(h/Z0) / ln(h'/Z0) (paper, "wind shear").
#include "test_util.h"
#include "quadwind/wind.h"

// (designated initialisers: the remaining fields zero, i.e. the paper's log law)

// the paper's formula, written out independently of the library
static double log_law(double v_ref, double h_ref, double z0, double h) {
  return v_ref * log(h / z0) / log(h_ref / z0);
}

// V_wq at several heights against the formula, for both of the paper's Z0
static void test_shear_against_log_law(void** state) {
  (void)state;
  const double z0s[2] = {0.046, 0.61};  // take-off/landing, other phases
  const double hs[] = {0.7, 1.0, 2.0, 5.0, 6.096, 10.0, 50.0, 300.0};
  for (int k = 0; k < 2; k++) {
    qw_shear s = {.enabled = 1, .t_start = 0.0, .v_ref = 5.0, .h_ref = 6.096, .z0 = z0s[k], .azimuth = 0.0};
    for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) {
      double want = log_law(5.0, 6.096, z0s[k], hs[i]);
      assert_rel(qw_shear_speed(&s, hs[i]), want, 1e-14);
    }
    // at the reference height the speed is exactly V'
    assert_rel(qw_shear_speed(&s, 6.096), 5.0, 1e-15);
  }
}

// V_wq is linear in V' (also for a negative V')
static void test_shear_linear_in_v_ref(void** state) {
  (void)state;
  qw_shear a = {.enabled = 1, .t_start = 0.0, .v_ref = 1.0, .h_ref = 6.096, .z0 = 0.61, .azimuth = 0.0};
  qw_shear b = a;
  b.v_ref = -3.5;
  for (double h = 0.8; h < 100.0; h *= 1.7)
    assert_rel(qw_shear_speed(&b, h), -3.5 * qw_shear_speed(&a, h), 1e-14);
}

// the MIL-F-8785C worked example: h' = 20 ft, z0 = 0.15 ft (units cancel)
static void test_shear_mil_ratios(void** state) {
  (void)state;
  qw_shear s = {.enabled = 1, .t_start = 0.0, .v_ref = 1.0, .h_ref = 20.0, .z0 = 0.15, .azimuth = 0.0};
  const double h[4] = {3.0, 10.0, 100.0, 1000.0};
  const double ratio[4] = {0.61, 0.86, 1.33, 1.80};
  for (int i = 0; i < 4; i++) {
    double r = qw_shear_speed(&s, h[i]);
    // rounded to 2 decimals the published ratio
    assert_near(round(r * 100.0) / 100.0, ratio[i], 1e-12);
  }
}

// at and below Z0 the log law is undefined/negative: the library gives 0, never NaN
static void test_shear_at_and_below_z0(void** state) {
  (void)state;
  qw_shear s = {.enabled = 1, .t_start = 0.0, .v_ref = 5.0, .h_ref = 6.096, .z0 = 0.61, .azimuth = 0.0};
  const double hs[] = {0.61, 0.6, 0.3, 1e-9, 0.0, -1.0, -100.0};
  for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) {
    double v = qw_shear_speed(&s, hs[i]);
    assert_true(isfinite(v));
    assert_true(v == 0.0);
  }
  // just above Z0 it is small and positive (continuous at Z0)
  double v = qw_shear_speed(&s, 0.61 * (1.0 + 1e-9));
  assert_true(v > 0.0 && v < 1e-8);
}

// monotone increasing in h above Z0 for V' > 0
static void test_shear_monotone(void** state) {
  (void)state;
  qw_shear s = {.enabled = 1, .t_start = 0.0, .v_ref = 5.0, .h_ref = 6.096, .z0 = 0.046, .azimuth = 0.0};
  double prev = qw_shear_speed(&s, 0.047);
  for (double h = 0.05; h < 1000.0; h *= 1.1) {
    double v = qw_shear_speed(&s, h);
    assert_gt(v, prev);
    prev = v;
  }
}

// the wind field uses the same law (with precomputed logs), along the azimuth,
// horizontal, and only from t_start
static void test_shear_in_wind_field(void** state) {
  (void)state;
  const char* sets[] = {"wind.gust.enabled=false", "wind.turbulence.enabled=false",
                        "wind.shear.azimuth=90", "wind.shear.t_start=2", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  const double hs[] = {0.3, 0.61, 1.0, 5.0, 6.096, 20.0};
  for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) {
    double pos[3] = {3.0, -4.0, -hs[i]};
    qw_wind_sample w;
    qw_wind_eval(&m, &d, 1.999, pos, &w);
    for (int k = 0; k < 3; k++) assert_true(w.total[k] == 0.0);  // before the onset
    qw_wind_eval(&m, &d, 2.0, pos, &w);
    double want = hs[i] <= 0.61 ? 0.0 : log_law(5.0, 6.096, 0.61, hs[i]);
    assert_near(w.shear[0], 0.0, 1e-15 * (1.0 + fabs(want)));  // azimuth 90: due east
    assert_near(w.shear[1], want, 1e-13 * (1.0 + fabs(want)));
    assert_true(w.shear[2] == 0.0);
    for (int k = 0; k < 3; k++) {
      assert_true(w.gust[k] == 0.0 && w.turb[k] == 0.0);
      assert_true(w.total[k] == w.shear[k]);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shear_against_log_law), cmocka_unit_test(test_shear_linear_in_v_ref),
      cmocka_unit_test(test_shear_mil_ratios),      cmocka_unit_test(test_shear_at_and_below_z0),
      cmocka_unit_test(test_shear_monotone),        cmocka_unit_test(test_shear_in_wind_field),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
