// Fixed-step integrators: observed order of convergence on a smooth open-loop
// manoeuvre (unequal rotor speeds so it rolls, pitches and yaws; shear, a slow
// gust and flapping on, so the wind varies with height and time and couples into
// the attitude)
// against the reference integrator rk4-richardson at a much finer step.
#include "test_util.h"

static const double T_END = 2.0;

static qw_model manoeuvre(const char* integrator, double dt) {
  char s_int[64], s_dt[64];
  snprintf(s_int, sizeof s_int, "scenario.integrator=%s", integrator);
  snprintf(s_dt, sizeof s_dt, "scenario.dt=%.17g", dt);
  const char* sets[] = {"scenario.kind=open-loop",
                        "scenario.duration=2",
                        "scenario.stats_t0=0",
                        "scenario.log_rate=0",
                        "wind.shear.enabled=true",
                        "wind.shear.t_start=0",  // on from the start: no switch inside a step
                        // a gust rising over the whole run (smooth for t >= 0) makes the
                        // wind time dependent: the stage times matter
                        "wind.gust.enabled=true",
                        "wind.gust.t_start=0",
                        "wind.gust.t_peak=10",
                        "wind.gust.v_peak=6",
                        "wind.gust.azimuth=60",
                        "wind.gust.elevation=10",
                        "wind.turbulence.enabled=false",
                        "aero.flapping=true",
                        "aero.drag=false",  // drag has sgn(V): not smooth where V crosses 0
                        "scenario.open_loop_omega=650,640,645,648",
                        "scenario.init_pos=0,0,-20",
                        "scenario.init_vel=1,-0.5,0.2",
                        "scenario.init_rates=5,-3,2",
                        "scenario.max_tilt=179.9",
                        "scenario.ground_h=-1e9",
                        s_int,
                        s_dt,
                        NULL};
  return qwt_model(sets);
}

static qw_body fly(const char* integrator, double dt) {
  qw_model m = manoeuvre(integrator, dt);
  qw_data d;
  qw_reset(&m, &d, 1);
  long n = lround(T_END / dt);
  for (long i = 0; i < n; i++) assert_int_equal(qw_step(&m, &d), QW_OK);
  assert_near(d.time, T_END, 1e-12);
  return d.body;
}

static double state_err(const qw_body* a, const qw_body* b) {
  const double* x = (const double*)a;
  const double* y = (const double*)b;
  double s = 0.0;
  for (int i = 0; i < 13; i++) s += (x[i] - y[i]) * (x[i] - y[i]);
  return sqrt(s);
}

// the manoeuvre is not trivial: it turns through tens of degrees on all axes
static void test_manoeuvre_is_nontrivial(void** state) {
  (void)state;
  qw_body ref = fly("rk4-richardson", 0.001);
  double e[3];
  qw_quat_to_euler(ref.quat, e);
  print_message("after %.1f s: roll %.1f pitch %.1f yaw %.1f deg, h %.2f m\n", T_END,
                e[0] / QWT_DEG, e[1] / QWT_DEG, e[2] / QWT_DEG, -ref.pos[2]);
  for (int i = 0; i < 3; i++) assert_true(fabs(e[i]) > 5.0 * QWT_DEG);
  assert_true(-ref.pos[2] > 1.0);  // stays well above Z0: the log law is smooth there
}

static void check_order(const char* integrator, const double dts[3], double lo, double hi) {
  qw_body ref = fly("rk4-richardson", 0.0005);
  double err[3];
  for (int k = 0; k < 3; k++) {
    qw_body b = fly(integrator, dts[k]);
    err[k] = state_err(&b, &ref);
  }
  for (int k = 0; k < 2; k++) {
    double order = log2(err[k] / err[k + 1]);
    print_message("%s: dt %.4g err %.3e, dt %.4g err %.3e: observed order %.3f\n", integrator,
                  dts[k], err[k], dts[k + 1], err[k + 1], order);
    assert_true(order >= lo && order <= hi);
  }
}

// RK4: halving dt divides the error by ~16
static void test_rk4_fourth_order(void** state) {
  (void)state;
  const double dts[3] = {0.04, 0.02, 0.01};
  check_order("rk4", dts, 3.7, 4.3);
}

// explicit Euler: halving dt halves the error
static void test_euler_first_order(void** state) {
  (void)state;
  const double dts[3] = {0.004, 0.002, 0.001};
  check_order("euler", dts, 0.9, 1.1);
}

// the reference itself converges faster than RK4 (order ~5), so it is a valid reference
static void test_richardson_reference_order(void** state) {
  (void)state;
  qw_body ref = fly("rk4-richardson", 0.00025);
  qw_body a = fly("rk4-richardson", 0.04), b = fly("rk4-richardson", 0.02);
  double order = log2(state_err(&a, &ref) / state_err(&b, &ref));
  print_message("rk4-richardson: observed order %.3f\n", order);
  assert_true(order > 4.5 && order < 5.6);
}

// the unit quaternion stays unit (normalised each step) with every integrator
static void test_quaternion_stays_unit(void** state) {
  (void)state;
  const char* ints[3] = {"rk4", "euler", "rk4-richardson"};
  for (int k = 0; k < 3; k++) {
    qw_body b = fly(ints[k], 0.01);
    double n = b.quat[0] * b.quat[0] + b.quat[1] * b.quat[1] + b.quat[2] * b.quat[2] +
               b.quat[3] * b.quat[3];
    assert_near(n, 1.0, 1e-14);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_manoeuvre_is_nontrivial),
      cmocka_unit_test(test_rk4_fourth_order),
      cmocka_unit_test(test_euler_first_order),
      cmocka_unit_test(test_richardson_reference_order),
      cmocka_unit_test(test_quaternion_stays_unit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
