// The controller's limits and the paths the step tests do not reach: the PID integral
// clamp (wind-up under a sustained error, recovery when the error reverses), anti-windup
// under a saturated output, the yaw error wrapped to [-pi, pi] (a command across
// +-180 deg goes the short way round), and tilt_unit = accel (tilt from an acceleration).
#include "test_util.h"

static const char* const NO_WIND[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                                      "wind.turbulence.enabled=false", NULL};

// the still-air default model with extra assignments
static qw_model calm_model(const char* const* extra) {
  qw_model m = qw_model_default();
  qwt_apply(&m, NO_WIND);
  qwt_apply(&m, extra);
  qwt_compile(&m);
  return m;
}

// ---------------------------------------------------------------- integral clamp

// One PID loop driven through qw_controller_update on a frozen state (the body is not
// stepped, so the error e0 holds). kp e0 + i_limit stays below out_limit: the output
// never saturates and only the integral clamp bounds the integral term. The loop under
// test is picked by the caller through set_error (it writes the error into the state)
// and read through integral/output.
typedef struct windup_case {
  const char* name;
  const qw_pid* g;                          // gains of the loop
  qw_pid_state* (*state)(qw_data* d);        // its memory
  void (*set_error)(qw_data* d, double e);  // make the loop's error e
  double (*output)(const qw_model* m, const qw_data* d);  // its output (output units)
} windup_case;

static qw_pid_state* vel_x_state(qw_data* d) { return &d->vel_pid[0]; }
// velocity x: the command is pos_kp (1/s) times the position error; level, nose north
static void vel_x_error(qw_data* d, double e) { d->body.pos[0] = -e; }
// nose north: the x output in degrees is minus the pitch command
static double vel_x_output(const qw_model* m, const qw_data* d) {
  (void)m;
  return -d->att_cmd[1] / QWT_DEG;
}

static qw_pid_state* rate_roll_state(qw_data* d) { return &d->rate_pid[0]; }
// roll rate: level at the command, the rate command is 0, so the error is -p
static void rate_roll_error(qw_data* d, double e) { d->body.rate[0] = -e; }
static double rate_roll_output(const qw_model* m, const qw_data* d) {
  return d->u[1] / m->derived.par.torque_max[0];
}

// drive the integral to i_limit, hold it there, then reverse the error and count the
// updates until the integral term crosses zero
static void check_windup(const qw_model* m, const windup_case* c, double e0) {
  const qw_pid* g = c->g;
  const double dt = m->scenario.dt;
  assert_true(g->ki > 0.0 && g->i_limit > 0.0);
  assert_lt(g->kp * e0 + g->i_limit, g->out_limit);  // no output saturation
  qw_data d;
  qw_reset(m, &d, 1);
  c->set_error(&d, e0);
  // the clamp is reached after i_limit / (ki e0 dt) updates; hold 3x as long
  const double n_fill = g->i_limit / (g->ki * e0 * dt);
  const long n_hold = lround(3.0 * n_fill);
  double peak = 0.0;
  for (long k = 1; k <= n_hold; k++) {
    qw_controller_update(m, &d);
    double i_term = g->ki * c->state(&d)->integ;
    peak = fmax(peak, i_term);
    if ((double)k + 1.0 < n_fill) assert_near(i_term, g->ki * e0 * dt * (double)k, 1e-9 * g->i_limit);
  }
  print_message("%s: integral term %.6g after %ld updates (limit %.6g, filled after %.1f)\n",
                c->name, g->ki * c->state(&d)->integ, n_hold, g->i_limit, n_fill);
  assert_near(peak, g->i_limit, 1e-12 * g->i_limit);
  assert_near(g->ki * c->state(&d)->integ, g->i_limit, 1e-12 * g->i_limit);
  // output: the proportional term plus the clamped integral (no derivative: the
  // measurement has not moved)
  assert_near(c->output(m, &d), g->kp * e0 + g->i_limit, 1e-9 * g->out_limit);

  // recovery: the error reverses; the integral term falls by ki e0 dt per update and
  // crosses zero after i_limit / (ki e0 dt) updates, the time the gains give
  c->set_error(&d, -e0);
  long n_rec = 0;
  while (g->ki * c->state(&d)->integ > 0.0 && n_rec < 100 * n_hold) {
    qw_controller_update(m, &d);
    n_rec++;
  }
  print_message("%s: recovered in %ld updates (gains give %.1f)\n", c->name, n_rec, n_fill);
  assert_near((double)n_rec, n_fill, 1.0);
}

// velocity x (Table 2: kp 12, ki 7, i_limit 15 deg, out_limit 30 deg) with a 0.5 m/s
// error, and roll rate (kp 1, ki 3, i_limit 0.3, out_limit 1) with a 0.2 rad/s error.
// Without the clamp the first would wind to 24 deg (where the output saturates at 30),
// the second to 0.8.
static void test_integral_clamp_windup_and_recovery(void** state) {
  (void)state;
  // the roll-rate measurement jumps when the error reverses: its derivative term would
  // saturate the output for a few steps, so kd = 0 keeps the count to the integral alone
  const char* extra[] = {"controller.rate_roll.kd=0", NULL};
  qw_model m = calm_model(extra);
  windup_case vel = {"velocity x", &m.controller.vel[0], vel_x_state, vel_x_error, vel_x_output};
  check_windup(&m, &vel, 0.5);
  windup_case rate = {"roll rate", &m.controller.rate[0], rate_roll_state, rate_roll_error,
                      rate_roll_output};
  check_windup(&m, &rate, 0.2);
}

// with a smaller i_limit the integral stops lower: the limit is a parameter, not a number
static void test_integral_clamp_follows_the_parameter(void** state) {
  (void)state;
  const char* extra[] = {"controller.vel_x.i_limit=4", NULL};
  qw_model m = calm_model(extra);
  assert_near(m.controller.vel[0].i_limit, 4.0, 0.0);
  windup_case vel = {"velocity x, i_limit 4", &m.controller.vel[0], vel_x_state, vel_x_error,
                     vel_x_output};
  check_windup(&m, &vel, 0.5);
}

// roots of the height loop, linearised: x'' = kp e + ki int(e) - kd x''', e = -p x - x'
// (p = pos_kp, derivative low-pass ignored): (1 + kd) s^3 + kp s^2 + (kp p + ki) s + ki p.
// The slow root (Newton from 0) and the middle one (from the deflated quadratic).
static void height_loop_roots(const qw_pid* g, double p, double* slow, double* mid) {
  const double a3 = 1.0 + g->kd, a2 = g->kp, a1 = g->kp * p + g->ki, a0 = g->ki * p;
  double s = 0.0;
  for (int k = 0; k < 50; k++)
    s -= (((a3 * s + a2) * s + a1) * s + a0) / ((3.0 * a3 * s + 2.0 * a2) * s + a1);
  double b = a2 + a3 * s, c = a1 + b * s;
  *slow = s;
  *mid = (-b + sqrt(b * b - 4.0 * a3 * c)) / (2.0 * a3);
}

// Closed loop: a vertical gust (air moving up at W, 1-cosine rise, held, 1-cosine fall)
// lifts the vehicle by drag; holding the height needs the vertical acceleration
// D = rho c_z S_z W^2 / (2 m) from the velocity PID, past its i_limit. With the clamp the
// integral stops at i_limit and the proportional term takes the rest: the height settles
// (D - i_limit) / (kp pos_kp) above the command. After the gust the integral unwinds at
// the loop's slow root: below 5% of i_limit within ln(20) slow time constants (plus 5 of
// the middle root's), counted from the end of the gust's fall.
static void test_windup_in_a_vertical_gust(void** state) {
  (void)state;
  const double t_peak = 2.0, hold = 15.0, decay = 3.0, W = 20.0;
  char vp[64];
  snprintf(vp, sizeof vp, "wind.gust.v_peak=%g", W);
  const char* extra[] = {"wind.gust.enabled=true", "wind.gust.t_start=0", "wind.gust.t_peak=2",
                         vp, "wind.gust.elevation=90", "wind.gust.hold=15", "wind.gust.decay=3",
                         "aero.drag_moment=none", "controller.vel_z.i_limit=1", NULL};
  qw_model m = calm_model(extra);
  const qw_pid* g = &m.controller.vel[2];
  const double p = m.controller.pos_kp[2], dt = m.scenario.dt;
  const qw_vehicle* v = &m.vehicle;
  const double D = 0.5 * m.env.rho * v->c_drag[2] * v->area[2] * W * W / v->mass;
  assert_gt(D, 5.0 * g->i_limit);
  double slow, mid;
  height_loop_roots(g, p, &slow, &mid);
  const double t_end = t_peak + hold + decay, frac = 0.05;
  const double bound = log(1.0 / frac) / -slow + 5.0 / -mid;
  qw_data d;
  qw_reset(&m, &d, 1);
  long n = lround((t_end + bound + 2.0) / dt), n_hold_end = lround((t_peak + hold) / dt);
  double t_rec = 0.0, i_max = 0.0;
  for (long k = 1; k <= n; k++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    double i_term = g->ki * d.vel_pid[2].integ;
    i_max = fmax(i_max, i_term);
    if (k == n_hold_end) {
      double x = d.body.pos[2] - d.ref_pos[2];  // NED: negative is above the command
      print_message("end of hold: height offset %.6e m (gains give %.6e), integral term %.6g\n",
                    -x, (D - g->i_limit) / (g->kp * p), i_term);
      assert_near(i_term, g->i_limit, 1e-12 * g->i_limit);
      assert_near(-x, (D - g->i_limit) / (g->kp * p), 1e-4 * (D - g->i_limit) / (g->kp * p));
    }
    if (d.time > t_end && fabs(i_term) >= frac * g->i_limit) t_rec = d.time - t_end;
  }
  print_message("slow root %.6f 1/s, middle %.6f 1/s: recovered %.2f s after the gust "
                "(bound %.2f s)\n", slow, mid, t_rec, bound);
  assert_near(i_max, g->i_limit, 1e-12 * g->i_limit);
  assert_gt(t_rec, 0.0);
  assert_lt(t_rec, bound);
}

// a saturated output (kp e alone past out_limit): anti-windup keeps the integral where
// it was, and the output sits at out_limit
static void test_saturated_output_does_not_integrate(void** state) {
  (void)state;
  qw_model m = calm_model(NULL);
  const qw_pid* g = &m.controller.vel[0];
  qw_data d;
  qw_reset(&m, &d, 1);
  const double e0 = 4.0;  // kp e0 = 48 deg > 30 deg (tilt_max 30 deg as well)
  assert_gt(g->kp * e0, g->out_limit);
  vel_x_error(&d, e0);
  for (int k = 0; k < 5000; k++) qw_controller_update(&m, &d);
  assert_near(d.vel_cmd[0], e0, 0.0);
  assert_near(d.vel_pid[0].integ, 0.0, 0.0);
  assert_near(vel_x_output(&m, &d), g->out_limit, 1e-12);
}

// ---------------------------------------------------------------- yaw across +-180 deg

// unwrapped yaw change over a flight from yaw0 to the command yaw1 (deg), 8 s in still air:
// the path travelled (min and max of the unwrapped yaw) and the final error
static void fly_yaw(double yaw0, double yaw1, double* lo, double* hi, double* final_err,
                    double* first_rate_cmd) {
  char init[64], cmd[64];
  snprintf(init, sizeof init, "scenario.init_euler=0,0,%.17g", yaw0);
  snprintf(cmd, sizeof cmd, "scenario.yaw_cmd=%.17g", yaw1);
  const char* extra[] = {init, cmd, NULL};
  qw_model m = calm_model(extra);
  qw_data d;
  qw_reset(&m, &d, 1);
  double prev = d.euler[2], path = yaw0 * QWT_DEG;
  *lo = *hi = path;
  long n = lround(8.0 / m.scenario.dt);
  for (long i = 0; i < n; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    if (i == 0) *first_rate_cmd = d.rate_cmd[2];
    path += remainder(d.euler[2] - prev, 2.0 * QWT_PI);
    prev = d.euler[2];
    *lo = fmin(*lo, path);
    *hi = fmax(*hi, path);
  }
  *lo /= QWT_DEG;
  *hi /= QWT_DEG;
  *final_err = remainder(d.euler[2] - yaw1 * QWT_DEG, 2.0 * QWT_PI) / QWT_DEG;
  for (int k = 0; k < 3; k++) assert_near(d.body.pos[k], m.scenario.init_pos[k], 1e-3);
}

// -179 -> 179 deg is 2 deg anticlockwise seen from above (yaw decreasing), not 358 deg
// the other way; the mirror 179 -> -179; and the command written as 539 deg (179 + 360)
static void test_yaw_short_way_across_180(void** state) {
  (void)state;
  const double att_kp_yaw = qw_model_default().controller.att_kp[2];
  struct {
    double from, to, step;  // deg; step: the short way, signed
  } cases[] = {{-179.0, 179.0, -2.0}, {179.0, -179.0, 2.0}, {-179.0, 539.0, -2.0}};
  for (int c = 0; c < 3; c++) {
    double lo, hi, err, r0;
    fly_yaw(cases[c].from, cases[c].to, &lo, &hi, &err, &r0);
    print_message("yaw %g -> %g deg: unwrapped path [%.4f, %.4f] deg, final error %.2e deg\n",
                  cases[c].from, cases[c].to, lo, hi, err);
    // the first rate command is the attitude gain times the short-way error
    assert_near(r0, att_kp_yaw * cases[c].step * QWT_DEG, 1e-12);
    // the path stays between the start and the target (0.3 deg of overshoot allowed,
    // as in the 30 deg step of test_controller)
    double a = cases[c].from, b = cases[c].from + cases[c].step;
    assert_gt(lo, fmin(a, b) - 0.3);
    assert_lt(hi, fmax(a, b) + 0.3);
    assert_near(err, 0.0, 0.1);
  }
}

// ---------------------------------------------------------------- tilt_unit = accel

// The velocity PID's x, y outputs (earth frame, m/s^2) become the attitude whose thrust,
// holding the weight, gives that horizontal acceleration: with the body z axis z_b (earth
// NED) of the commanded roll, pitch and the current heading, a = -g (z_b,x, z_b,y) / z_b,z.
// One update at the first step: a = (kp + ki dt) e, e the velocity error.
static void test_tilt_from_acceleration(void** state) {
  (void)state;
  const double yaws[3] = {0.0, 30.0, -135.0};
  for (int k = 0; k < 3; k++) {
    char init[64], cmd[64];
    snprintf(init, sizeof init, "scenario.init_euler=0,0,%g", yaws[k]);
    snprintf(cmd, sizeof cmd, "scenario.yaw_cmd=%g", yaws[k]);
    const char* extra[] = {"controller.tilt_unit=accel", "scenario.init_pos=0.2,-0.1,-5", init,
                           cmd, NULL};
    qw_model m = calm_model(extra);
    assert_int_equal(m.controller.tilt_unit, QW_TILT_ACCEL);
    const double g = m.env.gravity, dt = m.scenario.dt;
    qw_data d;
    qw_reset(&m, &d, 1);
    qw_controller_update(&m, &d);
    double a[2];
    for (int i = 0; i < 2; i++) {
      const qw_pid* p = &m.controller.vel[i];
      double e = -m.controller.pos_kp[i] * m.scenario.init_pos[i];  // command toward the origin, at rest
      a[i] = (p->kp + p->ki * dt) * e;
    }
    double tilt = sqrt(d.att_cmd[0] * d.att_cmd[0] + d.att_cmd[1] * d.att_cmd[1]);
    assert_lt(tilt, m.controller.tilt_max);  // not clamped
    double q[4], R[3][3];
    qw_quat_from_euler(d.att_cmd[0], d.att_cmd[1], yaws[k] * QWT_DEG, q);
    qw_quat_to_dcm(q, R);
    double zb[3] = {R[0][2], R[1][2], R[2][2]};
    print_message("yaw %g: a = (%.6f, %.6f) m/s^2, roll %.4f pitch %.4f deg\n", yaws[k], a[0],
                  a[1], d.att_cmd[0] / QWT_DEG, d.att_cmd[1] / QWT_DEG);
    assert_near(-g * zb[0] / zb[2], a[0], 1e-12);
    assert_near(-g * zb[1] / zb[2], a[1], 1e-12);
    if (k == 0) {
      // nose north: pitch = atan(-a_x / g), roll = atan(a_y cos(pitch) / g)
      assert_near(d.att_cmd[1], atan(-a[0] / g), 1e-14);
      assert_near(d.att_cmd[0], atan(a[1] * cos(d.att_cmd[1]) / g), 1e-14);
    }
  }
  // a command past tilt_max (but inside the PID's out_limit) is limited to tilt_max with
  // its direction kept
  const char* extra[] = {"controller.tilt_unit=accel", "scenario.init_pos=1,-0.8,-5", NULL};
  qw_model m = calm_model(extra);
  qw_data d;
  qw_reset(&m, &d, 1);
  qw_controller_update(&m, &d);
  double tilt = sqrt(d.att_cmd[0] * d.att_cmd[0] + d.att_cmd[1] * d.att_cmd[1]);
  assert_near(tilt, m.controller.tilt_max, 1e-15);
  // unclamped: pitch = atan(-a_x/g), roll = atan(a_y cos(pitch)/g), a = (kp + ki dt) e
  const double g = m.env.gravity, k = m.controller.vel[0].kp + m.controller.vel[0].ki * m.scenario.dt;
  double vx = d.vel_cmd[0], vy = d.vel_cmd[1];  // the errors, at rest
  assert_near(vx, -1.0, 0.0);
  assert_near(vy, 0.8, 0.0);
  assert_lt(k * fabs(vx), m.controller.vel[0].out_limit);
  double p0 = atan(-k * vx / g), r0 = atan(k * vy * cos(p0) / g);
  assert_gt(sqrt(p0 * p0 + r0 * r0), m.controller.tilt_max);
  double s = m.controller.tilt_max / sqrt(p0 * p0 + r0 * r0);
  assert_near(d.att_cmd[1], p0 * s, 1e-14);
  assert_near(d.att_cmd[0], r0 * s, 1e-14);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_integral_clamp_windup_and_recovery),
      cmocka_unit_test(test_integral_clamp_follows_the_parameter),
      cmocka_unit_test(test_windup_in_a_vertical_gust),
      cmocka_unit_test(test_saturated_output_does_not_integrate),
      cmocka_unit_test(test_yaw_short_way_across_180),
      cmocka_unit_test(test_tilt_from_acceleration),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
