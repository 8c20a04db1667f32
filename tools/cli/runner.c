// One flight: step loop, streamed time series, statistics, summary.
#include "runner.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "config.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int qwc_mkdir_p(const char* path, char* err, size_t err_sz) {
  char buf[1024];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) {
    snprintf(err, err_sz, "bad output folder '%s'", path);
    return -1;
  }
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        snprintf(err, err_sz, "cannot create folder '%s': %s", buf, strerror(errno));
        return -1;
      }
      buf[i] = c;
    }
  }
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, err_sz, "'%s' is not a folder", path);
    return -1;
  }
  return 0;
}

const char* qwc_scenario_name(const qw_model* m) {
  switch (m->scn.kind) {
    case QW_SCN_TRACK: return "track";
    case QW_SCN_OPEN_LOOP: return "open-loop";
    default: return "hover";
  }
}

double qwc_wind_onset(const qw_model* m) {
  double t = HUGE_VAL;
  if (m->wind.shear.enabled && m->wind.shear.t_start < t) t = m->wind.shear.t_start;
  for (int i = 0; i < QW_GUST_MAX; i++)
    if (m->wind.gusts[i].enabled && m->wind.gusts[i].t_start < t) t = m->wind.gusts[i].t_start;
  if (m->wind.turb.enabled && m->wind.turb.t_start < t) t = m->wind.turb.t_start;
  return isfinite(t) ? t : 0.0;
}

// the columns before and after the rotor speeds omega1_radps .. omegaN_radps (N rotors)
static const char* const header_head =
    "t_s,x_m,y_m,z_m,h_m,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,p_dps,q_dps,r_dps,";
static const char* const header_tail =
    "x_cmd_m,y_cmd_m,z_cmd_m,"
    "roll_cmd_deg,pitch_cmd_deg,yaw_cmd_deg,thrust_cmd_N,"
    "shear_x_mps,shear_y_mps,shear_z_mps,gust_x_mps,gust_y_mps,gust_z_mps,"
    "turb_x_mps,turb_y_mps,turb_z_mps,wind_x_mps,wind_y_mps,wind_z_mps,"
    "airspeed_x_mps,airspeed_y_mps,airspeed_z_mps\n";

static void write_header(FILE* f, const qw_model* m) {
  fputs(header_head, f);
  for (int i = 0; i < m->der.n_rotor; i++) fprintf(f, "omega%d_radps,", i + 1);
  fputs(header_tail, f);
}

static void write_row(FILE* f, const qw_model* m, const qw_data* d) {
  double v[36 + QW_ROTOR_MAX];
  int k = 0;
  v[k++] = d->time;
  for (int i = 0; i < 3; i++) v[k++] = d->body.pos[i];
  v[k++] = -d->body.pos[2];
  for (int i = 0; i < 3; i++) v[k++] = d->body.vel[i];
  for (int i = 0; i < 3; i++) v[k++] = d->euler[i] * QWC_DEG;
  for (int i = 0; i < 3; i++) v[k++] = d->body.rate[i] * QWC_DEG;
  for (int i = 0; i < m->der.n_rotor; i++) v[k++] = d->omega[i];
  for (int i = 0; i < 3; i++) v[k++] = d->ref_pos[i];
  for (int i = 0; i < 3; i++) v[k++] = d->att_cmd[i] * QWC_DEG;
  v[k++] = d->u[0];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.shear[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.gust[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.turb[i];
  for (int i = 0; i < 3; i++) v[k++] = d->wind.total[i];
  for (int i = 0; i < 3; i++) v[k++] = d->airspeed[i];
  char line[(36 + QW_ROTOR_MAX) * 24];
  size_t n = 0;
  for (int i = 0; i < k; i++) {
    int w = snprintf(line + n, sizeof line - n, i ? ",%.9g" : "%.9g", v[i] + 0.0);  // no -0
    n += (size_t)w;
  }
  line[n++] = '\n';
  fwrite(line, 1, n, f);
}

static char* join(char* buf, size_t sz, const char* dir, const char* name) {
  snprintf(buf, sz, "%s/%s", dir, name);
  return buf;
}

int qwc_run(const qw_model* m, uint64_t seed, const char* out_dir, qwc_result* r, char* err,
            size_t err_sz) {
  memset(r, 0, sizeof *r);
  FILE* ts = NULL;
  char path[1100];
  char* buf = NULL;
  if (out_dir) {
    if (qwc_mkdir_p(out_dir, err, err_sz)) return -1;
    FILE* sc = fopen(join(path, sizeof path, out_dir, "scenario.cfg"), "w");
    if (!sc || qwc_write_scenario(sc, m) || fclose(sc)) {
      snprintf(err, err_sz, "cannot write '%s': %s", path, strerror(errno));
      return -1;
    }
    // a stale summary from an earlier run must not outlive this one
    remove(join(path, sizeof path, out_dir, "summary.json"));
    if (m->scn.log_rate > 0.0) {
      ts = fopen(join(path, sizeof path, out_dir, "timeseries.csv"), "w");
      if (!ts) {
        snprintf(err, err_sz, "cannot write '%s': %s", path, strerror(errno));
        return -1;
      }
      buf = malloc(1 << 16);
      if (buf) setvbuf(ts, buf, _IOFBF, 1 << 16);
      write_header(ts, m);
    }
  }
  qw_data d;
  qw_reset(m, &d, seed);
  qw_stats_init(&r->stats);
  uint64_t n = (uint64_t)llround(m->scn.duration / m->scn.dt);
  uint64_t every = 0;
  if (ts) {
    double ev = 1.0 / (m->scn.log_rate * m->scn.dt);
    every = ev < 1.0 ? 1 : (ev > 1e18 ? UINT64_MAX : (uint64_t)llround(ev));
    write_row(ts, m, &d);
  }
  double t0 = now_s();
  int rc = QW_OK;
  for (uint64_t i = 1; i <= n; i++) {
    rc = qw_step(m, &d);
    if (ts && (i % every == 0 || rc)) write_row(ts, m, &d);
    if (rc) break;
    qw_stats_add(m, &d, &r->stats);
  }
  r->wall_s = now_s() - t0;
  r->diverged = rc;
  r->t_end = d.time;
  r->steps = d.step;
  if (rc)
    snprintf(r->state, sizeof r->state,
             "position (%.4g, %.4g, %.4g) m, velocity (%.4g, %.4g, %.4g) m/s, "
             "roll %.4g pitch %.4g yaw %.4g deg, rates (%.4g, %.4g, %.4g) deg/s",
             d.body.pos[0], d.body.pos[1], d.body.pos[2], d.body.vel[0], d.body.vel[1],
             d.body.vel[2], d.euler[0] * QWC_DEG, d.euler[1] * QWC_DEG, d.euler[2] * QWC_DEG,
             d.body.rate[0] * QWC_DEG, d.body.rate[1] * QWC_DEG, d.body.rate[2] * QWC_DEG);
  if (ts) {
    int bad = ferror(ts) != 0;
    bad |= fclose(ts) != 0;
    free(buf);
    if (bad) {
      snprintf(err, err_sz, "cannot write '%s/timeseries.csv': %s", out_dir, strerror(errno));
      return -1;
    }
  }
  if (out_dir && qwc_write_summary(out_dir, m, seed, r, err, err_sz)) return -1;
  return 0;
}

static void jnum(FILE* f, double v) {
  if (isfinite(v))
    fprintf(f, "%.9g", v);
  else
    fputs("null", f);
}

static void jxyz(FILE* f, const char* name, const char* const k[3], const double v[3]) {
  fprintf(f, "  \"%s\": {", name);
  for (int i = 0; i < 3; i++) {
    fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
    jnum(f, v[i]);
  }
  fputs("},\n", f);
}

int qwc_write_summary(const char* dir, const qw_model* m, uint64_t seed, const qwc_result* r,
                      char* err, size_t err_sz) {
  char tmp[1100], fin[1100];
  snprintf(tmp, sizeof tmp, "%s/summary.json.tmp", dir);
  snprintf(fin, sizeof fin, "%s/summary.json", dir);
  FILE* f = fopen(tmp, "w");
  if (!f) {
    snprintf(err, err_sz, "cannot write '%s': %s", tmp, strerror(errno));
    return -1;
  }
  static const char* const xyz[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  const qw_stats* s = &r->stats;
  double std[3], mean[3], am[3], as[3];
  for (int i = 0; i < 3; i++) {
    std[i] = qw_stat_std(&s->pos_err[i]);
    mean[i] = s->pos_err[i].n > 0 ? s->pos_err[i].mean : NAN;
    am[i] = s->euler[i].n > 0 ? s->euler[i].mean * QWC_DEG : NAN;
    as[i] = qw_stat_std(&s->euler[i]) * QWC_DEG;
  }
  fprintf(f, "{\n  \"quadwind_version\": \"%s\",\n", QW_VERSION_STRING);
  fprintf(f, "  \"scenario\": \"%s\",\n  \"case\": \"%s\",\n", qwc_scenario_name(m),
          qw_aero_case_name(&m->aero));
  fprintf(f, "  \"seed\": %llu,\n", (unsigned long long)seed);
  fputs("  \"window_s\": [", f);
  jnum(f, s->err_norm.n > 0 ? s->t0 : NAN);
  fputs(", ", f);
  jnum(f, s->err_norm.n > 0 ? s->t1 : NAN);
  fprintf(f, "],\n  \"samples\": %.0f,\n", s->err_norm.n);
  jxyz(f, "position_std_m", xyz, std);
  jxyz(f, "position_mean_error_m", xyz, mean);
  fputs("  \"max_position_error_m\": ", f);
  jnum(f, s->err_norm.n > 0 ? s->err_norm.max : NAN);
  fputs(",\n", f);
  jxyz(f, "attitude_mean_deg", rpy, am);
  jxyz(f, "attitude_std_deg", rpy, as);
  fprintf(f, "  \"diverged\": %s,\n", r->diverged ? "true" : "false");
  if (r->diverged)
    fprintf(f, "  \"divergence\": {\"time_s\": %.9g, \"reason\": \"%s\"},\n", r->t_end,
            qw_divergence_name(r->diverged));
  else
    fputs("  \"divergence\": null,\n", f);
  fprintf(f, "  \"wind_onset_s\": %.9g,\n", qwc_wind_onset(m));
  fprintf(f, "  \"duration_s\": %.9g,\n  \"steps\": %llu,\n  \"wall_time_s\": %.6f\n}\n",
          m->scn.duration, (unsigned long long)r->steps, r->wall_s);
  if (fclose(f) != 0 || rename(tmp, fin) != 0) {
    snprintf(err, err_sz, "cannot write '%s': %s", fin, strerror(errno));
    remove(tmp);
    return -1;
  }
  return 0;
}
