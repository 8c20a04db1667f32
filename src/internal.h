// What every file of the core shares (not installed): the public API, the error macro of the
// compile functions, constants, small helpers. Each concept has its own header beside its
// file (aero.h, mixer.h, control.h, sensors.h, wind/wind_internal.h, ...).
#ifndef QUADWIND_INTERNAL_H
#define QUADWIND_INTERNAL_H

#include <math.h>
#include <stdio.h>

#include "quadwind/quadwind.h"
#include "quadwind/util.h"
#include "quadwind/wind.h"  // the wind pipeline (src/wind/wind.c)

// in a compile function with (key, key_sz, err, err_sz): name the key, format the
// message, return -1
#define QW_FAIL(k, ...)                                    \
  do {                                                     \
    if (key) snprintf(key, key_sz, "%s", k);               \
    if (err) snprintf(err, err_sz, __VA_ARGS__);           \
    return -1;                                             \
  } while (0)

// a function of another file that the single step inlines (the link-time optimiser does): hidden,
// so that the shared library's copy cannot be replaced at link time
#if defined(__clang__)
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden")))
#elif defined(__GNUC__)  // gcc wants always_inline on an inline definition (here external)
#define QW_HOT_EXTERN __attribute__((always_inline, visibility("hidden"))) inline
#else
#define QW_HOT_EXTERN
#endif

#define QW_PI 3.14159265358979323846
#define QW_DEG (QW_PI / 180.0)

static inline double qw_clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

static inline double qw_sq(double x) { return x * x; }

#endif
