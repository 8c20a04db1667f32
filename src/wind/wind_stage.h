// The wind in the step, the stages (docs/wind.md, "Step order"): the shear's profile and its
// log cache, the 1-cosine profile, the mean wind at an integrator stage, the turbulence
// filters' speed V, the paper's Dryden step, the turbulence axes, the distance-domain gusts
// and the sample of the outputs. The pipeline's order is src/wind/wind.c; the sources' scalar
// entry points are src/wind/shear.c, gust.c, dryden_paper.c.
#ifndef QUADWIND_WIND_STAGE_H
#define QUADWIND_WIND_STAGE_H

#include "stage.h"

// ---------------------------------------------------------------- profiles

// the shear's horizontal speed (m/s) at height h (m) for ln_ratio = ln(h/Z0) (log law) or
// ln(h/h') (power law), ln_h_ref_z0 = ln(h'/Z0); the profile's floor (Z0, or 0) gives 0
static inline vd qs_shear_profile(qw_shear_profile profile, vd v_ref, vd alpha, vd z0,
                                  vd ln_h_ref_z0, vd ln_ratio, vd h) {
  switch (profile) {
    case QW_SHEAR_POWER: {
      const vd s = v_ref * qv_exp(alpha * ln_ratio);
      return vall(h > v1(0.0)) ? s : vsel(h <= v1(0.0), v1(0.0), s);
    }
    case QW_SHEAR_LOG:
      break;
  }
  const vd s = v_ref * ln_ratio / ln_h_ref_z0;
  return vall(h > z0) ? s : vsel(h <= z0, v1(0.0), s);
}

// the 1-cosine profile at x (time or distance since its start): rise over `rise` to v_peak,
// hold, an optional 1-cosine fall over `decay` (0: none)
static inline vd qs_one_cosine(double v_peak, double rise, double hold, double decay, vd x) {
  if (decay <= 0.0 && vall(x > v1(rise))) return v1(v_peak);  // past the rise, no fall
  const vi in_rise = (x >= v1(0.0)) & (x <= v1(rise));
  vd r = vsel(x < v1(0.0), v1(0.0), v1(v_peak));
  if (vany(in_rise))
    r = vsel(in_rise, v1(0.5 * v_peak) * (v1(1.0) - qv_cos(v1(QW_PI) * x / v1(rise))), r);
  if (decay > 0.0) {
    const vd y = x - v1(rise) - v1(hold);
    const vi after = x > v1(rise);
    const vi fall = after & (y > v1(0.0)) & (y < v1(decay));
    r = vsel(after & (y >= v1(decay)), v1(0.0), r);
    if (vany(fall))
      r = vsel(fall, v1(0.5 * v_peak) * (v1(1.0) + qv_cos(v1(QW_PI) * y / v1(decay))), r);
  }
  return r;
}

static inline vd qs_gust_at(const qw_gust_packed* g, vd x) {
  return qs_one_cosine(g->v_peak, g->rise, g->hold, g->decay, x);
}

// ---------------------------------------------------------------- the shear in the step

// the step's log cache at height h0: h0, 1/h0, ln h0 (zeros for h0 <= 0)
static inline void qs_log_cache(vd h0, vd lc[3]) {
  const vi pos = h0 > v1(0.0);
  lc[0] = h0;
  lc[1] = vsel(pos, v1(1.0) / h0, v1(0.0));
  lc[2] = vsel(pos, qv_log(h0), v1(0.0));
}

// ln h from the cache: within 1e-4 of h0 the series of ln(1 + u) to u^4 (error below u^5/5
// = 2e-21), else log itself
static inline vd qs_cached_log(const vd lc[3], vd h) {
  const vd u = (h - lc[0]) * lc[1];
  const vi ok = (lc[0] > v1(0.0)) & (vabs(u) < v1(1e-4));
  const vd s = lc[2] + u * (v1(1.0) - u * (v1(0.5) - u * (v1(1.0 / 3.0) - u * v1(0.25))));
  if (vall(ok)) return s;
  return vsel(ok, s, qv_log(h));
}

// the shear's horizontal speed at h with the step's logs
static inline vd qs_shear_speed(const qs_ctx* c, const vd lc[3], vd h) {
  const qs_par* p = c->p;
  if (c->m->wind.shear.profile == QW_SHEAR_POWER)
    return qs_shear_profile(QW_SHEAR_POWER, QP(p, v_ref), QP(p, alpha), QP(p, z0), QP(p, ln_h_ref_z0),
                            qs_cached_log(lc, h) - QP(p, ln_h_ref), h);
  return qs_shear_profile(QW_SHEAR_LOG, QP(p, v_ref), QP(p, alpha), QP(p, z0), QP(p, ln_h_ref_z0),
                          qs_cached_log(lc, h) - QP(p, ln_z0), h);
}

// the shear (with its vertical component) at h, added to w
static inline void qs_add_shear(const qs_ctx* c, const vd lc[3], vd h, vd w[3]) {
  const qs_par* p = c->p;
  const vd s = qs_shear_speed(c, lc, h);
  w[0] = w[0] + s * QP(p, shear_dir[0]);
  w[1] = w[1] + s * QP(p, shear_dir[1]);
  w[2] = w[2] + s * QP(p, shear_dir[2]);
  if (vany(QP(p, v_vertical) != v1(0.0))) w[2] = w[2] - QP(p, v_vertical);  // x - +0 is x
}

// ---------------------------------------------------------------- the gridded field

// the gridded field's wind (earth NED, m/s) at the earth-NED points pos of the lanes at time t
// (the same for every lane), each lane with its vehicle's placement (docs/wind.md, "Wind
// fields"); the lanes beyond the grid or the frames in the mask returned. Lane by lane in
// scalar code (the grids' lookups), so every width gives a lane the bits of width 1; out of
// line, so that the step without a field keeps its registers.
static __attribute__((noinline, unused)) vi qs_field_wind(const qs_ctx* c, const vd pos[3], double t, vd w[3]) {
  const qw_wind_field* wf = &c->m->wind.field;
  vi outside = vi1(0);
  for (int l = 0; l < QW_W; l++) {
    const qw_step_par* p = c->lp[l];
    double v[3] = {0.0, 0.0, 0.0};
    int out = 0;
    if (t >= p->field_t0) {
      double d[3], x[3], u[3];
      for (int i = 0; i < 3; i++) d[i] = QW_LANE(pos[i], l) - p->field_origin[i];
      for (int a = 0; a < 3; a++)
        x[a] = p->field_axes[a][0] * d[0] + p->field_axes[a][1] * d[1] + p->field_axes[a][2] * d[2];
      const double tf = t - p->field_t0 + p->field_toff;
      out = qw_field_sample(wf->data, x, tf, u);
      if (!(out && wf->outside == QW_FIELD_ZERO))
        for (int i = 0; i < 3; i++)
          v[i] = p->field_gain[i][0] * u[0] + p->field_gain[i][1] * u[1] + p->field_gain[i][2] * u[2];
    }
    for (int i = 0; i < 3; i++) QW_LANE(w[i], l) = v[i];
    if (out) QW_LANE(outside, l) = -1;
  }
  return outside;
}

// ---------------------------------------------------------------- the mean wind at a stage

// the mean wind's time-dependent parts at one integrator stage time (the same for every
// vehicle): whether the shear blows, and the time-domain gusts begun, as v dir
typedef struct qs_wstage {
  int shear;
  int n_gust;
  const double (*gust)[3];  // n_gust vectors, earth NED, m/s, in schedule order
} qs_wstage;

// every stage time of one step: the same mean wind at all of them (fixed: `one`), or RK4 call
// c (three for Richardson) at t, t + h/2, t + h (at[c][s]). A stage points into the plan's
// values, so a plan is not copied.
typedef struct qs_wplan {
  int fixed;
  qs_wstage one;
  double one_val[QW_GUST_MAX][3];
  qs_wstage at[3][3];
  double val[3][3][QW_GUST_MAX][3];
} qs_wplan;
// the plan where something changes inside the step (src/wind/wind.c)
void qw_wind_plan_stages(const qw_model* m, double t, double h, qs_wplan* plan);
// the time-domain gusts at t (the same for every vehicle) added to out, earth NED
void qw_time_gusts(const qw_model* m, double t, double out[3]);

// a gust's value is the same at every x in [x0, x1]: not begun, or past the rise and held
// or ended (qs_one_cosine's branches; x - rise - hold is monotonic in x)
static inline int qs_gust_fixed(const qw_gust_packed* g, double x0, double x1, double* v) {
  if (x1 < 0.0) return *v = 0.0, 1;
  if (!(x0 > g->rise)) return 0;
  const double y0 = x0 - g->rise - g->hold, y1 = x1 - g->rise - g->hold;
  if (g->decay <= 0.0 || y1 <= 0.0) return *v = g->v_peak, 1;
  if (y0 >= g->decay) return *v = 0.0, 1;
  return 0;
}

// the one stage of every time in [t0, t1] when nothing changes inside (the shear on or off,
// each time-domain gust not begun, or fixed at its value): 1, or 0 when something does
static inline int qs_plan_fixed(const qw_model* m, double t0, double t1, qs_wstage* st,
                                double (*val)[3]) {
  const qw_shear* sh = &m->wind.shear;
  const qw_derived* der = &m->derived;
  if (sh->enabled && t0 < sh->t_start && t1 >= sh->t_start) return 0;
  st->shear = sh->enabled && t0 >= sh->t_start;
  st->n_gust = 0;
  st->gust = (const double(*)[3])val;
  for (int k = 0; k < der->n_gust_time; k++) {
    const qw_gust_packed* g = &der->gust_time[k];
    if (t1 < g->t_start) continue;  // not begun at any stage: nothing added
    if (t0 < g->t_start) return 0;
    double v;
    if (!qs_gust_fixed(g, t0 - g->t_start, t1 - g->t_start, &v)) return 0;
    for (int i = 0; i < 3; i++) val[st->n_gust][i] = v * g->dir[i];
    st->n_gust++;
  }
  return 1;
}

// nothing in the mean wind changes from t on: the shear blows (or is off) and every
// time-domain gust is past its rise for good (no fall) or past its fall: qs_gust_fixed's last
// branches, which hold for every later time (derived.mean_final are the gusts' values then)
static inline int qs_mean_final(const qw_model* m, double t) {
  const qw_shear* sh = &m->wind.shear;
  if (sh->enabled && t < sh->t_start) return 0;
  for (int k = 0; k < m->derived.n_gust_time; k++) {
    const qw_gust_packed* g = &m->derived.gust_time[k];
    const double x = t - g->t_start;
    if (!(x > g->rise) || (g->decay > 0.0 && !(x - g->rise - g->hold >= g->decay))) return 0;
  }
  return 1;
}

// the mean wind's plan of the step from t over h (the same for every vehicle); *final: the mean
// wind no longer changes (qs_mean_final), kept from step to step by the caller
static inline void qs_wind_plan(const qw_model* m, double t, double h, int* final, qs_wplan* p) {
  if (*final) {
    p->fixed = 1;
    p->one = (qs_wstage){m->wind.shear.enabled, m->derived.n_gust_time, (const double(*)[3])m->derived.mean_final};
    return;
  }
  const double t1 = m->scenario.integrator == QW_INT_EULER ? t : t + h;
  p->fixed = qs_plan_fixed(m, t, t1, &p->one, p->one_val);
  if (!p->fixed) qw_wind_plan_stages(m, t, h, p);
  *final = qs_mean_final(m, t);
}

// the wind at a stage of height h: mean wind (the shear, the gridded field's wind at the
// stage: field, or NULL, the gusts) plus the wind held over the step (held_live)
static inline __attribute__((always_inline)) void qs_stage_wind(const qs_ctx* c,
                                                                const qs_wstage* st, vd h,
                                                                const vd lc[3], int held_live,
                                                                const vd held[3],
                                                                const vd* field, vd out[3]) {
  vd w[3] = {v1(0.0), v1(0.0), v1(0.0)};  // out written once (it might alias the inputs)
  if (st->shear) qs_add_shear(c, lc, h, w);
  if (field)
    for (int i = 0; i < 3; i++) w[i] = w[i] + field[i];
  if (st->n_gust > 0) {  // the first apart: the one-gust case without a loop
    for (int i = 0; i < 3; i++) w[i] = w[i] + v1(st->gust[0][i]);
    for (int k = 1; k < st->n_gust; k++)
      for (int i = 0; i < 3; i++) w[i] = w[i] + v1(st->gust[k][i]);
  }
  if (held_live)
    for (int i = 0; i < 3; i++) w[i] = w[i] + held[i];
  for (int i = 0; i < 3; i++) out[i] = w[i];
}

// ---------------------------------------------------------------- turbulence

// V of the turbulence filters and the distance-domain gusts for the velocity vel and the
// last outputs' shear and gusts (earth NED)
static inline vd qs_wind_speed(const qs_ctx* c, const vd vel[3], const vd shear[3],
                               const vd gust[3]) {
  switch (c->m->wind.turb.speed) {
    case QW_TURB_V_FIXED:
      return QP(c->p, v_fixed);
    case QW_TURB_V_RELATIVE:
      break;
  }
  vd vr2 = v1(0.0);
  for (int i = 0; i < 3; i++) {
    const vd dv = vel[i] - shear[i] - gust[i];
    vr2 = vr2 + dv * dv;
  }
  const vd vr = vsqrt(vr2);
  return vsel(vr > QP(c->p, v_floor), vr, QP(c->p, v_floor));
}

// one exact step of dt of the paper's first-order filters (states uvw, m/s) at speed V:
// time constants tau_l / V, stationary variances var, unit normals eta
static inline void qs_dryden_paper(const vd tau_l[3], const vd var[3], vd speed, double dt,
                                   const vd eta[3], vd uvw[3]) {
  for (int i = 0; i < 3; i++) {
    const vd a = qv_exp(v1(-dt) / (tau_l[i] / speed));
    uvw[i] = a * uvw[i] + vsqrt(var[i] * (v1(1.0) - a * a)) * eta[i];
  }
}

// the turbulence in its axes (uvw) to earth NED
static inline void qs_turb_earth(const qs_par* p, const vd uvw[3], vd earth[3]) {
  const vi ident = QP(p, turb_identity) != v1(0.0);
  if (vall(ident)) {
    for (int i = 0; i < 3; i++) earth[i] = uvw[i];
    return;
  }
  for (int i = 0; i < 3; i++) {
    const vd e = QP(p, turb_axes[i][0]) * uvw[0] + QP(p, turb_axes[i][1]) * uvw[1] +
                 QP(p, turb_axes[i][2]) * uvw[2];
    earth[i] = vsel(ident, uvw[i], e);
  }
}

// ---------------------------------------------------------------- distance-domain gusts

// the distance flown through the air since each begun distance-domain gust began, over the
// step [t0, t1] at speed V
static inline void qs_gust_distance(const qw_derived* der, double t0, double t1, vd speed,
                                    vd gdist[QW_GUST_MAX]) {
  for (int k = 0; k < der->n_gust_dist; k++) {
    const double ts = der->gust_dist[k].t_start;
    const int g = der->gust_dist[k].index;
    if (t1 > ts) gdist[g] = gdist[g] + speed * v1(t1 - (t0 > ts ? t0 : ts));
  }
}

// the distance-domain gusts begun by t at the distances flown, added to out; how many
static inline int qs_dist_gusts(const qw_derived* der, double t, const vd gdist[QW_GUST_MAX],
                                vd out[3]) {
  int live = 0;
  for (int k = 0; k < der->n_gust_dist; k++) {
    const qw_gust_packed* g = &der->gust_dist[k];
    if (t < g->t_start) continue;
    const vd v = qs_gust_at(g, gdist[g->index]);
    for (int i = 0; i < 3; i++) out[i] = out[i] + v * v1(g->dir[i]);
    live++;
  }
  return live;
}

// ---------------------------------------------------------------- the step's start and end

// the wind's V is needed for the step from t: the turbulence has begun, or a distance-domain
// gust is due by its end
static inline int qs_speed_due(const qw_model* m, int started, double t) {
  return started || (m->derived.n_gust_dist > 0 && t + m->scenario.dt > m->derived.gust_dist_t0);
}

// the turbulence is due at t (enabled and its onset reached)
static inline int qs_turb_due(const qw_model* m, double t) {
  return m->wind.turb.enabled && !(t < m->wind.turb.t_start - 1e-12);
}

// some distance-domain gust has begun by t
static inline int qs_dist_begun(const qw_derived* der, double t) {
  for (int k = 0; k < der->n_gust_dist; k++)
    if (t >= der->gust_dist[k].t_start) return 1;
  return 0;
}

// the wind held over the next step from t: the turbulence in earth NED (started) plus the
// distance-domain gusts; whether any of it is live
static inline int qs_held(const qw_derived* der, double t, int started, const vd earth[3],
                          const vd gdist[QW_GUST_MAX], vd held[3]) {
  for (int i = 0; i < 3; i++) held[i] = started ? earth[i] : v1(0.0);
  const int gusts = der->n_gust_dist > 0 && qs_dist_gusts(der, t, gdist, held) > 0;
  return started || gusts;
}

// the outputs' mean wind at t and height h (earth NED): the shear with the step's log cache,
// and the gusts: the time-domain ones (tgust, the same for every lane) and the distance-domain
static inline void qs_mean_sample(const qs_ctx* c, double t, const vd lc[3], vd h,
                                  const double tgust[3], const vd gdist[QW_GUST_MAX],
                                  vd shear[3], vd gust[3]) {
  const qw_shear* sh = &c->m->wind.shear;
  for (int i = 0; i < 3; i++) {
    shear[i] = v1(0.0);
    gust[i] = v1(tgust[i]);
  }
  if (sh->enabled && t >= sh->t_start) qs_add_shear(c, lc, h, shear);
  if (c->m->derived.n_gust_dist > 0) qs_dist_gusts(&c->m->derived, t, gdist, gust);
}

#endif
