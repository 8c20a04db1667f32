// Mean wind over height V_wq (docs/wind.md, "Wind shear"): the log law of the paper and
// MIL-F-8785C, or a power law, by the one evaluator qs_shear_profile (src/wind/wind_stage.h)
// with the logs taken directly; the step takes them from the compiled model and its cache.
#include <math.h>

#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

double qw_shear_speed(const qw_shear* s, double h) {
  const int power = s->profile == QW_SHEAR_POWER;
  return qs_shear_profile(s->profile, s->v_ref, s->alpha, s->z0, log(s->h_ref / s->z0),
                          log(h / (power ? s->h_ref : s->z0)), h);
}
