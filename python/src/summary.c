// quadwind._core: a flight's summary (summary.json's fields, io's QWIO_SUMMARY_LIST, through
// qwio_summary: their names, order and values) and the runs table of many.
#include <math.h>
#include <string.h>

#include "qwpy.h"
#include "quadwind/io.h"

// summary.json's fields of a fleet result (its wall time is not kept: the file's last field)
static void fields_of(const qw_model* m, const qw_fleet_result* r, uint64_t seed,
                      qwio_summary_field* f) {
  qwio_result res;
  memset(&res, 0, sizeof res);
  res.stats = r->stats;
  res.diverged = r->diverged;
  res.t_end = r->time;
  res.steps = r->steps;
  res.commands_clamped = r->n_clamped;
  qwio_summary(m, seed, &res, f);
}

// one field as Python's value: NaN as None, the divergence with its code and name
static PyObject* field_value(const qwio_summary_field* f) {
  switch (f->kind) {
    case QWIO_SUM_TEXT: return PyUnicode_FromString(f->text);
    case QWIO_SUM_COUNT: return PyLong_FromUnsignedLongLong(f->count);
    case QWIO_SUM_NUMBER: return qwpy_num(f->v[0]);
    case QWIO_SUM_BOOL: return PyBool_FromLong(f->count != 0);
    case QWIO_SUM_PAIR: return Py_BuildValue("(NN)", qwpy_num(f->v[0]), qwpy_num(f->v[1]));
    case QWIO_SUM_XYZ:
    case QWIO_SUM_RPY:
      return Py_BuildValue("{s:N,s:N,s:N}", f->sub[0], qwpy_num(f->v[0]), f->sub[1],
                           qwpy_num(f->v[1]), f->sub[2], qwpy_num(f->v[2]));
    case QWIO_SUM_DIVERGENCE:
      if (!f->count) return Py_NewRef(Py_None);
      return Py_BuildValue("{s:d,s:s,s:i,s:s}", "time_s", f->v[0], "reason", f->text, "code",
                           (int)f->count, "name", qw_divergence_code_name((int)f->count));
  }
  return Py_NewRef(Py_None);
}

PyObject* qwpy_summary(const qw_model* m, const qw_fleet_result* r, uint64_t seed) {
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];
  fields_of(m, r, seed, f);
  PyObject* d = PyDict_New();
  for (int i = 0; d && i < QWIO_SUMMARY_FIELDS; i++) {
    if (i == QWIO_SUMMARY_WALL) continue;
    PyObject* v = field_value(&f[i]);
    if (!v || PyDict_SetItemString(d, f[i].name, v)) {
      Py_XDECREF(v);
      Py_DECREF(d);
      return NULL;
    }
    Py_DECREF(v);
  }
  return d;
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

static void table_row(table* c, int i, const qw_model* m, const qw_fleet_result* r,
                      uint64_t seed) {
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];
  fields_of(m, r, seed, f);
  for (int a = 0; a < 3; a++) {
    ((double*)PyArray_DATA(c->std))[i * 3 + a] = f[QWIO_SUMMARY_POS_STD].v[a];
    ((double*)PyArray_DATA(c->mean))[i * 3 + a] = f[QWIO_SUMMARY_POS_MEAN].v[a];
    ((double*)PyArray_DATA(c->am))[i * 3 + a] = f[QWIO_SUMMARY_ATT_MEAN].v[a];
    ((double*)PyArray_DATA(c->as))[i * 3 + a] = f[QWIO_SUMMARY_ATT_STD].v[a];
  }
  ((double*)PyArray_DATA(c->max))[i] = f[QWIO_SUMMARY_MAX_ERROR].v[0];
  ((double*)PyArray_DATA(c->samples))[i] = (double)f[QWIO_SUMMARY_SAMPLES].count;
  ((uint64_t*)PyArray_DATA(c->seed))[i] = seed;
  ((int32_t*)PyArray_DATA(c->code))[i] = r->diverged;
  ((double*)PyArray_DATA(c->t))[i] = r->time;
  ((uint64_t*)PyArray_DATA(c->clamped))[i] = r->n_clamped;
  const char* name = qw_divergence_code_name(r->diverged);
  PyList_SET_ITEM(c->names, i, PyUnicode_FromString(name ? name : "unknown"));
}

PyObject* qwpy_table(const qw_model* const* ms, const qw_fleet_result* r, const uint64_t* seeds,
                     int n) {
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
  for (int i = 0; i < n; i++) table_row(&c, i, ms[i], &r[i], seeds[i]);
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
