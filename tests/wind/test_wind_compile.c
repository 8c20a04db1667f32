// Validation of the wind parameters (one key and one message for each mistake) and the
// parameter table's wind keys: every model name, the defaults the paper's.
#include "wind_test.h"

static void expect_bad(const char* const* sets, const char* want_key, const char* want_text) {
  char key[96] = "", err[256] = "";
  int rc = wt_compile(sets, key, err);
  if (rc == -2) {  // rejected when set (enum names, numbers)
    printf("  set: %s\n", err);
    assert_non_null(strstr(err, want_key));
  } else {
    printf("  compile: [%s] %s\n", key, err);
    assert_int_equal(rc, -1);
    assert_string_equal(key, want_key);
  }
  if (want_text) assert_non_null(strstr(err, want_text));
}

static void test_bad_values_named(void** st) {
  (void)st;
  const char* a[] = {"wind.turbulence.model=dryden-x", NULL};
  expect_bad(a, "wind.turbulence.model", "von-karman");  // the message lists the choices
  const char* b[] = {"wind.turbulence.sigma=1,-0.5,1", NULL};
  expect_bad(b, "wind.turbulence.sigma", ">= 0");
  const char* c[] = {"wind.turbulence.length=10,10,-5", NULL};
  expect_bad(c, "wind.turbulence.length", "> 0");
  const char* d[] = {"wind.turbulence.length=10,0,5", NULL};
  expect_bad(d, "wind.turbulence.length", "> 0");
  const char* e[] = {"wind.turbulence.poe_level=8", NULL};
  expect_bad(e, "wind.turbulence.poe_level", "<= 7");
  const char* f[] = {"wind.turbulence.poe_level=0", NULL};
  expect_bad(f, "wind.turbulence.poe_level", ">= 1");
  const char* g[] = {"wind.turbulence.poe_level=2.5", NULL};
  expect_bad(g, "wind.turbulence.poe_level", NULL);
  const char* h[] = {"wind.turbulence.rates=true", NULL};  // the paper's model has none
  expect_bad(h, "wind.turbulence.rates", "dryden-paper");
  const char* i[] = {"wind.turbulence.v_tol=0.5", NULL};
  expect_bad(i, "wind.turbulence.v_tol", "<= 0.1");
  const char* j[] = {"wind.turbulence.span=0", NULL};
  expect_bad(j, "wind.turbulence.span", "> 0");
  const char* k[] = {"wind.turbulence.w20=-3", NULL};
  expect_bad(k, "wind.turbulence.w20", ">= 0");
  const char* l[] = {"wind.gust5.enabled=true", "wind.gust5.t_peak=0", NULL};
  expect_bad(l, "wind.gust5.t_peak", "> 0");
  const char* n[] = {"wind.shear.profile=cubic", NULL};
  expect_bad(n, "wind.shear.profile", "power");
  const char* o[] = {"wind.turbulence.severity=extreme", NULL};
  expect_bad(o, "wind.turbulence.severity", "moderate");
}

static void test_every_name_accepted(void** st) {
  (void)st;
  const char* models[4] = {"dryden-paper", "dryden-mil-f-8785c", "dryden-mil-hdbk-1797",
                           "von-karman"};
  for (int k = 0; k < 4; k++) {
    char s[96];
    snprintf(s, sizeof s, "wind.turbulence.model=%s", models[k]);
    const char* sets[] = {s, "wind.turbulence.params=mil", "wind.turbulence.severity=severe",
                          NULL};
    qw_model m = wt_model(sets);
    assert_int_equal(m.wind.turb.model, k);
    assert_string_equal(qw_turb_model_name(m.wind.turb.model), models[k]);
  }
  const char* sets[] = {"wind.turbulence.model=von-karman", "wind.turbulence.rates=true",
                        "wind.turbulence.axes=earth", "wind.shear.profile=power",
                        "wind.gust8.enabled=true", "wind.gust8.form=distance", NULL};
  qw_model m = wt_model(sets);
  assert_int_equal(m.wind.gusts[7].form, QW_GUST_DISTANCE);
  assert_int_equal(m.derived.n_gust_dist, 1);
  assert_int_equal(m.derived.n_gust_time, 1);
}

// the defaults: the paper's wind; the old keys still reach the first gust
static void test_defaults_are_the_papers(void** st) {
  (void)st;
  qw_model m = wt_model(NULL);
  assert_int_equal(m.wind.turb.model, QW_TURB_DRYDEN_PAPER);
  assert_int_equal(m.wind.turb.params, QW_TURB_PARAMS_EXPLICIT);
  assert_int_equal(m.wind.shear.profile, QW_SHEAR_LOG);
  assert_true(m.wind.gust.enabled && m.wind.gust.form == QW_GUST_TIME);
  assert_true(m.wind.gust.decay == 0.0);
  for (int k = 1; k < QW_GUST_MAX; k++) assert_false(m.wind.gusts[k].enabled);
  assert_true(m.derived.par.turb_identity);
  const qw_param* p = qw_param_find("wind.gust.t_peak");
  assert_non_null(p);
  assert_true(qw_param_get_number(&m, p, 0) == 3.0);
  assert_non_null(qw_param_find("wind.gust8.decay"));
  assert_null(qw_param_find("wind.gust9.decay"));
  // the turbulence axes: u along the mean wind
  const char* sets[] = {"wind.shear.azimuth=90", NULL};
  qw_model r = wt_model(sets);
  assert_false(r.derived.par.turb_identity);
  wt_near(r.derived.par.turb_axes[1][0], 1.0, 1e-15);  // u points east
  wt_near(r.derived.par.turb_axes[0][1], -1.0, 1e-15); // v to its right: south
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_values_named),
      cmocka_unit_test(test_every_name_accepted),
      cmocka_unit_test(test_defaults_are_the_papers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
