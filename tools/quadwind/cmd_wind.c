// `quadwind wind`: step the wind of a scenario on its own and write it as CSV.
// The stepping is the library's (qw_wind_prepare, qw_wind_advance, qw_wind_eval), in the
// order qw_step uses, so a path with one row per step (a run's timeseries.csv logged at
// scenario.log_rate = 1/dt) gives the run's wind for the same seed.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "quadwind/wind.h"
#include "qwio_util.h"

static const char* const usage =
    "usage: quadwind wind [FILE] [--set KEY=VALUE]... [--seed N] [--duration T] [--dt S]\n"
    "                     [--rate HZ] [--at X,Y,Z] [--vel VX,VY,VZ] [--path FILE.csv]\n"
    "                     [--preset hover|track] [--out DIR]\n"
    "\n"
    "Writes the wind of a scenario alone, earth NED (air velocity, m/s): shear, gusts,\n"
    "turbulence and the total, plus the turbulence in its own axes (u, v, w), its angular\n"
    "rates and parameters (docs/wind.md, \"Wind export\").\n"
    "  FILE              scenario file; without it the paper's defaults\n"
    "  --set KEY=VALUE   override any parameter (quadwind params lists them)\n"
    "  --seed N          turbulence seed (default 1, as quadwind run)\n"
    "  --duration T      seconds of wind (default scenario.duration, or the path's end)\n"
    "  --dt S            step of the wind (default scenario.dt)\n"
    "  --rate HZ         rows per second (default scenario.log_rate; 0: every step)\n"
    "  --at X,Y,Z        fixed point, earth NED, m (default scenario.init_pos)\n"
    "  --vel VX,VY,VZ    velocity at that point, earth NED, m/s (default 0: at rest)\n"
    "  --path FILE.csv   fly a path instead: columns t_s, x_m, y_m, z_m and optionally\n"
    "                    vx_mps, vy_mps, vz_mps (a run's timeseries.csv); linear between rows\n"
    "  --preset NAME     start from the paper's hover (default) or track scenario\n"
    "  --out DIR         output folder: writes DIR/wind.csv (default results/; - for\n"
    "                    standard output)\n";

// a path: n rows of t, position, velocity
typedef struct path {
  int n;
  double* t;
  double (*p)[3];
  double (*v)[3];
} path;

static void path_free(path* p) {
  free(p->t);
  free(p->p);
  free(p->v);
  memset(p, 0, sizeof *p);
}

static const char* const path_cols[7] = {"t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"};

// room for one more row; 0, or -1 (out of memory)
static int path_grow(path* p, int* cap_rows) {
  if (p->n < *cap_rows) return 0;
  *cap_rows = *cap_rows ? 2 * *cap_rows : 1024;
  double* t = realloc(p->t, sizeof(double) * (size_t)*cap_rows);
  if (t) p->t = t;
  double(*pp)[3] = realloc(p->p, sizeof(double[3]) * (size_t)*cap_rows);
  if (pp) p->p = pp;
  double(*vv)[3] = realloc(p->v, sizeof(double[3]) * (size_t)*cap_rows);
  if (vv) p->v = vv;
  return t && pp && vv ? 0 : -1;
}

// one data row (io's CSV reader) onto p at columns col; 0, or -1 with a message
static int path_row(path* p, const qwio_csv_row* row, const int col[7], const char* file,
                    char* err, size_t err_sz) {
  double val[7] = {0};
  for (int k = 0; k < 7; k++) {
    if (col[k] < 0) continue;
    if (col[k] >= row->n || !*row->f[col[k]] || qwio_csv_number(row->f[col[k]], &val[k]) ||
        !isfinite(val[k])) {
      snprintf(err, err_sz, "%s:%ld: column '%s': not a number", file, row->line, path_cols[k]);
      return -1;
    }
  }
  if (p->n > 0 && !(val[0] > p->t[p->n - 1])) {
    snprintf(err, err_sz, "%s:%ld: t_s must increase", file, row->line);
    return -1;
  }
  p->t[p->n] = val[0];
  for (int i = 0; i < 3; i++) {
    p->p[p->n][i] = val[1 + i];
    p->v[p->n][i] = val[4 + i];
  }
  p->n++;
  return 0;
}

// velocity from the positions (central differences)
static void path_velocity(path* p) {
  for (int r = 0; r < p->n; r++) {
    int a = r > 0 ? r - 1 : r, b = r + 1 < p->n ? r + 1 : r;
    for (int i = 0; i < 3; i++)
      p->v[r][i] = b > a ? (p->p[b][i] - p->p[a][i]) / (p->t[b] - p->t[a]) : 0.0;
  }
}

// the path file (a CSV with t_s, x_m, y_m, z_m and optionally the velocity) into p
static int path_load(const char* file, path* p, char* err, size_t err_sz) {
  memset(p, 0, sizeof *p);
  qwio_csv_reader r;
  if (qwio_csv_open(&r, file, err, err_sz)) return -1;
  int col[7] = {-1, -1, -1, -1, -1, -1, -1};
  int rc = -1, cap_rows = 0, got = qwio_csv_next(&r, err, err_sz);
  if (got == 0) snprintf(err, err_sz, "%s: empty file", file);
  if (got <= 0) goto done;
  for (int i = 0; i < r.row.n; i++)
    for (int k = 0; k < 7; k++)
      if (strcmp(r.row.f[i], path_cols[k]) == 0) col[k] = i;
  for (int k = 0; k < 4; k++)
    if (col[k] < 0) {
      snprintf(err, err_sz, "%s:%ld: no column '%s' in the header", file, r.row.line, path_cols[k]);
      goto done;
    }
  while ((got = qwio_csv_next(&r, err, err_sz)) > 0) {
    if (path_grow(p, &cap_rows)) {
      snprintf(err, err_sz, "%s: out of memory", file);
      goto done;
    }
    if (path_row(p, &r.row, col, file, err, err_sz)) goto done;
  }
  if (got < 0) goto done;
  if (p->n < 1) {
    snprintf(err, err_sz, "%s: no rows", file);
    goto done;
  }
  if (col[4] < 0 || col[5] < 0 || col[6] < 0) path_velocity(p);
  rc = 0;
done:
  qwio_csv_close(&r);
  if (rc) path_free(p);
  return rc;
}

// the ctx of qwio_wind_fly: the file and scenario.log_digits
typedef struct sink {
  FILE* f;
  int digits;
} sink;

// one row, formatted as timeseries.csv's values
static int write_row(void* ctx, const double* v) {
  const sink* s = ctx;
  char line[QWIO_WIND_COLS * QWIO_VALUE_MAX(17) + 2];
  size_t n = 0;
  for (int i = 0; i < QWIO_WIND_COLS; i++) {
    if (i) line[n++] = ',';
    n += qwio_fmt_float(line + n, sizeof line - n, v[i], s->digits);
  }
  line[n++] = '\n';
  fwrite(line, 1, n, s->f);
  return ferror(s->f) ? -1 : 0;  // reported by the caller
}

// a path as qwio_wind_fly reads it
static qwio_wind_path as_wind_path(const path* p) {
  qwio_wind_path w = {p->n, p->t, (const double(*)[3])p->p, (const double(*)[3])p->v};
  return w;
}

// ---------------------------------------------------------------- options

// the options (args.c); o->path_file, duration, dt, rate, at, vel as given
typedef qwt_args wind_opts;

// 0 to go on, or 1 with *rc the exit code (usage printed, or a message)
static int parse_opts(int argc, char** argv, wind_opts* o, int* rc) {
  *rc = qwt_args_get(argc, argv, "wind",
                     "FILE --set --seed --duration --dt --rate --at --vel --path --preset --out",
                     usage, "results", o);
  if (*rc >= 0) return 1;
  *rc = 2;
  if (o->path_file && (o->has_at || o->has_vel)) {
    fprintf(stderr, "quadwind wind: --path and --at/--vel exclude each other\n");
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------- the model

// m fails to compile and one of --dt, --duration, --rate is to blame (its value
// in before would lift the failure): say so and return 1; else 0
static int blame_options(const wind_opts* o, const qw_model* m, const qw_model* before) {
  qw_model c = *m;
  char key[96], msg[384], km[512];
  if (qw_model_compile(&c, key, sizeof key, msg, sizeof msg) == 0) return 0;
  qwio_key_msg(km, sizeof km, key, msg);
  qw_model alt = *m;
  alt.scenario.duration = before->scenario.duration;
  if (o->duration > 0.0 && qwio_blames(&alt, key, msg)) {
    fprintf(stderr, "quadwind wind: --duration %g: %s\n", o->duration, km);
    return 1;
  }
  alt = *m;
  alt.scenario.dt = before->scenario.dt;
  if (o->dt > 0.0 && qwio_blames(&alt, key, msg)) {
    fprintf(stderr, "quadwind wind: --dt %g: %s\n", o->dt, km);
    return 1;
  }
  alt = *m;
  alt.scenario.log_rate = before->scenario.log_rate;
  if (o->rate >= 0.0 && qwio_blames(&alt, key, msg)) {
    fprintf(stderr, "quadwind wind: --rate %g: %s\n", o->rate, km);
    return 1;
  }
  return 0;
}

// defaults, preset, file, --set, the path, the command's own step; compiled
static int build(const wind_opts* o, qw_model* m, path* p) {
  char err[1024];
  qwio_origin* org = calloc(1, sizeof *org);
  if (!org) return -1;
  int rc = -1;
  if (qwt_model_begin(o, "wind", m, org)) goto done;
  if (o->path_file && path_load(o->path_file, p, err, sizeof err)) {
    fprintf(stderr, "quadwind wind: %s\n", err);
    goto done;
  }
  qw_model before = *m;
  if (o->dt > 0.0) m->scenario.dt = o->dt;
  if (o->duration > 0.0)
    m->scenario.duration = o->duration;
  else if (o->path_file && p->t[p->n - 1] < m->scenario.duration)
    m->scenario.duration = p->t[p->n - 1];
  if (o->rate >= 0.0) m->scenario.log_rate = o->rate;
  m->scenario.stats_t0 = m->scenario.stats_t1 = 0.0;  // no statistics here
  if (m->scenario.log_rate * m->scenario.dt > 1.0) m->scenario.log_rate = 0.0;  // every step
  if (blame_options(o, m, &before)) goto done;
  if (qwio_compile(m, org, err, sizeof err)) {
    fprintf(stderr, "quadwind wind: %s\n", err);
    goto done;
  }
  if (!(m->scenario.duration > 0.0)) {
    fprintf(stderr, "quadwind wind: the duration must be above 0 s\n");
    goto done;
  }
  rc = 0;
done:
  free(org);
  return rc;
}

// DIR/wind.csv (DIR made), or stdout for "-"; NULL after a message. file: its name
static FILE* open_out(const char* out, char* file, size_t file_sz) {
  if (!strcmp(out, "-")) return stdout;
  char err[1024];
  size_t n = strlen(out);
  if (n > 4 && !strcmp(out + n - 4, ".csv") && !qwio_is_dir(out)) {
    // --out was a file in earlier builds: say so rather than make a folder named x.csv
    fprintf(stderr, "quadwind wind: --out names a folder (DIR/wind.csv is written), and '%s' "
            "looks like a file name: give its folder, or --out - > %s\n", out, out);
    return NULL;
  }
  if (qwio_join(file, file_sz, out, "wind.csv")) {
    fprintf(stderr, "quadwind wind: the output folder's name is too long\n");
    return NULL;
  }
  if (qwio_mkdir_p(out, err, sizeof err)) {
    fprintf(stderr, "quadwind wind: %s\n", err);
    return NULL;
  }
  FILE* f = fopen(file, "w");
  if (!f) fprintf(stderr, "quadwind wind: cannot write '%s': %s\n", file, strerror(errno));
  return f;
}

// ---------------------------------------------------------------- the wind

// step the wind of m (init_pos, init_vel: where it starts) along the path (or
// at the point) and write its header and rows to f
static int fly(const qw_model* m, const path* p, uint64_t seed, FILE* f) {
  qw_data* d = malloc(sizeof *d);
  if (!d) return -1;
  for (int i = 0; i < QWIO_WIND_COLS; i++) fprintf(f, "%s%s", i ? "," : "", qwio_wind_name(i));
  fputc('\n', f);
  qwio_wind_path w = as_wind_path(p);
  sink s = {f, m->scenario.log_digits};
  qwio_wind_fly(m, &w, seed, d, write_row, &s);  // a write error: the caller's message
  free(d);
  return 0;
}

// every byte written (the buffer flushed, no error on the way; a file closed
// too): 0, or -1 after a message
static int close_out(FILE* f, const char* out) {
  int bad = fflush(f) != 0;
  int e = errno;
  bad |= ferror(f) != 0;
  if (f != stdout) {
    if (fclose(f) != 0 && !bad) bad = 1, e = errno;
  }
  if (!bad) return 0;
  fprintf(stderr, "quadwind wind: cannot write %s%s%s: %s\n", f == stdout ? "" : "'",
          f == stdout ? "to standard output" : out, f == stdout ? "" : "'",
          strerror(e ? e : EIO));
  return -1;
}

int qwt_cmd_wind(int argc, char** argv) {
  wind_opts o;
  int rc;
  if (parse_opts(argc, argv, &o, &rc)) return rc;
  qw_model m;
  path p = {0, NULL, NULL, NULL};
  FILE* f = NULL;
  rc = 2;
  if (build(&o, &m, &p)) goto done;
  // start where the path (or the point) starts, as qw_reset does for a run
  double pos[3], v0[3];
  int hint = 0;
  if (o.path_file) {
    qwio_wind_path w = as_wind_path(&p);
    qwio_wind_path_at(&w, 0.0, &hint, pos, v0);
  } else {
    for (int i = 0; i < 3; i++) {
      pos[i] = o.has_at ? o.at[i] : m.scenario.init_pos[i];
      v0[i] = o.vel[i];
    }
  }
  for (int i = 0; i < 3; i++) {
    m.scenario.init_pos[i] = pos[i];
    m.scenario.init_vel[i] = v0[i];
  }
  char file[QWIO_PATH];
  f = open_out(o.out, file, sizeof file);
  if (f) {
    errno = 0;
    const int to_stdout = f == stdout;
    if (fly(&m, &p, o.seed, f) == 0) rc = 0;
    if (close_out(f, file)) rc = 2;
    if (rc == 0 && !to_stdout) printf("wind in %s\n", file);  // as run's "results in DIR/"
  }
done:
  path_free(&p);
  return rc;
}
