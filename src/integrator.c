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

// derivative with the wind at stage time t and the stage's height
static inline void deriv(const qw_model* m, const qw_data* d, double t, const state* x,
                         const double U[4], state* dx) {
  double w[3];
  qw_wind_stage(m, d, t, -x->b.pos[2], w);  // src/wind.c
  qw_body_deriv_u(m, &x->b, U, w, &dx->b);
}

static void rk4(const qw_model* m, const qw_data* d, double t, double h, state* x,
                const double U[4]) {
  state k1, k2, k3, k4, y;
  deriv(m, d, t, x, U, &k1);
  for (int i = 0; i < NS; i++) y.x[i] = x->x[i] + 0.5 * h * k1.x[i];
  deriv(m, d, t + 0.5 * h, &y, U, &k2);
  for (int i = 0; i < NS; i++) y.x[i] = x->x[i] + 0.5 * h * k2.x[i];
  deriv(m, d, t + 0.5 * h, &y, U, &k3);
  for (int i = 0; i < NS; i++) y.x[i] = x->x[i] + h * k3.x[i];
  deriv(m, d, t + h, &y, U, &k4);
  for (int i = 0; i < NS; i++)
    x->x[i] += h / 6.0 * (k1.x[i] + 2.0 * k2.x[i] + 2.0 * k3.x[i] + k4.x[i]);
}

static void normalize_quat(double* q) {
  double n = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] *= n;
}

void qw_integrate(const qw_model* m, const qw_data* d, const double* omega, qw_body* b) {
  double U[4];
  qw_rotor_wrench(m, omega, U);
  double h = m->scenario.dt, t = d->time;
  state x;
  x.b = *b;
  switch (m->scenario.integrator) {
    case QW_INT_EULER: {
      state dx;
      deriv(m, d, t, &x, U, &dx);
      for (int i = 0; i < NS; i++) x.x[i] += h * dx.x[i];
      break;
    }
    case QW_INT_RK4_RICH: {
      state full = x, half = x;
      rk4(m, d, t, h, &full, U);
      rk4(m, d, t, 0.5 * h, &half, U);
      rk4(m, d, t + 0.5 * h, 0.5 * h, &half, U);
      for (int i = 0; i < NS; i++) x.x[i] = half.x[i] + (half.x[i] - full.x[i]) / 15.0;
      break;
    }
    case QW_INT_RK4:
    default:
      rk4(m, d, t, h, &x, U);
      break;
  }
  normalize_quat(x.b.quat);
  *b = x.b;
}
