// 1-cosine discrete gust V_wt in the paper's time-domain form (docs/wind.md, "Gust").
#include <math.h>

#include "internal.h"

double qw_gust_speed(const qw_gust* g, double t) {
  double tau = t - g->t_start;
  if (tau < 0.0) return 0.0;
  if (tau > g->t_peak) return g->v_peak;
  return 0.5 * g->v_peak * (1.0 - cos(QW_PI * tau / g->t_peak));
}
