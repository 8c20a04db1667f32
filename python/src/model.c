// quadwind._core.Model: the parameters by dotted key (the core's table, qw_params), scenario
// files in and out (io), the aero case; and the module's params(), aero_case().
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwpy.h"
#include "quadwind/io.h"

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
    char dym[160];
    PyObject* msg = PyUnicode_FromFormat("unknown key '%s'%s (quadwind.params() lists them)", k,
                                         qwio_did_you_mean(dym, sizeof dym, qwio_suggest_key(k)));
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

// the key wind.field.file (an io alias, not a parameter of the table): 1 if key is it
static int is_field_file(PyObject* key) {
  const char* k = PyUnicode_Check(key) ? PyUnicode_AsUTF8(key) : NULL;
  return k && strcmp(k, "wind.field.file") == 0;
}

static PyObject* field_file(const qw_model* m) {
  const char* path = m->wind.field.data ? qwio_field_path(m->wind.field.data) : NULL;
  return PyUnicode_FromString(path ? path : "");
}

// m's field from the file named by v (str or os.PathLike), read once per process
static int set_field_file(qw_model* m, PyObject* v) {
  PyObject* s = PyOS_FSPath(v);
  if (!s) return -1;
  const char* path = PyUnicode_Check(s) ? PyUnicode_AsUTF8(s) : NULL;
  if (!path) {
    Py_DECREF(s);
    if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "wind.field.file: give the path as str");
    return -1;
  }
  char err[1024];
  int rc = qwio_model_field_file(m, path, NULL, err, sizeof err);
  Py_DECREF(s);
  if (rc) PyErr_SetString(strstr(err, "No such file") ? PyExc_FileNotFoundError : PyExc_ValueError, err);
  return rc;
}

static PyObject* Model_subscript(ModelObject* self, PyObject* key) {
  if (is_field_file(key)) return field_file(&self->m);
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

// a number for element j of p (numpy's numbers too); -1 with an exception
static int set_number(qw_model* m, const qw_param* p, int j, PyObject* v, char* err,
                      size_t err_sz) {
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
  return qw_param_set_number(m, p, j, x, err, err_sz);
}

// element j of p from one Python value; -1 with an exception
static int set_one(qw_model* m, const qw_param* p, int j, PyObject* v) {
  char err[512];
  int rc;
  if (PyUnicode_Check(v)) {
    const char* s = PyUnicode_AsUTF8(v);
    if (!s) return -1;
    rc = qw_param_set_text(m, p, j, s, err, sizeof err);
  } else if (PyBool_Check(v) || PyArray_IsScalar(v, Bool)) {
    if (p->type != QW_P_BOOL) {
      PyErr_Format(PyExc_TypeError, "%s: expected a number, not bool", p->key);
      return -1;
    }
    rc = qw_param_set_number(m, p, j, PyObject_IsTrue(v) ? 1.0 : 0.0, err, sizeof err);
  } else if (PyNumber_Check(v) && !PyArray_Check(v)) {
    rc = set_number(m, p, j, v, err, sizeof err);
    if (rc && PyErr_Occurred()) return -1;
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

// one value: for an array parameter every element (as in files)
static int set_scalar(qw_model* m, const qw_param* p, PyObject* v) {
  if (set_one(m, p, 0, v)) return -1;
  if (p->count > 1 && (p->type == QW_P_DOUBLE || p->type == QW_P_ANGLE)) {
    double x = qw_param_get_number(m, p, 0);
    char err[512];
    for (int j = 1; j < p->count; j++) qw_param_set_number(m, p, j, x, err, sizeof err);
  }
  return 0;
}

// the values of a sequence (a list, a tuple, a 1-D array) one by one
static int set_sequence(qw_model* m, const qw_param* p, PyObject* v) {
  PyObject* seq = PySequence_Fast(v, "");
  if (!seq) {
    PyErr_Clear();
    PyErr_Format(PyExc_TypeError, "%s: cannot take a %s", p->key, Py_TYPE(v)->tp_name);
    return -1;
  }
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
  // per-rotor lists (QW_ROTOR_MAX values) may stop early, as in files
  if (n == 0 || n > p->count || (n != p->count && p->count != QW_ROTOR_MAX)) {
    PyErr_Format(PyExc_ValueError, "%s takes %d value%s, got %zd", p->key, p->count,
                 p->count > 1 ? "s" : "", n);
    Py_DECREF(seq);
    return -1;
  }
  int rc = 0;
  for (Py_ssize_t j = 0; j < n && !rc; j++) rc = set_one(m, p, (int)j, PySequence_Fast_GET_ITEM(seq, j));
  Py_DECREF(seq);
  return rc;
}

// v as p's values: a str or a number (numpy's scalars and 0-d arrays too), or a sequence of
// them (a list, a tuple, a 1-D numpy array); -1 with an exception naming the key
static int set_values(qw_model* m, const qw_param* p, PyObject* v) {
  if (PyArray_Check(v)) {
    PyArrayObject* a = (PyArrayObject*)v;
    if (PyArray_NDIM(a) == 0) {
      PyObject* s = PyArray_ToScalar(PyArray_DATA(a), a);
      int rc = s ? set_scalar(m, p, s) : -1;
      Py_XDECREF(s);
      return rc;
    }
    if (PyArray_NDIM(a) > 1) {
      PyObject* shape = PyObject_GetAttrString(v, "shape");
      PyErr_Format(PyExc_ValueError, "%s takes %d value%s, not an array of shape %S", p->key,
                   p->count, p->count > 1 ? "s" : "", shape ? shape : Py_None);
      Py_XDECREF(shape);
      return -1;
    }
    return set_sequence(m, p, v);
  }
  if (PyUnicode_Check(v) || PyBool_Check(v) || PyNumber_Check(v)) return set_scalar(m, p, v);
  if (PySequence_Check(v) && !PyBytes_Check(v)) return set_sequence(m, p, v);
  PyErr_Format(PyExc_TypeError, "%s: cannot take a %s", p->key, Py_TYPE(v)->tp_name);
  return -1;
}

static int Model_ass_subscript(ModelObject* self, PyObject* key, PyObject* v) {
  if (!v) {
    PyErr_SetString(PyExc_TypeError, "parameters cannot be deleted");
    return -1;
  }
  if (is_field_file(key)) {
    qw_model tmp = self->m;
    if (set_field_file(&tmp, v)) return -1;
    tmp.derived.compiled = 0;
    self->m = tmp;
    return 0;
  }
  const qw_param* p = find_key(key);
  if (!p) return -1;
  qw_model tmp = self->m;  // a failed set leaves the model as it was
  if (set_values(&tmp, p, v)) return -1;
  char err[512];
  if (qw_param_check(&tmp, p, err, sizeof err)) {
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
  return k && (qw_param_find(k) != NULL || strcmp(k, "wind.field.file") == 0);
}

static PySequenceMethods Model_as_sequence = {.sq_contains = (objobjproc)Model_contains};

int qwpy_compile(qw_model* m) {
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

int qwpy_model_arg(PyObject* o, qw_model* out) {
  if (!Model_Check(o)) {
    PyErr_Format(PyExc_TypeError, "expected a quadwind.Model, not %s", Py_TYPE(o)->tp_name);
    return -1;
  }
  *out = ((ModelObject*)o)->m;
  return qwpy_compile(out);
}

uint64_t qwpy_steps(const qw_model* m) {
  return (uint64_t)llround(m->scenario.duration / m->scenario.dt);
}

static PyObject* Model_compile(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  if (qwpy_compile(&self->m)) return NULL;
  Py_RETURN_NONE;
}

// a scenario file (path) or text (name stands for it) over the model; unchanged on failure
static PyObject* load(ModelObject* self, const char* path, const char* text, const char* name) {
  char err[1024];
  qw_model tmp = self->m;
  int rc = path ? qwio_load_file(path, &tmp, NULL, err, sizeof err)
                : qwio_load_string(text, name, &tmp, NULL, err, sizeof err);
  if (rc) {
    PyErr_SetString(PyExc_ValueError, err);
    return NULL;
  }
  tmp.derived.compiled = 0;
  self->m = tmp;
  Py_RETURN_NONE;
}

static PyObject* Model_load(ModelObject* self, PyObject* args) {
  const char* path;
  if (!PyArg_ParseTuple(args, "s", &path)) return NULL;
  return load(self, path, NULL, NULL);
}

static PyObject* Model_loads(ModelObject* self, PyObject* args) {
  const char* text;
  const char* name = "<string>";
  if (!PyArg_ParseTuple(args, "s|s", &text, &name)) return NULL;
  return load(self, NULL, text, name);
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
  if (qwpy_compile(&c)) return NULL;
  return PyLong_FromLong(c.derived.n_rotor);
}

static PyObject* Model_limits(ModelObject* self, PyObject* noargs) {
  (void)noargs;
  qw_model c = self->m;
  if (qwpy_compile(&c)) return NULL;
  const qw_derived* d = &c.derived;
  const double *wlo = d->par.omega_lo, *whi = d->par.omega_hi;
  return Py_BuildValue("{s:N,s:N,s:N,s:d,s:N,s:N,s:d,s:N,s:d,s:d,s:N}", "omega_min",
                       qwpy_tuple(wlo, d->n_rotor), "omega_max", qwpy_tuple(whi, d->n_rotor),
                       "omega_hover", qwpy_tuple(d->omega_hover, d->n_rotor), "thrust_max",
                       d->par.thrust_max, "torque_max", qwpy_tuple(d->par.torque_max, 3), "rate_max",
                       qwpy_tuple(c.controller.rate_max, 3), "tilt_max", c.controller.tilt_max,
                       "vel_max", qwpy_tuple(c.controller.vel_max, 3), "dt", c.scenario.dt,
                       "ctrl_dt", d->ctrl_dt, "ctrl_every", PyLong_FromLong(d->ctrl_every));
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

PyTypeObject qwpy_ModelType = {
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

// ---------------------------------------------------------------- the module's functions

static PyObject* param_info(const qw_param* p) {
  static const char* const tn[] = {"double", "angle", "int", "bool", "enum", "flags"};
  PyObject* names;
  if (p->names) {
    names = PyList_New(0);
    for (int i = 0; names && p->names[i]; i++) {
      PyObject* s = PyUnicode_FromString(p->names[i]);
      if (!s || PyList_Append(names, s)) Py_CLEAR(names);
      Py_XDECREF(s);
    }
    if (!names) return NULL;
  } else {
    names = Py_NewRef(Py_None);
  }
  return Py_BuildValue("{s:s,s:s,s:i,s:s,s:d,s:d,s:O,s:N,s:s}", "key", p->key, "type", tn[p->type],
                       "count", p->count, "unit", p->unit, "lo", p->lo, "hi", p->hi, "lo_open",
                       p->lo_open ? Py_True : Py_False, "names", names, "help", p->help);
}

PyObject* qwpy_params(PyObject* self, PyObject* noargs) {
  (void)self;
  (void)noargs;
  int n;
  const qw_param* t = qw_params(&n);
  PyObject* l = PyList_New(n);
  if (!l) return NULL;
  for (int i = 0; i < n; i++) {
    PyObject* d = param_info(&t[i]);
    if (!d) {
      Py_DECREF(l);
      return NULL;
    }
    PyList_SET_ITEM(l, i, d);
  }
  return l;
}

PyObject* qwpy_set_aero_case(PyObject* self, PyObject* args) {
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

PyObject* qwpy_aero_case(PyObject* self, PyObject* mo) {
  (void)self;
  if (!Model_Check(mo)) {
    PyErr_SetString(PyExc_TypeError, "expected a quadwind.Model");
    return NULL;
  }
  return PyUnicode_FromString(qw_aero_case_name(&((ModelObject*)mo)->m.aero));
}
