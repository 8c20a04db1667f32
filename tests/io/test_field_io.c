// The wind-field readers (include/quadwind/field_io.h, docs/wind-fields.md): NetCDF files
// written here from CDL text by ncgen (and one by python3-netcdf4, read back by it too),
// and CSV series; the grids, values and conversions they give, and every error's message.
// test_field_io WORK_DIR NCGEN [PYTHON3]
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "quadwind/field_io.h"
#include "qwio_util.h"

static const char* g_dir = "field_work";
static const char* g_ncgen = "ncgen";
static const char* g_python = NULL;

static void path_of(char* p, size_t sz, const char* name) { snprintf(p, sz, "%s/%s", g_dir, name); }

static void write_bytes(const char* name, const void* data, size_t n) {
  char p[512];
  path_of(p, sizeof p, name);
  FILE* f = fopen(p, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
}

static void write_file(const char* name, const char* text) { write_bytes(name, text, strlen(text)); }

// printf onto the end of the text in b (of size sz)
static void add(char* b, size_t sz, const char* fmt, ...) QWIO_PRINTF(3, 4);
static void add(char* b, size_t sz, const char* fmt, ...) {
  size_t at = strlen(b);
  va_list ap;
  va_start(ap, fmt);
  int w = vsnprintf(b + at, sz - at, fmt, ap);
  va_end(ap);
  assert_true(w >= 0 && (size_t)w < sz - at);
}

// the n values as a CDL list "a, b, c" onto b
static void add_list(char* b, size_t sz, const double* v, size_t n) {
  for (size_t i = 0; i < n; i++) add(b, sz, "%s%.17g", i ? ", " : "", v[i]);
}

// NAME.cdl holding cdl, and ncgen's NAME.nc of that kind (nc3, nc6, nc5, nc4); its path in p
static void make_nc(const char* name, const char* kind, const char* cdl, char* p, size_t sz) {
  char c[256], cmd[1024];
  snprintf(c, sizeof c, "%s.cdl", name);
  write_file(c, cdl);
  snprintf(p, sz, "%s/%s.nc", g_dir, name);
  snprintf(cmd, sizeof cmd, "'%s' -k %s -o '%s' '%s/%s'", g_ncgen, kind, p, g_dir, c);
  if (system(cmd) != 0) fail_msg("ncgen failed on %s/%s", g_dir, c);
}

static qw_field* read_ok(const char* path) {
  char err[1024];
  qw_field* f = qwio_field_read(path, err, sizeof err);
  if (!f) fail_msg("%s", err);
  char msg[512];
  if (qw_field_check(f, msg, sizeof msg)) fail_msg("%s: %s", path, msg);
  return f;
}

// reader(path) fails with a message holding path and each of the NULL-ended subs
static void expect_err_with(qw_field* (*reader)(const char*, char*, size_t), const char* path, ...) {
  char err[1024] = "";
  qw_field* f = reader(path, err, sizeof err);
  if (f) {
    qwio_field_free(f);
    fail_msg("%s: read, an error expected", path);
  }
  if (!strstr(err, path)) fail_msg("'%s' does not name the file %s", err, path);
  va_list ap;
  va_start(ap, path);
  for (const char* s; (s = va_arg(ap, const char*));)
    if (!strstr(err, s)) {
      va_end(ap);
      fail_msg("'%s' does not hold '%s'", err, s);
    }
  va_end(ap);
}
#define expect_err(path, ...) expect_err_with(qwio_field_read, path, __VA_ARGS__, (const char*)NULL)

// |a - b| <= tol, in doubles (cmocka's float comparison is too coarse)
#define assert_near(a, b, tol) near_at((a), (b), (tol), #a, __LINE__)
static void near_at(double a, double b, double tol, const char* what, int line) {
  if (!(fabs(a - b) <= tol)) fail_msg("line %d: %s = %.17g, not %.17g (within %g)", line, what, a, b, tol);
}

static size_t at(const qw_field* f, int c, int fr, int i, int j, int k) {
  const int* n = f->grid[c].n;
  return (((size_t)fr * (size_t)n[2] + (size_t)k) * (size_t)n[1] + (size_t)j) * (size_t)n[0] + (size_t)i;
}

// ---------------------------------------------------------------- a centred steady field

static const double k_x[4] = {-2.0, -0.5, 1.0, 3.5}, k_y[3] = {-1.0, 0.5, 2.0}, k_z[3] = {0.0, 4.0, 10.0};

// the linear field's component c at (x, y, z)
static double linear(int c, double x, double y, double z) {
  switch (c) {
    case 0: return 1.5 + 0.5 * x - 0.25 * y + 0.125 * z;
    case 1: return -2.0 + 0.75 * x + 0.5 * y - 0.0625 * z;
    default: return 0.25 - 0.125 * x + 0.375 * y + 0.25 * z;
  }
}

static void test_centred_steady(void** state) {
  (void)state;
  static char cdl[16384];
  cdl[0] = '\0';
  // u by standard_name under another name, v by name, w by its upper-case name; x known by
  // its axis attribute, y by its standard_name, z by its name
  add(cdl, sizeof cdl,
      "netcdf centred {\ndimensions:\n  easting = 4 ; northing = 3 ; z = 3 ;\nvariables:\n"
      "  double easting(easting) ; easting:axis = \"X\" ; easting:units = \"m\" ;\n"
      "  double northing(northing) ; northing:standard_name = \"projection_y_coordinate\" ;\n"
      "  double z(z) ; z:units = \"metres\" ;\n"
      "  double wind_east(z, northing, easting) ; wind_east:standard_name = \"eastward_wind\" ;\n"
      "  double v(z, northing, easting) ; v:units = \"m s-1\" ;\n"
      "  double W(z, northing, easting) ; W:units = \"m/s\" ;\ndata:\n  easting = ");
  add_list(cdl, sizeof cdl, k_x, 4);
  add(cdl, sizeof cdl, " ;\n  northing = ");
  add_list(cdl, sizeof cdl, k_y, 3);
  add(cdl, sizeof cdl, " ;\n  z = ");
  add_list(cdl, sizeof cdl, k_z, 3);
  static const char* const names[3] = {"wind_east", "v", "W"};
  for (int c = 0; c < 3; c++) {
    double v[36];
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 3; j++)
        for (int i = 0; i < 4; i++) v[(k * 3 + j) * 4 + i] = linear(c, k_x[i], k_y[j], k_z[k]);
    add(cdl, sizeof cdl, " ;\n  %s = ", names[c]);
    add_list(cdl, sizeof cdl, v, 36);
  }
  add(cdl, sizeof cdl, " ;\n}\n");
  char p[512];
  make_nc("centred", "nc3", cdl, p, sizeof p);
  qw_field* f = read_ok(p);
  assert_int_equal(f->n_frames, 1);
  assert_true(f->time[0] == 0.0);
  for (int c = 0; c < 3; c++) {
    const qw_field_grid* g = &f->grid[c];
    assert_int_equal(g->n[0], 4);
    assert_int_equal(g->n[1], 3);
    assert_int_equal(g->n[2], 3);
    for (int i = 0; i < 4; i++) assert_true(g->axis[0][i] == k_x[i]);
    for (int j = 0; j < 3; j++) assert_true(g->axis[1][j] == k_y[j]);
    for (int k = 0; k < 3; k++) assert_true(g->axis[2][k] == k_z[k]);
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 3; j++)
        for (int i = 0; i < 4; i++)
          assert_true(f->value[c][at(f, c, 0, i, j, k)] == linear(c, k_x[i], k_y[j], k_z[k]));
    static const double pts[4][3] = {
        {0.3, 1.1, 7.7}, {-1.9, -0.9, 0.1}, {3.4, 1.9, 9.9}, {-0.5, 0.5, 4.0}};
    for (int q = 0; q < 4; q++) {
      int out = 0;
      double got = qw_field_value(f, c, pts[q], 123.0, &out);
      assert_near(got, linear(c, pts[q][0], pts[q][1], pts[q][2]), 1e-12);
      assert_int_equal(out, 0);
    }
  }
  qwio_field_free(f);
}

// ---------------------------------------------------------------- a staggered field, 2 frames

// u on its own grid (xu, y, zu_3d) at frame f, point (i, j, k): not linear, so that the
// interpolation is seen
static double u_stag(int f, int i, int j, int k) { return 100.0 * f + i * i + 3.0 * j + k * k * k; }

static void test_staggered_frames(void** state) {
  (void)state;
  static char cdl[16384];
  cdl[0] = '\0';
  // PALM's layout: u(time, zu_3d, y, xu), v(time, zu_3d, yv, x), w(time, zw_3d, y, x)
  add(cdl, sizeof cdl,
      "netcdf staggered {\ndimensions:\n  time = UNLIMITED ; zu_3d = 3 ; zw_3d = 3 ; y = 2 ; yv = 2 ;"
      " x = 3 ; xu = 3 ;\nvariables:\n"
      "  double time(time) ; time:units = \"seconds\" ;\n"
      "  double zu_3d(zu_3d) ; zu_3d:units = \"meters\" ;\n"
      "  double zw_3d(zw_3d) ; zw_3d:units = \"meters\" ;\n"
      "  double y(y) ; y:units = \"meters\" ;\n  double yv(yv) ; yv:units = \"meters\" ;\n"
      "  double x(x) ; x:units = \"meters\" ;\n  double xu(xu) ; xu:units = \"meters\" ;\n"
      "  float u(time, zu_3d, y, xu) ; u:units = \"m/s\" ;\n"
      "  float v(time, zu_3d, yv, x) ; v:units = \"m/s\" ;\n"
      "  float w(time, zw_3d, y, x) ; w:units = \"m/s\" ;\n"
      "data:\n  time = 0, 10 ;\n  zu_3d = 0, 1, 3 ;\n  zw_3d = 0, 2, 4 ;\n  y = 1, 3 ;\n  yv = 0, 2 ;\n"
      "  x = 1, 3, 5 ;\n  xu = 0, 2, 4 ;\n  u = ");
  double u[36], vw[36];
  for (int f = 0; f < 2; f++)
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 2; j++)
        for (int i = 0; i < 3; i++) {
          u[((f * 3 + k) * 2 + j) * 3 + i] = u_stag(f, i, j, k);
          vw[((f * 3 + k) * 2 + j) * 3 + i] = 0.5 * (((f * 3 + k) * 2 + j) * 3 + i);
        }
  add_list(cdl, sizeof cdl, u, 36);
  add(cdl, sizeof cdl, " ;\n  v = ");
  add_list(cdl, sizeof cdl, vw, 36);
  add(cdl, sizeof cdl, " ;\n  w = ");
  add_list(cdl, sizeof cdl, vw, 36);
  add(cdl, sizeof cdl, " ;\n}\n");
  char p[512];
  make_nc("staggered", "nc4", cdl, p, sizeof p);
  qw_field* f = read_ok(p);
  assert_int_equal(f->n_frames, 2);
  assert_true(f->time[0] == 0.0 && f->time[1] == 10.0);
  // each component on its own grid
  static const double xs[3] = {1, 3, 5}, xu[3] = {0, 2, 4}, ys[2] = {1, 3}, yv[2] = {0, 2},
                      zu[3] = {0, 1, 3}, zw[3] = {0, 2, 4};
  const double* want[3][3] = {{xu, ys, zu}, {xs, yv, zu}, {xs, ys, zw}};
  static const int nw[3] = {3, 2, 3};
  for (int c = 0; c < 3; c++)
    for (int a = 0; a < 3; a++) {
      assert_int_equal(f->grid[c].n[a], nw[a]);
      for (int i = 0; i < nw[a]; i++) assert_true(f->grid[c].axis[a][i] == want[c][a][i]);
    }
  for (int fr = 0; fr < 2; fr++)
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 2; j++)
        for (int i = 0; i < 3; i++) {
          assert_true(f->value[0][at(f, 0, fr, i, j, k)] == u_stag(fr, i, j, k));
          assert_true(f->value[2][at(f, 2, fr, i, j, k)] == 0.5 * (((fr * 3 + k) * 2 + j) * 3 + i));
        }
  // u at x = 2.5, y = 2, z = 2, t = 4 by hand: on u's grid the cell xu 2..4 (weight 0.25 of
  // the upper point), y 1..3 (0.5), zu_3d 1..3 (0.5), frames 0..1 (0.4)
  const double wx = 0.25, wy = 0.5, wz = 0.5, wt = 0.4;
  double hand = 0.0;
  for (int df = 0; df < 2; df++)
    for (int dk = 0; dk < 2; dk++)
      for (int dj = 0; dj < 2; dj++)
        for (int di = 0; di < 2; di++)
          hand += (df ? wt : 1 - wt) * (dk ? wz : 1 - wz) * (dj ? wy : 1 - wy) * (di ? wx : 1 - wx) *
                  u_stag(df, 1 + di, 0 + dj, 1 + dk);
  const double pt[3] = {2.5, 2.0, 2.0};
  assert_near(qw_field_value(f, 0, pt, 4.0, NULL), hand, 1e-12);
  // v at a node of its own grid (x 3, yv 2, zu_3d 1) at frame 1 is the value there
  const double node[3] = {3.0, 2.0, 1.0};
  assert_true(qw_field_value(f, 1, node, 10.0, NULL) == f->value[1][at(f, 1, 1, 1, 1, 1)]);
  qwio_field_free(f);
}

// ---------------------------------------------------------------- conversions

// the raw value of each component at the file's frame f, point (ix, jy, kd)
static double raw_conv(int c, int f, int kd, int jy, int ix) {
  return 1000.0 * f + 100.0 * kd + 10.0 * jy + ix + (c == 1 ? 0.5 : c == 2 ? -0.25 : 0.0);
}

static void test_conversions(void** state) {
  (void)state;
  // z positive down (a depth), y decreasing, x in km, time in "seconds since", u packed
  // (short, scale_factor, add_offset), v in cm/s, w (by name) along the depth
  static char cdl[16384];
  cdl[0] = '\0';
  add(cdl, sizeof cdl,
      "netcdf conv {\ndimensions:\n  time = 2 ; depth = 2 ; y = 3 ; x = 2 ;\nvariables:\n"
      "  double time(time) ; time:units = \"seconds since 2020-01-01 00:00:00\" ;\n"
      "  double depth(depth) ; depth:standard_name = \"depth\" ; depth:positive = \"down\" ;"
      " depth:units = \"m\" ;\n"
      "  double y(y) ; y:units = \"m\" ;\n  double x(x) ; x:units = \"km\" ;\n"
      "  short u(time, depth, y, x) ; u:scale_factor = 0.01 ; u:add_offset = 1.0 ; u:units = \"m/s\" ;\n"
      "  float v(time, depth, y, x) ; v:units = \"cm/s\" ;\n"
      "  float w(time, depth, y, x) ; w:units = \"m/s\" ;\n"
      "data:\n  time = 100, 160 ;\n  depth = 0, 10 ;\n  y = 20, 10, 0 ;\n  x = 0, 0.5 ;\n");
  for (int c = 0; c < 3; c++) {
    double v[24];
    for (int f = 0; f < 2; f++)
      for (int kd = 0; kd < 2; kd++)
        for (int jy = 0; jy < 3; jy++)
          for (int ix = 0; ix < 2; ix++) v[((f * 2 + kd) * 3 + jy) * 2 + ix] = raw_conv(c, f, kd, jy, ix);
    add(cdl, sizeof cdl, "  %s = ", c == 0 ? "u" : c == 1 ? "v" : "w");
    add_list(cdl, sizeof cdl, v, 24);
    add(cdl, sizeof cdl, " ;\n");
  }
  add(cdl, sizeof cdl, "}\n");
  char p[512];
  make_nc("conv", "nc3", cdl, p, sizeof p);
  qw_field* f = read_ok(p);
  assert_int_equal(f->n_frames, 2);
  assert_true(f->time[0] == 100.0 && f->time[1] == 160.0);  // relative as written
  for (int c = 0; c < 3; c++) {
    const qw_field_grid* g = &f->grid[c];
    assert_true(g->axis[0][0] == 0.0 && g->axis[0][1] == 500.0);
    assert_true(g->axis[1][0] == 0.0 && g->axis[1][1] == 10.0 && g->axis[1][2] == 20.0);
    assert_true(g->axis[2][0] == -10.0 && g->axis[2][1] == 0.0);
    for (int fr = 0; fr < 2; fr++)
      for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
          for (int i = 0; i < 2; i++) {
            const double r = raw_conv(c, fr, 1 - k, 2 - j, i);  // the file's point
            const double want = c == 0 ? r * 0.01 + 1.0 : c == 1 ? r * 0.01 : -r;
            assert_near(f->value[c][at(f, c, fr, i, j, k)], want, 1e-12);
          }
  }
  qwio_field_free(f);

  // w by its standard_name upward_air_velocity points up whatever z's direction: not
  // negated; x stored decreasing
  cdl[0] = '\0';
  add(cdl, sizeof cdl,
      "netcdf up {\ndimensions:\n  z = 2 ; y = 1 ; x = 2 ;\nvariables:\n"
      "  double z(z) ; z:axis = \"Z\" ; z:positive = \"down\" ;\n  double y(y) ;\n  double x(x) ;\n"
      "  double u(z, y, x) ;\n  double v(z, y, x) ;\n"
      "  double vertical(z, y, x) ; vertical:standard_name = \"upward_air_velocity\" ;\n"
      "data:\n  z = 5, 15 ;\n  y = 0 ;\n  x = 3, 1 ;\n  u = 1, 2, 3, 4 ;\n  v = 0, 0, 0, 0 ;\n"
      "  vertical = 0.5, 0.625, 0.75, 0.875 ;\n}\n");
  make_nc("up", "nc4", cdl, p, sizeof p);
  f = read_ok(p);
  assert_true(f->grid[2].axis[2][0] == -15.0 && f->grid[2].axis[2][1] == -5.0);
  assert_true(f->grid[0].axis[0][0] == 1.0 && f->grid[0].axis[0][1] == 3.0);
  // field (i, k) is the file's (1 - i, 1 - k)
  static const double u_up[4] = {4, 3, 2, 1}, w_up[4] = {0.875, 0.75, 0.625, 0.5};
  for (int q = 0; q < 4; q++) {
    assert_true(f->value[0][q] == u_up[q]);
    assert_true(f->value[2][q] == w_up[q]);  // reversed, signs kept
  }
  qwio_field_free(f);
}

// every unit the readers convert, one file each
static void test_units(void** state) {
  (void)state;
  static const struct {
    const char* u;
    double f;
  } speed[] = {{"m/s", 1.0},        {"m s-1", 1.0},     {"m s**-1", 1.0},        {"m s^-1", 1.0},
               {"m.s-1", 1.0},      {"meters/second", 1.0}, {"cm/s", 0.01},      {"cm s-1", 0.01},
               {"km/h", 1.0 / 3.6}, {"km h-1", 1.0 / 3.6}, {"knots", 1852.0 / 3600.0},
               {"kt", 1852.0 / 3600.0}};
  static const struct {
    const char* u;
    double f;
  } time[] = {{"s", 1.0},        {"second", 1.0},  {"seconds since 1970-01-01", 1.0}, {"sec", 1.0},
              {"min", 60.0},     {"minutes", 60.0}, {"minutes since 2000-1-1 0:0:0", 60.0},
              {"h", 3600.0},     {"hour", 3600.0}, {"hours since 2020-06-01T00:00Z", 3600.0},
              {"days", 86400.0}, {"minute", 60.0}};
  static const struct {
    const char* u;
    double f;
  } length[] = {{"m", 1.0}, {"meter", 1.0}, {"meters", 1.0}, {"metre", 1.0}, {"metres", 1.0}, {"km", 1000.0}};
  for (size_t i = 0; i < sizeof speed / sizeof speed[0]; i++) {
    char cdl[2048], name[32], p[512];
    const size_t l = i % (sizeof length / sizeof length[0]);
    snprintf(cdl, sizeof cdl,
             "netcdf units {\ndimensions:\n  time = 2 ; z = 1 ; y = 1 ; x = 1 ;\nvariables:\n"
             "  double time(time) ; time:units = \"%s\" ;\n  double z(z) ; z:units = \"%s\" ;\n"
             "  double y(y) ;\n  double x(x) ;\n"
             "  double u(time, z, y, x) ; u:units = \"%s\" ;\n"
             "  double v(time, z, y, x) ;\n  double w(time, z, y, x) ;\n"
             "data:\n  time = 1, 2 ;\n  z = 2.5 ;\n  y = 0 ;\n  x = 0 ;\n  u = 10, -36 ;\n"
             "  v = 0, 0 ;\n  w = 0, 0 ;\n}\n",
             time[i].u, length[l].u, speed[i].u);
    snprintf(name, sizeof name, "units_%zu", i);
    make_nc(name, "nc3", cdl, p, sizeof p);
    qw_field* f = read_ok(p);
    assert_near(f->value[0][0], 10.0 * speed[i].f, 1e-12);
    assert_near(f->value[0][1], -36.0 * speed[i].f, 1e-12);
    assert_true(f->time[0] == time[i].f && f->time[1] == 2.0 * time[i].f);
    assert_true(f->grid[0].axis[2][0] == 2.5 * length[l].f);
    qwio_field_free(f);
  }
}

// ---------------------------------------------------------------- errors

// the parts of a small good file (time 2, z 2, y 1, x 3) an error case changes
typedef struct cdl_case {
  const char* dims;     // more dimensions
  const char* vars;     // more variables
  const char* u_decl;   // NULL: float u(time, z, y, x)
  const char* v_decl;
  const char* w_decl;   // "": no w
  const char* x_data;   // NULL: 0, 1, 2
  const char* u_data;   // NULL: 1, ..., 12
  const char* v_data;
  const char* w_data;   // "": none
  const char* data;     // more data
  const char* time_units;  // NULL: s
  const char* time_data;   // NULL: 0, 10
} cdl_case;

// the CDL text of case k, named name, into cdl
static void case_cdl(const char* name, const cdl_case* k, char* cdl, size_t sz) {
  static const char* const twelve = "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12";
  const int no_w = k->w_data && !*k->w_data;
  int w = snprintf(cdl, sz,
           "netcdf %s {\ndimensions:\n  time = 2 ; z = 2 ; y = 1 ; x = 3 ; %s\nvariables:\n"
           "  double time(time) ; time:units = \"%s\" ;\n  double z(z) ;\n  double y(y) ;\n"
           "  double x(x) ;\n  %s\n  %s\n  %s\n  %s\n"
           "data:\n  time = %s ;\n  z = 0, 5 ;\n  y = 0 ;\n  x = %s ;\n"
           "  u = %s ;\n  v = %s ;\n  %s%s%s\n  %s\n}\n",
           name, k->dims ? k->dims : "", k->time_units ? k->time_units : "s",
           k->u_decl ? k->u_decl : "float u(time, z, y, x) ;",
           k->v_decl ? k->v_decl : "float v(time, z, y, x) ;",
           k->w_decl ? k->w_decl : "float w(time, z, y, x) ;", k->vars ? k->vars : "",
           k->time_data ? k->time_data : "0, 10", k->x_data ? k->x_data : "0, 1, 2", k->u_data ? k->u_data : twelve,
           k->v_data ? k->v_data : twelve, no_w ? "" : "w = ", no_w ? "" : k->w_data ? k->w_data : twelve,
           no_w ? "" : " ;", k->data ? k->data : "");
  assert_true(w > 0 && (size_t)w < sz);
}

// ncgen's file of case k (of kind: nc3, nc6, nc5, nc4) as NAME.nc; its path in p
static void case_nc(const char* name, const cdl_case* k, const char* kind, char* p, size_t sz) {
  char cdl[4096];
  case_cdl(name, k, cdl, sizeof cdl);
  make_nc(name, kind, cdl, p, sz);
}

static void test_errors_files(void** state) {
  (void)state;
  char p[512], q[512];
  // missing, a folder
  path_of(p, sizeof p, "nope.nc");
  expect_err(p, ": cannot open: No such file or directory");
  expect_err_with(qwio_field_read_netcdf, p, ": cannot open: No such file or directory", (const char*)NULL);
  expect_err_with(qwio_field_read_series, p, ": cannot open: No such file or directory", (const char*)NULL);
  expect_err(g_dir, ": is a directory");
  expect_err_with(qwio_field_read_netcdf, g_dir, ": is a directory", (const char*)NULL);
  // random bytes, under a NetCDF name and under another
  unsigned char junk[300];
  uint32_t s = 12345u;
  for (size_t i = 0; i < sizeof junk; i++) junk[i] = (unsigned char)((s = s * 1103515245u + 12345u) >> 24);
  junk[0] = 'Q';
  write_bytes("random.nc", junk, sizeof junk);
  path_of(p, sizeof p, "random.nc");
  expect_err(p, ": not a NetCDF file (");
  write_bytes("random.bin", junk, sizeof junk);
  path_of(p, sizeof p, "random.bin");
  expect_err(p, ": neither a NetCDF file nor a CSV series (t,u,v,w)");
  expect_err_with(qwio_field_read_netcdf, p, ": not a NetCDF file (", (const char*)NULL);
  // truncated: a classic file cut in half, cut by its last 4 bytes; a netCDF-4 one cut in half
  const cdl_case good = {0};
  static const char* const kinds[4] = {"nc3", "nc6", "nc5", "nc4"};
  for (int kd = 0; kd < 4; kd++) {
    char name[32];
    snprintf(name, sizeof name, "whole_%s", kinds[kd]);
    case_nc(name, &good, kinds[kd], q, sizeof q);
    qwio_field_free(read_ok(q));
    char* bytes;
    size_t len;
    char err[512];
    assert_int_equal(qwio_read_text(q, &bytes, &len, err, sizeof err), 0);
    for (int cut = 0; cut < (kd == 3 ? 1 : 2); cut++) {
      snprintf(name, sizeof name, "cut%d_%s.nc", cut, kinds[kd]);
      write_bytes(name, bytes, cut ? len - 4 : len / 2);
      path_of(p, sizeof p, name);
      expect_err(p, ": not a NetCDF file (", kd < 3 ? "truncated" : "");
    }
    free(bytes);
  }
}

static void test_errors_content(void** state) {
  (void)state;
  char p[512];
  cdl_case k;
#define CASE(name, ...)                 \
  do {                                  \
    memset(&k, 0, sizeof k);            \
    __VA_ARGS__;                        \
    case_nc(name, &k, "nc3", p, sizeof p); \
  } while (0)
  CASE("no_w", k.w_decl = "", k.w_data = "");
  expect_err(p, ": no w variable (looked for the standard_name upward_air_velocity, then the names w and W)");
  CASE("order", k.u_decl = "float u(time, x, y, z) ;");
  expect_err(p, ": u(time, x, y, z): dimensions read as (time, x, y, z), not (time, z, y, x) or (z, y, x)");
  CASE("two_dims", k.u_decl = "float u(y, x) ;", k.u_data = "1, 2, 3");
  expect_err(p, ": u: 2 dimensions (y, x); a velocity has (time, z, y, x) or (z, y, x)");
  CASE("no_coord", k.dims = "q = 3 ;", k.u_decl = "float u(time, z, y, q) ;");
  expect_err(p, ": u: its dimension 'q' has no coordinate variable");
  CASE("unknown_dim", k.dims = "level = 2 ;", k.vars = "double level(level) ;",
       k.v_decl = "float v(time, level, y, x) ;", k.data = "level = 1, 2 ;");
  expect_err(p, ": v(time, level, y, x): dimensions read as (time, ?, y, x)", "axis attribute");
  CASE("monotonic", k.x_data = "0, 2, 1");
  expect_err(p, ": x: not strictly monotonic at index 2 (1 after 2)");
  CASE("repeated", k.x_data = "0, 1, 1");
  expect_err(p, ": x: not strictly monotonic at index 2 (1 after 1)");
  CASE("fill", k.u_decl = "float u(time, z, y, x) ; u:_FillValue = -9999.f ;",
       k.u_data = "1, 2, 3, 4, 5, 6, 7, 8, -9999, 10, 11, 12");
  expect_err(p, ": u: _FillValue (-9999) at frame 1, point (i, j, k) = (2, 0, 0) (along x, y, z as stored)");
  CASE("default_fill", k.v_data = "1, 2, 3, 4, _, 6, 7, 8, 9, 10, 11, 12");
  expect_err(p, ": v: the default fill value (9.96921e+36) at frame 0, point (i, j, k) = (1, 0, 1)");
  CASE("missing", k.w_decl = "float w(time, z, y, x) ; w:missing_value = -1.f, -2.f ;",
       k.w_data = "1, 2, 3, 4, 5, 6, 7, -2, 9, 10, 11, 12");
  expect_err(p, ": w: missing_value (-2) at frame 1, point (i, j, k) = (1, 0, 0)");
  CASE("nan", k.v_data = "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, NaNf, 12");
  expect_err(p, ": v: not finite (", ") at frame 1, point (i, j, k) = (1, 0, 1)");
  CASE("units", k.u_decl = "float u(time, z, y, x) ; u:units = \"furlongs/fortnight\" ;");
  expect_err(p, ": u: units 'furlongs/fortnight' cannot be converted to m/s");
  CASE("units_ms", k.w_decl = "float w(time, z, y, x) ; w:units = \"ms-1\" ;");
  expect_err(p, ": w: units 'ms-1' cannot be converted to m/s");
  CASE("coord_units", k.vars = "x:units = \"degrees_east\" ;");
  expect_err(p, ": x: units 'degrees_east' cannot be converted to m (the x coordinate of u)");
  CASE("time_units", k.time_units = "fortnights");
  expect_err(p, ": time: units 'fortnights' cannot be converted to s (the time coordinate of u)");
  CASE("times", k.dims = "time2 = 2 ;", k.vars = "double time2(time2) ; time2:axis = \"T\" ;",
       k.w_decl = "float w(time2, z, y, x) ;", k.data = "time2 = 0, 20 ;");
  expect_err(p, ": w: frame 1 is at 20 s, u's at 10 s: all components must have the same times");
  CASE("frames", k.dims = "time3 = 3 ;", k.vars = "double time3(time3) ; time3:units = \"s since 2000-01-01\" ;",
       k.v_decl = "float v(time3, z, y, x) ;", k.v_data = "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18",
       k.data = "time3 = 0, 10, 20 ;");
  expect_err(p, ": v: 3 frames, u has 2: all components must have the same times");
  CASE("steady_w", k.w_decl = "float w(z, y, x) ;", k.w_data = "1, 2, 3, 4, 5, 6");
  expect_err(p, ": w: 1 frame, u has 2: all components must have the same times");
  CASE("ambiguous", k.vars = "u:standard_name = \"eastward_wind\" ; float u2(time, z, y, x) ;"
                             " u2:standard_name = \"x_wind\" ;",
       k.data = "u2 = 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12 ;");
  expect_err(p, ": u: both 'u' and 'u2' have the standard_name of u; keep one");
  // the core's check, after the conversion: a coordinate beyond a double's range in metres
  CASE("overflow", k.vars = "x:units = \"km\" ;", k.x_data = "0, 1, 1e306");
  expect_err(p, ": u: x coordinate 2 (inf m) is not finite");
#undef CASE
  // 60000 x 40000 points: above the 2^31 values a field may hold (netCDF-4 writes no chunk
  // of it, the file stays small)
  make_nc("huge", "nc4",
          "netcdf huge {\ndimensions:\n  z = 1 ; y = 40000 ; x = 60000 ;\nvariables:\n"
          "  float z(z) ;\n  float y(y) ;\n  float x(x) ;\n"
          "  float u(z, y, x) ; u:_ChunkSizes = 1, 100, 100 ;\n"
          "  float v(z, y, x) ; v:_ChunkSizes = 1, 100, 100 ;\n"
          "  float w(z, y, x) ; w:_ChunkSizes = 1, 100, 100 ;\n}\n",
          p, sizeof p);
  expect_err(p, ": u: too large: more than 2147483648 values");
}

// ---------------------------------------------------------------- CSV series

static void test_series(void** state) {
  (void)state;
  char p[512];
  write_file("series.csv", "t_s,u_mps,v_mps,w_mps\n0,1.5,-2,0.25\n0.5,2.5,-1,0\n\n2,4.5,3,-0.5\n");
  path_of(p, sizeof p, "series.csv");
  qw_field* f = read_ok(p);
  assert_int_equal(f->n_frames, 3);
  static const double t[3] = {0, 0.5, 2}, u[3][3] = {{1.5, 2.5, 4.5}, {-2, -1, 3}, {0.25, 0, -0.5}};
  for (int c = 0; c < 3; c++) {
    for (int a = 0; a < 3; a++) {
      assert_int_equal(f->grid[c].n[a], 1);
      assert_true(f->grid[c].axis[a][0] == 0.0);
    }
    for (int i = 0; i < 3; i++) assert_true(f->value[c][i] == u[c][i]);
  }
  for (int i = 0; i < 3; i++) assert_true(f->time[i] == t[i]);
  const double anywhere[3] = {100, -50, 20};
  assert_near(qw_field_value(f, 0, anywhere, 1.25, NULL), 3.5, 1e-12);
  qwio_field_free(f);
  // bare names, CRLF, blanks around the numbers, read as a series by its name only
  write_file("bare.csv", "t,u,v,w\r\n1, 2 ,3,4\r\n2,3,4,5\r\n");
  path_of(p, sizeof p, "bare.csv");
  f = read_ok(p);
  assert_int_equal(f->n_frames, 2);
  assert_true(f->value[0][0] == 2.0 && f->value[2][1] == 5.0 && f->time[1] == 2.0);
  qwio_field_free(f);

  write_file("header.csv", "time,u,v,w\n0,1,2,3\n");
  path_of(p, sizeof p, "header.csv");
  expect_err(p, ":1: the header is 'time,u,v,w', not t,u,v,w (or t_s,u_mps,v_mps,w_mps)");
  write_file("order.csv", "# a comment\nt,u,v,w\n");
  path_of(p, sizeof p, "order.csv");
  expect_err(p, ":1: the header is '# a comment', not t,u,v,w");
  write_file("t.csv", "t,u,v,w\n0,1,2,3\n2,1,2,3\n1,1,2,3\n");
  path_of(p, sizeof p, "t.csv");
  expect_err(p, ":4: t = 1 s is not after t = 2 s of line 3: t must increase");
  write_file("t_same.csv", "t,u,v,w\n0,1,2,3\n0,1,2,3\n");
  path_of(p, sizeof p, "t_same.csv");
  expect_err(p, ":3: t = 0 s is not after t = 0 s of line 2");
  write_file("nan.csv", "t,u,v,w\n0,1,2,3\n1,1,abc,3\n");
  path_of(p, sizeof p, "nan.csv");
  expect_err(p, ":3: v is not a number: 'abc'");
  write_file("inf.csv", "t,u,v,w\n0,1,2,inf\n");
  path_of(p, sizeof p, "inf.csv");
  expect_err(p, ":2: w is not finite: 'inf'");
  write_file("empty_field.csv", "t,u,v,w\n0,,2,3\n");
  path_of(p, sizeof p, "empty_field.csv");
  expect_err(p, ":2: u is empty");
  write_file("short.csv", "t,u,v,w\n0,1,2\n");
  path_of(p, sizeof p, "short.csv");
  expect_err(p, ":2: 3 fields where a row has 4 (t,u,v,w)");
  write_file("none.csv", "t,u,v,w\n");
  path_of(p, sizeof p, "none.csv");
  expect_err(p, ": no rows after the header");
  write_file("empty.csv", "");
  path_of(p, sizeof p, "empty.csv");
  expect_err(p, ": empty: no header line (t,u,v,w)");
  write_file("series.txt", "t,u,v,w\n0,1,2,3\n");
  path_of(p, sizeof p, "series.txt");
  expect_err(p, ": neither a NetCDF file nor a CSV series (t,u,v,w)");
  char err[256];
  f = qwio_field_read_series(p, err, sizeof err);  // the series reader itself takes any name
  assert_non_null(f);
  qwio_field_free(f);
  qwio_field_free(NULL);
}

// a NetCDF file is known by its content, whatever its name
static void test_dispatch(void** state) {
  (void)state;
  char p[512], q[512], cmd[1200];
  const cdl_case good = {0};
  case_nc("dispatch", &good, "nc4", p, sizeof p);
  path_of(q, sizeof q, "dispatch.dat");
  snprintf(cmd, sizeof cmd, "cp '%s' '%s'", p, q);
  assert_int_equal(system(cmd), 0);
  qw_field* f = read_ok(q);
  assert_int_equal(f->n_frames, 2);
  for (int i = 0; i < 6; i++) assert_true(f->value[1][i] == (double)(i + 1));
  qwio_field_free(f);
  // times stored decreasing: the frames reversed
  const cdl_case back = {.time_data = "10, 0", .time_units = "minutes"};
  char r[512];
  case_nc("backwards", &back, "nc3", r, sizeof r);
  qw_field* g = read_ok(r);
  assert_true(g->time[0] == 0.0 && g->time[1] == 600.0);
  for (int i = 0; i < 6; i++) {
    assert_true(g->value[1][i] == (double)(i + 7));
    assert_true(g->value[1][i + 6] == (double)(i + 1));
  }
  qwio_field_free(g);
  path_of(q, sizeof q, "dispatch.csv");  // a NetCDF file under a CSV name
  snprintf(cmd, sizeof cmd, "cp '%s' '%s'", p, q);
  assert_int_equal(system(cmd), 0);
  f = read_ok(q);
  qwio_field_free(f);
}

// ---------------------------------------------------------------- written by python3-netcdf4

static const char* const k_py =
    "import json, sys\n"
    "import numpy as np\n"
    "import netCDF4\n"
    "path = sys.argv[1]\n"
    "nt, nz, ny, nx = 2, 2, 3, 4\n"
    "with netCDF4.Dataset(path, 'w', format='NETCDF4') as d:\n"
    "    d.createDimension('time', None)\n"
    "    for n, s in (('z', nz), ('y', ny), ('x', nx)):\n"
    "        d.createDimension(n, s)\n"
    "    t = d.createVariable('time', 'f8', ('time',)); t.units = 'minutes since 2021-06-01'; t.axis = 'T'\n"
    "    z = d.createVariable('z', 'f4', ('z',)); z.setncattr_string('units', 'm'); z.axis = 'Z'\n"
    "    z.positive = 'up'\n"
    "    y = d.createVariable('y', 'f8', ('y',)); y.units = 'km'; y.axis = 'Y'\n"
    "    x = d.createVariable('x', 'i4', ('x',)); x.units = 'm'; x.axis = 'X'\n"
    "    dims = ('time', 'z', 'y', 'x')\n"
    "    u = d.createVariable('ua', 'i2', dims, fill_value=-32000)\n"
    "    u.standard_name = 'eastward_wind'; u.units = 'm s-1'; u.scale_factor = 0.01; u.add_offset = 5.0\n"
    "    v = d.createVariable('va', 'f4', dims); v.standard_name = 'northward_wind'\n"
    "    v.setncattr_string('units', 'cm/s')\n"
    "    w = d.createVariable('wa', 'f8', dims); w.standard_name = 'upward_air_velocity'; w.units = 'm/s'\n"
    "    t[:] = [0.0, 1.5]; z[:] = [2.0, 6.0]; y[:] = [0.3, 0.2, 0.1]; x[:] = [-10, 0, 10, 20]\n"
    "    f, k, j, i = np.meshgrid(range(nt), range(nz), range(ny), range(nx), indexing='ij')\n"
    "    u[:] = 5.0 + 0.37 * f - 1.1 * k + 0.23 * j + 0.051 * i\n"
    "    v[:] = 100 * np.sin(f + k + 0.5 * j + 0.25 * i)\n"
    "    w[:] = np.cos(f * k + j - 0.1 * i)\n"
    "with netCDF4.Dataset(path) as d:\n"
    "    out = {n: np.asarray(d[n][:], dtype='f8').tolist() for n in ('time', 'z', 'y', 'x', 'ua', 'va', 'wa')}\n"
    "json.dump(out, sys.stdout)\n";

static double py_at(const json_t* a, int f, int k, int j, int i) {
  return json_number_value(json_array_get(json_array_get(json_array_get(json_array_get(a, (size_t)f), (size_t)k), (size_t)j), (size_t)i));
}

static void test_python_netcdf4(void** state) {
  (void)state;
  char cmd[1200], nc[512], js[512], py[512];
  if (!g_python) skip();
  snprintf(cmd, sizeof cmd, "'%s' -c 'import netCDF4' 2>/dev/null", g_python);
  if (system(cmd) != 0) {
    print_message("python3-netcdf4 missing (scripts/install-deps.sh): the cross-read is skipped\n");
    skip();
  }
  write_file("cross.py", k_py);
  path_of(py, sizeof py, "cross.py");
  path_of(nc, sizeof nc, "cross.nc");
  path_of(js, sizeof js, "cross.json");
  snprintf(cmd, sizeof cmd, "'%s' '%s' '%s' > '%s'", g_python, py, nc, js);
  assert_int_equal(system(cmd), 0);
  char err[512];
  json_t* d = qwio_json_load(js, err, sizeof err);
  if (!d) fail_msg("%s", err);
  qw_field* f = read_ok(nc);
  const json_t *jt = json_object_get(d, "time"), *jz = json_object_get(d, "z"), *jy = json_object_get(d, "y"),
               *jx = json_object_get(d, "x");
  assert_int_equal(f->n_frames, 2);
  for (int i = 0; i < 2; i++)
    assert_true(f->time[i] == json_number_value(json_array_get(jt, (size_t)i)) * 60.0);
  static const char* const names[3] = {"ua", "va", "wa"};
  static const double factor[3] = {1.0, 0.01, 1.0};
  for (int c = 0; c < 3; c++) {
    const qw_field_grid* g = &f->grid[c];
    for (int i = 0; i < 4; i++) assert_true(g->axis[0][i] == json_number_value(json_array_get(jx, (size_t)i)));
    for (int j = 0; j < 3; j++)  // y stored decreasing, in km
      assert_true(g->axis[1][j] == json_number_value(json_array_get(jy, (size_t)(2 - j))) * 1000.0);
    for (int k = 0; k < 2; k++) assert_true(g->axis[2][k] == json_number_value(json_array_get(jz, (size_t)k)));
    const json_t* a = json_object_get(d, names[c]);
    for (int fr = 0; fr < 2; fr++)
      for (int k = 0; k < 2; k++)
        for (int j = 0; j < 3; j++)
          for (int i = 0; i < 4; i++) {
            const double want = py_at(a, fr, k, 2 - j, i) * factor[c];
            assert_near(f->value[c][at(f, c, fr, i, j, k)], want, 1e-12 * fmax(1.0, fabs(want)));
          }
  }
  qwio_field_free(f);
  json_decref(d);
}

int main(int argc, char** argv) {
  if (argc > 1) g_dir = argv[1];
  if (argc > 2) g_ncgen = argv[2];
  if (argc > 3 && *argv[3]) g_python = argv[3];
  if (mkdir(g_dir, 0777) != 0 && errno != EEXIST) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_centred_steady), cmocka_unit_test(test_staggered_frames),
      cmocka_unit_test(test_conversions),    cmocka_unit_test(test_units),
      cmocka_unit_test(test_errors_files),   cmocka_unit_test(test_errors_content),
      cmocka_unit_test(test_series),         cmocka_unit_test(test_dispatch),
      cmocka_unit_test(test_python_netcdf4),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
