// Turbulence parameters from the situation: the MIL low-altitude rules against the worked
// values, the probability-of-exceedance table, the interpolation between 1000 and 2000 ft,
// the severity presets, MIL-HDBK-1797's half lengths, and the parameters following the
// vehicle's height during a run.
#include "wind_test.h"

static void test_low_altitude_worked_values(void** st) {
  (void)st;
  double s[3], L[3];
  qw_turb_low_altitude(10.0, 1.0, s, L);
  printf("  h = 10 ft: L_u = %.2f ft, sigma_u/sigma_w = %.3f\n", L[0], s[0] / s[2]);
  wt_near(L[0], 75.6, 0.05);
  wt_near(s[0] / s[2], 1.96, 0.005);
  qw_turb_low_altitude(100.0, 1.0, s, L);
  printf("  h = 100 ft: L_u = %.2f ft, sigma_u/sigma_w = %.3f\n", L[0], s[0] / s[2]);
  wt_near(L[0], 505.0, 0.5);
  wt_near(s[0] / s[2], 1.72, 0.005);
  // L_v = L_u, L_w = h, sigma_v = sigma_u, sigma_w = 0.1 W20
  for (double h = 10.0; h < 1000.0; h *= 1.7) {
    qw_turb_low_altitude(h, 30.0, s, L);
    wt_near(L[1], L[0], 0.0);
    wt_near(L[2], h, 0.0);
    wt_near(s[1], s[0], 0.0);
    wt_near(s[2], 3.0, 1e-15);
  }
  // at 1000 ft the rules meet the isotropic form: L = h, sigma_u = sigma_w
  qw_turb_low_altitude(1000.0, 30.0, s, L);
  wt_near(L[0], 1000.0, 1e-9);
  wt_near(s[0], s[2], 1e-12);
}

static void test_poe_table(void** st) {
  (void)st;
  wt_near(qw_turb_poe_sigma(4, 7500.0), 10.1, 1e-12);
  wt_near(qw_turb_poe_sigma(6, 3750.0), 23.0, 1e-12);
  wt_near(qw_turb_poe_sigma(3, 35000.0), 0.4, 1e-12);
  wt_near(qw_turb_poe_sigma(7, 80000.0), 7.2, 1e-12);
  wt_near(qw_turb_poe_sigma(1, 7500.0), 0.0, 0.0);  // trailing zeros of the table
  wt_near(qw_turb_poe_sigma(1, 500.0), 3.2, 1e-12);
  // linear between altitudes
  wt_near(qw_turb_poe_sigma(4, 5625.0), 0.5 * (10.6 + 10.1), 1e-12);
  wt_near(qw_turb_poe_sigma(5, 20000.0), 0.5 * (11.6 + 9.7), 1e-12);
  // held beyond the ends
  wt_near(qw_turb_poe_sigma(2, 100.0), 4.2, 1e-12);
  wt_near(qw_turb_poe_sigma(6, 1e6), 5.1, 1e-12);
  // levels outside 1..7
  assert_true(isnan(qw_turb_poe_sigma(0, 5000.0)));
  assert_true(isnan(qw_turb_poe_sigma(8, 5000.0)));
}

static qw_model mil_model(const char* model, const char* severity, const char* extra) {
  char a[96], b[96];
  snprintf(a, sizeof a, "wind.turbulence.model=%s", model);
  snprintf(b, sizeof b, "wind.turbulence.severity=%s", severity);
  const char* sets[] = {a, b, "wind.turbulence.params=mil", extra ? extra : "wind.turbulence.w20=5",
                        NULL};
  return wt_model(sets);
}

// above 2000 ft: isotropic, sigma from the table (light = POE 1e-2, moderate 1e-3, severe
// 1e-5), L = 1750 ft (Dryden) or 2500 ft (von Karman)
static void test_medium_high_altitude(void** st) {
  (void)st;
  const char* sev[3] = {"light", "moderate", "severe"};
  const int level[3] = {3, 4, 6};
  for (int k = 0; k < 3; k++)
    for (int vk = 0; vk < 2; vk++) {
      qw_model m = mil_model(vk ? "von-karman" : "dryden-mil-f-8785c", sev[k], NULL);
      double s[3], L[3], sp;
      const double hs[3] = {2000.0, 5000.0, 30000.0};
      for (int j = 0; j < 3; j++) {
        qw_turb_params_at(&m, hs[j] * WT_FT, s, L, &sp);
        for (int i = 0; i < 3; i++) {
          wt_rel(s[i], qw_turb_poe_sigma(level[k], hs[j]) * WT_FT, 1e-12);
          wt_rel(L[i], (vk ? 2500.0 : 1750.0) * WT_FT, 1e-12);
        }
      }
    }
}

// between 1000 and 2000 ft the parameters go linearly from the low-altitude values at
// 1000 ft to the table's at 2000 ft; continuous at both ends
static void test_interpolation_1000_2000(void** st) {
  (void)st;
  qw_model m = mil_model("dryden-mil-f-8785c", "moderate", NULL);
  double w20 = 30.0 * 0.514444, slo[3], llo[3], s[3], L[3];
  qw_turb_low_altitude(1000.0, w20, slo, llo);
  double shi = qw_turb_poe_sigma(4, 2000.0) * WT_FT;
  for (double h = 1000.0; h <= 2000.0; h += 125.0) {
    qw_turb_params_at(&m, h * WT_FT, s, L, NULL);
    double f = (h - 1000.0) / 1000.0;
    for (int i = 0; i < 3; i++) {
      wt_rel(s[i], slo[i] + f * (shi - slo[i]), 1e-12);
      wt_rel(L[i], (llo[i] + f * (1750.0 - llo[i])) * WT_FT, 1e-12);
    }
  }
  double a[3], b[3], la[3], lb[3];
  const double edges[2] = {1000.0, 2000.0};
  for (int e = 0; e < 2; e++) {
    qw_turb_params_at(&m, (edges[e] - 1e-6) * WT_FT, a, la, NULL);
    qw_turb_params_at(&m, (edges[e] + 1e-6) * WT_FT, b, lb, NULL);
    for (int i = 0; i < 3; i++) {
      wt_rel(a[i], b[i], 1e-8);
      wt_rel(la[i], lb[i], 1e-8);
    }
  }
}

// low altitude in SI: the presets' W20, the shear's W20, the paper's defaults at 5 m,
// the height floor
static void test_low_altitude_in_model(void** st) {
  (void)st;
  const char* sev[3] = {"light", "moderate", "severe"};
  const double kt[3] = {15.0, 30.0, 45.0};
  for (int k = 0; k < 3; k++) {
    qw_model m = mil_model("dryden-mil-f-8785c", sev[k], NULL);
    double s[3], L[3], ws[3], wl[3];
    qw_turb_params_at(&m, 30.0, s, L, NULL);
    qw_turb_low_altitude(30.0 / WT_FT, kt[k] * 0.514444, ws, wl);
    for (int i = 0; i < 3; i++) {
      wt_rel(s[i], ws[i], 1e-12);
      wt_rel(L[i], wl[i] * WT_FT, 1e-12);
    }
  }
  // W20 = 5 m/s at h = 5 m: the paper's default sigma and lengths (docs/wind.md)
  qw_model m = mil_model("dryden-paper", "custom", "wind.turbulence.w20=5");
  double s[3], L[3];
  qw_turb_params_at(&m, 5.0, s, L, NULL);
  const double want_s[3] = {0.97, 0.97, 0.50}, want_l[3] = {36.6, 36.6, 5.0};
  for (int i = 0; i < 3; i++) {
    wt_near(s[i], want_s[i], 0.005);
    wt_near(L[i], want_l[i], 0.05);
  }
  // severity shear: W20 is the shear's speed at 20 ft (here its reference height)
  m = mil_model("dryden-mil-f-8785c", "shear", "wind.shear.v_ref=8");
  double ws[3], wl[3];
  qw_turb_params_at(&m, 50.0, s, L, NULL);
  qw_turb_low_altitude(50.0 / WT_FT, 8.0, ws, wl);
  for (int i = 0; i < 3; i++) wt_rel(s[i], ws[i], 1e-9);
  // below h_min (10 ft by default) the parameters are those at h_min
  double s0[3], l0[3];
  qw_turb_params_at(&m, 0.5, s, L, NULL);
  qw_turb_params_at(&m, 10.0 * WT_FT, s0, l0, NULL);
  for (int i = 0; i < 3; i++) {
    wt_near(s[i], s0[i], 0.0);
    wt_near(L[i], l0[i], 0.0);
  }
}

// MIL-HDBK-1797 writes v and w with half lengths: the same filters (MIL-F-8785C lengths)
// from the height, and explicit lengths taken as half lengths
static void test_hdbk_1797_half_lengths(void** st) {
  (void)st;
  qw_model a = mil_model("dryden-mil-f-8785c", "moderate", NULL);
  qw_model b = mil_model("dryden-mil-hdbk-1797", "moderate", NULL);
  const double hs[4] = {5.0, 100.0, 450.0, 3000.0};
  for (int j = 0; j < 4; j++) {
    double sa[3], la[3], sb[3], lb[3];
    qw_turb_params_at(&a, hs[j], sa, la, NULL);
    qw_turb_params_at(&b, hs[j], sb, lb, NULL);
    for (int i = 0; i < 3; i++) {
      wt_near(sa[i], sb[i], 0.0);
      wt_near(la[i], lb[i], 0.0);
    }
  }
  const char* sets[] = {"wind.turbulence.model=dryden-mil-hdbk-1797",
                        "wind.turbulence.length=100,50,20", NULL};
  qw_model e = wt_model(sets);
  double s[3], L[3];
  qw_turb_params_at(&e, 5.0, s, L, NULL);
  wt_near(L[0], 100.0, 0.0);
  wt_near(L[1], 100.0, 0.0);
  wt_near(L[2], 40.0, 0.0);
  // the analytic spectra agree: 1797 with L_v = 50 is 8785C with L_v = 100
  for (double w = 0.01; w < 100.0; w *= 3.0)
    wt_rel(qw_turb_psd(QW_TURB_DRYDEN_1797, 1, 1.0, 50.0, 10.0, w),
           qw_turb_psd(QW_TURB_DRYDEN_8785C, 1, 1.0, 100.0, 10.0, w), 1e-12);
}

// in a run the parameters follow the vehicle's height (within the tolerance)
static void test_parameters_follow_height(void** st) {
  (void)st;
  const char* sets[] = {"wind.turbulence.model=von-karman", "wind.turbulence.params=mil",
                        "wind.turbulence.severity=moderate", "wind.turbulence.t_start=0",
                        "wind.shear.enabled=false", "wind.gust.enabled=false",
                        "scenario.stats_t0=0", NULL};
  qw_model m = wt_model(sets);
  qw_data* d = wt_data();
  qw_reset(&m, d, 1);
  double vel[3] = {0.0, 0.0, -20.0};  // climbing at 20 m/s
  for (int k = 0; k < 30000; k++) {
    double pos[3] = {0.0, 0.0, -5.0 - 20.0 * k * m.scenario.dt};
    wt_wind_step(&m, d, pos, vel);
    if (k % 5000 == 4999) {
      double s[3], L[3];
      qw_turb_params_at(&m, -pos[2], s, L, NULL);
      printf("  h = %6.1f m: sigma_w %.3f m/s (expected %.3f), L_w %.2f m (expected %.2f)\n",
             -pos[2], d->wind_state.turb.sigma[2], s[2], d->wind_state.turb.length[2], L[2]);
      for (int i = 0; i < 3; i++) {
        wt_rel(d->wind_state.turb.sigma[i], s[i], 2e-3);
        wt_rel(d->wind_state.turb.length[i], L[i], 2e-3);
      }
    }
  }
  free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_low_altitude_worked_values),
      cmocka_unit_test(test_poe_table),
      cmocka_unit_test(test_medium_high_altitude),
      cmocka_unit_test(test_interpolation_1000_2000),
      cmocka_unit_test(test_low_altitude_in_model),
      cmocka_unit_test(test_hdbk_1797_half_lengths),
      cmocka_unit_test(test_parameters_follow_height),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
