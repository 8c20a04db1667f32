// The batched step (include/quadwind/batch.h): the structure of arrays, the choice of lane
// width, what every vehicle shares (computed here once per step), and the per-vehicle work
// the kernels hand back to the scalar code. docs/performance.md, "Batched step".
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "batch/batch_internal.h"
#include "control.h"
#include "sensors.h"
#include "sim.h"
#include "wind/wind_internal.h"

// ---------------------------------------------------------------- widths

#if defined(__x86_64__) || defined(_M_X64)
#define QB_HAVE_X86 1
#else
#define QB_HAVE_X86 0
#endif

int qw_batch_widths(void) {
  int w = 1 << 1 | 1 << 2;
#if QB_HAVE_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) w |= 1 << 4;
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) w |= 1 << 8;
#endif
  return w;
}

int qw_batch_best_width(void) {
  int w = qw_batch_widths();
  return w & (1 << 8) ? 8 : w & (1 << 4) ? 4 : w & (1 << 2) ? 2 : 1;
}

// each width's vehicle-steps per second over qw_step's on one core, whole 60 s flights of the
// paper's hover (docs/performance.md, "Batched step"): what a chunk of lanes costs
static const double qb_speed[9] = {[1] = 0.78, [2] = 1.14, [4] = 2.54, [8] = 4.24};

static double qb_cost(int n, int w) {
  const int lanes = (n + w - 1) / w * w;  // the chunks' lanes
  return (double)lanes / qb_speed[w];
}

int qw_batch_width_for(int n, int max_width) {
  int have = qw_batch_widths(), best = 1;
  for (int w = 2; w <= 8 && (max_width <= 0 || w <= max_width); w *= 2)
    // the vector widths: the least cost, the narrower on a tie
    if ((have & (1 << w)) && (best == 1 || qb_cost(n, w) < qb_cost(n, best))) best = w;
  return best;
}

// the vehicles' chunks: n rounded up to the width (the rows' padding to 8 is not flown)
static void kernel(qw_batch* b, const qb_cmd* c) {
  const int end = (b->n + b->width - 1) / b->width * b->width, each = b->par_each;
  switch (b->width) {
#if QB_HAVE_X86
    case 8: (each ? qb_step_w8_lanes : qb_step_w8)(b, 0, end, c); break;
    case 4: (each ? qb_step_w4_lanes : qb_step_w4)(b, 0, end, c); break;
#endif
    case 2: (each ? qb_step_w2_lanes : qb_step_w2)(b, 0, end, c); break;
    default: qb_step_w1(b, 0, end, c); break;
  }
}

// ---------------------------------------------------------------- lanes and qw_data

// the rows a vehicle's qw_data fills: `count` rows from `row`, its doubles at `offset`
typedef struct qb_map {
  int row, count;
  size_t offset;
} qb_map;

#define QB_D(f) offsetof(qw_data, f)
static const qb_map qb_maps[] = {
    {QB_BODY, 13, QB_D(body)},
    {QB_OMEGA, QW_ROTOR_MAX, QB_D(omega)},
    {QB_OMEGA_CMD, QW_ROTOR_MAX, QB_D(omega_cmd)},
    {QB_OMEGA_CTRL, QW_ROTOR_MAX, QB_D(omega_ctrl)},
    {QB_EULER, 3, QB_D(euler)},
    {QB_VPID, 3, QB_D(vel_pid[0])}, {QB_VPID + 3, 3, QB_D(vel_pid[1])}, {QB_VPID + 6, 3, QB_D(vel_pid[2])},
    {QB_RPID, 3, QB_D(rate_pid[0])}, {QB_RPID + 3, 3, QB_D(rate_pid[1])}, {QB_RPID + 6, 3, QB_D(rate_pid[2])},
    {QB_TRACE, 13, QB_D(trace)},
    {QB_CMD, QW_CMD_MAX, QB_D(cmd.v)},
    {QB_INDI, 6, QB_D(indi.rate_f)}, {QB_INDI + 6, 6, QB_D(indi.moment_f)},
    {QB_SHEAR, 3, QB_D(wind.shear)},
    {QB_GUST, 3, QB_D(wind.gust)},
    {QB_FIELD, 3, QB_D(wind.field)},
    {QB_HELD, 3, QB_D(wind_state.held)},
    {QB_SPEED, 1, QB_D(wind_state.speed)},
    {QB_H, 1, QB_D(wind_state.h)},
    {QB_LOGH, 3, QB_D(wind_state.log_h)},
    {QB_GDIST, QW_GUST_MAX, QB_D(wind_state.gust_dist)},
    {QB_TURB, 3, QB_D(wind_state.turb.uvw)},
    {QB_TEARTH, 3, QB_D(wind_state.turb.earth)},
    {QB_VPREV, 3, QB_D(sensor.vel_prev)},
};
_Static_assert(offsetof(qw_pid_state, integ) == 0 && offsetof(qw_pid_state, d_filt) == 8 &&
                   offsetof(qw_pid_state, prev) == 16,
               "qw_pid_state's doubles are qs_pid's");

// vehicle j's rows from d, and d from them (d holds the rest: its cold state)
static void scatter(qw_batch* b, int j, const qw_data* d) {
  for (size_t e = 0; e < sizeof qb_maps / sizeof qb_maps[0]; e++) {
    const double* x = (const double*)((const char*)d + qb_maps[e].offset);
    for (int k = 0; k < qb_maps[e].count; k++) qb_row(b, qb_maps[e].row + k)[j] = x[k];
  }
  for (int k = 0; k < b->m.controller.delay; k++)
    for (int i = 0; i < QW_ROTOR_MAX; i++) qb_row(b, QB_DELAY + k * QW_ROTOR_MAX + i)[j] = d->delay_line[k][i];
  qb_rng_put(b, j, &d->rng);
}

// (the state after `steps` steps: the batch's, or where a vehicle diverged)
static void gather(const qw_batch* b, int j, uint64_t steps, qw_data* d) {
  for (size_t e = 0; e < sizeof qb_maps / sizeof qb_maps[0]; e++) {
    double* x = (double*)((char*)d + qb_maps[e].offset);
    for (int k = 0; k < qb_maps[e].count; k++) x[k] = qb_row(b, qb_maps[e].row + k)[j];
  }
  for (int k = 0; k < b->m.controller.delay; k++)
    for (int i = 0; i < QW_ROTOR_MAX; i++) d->delay_line[k][i] = qb_row(b, QB_DELAY + k * QW_ROTOR_MAX + i)[j];
  qb_rng_get(b, j, &d->rng);
  // what the batch shares
  for (int i = 0; i < 3; i++) {
    d->vel_pid[i].primed = b->vpid_primed;
    d->rate_pid[i].primed = b->rpid_primed;
    d->ref_pos[i] = b->ref_pos[i];
    d->ref_vel[i] = b->ref_vel[i];
  }
  d->indi.primed = b->indi_primed;
  d->delay_head = b->delay_head;
  d->wind_state.held_live = b->held_live;
  d->wind_state.turb.started = b->turb_started;
  d->wind_state.mean_final = b->mean_final;
  d->step = steps;
  d->time = (double)steps * b->m.scenario.dt;
  d->ctrl_count = b->ctrl_count;
  d->ctrl_due = b->ctrl_due;
  d->cmd.level = b->cmd_level;
  // the outputs the batch does not keep, as qw_step forms them
  const qw_model* m = qb_model_of(b, j);
  qw_wind_eval(m, d, d->time, d->body.pos, &d->wind);
  for (int i = 0; i < 3; i++) d->airspeed[i] = d->body.vel[i] - d->wind.total[i];
  if (!b->lane_sense) qw_sensors_truth(m, d);  // with sensors, d's own (lane_sense)
}

static void stats_rows_init(qw_batch* b, int j) {
  for (int k = 0; k < 28; k++) qb_row(b, QB_ST + k)[j] = k % 4 == 2 ? HUGE_VAL : k % 4 == 3 ? -HUGE_VAL : 0.0;
}

// vehicle j's statistics from its rows and the shared sample count
static void stats_of(const qw_batch* b, int j, qw_stats* s) {
  qw_stat* st[7] = {&s->pos_err[0], &s->pos_err[1], &s->pos_err[2], &s->euler[0],
                    &s->euler[1],   &s->euler[2],   &s->err_norm};
  for (int k = 0; k < 7; k++) {
    const double* r = qb_row(b, QB_ST + 4 * k) + j;
    const size_t w = (size_t)b->stride;
    *st[k] = (qw_stat){b->stats_n, r[0], r[w], r[2 * w], r[3 * w]};
  }
  s->t0 = b->stats_t0;
  s->t1 = b->stats_t1;
}

// ---------------------------------------------------------------- per-vehicle work

// the benign state of vehicle j's model (j < n), or of the first
static const qw_data* init_of(const qw_batch* b, int j) {
  return &b->inits[j < b->n ? b->mi[j] : 0];
}

void qb_lane_pars(const qw_batch* b, int j, int width, const qw_step_par** lp) {
  for (int l = 0; l < width; l++) lp[l] = &qb_model_of(b, j + l)->derived.par;
}

void qb_lane_turb(qw_batch* b, int j) {
  const qw_model* m = qb_model_of(b, j);
  qw_data* d = &b->lane[j];
  qw_turb_state* ts = &d->wind_state.turb;
  qb_rng_get(b, j, &d->rng);
  if (ts->started)
    qw_turb_step(m, ts, qb_row(b, QB_H)[j], qb_row(b, QB_SPEED)[j], m->scenario.dt, &d->rng);
  else
    qw_turb_start(m, ts, -qb_row(b, QB_BODY + 2)[j], &d->rng);
  qb_rng_put(b, j, &d->rng);
  for (int i = 0; i < 3; i++) {
    qb_row(b, QB_TURB + i)[j] = ts->uvw[i];
    qb_row(b, QB_TEARTH + i)[j] = ts->earth[i];
  }
}

int qb_lane_check(qw_batch* b, int j, qw_command* c) {
  qw_data* d = &b->lane[j];
  d->step = b->step;
  return qw_control_check(qb_model_of(b, j), d, c);
}

void qb_lane_benign(const qw_batch* b, int j, qw_cmd_level level, qw_command* q) {
  const qw_model* m = qb_model_of(b, j);
  memset(q, 0, sizeof *q);
  q->level = level;
  for (int i = 0; i < 3 && level == QW_CMD_POSITION; i++) q->v[i] = b->ref_pos[i];
  for (int i = 0; i < m->derived.n_rotor && level == QW_CMD_ROTOR; i++) q->v[i] = m->derived.omega_hover[i];
  if (level >= QW_CMD_WRENCH && level <= QW_CMD_ATTITUDE) q->v[0] = m->vehicle.mass * m->env.gravity;
}

// the sensors at the step's start (src/sim.c, qw_step1, and qw_step2's vel_prev), into the
// rows the kernel's controller reads (batch_kernel.h, sensed)
static void lane_sense(qw_batch* b, int j) {
  qw_data* d = &b->lane[j];
  double* x = d->body.x;
  for (int i = 0; i < 13; i++) x[i] = qb_row(b, QB_BODY + i)[j];
  for (int i = 0; i < 3; i++) d->euler[i] = qb_row(b, QB_EULER + i)[j];
  for (int i = 0; i < b->m.derived.n_rotor; i++) d->omega[i] = qb_row(b, QB_OMEGA + i)[j];
  qw_sensors_update(qb_model_of(b, j), d);
  for (int i = 0; i < 3; i++) d->sensor.vel_prev[i] = d->body.vel[i];
  for (int i = 0; i < 13; i++) qb_row(b, QB_SENSE + i)[j] = d->sensed.body.x[i];
  for (int i = 0; i < 3; i++) qb_row(b, QB_SENSE + 13 + i)[j] = d->sensed.euler[i];
}

void qb_lane_diverged(qw_batch* b, int j, int code, uint64_t steps) {
  qw_data* d = &b->lane[j];
  gather(b, j, steps, d);
  d->diverged = code;
  qw_batch_result* r = &b->res[j];
  r->diverged = code;
  r->steps = steps;
  r->time = d->time;
  r->n_clamped = d->n_clamped;
  stats_of(b, j, &r->stats);
  // the lane flies on from a benign state, masked
  scatter(b, j, init_of(b, j));
  stats_rows_init(b, j);
  if (qb_row(b, QB_ALIVE)[j] != 0.0) b->alive--;
  qb_row(b, QB_ALIVE)[j] = 0.0;
}

// ---------------------------------------------------------------- the batch

// vehicle j's model: ms[j], or one for all
static const qw_model* model_arg(const qw_model* one, const qw_model* const* ms, int j) {
  return ms ? ms[j] : one;
}

// the models of the batch: compiled, and every one compatible with vehicle 0's; a message
// naming the first that is not
static int check_models(const qw_model* one, const qw_model* const* ms, int n, char* err,
                        size_t err_sz) {
  if (n < 1) return snprintf(err, err_sz, "a batch needs at least one vehicle (got %d)", n), -1;
  for (int j = 0; j < n; j++) {
    const qw_model* mj = model_arg(one, ms, j);
    if (!mj || mj->derived.compiled != QW_COMPILED)
      return snprintf(err, err_sz, "vehicle %d: the model is not compiled (qw_model_compile)", j), -1;
    const char* key = j > 0 && mj != model_arg(one, ms, j - 1)
                          ? qw_batch_difference(model_arg(one, ms, 0), mj) : NULL;
    if (key)
      return snprintf(err, err_sz,
                      "vehicle %d: its %s differs from vehicle 0's, and a batch's vehicles share "
                      "it (qw_batch_compatible)", j, key), -1;
  }
  return 0;
}

// the distinct models (by address), vehicle 0's first, into b->models and b->mi
static int distinct_models(qw_batch* b, const qw_model* one, const qw_model* const* ms) {
  const qw_model** seen = calloc((size_t)b->n, sizeof *seen);  // NOLINT(bugprone-sizeof-expression)
  if (!seen) return -1;
  b->nmodels = 0;
  for (int j = 0, k = 0; j < b->n; j++) {
    const qw_model* mj = model_arg(one, ms, j);
    if (j == 0 || mj != seen[k])  // runs of one model: the last one first
      for (k = 0; k < b->nmodels && seen[k] != mj; k++) continue;
    if (k == b->nmodels) seen[b->nmodels++] = mj;
    b->mi[j] = k;
  }
  b->models = calloc((size_t)b->nmodels, sizeof *b->models);
  b->inits = calloc((size_t)b->nmodels, sizeof *b->inits);
  for (int k = 0; b->models && b->inits && k < b->nmodels; k++) {
    b->models[k] = *seen[k];
    qw_reset(&b->models[k], &b->inits[k], 0);
  }
  free(seen);
  return b->models && b->inits ? 0 : -1;
}

// the lanes' values read as lanes: many models at a width over 1, a block a chunk; one model at
// width 2, one block for every chunk (where a broadcast costs as much as a load: no AVX)
static int fill_params(qw_batch* b) {
  b->par_each = b->width > 1 && (b->nmodels > 1 || b->width == 2);
  if (!b->par_each) return 0;
  const size_t block = (size_t)b->width * sizeof(qw_step_par);
  const size_t blocks = b->nmodels > 1 ? (size_t)(b->np / b->width) : 1;
  b->par_step = blocks > 1 ? block / sizeof(double) : 0;
  b->par = aligned_alloc(64, (blocks * block + 63) / 64 * 64);
  if (!b->par) return -1;
  for (size_t c = 0; c < blocks; c++)
    for (int l = 0; l < b->width; l++)
      qb_params_fill(&qb_model_of(b, (int)c * b->width + l)->derived.par, b->par + c * block / sizeof(double), l, b->width);
  return 0;
}

// the batch of n vehicles: of model `one`, or each of its own, ms[j]
static qw_batch* batch_new(const qw_model* one, const qw_model* const* ms, int n, int width,
                           char* err, size_t err_sz) {
  char none[1];
  if (!err) err = none, err_sz = sizeof none;
  if (check_models(one, ms, n, err, err_sz)) return NULL;
  const qw_model* m = model_arg(one, ms, 0);
  if (width == 0) width = qw_batch_width_for(n, 0);
  if (width != 1 && width != 2 && width != 4 && width != 8)
    return snprintf(err, err_sz, "lane width %d: 1, 2, 4 or 8", width), NULL;
  if (!(qw_batch_widths() & (1 << width)))
    return snprintf(err, err_sz, "lane width %d: this processor or build does not run it", width), NULL;
  qw_batch* b = calloc(1, sizeof *b);
  if (!b) return snprintf(err, err_sz, "out of memory"), NULL;
  b->m = *m;
  b->n = n;
  b->width = width;
  b->np = (n + 7) / 8 * 8;  // every width's chunks end at np
  b->stride = b->np / 8 % 2 ? b->np : b->np + 8;
  b->nrows = QB_FIELDS + m->controller.delay * QW_ROTOR_MAX;
  const size_t bytes = (size_t)b->nrows * (size_t)b->stride * sizeof(double);
  b->soa = aligned_alloc(64, (bytes + 63) / 64 * 64);
  b->lane = calloc((size_t)n, sizeof *b->lane);
  b->res = calloc((size_t)n, sizeof *b->res);
  b->mi = calloc((size_t)n, sizeof *b->mi);
  if (!b->soa || !b->lane || !b->res || !b->mi || distinct_models(b, one, ms) || fill_params(b)) {
    qw_batch_free(b);
    return snprintf(err, err_sz, "out of memory (%d vehicles)", n), NULL;
  }
  memset(b->soa, 0, bytes);
  const qw_turbulence* tb = &m->wind.turb;
  b->lane_sense = m->sensors.enabled;
  b->vector_turb = tb->enabled && tb->model == QW_TURB_DRYDEN_PAPER && tb->params == QW_TURB_PARAMS_EXPLICIT;
  uint64_t* seeds = calloc((size_t)n, sizeof *seeds);
  if (!seeds) {
    qw_batch_free(b);
    return snprintf(err, err_sz, "out of memory"), NULL;
  }
  for (int j = 0; j < n; j++) seeds[j] = (uint64_t)j;
  qw_batch_reset(b, seeds);
  free(seeds);
  return b;
}

qw_batch* qw_batch_new(const qw_model* m, int n, int width, char* err, size_t err_sz) {
  if (!m) {
    if (err) snprintf(err, err_sz, "the model is not compiled (qw_model_compile)");
    return NULL;
  }
  return batch_new(m, NULL, n, width, err, err_sz);
}

qw_batch* qw_batch_new_each(const qw_model* const* ms, int n, int width, char* err, size_t err_sz) {
  if (!ms) {
    if (err) snprintf(err, err_sz, "no models");
    return NULL;
  }
  return batch_new(NULL, ms, n, width, err, err_sz);
}

void qw_batch_free(qw_batch* b) {
  if (!b) return;
  free(b->soa);
  free(b->lane);
  free(b->res);
  free(b->mi);
  free(b->models);
  free(b->inits);
  free(b->par);
  free(b);
}

int qw_batch_size(const qw_batch* b) { return b->n; }
int qw_batch_width(const qw_batch* b) { return b->width; }
const qw_model* qw_batch_model(const qw_batch* b) { return &b->m; }
const qw_model* qw_batch_model_of(const qw_batch* b, int i) {
  return i >= 0 && i < b->n ? qb_model_of(b, i) : NULL;
}
size_t qw_batch_bytes_per_vehicle(const qw_batch* b) {
  return (size_t)b->nrows * sizeof(double) + sizeof(qw_data) + sizeof(qw_batch_result) +
         sizeof(*b->mi) + (b->par_step ? sizeof(qw_step_par) : 0);
}
double qw_batch_time(const qw_batch* b) { return b->time; }
uint64_t qw_batch_steps(const qw_batch* b) { return b->step; }
int qw_batch_ctrl_due(const qw_batch* b) { return b->ctrl_count == 0; }

int qw_batch_reset(qw_batch* b, const uint64_t* seeds) {
  for (int j = 0; j < b->np; j++) {
    if (j < b->n) {
      qw_reset(qb_model_of(b, j), &b->lane[j], seeds[j]);
      scatter(b, j, &b->lane[j]);
      memset(&b->res[j], 0, sizeof b->res[j]);
      qw_stats_init(&b->res[j].stats);
    } else {
      scatter(b, j, init_of(b, j));
    }
    stats_rows_init(b, j);
    qb_row(b, QB_ALIVE)[j] = j < b->n ? 1.0 : 0.0;
  }
  const qw_data* d0 = &b->lane[0];
  b->step = 0;
  b->time = 0.0;
  b->ctrl_count = 0;
  b->ctrl_due = 0;
  b->vpid_primed = b->rpid_primed = b->indi_primed = 0;
  b->cmd_level = QW_CMD_ROTOR;
  b->turb_started = d0->wind_state.turb.started;
  b->held_live = d0->wind_state.held_live;
  b->mean_final = 0;
  b->delay_head = 0;
  b->alive = b->n;
  b->stats_n = b->stats_t0 = b->stats_t1 = 0.0;
  for (int i = 0; i < 3; i++) {
    b->ref_pos[i] = d0->ref_pos[i];
    b->ref_vel[i] = d0->ref_vel[i];
  }
  return QW_OK;
}

// what every vehicle shares this step, before the kernel (src/sim.c, qw_step1; src/wind/wind.c)
static void step_shared(qw_batch* b) {
  const qw_model* m = &b->m;
  const qw_scenario* s = &m->scenario;
  b->ctrl_due = b->ctrl_count == 0;
  qw_reference(s, b->time, b->ref_pos, b->ref_vel);
  if (m->controller.type == QW_CTRL_SE3 && b->ctrl_due) qw_reference_acc(s, b->time, b->ref_acc);
  qs_wind_plan(m, b->time, s->dt, &b->mean_final, &b->plan);
  const double t1 = (double)(b->step + 1) * s->dt;
  for (int i = 0; i < 3; i++) b->gust_end[i] = b->mean_final ? m->derived.mean_final_sum[i] : 0.0;
  if (!b->mean_final) qw_time_gusts(m, t1, b->gust_end);
  b->turb_live_end = b->turb_started || qs_turb_due(m, t1);
  b->stats_due = qw_stats_due(m, t1);
  if (b->stats_due) {
    qw_reference(s, t1, b->stats_ref, NULL);
    b->stats_n_next = b->stats_n + 1.0;
  }
}

// the shared state after the kernel
static void step_after(qw_batch* b) {
  const qw_model* m = &b->m;
  const qw_derived* der = &m->derived;
  if (b->ctrl_due) {  // b->cmd_level: the kernel's
    const int run = qs_loops_run(m, b->cmd_level, QW_CMD_ROTOR);
    b->vpid_primed |= (run & QS_VEL) != 0;
    b->rpid_primed |= (run & QS_RATE) != 0;
    b->indi_primed |= (run & QS_INDI) != 0;
    b->ctrl_count = der->ctrl_every;
  }
  b->ctrl_count--;
  const int k = m->controller.delay;
  if (k > 0) b->delay_head = b->delay_head + 1 == k ? 0 : b->delay_head + 1;
  b->step++;
  b->time = (double)b->step * m->scenario.dt;
  b->turb_started = b->turb_live_end;
  if (b->turb_started || der->n_gust_dist > 0) b->held_live = b->turb_started || qs_dist_begun(der, b->time);
  if (b->stats_due) {
    if (b->stats_n == 0.0) b->stats_t0 = b->time;
    b->stats_t1 = b->time;
    b->stats_n = b->stats_n_next;
  }
}

static int step(qw_batch* b, const qb_cmd* c) {
  if (b->alive == 0) return 0;
  step_shared(b);
  if (b->lane_sense) {
    const double* a = qb_row(b, QB_ALIVE);
    for (int j = 0; j < b->n; j++)
      if (a[j] != 0.0) lane_sense(b, j);
  }
  kernel(b, c);
  step_after(b);
  return b->alive;  // counted down by qb_lane_diverged
}

int qw_batch_step(qw_batch* b) {
  qb_cmd c = {NULL, 0, QW_CMD_POSITION};
  return step(b, &c);
}

int qw_batch_step_cmd(qw_batch* b, qw_cmd_level level, const double* cmd, size_t stride) {
  if (level < 0 || level >= QW_CMD_LEVELS || !cmd) return -1;
  if (stride < (size_t)qw_cmd_level_values(&b->m, level)) return -1;
  qb_cmd c = {cmd, stride, level};
  return step(b, &c);
}

int qw_batch_get(const qw_batch* b, int i, qw_data* d) {
  if (i < 0 || i >= b->n) return -1;
  *d = b->lane[i];
  if (b->res[i].diverged) return QW_OK;  // where it diverged
  gather(b, i, b->step, d);
  return QW_OK;
}

int qw_batch_result_of(const qw_batch* b, int i, qw_batch_result* r) {
  if (i < 0 || i >= b->n) return -1;
  if (b->res[i].diverged) {
    *r = b->res[i];
    return QW_OK;
  }
  r->diverged = QW_OK;
  r->steps = b->step;
  r->time = b->time;
  r->n_clamped = b->lane[i].n_clamped;
  stats_of(b, i, &r->stats);
  return QW_OK;
}

const double* qw_batch_row(const qw_batch* b, qw_batch_field f, int k) {
  static const struct {
    int row, count;
  } rows[QW_BF_COUNT] = {
      [QW_BF_POS] = {QB_BODY, 3},   [QW_BF_VEL] = {QB_BODY + 3, 3},  [QW_BF_QUAT] = {QB_BODY + 6, 4},
      [QW_BF_RATE] = {QB_BODY + 10, 3}, [QW_BF_OMEGA] = {QB_OMEGA, 0}, [QW_BF_EULER] = {QB_EULER, 3},
      [QW_BF_ALIVE] = {QB_ALIVE, 1}, [QW_BF_SHEAR] = {QB_SHEAR, 3},  [QW_BF_GUST] = {QB_GUST, 3},
      [QW_BF_TURB] = {QB_TEARTH, 3},
  };
  if (f < 0 || f >= QW_BF_COUNT) return NULL;
  const int n = f == QW_BF_OMEGA ? b->m.derived.n_rotor : rows[f].count;
  return k >= 0 && k < n ? qb_row(b, rows[f].row + k) : NULL;
}
