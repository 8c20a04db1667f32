// The fleet (include/quadwind/fleet.h): lists and streams of runs give every run the bits of
// its own flight whatever the threads, the blocks and the runs beside it (qw_step's alone,
// the batched step's at the vector widths); the fleet in memory steps, reads and resets its
// vehicles as each flies alone.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "quadwind/batch.h"
#include "quadwind/fleet.h"
#include "quadwind/quadwind.h"

// a compiled model of the paper's hover, 3 s, with sets[] applied
static qw_model model_of(const char* const* sets) {
  qw_model m = qw_model_default();
  char err[256], key[96], msg[256];
  const char* base[] = {"scenario.duration=3", "scenario.stats_t0=1", "wind.turbulence.t_start=0",
                        NULL};
  for (const char* const* s = base; *s; s++) assert_int_equal(qw_param_apply(&m, *s, err, sizeof err), 0);
  for (; sets && *sets; sets++)
    if (qw_param_apply(&m, *sets, err, sizeof err)) fail_msg("%s: %s", *sets, err);
  if (qw_model_compile(&m, key, sizeof key, msg, sizeof msg)) fail_msg("%s: %s", key, msg);
  return m;
}

// the run alone, as qwio_run flies it
static qw_fleet_result alone(const qw_model* m, uint64_t seed) {
  qw_fleet_result r;
  memset(&r, 0, sizeof r);
  qw_data d;
  qw_reset(m, &d, seed);
  qw_stats_init(&r.stats);
  const uint64_t n = (uint64_t)llround(m->scenario.duration / m->scenario.dt);
  for (uint64_t i = 1; i <= n; i++) {
    if ((r.diverged = qw_step(m, &d))) break;
    qw_stats_add(m, &d, &r.stats);
  }
  r.steps = d.step;
  r.time = d.time;
  r.n_clamped = d.n_clamped;
  return r;
}

// the run in a batch of its own at width w
static qw_fleet_result batched_alone(const qw_model* m, uint64_t seed, int w) {
  qw_batch* b = qw_batch_new(m, 1, w, NULL, 0);
  assert_non_null(b);
  qw_batch_reset(b, &seed);
  const uint64_t n = (uint64_t)llround(m->scenario.duration / m->scenario.dt);
  for (uint64_t i = 1; i <= n && qw_batch_step(b); i++) {
  }
  qw_fleet_result r;
  memset(&r, 0, sizeof r);
  qw_batch_result_of(b, 0, &r);
  qw_batch_free(b);
  return r;
}

static void assert_same(const qw_fleet_result* a, const qw_fleet_result* b, int64_t run) {
  if (a->diverged != b->diverged || a->steps != b->steps || a->n_clamped != b->n_clamped ||
      memcmp(&a->time, &b->time, sizeof a->time) ||
      memcmp(&a->stats, &b->stats, sizeof a->stats))  // doubles only: no padding
    fail_msg("run %lld: code %d/%d, steps %llu/%llu, max error %.17g/%.17g", (long long)run,
             a->diverged, b->diverged, (unsigned long long)a->steps,
             (unsigned long long)b->steps, a->stats.err_norm.max, b->stats.err_norm.max);
}

#define NM 4
#define NS 3
#define NR (NM * NS)

// three points that share a batch (the shear's speed, the mass, a gain) and one that does not
// (another aero case); each with NS seeds, point by point as a campaign lists them
static qw_model g_m[NM];
static qw_fleet_run g_runs[NR];

static int setup(void** st) {
  (void)st;
  const char* p0[] = {"wind.shear.v_ref=2", NULL};
  const char* p1[] = {"wind.shear.v_ref=6", "vehicle.mass=1.5", NULL};
  const char* p2[] = {"wind.shear.v_ref=9", "controller.vel_x.kp=0.9", NULL};
  const char* p3[] = {"aero.case=drag", NULL};
  const char* const* ps[NM] = {p0, p1, p2, p3};
  for (int p = 0; p < NM; p++) g_m[p] = model_of(ps[p]);
  for (int r = 0; r < NR; r++) g_runs[r] = (qw_fleet_run){&g_m[r / NS], 40 + (uint64_t)r, r};
  return 0;
}

static void fly_list(int threads, int lanes, int width, int block, qw_fleet_result* out) {
  qw_fleet_options o = qw_fleet_defaults();
  o.threads = threads;
  o.lanes = lanes;
  o.width = width;
  o.block = block;
  char err[256];
  if (qw_fleet_fly(&o, g_runs, NR, out, err, sizeof err)) fail_msg("qw_fleet_fly: %s", err);
}

static void test_lanes_off_is_qw_step(void** st) {
  (void)st;
  qw_fleet_result out[NR];
  for (int t = 1; t <= 3; t++) {
    fly_list(t, 0, 0, 0, out);
    for (int r = 0; r < NR; r++) {
      qw_fleet_result ref = alone(g_runs[r].model, g_runs[r].seed);
      assert_same(&out[r], &ref, r);
      assert_int_equal(out[r].diverged, 0);  // whole flights, with their statistics
      assert_int_equal(out[r].steps, 3000);
      assert_true(out[r].stats.err_norm.n > 1000);
    }
  }
  fly_list(2, QW_FLEET_LANES, 1, 0, out);  // width 1 asked: the batched step, qw_step's bits
  for (int r = 0; r < NR; r++) {
    qw_fleet_result ref = alone(g_runs[r].model, g_runs[r].seed);
    assert_same(&out[r], &ref, r);
  }
}

// batched: the same bits at any thread count and block, and those of each run flown in a batch
// of its own: nothing depends on the runs beside it
static void test_batched_bits_are_the_runs_own(void** st) {
  (void)st;
  qw_fleet_result first[NR], out[NR];
  fly_list(1, QW_FLEET_LANES, 0, 0, first);
  const int w = qw_batch_width_for(1, 0);
  for (int r = 0; r < NR; r++) {
    qw_fleet_result ref = batched_alone(g_runs[r].model, g_runs[r].seed, w);
    assert_same(&first[r], &ref, r);
  }
  const int threads[] = {2, 3, 2}, blocks[] = {64, 5, 1};
  for (int k = 0; k < 3; k++) {
    fly_list(threads[k], QW_FLEET_LANES, 0, blocks[k], out);
    for (int r = 0; r < NR; r++) assert_same(&out[r], &first[r], r);
  }
  // at least one run's bits differ from qw_step's (the lanes' vector maths)
  int differ = 0;
  for (int r = 0; r < NR; r++) {
    qw_fleet_result ref = alone(g_runs[r].model, g_runs[r].seed);
    differ |= memcmp(&ref.stats, &first[r].stats, sizeof ref.stats) != 0;
  }
  if (w > 1) assert_true(differ);
}

// where no two runs would share a batch, qw_fleet_fly flies each alone (qw_step's bits)
static void test_gains(void** st) {
  (void)st;
  qw_fleet_run apart[2] = {{&g_m[0], 1, 0}, {&g_m[3], 1, 1}};
  assert_int_equal(qw_fleet_gains(apart, 2), 0);
  qw_fleet_run same[2] = {{&g_m[0], 1, 0}, {&g_m[0], 2, 1}};
  assert_int_equal(qw_fleet_gains(same, 2), 1);
  qw_fleet_run points[2] = {{&g_m[3], 1, 0}, {&g_m[1], 1, 1}};
  assert_int_equal(qw_fleet_gains(points, 2), 0);
  qw_fleet_run three[3] = {{&g_m[3], 1, 0}, {&g_m[1], 1, 1}, {&g_m[2], 1, 2}};
  assert_int_equal(qw_fleet_gains(three, 3), 1);  // 1 and 2 share
  qw_fleet_options o = qw_fleet_defaults();
  qw_fleet_result out[2];
  char err[256];
  assert_int_equal(qw_fleet_fly(&o, apart, 2, out, err, sizeof err), 0);
  for (int r = 0; r < 2; r++) {
    qw_fleet_result ref = alone(apart[r].model, apart[r].seed);
    assert_same(&out[r], &ref, r);
  }
}

// ---------------------------------------------------------------- streams

typedef struct feed_state {
  int given, blocks, done, failed, left;
  qw_fleet_result first[3];  // the first block's results
  int stop_after;   // set the stop flag after this many blocks
  atomic_int stop;
  char err[256];
} feed_state;

static int feed_take(void* ctx, int t, qw_fleet_run* runs, int max) {
  (void)t;
  feed_state* s = ctx;
  if (s->blocks >= 10) return 0;
  s->blocks++;
  int k = 0;
  for (; k < max && k < 3; k++) runs[k] = g_runs[(s->given++) % NR];
  return k;
}

static int feed_done(void* ctx, int t, const qw_fleet_run* runs, const qw_fleet_result* res, int n) {
  (void)t, (void)runs, (void)res, (void)n;
  feed_state* s = ctx;
  if (s->done == 0) memcpy(s->first, res, (size_t)(n < 3 ? n : 3) * sizeof *res);
  if (++s->done == s->stop_after) atomic_store(&s->stop, 1);
  return 0;
}

static void feed_fail(void* ctx, int t, const char* err) {
  (void)t;
  feed_state* s = ctx;
  s->failed++;
  snprintf(s->err, sizeof s->err, "%s", err);
}

static void feed_leave(void* ctx, int t) {
  (void)t;
  ((feed_state*)ctx)->left++;
}

static int stream(feed_state* s, char* err, size_t err_sz) {
  qw_fleet_options o = qw_fleet_defaults();
  o.stop = &s->stop;
  qw_fleet_feed f = {feed_take, feed_done, feed_fail, feed_leave, s};
  int started;
  qw_fleet_stream* fs = qw_fleet_stream_start(&o, &f, &started, err, err_sz);
  assert_non_null(fs);
  assert_int_equal(started, 1);
  return qw_fleet_stream_join(fs, err, err_sz);
}

static void test_stream_stop_and_fail(void** st) {
  (void)st;
  char err[256];
  feed_state s = {0};
  atomic_init(&s.stop, 0);
  assert_int_equal(stream(&s, err, sizeof err), 0);
  assert_int_equal(s.done, 10);
  assert_int_equal(s.left, 1);
  feed_state s2 = {0};
  s2.stop_after = 2;
  atomic_init(&s2.stop, 0);
  assert_int_equal(stream(&s2, err, sizeof err), 1);  // stopped: no block after the second
  assert_int_equal(s2.done, 2);
  assert_int_equal(s2.left, 1);
  // a model the batched step refuses (here: not compiled) flies alone with qw_step (which
  // refuses it too); the runs beside it fly as ever
  qw_model raw = qw_model_default();
  const qw_fleet_run saved = g_runs[0];
  g_runs[0].model = &raw;
  feed_state s3 = {0};
  atomic_init(&s3.stop, 0);
  assert_int_equal(stream(&s3, err, sizeof err), 0);
  g_runs[0] = saved;
  assert_int_equal(s3.failed, 0);
  assert_int_equal(s3.done, 10);
  assert_int_equal(s3.first[0].diverged, QW_ERR_NOT_COMPILED);
  assert_int_equal(s3.first[0].steps, 0);
  qw_fleet_result ref = batched_alone(g_runs[1].model, g_runs[1].seed, qw_batch_width_for(1, 0));
  assert_same(&s3.first[1], &ref, 1);
}

// ---------------------------------------------------------------- the fleet in memory

#define NV 5

static qw_fleet* fleet(const qw_model* m, int threads, int lanes, int width) {
  const qw_model* ms[NV];
  uint64_t seeds[NV];
  for (int i = 0; i < NV; i++) {
    ms[i] = m;
    seeds[i] = 7 + (uint64_t)i;
  }
  qw_fleet_options o = qw_fleet_defaults();
  o.threads = threads;
  o.lanes = lanes;
  o.width = width;
  char err[256];
  qw_fleet* f = qw_fleet_new(ms, NV, seeds, &o, err, sizeof err);
  if (!f) fail_msg("qw_fleet_new: %s", err);
  return f;
}

typedef struct snap {
  double body[NV * 13], wind[NV * 3], rp[NV * 3], rv[NV * 3], sensed[NV * 13], time[NV];
  uint64_t steps[NV];
  int32_t code[NV];
  uint8_t ended[NV];
} snap;

static void take(const qw_fleet* f, snap* s) {
  memset(s, 0, sizeof *s);
  qw_fleet_view v = {s->body, s->wind, s->rp, s->rv, s->sensed, s->time, s->steps, s->code, s->ended};
  qw_fleet_read(f, &v);
}

// every view, result and state of a and b bit for bit
static void assert_fleets_equal(const qw_fleet* a, const qw_fleet* b) {
  snap x, y;
  take(a, &x);
  take(b, &y);
  assert_memory_equal(&x, &y, sizeof x);
  for (int i = 0; i < NV; i++) {
    qw_fleet_result ra, rb;
    qw_fleet_result_of(a, i, &ra);
    qw_fleet_result_of(b, i, &rb);
    assert_same(&ra, &rb, i);
    qw_data da, db;
    qw_fleet_get(a, i, &da);
    qw_fleet_get(b, i, &db);
    assert_memory_equal(&da.body, &db.body, sizeof da.body);
    // what a controller reads (qw_batch_get keeps no accelerometer of a vehicle without sensors)
    assert_memory_equal(&da.sensed.body, &db.sensed.body, sizeof da.sensed.body);
    assert_memory_equal(da.sensed.euler, db.sensed.euler, sizeof da.sensed.euler);
    assert_int_equal(da.ctrl_due, db.ctrl_due);
  }
}

// width 1 in lockstep against the vehicles alone: steps with the models' controllers and
// with commands, the reads (sensed values included: the sensors on), a partial reset
static void test_lockstep_equals_alone(void** st) {
  (void)st;
  const char* sets[] = {"sensors.enabled=true", NULL};
  for (int sensors = 0; sensors < 2; sensors++) {
    qw_model m = model_of(sensors ? sets : NULL);
    qw_fleet* a = fleet(&m, 2, QW_FLEET_LANES, 1);
    qw_fleet* b = fleet(&m, 2, 0, 0);
    assert_int_equal(qw_fleet_width(a), 1);
    assert_int_equal(qw_fleet_width(b), 0);
    assert_fleets_equal(a, b);
    qw_fleet_step(a, 700, QW_CMD_POSITION, NULL, 0);
    qw_fleet_step(b, 700, QW_CMD_POSITION, NULL, 0);
    assert_fleets_equal(a, b);
    double cmd[NV * QW_CMD_MAX];
    for (int i = 0; i < NV; i++) {
      double* c = cmd + i * QW_CMD_MAX;
      c[0] = m.vehicle.mass * m.env.gravity;
      c[1] = 0.01 * i;
      c[2] = -0.01;
      c[3] = 0.0;
    }
    qw_fleet_step(a, 300, QW_CMD_ATTITUDE, cmd, QW_CMD_MAX);
    qw_fleet_step(b, 300, QW_CMD_ATTITUDE, cmd, QW_CMD_MAX);
    assert_int_equal(qw_fleet_width(a), 1);
    assert_fleets_equal(a, b);
    uint64_t seeds[NV] = {90, 91, 92, 93, 94};
    const unsigned char mask[NV] = {1, 0, 1, 0, 0};
    qw_fleet_reset(a, seeds, mask);
    qw_fleet_reset(b, seeds, mask);
    assert_int_equal(qw_fleet_width(a), 0);  // out of the lockstep
    qw_fleet_finish(a);
    qw_fleet_finish(b);
    assert_fleets_equal(a, b);
    snap s;
    take(a, &s);
    for (int i = 0; i < NV; i++) assert_true(s.ended[i]);
    qw_fleet_reset(a, seeds, NULL);  // all of them: the lockstep again
    assert_int_equal(qw_fleet_width(a), 1);
    qw_fleet_free(a);
    qw_fleet_free(b);
  }
}

// the vehicles' commands against qw_step1 / qw_step2 of each vehicle alone
static void test_commands_equal_qw_step2(void** st) {
  (void)st;
  qw_model m = model_of(NULL);
  qw_fleet* a = fleet(&m, 3, QW_FLEET_LANES, 1);
  qw_data d[NV];
  double cmd[NV * 4];
  for (int i = 0; i < NV; i++) {
    qw_reset(&m, &d[i], 7 + (uint64_t)i);
    qw_step1(&m, &d[i]);
    cmd[i * 4] = 0.0;
    cmd[i * 4 + 1] = 0.1 * (i - 2);
    cmd[i * 4 + 2] = 0.0;
    cmd[i * 4 + 3] = 0.2;
  }
  for (int k = 0; k < 400; k++) {
    for (int i = 0; i < NV; i++) cmd[i * 4] = m.vehicle.mass * m.env.gravity * (1.0 + 0.001 * k);
    qw_fleet_step(a, 1, QW_CMD_RATES, cmd, 4);
    for (int i = 0; i < NV; i++) {
      qw_command c = {QW_CMD_RATES, {0}};
      memcpy(c.v, cmd + i * 4, 4 * sizeof(double));
      if (qw_step2(&m, &d[i], &c) == QW_OK) qw_step1(&m, &d[i]);
    }
  }
  snap s;
  take(a, &s);
  for (int i = 0; i < NV; i++) {
    assert_memory_equal(s.body + i * 13, &d[i].body, 13 * sizeof(double));
    assert_int_equal(s.code[i], d[i].diverged);
    assert_int_equal(s.steps[i], d[i].step);
  }
  qw_fleet_set_threads(a, 2);  // another thread count: the vehicles fly on alone
  qw_fleet_step(a, 1, QW_CMD_POSITION, NULL, 0);
  assert_int_equal(qw_fleet_width(a), 0);
  qw_fleet_free(a);
}

static void test_bad_input(void** st) {
  (void)st;
  qw_model m = model_of(NULL), raw = qw_model_default();
  const qw_model* ms[2] = {&m, &raw};
  qw_fleet_options o = qw_fleet_defaults();
  char err[256];
  assert_null(qw_fleet_new(ms, 2, NULL, &o, err, sizeof err));
  assert_non_null(strstr(err, "vehicle 1"));
  o.threads = 0;
  assert_null(qw_fleet_new(ms, 1, NULL, &o, err, sizeof err));
  assert_non_null(strstr(err, "threads = 0"));
  o = qw_fleet_defaults();
  o.width = 3;
  assert_null(qw_fleet_new(ms, 1, NULL, &o, err, sizeof err));
  assert_non_null(strstr(err, "width = 3"));
  qw_fleet_run r = {&raw, 1, 0};
  qw_fleet_result out;
  o = qw_fleet_defaults();
  assert_int_equal(qw_fleet_fly(&o, &r, 1, &out, err, sizeof err), -1);
  assert_non_null(strstr(err, "run 0"));
  assert_int_equal(qw_fleet_lanes_parse(NULL), QW_FLEET_LANES);
  assert_int_equal(qw_fleet_lanes_parse(""), QW_FLEET_LANES);
  assert_int_equal(qw_fleet_lanes_parse("0"), 0);
  assert_int_equal(qw_fleet_lanes_parse("1"), 0);
  assert_int_equal(qw_fleet_lanes_parse("4"), 4);
  assert_int_equal(qw_fleet_lanes_parse("16"), QW_FLEET_LANES);
  assert_int_equal(qw_fleet_lanes_parse("x"), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lanes_off_is_qw_step),
      cmocka_unit_test(test_batched_bits_are_the_runs_own),
      cmocka_unit_test(test_gains),
      cmocka_unit_test(test_stream_stop_and_fail),
      cmocka_unit_test(test_lockstep_equals_alone),
      cmocka_unit_test(test_commands_equal_qw_step2),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
