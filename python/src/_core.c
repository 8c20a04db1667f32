// quadwind._core: the C library from Python (CPython and NumPy C APIs).
// Model: parameters by dotted key, scenario files. Sim: one vehicle. Batch: N vehicles
// stepped on threads with the GIL released. wind(): the wind alone. No physics here:
// every step is the library's qw_step1/qw_step2 (docs/python.md).
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "quadwind/batch.h"
#include "quadwind/io.h"
#include "quadwind/quadwind.h"
#include "quadwind/wind.h"
#include "qwio_util.h"

#define QWPY_OBS 13    // observation: position error, velocity error, quaternion, rates
#define QWPY_STATE 13  // qw_body
#define QWPY_MAX_THREADS 256

// ---------------------------------------------------------------- helpers

static const char* const level_names[QW_CMD_LEVELS] = {"rotor", "wrench", "rates",
                                                       "attitude", "velocity", "position"};

// a command level from an int or a name; -1 with an exception set
static int parse_level(PyObject* o) {
  if (PyUnicode_Check(o)) {
    const char* s = PyUnicode_AsUTF8(o);
    if (!s) return -1;
    for (int i = 0; i < QW_CMD_LEVELS; i++)
      if (!strcmp(s, level_names[i])) return i;
    PyErr_Format(PyExc_ValueError,
                 "unknown command level '%s' (one of: rotor, wrench, rates, attitude, velocity, "
                 "position)", s);
    return -1;
  }
  if (PyLong_Check(o) && !PyBool_Check(o)) {
    long v = PyLong_AsLong(o);
    if (v == -1 && PyErr_Occurred()) return -1;
    if (v < 0 || v >= QW_CMD_LEVELS) {
      PyErr_Format(PyExc_ValueError, "command level %ld out of range 0..%d", v, QW_CMD_LEVELS - 1);
      return -1;
    }
    return (int)v;
  }
  PyErr_Format(PyExc_TypeError, "command level must be a name or an int, not %s",
               Py_TYPE(o)->tp_name);
  return -1;
}

// values a command of this level carries
static int level_count(const qw_model* m, int level) {
  return level == QW_CMD_ROTOR ? m->derived.n_rotor : level == QW_CMD_POSITION ? 7 : 4;
}

// a float64, C-contiguous, aligned array of ndim dimensions (shape checked by the caller);
// NULL with TypeError/ValueError
static PyArrayObject* want_f64(PyObject* o, int ndim, const char* what) {
  if (!PyArray_Check(o)) {
    PyErr_Format(PyExc_TypeError, "%s must be a numpy.ndarray of float64, not %s", what,
                 Py_TYPE(o)->tp_name);
    return NULL;
  }
  PyArrayObject* a = (PyArrayObject*)o;
  if (PyArray_TYPE(a) != NPY_DOUBLE) {
    PyErr_Format(PyExc_TypeError, "%s must have dtype float64", what);
    return NULL;
  }
  if (PyArray_NDIM(a) != ndim) {
    PyErr_Format(PyExc_ValueError, "%s must have %d dimension%s, has %d", what, ndim,
                 ndim > 1 ? "s" : "", PyArray_NDIM(a));
    return NULL;
  }
  if (!PyArray_IS_C_CONTIGUOUS(a) || !PyArray_ISALIGNED(a)) {
    PyErr_Format(PyExc_ValueError, "%s must be C-contiguous and aligned "
                 "(numpy.ascontiguousarray)", what);
    return NULL;
  }
  return a;
}

// a read-only view of n doubles at p (base keeps them alive)
static PyObject* view(PyObject* base, void* p, int nd, npy_intp* dims, int type) {
  PyObject* a = PyArray_SimpleNewFromData(nd, dims, type, p);
  if (!a) return NULL;
  Py_INCREF(base);
  if (PyArray_SetBaseObject((PyArrayObject*)a, base) < 0) {
    Py_DECREF(a);
    return NULL;
  }
  PyArray_CLEARFLAGS((PyArrayObject*)a, NPY_ARRAY_WRITEABLE);
  return a;
}

static PyObject* view1(PyObject* base, double* p, npy_intp n) { return view(base, p, 1, &n, NPY_DOUBLE); }

static PyObject* tuple_of(const double* v, int n) {
  PyObject* t = PyTuple_New(n);
  if (!t) return NULL;
  for (int i = 0; i < n; i++) PyTuple_SET_ITEM(t, i, PyFloat_FromDouble(v[i]));
  return t;
}

// values as JSON writes them: non-finite -> None
static PyObject* num_or_none(double v) {
  if (isfinite(v)) return PyFloat_FromDouble(v);
  Py_RETURN_NONE;
}

static void fill_obs(const qw_data* d, double* o) {
  const qw_sensed* s = &d->sensed;
  for (int i = 0; i < 3; i++) o[i] = s->pos[i] - d->ref_pos[i];
  for (int i = 0; i < 3; i++) o[3 + i] = s->vel[i] - d->ref_vel[i];
  for (int i = 0; i < 4; i++) o[6 + i] = s->quat[i];
  for (int i = 0; i < 3; i++) o[10 + i] = s->rate[i];
}

// ---------------------------------------------------------------- Model

typedef struct {
  PyObject_HEAD
  qw_model m;
} ModelObject;

static PyTypeObject ModelType;

#define Model_Check(o) PyObject_TypeCheck(o, &ModelType)

static int Model_init(ModelObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {NULL};
  if (!PyArg_ParseTupleAndKeywords(args, kw, "", kwlist)) return -1;
  self->m = qw_model_default();
  return 0;
}

static const qw_param* find_key(PyObject* key) {
  if (!PyUnicode_Check(key)) {
    PyErr_Format(PyExc_TypeError, "parameter keys are str, not %s", Py_TYPE(key)->tp_name);
    return NULL;
  }
  const char* k = PyUnicode_AsUTF8(key);
  if (!k) return NULL;
  const qw_param* p = qw_param_find(k);
  if (!p) {
    PyObject* msg = PyUnicode_FromFormat("unknown key '%s' (quadwind.params() lists them)", k);
    PyErr_SetObject(PyExc_KeyError, msg);
    Py_XDECREF(msg);
  }
  return p;
}

static PyObject* param_value(const qw_model* m, const qw_param* p, int j) {
  double v = qw_param_get_number(m, p, j);
  switch (p->type) {
    case QW_P_DOUBLE:
    case QW_P_ANGLE: return PyFloat_FromDouble(v);
    case QW_P_INT: return PyLong_FromLong((long)v);
    case QW_P_BOOL: return PyBool_FromLong(v != 0.0);
    default: {
      int k = 0;
      while (p->names[k]) k++;
      if (v >= 0 && v < k) return PyUnicode_FromString(p->names[(int)v]);
      return PyLong_FromLong((long)v);
    }
  }
}

static PyObject* Model_subscript(ModelObject* self, PyObject* key) {
  const qw_param* p = find_key(key);
  if (!p) return NULL;
  if (p->count == 1) return param_value(&self->m, p, 0);
  PyObject* t = PyTuple_New(p->count);
  if (!t) return NULL;
  for (int j = 0; j < p->count; j++) {
    PyObject* v = param_value(&self->m, p, j);
    if (!v) {
      Py_DECREF(t);
      return NULL;
    }
    PyTuple_SET_ITEM(t, j, v);
  }
  return t;
}

// the table's own range of p (the check qw_model_compile makes first, with its message)
static int check_range(const qw_model* m, const qw_param* p, char* err, size_t err_sz) {
  if (p->type != QW_P_DOUBLE && p->type != QW_P_ANGLE && p->type != QW_P_INT) return 0;
  for (int j = 0; j < p->count; j++) {
    double v = qw_param_get_number(m, p, j);
    if (p->lo_open ? !(v > p->lo) : !(v >= p->lo)) {
      snprintf(err, err_sz, "%s = %g must be %s %g%s%s", p->key, v, p->lo_open ? ">" : ">=", p->lo,
               p->unit[0] ? " " : "", p->unit);
      return -1;
    }
    if (!(v <= p->hi)) {
      snprintf(err, err_sz, "%s = %g must be <= %g%s%s", p->key, v, p->hi, p->unit[0] ? " " : "",
               p->unit);
      return -1;
    }
  }
  return 0;
}

// element j of p from a Python value; -1 with an exception
static int set_one(qw_model* m, const qw_param* p, int j, PyObject* v) {
  char err[512];
  int rc;
  if (PyUnicode_Check(v)) {
    const char* s = PyUnicode_AsUTF8(v);
    if (!s) return -1;
    rc = qw_param_set_text(m, p, j, s, err, sizeof err);
  } else if (PyBool_Check(v)) {
    if (p->type != QW_P_BOOL) {
      PyErr_Format(PyExc_TypeError, "%s: expected a number, not bool", p->key);
      return -1;
    }
    rc = qw_param_set_number(m, p, j, v == Py_True ? 1.0 : 0.0, err, sizeof err);
  } else if (PyFloat_Check(v) || PyLong_Check(v) || PyNumber_Check(v)) {
    if (p->type == QW_P_ENUM || p->type == QW_P_FLAGS) {
      PyErr_Format(PyExc_TypeError, "%s: give the choice by name (str)", p->key);
      return -1;
    }
    double x = PyFloat_AsDouble(v);
    if (x == -1.0 && PyErr_Occurred()) return -1;
    if (!isfinite(x)) {
      PyErr_Format(PyExc_ValueError, "%s: %R is not a finite number", p->key, v);
      return -1;
    }
    if (p->type == QW_P_INT && x != floor(x)) {
      PyErr_Format(PyExc_ValueError, "%s: %R is not an integer", p->key, v);
      return -1;
    }
    if (p->type == QW_P_BOOL && x != 0.0 && x != 1.0) {
      PyErr_Format(PyExc_ValueError, "%s: %R is not true or false", p->key, v);
      return -1;
    }
    rc = qw_param_set_number(m, p, j, x, err, sizeof err);
  } else {
    PyErr_Format(PyExc_TypeError, "%s: cannot take a %s", p->key, Py_TYPE(v)->tp_name);
    return -1;
  }
  if (rc) {
    PyErr_SetString(PyExc_ValueError, err);
    return -1;
  }
  return 0;
}

static int Model_ass_subscript(ModelObject* self, PyObject* key, PyObject* v) {
  if (!v) {
    PyErr_SetString(PyExc_TypeError, "parameters cannot be deleted");
    return -1;
  }
  // aliases of the files (e.g. aero.case is a key; presets are methods)
  const qw_param* p = find_key(key);
  if (!p) return -1;
  qw_model tmp = self->m;
  int scalar = PyUnicode_Check(v) || PyNumber_Check(v) || PyBool_Check(v) ||
               (PyArray_Check(v) && PyArray_NDIM((PyArrayObject*)v) == 0);
  if (scalar) {
    if (PyArray_Check(v)) {
      PyObject* s = PyArray_ToScalar(PyArray_DATA((PyArrayObject*)v), (PyArrayObject*)v);
      if (!s) return -1;
      int r = set_one(&tmp, p, 0, s);
      Py_DECREF(s);
      if (r) return -1;
    } else if (set_one(&tmp, p, 0, v)) {
      return -1;
    }
    // one value for an array: every element (as in files)
    if (p->count > 1 && (p->type == QW_P_DOUBLE || p->type == QW_P_ANGLE)) {
      double x = qw_param_get_number(&tmp, p, 0);
      char err[512];
      for (int j = 1; j < p->count; j++) qw_param_set_number(&tmp, p, j, x, err, sizeof err);
    }
  } else {
    PyObject* seq = PyList_Check(v) || PyTuple_Check(v) || PyArray_Check(v) ? PySequence_Fast(v, "") : NULL;
    if (!seq) {
      PyErr_Clear();
      PyErr_Format(PyExc_TypeError, "%s: cannot take a %s", p->key, Py_TYPE(v)->tp_name);
      return -1;
    }
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    // per-rotor lists (QW_ROTOR_MAX values) may stop early, as in files
    if (n == 0 || n > p->count || (n != p->count && p->count != QW_ROTOR_MAX)) {
      PyErr_Format(PyExc_ValueError, "%s takes %d value%s, got %zd", p->key, p->count,
                   p->count > 1 ? "s" : "", n);
      Py_DECREF(seq);
      return -1;
    }
    for (Py_ssize_t j = 0; j < n; j++)
      if (set_one(&tmp, p, (int)j, PySequence_Fast_GET_ITEM(seq, j))) {
        Py_DECREF(seq);
        return -1;
      }
    Py_DECREF(seq);
  }
  char err[512];
  if (check_range(&tmp, p, err, sizeof err)) {
    PyErr_SetString(PyExc_ValueError, err);
    return -1;
  }
  tmp.derived.compiled = 0;
  self->m = tmp;
  return 0;
}

static PyMappingMethods Model_as_mapping = {
    NULL, (binaryfunc)Model_subscript, (objobjargproc)Model_ass_subscript};

static int Model_contains(ModelObject* self, PyObject* key) {
  (void)self;
  if (!PyUnicode_Check(key)) return 0;
  const char* k = PyUnicode_AsUTF8(key);
  return k && qw_param_find(k) != NULL;
}

static PySequenceMethods Model_as_sequence = {.sq_contains = (objobjproc)Model_contains};

// raise ValueError for a model that does not compile; 0 if it does
static int compile_model(qw_model* m) {
  char key[96], msg[384], km[512];
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  qwio_key_msg(km, sizeof km, key, msg);
  PyObject* e = Py_BuildValue("(s)", km);
  if (e) {
    PyObject* inst = PyObject_Call(PyExc_ValueError, e, NULL);
    if (inst) {
      PyObject* k = PyUnicode_FromString(key);
      if (k) PyObject_SetAttrString(inst, "key", k);
      Py_XDECREF(k);
      PyErr_SetObject(PyExc_ValueError, inst);
      Py_DECREF(inst);
    }
    Py_DECREF(e);
  }
  return -1;
}

static PyObject* Model_compile(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  if (compile_model(&self->m)) return NULL;
  Py_RETURN_NONE;
}

static PyObject* Model_load(ModelObject* self, PyObject* args) {
  const char* path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  char err[1024];
  qw_model tmp = self->m;
  if (qwio_load_file(path, &tmp, NULL, err, sizeof err)) {
    PyErr_SetString(PyExc_ValueError, err);
    return NULL;
  }
  tmp.derived.compiled = 0;
  self->m = tmp;
  Py_RETURN_NONE;
}

static PyObject* Model_loads(ModelObject* self, PyObject* args) {
  const char* text;
  const char* name = "<string>";
  if (!PyArg_ParseTuple(args, "s|s", &text, &name)) return NULL;
  char err[1024];
  qw_model tmp = self->m;
  if (qwio_load_string(text, name, &tmp, NULL, err, sizeof err)) {
    PyErr_SetString(PyExc_ValueError, err);
    return NULL;
  }
  tmp.derived.compiled = 0;
  self->m = tmp;
  Py_RETURN_NONE;
}

static PyObject* Model_dumps(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  char* buf = NULL;
  size_t len = 0;
  FILE* f = open_memstream(&buf, &len);
  if (!f) return PyErr_NoMemory();
  int rc = qwio_write_scenario(f, &self->m);
  fclose(f);
  PyObject* s = rc ? NULL : PyUnicode_FromStringAndSize(buf, (Py_ssize_t)len);
  if (rc) PyErr_SetString(PyExc_OSError, "cannot write the scenario");
  free(buf);
  return s;
}

static PyObject* Model_set_track(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  qw_scenario_set_track(&self->m);
  self->m.derived.compiled = 0;
  Py_RETURN_NONE;
}

static PyObject* Model_copy(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  ModelObject* c = (ModelObject*)Py_TYPE(self)->tp_alloc(Py_TYPE(self), 0);
  if (!c) return NULL;
  c->m = self->m;
  return (PyObject*)c;
}

static PyObject* Model_get_compiled(ModelObject* self, void* closure) {
  (void)closure;
  return PyBool_FromLong(self->m.derived.compiled == QW_COMPILED);
}

static PyObject* Model_get_n_rotor(ModelObject* self, void* closure) {
  (void)closure;
  qw_model c = self->m;
  if (compile_model(&c)) return NULL;
  return PyLong_FromLong(c.derived.n_rotor);
}

static PyObject* Model_limits(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  qw_model c = self->m;
  if (compile_model(&c)) return NULL;
  const qw_derived* d = &c.derived;
  double wlo[QW_ROTOR_MAX], whi[QW_ROTOR_MAX];
  for (int i = 0; i < d->n_rotor; i++) {
    wlo[i] = sqrt(d->rotor_w2_lo[i]);
    whi[i] = sqrt(d->rotor_w2_hi[i]);
  }
  return Py_BuildValue("{s:N,s:N,s:N,s:d,s:N,s:N,s:d,s:N,s:d,s:d,s:N}",
                       "omega_min", tuple_of(wlo, d->n_rotor), "omega_max", tuple_of(whi, d->n_rotor),
                       "omega_hover", tuple_of(d->omega_hover, d->n_rotor),
                       "thrust_max", d->thrust_max, "torque_max", tuple_of(d->torque_max, 3),
                       "rate_max", tuple_of(c.controller.rate_max, 3), "tilt_max", c.controller.tilt_max,
                       "vel_max", tuple_of(c.controller.vel_max, 3),
                       "dt", c.scenario.dt, "ctrl_dt", d->ctrl_dt,
                       "ctrl_every", PyLong_FromLong(d->ctrl_every));
}

static PyMethodDef Model_methods[] = {
    {"compile", (PyCFunction)Model_compile, METH_NOARGS,
     "validate the model (ValueError with .key naming the parameter)"},
    {"load", (PyCFunction)Model_load, METH_VARARGS, "load(path): apply a scenario file"},
    {"loads", (PyCFunction)Model_loads, METH_VARARGS, "loads(text, name='<string>'): apply scenario text"},
    {"dumps", (PyCFunction)Model_dumps, METH_NOARGS, "every parameter as scenario-file text"},
    {"_set_track", (PyCFunction)Model_set_track, METH_NOARGS, "the paper's tracking scenario"},
    {"copy", (PyCFunction)Model_copy, METH_NOARGS, "an independent copy"},
    {"limits", (PyCFunction)Model_limits, METH_NOARGS, "the vehicle's command limits (compiled)"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Model_getset[] = {
    {"compiled", (getter)Model_get_compiled, NULL, "compile() has succeeded since the last change", NULL},
    {"n_rotor", (getter)Model_get_n_rotor, NULL, "rotors in use", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "quadwind._core.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "a quadwind model: parameters by dotted key (docs/python.md)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Model_init,
    .tp_as_mapping = &Model_as_mapping,
    .tp_as_sequence = &Model_as_sequence,
    .tp_methods = Model_methods,
    .tp_getset = Model_getset,
};

// a compiled copy of a Model argument; -1 with an exception
static int model_arg(PyObject* o, qw_model* out) {
  if (!Model_Check(o)) {
    PyErr_Format(PyExc_TypeError, "expected a quadwind.Model, not %s", Py_TYPE(o)->tp_name);
    return -1;
  }
  *out = ((ModelObject*)o)->m;
  return compile_model(out);
}

// ---------------------------------------------------------------- statistics (summary.json)

static PyObject* xyz_dict(const char* const k[3], const double v[3]) {
  return Py_BuildValue("{s:N,s:N,s:N}", k[0], num_or_none(v[0]), k[1], num_or_none(v[1]), k[2],
                       num_or_none(v[2]));
}

// the fields of summary.json (io/run.c), values at full precision; NaN -> None
static PyObject* summary_dict(const qw_model* m, const qw_stats* s, uint64_t seed, int diverged,
                              double t_end, uint64_t steps) {
  static const char* const xyz[3] = {"x", "y", "z"};
  static const char* const rpy[3] = {"roll", "pitch", "yaw"};
  int any = s->err_norm.n > 0;
  double std[3], mean[3], am[3], as[3];
  for (int i = 0; i < 3; i++) {
    std[i] = qw_stat_std(&s->pos_err[i]);
    mean[i] = s->pos_err[i].n > 0 ? s->pos_err[i].mean : NAN;
    am[i] = s->euler[i].n > 0 ? s->euler[i].mean * QWIO_DEG : NAN;
    as[i] = qw_stat_std(&s->euler[i]) * QWIO_DEG;
  }
  PyObject* div;
  if (diverged)
    div = Py_BuildValue("{s:d,s:s,s:i}", "time_s", t_end, "reason", qw_divergence_name(diverged),
                        "code", diverged);
  else
    div = Py_NewRef(Py_None);
  return Py_BuildValue(
      "{s:s,s:s,s:s,s:K,s:(NN),s:L,s:N,s:N,s:N,s:N,s:N,s:O,s:N,s:d,s:d,s:K}", "quadwind_version",
      QW_VERSION_STRING, "scenario", qwio_scenario_name(m), "case", qw_aero_case_name(&m->aero),
      "seed", (unsigned long long)seed, "window_s", num_or_none(any ? s->t0 : NAN),
      num_or_none(any ? s->t1 : NAN), "samples", (long long)s->err_norm.n, "position_std_m",
      xyz_dict(xyz, std), "position_mean_error_m", xyz_dict(xyz, mean), "max_position_error_m",
      num_or_none(any ? s->err_norm.max : NAN), "attitude_mean_deg", xyz_dict(rpy, am),
      "attitude_std_deg", xyz_dict(rpy, as), "diverged", diverged ? Py_True : Py_False,
      "divergence", div, "wind_onset_s", qwio_wind_onset(m), "duration_s", m->scenario.duration,
      "steps", (unsigned long long)steps);
}

// ---------------------------------------------------------------- the time series (timeseries.csv)

static int series_cols(const qw_model* m) { return qwio_series_cols(m); }

// the column names, as io/run.c writes them
static PyObject* series_names(const qw_model* m) {
  PyObject* l = PyList_New(0);
  if (!l) return NULL;
  char buf[64];
  for (int i = 0; i < qwio_series_cols(m); i++) {
    PyObject* s = PyUnicode_FromString(qwio_series_name(m, i, buf, sizeof buf));
    if (!s || PyList_Append(l, s)) {
      Py_XDECREF(s);
      Py_DECREF(l);
      return NULL;
    }
    Py_DECREF(s);
  }
  return l;
}

// one row as io/run.c writes it, unrounded
static void series_row(const qw_model* m, const qw_data* d, double* v) { qwio_series_row(m, d, v); }

// a row every this many steps at scenario.log_rate (as io/run.c); 1 without a rate
static uint64_t log_every(const qw_model* m) {
  if (!(m->scenario.log_rate > 0.0)) return 1;
  double ev = 1.0 / (m->scenario.log_rate * m->scenario.dt);
  return ev < 1.0 ? 1 : (ev > 1e18 ? UINT64_MAX : (uint64_t)llround(ev));
}

static uint64_t run_steps(const qw_model* m) {
  return (uint64_t)llround(m->scenario.duration / m->scenario.dt);
}

// ---------------------------------------------------------------- Sim

typedef struct {
  PyObject_HEAD
  qw_model m;
  qw_data d;
  qw_stats st;
  int level;  // act()'s command level
  int k;      // its value count
  PyTypeObject* mtype;  // the type of the model it was made from (Sim.model's)
} SimObject;

static void Sim_dealloc(SimObject* s) {
  Py_XDECREF(s->mtype);
  Py_TYPE(s)->tp_free((PyObject*)s);
}

static PyTypeObject SimType;

// the vehicle is kept between qw_step1 and qw_step2: sensed, ref_pos and ctrl_due are those
// of the coming step

// row: the time series row of the reset state (before qw_step1, as the tool logs it)
static void sim_reset_row(SimObject* s, uint64_t seed, double* row) {
  qw_reset(&s->m, &s->d, seed);
  qw_stats_init(&s->st);
  if (row) series_row(&s->m, &s->d, row);
  qw_step1(&s->m, &s->d);
}

static void sim_reset(SimObject* s, uint64_t seed) { sim_reset_row(s, seed, NULL); }

static int seed_arg(PyObject* o, uint64_t* seed) {
  if (!PyLong_Check(o) || PyBool_Check(o)) {
    PyErr_Format(PyExc_TypeError, "seed must be an int, not %s", Py_TYPE(o)->tp_name);
    return -1;
  }
  unsigned long long v = PyLong_AsUnsignedLongLong(o);
  if (v == (unsigned long long)-1 && PyErr_Occurred()) {
    PyErr_Clear();
    PyErr_SetString(PyExc_ValueError, "seed must be an integer in 0 .. 2**64-1");
    return -1;
  }
  *seed = (uint64_t)v;
  return 0;
}

static int Sim_init(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"model", "seed", NULL};
  PyObject *mo, *so = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|O", kwlist, &mo, &so)) return -1;
  uint64_t seed = 1;
  if (so && seed_arg(so, &seed)) return -1;
  if (model_arg(mo, &self->m)) return -1;
  Py_XSETREF(self->mtype, (PyTypeObject*)Py_NewRef((PyObject*)Py_TYPE(mo)));
  self->level = QW_CMD_POSITION;
  self->k = 7;
  sim_reset(self, seed);
  return 0;
}

static PyObject* Sim_reset(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"seed", NULL};
  PyObject* so = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|O", kwlist, &so)) return NULL;
  uint64_t seed = self->d.seed;
  if (so && so != Py_None && seed_arg(so, &seed)) return NULL;
  sim_reset(self, seed);
  Py_RETURN_NONE;
}

// values of a command at level into cmd->v from a Python sequence or float64 array
static int command_values(const qw_model* m, int level, PyObject* vals, qw_command* cmd) {
  int need = level_count(m, level);
  memset(cmd, 0, sizeof *cmd);
  cmd->level = (qw_cmd_level)level;
  if (PyArray_Check(vals)) {
    PyArrayObject* a = (PyArrayObject*)vals;
    if (PyArray_TYPE(a) == NPY_DOUBLE && PyArray_NDIM(a) == 1 && PyArray_IS_C_CONTIGUOUS(a)) {
      npy_intp n = PyArray_DIM(a, 0);
      if (n != need && !(level == QW_CMD_POSITION && n == 4)) goto count;
      memcpy(cmd->v, PyArray_DATA(a), (size_t)n * sizeof(double));
      return 0;
    }
  }
  {
    PyObject* seq = PySequence_Fast(vals, "");
    if (!seq) {
      PyErr_Clear();
      PyErr_Format(PyExc_TypeError, "a %s command is a sequence of %d numbers, not %s",
                   level_names[level], need, Py_TYPE(vals)->tp_name);
      return -1;
    }
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    if (n != need && !(level == QW_CMD_POSITION && n == 4)) {
      Py_DECREF(seq);
      goto count;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
      PyObject* it = PySequence_Fast_GET_ITEM(seq, i);
      double x = PyFloat_AsDouble(it);
      if (x == -1.0 && PyErr_Occurred()) {
        Py_DECREF(seq);
        return -1;
      }
      cmd->v[i] = x;
    }
    Py_DECREF(seq);
    return 0;
  }
count:
  PyErr_Format(PyExc_ValueError, "a %s command takes %d values%s", level_names[level], need,
               level == QW_CMD_POSITION ? " (or 4: no velocity feed-forward)" : "");
  return -1;
}

// a controller's answer: None (the built-in controller: 1), values at its level, or a
// (level, values) pair; 0 with cmd filled, or -1 with an exception
static int controller_answer(const qw_model* m, int level, PyObject* r, qw_command* cmd) {
  if (r == Py_None) return 1;
  if (PyTuple_Check(r) && PyTuple_GET_SIZE(r) == 2) {
    PyObject* l = PyTuple_GET_ITEM(r, 0);
    if (PyUnicode_Check(l) || (PyLong_Check(l) && !PyBool_Check(l))) {
      int lv = parse_level(l);
      if (lv < 0) return -1;
      return command_values(m, lv, PyTuple_GET_ITEM(r, 1), cmd);
    }
  }
  return command_values(m, level, r, cmd);
}

typedef struct ctl {
  PyObject* fn;  // callable(sim, t)
  int level;     // its default level
} ctl;

// ctl from a callable or an object with update(); its level attribute (default position)
static int ctl_from(PyObject* c, ctl* k) {
  k->fn = NULL;
  k->level = QW_CMD_POSITION;
  if (!c || c == Py_None) return 0;
  PyObject* lv = PyObject_GetAttrString(c, "level");
  if (lv) {
    k->level = parse_level(lv);
    Py_DECREF(lv);
    if (k->level < 0) return -1;
  } else {
    PyErr_Clear();
  }
  if (PyObject_HasAttrString(c, "update")) {
    k->fn = PyObject_GetAttrString(c, "update");
    if (!k->fn) return -1;
  } else if (PyCallable_Check(c)) {
    k->fn = Py_NewRef(c);
  } else {
    PyErr_Format(PyExc_TypeError, "a controller is a callable(sim, t) or has update(sim, t), "
                 "not %s", Py_TYPE(c)->tp_name);
    return -1;
  }
  return 0;
}

// one step; the controller k (or the model's own) at instants; row: the time series row
// after the step (before the next qw_step1). Returns the divergence code, or -100 with a
// Python exception (the run then ends with QW_DIV_COMMAND)
static int sim_step_row(SimObject* s, const ctl* k, double* row) {
  qw_data* d = &s->d;
  if (d->diverged) return d->diverged;
  int r;
  if (k && k->fn && d->ctrl_due) {
    PyObject* t = PyFloat_FromDouble(d->time);
    PyObject* res = t ? PyObject_CallFunctionObjArgs(k->fn, (PyObject*)s, t, NULL) : NULL;
    Py_XDECREF(t);
    qw_command cmd;
    int a = res ? controller_answer(&s->m, k->level, res, &cmd) : -1;
    Py_XDECREF(res);
    if (a < 0) {
      d->fault_step = d->step;
      d->fault_index = -1;
      d->diverged = QW_DIV_COMMAND;
      return -100;
    }
    r = qw_step2(&s->m, d, a == 1 ? NULL : &cmd);
  } else {
    r = qw_step2(&s->m, d, NULL);
  }
  if (row) series_row(&s->m, d, row);
  if (r) return r;
  qw_stats_add(&s->m, d, &s->st);
  qw_step1(&s->m, d);
  return 0;
}

static int sim_step(SimObject* s, const ctl* k) { return sim_step_row(s, k, NULL); }

static PyObject* Sim_step(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"n", "controller", NULL};
  long long n = 1;
  PyObject* c = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|LO", kwlist, &n, &c)) return NULL;
  if (n < 0) {
    PyErr_Format(PyExc_ValueError, "n = %lld: steps must be >= 0", n);
    return NULL;
  }
  ctl k;
  if (ctl_from(c, &k)) return NULL;
  int r = self->d.diverged;
  if (!k.fn) {
    Py_BEGIN_ALLOW_THREADS
    for (long long i = 0; i < n && !r; i++) r = sim_step(self, NULL);
    Py_END_ALLOW_THREADS
  } else {
    for (long long i = 0; i < n && !r; i++) r = sim_step(self, &k);
  }
  Py_XDECREF(k.fn);
  if (r == -100) return NULL;
  return PyLong_FromLong(r);
}

// the fast path: one step with a float64 array at self.level
static PyObject* Sim_act(SimObject* self, PyObject* a) {
  qw_data* d = &self->d;
  if (!PyArray_Check(a) || PyArray_TYPE((PyArrayObject*)a) != NPY_DOUBLE) {
    PyErr_SetString(PyExc_TypeError, "act(action): action must be a float64 numpy array");
    return NULL;
  }
  PyArrayObject* arr = (PyArrayObject*)a;
  if (PyArray_NDIM(arr) != 1 || PyArray_DIM(arr, 0) != self->k) {
    PyErr_Format(PyExc_ValueError, "act(action): a %s action has shape (%d,)",
                 level_names[self->level], self->k);
    return NULL;
  }
  if (!PyArray_IS_C_CONTIGUOUS(arr) || !PyArray_ISALIGNED(arr)) {
    PyErr_SetString(PyExc_ValueError, "act(action): action must be contiguous and aligned");
    return NULL;
  }
  if (d->diverged) return PyLong_FromLong(d->diverged);
  int r;
  if (d->ctrl_due) {
    qw_command cmd;
    cmd.level = (qw_cmd_level)self->level;
    memcpy(cmd.v, PyArray_DATA(arr), (size_t)self->k * sizeof(double));
    r = qw_step2(&self->m, d, &cmd);
  } else {
    r = qw_step2(&self->m, d, NULL);
  }
  if (!r) {
    qw_stats_add(&self->m, d, &self->st);
    qw_step1(&self->m, d);
  }
  return PyLong_FromLong(r);
}

static PyObject* Sim_run(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"seed", "controller", "every", NULL};
  PyObject *so = NULL, *c = NULL;
  long long every_in = 0;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOL", kwlist, &so, &c, &every_in)) return NULL;
  uint64_t seed = self->d.seed;
  if (so && so != Py_None && seed_arg(so, &seed)) return NULL;
  if (every_in < 0) {
    PyErr_SetString(PyExc_ValueError, "every must be >= 0 (0: at scenario.log_rate)");
    return NULL;
  }
  ctl k;
  if (ctl_from(c, &k)) return NULL;
  const qw_model* m = &self->m;
  uint64_t n = run_steps(m), every = every_in > 0 ? (uint64_t)every_in : log_every(m);
  npy_intp dims[2] = {(npy_intp)(n / every + 2), series_cols(m)};
  PyArrayObject* out = (PyArrayObject*)PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
  if (!out) {
    Py_XDECREF(k.fn);
    return NULL;
  }
  double* row = PyArray_DATA(out);
  npy_intp rows = 0;
  sim_reset_row(self, seed, row);
  rows++;
  int rc = 0;
  double t0 = qwio_now_s();
  // each step's row is written into the next free row and kept if due (or at a divergence)
  if (!k.fn) {
    Py_BEGIN_ALLOW_THREADS
    for (uint64_t i = 1; i <= n; i++) {
      rc = sim_step_row(self, NULL, row + rows * dims[1]);
      if (i % every == 0 || rc) rows++;
      if (rc) break;
    }
    Py_END_ALLOW_THREADS
  } else {
    for (uint64_t i = 1; i <= n; i++) {
      rc = sim_step_row(self, &k, row + rows * dims[1]);
      if (rc == -100) break;
      if (i % every == 0 || rc) rows++;
      if (rc) break;
    }
  }
  double wall = qwio_now_s() - t0;
  Py_XDECREF(k.fn);
  if (rc == -100) {
    Py_DECREF(out);
    return NULL;
  }
  PyArray_Dims nd = {dims, 2};
  dims[0] = rows;
  PyObject* cut = PyArray_Resize(out, &nd, 0, NPY_CORDER);
  if (!cut) {
    Py_DECREF(out);
    return NULL;
  }
  Py_DECREF(cut);
  PyObject* sum = summary_dict(m, &self->st, seed, rc, self->d.time, self->d.step);
  if (sum) PyDict_SetItemString(sum, "wall_time_s", PyFloat_FromDouble(wall));
  return Py_BuildValue("(NNNi)", series_names(m), (PyObject*)out, sum, rc);
}

static PyObject* Sim_summary(SimObject* self, PyObject* noargs) {
  (void)noargs;
  return summary_dict(&self->m, &self->st, self->d.seed, self->d.diverged, self->d.time,
                      self->d.step);
}

static PyObject* Sim_control_builtin(SimObject* self, PyObject* noargs) {
  (void)noargs;
  qw_command cmd;
  memset(&cmd, 0, sizeof cmd);
  if (qw_control_builtin(&self->m, &self->d, &cmd)) {
    PyErr_SetString(PyExc_RuntimeError, "qw_control_builtin failed");
    return NULL;
  }
  npy_intp n = level_count(&self->m, cmd.level);
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (!a) return NULL;
  memcpy(PyArray_DATA((PyArrayObject*)a), cmd.v, (size_t)n * sizeof(double));
  return Py_BuildValue("(sN)", level_names[cmd.level], a);
}

static PyObject* Sim_control_lower(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"level", "values", "to", NULL};
  PyObject *lo, *vals, *to;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "OOO", kwlist, &lo, &vals, &to)) return NULL;
  int level = parse_level(lo);
  if (level < 0) return NULL;
  int tl = parse_level(to);
  if (tl < 0) return NULL;
  if (tl > level) {
    PyErr_Format(PyExc_ValueError, "cannot lower a %s command to %s (a higher level)",
                 level_names[level], level_names[tl]);
    return NULL;
  }
  qw_command cmd, out;
  if (command_values(&self->m, level, vals, &cmd)) return NULL;
  if (qw_control_lower(&self->m, &self->d, &cmd, (qw_cmd_level)tl, &out)) {
    PyErr_SetString(PyExc_ValueError, "qw_control_lower refused the levels");
    return NULL;
  }
  npy_intp n = level_count(&self->m, tl);
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (!a) return NULL;
  memcpy(PyArray_DATA((PyArrayObject*)a), out.v, (size_t)n * sizeof(double));
  return a;
}

static PyObject* Sim_get_level(SimObject* self, void* c) {
  (void)c;
  return PyUnicode_FromString(level_names[self->level]);
}

static int Sim_set_level(SimObject* self, PyObject* v, void* c) {
  (void)c;
  if (!v) {
    PyErr_SetString(PyExc_TypeError, "level cannot be deleted");
    return -1;
  }
  int l = parse_level(v);
  if (l < 0) return -1;
  self->level = l;
  self->k = level_count(&self->m, l);
  return 0;
}

typedef struct vdef {
  size_t off;
  int n;  // -1: n_rotor
} vdef;

#define VD(name, field, n) static const vdef vd_##name = {offsetof(qw_data, field), n}
VD(state, body, 13);
VD(pos, body.pos, 3);
VD(vel, body.vel, 3);
VD(quat, body.quat, 4);
VD(rate, body.rate, 3);
VD(omega, omega, -1);
VD(euler, euler, 3);
VD(wind, wind.total, 3);
VD(wind_shear, wind.shear, 3);
VD(wind_gust, wind.gust, 3);
VD(wind_turb, wind.turb, 3);
VD(airspeed, airspeed, 3);
VD(ref_pos, ref_pos, 3);
VD(ref_vel, ref_vel, 3);
VD(u, u, 4);
VD(sensed_pos, sensed.pos, 3);
VD(sensed_vel, sensed.vel, 3);
VD(sensed_quat, sensed.quat, 4);
VD(sensed_euler, sensed.euler, 3);
VD(sensed_rate, sensed.rate, 3);
VD(sensed_accel, sensed.accel, 3);
VD(sensed_omega, sensed.omega, -1);

static PyObject* Sim_view(SimObject* self, void* closure) {
  const vdef* v = closure;
  return view1((PyObject*)self, (double*)((char*)&self->d + v->off),
               v->n < 0 ? self->m.derived.n_rotor : v->n);
}

static PyObject* Sim_get_obs(SimObject* self, void* c) {
  (void)c;
  npy_intp n = QWPY_OBS;
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (a) fill_obs(&self->d, PyArray_DATA((PyArrayObject*)a));
  return a;
}

static PyObject* Sim_get_time(SimObject* self, void* c) {
  (void)c;
  return PyFloat_FromDouble(self->d.time);
}
static PyObject* Sim_get_steps(SimObject* self, void* c) {
  (void)c;
  return PyLong_FromUnsignedLongLong(self->d.step);
}
static PyObject* Sim_get_diverged(SimObject* self, void* c) {
  (void)c;
  return PyLong_FromLong(self->d.diverged);
}
static PyObject* Sim_get_ctrl_due(SimObject* self, void* c) {
  (void)c;
  return PyBool_FromLong(self->d.ctrl_due);
}
static PyObject* Sim_get_seed(SimObject* self, void* c) {
  (void)c;
  return PyLong_FromUnsignedLongLong(self->d.seed);
}
static PyObject* Sim_get_clamped(SimObject* self, void* c) {
  (void)c;
  return PyLong_FromUnsignedLongLong(self->d.n_clamped);
}
static PyObject* Sim_get_end(SimObject* self, void* c) {
  (void)c;
  return PyLong_FromUnsignedLongLong(run_steps(&self->m));
}
static PyObject* Sim_get_model(SimObject* self, void* c) {
  (void)c;
  PyTypeObject* t = self->mtype ? self->mtype : &ModelType;
  ModelObject* mo = (ModelObject*)t->tp_alloc(t, 0);
  if (mo) mo->m = self->m;
  return (PyObject*)mo;
}

#define VIEW(name, doc) {#name, (getter)Sim_view, NULL, doc, (void*)&vd_##name}
static PyGetSetDef Sim_getset[] = {
    VIEW(state, "rigid-body state: pos (3, NED m), vel (3, m/s), quat (4, w x y z), rate (3, rad/s)"),
    VIEW(pos, "position, earth NED, m"),
    VIEW(vel, "velocity, earth NED, m/s"),
    VIEW(quat, "attitude body to earth (w, x, y, z)"),
    VIEW(rate, "body rates p, q, r, rad/s"),
    VIEW(omega, "rotor speeds applied, rad/s"),
    VIEW(euler, "roll, pitch, yaw, rad"),
    VIEW(wind, "total wind at the vehicle, earth NED, m/s"),
    VIEW(wind_shear, "mean wind (shear), m/s"),
    VIEW(wind_gust, "1-cosine gusts, m/s"),
    VIEW(wind_turb, "turbulence, m/s"),
    VIEW(airspeed, "V_e - V_w, earth NED, m/s"),
    VIEW(ref_pos, "the reference position at the coming step, m"),
    VIEW(ref_vel, "the reference velocity at the coming step, m/s"),
    VIEW(u, "thrust (N) and moments (N m) as commanded"),
    VIEW(sensed_pos, "what the controller sees: position"),
    VIEW(sensed_vel, "sensed velocity"),
    VIEW(sensed_quat, "sensed attitude"),
    VIEW(sensed_euler, "sensed roll, pitch, yaw"),
    VIEW(sensed_rate, "gyro"),
    VIEW(sensed_accel, "accelerometer (specific force, body FRD)"),
    VIEW(sensed_omega, "sensed rotor speeds"),
    {"obs", (getter)Sim_get_obs, NULL, "observation (13): position error, velocity error, quat, rates (sensed)", NULL},
    {"time", (getter)Sim_get_time, NULL, "s", NULL},
    {"steps", (getter)Sim_get_steps, NULL, "steps taken", NULL},
    {"diverged", (getter)Sim_get_diverged, NULL, "0 or a divergence code", NULL},
    {"ctrl_due", (getter)Sim_get_ctrl_due, NULL, "the coming step is a controller instant", NULL},
    {"seed", (getter)Sim_get_seed, NULL, "the seed of the last reset", NULL},
    {"n_clamped", (getter)Sim_get_clamped, NULL, "command values clamped to the limits", NULL},
    {"end_step", (getter)Sim_get_end, NULL, "steps of scenario.duration", NULL},
    {"model", (getter)Sim_get_model, NULL, "a copy of the compiled model", NULL},
    {"level", (getter)Sim_get_level, (setter)Sim_set_level, "act()'s command level", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyMethodDef Sim_methods[] = {
    {"reset", (PyCFunction)(void (*)(void))Sim_reset, METH_VARARGS | METH_KEYWORDS, "reset(seed=None)"},
    {"step", (PyCFunction)(void (*)(void))Sim_step, METH_VARARGS | METH_KEYWORDS,
     "step(n=1, controller=None) -> divergence code"},
    {"act", (PyCFunction)Sim_act, METH_O, "act(action): one step, action a float64 array at self.level"},
    {"_run", (PyCFunction)(void (*)(void))Sim_run, METH_VARARGS | METH_KEYWORDS, "the whole run"},
    {"summary", (PyCFunction)Sim_summary, METH_NOARGS, "statistics so far (summary.json)"},
    {"control_builtin", (PyCFunction)Sim_control_builtin, METH_NOARGS,
     "the model's own controller's command now: (level, values)"},
    {"control_lower", (PyCFunction)(void (*)(void))Sim_control_lower, METH_VARARGS | METH_KEYWORDS,
     "control_lower(level, values, to): close the built-in loops down to level `to`"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject SimType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "quadwind._core.Sim",
    .tp_basicsize = sizeof(SimObject),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "one vehicle flying a compiled copy of a model",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Sim_init,
    .tp_dealloc = (destructor)Sim_dealloc,
    .tp_methods = Sim_methods,
    .tp_getset = Sim_getset,
};

// ---------------------------------------------------------------- Batch

typedef struct {
  PyObject_HEAD
  int n;               // vehicles
  int n_model;
  qw_model* models;    // n_model compiled models
  int* model_of;       // n: vehicle -> model
  int share;           // the models can fly in one batched step (qw_batch_compatible)
  qw_data* data;       // n
  qw_stats* stats;     // n
  uint64_t* end;       // n: steps of each vehicle's scenario
  int threads;
  struct pool* pool;   // threads - 1 workers, started at the first step on threads
  int n_rotor;         // common rotor count (0: differs)
  // the batched step (include/quadwind/batch.h): one engine per thread over consecutive
  // vehicles, used while every vehicle is at the same step and the models share (one model, or
// models that differ only in what each vehicle may have of its own: qw_batch_compatible)
  int lanes;           // lane width asked (-1: the best; 0: never batched)
  int lanes_cap;       // QUADWIND_LANES: a cap on the best width (0: none)
  int neng;            // engines (0: none)
  qw_batch* eng[QWPY_MAX_THREADS];
  int eng_lo[QWPY_MAX_THREADS + 1];  // engine w flies vehicles [eng_lo[w], eng_lo[w + 1])
  int sync;            // the vehicles' state is in the engines (data[] and stats[] are not)
  // owned arrays, read-only to Python, filled after each step
  PyArrayObject *state, *wind, *obs, *time, *code, *ended, *seeds, *steps, *ref;
} BatchObject;

static PyTypeObject BatchType;

static void pool_free(struct pool* p);

static void eng_free(BatchObject* b) {
  for (int w = 0; w < b->neng; w++) qw_batch_free(b->eng[w]);
  b->neng = 0;
  b->sync = 0;
}

static void Batch_dealloc(BatchObject* b) {
  eng_free(b);
  pool_free(b->pool);
  PyMem_RawFree(b->models);
  PyMem_RawFree(b->model_of);
  PyMem_RawFree(b->data);
  PyMem_RawFree(b->stats);
  PyMem_RawFree(b->end);
  Py_XDECREF(b->state);
  Py_XDECREF(b->wind);
  Py_XDECREF(b->obs);
  Py_XDECREF(b->time);
  Py_XDECREF(b->code);
  Py_XDECREF(b->ended);
  Py_XDECREF(b->seeds);
  Py_XDECREF(b->steps);
  Py_XDECREF(b->ref);
  Py_TYPE(b)->tp_free((PyObject*)b);
}

// vehicle i's arrays from d
static void out_from(BatchObject* b, int i, const qw_data* d) {
  memcpy((double*)PyArray_DATA(b->state) + (size_t)i * QWPY_STATE, &d->body, sizeof d->body);
  memcpy((double*)PyArray_DATA(b->wind) + (size_t)i * 3, d->wind.total, 3 * sizeof(double));
  memcpy((double*)PyArray_DATA(b->ref) + (size_t)i * 3, d->ref_pos, 3 * sizeof(double));
  fill_obs(d, (double*)PyArray_DATA(b->obs) + (size_t)i * QWPY_OBS);
  ((double*)PyArray_DATA(b->time))[i] = d->time;
  ((int32_t*)PyArray_DATA(b->code))[i] = d->diverged;
  ((uint64_t*)PyArray_DATA(b->steps))[i] = d->step;
  ((npy_bool*)PyArray_DATA(b->ended))[i] = d->diverged != 0 || d->step >= b->end[i];
}

static void batch_out(BatchObject* b, int i) { out_from(b, i, &b->data[i]); }

// the arrays from the engines' rows (a diverged vehicle: from its state where it diverged)
static void eng_out(BatchObject* b) {
  const qw_model* m = &b->models[0];
  double* state = PyArray_DATA(b->state);
  double* wind = PyArray_DATA(b->wind);
  double* ref = PyArray_DATA(b->ref);
  double* obs = PyArray_DATA(b->obs);
  for (int w = 0; w < b->neng; w++) {
    const qw_batch* e = b->eng[w];
    double t = qw_batch_time(e), rp[3], rv[3];
    uint64_t steps = qw_batch_steps(e);
    qw_reference(&m->scenario, t, rp, rv);  // as qw_step1 leaves a vehicle's reference
    const double* row[QWPY_STATE];
    for (int k = 0; k < 3; k++) {
      row[k] = qw_batch_row(e, QW_BF_POS, k);
      row[3 + k] = qw_batch_row(e, QW_BF_VEL, k);
      row[10 + k] = qw_batch_row(e, QW_BF_RATE, k);
    }
    for (int k = 0; k < 4; k++) row[6 + k] = qw_batch_row(e, QW_BF_QUAT, k);
    const double* alive = qw_batch_row(e, QW_BF_ALIVE, 0);
    for (int j = 0, i = b->eng_lo[w]; i < b->eng_lo[w + 1]; j++, i++) {
      if (alive[j] == 0.0) {
        qw_data d;
        qw_batch_get(e, j, &d);
        out_from(b, i, &d);
        continue;
      }
      double* x = state + (size_t)i * QWPY_STATE;
      for (int k = 0; k < QWPY_STATE; k++) x[k] = row[k][j];
      for (int k = 0; k < 3; k++) {
        wind[i * 3 + k] = qw_batch_row(e, QW_BF_SHEAR, k)[j] + qw_batch_row(e, QW_BF_GUST, k)[j] +
                          qw_batch_row(e, QW_BF_TURB, k)[j];
        ref[i * 3 + k] = rp[k];
        obs[(size_t)i * QWPY_OBS + k] = x[k] - rp[k];
        obs[(size_t)i * QWPY_OBS + 3 + k] = x[3 + k] - rv[k];
        obs[(size_t)i * QWPY_OBS + 10 + k] = x[10 + k];
      }
      for (int k = 0; k < 4; k++) obs[(size_t)i * QWPY_OBS + 6 + k] = x[6 + k];
      ((double*)PyArray_DATA(b->time))[i] = t;
      ((int32_t*)PyArray_DATA(b->code))[i] = 0;
      ((uint64_t*)PyArray_DATA(b->steps))[i] = steps;
      ((npy_bool*)PyArray_DATA(b->ended))[i] = steps >= b->end[i];
    }
  }
}

// data[] and stats[] from the engines, each vehicle as the per-vehicle path leaves it
// (after qw_step1 while it flies); the engines keep flying them
static void eng_pull(BatchObject* b) {
  for (int w = 0; w < b->neng; w++)
    for (int j = 0, i = b->eng_lo[w]; i < b->eng_lo[w + 1]; j++, i++) {
      qw_batch_result r;
      qw_batch_get(b->eng[w], j, &b->data[i]);
      qw_batch_result_of(b->eng[w], j, &r);
      b->stats[i] = r.stats;
      b->data[i].diverged = r.diverged;
      if (!r.diverged) qw_step1(&b->models[b->model_of[i]], &b->data[i]);
    }
}

// from here on the per-vehicle path flies them
static void eng_leave(BatchObject* b) {
  if (!b->sync) return;
  eng_pull(b);
  b->sync = 0;
}

// (re)start the engines from seeds, every vehicle at its start; 0 without them (the
// per-vehicle path flies: lanes 0, models that cannot share a batch, no vector width, no
// memory)
static int eng_start(BatchObject* b, const uint64_t* seeds) {
  b->sync = 0;
  if (b->lanes == 0 || !b->share) return 0;
  // the best (lanes None) where no vector width runs: one by one, width 1's bits and sooner
  if (b->lanes < 0 && qw_batch_width_for(b->n, b->lanes_cap) == 1) return 0;
  int t = b->threads < b->n ? b->threads : b->n;
  if (b->neng != t) {
    eng_free(b);
    for (int w = 0; w < t; w++) {
      b->eng_lo[w] = (int)((long long)b->n * w / t);
      b->eng_lo[w + 1] = (int)((long long)b->n * (w + 1) / t);
      const int lo = b->eng_lo[w], nw = b->eng_lo[w + 1] - lo;
      const int lanes = b->lanes < 0 ? qw_batch_width_for(nw, b->lanes_cap) : b->lanes;
      if (b->n_model == 1) {
        b->eng[w] = qw_batch_new(&b->models[0], nw, lanes, NULL, 0);
      } else {  // each vehicle its own model
        const qw_model** ms = PyMem_RawMalloc((size_t)nw * sizeof *ms);
        b->eng[w] = NULL;
        if (ms) {
          for (int j = 0; j < nw; j++) ms[j] = &b->models[b->model_of[lo + j]];
          b->eng[w] = qw_batch_new_each(ms, nw, lanes, NULL, 0);
          PyMem_RawFree(ms);
        }
      }
      if (!b->eng[w]) {
        b->neng = w;
        eng_free(b);
        return 0;
      }
      b->neng = w + 1;
    }
  }
  for (int w = 0; w < b->neng; w++) qw_batch_reset(b->eng[w], seeds + b->eng_lo[w]);
  b->sync = 1;
  eng_out(b);
  return 1;
}

static void batch_reset_one(BatchObject* b, int i, uint64_t seed) {
  const qw_model* m = &b->models[b->model_of[i]];
  qw_reset(m, &b->data[i], seed);
  qw_stats_init(&b->stats[i]);
  qw_step1(m, &b->data[i]);
  ((uint64_t*)PyArray_DATA(b->seeds))[i] = seed;
  batch_out(b, i);
}

static PyArrayObject* owned(int nd, npy_intp* dims, int type) {
  PyArrayObject* a = (PyArrayObject*)PyArray_ZEROS(nd, dims, type, 0);
  if (a) PyArray_CLEARFLAGS(a, NPY_ARRAY_WRITEABLE);
  return a;
}

// seeds from an int (vehicle i gets seed + i) or an (n,) integer array; -1 with an exception
static int seeds_arg(PyObject* o, int n, uint64_t* out, int* given) {
  *given = 0;
  if (!o || o == Py_None) return 0;
  *given = 1;
  if (PyLong_Check(o) && !PyBool_Check(o)) {
    uint64_t s;
    if (seed_arg(o, &s)) return -1;
    for (int i = 0; i < n; i++) out[i] = s + (uint64_t)i;
    return 0;
  }
  if (!PyArray_Check(o) || !PyArray_ISINTEGER((PyArrayObject*)o)) {
    PyErr_SetString(PyExc_TypeError, "seeds must be an int or an integer numpy array of shape (n,)");
    return -1;
  }
  PyArrayObject* a = (PyArrayObject*)o;
  if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n) {
    PyErr_Format(PyExc_ValueError, "seeds must have shape (%d,)", n);
    return -1;
  }
  PyArrayObject* c = (PyArrayObject*)PyArray_FROM_OTF(o, NPY_UINT64, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED | NPY_ARRAY_FORCECAST);
  if (!c) return -1;
  memcpy(out, PyArray_DATA(c), (size_t)n * sizeof(uint64_t));
  Py_DECREF(c);
  return 0;
}

static int threads_arg(int t) {
  if (t < 1 || t > QWPY_MAX_THREADS) {
    PyErr_Format(PyExc_ValueError, "threads = %d must be in 1..%d", t, QWPY_MAX_THREADS);
    return -1;
  }
  return 0;
}

static int Batch_init(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"models", "n", "seeds", "threads", "lanes", NULL};
  PyObject *mo, *so = NULL, *lo = Py_None;
  int n = -1, threads = 1;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|iOiO", kwlist, &mo, &n, &so, &threads, &lo)) return -1;
  int lanes = -1;
  if (lo != Py_None) {
    long l = PyLong_Check(lo) ? PyLong_AsLong(lo) : -2;
    if (l != 0 && l != 1 && l != 2 && l != 4 && l != 8) {
      PyErr_SetString(PyExc_ValueError, "lanes must be None (the best), 0 (no batched step), 1, 2, 4 or 8");
      return -1;
    }
    if (l > 0 && !(qw_batch_widths() & (1 << l))) {
      PyErr_Format(PyExc_ValueError, "lanes = %ld: this processor does not run that width", l);
      return -1;
    }
    lanes = (int)l;
  } else {
    const char* env = getenv("QUADWIND_LANES");  // a cap on the lane width; 0: none
    if (env && *env && atoi(env) <= 0) lanes = 0;
    self->lanes_cap = env && *env ? atoi(env) : 0;
  }
  if (self->data) {
    PyErr_SetString(PyExc_RuntimeError, "Batch is already initialised");
    return -1;
  }
  if (threads_arg(threads)) return -1;
  PyObject* list = NULL;
  int n_model;
  if (Model_Check(mo)) {
    if (n < 1) {
      PyErr_SetString(PyExc_ValueError, "Batch(model, n): n must be >= 1");
      return -1;
    }
    n_model = 1;
  } else {
    list = PySequence_Fast(mo, "");
    if (!list) {
      PyErr_Clear();
      PyErr_SetString(PyExc_TypeError, "Batch(models): a Model, or a sequence of Models (one per vehicle)");
      return -1;
    }
    n_model = (int)PySequence_Fast_GET_SIZE(list);
    if (n_model < 1 || (n >= 0 && n != n_model)) {
      PyErr_Format(PyExc_ValueError, "Batch: %d models for n = %d vehicles", n_model, n);
      Py_DECREF(list);
      return -1;
    }
    n = n_model;
  }
  self->n = n;
  self->n_model = n_model;
  self->threads = threads;
  self->lanes = lanes;
  self->models = PyMem_RawCalloc((size_t)n_model, sizeof(qw_model));
  self->model_of = PyMem_RawCalloc((size_t)n, sizeof(int));
  self->data = PyMem_RawCalloc((size_t)n, sizeof(qw_data));
  self->stats = PyMem_RawCalloc((size_t)n, sizeof(qw_stats));
  self->end = PyMem_RawCalloc((size_t)n, sizeof(uint64_t));
  if (!self->models || !self->model_of || !self->data || !self->stats || !self->end) {
    Py_XDECREF(list);
    PyErr_NoMemory();
    return -1;
  }
  for (int k = 0; k < n_model; k++) {
    PyObject* o = list ? PySequence_Fast_GET_ITEM(list, k) : mo;
    // the same Model object as the vehicle before (qw.sweep's seeds of a point): one model
    self->model_of[k] = k > 0 && list && o == PySequence_Fast_GET_ITEM(list, k - 1) ? self->model_of[k - 1] : k;
    if (self->model_of[k] != k) continue;
    if (model_arg(o, &self->models[k])) {
      if (list) {
        PyObject *t, *v, *tb;
        PyErr_Fetch(&t, &v, &tb);
        PyErr_Format(t, "models[%d]: %S", k, v);
        Py_XDECREF(t);
        Py_XDECREF(v);
        Py_XDECREF(tb);
      }
      Py_XDECREF(list);
      return -1;
    }
  }
  Py_XDECREF(list);
  self->n_rotor = self->models[0].derived.n_rotor;
  for (int i = 0; i < n; i++) {
    if (n_model == 1) self->model_of[i] = 0;
    self->end[i] = run_steps(&self->models[self->model_of[i]]);
    if (self->models[self->model_of[i]].derived.n_rotor != self->n_rotor) self->n_rotor = 0;
  }
  self->share = 1;
  for (int k = 1; k < n_model && self->share; k++)
    if (self->model_of[k] == k) self->share = qw_batch_compatible(&self->models[0], &self->models[k]);
  npy_intp d2[2] = {n, QWPY_STATE}, d1 = n;
  self->state = owned(2, d2, NPY_DOUBLE);
  d2[1] = 3;
  self->wind = owned(2, d2, NPY_DOUBLE);
  self->ref = owned(2, d2, NPY_DOUBLE);
  d2[1] = QWPY_OBS;
  self->obs = owned(2, d2, NPY_DOUBLE);
  self->time = owned(1, &d1, NPY_DOUBLE);
  self->code = owned(1, &d1, NPY_INT32);
  self->ended = owned(1, &d1, NPY_BOOL);
  self->seeds = owned(1, &d1, NPY_UINT64);
  self->steps = owned(1, &d1, NPY_UINT64);
  if (!self->state || !self->wind || !self->ref || !self->obs || !self->time || !self->code ||
      !self->ended || !self->seeds || !self->steps)
    return -1;
  uint64_t* seeds = PyMem_RawMalloc((size_t)n * sizeof(uint64_t));
  if (!seeds) {
    PyErr_NoMemory();
    return -1;
  }
  int given;
  for (int i = 0; i < n; i++) seeds[i] = 1 + (uint64_t)i;
  if (seeds_arg(so, n, seeds, &given)) {
    PyMem_RawFree(seeds);
    return -1;
  }
  for (int i = 0; i < n; i++) batch_reset_one(self, i, seeds[i]);
  eng_start(self, seeds);
  PyMem_RawFree(seeds);
  return 0;
}

// a job of one thread: vehicles [lo, hi) for nsteps steps
typedef struct job {
  BatchObject* b;
  int lo, hi;
  long long nsteps;
  const double* act;  // n x k, or NULL: the models' own controllers
  int level, k;
  int eng;            // -1, or the engine that flies [lo, hi)
} job;

static void* job_run(void* arg) {
  job* j = arg;
  BatchObject* b = j->b;
  if (j->eng >= 0) {
    qw_batch* e = b->eng[j->eng];
    const uint64_t end = b->end[j->lo];  // one model: one end
    const double* act = j->act ? j->act + (size_t)j->lo * (size_t)j->k : NULL;
    for (long long s = 0; s < j->nsteps && qw_batch_steps(e) < end; s++)
      if ((act ? qw_batch_step_cmd(e, (qw_cmd_level)j->level, act, (size_t)j->k) : qw_batch_step(e)) == 0)
        break;
    return NULL;
  }
  for (int i = j->lo; i < j->hi; i++) {
    const qw_model* m = &b->models[b->model_of[i]];
    qw_data* d = &b->data[i];
    qw_stats* st = &b->stats[i];
    qw_command cmd, *cp = NULL;
    if (j->act) {
      memset(&cmd, 0, sizeof cmd);
      cmd.level = (qw_cmd_level)j->level;
      memcpy(cmd.v, j->act + (size_t)i * (size_t)j->k, (size_t)j->k * sizeof(double));
      cp = &cmd;
    }
    const uint64_t end = b->end[i];
    for (long long s = 0; s < j->nsteps; s++) {
      if (d->diverged || d->step >= end) break;
      if (qw_step2(m, d, cp)) break;
      qw_stats_add(m, d, st);
      qw_step1(m, d);
    }
    batch_out(b, i);
  }
  return NULL;
}

// the batch's workers: they wait for a generation of jobs, run theirs, and report
typedef struct pool {
  int nw;  // workers; worker w runs jobs[w + 1] (the calling thread runs jobs[0])
  pthread_t th[QWPY_MAX_THREADS];
  int started;
  pthread_mutex_t mu;
  pthread_cond_t go, done;
  uint64_t gen;
  int pending, quit;
  pid_t pid;  // the process that started the workers (a fork's child has none)
  job jobs[QWPY_MAX_THREADS];
  struct warg {
    struct pool* p;
    int w;
  } args[QWPY_MAX_THREADS];
} pool;

static void* worker(void* arg) {
  struct warg* a = arg;
  pool* p = a->p;
  uint64_t seen = 0;
  pthread_mutex_lock(&p->mu);
  for (;;) {
    while (p->gen == seen && !p->quit) pthread_cond_wait(&p->go, &p->mu);
    if (p->quit) break;
    seen = p->gen;
    pthread_mutex_unlock(&p->mu);
    job_run(&p->jobs[a->w + 1]);
    pthread_mutex_lock(&p->mu);
    if (--p->pending == 0) pthread_cond_signal(&p->done);
  }
  pthread_mutex_unlock(&p->mu);
  return NULL;
}

static void pool_free(pool* p) {
  if (!p) return;
  pthread_mutex_lock(&p->mu);
  p->quit = 1;
  pthread_cond_broadcast(&p->go);
  pthread_mutex_unlock(&p->mu);
  for (int w = 0; w < p->started; w++) pthread_join(p->th[w], NULL);
  pthread_mutex_destroy(&p->mu);
  pthread_cond_destroy(&p->go);
  pthread_cond_destroy(&p->done);
  PyMem_RawFree(p);
}

// nw workers, or NULL (then the caller runs every job itself)
static pool* pool_new(int nw) {
  pool* p = PyMem_RawCalloc(1, sizeof *p);
  if (!p) return NULL;
  p->nw = nw;
  p->pid = getpid();
  pthread_mutex_init(&p->mu, NULL);
  pthread_cond_init(&p->go, NULL);
  pthread_cond_init(&p->done, NULL);
  for (int w = 0; w < nw; w++) {
    p->args[w] = (struct warg){p, w};
    if (pthread_create(&p->th[w], NULL, worker, &p->args[w])) {
      pool_free(p);
      return NULL;
    }
    p->started = w + 1;
  }
  return p;
}

// step every live vehicle nsteps times on the batch's threads (GIL released). Each vehicle
// is stepped by one thread alone, in the same order of calls: the results do not depend
// on the thread count.
static int batch_go(BatchObject* b, long long nsteps, const double* act, int level, int k) {
  int t = b->threads < b->n ? b->threads : b->n;
  if (b->pool && b->pool->pid != getpid()) b->pool = NULL;  // forked: its workers are not here
  if (t > 1 && (!b->pool || b->pool->nw != t - 1)) {
    pool_free(b->pool);
    b->pool = pool_new(t - 1);
  }
  pool* p = t > 1 ? b->pool : NULL;
  job local[1];
  job* jobs = p ? p->jobs : local;
  if (!p) t = 1;
  if (b->sync && b->neng != t) eng_leave(b);  // engines of another thread count: one by one
  for (int w = 0; w < t; w++)
    jobs[w] = b->sync ? (job){b, b->eng_lo[w], b->eng_lo[w + 1], nsteps, act, level, k, w}
                      : (job){b, (int)((long long)b->n * w / t), (int)((long long)b->n * (w + 1) / t),
                              nsteps, act, level, k, -1};
  Py_BEGIN_ALLOW_THREADS
  if (p) {
    pthread_mutex_lock(&p->mu);
    p->pending = p->nw;
    p->gen++;
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
  }
  job_run(&jobs[0]);
  if (p) {
    pthread_mutex_lock(&p->mu);
    while (p->pending > 0) pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
  }
  Py_END_ALLOW_THREADS
  if (b->sync) eng_out(b);
  return 0;
}

static PyObject* Batch_step(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"actions", "level", "n", NULL};
  PyObject *ao = Py_None, *lo = NULL;
  long long n = 1;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOL", kwlist, &ao, &lo, &n)) return NULL;
  if (n < 0) {
    PyErr_Format(PyExc_ValueError, "n = %lld: steps must be >= 0", n);
    return NULL;
  }
  const double* act = NULL;
  int level = QW_CMD_POSITION, k = 0;
  if (ao != Py_None) {
    if (!lo) {
      PyErr_SetString(PyExc_TypeError, "step(actions, level): give the actions' command level");
      return NULL;
    }
    level = parse_level(lo);
    if (level < 0) return NULL;
    if (level == QW_CMD_ROTOR && self->n_rotor == 0) {
      PyErr_SetString(PyExc_ValueError, "rotor-level actions need one rotor count in the batch");
      return NULL;
    }
    k = level_count(&self->models[0], level);
    PyArrayObject* a = want_f64(ao, 2, "actions");
    if (!a) return NULL;
    if (PyArray_DIM(a, 0) != self->n || PyArray_DIM(a, 1) != k) {
      PyErr_Format(PyExc_ValueError, "actions at level %s must have shape (%d, %d), not (%zd, %zd)",
                   level_names[level], self->n, k, (Py_ssize_t)PyArray_DIM(a, 0),
                   (Py_ssize_t)PyArray_DIM(a, 1));
      return NULL;
    }
    act = PyArray_DATA(a);
  } else if (lo && lo != Py_None) {
    PyErr_SetString(PyExc_TypeError, "step(level=...) without actions");
    return NULL;
  }
  batch_go(self, n, act, level, k);
  return Py_NewRef((PyObject*)self->code);
}

// run every vehicle to its end (or divergence) on the models' own controllers
static PyObject* Batch_run(BatchObject* self, PyObject* noargs) {
  (void)noargs;
  long long most = 0;
  for (int i = 0; i < self->n; i++) {
    uint64_t e = self->end[i];
    if ((long long)e > most) most = (long long)e;
  }
  batch_go(self, most, NULL, 0, 0);
  Py_RETURN_NONE;
}

static PyObject* Batch_reset(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"mask", "seeds", NULL};
  PyObject *mo = Py_None, *so = Py_None;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OO", kwlist, &mo, &so)) return NULL;
  const npy_bool* mask = NULL;
  if (mo != Py_None) {
    if (!PyArray_Check(mo) || PyArray_TYPE((PyArrayObject*)mo) != NPY_BOOL) {
      PyErr_SetString(PyExc_TypeError, "mask must be a numpy bool array of shape (n,)");
      return NULL;
    }
    PyArrayObject* a = (PyArrayObject*)mo;
    if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != self->n) {
      PyErr_Format(PyExc_ValueError, "mask must have shape (%d,)", self->n);
      return NULL;
    }
    if (!PyArray_IS_C_CONTIGUOUS(a)) {
      PyErr_SetString(PyExc_ValueError, "mask must be C-contiguous");
      return NULL;
    }
    mask = PyArray_DATA(a);
  }
  uint64_t* seeds = PyMem_RawMalloc((size_t)self->n * sizeof(uint64_t));
  if (!seeds) return PyErr_NoMemory();
  memcpy(seeds, PyArray_DATA(self->seeds), (size_t)self->n * sizeof(uint64_t));
  int given;
  if (seeds_arg(so, self->n, seeds, &given)) {
    PyMem_RawFree(seeds);
    return NULL;
  }
  int all = 1;
  for (int i = 0; mask && i < self->n; i++) all &= mask[i] != 0;
  if (!all) eng_leave(self);  // some vehicles only: they leave the lockstep
  for (int i = 0; i < self->n; i++)
    if (!mask || mask[i]) batch_reset_one(self, i, seeds[i]);
  if (all) eng_start(self, seeds);
  PyMem_RawFree(seeds);
  Py_RETURN_NONE;
}

// the statistics of every vehicle as arrays (the runs table of a sweep)
static PyObject* Batch_table(BatchObject* self, PyObject* noargs) {
  (void)noargs;
  if (self->sync) eng_pull(self);
  int n = self->n;
  npy_intp d1 = n, d2[2] = {n, 3};
  PyArrayObject* std = (PyArrayObject*)PyArray_ZEROS(2, d2, NPY_DOUBLE, 0);
  PyArrayObject* mean = (PyArrayObject*)PyArray_ZEROS(2, d2, NPY_DOUBLE, 0);
  PyArrayObject* am = (PyArrayObject*)PyArray_ZEROS(2, d2, NPY_DOUBLE, 0);
  PyArrayObject* as = (PyArrayObject*)PyArray_ZEROS(2, d2, NPY_DOUBLE, 0);
  PyArrayObject* mx = (PyArrayObject*)PyArray_ZEROS(1, &d1, NPY_DOUBLE, 0);
  PyArrayObject* ns = (PyArrayObject*)PyArray_ZEROS(1, &d1, NPY_DOUBLE, 0);
  if (!std || !mean || !am || !as || !mx || !ns) {
    Py_XDECREF(std);
    Py_XDECREF(mean);
    Py_XDECREF(am);
    Py_XDECREF(as);
    Py_XDECREF(mx);
    Py_XDECREF(ns);
    return NULL;
  }
  for (int i = 0; i < n; i++) {
    const qw_stats* s = &self->stats[i];
    for (int a = 0; a < 3; a++) {
      ((double*)PyArray_DATA(std))[i * 3 + a] = qw_stat_std(&s->pos_err[a]);
      ((double*)PyArray_DATA(mean))[i * 3 + a] = s->pos_err[a].n > 0 ? s->pos_err[a].mean : NAN;
      ((double*)PyArray_DATA(am))[i * 3 + a] = s->euler[a].n > 0 ? s->euler[a].mean * QWIO_DEG : NAN;
      ((double*)PyArray_DATA(as))[i * 3 + a] = qw_stat_std(&s->euler[a]) * QWIO_DEG;
    }
    ((double*)PyArray_DATA(mx))[i] = s->err_norm.n > 0 ? s->err_norm.max : NAN;
    ((double*)PyArray_DATA(ns))[i] = s->err_norm.n;
  }
  PyObject* code = PyArray_NewCopy(self->code, NPY_CORDER);
  PyObject* t = PyArray_NewCopy(self->time, NPY_CORDER);
  PyObject* seeds = PyArray_NewCopy(self->seeds, NPY_CORDER);
  return Py_BuildValue("{s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:N}", "seed", seeds, "position_std_m",
                       std, "position_mean_error_m", mean, "max_position_error_m", mx,
                       "attitude_mean_deg", am, "attitude_std_deg", as, "samples", ns, "diverged",
                       code, "t_end_s", t);
}

static PyObject* Batch_summary(BatchObject* self, PyObject* args) {
  int i;
  if (!PyArg_ParseTuple(args, "i", &i)) return NULL;
  if (i < 0 || i >= self->n) {
    PyErr_Format(PyExc_IndexError, "vehicle %d out of range 0..%d", i, self->n - 1);
    return NULL;
  }
  if (self->sync) eng_pull(self);
  const qw_data* d = &self->data[i];
  return summary_dict(&self->models[self->model_of[i]], &self->stats[i], d->seed, d->diverged,
                      d->time, d->step);
}

static PyObject* Batch_get_arr(BatchObject* self, void* closure) {
  PyArrayObject* a = *(PyArrayObject**)((char*)self + (size_t)closure);
  return Py_NewRef((PyObject*)a);
}

static PyObject* Batch_get_n(BatchObject* self, void* c) {
  (void)c;
  return PyLong_FromLong(self->n);
}

static PyObject* Batch_get_threads(BatchObject* self, void* c) {
  (void)c;
  return PyLong_FromLong(self->threads);
}

static int Batch_set_threads(BatchObject* self, PyObject* v, void* c) {
  (void)c;
  if (!v || !PyLong_Check(v)) {
    PyErr_SetString(PyExc_TypeError, "threads must be an int");
    return -1;
  }
  long t = PyLong_AsLong(v);
  if (t == -1 && PyErr_Occurred()) return -1;
  if (threads_arg((int)(t > QWPY_MAX_THREADS ? QWPY_MAX_THREADS + 1 : t))) return -1;
  self->threads = (int)t;
  return 0;
}

static PyObject* Batch_get_lanes(BatchObject* self, void* c) {
  (void)c;
  return PyLong_FromLong(self->sync && self->neng > 0 ? qw_batch_width(self->eng[0]) : 0);
}

static PyObject* Batch_get_end(BatchObject* self, void* c) {
  (void)c;
  npy_intp n = self->n;
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_UINT64);
  if (a) memcpy(PyArray_DATA((PyArrayObject*)a), self->end, (size_t)n * sizeof(uint64_t));
  return a;
}

#define BARR(name, doc) {#name, (getter)Batch_get_arr, NULL, doc, (void*)offsetof(BatchObject, name)}
static PyGetSetDef Batch_getset[] = {
    BARR(state, "(n, 13) float64: pos, vel, quat, rate of each vehicle (read-only, updated in place)"),
    BARR(wind, "(n, 3) total wind at each vehicle, earth NED, m/s"),
    BARR(obs, "(n, 13) observations: position error, velocity error, quat, rates (sensed)"),
    BARR(ref, "(n, 3) the reference position at the coming step"),
    BARR(time, "(n,) s"),
    BARR(code, "(n,) int32 divergence codes (0: flying)"),
    BARR(ended, "(n,) bool: diverged or at the scenario's end"),
    BARR(seeds, "(n,) uint64 seeds of the last reset"),
    BARR(steps, "(n,) uint64 steps taken"),
    {"n", (getter)Batch_get_n, NULL, "vehicles", NULL},
    {"end_step", (getter)Batch_get_end, NULL, "(n,) steps of each scenario", NULL},
    {"threads", (getter)Batch_get_threads, (setter)Batch_set_threads, "threads stepping", NULL},
    {"lanes", (getter)Batch_get_lanes, NULL, "lane width of the batched step in use (0: vehicle by vehicle)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyMethodDef Batch_methods[] = {
    {"step", (PyCFunction)(void (*)(void))Batch_step, METH_VARARGS | METH_KEYWORDS,
     "step(actions=None, level=None, n=1) -> codes"},
    {"run", (PyCFunction)Batch_run, METH_NOARGS, "fly every vehicle to its end"},
    {"reset", (PyCFunction)(void (*)(void))Batch_reset, METH_VARARGS | METH_KEYWORDS,
     "reset(mask=None, seeds=None)"},
    {"_table", (PyCFunction)Batch_table, METH_NOARGS, "statistics of every vehicle"},
    {"summary", (PyCFunction)Batch_summary, METH_VARARGS, "summary(i): vehicle i's summary.json"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject BatchType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "quadwind._core.Batch",
    .tp_basicsize = sizeof(BatchObject),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "N vehicles stepped in C on threads",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Batch_init,
    .tp_dealloc = (destructor)Batch_dealloc,
    .tp_methods = Batch_methods,
    .tp_getset = Batch_getset,
};

// ---------------------------------------------------------------- the wind alone (quadwind wind)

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

static int vec3_arg(PyObject* o, double v[3], const char* what) {
  if (!o || o == Py_None) return 0;
  PyObject* seq = PySequence_Fast(o, "");
  if (!seq) {
    PyErr_Clear();
    PyErr_Format(PyExc_TypeError, "%s must be 3 numbers", what);
    return -1;
  }
  if (PySequence_Fast_GET_SIZE(seq) != 3) {
    Py_DECREF(seq);
    PyErr_Format(PyExc_ValueError, "%s must be 3 numbers", what);
    return -1;
  }
  for (int i = 0; i < 3; i++) {
    v[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
    if (v[i] == -1.0 && PyErr_Occurred()) {
      Py_DECREF(seq);
      return -1;
    }
    if (!isfinite(v[i])) {
      Py_DECREF(seq);
      PyErr_Format(PyExc_ValueError, "%s must be finite", what);
      return -1;
    }
  }
  Py_DECREF(seq);
  return 1;
}

static PyObject* py_wind(PyObject* self, PyObject* args, PyObject* kw) {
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
  if (so && so != Py_None && seed_arg(so, &seed)) return NULL;
  double at[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
  int has_at = vec3_arg(ato, at, "at");
  if (has_at < 0 || vec3_arg(velo, vel, "vel") < 0) return NULL;
  if (!isnan(duration) && !(duration > 0.0 && isfinite(duration))) {
    PyErr_Format(PyExc_ValueError, "duration = %g must be > 0 s", duration);
    return NULL;
  }
  if (!isnan(dt) && !(dt > 0.0 && isfinite(dt))) {
    PyErr_Format(PyExc_ValueError, "dt = %g must be > 0 s", dt);
    return NULL;
  }
  if (!isnan(rate) && !(rate >= 0.0 && isfinite(rate))) {
    PyErr_Format(PyExc_ValueError, "rate = %g must be >= 0 Hz", rate);
    return NULL;
  }
  qwio_wind_path p = {0, NULL, NULL, NULL};
  PyArrayObject *pt = NULL, *pp = NULL, *pv = NULL;
  double* vbuf = NULL;
  if (pto != Py_None) {
    if (has_at || (velo && velo != Py_None)) {
      PyErr_SetString(PyExc_ValueError, "path and at/vel exclude each other");
      return NULL;
    }
    if (!(pt = want_f64(pto, 1, "path_t")) || !(pp = want_f64(ppo, 2, "path_pos"))) return NULL;
    npy_intp n = PyArray_DIM(pt, 0);
    if (n < 1 || PyArray_DIM(pp, 0) != n || PyArray_DIM(pp, 1) != 3) {
      PyErr_SetString(PyExc_ValueError, "path_pos must have shape (len(path_t), 3), path_t at least one row");
      return NULL;
    }
    p.n = (int)n;
    p.t = PyArray_DATA(pt);
    p.p = (const double(*)[3])PyArray_DATA(pp);
    for (int r = 0; r < p.n; r++)
      if (!isfinite(p.t[r]) || (r > 0 && !(p.t[r] > p.t[r - 1]))) {
        PyErr_SetString(PyExc_ValueError, "path_t must be finite and increase");
        return NULL;
      }
    if (pvo != Py_None) {
      if (!(pv = want_f64(pvo, 2, "path_vel"))) return NULL;
      if (PyArray_DIM(pv, 0) != n || PyArray_DIM(pv, 1) != 3) {
        PyErr_SetString(PyExc_ValueError, "path_vel must have shape (len(path_t), 3)");
        return NULL;
      }
      p.v = (const double(*)[3])PyArray_DATA(pv);
    } else {  // central differences, as cmd_wind.c
      vbuf = PyMem_RawMalloc((size_t)n * 3 * sizeof(double));
      if (!vbuf) return PyErr_NoMemory();
      for (int r = 0; r < p.n; r++) {
        int a = r > 0 ? r - 1 : r, b = r + 1 < p.n ? r + 1 : r;
        for (int i = 0; i < 3; i++)
          vbuf[3 * r + i] = b > a ? (p.p[b][i] - p.p[a][i]) / (p.t[b] - p.t[a]) : 0.0;
      }
      p.v = (const double(*)[3])vbuf;
    }
  }
  qw_model m = ((ModelObject*)mo)->m;
  if (dt > 0.0) m.scenario.dt = dt;
  if (duration > 0.0)
    m.scenario.duration = duration;
  else if (p.n && p.t[p.n - 1] < m.scenario.duration)
    m.scenario.duration = p.t[p.n - 1];
  if (rate >= 0.0) m.scenario.log_rate = rate;
  m.scenario.stats_t0 = m.scenario.stats_t1 = 0.0;
  if (m.scenario.log_rate * m.scenario.dt > 1.0) m.scenario.log_rate = 0.0;
  if (compile_model(&m)) {
    PyMem_RawFree(vbuf);
    return NULL;
  }
  double pos[3], v0[3];
  int hint = 0;
  if (p.n) {
    qwio_wind_path_at(&p, 0.0, &hint, pos, v0);
  } else {
    for (int i = 0; i < 3; i++) {
      pos[i] = has_at ? at[i] : m.scenario.init_pos[i];
      v0[i] = vel[i];
    }
  }
  for (int i = 0; i < 3; i++) {
    m.scenario.init_pos[i] = pos[i];
    m.scenario.init_vel[i] = v0[i];
  }
  uint64_t n = run_steps(&m);
  uint64_t every = m.scenario.log_rate > 0.0 ? (uint64_t)llround(1.0 / (m.scenario.log_rate * m.scenario.dt)) : 1;
  if (every < 1) every = 1;
  npy_intp dims[2] = {(npy_intp)(n / every + 1), QWIO_WIND_COLS};
  PyArrayObject* out = (PyArrayObject*)PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
  qw_data* d = PyMem_RawMalloc(sizeof *d);
  if (!out || !d) {
    Py_XDECREF(out);
    PyMem_RawFree(d);
    PyMem_RawFree(vbuf);
    return PyErr_NoMemory();
  }
  wind_rows rows = {PyArray_DATA(out), 0, dims[0]};
  Py_BEGIN_ALLOW_THREADS
  qwio_wind_fly(&m, &p, seed, d, take_wind_row, &rows);
  Py_END_ALLOW_THREADS
  PyMem_RawFree(d);
  PyMem_RawFree(vbuf);
  PyObject* names = PyList_New(QWIO_WIND_COLS);
  if (!names) {
    Py_DECREF(out);
    return NULL;
  }
  for (int i = 0; i < QWIO_WIND_COLS; i++) PyList_SET_ITEM(names, i, PyUnicode_FromString(qwio_wind_name(i)));
  return Py_BuildValue("(NN)", names, (PyObject*)out);
}

// ---------------------------------------------------------------- module

static PyObject* param_info(const qw_param* p) {
  static const char* const tn[] = {"double", "angle", "int", "bool", "enum", "flags"};
  PyObject* names;
  if (p->names) {
    names = PyList_New(0);
    for (int i = 0; p->names[i]; i++) {
      PyObject* s = PyUnicode_FromString(p->names[i]);
      PyList_Append(names, s);
      Py_XDECREF(s);
    }
  } else {
    names = Py_NewRef(Py_None);
  }
  return Py_BuildValue("{s:s,s:s,s:i,s:s,s:d,s:d,s:O,s:N,s:s}", "key", p->key, "type", tn[p->type],
                       "count", p->count, "unit", p->unit, "lo", p->lo, "hi", p->hi, "lo_open",
                       p->lo_open ? Py_True : Py_False, "names", names, "help", p->help);
}

static PyObject* py_params(PyObject* self, PyObject* noargs) {
  (void)self;
  (void)noargs;
  int n;
  const qw_param* t = qw_params(&n);
  PyObject* l = PyList_New(n);
  if (!l) return NULL;
  for (int i = 0; i < n; i++) PyList_SET_ITEM(l, i, param_info(&t[i]));
  return l;
}

static PyObject* py_divergence_name(PyObject* self, PyObject* arg) {
  (void)self;
  long c = PyLong_AsLong(arg);
  if (c == -1 && PyErr_Occurred()) return NULL;
  return PyUnicode_FromString(qw_divergence_name((int)c));
}

static PyObject* py_set_aero_case(PyObject* self, PyObject* args) {
  (void)self;
  PyObject* mo;
  const char* name;
  if (!PyArg_ParseTuple(args, "Os", &mo, &name)) return NULL;
  if (!Model_Check(mo)) {
    PyErr_SetString(PyExc_TypeError, "expected a quadwind.Model");
    return NULL;
  }
  qw_model* m = &((ModelObject*)mo)->m;
  if (qw_aero_set_case(&m->aero, name)) {
    PyErr_Format(PyExc_ValueError, "aero case '%s': expected none, flapping, drag or both", name);
    return NULL;
  }
  m->derived.compiled = 0;
  Py_RETURN_NONE;
}

static PyObject* py_aero_case(PyObject* self, PyObject* mo) {
  (void)self;
  if (!Model_Check(mo)) {
    PyErr_SetString(PyExc_TypeError, "expected a quadwind.Model");
    return NULL;
  }
  return PyUnicode_FromString(qw_aero_case_name(&((ModelObject*)mo)->m.aero));
}

static PyMethodDef module_methods[] = {
    {"params", py_params, METH_NOARGS, "the parameter table"},
    {"divergence_name", py_divergence_name, METH_O, "describe a divergence code"},
    {"wind", (PyCFunction)(void (*)(void))py_wind, METH_VARARGS | METH_KEYWORDS,
     "the wind alone: (columns, rows) as quadwind wind writes"},
    {"set_aero_case", py_set_aero_case, METH_VARARGS, "set_aero_case(model, name)"},
    {"aero_case", py_aero_case, METH_O, "aero_case(model) -> name"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_core",
                                    "quadwind's C library (docs/python.md)", -1, module_methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__core(void) {
  import_array();
  if (PyType_Ready(&ModelType) < 0 || PyType_Ready(&SimType) < 0 || PyType_Ready(&BatchType) < 0)
    return NULL;
  PyObject* mod = PyModule_Create(&module);
  if (!mod) return NULL;
  Py_INCREF(&ModelType);
  PyModule_AddObject(mod, "Model", (PyObject*)&ModelType);
  Py_INCREF(&SimType);
  PyModule_AddObject(mod, "Sim", (PyObject*)&SimType);
  Py_INCREF(&BatchType);
  PyModule_AddObject(mod, "Batch", (PyObject*)&BatchType);
  PyModule_AddStringConstant(mod, "version", QW_VERSION_STRING);
  PyModule_AddIntConstant(mod, "OBS_SIZE", QWPY_OBS);
  PyObject* lv = PyTuple_New(QW_CMD_LEVELS);
  for (int i = 0; i < QW_CMD_LEVELS; i++) PyTuple_SET_ITEM(lv, i, PyUnicode_FromString(level_names[i]));
  PyModule_AddObject(mod, "LEVELS", lv);
  PyModule_AddIntConstant(mod, "DIV_NONFINITE", QW_DIV_NONFINITE);
  PyModule_AddIntConstant(mod, "DIV_TILT", QW_DIV_TILT);
  PyModule_AddIntConstant(mod, "DIV_POSITION", QW_DIV_POSITION);
  PyModule_AddIntConstant(mod, "DIV_RATE", QW_DIV_RATE);
  PyModule_AddIntConstant(mod, "DIV_GROUND", QW_DIV_GROUND);
  PyModule_AddIntConstant(mod, "DIV_COMMAND", QW_DIV_COMMAND);
  return mod;
}
