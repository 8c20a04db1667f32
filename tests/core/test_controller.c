// The cascade controller with the paper's Table 2 gains (the defaults): stable
// hover and tracking in all four aero cases with the full default wind; a clean
// step response in position (x, y, z) and yaw.
#include "test_util.h"

static const char* const CASES[4] = {"none", "flapping", "drag", "both"};

static qw_model wind_model(int track, const char* aero) {
  qw_model m = qw_model_default();
  if (track) qw_scenario_set_track(&m);
  assert_int_equal(qw_aero_set_case(&m.aero, aero), 0);
  qwt_compile(&m);
  return m;
}

// the error against the command at time t
static double pos_error(const qw_model* m, const qw_data* d) {
  double e2 = 0.0;
  for (int i = 0; i < 3; i++) {
    double ref = m->scenario.ref_offset[i];
    if (m->scenario.ref_amp[i] != 0.0)
      ref += m->scenario.ref_amp[i] * sin(m->scenario.ref_omega[i] * d->time + m->scenario.ref_phase[i]);
    e2 += (d->body.pos[i] - ref) * (d->body.pos[i] - ref);
  }
  return sqrt(e2);
}

// 60 s with shear, gust and turbulence from 10 s: no divergence, and the error stays
// small for the whole flight. Measured (seed 1): max error 0.25 m in hover (both),
// 0.47 m in tracking (mostly the lag of a P position loop behind a 1 m sine); the
// bound 1 m is 2x that, and 50x below the divergence bound scenario.max_pos_error.
static void check_stable(int track) {
  for (int c = 0; c < 4; c++) {
    qw_model m = wind_model(track, CASES[c]);
    assert_near(m.scenario.duration, 60.0, 0.0);
    qw_data d;
    qw_stats st;
    qw_reset(&m, &d, 1);
    qw_stats_init(&st);
    long n = lround(m.scenario.duration / m.scenario.dt);
    double max_err = 0.0, max_tilt = 0.0;
    for (long i = 0; i < n; i++) {
      int rc = qw_step(&m, &d);
      if (rc) {
        print_error("%s %s: %s at t = %g s\n", track ? "track" : "hover", CASES[c],
                    qw_divergence_name(rc), d.time);
        fail();
      }
      qw_stats_add(&m, &d, &st);
      max_err = fmax(max_err, pos_error(&m, &d));
      max_tilt = fmax(max_tilt, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
    }
    assert_near(d.time, 60.0, 1e-9);
    print_message("%s %-8s: max error %.4f m, window std (%.4f, %.4f, %.5f) m, max tilt %.2f deg\n",
                  track ? "track" : "hover", CASES[c], max_err, qw_stat_std(&st.pos_err[0]),
                  qw_stat_std(&st.pos_err[1]), qw_stat_std(&st.pos_err[2]), max_tilt / QWT_DEG);
    // measured over the whole flight (the gust's transient included): hover max
    // error <= 0.26 m, window std <= 0.027 m; tracking (the lag of the position
    // loop on the 1 m sine) max error <= 0.47 m, window std <= 0.14 m
    assert_true(max_err < (track ? 0.7 : 0.4));
    assert_true(max_tilt < 15.0 * QWT_DEG);
    for (int i = 0; i < 3; i++) assert_true(qw_stat_std(&st.pos_err[i]) < (track ? 0.2 : 0.05));
    assert_true(st.t1 >= 60.0 - 1e-9 && st.t0 <= 20.0 + 1e-9);
  }
}

static void test_hover_stable_all_cases(void** state) {
  (void)state;
  check_stable(0);
}

static void test_track_stable_all_cases(void** state) {
  (void)state;
  check_stable(1);
}

// ---------------------------------------------------------------- step responses

typedef struct step_metrics {
  double overshoot;    // largest excursion past the command, fraction of the step
  double err_after8;   // largest |error| for t >= 8 s, fraction of the step
  double err_after15;  // largest |error| for t >= 15 s, fraction of the step
  double att_after15;  // largest |roll|, |pitch| for t >= 15 s, rad
  double max_tilt;     // rad
  double cross;        // largest excursion of the other two axes, m
  double trace[21];    // the stepped coordinate at t = 0, 1, .., 20 s
} step_metrics;

// start 1 m off the hover point on axis ax (wind off), fly 20 s
static step_metrics step_response(int ax, const char* extra) {
  char pos[64];
  double p0[3] = {0.0, 0.0, -5.0};
  p0[ax] += 1.0;  // x, y: 1 m north/east of the command; z: 1 m low (h = 4 m)
  snprintf(pos, sizeof pos, "scenario.init_pos=%g,%g,%g", p0[0], p0[1], p0[2]);
  const char* sets[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", "scenario.duration=20",
                        "scenario.stats_t0=0", pos, extra ? extra : "scenario.yaw_cmd=0",
                        NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  step_metrics r;
  memset(&r, 0, sizeof r);
  const double target = ax == 2 ? -5.0 : 0.0, step = p0[ax] - target;  // +1
  r.trace[0] = d.body.pos[ax];
  long n = lround(20.0 / m.scenario.dt);
  for (long i = 1; i <= n; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    double e = (d.body.pos[ax] - target) / step;  // 1 at the start, 0 on target
    r.overshoot = fmax(r.overshoot, -e);
    if (d.time >= 8.0 - 1e-9) r.err_after8 = fmax(r.err_after8, fabs(e));
    if (d.time >= 15.0 - 1e-9) {
      r.err_after15 = fmax(r.err_after15, fabs(e));
      r.att_after15 = fmax(r.att_after15, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
    }
    r.max_tilt = fmax(r.max_tilt, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
    for (int k = 0; k < 3; k++)
      if (k != ax) r.cross = fmax(r.cross, fabs(d.body.pos[k] - (k == 2 ? -5.0 : 0.0)));
    if (i % 1000 == 0) r.trace[i / 1000] = d.body.pos[ax];
  }
  return r;
}

// Measured with the Table 2 gains (x step): overshoot 17.9 %, first undershoot at
// ~2.5 s, then peaks 11 %, 1.9 %, 1.25 % (by 9 s), 0.2 %, ...: every ~4.4 s the
// error falls tenfold. The bounds:
//   overshoot < 30 %          (1.7x the measured value)
//   |error| < 2 % from 8 s    (measured 1.25 %)
//   |error| < 0.1 % from 15 s (measured 0.02 %)
//   |roll|, |pitch| < 0.05 deg from 15 s (measured 0.006 deg): no limit cycle
//   tilt < 15 deg on the way  (measured 9.5 deg; the command limit is 30 deg)
// A mistuned loop fails them: with the X position gain 3 instead of 1 the overshoot
// is 57 % and the error 16 % at 8 s; the pitch angle gain 2 instead of 5: 38 %
// overshoot; the velocity output taken as radians instead of degrees (57x the gain):
// a 1.8 deg pitch oscillation at 10 s. test_step_bounds_discriminate checks two.
static int step_ok(const step_metrics* r, int verbose) {
  int ok = r->overshoot < 0.30 && r->err_after8 < 0.02 && r->err_after15 < 1e-3 &&
           r->att_after15 < 0.05 * QWT_DEG && r->max_tilt < 15.0 * QWT_DEG;
  if (verbose)
    print_message("overshoot %.2f %%, err >= 8 s %.3f %%, >= 15 s %.4f %%, att >= 15 s %.4f deg, "
                  "max tilt %.2f deg, cross %.2e m -> %s\n", 100 * r->overshoot,
                  100 * r->err_after8, 100 * r->err_after15, r->att_after15 / QWT_DEG,
                  r->max_tilt / QWT_DEG, r->cross, ok ? "ok" : "FAIL");
  return ok;
}

static void test_step_x(void** state) {
  (void)state;
  step_metrics r = step_response(0, NULL);
  assert_true(step_ok(&r, 1));
  assert_true(r.overshoot > 0.01);  // the paper's gains do give some overshoot (not overdamped)
  assert_true(r.cross < 1e-3);      // y and height undisturbed
}

// y mirrors x: the same response (roll instead of pitch, J_x = J_y)
static void test_step_y_mirrors_x(void** state) {
  (void)state;
  step_metrics rx = step_response(0, NULL), ry = step_response(1, NULL);
  assert_true(step_ok(&ry, 1));
  assert_true(ry.cross < 1e-3);
  for (int k = 0; k <= 20; k++) assert_near(ry.trace[k], rx.trace[k], 1e-4);
}

// height: climbs 1 m without overshoot past 5 % (Z velocity PID 100, 10, 0.1)
static void test_step_height(void** state) {
  (void)state;
  step_metrics r = step_response(2, NULL);
  print_message("height: overshoot %.3f %%, err >= 8 s %.3f %%, trace 1 s %.4f 4 s %.4f\n",
                100 * r.overshoot, 100 * r.err_after8, r.trace[1], r.trace[4]);
  assert_true(r.overshoot < 0.05);
  assert_true(r.err_after8 < 0.02);
  assert_true(fabs(r.trace[5] + 5.0) < 0.02);  // measured 0.0074 m at 5 s
  assert_true(r.cross < 1e-6);
  assert_true(r.max_tilt < 1e-6);
}

// yaw: 30 deg off, back to 0 without overshoot, within 0.1 deg by 5 s
static void test_step_yaw(void** state) {
  (void)state;
  const char* sets[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", "scenario.duration=10",
                        "scenario.stats_t0=0", "scenario.init_euler=0,0,30", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  double min_yaw = 1.0;
  for (long i = 0; i < 10000; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    min_yaw = fmin(min_yaw, d.euler[2]);
    if (i == 4999) assert_true(fabs(d.euler[2]) < 0.1 * QWT_DEG);  // measured 0.032 deg
  }
  assert_true(min_yaw > -0.3 * QWT_DEG);  // measured: no overshoot at all
  for (int k = 0; k < 3; k++) assert_near(d.body.pos[k], m.scenario.init_pos[k], 1e-6);
}

// flying with the nose east (yaw 90 deg) or south-west (-135 deg) the x step is the
// same: the velocity loop output is turned into the body frame by the heading
static void test_step_x_yawed(void** state) {
  (void)state;
  step_metrics r0 = step_response(0, NULL);
  const char* yaws[2] = {"90", "-135"};
  for (int k = 0; k < 2; k++) {
    char init[64], cmd[64];
    snprintf(init, sizeof init, "scenario.init_euler=0,0,%s", yaws[k]);
    snprintf(cmd, sizeof cmd, "scenario.yaw_cmd=%s", yaws[k]);
    const char* sets[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                          "wind.turbulence.enabled=false", "scenario.duration=20",
                          "scenario.stats_t0=0", "scenario.init_pos=1,0,-5", init, cmd, NULL};
    qw_model m = qwt_model(sets);
    qw_data d;
    qw_reset(&m, &d, 1);
    for (int s = 1; s <= 20; s++) {
      for (int i = 0; i < 1000; i++) assert_int_equal(qw_step(&m, &d), QW_OK);
      assert_near(d.body.pos[0], r0.trace[s], 1e-3);
      assert_near(d.body.pos[1], 0.0, 1e-3);
    }
  }
}

// one controller update, by hand: level at the command with a 1 m error in x, or
// tilted at the command. Position P (1/s) -> velocity PID (output: tilt in degrees,
// turned into the body frame by the heading) -> attitude P -> rate PID (output: a
// fraction of the largest moment); thrust m (g - a_z) / (cos roll cos pitch).
static void test_single_update_closed_form(void** state) {
  (void)state;
  const double dt = 0.001, g = 9.81, mass = 1.45;
  // level, nose north (yaw 0) or east (yaw 90), 1 m north of the command
  for (int k = 0; k < 2; k++) {
    const char* sets[] = {"scenario.init_pos=1,0,-5", k ? "scenario.init_euler=0,0,90" : "scenario.init_euler=0,0,0",
                          k ? "scenario.yaw_cmd=90" : "scenario.yaw_cmd=0", NULL};
    qw_model m = qwt_model(sets);
    qw_data d;
    qw_reset(&m, &d, 1);
    qw_controller_update(&m, &d);
    assert_near(d.vel_cmd[0], -1.0, 1e-15);  // pos_kp 1 toward the command
    // velocity PID at its first step: kp e + ki e dt, e = -1 m/s (no derivative yet)
    double tilt = (12.0 * -1.0 + 7.0 * -1.0 * dt) * QWT_DEG;  // toward south
    if (k == 0) {
      assert_near(d.att_cmd[1], -tilt, 1e-15);  // nose up tilts the thrust south
      assert_near(d.att_cmd[0], 0.0, 1e-15);
    } else {
      assert_near(d.att_cmd[0], -tilt, 1e-15);  // nose east: right wing (south) down
      assert_near(d.att_cmd[1], 0.0, 1e-15);
    }
    assert_near(d.u[0], mass * g, 1e-12);
  }
  // tilted, at the command, at rest: thrust compensated for the tilt; the attitude
  // error becomes a rate command (gains 5, 5) and then a moment
  const char* sets[] = {"scenario.init_euler=10,-5,0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  qw_controller_update(&m, &d);
  double r = 10.0 * QWT_DEG, p = -5.0 * QWT_DEG;
  assert_rel(d.u[0], mass * g / (cos(r) * cos(p)), 1e-12);
  assert_near(d.rate_cmd[0], 5.0 * -r, 1e-12);
  assert_near(d.rate_cmd[1], 5.0 * -p, 1e-12);
  assert_near(d.rate_cmd[2], 0.0, 1e-12);
  // rate PID at its first step: (kp + ki dt) e, e = rate_cmd - 0, times the largest moment
  assert_rel(d.u[1], (1.0 + 3.0 * dt) * d.rate_cmd[0] * m.derived.par.torque_max[0], 1e-12);
  assert_rel(d.u[2], (1.0 + 3.0 * dt) * d.rate_cmd[1] * m.derived.par.torque_max[1], 1e-12);
  assert_near(d.u[3], 0.0, 1e-15);
  // and the rotor commands are the mixer's answer to that wrench
  double w[4];
  qw_mixer_solve(&m, d.u, w);
  for (int i = 0; i < 4; i++) assert_near(d.omega_cmd[i], w[i], 0.0);
}

// the bounds above are not loose: detuned controllers fail them
static void test_step_bounds_discriminate(void** state) {
  (void)state;
  step_metrics a = step_response(0, "controller.pos_kp=3,1,1");
  assert_false(step_ok(&a, 1));
  step_metrics b = step_response(0, "controller.att_kp=5,2,2");
  assert_false(step_ok(&b, 1));
  step_metrics c = step_response(0, "controller.tilt_unit=rad");
  assert_false(step_ok(&c, 1));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hover_stable_all_cases),
      cmocka_unit_test(test_track_stable_all_cases),
      cmocka_unit_test(test_step_x),
      cmocka_unit_test(test_step_y_mirrors_x),
      cmocka_unit_test(test_step_height),
      cmocka_unit_test(test_step_yaw),
      cmocka_unit_test(test_step_x_yawed),
      cmocka_unit_test(test_single_update_closed_form),
      cmocka_unit_test(test_step_bounds_discriminate),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
