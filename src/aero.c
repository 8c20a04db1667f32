// Blade flapping and aerodynamic drag (docs/model.md, "Aerodynamics").
#include <math.h>

#include "internal.h"

static inline double sgn(double x) { return (x > 0.0) - (x < 0.0); }

void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double vk[3],
                    double force_e[3], double moment_b[3]) {
  const qw_vehicle* v = &m->vehicle;
  force_e[0] = force_e[1] = force_e[2] = 0.0;
  moment_b[0] = moment_b[1] = moment_b[2] = 0.0;
  if (m->aero.flapping) {
    double vkb[3];
    qw_mat_tvec(R_be, vk, vkb);
    double fhb[3] = {-v->k_flap * vkb[0], -v->k_flap * vkb[1], 0.0};
    double fhe[3];
    qw_mat_vec(R_be, fhb, fhe);
    for (int i = 0; i < 3; i++) force_e[i] += fhe[i];
    moment_b[0] += v->l_flap * fhb[1];   // M_hxb = l F_hyb
    moment_b[1] += -v->l_flap * fhb[0];  // M_hyb = -l F_hxb
  }
  if (m->aero.drag) {
    double half_rho = 0.5 * m->env.rho;
    for (int i = 0; i < 3; i++) {
      double q = half_rho * v->c_drag[i] * v->area[i] * vk[i] * vk[i];
      force_e[i] -= q * sgn(vk[i]);
      if (m->aero.drag_moment == QW_DRAG_MOMENT_PAPER)
        moment_b[i] += q * v->arm;
      else if (m->aero.drag_moment == QW_DRAG_MOMENT_SIGNED)
        moment_b[i] += q * v->arm * sgn(vk[i]);
    }
  }
}
