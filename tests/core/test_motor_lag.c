// The rotor lag (vehicle.motor_tau > 0): each step is flown on the mean of the exact
// first-order response w(t) = w_c + (w_0 - w_c) exp(-t/tau) over the step, and the rotor
// speed ends the step at w(dt). Open loop, level, equal rotors, no aero and no wind: the
// motion is vertical only, under the thrust 4 c_T w^2, so RK4 integrates each step exactly
// and what is left is the lag's own discretisation.
#include "test_util.h"

#define TAU 0.05  // s

// open loop at command wc on all four rotors, from w0, step dt
static qw_model lag_model(double wc, double dt) {
  char cmd[96], step[64], tau[64];
  snprintf(cmd, sizeof cmd, "scenario.open_loop_omega=%.17g,%.17g,%.17g,%.17g", wc, wc, wc, wc);
  snprintf(step, sizeof step, "scenario.dt=%.17g", dt);
  snprintf(tau, sizeof tau, "vehicle.motor_tau=%.17g", TAU);
  const char* sets[] = {"scenario.kind=open-loop", "aero.flapping=false", "aero.drag=false",
                        "wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", cmd, step, tau, NULL};
  return qwt_model(sets);
}

// the response's mean over [0, dt] by composite Simpson (n even), from the response itself
static double simpson_mean(double w0, double wc, double dt, int n) {
  double h = dt / n, s = 0.0;
  for (int k = 0; k <= n; k++) {
    double w = wc + (w0 - wc) * exp(-k * h / TAU);
    s += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * w;
  }
  return s * h / 3.0 / dt;
}

// one step from w0 toward wc: the speed at the end is the response's end value, and the
// velocity change is that of the thrust at the response's mean speed
static void test_one_step_mean_speed_thrust(void** state) {
  (void)state;
  const double pairs[2][2] = {{400.0, 600.0}, {700.0, 500.0}};  // spin-up, spin-down
  for (int c = 0; c < 2; c++) {
    const double w0 = pairs[c][0], wc = pairs[c][1];
    qw_model m = lag_model(wc, 0.001);
    const double dt = m.scenario.dt, g = m.env.gravity, mass = m.vehicle.mass;
    const double kt = m.vehicle.c_thrust;
    qw_data d;
    qw_reset(&m, &d, 1);
    for (int i = 0; i < 4; i++) d.omega[i] = w0;
    assert_int_equal(qw_step(&m, &d), QW_OK);
    double w_end = wc + (w0 - wc) * exp(-dt / TAU);
    double w_mean = simpson_mean(w0, wc, dt, 64);
    // and the closed form of that mean: w_c + (w_0 - w_c) (tau/dt) (1 - exp(-dt/tau))
    assert_rel(w_mean, wc + (w0 - wc) * TAU / dt * (1.0 - exp(-dt / TAU)), 1e-13);
    for (int i = 0; i < 4; i++) assert_rel(d.omega[i], w_end, 1e-14);
    double acc = g - 4.0 * kt * w_mean * w_mean / mass;  // NED, down positive
    double acc_end = g - 4.0 * kt * w_end * w_end / mass;
    print_message("w %g -> %g: dv %.9e (mean speed %.9e, end speed %.9e)\n", w0, wc,
                  d.body.vel[2], acc * dt, acc_end * dt);
    assert_rel(d.body.vel[2], acc * dt, 1e-10);
    assert_rel(d.body.pos[2] - m.scenario.init_pos[2], 0.5 * acc * dt * dt, 1e-8);
    assert_near(d.body.vel[0], 0.0, 1e-15);
    assert_near(d.body.vel[1], 0.0, 1e-15);
  }
}

// vertical speed after T = 4 tau from w0 = 400 to wc = 600 rad/s at step dt
static double lag_flight(double dt) {
  const double T = 4.0 * TAU;
  qw_model m = lag_model(600.0, dt);
  qw_data d;
  qw_reset(&m, &d, 1);
  for (int i = 0; i < 4; i++) d.omega[i] = 400.0;
  long n = lround(T / dt);
  assert_near((double)n * dt, T, 1e-12);
  for (long k = 0; k < n; k++) assert_int_equal(qw_step(&m, &d), QW_OK);
  return d.body.vel[2];
}

// The mean speed squared differs from the mean of the squared speed over a step by the
// speed's variance, (dw/dt)^2 dt^2 / 12: the velocity error is second order in dt. The end
// value would be first order. Reference: a fine step (1e-5 s), itself against the
// closed form v(T) = g T - (4 c_T / m) int_0^T w^2 dt.
static void test_order_of_convergence(void** state) {
  (void)state;
  const double T = 4.0 * TAU, w0 = 400.0, wc = 600.0, e = w0 - wc;
  qw_model m0 = lag_model(wc, 0.001);
  const double k = 4.0 * m0.vehicle.c_thrust / m0.vehicle.mass;
  double int_w2 = wc * wc * T + 2.0 * wc * e * TAU * (1.0 - exp(-T / TAU)) +
                  e * e * TAU / 2.0 * (1.0 - exp(-2.0 * T / TAU));
  double v_exact = m0.env.gravity * T - k * int_w2;
  double v_fine = lag_flight(1e-5);
  const double hs[3] = {0.004, 0.002, 0.001};
  double err[3];
  for (int i = 0; i < 3; i++) err[i] = fabs(lag_flight(hs[i]) - v_fine);
  print_message("v(T): exact %.12f, fine step %.12f; errors %.3e %.3e %.3e\n", v_exact, v_fine,
                err[0], err[1], err[2]);
  // the fine step is 1e4 times closer than the finest step under test
  assert_lt(fabs(v_fine - v_exact), 1e-3 * err[2]);
  for (int i = 0; i < 2; i++) {
    double p = log2(err[i] / err[i + 1]);
    print_message("order between dt %g and %g: %.4f\n", hs[i], hs[i + 1], p);
    assert_near(p, 2.0, 0.1);
  }
  // and the leading term: (4 c_T / m) (dt^2 / 12) int (dw/dt)^2 dt, int = e^2/tau^2 tau/2 (..)
  double int_dw2 = e * e / (TAU * TAU) * TAU / 2.0 * (1.0 - exp(-2.0 * T / TAU));
  assert_rel(err[2], k * hs[2] * hs[2] / 12.0 * int_dw2, 0.02);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_one_step_mean_speed_thrust),
      cmocka_unit_test(test_order_of_convergence),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
