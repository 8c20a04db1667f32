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

// the columns before and after the rotor speeds omega1_radps .. omegaN_radps (N rotors)
static const char* const header_head =
    "t_s,x_m,y_m,z_m,h_m,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,p_dps,q_dps,r_dps,";
static const char* const header_tail =
    "x_cmd_m,y_cmd_m,z_cmd_m,"
    "roll_cmd_deg,pitch_cmd_deg,yaw_cmd_deg,thrust_cmd_N,"
    "shear_x_mps,shear_y_mps,shear_z_mps,gust_x_mps,gust_y_mps,gust_z_mps,"
    "turb_x_mps,turb_y_mps,turb_z_mps,wind_x_mps,wind_y_mps,wind_z_mps,"
    "airspeed_x_mps,airspeed_y_mps,airspeed_z_mps,"
    "flap_fx_N,flap_fy_N,flap_fz_N,flap_mx_Nm,flap_my_Nm,flap_mz_Nm,"
    "drag_fx_N,drag_fy_N,drag_fz_N,drag_mx_Nm,drag_my_Nm,drag_mz_Nm\n";

// columns of a row besides the rotor speeds
#define QWIO_SERIES_COLS 48

static void write_header(FILE* f, const qw_model* m) {
  fputs(header_head, f);
  for (int i = 0; i < m->derived.n_rotor; i++) fprintf(f, "omega%d_radps,", i + 1);
  fputs(header_tail, f);
}

size_t qwio_fmt_float(char* buf, size_t sz, double v) {
  int w = snprintf(buf, sz, "%.9g", v + 0.0);  // + 0.0: no -0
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

int qwio_series_cols(const qw_model* m) { return QWIO_SERIES_COLS + m->derived.n_rotor; }

const char* qwio_series_name(const qw_model* m, int i, char* buf, size_t sz) {
  const int n = m->derived.n_rotor;
  if (i < 0 || i >= qwio_series_cols(m) || sz == 0) return NULL;
  if (i >= 14 && i < 14 + n) {
    snprintf(buf, sz, "omega%d_radps", i - 14 + 1);
    return buf;
  }
  const char* p = i < 14 ? header_head : header_tail;
  for (int k = i < 14 ? i : i - 14 - n; k > 0; k--) p = strchr(p, ',') + 1;
  size_t len = strcspn(p, ",\n");
  snprintf(buf, sz, "%.*s", (int)len, p);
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
  qw_aero_parts(m, d, v + k, v + k + 6);
}

static void write_row(FILE* f, const qw_model* m, const qw_data* d) {
  double v[QWIO_SERIES_COLS + QW_ROTOR_MAX];
  qwio_series_row(m, d, v);
  const int k = qwio_series_cols(m);
  char line[(QWIO_SERIES_COLS + QW_ROTOR_MAX) * 24];
  size_t n = 0;
  for (int i = 0; i < k; i++) {
    if (i) line[n++] = ',';
    n += qwio_fmt_float(line + n, sizeof line - n, v[i]);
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

// a row every this many steps at scenario.log_rate (> 0)
static uint64_t log_every(const qw_model* m) {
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
  write_header(ts->f, m);
  ts->every = log_every(m);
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

// most bytes a value takes in a row: "%.9g" (at most 16 characters) and its comma
#define QWIO_ROW_VALUE_MAX 17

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
  double rows = floor(steps / (double)log_every(m)) + 1.0;
  double cols = QWIO_SERIES_COLS + (double)m->derived.n_rotor;
  return rows * cols * QWIO_ROW_VALUE_MAX;
}

int qwio_check_output(const qw_model* m, char* err, size_t err_sz) {
  if (!(m->scenario.log_rate > 0.0)) return 0;
  double lim;
  if (output_limit(&lim, err, err_sz)) return -1;
  double bytes = qwio_series_bytes(m);
  if (bytes <= lim) return 0;
  double steps = nearbyint(m->scenario.duration / m->scenario.dt);
  double rows = floor(steps / (double)log_every(m)) + 1.0;
  double cols = QWIO_SERIES_COLS + (double)m->derived.n_rotor;
  qwio_set_err(err, err_sz, "timeseries.csv would take up to %.3g GB (%.4g rows of %.0f columns: "
               "scenario.log_rate = %g Hz over scenario.duration = %g s), above the limit of "
               "%.3g GB: lower scenario.log_rate (0: no time series), or raise the limit with "
               "--max-output SIZE or QUADWIND_MAX_OUTPUT=SIZE (docs/output.md)",
               bytes / 1e9, rows, cols, m->scenario.log_rate, m->scenario.duration, lim / 1e9);
  return -1;
}

// ---------------------------------------------------------------- model.json

int qwio_write_model_json(FILE* f, const qw_model* m) {
  int n;
  const qw_param* t = qw_params(&n);
  fputs("{\n", f);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &t[i];
    fprintf(f, "  \"%s\": {\"value\": %s", p->key, p->count > 1 ? "[" : "");
    for (int j = 0; j < p->count; j++) {
      double v = qw_param_get_number(m, p, j);
      if (j) fputs(", ", f);
      if (p->type == QW_P_BOOL)
        fputs(v != 0.0 ? "true" : "false", f);
      else if (p->type == QW_P_ENUM || p->type == QW_P_FLAGS) {
        int k = (int)v, ok = 0;
        for (int c = 0; p->names && p->names[c]; c++) ok |= c == k;
        fprintf(f, "\"%s\"", ok ? p->names[k] : "?");
      } else if (p->type == QW_P_INT)
        fprintf(f, "%.0f", v);
      else if (!isfinite(v))
        fputs("null", f);
      else {
        // the shortest text that reads back to the same double
        char b[40];
        int w = 0;
        // (angles: 15 digits, below the noise of the radian-degree conversion: 30, not
        // 29.999999999999996)
        for (int prec = 15; prec <= 17; prec++) {
          w = snprintf(b, sizeof b, "%.*g", prec, v + 0.0);
          if (p->type == QW_P_ANGLE || strtod(b, NULL) == v) break;
        }
        // a float stays a float in JSON readers: 2 as 2.0
        fprintf(f, "%s%s", b, w > 0 && !strpbrk(b, ".en") ? ".0" : "");
      }
    }
    fprintf(f, "%s, \"unit\": \"%s\"}%s\n", p->count > 1 ? "]" : "", p->unit ? p->unit : "",
            i + 1 < n ? "," : "");
  }
  fputs("}\n", f);
  return ferror(f) ? -1 : 0;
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
  if (ts.f) write_row(ts.f, m, &d);
  double t0 = qwio_now_s();
  int rc = QW_OK;
  for (uint64_t i = 1; i <= n; i++) {
    rc = qw_step(m, &d);
    if (ts.f && (i % ts.every == 0 || rc)) write_row(ts.f, m, &d);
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

static void jxyz(FILE* f, const char* name, const char* const k[3], const double v[3]) {
  fprintf(f, "  \"%s\": {", name);
  for (int i = 0; i < 3; i++) {
    fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
    qwio_json_num(f, v[i]);
  }
  fputs("},\n", f);
}

// "  "key": value" and what follows it
static void jfield(FILE* f, const char* key, double v, const char* after) {
  fprintf(f, "  \"%s\": ", key);
  qwio_json_num(f, v);
  fputs(after, f);
}

static void write_summary_text(FILE* f, const qw_model* m, uint64_t seed, const qwio_result* r) {
  static const char* const xyz[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  const qw_stats* s = &r->stats;
  int any = s->err_norm.n > 0;
  double std[3], mean[3], am[3], as[3];
  for (int i = 0; i < 3; i++) {
    std[i] = qw_stat_std(&s->pos_err[i]);
    mean[i] = s->pos_err[i].n > 0 ? s->pos_err[i].mean : NAN;
    am[i] = s->euler[i].n > 0 ? s->euler[i].mean * QWIO_DEG : NAN;
    as[i] = qw_stat_std(&s->euler[i]) * QWIO_DEG;
  }
  fprintf(f, "{\n  \"quadwind_version\": \"%s\",\n", QW_VERSION_STRING);
  fprintf(f, "  \"scenario\": \"%s\",\n  \"case\": \"%s\",\n", qwio_scenario_name(m),
          qw_aero_case_name(&m->aero));
  fprintf(f, "  \"seed\": %llu,\n", (unsigned long long)seed);
  fputs("  \"window_s\": [", f);
  qwio_json_num(f, any ? s->t0 : NAN);
  fputs(", ", f);
  qwio_json_num(f, any ? s->t1 : NAN);
  fprintf(f, "],\n  \"samples\": %.0f,\n", s->err_norm.n);
  jxyz(f, "position_std_m", xyz, std);
  jxyz(f, "position_mean_error_m", xyz, mean);
  jfield(f, "max_position_error_m", any ? s->err_norm.max : NAN, ",\n");
  jxyz(f, "attitude_mean_deg", rpy, am);
  jxyz(f, "attitude_std_deg", rpy, as);
  fprintf(f, "  \"diverged\": %s,\n", r->diverged ? "true" : "false");
  if (r->diverged)
    fprintf(f, "  \"divergence\": {\"time_s\": %.9g, \"reason\": \"%s\"},\n", r->t_end,
            qw_divergence_name(r->diverged));
  else
    fputs("  \"divergence\": null,\n", f);
  fprintf(f, "  \"wind_onset_s\": %.9g,\n", qwio_wind_onset(m));
  fprintf(f, "  \"commands_clamped\": %llu,\n", (unsigned long long)r->commands_clamped);
  fprintf(f, "  \"duration_s\": %.9g,\n  \"steps\": %llu,\n  \"wall_time_s\": %.6f\n}\n",
          m->scenario.duration, (unsigned long long)r->steps, r->wall_s);
}

int qwio_write_summary(const char* dir, const qw_model* m, uint64_t seed, const qwio_result* r,
                       char* err, size_t err_sz) {
  char path[QWIO_PATH];
  qwio_join(path, sizeof path, dir, "summary.json");
  qwio_atomic a;
  if (qwio_atomic_open(&a, path, err, err_sz)) return -1;
  write_summary_text(a.f, m, seed, r);
  return qwio_atomic_commit(&a, err, err_sz) ? -1 : 0;
}
