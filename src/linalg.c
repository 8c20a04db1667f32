// Small dense linear algebra, row-major n x n (docs/wind.md, "Discretisation";
// docs/model.md, "Rotors and mixer"): products, the matrix exponential, Van Loan's
// integral, Cholesky, the Lyapunov equation and Gauss-Jordan elimination.
#include <math.h>
#include <string.h>

#include "internal.h"

void qw_mat_mul_n(int n, const double* a, const double* b, double* c) {
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = 0.0;
      for (int k = 0; k < n; k++) s += a[i * n + k] * b[k * n + j];
      c[i * n + j] = s;
    }
}

static double norm_inf(int n, const double* a) {
  double m = 0.0;
  for (int i = 0; i < n; i++) {
    double s = 0.0;
    for (int j = 0; j < n; j++) s += fabs(a[i * n + j]);
    if (s > m) m = s;
  }
  return m;
}

void qw_expm(int n, const double* a, double* e) {
  if (n < 1 || n > 8) return;  // the filters are at most 4 states; scratch is 8 x 8
  double s[64] = {0.0}, term[64] = {0.0}, tmp[64] = {0.0};
  double nrm = norm_inf(n, a);
  int sq = 0;
  double scale = 1.0;
  while (nrm * scale > 0.5 && sq < 60) {
    scale *= 0.5;
    sq++;
  }
  // Taylor series of exp(scale A) until the terms stop mattering
  for (int i = 0; i < n * n; i++) {
    s[i] = (i % (n + 1)) == 0 ? 1.0 : 0.0;
    term[i] = s[i];
  }
  for (int k = 1; k <= 30; k++) {
    qw_mat_mul_n(n, term, a, tmp);
    double f = scale / k, tn = 0.0;
    for (int i = 0; i < n * n; i++) {
      term[i] = tmp[i] * f;
      s[i] += term[i];
    }
    tn = norm_inf(n, term);
    if (tn <= 1e-18 * norm_inf(n, s)) break;
  }
  for (int k = 0; k < sq; k++) {
    qw_mat_mul_n(n, s, s, tmp);
    memcpy(s, tmp, sizeof(double) * (size_t)(n * n));
  }
  memcpy(e, s, sizeof(double) * (size_t)(n * n));
}

void qw_van_loan(int n, const double* a, const double* bwb, double dt, double* phi, double* qd) {
  // M = [[-A, BWB^T], [0, A^T]] dt; exp(M) = [[., F12], [0, F22]]:
  // phi = F22^T, qd = phi F12
  int m = 2 * n;
  double M[64], E[64] = {0.0};
  memset(M, 0, sizeof M);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      M[i * m + j] = -a[i * n + j] * dt;
      M[i * m + n + j] = bwb[i * n + j] * dt;
      M[(n + i) * m + n + j] = a[j * n + i] * dt;
    }
  qw_expm(m, M, E);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) phi[i * n + j] = E[(n + j) * m + n + i];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = 0.0;
      for (int k = 0; k < n; k++) s += phi[i * n + k] * E[k * m + n + j];
      qd[i * n + j] = s;
    }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < i; j++) qd[i * n + j] = qd[j * n + i] = 0.5 * (qd[i * n + j] + qd[j * n + i]);
}

int qw_solve_n(int n, int k, double* a, double* b) {
  for (int c = 0; c < n; c++) {
    int piv = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(a[r * n + c]) > fabs(a[piv * n + c])) piv = r;
    if (fabs(a[piv * n + c]) < 1e-300) return -1;
    if (piv != c) {
      for (int j = 0; j < n; j++) {
        double t = a[c * n + j];
        a[c * n + j] = a[piv * n + j];
        a[piv * n + j] = t;
      }
      for (int j = 0; j < k; j++) {
        double t = b[c * k + j];
        b[c * k + j] = b[piv * k + j];
        b[piv * k + j] = t;
      }
    }
    double f = 1.0 / a[c * n + c];
    for (int j = 0; j < n; j++) a[c * n + j] *= f;
    for (int j = 0; j < k; j++) b[c * k + j] *= f;
    for (int r = 0; r < n; r++)
      if (r != c) {
        double g = a[r * n + c];
        for (int j = 0; j < n; j++) a[r * n + j] -= g * a[c * n + j];
        for (int j = 0; j < k; j++) b[r * k + j] -= g * b[c * k + j];
      }
  }
  return 0;
}

int qw_mat_inverse_n(int n, const double* a, double* inv) {
  if (n < 1 || n > 8) return -1;
  double w[64] = {0.0};
  for (int i = 0; i < n * n; i++) {
    w[i] = a[i];
    inv[i] = (i % (n + 1)) == 0 ? 1.0 : 0.0;
  }
  return qw_solve_n(n, n, w, inv);
}

int qw_chol_n(int n, const double* a, double* l) {
  int clamped = 0;
  double dmax = 0.0;
  for (int i = 0; i < n; i++)
    if (a[i * n + i] > dmax) dmax = a[i * n + i];
  for (int i = 0; i < n * n; i++) l[i] = 0.0;
  for (int j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (int k = 0; k < j; k++) d -= l[j * n + k] * l[j * n + k];
    // a pivot lost to rounding (a direction with next to no noise): no noise there
    if (!(d > 1e-15 * dmax)) {
      clamped++;
      continue;
    }
    double ljj = sqrt(d);
    l[j * n + j] = ljj;
    for (int i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (int k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
      l[i * n + j] = s / ljj;
    }
  }
  return clamped;
}

int qw_lyap_n(int n, const double* a, const double* q, double* p) {
  // (I (x) A + A (x) I) vec(P) = -vec(Q)
  if (n < 1 || n > 4) return -1;  // scratch below is sized for n <= 4
  int N = n * n;
  double M[16 * 16] = {0.0}, x[16] = {0.0};
  for (int r = 0; r < N; r++) {
    int i = r / n, j = r % n;  // unknown P[i][j] is column r
    for (int c = 0; c < N; c++) M[r * N + c] = 0.0;
    for (int k = 0; k < n; k++) {
      M[r * N + k * n + j] += a[i * n + k];  // (A P)_ij = A_ik P_kj
      M[r * N + i * n + k] += a[j * n + k];  // (P A^T)_ij = P_ik A_jk
    }
    x[r] = -q[i * n + j];
  }
  if (qw_solve_n(N, 1, M, x)) return -1;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) p[i * n + j] = 0.5 * (x[i * n + j] + x[j * n + i]);
  return 0;
}
