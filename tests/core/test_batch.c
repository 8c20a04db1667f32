// The batched step (include/quadwind/batch.h) against qw_step: every vehicle of a batch
// flies as the same seed flown alone. Width 1 bit for bit; widths 2, 4 and 8 (each run where
// the processor has it) to 1e-9 relative in position and attitude, and bit for bit each other. Divergence alone,
// commands at every level, faults, reset; the SE(3) and INDI controllers and the sensors.
#include "test_util.h"

#include <stdlib.h>

#include "quadwind/batch.h"

#define NV 5  // vehicles: not a multiple of 4 or 8, so the padding lanes are flown too

static const int widths[4] = {1, 2, 4, 8};

static qw_model model_with(const char* const* kv) {
  qw_model m = qw_model_default();
  char err[256], key[64];
  for (int i = 0; kv && kv[i]; i++)
    if (qw_param_apply(&m, kv[i], err, sizeof err)) fail_msg("%s: %s", kv[i], err);
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) fail_msg("%s: %s", key, err);
  return m;
}

// a campaign's flight (campaign/stats.c): qw_step then qw_stats_add until done or diverged
typedef struct single {
  qw_data d;
  qw_stats s;
  int rc;
} single;

static void fly_single(const qw_model* m, uint64_t seed, uint64_t steps, single* o) {
  qw_reset(m, &o->d, seed);
  qw_stats_init(&o->s);
  o->rc = QW_OK;
  for (uint64_t i = 0; i < steps; i++) {
    o->rc = qw_step(m, &o->d);
    if (o->rc) break;
    qw_stats_add(m, &o->d, &o->s);
  }
}

static uint64_t seed_of(int j) { return 1000u + 7u * (uint64_t)j; }

// |a - b| within rel of the scale (an absolute floor for values near zero)
static void near_rel(const char* what, int j, double a, double b, double rel, double floor) {
  double tol = rel * fmax(fabs(b), floor);
  if (a == b) return;  // equal infinities too
  if (!(fabs(a - b) <= tol)) fail_msg("vehicle %d %s: batch %.17g, alone %.17g, diff %.3g > %.3g", j, what, a, b, fabs(a - b), tol);
}

static void same_bits(const char* what, int j, double a, double b) {
  if (memcmp(&a, &b, sizeof a) != 0) fail_msg("vehicle %d %s: batch %.17g, alone %.17g (not bit-identical)", j, what, a, b);
}

// compare vehicle j of the batch with its flight alone; exact at width 1
static void compare(const qw_batch* bt, int j, const single* o, int exact) {
  qw_data d;
  qw_batch_result r;
  assert_int_equal(qw_batch_get(bt, j, &d), QW_OK);
  assert_int_equal(qw_batch_result_of(bt, j, &r), QW_OK);
  assert_int_equal(r.diverged, o->rc);
  assert_true(r.steps == o->d.step);
  const double* x = (const double*)&d.body;
  const double* y = (const double*)&o->d.body;
  for (int i = 0; i < 13; i++) {
    if (exact) same_bits("state", j, x[i], y[i]);
    else if (i < 3) near_rel("position", j, x[i], y[i], 1e-9, 1.0);
    else if (i >= 6 && i < 10) near_rel("attitude", j, x[i], y[i], 1e-9, 1.0);
    else near_rel("velocity/rate", j, x[i], y[i], 1e-7, 1.0);
  }
  for (int i = 0; i < 3; i++) {
    if (exact) {
      same_bits("euler", j, d.euler[i], o->d.euler[i]);
      same_bits("wind total", j, d.wind.total[i], o->d.wind.total[i]);
      same_bits("airspeed", j, d.airspeed[i], o->d.airspeed[i]);
    }
  }
  const qw_stat* a[7] = {&r.stats.pos_err[0], &r.stats.pos_err[1], &r.stats.pos_err[2],
                         &r.stats.euler[0],   &r.stats.euler[1],   &r.stats.euler[2],
                         &r.stats.err_norm};
  const qw_stat* b[7] = {&o->s.pos_err[0], &o->s.pos_err[1], &o->s.pos_err[2], &o->s.euler[0],
                         &o->s.euler[1],   &o->s.euler[2],   &o->s.err_norm};
  for (int k = 0; k < 7; k++) {
    assert_true(a[k]->n == b[k]->n);
    if (exact) {
      same_bits("stat mean", j, a[k]->mean, b[k]->mean);
      same_bits("stat m2", j, a[k]->m2, b[k]->m2);
      same_bits("stat min", j, a[k]->min, b[k]->min);
      same_bits("stat max", j, a[k]->max, b[k]->max);
    } else {
      near_rel("stat mean", j, a[k]->mean, b[k]->mean, 1e-6, 1e-3);
      near_rel("stat max", j, a[k]->max, b[k]->max, 1e-6, 1e-3);
    }
  }
}

// fly m for `seconds` at every width the processor has; each vehicle against its flight alone
static void check_model(const qw_model* m, double seconds) {
  uint64_t steps = (uint64_t)llround(seconds / m->scenario.dt);
  single* o = calloc(NV, sizeof *o);
  assert_non_null(o);
  for (int j = 0; j < NV; j++) fly_single(m, seed_of(j), steps, &o[j]);
  uint64_t seeds[NV];
  for (int j = 0; j < NV; j++) seeds[j] = seed_of(j);
  int have = qw_batch_widths();
  qw_body vec[NV];
  int have_vec = 0, vec_w = 0;
  for (int w = 0; w < 4; w++) {
    if (!(have & (1 << widths[w]))) {
      print_message("lane width %d: not on this processor, not tested here\n", widths[w]);
      continue;
    }
    char err[256];
    qw_batch* bt = qw_batch_new(m, NV, widths[w], err, sizeof err);
    if (!bt) fail_msg("qw_batch_new: %s", err);
    assert_int_equal(qw_batch_width(bt), widths[w]);
    qw_batch_reset(bt, seeds);
    for (uint64_t i = 0; i < steps; i++)
      if (qw_batch_step(bt) == 0) break;
    for (int j = 0; j < NV; j++) compare(bt, j, &o[j], widths[w] == 1);
    // the vector widths share their arithmetic: the same bits at 2, 4 and 8
    for (int j = 0; j < NV && widths[w] > 1; j++) {
      qw_data d;
      qw_batch_get(bt, j, &d);
      if (!have_vec) vec[j] = d.body;
      else if (memcmp(&vec[j], &d.body, sizeof d.body) != 0)
        fail_msg("vehicle %d: width %d's state is not the bits of width %d's", j, widths[w], vec_w);
    }
    if (widths[w] > 1 && !have_vec) have_vec = 1, vec_w = widths[w];
    qw_batch_free(bt);
  }
  free(o);
}

// the paper's hover, 60 s, every aero case and every turbulence model
static void test_paper_hover_cases(void** state) {
  (void)state;
  static const char* const aero[] = {"aero.case=none", "aero.case=flapping", "aero.case=drag", "aero.case=both"};
  static const char* const turb[] = {"wind.turbulence.model=dryden-paper",
                                     "wind.turbulence.model=dryden-mil-f-8785c",
                                     "wind.turbulence.model=dryden-mil-hdbk-1797",
                                     "wind.turbulence.model=von-karman"};
  for (int a = 0; a < 4; a++)
    for (int t = 0; t < 4; t++) {
      const char* kv[] = {aero[a], turb[t], NULL};
      qw_model m = model_with(kv);
      check_model(&m, 60.0);
    }
}

// the other paths of the step: tracking, schedules of gusts in time and distance, the power
// law, MIL parameters from the height, the other integrators, six rotors, no motor lag, a
// slower controller with a delay, the open loop
static void test_other_paths(void** state) {
  (void)state;
  static const char* const cases[][8] = {
      {"scenario.kind=track", "scenario.ref_amp=1,1,-1", NULL},
      {"wind.gust2.enabled=1", "wind.gust2.t_start=3", "wind.gust2.form=distance", "wind.gust2.d_m=20",
       "wind.gust2.v_peak=4", "wind.gust2.decay=30", "wind.gust3.enabled=1", NULL},
      {"wind.shear.profile=power", "wind.shear.alpha=0.2", "wind.shear.v_vertical=0.5", NULL},
      {"wind.turbulence.params=mil", "wind.turbulence.severity=moderate", NULL},
      {"wind.turbulence.params=mil", "wind.turbulence.model=von-karman", "wind.turbulence.rates=1", NULL},
      {"scenario.integrator=euler", NULL},
      {"scenario.integrator=rk4-richardson", "wind.turbulence.axes=mean-wind", "wind.shear.azimuth=30", NULL},
      {"vehicle.layout=hex", "vehicle.motor_tau=0", NULL},
      {"controller.frequency=250", "controller.delay=3", "controller.tilt_unit=accel", NULL},
      {"scenario.kind=open-loop", "scenario.max_pos_error=1e9", NULL},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    qw_model m = model_with(cases[k]);
    check_model(&m, 12.0);
  }
}

// the controllers and sensors the batch flies vehicle by vehicle through the scalar code
static void test_lane_controllers(void** state) {
  (void)state;
  static const char* const cases[][6] = {
      {"controller.type=se3", NULL},
      {"controller.type=se3", "scenario.kind=track", "scenario.ref_amp=1,1,-1", NULL},
      {"controller.type=indi", NULL},
      {"controller.type=indi", "controller.frequency=250", "controller.delay=2", NULL},
      {"sensors.enabled=1", NULL},
      {"sensors.enabled=1", "sensors.pos_rate=50", "controller.type=indi", NULL},
      {"sensors.enabled=1", "controller.type=se3", "wind.turbulence.params=mil", NULL},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    qw_model m = model_with(cases[k]);
    check_model(&m, 12.0);
  }
}

// strong turbulence and a tight bound: some vehicles diverge, alone, at their own step
static void test_divergence_alone(void** state) {
  (void)state;
  const char* kv[] = {"wind.turbulence.sigma=6,6,6", "scenario.max_pos_error=0.4", NULL};
  qw_model m = model_with(kv);
  uint64_t steps = 20000;
  enum { N = 12 };
  single o[N];
  uint64_t seeds[N];
  int diverged = 0, flying = 0;
  for (int j = 0; j < N; j++) {
    seeds[j] = seed_of(j);
    fly_single(&m, seeds[j], steps, &o[j]);
    if (o[j].rc) diverged++;
    else flying++;
  }
  assert_true(diverged > 0 && flying > 0);  // the case tests both
  int have = qw_batch_widths();
  for (int w = 0; w < 4; w++) {
    if (!(have & (1 << widths[w]))) continue;
    qw_batch* bt = qw_batch_new(&m, N, widths[w], NULL, 0);
    assert_non_null(bt);
    qw_batch_reset(bt, seeds);
    int left = N;
    for (uint64_t i = 0; i < steps && left > 0; i++) left = qw_batch_step(bt);
    assert_int_equal(left, flying);
    for (int j = 0; j < N; j++) compare(bt, j, &o[j], widths[w] == 1);
    qw_batch_free(bt);
  }
}

// a command at each level, the same for the batch and for qw_step2 alone; a NaN ends only
// its own vehicle's flight
static void cmd_for(const qw_model* m, qw_cmd_level level, int j, double t, double* v) {
  const double mg = m->vehicle.mass * m->env.gravity, s = sin(2.0 * t + j);
  memset(v, 0, QW_CMD_MAX * sizeof *v);
  switch (level) {
    case QW_CMD_ROTOR:
      for (int i = 0; i < m->derived.n_rotor; i++) v[i] = m->derived.omega_hover[i] * (1.0 + 0.002 * s * (i % 2 ? 1 : -1));
      break;
    case QW_CMD_WRENCH: v[0] = mg, v[1] = 1e-3 * s; break;
    case QW_CMD_RATES: v[0] = mg, v[1] = 0.05 * s; break;
    case QW_CMD_ATTITUDE: v[0] = mg, v[1] = 0.02 * s, v[3] = 0.1; break;
    case QW_CMD_VELOCITY: v[0] = 0.3 * s, v[3] = 0.1; break;
    default: v[0] = 0.5 * s, v[2] = -10.0, v[3] = 0.1; break;
  }
}

static void command_levels(const char* const* kv) {
  qw_model m = model_with(kv);
  enum { N = 6, STEPS = 3000 };
  uint64_t seeds[N];
  for (int j = 0; j < N; j++) seeds[j] = seed_of(j);
  int have = qw_batch_widths();
  for (int level = 0; level < QW_CMD_LEVELS; level++) {
    single o[N];
    for (int j = 0; j < N; j++) {
      qw_reset(&m, &o[j].d, seeds[j]);
      qw_stats_init(&o[j].s);
      o[j].rc = 0;
      for (int i = 0; i < STEPS; i++) {
        qw_command c = {(qw_cmd_level)level, {0}};
        cmd_for(&m, (qw_cmd_level)level, j, o[j].d.time, c.v);
        if (j == 2 && i == 1000) c.v[0] = NAN;  // vehicle 2's controller fails at step 1000
        o[j].rc = qw_step1(&m, &o[j].d);
        if (!o[j].rc) o[j].rc = qw_step2(&m, &o[j].d, &c);
        if (o[j].rc) break;
        qw_stats_add(&m, &o[j].d, &o[j].s);
      }
    }
    assert_int_equal(o[2].rc, QW_DIV_COMMAND);
    for (int w = 0; w < 4; w++) {
      if (!(have & (1 << widths[w]))) continue;
      qw_batch* bt = qw_batch_new(&m, N, widths[w], NULL, 0);
      assert_non_null(bt);
      qw_batch_reset(bt, seeds);
      double cmd[N][QW_CMD_MAX];
      for (int i = 0; i < STEPS; i++) {
        for (int j = 0; j < N; j++) cmd_for(&m, (qw_cmd_level)level, j, qw_batch_time(bt), cmd[j]);
        if (i == 1000) cmd[2][0] = NAN;
        qw_batch_step_cmd(bt, (qw_cmd_level)level, &cmd[0][0], QW_CMD_MAX);
      }
      for (int j = 0; j < N; j++) compare(bt, j, &o[j], widths[w] == 1);
      qw_batch_free(bt);
    }
  }
}

// the cascade in the kernel; INDI's rate loop and the sensors vehicle by vehicle
static void test_command_levels(void** state) {
  (void)state;
  const char* cascade[] = {"controller.frequency=500", NULL};
  const char* indi[] = {"controller.frequency=500", "controller.type=indi", NULL};
  const char* sensed[] = {"controller.frequency=500", "sensors.enabled=1", NULL};
  command_levels(cascade);
  command_levels(indi);
  command_levels(sensed);
}

// qw_batch_get gives a state qw_step flies on from: half a flight in the batch at width 1,
// the rest alone, bit for bit the whole flight alone (for each controller in the kernel: the
// cascade's PIDs, SE(3), INDI's filters; and the sensors' state)
static void test_get_flies_on(void** state) {
  (void)state;
  static const char* const cases[][6] = {
      {"controller.frequency=250", NULL},
      {"controller.type=se3", NULL},
      {"controller.type=indi", NULL},
      {"controller.type=indi", "controller.frequency=250", "controller.delay=2", NULL},
      {"sensors.enabled=1", "sensors.pos_rate=50", "controller.type=indi", NULL},
      {"controller.type=se3", "scenario.kind=track", "scenario.ref_amp=1,1,-1", "controller.frequency=250", NULL},
  };
  enum { N = 3, HALF = 11000 };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    qw_model m = model_with(cases[k]);
    uint64_t seeds[N] = {3, 4, 5};
    qw_batch* bt = qw_batch_new(&m, N, 1, NULL, 0);
    assert_non_null(bt);
    qw_batch_reset(bt, seeds);
    for (int i = 0; i < HALF; i++) qw_batch_step(bt);
    for (int j = 0; j < N; j++) {
      qw_data a, b;
      qw_reset(&m, &a, seeds[j]);
      assert_int_equal(qw_batch_get(bt, j, &b), QW_OK);
      for (int i = 0; i < 2 * HALF; i++) {
        if (i == HALF) {  // the last command, as qw_step keeps it
          assert_int_equal(a.cmd.level, b.cmd.level);
          if (memcmp(a.cmd.v, b.cmd.v, sizeof a.cmd.v) != 0)
            fail_msg("%s: vehicle %d's last command differs from qw_step's", cases[k][0], j);
        }
        assert_int_equal(qw_step(&m, &a), QW_OK);
        if (i >= HALF) assert_int_equal(qw_step(&m, &b), QW_OK);
      }
      if (memcmp(&a.body, &b.body, sizeof a.body) != 0)
        fail_msg("%s: vehicle %d flown on from qw_batch_get differs from its flight alone", cases[k][0], j);
    }
    qw_batch_free(bt);
  }
}

// a reset starts over: the same flights again; what the batch refuses, it says
static void test_reset_and_refusals(void** state) {
  (void)state;
  qw_model m = model_with(NULL);
  uint64_t seeds[3] = {1, 2, 3};
  qw_batch* bt = qw_batch_new(&m, 3, 0, NULL, 0);
  assert_non_null(bt);
  assert_int_equal(qw_batch_width(bt), qw_batch_width_for(3, 0));
  // the width chosen for a batch's size is never one that changes the arithmetic: a vector
  // width wherever the processor has one (4 and 8 give the same bits)
  int have = qw_batch_widths();
  for (int n = 1; n <= 70; n++) {
    int w = qw_batch_width_for(n, 0);
    assert_true(have & (1 << w));
    if (have & (1 << 4 | 1 << 8)) assert_int_not_equal(w, 1);
  }
  qw_data a, b2;
  qw_batch_reset(bt, seeds);
  for (int i = 0; i < 500; i++) qw_batch_step(bt);
  qw_batch_get(bt, 1, &a);
  qw_batch_reset(bt, seeds);
  assert_true(qw_batch_steps(bt) == 0);
  for (int i = 0; i < 500; i++) qw_batch_step(bt);
  qw_batch_get(bt, 1, &b2);
  assert_memory_equal(&a.body, &b2.body, sizeof a.body);
  assert_int_equal(qw_batch_get(bt, 3, &a), -1);
  assert_int_equal(qw_batch_step_cmd(bt, QW_CMD_WRENCH, &a.body.pos[0], 2), -1);  // stride too short
  assert_null(qw_batch_row(bt, QW_BF_POS, 3));
  assert_non_null(qw_batch_row(bt, QW_BF_ALIVE, 0));
  qw_batch_free(bt);

  char err[256];
  assert_null(qw_batch_new(&m, 0, 0, err, sizeof err));
  assert_null(qw_batch_new(&m, 4, 3, err, sizeof err));
  assert_non_null(strstr(err, "lane width 3"));
  qw_model raw = qw_model_default();
  assert_null(qw_batch_new(&raw, 4, 0, err, sizeof err));
}

// every value of every choice of the parameter table (the controller type, shear profile,
// integrator, turbulence model, drag-moment form, aero case, on_limit, tilt unit, gust form,
// layout, ... and every switch): the batch flies each exactly as qw_step, or the model is
// refused by qw_model_compile for both. The walk reads the table, so a value added to a
// choice is flown here without a line of this test. The wind from 0.3 s, 1.5 s flights.
static void test_every_choice_value(void** state) {
  (void)state;
  int n, flown = 0, refused = 0;
  const qw_param* tab = qw_params(&n);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &tab[i];
    if (p->type != QW_P_ENUM && p->type != QW_P_BOOL && p->type != QW_P_FLAGS) continue;
    for (int v = 0; p->names[v]; v++) {
      qw_model m = qw_model_default();
      char err[256], key[64], kv[160];
      const char* early[] = {"wind.shear.t_start=0.3", "wind.gust.t_start=0.3", "wind.gust.t_peak=0.4",
                             "wind.turbulence.t_start=0.3", "scenario.stats_t0=0.2", NULL};
      for (int e = 0; early[e]; e++) assert_int_equal(qw_param_apply(&m, early[e], err, sizeof err), 0);
      snprintf(kv, sizeof kv, "%s=%s", p->key, p->names[v]);
      assert_int_equal(qw_param_apply(&m, kv, err, sizeof err), 0);
      if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
        refused++;  // the value needs others (a custom layout its rotors, rates a MIL model)
        continue;
      }
      check_model(&m, 1.5);
      flown++;
    }
  }
  print_message("%d choice values flown in the batch as alone, %d refused by the compiler\n", flown,
                refused);
  assert_true(flown >= 90);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_paper_hover_cases),
      cmocka_unit_test(test_other_paths),
      cmocka_unit_test(test_lane_controllers),
      cmocka_unit_test(test_divergence_alone),
      cmocka_unit_test(test_command_levels),
      cmocka_unit_test(test_get_flies_on),
      cmocka_unit_test(test_reset_and_refusals),
      cmocka_unit_test(test_every_choice_value),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
