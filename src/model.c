// The paper's defaults (Tables 1 and 2, the study's wind and scenarios), and
// qw_model_compile: validation and the derived quantities, among them the rotors of the
// layout, the effectiveness matrix B and its allocation (docs/model.md, "Rotors and mixer").
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control_indi.h"

static int rotors_compile(const qw_vehicle* v, double gravity, qw_derived* der, char* key,
                          size_t key_sz, char* err, size_t err_sz);

static qw_pid pid(double kp, double ki, double kd, double i_limit, double out_limit) {
  qw_pid p = {kp, ki, kd, i_limit, out_limit};
  return p;
}

// Table 1
static void vehicle_default(qw_vehicle* v) {
  v->mass = 1.45;
  v->arm = 0.225;
  v->inertia[0] = 0.041;
  v->inertia[1] = 0.041;
  v->inertia[2] = 0.043;
  v->k_flap = 0.1;
  v->l_flap = 0.065;
  v->c_thrust = 8.517e-6;
  v->c_torque = 2.026e-7;
  for (int i = 0; i < 3; i++) v->c_drag[i] = 0.23;
  v->area[0] = 0.045;
  v->area[1] = 0.045;
  v->area[2] = 0.18;
  v->omega_min = 0.0;
  v->omega_max = 914.0;  // thrust/weight 2.0 with Table 1's m and c_T
  v->motor_tau = 0.0;
  v->layout = QW_LAYOUT_PLUS;
  v->rotors = 4;  // the custom layout's count; the presets set their own
}

// Table 2, and the other controllers' gains (docs/controllers.md, "Gains")
static void controller_default(qw_controller* c) {
  c->pos_kp[0] = 1.0;
  c->pos_kp[1] = 1.0;
  c->pos_kp[2] = 1.0;
  c->vel[0] = pid(12.0, 7.0, 2.0, 15.0, 30.0);   // -> tilt, deg
  c->vel[1] = pid(12.0, 7.0, 2.0, 15.0, 30.0);
  c->vel[2] = pid(100.0, 10.0, 0.1, 5.0, 10.0);  // -> m/s^2
  c->att_kp[0] = 5.0;  // roll
  c->att_kp[1] = 5.0;  // pitch
  c->att_kp[2] = 2.0;  // yaw
  c->rate[0] = pid(1.0, 3.0, 0.06, 0.3, 1.0);   // -> fraction of the largest moment
  c->rate[1] = pid(1.0, 3.0, 0.06, 0.3, 1.0);
  c->rate[2] = pid(10.0, 8.0, 0.2, 0.3, 1.0);
  c->tilt_unit = QW_TILT_DEG;
  c->d_tau = 0.01;
  c->tilt_max = 30.0 * QW_DEG;
  c->vel_max[0] = c->vel_max[1] = 5.0;
  c->vel_max[2] = 3.0;
  c->rate_max[0] = c->rate_max[1] = 220.0 * QW_DEG;
  c->rate_max[2] = 200.0 * QW_DEG;
  c->ff_velocity = 0.0;
  c->type = QW_CTRL_CASCADE;
  c->frequency = 0.0;  // every step, as the paper
  c->delay = 0;
  c->on_limit = QW_LIMIT_CLAMP;
  for (int i = 0; i < 3; i++) {
    // se3: translation wn 3 rad/s, roll/pitch 15 rad/s, yaw 6 rad/s, zeta 0.9
    c->se3.kx[i] = 9.0;
    c->se3.kv[i] = 5.4;
    c->se3.kr[i] = i < 2 ? 225.0 : 36.0;
    c->se3.kw[i] = i < 2 ? 27.0 : 10.8;
    c->indi.k_rate[i] = 40.0;  // indi: docs/controllers.md, "INDI"
  }
  c->indi.f_cut = 30.0;
  c->indi.zeta = 0.7;
}

// off (the controller sees the true state, as in the paper). When on: the IMU of PX4's
// Gazebo Iris model, motion capture at 100 Hz with mm noise (docs/controllers.md,
// "Sensors", for the sources)
static void sensors_default(qw_sensors* n) {
  n->enabled = 0;
  n->gyro_noise = 1.8665e-4;
  n->gyro_bias_walk = 3.8785e-5;
  n->accel_noise = 1.86e-3;
  n->accel_bias_walk = 6.0e-3;
  n->att_noise = 0.1 * QW_DEG;
  n->pos_noise = 1.0e-3;
  n->vel_noise = 0.01;
  n->pos_rate = 100.0;
}

// point hover at 5 m
static void scenario_default(const qw_vehicle* v, double gravity, qw_scenario* s) {
  s->kind = QW_SCN_HOVER;
  s->duration = 60.0;
  s->dt = 0.001;
  s->integrator = QW_INT_RK4;
  s->ref_offset[2] = -5.0;
  for (int i = 0; i < 3; i++) s->ref_omega[i] = 0.2094;
  s->init_pos[2] = -5.0;
  // open loop: every rotor at its hover speed (the one computation, rotors_compile)
  qw_derived rot;
  if (rotors_compile(v, gravity, &rot, NULL, 0, NULL, 0) == 0)
    for (int i = 0; i < QW_ROTOR_MAX; i++) s->open_loop_omega[i] = rot.omega_hover[i < rot.n_rotor ? i : 0];
  s->stats_t0 = 20.0;
  s->stats_t1 = 0.0;
  s->log_rate = 100.0;
  s->log_digits = 9;
  s->max_tilt = 80.0 * QW_DEG;
  s->max_pos_error = 50.0;
  s->max_rate = 1000.0 * QW_DEG;
  s->ground_h = 0.0;
}

qw_model qw_model_default(void) {
  qw_model m;
  memset(&m, 0, sizeof m);
  vehicle_default(&m.vehicle);
  m.env.rho = 1.29;
  m.env.gravity = 9.81;
  m.wind = qw_wind_default();  // the study's wind, from t = 10 s
  m.aero.flapping = 1;
  m.aero.drag = 1;
  m.aero.drag_moment = QW_DRAG_MOMENT_PAPER;
  controller_default(&m.controller);
  sensors_default(&m.sensors);
  scenario_default(&m.vehicle, m.env.gravity, &m.scenario);
  return m;
}

void qw_scenario_set_track(qw_model* m) {
  qw_scenario* s = &m->scenario;
  s->kind = QW_SCN_TRACK;
  s->ref_offset[0] = s->ref_offset[1] = 0.0;
  s->ref_offset[2] = -5.0;
  s->ref_amp[0] = s->ref_amp[1] = 1.0;
  s->ref_amp[2] = -1.0;  // h = 5 + sin: z = -5 - sin
  for (int i = 0; i < 3; i++) {
    s->ref_omega[i] = 0.2094;
    s->ref_phase[i] = 0.0;
  }
  s->yaw_cmd = 0.0;
}

// ---------------------------------------------------------------- compile

// preset unit positions (x, y) (times vehicle.arm) and spins (+1 CCW seen from above)
static const double plus_xy[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
static const double plus_spin[4] = {1, -1, 1, -1};
static const double x_xy[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};  // times 1/sqrt(2)
static const double x_spin[4] = {1, 1, -1, -1};

// rotor i of a ring of n rotors, the first at az0 from the nose toward the right,
// numbered clockwise seen from above, spins alternating from CCW
static void ring(int n, double az0, double d, qw_derived* der) {
  for (int i = 0; i < n; i++) {
    double az = az0 + 2.0 * QW_PI * i / n;
    der->rotor_pos[i][0] = d * cos(az);
    der->rotor_pos[i][1] = d * sin(az);
    der->rotor_spin[i] = (i % 2 == 0) ? 1.0 : -1.0;
  }
}

// positions and spins of the layout; every rotor gets the vehicle-wide coefficients
static void place_preset(const qw_vehicle* v, qw_derived* der) {
  double d = v->arm, a = d / sqrt(2.0);
  switch (v->layout) {
    case QW_LAYOUT_X:
    case QW_LAYOUT_X8:
      der->n_rotor = v->layout == QW_LAYOUT_X ? 4 : 8;
      for (int i = 0; i < der->n_rotor; i++) {
        // X8: rotors 5..8 under 1..4, turning the other way
        int k = i % 4;
        der->rotor_pos[i][0] = a * x_xy[k][0];
        der->rotor_pos[i][1] = a * x_xy[k][1];
        der->rotor_spin[i] = i < 4 ? x_spin[k] : -x_spin[k];
      }
      break;
    case QW_LAYOUT_HEX:
      der->n_rotor = 6;
      ring(6, QW_PI / 6.0, d, der);
      break;
    case QW_LAYOUT_OCTO:
      der->n_rotor = 8;
      ring(8, QW_PI / 8.0, d, der);
      break;
    case QW_LAYOUT_PLUS:
    default:
      der->n_rotor = 4;
      for (int i = 0; i < 4; i++) {
        der->rotor_pos[i][0] = d * plus_xy[i][0];
        der->rotor_pos[i][1] = d * plus_xy[i][1];
        der->rotor_spin[i] = plus_spin[i];
      }
      break;
  }
  for (int i = 0; i < der->n_rotor; i++) {
    der->rotor_pos[i][2] = 0.0;
    der->rotor_c_thrust[i] = v->c_thrust;
    der->rotor_c_torque[i] = v->c_torque;
    der->par.w2_lo[i] = v->omega_min * v->omega_min;
    der->par.w2_hi[i] = v->omega_max * v->omega_max;
  }
}

static double or_default(double x, double dflt) { return x > 0.0 ? x : dflt; }

// the custom layout's rotors, checked
static int place_custom(const qw_vehicle* v, qw_derived* der, char* key, size_t key_sz, char* err,
                        size_t err_sz) {
  char k[48];
  if (v->rotors < 4)
    QW_FAIL("vehicle.rotors", "vehicle.rotors = %d: thrust, roll, pitch and yaw need at least 4 rotors",
         v->rotors);
  if (v->rotors > QW_ROTOR_MAX)
    QW_FAIL("vehicle.rotors", "vehicle.rotors = %d: at most %d", v->rotors, QW_ROTOR_MAX);
  der->n_rotor = v->rotors;
  for (int i = 0; i < der->n_rotor; i++) {
    const qw_rotor* r = &v->rotor[i];
    for (int j = 0; j < 3; j++) der->rotor_pos[i][j] = r->pos[j];
    der->rotor_spin[i] = r->spin == QW_SPIN_CW ? -1.0 : 1.0;
    der->rotor_c_thrust[i] = or_default(r->c_thrust, v->c_thrust);
    der->rotor_c_torque[i] = or_default(r->c_torque, v->c_torque);
    double lo = or_default(r->omega_min, v->omega_min), hi = or_default(r->omega_max, v->omega_max);
    if (!(lo < hi)) {
      snprintf(k, sizeof k, "vehicle.rotor%d.omega_min", i + 1);
      QW_FAIL(k, "%s: rotor %d's omega_min (%g rad/s) must be below its omega_max (%g rad/s)", k,
           i + 1, lo, hi);
    }
    der->par.w2_lo[i] = lo * lo;
    der->par.w2_hi[i] = hi * hi;
  }
  return 0;
}

// allocation A of B (4 x n): the inverse for n = 4, B^T (B B^T)^-1 for n > 4; -1 if B is
// rank-deficient or nearly (condition number of the row-scaled B over 1e6; the presets: 1 to 3)
static int allocate(int n, double B[4][QW_ROTOR_MAX], double A[QW_ROTOR_MAX][4]) {
  if (n == 4) {
    double b[16];
    for (int k = 0; k < 4; k++)
      for (int i = 0; i < 4; i++) b[k * 4 + i] = B[k][i];
    if (qw_mat_inverse_n(4, b, &A[0][0])) return -1;
  } else {
    double g[16], gi[16];
    for (int k = 0; k < 4; k++)
      for (int l = 0; l < 4; l++) {
        double s = 0.0;
        for (int i = 0; i < n; i++) s += B[k][i] * B[l][i];
        g[k * 4 + l] = s;
      }
    if (qw_mat_inverse_n(4, g, gi)) return -1;
    for (int i = 0; i < n; i++)
      for (int l = 0; l < 4; l++) {
        double s = 0.0;
        for (int k = 0; k < 4; k++) s += B[k][i] * gi[k * 4 + l];
        A[i][l] = s;
      }
  }
  // B' = D B with unit row sums has the allocation A D^-1: its condition number (max row
  // sums) is |A D^-1|
  double rs[4], cond = 0.0;
  for (int k = 0; k < 4; k++) {
    rs[k] = 0.0;
    for (int i = 0; i < n; i++) rs[k] += fabs(B[k][i]);
    if (!(rs[k] > 0.0)) return -1;
  }
  for (int i = 0; i < n; i++) {
    double s = 0.0;
    for (int l = 0; l < 4; l++) s += fabs(A[i][l]) * rs[l];
    if (s > cond) cond = s;
  }
  return isfinite(cond) && cond < 1e6 ? 0 : -1;
}

// the largest moments (rate loop scaling), the largest thrust and the hover speeds
static void limits(const qw_vehicle* v, double gravity, qw_derived* der) {
  const int n = der->n_rotor;
  der->par.torque_max[0] = der->par.torque_max[1] = der->par.torque_max[2] = 0.0;
  double tmax = 0.0;
  for (int i = 0; i < n; i++) {
    double dw2 = der->par.w2_hi[i] - der->par.w2_lo[i], ct = der->rotor_c_thrust[i];
    der->par.torque_max[0] += 0.5 * fabs(der->rotor_pos[i][1]) * ct * dw2;
    der->par.torque_max[1] += 0.5 * fabs(der->rotor_pos[i][0]) * ct * dw2;
    der->par.torque_max[2] += 0.5 * der->rotor_c_torque[i] * dw2;
    tmax += ct * der->par.w2_hi[i];
  }
  // a preset's identical rotors: n c_T omega_max^2 as one product (the sum may round
  // differently)
  der->par.thrust_max = v->layout != QW_LAYOUT_CUSTOM ? n * v->c_thrust * v->omega_max * v->omega_max
                                                 : tmax;
  // level hover: the allocation of (m g, 0, 0, 0); identical rotors of a symmetric layout
  // share it, sqrt(m g / (n c_T))
  double weight = v->mass * gravity;
  for (int i = 0; i < QW_ROTOR_MAX; i++) der->omega_hover[i] = 0.0;
  for (int i = 0; i < n; i++) {
    double w2 = der->par.unmix[i][0] * weight;
    der->omega_hover[i] = sqrt(qw_clamp(w2, der->par.w2_lo[i], der->par.w2_hi[i]));
  }
}

static int rotors_compile(const qw_vehicle* v, double gravity, qw_derived* der, char* key,
                      size_t key_sz, char* err, size_t err_sz) {
  for (int i = 0; i < QW_ROTOR_MAX; i++) {
    der->rotor_pos[i][0] = der->rotor_pos[i][1] = der->rotor_pos[i][2] = 0.0;
    der->rotor_spin[i] = der->rotor_c_thrust[i] = der->rotor_c_torque[i] = 0.0;
    der->par.w2_lo[i] = der->par.w2_hi[i] = 0.0;
    for (int k = 0; k < 4; k++) der->par.mix[k][i] = der->par.unmix[i][k] = 0.0;
  }
  if (v->layout == QW_LAYOUT_CUSTOM) {
    if (place_custom(v, der, key, key_sz, err, err_sz)) return -1;
  } else {
    place_preset(v, der);
  }
  const int n = der->n_rotor;
  int spin_sum = 0;
  for (int i = 0; i < n; i++) {
    double ct = der->rotor_c_thrust[i];
    der->par.mix[0][i] = ct;
    der->par.mix[1][i] = -der->rotor_pos[i][1] * ct;  // roll: -y T
    der->par.mix[2][i] = der->rotor_pos[i][0] * ct;   // pitch: x T
    der->par.mix[3][i] = der->rotor_spin[i] * der->rotor_c_torque[i];  // yaw: reaction torque
    spin_sum += der->rotor_spin[i] > 0.0 ? 1 : -1;
  }
  // all one way: yaw only from unequal c_Q/c_T ratios, ill-conditioned however B's rank falls
  if (spin_sum == n || spin_sum == -n)
    QW_FAIL("vehicle.rotor1.spin", "vehicle.rotor1.spin .. vehicle.rotor%d.spin: every rotor turns "
         "the same way, so there is no yaw control", n);
  if (allocate(n, der->par.mix, der->par.unmix)) {
    if (v->layout != QW_LAYOUT_CUSTOM)
      QW_FAIL("vehicle.layout", "vehicle.layout: the rotors cannot give independent thrust, roll, "
           "pitch and yaw");
    QW_FAIL("vehicle.rotor1.pos", "vehicle.rotor1.pos .. vehicle.rotor%d.pos and their spins cannot "
         "give independent thrust, roll, pitch and yaw (the effectiveness matrix has rank < 4)", n);
  }
  limits(v, gravity, der);
  return 0;
}

// steps of dt between events at rate hz (0: every step); -1 if hz does not divide 1/dt
static int steps_of(double hz, double dt, int* every) {
  if (hz <= 0.0) {
    *every = 1;
    return 0;
  }
  double k = 1.0 / (hz * dt);
  double r = floor(k + 0.5);
  if (r < 1.0 || r > 1e9 || fabs(k - r) > 1e-6 * r) return -1;
  *every = (int)r;
  return 0;
}

// the rest of what the step reads per vehicle (derived.par; QW_STEP_PAR_LIST): the
// vehicle's, the controller's and the bounds' (the rotors' and the wind's are formed above)
static void step_par(qw_model* m) {
  const qw_vehicle* v = &m->vehicle;
  const qw_controller* k = &m->controller;
  const qw_scenario* s = &m->scenario;
  qw_step_par* p = &m->derived.par;
  p->mass = v->mass;
  p->gravity = m->env.gravity;
  for (int i = 0; i < 3; i++) p->inertia[i] = v->inertia[i];
  p->neg_k_flap = -v->k_flap;
  p->l_flap = v->l_flap;
  p->neg_l_flap = -v->l_flap;
  p->arm = v->arm;
  for (int i = 0; i < QW_ROTOR_MAX; i++) {
    p->omega_lo[i] = sqrt(p->w2_lo[i]);
    p->omega_hi[i] = sqrt(p->w2_hi[i]);
    p->open_loop_omega[i] = s->open_loop_omega[i];
  }
  for (int l = 0; l < 6; l++) {
    const qw_pid* g = l < 3 ? &k->vel[l] : &k->rate[l - 3];
    p->pid_kp[l] = g->kp;
    p->pid_neg_kd[l] = -g->kd;
    p->pid_ki[l] = g->ki;
    p->pid_i_limit[l] = g->i_limit;
    p->pid_out_limit[l] = g->out_limit;
  }
  for (int i = 0; i < 3; i++) {
    p->pos_kp[i] = k->pos_kp[i];
    p->vel_max[i] = k->vel_max[i];
    p->att_kp[i] = k->att_kp[i];
    p->rate_max[i] = k->rate_max[i];
    p->se3_kx[i] = k->se3.kx[i];
    p->se3_kv[i] = k->se3.kv[i];
    p->se3_kr[i] = k->se3.kr[i];
    p->se3_kw[i] = k->se3.kw[i];
    p->indi_k[i] = k->indi.k_rate[i];
  }
  p->tilt_max = k->tilt_max;
  p->ff_velocity = k->ff_velocity;
  p->yaw_cmd = s->yaw_cmd;
  p->cos_yaw = cos(s->yaw_cmd);
  p->sin_yaw = sin(s->yaw_cmd);
  qw_indi_filter_phi(k->indi.f_cut, k->indi.zeta, m->derived.ctrl_dt, p->indi_phi);
  p->max_rate = s->max_rate;
  p->max_pos_err2 = s->max_pos_error * s->max_pos_error;
  p->ground_h = s->ground_h;
}

int qw_model_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz) {
  m->derived.compiled = 0;  // until every check below has passed
  int n;
  const qw_param* tab = qw_params(&n);
  for (int i = 0; i < n; i++)
    if (qw_param_check(m, &tab[i], err, err_sz)) {
      if (key) snprintf(key, key_sz, "%s", tab[i].key);
      return -1;
    }
  qw_vehicle* v = &m->vehicle;
  qw_scenario* s = &m->scenario;
  qw_derived* der = &m->derived;
  if (v->omega_min >= v->omega_max)
    QW_FAIL("vehicle.omega_min", "vehicle.omega_min (%g) must be below vehicle.omega_max (%g)",
         v->omega_min, v->omega_max);
  if (m->wind.shear.h_ref <= m->wind.shear.z0)
    QW_FAIL("wind.shear.h_ref", "wind.shear.h_ref (%g m) must be above wind.shear.z0 (%g m)",
         m->wind.shear.h_ref, m->wind.shear.z0);
  if (s->dt >= s->duration)
    QW_FAIL("scenario.dt", "scenario.dt (%g s) must be shorter than scenario.duration (%g s)", s->dt,
         s->duration);
  if (s->duration / s->dt > 1e10)
    QW_FAIL("scenario.dt", "scenario.dt = %g s makes over 1e10 steps of scenario.duration (%g s)",
         s->dt, s->duration);
  if (s->log_rate * s->dt > 1.0 + 1e-9)
    QW_FAIL("scenario.log_rate", "scenario.log_rate (%g Hz) is above the step rate (%g Hz)",
         s->log_rate, 1.0 / s->dt);
  if (s->stats_t0 >= s->duration)
    QW_FAIL("scenario.stats_t0", "scenario.stats_t0 (%g s) must be before the end (%g s)",
         s->stats_t0, s->duration);
  if (s->stats_t1 > 0.0 && s->stats_t1 <= s->stats_t0)
    QW_FAIL("scenario.stats_t1", "scenario.stats_t1 (%g s) must be after scenario.stats_t0 (%g s)",
         s->stats_t1, s->stats_t0);
  if (s->kind != QW_SCN_OPEN_LOOP && -s->init_pos[2] <= s->ground_h)
    QW_FAIL("scenario.init_pos", "scenario.init_pos: the start (h = %g m) is at or below the ground "
         "(scenario.ground_h = %g m)", -s->init_pos[2], s->ground_h);

  if (rotors_compile(v, m->env.gravity, der, key, key_sz, err, err_sz)) return -1;
  der->par.inv_mass = 1.0 / v->mass;
  for (int i = 0; i < 3; i++) der->par.inv_inertia[i] = 1.0 / v->inertia[i];
  for (int i = 0; i < der->n_rotor && s->kind == QW_SCN_OPEN_LOOP; i++)
    if (s->open_loop_omega[i] > sqrt(der->par.w2_hi[i]))
      QW_FAIL("scenario.open_loop_omega", "scenario.open_loop_omega[%d] = %g is above rotor %d's "
           "omega_max (%g)", i, s->open_loop_omega[i], i + 1, sqrt(der->par.w2_hi[i]));
  der->inv_dt = 1.0 / s->dt;
  for (int i = 0; i < 3; i++) der->par.drag_k[i] = 0.5 * m->env.rho * v->c_drag[i] * v->area[i];
  der->par.inertia_diff[0] = v->inertia[2] - v->inertia[1];
  der->par.inertia_diff[1] = v->inertia[0] - v->inertia[2];
  der->par.inertia_diff[2] = v->inertia[1] - v->inertia[0];
  der->ref_still = s->ref_amp[0] == 0.0 && s->ref_amp[1] == 0.0 && s->ref_amp[2] == 0.0;
  der->par.motor_a = der->par.motor_mean = 0.0;
  if (v->motor_tau > 0.0) {
    double r = s->dt / v->motor_tau;
    der->par.motor_a = exp(-r);
    der->par.motor_mean = (1.0 - der->par.motor_a) / r;
  }
  der->par.cos_max_tilt = cos(s->max_tilt);
  if (s->kind != QW_SCN_OPEN_LOOP && der->par.thrust_max <= v->mass * m->env.gravity)
    QW_FAIL("vehicle.omega_max", "vehicle.omega_max (%g rad/s) cannot lift the vehicle (the rotors "
         "give at most %g N, the weight is %g N)", v->omega_max, der->par.thrust_max,
         v->mass * m->env.gravity);
  // the wind's checks and derived fields (src/wind/wind.c)
  if (qw_wind_compile(m, key, key_sz, err, err_sz)) return -1;
  if (steps_of(m->controller.frequency, s->dt, &der->ctrl_every))
    QW_FAIL("controller.frequency", "controller.frequency (%g Hz) must divide the step rate (%g Hz) into a "
         "whole number of steps", m->controller.frequency, 1.0 / s->dt);
  der->pos_every = 1;
  if (m->sensors.enabled && steps_of(m->sensors.pos_rate, s->dt, &der->pos_every))
    QW_FAIL("sensors.pos_rate", "sensors.pos_rate (%g Hz) must divide the step rate (%g Hz) into a "
         "whole number of steps", m->sensors.pos_rate, 1.0 / s->dt);
  der->ctrl_dt = der->ctrl_every * s->dt;
  der->ctrl_inv_dt = 1.0 / der->ctrl_dt;
  der->par.d_alpha = m->controller.d_tau > 0.0 ? 1.0 - exp(-der->ctrl_dt / m->controller.d_tau) : 1.0;
  step_par(m);
  der->compiled = QW_COMPILED;
  return 0;
}
