// quadwind._core.wind(): the wind alone, as `quadwind wind` writes it (io's qwio_wind_fly), at
// a point moving at a constant velocity or along a path.
#include <math.h>
#include <string.h>

#include "qwpy.h"
#include "quadwind/io.h"

// the rows qwio_wind_fly hands over, into the output array
typedef struct wind_rows {
  double* row;
  npy_intp r, cap;
} wind_rows;

static int take_wind_row(void* ctx, const double* v) {
  wind_rows* w = ctx;
  if (w->r < w->cap)
    for (int i = 0; i < QWIO_WIND_COLS; i++) w->row[QWIO_WIND_COLS * w->r + i] = v[i] + 0.0;  // no -0, as the CSV
  w->r++;
  return 0;
}

// 3 finite numbers; 0 not given, 1 given, -1 with an exception
static int vec3_arg(PyObject* o, double v[3], const char* what) {
  if (!o || o == Py_None) return 0;
  PyObject* seq = PySequence_Fast(o, "");
  if (!seq) {
    PyErr_Clear();
    PyErr_Format(PyExc_TypeError, "%s must be 3 numbers", what);
    return -1;
  }
  int rc = 1;
  if (PySequence_Fast_GET_SIZE(seq) != 3) {
    PyErr_Format(PyExc_ValueError, "%s must be 3 numbers", what);
    rc = -1;
  }
  for (int i = 0; i < 3 && rc > 0; i++) {
    v[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
    if (v[i] == -1.0 && PyErr_Occurred()) rc = -1;
    else if (!isfinite(v[i])) rc = (PyErr_Format(PyExc_ValueError, "%s must be finite", what), -1);
  }
  Py_DECREF(seq);
  return rc;
}

// duration, dt (> 0 s) and rate (>= 0 Hz), each NaN when not given; -1 with ValueError
static int times_arg(double duration, double dt, double rate) {
  if (!isnan(duration) && !(duration > 0.0 && isfinite(duration)))
    return qwpy_value_error("duration = %g must be > 0 s", duration), -1;
  if (!isnan(dt) && !(dt > 0.0 && isfinite(dt)))
    return qwpy_value_error("dt = %g must be > 0 s", dt), -1;
  if (!isnan(rate) && !(rate >= 0.0 && isfinite(rate)))
    return qwpy_value_error("rate = %g must be >= 0 Hz", rate), -1;
  return 0;
}

// a path's arrays, checked, into p; *vbuf: the velocities made from the positions (central
// differences, as cmd_wind.c) when none are given; -1 with an exception
static int path_arg(PyObject* pto, PyObject* ppo, PyObject* pvo, qwio_wind_path* p, double** vbuf) {
  PyArrayObject *pt, *pp, *pv;
  if (!(pt = qwpy_want_f64(pto, 1, "path_t")) || !(pp = qwpy_want_f64(ppo, 2, "path_pos"))) return -1;
  const npy_intp n = PyArray_DIM(pt, 0);
  if (n < 1 || PyArray_DIM(pp, 0) != n || PyArray_DIM(pp, 1) != 3)
    return qwpy_value_error("path_pos must have shape (len(path_t), 3), path_t at least one row"), -1;
  p->n = (int)n;
  p->t = PyArray_DATA(pt);
  p->p = (const double(*)[3])PyArray_DATA(pp);
  for (int r = 0; r < p->n; r++)
    if (!isfinite(p->t[r]) || (r > 0 && !(p->t[r] > p->t[r - 1])))
      return qwpy_value_error("path_t must be finite and increase"), -1;
  if (pvo != Py_None) {
    if (!(pv = qwpy_want_f64(pvo, 2, "path_vel"))) return -1;
    if (PyArray_DIM(pv, 0) != n || PyArray_DIM(pv, 1) != 3)
      return qwpy_value_error("path_vel must have shape (len(path_t), 3)"), -1;
    p->v = (const double(*)[3])PyArray_DATA(pv);
    return 0;
  }
  if (!(*vbuf = PyMem_RawMalloc((size_t)n * 3 * sizeof(double)))) return PyErr_NoMemory(), -1;
  for (int r = 0; r < p->n; r++) {
    int a = r > 0 ? r - 1 : r, b = r + 1 < p->n ? r + 1 : r;
    for (int i = 0; i < 3; i++)
      (*vbuf)[3 * r + i] = b > a ? (p->p[b][i] - p->p[a][i]) / (p->t[b] - p->t[a]) : 0.0;
  }
  p->v = (const double(*)[3])*vbuf;
  return 0;
}

// the model the wind flies: the times given, no statistics, the start at the path's or the
// point's; -1 with an exception (the model does not compile)
static int wind_model(qw_model* m, const qwio_wind_path* p, double duration, double dt,
                      double rate, const double* at, const double vel[3]) {
  if (dt > 0.0) m->scenario.dt = dt;
  if (duration > 0.0)
    m->scenario.duration = duration;
  else if (p->n && p->t[p->n - 1] < m->scenario.duration)
    m->scenario.duration = p->t[p->n - 1];
  if (rate >= 0.0) m->scenario.log_rate = rate;
  m->scenario.stats_t0 = m->scenario.stats_t1 = 0.0;
  if (m->scenario.log_rate * m->scenario.dt > 1.0) m->scenario.log_rate = 0.0;
  if (qwpy_compile(m)) return -1;
  double pos[3], v0[3];
  int hint = 0;
  if (p->n) {
    qwio_wind_path_at(p, 0.0, &hint, pos, v0);
  } else {
    for (int i = 0; i < 3; i++) {
      pos[i] = at ? at[i] : m->scenario.init_pos[i];
      v0[i] = vel[i];
    }
  }
  memcpy(m->scenario.init_pos, pos, sizeof pos);
  memcpy(m->scenario.init_vel, v0, sizeof v0);
  return 0;
}

// the columns and rows of the wind of m along p from seed
static PyObject* fly(const qw_model* m, const qwio_wind_path* p, uint64_t seed) {
  const uint64_t n = qwpy_steps(m);
  uint64_t every = m->scenario.log_rate > 0.0
                       ? (uint64_t)llround(1.0 / (m->scenario.log_rate * m->scenario.dt)) : 1;
  if (every < 1) every = 1;
  npy_intp dims[2] = {(npy_intp)(n / every + 1), QWIO_WIND_COLS};
  PyArrayObject* out = (PyArrayObject*)PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
  qw_data* d = PyMem_RawMalloc(sizeof *d);
  PyObject* names = PyList_New(QWIO_WIND_COLS);
  if (!out || !d || !names) {
    Py_XDECREF(out);
    Py_XDECREF(names);
    PyMem_RawFree(d);
    return PyErr_NoMemory();
  }
  wind_rows rows = {PyArray_DATA(out), 0, dims[0]};
  Py_BEGIN_ALLOW_THREADS
  qwio_wind_fly(m, p, seed, d, take_wind_row, &rows);
  Py_END_ALLOW_THREADS
  PyMem_RawFree(d);
  for (int i = 0; i < QWIO_WIND_COLS; i++) PyList_SET_ITEM(names, i, PyUnicode_FromString(qwio_wind_name(i)));
  return Py_BuildValue("(NN)", names, (PyObject*)out);
}

PyObject* qwpy_wind(PyObject* self, PyObject* args, PyObject* kw) {
  (void)self;
  static char* kwlist[] = {"model", "seed", "duration", "dt", "rate", "at", "vel", "path_t",
                           "path_pos", "path_vel", NULL};
  PyObject *mo, *so = NULL, *ato = NULL, *velo = NULL, *pto = Py_None, *ppo = Py_None, *pvo = Py_None;
  double duration = NAN, dt = NAN, rate = NAN;  // NaN: not given
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|OdddOOOOO", kwlist, &mo, &so, &duration, &dt,
                                   &rate, &ato, &velo, &pto, &ppo, &pvo))
    return NULL;
  if (!Model_Check(mo)) {
    PyErr_Format(PyExc_TypeError, "expected a quadwind.Model, not %s", Py_TYPE(mo)->tp_name);
    return NULL;
  }
  uint64_t seed = 1;
  if (so && so != Py_None && qwpy_seed(so, "seed", &seed)) return NULL;
  double at[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
  const int has_at = vec3_arg(ato, at, "at");
  if (has_at < 0 || vec3_arg(velo, vel, "vel") < 0 || times_arg(duration, dt, rate)) return NULL;
  qwio_wind_path p = {0, NULL, NULL, NULL};
  double* vbuf = NULL;
  if (pto != Py_None) {
    if (has_at || (velo && velo != Py_None))
      return qwpy_value_error("path and at/vel exclude each other");
    if (path_arg(pto, ppo, pvo, &p, &vbuf)) return NULL;
  }
  qw_model m = ((ModelObject*)mo)->m;
  PyObject* r = wind_model(&m, &p, duration, dt, rate, has_at ? at : NULL, vel) ? NULL
                                                                              : fly(&m, &p, seed);
  PyMem_RawFree(vbuf);
  return r;
}
