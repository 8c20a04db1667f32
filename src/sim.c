// One step: sensors and reference (qw_step1); controller, rotors, integration,
// turbulence, outputs, divergence checks (qw_step2) (docs/model.md, "Time step").
#include <math.h>
#include <string.h>

#include "internal.h"

_Static_assert(sizeof(qw_body) == 13 * sizeof(double), "qw_body must be 13 packed doubles");

static void update_outputs(const qw_model* m, qw_data* d) {
  qw_euler_of_quat(d->body.quat, d->euler);
  qw_wind_eval(m, d, d->time, d->body.pos, &d->wind);
  for (int i = 0; i < 3; i++) d->airspeed[i] = d->body.vel[i] - d->wind.total[i];
}

int qw_reset(const qw_model* m, qw_data* d, uint64_t seed) {
  memset(d, 0, sizeof *d);
  if (m->derived.compiled != QW_COMPILED) {
    d->diverged = QW_ERR_NOT_COMPILED;  // qw_step returns it
    return QW_ERR_NOT_COMPILED;
  }
  const qw_scenario* s = &m->scenario;
  for (int i = 0; i < 3; i++) {
    d->body.pos[i] = s->init_pos[i];
    d->body.vel[i] = s->init_vel[i];
    d->body.rate[i] = s->init_rates[i];
  }
  qw_quat_from_euler(s->init_euler[0], s->init_euler[1], s->init_euler[2], d->body.quat);
  for (int i = 0; i < m->derived.n_rotor; i++) {
    d->omega[i] = s->kind == QW_SCN_OPEN_LOOP ? s->open_loop_omega[i] : m->derived.omega_hover[i];
    d->omega_cmd[i] = d->omega[i];
  }
  d->seed = seed;
  qw_rng_seed(&d->rng, seed);
  qw_wind_reset(m, d);  // turbulence due at once: a stationary draw (src/wind.c)
  update_outputs(m, d);
  for (int i = 0; i < 3; i++) d->ref_pos[i] = s->ref_offset[i];
  d->u[0] = s->kind == QW_SCN_OPEN_LOOP ? 0.0 : m->vehicle.mass * m->env.gravity;
  d->att_cmd[2] = s->yaw_cmd;
  // the controller's output and the delay line start at the initial rotor speeds
  for (int i = 0; i < m->derived.n_rotor; i++) {
    d->omega_ctrl[i] = d->omega[i];
    for (int k = 0; k < QW_DELAY_MAX; k++) d->delay_line[k][i] = d->omega[i];
  }
  qw_sensors_reset(m, d, seed);
  qw_sensors_truth(m, d);
  return QW_OK;
}

static int check(const qw_model* m, const qw_data* d) {
  const qw_scenario* s = &m->scenario;
  // x 0.0 is NaN exactly when x is not finite: one test for the state
  const double* x = (const double*)&d->body;
  double z = x[0] * 0.0;
  for (int i = 1; i < 13; i++) z += x[i] * 0.0;
  if (z != z) return QW_DIV_NONFINITE;
  // tilt of the body z axis from the vertical: cos = R[2][2] = 1 - 2(x^2 + y^2)
  const double* q = d->body.quat;
  double c = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
  if (c < m->derived.cos_max_tilt) return QW_DIV_TILT;
  double e2 = 0.0;
  for (int i = 0; i < 3; i++) e2 += qw_sq(d->body.pos[i] - d->ref_pos[i]);
  if (s->kind != QW_SCN_OPEN_LOOP && e2 > s->max_pos_error * s->max_pos_error) return QW_DIV_POSITION;
  for (int i = 0; i < 3; i++)
    if (fabs(d->body.rate[i]) > s->max_rate) return QW_DIV_RATE;
  if (-d->body.pos[2] <= s->ground_h) return QW_DIV_GROUND;
  return QW_OK;
}

int qw_step1(const qw_model* m, qw_data* d) {
  if (d->diverged) return d->diverged;
  d->ctrl_due = d->ctrl_count == 0;
  qw_sensors_update(m, d);
  if (m->derived.ref_still) {  // qw_reference of a reference without a sine
    for (int i = 0; i < 3; i++) {
      d->ref_pos[i] = m->scenario.ref_offset[i];
      d->ref_vel[i] = 0.0;
    }
  } else {
    qw_reference(&m->scenario, d->time, d->ref_pos, d->ref_vel);
  }
  return QW_OK;
}

int qw_step2(const qw_model* m, qw_data* d, const qw_command* cmd) {
  const qw_scenario* s = &m->scenario;
  if (d->diverged) return d->diverged;
  const int n = m->derived.n_rotor;
  if (d->ctrl_due) {
    if (!cmd) {
      qw_control_builtin(m, d, &d->cmd);
      cmd = &d->cmd;
    }
    int r = qw_control_apply(m, d, cmd);
    if (r) return d->diverged = r;
    d->ctrl_count = m->derived.ctrl_every;
  }
  d->ctrl_count--;
  // rotors: with a lag, the step is flown on the mean of the exact first-order
  // response over the step, and omega ends the step at the response's end value
  double w_step[QW_ROTOR_MAX];
  const double* w_fly = d->omega;  // the speeds the step is flown on
  if (n == 4 && m->controller.delay == 0 && !(m->vehicle.motor_tau > 0.0)) {
    // the quad without delay or lag (the paper's): the controller's speeds commanded and
    // applied in one copy
    for (int i = 0; i < 4; i++) d->omega[i] = d->omega_cmd[i] = d->omega_ctrl[i];
  } else {
    qw_control_delay(m, d);
    if (m->vehicle.motor_tau > 0.0) {
      const double a = m->derived.motor_a, mean = m->derived.motor_mean;
      for (int i = 0; i < n; i++) {
        double e = d->omega[i] - d->omega_cmd[i];
        w_step[i] = d->omega_cmd[i] + e * mean;
        d->omega[i] = d->omega_cmd[i] + e * a;
      }
      w_fly = w_step;
    } else {
      for (int i = 0; i < n; i++) d->omega[i] = d->omega_cmd[i];
    }
  }

  // the wind's V (speed relative to the mean wind) at the start of the step (src/wind.c)
  qw_wind_prepare(m, d);

  for (int i = 0; i < 3; i++) d->sensor.vel_prev[i] = d->body.vel[i];
  qw_integrate(m, d, w_fly, &d->body);
  d->step++;
  d->time = (double)d->step * s->dt;

  // distance-domain gusts, turbulence filters or their onset (src/wind.c)
  qw_wind_advance(m, d);
  update_outputs(m, d);
  d->diverged = check(m, d);
  return d->diverged;
}

int qw_step(const qw_model* m, qw_data* d) {
  int r = qw_step1(m, d);
  return r ? r : qw_step2(m, d, NULL);
}

int qw_step_with(const qw_model* m, qw_data* d, qw_control_fn fn, void* user) {
  int r = qw_step1(m, d);
  if (r) return r;
  if (!d->ctrl_due) return qw_step2(m, d, NULL);
  qw_command* cmd = &d->cmd;  // arrives holding the last instant's command
  if (fn(m, d, cmd, user)) {
    d->fault_step = d->step;
    d->fault_index = -1;
    d->fault_value = 0.0;
    return d->diverged = QW_DIV_COMMAND;
  }
  return qw_step2(m, d, cmd);
}

#define QW_DIV_TEXT_(e, v, name, text) [v] = text,
#define QW_DIV_NAME_(e, v, name, text) [v] = name,
static const char* const div_text[QW_DIV_COUNT] = {QW_DIVERGENCE_LIST(QW_DIV_TEXT_)};
static const char* const div_names[QW_DIV_COUNT] = {QW_DIVERGENCE_LIST(QW_DIV_NAME_)};

const char* qw_divergence_name(int code) {
  if (code == QW_ERR_NOT_COMPILED) return "model not compiled (qw_model_compile did not succeed)";
  return code >= 0 && code < QW_DIV_COUNT ? div_text[code] : "unknown";
}

const char* qw_divergence_code_name(int code) {
  return code >= 0 && code < QW_DIV_COUNT ? div_names[code] : NULL;
}

int qw_divergence_parse(const char* name) {
  for (int i = 0; name && i < QW_DIV_COUNT; i++)
    if (strcmp(name, div_names[i]) == 0) return i;
  return -1;
}
