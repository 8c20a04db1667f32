// quadwind._core: arguments and arrays, as every object takes them (qwpy.h).
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "qwpy.h"

PyObject* qwpy_value_error(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  PyErr_SetString(PyExc_ValueError, buf);
  return NULL;
}

int qwpy_seed(PyObject* o, const char* what, uint64_t* seed) {
  // an int, or what has an integer's index (numpy's integers); not a bool or a float
  if (PyBool_Check(o) || !PyIndex_Check(o)) {
    PyErr_Format(PyExc_TypeError, "%s must be an int, not %s", what, Py_TYPE(o)->tp_name);
    return -1;
  }
  PyObject* i = PyNumber_Index(o);
  if (!i) return -1;
  unsigned long long v = PyLong_AsUnsignedLongLong(i);
  Py_DECREF(i);
  if (v == (unsigned long long)-1 && PyErr_Occurred()) {
    PyErr_Clear();
    PyErr_Format(PyExc_ValueError, "%s must be an integer in 0 .. 2**64-1", what);
    return -1;
  }
  *seed = (uint64_t)v;
  return 0;
}

// the seeds of an integer array of n, negative ones refused
static int seeds_of_array(PyArrayObject* a, int n, uint64_t* out) {
  if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n) {
    PyErr_Format(PyExc_ValueError, "seeds must have shape (%d,)", n);
    return -1;
  }
  const int type = PyArray_ISSIGNED(a) ? NPY_INT64 : NPY_UINT64;
  PyArrayObject* c = (PyArrayObject*)PyArray_FROM_OTF((PyObject*)a, type,
                                                      NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED);
  if (!c) return -1;
  if (type == NPY_INT64) {
    const int64_t* v = PyArray_DATA(c);
    for (int i = 0; i < n; i++)
      if (v[i] < 0) {
        Py_DECREF(c);
        PyErr_Format(PyExc_ValueError, "seeds[%d] = %lld: a seed is an integer in 0 .. 2**64-1", i,
                     (long long)v[i]);
        return -1;
      }
  }
  memcpy(out, PyArray_DATA(c), (size_t)n * sizeof(uint64_t));
  Py_DECREF(c);
  return 0;
}

int qwpy_seeds(PyObject* o, int n, uint64_t* out) {
  if (!o || o == Py_None) return 0;
  if (!PyArray_Check(o) && !PySequence_Check(o)) {  // one seed: s, s + 1, ...
    uint64_t s;
    if (qwpy_seed(o, "seeds", &s)) return -1;
    for (int i = 0; i < n; i++) out[i] = s + (uint64_t)i;
    return 0;
  }
  PyArrayObject* a = (PyArrayObject*)PyArray_FROM_O(o);
  if (!a) return -1;
  int rc = -1;
  if (!PyArray_ISINTEGER(a))
    PyErr_SetString(PyExc_TypeError, "seeds must be an int or integers of shape (n,) (a numpy "
                    "integer array)");
  else
    rc = seeds_of_array(a, n, out);
  Py_DECREF(a);
  return rc;
}

int qwpy_level(PyObject* o) {
  if (PyUnicode_Check(o)) {
    const char* s = PyUnicode_AsUTF8(o);
    if (!s) return -1;
    int l = qw_cmd_level_parse(s);
    if (l >= 0) return l;
    char names[256] = "";
    for (int i = 0; i < QW_CMD_LEVELS; i++)
      snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
               qw_cmd_level_name((qw_cmd_level)i));
    PyErr_Format(PyExc_ValueError, "unknown command level '%s' (one of: %s)", s, names);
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

PyArrayObject* qwpy_want_f64(PyObject* o, int ndim, const char* what) {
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

PyObject* qwpy_view(PyObject* base, double* p, npy_intp n) {
  PyObject* a = PyArray_SimpleNewFromData(1, &n, NPY_DOUBLE, p);
  if (!a) return NULL;
  Py_INCREF(base);
  if (PyArray_SetBaseObject((PyArrayObject*)a, base) < 0) {
    Py_DECREF(a);
    return NULL;
  }
  PyArray_CLEARFLAGS((PyArrayObject*)a, NPY_ARRAY_WRITEABLE);
  return a;
}

PyObject* qwpy_tuple(const double* v, int n) {
  PyObject* t = PyTuple_New(n);
  if (!t) return NULL;
  for (int i = 0; i < n; i++) PyTuple_SET_ITEM(t, i, PyFloat_FromDouble(v[i]));
  return t;
}

PyObject* qwpy_num(double v) {
  if (isfinite(v)) return PyFloat_FromDouble(v);
  Py_RETURN_NONE;
}
