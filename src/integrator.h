// Fixed-step integrators, the stage (docs/model.md, "Integration"): RK4 (default), explicit
// Euler, and RK4 with Richardson extrapolation (order 5, the reference); qw_step (src/sim.c)
// and the batch's kernel (src/batch/batch_kernel.h) call qs_integrate.
#ifndef QUADWIND_INTEGRATOR_H
#define QUADWIND_INTEGRATOR_H

#include "rigid_body.h"
#include "wind/wind_stage.h"

// what a step's derivatives share: the rotor wrench held over the step, the shear's log
// cache, the wind held over the step, the mean wind's plan, the step's start time (for the
// gridded field) and whether the field blows
typedef struct qs_step_in {
  vd U[4];
  const vd* lc;    // [3]
  const vd* held;  // [3]
  int held_live;
  const qs_wplan* plan;
  double t;
  int field;
} qs_step_in;

// the derivative at stage st of the step, time ts (the stage's mean wind at the point of x;
// field: the gridded field's too)
static inline __attribute__((always_inline)) void qs_deriv(const qs_ctx* c, const qs_step_in* in,
                                                           const qs_wstage* st, const int field,
                                                           double ts, const vd x[QS_NX],
                                                           vd dx[QS_NX]) {
  vd w[3], fw[3];
  if (field) (void)qs_field_wind(c, x, ts, fw);
  qs_stage_wind(c, st, -x[2], in->lc, in->held_live, in->held, field ? fw : NULL, w);
  qs_body_deriv(c, x, in->U, w, dx);
}

// one RK4 step of h in place, the mean wind of plan call k (k1 + 2 k2 + 2 k3 + k4 summed as the
// stages come, in that order); field: the gridded field blows (a constant in each copy)
static inline __attribute__((always_inline)) void qs_rk4_body(const qs_ctx* c, const qs_step_in* in,
                                                              int call, double h, vd x[QS_NX],
                                                              const int field) {
  const qs_wplan* pl = in->plan;
  const qs_wstage* st[3] = {&pl->one, &pl->one, &pl->one};
  if (!pl->fixed) st[0] = &pl->at[call][0], st[1] = &pl->at[call][1], st[2] = &pl->at[call][2];
  const double t0 = call == 2 ? in->t + h : in->t;  // Richardson's second half from t + h/2
  vd k[QS_NX], y[QS_NX], s[QS_NX];
  const vd hh = v1(0.5 * h), hf = v1(h), two = v1(2.0);
  qs_deriv(c, in, st[0], field, t0, x, k);
  for (int i = 0; i < QS_NX; i++) {
    s[i] = k[i];
    y[i] = x[i] + hh * k[i];
  }
  qs_deriv(c, in, st[1], field, t0 + 0.5 * h, y, k);
  for (int i = 0; i < QS_NX; i++) {
    s[i] = s[i] + two * k[i];
    y[i] = x[i] + hh * k[i];
  }
  qs_deriv(c, in, st[1], field, t0 + 0.5 * h, y, k);
  for (int i = 0; i < QS_NX; i++) {
    s[i] = s[i] + two * k[i];
    y[i] = x[i] + hf * k[i];
  }
  qs_deriv(c, in, st[2], field, t0 + h, y, k);
  const vd h6 = v1(h / 6.0);
  for (int i = 0; i < QS_NX; i++) x[i] = x[i] + h6 * (s[i] + k[i]);
}

// the two copies, without and with the field
// (out of line for one vehicle: the step around it keeps its registers)
#if QW_W == 1
#define QS_RK4_INLINE __attribute__((noinline))
#else
#define QS_RK4_INLINE inline __attribute__((always_inline))
#endif
static QS_RK4_INLINE void qs_rk4(const qs_ctx* c, const qs_step_in* in, int call, double h,
                                 vd x[QS_NX]) {
  qs_rk4_body(c, in, call, h, x, 0);
}
static QS_RK4_INLINE void qs_rk4_field(const qs_ctx* c, const qs_step_in* in, int call, double h,
                                       vd x[QS_NX]) {
  qs_rk4_body(c, in, call, h, x, 1);
}

static inline __attribute__((always_inline)) void qs_normalize_quat(vd q[4]) {
  const vd n = v1(1.0) / vsqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] = q[i] * n;
}

// the state x over one step of scenario.dt with the step's inputs (the plan from the step's
// start, qs_wind_plan)
static inline __attribute__((always_inline)) void qs_integrate(const qs_ctx* c, const qs_step_in* in,
                                                               vd x[QS_NX]) {
  const double h = c->m->scenario.dt;
  switch (c->m->scenario.integrator) {
    case QW_INT_RK4:
      if (in->field) qs_rk4_field(c, in, 0, h, x);
      else qs_rk4(c, in, 0, h, x);
      break;
    case QW_INT_EULER: {
      vd dx[QS_NX];
      const qs_wstage* st = in->plan->fixed ? &in->plan->one : &in->plan->at[0][0];
      if (in->field) qs_deriv(c, in, st, 1, in->t, x, dx);
      else qs_deriv(c, in, st, 0, in->t, x, dx);
      for (int i = 0; i < QS_NX; i++) x[i] = x[i] + v1(h) * dx[i];
      break;
    }
    case QW_INT_RK4_RICH: {
      vd full[QS_NX], half[QS_NX];
      for (int i = 0; i < QS_NX; i++) full[i] = half[i] = x[i];
      void (*rk4)(const qs_ctx*, const qs_step_in*, int, double, vd*) = in->field ? qs_rk4_field : qs_rk4;
      rk4(c, in, 0, h, full);
      rk4(c, in, 1, 0.5 * h, half);
      rk4(c, in, 2, 0.5 * h, half);
      for (int i = 0; i < QS_NX; i++) x[i] = half[i] + (half[i] - full[i]) / v1(15.0);
      break;
    }
  }
  qs_normalize_quat(x + 6);
}

#endif
