// The gridded wind field (docs/wind.md, "Wind fields"): the check of a field handed to the
// core and its interpolation, trilinear in space and linear in time, at one point.
#include <math.h>
#include <stdio.h>

#include "quadwind/field.h"

static const char* const k_comp[3] = {"u", "v", "w"};
static const char* const k_axis[3] = {"x", "y", "z"};

// 0 if the n values of a are finite and strictly increasing, else the first bad index + 1
static int increasing(const double* a, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(a[i]) || (i > 0 && !(a[i] > a[i - 1]))) return i + 1;
  return 0;
}

int qw_field_check(const qw_field* f, char* err, size_t err_sz) {
  int bad;
  if (!f) return snprintf(err, err_sz, "no field"), -1;
  if (f->n_frames < 1 || !f->time)
    return snprintf(err, err_sz, "the field has no frames"), -1;
  if ((bad = increasing(f->time, f->n_frames)))
    return snprintf(err, err_sz, "frame %d's time (%g s) is not finite or not after the one before",
                    bad - 1, f->time[bad - 1]), -1;
  for (int c = 0; c < 3; c++) {
    const qw_field_grid* g = &f->grid[c];
    size_t n = (size_t)f->n_frames;
    for (int a = 0; a < 3; a++) {
      if (g->n[a] < 1 || !g->axis[a])
        return snprintf(err, err_sz, "%s: no points along %s", k_comp[c], k_axis[a]), -1;
      if ((bad = increasing(g->axis[a], g->n[a])))
        return snprintf(err, err_sz, "%s: %s coordinate %d (%g m) is not finite or not above the one before",
                        k_comp[c], k_axis[a], bad - 1, g->axis[a][bad - 1]), -1;
      n *= (size_t)g->n[a];
    }
    if (!f->value[c]) return snprintf(err, err_sz, "%s: no values", k_comp[c]), -1;
    for (size_t i = 0; i < n; i++)
      if (!isfinite(f->value[c][i])) {
        const size_t nx = (size_t)g->n[0], ny = (size_t)g->n[1], nz = (size_t)g->n[2];
        snprintf(err, err_sz, "%s is not finite at frame %zu, point (%zu, %zu, %zu)", k_comp[c],
                 i / (nx * ny * nz), i % nx, (i / nx) % ny, (i / (nx * ny)) % nz);
        return -1;
      }
  }
  return 0;
}

// the cell of x on the n coordinates a and the weight of its upper point (clamped at the
// ends: *out set)
static int cell(const double* a, int n, double x, double* wt, int* out) {
  if (n == 1 || !(x > a[0])) {
    if (n > 1 && x < a[0]) *out = 1;
    if (!(x == x)) *out = 1;
    *wt = 0.0;
    return 0;
  }
  if (!(x < a[n - 1])) {
    if (x > a[n - 1]) *out = 1;
    *wt = 1.0;
    return n - 2;
  }
  // the cell a[lo] <= x < a[lo + 1]: guessed as if the axis were regular (found at once on a
  // regular axis, in a step or two on a gently stretched one), else by bisection
  int lo = (int)((x - a[0]) / (a[n - 1] - a[0]) * (double)(n - 1));
  lo = lo < 0 ? 0 : (lo > n - 2 ? n - 2 : lo);
  for (int k = 0; k < 3; k++) {
    if (a[lo] > x) lo--;
    else if (!(x < a[lo + 1])) lo++;
    else {
      *wt = (x - a[lo]) / (a[lo + 1] - a[lo]);
      return lo;
    }
  }
  lo = 0;
  int hi = n - 1;  // a[lo] < x < a[hi]
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (a[mid] <= x) lo = mid;
    else hi = mid;
  }
  *wt = (x - a[lo]) / (a[lo + 1] - a[lo]);
  return lo;
}

// trilinear at the corner p of a cell with the neighbours ox, oy, oz along x, y, z
static inline double tri(const double* p, size_t ox, size_t oy, size_t oz, const double w[3]) {
  const double c00 = p[0] + w[0] * (p[ox] - p[0]);
  const double c10 = p[oy] + w[0] * (p[oy + ox] - p[oy]);
  const double c01 = p[oz] + w[0] * (p[oz + ox] - p[oz]);
  const double c11 = p[oz + oy] + w[0] * (p[oz + oy + ox] - p[oz + oy]);
  const double c0 = c00 + w[1] * (c10 - c00), c1 = c01 + w[1] * (c11 - c01);
  return c0 + w[2] * (c1 - c0);
}

// component c on its grid at the cells i (x, y, z, frame) with the weights w: trilinear in
// space, linear in time (no neighbour along an axis of one point, one frame: steady)
static inline double interp(const qw_field* f, int c, const int i[4], const double w[4]) {
  const qw_field_grid* g = &f->grid[c];
  const size_t nx = (size_t)g->n[0], nxy = nx * (size_t)g->n[1], sf = nxy * (size_t)g->n[2];
  const size_t ox = g->n[0] > 1 ? 1u : 0u, oy = g->n[1] > 1 ? nx : 0u, oz = g->n[2] > 1 ? nxy : 0u;
  const double* p = f->value[c] + (size_t)i[3] * sf + (size_t)i[2] * nxy + (size_t)i[1] * nx + (size_t)i[0];
  const double r0 = tri(p, ox, oy, oz, w);
  if (f->n_frames == 1) return r0;
  const double r1 = tri(p + sf, ox, oy, oz, w);
  return r0 + w[3] * (r1 - r0);
}

double qw_field_value(const qw_field* f, int c, const double x[3], double t, int* outside) {
  int out = 0, i[4];
  double w[4];
  const qw_field_grid* g = &f->grid[c];
  for (int a = 0; a < 3; a++) i[a] = cell(g->axis[a], g->n[a], x[a], &w[a], &out);
  i[3] = cell(f->time, f->n_frames, t, &w[3], &out);
  if (out && outside) *outside = 1;
  return interp(f, c, i, w);
}

// the grids a and b are one (the same axes)
static inline int same_grid(const qw_field_grid* a, const qw_field_grid* b) {
  return a->axis[0] == b->axis[0] && a->axis[1] == b->axis[1] && a->axis[2] == b->axis[2] &&
         a->n[0] == b->n[0] && a->n[1] == b->n[1] && a->n[2] == b->n[2];
}

int qw_field_sample(const qw_field* f, const double x[3], double t, double uvw[3]) {
  int out = 0, i[4];
  double w[4];
  i[3] = cell(f->time, f->n_frames, t, &w[3], &out);  // the frames: the same for all three
  const qw_field_grid* g = f->grid;
  if (same_grid(&g[0], &g[1]) && same_grid(&g[0], &g[2])) {  // centred: one cell for all
    for (int a = 0; a < 3; a++) i[a] = cell(g->axis[a], g->n[a], x[a], &w[a], &out);
    for (int c = 0; c < 3; c++) uvw[c] = interp(f, c, i, w);
    return out;
  }
  for (int c = 0; c < 3; c++) {
    for (int a = 0; a < 3; a++) i[a] = cell(g[c].axis[a], g[c].n[a], x[a], &w[a], &out);
    uvw[c] = interp(f, c, i, w);
  }
  return out;
}
