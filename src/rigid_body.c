// Newton-Euler rigid body (docs/model.md, "Dynamics").
#include "internal.h"

QW_HOT_EXTERN void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]) {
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

QW_HOT_EXTERN void qw_body_deriv_u(const qw_model* m, const qw_body* b, const double U[4],
                     const double wind[3], qw_body* db) {
  const qw_derived* der = &m->derived;
  // the inputs read before db is written (db might alias them)
  const double v0 = b->vel[0], v1 = b->vel[1], v2 = b->vel[2];
  const double Q0 = b->quat[0], Q1 = b->quat[1], Q2 = b->quat[2], Q3 = b->quat[3];
  const double p = b->rate[0], q = b->rate[1], r = b->rate[2];
  double R[3][3];
  qw_dcm_of_quat(b->quat, R);  // shared by the aerodynamics and the dynamics

  double vk[3] = {v0 - wind[0], v1 - wind[1], v2 - wind[2]};
  double fa[3], ma[3];
  qw_aero_stage(m, (const double(*)[3])R, vk, fa, ma);

  // m dV_e/dt = R_e^b F_T + G + F_he + F_we, F_T = (0, 0, -U1)
  const double inv_m = der->inv_mass, nu = -U[0];
  const double a0 = (nu * R[0][2] + fa[0]) * inv_m;
  const double a1 = (nu * R[1][2] + fa[1]) * inv_m;
  const double a2 = (nu * R[2][2] + fa[2]) * inv_m + m->env.gravity;

  // J dw/dt = U + M_aero - w x (J w)
  const double* dJ = der->inertia_diff;
  const double* iJ = der->inv_inertia;
  const double e0 = (U[1] + ma[0] - dJ[0] * q * r) * iJ[0];
  const double e1 = (U[2] + ma[1] - dJ[1] * p * r) * iJ[1];
  const double e2 = (U[3] + ma[2] - dJ[2] * p * q) * iJ[2];

  // dq/dt = q (x) (0, w) / 2
  const double d0 = 0.5 * (-Q1 * p - Q2 * q - Q3 * r);
  const double d1 = 0.5 * (Q0 * p + Q2 * r - Q3 * q);
  const double d2 = 0.5 * (Q0 * q - Q1 * r + Q3 * p);
  const double d3 = 0.5 * (Q0 * r + Q1 * q - Q2 * p);

  db->pos[0] = v0;
  db->pos[1] = v1;
  db->pos[2] = v2;
  db->vel[0] = a0;
  db->vel[1] = a1;
  db->vel[2] = a2;
  db->quat[0] = d0;
  db->quat[1] = d1;
  db->quat[2] = d2;
  db->quat[3] = d3;
  db->rate[0] = e0;
  db->rate[1] = e1;
  db->rate[2] = e2;
}
