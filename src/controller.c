// The paper's cascade controller, loop by loop: P position -> PID velocity -> P attitude
// -> PID rate (docs/model.md, "Controller"). src/control.c chains them by command level.
#include <math.h>

#include "internal.h"

// PID with derivative on the measurement y through a first-order low-pass,
// conditional integration and clamping of the integral and the output
static inline double pid_update(const qw_pid* g, qw_pid_state* s, double e, double y, double dt,
                         double inv_dt, double alpha) {
  if (s->primed) {
    double raw = (y - s->prev) * inv_dt;
    s->d_filt += alpha * (raw - s->d_filt);
  }
  s->prev = y;
  s->primed = 1;
  double p = g->kp * e;
  double d = -g->kd * s->d_filt;
  double i_new = s->integ + e * dt;
  double i_term = g->ki * i_new;
  if (fabs(i_term) > g->i_limit) {
    i_term = copysign(g->i_limit, i_term);
    i_new = g->ki != 0.0 ? i_term / g->ki : 0.0;
  }
  double u = p + i_term + d;
  // anti-windup: do not integrate further into a saturated output
  if (fabs(u) > g->out_limit && u * e > 0.0) {
    i_term = g->ki * s->integ;
    u = p + i_term + d;
  } else {
    s->integ = i_new;
  }
  return qw_clamp(u, -g->out_limit, g->out_limit);
}

// within [-pi, pi] remainder returns its argument exactly (the quotient rounds to 0)
static double wrap_pi(double a) { return fabs(a) <= QW_PI ? a : remainder(a, 2.0 * QW_PI); }

// position P: in = position (earth NED, m), yaw (rad), velocity feed-forward (m/s);
// out = velocity command (m/s), yaw
void qw_cascade_position(const qw_model* m, qw_data* d, const double* in, double* out) {
  const qw_controller* c = &m->controller;
  const double* pos = d->sensed.pos;
  double yaw = in[3];
  for (int i = 0; i < 3; i++) {
    double v = c->pos_kp[i] * (in[i] - pos[i]) + in[4 + i];
    out[i] = qw_clamp(v, -c->vel_max[i], c->vel_max[i]);
  }
  out[3] = yaw;
}

// velocity PID: in = velocity command (earth NED, m/s), yaw (rad); out = thrust (N),
// roll, pitch, yaw (rad)
void qw_cascade_velocity(const qw_model* m, qw_data* d, const double* in, double* out) {
  const qw_controller* c = &m->controller;
  const double dt = m->derived.ctrl_dt, alpha = m->derived.d_alpha, g = m->env.gravity;
  const double* vel = d->sensed.vel;
  double yaw = in[3];
  for (int i = 0; i < 3; i++) d->vel_cmd[i] = in[i];
  // velocity PID -> tilt (x, y) and vertical acceleration (z)
  double u[3];
  for (int i = 0; i < 3; i++)
    u[i] = pid_update(&c->vel[i], &d->vel_pid[i], in[i] - vel[i], vel[i], dt,
                      m->derived.ctrl_inv_dt, alpha);
  // heading from the quaternion: (cos, sin) of yaw without trigonometry
  const double* q = d->sensed.quat;
  double hc = 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]), hs = 2.0 * (q[0] * q[3] + q[1] * q[2]);
  double hn = sqrt(hc * hc + hs * hs);
  double cy = hn > 0.0 ? hc / hn : 1.0, sy = hn > 0.0 ? hs / hn : 0.0;
  double fwd = cy * u[0] + sy * u[1];     // toward the nose
  double right = -sy * u[0] + cy * u[1];  // toward the right
  double pitch_cmd, roll_cmd;
  switch (c->tilt_unit) {
    case QW_TILT_ACCEL:
      pitch_cmd = atan2(-fwd, g);
      roll_cmd = atan2(right * cos(pitch_cmd), g);
      break;
    case QW_TILT_RAD:
      pitch_cmd = -fwd;
      roll_cmd = right;
      break;
    case QW_TILT_DEG:
    default:
      pitch_cmd = -fwd * QW_DEG;
      roll_cmd = right * QW_DEG;
      break;
  }
  double tilt = sqrt(pitch_cmd * pitch_cmd + roll_cmd * roll_cmd);
  if (tilt > c->tilt_max) {
    pitch_cmd *= c->tilt_max / tilt;
    roll_cmd *= c->tilt_max / tilt;
  }
  // thrust for the commanded vertical acceleration (NED, down positive)
  double tc = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);  // cos(roll) cos(pitch)
  if (tc < 0.2) tc = 0.2;
  double thrust = m->vehicle.mass * (g - u[2]) / tc;
  out[0] = qw_clamp(thrust, 0.0, m->derived.thrust_max);
  out[1] = roll_cmd;
  out[2] = pitch_cmd;
  out[3] = yaw;
}

// attitude P: in = thrust (N), roll, pitch, yaw (rad); out = thrust, body rates (rad/s)
void qw_cascade_attitude(const qw_model* m, qw_data* d, const double* in, double* out) {
  const qw_controller* c = &m->controller;
  const double* e = d->sensed.euler;
  d->u[0] = in[0];
  for (int i = 0; i < 3; i++) d->att_cmd[i] = in[i + 1];
  double err_att[3] = {in[1] - e[0], in[2] - e[1], wrap_pi(in[3] - e[2])};
  out[0] = in[0];
  for (int i = 0; i < 3; i++) {
    double r = c->att_kp[i] * err_att[i];
    out[i + 1] = qw_clamp(r, -c->rate_max[i], c->rate_max[i]);
  }
}

// rate PID: in = thrust (N), body rates (rad/s); out = thrust, moments as a fraction of the
// largest the rotors can give, times that largest (N m)
void qw_cascade_rates(const qw_model* m, qw_data* d, const double* in, double* out) {
  const qw_controller* c = &m->controller;
  const double* rate = d->sensed.rate;
  for (int i = 0; i < 3; i++) d->rate_cmd[i] = in[i + 1];
  out[0] = in[0];
  for (int i = 0; i < 3; i++) {
    double f = pid_update(&c->rate[i], &d->rate_pid[i], in[i + 1] - rate[i], rate[i],
                          m->derived.ctrl_dt, m->derived.ctrl_inv_dt, m->derived.d_alpha);
    out[i + 1] = f * m->derived.torque_max[i];
  }
}

void qw_controller_update(const qw_model* m, qw_data* d) {
  qw_sensors_truth(m, d);
  qw_reference(&m->scenario, d->time, d->ref_pos, d->ref_vel);
  qw_command c;
  qw_control_builtin(m, d, &c);
  qw_control_lower(m, d, &c, QW_CMD_ROTOR, &c);
  for (int i = 0; i < m->derived.n_rotor; i++) d->omega_cmd[i] = c.v[i];
}
