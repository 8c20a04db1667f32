// The wind field: V_w = V_wq + V_wt + V_wd, earth NED (docs/wind.md): defaults,
// validation and derived fields, the mean wind at RK stages, the per-step state
// (V, distance-domain gusts, turbulence) and the wind sample of a step.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wind_internal.h"

qw_wind qw_wind_default(void) {
  qw_wind w;
  memset(&w, 0, sizeof w);
  // the study's wind, from t = 10 s
  qw_shear* sh = &w.shear;
  sh->enabled = 1;
  sh->t_start = 10.0;
  sh->v_ref = 5.0;
  sh->h_ref = 6.096;
  sh->z0 = 0.61;
  sh->azimuth = 0.0;
  sh->profile = QW_SHEAR_LOG;
  sh->alpha = 1.0 / 7.0;
  sh->v_vertical = 0.0;
  for (int k = 0; k < QW_GUST_MAX; k++) {
    qw_gust* g = &w.gusts[k];
    g->enabled = k == 0;
    g->t_start = k == 0 ? 10.0 : 0.0;
    g->t_peak = 3.0;
    g->v_peak = 5.0;
    g->azimuth = 0.0;
    g->elevation = 0.0;
    g->form = QW_GUST_TIME;
    g->d_m = 120.0;  // MATLAB's discrete gust default
    g->hold = 0.0;
    g->decay = 0.0;
  }
  qw_turbulence* tb = &w.turb;
  tb->enabled = 1;
  tb->model = QW_TURB_DRYDEN_PAPER;
  tb->t_start = 10.0;
  // MIL-F-8785C low altitude at h = 5 m with W20 = V'_wq = 5 m/s (docs/wind.md)
  tb->sigma[0] = 0.97;
  tb->sigma[1] = 0.97;
  tb->sigma[2] = 0.50;
  tb->length[0] = 36.6;
  tb->length[1] = 36.6;
  tb->length[2] = 5.0;
  tb->speed = QW_TURB_V_RELATIVE;
  tb->v_floor = 1.0;
  tb->v_fixed = 5.0;
  tb->axes = QW_TURB_AXES_MEAN_WIND;
  tb->params = QW_TURB_PARAMS_EXPLICIT;
  tb->severity = QW_SEV_CUSTOM;
  tb->w20 = 5.0;
  tb->poe_level = 3;
  tb->h_min = 10.0 * QW_FT;
  tb->rates = 0;
  tb->span = 0.45;  // rotor to rotor of the paper's vehicle (2 d)
  tb->v_tol = 1e-3;
  return w;
}

// ---------------------------------------------------------------- compile

#define FAIL(k, ...)                                       \
  do {                                                     \
    if (key) snprintf(key, key_sz, "%s", k);               \
    if (err) snprintf(err, err_sz, __VA_ARGS__);           \
    return -1;                                             \
  } while (0)

static void gust_key(char* buf, size_t sz, int k, const char* field) {
  if (k == 0)
    snprintf(buf, sz, "wind.gust.%s", field);
  else
    snprintf(buf, sz, "wind.gust%d.%s", k + 1, field);
}

int qw_wind_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz) {
  qw_wind* w = &m->wind;
  qw_derived* der = &m->der;
  qw_turbulence* tb = &w->turb;
  char k[64];
  if (tb->model < 0 || tb->model >= QW_TURB_COUNT)
    FAIL("wind.turbulence.model", "wind.turbulence.model: unknown model %d", (int)tb->model);
  if (tb->enabled && tb->rates && tb->model == QW_TURB_DRYDEN_PAPER)
    FAIL("wind.turbulence.rates", "wind.turbulence.rates: angular-rate turbulence needs a MIL "
         "or von Karman model (wind.turbulence.model), not dryden-paper");
  if (tb->enabled && tb->params == QW_TURB_PARAMS_MIL &&
      (tb->severity == QW_SEV_CUSTOM || tb->severity == QW_SEV_SHEAR) &&
      (tb->poe_level < 1 || tb->poe_level > 7))
    FAIL("wind.turbulence.poe_level", "wind.turbulence.poe_level = %d must be 1 to 7",
         tb->poe_level);
  for (int g = 0; g < QW_GUST_MAX; g++) {
    const qw_gust* gu = &w->gusts[g];
    if (!gu->enabled) continue;
    if (gu->form == QW_GUST_TIME && !(gu->t_peak > 0.0)) {
      gust_key(k, sizeof k, g, "t_peak");
      FAIL(k, "%s = %g: a gust needs a rise time above 0 s", k, gu->t_peak);
    }
    if (gu->form == QW_GUST_DISTANCE && !(gu->d_m > 0.0)) {
      gust_key(k, sizeof k, g, "d_m");
      FAIL(k, "%s = %g: a gust needs a rise length above 0 m", k, gu->d_m);
    }
  }

  // shear
  der->ln_z0 = log(w->shear.z0);
  der->ln_h_ref_z0 = log(w->shear.h_ref / w->shear.z0);
  der->ln_h_ref = log(w->shear.h_ref);
  der->shear_dir[0] = cos(w->shear.azimuth);
  der->shear_dir[1] = sin(w->shear.azimuth);
  der->shear_dir[2] = 0.0;

  // gusts
  der->n_gust_time = der->n_gust_dist = 0;
  der->gust_dist_t0 = HUGE_VAL;
  for (int g = 0; g < QW_GUST_MAX; g++) {
    const qw_gust* gu = &w->gusts[g];
    double ce = cos(gu->elevation);
    der->gust_dirs[g][0] = ce * cos(gu->azimuth);
    der->gust_dirs[g][1] = ce * sin(gu->azimuth);
    der->gust_dirs[g][2] = -sin(gu->elevation);
    if (!gu->enabled) continue;
    if (gu->form == QW_GUST_DISTANCE) {
      der->gust_dist[der->n_gust_dist++] = g;
      if (gu->t_start < der->gust_dist_t0) der->gust_dist_t0 = gu->t_start;
    } else {
      qw_gust_packed* pk = &der->gust_time_packed[der->n_gust_time];
      pk->t_start = gu->t_start;
      pk->t_peak = gu->t_peak;
      pk->v_peak = gu->v_peak;
      pk->hold = gu->hold;
      pk->decay = gu->decay;
      for (int i = 0; i < 3; i++) pk->dir[i] = der->gust_dirs[g][i];
      der->n_gust_time++;
    }
  }

  // turbulence
  qw_turb_variance(tb, der->turb_var);
  double az = tb->axes == QW_TURB_AXES_EARTH ? 0.0 : w->shear.azimuth;
  double ca = cos(az), sa = sin(az);
  double R[3][3] = {{ca, -sa, 0.0}, {sa, ca, 0.0}, {0.0, 0.0, 1.0}};
  memcpy(der->turb_axes, R, sizeof R);
  der->turb_axes_identity = ca == 1.0 && sa == 0.0;
  der->turb_p_scale = 4.0 * tb->span / QW_PI;
  memset(der->turb_filter, 0, sizeof der->turb_filter);
  if (tb->model != QW_TURB_DRYDEN_PAPER) {
    double lf[3];
    qw_turb_filter_lengths(tb->model, tb->length, lf);
    double beta[3] = {0.0, 0.0, 0.0};
    if (tb->rates) {
      beta[1] = 3.0 * tb->span / (QW_PI * lf[1]);
      beta[2] = 4.0 * tb->span / (QW_PI * lf[2]);
    }
    for (int ch = 0; ch < 4; ch++) qw_turb_filter_build(tb->model, ch, beta[ch % 3], &der->turb_filter[ch]);
    for (int i = 0; i < 3; i++) der->turb_var[i] = der->turb_filter[i].var[0] * tb->sigma[i] * tb->sigma[i];
  }
  return 0;
}

// ---------------------------------------------------------------- the mean wind

void qw_wind_log_cache(qw_data* d, double h) {
  d->log_h[0] = h;
  d->log_h[1] = h > 0.0 ? 1.0 / h : 0.0;
  d->log_h[2] = h > 0.0 ? log(h) : 0.0;
}

// ln(h) from the step's cache: within 1e-4 of h0 the series of ln(1 + u) to u^4
// (error below u^5/5 = 2e-21), else log itself
static inline double cached_log(const qw_data* d, double h) {
  double u = (h - d->log_h[0]) * d->log_h[1];
  if (d->log_h[0] > 0.0 && fabs(u) < 1e-4)
    return d->log_h[2] + u * (1.0 - u * (0.5 - u * (1.0 / 3.0 - u * 0.25)));
  return log(h);
}

// the horizontal profile speed with the logs taken from the compiled model
static inline double shear_fast(const qw_model* m, const qw_data* d, double h) {
  const qw_shear* s = &m->wind.shear;
  if (s->profile == QW_SHEAR_POWER) {
    if (h <= 0.0) return 0.0;
    return s->v_ref * exp(s->alpha * (cached_log(d, h) - m->der.ln_h_ref));
  }
  if (h <= s->z0) return 0.0;
  return s->v_ref * (cached_log(d, h) - m->der.ln_z0) / m->der.ln_h_ref_z0;
}

// qw_gust_speed on a packed gust; 0 before its start
static inline double packed_speed(const qw_gust_packed* g, double t) {
  return qw_one_cosine(g->v_peak, g->t_peak, g->hold, g->decay, t - g->t_start);
}

// the time-domain gusts at t, added to out (the first apart: the common one-gust case
// then costs what the core's single gust did)
static inline void time_gusts(const qw_derived* der, double t, double out[3]) {
  const qw_gust_packed* g = der->gust_time_packed;
  int n = der->n_gust_time;
  if (n == 0) return;
  if (t >= g[0].t_start) {
    double v = packed_speed(&g[0], t);
    for (int i = 0; i < 3; i++) out[i] += v * g[0].dir[i];
  }
  for (int k = 1; k < n; k++)
    if (t >= g[k].t_start) {
      double v = packed_speed(&g[k], t);
      for (int i = 0; i < 3; i++) out[i] += v * g[k].dir[i];
    }
}

void qw_wind_mean(const qw_model* m, const qw_data* d, double t, double h, double out[3]) {
  const qw_wind* w = &m->wind;
  out[0] = out[1] = out[2] = 0.0;
  if (w->shear.enabled && t >= w->shear.t_start) {
    double s = shear_fast(m, d, h);
    for (int i = 0; i < 3; i++) out[i] += s * m->der.shear_dir[i];
    if (w->shear.v_vertical != 0.0) out[2] -= w->shear.v_vertical;
  }
  time_gusts(&m->der, t, out);
}

// ---------------------------------------------------------------- per-step state

void qw_wind_hold(const qw_model* m, qw_data* d) {
  const qw_derived* der = &m->der;
  int live = d->turb.started;
  for (int i = 0; i < 3; i++) d->turb_state[i] = live ? d->turb.earth[i] : 0.0;
  d->turb_started = live;
  if (der->n_gust_dist == 0) return;
  for (int k = 0; k < der->n_gust_dist; k++) {
    int g = der->gust_dist[k];
    if (d->time < m->wind.gusts[g].t_start) continue;
    double v = qw_gust_shape(&m->wind.gusts[g], d->gust_dist[g]);
    for (int i = 0; i < 3; i++) d->turb_state[i] += v * der->gust_dirs[g][i];
    live = 1;
  }
  d->turb_started = live;
}

void qw_wind_prepare(const qw_model* m, qw_data* d) {
  d->turb_h = -d->body.pos[2];
  if (m->wind.shear.enabled) qw_wind_log_cache(d, d->turb_h);
  // the turbulence V: speed relative to the mean wind at the start of the step
  if (d->turb.started ||
      (m->der.n_gust_dist > 0 && d->time + m->scn.dt > m->der.gust_dist_t0)) {
    double vr2 = 0.0;
    for (int i = 0; i < 3; i++) vr2 += qw_sq(d->body.vel[i] - d->wind.shear[i] - d->wind.gust[i]);
    d->turb_v = qw_turb_speed_of(&m->wind.turb, sqrt(vr2));
  }
}

void qw_wind_advance(const qw_model* m, qw_data* d) {
  const qw_derived* der = &m->der;
  double t1 = d->time, t0 = t1 - m->scn.dt;
  for (int k = 0; k < der->n_gust_dist; k++) {
    int g = der->gust_dist[k];
    double ts = m->wind.gusts[g].t_start;
    if (t1 > ts) d->gust_dist[g] += d->turb_v * (t1 - (t0 > ts ? t0 : ts));
  }
  if (d->turb.started)
    qw_turb_step(m, d, d->turb_v, m->scn.dt);
  else
    qw_turb_start_if_due(m, d);
  if (d->turb.started || der->n_gust_dist > 0) qw_wind_hold(m, d);
}

// ---------------------------------------------------------------- the sample

void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w) {
  const qw_wind* wd = &m->wind;
  const qw_derived* der = &m->der;
  double h = -pos[2];
  int sh_on = wd->shear.enabled && t >= wd->shear.t_start;
  double s = sh_on ? shear_fast(m, d, h) : 0.0;
  for (int i = 0; i < 3; i++) {
    w->shear[i] = s * der->shear_dir[i];
    w->gust[i] = 0.0;
  }
  if (sh_on && wd->shear.v_vertical != 0.0) w->shear[2] -= wd->shear.v_vertical;
  time_gusts(der, t, w->gust);
  for (int k = 0; k < der->n_gust_dist; k++) {
    int gi = der->gust_dist[k];
    const qw_gust* g = &wd->gusts[gi];
    if (t < g->t_start) continue;
    double v = qw_gust_shape(g, d->gust_dist[gi]);
    for (int i = 0; i < 3; i++) w->gust[i] += v * der->gust_dirs[gi][i];
  }
  int tu = d->turb.started;
  for (int i = 0; i < 3; i++) {
    w->turb[i] = tu ? d->turb.earth[i] : 0.0;
    w->turb_uvw[i] = tu ? d->turb.uvw[i] : 0.0;
    w->turb_pqr[i] = tu ? d->turb.pqr[i] : 0.0;
    w->total[i] = w->shear[i] + w->gust[i] + w->turb[i];
  }
}
