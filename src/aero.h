// Blade flapping and aerodynamic drag, the stage (docs/model.md, "Aerodynamics"); the
// scalar entry points are in src/aero.c.
#ifndef QUADWIND_AERO_H
#define QUADWIND_AERO_H

#include "stage.h"

// forces (earth NED, N) and moments (body FRD, N m) of flapping and drag for the compiled model
// (src/aero.c; qw_aero_parts, quadwind.h, gives them apart)
void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double airspeed[3],
                    double force_e[3], double moment_b[3]);

// force (earth NED, N) and moment (body FRD, N m) of flapping (flap) and drag (drag) for the
// airspeed vk = V_e - V_w (earth NED) at attitude R (body to earth)
static inline __attribute__((always_inline)) void qs_aero(const qs_par* p, int flap, int drag,
                                                          qw_drag_moment moment,
                                                          const vd R[3][3], const vd vk[3],
                                                          vd force[3], vd mom[3]) {
  vd f0 = v1(0.0), f1 = v1(0.0), f2 = v1(0.0), m0 = v1(0.0), m1 = v1(0.0), m2 = v1(0.0);
  if (flap) {
    // F_hb = -k (V_kb x, V_kb y, 0), V_kb = R^T V_k; F_he = R F_hb (the z column meets
    // F_hb's 0: a signed zero at most, which the 0 + below absorbs)
    vd bx = R[0][0] * vk[0] + R[1][0] * vk[1] + R[2][0] * vk[2];
    vd by = R[0][1] * vk[0] + R[1][1] * vk[1] + R[2][1] * vk[2];
    vd hx = QP(p, neg_k_flap) * bx, hy = QP(p, neg_k_flap) * by;
    f0 = v1(0.0) + (R[0][0] * hx + R[0][1] * hy);
    f1 = v1(0.0) + (R[1][0] * hx + R[1][1] * hy);
    f2 = v1(0.0) + (R[2][0] * hx + R[2][1] * hy);
    m0 = v1(0.0) + QP(p, l_flap) * hy;      // M_hxb = l F_hyb
    m1 = v1(0.0) + QP(p, neg_l_flap) * hx;  // M_hyb = -l F_hxb
  }
  if (drag) {
    // q = 1/2 rho c S V^2; F = -q sgn(V) (f is never -0 here, so V = 0 leaves it as is)
    const vd q0 = QP(p, drag_k[0]) * vk[0] * vk[0], q1 = QP(p, drag_k[1]) * vk[1] * vk[1],
             q2 = QP(p, drag_k[2]) * vk[2] * vk[2];
    const vd z = v1(0.0);
    f0 = vsel(vk[0] < z, f0 + q0, f0 - q0);
    f1 = vsel(vk[1] < z, f1 + q1, f1 - q1);
    f2 = vsel(vk[2] < z, f2 + q2, f2 - q2);
    const vd arm = QP(p, arm);
    switch (moment) {
      case QW_DRAG_MOMENT_PAPER:
        m0 = m0 + q0 * arm;
        m1 = m1 + q1 * arm;
        m2 = m2 + q2 * arm;
        break;
      case QW_DRAG_MOMENT_SIGNED:  // (q arm) sgn(V); at V = 0, q = 0 and either sign adds +0
        m0 = vsel(vk[0] < z, m0 - q0 * arm, m0 + q0 * arm);
        m1 = vsel(vk[1] < z, m1 - q1 * arm, m1 + q1 * arm);
        m2 = vsel(vk[2] < z, m2 - q2 * arm, m2 + q2 * arm);
        break;
      case QW_DRAG_MOMENT_NONE:
        break;
    }
  }
  force[0] = f0;
  force[1] = f1;
  force[2] = f2;
  mom[0] = m0;
  mom[1] = m1;
  mom[2] = m2;
}

#endif
