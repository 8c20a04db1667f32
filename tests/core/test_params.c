// Parameters by name (qw_param_apply) and validation (qw_model_compile).
#include "test_util.h"

static int apply(qw_model* m, const char* s) {
  char err[256] = "";
  return qw_param_apply(m, s, err, sizeof err);
}

static void test_param_double(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  assert_int_equal(apply(&m, "vehicle.mass=2.5"), 0);
  assert_true(m.vehicle.mass == 2.5);
  assert_int_equal(apply(&m, "  env.rho = 1.225  "), 0);  // spaces around key and value
  assert_true(m.env.rho == 1.225);
  assert_int_equal(apply(&m, "wind.shear.v_ref=-3e-1"), 0);
  assert_true(m.wind.shear.v_ref == -0.3);
  const qw_param* p = qw_param_find("vehicle.mass");
  assert_non_null(p);
  assert_true(qw_param_get_number(&m, p, 0) == 2.5);
}

// angles are given in degrees and stored in radians
static void test_param_angle_degrees(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  assert_int_equal(apply(&m, "wind.shear.azimuth=90"), 0);
  assert_near(m.wind.shear.azimuth, QWT_PI / 2.0, 1e-15);
  assert_int_equal(apply(&m, "controller.tilt_max=30"), 0);
  assert_near(m.controller.tilt_max, QWT_PI / 6.0, 1e-15);
  assert_int_equal(apply(&m, "scenario.init_euler=[10, -20, 180]"), 0);
  assert_near(m.scenario.init_euler[0], 10.0 * QWT_DEG, 1e-15);
  assert_near(m.scenario.init_euler[1], -20.0 * QWT_DEG, 1e-15);
  assert_near(m.scenario.init_euler[2], QWT_PI, 1e-15);
  // deg/s too
  assert_int_equal(apply(&m, "controller.rate_max=180,90,45"), 0);
  assert_near(m.controller.rate_max[0], QWT_PI, 1e-15);
  assert_near(m.controller.rate_max[2], QWT_PI / 4.0, 1e-15);
  // read back in degrees
  const qw_param* p = qw_param_find("wind.shear.azimuth");
  assert_non_null(p);
  assert_int_equal(p->type, QW_P_ANGLE);
  assert_near(qw_param_get_number(&m, p, 0), 90.0, 1e-12);
}

static void test_param_bool(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  const char* on[] = {"true", "TRUE", "1", "on"};
  const char* off[] = {"false", "False", "0", "off"};
  char s[64];
  for (int i = 0; i < 4; i++) {
    snprintf(s, sizeof s, "wind.gust.enabled=%s", off[i]);
    assert_int_equal(apply(&m, s), 0);
    assert_int_equal(m.wind.gust.enabled, 0);
    snprintf(s, sizeof s, "wind.gust.enabled=%s", on[i]);
    assert_int_equal(apply(&m, s), 0);
    assert_int_equal(m.wind.gust.enabled, 1);
  }
  assert_int_not_equal(apply(&m, "wind.gust.enabled=2"), 0);
  assert_int_not_equal(apply(&m, "wind.gust.enabled=yes please"), 0);
  assert_int_equal(m.wind.gust.enabled, 1);
}

static void test_param_enum(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  assert_int_equal(apply(&m, "vehicle.layout=x"), 0);
  assert_int_equal(m.vehicle.layout, QW_LAYOUT_X);
  assert_int_equal(apply(&m, "vehicle.layout=plus"), 0);
  assert_int_equal(m.vehicle.layout, QW_LAYOUT_PLUS);
  assert_int_equal(apply(&m, "scenario.kind=open-loop"), 0);
  assert_int_equal(m.scenario.kind, QW_SCN_OPEN_LOOP);
  assert_int_equal(apply(&m, "scenario.integrator=rk4-richardson"), 0);
  assert_int_equal(m.scenario.integrator, QW_INT_RK4_RICH);
  assert_int_equal(apply(&m, "scenario.integrator=euler"), 0);
  assert_int_equal(m.scenario.integrator, QW_INT_EULER);
  assert_int_equal(apply(&m, "aero.drag_moment=signed"), 0);
  assert_int_equal(m.aero.drag_moment, QW_DRAG_MOMENT_SIGNED);
  assert_int_equal(apply(&m, "wind.turbulence.speed=fixed"), 0);
  assert_int_equal(m.wind.turb.speed, QW_TURB_V_FIXED);
  assert_int_equal(apply(&m, "controller.tilt_unit=accel"), 0);
  assert_int_equal(m.controller.tilt_unit, QW_TILT_ACCEL);
  assert_int_not_equal(apply(&m, "vehicle.layout=hexa"), 0);
  assert_int_equal(m.controller.tilt_unit, QW_TILT_ACCEL);
  assert_int_equal(m.vehicle.layout, QW_LAYOUT_PLUS);  // unchanged by the failure
}

static void test_param_arrays(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  assert_int_equal(apply(&m, "vehicle.inertia=0.01,0.02,0.03"), 0);
  assert_true(m.vehicle.inertia[0] == 0.01 && m.vehicle.inertia[1] == 0.02 &&
              m.vehicle.inertia[2] == 0.03);
  assert_int_equal(apply(&m, "vehicle.inertia=[0.04, 0.05, 0.06]"), 0);
  assert_true(m.vehicle.inertia[0] == 0.04 && m.vehicle.inertia[1] == 0.05 &&
              m.vehicle.inertia[2] == 0.06);
  assert_int_equal(apply(&m, "scenario.open_loop_omega=[1,2,3,4]"), 0);
  for (int i = 0; i < 4; i++) assert_true(m.scenario.open_loop_omega[i] == i + 1.0);
  // one value for an array sets every element
  assert_int_equal(apply(&m, "scenario.open_loop_omega=600"), 0);
  for (int i = 0; i < 4; i++) assert_true(m.scenario.open_loop_omega[i] == 600.0);
  // wrong counts are rejected and leave the model as it was
  assert_int_not_equal(apply(&m, "vehicle.inertia=1,2"), 0);
  assert_int_not_equal(apply(&m, "vehicle.inertia=1,2,3,4"), 0);
  assert_int_not_equal(apply(&m, "vehicle.inertia=[1,2,3"), 0);
  assert_true(m.vehicle.inertia[0] == 0.04 && m.vehicle.inertia[2] == 0.06);
}

static void test_param_rejects(void** state) {
  (void)state;
  qw_model m = qw_model_default(), ref = qw_model_default();
  char err[256] = "";
  assert_int_not_equal(qw_param_apply(&m, "vehicle.nosuchthing=1", err, sizeof err), 0);
  assert_non_null(strstr(err, "vehicle.nosuchthing"));
  assert_null(qw_param_find("vehicle.nosuchthing"));
  assert_int_not_equal(apply(&m, "mass=1"), 0);
  assert_int_not_equal(apply(&m, "vehicle.mass"), 0);       // no '='
  assert_int_not_equal(apply(&m, "=1"), 0);                 // no key
  assert_int_not_equal(apply(&m, "vehicle.mass="), 0);      // no value
  assert_int_not_equal(apply(&m, "vehicle.mass=abc"), 0);   // not a number
  assert_int_not_equal(apply(&m, "vehicle.mass=1.2x"), 0);  // trailing junk
  assert_int_not_equal(apply(&m, "vehicle.mass=nan"), 0);   // not finite
  assert_int_not_equal(apply(&m, "vehicle.mass=inf"), 0);
  assert_int_not_equal(apply(&m, "vehicle.mass=1e999"), 0);  // overflow
  assert_int_not_equal(apply(&m, "vehicle.inertia=0.1,zz,0.3"), 0);
  assert_int_not_equal(apply(&m, "scenario.kind=2.5"), 0);
  assert_memory_equal(&m, &ref, sizeof m);  // nothing changed
}

// every key in the table can be found, read and set back to its value
static void test_param_table_round_trip(void** state) {
  (void)state;
  int n = 0;
  const qw_param* tab = qw_params(&n);
  assert_true(n > 50);
  qw_model m = qw_model_default(), ref = qw_model_default();
  char err[256];
  for (int i = 0; i < n; i++) {
    assert_ptr_equal(qw_param_find(tab[i].key), &tab[i]);
    for (int j = 0; j < tab[i].count; j++) {
      double v = qw_param_get_number(&m, &tab[i], j);
      assert_int_equal(qw_param_set_number(&m, &tab[i], j, v, err, sizeof err), 0);
    }
  }
  // angles go through degrees and back: equal to rounding
  for (int i = 0; i < n; i++)
    for (int j = 0; j < tab[i].count; j++)
      assert_near(qw_param_get_number(&m, &tab[i], j), qw_param_get_number(&ref, &tab[i], j),
                  1e-12 * (1.0 + fabs(qw_param_get_number(&ref, &tab[i], j))));
}

// ---------------------------------------------------------------- compile

static void expect_reject(qw_model m, const char* want_key) {
  char key[96] = "", err[256] = "";
  int rc = qw_model_compile(&m, key, sizeof key, err, sizeof err);
  if (rc == 0 || strcmp(key, want_key) != 0) {
    print_error("compile: rc %d key '%s' (want '%s'): %s\n", rc, key, want_key, err);
    fail();
  }
  assert_true(strlen(err) > 0);
}

static qw_model with(const char* s) {
  qw_model m = qw_model_default();
  assert_int_equal(apply(&m, s), 0);
  return m;
}

static void test_compile_default_ok(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  char key[96] = "", err[256] = "";
  assert_int_equal(qw_model_compile(&m, key, sizeof key, err, sizeof err), 0);
  assert_true(m.derived.compiled);
  qw_scenario_set_track(&m);
  assert_int_equal(qw_model_compile(&m, key, sizeof key, err, sizeof err), 0);
}

static void test_compile_rejects(void** state) {
  (void)state;
  expect_reject(with("vehicle.mass=0"), "vehicle.mass");
  expect_reject(with("vehicle.mass=-1"), "vehicle.mass");
  expect_reject(with("scenario.dt=0"), "scenario.dt");
  expect_reject(with("scenario.dt=-0.001"), "scenario.dt");
  expect_reject(with("wind.shear.z0=0"), "wind.shear.z0");
  expect_reject(with("wind.shear.z0=-0.1"), "wind.shear.z0");
  expect_reject(with("vehicle.omega_min=914"), "vehicle.omega_min");   // == omega_max
  expect_reject(with("vehicle.omega_min=1000"), "vehicle.omega_min");  // above
  expect_reject(with("vehicle.inertia=0.04,0,0.04"), "vehicle.inertia");
  expect_reject(with("wind.shear.h_ref=0.5"), "wind.shear.h_ref");  // below z0 = 0.61
  // omega_max too low to lift 1.45 kg (hover needs 645 rad/s): named as such, the
  // open-loop speeds being unused in hover
  expect_reject(with("vehicle.omega_max=500"), "vehicle.omega_max");
  // open-loop speeds above omega_max are checked in open-loop mode only
  qw_model ol = with("scenario.open_loop_omega=0,0,950,0");
  qw_model hv = ol;
  assert_int_equal(apply(&ol, "scenario.kind=open-loop"), 0);
  expect_reject(ol, "scenario.open_loop_omega");
  char k[64], e[256];
  assert_int_equal(qw_model_compile(&hv, k, sizeof k, e, sizeof e), 0);
  // NaN set behind the parser's back is caught by the compile
  qw_model m = qw_model_default();
  m.vehicle.mass = NAN;
  expect_reject(m, "vehicle.mass");
  m = qw_model_default();
  m.wind.turb.sigma[1] = NAN;
  expect_reject(m, "wind.turbulence.sigma");
  m = qw_model_default();
  m.scenario.dt = NAN;
  expect_reject(m, "scenario.dt");
  m = qw_model_default();
  m.wind.shear.z0 = NAN;
  expect_reject(m, "wind.shear.z0");
  m = qw_model_default();
  m.controller.tilt_max = INFINITY;
  expect_reject(m, "controller.tilt_max");
  m = qw_model_default();
  m.vehicle.layout = (qw_layout)7;
  expect_reject(m, "vehicle.layout");
}

// the paper's cases by name
static void test_aero_cases(void** state) {
  (void)state;
  qw_aero a = {0, 0, QW_DRAG_MOMENT_PAPER};
  const char* names[4] = {"none", "flapping", "drag", "both"};
  const int fl[4] = {0, 1, 0, 1}, dr[4] = {0, 0, 1, 1};
  for (int i = 0; i < 4; i++) {
    assert_int_equal(qw_aero_set_case(&a, names[i]), 0);
    assert_int_equal(a.flapping, fl[i]);
    assert_int_equal(a.drag, dr[i]);
    assert_string_equal(qw_aero_case_name(&a), names[i]);
  }
  assert_int_not_equal(qw_aero_set_case(&a, "lift"), 0);
}

// aero.case through the parameter table, as scenario files and --set give it
static void test_aero_case_key(void** state) {
  (void)state;
  const char* names[4] = {"none", "flapping", "drag", "both"};
  const int fl[4] = {0, 1, 0, 1}, dr[4] = {0, 0, 1, 1};
  const qw_param* p = qw_param_find("aero.case");
  assert_non_null(p);
  for (int i = 0; i < 4; i++) {
    qw_model m = qw_model_default();
    char a[64], err[256] = "";
    snprintf(a, sizeof a, "aero.case=%s", names[i]);
    assert_int_equal(qw_param_apply(&m, a, err, sizeof err), 0);
    assert_int_equal(m.aero.flapping, fl[i]);
    assert_int_equal(m.aero.drag, dr[i]);
    assert_true(qw_param_get_number(&m, p, 0) == (double)i);
    assert_int_equal(m.aero.drag_moment, QW_DRAG_MOMENT_PAPER);  // the field after is untouched
  }
  qw_model m = qw_model_default();
  char err[256] = "";
  assert_int_not_equal(qw_param_apply(&m, "aero.case=lift", err, sizeof err), 0);
  assert_non_null(strstr(err, "aero.case"));
  assert_non_null(strstr(err, "both"));
  assert_int_not_equal(qw_param_set_number(&m, p, 0, 4.0, err, sizeof err), 0);
  assert_int_equal(m.aero.flapping, 1);  // unchanged by the refused calls
  assert_int_equal(m.aero.drag, 1);
}

// reset and step refuse a model that qw_model_compile has not accepted
static void test_uncompiled_model_refused(void** state) {
  (void)state;
  qw_model m = qw_model_default();  // never compiled
  qw_data d;
  assert_int_equal(qw_reset(&m, &d, 1), QW_ERR_NOT_COMPILED);
  assert_int_equal(qw_step(&m, &d), QW_ERR_NOT_COMPILED);
  assert_true(d.time == 0.0 && d.step == 0);
  assert_non_null(strstr(qw_divergence_name(QW_ERR_NOT_COMPILED), "not compiled"));
  // a compile that fails leaves the model refused, even one compiled before
  char key[64], err[256];
  assert_int_equal(qw_model_compile(&m, key, sizeof key, err, sizeof err), 0);
  assert_int_equal(qw_reset(&m, &d, 1), QW_OK);
  assert_int_equal(qw_step(&m, &d), QW_OK);
  qw_model bad = m;
  bad.vehicle.mass = -1.0;
  assert_int_not_equal(qw_model_compile(&bad, key, sizeof key, err, sizeof err), 0);
  assert_int_equal(qw_reset(&bad, &d, 1), QW_ERR_NOT_COMPILED);
  assert_int_equal(qw_step(&bad, &d), QW_ERR_NOT_COMPILED);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_param_double),      cmocka_unit_test(test_param_angle_degrees),
      cmocka_unit_test(test_param_bool),        cmocka_unit_test(test_param_enum),
      cmocka_unit_test(test_param_arrays),      cmocka_unit_test(test_param_rejects),
      cmocka_unit_test(test_param_table_round_trip), cmocka_unit_test(test_compile_default_ok),
      cmocka_unit_test(test_compile_rejects),   cmocka_unit_test(test_aero_cases),
      cmocka_unit_test(test_aero_case_key),
      cmocka_unit_test(test_uncompiled_model_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
