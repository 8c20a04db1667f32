// The mixer: [U1 U2 U3 U4] = B omega^2 from the rotor geometry (thrust c_T w^2
// along body -z at (x, y), reaction torque c_Q w^2), its allocation (the inverse for
// four rotors, the minimum-norm pseudo-inverse for more) against hand computations, and
// qw_mixer_solve with its saturation priority: thrust, then roll/pitch, then yaw.
#include "test_util.h"

static const double CT = 8.517e-6, CQ = 2.026e-7, ARM = 0.225;

static double sq(double x) { return x * x; }

#define NPRESET 5
static const char* const presets[NPRESET] = {"plus", "x", "hex", "octo", "x8"};
static const int preset_n[NPRESET] = {4, 4, 6, 8, 8};

// U from rotor speeds: thrust T_i = c_T w_i^2 acting along -z_b at r_i = (x, y, 0):
// moment r x (0, 0, -T) = (-y T, x T, 0); a rotor turning counter-clockwise seen
// from above (spin +1) pushes the body clockwise, i.e. +z_b (FRD)
static void wrench(const qw_model* m, const double* w, double U[4]) {
  U[0] = U[1] = U[2] = U[3] = 0.0;
  for (int i = 0; i < m->derived.n_rotor; i++) {
    double T = CT * w[i] * w[i];
    U[0] += T;
    U[1] += -m->derived.rotor_pos[i][1] * T;
    U[2] += m->derived.rotor_pos[i][0] * T;
    U[3] += m->derived.rotor_spin[i] * CQ * w[i] * w[i];
  }
}

static qw_model layout(const char* name) {
  char s[64];
  snprintf(s, sizeof s, "vehicle.layout=%s", name);
  const char* sets[] = {s, NULL};
  return qwt_model(sets);
}

// the presets' rotors written out by hand (docs/model.md): (x, y) in units of the arm d,
// spin +1 CCW seen from above. c = cos 30 = sqrt(3)/2; e = cos 22.5, f = sin 22.5; h = 1/sqrt(2)
#define C30 0.86602540378443865
#define E22 0.92387953251128674
#define F22 0.38268343236508977
#define H45 0.70710678118654752
static const double hand_xy[NPRESET][8][2] = {
    {{1, 0}, {0, 1}, {-1, 0}, {0, -1}},                     // plus: front, right, back, left
    {{H45, H45}, {-H45, -H45}, {H45, -H45}, {-H45, H45}},   // x: FR, BL, FL, BR (PX4)
    {{C30, 0.5}, {0, 1}, {-C30, 0.5}, {-C30, -0.5}, {0, -1}, {C30, -0.5}},  // hex: 30 + 60k
    {{E22, F22}, {F22, E22}, {-F22, E22}, {-E22, F22},      // octo: 22.5 + 45k
     {-E22, -F22}, {-F22, -E22}, {F22, -E22}, {E22, -F22}},
    {{H45, H45}, {-H45, -H45}, {H45, -H45}, {-H45, H45},    // x8: the x quad, twice
     {H45, H45}, {-H45, -H45}, {H45, -H45}, {-H45, H45}}};
static const double hand_spin[NPRESET][8] = {{1, -1, 1, -1},
                                             {1, 1, -1, -1},
                                             {1, -1, 1, -1, 1, -1},
                                             {1, -1, 1, -1, 1, -1, 1, -1},
                                             {1, 1, -1, -1, -1, -1, 1, 1}};

// every preset's rotors are the hand table's, and B is their wrench
static void test_preset_geometry(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = layout(presets[L]);
    assert_int_equal(m.derived.n_rotor, preset_n[L]);
    for (int i = 0; i < preset_n[L]; i++) {
      assert_near(m.derived.rotor_pos[i][0], ARM * hand_xy[L][i][0], 1e-15);
      assert_near(m.derived.rotor_pos[i][1], ARM * hand_xy[L][i][1], 1e-15);
      assert_true(m.derived.rotor_spin[i] == hand_spin[L][i]);
    }
    const double w[8] = {500.0, 600.0, 700.0, 800.0, 550.0, 650.0, 750.0, 850.0};
    double U[4], Um[4] = {0, 0, 0, 0};
    wrench(&m, w, U);
    for (int k = 0; k < 4; k++)
      for (int i = 0; i < m.derived.n_rotor; i++) Um[k] += m.derived.par.mix[k][i] * w[i] * w[i];
    for (int k = 0; k < 4; k++) assert_near(Um[k], U[k], 1e-12 * (1.0 + fabs(U[k])));
  }
}

// the allocation by hand: every preset's rows of B are orthogonal (sum x = sum y = sum xy
// = sum s = sum s x = sum s y = 0 over the rotors), so B B^T is diagonal and
// A = B^T (B B^T)^-1 has A_i = (1/(n c_T), -y_i/(c_T sum y^2), x_i/(c_T sum x^2), s_i/(n c_Q)).
// Plus: sum x^2 = sum y^2 = 2 d^2, so A_1 = (1/(4c_T), 0, 1/(2 d c_T), 1/(4 c_Q)) as in
// docs/model.md.
static void test_preset_allocation(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = layout(presets[L]);
    int n = preset_n[L];
    double sx2 = 0.0, sy2 = 0.0;
    for (int i = 0; i < n; i++) {
      sx2 += sq(ARM * hand_xy[L][i][0]);
      sy2 += sq(ARM * hand_xy[L][i][1]);
    }
    if (L == 0) {
      assert_near(sx2, 2.0 * ARM * ARM, 1e-15);
      assert_near(sy2, 2.0 * ARM * ARM, 1e-15);
    } else {
      assert_near(sx2, n * ARM * ARM / 2.0, 1e-15);  // a ring: n d^2 / 2 each way
      assert_near(sy2, n * ARM * ARM / 2.0, 1e-15);
    }
    for (int i = 0; i < n; i++) {
      double want[4] = {1.0 / (n * CT), -ARM * hand_xy[L][i][1] / (CT * sy2),
                        ARM * hand_xy[L][i][0] / (CT * sx2), hand_spin[L][i] / (n * CQ)};
      for (int k = 0; k < 4; k++)
        assert_near(m.derived.par.unmix[i][k], want[k], 1e-9 * fabs(want[3]));
    }
    // B A = I on the four controlled axes
    for (int k = 0; k < 4; k++)
      for (int l = 0; l < 4; l++) {
        double s = 0.0;
        for (int i = 0; i < n; i++) s += m.derived.par.mix[k][i] * m.derived.par.unmix[i][l];
        assert_near(s, k == l ? 1.0 : 0.0, 1e-12);
      }
  }
}

// a custom plus quad with a 2 m arm: B's first column is (c_T, 0, 2 c_T, c_Q), so partial
// pivoting takes the pitch row first (a row swap); the inverse is still the plus formula
static void test_custom_pivot_swap(void** state) {
  (void)state;
  const char* sets[] = {"vehicle.layout=custom", "vehicle.rotors=4", "vehicle.arm=2",
                        "vehicle.rotor1.pos=2,0,0",   "vehicle.rotor1.spin=ccw",
                        "vehicle.rotor2.pos=0,2,0",   "vehicle.rotor2.spin=cw",
                        "vehicle.rotor3.pos=-2,0,0",  "vehicle.rotor3.spin=ccw",
                        "vehicle.rotor4.pos=0,-2,0",  "vehicle.rotor4.spin=cw",
                        "vehicle.inertia=0.4,0.4,0.6", NULL};
  qw_model m = qwt_model(sets);
  assert_int_equal(m.derived.n_rotor, 4);
  assert_gt(fabs(m.derived.par.mix[2][0]), fabs(m.derived.par.mix[0][0]));  // the swap is needed
  const double d = 2.0;
  const double want[4][4] = {{1 / (4 * CT), 0, 1 / (2 * d * CT), 1 / (4 * CQ)},
                             {1 / (4 * CT), -1 / (2 * d * CT), 0, -1 / (4 * CQ)},
                             {1 / (4 * CT), 0, -1 / (2 * d * CT), 1 / (4 * CQ)},
                             {1 / (4 * CT), 1 / (2 * d * CT), 0, -1 / (4 * CQ)}};
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 4; k++) assert_near(m.derived.par.unmix[i][k], want[i][k], 1e-9 * want[0][3]);
}

// custom rotors: per-rotor coefficients (0: the vehicle's), and the compile's key-named errors
static void test_custom_rotors(void** state) {
  (void)state;
  const char* quad[] = {"vehicle.layout=custom", "vehicle.rotors=4",
                        "vehicle.rotor1.pos=0.2,0.2,0",   "vehicle.rotor1.spin=ccw",
                        "vehicle.rotor2.pos=-0.2,-0.2,0", "vehicle.rotor2.spin=ccw",
                        "vehicle.rotor3.pos=0.2,-0.2,0",  "vehicle.rotor3.spin=cw",
                        "vehicle.rotor4.pos=-0.2,0.2,0",  "vehicle.rotor4.spin=cw",
                        "vehicle.rotor4.c_thrust=9e-6",   "vehicle.rotor4.omega_max=800", NULL};
  qw_model m = qwt_model(quad);
  assert_near(m.derived.rotor_c_thrust[0], CT, 0.0);
  assert_near(m.derived.rotor_c_thrust[3], 9e-6, 0.0);
  assert_near(m.derived.par.w2_hi[2], 914.0 * 914.0, 0.0);
  assert_near(m.derived.par.w2_hi[3], 800.0 * 800.0, 0.0);
  // unequal rotors: the hover speeds still give (m g, 0, 0, 0)
  double T = 0.0, R = 0.0, P = 0.0, Y = 0.0;
  for (int i = 0; i < 4; i++) {
    double w2 = sq(m.derived.omega_hover[i]);
    T += m.derived.rotor_c_thrust[i] * w2;
    R += -m.derived.rotor_pos[i][1] * m.derived.rotor_c_thrust[i] * w2;
    P += m.derived.rotor_pos[i][0] * m.derived.rotor_c_thrust[i] * w2;
    Y += m.derived.rotor_spin[i] * CQ * w2;
  }
  assert_near(T, 1.45 * 9.81, 1e-9);
  assert_near(R, 0.0, 1e-10);
  assert_near(P, 0.0, 1e-10);
  assert_near(Y, 0.0, 1e-12);

  struct {
    const char* set;
    const char* key;
  } bad[] = {{"vehicle.rotors=3", "vehicle.rotors"},
             {"vehicle.rotor3.spin=ccw", "vehicle.rotor1.spin"},  // then rotor4 too, below
             {"vehicle.rotor2.pos=0.2,0.2,0", "vehicle.rotor1.pos"},
             {"vehicle.rotor2.omega_min=950", "vehicle.rotor2.omega_min"}};
  for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
    qw_model t = qw_model_default();
    qwt_apply(&t, quad);
    const char* extra[] = {bad[b].set, b == 1 ? "vehicle.rotor4.spin=ccw" : NULL, NULL};
    qwt_apply(&t, extra);
    char key[96] = "", err[256] = "";
    assert_int_equal(qw_model_compile(&t, key, sizeof key, err, sizeof err), -1);
    assert_string_equal(key, bad[b].key);
    assert_non_null(strstr(err, bad[b].key));
  }
}

// U from omega^2, solved back: the same omega (both layouts, many speed sets)
static void test_mixer_inverts_mix(void** state) {
  (void)state;
  qw_rng r;
  qw_rng_seed(&r, 17);
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = layout(presets[L]);
    const int nr = m.derived.n_rotor;
    int checked = 0;
    for (int n = 0; n < 2000; n++) {
      double w[8], U[4], w2[8];
      for (int i = 0; i < nr; i++) w[i] = 100.0 + 800.0 * qw_rng_uniform(&r);  // < omega_max 914
      wrench(&m, w, U);
      qw_mixer_solve(&m, U, w2);
      // four rotors: the one solution; more: the minimum-norm one, which gives the same U
      // unless it leaves the limits (then saturated: skipped)
      int sat = 0;
      for (int i = 0; i < nr; i++) {
        double q = 0.0;
        for (int k = 0; k < 4; k++) q += m.derived.par.unmix[i][k] * U[k];
        sat |= q < 0.0 || q > 914.0 * 914.0;
      }
      if (nr > 4 && sat) continue;
      checked++;
      for (int i = 0; i < nr && nr == 4; i++) assert_near(w2[i], w[i], 1e-9 * w[i]);
      // and the solved speeds reproduce the request
      double U2[4];
      wrench(&m, w2, U2);
      for (int k = 0; k < 4; k++) assert_near(U2[k], U[k], 1e-10 * fabs(U[0]));
    }
    assert_true(checked > 1000);
  }
}

// hover: U = (m g, 0, 0, 0) gives n equal speeds sqrt(m g / (n c_T)); pure
// moments go to the right rotors
static void test_mixer_hover_and_pure_moments(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = layout(presets[L]);
    const int nr = m.derived.n_rotor;
    double mg = 1.45 * 9.81, wh = sqrt(mg / (nr * CT)), w[8];
    double U[4] = {mg, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, U, w);
    for (int i = 0; i < nr; i++) assert_near(w[i], wh, 1e-9 * wh);
    for (int i = 0; i < nr; i++) assert_near(m.derived.omega_hover[i], wh, 1e-12 * wh);
    // positive roll moment (right side down): the left rotors (y < 0) speed up
    double Ur[4] = {mg, 0.05, 0.0, 0.0};
    qw_mixer_solve(&m, Ur, w);
    for (int i = 0; i < nr; i++) {
      double y = m.derived.rotor_pos[i][1];
      if (y < -1e-12) assert_gt(w[i], wh);
      if (y > 1e-12) assert_lt(w[i], wh);
    }
    // positive pitch (nose up): the front rotors (x > 0) speed up
    double Up[4] = {mg, 0.0, 0.05, 0.0};
    qw_mixer_solve(&m, Up, w);
    for (int i = 0; i < nr; i++) {
      double x = m.derived.rotor_pos[i][0];
      if (x > 1e-12) assert_gt(w[i], wh);
      if (x < -1e-12) assert_lt(w[i], wh);
    }
    // positive yaw (nose right): the counter-clockwise rotors speed up, total thrust kept
    double Uy[4] = {mg, 0.0, 0.0, 0.01};
    qw_mixer_solve(&m, Uy, w);
    double T = 0.0;
    for (int i = 0; i < nr; i++) {
      if (m.derived.rotor_spin[i] > 0) assert_gt(w[i], wh);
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
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = layout(presets[L]);
    const int nr = m.derived.n_rotor;
    assert_int_equal(qw_aero_set_case(&m.aero, "none"), 0);
    double U[4] = {16.0, 0.03, -0.02, 0.004}, w[8];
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
    (void)nr;
  }
}

// commands the rotors cannot follow (omega in [150, 900] rad/s)
static qw_model limited(const char* layout_name) {
  char l[64];
  snprintf(l, sizeof l, "vehicle.layout=%s", layout_name);
  const char* sets[] = {l, "vehicle.omega_min=150", "vehicle.omega_max=900", NULL};
  return qwt_model(sets);
}

static int at_bound(const qw_model* m, const double* w) {
  int k = 0;
  for (int i = 0; i < m->derived.n_rotor; i++)
    k += fabs(w[i] - 150.0) < 1e-9 || fabs(w[i] - 900.0) < 1e-9;
  return k;
}

// thrust alone out of reach: every rotor clamped
static void test_mixer_clamps(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = limited(presets[L]);
    const int nr = m.derived.n_rotor;
    double w[8];
    double big[4] = {1000.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, big, w);
    for (int i = 0; i < nr; i++) assert_near(w[i], 900.0, 1e-12);
    double none[4] = {0.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, none, w);
    for (int i = 0; i < nr; i++) assert_near(w[i], 150.0, 1e-12);
    double neg[4] = {-50.0, 0.0, 0.0, 0.0};
    qw_mixer_solve(&m, neg, w);
    for (int i = 0; i < nr; i++) assert_near(w[i], 150.0, 1e-12);
  }
}

// saturation priority, first stage: thrust and roll/pitch fit but the yaw does not: U1..U3
// are kept exactly, the yaw moment is cut to the largest fraction that fits (some rotor at
// its limit, same sign, smaller)
static void test_mixer_yaw_first(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = limited(presets[L]);
    double mg = 1.45 * 9.81, w[8], got[4];
    double U[4] = {mg, 0.2, -0.15, 0.4 * m.derived.par.torque_max[2] * 3.0};
    // unsaturated the yaw would leave the limits, without it the rest fits
    int out = 0, fits = 1;
    for (int i = 0; i < m.derived.n_rotor; i++) {
      double w2 = 0.0, w2ny = 0.0;
      for (int k = 0; k < 4; k++) w2 += m.derived.par.unmix[i][k] * U[k];
      for (int k = 0; k < 3; k++) w2ny += m.derived.par.unmix[i][k] * U[k];
      out |= w2 > 810000.0 || w2 < 22500.0;
      fits &= w2ny <= 810000.0 && w2ny >= 22500.0;
    }
    assert_true(out && fits);
    qw_mixer_solve(&m, U, w);
    wrench(&m, w, got);
    for (int k = 0; k < 3; k++) assert_near(got[k], U[k], 1e-9 * mg);
    assert_gt(got[3], 0.0);
    assert_lt(got[3], U[3]);
    assert_true(at_bound(&m, w) >= 1);
  }
}

// second stage: roll/pitch do not fit either: no yaw, thrust kept, roll/pitch scaled by
// one factor (direction kept) to the largest that fits
static void test_mixer_roll_pitch_second(void** state) {
  (void)state;
  for (int L = 0; L < NPRESET; L++) {
    qw_model m = limited(presets[L]);
    double w[8], got[4];
    double U[4] = {14.0, 10.0, -6.0, 0.3};
    qw_mixer_solve(&m, U, w);
    wrench(&m, w, got);
    assert_near(got[0], U[0], 1e-9 * U[0]);
    assert_near(got[3], 0.0, 1e-12);
    double s = got[1] / U[1];
    assert_gt(s, 0.0);
    assert_lt(s, 1.0);
    assert_near(got[2], s * U[2], 1e-9);
    assert_true(at_bound(&m, w) >= 1);
    for (int i = 0; i < m.derived.n_rotor; i++) assert_true(w[i] >= 150.0 && w[i] <= 900.0);
  }
}

// the largest moments the compile reports are the ones the rotors can give
static void test_torque_max(void** state) {
  (void)state;
  double dw2 = 914.0 * 914.0;  // omega_min 0
  qw_model p = layout("plus"), x = layout("x");
  // plus: one rotor at full speed, its opposite stopped, lever d
  assert_near(p.derived.par.torque_max[0], ARM * CT * dw2, 1e-12);
  assert_near(p.derived.par.torque_max[1], ARM * CT * dw2, 1e-12);
  // x: two rotors on one side at full speed, lever d / sqrt(2)
  assert_near(x.derived.par.torque_max[0], 2.0 * ARM / sqrt(2.0) * CT * dw2, 1e-12);
  // yaw: two rotors at full speed
  assert_near(p.derived.par.torque_max[2], 2.0 * CQ * dw2, 1e-15);
  assert_near(x.derived.par.torque_max[2], 2.0 * CQ * dw2, 1e-15);
  assert_near(p.derived.par.thrust_max, 4.0 * CT * dw2, 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_preset_geometry),
      cmocka_unit_test(test_preset_allocation),
      cmocka_unit_test(test_custom_pivot_swap),
      cmocka_unit_test(test_custom_rotors),
      cmocka_unit_test(test_mixer_inverts_mix),
      cmocka_unit_test(test_mixer_hover_and_pure_moments),
      cmocka_unit_test(test_mixer_through_dynamics),
      cmocka_unit_test(test_mixer_clamps),
      cmocka_unit_test(test_mixer_yaw_first),
      cmocka_unit_test(test_mixer_roll_pitch_second),
      cmocka_unit_test(test_torque_max),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
