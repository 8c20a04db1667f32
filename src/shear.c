// Log-law wind shear V_wq (docs/wind.md, "Wind shear").
#include <math.h>

#include "internal.h"

double qw_shear_speed(const qw_shear* s, double h) {
  if (h <= s->z0) return 0.0;
  return s->v_ref * log(h / s->z0) / log(s->h_ref / s->z0);
}
