// One step of one vehicle: sensors and reference (qw_step1); controller, rotors, integration,
// turbulence, outputs, divergence checks (qw_step2) (docs/model.md, "Time step"). The
// single-vehicle driver of the step's stages (src/stage.h): its state is qw_data itself;
// the batch's kernel (src/batch/batch_kernel.h) drives the same stages over its rows.
#include <math.h>
#include <string.h>

#include "control.h"
#include "sensors.h"
#include "integrator.h"
#include "sim.h"
#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

_Static_assert(sizeof(qw_body) == 13 * sizeof(double), "qw_body must be 13 packed doubles");
_Static_assert(sizeof(qw_ctl_trace) == 13 * sizeof(double), "qw_ctl_trace: 13 doubles");

// the outputs at d->time (field: the gridded field's too); 1 if the vehicle is beyond it
static inline __attribute__((always_inline)) int update_outputs(const qw_model* m, qw_data* d,
                                                                const int field) {
  qs_euler(d->body.quat, d->euler);
  qw_wind_outputs(m, d, d->time, d->body.pos, &d->wind);
  const int out = field && qw_wind_field_outputs(m, d->time, d->body.pos, &d->wind);
  for (int i = 0; i < 3; i++) d->airspeed[i] = d->body.vel[i] - d->wind.total[i];
  return out;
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
  qw_wind_reset(m, d);  // turbulence due at once: a stationary draw (src/wind/wind.c)
  (void)update_outputs(m, d, m->wind.field.enabled);  // beyond the field: the first step ends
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

// the rotors, the wind's V and the integration of one step, then the step's end (field: the
// gridded field blows; a constant in each of the step's two copies)
static inline __attribute__((always_inline)) void fly(const qw_model* m, qw_data* d, const int field) {
  const qs_ctx c = QS_CTX1(m);
  double w_buf[QW_ROTOR_MAX];
  const double* w_fly = d->omega;
  if (m->derived.n_rotor == 4 && m->controller.delay == 0 && !(m->vehicle.motor_tau > 0.0)) {
    // the quad without delay or lag (the paper's): the controller's speeds commanded and
    // applied in one copy
    for (int i = 0; i < 4; i++) d->omega[i] = d->omega_cmd[i] = d->omega_ctrl[i];
  } else {
    qw_control_delay(m, d);
    w_fly = qs_rotor_lag(&c, d->omega_cmd, d->omega, w_buf);
  }
  // the wind's V (speed relative to the mean wind) and the log cache at the step's start
  qw_wind_prepare(m, d);
  for (int i = 0; i < 3; i++) d->sensor.vel_prev[i] = d->body.vel[i];
  qs_wplan plan;
  qs_wind_plan(m, d->time, m->scenario.dt, &d->wind_state.mean_final, &plan);
  const qw_wind_state* ws = &d->wind_state;
  qs_step_in in = {.lc = ws->log_h, .held = ws->held, .held_live = ws->held_live, .plan = &plan,
                   .t = d->time, .field = field};
  qs_rotor_wrench(&c, w_fly, in.U);
  qs_integrate(&c, &in, d->body.x);
  d->step++;
  d->time = (double)d->step * m->scenario.dt;
  // distance-domain gusts, turbulence filters or their onset (src/wind/wind.c)
  qw_wind_advance(m, d);
  // beyond the field with outside = stop: the run ends, unless a check of qw_step2 says why first
  if (update_outputs(m, d, field) && m->wind.field.outside == QW_FIELD_STOP) d->diverged = QW_DIV_FIELD;
}

int qw_step2(const qw_model* m, qw_data* d, const qw_command* cmd) {
  if (d->diverged) return d->diverged;
  if (d->ctrl_due) {
    int r = qw_control_run(m, d, cmd);
    if (r) return d->diverged = r;
    d->ctrl_count = m->derived.ctrl_every;
  }
  d->ctrl_count--;
  fly(m, d, m->wind.field.enabled);
  const qs_ctx c = QS_CTX1(m);
  vi code = QW_OK;
  if (qs_diverged(&c, d->body.x, d->ref_pos, &code)) d->diverged = (int)code;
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
