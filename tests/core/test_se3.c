// The geometric SE(3) tracking controller (src/control_se3.c; Lee, Leok and McClamroch
// 2010): one update against hand-computed wrenches, the closed-loop vertical response
// against its linear closed form, convergence and a 1 m step in still air, and the paper's
// hover in the paper's wind for the default model and every vehicle file.
#include "test_util.h"

#include "quadwind/io.h"

// a model on the se3 controller; still: no wind, no aero
static qw_model se3_model(int still, const char* const* sets) {
  qw_model m = qw_model_default();
  m.controller.type = QW_CTRL_SE3;
  if (still) {
    m.wind.shear.enabled = m.wind.gust.enabled = m.wind.turb.enabled = 0;
    m.aero.flapping = m.aero.drag = 0;
  }
  qwt_apply(&m, sets);
  qwt_compile(&m);
  return m;
}

// d reset on m, the sensed state set to the given one, the reference at d->time
static void set_state(const qw_model* m, qw_data* d, const double pos[3], const double vel[3],
                      const double quat[4], const double rate[3]) {
  qw_reset(m, d, 1);
  for (int i = 0; i < 3; i++) {
    d->sensed.pos[i] = pos[i];
    d->sensed.vel[i] = vel[i];
    d->sensed.rate[i] = rate[i];
  }
  for (int i = 0; i < 4; i++) d->sensed.quat[i] = quat[i];
  qw_quat_to_euler(quat, d->sensed.euler);
  qw_reference(&m->scenario, d->time, d->ref_pos, d->ref_vel);
}

// ---------------------------------------------------------------- one update

// level, at rest, dx north of the hover point, with body rates W: b3d = (kx dx, 0, g)/N,
// N = sqrt((kx dx)^2 + g^2), a pitch by theta_d with sin = kx dx / N; so f = m g,
// eR = (0, -sin theta_d, 0) and M = -J kr eR - J kw W + W x J W
static void test_update_level_offset(void** state) {
  (void)state;
  qw_model m = se3_model(1, NULL);
  const double dx = 0.3, W[3] = {0.2, -0.1, 0.05}, *J = m.vehicle.inertia;
  const qw_se3_gains* k = &m.controller.se3;
  qw_data d;
  double pos[3] = {dx, 0.0, -5.0}, vel[3] = {0.0, 0.0, 0.0}, q[4] = {1.0, 0.0, 0.0, 0.0};
  set_state(&m, &d, pos, vel, q, W);
  double w[4];
  qw_se3_update(&m, &d, w);
  const double mass = m.vehicle.mass, g = m.env.gravity;
  double s = k->kx[0] * dx / sqrt(qw_sq(k->kx[0] * dx) + g * g);
  double wjw[3] = {W[1] * W[2] * (J[2] - J[1]), W[2] * W[0] * (J[0] - J[2]),
                   W[0] * W[1] * (J[1] - J[0])};
  double eR[3] = {0.0, -s, 0.0};
  assert_near(w[0], mass * g, 1e-12);
  for (int i = 0; i < 3; i++)
    assert_near(w[i + 1], -J[i] * k->kr[i] * eR[i] - J[i] * k->kw[i] * W[i] + wjw[i], 1e-12);
  assert_gt(w[2], 0.0);  // nose up: the thrust tips south, back to the point
}

// on the reference, at rest, turned by alpha about the unit axis n from Rd = I (yaw 0):
// R - R^T = 2 sin(alpha) [n]x, so eR = sin(alpha) n; f = m g (R e3) . e3 = m g R33
static void test_update_tilted(void** state) {
  (void)state;
  qw_model m = se3_model(1, NULL);
  const double* J = m.vehicle.inertia;
  const qw_se3_gains* k = &m.controller.se3;
  const double axes[3][3] = {{1, 0, 0}, {0, 0, 1}, {0.48, -0.6, 0.64}};
  const double alphas[3] = {0.4, -0.7, 1.1};
  for (int c = 0; c < 3; c++) {
    const double* n = axes[c];
    double a = alphas[c], q[4] = {cos(a / 2), sin(a / 2) * n[0], sin(a / 2) * n[1], sin(a / 2) * n[2]};
    double pos[3] = {0.0, 0.0, -5.0}, zero[3] = {0.0, 0.0, 0.0};
    qw_data d;
    set_state(&m, &d, pos, zero, q, zero);
    double w[4], R[3][3];
    qw_se3_update(&m, &d, w);
    qw_quat_to_dcm(q, R);
    assert_near(w[0], m.vehicle.mass * m.env.gravity * R[2][2], 1e-12);
    for (int i = 0; i < 3; i++) assert_near(w[i + 1], -J[i] * k->kr[i] * sin(a) * n[i], 1e-12);
  }
}

// on the paper's tracking reference at t, level, at rest in rotation: A = m (ad - g e3), so
// f = m (g - ad_z) and b3d = (a, b, c) = (-ad_x, -ad_y, g - ad_z) / N; with yaw 0,
// b2d = (0, c, -b) / s and b1d = (s^2, -a b, -a c) / s, s = sqrt(b^2 + c^2), so
// eR = 1/2 vee(Rd^T - Rd) = 1/2 (b (1 + 1/s), -a (1 + c/s), a b / s) and M = -J kr eR.
// ad from a central difference of qw_reference's velocity
static void test_update_feed_forward(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  m.controller.type = QW_CTRL_SE3;
  qw_scenario_set_track(&m);
  for (int i = 0; i < 3; i++) m.scenario.ref_omega[i] = 2.0;  // ad large enough to see
  m.scenario.ref_phase[1] = 1.5;
  qwt_compile(&m);
  const double t = 1.3, h = 1e-5;
  double p[3], v[3], vp[3], vm[3], q[4] = {1, 0, 0, 0}, zero[3] = {0, 0, 0};
  qw_reference(&m.scenario, t + h, p, vp);
  qw_reference(&m.scenario, t - h, p, vm);
  qw_reference(&m.scenario, t, p, v);
  qw_data d;
  set_state(&m, &d, p, v, q, zero);
  d.time = t;
  qw_reference(&m.scenario, d.time, d.ref_pos, d.ref_vel);
  double w[4];
  qw_se3_update(&m, &d, w);
  double ad[3];
  for (int i = 0; i < 3; i++) ad[i] = (vp[i] - vm[i]) / (2 * h);
  for (int i = 0; i < 3; i++) assert_gt(fabs(ad[i]), 1.0);
  const double g = m.env.gravity, *J = m.vehicle.inertia;
  assert_near(w[0], m.vehicle.mass * (g - ad[2]), 1e-6);
  double N = sqrt(ad[0] * ad[0] + ad[1] * ad[1] + qw_sq(g - ad[2]));
  double a = -ad[0] / N, b = -ad[1] / N, c = (g - ad[2]) / N, s = sqrt(b * b + c * c);
  double eR[3] = {0.5 * b * (1 + 1 / s), -0.5 * a * (1 + c / s), 0.5 * a * b / s};
  for (int i = 0; i < 3; i++) assert_near(w[i + 1], -J[i] * m.controller.se3.kr[i] * eR[i], 1e-6);
  assert_true(w[2] * ad[0] < 0.0);  // accelerate north: nose down (negative pitch moment)
  assert_true(w[1] * ad[1] > 0.0);  // accelerate east: roll right
}

// ---------------------------------------------------------------- closed loop, still air

// level, vertical only: the vertical acceleration is A_z/m + g = -kx ez - kv vz exactly,
// so a 1 m height step follows e(t) = e0 exp(-zeta wn t) (cos wd t + zeta wn/wd sin wd t).
// Bound 2 mm: the controller holds its thrust over each 1 ms step (a delay of dt/2 on
// speeds up to 1.3 m/s: 0.7 mm)
static void test_vertical_step_closed_form(void** state) {
  (void)state;
  const char* sets[] = {"scenario.init_pos=0,0,-6", "scenario.duration=5", "scenario.stats_t0=0", NULL};
  qw_model m = se3_model(1, sets);
  const double kx = m.controller.se3.kx[2], kv = m.controller.se3.kv[2];
  const double wn = sqrt(kx), z = kv / (2 * wn), wd = wn * sqrt(1 - z * z), e0 = -1.0;
  assert_true(z < 1.0);
  qw_data d;
  qw_reset(&m, &d, 1);
  double worst = 0.0;
  long n = lround(m.scenario.duration / m.scenario.dt);
  for (long i = 0; i < n; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    double t = d.time;
    double e = e0 * exp(-z * wn * t) * (cos(wd * t) + z * wn / wd * sin(wd * t));
    worst = fmax(worst, fabs((d.body.pos[2] - d.ref_pos[2]) - e));
    assert_near(d.body.pos[0], 0.0, 1e-12);
    assert_near(d.body.pos[1], 0.0, 1e-12);
  }
  print_message("vertical 1 m step: largest distance from the closed form %.3g m\n", worst);
  assert_lt(worst, 2e-3);
  assert_int_equal(d.n_clamped, 0);
}

// from 1.1 m off in all three axes, yawed 0.3 rad and turning: in 10 s (27 time constants of
// the translational poles, zeta wn = 2.7/s) at rest on the point, level, at the yaw command
static void test_hover_converges(void** state) {
  (void)state;
  const char* sets[] = {"scenario.init_pos=0.8,-0.6,-4.6", "scenario.init_euler=5,-4,17",
                        "scenario.init_rates=10,-10,20", "scenario.duration=10",
                        "scenario.stats_t0=0", NULL};
  qw_model m = se3_model(1, sets);
  qw_data d;
  assert_int_equal(qwt_run(&m, 1, &d, NULL), QW_OK);
  for (int i = 0; i < 3; i++) {
    assert_near(d.body.pos[i], m.scenario.ref_offset[i], 1e-6);
    assert_near(d.body.vel[i], 0.0, 1e-6);
    assert_near(d.body.rate[i], 0.0, 1e-6);
  }
  assert_near(d.euler[0], 0.0, 1e-6);
  assert_near(d.euler[1], 0.0, 1e-6);
  assert_near(d.euler[2], m.scenario.yaw_cmd, 1e-6);
}

// a 1 m step north (and, apart, east) of the paper's vehicle: within 5 cm after 2 s and for
// good (measured 1.43 s; the linear loop's 5 % time is 3/(zeta wn) = 1.1 s, the moment limit
// slows the tilting), overshoot below 2 cm (the linear loop's 0.15 % of 1 m is 1.5 mm)
static void test_step_settles(void** state) {
  (void)state;
  const char* inits[2] = {"scenario.init_pos=-1,0,-5", "scenario.init_pos=0,-1,-5"};
  for (int ax = 0; ax < 2; ax++) {
    const char* sets[] = {inits[ax], "scenario.duration=6", "scenario.stats_t0=0", NULL};
    qw_model m = se3_model(1, sets);
    qw_data d;
    qw_reset(&m, &d, 1);
    double t_in = -1.0, over = 0.0, other = 0.0;
    long n = lround(m.scenario.duration / m.scenario.dt);
    for (long i = 0; i < n; i++) {
      assert_int_equal(qw_step(&m, &d), QW_OK);
      double e = d.body.pos[ax] - d.ref_pos[ax];
      if (fabs(e) > 0.05) t_in = -1.0;
      else if (t_in < 0.0) t_in = d.time;
      over = fmax(over, e);
      other = fmax(other, fabs(d.body.pos[1 - ax] - d.ref_pos[1 - ax]));
    }
    print_message("1 m step, axis %d: within 5 cm from %.3f s, overshoot %.4f m, other axis %.2g m, "
                  "%llu values clamped\n", ax, t_in, over, other, (unsigned long long)d.n_clamped);
    assert_true(t_in >= 0.0 && t_in < 2.0);
    assert_lt(over, 0.02);
    assert_lt(other, 1e-3);
    assert_near(d.body.pos[ax], d.ref_pos[ax], 1e-4);
  }
}

// gains past the limits: the wrench is clamped (and counted) by qw_control_apply
static void test_wrench_clamped(void** state) {
  (void)state;
  const char* sets[] = {"scenario.init_pos=0,0,0", "scenario.ground_h=-100",
                        "controller.se3.kx=100,100,100", NULL};
  qw_model m = se3_model(1, sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  assert_int_equal(qw_step(&m, &d), QW_OK);
  assert_true(d.n_clamped >= 1);
  assert_near(d.u[0], m.derived.par.thrust_max, 0.0);
}

// ---------------------------------------------------------------- the paper's wind

// 60 s of hover (or tracking) in the model's wind: no divergence; RMS error in the window
// below rms_max. Lee et al.'s controller has no integral: the mean aero force F and moment M
// leave offsets. The attitude settles at eR = M/(J kr), which tips the thrust m g by it; so
// m kx ex = F_x - m g eR_y, m kx ey = F_y + m g eR_x (small tilts), checked against the mean
// aero force and moment met along the way (within 5 % and 2 mm)
static void check_wind(const qw_model* m, const char* label, double rms_max) {
  qw_data d;
  qw_reset(m, &d, 1);
  long n = lround(m->scenario.duration / m->scenario.dt);
  double se2 = 0.0, ex[3] = {0, 0, 0}, fa[3] = {0, 0, 0}, ma[3] = {0, 0, 0}, ev[3] = {0, 0, 0};
  long cnt = 0;
  for (long i = 0; i < n; i++) {
    int rc = qw_step(m, &d);
    if (rc) {
      print_error("%s: %s at t = %g s\n", label, qw_divergence_name(rc), d.time);
      fail();
    }
    if (d.time < m->scenario.stats_t0) continue;
    double R[3][3], f[3], mom[3];
    qw_quat_to_dcm(d.body.quat, R);
    qw_aero_forces(m, (const double(*)[3])R, d.airspeed, f, mom);
    for (int k = 0; k < 3; k++) {
      double e = d.body.pos[k] - d.ref_pos[k];
      se2 += e * e;
      ex[k] += e;
      ev[k] += d.body.vel[k] - d.ref_vel[k];
      fa[k] += f[k];
      ma[k] += mom[k];
    }
    cnt++;
  }
  double rms = sqrt(se2 / (double)cnt);
  print_message("%-24s: RMS error %.4f m, mean offset (%.4f, %.4f, %.4f) m\n", label, rms,
                ex[0] / (double)cnt, ex[1] / (double)cnt, ex[2] / (double)cnt);
  assert_lt(rms, rms_max);
  const qw_se3_gains* k = &m->controller.se3;
  const double mass = m->vehicle.mass, g = m->env.gravity, *J = m->vehicle.inertia;
  double eR[2] = {ma[0] / (double)cnt / (J[0] * k->kr[0]), ma[1] / (double)cnt / (J[1] * k->kr[1])};
  double force[2] = {fa[0] / (double)cnt - mass * g * eR[1], fa[1] / (double)cnt + mass * g * eR[0]};
  for (int i = 0; i < 2; i++) {
    double pred = (force[i] - mass * k->kv[i] * ev[i] / (double)cnt) / (mass * k->kx[i]);
    print_message("  axis %d: offset %.4f m, predicted %.4f m (aero force alone %.4f m)\n", i,
                  ex[i] / (double)cnt, pred, fa[i] / (double)cnt / (mass * k->kx[i]));
    assert_near(ex[i] / (double)cnt, pred, 0.05 * fabs(pred) + 2e-3);
  }
}

// the paper's hover and tracking, its wind (shear, gust, turbulence from 10 s) and aero
// (flapping and drag). Measured RMS 0.135 m (hover), 0.133 m (track), nearly all of it the
// mean wind's offset; bound 0.2 m
static void test_paper_wind(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  m.controller.type = QW_CTRL_SE3;
  qwt_compile(&m);
  check_wind(&m, "paper hover", 0.2);
  qw_scenario_set_track(&m);
  qwt_compile(&m);
  check_wind(&m, "paper track", 0.2);
}

// every vehicle file's se3 gains in the paper's hover and wind. Measured RMS: paper 0.135,
// crazyflie 0.143, iris 0.138, hexacopter 0.100 m; bound 0.2 m
static void test_vehicle_files(void** state) {
  (void)state;
  const char* names[4] = {"paper", "crazyflie", "iris", "hexacopter"};
  for (int v = 0; v < 4; v++) {
    char path[1024], err[1024];
    snprintf(path, sizeof path, "%s/vehicles/%s.cfg", QW_SOURCE_DIR, names[v]);
    qw_model m = qw_model_default();
    if (qwio_load_file(path, &m, NULL, err, sizeof err)) {
      print_error("%s\n", err);
      fail();
    }
    m.controller.type = QW_CTRL_SE3;
    qwt_compile(&m);
    // the file's own gains (crazyflie, hexacopter: faster than the defaults)
    qw_model def = qw_model_default();
    if (v == 1 || v == 3) assert_true(memcmp(&m.controller.se3, &def.controller.se3, sizeof def.controller.se3) != 0);
    check_wind(&m, names[v], 0.2);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_update_level_offset),
      cmocka_unit_test(test_update_tilted),
      cmocka_unit_test(test_update_feed_forward),
      cmocka_unit_test(test_vertical_step_closed_form),
      cmocka_unit_test(test_hover_converges),
      cmocka_unit_test(test_step_settles),
      cmocka_unit_test(test_wrench_clamped),
      cmocka_unit_test(test_paper_wind),
      cmocka_unit_test(test_vehicle_files),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
