// Turbulence paths the other wind tests do not run: the paper's filters (dryden-paper) with
// the MIL parameters of the height, and the turbulence axes turned to a mean wind whose
// azimuth is not 0.
#include "wind_test.h"

// MIL-F-8785C low altitude (h in ft, W20 in m/s): sigma_w = 0.1 W20,
// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, L_u = L_v = h / (..)^1.2, L_w = h
static void mil_low(double h_ft, double w20, double sigma[3], double length_m[3]) {
  double d = 0.177 + 0.000823 * h_ft;
  sigma[2] = 0.1 * w20;
  sigma[0] = sigma[1] = sigma[2] / pow(d, 0.4);
  length_m[0] = length_m[1] = h_ft / pow(d, 1.2) * WT_FT;
  length_m[2] = h_ft * WT_FT;
}

// dryden-paper, params = mil, at a fixed height h (m) and fixed V (m/s): the filters take
// the MIL sigma and lengths of h; the paper's stationary variances are sigma_u^2 / 2 and
// 3 sigma_{v,w}^2 / 4, its lag-1 correlations exp(-V dt / T) with T_u = L / V and
// T_{v,w} = 2 L / (3 V). Statistics over n steps, tolerances 5 standard errors of the
// estimates for a first-order autoregression.
static void test_dryden_paper_with_mil_parameters(void** st) {
  (void)st;
  const double h = 10.0, V = 200.0, w20 = 8.0;
  char pos[64], vf[64], w[64];
  snprintf(pos, sizeof pos, "scenario.init_pos=0,0,%g", -h);
  snprintf(vf, sizeof vf, "wind.turbulence.v_fixed=%g", V);
  snprintf(w, sizeof w, "wind.turbulence.w20=%g", w20);
  const char* sets[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.model=dryden-paper", "wind.turbulence.params=mil",
                        "wind.turbulence.severity=custom", w, "wind.turbulence.t_start=0",
                        "wind.turbulence.speed=fixed", vf, "scenario.dt=0.1", "scenario.log_rate=10", pos, NULL};
  qw_model m = wt_model(sets);
  const double dt = m.scenario.dt;
  qw_data* d = wt_data();
  qw_reset(&m, d, 7);
  assert_true(d->wind_state.turb.started);
  double sigma[3], len[3];
  mil_low(h / WT_FT, w20, sigma, len);
  for (int i = 0; i < 3; i++) {
    wt_rel(d->wind_state.turb.sigma[i], sigma[i], 1e-12);
    wt_rel(d->wind_state.turb.length[i], len[i], 1e-12);
  }
  // not the explicit defaults the paper's model otherwise uses
  assert_true(fabs(d->wind_state.turb.sigma[0] - m.wind.turb.sigma[0]) > 0.1);

  const long n = 200000;
  const double nd = (double)n;
  const double p[3] = {0.0, 0.0, -h}, v0[3] = {0.0, 0.0, 0.0};
  double s1[3] = {0}, s2[3] = {0}, s11[3] = {0}, prev[3];
  for (int i = 0; i < 3; i++) prev[i] = d->wind_state.turb.uvw[i];
  for (long k = 0; k < n; k++) {
    wt_wind_step(&m, d, p, v0);
    for (int i = 0; i < 3; i++) {
      double x = d->wind_state.turb.uvw[i];
      s1[i] += x;
      s2[i] += x * x;
      s11[i] += x * prev[i];
      prev[i] = x;
    }
  }
  for (int i = 0; i < 3; i++) wt_rel(d->wind_state.turb.sigma[i], sigma[i], 1e-12);  // height held
  for (int i = 0; i < 3; i++) {
    double var_exp = (i == 0 ? 0.5 : 0.75) * sigma[i] * sigma[i];
    double a = exp(-V * dt / ((i == 0 ? 1.0 : 2.0 / 3.0) * len[i]));
    double mean = s1[i] / nd, var = s2[i] / nd - mean * mean;
    double r1 = (s11[i] / nd - mean * mean) / var;
    double se_var = sqrt(2.0 * (1.0 + a * a) / ((1.0 - a * a) * nd));  // relative
    double se_r1 = sqrt((1.0 - a * a) / nd);
    print_message("axis %d: var %.5f (MIL %.5f, se %.2f%%), lag-1 %.4f (%.4f)\n", i, var,
                  var_exp, 100.0 * se_var, r1, a);
    wt_rel(var, var_exp, 5.0 * se_var);
    wt_near(r1, a, 5.0 * se_r1);
  }
  free(d);
}

// axes = mean-wind with the shear toward azimuth az: u along the mean wind, v to its right,
// w down, so the earth-frame turbulence is u (cos az, sin az, 0) + v (-sin az, cos az, 0)
// + w (0, 0, 1), to rounding. The paper's filters and a standard model, two azimuths; and
// axes = earth leaves them unturned.
static void test_axes_turned_to_the_mean_wind(void** st) {
  (void)st;
  const char* models[2] = {"dryden-paper", "dryden-mil-f-8785c"};
  const double azs[2] = {30.0, -120.0};
  for (int k = 0; k < 4; k++) {
    double az_deg = azs[k % 2];
    char mdl[64], az[64];
    snprintf(mdl, sizeof mdl, "wind.turbulence.model=%s", models[k / 2]);
    snprintf(az, sizeof az, "wind.shear.azimuth=%g", az_deg);
    const char* sets[] = {"wind.gust.enabled=false", "wind.shear.t_start=0",
                          "wind.turbulence.t_start=0", "wind.turbulence.axes=mean-wind", mdl,
                          az, NULL};
    qw_model m = wt_model(sets);
    assert_false(m.derived.par.turb_identity);
    const double c = cos(az_deg * WT_DEG), s = sin(az_deg * WT_DEG);
    qw_data* d = wt_data();
    qw_reset(&m, d, 3);
    // the mean wind blows along u
    double sh = hypot(d->wind.shear[0], d->wind.shear[1]);
    assert_true(sh > 1.0);
    wt_near(d->wind.shear[0] / sh, c, 1e-12);
    wt_near(d->wind.shear[1] / sh, s, 1e-12);
    const double p[3] = {0.0, 0.0, -5.0}, v0[3] = {1.0, -0.5, 0.0};
    double max_h = 0.0;
    for (int step = 0; step < 2000; step++) {
      wt_wind_step(&m, d, p, v0);
      const double* t = d->wind_state.turb.uvw;
      double e[3] = {c * t[0] - s * t[1], s * t[0] + c * t[1], t[2]};
      double tol = 1e-15 * (fabs(t[0]) + fabs(t[1]) + fabs(t[2]));
      for (int i = 0; i < 3; i++) {
        wt_near(d->wind_state.turb.earth[i], e[i], tol);
        wt_near(d->wind.turb[i], e[i], tol);
        wt_near(d->wind.turb_uvw[i], t[i], 0.0);
      }
      max_h = fmax(max_h, hypot(t[0], t[1]));
    }
    assert_true(max_h > 0.1);  // the check saw turbulence, not zeros
    free(d);
  }
  // axes = earth: the same wind, turbulence not turned
  const char* sets[] = {"wind.gust.enabled=false", "wind.shear.t_start=0",
                        "wind.turbulence.t_start=0", "wind.turbulence.axes=earth",
                        "wind.shear.azimuth=30", NULL};
  qw_model m = wt_model(sets);
  assert_true(m.derived.par.turb_identity);
  qw_data* d = wt_data();
  qw_reset(&m, d, 3);
  const double p[3] = {0.0, 0.0, -5.0}, v0[3] = {1.0, -0.5, 0.0};
  for (int step = 0; step < 100; step++) {
    wt_wind_step(&m, d, p, v0);
    for (int i = 0; i < 3; i++) wt_near(d->wind_state.turb.earth[i], d->wind_state.turb.uvw[i], 0.0);
  }
  free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dryden_paper_with_mil_parameters),
      cmocka_unit_test(test_axes_turned_to_the_mean_wind),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
