// Geometric tracking control on SE(3), the stage (Lee, Leok and McClamroch 2010;
// docs/controllers.md, "SE(3) geometric tracking"). NED/FRD as the paper: e3 down, thrust
// along -b3. No transcendental function of a lane: the same bits at every width.
#ifndef QUADWIND_CONTROL_SE3_H
#define QUADWIND_CONTROL_SE3_H

#include "rigid_body.h"

// the wrench that tracks the reference at d->time from d->sensed (src/control_se3.c)
void qw_se3_update(const qw_model* m, qw_data* d, double wrench[4]);

static inline void qs_cross(const vd a[3], const vd b[3], vd c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline vd qs_norm3(const vd a[3]) { return vsqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// the wrench (thrust N, moments body FRD N m) that tracks the reference position, velocity and
// acceleration (earth NED) from the controller's view of the state y
QS_SOMETIMES void qs_se3(const qs_ctx* c, const qs_sensed* y, const double ref_pos[3],
                          const double ref_vel[3], const double ref_acc[3], vd wrench[4]) {
  const qs_par* p = c->p;
  const vd mass = QP(p, mass);
  vd R[3][3];
  qs_dcm(y->quat, R);
  // A = -m kx ex - m kv ev - m g e3 + m ad: the thrust vector wanted, earth NED
  vd A[3];
  for (int i = 0; i < 3; i++) {
    const vd ex = y->pos[i] - v1(ref_pos[i]), ev = y->vel[i] - v1(ref_vel[i]);
    A[i] = mass * (-QP(p, se3_kx[i]) * ex - QP(p, se3_kv[i]) * ev + v1(ref_acc[i]));
  }
  A[2] = A[2] - mass * QP(p, gravity);
  // b3d = -A/|A| (the current b3 if A vanishes); b1d from the yaw command
  vd b3d[3], b2d[3], b1d[3];
  const vd cy[3] = {QP(p, cos_yaw), QP(p, sin_yaw), v1(0.0)};
  const vd na = qs_norm3(A);
  const vi big = na > v1(1e-9);
  for (int i = 0; i < 3; i++) b3d[i] = vsel(big, -A[i] / na, R[i][2]);
  qs_cross(b3d, cy, b2d);
  vd n2 = qs_norm3(b2d);
  const vi along = n2 < v1(1e-9);
  if (vany(along)) {  // heading along b3d: keep the current b1's
    const vd b1[3] = {R[0][0], R[1][0], R[2][0]};
    vd alt[3];
    qs_cross(b3d, b1, alt);
    const vd n2a = qs_norm3(alt);
    for (int i = 0; i < 3; i++) b2d[i] = vsel(along, alt[i], b2d[i]);
    n2 = vsel(along, n2a, n2);
  }
  for (int i = 0; i < 3; i++) b2d[i] = b2d[i] / n2;
  qs_cross(b2d, b3d, b1d);
  const vd* Rd[3] = {b1d, b2d, b3d};  // Rd[col][row]: the columns b1d, b2d, b3d
  // f = -A . R e3
  wrench[0] = -(A[0] * R[0][2] + A[1] * R[1][2] + A[2] * R[2][2]);
  // eR = vee(Rd^T R - R^T Rd) / 2; with Wd = 0, eW = W
  vd E[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) E[i][j] = Rd[i][0] * R[0][j] + Rd[i][1] * R[1][j] + Rd[i][2] * R[2][j];
  const vd eR[3] = {v1(0.5) * (E[2][1] - E[1][2]), v1(0.5) * (E[0][2] - E[2][0]),
                    v1(0.5) * (E[1][0] - E[0][1])};
  const vd* W = y->rate;
  vd JW[3], WJW[3];
  for (int i = 0; i < 3; i++) JW[i] = QP(p, inertia[i]) * W[i];
  qs_cross(W, JW, WJW);
  // M = -kR J eR - kW J eW + W x J W
  for (int i = 0; i < 3; i++)
    wrench[i + 1] = -QP(p, inertia[i]) * (QP(p, se3_kr[i]) * eR[i] + QP(p, se3_kw[i]) * W[i]) + WJW[i];
}

#endif
