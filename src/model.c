// The paper's defaults (Tables 1 and 2, the study's wind and scenarios), and
// qw_model_compile: validation and the derived quantities.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static qw_pid pid(double kp, double ki, double kd, double i_limit, double out_limit) {
  qw_pid p = {kp, ki, kd, i_limit, out_limit};
  return p;
}

qw_model qw_model_default(void) {
  qw_model m;
  memset(&m, 0, sizeof m);

  // Table 1
  qw_vehicle* v = &m.vehicle;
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

  m.env.rho = 1.29;
  m.env.gravity = 9.81;

  // the study's wind, from t = 10 s (src/wind.c)
  m.wind = qw_wind_default();

  m.aero.flapping = 1;
  m.aero.drag = 1;
  m.aero.drag_moment = QW_DRAG_MOMENT_PAPER;

  // Table 2
  qw_controller* c = &m.ctrl;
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

  // point hover at 5 m
  qw_scenario* s = &m.scn;
  s->kind = QW_SCN_HOVER;
  s->duration = 60.0;
  s->dt = 0.001;
  s->integrator = QW_INT_RK4;
  s->ref_offset[2] = -5.0;
  for (int i = 0; i < 3; i++) s->ref_omega[i] = 0.2094;
  s->init_pos[2] = -5.0;
  double w_hover = sqrt(v->mass * m.env.gravity / (4.0 * v->c_thrust));
  for (int i = 0; i < 4; i++) s->open_loop_omega[i] = w_hover;
  s->stats_t0 = 20.0;
  s->stats_t1 = 0.0;
  s->log_rate = 100.0;
  s->max_tilt = 80.0 * QW_DEG;
  s->max_pos_error = 50.0;
  s->max_rate = 1000.0 * QW_DEG;
  s->ground_h = 0.0;
  return m;
}

void qw_scenario_set_track(qw_model* m) {
  qw_scenario* s = &m->scn;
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

#define FAIL(k, ...)                                       \
  do {                                                     \
    if (key) snprintf(key, key_sz, "%s", k);               \
    if (err) snprintf(err, err_sz, __VA_ARGS__);           \
    return -1;                                             \
  } while (0)

int qw_model_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz) {
  m->der.compiled = 0;  // until every check below has passed
  int n;
  const qw_param* tab = qw_params(&n);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &tab[i];
    for (int j = 0; j < p->count; j++) {
      double v = qw_param_get_number(m, p, j);
      if (!isfinite(v)) FAIL(p->key, "%s must be a finite number", p->key);
      if (p->type == QW_P_ENUM || p->type == QW_P_BOOL || p->type == QW_P_FLAGS) {
        int k = 0;
        while (p->names[k]) k++;
        if (v < 0 || v >= k) FAIL(p->key, "%s: invalid choice %g", p->key, v);
        continue;
      }
      if (p->lo_open ? !(v > p->lo) : !(v >= p->lo))
        FAIL(p->key, "%s = %g must be %s %g%s%s", p->key, v, p->lo_open ? ">" : ">=", p->lo,
             p->unit[0] ? " " : "", p->unit);
      if (!(v <= p->hi))
        FAIL(p->key, "%s = %g must be <= %g%s%s", p->key, v, p->hi, p->unit[0] ? " " : "", p->unit);
    }
  }
  qw_vehicle* v = &m->vehicle;
  qw_scenario* s = &m->scn;
  qw_derived* der = &m->der;
  if (v->omega_min >= v->omega_max)
    FAIL("vehicle.omega_min", "vehicle.omega_min (%g) must be below vehicle.omega_max (%g)",
         v->omega_min, v->omega_max);
  if (m->wind.shear.h_ref <= m->wind.shear.z0)
    FAIL("wind.shear.h_ref", "wind.shear.h_ref (%g m) must be above wind.shear.z0 (%g m)",
         m->wind.shear.h_ref, m->wind.shear.z0);
  if (s->dt >= s->duration)
    FAIL("scenario.dt", "scenario.dt (%g s) must be shorter than scenario.duration (%g s)", s->dt,
         s->duration);
  if (s->duration / s->dt > 1e10)
    FAIL("scenario.dt", "scenario.dt = %g s makes over 1e10 steps of scenario.duration (%g s)",
         s->dt, s->duration);
  if (s->log_rate * s->dt > 1.0 + 1e-9)
    FAIL("scenario.log_rate", "scenario.log_rate (%g Hz) is above the step rate (%g Hz)",
         s->log_rate, 1.0 / s->dt);
  if (s->stats_t0 >= s->duration)
    FAIL("scenario.stats_t0", "scenario.stats_t0 (%g s) must be before the end (%g s)",
         s->stats_t0, s->duration);
  if (s->stats_t1 > 0.0 && s->stats_t1 <= s->stats_t0)
    FAIL("scenario.stats_t1", "scenario.stats_t1 (%g s) must be after scenario.stats_t0 (%g s)",
         s->stats_t1, s->stats_t0);
  if (s->kind != QW_SCN_OPEN_LOOP && -s->init_pos[2] <= s->ground_h)
    FAIL("scenario.init_pos", "scenario.init_pos: the start (h = %g m) is at or below the ground "
         "(scenario.ground_h = %g m)", -s->init_pos[2], s->ground_h);
  for (int i = 0; i < 4 && s->kind == QW_SCN_OPEN_LOOP; i++)
    if (s->open_loop_omega[i] > v->omega_max)
      FAIL("scenario.open_loop_omega", "scenario.open_loop_omega[%d] = %g is above "
           "vehicle.omega_max (%g)", i, s->open_loop_omega[i], v->omega_max);

  // rotors: (x, y) in body FRD and spin (+1: counter-clockwise seen from above)
  double d = v->arm, a = d / sqrt(2.0);
  static const double plus_xy[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  static const double plus_spin[4] = {1, -1, 1, -1};
  static const double x_xy[4][2] = {{1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  static const double x_spin[4] = {1, 1, -1, -1};
  for (int i = 0; i < 4; i++) {
    if (v->layout == QW_LAYOUT_X) {
      der->rotor_pos[i][0] = a * x_xy[i][0];
      der->rotor_pos[i][1] = a * x_xy[i][1];
      der->rotor_spin[i] = x_spin[i];
    } else {
      der->rotor_pos[i][0] = d * plus_xy[i][0];
      der->rotor_pos[i][1] = d * plus_xy[i][1];
      der->rotor_spin[i] = plus_spin[i];
    }
    der->mix[0][i] = v->c_thrust;
    der->mix[1][i] = -der->rotor_pos[i][1] * v->c_thrust;  // roll: -y T
    der->mix[2][i] = der->rotor_pos[i][0] * v->c_thrust;   // pitch: x T
    der->mix[3][i] = der->rotor_spin[i] * v->c_torque;     // yaw: reaction torque
  }
  if (qw_mat_inverse_n(4, &der->mix[0][0], &der->unmix[0][0])) FAIL("vehicle.layout", "the mixer matrix is singular");
  double dw2 = v->omega_max * v->omega_max - v->omega_min * v->omega_min;
  der->torque_max[0] = der->torque_max[1] = der->torque_max[2] = 0.0;
  for (int i = 0; i < 4; i++) {
    der->torque_max[0] += 0.5 * fabs(der->rotor_pos[i][1]) * v->c_thrust * dw2;
    der->torque_max[1] += 0.5 * fabs(der->rotor_pos[i][0]) * v->c_thrust * dw2;
    der->torque_max[2] += 0.5 * v->c_torque * dw2;
  }
  der->thrust_max = 4.0 * v->c_thrust * v->omega_max * v->omega_max;
  der->inv_mass = 1.0 / v->mass;
  for (int i = 0; i < 3; i++) der->inv_inertia[i] = 1.0 / v->inertia[i];
  der->inv_dt = 1.0 / s->dt;
  der->cos_max_tilt = cos(s->max_tilt);
  der->omega_hover = sqrt(v->mass * m->env.gravity / (4.0 * v->c_thrust));
  if (s->kind != QW_SCN_OPEN_LOOP && der->thrust_max <= v->mass * m->env.gravity)
    FAIL("vehicle.omega_max", "vehicle.omega_max (%g rad/s) cannot lift the vehicle (hover needs "
         "%g rad/s)", v->omega_max, der->omega_hover);
  // the wind's checks and derived fields (src/wind.c)
  if (qw_wind_compile(m, key, key_sz, err, err_sz)) return -1;
  der->d_alpha = m->ctrl.d_tau > 0.0 ? 1.0 - exp(-s->dt / m->ctrl.d_tau) : 1.0;
  der->compiled = QW_COMPILED;
  return 0;
}
