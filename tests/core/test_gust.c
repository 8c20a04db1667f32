// 1-cosine discrete gust in the time domain (paper: x = V0 t, d_m = V0 t_m):
// 0 before the start, (Vm/2)(1 - cos(pi tau / t_m)) while rising, Vm after.
#include "test_util.h"
#include "quadwind/wind.h"

static const qw_gust G = {.enabled = 1, .t_start = 10.0, .t_peak = 3.0, .v_peak = 5.0, .azimuth = 0.0, .elevation = 0.0};  // the study's gust

static double closed_form(double vm, double tm, double tau) {
  if (tau < 0.0) return 0.0;
  if (tau > tm) return vm;
  return 0.5 * vm * (1.0 - cos(QWT_PI * tau / tm));
}

static void test_gust_zero_before_start(void** state) {
  (void)state;
  const double ts[] = {-100.0, 0.0, 5.0, 9.0, 9.999999};
  for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++) assert_true(qw_gust_shape(&G, ts[i] - G.t_start) == 0.0);
  assert_near(qw_gust_shape(&G, 10.0 - G.t_start), 0.0, 1e-15);  // starts from 0
}

static void test_gust_rise_matches_one_minus_cosine(void** state) {
  (void)state;
  for (int i = 0; i <= 300; i++) {
    double tau = 3.0 * i / 300.0;
    assert_near(qw_gust_shape(&G, 10.0 + tau - G.t_start), closed_form(5.0, 3.0, tau), 1e-12);
  }
  // another scale and a negative peak
  qw_gust g = {.enabled = 1, .t_start = 0.5, .t_peak = 0.7, .v_peak = -2.5, .azimuth = 0.0, .elevation = 0.0};
  for (int i = 0; i <= 70; i++) {
    double tau = 0.7 * i / 70.0;
    assert_near(qw_gust_shape(&g, 0.5 + tau - g.t_start), closed_form(-2.5, 0.7, tau), 1e-12);
  }
}

static void test_gust_half_value_at_half_time(void** state) {
  (void)state;
  assert_near(qw_gust_shape(&G, 10.0 + 1.5 - G.t_start), 2.5, 1e-12);
  // and the quarter points: (1 -+ cos(pi/4)) / 2
  assert_near(qw_gust_shape(&G, 10.75 - G.t_start), 2.5 * (1.0 - sqrt(0.5)), 1e-12);
  assert_near(qw_gust_shape(&G, 12.25 - G.t_start), 2.5 * (1.0 + sqrt(0.5)), 1e-12);
}

static void test_gust_peak_and_after(void** state) {
  (void)state;
  assert_near(qw_gust_shape(&G, 13.0 - G.t_start), 5.0, 1e-12);
  const double ts[] = {13.000001, 14.0, 60.0, 1e6};
  for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++) assert_true(qw_gust_shape(&G, ts[i] - G.t_start) == 5.0);
}

// continuous everywhere (in particular at the start and at the peak), monotone rise
static void test_gust_continuity_and_monotone(void** state) {
  (void)state;
  const double eps = 1e-7;
  // |dV/dt| <= pi Vm / (2 t_m): a jump larger than that slope allows is a discontinuity
  const double slope = QWT_PI * 5.0 / (2.0 * 3.0);
  const double knots[2] = {10.0, 13.0};
  for (int k = 0; k < 2; k++) {
    double a = qw_gust_shape(&G, knots[k] - eps - G.t_start), b = qw_gust_shape(&G, knots[k] + eps - G.t_start);
    assert_true(fabs(b - a) <= 2.0 * eps * slope + 1e-12);
  }
  double prev = -1.0;
  for (int i = 0; i <= 20000; i++) {
    double t = 9.0 + 5.0 * i / 20000.0;
    double v = qw_gust_shape(&G, t - G.t_start);
    assert_true(v >= prev);
    if (i > 0) assert_true(v - prev <= slope * (5.0 / 20000.0) + 1e-12);
    prev = v;
  }
}

// in the wind field: along azimuth/elevation, from t_start, independent of height
static void test_gust_in_wind_field(void** state) {
  (void)state;
  const char* sets[] = {"wind.shear.enabled=false", "wind.turbulence.enabled=false",
                        "wind.gust.azimuth=30", "wind.gust.elevation=20", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  double az = 30.0 * QWT_DEG, el = 20.0 * QWT_DEG;
  // positive elevation: the air moves up, i.e. toward earth -z (NED)
  double dir[3] = {cos(el) * cos(az), cos(el) * sin(az), -sin(el)};
  const double ts[] = {5.0, 10.0, 10.9, 11.5, 12.8, 13.0, 20.0};
  const double hs[] = {1.0, 5.0, 50.0};
  for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++)
    for (size_t j = 0; j < 3; j++) {
      double pos[3] = {1.0, 2.0, -hs[j]};
      qw_wind_sample w;
      qw_wind_eval(&m, &d, ts[i], pos, &w);
      double v = closed_form(5.0, 3.0, ts[i] - 10.0);
      for (int k = 0; k < 3; k++) {
        assert_near(w.gust[k], v * dir[k], 1e-12);
        assert_true(w.shear[k] == 0.0 && w.turb[k] == 0.0);
        assert_near(w.total[k], w.gust[k], 0.0);
      }
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gust_zero_before_start),
      cmocka_unit_test(test_gust_rise_matches_one_minus_cosine),
      cmocka_unit_test(test_gust_half_value_at_half_time),
      cmocka_unit_test(test_gust_peak_and_after),
      cmocka_unit_test(test_gust_continuity_and_monotone),
      cmocka_unit_test(test_gust_in_wind_field),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
