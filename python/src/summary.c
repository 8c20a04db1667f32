// quadwind._core: a flight's summary (summary.json's fields) and the runs table of many.
// summary.json is io's (io/run.c writes it); until io lists its fields for every reader, this
// file is the package's one copy of them: their names, their order, and the statistics'
// values (degrees for angles; None / NaN where the window holds no sample).
#include <math.h>

#include "qwpy.h"
#include "quadwind/io.h"

// the statistics of the window, as summary.json gives them
typedef struct stat_values {
  double std[3], mean[3];  // position error, earth NED, m
  double max;              // |position error|, m
  double att_mean[3], att_std[3];  // roll, pitch, yaw, deg
  double t0, t1;           // the window covered, s
} stat_values;

static void values_of(const qw_stats* s, stat_values* v) {
  const int any = s->err_norm.n > 0;
  for (int i = 0; i < 3; i++) {
    v->std[i] = qw_stat_std(&s->pos_err[i]);  // no sample: NaN
    v->mean[i] = s->pos_err[i].n > 0 ? s->pos_err[i].mean : NAN;
    v->att_mean[i] = s->euler[i].n > 0 ? s->euler[i].mean * QWIO_DEG : NAN;
    v->att_std[i] = qw_stat_std(&s->euler[i]) * QWIO_DEG;
  }
  v->max = any ? s->err_norm.max : NAN;
  v->t0 = any ? s->t0 : NAN;
  v->t1 = any ? s->t1 : NAN;
}

static PyObject* xyz(const char* const k[3], const double v[3]) {
  return Py_BuildValue("{s:N,s:N,s:N}", k[0], qwpy_num(v[0]), k[1], qwpy_num(v[1]), k[2],
                       qwpy_num(v[2]));
}

PyObject* qwpy_summary(const qw_model* m, const qw_fleet_result* r, uint64_t seed) {
  static const char* const xyzk[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  stat_values v;
  values_of(&r->stats, &v);
  PyObject* div;
  if (r->diverged)  // summary.json's time and reason, and the code with its name in the files
    div = Py_BuildValue("{s:d,s:s,s:i,s:s}", "time_s", r->time, "reason",
                        qw_divergence_name(r->diverged), "code", r->diverged, "name",
                        qw_divergence_code_name(r->diverged));
  else
    div = Py_NewRef(Py_None);
  return Py_BuildValue(
      "{s:s,s:s,s:s,s:K,s:(NN),s:L,s:N,s:N,s:N,s:N,s:N,s:O,s:N,s:d,s:K,s:d,s:K}",
      "quadwind_version", QW_VERSION_STRING, "scenario", qwio_scenario_name(m), "case",
      qw_aero_case_name(&m->aero), "seed", (unsigned long long)seed, "window_s", qwpy_num(v.t0),
      qwpy_num(v.t1), "samples", (long long)r->stats.err_norm.n, "position_std_m",
      xyz(xyzk, v.std), "position_mean_error_m", xyz(xyzk, v.mean), "max_position_error_m",
      qwpy_num(v.max), "attitude_mean_deg", xyz(rpy, v.att_mean), "attitude_std_deg",
      xyz(rpy, v.att_std), "diverged", r->diverged ? Py_True : Py_False, "divergence", div,
      "wind_onset_s", qwio_wind_onset(m), "commands_clamped", (unsigned long long)r->n_clamped,
      "duration_s", m->scenario.duration, "steps", (unsigned long long)r->steps);
}

static PyArrayObject* column(int n, int k, int type) {
  npy_intp d[2] = {n, k};
  return (PyArrayObject*)PyArray_ZEROS(k > 1 ? 2 : 1, d, type, 0);
}

// the table's columns, filled run by run
typedef struct table {
  PyArrayObject *seed, *std, *mean, *max, *am, *as, *samples, *code, *t, *clamped;
  PyObject* names;
} table;

static void table_row(table* c, int i, const qw_fleet_result* r, uint64_t seed) {
  stat_values v;
  values_of(&r->stats, &v);
  for (int a = 0; a < 3; a++) {
    ((double*)PyArray_DATA(c->std))[i * 3 + a] = v.std[a];
    ((double*)PyArray_DATA(c->mean))[i * 3 + a] = v.mean[a];
    ((double*)PyArray_DATA(c->am))[i * 3 + a] = v.att_mean[a];
    ((double*)PyArray_DATA(c->as))[i * 3 + a] = v.att_std[a];
  }
  ((double*)PyArray_DATA(c->max))[i] = v.max;
  ((double*)PyArray_DATA(c->samples))[i] = r->stats.err_norm.n;
  ((uint64_t*)PyArray_DATA(c->seed))[i] = seed;
  ((int32_t*)PyArray_DATA(c->code))[i] = r->diverged;
  ((double*)PyArray_DATA(c->t))[i] = r->time;
  ((uint64_t*)PyArray_DATA(c->clamped))[i] = r->n_clamped;
  const char* name = qw_divergence_code_name(r->diverged);
  PyList_SET_ITEM(c->names, i, PyUnicode_FromString(name ? name : "unknown"));
}

PyObject* qwpy_table(const qw_fleet_result* r, const uint64_t* seeds, int n) {
  table c = {column(n, 1, NPY_UINT64), column(n, 3, NPY_DOUBLE), column(n, 3, NPY_DOUBLE),
             column(n, 1, NPY_DOUBLE), column(n, 3, NPY_DOUBLE), column(n, 3, NPY_DOUBLE),
             column(n, 1, NPY_DOUBLE), column(n, 1, NPY_INT32),  column(n, 1, NPY_DOUBLE),
             column(n, 1, NPY_UINT64), PyList_New(n)};
  if (!c.seed || !c.std || !c.mean || !c.max || !c.am || !c.as || !c.samples || !c.code || !c.t ||
      !c.clamped || !c.names) {
    PyArrayObject* all[] = {c.seed, c.std, c.mean, c.max, c.am, c.as, c.samples, c.code, c.t, c.clamped};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) Py_XDECREF(all[k]);
    Py_XDECREF(c.names);
    return NULL;
  }
  for (int i = 0; i < n; i++) table_row(&c, i, &r[i], seeds[i]);
  // summary.json's names; diverged: the codes, divergence: their names ("" for none)
  return Py_BuildValue("{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "seed", c.seed,
                       "position_std_m", c.std, "position_mean_error_m", c.mean,
                       "max_position_error_m", c.max, "attitude_mean_deg", c.am,
                       "attitude_std_deg", c.as, "samples", c.samples, "diverged", c.code,
                       "divergence", c.names, "t_end_s", c.t, "commands_clamped", c.clamped);
}

void qwpy_obs(const double* sensed, const double* ref_pos, const double* ref_vel, double* obs) {
  for (int i = 0; i < 3; i++) obs[i] = sensed[i] - ref_pos[i];
  for (int i = 0; i < 3; i++) obs[3 + i] = sensed[3 + i] - ref_vel[i];
  for (int i = 0; i < 7; i++) obs[6 + i] = sensed[6 + i];
}
