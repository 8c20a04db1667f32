// The control interface (src/control.c, src/sim.c): the built-in cascade flown through it
// is bit-identical to qw_step; commands change only at controller instants; a delay of k
// steps shifts the rotor command by exactly k steps; bad commands stop the run or are
// clamped and counted; each command level is closed by the built-in loops; one const model
// flies many runs at once (the threads run under ThreadSanitizer in scripts/hardening.sh).
#include <pthread.h>

#include "test_util.h"

// the paper's study wind, cut to 15 s (turbulence, shear and gust from t = 10 s)
static const char* const STUDY[] = {"scenario.duration=15", "scenario.stats_t0=0", NULL};
static const char* const STILL[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                                    "wind.turbulence.enabled=false", "aero.case=none",
                                    "scenario.duration=5", "scenario.stats_t0=0", NULL};

static long steps_of(const qw_model* m) { return lround(m->scenario.duration / m->scenario.dt); }

// ---------------------------------------------------------------- controllers under test

static int own_builtin(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)u;
  return qw_control_builtin(m, d, c);
}

// the built-in command lowered to `*(int*)u` by the caller, then handed to step2
static int own_lowered(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  qw_command b;
  qw_control_builtin(m, d, &b);
  return qw_control_lower(m, d, &b, (qw_cmd_level) * (int*)u, c);
}

// ---------------------------------------------------------------- bit-identical

typedef int (*stepper)(const qw_model*, qw_data*, void*);

static int step_split(const qw_model* m, qw_data* d, void* u) {
  (void)u;
  int r = qw_step1(m, d);
  if (r) return r;
  if (!d->ctrl_due) return qw_step2(m, d, NULL);
  qw_command c;
  qw_control_builtin(m, d, &c);
  return qw_step2(m, d, &c);
}
static int step_builtin_cb(const qw_model* m, qw_data* d, void* u) {
  (void)u;
  return qw_step_with(m, d, own_builtin, NULL);
}
static int step_lowered_cb(const qw_model* m, qw_data* d, void* u) {
  return qw_step_with(m, d, own_lowered, u);
}

// fly m with each stepper; the body state, wind and rotor speeds agree bit for bit at every step
static void expect_identical(const qw_model* m, stepper s, void* u) {
  qw_data a, b;
  qw_reset(m, &a, 7);
  qw_reset(m, &b, 7);
  long n = steps_of(m);
  for (long i = 0; i < n; i++) {
    int ra = qw_step(m, &a), rb = s(m, &b, u);
    assert_int_equal(ra, rb);
    if (memcmp(&a.body, &b.body, sizeof a.body) || memcmp(a.omega, b.omega, sizeof a.omega) ||
        memcmp(&a.wind, &b.wind, sizeof a.wind)) {
      print_error("runs part at step %ld: x %.17g vs %.17g\n", i, a.body.pos[0], b.body.pos[0]);
      fail();
    }
    if (ra) break;
  }
  assert_int_equal(a.step, n);  // the run flew to its end
}

static void test_builtin_through_interface(void** st) {
  (void)st;
  const char* const* cases[] = {STUDY, NULL};
  for (int k = 0; cases[k]; k++) {
    qw_model m = qwt_model(cases[k]);
    expect_identical(&m, step_split, NULL);
    expect_identical(&m, step_builtin_cb, NULL);
    for (int to = QW_CMD_ROTOR; to <= QW_CMD_POSITION; to++) expect_identical(&m, step_lowered_cb, &to);
  }
  // tracking, a hexacopter, a controller at 250 Hz with 2 steps of delay
  const char* const more[][6] = {
      {"scenario.kind=track", "scenario.ref_amp=2,2,0", "scenario.duration=15", "scenario.stats_t0=0", NULL},
      {"vehicle.layout=hex", "scenario.duration=15", "scenario.stats_t0=0", NULL},
      {"controller.frequency=250", "controller.delay=2", "scenario.duration=15", "scenario.stats_t0=0", NULL},
  };
  for (size_t k = 0; k < sizeof more / sizeof more[0]; k++) {
    qw_model m = qwt_model(more[k]);
    expect_identical(&m, step_builtin_cb, NULL);
    int to = QW_CMD_WRENCH;
    expect_identical(&m, step_lowered_cb, &to);
  }
}

// ---------------------------------------------------------------- frequency and delay

typedef struct counter {
  long calls;
  long last_step;
  long gap_bad;  // calls not `every` steps after the previous one
  long every;
} counter;

static int own_counting(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  counter* k = u;
  if (k->calls && (long)d->step - k->last_step != k->every) k->gap_bad++;
  k->calls++;
  k->last_step = (long)d->step;
  return qw_control_builtin(m, d, c);
}

static void test_frequency_instants(void** st) {
  (void)st;
  const int freqs[] = {1000, 500, 250, 100};
  for (int f = 0; f < 4; f++) {
    char set[64];
    snprintf(set, sizeof set, "controller.frequency=%d", freqs[f]);
    const char* sets[] = {set, "scenario.duration=15", "scenario.stats_t0=0", NULL};
    qw_model m = qwt_model(sets);
    long every = 1000 / freqs[f];
    assert_int_equal(m.derived.ctrl_every, every);
    assert_near(m.derived.ctrl_dt, (double)every * m.scenario.dt, 0.0);
    qw_data d;
    qw_reset(&m, &d, 3);
    counter k = {0, 0, 0, every};
    double prev[QW_ROTOR_MAX];
    memcpy(prev, d.omega_cmd, sizeof prev);
    long changes_off_instant = 0, n = steps_of(&m);
    for (long i = 0; i < n; i++) {
      assert_int_equal(qw_step_with(&m, &d, own_counting, &k), QW_OK);
      if (i % every != 0 && memcmp(prev, d.omega_cmd, sizeof prev)) changes_off_instant++;
      memcpy(prev, d.omega_cmd, sizeof prev);
    }
    assert_int_equal(k.calls, (n + every - 1) / every);
    assert_int_equal(k.gap_bad, 0);
    assert_int_equal(changes_off_instant, 0);
    // and the paper's hover still holds at that rate
    assert_lt(fabs(d.body.pos[2] + 5.0), 0.5);
  }
  // a rate that does not divide the step rate is refused by name
  qw_model m = qw_model_default();
  char key[64], err[256];
  assert_int_equal(qw_param_apply(&m, "controller.frequency=300", err, sizeof err), 0);
  assert_int_equal(qw_model_compile(&m, key, sizeof key, err, sizeof err), -1);
  assert_string_equal(key, "controller.frequency");
}

// open loop with a rotor step at step 200 from a schedule that ignores the state: the
// commanded speeds of a run with delay k are those of the undelayed run k steps earlier
typedef struct schedule {
  double w0, w1;
} schedule;

static int own_schedule(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  const schedule* s = u;
  c->level = QW_CMD_ROTOR;
  for (int i = 0; i < m->derived.n_rotor; i++) c->v[i] = d->step >= 200 ? s->w1 : s->w0;
  return 0;
}

static void test_delay_shifts_by_k(void** st) {
  (void)st;
  const int delays[] = {1, 3, 32};
  for (int j = 0; j < 3; j++) {
    char set[64];
    snprintf(set, sizeof set, "controller.delay=%d", delays[j]);
    const char* s0[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", "scenario.duration=1", "scenario.stats_t0=0", NULL};
    const char* s1[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", "scenario.duration=1", "scenario.stats_t0=0", set, NULL};
    qw_model m0 = qwt_model(s0), m1 = qwt_model(s1);
    schedule sc = {m0.derived.omega_hover[0], m0.derived.omega_hover[0] * 1.05};
    qw_data a, b;
    qw_reset(&m0, &a, 1);
    qw_reset(&m1, &b, 1);
    int k = delays[j];
    double wa[1000], wb[1000], va[1000], vb[1000];
    for (int i = 0; i < 1000; i++) {
      assert_int_equal(qw_step_with(&m0, &a, own_schedule, &sc), QW_OK);
      assert_int_equal(qw_step_with(&m1, &b, own_schedule, &sc), QW_OK);
      wa[i] = a.omega_cmd[0];
      wb[i] = b.omega_cmd[0];
      va[i] = a.body.vel[2];
      vb[i] = b.body.vel[2];
    }
    for (int i = 0; i < 1000; i++) {
      assert_true(wb[i] == (i >= k ? wa[i - k] : sc.w0));  // exact
    }
    // the climb starts k steps later; before the step input both hover alike (hover
    // speeds, still air), so the response is the same curve shifted by k steps
    for (int i = 200; i < 1000; i++) assert_near(vb[i] - vb[199], va[i - k] - va[199], 1e-12);
    assert_lt(va[999] - va[199], -0.1);  // and there is a response: a climb (NED: v_z < 0)
  }
}

// ---------------------------------------------------------------- bad commands

typedef struct badcmd {
  long at;
  qw_cmd_level level;
  int index;
  double value;
} badcmd;

static int own_bad(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  const badcmd* b = u;
  qw_control_builtin(m, d, c);
  qw_control_lower(m, d, c, b->level, c);
  if ((long)d->step == b->at) c->v[b->index] = b->value;
  return 0;
}

static void test_nonfinite_stops(void** st) {
  (void)st;
  qw_model m = qwt_model(STUDY);
  const double vals[] = {NAN, INFINITY, -INFINITY};
  for (int lv = QW_CMD_ROTOR; lv <= QW_CMD_POSITION; lv++)
    for (int k = 0; k < 3; k++) {
      badcmd b = {50, (qw_cmd_level)lv, lv == QW_CMD_ROTOR ? 3 : 2, vals[k]};
      qw_data d;
      qw_reset(&m, &d, 1);
      int rc = QW_OK;
      long i = 0;
      for (; i < 100 && rc == QW_OK; i++) rc = qw_step_with(&m, &d, own_bad, &b);
      assert_int_equal(rc, QW_DIV_COMMAND);
      assert_int_equal(i, 51);            // the 51st call (step 50) stopped
      assert_int_equal(d.step, 50);       // and that step was not flown
      assert_int_equal(d.fault_step, 50);
      assert_int_equal(d.fault_index, b.index);
      assert_true(isnan(vals[k]) ? isnan(d.fault_value) : d.fault_value == vals[k]);
      assert_int_equal(qw_step(&m, &d), QW_DIV_COMMAND);  // ended for good
      assert_true(isfinite(d.body.pos[0]));
    }
}

static int own_refuses(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)m;
  (void)c;
  (void)u;
  return d->step == 10 ? -1 : qw_control_builtin(m, d, c);
}

static int own_bad_level(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)u;
  qw_control_builtin(m, d, c);
  c->level = (qw_cmd_level)QW_CMD_LEVELS;
  return 0;
}

static void test_refusals(void** st) {
  (void)st;
  qw_model m = qwt_model(STILL);
  qw_data d;
  qw_reset(&m, &d, 1);
  int rc = QW_OK;
  while (rc == QW_OK) rc = qw_step_with(&m, &d, own_refuses, NULL);
  assert_int_equal(rc, QW_DIV_COMMAND);
  assert_int_equal(d.step, 10);
  assert_int_equal(d.fault_index, -1);
  qw_reset(&m, &d, 1);
  assert_int_equal(qw_step_with(&m, &d, own_bad_level, NULL), QW_DIV_COMMAND);
  assert_int_equal(d.step, 0);
  // qw_control_lower refuses levels out of range and lowering upward
  qw_command c = {QW_CMD_WRENCH, {0}}, out;
  assert_int_equal(qw_control_lower(&m, &d, &c, QW_CMD_ATTITUDE, &out), -1);
  assert_int_equal(qw_control_lower(&m, &d, &c, (qw_cmd_level)-1, &out), -1);
  c.level = (qw_cmd_level)99;
  assert_int_equal(qw_control_lower(&m, &d, &c, QW_CMD_ROTOR, &out), -1);
  assert_string_equal(qw_cmd_level_name(QW_CMD_ATTITUDE), "attitude");
  assert_string_equal(qw_cmd_level_name((qw_cmd_level)42), "unknown");
  assert_string_equal(qw_divergence_name(QW_DIV_COMMAND),
                      "command not finite, past a limit (controller.on_limit stop) or refused");
}

// a value past the vehicle's limit: clamped and counted, or (on_limit stop) the run ends
static void test_limits(void** st) {
  (void)st;
  qw_model m = qwt_model(STILL);
  double wmax = m.vehicle.omega_max;
  badcmd b = {20, QW_CMD_ROTOR, 1, 2.0 * wmax};
  qw_data d;
  qw_reset(&m, &d, 1);
  for (int i = 0; i < 21; i++) assert_int_equal(qw_step_with(&m, &d, own_bad, &b), QW_OK);
  assert_int_equal(d.n_clamped, 1);
  assert_true(d.omega_cmd[1] == wmax);
  assert_true(d.cmd.v[1] == wmax);  // the command as flown
  // thrust above what the rotors give, at the wrench level; a negative thrust
  badcmd t = {5, QW_CMD_WRENCH, 0, 10.0 * m.derived.par.thrust_max};
  qw_reset(&m, &d, 1);
  for (int i = 0; i < 6; i++) assert_int_equal(qw_step_with(&m, &d, own_bad, &t), QW_OK);
  assert_int_equal(d.n_clamped, 1);
  assert_true(d.u[0] == m.derived.par.thrust_max);
  t.value = -1.0;
  qw_reset(&m, &d, 1);
  for (int i = 0; i < 6; i++) assert_int_equal(qw_step_with(&m, &d, own_bad, &t), QW_OK);
  assert_true(d.u[0] == 0.0);
  // stop instead
  m.controller.on_limit = QW_LIMIT_STOP;
  qw_reset(&m, &d, 1);
  int rc = QW_OK;
  while (rc == QW_OK) rc = qw_step_with(&m, &d, own_bad, &b);
  assert_int_equal(rc, QW_DIV_COMMAND);
  assert_int_equal(d.fault_step, 20);
  assert_int_equal(d.fault_index, 1);
  assert_true(d.fault_value == 2.0 * wmax);
  assert_int_equal(d.n_clamped, 0);
}

// ---------------------------------------------------------------- the levels

typedef struct fixed {
  qw_command c;
} fixed;

static int own_fixed(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)m;
  (void)d;
  *c = ((const fixed*)u)->c;
  return 0;
}

static void fly(const qw_model* m, qw_data* d, const qw_command* c, long n) {
  fixed f = {*c};
  qw_reset(m, d, 1);
  for (long i = 0; i < n; i++) assert_int_equal(qw_step_with(m, d, own_fixed, &f), QW_OK);
}

static void test_levels_closed(void** st) {
  (void)st;
  qw_model m = qwt_model(STILL);
  const double mg = m.vehicle.mass * m.env.gravity;
  qw_data d;
  // wrench: the weight and no moments from a level hover hold it (to rounding)
  qw_command w = {QW_CMD_WRENCH, {mg, 0, 0, 0}};
  fly(&m, &d, &w, 2000);
  assert_near(d.body.pos[2], -5.0, 1e-9);
  assert_near(d.euler[0], 0.0, 1e-12);
  // attitude: 5 deg of roll held by the attitude and rate loops
  qw_command a = {QW_CMD_ATTITUDE, {mg, 5.0 * QWT_DEG, 0.0, 0.0}};
  fly(&m, &d, &a, 3000);
  assert_near(d.euler[0], 5.0 * QWT_DEG, 0.05 * QWT_DEG);
  assert_near(d.euler[1], 0.0, 1e-3 * QWT_DEG);
  assert_gt(d.body.vel[1], 0.5);  // rolled right: the vehicle drifts east
  // rates: a constant yaw rate of 30 deg/s
  qw_command r = {QW_CMD_RATES, {mg, 0.0, 0.0, 30.0 * QWT_DEG}};
  fly(&m, &d, &r, 3000);
  assert_near(d.body.rate[2], 30.0 * QWT_DEG, 0.5 * QWT_DEG);
  // velocity: 1 m/s north, held height
  qw_command v = {QW_CMD_VELOCITY, {1.0, 0.0, 0.0, 0.0}};
  fly(&m, &d, &v, 5000);
  assert_near(d.body.vel[0], 1.0, 0.02);
  assert_near(d.body.vel[1], 0.0, 1e-6);
  assert_near(d.body.pos[2], -5.0, 0.05);
  // position: 1 m east, 2 m up, facing east
  qw_command p = {QW_CMD_POSITION, {0.0, 1.0, -7.0, 90.0 * QWT_DEG, 0, 0, 0}};
  fly(&m, &d, &p, 10000);
  assert_near(d.body.pos[1], 1.0, 0.05);
  assert_near(d.body.pos[2], -7.0, 0.05);
  assert_near(d.euler[2], 90.0 * QWT_DEG, 0.5 * QWT_DEG);
  // rotor: the hover speeds, as open loop
  qw_command o = {QW_CMD_ROTOR, {0}};
  for (int i = 0; i < 4; i++) o.v[i] = m.derived.omega_hover[i];
  fly(&m, &d, &o, 1000);
  assert_near(d.body.pos[2], -5.0, 1e-9);
  double u[4];
  qw_rotor_wrench(&m, o.v, u);
  assert_near(d.u[0], u[0], 0.0);  // the wrench recorded for a rotor-level command
}

// the divergence checks hold whatever flies: a controller that rolls the vehicle over
static void test_divergence_checks_stay(void** st) {
  (void)st;
  qw_model m = qwt_model(STILL);
  const double mg = m.vehicle.mass * m.env.gravity;
  qw_command w = {QW_CMD_WRENCH, {mg, 0.5 * m.derived.par.torque_max[0], 0, 0}};
  fixed f = {w};
  qw_data d;
  qw_reset(&m, &d, 1);
  int rc = QW_OK;
  for (long i = 0; i < 5000 && rc == QW_OK; i++) rc = qw_step_with(&m, &d, own_fixed, &f);
  assert_true(rc == QW_DIV_TILT || rc == QW_DIV_RATE);
}

// ---------------------------------------------------------------- threads

typedef struct job {
  const qw_model* m;
  uint64_t seed;
  qw_body end;
} job;

static int own_attitude_pd(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)u;
  // a user PD on attitude at the wrench level, from the sensed state
  const double* e = d->sensed.euler;
  const double* w = d->sensed.rate;
  c->level = QW_CMD_WRENCH;
  c->v[0] = m->vehicle.mass * m->env.gravity;
  for (int i = 0; i < 3; i++) c->v[i + 1] = m->vehicle.inertia[i] * (-40.0 * e[i] - 12.0 * w[i]);
  return 0;
}

static void* run_job(void* p) {
  job* j = p;
  qw_data d;
  qw_reset(j->m, &d, j->seed);
  long n = steps_of(j->m);
  for (long i = 0; i < n; i++)
    if (qw_step_with(j->m, &d, own_attitude_pd, NULL)) break;
  j->end = d.body;
  return NULL;
}

static void test_threads_one_const_model(void** st) {
  (void)st;
  const char* sets[] = {"scenario.duration=2", "scenario.stats_t0=0", "controller.frequency=500", "controller.delay=1", NULL};
  const qw_model m = qwt_model(sets);
  enum { N = 4 };
  job serial[N], par[N];
  pthread_t t[N];
  for (int i = 0; i < N; i++) {
    memset(&serial[i], 0, sizeof serial[i]);
    serial[i].m = &m;
    serial[i].seed = (uint64_t)i + 1;
    run_job(&serial[i]);
    par[i] = serial[i];
  }
  for (int i = 0; i < N; i++) assert_int_equal(pthread_create(&t[i], NULL, run_job, &par[i]), 0);
  for (int i = 0; i < N; i++) pthread_join(t[i], NULL);
  for (int i = 0; i < N; i++) assert_memory_equal(&serial[i].end, &par[i].end, sizeof(qw_body));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_builtin_through_interface),
      cmocka_unit_test(test_frequency_instants),
      cmocka_unit_test(test_delay_shifts_by_k),
      cmocka_unit_test(test_nonfinite_stops),
      cmocka_unit_test(test_refusals),
      cmocka_unit_test(test_limits),
      cmocka_unit_test(test_levels_closed),
      cmocka_unit_test(test_divergence_checks_stay),
      cmocka_unit_test(test_threads_one_const_model),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
