// Sample run folders: simulate with the library and write timeseries.csv
// (columns of docs/output.md), summary.json and scenario.cfg.
#include "sample.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "quadwind/quadwind.h"

#define DEG (180.0 / 3.14159265358979323846)

int qwc_sample_mkdirs(const char* path) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) return -1;
  for (char* p = buf + 1;; p++) {
    if (*p == '/' || *p == '\0') {
      char c = *p;
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      *p = c;
      if (c == '\0') break;
    }
  }
  return 0;
}

static const char* const k_header =
    "t_s,x_m,y_m,z_m,h_m,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,p_dps,q_dps,r_dps,"
    "omega1_radps,omega2_radps,omega3_radps,omega4_radps,x_cmd_m,y_cmd_m,z_cmd_m,"
    "roll_cmd_deg,pitch_cmd_deg,yaw_cmd_deg,thrust_cmd_N,"
    "shear_x_mps,shear_y_mps,shear_z_mps,gust_x_mps,gust_y_mps,gust_z_mps,"
    "turb_x_mps,turb_y_mps,turb_z_mps,wind_x_mps,wind_y_mps,wind_z_mps,"
    "airspeed_x_mps,airspeed_y_mps,airspeed_z_mps\n";

// the command at time t, as the statistics take it
static void command(const qw_model* m, double t, double r[3]) {
  const qw_scenario* s = &m->scn;
  for (int i = 0; i < 3; i++) {
    r[i] = s->ref_offset[i];
    if (s->ref_amp[i] != 0.0) r[i] += s->ref_amp[i] * sin(s->ref_omega[i] * t + s->ref_phase[i]);
  }
}

static int write_row(FILE* f, const qw_model* m, const qw_data* d) {
  double r[3];
  command(m, d->time, r);
  const double* p = d->body.pos;
  const double* v = d->body.vel;
  const double* w = d->body.rate;
  const qw_wind_sample* ws = &d->wind;
  int n = fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", d->time, p[0], p[1], p[2], -p[2],
                  v[0], v[1], v[2]);
  n |= fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", d->euler[0] * DEG, d->euler[1] * DEG,
               d->euler[2] * DEG, w[0] * DEG, w[1] * DEG, w[2] * DEG);
  n |= fprintf(f, ",%.9g,%.9g,%.9g,%.9g", d->omega[0], d->omega[1], d->omega[2], d->omega[3]);
  n |= fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", r[0], r[1], r[2], d->att_cmd[0] * DEG,
               d->att_cmd[1] * DEG, d->att_cmd[2] * DEG, d->u[0]);
  const double* groups[5] = {ws->shear, ws->gust, ws->turb, ws->total, d->airspeed};
  for (int g = 0; g < 5; g++)
    n |= fprintf(f, ",%.9g,%.9g,%.9g", groups[g][0], groups[g][1], groups[g][2]);
  n |= fprintf(f, "\n");
  return n < 0 ? -1 : 0;
}

// libconfig-syntax dump of every parameter, nested by the dotted key
static int write_cfg(const char* path, const qw_model* m) {
  FILE* f = fopen(path, "w");
  if (!f) return -1;
  int n;
  const qw_param* tab = qw_params(&n);
  char open[8][64];
  int depth = 0, bad = 0;
  fprintf(f, "# quadwind %s resolved parameters (sample)\n", QW_VERSION_STRING);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &tab[i];
    char seg[8][64];
    int ns = 0;
    const char* k = p->key;
    while (ns < 8) {
      const char* dot = strchr(k, '.');
      size_t len = dot ? (size_t)(dot - k) : strlen(k);
      snprintf(seg[ns++], sizeof seg[0], "%.*s", (int)len, k);
      if (!dot) break;
      k = dot + 1;
    }
    int common = 0;
    while (common < depth && common < ns - 1 && strcmp(open[common], seg[common]) == 0) common++;
    while (depth > common) fprintf(f, "%*s};\n", 2 * --depth, "");
    while (depth < ns - 1) {
      fprintf(f, "%*s%s = {\n", 2 * depth, "", seg[depth]);
      snprintf(open[depth], sizeof open[0], "%s", seg[depth]);
      depth++;
    }
    fprintf(f, "%*s%s = ", 2 * depth, "", seg[ns - 1]);
    if (p->count > 1) fprintf(f, "[");
    for (int j = 0; j < p->count; j++) {
      double v = qw_param_get_number(m, p, j);
      if (p->type == QW_P_BOOL) fprintf(f, "%s", v != 0.0 ? "true" : "false");
      else if (p->type == QW_P_ENUM) fprintf(f, "\"%s\"", p->names[(int)v]);
      else if (p->type == QW_P_INT) fprintf(f, "%d", (int)v);
      else if (v == floor(v) && fabs(v) < 1e15) fprintf(f, "%.1f", v);
      else fprintf(f, "%.9g", v);
      if (j + 1 < p->count) fprintf(f, ", ");
    }
    if (p->count > 1) fprintf(f, "]");
    fprintf(f, ";%s%s%s\n", p->unit[0] ? "  # " : "", p->unit, "");
  }
  while (depth > 0) fprintf(f, "%*s};\n", 2 * --depth, "");
  if (ferror(f)) bad = 1;
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}

static double onset(const qw_model* m) {
  double t = HUGE_VAL;
  if (m->wind.shear.enabled && m->wind.shear.t_start < t) t = m->wind.shear.t_start;
  if (m->wind.gust.enabled && m->wind.gust.t_start < t) t = m->wind.gust.t_start;
  if (m->wind.turb.enabled && m->wind.turb.t_start < t) t = m->wind.turb.t_start;
  return isfinite(t) ? t : 0.0;
}

static int write_summary(const char* path, const qw_model* m, const qw_data* d,
                         const qw_stats* st, const char* scenario, const char* aero_case,
                         uint64_t seed, int div) {
  FILE* f = fopen(path, "w");
  if (!f) return -1;
  const char* ax = "xyz";
  const char* an[3] = {"roll", "pitch", "yaw"};
  fprintf(f, "{\n  \"quadwind_version\": \"%s\",\n  \"scenario\": \"%s\",\n  \"case\": \"%s\",\n",
          QW_VERSION_STRING, scenario, aero_case);
  fprintf(f, "  \"seed\": %llu,\n  \"window_s\": [%.9g, %.9g],\n  \"samples\": %.0f,\n",
          (unsigned long long)seed, st->t0, st->t1, st->err_norm.n);
  fprintf(f, "  \"wind_onset_s\": %.9g,\n", onset(m));
  fprintf(f, "  \"position_std_m\": {");
  for (int i = 0; i < 3; i++) fprintf(f, "%s\"%c\": %.9g", i ? ", " : "", ax[i], qw_stat_std(&st->pos_err[i]));
  fprintf(f, "},\n  \"position_mean_error_m\": {");
  for (int i = 0; i < 3; i++) fprintf(f, "%s\"%c\": %.9g", i ? ", " : "", ax[i], st->pos_err[i].mean);
  fprintf(f, "},\n  \"max_position_error_m\": %.9g,\n", st->err_norm.n > 0 ? st->err_norm.max : 0.0);
  fprintf(f, "  \"attitude_mean_deg\": {");
  for (int i = 0; i < 3; i++) fprintf(f, "%s\"%s\": %.9g", i ? ", " : "", an[i], st->euler[i].mean * DEG);
  fprintf(f, "},\n  \"attitude_std_deg\": {");
  for (int i = 0; i < 3; i++) fprintf(f, "%s\"%s\": %.9g", i ? ", " : "", an[i], qw_stat_std(&st->euler[i]) * DEG);
  fprintf(f, "},\n  \"diverged\": %s,\n", div ? "true" : "false");
  if (div)
    fprintf(f, "  \"divergence\": {\"time_s\": %.9g, \"reason\": \"%s\"},\n", d->time, qw_divergence_name(div));
  else
    fprintf(f, "  \"divergence\": null,\n");
  fprintf(f, "  \"duration_s\": %.9g,\n  \"steps\": %llu,\n  \"wall_time_s\": 0\n}\n",
          m->scn.duration, (unsigned long long)d->step);
  int bad = ferror(f) != 0;
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}

int qwc_sample_run(const char* dir, const char* scenario, const char* aero_case,
                   double duration, uint64_t seed, char* err, size_t err_sz) {
  qw_model m = qw_model_default();
  if (strcmp(scenario, "track") == 0) qw_scenario_set_track(&m);
  else if (strcmp(scenario, "hover") != 0) {
    snprintf(err, err_sz, "unknown scenario %s", scenario);
    return -1;
  }
  if (qw_aero_set_case(&m.aero, aero_case) != 0) {
    snprintf(err, err_sz, "unknown case %s", aero_case);
    return -1;
  }
  m.scn.duration = duration;
  if (m.scn.stats_t0 >= duration) m.scn.stats_t0 = duration / 2.0;
  char key[64];
  if (qw_model_compile(&m, key, sizeof key, err, err_sz) != 0) return -1;
  if (qwc_sample_mkdirs(dir) != 0) {
    snprintf(err, err_sz, "cannot create %s: %s", dir, strerror(errno));
    return -1;
  }
  char path[4096];
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  FILE* f = fopen(path, "w");
  if (!f) {
    snprintf(err, err_sz, "cannot write %s: %s", path, strerror(errno));
    return -1;
  }
  static qw_data d;  // large; one run at a time
  qw_stats st;
  qw_reset(&m, &d, seed);
  qw_stats_init(&st);
  long every = lround(1.0 / (m.scn.log_rate * m.scn.dt));
  long steps = lround(duration / m.scn.dt);
  int bad = fputs(k_header, f) < 0 || write_row(f, &m, &d) != 0;
  int div = 0;
  for (long k = 1; k <= steps && !bad; k++) {
    div = qw_step(&m, &d);
    qw_stats_add(&m, &d, &st);
    if (k % every == 0 || div) bad = write_row(f, &m, &d) != 0;
    if (div) break;
  }
  if (ferror(f)) bad = 1;
  if (fclose(f) != 0) bad = 1;
  if (bad) {
    snprintf(err, err_sz, "write error on %s", path);
    return -1;
  }
  snprintf(path, sizeof path, "%s/summary.json", dir);
  if (write_summary(path, &m, &d, &st, scenario, aero_case, seed, div) != 0) {
    snprintf(err, err_sz, "cannot write %s", path);
    return -1;
  }
  snprintf(path, sizeof path, "%s/scenario.cfg", dir);
  if (write_cfg(path, &m) != 0) {
    snprintf(err, err_sz, "cannot write %s", path);
    return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- study

// one number from a flat summary.json written above: "key": value (first match)
static double json_num(const char* text, const char* key, const char* sub) {
  char pat[96];
  snprintf(pat, sizeof pat, "\"%s\"", key);
  const char* p = strstr(text, pat);
  if (!p) return NAN;
  if (sub) {
    snprintf(pat, sizeof pat, "\"%s\"", sub);
    p = strstr(p, pat);
    if (!p) return NAN;
  }
  p = strchr(p, ':');
  return p ? strtod(p + 1, NULL) : NAN;
}

static int read_all(const char* path, char* buf, size_t sz) {
  FILE* f = fopen(path, "r");
  if (!f) return -1;
  size_t n = fread(buf, 1, sz - 1, f);
  buf[n] = '\0';
  int bad = ferror(f) != 0;
  fclose(f);
  return bad ? -1 : 0;
}

int qwc_sample_study(const char* dir, double duration, uint64_t seed, char* err, size_t err_sz) {
  static const char* const scn[2] = {"hover", "track"};
  static const char* const cases[4] = {"none", "flapping", "drag", "both"};
  if (qwc_sample_mkdirs(dir) != 0) {
    snprintf(err, err_sz, "cannot create %s", dir);
    return -1;
  }
  char path[4096], csv[4096], md[4096];
  snprintf(csv, sizeof csv, "%s/paper_table.csv", dir);
  snprintf(md, sizeof md, "%s/paper_table.md", dir);
  FILE* fc = fopen(csv, "w");
  FILE* fm = fopen(md, "w");
  if (!fc || !fm) {
    snprintf(err, err_sz, "cannot write the paper table in %s", dir);
    if (fc) fclose(fc);
    if (fm) fclose(fm);
    return -1;
  }
  fprintf(fc, "scenario,case,pos_std_x_m,pos_std_y_m,pos_std_z_m,pitch_std_deg,roll_std_deg,"
              "max_err_m,paper_pos_std_x_m,paper_pos_std_y_m,paper_pos_std_z_m,paper_pitch_std_deg\n");
  fprintf(fm, "| scenario | case | std x m | std y m | std z m | pitch std deg | roll std deg | max err m | paper x | paper y | paper z | paper pitch |\n");
  fprintf(fm, "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int rc = 0;
  for (int s = 0; s < 2 && rc == 0; s++)
    for (int c = 0; c < 4 && rc == 0; c++) {
      snprintf(path, sizeof path, "%s/%s/%s", dir, scn[s], cases[c]);
      if (qwc_sample_run(path, scn[s], cases[c], duration, seed, err, err_sz) != 0) {
        rc = -1;
        break;
      }
      static char js[16384];
      snprintf(path, sizeof path, "%s/%s/%s/summary.json", dir, scn[s], cases[c]);
      if (read_all(path, js, sizeof js) != 0) {
        snprintf(err, err_sz, "cannot read %s", path);
        rc = -1;
        break;
      }
      double v[6] = {json_num(js, "position_std_m", "x"), json_num(js, "position_std_m", "y"),
                     json_num(js, "position_std_m", "z"), json_num(js, "attitude_std_deg", "pitch"),
                     json_num(js, "attitude_std_deg", "roll"), json_num(js, "max_position_error_m", NULL)};
      int paper = s == 0 && c == 3;
      const char* pv = paper ? "0.0241,0.0508,0.0011,0.4842" : ",,,";
      fprintf(fc, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", scn[s], cases[c], v[0], v[1], v[2],
              v[3], v[4], v[5], pv);
      fprintf(fm, "| %s | %s | %.6g | %.6g | %.6g | %.6g | %.6g | %.6g | %s |\n", scn[s], cases[c],
              v[0], v[1], v[2], v[3], v[4], v[5],
              paper ? "0.0241 | 0.0508 | 0.0011 | 0.4842" : " |  |  | ");
    }
  int bad = ferror(fc) || ferror(fm);
  if (fclose(fc) != 0) bad = 1;
  if (fclose(fm) != 0) bad = 1;
  if (rc == 0 && bad) {
    snprintf(err, err_sz, "write error on the paper table in %s", dir);
    rc = -1;
  }
  return rc;
}
