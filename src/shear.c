// Mean wind over height V_wq (docs/wind.md, "Wind shear"): the log law of the paper and
// MIL-F-8785C, or a power law.
#include <math.h>

#include "wind_internal.h"

double qw_shear_speed(const qw_shear* s, double h) {
  if (s->profile == QW_SHEAR_POWER) {
    if (h <= 0.0) return 0.0;
    return s->v_ref * pow(h / s->h_ref, s->alpha);
  }
  if (h <= s->z0) return 0.0;
  return s->v_ref * log(h / s->z0) / log(s->h_ref / s->z0);
}
