// quadwind io: one flight and its folder: the step loop, the streamed time
// series (timeseries.csv), the resolved parameters (scenario.cfg) and the
// statistics (summary.json). docs/output.md describes the files.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/util.h"
#include "qwio_util.h"

const char* qwio_scenario_name(const qw_model* m) {
  switch (m->scenario.kind) {
    case QW_SCN_TRACK: return "track";
    case QW_SCN_OPEN_LOOP: return "open-loop";
    default: return "hover";
  }
}

double qwio_wind_onset(const qw_model* m) {
  double t = HUGE_VAL;
  if (m->wind.shear.enabled && m->wind.shear.t_start < t) t = m->wind.shear.t_start;
  for (int i = 0; i < QW_GUST_MAX; i++)
    if (m->wind.gusts[i].enabled && m->wind.gusts[i].t_start < t) t = m->wind.gusts[i].t_start;
  if (m->wind.turb.enabled && m->wind.turb.t_start < t) t = m->wind.turb.t_start;
  return isfinite(t) ? t : 0.0;
}

// ---------------------------------------------------------------- timeseries.csv

#define QWIO_SERIES_NAME_(id, name) name,
static const char* const k_series[QWIO_SERIES_FIXED] = {QWIO_SERIES_LIST(QWIO_SERIES_NAME_)};
#undef QWIO_SERIES_NAME_

const char* qwio_series_col_name(int id) {
  return id >= 0 && id < QWIO_SERIES_FIXED ? k_series[id] : NULL;
}

int qwio_series_index(const qw_model* m, int id) {
  if (id < 0 || id >= QWIO_SERIES_FIXED) return -1;
  return id < QWIO_COL_X_CMD ? id : id + m->derived.n_rotor;
}

void qwio_series_write_header(FILE* f, const qw_model* m) {
  char b[64];
  for (int i = 0; i < qwio_series_cols(m); i++)
    fprintf(f, "%s%s", i ? "," : "", qwio_series_name(m, i, b, sizeof b));
  fputc('\n', f);
}

size_t qwio_fmt_float(char* buf, size_t sz, double v, int digits) {
  int w = snprintf(buf, sz, "%.*g", digits, v + 0.0);  // + 0.0: no -0
  if (w < 0 || (size_t)w >= sz) return w < 0 ? 0 : sz - 1;
  // "%.9g" writes 0 or 12 for whole numbers: give them a '.0', so that every
  // column reads as floating point (pandas reads an all-integer column as int)
  for (int i = 0; i < w; i++)
    if (buf[i] == '.' || buf[i] == 'e' || buf[i] == 'n' || buf[i] == 'i') return (size_t)w;
  if ((size_t)w + 2 < sz) {
    buf[w++] = '.';
    buf[w++] = '0';
    buf[w] = '\0';
  }
  return (size_t)w;
}

int qwio_series_cols(const qw_model* m) {
  return QWIO_SERIES_FIXED + m->derived.n_rotor + (m->wind.field.enabled ? 3 : 0);
}

const char* qwio_series_name(const qw_model* m, int i, char* buf, size_t sz) {
  const int n = m->derived.n_rotor;
  if (i < 0 || i >= qwio_series_cols(m) || sz == 0) return NULL;
  static const char* const field[3] = QWIO_SERIES_FIELD_NAMES;
  if (i >= QWIO_SERIES_FIXED + n)
    snprintf(buf, sz, "%s", field[i - QWIO_SERIES_FIXED - n]);
  else if (i >= QWIO_COL_X_CMD && i < QWIO_COL_X_CMD + n)
    snprintf(buf, sz, QWIO_SERIES_ROTOR_FMT, i - QWIO_COL_X_CMD + 1);
  else
    snprintf(buf, sz, "%s", k_series[i < QWIO_COL_X_CMD ? i : i - n]);
  return buf;
}

void qwio_series_row(const qw_model* m, const qw_data* d, double* v) {
  int k = 0;
  v[k++] = d->time;
  for (int i = 0; i < 3; i++) v[k++] = d->body.pos[i];
  v[k++] = -d->body.pos[2];
  for (int i = 0; i < 3; i++) v[k++] = d->body.vel[i];
  for (int i = 0; i < 3; i++) v[k++] = d->euler[i] * QWIO_DEG;
  for (int i = 0; i < 3; i++) v[k++] = d->body.rate[i] * QWIO_DEG;
  for (int i = 0; i < m->derived.n_rotor; i++) v[k++] = d->omega[i];
  for (int i = 0; i < 3; i++) v[k++] = d->ref_pos[i];
  for (int i = 0; i < 3; i++) v[k++] = d->att_cmd[i] * QWIO_DEG;
  v[k++] = d->u[0];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.shear[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.gust[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.turb[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.total[i];
  for (int i = 0; i < 3; i++) v[k++] = d->airspeed[i];
  _Static_assert(QWIO_COL_FLAP_FX == QWIO_SERIES_FIXED - 12, "the aero columns come last");
  qw_aero_parts(m, d, v + k, v + k + 6);
  if (m->wind.field.enabled)
    for (int i = 0; i < 3; i++) v[k + 12 + i] = d->wind.field[i];
}

void qwio_series_write_row(FILE* f, const qw_model* m, const qw_data* d) {
  double v[QWIO_SERIES_MAX];
  qwio_series_row(m, d, v);
  const int k = qwio_series_cols(m);
  char line[QWIO_SERIES_MAX * QWIO_VALUE_MAX(17) + 2];
  size_t n = 0;
  for (int i = 0; i < k; i++) {
    if (i) line[n++] = ',';
    n += qwio_fmt_float(line + n, sizeof line - n, v[i], m->scenario.log_digits);
  }
  line[n++] = '\n';
  fwrite(line, 1, n, f);
}

// the time series of a run being flown
typedef struct series {
  FILE* f;        // NULL: none
  char* buf;
  uint64_t every;  // a row every this many steps
} series;

uint64_t qwio_log_every(const qw_model* m) {
  if (!(m->scenario.log_rate > 0.0) || !(m->scenario.dt > 0.0)) return 0;
  double ev = 1.0 / (m->scenario.log_rate * m->scenario.dt);
  return ev < 1.0 ? 1 : (ev > 1e18 ? UINT64_MAX : (uint64_t)llround(ev));
}

static int write_scenario_to(const void* m, FILE* f) { return qwio_write_scenario(f, m); }
static int write_model_to(const void* m, FILE* f) { return qwio_write_model_json(f, m); }

// out_dir: scenario.cfg now, no stale summary.json, timeseries.csv opened
static int open_folder(const qw_model* m, const char* out_dir, series* ts, char* err,
                       size_t err_sz) {
  char path[QWIO_PATH];
  if (qwio_mkdir_p(out_dir, err, err_sz)) return -1;
  // through a temporary: never half a scenario.cfg, even on a full disk
  if (qwio_join(path, sizeof path, out_dir, "scenario.cfg") ||
      qwio_write_atomic(path, write_scenario_to, m, err, err_sz))
    return -1;
  // the same parameters as JSON, each with its unit
  if (qwio_join(path, sizeof path, out_dir, "model.json") ||
      qwio_write_atomic(path, write_model_to, m, err, err_sz))
    return -1;
  // a stale summary from an earlier run must not outlive this one
  qwio_join(path, sizeof path, out_dir, "summary.json");
  remove(path);
  if (!(m->scenario.log_rate > 0.0)) return 0;
  qwio_join(path, sizeof path, out_dir, "timeseries.csv");
  ts->f = fopen(path, "w");
  if (!ts->f) {
    qwio_set_err(err, err_sz, "cannot write '%s': %s", path, strerror(errno));
    return -1;
  }
  ts->buf = malloc(1 << 16);
  if (ts->buf) setvbuf(ts->f, ts->buf, _IOFBF, 1 << 16);
  qwio_series_write_header(ts->f, m);
  ts->every = qwio_log_every(m);
  return 0;
}

static int close_series(series* ts, const char* out_dir, char* err, size_t err_sz) {
  if (!ts->f) return 0;
  int bad = ferror(ts->f) != 0;
  bad |= fclose(ts->f) != 0;
  free(ts->buf);
  if (bad) {
    qwio_set_err(err, err_sz, "cannot write '%s/timeseries.csv': %s", out_dir, strerror(errno));
    return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- its size

int qwio_parse_size(const char* s, double* bytes) {
  if (!s || !*s) return -1;
  if (!strcmp(s, "none")) {
    *bytes = HUGE_VAL;
    return 0;
  }
  char* end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  static const char units[] = "kMGT";
  const char* u = end != s && *end ? strchr(units, *end) : NULL;
  if (u) v *= pow(1000.0, (double)(u - units + 1)), end++;
  if (end == s || *end || errno || !(v >= 0.0) || !isfinite(v)) return -1;
  *bytes = v > 0.0 ? v : HUGE_VAL;
  return 0;
}

// QUADWIND_MAX_OUTPUT (the tool's --max-output sets it): the limit, 1 GB without it
static int output_limit(double* lim, char* err, size_t err_sz) {
  const char* s = getenv("QUADWIND_MAX_OUTPUT");
  *lim = QWIO_MAX_OUTPUT_DEFAULT;
  if (!s || !*s) return 0;
  if (qwio_parse_size(s, lim)) {
    qwio_set_err(err, err_sz, "QUADWIND_MAX_OUTPUT = '%s': give a size in bytes (e.g. 5e9, "
                 "500M, 2G) or none", s);
    return -1;
  }
  return 0;
}

double qwio_series_bytes(const qw_model* m) {
  if (!(m->scenario.log_rate > 0.0) || !(m->scenario.dt > 0.0)) return 0.0;
  double steps = nearbyint(m->scenario.duration / m->scenario.dt);
  double rows = floor(steps / (double)qwio_log_every(m)) + 1.0;
  double cols = (double)qwio_series_cols(m);
  return rows * cols * (double)QWIO_VALUE_MAX(m->scenario.log_digits);
}

int qwio_check_output(const qw_model* m, char* err, size_t err_sz) {
  if (!(m->scenario.log_rate > 0.0)) return 0;
  double lim;
  if (output_limit(&lim, err, err_sz)) return -1;
  double bytes = qwio_series_bytes(m);
  if (bytes <= lim) return 0;
  double steps = nearbyint(m->scenario.duration / m->scenario.dt);
  double rows = floor(steps / (double)qwio_log_every(m)) + 1.0;
  double cols = (double)qwio_series_cols(m);
  qwio_set_err(err, err_sz, "timeseries.csv would take up to %.3g GB (%.4g rows of %.0f columns: "
               "scenario.log_rate = %g Hz over scenario.duration = %g s), above the limit of "
               "%.3g GB: lower scenario.log_rate (0: no time series), or raise the limit with "
               "--max-output SIZE or QUADWIND_MAX_OUTPUT=SIZE (docs/output.md)",
               bytes / 1e9, rows, cols, m->scenario.log_rate, m->scenario.duration, lim / 1e9);
  return -1;
}

// ---------------------------------------------------------------- model.json

// element j of parameter p of m as JSON (jansson)
static json_t* param_value(const qw_model* m, const qw_param* p, int j) {
  double v = qw_param_get_number(m, p, j);
  if (p->type == QW_P_BOOL) return json_boolean(v != 0.0);
  if (p->type == QW_P_ENUM || p->type == QW_P_FLAGS) {
    int k = (int)v, ok = 0;
    for (int c = 0; p->names && p->names[c]; c++) ok |= c == k;
    return json_string(ok ? p->names[k] : "?");
  }
  if (p->type == QW_P_INT) return json_integer((json_int_t)v);
  // angles at 15 digits, below the noise of the radian-degree conversion: 30, not
  // 29.999999999999996
  if (p->type == QW_P_ANGLE && isfinite(v)) {
    char b[40];
    snprintf(b, sizeof b, "%.15g", v);
    v = strtod(b, NULL);
  }
  return qwio_json_real(v);
}

int qwio_write_model_json(FILE* f, const qw_model* m) {
  int n;
  const qw_param* t = qw_params(&n);
  qwio_json_out o;
  qwio_json_begin(&o, f);
  qwio_json_open(&o, NULL, '{', 1);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &t[i];
    qwio_json_open(&o, p->key, '{', 0);
    json_t* v = p->count > 1 ? json_array() : param_value(m, p, 0);
    for (int j = 0; p->count > 1 && j < p->count; j++) json_array_append_new(v, param_value(m, p, j));
    qwio_json_put(&o, "value", v, 0);  // each number the shortest that reads back
    qwio_json_str(&o, "unit", p->unit ? p->unit : "");
    qwio_json_close(&o);
    if (strcmp(p->key, "wind.field.enabled") == 0) {  // the alias naming the field's file
      const char* path = m->wind.field.data ? qwio_field_path(m->wind.field.data) : NULL;
      qwio_json_open(&o, "wind.field.file", '{', 0);
      qwio_json_str(&o, "value", path ? path : "");
      qwio_json_str(&o, "unit", "");
      qwio_json_close(&o);
    }
  }
  qwio_json_close(&o);
  return qwio_json_end(&o);
}

// ---------------------------------------------------------------- the flight

int qwio_run(const qw_model* m, uint64_t seed, const char* out_dir, qwio_result* r, char* err,
             size_t err_sz) {
  memset(r, 0, sizeof *r);
  series ts = {NULL, NULL, 0};
  if (out_dir && (qwio_check_output(m, err, err_sz) || open_folder(m, out_dir, &ts, err, err_sz)))
    return -1;
  qw_data d;
  qw_reset(m, &d, seed);
  qw_stats_init(&r->stats);
  uint64_t n = (uint64_t)llround(m->scenario.duration / m->scenario.dt);
  if (ts.f) qwio_series_write_row(ts.f, m, &d);
  double t0 = qwio_now_s();
  int rc = QW_OK;
  for (uint64_t i = 1; i <= n; i++) {
    rc = qw_step(m, &d);
    if (ts.f && (rc || (ts.every && i % ts.every == 0))) qwio_series_write_row(ts.f, m, &d);
    if (rc) break;
    qw_stats_add(m, &d, &r->stats);
  }
  r->wall_s = qwio_now_s() - t0;
  r->diverged = rc;
  r->t_end = d.time;
  r->steps = d.step;
  r->commands_clamped = d.n_clamped;
  if (rc == QW_DIV_COMMAND)
    snprintf(r->state, sizeof r->state, "the %s command of step %llu (t = %.4f s): value %d = %.17g",
             qw_cmd_level_name(d.cmd.level), (unsigned long long)d.fault_step, d.time,
             d.fault_index, d.fault_value);
  else if (rc)
    snprintf(r->state, sizeof r->state,
             "position (%.4g, %.4g, %.4g) m, velocity (%.4g, %.4g, %.4g) m/s, "
             "roll %.4g pitch %.4g yaw %.4g deg, rates (%.4g, %.4g, %.4g) deg/s",
             d.body.pos[0], d.body.pos[1], d.body.pos[2], d.body.vel[0], d.body.vel[1],
             d.body.vel[2], d.euler[0] * QWIO_DEG, d.euler[1] * QWIO_DEG, d.euler[2] * QWIO_DEG,
             d.body.rate[0] * QWIO_DEG, d.body.rate[1] * QWIO_DEG, d.body.rate[2] * QWIO_DEG);
  if (close_series(&ts, out_dir, err, err_sz)) return -1;
  if (out_dir && qwio_write_summary(out_dir, m, seed, r, err, err_sz)) return -1;
  return 0;
}

// ---------------------------------------------------------------- summary.json

static const char* const k_xyz[3] = {"x", "y", "z"};
static const char* const k_rpy[3] = {"roll", "pitch", "yaw"};

// the fields' names and kinds, in the file's order (QWIO_SUMMARY_LIST)
#define QWIO_SUMMARY_ROW_(id, name, kind) {name, QWIO_SUM_##kind},
static const struct {
  const char* name;
  qwio_summary_kind kind;
} k_summary[QWIO_SUMMARY_FIELDS] = {QWIO_SUMMARY_LIST(QWIO_SUMMARY_ROW_)};
#undef QWIO_SUMMARY_ROW_

int qwio_summary(const qw_model* m, uint64_t seed, const qwio_result* r, qwio_summary_field* f) {
  const qw_stats* s = &r->stats;
  int any = s->err_norm.n > 0;
  for (int i = 0; i < QWIO_SUMMARY_FIELDS; i++) {
    memset(&f[i], 0, sizeof f[i]);
    f[i].name = k_summary[i].name;
    f[i].kind = k_summary[i].kind;
    f[i].sub = f[i].kind == QWIO_SUM_XYZ ? k_xyz : f[i].kind == QWIO_SUM_RPY ? k_rpy : NULL;
    f[i].v[0] = f[i].v[1] = f[i].v[2] = NAN;
  }
  f[QWIO_SUMMARY_VERSION].text = QW_VERSION_STRING;
  f[QWIO_SUMMARY_SCENARIO].text = qwio_scenario_name(m);
  f[QWIO_SUMMARY_CASE].text = qw_aero_case_name(&m->aero);
  f[QWIO_SUMMARY_SEED].count = seed;
  if (any) f[QWIO_SUMMARY_WINDOW].v[0] = s->t0, f[QWIO_SUMMARY_WINDOW].v[1] = s->t1;
  f[QWIO_SUMMARY_SAMPLES].count = (uint64_t)s->err_norm.n;
  for (int i = 0; i < 3; i++) {
    // no samples (a run that diverged before the window): NaN, never 0
    f[QWIO_SUMMARY_POS_STD].v[i] = qw_stat_std(&s->pos_err[i]);
    f[QWIO_SUMMARY_POS_MEAN].v[i] = s->pos_err[i].n > 0 ? s->pos_err[i].mean : NAN;
    f[QWIO_SUMMARY_ATT_MEAN].v[i] = s->euler[i].n > 0 ? s->euler[i].mean * QWIO_DEG : NAN;
    f[QWIO_SUMMARY_ATT_STD].v[i] = qw_stat_std(&s->euler[i]) * QWIO_DEG;
  }
  f[QWIO_SUMMARY_MAX_ERROR].v[0] = any ? s->err_norm.max : NAN;
  f[QWIO_SUMMARY_DIVERGED].count = r->diverged != 0;
  f[QWIO_SUMMARY_DIVERGENCE].count = (uint64_t)(r->diverged > 0 ? r->diverged : 0);
  f[QWIO_SUMMARY_DIVERGENCE].v[0] = r->t_end;
  f[QWIO_SUMMARY_DIVERGENCE].text = qw_divergence_name(r->diverged);
  f[QWIO_SUMMARY_ONSET].v[0] = qwio_wind_onset(m);
  f[QWIO_SUMMARY_CLAMPED].count = r->commands_clamped;
  f[QWIO_SUMMARY_DURATION].v[0] = m->scenario.duration;
  f[QWIO_SUMMARY_STEPS].count = r->steps;
  f[QWIO_SUMMARY_WALL].v[0] = r->wall_s;
  return QWIO_SUMMARY_FIELDS;
}

// one field into o; numbers at 9 digits
static void put_field(qwio_json_out* o, const qwio_summary_field* f) {
  switch (f->kind) {
    case QWIO_SUM_TEXT: qwio_json_str(o, f->name, f->text); break;
    case QWIO_SUM_COUNT: qwio_json_u64(o, f->name, f->count); break;
    case QWIO_SUM_NUMBER: qwio_json_num(o, f->name, f->v[0], 9); break;
    case QWIO_SUM_BOOL: qwio_json_bool(o, f->name, f->count != 0); break;
    case QWIO_SUM_PAIR:
    case QWIO_SUM_XYZ:
    case QWIO_SUM_RPY:
      qwio_json_open(o, f->name, f->kind == QWIO_SUM_PAIR ? '[' : '{', 0);
      for (int i = 0; i < (f->kind == QWIO_SUM_PAIR ? 2 : 3); i++)
        qwio_json_num(o, f->kind == QWIO_SUM_PAIR ? NULL : f->sub[i], f->v[i], 9);
      qwio_json_close(o);
      break;
    case QWIO_SUM_DIVERGENCE:
      if (!f->count) {
        qwio_json_put(o, f->name, json_null(), 1);
        break;
      }
      qwio_json_open(o, f->name, '{', 0);
      qwio_json_num(o, "time_s", f->v[0], 9);
      qwio_json_str(o, "reason", f->text);
      qwio_json_str(o, "code", qw_divergence_code_name((int)f->count));
      qwio_json_close(o);
      break;
  }
}

int qwio_write_summary_json(FILE* f, const qw_model* m, uint64_t seed, const qwio_result* r) {
  qwio_summary_field fl[QWIO_SUMMARY_FIELDS];
  int n = qwio_summary(m, seed, r, fl);
  qwio_json_out o;
  qwio_json_begin(&o, f);
  qwio_json_open(&o, NULL, '{', 1);
  for (int i = 0; i < n; i++) put_field(&o, &fl[i]);
  qwio_json_close(&o);
  return qwio_json_end(&o);
}

typedef struct summary_args {
  const qw_model* m;
  uint64_t seed;
  const qwio_result* r;
} summary_args;

static int write_summary_to(const void* arg, FILE* f) {
  const summary_args* a = arg;
  return qwio_write_summary_json(f, a->m, a->seed, a->r);
}

int qwio_write_summary(const char* dir, const qw_model* m, uint64_t seed, const qwio_result* r,
                       char* err, size_t err_sz) {
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, dir, "summary.json");
  summary_args a = {m, seed, r};
  return qwio_write_atomic(path, write_summary_to, &a, err, err_sz);
}
