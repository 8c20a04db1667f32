// Newton-Euler rigid body (docs/model.md, "Dynamics"): the scalar entry points of the stages
// qs_rotor_wrench and qs_body_deriv (src/rigid_body.h).
#include "rigid_body.h"

void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]) {
  const qs_ctx c = QS_CTX1(m);
  qs_rotor_wrench(&c, omega, U);
}

void qw_body_deriv(const qw_model* m, const qw_body* b, const double* omega,
                   const double wind[3], qw_body* db) {
  const qs_ctx c = QS_CTX1(m);
  double U[4];
  qs_rotor_wrench(&c, omega, U);
  qs_body_deriv(&c, b->x, U, wind, db->x);
}
