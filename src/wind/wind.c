// The wind pipeline: the one owner of the wind's per-step order (docs/wind.md, "Step
// order"). V_w = V_wq + V_wt + V_wd, earth NED:
//   qw_wind_reset    at a reset: turbulence due at once, the held wind, the log cache
//   qw_wind_prepare  at a step's start: height, log cache, the wind's V
//   qw_wind_plan_stages  the mean wind's time-dependent parts at the step's stage times
//                    (qs_wind_plan, wind_stage.h, calls it where they change)
//   qw_wind_stage    the mean wind at an integrator stage plus the held wind
//   qw_wind_advance  at the step's end: distance-domain gusts, turbulence, the held wind
//   qw_wind_eval     the full sample at any time and point (outputs, `quadwind wind`)
// The stages themselves are src/wind/wind_stage.h's (the batch's kernel runs the same ones). The
// sources (shear, gusts, turbulence models) are called from here and never call back.
#include <math.h>

#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

static qs_ctx ctx_of(const qw_model* m) {
  qs_ctx c = QS_CTX1(m);
  return c;
}

// ---------------------------------------------------------------- the plan

// the time-domain gusts and the shear at one time t into st (its values in val)
static void plan_at(const qw_model* m, double t, qs_wstage* st, double (*val)[3]) {
  const qw_derived* der = &m->derived;
  st->shear = m->wind.shear.enabled && t >= m->wind.shear.t_start;
  st->n_gust = 0;
  st->gust = (const double(*)[3])val;
  for (int k = 0; k < der->n_gust_time; k++) {
    const qw_gust_packed* g = &der->gust_time[k];
    if (!(t >= g->t_start)) continue;
    double v = qs_gust_at(g, t - g->t_start);
    for (int i = 0; i < 3; i++) val[st->n_gust][i] = v * g->dir[i];
    st->n_gust++;
  }
}

void qw_wind_plan_stages(const qw_model* m, double t, double h, qs_wplan* p) {
  const int calls = m->scenario.integrator == QW_INT_RK4_RICH ? 3 : 1;
  const int stages = m->scenario.integrator == QW_INT_EULER ? 1 : 3;
  // each RK4 call's (t0, h): Richardson's whole step and its two halves
  const double c0[3] = {t, t, t + 0.5 * h}, ch[3] = {h, 0.5 * h, 0.5 * h};
  for (int c = 0; c < calls; c++) {
    const double ts[3] = {c0[c], c0[c] + 0.5 * ch[c], c0[c] + ch[c]};
    for (int s = 0; s < stages; s++) plan_at(m, ts[s], &p->at[c][s], p->val[c][s]);
  }
}

// ---------------------------------------------------------------- the mean wind

void qw_wind_stage(const qw_model* m, const qw_data* d, double t, const double pos[3], double out[3]) {
  const qs_ctx c = ctx_of(m);
  qs_wstage st;
  double val[QW_GUST_MAX][3], fw[3];
  plan_at(m, t, &st, val);
  const qw_wind_state* ws = &d->wind_state;
  if (m->wind.field.enabled) qs_field_wind(&c, pos, t, fw);
  qs_stage_wind(&c, &st, -pos[2], ws->log_h, ws->held_live, ws->held,
                m->wind.field.enabled ? fw : NULL, out);
}

// ---------------------------------------------------------------- per-step state

// the wind held over the next step: turbulence plus the distance-domain gusts at d->time
static void hold(const qw_model* m, qw_data* d) {
  qw_wind_state* ws = &d->wind_state;
  ws->held_live = qs_held(&m->derived, d->time, ws->turb.started, ws->turb.earth, ws->gust_dist, ws->held);
}

// start the turbulence if it is enabled and due at d->time; 1 if it started
static int start_if_due(const qw_model* m, qw_data* d) {
  qw_turb_state* ts = &d->wind_state.turb;
  if (ts->started || !qs_turb_due(m, d->time)) return 0;
  qw_turb_start(m, ts, -d->body.pos[2], &d->rng);
  return 1;
}

void qw_wind_reset(const qw_model* m, qw_data* d) {
  if (start_if_due(m, d)) hold(m, d);  // drawn from the stationary distribution
  qs_log_cache(-d->body.pos[2], d->wind_state.log_h);
}

void qw_wind_prepare(const qw_model* m, qw_data* d) {
  qw_wind_state* ws = &d->wind_state;
  const qs_ctx c = ctx_of(m);
  ws->h = -d->body.pos[2];
  if (m->wind.shear.enabled) qs_log_cache(ws->h, ws->log_h);
  if (!qs_speed_due(m, ws->turb.started, d->time)) return;
  if (m->wind.field.enabled) {
    double mean[3];  // the shear and the gridded field: the mean wind besides the gusts
    for (int i = 0; i < 3; i++) mean[i] = d->wind.shear[i] + d->wind.field[i];
    ws->speed = qs_wind_speed(&c, d->body.vel, mean, d->wind.gust);
  } else {
    ws->speed = qs_wind_speed(&c, d->body.vel, d->wind.shear, d->wind.gust);
  }
}

void qw_wind_advance(const qw_model* m, qw_data* d) {
  const qw_derived* der = &m->derived;
  qw_wind_state* ws = &d->wind_state;
  qs_gust_distance(der, d->time - m->scenario.dt, d->time, ws->speed, ws->gust_dist);
  if (ws->turb.started)
    qw_turb_step(m, &ws->turb, ws->h, ws->speed, m->scenario.dt, &d->rng);
  else
    start_if_due(m, d);
  if (ws->turb.started || der->n_gust_dist > 0) hold(m, d);
}

// ---------------------------------------------------------------- the sample

// the time-domain gusts at t added to out
static inline void time_gusts(const qw_model* m, double t, double out[3]) {
  const qw_derived* der = &m->derived;
  for (int k = 0; k < der->n_gust_time; k++) {
    const qw_gust_packed* g = &der->gust_time[k];
    if (!(t >= g->t_start)) continue;
    const double v = qs_gust_at(g, t - g->t_start);
    for (int i = 0; i < 3; i++) out[i] += v * g->dir[i];
  }
}

QW_HOT_EXTERN void qw_wind_outputs(const qw_model* m, const qw_data* d, double t,
                                   const double pos[3], qw_wind_sample* w) {
  const qs_ctx c = ctx_of(m);
  const qw_wind_state* ws = &d->wind_state;
  double sh[3], gu[3], tg[3] = {0.0, 0.0, 0.0};
  if (ws->mean_final && t >= d->time)  // no later changes
    for (int i = 0; i < 3; i++) tg[i] = m->derived.mean_final_sum[i];
  else
    time_gusts(m, t, tg);
  qs_mean_sample(&c, t, ws->log_h, -pos[2], tg, ws->gust_dist, sh, gu);
  const int tu = ws->turb.started;
  for (int i = 0; i < 3; i++) {
    const double tb = tu ? ws->turb.earth[i] : 0.0;
    w->shear[i] = sh[i];
    w->gust[i] = gu[i];
    w->turb[i] = tb;
    w->turb_uvw[i] = tu ? ws->turb.uvw[i] : 0.0;
    w->turb_pqr[i] = tu ? ws->turb.pqr[i] : 0.0;
    w->total[i] = sh[i] + gu[i] + tb;
  }
}

int qw_wind_field_outputs(const qw_model* m, double t, const double pos[3], qw_wind_sample* w) {
  const qs_ctx c = ctx_of(m);
  double fw[3];
  const int out = qs_field_wind(&c, pos, t, fw) != 0;
  for (int i = 0; i < 3; i++) {
    w->field[i] = fw[i];
    w->total[i] = w->shear[i] + fw[i] + w->gust[i] + w->turb[i];  // as the stages sum them
  }
  return out;
}

void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w) {
  qw_wind_outputs(m, d, t, pos, w);
  if (m->wind.field.enabled) (void)qw_wind_field_outputs(m, t, pos, w);
  else
    for (int i = 0; i < 3; i++) w->field[i] = 0.0;
}

void qw_time_gusts(const qw_model* m, double t, double out[3]) { time_gusts(m, t, out); }
