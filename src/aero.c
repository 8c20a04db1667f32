// Blade flapping and aerodynamic drag (docs/model.md, "Aerodynamics").
#include <math.h>

#include "internal.h"

// k: 1/2 rho c_drag area per axis
static inline void aero(const qw_model* m, const double k[3], const double R[3][3],
                        const double vk[3], double force_e[3], double moment_b[3]) {
  const qw_vehicle* v = &m->vehicle;
  double f0 = 0.0, f1 = 0.0, f2 = 0.0, m0 = 0.0, m1 = 0.0, m2 = 0.0;
  if (m->aero.flapping) {
    // F_hb = -k_flap (V_kb x, V_kb y, 0), V_kb = R^T V_k; F_he = R F_hb (the z column
    // meets F_hb's 0: a signed zero at most, which the 0.0 + below absorbs)
    double bx = R[0][0] * vk[0] + R[1][0] * vk[1] + R[2][0] * vk[2];
    double by = R[0][1] * vk[0] + R[1][1] * vk[1] + R[2][1] * vk[2];
    double hx = -v->k_flap * bx, hy = -v->k_flap * by;
    f0 = 0.0 + (R[0][0] * hx + R[0][1] * hy);
    f1 = 0.0 + (R[1][0] * hx + R[1][1] * hy);
    f2 = 0.0 + (R[2][0] * hx + R[2][1] * hy);
    m0 = 0.0 + v->l_flap * hy;   // M_hxb = l F_hyb
    m1 = 0.0 + -v->l_flap * hx;  // M_hyb = -l F_hxb
  }
  if (m->aero.drag) {
    // q = 1/2 rho c S V^2; F = -q sgn(V) (f is never -0 here, so V = 0 leaves it as is)
    double q0 = k[0] * vk[0] * vk[0], q1 = k[1] * vk[1] * vk[1], q2 = k[2] * vk[2] * vk[2];
    f0 = vk[0] < 0.0 ? f0 + q0 : f0 - q0;
    f1 = vk[1] < 0.0 ? f1 + q1 : f1 - q1;
    f2 = vk[2] < 0.0 ? f2 + q2 : f2 - q2;
    const double arm = v->arm;
    if (m->aero.drag_moment == QW_DRAG_MOMENT_PAPER) {
      m0 += q0 * arm;
      m1 += q1 * arm;
      m2 += q2 * arm;
    } else if (m->aero.drag_moment == QW_DRAG_MOMENT_SIGNED) {
      // (q arm) sgn(V); at V = 0, q = 0 and either sign adds +0
      m0 = vk[0] < 0.0 ? m0 - q0 * arm : m0 + q0 * arm;
      m1 = vk[1] < 0.0 ? m1 - q1 * arm : m1 + q1 * arm;
      m2 = vk[2] < 0.0 ? m2 - q2 * arm : m2 + q2 * arm;
    }
  }
  force_e[0] = f0;
  force_e[1] = f1;
  force_e[2] = f2;
  moment_b[0] = m0;
  moment_b[1] = m1;
  moment_b[2] = m2;
}

void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double vk[3],
                    double force_e[3], double moment_b[3]) {
  const qw_vehicle* v = &m->vehicle;
  double half_rho = 0.5 * m->env.rho, k[3];
  for (int i = 0; i < 3; i++) k[i] = half_rho * v->c_drag[i] * v->area[i];
  aero(m, k, R_be, vk, force_e, moment_b);
}

void qw_aero_parts(const qw_model* m, const qw_data* d, double flap[6], double drag[6]) {
  double R[3][3];
  qw_dcm_of_quat(d->body.quat, R);
  for (int i = 0; i < 6; i++) flap[i] = drag[i] = 0.0;
  qw_model one = *m;
  if (m->aero.flapping) {
    one.aero.drag = 0;
    qw_aero_forces(&one, (const double(*)[3])R, d->airspeed, flap, flap + 3);
    one.aero.drag = m->aero.drag;
  }
  if (m->aero.drag) {
    one.aero.flapping = 0;
    qw_aero_forces(&one, (const double(*)[3])R, d->airspeed, drag, drag + 3);
  }
}

QW_HOT_EXTERN void qw_aero_stage(const qw_model* m, const double R_be[3][3], const double vk[3],
                   double force_e[3], double moment_b[3]) {
  aero(m, m->derived.drag_k, R_be, vk, force_e, moment_b);
}
