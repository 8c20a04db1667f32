// Newton-Euler rigid body with blade flapping and drag, against closed forms:
// the paper's equations written out, hover, constant thrust, free fall, quadratic
// drag, torque-free rotation (conserved L and T, the axisymmetric top), kinematics.
#include "test_util.h"

static const double G0 = 9.81;

// ---------------------------------------------------------------- helpers

static qw_data run_open_loop(const qw_model* m, double t_end) {
  qw_data d;
  qw_reset(m, &d, 1);
  long n = lround(t_end / m->scenario.dt);
  for (long i = 0; i < n; i++) assert_int_equal(qw_step(m, &d), QW_OK);
  return d;
}

// open loop, all wind off
#define OPEN_LOOP_STILL_AIR                                                        \
  "scenario.kind=open-loop", "wind.shear.enabled=false", "wind.gust.enabled=false", \
      "wind.turbulence.enabled=false", "scenario.max_tilt=179.9",                  \
      "scenario.max_rate=100000", "scenario.ground_h=-1e9"

// ---------------------------------------------------------------- the paper's equations

// m dV_e/dt = R_e^b F_T + G + F_he + F_we and the paper's p, q, r equations, with
// U_2..U_4 of the plus layout (rotor 1 front, 2 right, 3 back, 4 left; 1 and 3 turn
// counter-clockwise seen from above) written out here
static void paper_deriv(const qw_model* m, const double euler[3], const double vel[3],
                        const double rate[3], const double w[4], const double wind[3],
                        double acc[3], double dw[3]) {
  const qw_vehicle* v = &m->vehicle;
  double Reb[3][3];  // R_b^e: earth to body
  qw_dcm_earth_to_body(euler[0], euler[1], euler[2], Reb);
  double vk[3], vkb[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++) vk[i] = vel[i] - wind[i];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) vkb[i] += Reb[i][j] * vk[j];
  double w2[4];
  for (int i = 0; i < 4; i++) w2[i] = w[i] * w[i];
  double U1 = v->c_thrust * (w2[0] + w2[1] + w2[2] + w2[3]);
  double U2 = v->arm * v->c_thrust * (w2[3] - w2[1]);  // right rotor faster: right side up
  double U3 = v->arm * v->c_thrust * (w2[0] - w2[2]);  // front rotor faster: nose up
  double U4 = v->c_torque * (w2[0] - w2[1] + w2[2] - w2[3]);
  double k = m->aero.flapping ? v->k_flap : 0.0, l = v->l_flap;
  double Fhb[3] = {-k * vkb[0], -k * vkb[1], 0.0};
  double FTb[3] = {0.0, 0.0, -U1};
  double rho = m->env.rho;
  for (int i = 0; i < 3; i++) {
    double fte = 0.0, fhe = 0.0;
    for (int j = 0; j < 3; j++) {
      fte += Reb[j][i] * FTb[j];  // R_e^b = (R_b^e)^T
      fhe += Reb[j][i] * Fhb[j];
    }
    double sgn = vk[i] > 0 ? 1.0 : (vk[i] < 0 ? -1.0 : 0.0);
    double fwe = m->aero.drag ? -0.5 * rho * vk[i] * vk[i] * v->c_drag[i] * v->area[i] * sgn : 0.0;
    acc[i] = (fte + fhe + fwe + (i == 2 ? v->mass * G0 : 0.0)) / v->mass;
  }
  double dr = m->aero.drag ? 0.5 * rho : 0.0;
  const double* J = v->inertia;
  double p = rate[0], q = rate[1], r = rate[2];
  dw[0] = (U2 + dr * vk[0] * vk[0] * v->c_drag[0] * v->arm * v->area[0] - k * l * vkb[1] -
           (J[2] - J[1]) * q * r) / J[0];
  dw[1] = (U3 + dr * vk[1] * vk[1] * v->c_drag[1] * v->arm * v->area[1] + k * l * vkb[0] -
           (J[0] - J[2]) * p * r) / J[1];
  dw[2] = (U4 + dr * vk[2] * vk[2] * v->c_drag[2] * v->arm * v->area[2] - (J[1] - J[0]) * p * q) /
          J[2];
}

static void test_body_deriv_is_paper_equations(void** state) {
  (void)state;
  const char* cases[4] = {"none", "flapping", "drag", "both"};
  const double eulers[3][3] = {{0, 0, 0}, {0.2, -0.15, 0.7}, {-0.5, 0.4, -2.5}};
  const double vels[2][3] = {{1.5, -2.0, 0.7}, {-4.0, 0.3, -1.1}};
  const double winds[2][3] = {{5.3, 0.0, 0.0}, {-1.0, 2.5, 0.4}};
  const double rates[3] = {0.4, -0.9, 1.3};
  const double w[4] = {650.0, 610.0, 700.0, 590.0};
  qw_model m = qwt_model(NULL);
  for (int c = 0; c < 4; c++) {
    assert_int_equal(qw_aero_set_case(&m.aero, cases[c]), 0);
    assert_string_equal(qw_aero_case_name(&m.aero), cases[c]);
    for (int e = 0; e < 3; e++)
      for (int v = 0; v < 2; v++)
        for (int wi = 0; wi < 2; wi++) {
          qw_body b, db;
          memset(&b, 0, sizeof b);
          qw_quat_from_euler(eulers[e][0], eulers[e][1], eulers[e][2], b.quat);
          for (int i = 0; i < 3; i++) {
            b.vel[i] = vels[v][i];
            b.rate[i] = rates[i];
          }
          qw_body_deriv(&m, &b, w, winds[wi], &db);
          double acc[3], dw[3];
          paper_deriv(&m, eulers[e], vels[v], rates, w, winds[wi], acc, dw);
          for (int i = 0; i < 3; i++) {
            assert_near(db.pos[i], b.vel[i], 0.0);
            assert_near(db.vel[i], acc[i], 1e-12 * (1.0 + fabs(acc[i])));
            assert_near(db.rate[i], dw[i], 1e-12 * (1.0 + fabs(dw[i])));
          }
        }
  }
}

// ---------------------------------------------------------------- aerodynamics

// F_hb = -k V_kb (x, y only), M_hxb = l F_hyb, M_hyb = -l F_hxb, F_he = R_e^b F_hb
static void test_flapping_force(void** state) {
  (void)state;
  qw_model m = qwt_model(NULL);
  assert_int_equal(qw_aero_set_case(&m.aero, "flapping"), 0);
  const double k = 0.1, l = 0.065;  // Table 1
  // level: body = earth axes, V_k = (3, -2, 1): F = (-0.3, 0.2, 0), M = (l 0.2, l 0.3, 0)
  double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, f[3], mo[3];
  double vk[3] = {3.0, -2.0, 1.0};
  qw_aero_forces(&m, (const double(*)[3])I, vk, f, mo);
  assert_near(f[0], -0.3, 1e-15);
  assert_near(f[1], 0.2, 1e-15);
  assert_near(f[2], 0.0, 0.0);
  assert_near(mo[0], l * 0.2, 1e-15);
  assert_near(mo[1], l * 0.3, 1e-15);
  assert_near(mo[2], 0.0, 0.0);
  // in the wind (air moving north at 5 m/s, vehicle still) the force pushes downwind
  double vk2[3] = {-5.0, 0.0, 0.0};
  qw_aero_forces(&m, (const double(*)[3])I, vk2, f, mo);
  assert_near(f[0], 0.5, 1e-15);
  // tilted and yawed: body components through the paper's R_b^e
  double e[3] = {0.3, -0.2, 1.1}, Reb[3][3], Rbe[3][3];
  qw_dcm_earth_to_body(e[0], e[1], e[2], Reb);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Rbe[i][j] = Reb[j][i];
  double vk3[3] = {2.0, 4.0, -1.5}, vkb[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) vkb[i] += Reb[i][j] * vk3[j];
  qw_aero_forces(&m, (const double(*)[3])Rbe, vk3, f, mo);
  double fhb[3] = {-k * vkb[0], -k * vkb[1], 0.0};
  for (int i = 0; i < 3; i++) {
    double fe = 0.0;
    for (int j = 0; j < 3; j++) fe += Rbe[i][j] * fhb[j];
    assert_near(f[i], fe, 1e-15);
  }
  // the force has no body-z component, and the moments
  double fb_z = 0.0;
  for (int j = 0; j < 3; j++) fb_z += Reb[2][j] * f[j];
  assert_near(fb_z, 0.0, 1e-15);
  assert_near(mo[0], l * fhb[1], 1e-15);
  assert_near(mo[1], -l * fhb[0], 1e-15);
  assert_near(mo[2], 0.0, 0.0);
}

// F_we = -1/2 rho c S V |V| per earth axis; the drag moment: the paper's +1/2 rho V^2 c d S
// whatever the sign of V (even in V), "signed" = the paper's times sgn(V) (odd in V:
// docs/model.md), "none" = 0
static void test_drag_force_and_moment_sign(void** state) {
  (void)state;
  qw_model m = qwt_model(NULL);
  assert_int_equal(qw_aero_set_case(&m.aero, "drag"), 0);
  const double rho = 1.29, c = 0.23, S[3] = {0.045, 0.045, 0.18}, d = 0.225;
  double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double R[3][3];
  qw_dcm_earth_to_body(0.4, 0.3, -1.0, R);  // drag is in earth axes: attitude irrelevant
  const double vks[3][3] = {{4.0, -3.0, 2.0}, {-4.0, 3.0, -2.0}, {0.0, -7.5, 0.0}};
  for (int s = 0; s < 3; s++) {
    const double* vk = vks[s];
    for (int mode = 0; mode < 3; mode++) {
      m.aero.drag_moment = (qw_drag_moment)mode;
      for (int att = 0; att < 2; att++) {
        double f[3], mo[3];
        qw_aero_forces(&m, att ? (const double(*)[3])R : (const double(*)[3])I, vk, f, mo);
        for (int i = 0; i < 3; i++) {
          double q = 0.5 * rho * c * S[i] * vk[i] * vk[i];
          double sg = vk[i] > 0 ? 1.0 : (vk[i] < 0 ? -1.0 : 0.0);
          assert_near(f[i], -q * sg, 1e-14);
          double want = mode == QW_DRAG_MOMENT_PAPER ? q * d
                        : mode == QW_DRAG_MOMENT_SIGNED ? q * d * sg
                                                        : 0.0;
          assert_near(mo[i], want, 1e-14);
          if (mode == QW_DRAG_MOMENT_PAPER) assert_true(mo[i] >= 0.0);  // never negative
        }
      }
    }
  }
  // with the effects off: nothing
  assert_int_equal(qw_aero_set_case(&m.aero, "none"), 0);
  double f[3], mo[3];
  qw_aero_forces(&m, (const double(*)[3])I, vks[0], f, mo);
  for (int i = 0; i < 3; i++) assert_true(f[i] == 0.0 && mo[i] == 0.0);
}

// ---------------------------------------------------------------- translation

// closed loop in still air, no wind: the vehicle stays put for the full 60 s
static void test_hover_still_air(void** state) {
  (void)state;
  const char* sets[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                        "wind.turbulence.enabled=false", NULL};
  qw_model m = qwt_model(sets);
  assert_near(m.scenario.duration, 60.0, 0.0);
  qw_data d;
  qw_reset(&m, &d, 1);
  double drift = 0.0, tilt = 0.0;
  long n = lround(m.scenario.duration / m.scenario.dt);
  for (long i = 0; i < n; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    for (int k = 0; k < 3; k++) drift = fmax(drift, fabs(d.body.pos[k] - m.scenario.init_pos[k]));
    tilt = fmax(tilt, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
  }
  print_message("hover still air: max drift %.3g m, max tilt %.3g rad\n", drift, tilt);
  assert_true(drift < 1e-9);
  assert_true(tilt < 1e-9);
  // the rotors at the hover speed sqrt(m g / (4 c_T))
  double wh = sqrt(1.45 * G0 / (4.0 * 8.517e-6));
  for (int i = 0; i < 4; i++) assert_near(d.omega[i], wh, 1e-9 * wh);
}

// equal rotor speeds, level: vertical acceleration 4 c_T w^2 / m - g (upward)
static void test_constant_thrust(void** state) {
  (void)state;
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.drag=false", "scenario.open_loop_omega=700",
                        NULL};
  qw_model m = qwt_model(sets);
  double a_up = 4.0 * 8.517e-6 * 700.0 * 700.0 / 1.45 - G0;  // 1.7 m/s^2
  qw_data d;
  qw_reset(&m, &d, 1);
  double z0 = d.body.pos[2];
  for (int s = 1; s <= 5; s++) {
    long n = lround(1.0 / m.scenario.dt);
    for (long i = 0; i < n; i++) assert_int_equal(qw_step(&m, &d), QW_OK);
    double t = d.time;
    assert_rel(z0 - d.body.pos[2], 0.5 * a_up * t * t, 1e-9);
    assert_rel(-d.body.vel[2], a_up * t, 1e-9);
    assert_near(d.body.pos[0], 0.0, 1e-12);
    assert_near(d.body.pos[1], 0.0, 1e-12);
    assert_near(d.body.quat[0], 1.0, 1e-15);
  }
}

// no thrust, no drag: z(t) = z0 + g t^2 / 2
static void test_free_fall(void** state) {
  (void)state;
  // flapping off too: moving horizontally through still air it would brake (and tilt)
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.drag=false", "aero.flapping=false",
                        "scenario.open_loop_omega=0", "scenario.init_pos=0,0,-2000",
                        "scenario.init_vel=1.5,-0.5,0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d = run_open_loop(&m, 10.0);
  double t = d.time;
  assert_rel(d.body.pos[2] + 2000.0, 0.5 * G0 * t * t, 1e-9);
  assert_rel(d.body.vel[2], G0 * t, 1e-9);
  assert_rel(d.body.pos[0], 1.5 * t, 1e-9);  // and uniform horizontal motion
  assert_rel(d.body.pos[1], -0.5 * t, 1e-9);
}

// m dv/dt = -1/2 rho c S v|v|: horizontally v = v0 / (1 + k v0 t / m),
// x = (m/k) ln(1 + k v0 t / m); vertically, with gravity, v = v_t tanh(g t / v_t),
// z = z0 + (v_t^2 / g) ln cosh(g t / v_t), v_t = sqrt(m g / k_z)
static void test_quadratic_drag(void** state) {
  (void)state;
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.flapping=false", "aero.drag=true",
                        "aero.drag_moment=none", "scenario.open_loop_omega=0",
                        "scenario.init_pos=0,0,-3000", "scenario.init_vel=12,-8,0", NULL};
  qw_model m = qwt_model(sets);
  const double mass = 1.45, kx = 0.5 * 1.29 * 0.23 * 0.045, kz = 0.5 * 1.29 * 0.23 * 0.18;
  const double vt = sqrt(mass * G0 / kz);
  qw_data d;
  qw_reset(&m, &d, 1);
  for (int s = 1; s <= 4; s++) {
    long n = lround(5.0 / m.scenario.dt);
    for (long i = 0; i < n; i++) assert_int_equal(qw_step(&m, &d), QW_OK);
    double t = d.time;
    double vx = 12.0 / (1.0 + kx * 12.0 * t / mass), x = mass / kx * log(1.0 + kx * 12.0 * t / mass);
    double vy = -8.0 / (1.0 + kx * 8.0 * t / mass), y = -mass / kx * log(1.0 + kx * 8.0 * t / mass);
    double vz = vt * tanh(G0 * t / vt), z = -3000.0 + vt * vt / G0 * log(cosh(G0 * t / vt));
    assert_rel(d.body.vel[0], vx, 1e-9);
    assert_rel(d.body.pos[0], x, 1e-9);
    assert_rel(d.body.vel[1], vy, 1e-9);
    assert_rel(d.body.pos[1], y, 1e-9);
    assert_rel(d.body.vel[2], vz, 1e-9);
    assert_rel(d.body.pos[2] + 3000.0, z + 3000.0, 1e-9);
  }
  // by t = 20 s it is close to the terminal velocity (~23 m/s)
  assert_near(d.body.vel[2], vt, 0.01 * vt);
}

// ---------------------------------------------------------------- rotation

static void ang_mom_energy(const qw_model* m, const qw_body* b, double L[3], double* T) {
  const double* J = m->vehicle.inertia;
  double Lb[3] = {J[0] * b->rate[0], J[1] * b->rate[1], J[2] * b->rate[2]};
  double R[3][3];
  qw_quat_to_dcm(b->quat, R);
  for (int i = 0; i < 3; i++) L[i] = R[i][0] * Lb[0] + R[i][1] * Lb[1] + R[i][2] * Lb[2];
  *T = 0.5 * (Lb[0] * b->rate[0] + Lb[1] * b->rate[1] + Lb[2] * b->rate[2]);
}

// torque free (no rotors, no aero), all inertias different: the earth-frame angular
// momentum R J w and the energy w.J w/2 are conserved while w itself swings around
static void test_torque_free_conservation(void** state) {
  (void)state;
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.flapping=false", "aero.drag=false",
                        "scenario.open_loop_omega=0", "scenario.init_pos=0,0,-2000",
                        "vehicle.inertia=0.03,0.041,0.06", "scenario.init_euler=10,-20,30",
                        NULL};
  qw_model m = qw_model_default();
  qwt_apply(&m, sets);
  m.scenario.init_rates[0] = 0.2;
  m.scenario.init_rates[1] = 3.0;  // mostly about the intermediate axis: it tumbles
  m.scenario.init_rates[2] = -0.4;
  qwt_compile(&m);
  qw_data d;
  qw_reset(&m, &d, 1);
  double L0[3], T0;
  ang_mom_energy(&m, &d.body, L0, &T0);
  double L0n = sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
  double qmin = 1e9;
  for (int s = 0; s < 10000; s++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    if (d.body.rate[1] < qmin) qmin = d.body.rate[1];
    if (s % 500 == 499) {
      double L[3], T;
      ang_mom_energy(&m, &d.body, L, &T);
      for (int i = 0; i < 3; i++) assert_near(L[i], L0[i], 1e-9 * L0n);
      assert_rel(T, T0, 1e-9);
    }
  }
  assert_true(qmin < 0.0);  // the rotation about y has flipped: gyroscopic terms are active
}

// axisymmetric top (the paper's J_x = J_y != J_z): r constant, (p, q) rotates at
// Omega = (J_z - J_x) r / J_x: p = p0 cos - q0 sin, q = q0 cos + p0 sin
static void test_axisymmetric_precession(void** state) {
  (void)state;
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.flapping=false", "aero.drag=false",
                        "scenario.open_loop_omega=0", "scenario.init_pos=0,0,-2000", NULL};
  qw_model m = qw_model_default();
  qwt_apply(&m, sets);
  m.scenario.init_rates[0] = 0.5;
  m.scenario.init_rates[1] = -0.2;
  m.scenario.init_rates[2] = 10.0;
  qwt_compile(&m);
  const double Jx = 0.041, Jz = 0.043, Om = (Jz - Jx) * 10.0 / Jx;
  qw_data d;
  qw_reset(&m, &d, 1);
  for (int s = 1; s <= 10; s++) {
    for (int i = 0; i < 1000; i++) assert_int_equal(qw_step(&m, &d), QW_OK);
    double t = d.time, c = cos(Om * t), sn = sin(Om * t);
    assert_near(d.body.rate[0], 0.5 * c + 0.2 * sn, 1e-10);
    assert_near(d.body.rate[1], -0.2 * c + 0.5 * sn, 1e-10);
    assert_near(d.body.rate[2], 10.0, 1e-12);
  }
}

// a constant body rate about one axis from level: the Euler angle grows as rate * t
static void test_kinematics_single_axis(void** state) {
  (void)state;
  const char* sets[] = {OPEN_LOOP_STILL_AIR, "aero.flapping=false", "aero.drag=false",
                        "scenario.open_loop_omega=0", "scenario.init_pos=0,0,-2000", NULL};
  for (int ax = 0; ax < 3; ax++) {
    qw_model m = qw_model_default();
    qwt_apply(&m, sets);
    m.scenario.init_rates[ax] = 0.7;
    qwt_compile(&m);
    qw_data d = run_open_loop(&m, 2.0);  // 1.4 rad: pitch stays below 90 deg
    for (int i = 0; i < 3; i++) {
      assert_near(d.euler[i], i == ax ? 1.4 : 0.0, 1e-10);
      assert_near(d.body.rate[i], i == ax ? 0.7 : 0.0, 1e-12);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_body_deriv_is_paper_equations),
      cmocka_unit_test(test_flapping_force),
      cmocka_unit_test(test_drag_force_and_moment_sign),
      cmocka_unit_test(test_hover_still_air),
      cmocka_unit_test(test_constant_thrust),
      cmocka_unit_test(test_free_fall),
      cmocka_unit_test(test_quadratic_drag),
      cmocka_unit_test(test_torque_free_conservation),
      cmocka_unit_test(test_axisymmetric_precession),
      cmocka_unit_test(test_kinematics_single_axis),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
