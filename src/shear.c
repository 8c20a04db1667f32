// Mean wind over height V_wq (docs/wind.md, "Wind shear"): the log law of the paper and
// MIL-F-8785C, or a power law, by the one evaluator qw_shear_eval (src/wind_internal.h)
// with the logs taken directly; the pipeline takes them from the compiled model and its cache.
#include <math.h>

#include "wind_internal.h"

// the logs taken directly: ln(h/Z0), ln(h/h')
static double direct_log(const void* ctx, const qw_shear* s, double h, int power) {
  (void)ctx;
  return log(h / (power ? s->h_ref : s->z0));
}

double qw_shear_speed(const qw_shear* s, double h) {
  return qw_shear_eval(s, h, log(s->h_ref / s->z0), direct_log, NULL);
}
