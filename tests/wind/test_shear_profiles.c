// Mean wind over height: the log law against the MIL-F-8785C worked ratios (both
// roughness values), the power law, and in the wind field the direction, the vertical
// component and the onset; the RK-stage wind (qw_wind_stage) equal to the sample.
#include "wind_test.h"

// u_w / W20 = ln(h/z0) / ln(20/z0), h in ft (units cancel)
static void test_log_law_mil_ratios(void** st) {
  (void)st;
  const double h[4] = {3.0, 10.0, 100.0, 1000.0};
  const double r015[4] = {0.61, 0.86, 1.33, 1.80}, r2[4] = {0.18, 0.70, 1.70, 2.70};
  qw_shear s = {1, 0.0, 1.0, 20.0, 0.15, 0.0, QW_SHEAR_LOG, 0.0, 0.0};
  for (int i = 0; i < 4; i++) {
    double r = qw_shear_speed(&s, h[i]);
    printf("  z0 0.15 ft, h %6.0f ft: %.4f\n", h[i], r);
    wt_near(round(r * 100.0) / 100.0, r015[i], 1e-12);
  }
  s.z0 = 2.0;
  for (int i = 0; i < 4; i++) {
    double r = qw_shear_speed(&s, h[i]);
    printf("  z0 2 ft,    h %6.0f ft: %.4f\n", h[i], r);
    wt_near(round(r * 100.0) / 100.0, r2[i], 1e-12);
  }
  // the paper's values in metres: 20 ft = 6.096 m, z0 0.046 / 0.61 m
  qw_shear p = {1, 0.0, 5.0, 6.096, 0.046, 0.0, QW_SHEAR_LOG, 0.0, 0.0};
  wt_rel(qw_shear_speed(&p, 6.096), 5.0, 1e-15);
  wt_rel(qw_shear_speed(&p, 1.0), 5.0 * log(1.0 / 0.046) / log(6.096 / 0.046), 1e-14);
}

static void test_power_law(void** st) {
  (void)st;
  qw_shear s = {1, 0.0, 4.0, 10.0, 0.5, 0.0, QW_SHEAR_POWER, 1.0 / 7.0, 0.0};
  wt_rel(qw_shear_speed(&s, 10.0), 4.0, 1e-15);
  wt_rel(qw_shear_speed(&s, 20.0), 4.0 * pow(2.0, 1.0 / 7.0), 1e-14);
  wt_rel(qw_shear_speed(&s, 0.1), 4.0 * pow(0.01, 1.0 / 7.0), 1e-14);
  // defined down to the ground (z0 plays no part), 0 at and below it
  assert_true(qw_shear_speed(&s, 0.3) > 0.0);
  assert_true(qw_shear_speed(&s, 0.0) == 0.0);
  assert_true(qw_shear_speed(&s, -1.0) == 0.0);
  s.alpha = 0.0;  // uniform
  for (double h = 0.1; h < 500.0; h *= 3.0) wt_rel(qw_shear_speed(&s, h), 4.0, 1e-15);
}

// in the wind field: along the azimuth, a vertical component (air moving up: earth -z),
// from t_start; qw_wind_stage (the RK stages) equals the sample's shear + gust
static void test_direction_vertical_onset(void** st) {
  (void)st;
  for (int prof = 0; prof < 2; prof++) {
    const char* sets[] = {prof ? "wind.shear.profile=power" : "wind.shear.profile=log",
                          "wind.shear.azimuth=135", "wind.shear.v_vertical=0.8",
                          "wind.shear.t_start=2", "wind.gust.enabled=false",
                          "wind.turbulence.enabled=false", "wind.shear.alpha=0.2", NULL};
    qw_model m = wt_model(sets);
    qw_data* d = wt_data();
    qw_reset(&m, d, 1);
    const double hs[4] = {0.8, 3.0, 6.096, 40.0};
    for (int j = 0; j < 4; j++) {
      double pos[3] = {1.0, -2.0, -hs[j]};
      qw_wind_sample w;
      qw_wind_eval(&m, d, 1.99, pos, &w);
      for (int i = 0; i < 3; i++) assert_true(w.total[i] == 0.0);
      qw_wind_eval(&m, d, 2.0, pos, &w);
      double sp = qw_shear_speed(&m.wind.shear, hs[j]);
      wt_near(w.shear[0], sp * cos(135.0 * WT_DEG), 1e-12);
      wt_near(w.shear[1], sp * sin(135.0 * WT_DEG), 1e-12);
      wt_near(w.shear[2], -0.8, 1e-15);
      double mean[3];
      qw_wind_stage(&m, d, 2.0, pos, mean);
      for (int i = 0; i < 3; i++) wt_near(mean[i], w.shear[i] + w.gust[i], 1e-12);
    }
    free(d);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_log_law_mil_ratios),
      cmocka_unit_test(test_power_law),
      cmocka_unit_test(test_direction_vertical_onset),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
