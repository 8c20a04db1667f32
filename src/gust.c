// 1-cosine discrete gusts V_wt (docs/wind.md, "Gusts"): the rise over t_m (the paper's
// time-domain form) or over d_m of distance flown through the air (MIL), an optional
// hold at the peak and an optional 1-cosine fall.
#include <math.h>

#include "wind_internal.h"

double qw_gust_shape(const qw_gust* g, double x) {
  double rise = g->form == QW_GUST_DISTANCE ? g->d_m : g->t_peak;
  if (x < 0.0) return 0.0;
  if (x <= rise) return 0.5 * g->v_peak * (1.0 - cos(QW_PI * x / rise));
  if (g->decay <= 0.0) return g->v_peak;
  double y = x - rise - g->hold;
  if (y <= 0.0) return g->v_peak;
  if (y >= g->decay) return 0.0;
  return 0.5 * g->v_peak * (1.0 + cos(QW_PI * y / g->decay));
}

double qw_gust_speed(const qw_gust* g, double t) {
  double tau = t - g->t_start;
  if (tau < 0.0) return 0.0;
  if (tau > g->t_peak) {
    if (g->decay <= 0.0) return g->v_peak;
    double y = tau - g->t_peak - g->hold;
    if (y <= 0.0) return g->v_peak;
    if (y >= g->decay) return 0.0;
    return 0.5 * g->v_peak * (1.0 + cos(QW_PI * y / g->decay));
  }
  return 0.5 * g->v_peak * (1.0 - cos(QW_PI * tau / g->t_peak));
}
