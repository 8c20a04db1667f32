// The batched step (include/quadwind/batch.h): the structure of arrays, the choice of lane
// width, what every vehicle shares (computed here once per step), and the per-vehicle work
// the kernels hand back to the scalar code. docs/performance.md, "Batched step".
#include <stdlib.h>
#include <string.h>

#include "batch_internal.h"
#include "wind_internal.h"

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
static const double qb_speed[9] = {[1] = 0.58, [2] = 1.13, [4] = 2.71, [8] = 4.25};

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
  const int end = (b->n + b->width - 1) / b->width * b->width;
  switch (b->width) {
#if QB_HAVE_X86
    case 8: qb_step_w8(b, 0, end, c); break;
    case 4: qb_step_w4(b, 0, end, c); break;
#endif
    case 2: qb_step_w2(b, 0, end, c); break;
    default: qb_step_w1(b, 0, end, c); break;
  }
}

// ---------------------------------------------------------------- lanes and qw_data

static void sensed_truth(qw_data* d);
static void builtin_cmd(const qw_batch* b, int j, qw_data* d);

// vehicle j's controller rows from d: its output, the wrench, the loops' commands, the PIDs
static void scatter_control(qw_batch* b, int j, const qw_data* d) {
  for (int i = 0; i < QW_ROTOR_MAX; i++) qb_row(b, QB_OMEGA_CTRL + i)[j] = d->omega_ctrl[i];
  for (int i = 0; i < 4; i++) qb_row(b, QB_U + i)[j] = d->u[i];
  for (int i = 0; i < 3; i++) {
    qb_row(b, QB_VEL_CMD + i)[j] = d->vel_cmd[i];
    qb_row(b, QB_ATT_CMD + i)[j] = d->att_cmd[i];
    qb_row(b, QB_RATE_CMD + i)[j] = d->rate_cmd[i];
    const qw_pid_state* p[2] = {&d->vel_pid[i], &d->rate_pid[i]};
    for (int k = 0; k < 2; k++) {
      int f = (k ? QB_RPID : QB_VPID) + 3 * i;
      qb_row(b, f)[j] = p[k]->integ;
      qb_row(b, f + 1)[j] = p[k]->d_filt;
      qb_row(b, f + 2)[j] = p[k]->prev;
    }
  }
}

// vehicle j's rows from d
static void scatter(qw_batch* b, int j, const qw_data* d) {
  const qw_model* m = &b->m;
  const double* x = (const double*)&d->body;
  for (int i = 0; i < 13; i++) qb_row(b, QB_POS + i)[j] = x[i];
  for (int i = 0; i < QW_ROTOR_MAX; i++) {
    qb_row(b, QB_OMEGA + i)[j] = d->omega[i];
    qb_row(b, QB_OMEGA_CMD + i)[j] = d->omega_cmd[i];
  }
  scatter_control(b, j, d);
  for (int i = 0; i < 3; i++) {
    qb_row(b, QB_EULER + i)[j] = d->euler[i];
    qb_row(b, QB_SHEAR + i)[j] = d->wind.shear[i];
    qb_row(b, QB_GUST + i)[j] = d->wind.gust[i];
    qb_row(b, QB_HELD + i)[j] = d->wind_state.held[i];
    qb_row(b, QB_LOGH + i)[j] = d->wind_state.log_h[i];
    qb_row(b, QB_TURB + i)[j] = d->wind_state.turb.uvw[i];
    qb_row(b, QB_TEARTH + i)[j] = d->wind_state.turb.earth[i];
  }
  qb_row(b, QB_SPEED)[j] = d->wind_state.speed;
  qb_row(b, QB_H)[j] = d->wind_state.h;
  for (int k = 0; k < QW_GUST_MAX; k++) qb_row(b, QB_GDIST + k)[j] = d->wind_state.gust_dist[k];
  for (int k = 0; k < m->controller.delay; k++)
    for (int i = 0; i < QW_ROTOR_MAX; i++) qb_row(b, QB_DELAY + k * QW_ROTOR_MAX + i)[j] = d->delay_line[k][i];
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 2; i++) {
      qb_row(b, QB_INDI + 2 * k + i)[j] = d->indi.rate_f[k][i];
      qb_row(b, QB_INDI + 6 + 2 * k + i)[j] = d->indi.moment_f[k][i];
    }
  qb_rng_put(b, j, &d->rng);
}

// d from vehicle j's rows and what the batch shares (d holds the vehicle's cold state)
static void gather(const qw_batch* b, int j, qw_data* d) {
  const qw_model* m = &b->m;
  double* x = (double*)&d->body;
  for (int i = 0; i < 13; i++) x[i] = qb_row(b, QB_POS + i)[j];
  for (int i = 0; i < QW_ROTOR_MAX; i++) {
    d->omega[i] = qb_row(b, QB_OMEGA + i)[j];
    d->omega_cmd[i] = qb_row(b, QB_OMEGA_CMD + i)[j];
    d->omega_ctrl[i] = qb_row(b, QB_OMEGA_CTRL + i)[j];
  }
  for (int i = 0; i < 3; i++) {
    d->euler[i] = qb_row(b, QB_EULER + i)[j];
    qw_pid_state* p[2] = {&d->vel_pid[i], &d->rate_pid[i]};
    for (int k = 0; k < 2; k++) {
      int f = (k ? QB_RPID : QB_VPID) + 3 * i;
      p[k]->integ = qb_row(b, f)[j];
      p[k]->d_filt = qb_row(b, f + 1)[j];
      p[k]->prev = qb_row(b, f + 2)[j];
      p[k]->primed = k ? b->rpid_primed : b->vpid_primed;
    }
    d->vel_cmd[i] = qb_row(b, QB_VEL_CMD + i)[j];
    d->att_cmd[i] = qb_row(b, QB_ATT_CMD + i)[j];
    d->rate_cmd[i] = qb_row(b, QB_RATE_CMD + i)[j];
    d->wind.shear[i] = qb_row(b, QB_SHEAR + i)[j];
    d->wind.gust[i] = qb_row(b, QB_GUST + i)[j];
    d->wind_state.held[i] = qb_row(b, QB_HELD + i)[j];
    d->wind_state.log_h[i] = qb_row(b, QB_LOGH + i)[j];
    d->wind_state.turb.uvw[i] = qb_row(b, QB_TURB + i)[j];
    d->wind_state.turb.earth[i] = qb_row(b, QB_TEARTH + i)[j];
    d->ref_pos[i] = b->ref_pos[i];
    d->ref_vel[i] = b->ref_vel[i];
  }
  for (int i = 0; i < 4; i++) d->u[i] = qb_row(b, QB_U + i)[j];
  d->wind_state.speed = qb_row(b, QB_SPEED)[j];
  d->wind_state.h = qb_row(b, QB_H)[j];
  for (int k = 0; k < QW_GUST_MAX; k++) d->wind_state.gust_dist[k] = qb_row(b, QB_GDIST + k)[j];
  for (int k = 0; k < m->controller.delay; k++)
    for (int i = 0; i < QW_ROTOR_MAX; i++) d->delay_line[k][i] = qb_row(b, QB_DELAY + k * QW_ROTOR_MAX + i)[j];
  if (b->indi_vec) {  // the filters from the rows; phi as qw_indi_rates computed it
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 2; i++) {
        d->indi.rate_f[k][i] = qb_row(b, QB_INDI + 2 * k + i)[j];
        d->indi.moment_f[k][i] = qb_row(b, QB_INDI + 6 + 2 * k + i)[j];
      }
    d->indi.primed = b->indi_primed;
    if (b->indi_primed) {
      const qw_indi_gains* g = &qb_model_of(b, j)->controller.indi;
      qw_indi_filter_phi(g->f_cut, g->zeta, m->derived.ctrl_dt, d->indi.phi);
    }
  }
  qb_rng_get(b, j, &d->rng);
  d->delay_head = b->delay_head;
  d->wind_state.held_live = b->held_live;
  d->wind_state.turb.started = b->turb_started;
  d->step = b->step;
  d->time = b->time;
  d->ctrl_count = b->ctrl_count;
  d->ctrl_due = b->ctrl_due;
  // the outputs the batch does not keep, as update_outputs forms them
  int tu = d->wind_state.turb.started;
  for (int i = 0; i < 3; i++) {
    d->wind.turb[i] = tu ? d->wind_state.turb.earth[i] : 0.0;
    d->wind.turb_uvw[i] = tu ? d->wind_state.turb.uvw[i] : 0.0;
    d->wind.total[i] = d->wind.shear[i] + d->wind.gust[i] + d->wind.turb[i];
    d->airspeed[i] = d->body.vel[i] - d->wind.total[i];
  }
  if (!b->lane_sense) sensed_truth(d);  // with sensors, d's own (qb_lane_sense)
  if (b->cmd_kind == 1) builtin_cmd(b, j, d);
}

// the model's own controller's command at the last instant, as qw_step keeps it in d->cmd
// (src/control.c, qw_control_builtin; checked and clamped, for SE(3)'s wrench)
static void builtin_cmd(const qw_batch* b, int j, qw_data* d) {
  const qw_model* m = qb_model_of(b, j);
  qw_command* c = &d->cmd;
  memset(c, 0, sizeof *c);
  if (m->scenario.kind == QW_SCN_OPEN_LOOP) {  // checked: as the rotors were given them
    c->level = QW_CMD_ROTOR;
    for (int i = 0; i < m->derived.n_rotor; i++) c->v[i] = qb_row(b, QB_OMEGA_CTRL + i)[j];
  } else if (m->controller.type == QW_CTRL_SE3) {
    c->level = QW_CMD_WRENCH;
    for (int i = 0; i < 4; i++) c->v[i] = qb_row(b, QB_U + i)[j];
  } else {
    c->level = QW_CMD_POSITION;
    for (int i = 0; i < 3; i++) {
      c->v[i] = b->cmd_ref_pos[i];
      c->v[4 + i] = m->controller.ff_velocity * b->cmd_ref_vel[i];
    }
    c->v[3] = m->scenario.yaw_cmd;
  }
}

// what the controller sees with the sensors off (src/sensors.c, qw_sensors_truth, but for the
// specific force, which no built-in controller reads)
static void sensed_truth(qw_data* d) {
  d->sensed.body = d->body;
  for (int i = 0; i < 3; i++) d->sensed.euler[i] = d->euler[i];
  for (int i = 0; i < QW_ROTOR_MAX; i++) d->sensed.omega[i] = d->omega[i];
}

// vehicle j's body, Euler angles and rotor speeds into d
static void gather_body(const qw_batch* b, int j, qw_data* d) {
  double* x = (double*)&d->body;
  for (int i = 0; i < 13; i++) x[i] = qb_row(b, QB_POS + i)[j];
  for (int i = 0; i < 3; i++) d->euler[i] = qb_row(b, QB_EULER + i)[j];
  for (int i = 0; i < b->m.derived.n_rotor; i++) d->omega[i] = qb_row(b, QB_OMEGA + i)[j];
}

static void stats_rows_init(qw_batch* b, int j) {
  for (int k = 0; k < 7; k++) {
    qb_row(b, QB_ST + 4 * k)[j] = 0.0;
    qb_row(b, QB_ST + 4 * k + 1)[j] = 0.0;
    qb_row(b, QB_ST + 4 * k + 2)[j] = HUGE_VAL;
    qb_row(b, QB_ST + 4 * k + 3)[j] = -HUGE_VAL;
  }
}

// vehicle j's statistics from its rows and the shared sample count
static void stats_of(const qw_batch* b, int j, qw_stats* s) {
  qw_stat* st[7] = {&s->pos_err[0], &s->pos_err[1], &s->pos_err[2], &s->euler[0],
                    &s->euler[1],   &s->euler[2],   &s->err_norm};
  for (int k = 0; k < 7; k++) {
    st[k]->n = b->stats_n;
    st[k]->mean = qb_row(b, QB_ST + 4 * k)[j];
    st[k]->m2 = qb_row(b, QB_ST + 4 * k + 1)[j];
    st[k]->min = qb_row(b, QB_ST + 4 * k + 2)[j];
    st[k]->max = qb_row(b, QB_ST + 4 * k + 3)[j];
  }
  s->t0 = b->stats_t0;
  s->t1 = b->stats_t1;
}

// ---------------------------------------------------------------- per-vehicle work

// the benign state of vehicle j's model (j < n), or of the first
static const qw_data* init_of(const qw_batch* b, int j) {
  return &b->inits[j < b->n ? b->mi[j] : 0];
}

void qb_lane_turb(qw_batch* b, int j) {
  const qw_model* m = qb_model_of(b, j);
  qw_data* d = &b->lane[j];
  qw_turb_state* ts = &d->wind_state.turb;
  qb_rng_get(b, j, &d->rng);
  if (ts->started) {
    qw_turb_step(m, ts, qb_row(b, QB_H)[j], qb_row(b, QB_SPEED)[j], m->scenario.dt, &d->rng);
  } else {
    qw_turb_start(m, ts, -qb_row(b, QB_POS + 2)[j], &d->rng);
  }
  qb_rng_put(b, j, &d->rng);
  for (int i = 0; i < 3; i++) {
    qb_row(b, QB_TURB + i)[j] = ts->uvw[i];
    qb_row(b, QB_TEARTH + i)[j] = ts->earth[i];
  }
}

void qb_lane_mixer(const qw_batch* b, int j, const double u[4], double* omega) {
  qw_mixer_solve(qb_model_of(b, j), u, omega);
}

int qb_lane_check(qw_batch* b, int j, qw_command* c) {
  qw_data* d = &b->lane[j];
  d->step = b->step;
  return qw_control_check(qb_model_of(b, j), d, c);
}

// the sensors at the step's start (src/sim.c, qw_step1, and qw_step2's vel_prev)
static void lane_sense(qw_batch* b, int j) {
  qw_data* d = &b->lane[j];
  gather_body(b, j, d);
  qw_sensors_update(qb_model_of(b, j), d);
  for (int i = 0; i < 3; i++) d->sensor.vel_prev[i] = d->body.vel[i];
  // the rows the kernel's controller reads (batch_kernel.h, ldy)
  const double* y = (const double*)&d->sensed.body;
  for (int i = 0; i < 13; i++) qb_row(b, QB_SENSE + i)[j] = y[i];
  for (int i = 0; i < 3; i++) qb_row(b, QB_SENSE + 13 + i)[j] = d->sensed.euler[i];
}

void qb_lane_diverged(qw_batch* b, int j, int code, uint64_t steps) {
  qw_data* d = &b->lane[j];
  gather(b, j, d);
  d->step = steps;
  d->time = (double)steps * b->m.scenario.dt;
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

typedef struct vp {
  const qw_model* m;
  int j;
} vp;
static int vp_cmp(const void* a, const void* b) {
  const vp *x = a, *y = b;
  if (x->m != y->m) return (uintptr_t)x->m < (uintptr_t)y->m ? -1 : 1;
  return x->j < y->j ? -1 : x->j > y->j;
}

// the batch of n vehicles: of model `one`, or each of its own, ms[j]
static qw_batch* batch_new(const qw_model* one, const qw_model* const* ms, int n, int width,
                           char* err, size_t err_sz) {
#define FAIL(...)                                 \
  do {                                            \
    if (err) snprintf(err, err_sz, __VA_ARGS__);  \
    free(order);                                  \
    qw_batch_free(b);                             \
    return NULL;                                  \
  } while (0)
  qw_batch* b = NULL;
  vp* order = NULL;
  if (n < 1) FAIL("a batch needs at least one vehicle (got %d)", n);
  for (int j = 0; j < n; j++) {
    const qw_model* mj = model_arg(one, ms, j);
    if (!mj || mj->derived.compiled != QW_COMPILED)
      FAIL("vehicle %d: the model is not compiled (qw_model_compile)", j);
    if (j > 0 && mj != model_arg(one, ms, j - 1) && !qw_batch_compatible(model_arg(one, ms, 0), mj))
      FAIL("vehicle %d: its model differs from vehicle 0's in more than the values a batch lets "
           "each vehicle have (qw_batch_compatible)", j);
  }
  const qw_model* m = model_arg(one, ms, 0);
  int widths = qw_batch_widths();
  if (width == 0) width = qw_batch_width_for(n, 0);
  if (width != 1 && width != 2 && width != 4 && width != 8) FAIL("lane width %d: 1, 2, 4 or 8", width);
  if (!(widths & (1 << width))) FAIL("lane width %d: this processor or build does not run it", width);
  b = calloc(1, sizeof *b);
  if (!b) FAIL("out of memory");
  b->m = *m;
  b->n = n;
  b->width = width;
  b->np = (n + 7) / 8 * 8;  // every width's chunks end at np
  b->nrows = QB_FIELDS + m->controller.delay * QW_ROTOR_MAX;
  size_t bytes = (size_t)b->nrows * (size_t)b->np * sizeof(double);
  b->soa = aligned_alloc(64, (bytes + 63) / 64 * 64);
  b->lane = calloc((size_t)n, sizeof *b->lane);
  b->res = calloc((size_t)n, sizeof *b->res);
  b->mi = calloc((size_t)n, sizeof *b->mi);
  order = calloc((size_t)n, sizeof *order);
  if (!b->soa || !b->lane || !b->res || !b->mi || !order) FAIL("out of memory (%d vehicles)", n);
  memset(b->soa, 0, bytes);
  // the distinct models (by address), vehicle 0's first
  for (int j = 0; j < n; j++) order[j] = (vp){model_arg(one, ms, j), j};
  qsort(order, (size_t)n, sizeof *order, vp_cmp);
  int nm = 1;
  for (int j = 1; j < n; j++) nm += order[j].m != order[j - 1].m;
  b->models = calloc((size_t)nm, sizeof *b->models);
  b->inits = calloc((size_t)nm, sizeof *b->inits);
  if (!b->models || !b->inits) FAIL("out of memory (%d models)", nm);
  b->models[0] = *m;
  b->nmodels = 1;
  for (int a = 0; a < n;) {
    int e = a + 1;
    while (e < n && order[e].m == order[a].m) e++;
    int mine = 0;
    if (order[a].m != m) {
      mine = b->nmodels++;
      b->models[mine] = *order[a].m;
    }
    for (int i = a; i < e; i++) b->mi[order[i].j] = mine;
    a = e;
  }
  free(order);
  order = NULL;
  b->all_axes_identity = 1;
  for (int k = 0; k < b->nmodels; k++) {
    qw_reset(&b->models[k], &b->inits[k], 0);
    if (!b->models[k].derived.turb_axes_identity) b->all_axes_identity = 0;
    if (b->models[k].wind.shear.v_vertical != 0.0) b->any_v_vertical = 1;
  }
  b->par_each = b->nmodels > 1;
  // the parameters: one block a chunk, each lane's own, or the one model's values
  size_t blocks = b->par_each ? (size_t)(b->np / width) : 1, lanes = b->par_each ? (size_t)width : 1;
  size_t pbytes = blocks * QP_COUNT * lanes * sizeof(double);
  b->par = aligned_alloc(64, (pbytes + 63) / 64 * 64);
  if (!b->par) FAIL("out of memory (%d vehicles)", n);
  for (size_t c = 0; c < blocks; c++)
    for (size_t l = 0; l < lanes; l++)
      qb_params_fill(qb_model_of(b, (int)(c * lanes + l)), b->par + c * QP_COUNT * lanes + l, (int)lanes);
  const qw_turbulence* tb = &m->wind.turb;
  b->lane_sense = m->sensors.enabled;
  b->indi_vec = m->controller.type == QW_CTRL_INDI;
  b->vector_turb = tb->enabled && tb->model == QW_TURB_DRYDEN_PAPER && tb->params == QW_TURB_PARAMS_EXPLICIT;
  uint64_t* seeds = calloc((size_t)n, sizeof *seeds);
  if (!seeds) FAIL("out of memory");
  for (int j = 0; j < n; j++) seeds[j] = (uint64_t)j;
  qw_batch_reset(b, seeds);
  free(seeds);
  return b;
#undef FAIL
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
         sizeof(*b->mi) + (b->par_each ? QP_COUNT * sizeof(double) : 0);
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
  b->cmd_kind = 0;
  b->turb_started = d0->wind_state.turb.started;
  b->held_live = d0->wind_state.held_live;
  b->delay_head = 0;
  b->alive = b->n;
  b->stats_n = b->stats_t0 = b->stats_t1 = 0.0;
  for (int i = 0; i < 3; i++) {
    b->ref_pos[i] = d0->ref_pos[i];
    b->ref_vel[i] = d0->ref_vel[i];
  }
  return QW_OK;
}

// the time-domain gusts' values at t (0 before a gust's start)
static void gusts_at(const qw_derived* der, double t, double* v) {
  for (int k = 0; k < der->n_gust_time; k++) {
    const qw_gust_packed* g = &der->gust_time[k];
    v[k] = t >= g->t_start ? qw_gust_packed_at(g, t - g->t_start) : 0.0;
  }
}

// each rk4 call's stage times t, t + h/2, t + h (src/integrator.c)
static void stage_gusts(qw_batch* b, int call, double t, double h) {
  const qw_derived* der = &b->m.derived;
  gusts_at(der, t, b->gst[call][0]);
  gusts_at(der, t + 0.5 * h, b->gst[call][1]);
  gusts_at(der, t + h, b->gst[call][2]);
}

static int step(qw_batch* b, const qb_cmd* c) {
  if (b->alive == 0) return 0;
  const qw_model* m = &b->m;
  const qw_scenario* s = &m->scenario;
  const qw_derived* der = &m->derived;
  // what every vehicle shares this step (src/sim.c, qw_step1; src/wind.c)
  b->ctrl_due = b->ctrl_count == 0;
  qw_reference(s, b->time, b->ref_pos, b->ref_vel);
  if (m->controller.type == QW_CTRL_SE3 && b->ctrl_due)  // src/control_se3.c
    for (int i = 0; i < 3; i++)
      b->ref_acc[i] = s->ref_amp[i] != 0.0
                          ? -s->ref_amp[i] * qw_sq(s->ref_omega[i]) * sin(s->ref_omega[i] * b->time + s->ref_phase[i])
                          : 0.0;
  double h = s->dt, t = b->time;
  if (der->n_gust_time > 0) {
    stage_gusts(b, 0, t, h);
    if (s->integrator == QW_INT_RK4_RICH) {
      stage_gusts(b, 1, t, 0.5 * h);
      stage_gusts(b, 2, t + 0.5 * h, 0.5 * h);
    }
  }
  const double t1 = (double)(b->step + 1) * s->dt;
  {
    double gv[QW_GUST_MAX];
    gusts_at(der, t1, gv);
    for (int i = 0; i < 3; i++) b->gust_end[i] = 0.0;
    for (int k = 0; k < der->n_gust_time; k++)
      if (t1 >= der->gust_time[k].t_start)
        for (int i = 0; i < 3; i++) b->gust_end[i] += gv[k] * der->gust_time[k].dir[i];
  }
  const qw_turbulence* tb = &m->wind.turb;
  b->turb_live_end = tb->enabled && (b->turb_started || t1 >= tb->t_start - 1e-12);
  double w0 = s->stats_t0, w1 = s->stats_t1;
  b->stats_due = !(t1 < w0 - 1e-9 || (w1 > 0.0 && t1 > w1 + 1e-9));
  if (b->stats_due) {
    qw_reference(s, t1, b->stats_ref, NULL);
    b->stats_n_next = b->stats_n + 1.0;
  }

  if (b->lane_sense) {
    const double* a = qb_row(b, QB_ALIVE);
    for (int j = 0; j < b->n; j++)
      if (a[j] != 0.0) lane_sense(b, j);
  }
  kernel(b, c);

  // the shared state after the step
  if (b->ctrl_due) {
    b->cmd_kind = c->v ? 2 : 1;
    for (int i = 0; i < 3; i++) {
      b->cmd_ref_pos[i] = b->ref_pos[i];
      b->cmd_ref_vel[i] = b->ref_vel[i];
    }
    qw_cmd_level level = c->v                              ? c->level
                         : s->kind == QW_SCN_OPEN_LOOP         ? QW_CMD_ROTOR
                         : m->controller.type == QW_CTRL_SE3   ? QW_CMD_WRENCH
                                                               : QW_CMD_POSITION;
    if (level >= QW_CMD_VELOCITY) b->vpid_primed = 1;
    if (level >= QW_CMD_RATES) {
      if (b->indi_vec) b->indi_primed = 1;
      else b->rpid_primed = 1;
    }
    b->ctrl_count = der->ctrl_every;
  }
  b->ctrl_count--;
  int k = m->controller.delay;
  if (k > 0) b->delay_head = b->delay_head + 1 == k ? 0 : b->delay_head + 1;
  b->step++;
  b->time = (double)b->step * s->dt;
  b->turb_started = b->turb_live_end;
  if (b->turb_started || der->n_gust_dist > 0) {
    int live = b->turb_started;
    for (int g = 0; g < der->n_gust_dist; g++)
      if (b->time >= der->gust_dist[g].t_start) live = 1;
    b->held_live = live;
  }
  if (b->stats_due) {
    if (b->stats_n == 0.0) b->stats_t0 = b->time;
    b->stats_t1 = b->time;
    b->stats_n = b->stats_n_next;
  }
  return b->alive;  // counted down by qb_lane_diverged
}

int qw_batch_step(qw_batch* b) {
  qb_cmd c = {NULL, 0, QW_CMD_POSITION};
  return step(b, &c);
}

int qw_batch_step_cmd(qw_batch* b, qw_cmd_level level, const double* cmd, size_t stride) {
  if (level < 0 || level >= QW_CMD_LEVELS || !cmd) return -1;
  size_t need = level == QW_CMD_ROTOR ? (size_t)b->m.derived.n_rotor : level == QW_CMD_POSITION ? 7 : 4;
  if (stride < need) return -1;
  qb_cmd c = {cmd, stride, level};
  return step(b, &c);
}

int qw_batch_get(const qw_batch* b, int i, qw_data* d) {
  if (i < 0 || i >= b->n) return -1;
  *d = b->lane[i];
  if (b->res[i].diverged) return QW_OK;  // where it diverged
  gather(b, i, d);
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
  switch (f) {
    case QW_BF_POS: return k >= 0 && k < 3 ? qb_row(b, QB_POS + k) : NULL;
    case QW_BF_VEL: return k >= 0 && k < 3 ? qb_row(b, QB_VEL + k) : NULL;
    case QW_BF_QUAT: return k >= 0 && k < 4 ? qb_row(b, QB_QUAT + k) : NULL;
    case QW_BF_RATE: return k >= 0 && k < 3 ? qb_row(b, QB_RATE + k) : NULL;
    case QW_BF_OMEGA: return k >= 0 && k < b->m.derived.n_rotor ? qb_row(b, QB_OMEGA + k) : NULL;
    case QW_BF_EULER: return k >= 0 && k < 3 ? qb_row(b, QB_EULER + k) : NULL;
    case QW_BF_ALIVE: return k == 0 ? qb_row(b, QB_ALIVE) : NULL;
    case QW_BF_SHEAR: return k >= 0 && k < 3 ? qb_row(b, QB_SHEAR + k) : NULL;
    case QW_BF_GUST: return k >= 0 && k < 3 ? qb_row(b, QB_GUST + k) : NULL;
    case QW_BF_TURB: return k >= 0 && k < 3 ? qb_row(b, QB_TEARTH + k) : NULL;
    default: return NULL;
  }
}
