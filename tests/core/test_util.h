// Shared helpers of the core tests (header only; each test is one executable).
#ifndef QW_TEST_UTIL_H
#define QW_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "quadwind/quadwind.h"
#include "control.h"  // the engine stages and their entry points (src/)
#include "sensors.h"
#include "sim.h"

#define QWT_PI 3.14159265358979323846
#define QWT_DEG (QWT_PI / 180.0)

// |a - b| <= tol, with both values in the failure message
#define assert_near(a, b, tol)                                                              \
  do {                                                                                      \
    double qwt_a_ = (a), qwt_b_ = (b), qwt_t_ = (tol);                                      \
    if (!(fabs(qwt_a_ - qwt_b_) <= qwt_t_)) {                                               \
      print_error("%s = %.17g, expected %s = %.17g, |diff| %.3g > tol %.3g\n", #a, qwt_a_,  \
                  #b, qwt_b_, fabs(qwt_a_ - qwt_b_), qwt_t_);                               \
      fail();                                                                               \
    }                                                                                       \
  } while (0)

// |a - b| <= rel * |b|
#define assert_rel(a, b, rel)                                                               \
  do {                                                                                      \
    double qwt_a_ = (a), qwt_b_ = (b), qwt_r_ = (rel);                                      \
    if (!(fabs(qwt_a_ - qwt_b_) <= qwt_r_ * fabs(qwt_b_))) {                                \
      print_error("%s = %.17g, expected %s = %.17g, relative diff %.3g > %.3g\n", #a,       \
                  qwt_a_, #b, qwt_b_, fabs(qwt_a_ - qwt_b_) / fabs(qwt_b_), qwt_r_);        \
      fail();                                                                               \
    }                                                                                       \
  } while (0)

// a < b, a > b with values
#define assert_lt(a, b)                                                                     \
  do {                                                                                      \
    double qwt_a_ = (a), qwt_b_ = (b);                                                      \
    if (!(qwt_a_ < qwt_b_)) {                                                               \
      print_error("expected %s < %s, got %.9g vs %.9g\n", #a, #b, qwt_a_, qwt_b_);          \
      fail();                                                                               \
    }                                                                                       \
  } while (0)
#define assert_gt(a, b) assert_lt(b, a)

// apply "key=value" assignments to m, failing the test on any error
static inline void qwt_apply(qw_model* m, const char* const* sets) {
  char err[256];
  for (; sets && *sets; sets++) {
    if (qw_param_apply(m, *sets, err, sizeof err) != 0) {
      print_error("qw_param_apply(\"%s\"): %s\n", *sets, err);
      fail();
    }
  }
}

// compile, failing the test on error
static inline void qwt_compile(qw_model* m) {
  char key[96] = "", err[256] = "";
  if (qw_model_compile(m, key, sizeof key, err, sizeof err) != 0) {
    print_error("qw_model_compile: [%s] %s\n", key, err);
    fail();
  }
}

// default model, assignments applied, compiled
static inline qw_model qwt_model(const char* const* sets) {
  qw_model m = qw_model_default();
  qwt_apply(&m, sets);
  qwt_compile(&m);
  return m;
}

// run the whole scenario (duration / dt steps) collecting the window statistics;
// returns the divergence code (QW_OK if none)
static inline int qwt_run(const qw_model* m, uint64_t seed, qw_data* d, qw_stats* st) {
  qw_reset(m, d, seed);
  if (st) qw_stats_init(st);
  long n = lround(m->scenario.duration / m->scenario.dt);
  for (long i = 0; i < n; i++) {
    int rc = qw_step(m, d);
    if (rc) return rc;
    if (st) qw_stats_add(m, d, st);
  }
  return QW_OK;
}

// a x b
// the model's own controller from the true state and the reference at d->time to
// d->omega_cmd, in one call (the controller without the step around it)
static inline void qw_controller_update(const qw_model* m, qw_data* d) {
  qw_sensors_truth(m, d);
  qw_reference(&m->scenario, d->time, d->ref_pos, d->ref_vel);
  qw_command c;
  memset(&c, 0, sizeof c);
  qw_control_builtin(m, d, &c);
  qw_control_lower(m, d, &c, QW_CMD_ROTOR, &c);
  for (int i = 0; i < m->derived.n_rotor; i++) d->omega_cmd[i] = c.v[i];
}

// y = R^T x
static inline void qw_mat_tvec(const double R[3][3], const double x[3], double y[3]) {
  y[0] = R[0][0] * x[0] + R[1][0] * x[1] + R[2][0] * x[2];
  y[1] = R[0][1] * x[0] + R[1][1] * x[1] + R[2][1] * x[2];
  y[2] = R[0][2] * x[0] + R[1][2] * x[1] + R[2][2] * x[2];
}

static inline void qwt_mat_mul(double a[3][3], double b[3][3], double c[3][3]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      c[i][j] = 0.0;
      for (int k = 0; k < 3; k++) c[i][j] += a[i][k] * b[k][j];
    }
}

#endif
