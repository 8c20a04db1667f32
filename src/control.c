// The control interface (docs/controllers.md): command levels and their names, the model's
// own controller, a command checked against the vehicle's limits and closed by the built-in
// loops (the stages of src/control.h), and the controller's delay.
#include <math.h>
#include <string.h>

#include "control.h"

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

static qs_ctx ctx_of(const qw_model* m) {
  qs_ctx c = QS_CTX1(m);
  return c;
}

// the loops' memory and view of the state in d
static qs_loops loops_of(qw_data* d) {
  qs_loops L = {&d->sensed, d->vel_pid,           d->rate_pid,        &d->indi,
                &d->trace,  d->vel_pid[0].primed, d->rate_pid[0].primed, d->indi.primed};
  return L;
}

// the loops a command closed from `level` down to `to` ran now hold a sample
static void primed(const qw_model* m, qw_data* d, qw_cmd_level level, qw_cmd_level to) {
  const int run = qs_loops_run(m, level, to);
  if (run & QS_VEL)
    for (int i = 0; i < 3; i++) d->vel_pid[i].primed = 1;
  if (run & QS_RATE)
    for (int i = 0; i < 3; i++) d->rate_pid[i].primed = 1;
  if (run & QS_INDI) d->indi.primed = 1;
}

int qw_control_builtin(const qw_model* m, qw_data* d, qw_command* cmd) {
  const qs_ctx c = ctx_of(m);
  double acc[3] = {0.0, 0.0, 0.0};
  if (m->controller.type == QW_CTRL_SE3) qw_reference_acc(&m->scenario, d->time, acc);
  cmd->level = qs_builtin(&c, &d->sensed, d->ref_pos, d->ref_vel, acc, cmd->v);
  return 0;
}

int qw_control_lower(const qw_model* m, qw_data* d, const qw_command* cmd, qw_cmd_level to,
                     qw_command* out) {
  qw_cmd_level level = cmd->level;
  if (level < 0 || level >= QW_CMD_LEVELS || to < 0 || to > level) return -1;
  const qs_ctx c = ctx_of(m);
  const qs_loops L = loops_of(d);
  double v[QW_CMD_MAX];
  qs_lower(&c, &L, level, to, cmd->v, v);
  primed(m, d, level, to);
  out->level = to;
  for (int i = 0; i < QW_CMD_MAX; i++) out->v[i] = v[i];
  return 0;
}

// a value past its bounds: clamp and count it, or (on_limit stop) fault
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

int qw_control_check(const qw_model* m, qw_data* d, qw_command* c) {
  d->fault_step = d->step;
  if (c->level < 0 || c->level >= QW_CMD_LEVELS) {
    d->fault_index = -1;
    d->fault_value = (double)c->level;
    return QW_DIV_COMMAND;
  }
  const int n = qw_cmd_level_values(m, c->level);
  for (int i = 0; i < n; i++)
    if (!isfinite(c->v[i])) {
      d->fault_index = i;
      d->fault_value = c->v[i];
      return QW_DIV_COMMAND;
    }
  int r = 0;
  for (int i = 0; i < n && !r; i++) {
    double lo, hi;
    if (qs_cmd_bounds(&m->derived.par, c->level, i, &lo, &hi)) r = limit(m, d, &c->v[i], i, lo, hi);
  }
  return r;
}

// d->cmd checked (the vector test of every value, the per-value check where it fails) and
// closed to d->omega_ctrl
static int apply(const qw_model* m, qw_data* d, int checked) {
  qw_command* k = &d->cmd;
  const qs_ctx c = ctx_of(m);
  if (!checked) {
    const int bad_level = k->level < 0 || k->level >= QW_CMD_LEVELS;
    if (bad_level || !qs_cmd_ok(&c, k->level, qw_cmd_level_values(m, k->level), k->v)) {
      int r = qw_control_check(m, d, k);
      if (r) return r;
    }
  }
  const qs_loops L = loops_of(d);
  qs_close(&c, &L, k->level, k->v, d->omega_ctrl);
  primed(m, d, k->level, QW_CMD_ROTOR);
  return QW_OK;
}

int qw_control_apply(const qw_model* m, qw_data* d, const qw_command* cmd) {
  if (cmd != &d->cmd) d->cmd = *cmd;
  return apply(m, d, 0);
}

int qw_control_run(const qw_model* m, qw_data* d, const qw_command* cmd) {
  if (cmd) return qw_control_apply(m, d, cmd);
  qw_control_builtin(m, d, &d->cmd);
  // the reference as a position command is finite and has no bounds: no check
  return apply(m, d, d->cmd.level == QW_CMD_POSITION);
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
