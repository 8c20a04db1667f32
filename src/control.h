// The control interface, the stages (docs/controllers.md): the model's own controller's
// command, the bounds a command is checked against, and the chain that closes a command from
// its level down to rotor speeds. The check's per-vehicle consequences (a value clamped and
// counted, or a fault) and the delay are src/control.c's.
#ifndef QUADWIND_CONTROL_H
#define QUADWIND_CONTROL_H

#include "control_indi.h"
#include "control_se3.h"
#include "control_cascade.h"
#include "mixer.h"

// at an instant, the command (the model's own for cmd NULL, or cmd) checked and closed to
// d->omega_ctrl (QW_OK or QW_DIV_COMMAND); its check alone (c's values finite, then within the
// vehicle's limits: clamped and counted in d, or QW_DIV_COMMAND with the fault in d); then
// every step d->omega_cmd through the delay (src/control.c)
int qw_control_run(const qw_model* m, qw_data* d, const qw_command* cmd);
int qw_control_apply(const qw_model* m, qw_data* d, const qw_command* cmd);
int qw_control_check(const qw_model* m, qw_data* d, qw_command* c);
void qw_control_delay(const qw_model* m, qw_data* d);

// the bounds of value i of a command at `level` (docs/controllers.md, "Limits"): 1 with lo
// and hi, or 0 if value i has none
static inline int qs_cmd_bounds(const qs_par* p, qw_cmd_level level, int i, vd* lo, vd* hi) {
  switch (level) {
    case QW_CMD_ROTOR:
      *lo = QP(p, omega_lo[i]);
      *hi = QP(p, omega_hi[i]);
      return 1;
    case QW_CMD_WRENCH:
    case QW_CMD_RATES:
    case QW_CMD_ATTITUDE:
      if (i == 0) {
        *lo = v1(0.0);
        *hi = QP(p, thrust_max);
        return 1;
      }
      *hi = level == QW_CMD_WRENCH ? QP(p, torque_max[i - 1])
            : level == QW_CMD_RATES ? QP(p, rate_max[i - 1])
                                    : QP(p, tilt_max);
      *lo = -*hi;
      return level != QW_CMD_ATTITUDE || i < 3;  // attitude: the yaw is free
    case QW_CMD_VELOCITY:
      if (i >= 3) return 0;
      *hi = QP(p, vel_max[i]);
      *lo = -*hi;
      return 1;
    case QW_CMD_POSITION:
    case QW_CMD_LEVELS:
      break;
  }
  return 0;
}

// the lanes whose command (n values v at `level`) is finite and within its bounds; the
// others go to qw_control_check lane by lane
static inline vi qs_cmd_ok(const qs_ctx* c, qw_cmd_level level, int n, const vd* v) {
  // v 0 is NaN exactly when v is not finite: one test for the whole command
  vd z = v1(0.0);
  for (int i = 0; i < n; i++) z = z + v[i] * v1(0.0);
  vi ok = z == z;
  for (int i = 0; i < n; i++) {
    vd lo, hi;
    if (qs_cmd_bounds(c->p, level, i, &lo, &hi)) ok = ok & (v[i] >= lo) & (v[i] <= hi);
  }
  return ok;
}

// the model's own controller at an instant (qw_control_builtin): the open loop's rotor
// speeds, SE(3)'s wrench, or the reference as a position command (the cascade, INDI); the
// reference (earth NED) at the instant is the same for every lane
static inline qw_cmd_level qs_builtin(const qs_ctx* c, const qs_sensed* y, const double ref_pos[3],
                                      const double ref_vel[3], const double ref_acc[3],
                                      vd v[QW_CMD_MAX]) {
  const qs_par* p = c->p;
  switch (c->m->scenario.kind) {
    case QW_SCN_OPEN_LOOP:
      for (int i = 0; i < c->nr; i++) v[i] = QP(p, open_loop_omega[i]);
      return QW_CMD_ROTOR;
    case QW_SCN_HOVER:
    case QW_SCN_TRACK:
      break;
  }
  switch (c->m->controller.type) {
    case QW_CTRL_SE3:
      qs_se3(c, y, ref_pos, ref_vel, ref_acc, v);
      return QW_CMD_WRENCH;
    case QW_CTRL_CASCADE:
    case QW_CTRL_INDI:
      break;
  }
  for (int i = 0; i < 3; i++) {
    v[i] = v1(ref_pos[i]);
    v[4 + i] = QP(p, ff_velocity) * v1(ref_vel[i]);
  }
  v[3] = QP(p, yaw_cmd);
  return QW_CMD_POSITION;
}

// close the values `in` of a command at `level` by the built-in loops down to `to` into out
// (to = rotor: the rotor speeds, of the mixer or as given); in is read before out is written,
// and may be out
static inline void qs_lower(const qs_ctx* c, const qs_loops* L, qw_cmd_level level, qw_cmd_level to,
                            const vd* in, vd* out) {
  const vd* v = in;
  vd w[QW_CMD_MAX];
  if (level == QW_CMD_POSITION && to < level) {
    qs_cascade_position(c, L, v, w);
    v = w, level = QW_CMD_VELOCITY;
  }
  if (level == QW_CMD_VELOCITY && to < level) {
    qs_cascade_velocity(c, L, v, w);
    v = w, level = QW_CMD_ATTITUDE;
  }
  if (level == QW_CMD_ATTITUDE && to < level) {
    qs_cascade_attitude(c, L, v, w);
    v = w, level = QW_CMD_RATES;
  }
  if (level == QW_CMD_RATES && to < level) {
    switch (c->m->controller.type) {
      case QW_CTRL_INDI:
        qs_indi_rates(c, L, v, w);
        break;
      case QW_CTRL_CASCADE:
      case QW_CTRL_SE3:
        qs_cascade_rates(c, L, v, w);
        break;
    }
    v = w, level = QW_CMD_WRENCH;
  }
  if (level == QW_CMD_WRENCH && to < level) {
    for (int i = 0; i < 4; i++) L->trace->u[i] = v[i];
    qs_mixer(c, L->trace->u, out);
    return;
  }
  if (v != out)
    for (int i = 0; i < QW_CMD_MAX; i++) out[i] = v[i];
}

// the loops that closing a command from `level` down to `to` runs, which then hold a sample:
// QS_VEL (the velocity PIDs), QS_RATE (the rate PIDs), QS_INDI (INDI's filters)
enum { QS_VEL = 1, QS_RATE = 2, QS_INDI = 4 };
static inline int qs_loops_run(const qw_model* m, qw_cmd_level level, qw_cmd_level to) {
  int r = level >= QW_CMD_VELOCITY && to < QW_CMD_VELOCITY ? QS_VEL : 0;
  if (level >= QW_CMD_RATES && to < QW_CMD_RATES) r |= m->controller.type == QW_CTRL_INDI ? QS_INDI : QS_RATE;
  return r;
}

// a checked command closed to rotor speeds om at an instant (qw_control_apply): rotor speeds
// as given (their wrench traced), or the chain down from its level
static inline void qs_close(const qs_ctx* c, const qs_loops* L, qw_cmd_level level, const vd* in,
                            vd* om) {
  if (level == QW_CMD_ROTOR) {
    qs_rotor_wrench(c, in, L->trace->u);
    for (int i = 0; i < c->nr; i++) om[i] = in[i];
    return;
  }
  qs_lower(c, L, level, QW_CMD_ROTOR, in, om);
}

#endif
