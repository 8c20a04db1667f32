// The control interface (docs/controllers.md): command levels closed by the built-in loops,
// the checks of a command against the vehicle's limits, the model's own controller, and the
// controller's rate and delay.
#include <math.h>
#include <string.h>

#include "internal.h"

#define QW_LEVEL_NAME_(e, v, name, n) [v] = name,
#define QW_LEVEL_COUNT_(e, v, name, n) [v] = n,
static const char* const level_names[QW_CMD_LEVELS] = {QW_CMD_LEVEL_LIST(QW_LEVEL_NAME_)};
static const int level_counts[QW_CMD_LEVELS] = {QW_CMD_LEVEL_LIST(QW_LEVEL_COUNT_)};

const char* qw_cmd_level_name(qw_cmd_level level) {
  return level >= 0 && level < QW_CMD_LEVELS ? level_names[level] : "unknown";
}

int qw_cmd_level_parse(const char* name) {
  for (int i = 0; name && i < QW_CMD_LEVELS; i++)
    if (strcmp(name, level_names[i]) == 0) return i;
  return -1;
}

int qw_cmd_level_values(const qw_model* m, qw_cmd_level level) {
  if (level < 0 || level >= QW_CMD_LEVELS) return 0;
  return level_counts[level] ? level_counts[level] : m->derived.n_rotor;
}

// values a command of each level carries (rotor: derived.n_rotor)
static int level_count(const qw_model* m, qw_cmd_level level) { return qw_cmd_level_values(m, level); }

int qw_control_builtin(const qw_model* m, qw_data* d, qw_command* cmd) {
  const qw_scenario* s = &m->scenario;
  if (s->kind == QW_SCN_OPEN_LOOP) {
    cmd->level = QW_CMD_ROTOR;
    for (int i = 0; i < m->derived.n_rotor; i++) cmd->v[i] = s->open_loop_omega[i];
    return 0;
  }
  if (m->controller.type == QW_CTRL_SE3) {
    cmd->level = QW_CMD_WRENCH;
    qw_se3_update(m, d, cmd->v);
    return 0;
  }
  cmd->level = QW_CMD_POSITION;
  for (int i = 0; i < 3; i++) {
    cmd->v[i] = d->ref_pos[i];
    cmd->v[4 + i] = m->controller.ff_velocity * d->ref_vel[i];
  }
  cmd->v[3] = s->yaw_cmd;
  return 0;
}

// close the values v of a command at `level` down to `to` in place (at `to` = rotor, the
// mixer's rotor speeds into omega, which may be v)
static void lower(const qw_model* m, qw_data* d, qw_cmd_level level, qw_cmd_level to, double* v,
                  double* omega) {
  if (level == QW_CMD_POSITION && to < level) {
    qw_cascade_position(m, d, v, v);
    level = QW_CMD_VELOCITY;
  }
  if (level == QW_CMD_VELOCITY && to < level) {
    qw_cascade_velocity(m, d, v, v);
    level = QW_CMD_ATTITUDE;
  }
  if (level == QW_CMD_ATTITUDE && to < level) {
    qw_cascade_attitude(m, d, v, v);
    level = QW_CMD_RATES;
  }
  if (level == QW_CMD_RATES && to < level) {
    if (m->controller.type == QW_CTRL_INDI) qw_indi_rates(m, d, v, v);
    else qw_cascade_rates(m, d, v, v);
    level = QW_CMD_WRENCH;
  }
  if (level == QW_CMD_WRENCH && to < level) {
    for (int i = 0; i < 4; i++) d->u[i] = v[i];
    qw_mixer_solve(m, d->u, omega);
  }
}

int qw_control_lower(const qw_model* m, qw_data* d, const qw_command* cmd, qw_cmd_level to,
                     qw_command* out) {
  qw_cmd_level level = cmd->level;
  if (level < 0 || level >= QW_CMD_LEVELS || to < 0 || to > level) return -1;
  double v[QW_CMD_MAX];
  for (int i = 0; i < QW_CMD_MAX; i++) v[i] = cmd->v[i];
  lower(m, d, level, to, v, v);
  out->level = to;
  for (int i = 0; i < QW_CMD_MAX; i++) out->v[i] = v[i];
  return 0;
}

// a value past its limit: clamp and count it, or (on_limit stop) fault
static int limit(const qw_model* m, qw_data* d, double* x, int i, double lo, double hi) {
  if (*x >= lo && *x <= hi) return 0;
  if (m->controller.on_limit == QW_LIMIT_STOP) {
    d->fault_index = i;
    d->fault_value = *x;
    return QW_DIV_COMMAND;
  }
  *x = qw_clamp(*x, lo, hi);
  d->n_clamped++;
  return 0;
}

// the command a controller gave, in c: every value finite, then within the vehicle's limits
// (docs/controllers.md, "Limits"); QW_OK or QW_DIV_COMMAND with the fault in d
static int check(const qw_model* m, qw_data* d, qw_command* c) {
  const qw_derived* der = &m->derived;
  const qw_controller* k = &m->controller;
  d->fault_step = d->step;
  if (c->level < 0 || c->level >= QW_CMD_LEVELS) {
    d->fault_index = -1;
    d->fault_value = (double)c->level;
    return QW_DIV_COMMAND;
  }
  const int n = level_count(m, c->level);
  // v 0.0 is NaN exactly when v is not finite: one test for the whole command
  double z = 0.0;
  for (int i = 0; i < n; i++) z += c->v[i] * 0.0;
  if (z != z)
    for (int i = 0; i < n; i++)
      if (!isfinite(c->v[i])) {
        d->fault_index = i;
        d->fault_value = c->v[i];
        return QW_DIV_COMMAND;
      }
  int r = 0;
  switch (c->level) {
    case QW_CMD_ROTOR:
      for (int i = 0; i < n && !r; i++)
        r = limit(m, d, &c->v[i], i, sqrt(der->rotor_w2_lo[i]), sqrt(der->rotor_w2_hi[i]));
      break;
    case QW_CMD_WRENCH:
      r = limit(m, d, &c->v[0], 0, 0.0, der->thrust_max);
      for (int i = 0; i < 3 && !r; i++)
        r = limit(m, d, &c->v[i + 1], i + 1, -der->torque_max[i], der->torque_max[i]);
      break;
    case QW_CMD_RATES:
      r = limit(m, d, &c->v[0], 0, 0.0, der->thrust_max);
      for (int i = 0; i < 3 && !r; i++)
        r = limit(m, d, &c->v[i + 1], i + 1, -k->rate_max[i], k->rate_max[i]);
      break;
    case QW_CMD_ATTITUDE:
      r = limit(m, d, &c->v[0], 0, 0.0, der->thrust_max);
      for (int i = 0; i < 2 && !r; i++)
        r = limit(m, d, &c->v[i + 1], i + 1, -k->tilt_max, k->tilt_max);
      break;
    case QW_CMD_VELOCITY:
      for (int i = 0; i < 3 && !r; i++) r = limit(m, d, &c->v[i], i, -k->vel_max[i], k->vel_max[i]);
      break;
    default:
      break;
  }
  return r;
}

// at a controller instant: check cmd, close it to rotor speeds in d->omega_ctrl (d->cmd is
// kept as given: a position command's first loop reads it, other levels close a copy of
// their values; the mixer writes d->omega_ctrl)
int qw_control_apply(const qw_model* m, qw_data* d, const qw_command* cmd) {
  if (cmd != &d->cmd) d->cmd = *cmd;
  int r = check(m, d, &d->cmd);
  if (r) return r;
  qw_cmd_level level = d->cmd.level;
  const int n = m->derived.n_rotor;
  double v[QW_CMD_MAX];
  if (level == QW_CMD_POSITION) {
    qw_cascade_position(m, d, d->cmd.v, v);
    level = QW_CMD_VELOCITY;
  } else if (level == QW_CMD_ROTOR) {
    qw_rotor_wrench(m, d->cmd.v, d->u);
    for (int i = 0; i < n; i++) d->omega_ctrl[i] = d->cmd.v[i];
    return QW_OK;
  } else {
    for (int i = 0; i < 4; i++) v[i] = d->cmd.v[i];
  }
  lower(m, d, level, QW_CMD_ROTOR, v, d->omega_ctrl);
  return QW_OK;
}

// the rotor speeds this step is commanded: the controller's, controller.delay steps ago
void qw_control_delay(const qw_model* m, qw_data* d) {
  const int n = m->derived.n_rotor, k = m->controller.delay;
  if (k == 0) {
    if (n == 4)  // fixed trip count: the quad's copy unrolled
      for (int i = 0; i < 4; i++) d->omega_cmd[i] = d->omega_ctrl[i];
    else
      for (int i = 0; i < n; i++) d->omega_cmd[i] = d->omega_ctrl[i];
    return;
  }
  double* slot = d->delay_line[d->delay_head];
  for (int i = 0; i < n; i++) {
    d->omega_cmd[i] = slot[i];
    slot[i] = d->omega_ctrl[i];
  }
  d->delay_head = d->delay_head + 1 == k ? 0 : d->delay_head + 1;
}

int qw_control_check(const qw_model* m, qw_data* d, qw_command* c) { return check(m, d, c); }
