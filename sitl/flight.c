// quadwind sitl: one flight flown by a bridge, frame by frame: the rotor command through the
// core's control interface (qw_step1, qw_step2 at QW_CMD_ROTOR: controller.delay and the
// rotor lag as the model says), the stand, and the run folder as quadwind run writes it
// (scenario.cfg, model.json, timeseries.csv, summary.json; io) with sitl.json beside.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/wind.h"
#include "sitl_internal.h"

// ---------------------------------------------------------------- the time series

static int open_series(qws_flight* f, char* err, size_t err_sz) {
  if (!f->out_dir || !(f->m->scenario.log_rate > 0.0)) return 0;
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, f->out_dir, "timeseries.csv");
  if (f->ts) fclose(f->ts);
  f->ts = fopen(path, "w");
  if (!f->ts) {
    qwio_set_err(err, err_sz, "cannot write '%s': %s", path, strerror(errno));
    return -1;
  }
  if (!f->ts_buf) f->ts_buf = malloc(1 << 16);
  if (f->ts_buf) setvbuf(f->ts, f->ts_buf, _IOFBF, 1 << 16);
  qwio_series_write_header(f->ts, f->m);
  f->every = qwio_log_every(f->m);
  qwio_series_write_row(f->ts, f->m, &f->d);
  return 0;
}

static int write_scenario_to(const void* m, FILE* out) { return qwio_write_scenario(out, m); }
static int write_model_to(const void* m, FILE* out) { return qwio_write_model_json(out, m); }

static int open_folder(qws_flight* f, char* err, size_t err_sz) {
  char path[QWIO_PATH];
  if (qwio_mkdir_p(f->out_dir, err, err_sz)) return -1;
  if (qwio_join(path, sizeof path, f->out_dir, "scenario.cfg") ||
      qwio_write_atomic(path, write_scenario_to, f->m, err, err_sz))
    return -1;
  if (qwio_join(path, sizeof path, f->out_dir, "model.json") ||
      qwio_write_atomic(path, write_model_to, f->m, err, err_sz))
    return -1;
  static const char* const stale[] = {"summary.json", "sitl.json"};
  for (int i = 0; i < 2; i++) {
    qwio_join(path, sizeof path, f->out_dir, stale[i]);
    remove(path);
  }
  return 0;
}

// ---------------------------------------------------------------- the flight

int qws_flight_reset(qws_flight* f, char* err, size_t err_sz) {
  qw_reset(f->m, &f->d, f->seed);
  qws_ap_reset(&f->ap, f->seed);
  qw_stats_init(&f->r.stats);
  f->pending = 0;
  f->resting = f->c->stand;
  f->stand_z = f->d.body.pos[2];
  f->rest_xy[0] = f->d.body.pos[0];
  f->rest_xy[1] = f->d.body.pos[1];
  memcpy(f->stand_quat, f->d.body.quat, sizeof f->stand_quat);
  memset(f->u, 0, sizeof f->u);
  f->cmd.level = QW_CMD_ROTOR;
  for (int i = 0; i < f->mot.n; i++) {
    int r = f->mot.rotor[i];
    f->cmd.v[r] = qws_motor_omega(f->m, f->c->curve, r, 0.0);
  }
  return open_series(f, err, err_sz);
}

int qws_flight_open(qws_flight* f, const qw_model* m, const qws_config* c, uint64_t seed,
                    const char* out_dir, char* err, size_t err_sz) {
  memset(f, 0, sizeof *f);
  f->m = m;
  f->c = c;
  f->seed = seed;
  f->out_dir = out_dir;
  f->n_steps = (uint64_t)llround(m->scenario.duration / m->scenario.dt);
  f->wall0 = qwio_now_s();
  if (qws_motors_build(m, c, &f->mot, err, err_sz)) return -1;
  if (out_dir && (qwio_check_output(m, err, err_sz) || open_folder(f, err, err_sz))) return -1;
  return qws_flight_reset(f, err, err_sz);
}

void qws_flight_sense(qws_flight* f, double frame_dt, qws_ap_out* o) {
  if (!f->pending) {
    qw_step1(f->m, &f->d);
    f->pending = 1;
  }
  qws_ap_sample(&f->ap, f->m, f->c, &f->d, frame_dt, o);
}

void qws_flight_command(qws_flight* f, const double* u, int n, uint64_t* bad) {
  for (int i = 0; i < f->mot.n && i < n; i++) {
    double v = u[i];
    if (!isfinite(v)) {
      (*bad)++;
      v = f->u[i];
    } else if (v < 0.0 || v > 1.0) {
      (*bad)++;
      v = v < 0.0 ? 0.0 : 1.0;
    }
    f->u[i] = v;
    int r = f->mot.rotor[i];
    f->cmd.v[r] = qws_motor_omega(f->m, f->c->curve, r, v);
  }
}

// the stand at the start height: below it the vehicle cannot go; there, with its rotors'
// thrust at most its weight, it rests level where it touched down (velocity and rates zero)
static void stand(qws_flight* f) {
  qw_data* d = &f->d;
  const qw_model* m = f->m;
  if (d->body.pos[2] < f->stand_z || d->body.vel[2] < 0.0) {
    f->resting = 0;
    return;
  }
  double thrust = 0.0;
  for (int i = 0; i < m->derived.n_rotor; i++)
    thrust += m->derived.rotor_c_thrust[i] * d->omega[i] * d->omega[i];
  d->body.pos[2] = f->stand_z;
  d->body.vel[2] = 0.0;
  int was = f->resting;
  f->resting = thrust <= m->vehicle.mass * m->env.gravity;
  if (!f->resting) return;
  if (!was) {  // touched down: rest here, level, at this heading
    const double* e0 = m->scenario.init_euler;
    f->rest_xy[0] = d->body.pos[0];
    f->rest_xy[1] = d->body.pos[1];
    qw_quat_from_euler(e0[0], e0[1], d->euler[2], f->stand_quat);
  }
  d->body.pos[0] = f->rest_xy[0];
  d->body.pos[1] = f->rest_xy[1];
  for (int i = 0; i < 3; i++) d->body.vel[i] = d->body.rate[i] = 0.0;
  memcpy(d->body.quat, f->stand_quat, sizeof f->stand_quat);
  qw_quat_to_euler(d->body.quat, d->euler);
  qw_wind_eval(m, d, d->time, d->body.pos, &d->wind);
  for (int i = 0; i < 3; i++) d->airspeed[i] = d->body.vel[i] - d->wind.total[i];
}

int qws_flight_fly(qws_flight* f, int steps) {
  for (int k = 0; k < steps && !qws_flight_done(f); k++) {
    int rc = f->pending ? QW_OK : qw_step1(f->m, &f->d);
    if (rc == QW_OK) rc = qw_step2(f->m, &f->d, &f->cmd);
    f->pending = 0;
    if (rc == QW_OK && f->c->stand) stand(f);
    if (f->ts && (rc || (f->every && f->d.step % f->every == 0))) qwio_series_write_row(f->ts, f->m, &f->d);
    if (rc) return f->r.diverged = rc;
    qw_stats_add(f->m, &f->d, &f->r.stats);
  }
  return QW_OK;
}

int qws_flight_done(const qws_flight* f) { return f->d.step >= f->n_steps; }

// ---------------------------------------------------------------- the end

static void describe_end(const qws_flight* f, qwio_result* r) {
  const qw_data* d = &f->d;
  if (r->diverged == QW_DIV_COMMAND)
    snprintf(r->state, sizeof r->state, "the %s command of step %llu (t = %.4f s): value %d = "
             "%.17g", qw_cmd_level_name(d->cmd.level), (unsigned long long)d->fault_step,
             d->time, d->fault_index, d->fault_value);
  else if (r->diverged)
    snprintf(r->state, sizeof r->state, "position (%.4g, %.4g, %.4g) m, velocity (%.4g, %.4g, "
             "%.4g) m/s, roll %.4g pitch %.4g yaw %.4g deg", d->body.pos[0], d->body.pos[1],
             d->body.pos[2], d->body.vel[0], d->body.vel[1], d->body.vel[2],
             d->euler[0] * QWIO_DEG, d->euler[1] * QWIO_DEG, d->euler[2] * QWIO_DEG);
}

static void json_key(qwio_json_out* o, const qws_config* c, const qws_key* k) {
  const char* name = k->key + 5;
  const void* base = (const char*)c + k->offset;
  int n = k->type == QWS_K_ORDER ? c->n_order : k->count;
  if (k->count > 1) qwio_json_open(o, name, '[', 0);
  const char* key = k->count > 1 ? NULL : name;
  for (int j = 0; j < n; j++) {
    if (k->type == QWS_K_ENUM || k->type == QWS_K_BOOL) {
      int v = ((const int*)base)[j];
      if (k->type == QWS_K_BOOL) qwio_json_bool(o, key, v);
      else qwio_json_str(o, key, k->names[v]);
    } else if (k->type == QWS_K_INT || k->type == QWS_K_ORDER) {
      qwio_json_int(o, key, ((const int*)base)[j]);
    } else {
      double v = ((const double*)base)[j];
      int angle = k->type == QWS_K_ANGLE;  // 15 digits: 3 deg, not 3.0000000000000004
      qwio_json_num(o, key, angle ? v * QWIO_DEG : v, angle ? 15 : 0);
    }
  }
  if (k->count > 1) qwio_json_close(o);
}

static int write_sitl_json(FILE* out, const qws_flight* f, const qws_result* r,
                           const char* protocol) {
  const qws_counts* n = &r->n;
  const struct { const char* name; uint64_t v; } k[] = {
      {"frames_out", n->frames_out},   {"frames_in", n->frames_in},
      {"garbage_bytes", n->garbage},   {"bad_crc", n->bad_crc},
      {"truncated", n->truncated},     {"unknown_id", n->unknown},
      {"bad_flags", n->bad_flags},     {"bad_packets", n->bad_packets},
      {"bad_values", n->bad_values},   {"extra_commands", n->extra},
      {"replies_resent", n->resent},   {"frames_lost", n->lost},
      {"resets", n->resets},           {"peers_refused", n->refused},
      {"other_messages", n->other}};
  qwio_json_out o;
  qwio_json_begin(&o, out);
  qwio_json_open(&o, NULL, '{', 1);
  qwio_json_str(&o, "protocol", protocol);
  qwio_json_str(&o, "peer", r->peer);
  qwio_json_str(&o, "end", qws_end_name(r->end));
  qwio_json_str(&o, "why", r->why);
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) qwio_json_u64(&o, k[i].name, k[i].v);
  qwio_json_str(&o, "frame", qws_frame_name(f->mot.frame));
  qwio_json_open(&o, "motor_order", '[', 0);
  for (int i = 0; i < f->mot.n; i++) qwio_json_int(&o, NULL, f->mot.rotor[i] + 1);
  qwio_json_close(&o);
  qwio_json_open(&o, "keys", '{', 1);
  int nk;
  const qws_key* keys = qws_keys(&nk);
  for (int i = 0; i < nk; i++) json_key(&o, f->c, &keys[i]);
  qwio_json_close(&o);
  qwio_json_close(&o);
  return qwio_json_end(&o);
}

int qws_flight_close(qws_flight* f, qws_result* r, const char* protocol, char* err,
                     size_t err_sz) {
  f->r.t_end = f->d.time;
  f->r.steps = f->d.step;
  f->r.commands_clamped = f->d.n_clamped;
  f->r.wall_s = qwio_now_s() - f->wall0;
  describe_end(f, &f->r);
  r->run = f->r;
  int rc = 0;
  if (f->ts) {
    int bad = ferror(f->ts) != 0;
    bad |= fclose(f->ts) != 0;
    f->ts = NULL;
    if (bad) {
      qwio_set_err(err, err_sz, "cannot write '%s/timeseries.csv'", f->out_dir);
      rc = -1;
    }
  }
  free(f->ts_buf);
  f->ts_buf = NULL;
  if (rc || !f->out_dir) return rc;
  if (qwio_write_summary(f->out_dir, f->m, f->seed, &f->r, err, err_sz)) return -1;
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, f->out_dir, "sitl.json");
  qwio_atomic a;
  if (qwio_atomic_open(&a, path, err, err_sz)) return -1;
  if (write_sitl_json(a.f, f, r, protocol)) {
    qwio_atomic_abort(&a);
    qwio_set_err(err, err_sz, "cannot write '%s'", path);
    return -1;
  }
  return qwio_atomic_commit(&a, err, err_sz) ? -1 : 0;
}

const char* qws_end_name(qws_end e) {
  static const char* const names[] = {"duration", "diverged", "peer_closed", "peer_silent",
                                      "no_peer", "signal"};
  return e >= 0 && e <= QWS_END_SIGNAL ? names[e] : "?";
}

qws_options qws_options_default(void) {
  qws_options o = {"127.0.0.1", 0, NULL, 1, 0};
  return o;
}
