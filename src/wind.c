// The wind pipeline: the one owner of the wind's per-step order (docs/wind.md, "Step
// order"). V_w = V_wq + V_wt + V_wd, earth NED:
//   qw_wind_reset    at a reset: turbulence due at once, the held wind, the log cache
//   qw_wind_prepare  at a step's start: height, log cache, the wind's V
//   qw_wind_stage    at each integrator stage: mean wind (shear, time-domain gusts) + held
//   qw_wind_advance  at the step's end: distance-domain gusts, turbulence, the held wind
//   qw_wind_eval     the full sample at any time and point (outputs, `quadwind wind`)
// The sources (shear, gusts, turbulence models) are called from here and never call back.
#include <math.h>

#include "wind_internal.h"

// ---------------------------------------------------------------- the mean wind

static void log_cache(qw_wind_state* ws, double h) {
  ws->log_h[0] = h;
  ws->log_h[1] = h > 0.0 ? 1.0 / h : 0.0;
  ws->log_h[2] = h > 0.0 ? log(h) : 0.0;
}

// ln(h) from the step's cache: within 1e-4 of h0 the series of ln(1 + u) to u^4
// (error below u^5/5 = 2e-21), else log itself
static inline double cached_log(const qw_wind_state* ws, double h) {
  double u = (h - ws->log_h[0]) * ws->log_h[1];
  if (ws->log_h[0] > 0.0 && fabs(u) < 1e-4)
    return ws->log_h[2] + u * (1.0 - u * (0.5 - u * (1.0 / 3.0 - u * 0.25)));
  return log(h);
}

// the shear's logs from the compiled model (ln Z0, ln h') and the step's cache (ln h)
typedef struct shear_logs {
  const qw_derived* derived;
  const qw_wind_state* ws;
} shear_logs;

static inline double cached_ratio_log(const void* ctx, const qw_shear* s, double h, int power) {
  (void)s;
  const shear_logs* c = ctx;
  return cached_log(c->ws, h) - (power ? c->derived->ln_h_ref : c->derived->ln_z0);
}

// the shear's horizontal speed at height h
static inline double shear_at(const qw_model* m, const qw_data* d, double h) {
  shear_logs c = {&m->derived, &d->wind_state};
  return qw_shear_eval(&m->wind.shear, h, m->derived.ln_h_ref_z0, cached_ratio_log, &c);
}

// the time-domain gusts at t, added to out (the first apart: the common one-gust case
// then costs what the core's single gust did)
static inline void time_gusts(const qw_derived* der, double t, double out[3]) {
  const qw_gust_packed* g = der->gust_time;
  int n = der->n_gust_time;
  if (n == 0) return;
  if (t >= g[0].t_start) {
    double v = qw_gust_packed_at(&g[0], t - g[0].t_start);
    for (int i = 0; i < 3; i++) out[i] += v * g[0].dir[i];
  }
  for (int k = 1; k < n; k++)
    if (t >= g[k].t_start) {
      double v = qw_gust_packed_at(&g[k], t - g[k].t_start);
      for (int i = 0; i < 3; i++) out[i] += v * g[k].dir[i];
    }
}

// the distance-domain gusts begun by t at the distances flown so far, added to out;
// returns the number begun
static inline int dist_gusts(const qw_derived* der, const qw_wind_state* ws, double t,
                             double out[3]) {
  int live = 0;
  for (int k = 0; k < der->n_gust_dist; k++) {
    const qw_gust_packed* g = &der->gust_dist[k];
    if (t < g->t_start) continue;
    double v = qw_gust_packed_at(g, ws->gust_dist[g->index]);
    for (int i = 0; i < 3; i++) out[i] += v * g->dir[i];
    live++;
  }
  return live;
}

// the mean wind at t and height h: the shear (with its vertical component) added to
// shear, the time-domain gusts added to gust; the stages pass one array for both
static inline void mean_wind(const qw_model* m, const qw_data* d, double t, double h,
                             double shear[3], double gust[3]) {
  const qw_shear* sh = &m->wind.shear;
  if (sh->enabled && t >= sh->t_start) {
    double s = shear_at(m, d, h);
    for (int i = 0; i < 3; i++) shear[i] += s * m->derived.shear_dir[i];
    if (sh->v_vertical != 0.0) shear[2] -= sh->v_vertical;
  }
  time_gusts(&m->derived, t, gust);
}

void qw_wind_stage(const qw_model* m, const qw_data* d, double t, double h, double out[3]) {
  out[0] = out[1] = out[2] = 0.0;
  mean_wind(m, d, t, h, out, out);
  const qw_wind_state* ws = &d->wind_state;
  if (ws->held_live)
    for (int i = 0; i < 3; i++) out[i] += ws->held[i];
}

// a gust's value is the same at every x in [x0, x1]: not begun, or past the rise and held
// or ended (qw_one_cosine's branches; x - rise - hold is monotonic in x)
static int gust_fixed(const qw_gust_packed* g, double x0, double x1, double* v) {
  if (x1 < 0.0) return *v = 0.0, 1;
  if (!(x0 > g->rise)) return 0;
  double y0 = x0 - g->rise - g->hold, y1 = x1 - g->rise - g->hold;
  if (g->decay <= 0.0 || y1 <= 0.0) return *v = g->v_peak, 1;
  if (y0 >= g->decay) return *v = 0.0, 1;
  return 0;
}

QW_HOT_EXTERN void qw_wind_plan_step(const qw_model* m, double t0, double t1, qw_wind_plan* p) {
  const qw_shear* sh = &m->wind.shear;
  const qw_derived* der = &m->derived;
  p->fixed = 0;
  p->n_gust = 0;
  if (sh->enabled && t0 < sh->t_start && t1 >= sh->t_start) return;
  p->shear = sh->enabled && t0 >= sh->t_start;
  for (int k = 0; k < der->n_gust_time; k++) {
    const qw_gust_packed* g = &der->gust_time[k];
    if (t1 < g->t_start) continue;  // not begun at any stage: nothing added
    if (t0 < g->t_start) return;
    double v;
    if (!gust_fixed(g, t0 - g->t_start, t1 - g->t_start, &v)) return;
    for (int i = 0; i < 3; i++) p->gust[p->n_gust][i] = v * g->dir[i];
    p->n_gust++;
  }
  p->fixed = 1;
}

QW_HOT_EXTERN void qw_wind_stage_planned(const qw_model* m, const qw_data* d,
                                         const qw_wind_plan* p, double h, double out[3]) {
  double w0 = 0.0, w1 = 0.0, w2 = 0.0;  // out written once (it might alias the inputs)
  if (p->shear) {
    const qw_shear* sh = &m->wind.shear;
    const double* dir = m->derived.shear_dir;
    double s = shear_at(m, d, h);
    w0 += s * dir[0];
    w1 += s * dir[1];
    w2 += s * dir[2];
    if (sh->v_vertical != 0.0) w2 -= sh->v_vertical;
  }
  if (p->n_gust > 0) {  // the first apart: the one-gust case without a loop
    w0 += p->gust[0][0];
    w1 += p->gust[0][1];
    w2 += p->gust[0][2];
    for (int k = 1; k < p->n_gust; k++) {
      w0 += p->gust[k][0];
      w1 += p->gust[k][1];
      w2 += p->gust[k][2];
    }
  }
  const qw_wind_state* ws = &d->wind_state;
  if (ws->held_live) {
    w0 += ws->held[0];
    w1 += ws->held[1];
    w2 += ws->held[2];
  }
  out[0] = w0;
  out[1] = w1;
  out[2] = w2;
}

// ---------------------------------------------------------------- per-step state

// the wind held over the next step: turbulence plus the distance-domain gusts at d->time
static void hold(const qw_model* m, qw_data* d) {
  qw_wind_state* ws = &d->wind_state;
  int live = ws->turb.started;
  for (int i = 0; i < 3; i++) ws->held[i] = live ? ws->turb.earth[i] : 0.0;
  if (m->derived.n_gust_dist > 0 && dist_gusts(&m->derived, ws, d->time, ws->held) > 0) live = 1;
  ws->held_live = live;
}

// start the turbulence if it is enabled and due at d->time; 1 if it started
static int start_if_due(const qw_model* m, qw_data* d) {
  const qw_turbulence* tb = &m->wind.turb;
  qw_turb_state* ts = &d->wind_state.turb;
  if (!tb->enabled || ts->started || d->time < tb->t_start - 1e-12) return 0;
  qw_turb_start(m, ts, -d->body.pos[2], &d->rng);
  return 1;
}

void qw_wind_reset(const qw_model* m, qw_data* d) {
  if (start_if_due(m, d)) hold(m, d);  // drawn from the stationary distribution
  log_cache(&d->wind_state, -d->body.pos[2]);
}

void qw_wind_prepare(const qw_model* m, qw_data* d) {
  qw_wind_state* ws = &d->wind_state;
  ws->h = -d->body.pos[2];
  if (m->wind.shear.enabled) log_cache(ws, ws->h);
  // V: speed relative to the mean wind at the start of the step
  if (ws->turb.started ||
      (m->derived.n_gust_dist > 0 && d->time + m->scenario.dt > m->derived.gust_dist_t0)) {
    double vr2 = 0.0;
    for (int i = 0; i < 3; i++) vr2 += qw_sq(d->body.vel[i] - d->wind.shear[i] - d->wind.gust[i]);
    ws->speed = qw_turb_speed_of(&m->wind.turb, sqrt(vr2));
  }
}

void qw_wind_advance(const qw_model* m, qw_data* d) {
  const qw_derived* der = &m->derived;
  qw_wind_state* ws = &d->wind_state;
  double t1 = d->time, t0 = t1 - m->scenario.dt;
  for (int k = 0; k < der->n_gust_dist; k++) {
    double ts = der->gust_dist[k].t_start;
    if (t1 > ts) ws->gust_dist[der->gust_dist[k].index] += ws->speed * (t1 - (t0 > ts ? t0 : ts));
  }
  if (ws->turb.started)
    qw_turb_step(m, &ws->turb, ws->h, ws->speed, m->scenario.dt, &d->rng);
  else
    start_if_due(m, d);
  if (ws->turb.started || der->n_gust_dist > 0) hold(m, d);
}

// ---------------------------------------------------------------- the sample

void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w) {
  const qw_wind_state* ws = &d->wind_state;
  // mean_wind's sums in registers: the shear apart, the gusts in gu (w written once, at the end)
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, gu[3] = {0.0, 0.0, 0.0};
  const qw_shear* sh = &m->wind.shear;
  if (sh->enabled && t >= sh->t_start) {
    const double* dir = m->derived.shear_dir;
    double s = shear_at(m, d, -pos[2]);
    s0 += s * dir[0];
    s1 += s * dir[1];
    s2 += s * dir[2];
    if (sh->v_vertical != 0.0) s2 -= sh->v_vertical;
  }
  time_gusts(&m->derived, t, gu);
  if (m->derived.n_gust_dist > 0) dist_gusts(&m->derived, ws, t, gu);
  const int tu = ws->turb.started;
  const double shv[3] = {s0, s1, s2};
  for (int i = 0; i < 3; i++) {
    double tb = tu ? ws->turb.earth[i] : 0.0;
    w->shear[i] = shv[i];
    w->gust[i] = gu[i];
    w->turb[i] = tb;
    w->turb_uvw[i] = tu ? ws->turb.uvw[i] : 0.0;
    w->turb_pqr[i] = tu ? ws->turb.pqr[i] : 0.0;
    w->total[i] = shv[i] + gu[i] + tb;
  }
}
