// A gridded wind field (docs/wind.md, "Wind fields"): the air's velocity given on grids in
// space and frames in time, from CFD, LES, a weather model or a measurement. Each velocity
// component has its own grid (the same for a centred field; the faces of an Arakawa-C grid
// for a staggered one, as PALM and WRF write them). The field's own axes are x, y, z with z
// up (the files' usual east, north, up); where they sit in earth NED is the model's
// wind.field.* placement. The core interpolates what it is handed (trilinear in space,
// linear in time); reading files is the io library's (include/quadwind/field_io.h).
#ifndef QUADWIND_FIELD_H
#define QUADWIND_FIELD_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// one component's grid: n[a] points along axis a (x, y, z) at the coordinates axis[a]
// (field axes, m, strictly increasing); n[a] = 1: the component is uniform along a
typedef struct qw_field_grid {
  int n[3];
  const double* axis[3];
} qw_field_grid;

// the field: component c (u along x, v along y, w along z) on grid[c], its values
// value[c][((f * n[2] + k) * n[1] + j) * n[0] + i] at frame f, point (i, j, k), m/s in the
// field's axes; frames at time[f] (s, strictly increasing; one frame: a steady field).
// Memory is the caller's and must outlive every model that points to it (qw_model_set_field).
typedef struct qw_field {
  qw_field_grid grid[3];
  int n_frames;
  const double* time;
  const double* value[3];
} qw_field;

// 0 if f is well formed (counts >= 1, axes and times finite and strictly increasing, values
// finite), else -1 with a message naming the component, the axis or the point
int qw_field_check(const qw_field* f, char* err, size_t err_sz);

// component c of f at the field-axes point x (m) and field time t (s), trilinear in space
// and linear in time; a point or time beyond the grid takes the nearest edge's value (clamp).
// *outside (may be NULL) is set to 1 if the point or the time was beyond the grid or the
// frames, else left alone.
double qw_field_value(const qw_field* f, int c, const double x[3], double t, int* outside);

// the three components at once (the frames' and shared grids' cells found once), into uvw;
// 1 if x or t was beyond the grid or the frames, else 0. The same values as qw_field_value.
int qw_field_sample(const qw_field* f, const double x[3], double t, double uvw[3]);

#ifdef __cplusplus
}
#endif

#endif
