// The paper's cascade controller, loop by loop, the stages (docs/model.md, "Controller"):
// P position -> PID velocity -> P attitude -> PID rate. src/control.h chains them by
// command level; the control interface (src/control.c) is their entry point.
#ifndef QUADWIND_CONTROL_CASCADE_H
#define QUADWIND_CONTROL_CASCADE_H

#include "stage.h"

// what the loops read: the controller's view of the state, the period, and whether each
// loop's memory holds a previous measurement (the same for every lane)
typedef struct qs_loops {
  const qs_sensed* y;  // d->sensed (the true state with the sensors off)
  qs_pid* vel;         // velocity PIDs x, y, z
  qs_pid* rate;        // rate PIDs p, q, r
  qs_indi* indi;       // INDI filters
  qs_trace* trace;     // the loops' commands
  int vel_primed, rate_primed, indi_primed;
} qs_loops;

// PID loop l (QW_STEP_PAR_LIST's pid_*: 0..2 velocity, 3..5 rate) on error e and measurement y:
// derivative on the measurement through a first-order low-pass, conditional integration,
// the integral and the output clamped
static inline vd qs_pid_update(const qs_ctx* c, int l, qs_pid* s, int primed, vd e, vd y) {
  const qs_par* p = c->p;
  const double dt = c->m->derived.ctrl_dt;
  vd d_filt = s->d_filt;
  if (primed) {
    const vd raw = (y - s->prev) * v1(c->m->derived.ctrl_inv_dt);
    d_filt = d_filt + QP(p, d_alpha) * (raw - d_filt);
    s->d_filt = d_filt;
  }
  s->prev = y;
  const vd ki = QP(p, pid_ki[l]), i_limit = QP(p, pid_i_limit[l]), out_limit = QP(p, pid_out_limit[l]);
  const vd pt = QP(p, pid_kp[l]) * e, dt_ = QP(p, pid_neg_kd[l]) * d_filt, integ = s->integ;
  vd i_new = integ + e * v1(dt);
  vd i_term = ki * i_new;
  const vi over = vabs(i_term) > i_limit;
  if (vany(over)) {
    const vd it = vcopysign(i_limit, i_term);
    i_term = vsel(over, it, i_term);
    i_new = vsel(over, vsel(ki != v1(0.0), it / ki, v1(0.0)), i_new);
  }
  vd u = pt + i_term + dt_;
  // anti-windup: do not integrate further into a saturated output
  vi sat = vabs(u) > out_limit;
  if (vany(sat)) sat = sat & (u * e > v1(0.0));
  if (vany(sat)) {
    u = vsel(sat, pt + ki * integ + dt_, u);
    s->integ = vsel(sat, integ, i_new);
  } else {
    s->integ = i_new;
  }
  return vclamp(u, -out_limit, out_limit);
}

// within [-pi, pi] the angle itself, else remainder(a, 2 pi)
static inline vd qs_wrap_pi(vd a) {
#if QW_W == 1
  return fabs(a) <= QW_PI ? a : remainder(a, 2.0 * QW_PI);
#else
  // a - n 2pi, n = rint(a / 2pi): exact as remainder for |a| <= 5 pi away from the half-way
  // points (inside [-pi, pi], n = 0 and a itself); elsewhere remainder, lane by lane
  const double c2 = 2.0 * QW_PI;
  const vd qn = a / v1(c2), n = vrint(qn);
  const vi odd = (vabs(a) > v1(5.0 * QW_PI)) | (vabs(vabs(qn - n) - v1(0.5)) < v1(1e-9));
  vd r = a - n * v1(c2);
  if (vany(odd))
    for (int i = 0; i < QW_W; i++)
      if (odd[i]) r[i] = remainder(a[i], c2);
  return r;
#endif
}

// position P: in = position (earth NED, m), yaw (rad), velocity feed-forward (m/s);
// out = velocity command (m/s), yaw (in and out may alias)
static inline void qs_cascade_position(const qs_ctx* c, const qs_loops* L, const vd* in, vd* out) {
  const qs_par* p = c->p;
  const vd yaw = in[3];
  for (int i = 0; i < 3; i++) {
    const vd v = QP(p, pos_kp[i]) * (in[i] - L->y->pos[i]) + in[4 + i];
    out[i] = vclamp(v, -QP(p, vel_max[i]), QP(p, vel_max[i]));
  }
  out[3] = yaw;
}

// the velocity PIDs' outputs as roll and pitch commands (rad) for the heading (cos, sin) and
// the tilt unit
static inline void qs_tilt(const qs_ctx* c, const vd u[3], vd cy, vd sy, vd* roll, vd* pitch) {
  const vd fwd = cy * u[0] + sy * u[1];     // toward the nose
  const vd right = -sy * u[0] + cy * u[1];  // toward the right
  const vd g = QP(c->p, gravity);
  switch (c->m->controller.tilt_unit) {
    case QW_TILT_ACCEL:
      *pitch = qv_atan2(-fwd, g);
      *roll = qv_atan2(right * qv_cos(*pitch), g);
      return;
    case QW_TILT_RAD:
      *pitch = -fwd;
      *roll = right;
      return;
    case QW_TILT_DEG:
      break;
  }
  *pitch = -fwd * v1(QW_DEG);
  *roll = right * v1(QW_DEG);
}

// velocity PID: in = velocity command (earth NED, m/s), yaw (rad); out = thrust (N), roll,
// pitch, yaw (rad)
static inline void qs_cascade_velocity(const qs_ctx* c, const qs_loops* L, const vd* in, vd* out) {
  const qs_par* p = c->p;
  const qs_sensed* y = L->y;
  const vd yaw = in[3];
  vd u[3];
  for (int i = 0; i < 3; i++) {
    L->trace->vel_cmd[i] = in[i];
    u[i] = qs_pid_update(c, i, &L->vel[i], L->vel_primed, in[i] - y->vel[i], y->vel[i]);
  }
  // heading from the quaternion: (cos, sin) of yaw without trigonometry
  const vd* q = y->quat;
  const vd hc = v1(1.0) - v1(2.0) * (q[2] * q[2] + q[3] * q[3]);
  const vd hs = v1(2.0) * (q[0] * q[3] + q[1] * q[2]);
  const vd hn = vsqrt(hc * hc + hs * hs);
  const vi pos = hn > v1(0.0);
  vd roll, pitch;
  qs_tilt(c, u, vsel(pos, hc / hn, v1(1.0)), vsel(pos, hs / hn, v1(0.0)), &roll, &pitch);
  const vd tilt = vsqrt(pitch * pitch + roll * roll);
  const vi big = tilt > QP(p, tilt_max);
  if (vany(big)) {
    pitch = vsel(big, pitch * (QP(p, tilt_max) / tilt), pitch);
    roll = vsel(big, roll * (QP(p, tilt_max) / tilt), roll);
  }
  // thrust for the commanded vertical acceleration (NED, down positive)
  vd tc = v1(1.0) - v1(2.0) * (q[1] * q[1] + q[2] * q[2]);  // cos(roll) cos(pitch)
  tc = vsel(tc < v1(0.2), v1(0.2), tc);
  out[0] = vclamp(QP(p, mass) * (QP(p, gravity) - u[2]) / tc, v1(0.0), QP(p, thrust_max));
  out[1] = roll;
  out[2] = pitch;
  out[3] = yaw;
}

// attitude P: in = thrust (N), roll, pitch, yaw (rad); out = thrust, body rates (rad/s)
static inline void qs_cascade_attitude(const qs_ctx* c, const qs_loops* L, const vd* in, vd* out) {
  const qs_par* p = c->p;
  const vd* e = L->y->euler;
  L->trace->u[0] = in[0];
  for (int i = 0; i < 3; i++) L->trace->att_cmd[i] = in[i + 1];
  const vd err[3] = {in[1] - e[0], in[2] - e[1], qs_wrap_pi(in[3] - e[2])};
  out[0] = in[0];
  for (int i = 0; i < 3; i++) out[i + 1] = vclamp(QP(p, att_kp[i]) * err[i], -QP(p, rate_max[i]), QP(p, rate_max[i]));
}

// rate PID: in = thrust (N), body rates (rad/s); out = thrust, moments as a fraction of the
// largest the rotors can give, times that largest (N m)
static inline void qs_cascade_rates(const qs_ctx* c, const qs_loops* L, const vd* in, vd* out) {
  const vd* rate = L->y->rate;
  for (int i = 0; i < 3; i++) L->trace->rate_cmd[i] = in[i + 1];
  out[0] = in[0];
  for (int i = 0; i < 3; i++) {
    const vd f = qs_pid_update(c, 3 + i, &L->rate[i], L->rate_primed, in[i + 1] - rate[i], rate[i]);
    out[i + 1] = f * QP(c->p, torque_max[i]);
  }
}

#endif
