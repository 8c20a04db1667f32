// Parameter points in one batch (qw_batch_new_each): every vehicle with its own model, each
// of its values a batch lets a vehicle have (qw_batch_compatible) set apart from the others',
// flies bit for bit as it does in a batch of its model alone at the same width (and so, at
// width 1, as qw_step). Models that differ in what the vehicles share are refused.
#include "test_util.h"

#include <stdlib.h>

#include "quadwind/batch.h"

enum { NV = 7 };  // not a multiple of 4 or 8; vehicles 2 and 5 share one model
static const int widths[4] = {1, 2, 4, 8};

static qw_model base_with(const char* const* kv) {
  qw_model m = qw_model_default();
  char err[256];
  for (int i = 0; kv && kv[i]; i++)
    if (qw_param_apply(&m, kv[i], err, sizeof err)) fail_msg("%s: %s", kv[i], err);
  return m;
}

static void compile(qw_model* m) {
  char err[256], key[64];
  if (qw_model_compile(m, key, sizeof key, err, sizeof err)) fail_msg("%s: %s", key, err);
}

// a factor near 1, different for each vehicle j and value k
static double f(int j, int k) { return 1.0 + 0.004 * (double)(((j + 1) * (2 * k + 3)) % 9 - 4); }

static void scale(double* x, int n, int j, int* k) {
  for (int i = 0; i < n; i++) x[i] *= f(j, (*k)++);
}

static void scale_pid(qw_pid* g, int j, int* k) {
  scale(&g->kp, 1, j, k);
  scale(&g->ki, 1, j, k);
  scale(&g->kd, 1, j, k);
  scale(&g->i_limit, 1, j, k);
  scale(&g->out_limit, 1, j, k);
}

// vehicle j's point: every value a vehicle may have of its own moved a little
static void perturb(qw_model* m, int j) {
  int k = 0;
  qw_vehicle* v = &m->vehicle;
  scale(&v->mass, 1, j, &k);
  scale(&v->arm, 1, j, &k);
  scale(v->inertia, 3, j, &k);
  scale(&v->k_flap, 1, j, &k);
  scale(&v->l_flap, 1, j, &k);
  scale(&v->c_thrust, 1, j, &k);
  scale(&v->c_torque, 1, j, &k);
  scale(v->c_drag, 3, j, &k);
  scale(v->area, 3, j, &k);
  scale(&v->omega_max, 1, j, &k);
  scale(&v->omega_min, 1, j, &k);
  scale(&v->motor_tau, 1, j, &k);
  scale(&m->env.rho, 1, j, &k);
  scale(&m->env.gravity, 1, j, &k);
  qw_shear* sh = &m->wind.shear;
  scale(&sh->v_ref, 1, j, &k);
  scale(&sh->h_ref, 1, j, &k);
  scale(&sh->z0, 1, j, &k);
  sh->azimuth += 0.05 * j;
  scale(&sh->alpha, 1, j, &k);
  scale(&sh->v_vertical, 1, j, &k);
  qw_turbulence* tb = &m->wind.turb;
  scale(tb->sigma, 3, j, &k);
  scale(tb->length, 3, j, &k);
  scale(&tb->v_floor, 1, j, &k);
  scale(&tb->v_fixed, 1, j, &k);
  scale(&tb->w20, 1, j, &k);
  scale(&tb->h_min, 1, j, &k);
  scale(&tb->span, 1, j, &k);
  scale(&tb->v_tol, 1, j, &k);
  qw_controller* c = &m->controller;
  scale(c->pos_kp, 3, j, &k);
  scale(c->att_kp, 3, j, &k);
  for (int i = 0; i < 3; i++) {
    scale_pid(&c->vel[i], j, &k);
    scale_pid(&c->rate[i], j, &k);
  }
  scale(&c->d_tau, 1, j, &k);
  scale(&c->tilt_max, 1, j, &k);
  scale(c->vel_max, 3, j, &k);
  scale(c->rate_max, 3, j, &k);
  c->ff_velocity = 0.1 * j;
  scale(c->se3.kx, 3, j, &k);
  scale(c->se3.kv, 3, j, &k);
  scale(c->se3.kr, 3, j, &k);
  scale(c->se3.kw, 3, j, &k);
  scale(c->indi.k_rate, 3, j, &k);
  scale(&c->indi.f_cut, 1, j, &k);
  scale(&c->indi.zeta, 1, j, &k);
  qw_sensors* se = &m->sensors;
  scale(&se->gyro_noise, 1, j, &k);
  scale(&se->gyro_bias_walk, 1, j, &k);
  scale(&se->accel_noise, 1, j, &k);
  scale(&se->accel_bias_walk, 1, j, &k);
  scale(&se->att_noise, 1, j, &k);
  scale(&se->pos_noise, 1, j, &k);
  scale(&se->vel_noise, 1, j, &k);
  qw_scenario* s = &m->scenario;
  s->yaw_cmd += 0.01 * j;
  s->init_pos[0] += 0.05 * j;
  s->init_pos[2] -= 0.03 * j;
  s->init_euler[0] += 0.002 * j;
  s->init_vel[1] += 0.01 * j;
  s->init_rates[2] += 0.001 * j;
  scale(s->open_loop_omega, QW_ROTOR_MAX, j, &k);
  scale(&s->max_tilt, 1, j, &k);
  scale(&s->max_pos_error, 1, j, &k);
  scale(&s->max_rate, 1, j, &k);
  s->ground_h += 0.01 * j;
}

static void same(const char* what, int j, int w, const void* a, const void* b, size_t n) {
  if (memcmp(a, b, n) != 0) fail_msg("width %d, vehicle %d: %s differs from its batch alone", w, j, what);
}

// vehicle j of bt against vehicle 0 of one, bit for bit
static void compare(const qw_batch* bt, int j, const qw_batch* one, int w) {
  qw_data a, b;
  qw_batch_result ra, rb;
  assert_int_equal(qw_batch_get(bt, j, &a), QW_OK);
  assert_int_equal(qw_batch_get(one, 0, &b), QW_OK);
  assert_int_equal(qw_batch_result_of(bt, j, &ra), QW_OK);
  assert_int_equal(qw_batch_result_of(one, 0, &rb), QW_OK);
  same("state", j, w, &a.body, &b.body, sizeof a.body);
  same("rotor speeds", j, w, a.omega, b.omega, sizeof a.omega);
  same("euler", j, w, a.euler, b.euler, sizeof a.euler);
  same("wind", j, w, a.wind.total, b.wind.total, sizeof a.wind.total);
  same("turbulence", j, w, &a.wind_state.turb.uvw, &b.wind_state.turb.uvw, sizeof a.wind_state.turb.uvw);
  assert_int_equal(ra.diverged, rb.diverged);
  assert_true(ra.steps == rb.steps);
  assert_true(ra.n_clamped == rb.n_clamped);
  same("statistics", j, w, &ra.stats, &rb.stats, sizeof ra.stats);
}

// a command at `level` for vehicle j's model m at time t
static void cmd_for(const qw_model* m, qw_cmd_level level, int j, double t, double* v) {
  const double mg = m->vehicle.mass * m->env.gravity, s = sin(2.0 * t + j);
  memset(v, 0, QW_CMD_MAX * sizeof *v);
  if (level == QW_CMD_ATTITUDE) v[0] = mg, v[1] = 0.02 * s, v[3] = 0.1;
  else v[0] = 0.3 * s, v[3] = 0.1;  // velocity
}

// the points of kv flown together for `seconds` at every width, each against itself alone;
// level < 0: the built-in controller, else commands at that level
static void check_points(const char* const* kv, double seconds, int level) {
  qw_model* pts = calloc(NV, sizeof *pts);
  assert_non_null(pts);
  const qw_model* ms[NV];
  for (int j = 0; j < NV; j++) {
    pts[j] = base_with(kv);
    perturb(&pts[j], j == 5 ? 2 : j);
    compile(&pts[j]);
    ms[j] = j == 5 ? &pts[2] : &pts[j];
  }
  for (int j = 1; j < NV; j++) assert_true(qw_batch_compatible(ms[0], ms[j]));
  const uint64_t steps = (uint64_t)llround(seconds / pts[0].scenario.dt);
  uint64_t seeds[NV];
  for (int j = 0; j < NV; j++) seeds[j] = 77u + 13u * (uint64_t)j;
  int have = qw_batch_widths();
  for (int w = 0; w < 4; w++) {
    if (!(have & (1 << widths[w]))) continue;
    char err[256];
    qw_batch* bt = qw_batch_new_each(ms, NV, widths[w], err, sizeof err);
    if (!bt) fail_msg("qw_batch_new_each: %s", err);
    qw_batch* one[NV];
    for (int j = 0; j < NV; j++) {
      one[j] = qw_batch_new(ms[j], 1, widths[w], err, sizeof err);
      if (!one[j]) fail_msg("qw_batch_new: %s", err);
      qw_batch_reset(one[j], &seeds[j]);
      assert_true(qw_batch_model_of(bt, j) != NULL);
      assert_memory_equal(&qw_batch_model_of(bt, j)->vehicle, &ms[j]->vehicle, sizeof ms[j]->vehicle);
    }
    qw_batch_reset(bt, seeds);
    double cmd[NV][QW_CMD_MAX];
    for (uint64_t i = 0; i < steps; i++) {
      if (level < 0) {
        qw_batch_step(bt);
        for (int j = 0; j < NV; j++) qw_batch_step(one[j]);
      } else {
        for (int j = 0; j < NV; j++) {
          cmd_for(ms[j], (qw_cmd_level)level, j, qw_batch_time(bt), cmd[j]);
          qw_batch_step_cmd(one[j], (qw_cmd_level)level, cmd[j], QW_CMD_MAX);
        }
        qw_batch_step_cmd(bt, (qw_cmd_level)level, &cmd[0][0], QW_CMD_MAX);
      }
    }
    for (int j = 0; j < NV; j++) {
      compare(bt, j, one[j], widths[w]);
      qw_batch_free(one[j]);
    }
    // the points did fly apart: vehicles 2 and 5 (one model, two seeds) and 0 and 1
    qw_data a, b;
    qw_batch_get(bt, 0, &a);
    qw_batch_get(bt, 1, &b);
    assert_true(memcmp(&a.body, &b.body, sizeof a.body) != 0);
    qw_batch_free(bt);
  }
  free(pts);
}

static void test_points_paper(void** state) {
  (void)state;
  check_points(NULL, 20.0, -1);
}

// the kernel's other paths with every value per vehicle
static void test_points_paths(void** state) {
  (void)state;
  static const char* const cases[][8] = {
      {"scenario.kind=track", "scenario.ref_amp=1,1,-1", "wind.shear.profile=power", "wind.shear.alpha=0.2",
       "wind.shear.v_vertical=0.5", NULL},
      {"wind.turbulence.params=mil", "wind.turbulence.model=von-karman", NULL},
      {"scenario.integrator=rk4-richardson", "wind.turbulence.axes=mean-wind", "wind.shear.azimuth=30",
       "wind.turbulence.speed=fixed", "wind.turbulence.v_fixed=3", NULL},
      {"vehicle.layout=hex", "vehicle.motor_tau=0", "aero.drag_moment=signed", NULL},
      {"controller.frequency=250", "controller.delay=3", "controller.tilt_unit=accel", NULL},
      {"controller.type=se3", NULL},
      {"controller.type=se3", "scenario.kind=track", "scenario.ref_amp=1,1,-1", "controller.on_limit=stop", NULL},
      {"controller.type=se3", "sensors.enabled=1", NULL},
      {"controller.type=indi", NULL},
      {"wind.turbulence.params=mil", "wind.turbulence.severity=custom", "wind.turbulence.w20=8",
       "wind.turbulence.model=dryden-mil-f-8785c", "wind.turbulence.rates=1", NULL},
      {"wind.gust2.enabled=1", "wind.gust2.t_start=3", "wind.gust2.form=distance", "wind.gust2.d_m=20",
       "wind.gust2.v_peak=4", "wind.gust2.decay=30", "wind.gust3.enabled=1", NULL},
      {"scenario.kind=open-loop", "scenario.max_pos_error=1e9", "scenario.open_loop_omega=800,800,800,800", NULL},
      // strong turbulence, tight bounds: vehicles diverge, each at its own step
      {"wind.turbulence.sigma=6,6,6", "scenario.max_pos_error=0.4", NULL},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) check_points(cases[k], 8.0, -1);
}

static void test_points_commands(void** state) {
  (void)state;
  const char* kv[] = {"controller.frequency=500", NULL};
  check_points(kv, 6.0, QW_CMD_ATTITUDE);
  check_points(kv, 6.0, QW_CMD_VELOCITY);
}

// what the vehicles share may not differ: such models are refused, and the refusal says who
static void test_points_refused(void** state) {
  (void)state;
  static const char* const apart[][3] = {
      {"aero.case=drag", NULL},        {"controller.type=se3", NULL},  {"scenario.dt=0.002", NULL},
      {"scenario.kind=track", "scenario.ref_amp=1,0,0", NULL},         {"vehicle.layout=hex", NULL},
      {"wind.gust.t_start=9", NULL},   {"vehicle.motor_tau=0.03", NULL},  {"controller.delay=2", NULL},
      {"wind.turbulence.model=von-karman", NULL},                      {"scenario.duration=30", NULL},
      {"wind.shear.profile=power", NULL}, {"sensors.enabled=1", NULL},
  };
  qw_model a = base_with(NULL);
  compile(&a);
  for (size_t k = 0; k < sizeof apart / sizeof apart[0]; k++) {
    qw_model b = base_with(apart[k]);
    compile(&b);
    if (qw_batch_compatible(&a, &b)) fail_msg("%s: taken as compatible", apart[k][0]);
    const qw_model* ms[3] = {&a, &a, &b};
    char err[256] = "";
    assert_null(qw_batch_new_each(ms, 3, 0, err, sizeof err));
    assert_non_null(strstr(err, "vehicle 2"));
    // the key named is one the case set (aero.case: the flags it spans)
    const char* key = qw_batch_difference(&a, &b);
    assert_non_null(key);
    int ours = 0;
    for (int i = 0; apart[k][i]; i++) {
      const size_t len = strcspn(apart[k][i], "=");
      ours |= strlen(key) == len && strncmp(key, apart[k][i], len) == 0;
    }
    if (!strncmp(apart[k][0], "aero.case", 9)) ours |= !strcmp(key, "aero.flapping");
    if (!ours) fail_msg("%s: the difference named is %s", apart[k][0], key);
    assert_non_null(strstr(err, key));
  }
  assert_null(qw_batch_difference(&a, &a));
  // a point that moves only values of its own is taken
  qw_model c = base_with(NULL);
  perturb(&c, 3);
  compile(&c);
  assert_true(qw_batch_compatible(&a, &c));
  // a model compiled with a gust that is then switched off and compiled again is a model
  // without it (what compiling leaves past the gusts in use does not count)
  qw_model g = base_with(NULL);
  char e2[256];
  assert_int_equal(qw_param_apply(&g, "wind.gust2.enabled=1", e2, sizeof e2), 0);
  compile(&g);
  assert_int_equal(qw_param_apply(&g, "wind.gust2.enabled=0", e2, sizeof e2), 0);
  compile(&g);
  assert_true(qw_batch_compatible(&a, &g));
  assert_true(qw_batch_key(&a) == qw_batch_key(&g));
  qw_model raw = qw_model_default();
  assert_false(qw_batch_compatible(&a, &raw));
  const qw_model* ms[2] = {&a, &raw};
  char err[256];
  assert_null(qw_batch_new_each(ms, 2, 0, err, sizeof err));
  assert_non_null(strstr(err, "vehicle 1"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_points_paper),
      cmocka_unit_test(test_points_paths),
      cmocka_unit_test(test_points_commands),
      cmocka_unit_test(test_points_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
