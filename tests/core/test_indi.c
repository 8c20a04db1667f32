// The INDI rate loop (src/control_indi.c; docs/controllers.md, "INDI"): the filter's exact
// discretisation, one update by hand, the first call, hover and a 1 m step with
// controller.type indi, the paper's hover in the paper's wind, no wind-up of the filtered
// rotor moments when the rotors saturate, and the point of INDI: a step of an unmodelled
// moment rejected faster and with less rate error than by the cascade's rate PID.
#include "test_util.h"

// ---------------------------------------------------------------- the filter

// exp(A h) for A = [0 1; -wn^2 -2 zeta wn] by scaling and squaring of its Taylor series in
// long double (the squarings' rounding stays below 1e-14): independent of the closed form
// in src/control_indi.c
static void expm2(double f_cut, double zeta, double h, double out[2][2]) {
  const long double wn = 2.0L * 3.14159265358979323846264L * f_cut;
  const long double a[2][2] = {{0.0L, 1.0L}, {-wn * wn, -2.0L * zeta * wn}};
  int sq = 0;
  long double norm = (fabsl(a[1][0]) + fabsl(a[1][1]) + 1.0L) * h;
  while (norm > 0.01L) {
    norm /= 2.0L;
    sq++;
  }
  const long double hs = h / ldexpl(1.0L, sq);
  long double e[2][2] = {{1.0L, 0.0L}, {0.0L, 1.0L}}, t[2][2] = {{1.0L, 0.0L}, {0.0L, 1.0L}};
  for (int k = 1; k <= 20; k++) {  // t = (A hs)^k / k!
    long double n[2][2];
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) n[i][j] = (t[i][0] * a[0][j] + t[i][1] * a[1][j]) * hs / k;
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        t[i][j] = n[i][j];
        e[i][j] += n[i][j];
      }
  }
  for (int s = 0; s < sq; s++) {
    long double n[2][2];
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) n[i][j] = e[i][0] * e[0][j] + e[i][1] * e[1][j];
    memcpy(e, n, sizeof e);
  }
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) out[i][j] = (double)e[i][j];
}

// the closed-form transition equals the matrix exponential for under-, critically and
// over-damped filters (zeta = 1 and next to it: the series branch), at several periods
static void test_filter_transition_exact(void** state) {
  (void)state;
  const double zetas[] = {0.1, 0.5, 0.7, 1.0 - 1e-7, 1.0, 1.0 + 1e-7, 1.5, 4.0};
  const double hs[] = {1e-4, 1e-3, 4e-3};
  const double fcs[] = {5.0, 30.0, 80.0};
  for (size_t z = 0; z < sizeof zetas / sizeof zetas[0]; z++)
    for (size_t h = 0; h < sizeof hs / sizeof hs[0]; h++)
      for (size_t f = 0; f < sizeof fcs / sizeof fcs[0]; f++) {
        double p[2][2], e[2][2];
        qw_indi_filter_phi(fcs[f], zetas[z], hs[h], p);
        expm2(fcs[f], zetas[z], hs[h], e);
        const double wn = 2.0 * QWT_PI * fcs[f];
        // entries scaled to the same units: phi01 in s, phi10 in 1/s
        assert_near(p[0][0], e[0][0], 1e-12);
        assert_near(p[0][1] * wn, e[0][1] * wn, 1e-12);
        assert_near(p[1][0] / wn, e[1][0] / wn, 1e-12);
        assert_near(p[1][1], e[1][1], 1e-12);
      }
}

// driven by the gyro at rest and then a unit step, the filter's value and derivative at
// the controller instants are the continuous filter's step response
// 1 - e^{-s t} (cos wd t + s/wd sin wd t), (wn^2 / wd) e^{-s t} sin wd t: exact, no
// discretisation error (the discretisation is exact for an input held over each period)
static void test_filter_step_response_exact(void** state) {
  (void)state;
  const char* sets[] = {"controller.type=indi", "controller.frequency=250", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  const double fc = m.controller.indi.f_cut, z = m.controller.indi.zeta, h = m.derived.ctrl_dt;
  assert_near(h, 0.004, 1e-15);
  const double wn = 2.0 * QWT_PI * fc, sg = z * wn, wd = wn * sqrt(1.0 - z * z);
  double in[4] = {10.0, 0.0, 0.0, 0.0}, out[4];
  for (int k = 0; k < 3; k++) d.sensed.rate[k] = 0.0;
  qw_indi_rates(&m, &d, in, out);  // primes at rest
  d.sensed.rate[1] = 1.0;
  for (int n = 1; n <= 60; n++) {
    qw_indi_rates(&m, &d, in, out);
    const double t = n * h, e = exp(-sg * t);
    assert_near(d.indi.rate_f[1][0], 1.0 - e * (cos(wd * t) + sg / wd * sin(wd * t)), 1e-12);
    assert_near(d.indi.rate_f[1][1] / wn, wn / wd * e * sin(wd * t), 1e-12);
    assert_near(d.indi.rate_f[0][0], 0.0, 0.0);
  }
}

// ---------------------------------------------------------------- one update by hand

// the plus layout's moments of omega^2: roll c_T d (w4^2 - w2^2), pitch c_T d (w1^2 - w3^2),
// yaw c_Q (w1^2 - w2^2 + w3^2 - w4^2)
static void plus_moments(const double* w, double mo[3]) {
  const double ct = 8.517e-6, cq = 2.026e-7, arm = 0.225;
  double w2[4];
  for (int i = 0; i < 4; i++) w2[i] = w[i] * w[i];
  mo[0] = ct * arm * (w2[3] - w2[1]);
  mo[1] = ct * arm * (w2[0] - w2[2]);
  mo[2] = cq * (w2[0] - w2[1] + w2[2] - w2[3]);
}

// a known filtered state, gyro sample and rotor speeds, and a rate command: the moments
// are M = M_f + J (k (rate_cmd - rate_f) - alpha_f) after one filter period, everything
// computed here from Table 1 and the matrix exponential
static void test_single_update_closed_form(void** state) {
  (void)state;
  const char* sets[] = {"controller.type=indi", "controller.indi.k_rate=35,30,12",
                        "controller.indi.f_cut=25", "controller.indi.zeta=0.6", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  const double J[3] = {0.041, 0.041, 0.043}, k[3] = {35.0, 30.0, 12.0};
  // a state as if the filters had been running
  const double rf[3][2] = {{0.20, -1.5}, {-0.10, 0.8}, {0.05, 0.3}};
  const double w_prev[4] = {600.0, 610.0, 590.0, 605.0};
  double mf_prev[3];
  plus_moments(w_prev, mf_prev);
  const double mf_d[3] = {0.02, -0.05, 0.004};  // their derivatives, N m/s
  d.indi.primed = 1;
  // the filter's transition: the compiled model's (derived.par.indi_phi, from f_cut and zeta)
  for (int i = 0; i < 3; i++) {
    d.indi.rate_f[i][0] = rf[i][0];
    d.indi.rate_f[i][1] = rf[i][1];
    d.indi.moment_f[i][0] = mf_prev[i];
    d.indi.moment_f[i][1] = mf_d[i];
  }
  // this instant's gyro and rotor speeds, and the command
  const double rate[3] = {0.23, -0.12, 0.06}, w[4] = {620.0, 600.0, 580.0, 615.0};
  for (int i = 0; i < 3; i++) d.sensed.rate[i] = rate[i];
  for (int i = 0; i < 4; i++) d.sensed.omega[i] = w[i];
  const double in[4] = {14.0, 0.5, -0.3, 0.2};
  double out[4];
  qw_indi_rates(&m, &d, in, out);
  // by hand: x+ = u + phi (x - u, v) per channel
  double e[2][2];
  expm2(25.0, 0.6, 0.001, e);
  double mo[3];
  plus_moments(w, mo);
  assert_near(out[0], 14.0, 0.0);
  for (int i = 0; i < 3; i++) {
    double r0 = rate[i] + e[0][0] * (rf[i][0] - rate[i]) + e[0][1] * rf[i][1];
    double r1 = e[1][0] * (rf[i][0] - rate[i]) + e[1][1] * rf[i][1];
    double m0 = mo[i] + e[0][0] * (mf_prev[i] - mo[i]) + e[0][1] * mf_d[i];
    double expect = m0 + J[i] * (k[i] * (in[i + 1] - r0) - r1);
    assert_near(d.indi.rate_f[i][0], r0, 1e-13);
    assert_near(d.indi.rate_f[i][1], r1, 1e-10);
    assert_near(d.indi.moment_f[i][0], m0, 1e-13);
    assert_near(out[i + 1], expect, 1e-12);
    assert_near(d.rate_cmd[i], in[i + 1], 0.0);
  }
  // the same through the interface: a rates command closed to a wrench, and aliasing in/out
  qw_data d2;
  qw_reset(&m, &d2, 1);
  d2.indi = d.indi;  // the state after the update above
  d2.sensed = d.sensed;
  qw_indi_state before = d2.indi;
  qw_command c = {QW_CMD_RATES, {14.0, 0.5, -0.3, 0.2}};
  assert_int_equal(qw_control_lower(&m, &d2, &c, QW_CMD_WRENCH, &c), 0);
  qw_data d3 = d2;
  d3.indi = before;
  double v[4] = {14.0, 0.5, -0.3, 0.2};
  qw_indi_rates(&m, &d3, v, v);
  for (int i = 0; i < 4; i++) assert_near(c.v[i], v[i], 0.0);
}

// the first call starts the filters at the sample: no derivative yet, the moments of the
// sensed rotor speeds plus J k (rate_cmd - rate)
static void test_first_call_primes(void** state) {
  (void)state;
  const char* sets[] = {"controller.type=indi", "scenario.init_rates=10,-20,5", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  assert_int_equal(d.indi.primed, 0);
  const double w[4] = {650.0, 640.0, 655.0, 630.0};
  for (int i = 0; i < 4; i++) d.sensed.omega[i] = w[i];
  double mo[3];
  plus_moments(w, mo);
  const double in[4] = {12.0, 0.1, 0.2, -0.1};
  double out[4];
  qw_indi_rates(&m, &d, in, out);
  assert_int_equal(d.indi.primed, 1);
  const double J[3] = {0.041, 0.041, 0.043};
  for (int i = 0; i < 3; i++) {
    assert_near(d.indi.rate_f[i][0], d.sensed.rate[i], 0.0);
    assert_near(d.indi.rate_f[i][1], 0.0, 0.0);
    assert_rel(out[i + 1], mo[i] + J[i] * 40.0 * (in[i + 1] - d.sensed.rate[i]), 1e-13);
  }
  assert_near(d.sensed.rate[0], 10.0 * QWT_DEG, 1e-15);
}

// ---------------------------------------------------------------- flights

static const char* const STILL[] = {"wind.shear.enabled=false", "wind.gust.enabled=false",
                                    "wind.turbulence.enabled=false"};

// still air, released tilted (10, -8 deg), yawed 20 deg off and turning: back to the hover
// point and level. Measured at 20 s: position error 2.1e-5 m, |p| + |q| + |r| 2.3e-6 rad/s.
static void test_hover_still_air_converges(void** state) {
  (void)state;
  const char* sets[] = {STILL[0], STILL[1], STILL[2], "controller.type=indi",
                        "scenario.init_euler=10,-8,20", "scenario.init_rates=30,-20,15",
                        "scenario.duration=20", "scenario.stats_t0=0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  assert_int_equal(qwt_run(&m, 1, &d, NULL), QW_OK);
  double e2 = 0.0;
  for (int i = 0; i < 3; i++) e2 += qw_sq(d.body.pos[i] - m.scenario.ref_offset[i]);
  print_message("still-air hover at 20 s: error %.3g m, euler %.3g %.3g %.3g deg, rates %.3g\n",
                sqrt(e2), d.euler[0] / QWT_DEG, d.euler[1] / QWT_DEG, d.euler[2] / QWT_DEG,
                fabs(d.body.rate[0]) + fabs(d.body.rate[1]) + fabs(d.body.rate[2]));
  assert_true(sqrt(e2) < 1e-3);
  for (int i = 0; i < 3; i++) {
    assert_true(fabs(d.euler[i]) < 0.01 * QWT_DEG);
    assert_true(fabs(d.body.rate[i]) < 1e-4);
  }
}

// 1 m step in x (released 1 m north of the command, still air): the outer loops are the
// cascade's, so the response is the cascade's within a few per cent. Measured: overshoot
// 18.5 % (cascade 17.9 %), inside the 5 % band from 5.45 s, error 0.02 % at 15 s.
// Bounds: overshoot < 25 %, inside +-5 % from 7 s on, |error| < 0.1 % from 15 s, tilt < 15 deg.
static void test_step_settles(void** state) {
  (void)state;
  const char* sets[] = {STILL[0], STILL[1], STILL[2], "controller.type=indi",
                        "scenario.init_pos=1,0,-5", "scenario.duration=20",
                        "scenario.stats_t0=0", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  double over = 0.0, t_out = 0.0, err15 = 0.0, tilt = 0.0;
  for (long i = 0; i < 20000; i++) {
    assert_int_equal(qw_step(&m, &d), QW_OK);
    const double e = d.body.pos[0];  // command x = 0, start 1
    over = fmax(over, -e);
    if (fabs(e) > 0.05) t_out = d.time;
    if (d.time >= 15.0 - 1e-9) err15 = fmax(err15, fabs(e));
    tilt = fmax(tilt, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
  }
  print_message("indi 1 m step: overshoot %.2f %%, last outside 5 %% at %.3f s, err >= 15 s "
                "%.4f %%, max tilt %.2f deg\n", 100 * over, t_out, 100 * err15, tilt / QWT_DEG);
  assert_true(over < 0.25);
  assert_true(over > 0.01);  // the cascade's outer loops do overshoot
  assert_true(t_out < 7.0);
  assert_true(err15 < 1e-3);
  assert_true(tilt < 15.0 * QWT_DEG);
}

// the paper's hover and tracking in the paper's wind (shear 5 m/s, the gust, Dryden
// turbulence, from 10 s), 60 s, seeds 1..3: no divergence, RMS position error over the
// window 20..60 s below 0.05 m in hover (measured 0.0305, 0.0333, 0.0368 m; the cascade
// 0.0304 m on seed 1) and 0.30 m in tracking (measured 0.234..0.237 m: the position loop's
// lag on the 1 m sine, as the cascade)
static void test_paper_wind_holds(void** state) {
  (void)state;
  for (int track = 0; track < 2; track++)
    for (uint64_t seed = 1; seed <= 3; seed++) {
      qw_model m = qw_model_default();
      if (track) qw_scenario_set_track(&m);
      qwt_apply(&m, (const char* const[]){"controller.type=indi", NULL});
      qwt_compile(&m);
      qw_data d;
      qw_reset(&m, &d, seed);
      double s2 = 0.0, n = 0.0, tilt = 0.0;
      for (long i = 0; i < 60000; i++) {
        int rc = qw_step(&m, &d);
        if (rc) {
          print_error("%s seed %d: %s at %g s\n", track ? "track" : "hover", (int)seed,
                      qw_divergence_name(rc), d.time);
          fail();
        }
        if (d.time >= 20.0 - 1e-9) {
          for (int k = 0; k < 3; k++) s2 += qw_sq(d.body.pos[k] - d.ref_pos[k]);
          n++;
        }
        tilt = fmax(tilt, fmax(fabs(d.euler[0]), fabs(d.euler[1])));
      }
      const double rms = sqrt(s2 / n);
      print_message("%s seed %d: RMS error %.4f m, max tilt %.2f deg\n", track ? "track" : "hover",
                    (int)seed, rms, tilt / QWT_DEG);
      assert_true(rms < (track ? 0.30 : 0.05));
      assert_true(tilt < 15.0 * QWT_DEG);
      assert_int_equal(d.n_clamped, 0);
    }
}

// ---------------------------------------------------------------- rates-level flights

typedef struct rate_cmd {
  double thrust;
  double t_on;     // the rate step's start, s
  double rate[3];  // the step, rad/s
} rate_cmd;

static int rates_fn(const qw_model* m, qw_data* d, qw_command* c, void* user) {
  (void)m;
  const rate_cmd* r = user;
  c->level = QW_CMD_RATES;
  c->v[0] = r->thrust;
  for (int i = 0; i < 3; i++) c->v[i + 1] = d->time >= r->t_on - 1e-12 ? r->rate[i] : 0.0;
  return 0;
}

// the gain of the filter's value channel for any bounded input: sum of |impulse response|
// over the controller instants (x+ = u + phi (x - u, v), unit input at the first instant)
static double filter_l1(const qw_model* m) {
  double e[2][2];
  expm2(m->controller.indi.f_cut, m->controller.indi.zeta, m->derived.ctrl_dt, e);
  double x = 1.0 - e[0][0], v = -e[1][0], l1 = fabs(x);  // after the unit sample
  for (int k = 0; k < 100000; k++) {
    double x2 = e[0][0] * x + e[0][1] * v, v2 = e[1][0] * x + e[1][1] * v;
    x = x2;
    v = v2;
    l1 += fabs(x);
  }
  return l1;
}

// a rate command far past what the rotors give: the mixer saturates, and the filtered rotor
// moments, of the measured (saturated) rotor speeds, stay within the largest moment times
// the filter's l1 gain (1.096 with zeta 0.7) while the commanded moment runs far past the
// largest: no wind-up (filtering the commanded moments instead would integrate the
// acceleration deficit without bound). Back to zero, the rate returns without overshoot
// past 2 % of the step. Measured: 118 instants saturated, commanded up to 4.92 N m, |M_f|
// up to 1.674 N m against 1.601 N m, overshoot 0.0002 rad/s.
static void test_saturation_no_windup(void** state) {
  (void)state;
  const char* sets[] = {STILL[0], STILL[1], STILL[2], "controller.type=indi",
                        "scenario.max_rate=3000", "scenario.max_tilt=89", NULL};
  qw_model m = qwt_model(sets);
  qw_data d;
  qw_reset(&m, &d, 1);
  // 3 rad/s of roll for 0.25 s (needs 120 rad/s^2 at first, the rotors give 39), then 0
  rate_cmd r = {m.vehicle.mass * m.env.gravity, 0.0, {3.0, 0.0, 0.0}};
  double mf_max = 0.0, under = 0.0, sat_steps = 0.0, u_max = 0.0;
  for (long i = 0; i < 1000; i++) {
    if (i == 250) r.rate[0] = 0.0;
    assert_int_equal(qw_step_with(&m, &d, rates_fn, &r), QW_OK);
    mf_max = fmax(mf_max, fabs(d.indi.moment_f[0][0]));
    u_max = fmax(u_max, fabs(d.u[1]));
    if (fabs(d.u[1]) > m.derived.par.torque_max[0]) sat_steps++;
    if (i > 250) under = fmin(under, d.body.rate[0]);
  }
  const double l1 = filter_l1(&m);
  print_message("saturated: %g instants past the largest moment (commanded up to %.3f N m), "
                "|M_f| <= %.4f N m (largest %.4f, l1 gain %.4f), overshoot %.4f rad/s\n",
                sat_steps, u_max, mf_max, m.derived.par.torque_max[0], l1, -under);
  assert_true(sat_steps > 20.0);  // the command did saturate
  assert_true(u_max > 2.0 * m.derived.par.torque_max[0]);
  assert_true(l1 > 1.0 && l1 < 1.1);
  assert_true(mf_max <= l1 * m.derived.par.torque_max[0] * (1.0 + 1e-12));
  assert_true(under > -0.02 * 3.0);
  assert_true(fabs(d.body.rate[0]) < 1e-3);
}

// The point of INDI. A step of an unmodelled roll moment: the drag moment of the paper's
// form, 1/2 rho c_x S_x V^2 d, with the lever d (vehicle.arm) 10 m on a custom layout that
// keeps the paper's rotors (d enters nothing else), in a 2 m/s wind from the north switched
// on at 0.5 s: 0.27 N m (17 % of the largest roll moment; it falls by 7 % over the 2 s as
// the vehicle drifts downwind). Rates commanded zero, thrust m g, aero drag only; with
// instantaneous rotors and with a 12.5 ms rotor lag.
// Fair comparison: the rate PID is Table 2's; INDI's k_rate is the largest whole number
// whose nominal rate step (0.5 rad/s, still air) reaches 90 % no sooner than the PID's,
// so INDI is no faster in tracking and what differs is the structure: INDI feeds the
// measured angular acceleration back at once, the PID waits for its integral.
// Measured (roll rate error; no lag, then 12.5 ms lag): k_rate 14 and 13 (t90 0.146 s and
// 0.139 s vs the PID's 0.137 s and 0.134 s); peak, INDI/PID, 0.051/0.119 and 0.110/0.121
// rad/s; integral of |error| 0.0038/0.0559 and 0.0102/0.0560 rad (the roll angle the
// disturbance costs); last above 5 mrad/s at 0.16/0.96 s and 0.21/0.94 s after the onset.
// Bounds: INDI's peak below the PID's, its integral below 30 % and its settling below half.
typedef struct dist_metrics {
  double peak, iabs, t_last, t90;
} dist_metrics;

static qw_model dist_model(const char* type, double k_rate, double tau, int wind) {
  char kr[64], tu[64];
  snprintf(kr, sizeof kr, "controller.indi.k_rate=%.17g,%.17g,%.17g", k_rate, k_rate, k_rate);
  snprintf(tu, sizeof tu, "vehicle.motor_tau=%.17g", tau);
  const char* sets[] = {"vehicle.layout=custom", "vehicle.rotors=4",
                        "vehicle.rotor1.pos=0.225,0,0", "vehicle.rotor1.spin=ccw",
                        "vehicle.rotor2.pos=0,0.225,0", "vehicle.rotor2.spin=cw",
                        "vehicle.rotor3.pos=-0.225,0,0", "vehicle.rotor3.spin=ccw",
                        "vehicle.rotor4.pos=0,-0.225,0", "vehicle.rotor4.spin=cw",
                        "vehicle.arm=10", "aero.case=drag", STILL[1], STILL[2],
                        wind ? "wind.shear.enabled=true" : "wind.shear.enabled=false",
                        "wind.shear.t_start=0.5", "wind.shear.v_ref=2", "wind.shear.h_ref=5",
                        "wind.shear.azimuth=180", type, kr, tu, NULL};
  return qwt_model(sets);
}

// time to 90 % of a 0.5 rad/s roll-rate step in still air
static double nominal_t90(const qw_model* m) {
  qw_data d;
  qw_reset(m, &d, 1);
  rate_cmd s = {m->vehicle.mass * m->env.gravity, 0.1, {0.5, 0.0, 0.0}};
  for (long i = 0; i < 1000; i++) {
    assert_int_equal(qw_step_with(m, &d, rates_fn, &s), QW_OK);
    if (d.body.rate[0] >= 0.45) return d.time - 0.1;
  }
  return 1e9;
}

static dist_metrics disturbance(const qw_model* m) {
  dist_metrics r = {0.0, 0.0, 0.0, nominal_t90(m)};
  qw_model mw = *m;
  mw.wind.shear.enabled = 1;
  qwt_compile(&mw);
  qw_data d;
  qw_reset(&mw, &d, 1);
  rate_cmd c = {mw.vehicle.mass * mw.env.gravity, 1e9, {0.0, 0.0, 0.0}};
  for (long i = 0; i < 2500; i++) {
    assert_int_equal(qw_step_with(&mw, &d, rates_fn, &c), QW_OK);
    if (d.time < 0.5) continue;
    const double e = fabs(d.body.rate[0]);
    r.peak = fmax(r.peak, e);
    r.iabs += e * mw.scenario.dt;
    if (e > 0.005) r.t_last = d.time - 0.5;
  }
  return r;
}

static void test_disturbance_rejection_vs_pid(void** state) {
  (void)state;
  const double taus[2] = {0.0, 0.0125};
  for (int k = 0; k < 2; k++) {
    qw_model mp = dist_model("controller.type=cascade", 40.0, taus[k], 0);
    dist_metrics p = disturbance(&mp);
    double kr = 30.0;
    for (; kr > 1.0; kr -= 1.0) {
      qw_model mi = dist_model("controller.type=indi", kr, taus[k], 0);
      if (nominal_t90(&mi) >= p.t90) break;
    }
    qw_model mi = dist_model("controller.type=indi", kr, taus[k], 0);
    dist_metrics n = disturbance(&mi);
    print_message("motor_tau %.4f s: PID  t90 %.3f s, peak %.4f rad/s, int|e| %.5f rad, "
                  "last > 5 mrad/s at %.3f s\n", taus[k], p.t90, p.peak, p.iabs, p.t_last);
    print_message("                  INDI k_rate %g: t90 %.3f s, peak %.4f rad/s, int|e| %.5f "
                  "rad, last > 5 mrad/s at %.3f s\n", kr, n.t90, n.peak, n.iabs, n.t_last);
    assert_true(kr > 5.0 && n.t90 >= p.t90);  // INDI no faster in tracking
    assert_true(p.peak > 0.05);               // the disturbance is felt
    assert_true(n.peak < p.peak);
    assert_true(n.iabs < 0.3 * p.iabs);
    assert_true(n.t_last < 0.5 * p.t_last);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_filter_transition_exact),
      cmocka_unit_test(test_filter_step_response_exact),
      cmocka_unit_test(test_single_update_closed_form),
      cmocka_unit_test(test_first_call_primes),
      cmocka_unit_test(test_hover_still_air_converges),
      cmocka_unit_test(test_step_settles),
      cmocka_unit_test(test_paper_wind_holds),
      cmocka_unit_test(test_saturation_no_windup),
      cmocka_unit_test(test_disturbance_rejection_vs_pid),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
