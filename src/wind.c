// The wind field: V_w = V_wq + V_wt + V_wd, earth NED (docs/wind.md).
#include "internal.h"

// qw_shear_speed with ln(Z0) and ln(h'/Z0) taken from the compiled model
static inline double shear_fast(const qw_model* m, double h) {
  if (h <= m->wind.shear.z0) return 0.0;
  return m->wind.shear.v_ref * (log(h) - m->der.ln_z0) / m->der.ln_h_ref_z0;
}

void qw_wind_mean(const qw_model* m, double t, double h, double out[3]) {
  const qw_wind* w = &m->wind;
  out[0] = out[1] = out[2] = 0.0;
  if (w->shear.enabled && t >= w->shear.t_start) {
    double s = shear_fast(m, h);
    for (int i = 0; i < 3; i++) out[i] += s * m->der.shear_dir[i];
  }
  if (w->gust.enabled && t >= w->gust.t_start) {
    double g = qw_gust_speed(&w->gust, t);
    for (int i = 0; i < 3; i++) out[i] += g * m->der.gust_dir[i];
  }
}

void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w) {
  const qw_wind* wd = &m->wind;
  double h = -pos[2];
  double s = (wd->shear.enabled && t >= wd->shear.t_start) ? shear_fast(m, h) : 0.0;
  double g = (wd->gust.enabled && t >= wd->gust.t_start) ? qw_gust_speed(&wd->gust, t) : 0.0;
  for (int i = 0; i < 3; i++) {
    w->shear[i] = s * m->der.shear_dir[i];
    w->gust[i] = g * m->der.gust_dir[i];
    w->turb[i] = d->turb_started ? d->turb_state[i] : 0.0;
    w->total[i] = w->shear[i] + w->gust[i] + w->turb[i];
  }
}
