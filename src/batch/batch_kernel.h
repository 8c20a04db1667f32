// The batched step's kernel: the batch's driver of the step's stages (src/stage.h) over
// chunks of QW_W vehicles, their state in the batch's rows (src/batch/batch_internal.h). It calls
// the stages in the order of the single-vehicle driver (src/sim.c, src/wind/wind.c), so that at
// width 1 a vehicle's flight is bit-identical to qw_step's; the vector maths (src/lane/vmath.h)
// is the only difference at widths 2, 4 and 8. What is the same for every vehicle (time,
// controller instants, reference, the mean wind's plan) is src/batch/batch.c's, once per step.
// Compiled at each width by src/batch/batch_w1.c, _w2.c, _w4.c, _w8.c.
#include "batch/batch_internal.h"
#include "control.h"
#include "integrator.h"
#include "sim.h"
#include "lane/vrng.h"

#define QB_CAT2(a, b) a##b
#define QB_CAT(a, b) QB_CAT2(a, b)
#if QW_W > 1 && defined(QS_PAR_LANES) && QS_PAR_LANES
#define QB_STEP QB_CAT(QB_CAT(qb_step_w, QW_W), _lanes)  // each lane its own values
#else
#define QB_STEP QB_CAT(qb_step_w, QW_W)  // every lane one model's (at width 1: the lane's own)
#endif

// one chunk of QW_W vehicles: its rows at column j, its stage context
typedef struct chunk {
  qw_batch* b;
  qs_ctx c;
  int j;
} chunk;

static inline double* rowp(const chunk* k, int f) { return qb_row(k->b, f) + k->j; }
static inline vd ld(const chunk* k, int f) { return vload(rowp(k, f)); }
static inline void st(const chunk* k, int f, vd v) { vstore(rowp(k, f), v); }
// n rows from f into a stage struct (made of vd), and back
static inline void ldn(const chunk* k, int f, void* x, int n) {
  vload_rows((vd*)x, rowp(k, f), (size_t)k->b->stride, n);
}
static inline void stn(const chunk* k, int f, const void* x, int n) {
  vstore_rows(rowp(k, f), (size_t)k->b->stride, (const vd*)x, n);
}
static inline vi flying(const chunk* k) { return ld(k, QB_ALIVE) != v1(0.0); }
// three PIDs' memory, 3 rows each (qs_pid: at width 1 qw_pid_state, whose flag is shared)
static inline void ld_pids(const chunk* k, int f, qs_pid s[3]) {
  for (int i = 0; i < 3; i++) ldn(k, f + 3 * i, &s[i].integ, 3);
}
static inline void st_pids(const chunk* k, int f, const qs_pid s[3]) {
  for (int i = 0; i < 3; i++) stn(k, f + 3 * i, &s[i].integ, 3);
}

// ---------------------------------------------------------------- the controller

// what the controller sees: the sensors' rows (src/batch/batch.c, lane_sense) or the true state;
// the rotor speeds for INDI
static inline void sensed(const chunk* k, qs_sensed* y) {
  const int sense = k->b->lane_sense;
  ldn(k, sense ? QB_SENSE : QB_BODY, &y->body, 13);
  ldn(k, sense ? QB_SENSE + 13 : QB_EULER, y->euler, 3);
  if (k->c.m->controller.type == QW_CTRL_INDI) ldn(k, QB_OMEGA, y->omega, QW_ROTOR_MAX);
}

// lane l's values of a command, and back
static inline void lane_put(vd* v, int l, const qw_command* q) {
  for (int i = 0; i < QW_CMD_MAX; i++) QW_LANE(v[i], l) = q->v[i];
}

// the caller's commands (qw_batch_step_cmd) into the lanes; lanes not flying a benign one
// (the rare paths out of line and cold: the kernel's hot code stays in the instruction cache)
#define QB_RARE static __attribute__((noinline, cold))

QB_RARE void given(const chunk* k, const qb_cmd* cmd, vd* v) {
  const qw_batch* b = k->b;
  const vd alive = ld(k, QB_ALIVE);
  for (int l = 0; l < QW_W; l++) {
    const int j = k->j + l;
    qw_command q;
    memset(&q, 0, sizeof q);
    if (j < b->n && QW_LANE(alive, l) != 0.0) {
      const double* row = cmd->v + (size_t)j * cmd->stride;
      const size_t nv = cmd->stride < QW_CMD_MAX ? cmd->stride : QW_CMD_MAX;
      for (size_t i = 0; i < nv; i++) q.v[i] = row[i];
    } else {
      qb_lane_benign(b, j, cmd->level, &q);
    }
    lane_put(v, l, &q);
  }
}

// the check of a command (qw_control_apply): the lanes that fail the vector test are checked
// vehicle by vehicle (clamped and counted, or a fault that ends the vehicle's flight)
QB_RARE void check_lanes(const chunk* k, qw_cmd_level level, vi ok, vd alive, vd* v) {
  qw_batch* b = k->b;
  for (int l = 0; l < QW_W; l++) {
    const int j = k->j + l;
    if (QW_LANE(ok, l) || j >= b->n || QW_LANE(alive, l) == 0.0) continue;
    qw_command q = {level, {0.0}};
    for (int i = 0; i < QW_CMD_MAX; i++) q.v[i] = QW_LANE(v[i], l);
    const int r = qb_lane_check(b, j, &q);
    if (r) {
      qb_lane_diverged(b, j, r, b->step);
      qb_lane_benign(b, j, level, &q);
    }
    lane_put(v, l, &q);
  }
}

static inline void check(const chunk* k, qw_cmd_level level, vd* v) {
  const vi ok = qs_cmd_ok(&k->c, level, qw_cmd_level_values(k->c.m, level), v);
  const vd alive = ld(k, QB_ALIVE);
  if (!vall(ok | (alive == v1(0.0)))) check_lanes(k, level, ok, alive, v);
}

// a controller instant: each vehicle's command (the model's own, or the caller's), checked,
// closed to rotor speeds in QB_OMEGA_CTRL (src/control.c, qw_control_run)
static inline void control(const chunk* k, const qb_cmd* cmd) {
  const qw_batch* b = k->b;
  const qs_ctx* c = &k->c;
  qs_sensed y;
  qs_pid vp[3], rp[3];
  qs_indi indi;
  qs_trace tr;
  sensed(k, &y);
  ld_pids(k, QB_VPID, vp);
  ld_pids(k, QB_RPID, rp);
  const int use_indi = c->m->controller.type == QW_CTRL_INDI;
  if (use_indi) ldn(k, QB_INDI, &indi, 12);
  vd v[QW_CMD_MAX];
  for (int i = 0; i < QW_CMD_MAX; i++) v[i] = v1(0.0);
  qw_cmd_level level = cmd->level;
  if (cmd->v)
    given(k, cmd, v);
  else
    level = qs_builtin(c, &y, b->ref_pos, b->ref_vel, b->ref_acc, v);
  k->b->cmd_level = level;  // the same in every chunk
  if (cmd->v || level != QW_CMD_POSITION) check(k, level, v);  // the reference needs none
  if (level < QW_CMD_VELOCITY) ldn(k, QB_TRACE, &tr, 13);  // from velocity on, all written
  stn(k, QB_CMD, v, QW_CMD_MAX);
  const qs_loops L = {&y, vp, rp, &indi, &tr, b->vpid_primed, b->rpid_primed, b->indi_primed};
  vd om[QW_ROTOR_MAX];
  qs_close(c, &L, level, v, om);
  stn(k, QB_OMEGA_CTRL, om, c->nr);
  st_pids(k, QB_VPID, vp);
  st_pids(k, QB_RPID, rp);
  stn(k, QB_TRACE, &tr, 13);
  if (use_indi) stn(k, QB_INDI, &indi, 12);
}

// ---------------------------------------------------------------- the step's end

// the turbulence over the step (src/wind/wind.c, qw_wind_advance): the paper's Dryden in the
// lanes (its normals drawn in every flying lane at once, src/lane/vrng.h, or lane by lane where
// the lanes disagree on the spare), or vehicle by vehicle (the other models, the MIL
// parameters, every onset)
QB_RARE void turbulence_lanes(const chunk* k, vd speed, vd h0) {
  qw_batch* b = k->b;
  const vd alive = ld(k, QB_ALIVE);
  for (int l = 0; l < QW_W; l++) {
    const int j = k->j + l;
    if (j >= b->n || QW_LANE(alive, l) == 0.0) continue;
    qb_row(b, QB_H)[j] = QW_LANE(h0, l);
    qb_row(b, QB_SPEED)[j] = QW_LANE(speed, l);
    qb_lane_turb(b, j);
  }
}

static inline void turbulence(const chunk* k, vd speed, vd h0) {
  qw_batch* b = k->b;
  const qs_par* p = k->c.p;
  if (!(b->vector_turb && b->turb_started)) {
    if (b->turb_live_end) turbulence_lanes(k, speed, h0);
    return;
  }
  vd eta[3];
  qv_rng g;
  for (int w = 0; w < 4; w++) memcpy(&g.s[w], rowp(k, QB_RNG + w), sizeof g.s[w]);  // their bits
  g.spare = ld(k, QB_RNG + 4);
  g.has = ld(k, QB_RNG + 5);
  qv_rng_normals3(&g, flying(k), eta);
  for (int w = 0; w < 4; w++) memcpy(rowp(k, QB_RNG + w), &g.s[w], sizeof g.s[w]);
  st(k, QB_RNG + 4, g.spare);
  st(k, QB_RNG + 5, g.has);
  vd uvw[3], earth[3];
  ldn(k, QB_TURB, uvw, 3);
  const vd tau_l[3] = {QP(p, turb_tau_l[0]), QP(p, turb_tau_l[1]), QP(p, turb_tau_l[2])};
  const vd var[3] = {QP(p, turb_var[0]), QP(p, turb_var[1]), QP(p, turb_var[2])};
  qs_dryden_paper(tau_l, var, speed, k->c.m->scenario.dt, eta, uvw);
  qs_turb_earth(p, uvw, earth);
  stn(k, QB_TURB, uvw, 3);
  stn(k, QB_TEARTH, earth, 3);
}

// the wind held over the next step and the outputs at t1 (src/wind/wind.c: hold, qw_wind_eval;
// src/sim.c: update_outputs): Euler angles, shear, gusts and the gridded field; the lanes
// beyond the field where that ends the run (wind.field.outside = stop)
static inline vi outputs(const chunk* k, const qs_body* x, const vd lc[3], vd eu[3]) {
  const qw_batch* b = k->b;
  const qw_derived* der = &k->c.m->derived;
  const double t1 = (double)(b->step + 1) * k->c.m->scenario.dt;
  vd gd[QW_GUST_MAX], earth[3], held[3], sw[3], gw[3];
  if (der->n_gust_dist > 0) ldn(k, QB_GDIST, gd, QW_GUST_MAX);
  if (b->turb_live_end || der->n_gust_dist > 0) {
    if (b->turb_live_end) ldn(k, QB_TEARTH, earth, 3);
    qs_held(der, t1, b->turb_live_end, earth, gd, held);
    stn(k, QB_HELD, held, 3);
  }
  qs_euler(x->quat, eu);
  stn(k, QB_EULER, eu, 3);
  qs_mean_sample(&k->c, t1, lc, -x->pos[2], b->gust_end, gd, sw, gw);
  stn(k, QB_SHEAR, sw, 3);
  stn(k, QB_GUST, gw, 3);
  if (!k->c.m->wind.field.enabled) return vi1(0);
  vd fw[3];
  const vi out = qs_field_wind(&k->c, x->pos, t1, fw);
  stn(k, QB_FIELD, fw, 3);
  return k->c.m->wind.field.outside == QW_FIELD_STOP ? out : vi1(0);
}

// the lanes that diverged ended, and the benign state they fly on from in x and eu
QB_RARE void diverged_lanes(const chunk* k, vi bad, vi code, qs_body* x, vd eu[3]) {
  qw_batch* b = k->b;
  const vd alive = ld(k, QB_ALIVE);
  for (int l = 0; l < QW_W; l++) {
    const int j = k->j + l;
    if (j < b->n && QW_LANE(alive, l) != 0.0 && QW_LANE(bad, l))
      qb_lane_diverged(b, j, (int)QW_LANE(code, l), b->step + 1);
  }
  ldn(k, QB_BODY, x, 13);
  ldn(k, QB_EULER, eu, 3);
}

// the divergence checks (src/sim.c; beyond the field: fout) and the statistics of the
// vehicles flying (src/stats.c)
static inline void checks(const chunk* k, qs_body* x, vd eu[3], vi fout) {
  qw_batch* b = k->b;
  vi code = vi1(QW_OK);
  vi bad = qs_diverged(&k->c, x->x, b->ref_pos, &code);
  if (vany(fout)) {
    code = visel(bad, code, vi1(QW_DIV_FIELD));
    bad = bad | fout;
  }
  if (vany(bad & flying(k))) diverged_lanes(k, bad, code, x, eu);
  if (!b->stats_due) return;
  vd xs[7], s[28];
  qs_stat_sample(x->x, eu, b->stats_ref, xs);
  ldn(k, QB_ST, s, 28);
  const vi fly = flying(k);
  for (int i = 0; i < 7; i++)
    qs_stat_add(&s[4 * i], &s[4 * i + 1], &s[4 * i + 2], &s[4 * i + 3], xs[i], v1(b->stats_n_next), fly);
  stn(k, QB_ST, s, 28);
}

// ---------------------------------------------------------------- the step

// the rotors' commands through the delay (src/control.c, qw_control_delay) and over the step
// (the lag); the speeds the step is flown on into fly
static inline void rotors(const chunk* k, vd* fly) {
  const qw_batch* b = k->b;
  const int n = k->c.nr;
  vd ocmd[QW_ROTOR_MAX], om[QW_ROTOR_MAX];
  ldn(k, QB_OMEGA_CTRL, ocmd, n);
  if (k->c.m->controller.delay > 0) {
    const int slot = QB_DELAY + b->delay_head * QW_ROTOR_MAX;
    vd line[QW_ROTOR_MAX];
    ldn(k, slot, line, n);
    stn(k, slot, ocmd, n);
    for (int i = 0; i < n; i++) ocmd[i] = line[i];
  }
  stn(k, QB_OMEGA_CMD, ocmd, n);
  ldn(k, QB_OMEGA, om, n);
  const vd* f = qs_rotor_lag(&k->c, ocmd, om, fly);
  stn(k, QB_OMEGA, om, n);
  if (f != fly)
    for (int i = 0; i < n; i++) fly[i] = f[i];
}

static inline __attribute__((always_inline)) void chunk_step(const chunk* k, const qb_cmd* cmd) {
  const qw_batch* b = k->b;
  const qs_ctx* c = &k->c;
  const qw_model* m = c->m;
  const qw_derived* der = &m->derived;
  if (b->ctrl_due) control(k, cmd);
  vd fly[QW_ROTOR_MAX];
  rotors(k, fly);
  qs_body x;
  ldn(k, QB_BODY, &x, 13);
  stn(k, QB_VPREV, x.vel, 3);
  // the wind's V and the log cache at the step's start (src/wind/wind.c, qw_wind_prepare)
  const vd h0 = -x.pos[2];
  st(k, QB_H, h0);
  vd lc[3], held[3];
  if (m->wind.shear.enabled) {
    qs_log_cache(h0, lc);
    stn(k, QB_LOGH, lc, 3);
  } else {
    ldn(k, QB_LOGH, lc, 3);
  }
  vd speed = ld(k, QB_SPEED);
  if (qs_speed_due(m, b->turb_started, b->time)) {
    vd sh[3], gu[3];
    ldn(k, QB_SHEAR, sh, 3);
    ldn(k, QB_GUST, gu, 3);
    if (m->wind.field.enabled) {  // the mean wind besides the gusts: shear and field (src/wind/wind.c)
      vd fw[3];
      ldn(k, QB_FIELD, fw, 3);
      for (int i = 0; i < 3; i++) sh[i] = sh[i] + fw[i];
    }
    speed = qs_wind_speed(c, x.vel, sh, gu);
    st(k, QB_SPEED, speed);
  }
  ldn(k, QB_HELD, held, 3);
  qs_step_in in = {.lc = lc, .held = held, .held_live = b->held_live, .plan = &b->plan,
                   .t = b->time, .field = m->wind.field.enabled};
  qs_rotor_wrench(c, fly, in.U);
  qs_integrate(c, &in, x.x);
  stn(k, QB_BODY, &x, 13);
  // the step's end (src/wind/wind.c, qw_wind_advance): distance gusts, turbulence, the held wind
  if (der->n_gust_dist > 0) {
    const double t1 = (double)(b->step + 1) * m->scenario.dt;
    vd gd[QW_GUST_MAX];
    ldn(k, QB_GDIST, gd, QW_GUST_MAX);
    qs_gust_distance(der, t1 - m->scenario.dt, t1, speed, gd);
    stn(k, QB_GDIST, gd, QW_GUST_MAX);
  }
  turbulence(k, speed, h0);
  vd eu[3];
  const vi fout = outputs(k, &x, lc, eu);
  checks(k, &x, eu, fout);
}

// the chunks from j0 to j1; nr: the rotor count, a constant in the quadrotor's copy
static inline __attribute__((always_inline)) void chunks(qw_batch* b, int j0, int j1,
                                                         const qb_cmd* cmd, const int nr) {
  chunk k = {b, {&b->m, NULL, {NULL}, nr}, 0};
  for (int j = j0; j < j1; j += QW_W) {
    k.j = j;
#if QW_W > 1 && defined(QS_PAR_LANES) && QS_PAR_LANES
    k.c.p = (const qs_par*)(b->par + (size_t)(j / QW_W) * b->par_step);
#else
    k.c.p = &qb_model_of(b, j)->derived.par;  // width 1: the lane's own; else every lane's
#endif
    qb_lane_pars(b, j, QW_W, k.c.lp);
    chunk_step(&k, cmd);
  }
}

void QB_STEP(qw_batch* b, int j0, int j1, const qb_cmd* cmd) {
  if (b->m.derived.n_rotor == 4)
    chunks(b, j0, j1, cmd, 4);
  else
    chunks(b, j0, j1, cmd, b->m.derived.n_rotor);
}
