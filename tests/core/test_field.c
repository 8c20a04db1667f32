// The gridded wind field (src/wind/field.c, the stage qs_field_wind, docs/wind.md "Wind
// fields"): trilinear and linear-in-time interpolation exact on linear fields (regular and
// stretched axes, staggered grids), second order on a smooth field, the edges and the
// outside flag, the field's check; in the step: a uniform field flies bit for bit as the
// same wind from the shear, the placement (origin, heading, scale, gain, time), the outside
// policies (clamp, zero, stop and its divergence code) and the batch against qw_step.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"
#include "quadwind/wind.h"

#define QW_DEG (3.14159265358979323846 / 180.0)

// ---------------------------------------------------------------- a field in memory

typedef struct tfield {
  qw_field f;
  double ax[3][3][64];  // component, axis, coordinates
  double t[8];
  double* v[3];
} tfield;

typedef double (*fn4)(double x, double y, double z, double t);

// a field of fn on grids n[3] (each axis from lo to hi; stretched: geometric spacing), nt frames
// over [0, t1]; stag: each component's grid moved half a cell along its own axis (Arakawa-C)
static tfield* make(const int n[3], const double lo[3], const double hi[3], int nt, double t1,
                    int stretched, int stag, fn4 fn[3]) {
  tfield* tf = calloc(1, sizeof *tf);
  for (int f = 0; f < nt; f++) tf->t[f] = nt > 1 ? t1 * f / (nt - 1) : 0.0;
  tf->f.n_frames = nt;
  tf->f.time = tf->t;
  for (int c = 0; c < 3; c++) {
    size_t size = (size_t)nt;
    for (int a = 0; a < 3; a++) {
      const int na = n[a] + (stag && a == c ? 1 : 0);
      const double h = (hi[a] - lo[a]) / (n[a] > 1 ? n[a] - 1 : 1);
      for (int i = 0; i < na; i++) {
        double s = n[a] > 1 ? (double)i / (n[a] - 1) : 0.0;
        if (stretched) s = (pow(1.3, i) - 1.0) / (pow(1.3, n[a] - 1) - 1.0);
        tf->ax[c][a][i] = lo[a] + s * (hi[a] - lo[a]) - (stag && a == c ? 0.5 * h : 0.0);
      }
      tf->f.grid[c].n[a] = na;
      tf->f.grid[c].axis[a] = tf->ax[c][a];
      size *= (size_t)na;
    }
    tf->v[c] = malloc(size * sizeof(double));
    const qw_field_grid* g = &tf->f.grid[c];
    size_t k = 0;
    for (int f = 0; f < nt; f++)
      for (int iz = 0; iz < g->n[2]; iz++)
        for (int iy = 0; iy < g->n[1]; iy++)
          for (int ix = 0; ix < g->n[0]; ix++)
            tf->v[c][k++] = fn[c](g->axis[0][ix], g->axis[1][iy], g->axis[2][iz], tf->t[f]);
    tf->f.value[c] = tf->v[c];
  }
  return tf;
}

static void drop(tfield* tf) {
  for (int c = 0; c < 3; c++) free(tf->v[c]);
  free(tf);
}

static double lin_u(double x, double y, double z, double t) { return 1.5 + 0.3 * x - 0.2 * y + 0.05 * z + 0.01 * t; }
static double lin_v(double x, double y, double z, double t) { return -2.0 + 0.1 * x + 0.4 * y - 0.02 * z - 0.03 * t; }
static double lin_w(double x, double y, double z, double t) { return 0.5 - 0.05 * x + 0.01 * y + 0.2 * z + 0.02 * t; }
static double smooth(double x, double y, double z, double t) { return sin(0.7 * x) * cos(0.5 * y) * exp(-0.1 * z) + 0.1 * t; }
static double const3(double x, double y, double z, double t) { (void)x, (void)y, (void)z, (void)t; return 3.0; }
static double zero(double x, double y, double z, double t) { (void)x, (void)y, (void)z, (void)t; return 0.0; }

// ---------------------------------------------------------------- interpolation

static void linear_exact(int stretched, int stag) {
  const int n[3] = {7, 5, 6};
  const double lo[3] = {-30.0, -20.0, 0.0}, hi[3] = {40.0, 25.0, 30.0};
  fn4 fn[3] = {lin_u, lin_v, lin_w};
  tfield* tf = make(n, lo, hi, 4, 30.0, stretched, stag, fn);
  char err[256];
  assert_int_equal(qw_field_check(&tf->f, err, sizeof err), 0);
  uint64_t s = 12345;
  double worst = 0.0;
  for (int k = 0; k < 2000; k++) {
    double x[3], r[4];
    for (int i = 0; i < 4; i++) {
      s = s * 6364136223846793005u + 1442695040888963407u;
      r[i] = (double)(s >> 11) / 9007199254740992.0;
    }
    for (int a = 0; a < 3; a++) x[a] = lo[a] + r[a] * (hi[a] - lo[a]) * 0.999 + 1e-9;
    const double t = r[3] * 30.0;
    int out = 0;
    for (int c = 0; c < 3; c++) {
      const double got = qw_field_value(&tf->f, c, x, t, &out);
      const double want = fn[c](x[0], x[1], x[2], t);
      if (fabs(got - want) > worst) worst = fabs(got - want);
    }
    // inside every component's grid (staggered ones reach half a cell further)
    assert_int_equal(out, 0);
  }
  assert_true(worst < 1e-12);
  drop(tf);
}

static void test_linear_exact(void** state) {
  (void)state;
  linear_exact(0, 0);  // regular
  linear_exact(1, 0);  // stretched
  linear_exact(0, 1);  // staggered (each component on its own faces)
  linear_exact(1, 1);
}

// a staggered grid's sample against a hand computation on u's own grid
static void test_staggered_by_hand(void** state) {
  (void)state;
  static const double xu[3] = {-1.0, 1.0, 3.0}, xc[2] = {0.0, 2.0}, yc[2] = {0.0, 4.0},
                      zc[2] = {0.0, 10.0}, t[2] = {0.0, 2.0};
  // u on (xu, yc, zc) at 2 frames: values 1 .. 24; v, w at zero on the centres
  double uv[2 * 2 * 2 * 3], zv[2 * 8];
  for (int i = 0; i < 24; i++) uv[i] = (double)(i + 1);
  for (int i = 0; i < 16; i++) zv[i] = 0.0;
  qw_field f = {.n_frames = 2, .time = t, .value = {uv, zv, zv}};
  f.grid[0] = (qw_field_grid){{3, 2, 2}, {xu, yc, zc}};
  f.grid[1] = f.grid[2] = (qw_field_grid){{2, 2, 2}, {xc, yc, zc}};
  char err[256];
  assert_int_equal(qw_field_check(&f, err, sizeof err), 0);
  const double p[3] = {1.5, 1.0, 2.5}, tt = 0.5;
  // u's cell: x in [1, 3] (i 1..2, wx 0.25), y [0, 4] (wy 0.25), z [0, 10] (wz 0.25)
  double acc = 0.0;
  for (int f0 = 0; f0 < 2; f0++)
    for (int k = 0; k < 2; k++)
      for (int j = 0; j < 2; j++)
        for (int i = 1; i < 3; i++) {
          const double wt = (f0 ? 0.25 : 0.75) * (k ? 0.25 : 0.75) * (j ? 0.25 : 0.75) * (i == 2 ? 0.25 : 0.75);
          acc += wt * uv[((f0 * 2 + k) * 2 + j) * 3 + i];
        }
  int out = 0;
  assert_true(fabs(qw_field_value(&f, 0, p, tt, &out) - acc) < 1e-13);
  assert_int_equal(out, 0);
}

// the interpolation error of a smooth field falls as h^2
static void test_second_order(void** state) {
  (void)state;
  fn4 fn[3] = {smooth, smooth, smooth};
  const double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {8.0, 8.0, 8.0};
  double err[3];
  for (int r = 0; r < 3; r++) {
    const int m = 9 << r;
    const int n[3] = {m, m, m};
    tfield* tf = make(n, lo, hi, 2, 1.0, 0, 0, fn);
    double e = 0.0;
    for (int k = 0; k < 4000; k++) {
      const double x[3] = {0.5 + 7.0 * fmod(k * 0.618033988749895, 1.0), 0.5 + 7.0 * fmod(k * 0.414213562373095, 1.0),
                           0.5 + 7.0 * fmod(k * 0.732050807568877, 1.0)};
      const double d = fabs(qw_field_value(&tf->f, 0, x, 0.3, NULL) - smooth(x[0], x[1], x[2], 0.3));
      if (d > e) e = d;
    }
    err[r] = e;
    drop(tf);
  }
  for (int r = 1; r < 3; r++) {
    // h halves (almost: m - 1 cells from 8 to 17 to 35): the order from the ratio of h
    const double h0 = 8.0 / ((9 << (r - 1)) - 1), h1 = 8.0 / ((9 << r) - 1);
    const double order = log(err[r - 1] / err[r]) / log(h0 / h1);
    print_message("refinement %d: max error %.3e -> %.3e, order %.3f\n", r, err[r - 1], err[r], order);
    assert_true(order > 1.8 && order < 2.2);
  }
}

static void test_edges_and_check(void** state) {
  (void)state;
  const int n[3] = {3, 3, 3};
  const double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {10.0, 10.0, 10.0};
  fn4 fn[3] = {lin_u, lin_v, lin_w};
  tfield* tf = make(n, lo, hi, 2, 5.0, 0, 0, fn);
  int out = 0;
  const double in[3] = {5.0, 5.0, 5.0}, past[3] = {12.0, 5.0, 5.0}, edge[3] = {10.0, 5.0, 5.0};
  qw_field_value(&tf->f, 0, in, 2.0, &out);
  assert_int_equal(out, 0);
  qw_field_value(&tf->f, 0, edge, 5.0, &out);  // on the last point and frame: inside
  assert_int_equal(out, 0);
  // beyond x: the edge's value (clamp), flagged
  assert_true(qw_field_value(&tf->f, 0, past, 2.0, &out) == qw_field_value(&tf->f, 0, edge, 2.0, NULL));
  assert_int_equal(out, 1);
  out = 0;
  assert_true(qw_field_value(&tf->f, 1, in, 9.0, &out) == qw_field_value(&tf->f, 1, in, 5.0, NULL));
  assert_int_equal(out, 1);
  out = 0;
  const double nan3[3] = {NAN, 5.0, 5.0};
  (void)qw_field_value(&tf->f, 0, nan3, 1.0, &out);
  assert_int_equal(out, 1);
  // the check: a NaN value, an axis not increasing, no frames
  char err[256];
  tf->v[1][7] = NAN;
  assert_int_equal(qw_field_check(&tf->f, err, sizeof err), -1);
  assert_non_null(strstr(err, "v is not finite at frame 0, point (1, 2, 0)"));
  tf->v[1][7] = 0.0;
  tf->ax[2][1][2] = tf->ax[2][1][1];
  assert_int_equal(qw_field_check(&tf->f, err, sizeof err), -1);
  assert_non_null(strstr(err, "w: y coordinate 2"));
  tf->ax[2][1][2] = 10.0;
  tf->f.n_frames = 0;
  assert_int_equal(qw_field_check(&tf->f, err, sizeof err), -1);
  assert_non_null(strstr(err, "no frames"));
  drop(tf);
}

// ---------------------------------------------------------------- in the step

static qw_model compiled(qw_model m) {
  char key[64], msg[256];
  if (qw_model_compile(&m, key, sizeof key, msg, sizeof msg)) fail_msg("%s: %s", key, msg);
  return m;
}

static int same_state(const qw_data* a, const qw_data* b) {
  return memcmp(&a->body, &b->body, sizeof a->body) == 0 && memcmp(a->omega, b->omega, sizeof a->omega) == 0;
}

// a uniform field of 3 m/s north flies bit for bit as the power-law shear of exponent 0 at
// 3 m/s from the north, with the gust and the turbulence on as well
static void test_uniform_equals_shear(void** state) {
  (void)state;
  const int n[3] = {2, 2, 2};
  const double lo[3] = {-500.0, -500.0, -10.0}, hi[3] = {500.0, 500.0, 200.0};
  fn4 fn[3] = {const3, zero, zero};
  tfield* tf = make(n, lo, hi, 1, 0.0, 0, 0, fn);
  qw_model a = qw_model_default(), b;
  a.scenario.duration = 30.0;
  a.wind.shear.profile = QW_SHEAR_POWER;
  a.wind.shear.alpha = 0.0;
  a.wind.shear.v_ref = 3.0;
  a.wind.shear.t_start = 0.0;
  b = a;
  b.wind.shear.enabled = 0;
  char err[256];
  assert_int_equal(qw_model_set_field(&b, &tf->f, err, sizeof err), 0);
  b.wind.field.heading = 0.0;  // field x north, y west, z up: u = 3 is 3 m/s north
  a = compiled(a), b = compiled(b);
  qw_data* da = malloc(sizeof *da);
  qw_data* db = malloc(sizeof *db);
  qw_reset(&a, da, 5);
  qw_reset(&b, db, 5);
  for (int k = 0; k < 30000; k++) {
    const int ra = qw_step(&a, da), rb = qw_step(&b, db);
    assert_int_equal(ra, rb);
    if (!same_state(da, db)) fail_msg("step %d: the states differ", k + 1);
  }
  assert_true(db->wind.field[0] == 3.0 && da->wind.shear[0] == 3.0);
  for (int i = 0; i < 3; i++) assert_true(da->wind.total[i] == db->wind.total[i]);
  free(da);
  free(db);
  drop(tf);
}

// the placement: origin, heading (the field's x axis at an azimuth), scale, gain and time
static void test_placement(void** state) {
  (void)state;
  const int n[3] = {5, 5, 5};
  const double lo[3] = {-20.0, -20.0, 0.0}, hi[3] = {20.0, 20.0, 20.0};
  fn4 fn[3] = {lin_u, lin_v, lin_w};
  tfield* tf = make(n, lo, hi, 3, 20.0, 0, 0, fn);
  qw_model m = qw_model_default();
  char err[256];
  assert_int_equal(qw_model_set_field(&m, &tf->f, err, sizeof err), 0);
  m.wind.field.origin[0] = 3.0, m.wind.field.origin[1] = -2.0, m.wind.field.origin[2] = 1.0;
  m.wind.field.heading = 30.0 * QW_DEG;
  m.wind.field.scale = 2.0;
  m.wind.field.gain = 1.5;
  m.wind.field.t_start = 4.0;
  m.wind.field.t_offset = 1.0;
  m = compiled(m);
  qw_data* d = malloc(sizeof *d);
  qw_reset(&m, d, 1);
  const double pos[3] = {10.0, 4.0, -6.0}, t = 9.0;
  qw_wind_sample w;
  qw_wind_eval(&m, d, t, pos, &w);
  // by hand: the point in field axes, the field there, back to NED
  const double ps = 30.0 * QW_DEG, dx = pos[0] - 3.0, dy = pos[1] + 2.0, dz = pos[2] - 1.0;
  const double ex[3] = {cos(ps), sin(ps), 0.0}, ey[3] = {sin(ps), -cos(ps), 0.0}, ez[3] = {0.0, 0.0, -1.0};
  const double fx = (dx * ex[0] + dy * ex[1]) / 2.0, fy = (dx * ey[0] + dy * ey[1]) / 2.0, fz = -dz / 2.0;
  const double tf_ = t - 4.0 + 1.0;
  const double u = lin_u(fx, fy, fz, tf_), v = lin_v(fx, fy, fz, tf_), ww = lin_w(fx, fy, fz, tf_);
  for (int i = 0; i < 3; i++) {
    const double want = 1.5 * (u * ex[i] + v * ey[i] + ww * ez[i]);
    assert_true(fabs(w.field[i] - want) < 1e-12);
  }
  // before t_start: none
  qw_wind_eval(&m, d, 3.9, pos, &w);
  for (int i = 0; i < 3; i++) assert_true(w.field[i] == 0.0);
  free(d);
  drop(tf);
}

// the outside policies in a flight that leaves a small field: clamp flies on, zero takes the
// field's wind away there, stop ends the run with QW_DIV_FIELD (in qw_step and the batch)
static void test_outside(void** state) {
  (void)state;
  const int n[3] = {2, 2, 2};
  const double lo[3] = {-5.0, -5.0, 0.0}, hi[3] = {5.0, 5.0, 20.0};
  fn4 fn[3] = {const3, zero, zero};
  tfield* tf = make(n, lo, hi, 1, 0.0, 0, 0, fn);
  qw_model m = qw_model_default();
  char err[256];
  assert_int_equal(qw_model_set_field(&m, &tf->f, err, sizeof err), 0);
  m.wind.shear.enabled = 0;
  m.scenario.duration = 25.0;
  m.scenario.kind = QW_SCN_TRACK;  // flies 8 m north and back (ref_amp): past the field at 5 m
  m.scenario.ref_amp[0] = 8.0, m.scenario.ref_amp[1] = m.scenario.ref_amp[2] = 0.0;
  m.scenario.ref_omega[0] = 0.3;
  qw_data* d = malloc(sizeof *d);
  for (int o = QW_FIELD_CLAMP; o <= QW_FIELD_STOP; o++) {
    qw_model mo = m;
    mo.wind.field.outside = (qw_field_outside)o;
    mo = compiled(mo);
    qw_reset(&mo, d, 1);
    int r = QW_OK, seen_zero_out = 0;
    while (r == QW_OK && d->time < 25.0 - 1e-9) {
      r = qw_step(&mo, d);
      if (d->body.pos[1] > 5.0 || d->body.pos[0] > 5.0) seen_zero_out |= d->wind.field[1] == 0.0;
    }
    if (o == QW_FIELD_STOP) {
      assert_int_equal(r, QW_DIV_FIELD);
      assert_string_equal(qw_divergence_code_name(r), "field");
      // the batch ends it at the same step
      qw_batch* b = qw_batch_new(&mo, 3, 1, err, sizeof err);
      assert_non_null(b);
      const uint64_t seeds[3] = {1, 1, 1};
      qw_batch_reset(b, seeds);
      while (qw_batch_step(b) > 0 && qw_batch_time(b) < 25.0 - 1e-9) {
      }
      qw_data* e = malloc(sizeof *e);
      assert_int_equal(qw_batch_get(b, 0, e), QW_OK);
      qw_batch_result res;
      qw_batch_result_of(b, 0, &res);
      assert_int_equal(res.diverged, QW_DIV_FIELD);
      assert_true(res.steps == d->step);
      free(e);
      qw_batch_free(b);
    } else {
      assert_int_equal(r, QW_OK);
      if (o == QW_FIELD_ZERO) assert_true(seen_zero_out);
    }
  }
  free(d);
  drop(tf);
}

// a time-varying, non-uniform field: every vehicle of a batch (each with its own placement,
// a vehicle's own values) against the same flown alone with qw_step; bit for bit at width 1
static void test_batch_equals_step(void** state) {
  (void)state;
  const int n[3] = {9, 9, 6};
  const double lo[3] = {-40.0, -40.0, 0.0}, hi[3] = {40.0, 40.0, 25.0};
  fn4 fn[3] = {smooth, lin_v, lin_w};
  tfield* tf = make(n, lo, hi, 5, 60.0, 1, 1, fn);
  qw_model base = qw_model_default();
  base.scenario.duration = 25.0;
  char err[256];
  assert_int_equal(qw_model_set_field(&base, &tf->f, err, sizeof err), 0);
  enum { NV = 6 };
  qw_model ms[NV];
  const qw_model* mp[NV];
  for (int j = 0; j < NV; j++) {
    ms[j] = base;
    ms[j].wind.field.origin[0] = 2.0 * j - 5.0;
    ms[j].wind.field.heading = (60.0 + 15.0 * j) * QW_DEG;
    ms[j].wind.field.gain = 0.5 + 0.2 * j;
    ms[j] = compiled(ms[j]);
    mp[j] = &ms[j];
  }
  uint64_t seeds[NV];
  for (int j = 0; j < NV; j++) seeds[j] = (uint64_t)(j + 3);
  const int widths[3] = {1, 4, 8};
  qw_data* d = malloc(sizeof *d);
  qw_data* e = malloc(sizeof *e);
  for (int wi = 0; wi < 3; wi++) {
    qw_batch* b = qw_batch_new_each(mp, NV, widths[wi], err, sizeof err);
    if (!b) {
      print_message("width %d: %s\n", widths[wi], err);
      continue;  // a width this processor lacks
    }
    qw_batch_reset(b, seeds);
    while (qw_batch_step(b) > 0 && qw_batch_time(b) < 25.0 - 1e-9) {
    }
    for (int j = 0; j < NV; j++) {
      qw_reset(&ms[j], d, seeds[j]);
      while (d->time < qw_batch_time(b) - 1e-9 && qw_step(&ms[j], d) == QW_OK) {
      }
      assert_int_equal(qw_batch_get(b, j, e), QW_OK);
      if (qw_batch_width(b) == 1) {
        if (!same_state(d, e)) fail_msg("vehicle %d: width 1 differs from qw_step", j);
      } else {
        for (int i = 0; i < 3; i++) {
          const double dp = fabs(d->body.pos[i] - e->body.pos[i]);
          if (!(dp <= 1e-9 * (1.0 + fabs(d->body.pos[i])))) fail_msg("vehicle %d, width %d: %g", j, qw_batch_width(b), dp);
        }
      }
      for (int i = 0; i < 3; i++) assert_true(fabs(e->wind.field[i] - d->wind.field[i]) <= 1e-9);
      assert_true(fabs(d->wind.field[0]) + fabs(d->wind.field[1]) > 0.1);  // the field blows
    }
    qw_batch_free(b);
  }
  // another field is another batch: refused, naming the key
  tfield* other = make(n, lo, hi, 5, 60.0, 1, 1, fn);
  qw_model mo = ms[1];
  assert_int_equal(qw_model_set_field(&mo, &other->f, err, sizeof err), 0);
  mo = compiled(mo);
  assert_string_equal(qw_batch_difference(&ms[0], &mo), "wind.field.file");
  drop(other);
  free(d);
  free(e);
  drop(tf);
}

static void test_compile_refuses(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  m.wind.field.enabled = 1;
  char key[64], msg[256];
  assert_int_equal(qw_model_compile(&m, key, sizeof key, msg, sizeof msg), -1);
  assert_string_equal(key, "wind.field.enabled");
  assert_non_null(strstr(msg, "no field given"));
  // a bad field is refused by qw_model_set_field, the model unchanged
  const int n[3] = {2, 2, 2};
  const double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {1.0, 1.0, 1.0};
  fn4 fn[3] = {zero, zero, zero};
  tfield* tf = make(n, lo, hi, 1, 0.0, 0, 0, fn);
  tf->v[0][3] = INFINITY;
  qw_model k = qw_model_default();
  assert_int_equal(qw_model_set_field(&k, &tf->f, msg, sizeof msg), -1);
  assert_non_null(strstr(msg, "u is not finite"));
  assert_null(k.wind.field.data);
  assert_int_equal(k.wind.field.enabled, 0);
  drop(tf);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linear_exact),     cmocka_unit_test(test_staggered_by_hand),
      cmocka_unit_test(test_second_order),     cmocka_unit_test(test_edges_and_check),
      cmocka_unit_test(test_uniform_equals_shear), cmocka_unit_test(test_placement),
      cmocka_unit_test(test_outside),          cmocka_unit_test(test_batch_equals_step),
      cmocka_unit_test(test_compile_refuses),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
