// The wind's description: the paper's defaults, validation and the derived fields the
// pipeline reads (docs/wind.md). The per-step order is src/wind/wind.c.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wind/wind_internal.h"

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
  // no gridded field; placed as the files' east-north-up when one is given
  qw_wind_field* f = &w.field;
  f->heading = 0.5 * QW_PI;
  f->scale = 1.0;
  f->gain = 1.0;
  f->outside = QW_FIELD_CLAMP;
  return w;
}

// the field's checks, and its placement into the step's values (field_axes: earth NED to
// field axes, over the scale; field_gain: field velocities to earth NED, times the gain)
static int field_compile(const qw_wind_field* f, qw_step_par* p, char* key, size_t key_sz,
                         char* err, size_t err_sz) {
  if (f->enabled && !f->data)
    QW_FAIL("wind.field.enabled", "wind.field.enabled: no field given (wind.field.file names "
         "its file; from C, qw_model_set_field)");
  if (f->outside < QW_FIELD_CLAMP || f->outside > QW_FIELD_STOP)
    QW_FAIL("wind.field.outside", "wind.field.outside: unknown choice %d", (int)f->outside);
  const double ch = cos(f->heading), sh = sin(f->heading);
  const double ax[3][3] = {{ch, sh, 0.0}, {sh, -ch, 0.0}, {0.0, 0.0, -1.0}};  // x, y, z (up)
  for (int a = 0; a < 3; a++) {
    p->field_origin[a] = f->origin[a];
    for (int i = 0; i < 3; i++) {
      p->field_axes[a][i] = ax[a][i] / f->scale;
      p->field_gain[i][a] = ax[a][i] * f->gain;
    }
  }
  p->field_t0 = f->t_start;
  p->field_toff = f->t_offset;
  return 0;
}

int qw_model_set_field(qw_model* m, const qw_field* f, char* err, size_t err_sz) {
  if (f && qw_field_check(f, err, err_sz)) return -1;
  m->wind.field.data = f;
  m->wind.field.enabled = f != NULL;
  return 0;
}

// ---------------------------------------------------------------- compile

static void gust_key(char* buf, size_t sz, int k, const char* field) {
  if (k == 0)
    snprintf(buf, sz, "wind.gust.%s", field);
  else
    snprintf(buf, sz, "wind.gust%d.%s", k + 1, field);
}

int qw_wind_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz) {
  qw_wind* w = &m->wind;
  qw_derived* der = &m->derived;
  qw_turbulence* tb = &w->turb;
  char k[64];
  if (tb->model < 0 || tb->model >= QW_TURB_COUNT)
    QW_FAIL("wind.turbulence.model", "wind.turbulence.model: unknown model %d", (int)tb->model);
  if (tb->enabled && tb->rates && tb->model == QW_TURB_DRYDEN_PAPER)
    QW_FAIL("wind.turbulence.rates", "wind.turbulence.rates: angular-rate turbulence needs a MIL "
         "or von Karman model (wind.turbulence.model), not dryden-paper");
  if (tb->enabled && tb->params == QW_TURB_PARAMS_MIL &&
      (tb->severity == QW_SEV_CUSTOM || tb->severity == QW_SEV_SHEAR) &&
      (tb->poe_level < 1 || tb->poe_level > 7))
    QW_FAIL("wind.turbulence.poe_level", "wind.turbulence.poe_level = %d must be 1 to 7",
         tb->poe_level);
  for (int g = 0; g < QW_GUST_MAX; g++) {
    const qw_gust* gu = &w->gusts[g];
    if (!gu->enabled) continue;
    if (gu->form == QW_GUST_TIME && !(gu->t_peak > 0.0)) {
      gust_key(k, sizeof k, g, "t_peak");
      QW_FAIL(k, "%s = %g: a gust needs a rise time above 0 s", k, gu->t_peak);
    }
    if (gu->form == QW_GUST_DISTANCE && !(gu->d_m > 0.0)) {
      gust_key(k, sizeof k, g, "d_m");
      QW_FAIL(k, "%s = %g: a gust needs a rise length above 0 m", k, gu->d_m);
    }
  }

  // shear
  qw_step_par* p = &der->par;
  p->v_ref = w->shear.v_ref;
  p->alpha = w->shear.alpha;
  p->z0 = w->shear.z0;
  p->ln_z0 = log(w->shear.z0);
  p->ln_h_ref_z0 = log(w->shear.h_ref / w->shear.z0);
  p->ln_h_ref = log(w->shear.h_ref);
  p->v_vertical = w->shear.v_vertical != 0.0 ? w->shear.v_vertical : 0.0;  // x - +0 is x
  p->shear_dir[0] = cos(w->shear.azimuth);
  p->shear_dir[1] = sin(w->shear.azimuth);
  p->shear_dir[2] = 0.0;

  // gusts: the enabled ones packed by form, as the pipeline reads them
  der->n_gust_time = der->n_gust_dist = 0;
  der->gust_dist_t0 = HUGE_VAL;
  for (int g = 0; g < QW_GUST_MAX; g++) {
    const qw_gust* gu = &w->gusts[g];
    if (!gu->enabled) continue;
    int dist = gu->form == QW_GUST_DISTANCE;
    qw_gust_packed* pk = dist ? &der->gust_dist[der->n_gust_dist++]
                              : &der->gust_time[der->n_gust_time++];
    double ce = cos(gu->elevation);
    pk->dir[0] = ce * cos(gu->azimuth);
    pk->dir[1] = ce * sin(gu->azimuth);
    pk->dir[2] = -sin(gu->elevation);
    pk->t_start = gu->t_start;
    pk->rise = dist ? gu->d_m : gu->t_peak;
    pk->v_peak = gu->v_peak;
    pk->hold = gu->hold;
    pk->decay = gu->decay;
    pk->index = g;
    if (dist && gu->t_start < der->gust_dist_t0) der->gust_dist_t0 = gu->t_start;
  }

  // the time-domain gusts once they change no more: at the peak, or after the fall
  for (int i = 0; i < 3; i++) der->mean_final_sum[i] = 0.0;
  for (int j = 0; j < der->n_gust_time; j++) {
    const qw_gust_packed* g = &der->gust_time[j];
    const double v = g->decay > 0.0 ? 0.0 : g->v_peak;
    for (int i = 0; i < 3; i++) {
      der->mean_final[j][i] = v * g->dir[i];
      der->mean_final_sum[i] += v * g->dir[i];
    }
  }
  if (field_compile(&w->field, p, key, key_sz, err, err_sz)) return -1;
  qw_turb_compile(m);
  return 0;
}

