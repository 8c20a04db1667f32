// Attitude: the paper's R_b^e (earth to body, ZYX: yaw psi, pitch theta, roll gamma)
// and the body-to-earth quaternion the state is kept in.
#include "test_util.h"

// R_b^e = R1(roll) R2(pitch) R3(yaw), elementary frame rotations, built here
static void paper_dcm(double roll, double pitch, double yaw, double R[3][3]) {
  double c3 = cos(yaw), s3 = sin(yaw), c2 = cos(pitch), s2 = sin(pitch), c1 = cos(roll),
         s1 = sin(roll);
  double R3[3][3] = {{c3, s3, 0}, {-s3, c3, 0}, {0, 0, 1}};
  double R2[3][3] = {{c2, 0, -s2}, {0, 1, 0}, {s2, 0, c2}};
  double R1[3][3] = {{1, 0, 0}, {0, c1, s1}, {0, -s1, c1}};
  double t[3][3];
  qwt_mat_mul(R2, R3, t);
  qwt_mat_mul(R1, t, R);
}

#define NA 9
static const double angles[NA] = {-3.0, -2.2, -1.3, -0.4, 0.0, 0.25, 1.1, 2.0, 3.1};
static const double pitches[7] = {-1.5, -1.0, -0.3, 0.0, 0.4, 1.2, 1.5};

// the library's R_b^e is the paper's matrix
static void test_dcm_is_paper_matrix(void** state) {
  (void)state;
  for (int i = 0; i < NA; i++)
    for (int j = 0; j < 7; j++)
      for (int k = 0; k < NA; k++) {
        double A[3][3], B[3][3];
        qw_dcm_earth_to_body(angles[i], pitches[j], angles[k], A);
        paper_dcm(angles[i], pitches[j], angles[k], B);
        for (int r = 0; r < 3; r++)
          for (int c = 0; c < 3; c++) assert_near(A[r][c], B[r][c], 1e-15);
      }
}

// quaternion -> DCM (body to earth) is the transpose of R_b^e
static void test_quat_dcm_is_transpose(void** state) {
  (void)state;
  for (int i = 0; i < NA; i++)
    for (int j = 0; j < 7; j++)
      for (int k = 0; k < NA; k++) {
        double q[4], Rbe[3][3], Reb[3][3];
        qw_quat_from_euler(angles[i], pitches[j], angles[k], q);
        assert_near(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15);
        qw_quat_to_dcm(q, Rbe);
        qw_dcm_earth_to_body(angles[i], pitches[j], angles[k], Reb);
        for (int r = 0; r < 3; r++)
          for (int c = 0; c < 3; c++) assert_near(Rbe[r][c], Reb[c][r], 1e-15);
      }
}

// both matrices orthonormal with det +1
static void test_orthonormal(void** state) {
  (void)state;
  for (int i = 0; i < NA; i++)
    for (int j = 0; j < 7; j++)
      for (int k = 0; k < NA; k++) {
        double R[2][3][3], q[4];
        qw_dcm_earth_to_body(angles[i], pitches[j], angles[k], R[0]);
        qw_quat_from_euler(angles[i], pitches[j], angles[k], q);
        qw_quat_to_dcm(q, R[1]);
        for (int m = 0; m < 2; m++) {
          for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
              double dot = 0.0;
              for (int l = 0; l < 3; l++) dot += R[m][r][l] * R[m][c][l];
              assert_near(dot, r == c ? 1.0 : 0.0, 4e-15);
            }
          double (*M)[3] = R[m];
          double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                       M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                       M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
          assert_near(det, 1.0, 1e-14);
        }
      }
}

// Euler -> quaternion -> Euler recovers the angles (|pitch| < 90 deg)
static void test_euler_round_trip(void** state) {
  (void)state;
  for (int i = 0; i < NA; i++)
    for (int j = 0; j < 7; j++)
      for (int k = 0; k < NA; k++) {
        double q[4], e[3];
        qw_quat_from_euler(angles[i], pitches[j], angles[k], q);
        qw_quat_to_euler(q, e);
        // near the pole the conditioning is 1/cos(pitch)
        double tol = 1e-13 / cos(pitches[j]);
        assert_near(e[0], angles[i], tol);
        assert_near(e[1], pitches[j], 1e-7);  // asin near +-1 loses half the digits
        assert_near(e[2], angles[k], tol);
      }
}

// the sign conventions: positive pitch raises the nose (earth -z), positive roll
// lowers the right side, positive yaw turns the nose from north to east
static void test_sign_conventions(void** state) {
  (void)state;
  double q[4], R[3][3];
  qw_quat_from_euler(0.0, 0.3, 0.0, q);
  qw_quat_to_dcm(q, R);  // columns: body axes in earth
  assert_near(R[2][0], -sin(0.3), 1e-15);  // nose up
  qw_quat_from_euler(0.3, 0.0, 0.0, q);
  qw_quat_to_dcm(q, R);
  assert_near(R[2][1], sin(0.3), 1e-15);  // right side (body y) down
  qw_quat_from_euler(0.0, 0.0, 0.3, q);
  qw_quat_to_dcm(q, R);
  assert_near(R[1][0], sin(0.3), 1e-15);  // nose toward east
  // zero angles: the identity quaternion
  qw_quat_from_euler(0.0, 0.0, 0.0, q);
  assert_true(q[0] == 1.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dcm_is_paper_matrix), cmocka_unit_test(test_quat_dcm_is_transpose),
      cmocka_unit_test(test_orthonormal),         cmocka_unit_test(test_euler_round_trip),
      cmocka_unit_test(test_sign_conventions),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
