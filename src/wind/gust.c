// 1-cosine discrete gusts V_wt (docs/wind.md, "Gusts"): the rise over t_m (the paper's
// time-domain form) or over d_m of distance flown through the air (MIL), an optional
// hold at the peak and an optional 1-cosine fall, by the one evaluator qs_one_cosine
// (src/wind/wind_stage.h) that the step's gusts use too.
#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

double qw_gust_shape(const qw_gust* g, double x) {
  double rise = g->form == QW_GUST_DISTANCE ? g->d_m : g->t_peak;
  return qs_one_cosine(g->v_peak, rise, g->hold, g->decay, x);
}
