// The mixer: [U1 U2 U3 U4] = mix * omega^2 from the rotor geometry (thrust
// c_T w^2 along body -z at (x, y), reaction torque c_Q w^2), and qw_mixer_solve
// its inverse with the rotor speeds clamped to [omega_min, omega_max].
#include "test_util.h"

static const double CT = 8.517e-6, CQ = 2.026e-7, ARM = 0.225;

// U from rotor speeds: thrust T_i = c_T w_i^2 acting along -z_b at r_i = (x, y, 0):
// moment r x (0, 0, -T) = (-y T, x T, 0); a rotor turning counter-clockwise seen
// from above (spin +1) pushes the body clockwise, i.e. +z_b (FRD)
static void wrench(const qw_model* m, const double w[4], double U[4]) {
  U[0] = U[1] = U[2] = U[3] = 0.0;
  for (int i = 0; i < 4; i++) {
    double T = CT * w[i] * w[i];
    U[0] += T;
    U[1] += -m->der.rotor_pos[i][1] * T;
    U[2] += m->der.rotor_pos[i][0] * T;
    U[3] += m->der.rotor_spin[i] * CQ * w[i] * w[i];
  }
}

static qw_model layout(const char* name) {
  char s[64];
  snprintf(s, sizeof s, "vehicle.layout=%s", name);
  const char* sets[] = {s, NULL};
  return qwt_model(sets);
}

// the geometry: every rotor at the arm length, plus on the body axes, x on the
// diagonals; diagonal partners turn the same way, two each way
static void test_rotor_geometry(void** state) {
  (void)state;
  for (int L = 0; L < 2; L++) {
    qw_model m = layout(L ? "x" : "plus");
    double spin_sum = 0.0;
    for (int i = 0; i < 4; i++) {
      double x = m.der.rotor_pos[i][0], y = m.der.rotor_pos[i][1];
      assert_near(hypot(x, y), ARM, 1e-15);
      if (L == 0)
        assert_true(fabs(x) < 1e-15 || fabs(y) < 1e-15);
      else
        assert_near(fabs(x), fabs(y), 1e-15);
      assert_true(m.der.rotor_spin[i] == 1.0 || m.der.rotor_spin[i] == -1.0);
      spin_sum += m.der.rotor_spin[i];
      // the rotor opposite (at -r) turns the same way
      int found = 0;
      for (int j = 0; j < 4; j++)
        if (j != i && fabs(m.der.rotor_pos[j][0] + x) < 1e-15 &&
            fabs(m.der.rotor_pos[j][1] + y) < 1e-15) {
          found = 1;
          assert_true(m.der.rotor_spin[j] == m.der.rotor_spin[i]);
        }
      assert_true(found);
    }
    assert_near(spin_sum, 0.0, 0.0);
    // and the mix matrix is that wrench
    const double w[4] = {500.0, 600.0, 700.0, 800.0};
    double U[4], Um[4] = {0, 0, 0, 0};
    wrench(&m, w, U);
    for (int k = 0; k < 4; k++)
      for (int i = 0; i < 4; i++) Um[k] += m.der.mix[k][i] * w[i] * w[i];
    for (int k = 0; k < 4; k++) assert_near(Um[k], U[k], 1e-12 * (1.0 + fabs(U[k])));
  }
}

// U from omega^2, solved back: the same omega (both layouts, many speed sets)
static void test_mixer_inverts_mix(void** state) {
  (void)state;
  qw_rng r;
  qw_rng_seed(&r, 17);
  for (int L = 0; L < 2; L++) {
    qw_model m = layout(L ? "x" : "plus");
    for (int n = 0; n < 2000; n++) {
      double w[4], U[4], w2[4];
      for (int i = 0; i < 4; i++) w[i] = 100.0 + 800.0 * qw_rng_uniform(&r);  // < omega_max 914
      wrench(&m, w, U);
      qw_mixer_solve(&m, U, w2);
      for (int i = 0; i < 4; i++) assert_near(w2[i], w[i], 1e-9 * w[i]);
      // and the solved speeds reproduce the request
      double U2[4];
      wrench(&m, w2, U2);
      for (int k = 0; k < 4; k++) assert_near(U2[k], U[k], 1e-10 * fabs(U[0]));
    }
  }
}

// hover: U = (m g, 0, 0, 0) gives four equal speeds sqrt(m g / (4 c_T)); pure
// moments go to the right rotors
static void test_mixer_hover_and_pure_moments(void** state) {
  (void)state;
  for (int L = 0; L < 2; L++) {
    qw_model m = layout(L ? "x" : "plus");
    double mg = 1.45 * 9.81, wh = sqrt(mg / (4.0 * CT)), w[4];
    double U[4] = {mg, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, U, w);
    for (int i = 0; i < 4; i++) assert_near(w[i], wh, 1e-9 * wh);
    assert_near(m.der.omega_hover, wh, 1e-12 * wh);
    // positive roll moment (right side down): the left rotors (y < 0) speed up
    double Ur[4] = {mg, 0.05, 0.0, 0.0};
    qw_mixer_solve(&m, Ur, w);
    for (int i = 0; i < 4; i++) {
      double y = m.der.rotor_pos[i][1];
      if (y < -1e-12) assert_gt(w[i], wh);
      if (y > 1e-12) assert_lt(w[i], wh);
    }
    // positive pitch (nose up): the front rotors (x > 0) speed up
    double Up[4] = {mg, 0.0, 0.05, 0.0};
    qw_mixer_solve(&m, Up, w);
    for (int i = 0; i < 4; i++) {
      double x = m.der.rotor_pos[i][0];
      if (x > 1e-12) assert_gt(w[i], wh);
      if (x < -1e-12) assert_lt(w[i], wh);
    }
    // positive yaw (nose right): the counter-clockwise rotors speed up, total thrust kept
    double Uy[4] = {mg, 0.0, 0.0, 0.01};
    qw_mixer_solve(&m, Uy, w);
    double T = 0.0;
    for (int i = 0; i < 4; i++) {
      if (m.der.rotor_spin[i] > 0) assert_gt(w[i], wh);
      else assert_lt(w[i], wh);
      T += CT * w[i] * w[i];
    }
    assert_near(T, mg, 1e-9 * mg);
  }
}

// the dynamics see the same wrench: from rest, level, no aero, the mixer's speeds
// give dp/dt = U2/J_x etc. and vertical acceleration g - U1/m
static void test_mixer_through_dynamics(void** state) {
  (void)state;
  for (int L = 0; L < 2; L++) {
    qw_model m = layout(L ? "x" : "plus");
    assert_int_equal(qw_aero_set_case(&m.aero, "none"), 0);
    double U[4] = {16.0, 0.03, -0.02, 0.004}, w[4];
    qw_mixer_solve(&m, U, w);
    qw_body b, db;
    memset(&b, 0, sizeof b);
    b.quat[0] = 1.0;
    double wind[3] = {0, 0, 0};
    qw_body_deriv(&m, &b, w, wind, &db);
    assert_near(db.vel[2], 9.81 - U[0] / 1.45, 1e-12);
    assert_near(db.rate[0], U[1] / 0.041, 1e-11);
    assert_near(db.rate[1], U[2] / 0.041, 1e-11);
    assert_near(db.rate[2], U[3] / 0.043, 1e-11);
  }
}

// rotor speeds are clamped to [omega_min, omega_max]
static void test_mixer_clamps(void** state) {
  (void)state;
  for (int L = 0; L < 2; L++) {
    const char* sets[] = {L ? "vehicle.layout=x" : "vehicle.layout=plus", "vehicle.omega_min=150",
                          "vehicle.omega_max=900", NULL};
    qw_model m = qwt_model(sets);
    double w[4];
    double big[4] = {1000.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, big, w);
    for (int i = 0; i < 4; i++) assert_near(w[i], 900.0, 1e-12);
    double none[4] = {0.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, none, w);
    for (int i = 0; i < 4; i++) assert_near(w[i], 150.0, 1e-12);
    double neg[4] = {-50.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, neg, w);
    for (int i = 0; i < 4; i++) assert_near(w[i], 150.0, 1e-12);
    // a roll moment larger than the rotors can give: every speed still within limits,
    // the left rotors pinned at the top, the right at the bottom
    double roll[4] = {14.0, 10.0, 0.0, 0.0};
    qw_mixer_solve(&m, roll, w);
    for (int i = 0; i < 4; i++) {
      assert_true(w[i] >= 150.0 && w[i] <= 900.0);
      if (m.der.rotor_pos[i][1] < -1e-12) assert_near(w[i], 900.0, 1e-12);
      if (m.der.rotor_pos[i][1] > 1e-12) assert_near(w[i], 150.0, 1e-12);
    }
    for (int i = 0; i < 4; i++) assert_true(isfinite(w[i]));
  }
}

// the largest moments the compile reports are the ones the rotors can give
static void test_torque_max(void** state) {
  (void)state;
  double dw2 = 914.0 * 914.0;  // omega_min 0
  qw_model p = layout("plus"), x = layout("x");
  // plus: one rotor at full speed, its opposite stopped, lever d
  assert_near(p.der.torque_max[0], ARM * CT * dw2, 1e-12);
  assert_near(p.der.torque_max[1], ARM * CT * dw2, 1e-12);
  // x: two rotors on one side at full speed, lever d / sqrt(2)
  assert_near(x.der.torque_max[0], 2.0 * ARM / sqrt(2.0) * CT * dw2, 1e-12);
  // yaw: two rotors at full speed
  assert_near(p.der.torque_max[2], 2.0 * CQ * dw2, 1e-15);
  assert_near(x.der.torque_max[2], 2.0 * CQ * dw2, 1e-15);
  assert_near(p.der.thrust_max, 4.0 * CT * dw2, 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rotor_geometry),
      cmocka_unit_test(test_mixer_inverts_mix),
      cmocka_unit_test(test_mixer_hover_and_pure_moments),
      cmocka_unit_test(test_mixer_through_dynamics),
      cmocka_unit_test(test_mixer_clamps),
      cmocka_unit_test(test_torque_max),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
