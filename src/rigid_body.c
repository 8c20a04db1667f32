// Newton-Euler rigid body (docs/model.md, "Dynamics").
#include "internal.h"

void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]) {
  const qw_derived* der = &m->derived;
  const int n = der->n_rotor;
  if (n == 4) {  // fixed trip counts: the quad's loops unrolled
    double q[4];
    for (int i = 0; i < 4; i++) q[i] = omega[i] * omega[i];
    for (int k = 0; k < 4; k++)
      U[k] = der->mix[k][0] * q[0] + der->mix[k][1] * q[1] + der->mix[k][2] * q[2] +
             der->mix[k][3] * q[3];
    return;
  }
  double w2[QW_ROTOR_MAX];
  w2[0] = omega[0] * omega[0];  // n >= 4 (qw_model_compile)
  for (int i = 1; i < n; i++) w2[i] = omega[i] * omega[i];
  for (int k = 0; k < 4; k++) {
    double s = der->mix[k][0] * w2[0];
    for (int i = 1; i < n; i++) s += der->mix[k][i] * w2[i];
    U[k] = s;
  }
}

void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db) {
  double U[4];
  qw_rotor_wrench(m, omega, U);
  qw_body_deriv_u(m, b, U, wind, db);
}

void qw_body_deriv_u(const qw_model* m, const qw_body* b, const double U[4],
                     const double wind[3], qw_body* db) {
  const qw_derived* der = &m->derived;
  double R[3][3];
  qw_dcm_of_quat(b->quat, R);  // shared by the aerodynamics and the dynamics

  double vk[3] = {b->vel[0] - wind[0], b->vel[1] - wind[1], b->vel[2] - wind[2]};
  double fa[3], ma[3];
  qw_aero_stage(m, (const double(*)[3])R, vk, fa, ma);

  // m dV_e/dt = R_e^b F_T + G + F_he + F_we, F_T = (0, 0, -U1)
  const double inv_m = der->inv_mass, nu = -U[0];
  db->pos[0] = b->vel[0];
  db->pos[1] = b->vel[1];
  db->pos[2] = b->vel[2];
  db->vel[0] = (nu * R[0][2] + fa[0]) * inv_m;
  db->vel[1] = (nu * R[1][2] + fa[1]) * inv_m;
  db->vel[2] = (nu * R[2][2] + fa[2]) * inv_m + m->env.gravity;

  // J dw/dt = U + M_aero - w x (J w)
  double p = b->rate[0], q = b->rate[1], r = b->rate[2];
  const double* dJ = der->inertia_diff;
  const double* iJ = der->inv_inertia;
  db->rate[0] = (U[1] + ma[0] - dJ[0] * q * r) * iJ[0];
  db->rate[1] = (U[2] + ma[1] - dJ[1] * p * r) * iJ[1];
  db->rate[2] = (U[3] + ma[2] - dJ[2] * p * q) * iJ[2];

  // dq/dt = q (x) (0, w) / 2
  const double* Q = b->quat;
  db->quat[0] = 0.5 * (-Q[1] * p - Q[2] * q - Q[3] * r);
  db->quat[1] = 0.5 * (Q[0] * p + Q[2] * r - Q[3] * q);
  db->quat[2] = 0.5 * (Q[0] * q - Q[1] * r + Q[3] * p);
  db->quat[3] = 0.5 * (Q[0] * r + Q[1] * q - Q[2] * p);
}
