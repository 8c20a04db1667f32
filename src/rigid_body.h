// The Newton-Euler rigid body and the rotors' wrench, the stages (docs/model.md, "Dynamics");
// the scalar entry points are in src/rigid_body.c.
#ifndef QUADWIND_RIGID_BODY_H
#define QUADWIND_RIGID_BODY_H

#include "aero.h"
#include "rotation.h"

// rotor thrust U1 and moments U2..U4 for the derived.n_rotor rotor speeds omega, and the
// state derivative of the rigid body under them and wind w (src/rigid_body.c)
void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]);
void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db);

// U1 (thrust, N) and U2..U4 (moments, body FRD, N m) of n rotor speeds om: U = B om^2
static inline __attribute__((always_inline)) void qs_rotor_wrench_n(const qs_par* p, const int n,
                                                                    const vd* om, vd U[4]) {
  vd w2[QW_ROTOR_MAX];
  w2[0] = om[0] * om[0];  // NOLINT(clang-analyzer-core.UndefinedBinaryOperatorResult): n >= 4 speeds set
  for (int i = 1; i < n; i++) w2[i] = om[i] * om[i];
  for (int k = 0; k < 4; k++) {
    vd s = QP(p, mix[k][0]) * w2[0];
    for (int i = 1; i < n; i++) s = s + QP(p, mix[k][i]) * w2[i];
    U[k] = s;
  }
}

// the same for the model's rotor count (the quad's loops unrolled: a constant count)
static inline __attribute__((always_inline)) void qs_rotor_wrench(const qs_ctx* c, const vd* om,
                                                                  vd U[4]) {
  if (c->nr == 4)
    qs_rotor_wrench_n(c->p, 4, om, U);
  else
    qs_rotor_wrench_n(c->p, c->nr, om, U);
}

// the state derivative dx of x under the rotor wrench U and the wind w (earth NED): the body's
// motion with flapping and drag from the airspeed x.vel - w (x is read before dx is written)
static inline __attribute__((always_inline)) void qs_body_deriv(const qs_ctx* c, const vd x[QS_NX],
                                                                const vd U[4], const vd w[3],
                                                                vd dx[QS_NX]) {
  const qs_par* p = c->p;
  const qw_aero* ae = &c->m->aero;
  const vd v0 = x[3], v1_ = x[4], v2 = x[5];
  const vd Q[4] = {x[6], x[7], x[8], x[9]};
  const vd pr = x[10], qr = x[11], rr = x[12];
  vd R[3][3];
  qs_dcm(Q, R);  // shared by the aerodynamics and the dynamics

  vd vk[3] = {v0 - w[0], v1_ - w[1], v2 - w[2]};
  vd fa[3], ma[3];
  qs_aero(p, ae->flapping, ae->drag, ae->drag_moment, (const vd(*)[3])R, vk, fa, ma);

  // m dV_e/dt = R_e^b F_T + G + F_he + F_we, F_T = (0, 0, -U1)
  const vd inv_m = QP(p, inv_mass), nu = -U[0];
  const vd a0 = (nu * R[0][2] + fa[0]) * inv_m;
  const vd a1 = (nu * R[1][2] + fa[1]) * inv_m;
  const vd a2 = (nu * R[2][2] + fa[2]) * inv_m + QP(p, gravity);

  // J dw/dt = U + M_aero - w x (J w)
  const vd e0 = (U[1] + ma[0] - QP(p, inertia_diff[0]) * qr * rr) * QP(p, inv_inertia[0]);
  const vd e1 = (U[2] + ma[1] - QP(p, inertia_diff[1]) * pr * rr) * QP(p, inv_inertia[1]);
  const vd e2 = (U[3] + ma[2] - QP(p, inertia_diff[2]) * pr * qr) * QP(p, inv_inertia[2]);

  // dq/dt = q (x) (0, w) / 2
  const vd h = v1(0.5);
  const vd d0 = h * (-Q[1] * pr - Q[2] * qr - Q[3] * rr);
  const vd d1 = h * (Q[0] * pr + Q[2] * rr - Q[3] * qr);
  const vd d2 = h * (Q[0] * qr - Q[1] * rr + Q[3] * pr);
  const vd d3 = h * (Q[0] * rr + Q[1] * qr - Q[2] * pr);

  dx[0] = v0;
  dx[1] = v1_;
  dx[2] = v2;
  dx[3] = a0;
  dx[4] = a1;
  dx[5] = a2;
  dx[6] = d0;
  dx[7] = d1;
  dx[8] = d2;
  dx[9] = d3;
  dx[10] = e0;
  dx[11] = e1;
  dx[12] = e2;
}

#endif
