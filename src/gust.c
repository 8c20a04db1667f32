// 1-cosine discrete gusts V_wt (docs/wind.md, "Gusts"): the rise over t_m (the paper's
// time-domain form) or over d_m of distance flown through the air (MIL), an optional
// hold at the peak and an optional 1-cosine fall.
#include <math.h>

#include "wind_internal.h"

double qw_gust_shape(const qw_gust* g, double x) {
  double rise = g->form == QW_GUST_DISTANCE ? g->d_m : g->t_peak;
  return qw_one_cosine(g->v_peak, rise, g->hold, g->decay, x);
}

double qw_gust_speed(const qw_gust* g, double t) {
  return qw_one_cosine(g->v_peak, g->t_peak, g->hold, g->decay, t - g->t_start);
}
