// quadwind internal helpers (not installed)
#ifndef QUADWIND_INTERNAL_H
#define QUADWIND_INTERNAL_H

#include <math.h>

#include "quadwind/quadwind.h"
#include "quadwind/wind.h"  // the wind pipeline (src/wind.c)

#define QW_PI 3.14159265358979323846
#define QW_DEG (QW_PI / 180.0)

static inline double qw_clamp(double x, double lo, double hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

static inline double qw_sq(double x) { return x * x; }

// y = R x
static inline void qw_mat_vec(const double R[3][3], const double x[3], double y[3]) {
  y[0] = R[0][0] * x[0] + R[0][1] * x[1] + R[0][2] * x[2];
  y[1] = R[1][0] * x[0] + R[1][1] * x[1] + R[1][2] * x[2];
  y[2] = R[2][0] * x[0] + R[2][1] * x[1] + R[2][2] * x[2];
}

// y = R^T x
static inline void qw_mat_tvec(const double R[3][3], const double x[3], double y[3]) {
  y[0] = R[0][0] * x[0] + R[1][0] * x[1] + R[2][0] * x[2];
  y[1] = R[0][1] * x[0] + R[1][1] * x[1] + R[2][1] * x[2];
  y[2] = R[0][2] * x[0] + R[1][2] * x[1] + R[2][2] * x[2];
}

// small dense linear algebra (src/linalg.c), row-major n x n
void qw_mat_mul_n(int n, const double* a, const double* b, double* c);
int qw_chol_n(int n, const double* a, double* l);  // clamps non-positive pivots; returns their count
int qw_lyap_n(int n, const double* a, const double* q, double* p);  // a p + p a^T + q = 0
// Gauss-Jordan with partial pivoting: a (n x n) x = b (n x k), x left in b, a destroyed;
// -1 if singular
int qw_solve_n(int n, int k, double* a, double* b);
// inv = a^-1 for n <= 8; -1 if singular
int qw_mat_inverse_n(int n, const double* a, double* inv);

// rotor thrust U1 and moments U2..U4 for the der.n_rotor rotor speeds omega
void qw_rotor_wrench(const qw_model* m, const double* omega, double U[4]);

// qw_body_deriv with the rotor wrench U given
void qw_body_deriv_u(const qw_model* m, const qw_body* b, const double U[4],
                     const double wind[3], qw_body* db);

// integrate the rigid body over one step of m->scn.dt with the der.n_rotor rotor speeds omega
void qw_integrate(const qw_model* m, const qw_data* d, const double* omega, qw_body* b);

#endif
