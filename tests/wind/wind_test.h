// Helpers of the wind tests (header only; each test_*.c is one executable).
#ifndef QW_WIND_TEST_H
#define QW_WIND_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "quadwind/quadwind.h"
#include "wind/wind_internal.h"  // the wind sources' internals (src/)

#define WT_PI 3.14159265358979323846
#define WT_DEG (WT_PI / 180.0)
#define WT_FT 0.3048

// |a - b| <= tol, both values in the message
#define wt_near(a, b, tol)                                                                  \
  do {                                                                                      \
    double wt_a_ = (a), wt_b_ = (b), wt_t_ = (tol);                                         \
    if (!(fabs(wt_a_ - wt_b_) <= wt_t_)) {                                                  \
      print_error("%s = %.17g, expected %s = %.17g, |diff| %.3g > %.3g\n", #a, wt_a_, #b,  \
                  wt_b_, fabs(wt_a_ - wt_b_), wt_t_);                                       \
      fail();                                                                               \
    }                                                                                       \
  } while (0)

// |a - b| <= rel |b|
#define wt_rel(a, b, rel)                                                                   \
  do {                                                                                      \
    double wt_a_ = (a), wt_b_ = (b), wt_r_ = (rel);                                         \
    if (!(fabs(wt_a_ - wt_b_) <= wt_r_ * fabs(wt_b_))) {                                    \
      print_error("%s = %.17g, expected %s = %.17g, relative diff %.3g > %.3g\n", #a, wt_a_, \
                  #b, wt_b_, fabs(wt_a_ - wt_b_) / fabs(wt_b_), wt_r_);                     \
      fail();                                                                               \
    }                                                                                       \
  } while (0)

// the default model with "key=value" assignments (NULL-terminated) applied, compiled
static inline qw_model wt_model(const char* const* sets) {
  qw_model m = qw_model_default();
  char err[256], key[96];
  for (; sets && *sets; sets++)
    if (qw_param_apply(&m, *sets, err, sizeof err)) {
      print_error("qw_param_apply(\"%s\"): %s\n", *sets, err);
      fail();
    }
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    print_error("qw_model_compile: [%s] %s\n", key, err);
    fail();
  }
  return m;
}

// the model with assignments applied; returns the compile result, key and message
static inline int wt_compile(const char* const* sets, char* key, char* err) {
  qw_model m = qw_model_default();
  for (; sets && *sets; sets++)
    if (qw_param_apply(&m, *sets, err, 256)) return -2;
  return qw_model_compile(&m, key, 96, err, 256);
}

// the wind stepped on its own, as qw_step and `quadwind wind` do: a body at pos with
// velocity vel (earth NED) at the start of each step
static inline void wt_wind_step(const qw_model* m, qw_data* d, const double pos[3],
                                const double vel[3]) {
  for (int i = 0; i < 3; i++) {
    d->body.pos[i] = pos[i];
    d->body.vel[i] = vel[i];
  }
  qw_wind_prepare(m, d);
  d->step++;
  d->time = (double)d->step * m->scenario.dt;
  qw_wind_advance(m, d);
  qw_wind_eval(m, d, d->time, pos, &d->wind);
}

static inline qw_data* wt_data(void) {
  qw_data* d = calloc(1, sizeof *d);
  assert_non_null(d);
  return d;
}

#endif
