// 1-cosine discrete gusts V_wt (docs/wind.md, "Gusts"): the rise over t_m (the paper's
// time-domain form) or over d_m of distance flown through the air (MIL), an optional
// hold at the peak and an optional 1-cosine fall, by the one evaluator qw_one_cosine
// (src/wind_internal.h) that the pipeline's packed gusts use too.
#include <math.h>

#include "wind_internal.h"

double qw_gust_shape(const qw_gust* g, double x) {
  double rise = g->form == QW_GUST_DISTANCE ? g->d_m : g->t_peak;
  return qw_one_cosine(g->v_peak, rise, g->hold, g->decay, x);
}
