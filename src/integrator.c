// Fixed-step integrators: RK4 (default), explicit Euler, and RK4 with
// Richardson extrapolation (order 5, the reference). docs/model.md, "Integration".
#include <math.h>
#include <string.h>

#include "internal.h"

#define NS 13  // state size: pos 3, vel 3, quat 4, rate 3

static inline void to_vec(const qw_body* b, double* x) { memcpy(x, b, sizeof(qw_body)); }
static inline void from_vec(const double* x, qw_body* b) { memcpy(b, x, sizeof(qw_body)); }

// derivative with the wind at stage time t and the stage's height
static void deriv(const qw_model* m, const qw_data* d, double t, const double* x,
                  const double U[4], double* dx) {
  qw_body b, db;
  from_vec(x, &b);
  double w[3];
  qw_wind_mean(m, t, -b.pos[2], w);
  if (d->turb_started)
    for (int i = 0; i < 3; i++) w[i] += d->turb_state[i];
  qw_body_deriv_u(m, &b, U, w, &db);
  to_vec(&db, dx);
}

static void rk4(const qw_model* m, const qw_data* d, double t, double h, double* x,
                const double U[4]) {
  double k1[NS], k2[NS], k3[NS], k4[NS], y[NS];
  deriv(m, d, t, x, U, k1);
  for (int i = 0; i < NS; i++) y[i] = x[i] + 0.5 * h * k1[i];
  deriv(m, d, t + 0.5 * h, y, U, k2);
  for (int i = 0; i < NS; i++) y[i] = x[i] + 0.5 * h * k2[i];
  deriv(m, d, t + 0.5 * h, y, U, k3);
  for (int i = 0; i < NS; i++) y[i] = x[i] + h * k3[i];
  deriv(m, d, t + h, y, U, k4);
  for (int i = 0; i < NS; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static void normalize_quat(double* x) {
  double* q = x + 6;
  double n = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] *= n;
}

void qw_integrate(const qw_model* m, const qw_data* d, const double omega[4], qw_body* b) {
  double U[4];
  qw_rotor_wrench(m, omega, U);
  double x[NS];
  double h = m->scn.dt, t = d->time;
  to_vec(b, x);
  switch (m->scn.integrator) {
    case QW_INT_EULER: {
      double dx[NS];
      deriv(m, d, t, x, U, dx);
      for (int i = 0; i < NS; i++) x[i] += h * dx[i];
      break;
    }
    case QW_INT_RK4_RICH: {
      double full[NS], half[NS];
      memcpy(full, x, sizeof full);
      memcpy(half, x, sizeof half);
      rk4(m, d, t, h, full, U);
      rk4(m, d, t, 0.5 * h, half, U);
      rk4(m, d, t + 0.5 * h, 0.5 * h, half, U);
      for (int i = 0; i < NS; i++) x[i] = half[i] + (half[i] - full[i]) / 15.0;
      break;
    }
    case QW_INT_RK4:
    default:
      rk4(m, d, t, h, x, U);
      break;
  }
  normalize_quat(x);
  from_vec(x, b);
}
