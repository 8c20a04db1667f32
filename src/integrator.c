// Fixed-step integrators: RK4 (default), explicit Euler, and RK4 with
// Richardson extrapolation (order 5, the reference). docs/model.md, "Integration".
#include <math.h>

#include "internal.h"

#define NS 13  // state size: pos 3, vel 3, quat 4, rate 3

// the rigid-body state seen as one vector
typedef union state {
  qw_body b;
  double x[NS];
} state;

// derivative with the wind at stage time t and the stage's height (the step's wind plan
// p, where it holds, in place of the time)
QW_ALWAYS_INLINE static inline void deriv(const qw_model* m, const qw_data* d,
                                          const qw_wind_plan* p, double t, const state* x,
                                          const double U[4], state* dx) {
  double w[3];
  if (p && p->fixed)
    qw_wind_stage_planned(m, d, p, -x->b.pos[2], w);  // src/wind.c
  else
    qw_wind_stage(m, d, t, -x->b.pos[2], w);
  qw_body_deriv_u(m, &x->b, U, w, &dx->b);
}

static void rk4(const qw_model* m, const qw_data* d, const qw_wind_plan* p, double t, double h,
                state* x, const double U[4]) {
  // k1 + 2 k2 + 2 k3 + k4 summed as the stages come, in that order
  state k, y, s;
  const double hh = 0.5 * h;
  deriv(m, d, p, t, x, U, &k);
  for (int i = 0; i < NS; i++) {
    s.x[i] = k.x[i];
    y.x[i] = x->x[i] + hh * k.x[i];
  }
  deriv(m, d, p, t + hh, &y, U, &k);
  for (int i = 0; i < NS; i++) {
    s.x[i] += 2.0 * k.x[i];
    y.x[i] = x->x[i] + hh * k.x[i];
  }
  deriv(m, d, p, t + hh, &y, U, &k);
  for (int i = 0; i < NS; i++) {
    s.x[i] += 2.0 * k.x[i];
    y.x[i] = x->x[i] + h * k.x[i];
  }
  deriv(m, d, p, t + h, &y, U, &k);
  const double h6 = h / 6.0;
  for (int i = 0; i < NS; i++) x->x[i] += h6 * (s.x[i] + k.x[i]);
}

static void normalize_quat(double* q) {
  double n = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] *= n;
}

void qw_integrate(const qw_model* m, const qw_data* d, const double* omega, qw_body* b) {
  double U[4];
  qw_rotor_wrench(m, omega, U);
  double h = m->scenario.dt, t = d->time;
  qw_wind_plan p;
  if (m->scenario.integrator == QW_INT_RK4) {  // the default: the state stepped in place
    qw_wind_plan_step(m, t, t + h, &p);  // the stages' times: t, t + h/2, t + h
    state* xs = (state*)b;
    rk4(m, d, &p, t, h, xs, U);
    normalize_quat(xs->b.quat);
    return;
  }
  state x;
  x.b = *b;
  switch (m->scenario.integrator) {
    case QW_INT_EULER: {
      state dx;
      qw_wind_plan_step(m, t, t, &p);
      deriv(m, d, &p, t, &x, U, &dx);
      for (int i = 0; i < NS; i++) x.x[i] += h * dx.x[i];
      break;
    }
    case QW_INT_RK4_RICH: {
      state full = x, half = x;
      rk4(m, d, NULL, t, h, &full, U);
      rk4(m, d, NULL, t, 0.5 * h, &half, U);
      rk4(m, d, NULL, t + 0.5 * h, 0.5 * h, &half, U);
      for (int i = 0; i < NS; i++) x.x[i] = half.x[i] + (half.x[i] - full.x[i]) / 15.0;
      break;
    }
    case QW_INT_RK4:
    default:
      qw_wind_plan_step(m, t, t + h, &p);  // the stages' times: t, t + h/2, t + h
      rk4(m, d, &p, t, h, &x, U);
      break;
  }
  normalize_quat(x.b.quat);
  *b = x.b;
}
