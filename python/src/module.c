// quadwind._core: the C library from Python (CPython and NumPy C APIs). The objects: Model
// (model.c), Sim (sim.c), Batch and sweep (batch.c, over the library's fleet), wind (wind.c);
// here the module and its constants, taken from the library's lists (QW_CMD_LEVEL_LIST,
// QW_DIVERGENCE_LIST).
#define QWPY_IMPORT_ARRAY
#include "qwpy.h"

static PyObject* py_divergence_name(PyObject* self, PyObject* arg) {
  (void)self;
  long c = PyLong_AsLong(arg);
  if (c == -1 && PyErr_Occurred()) return NULL;
  return PyUnicode_FromString(qw_divergence_name((int)c));
}

static PyObject* py_divergence_code_name(PyObject* self, PyObject* arg) {
  (void)self;
  long c = PyLong_AsLong(arg);
  if (c == -1 && PyErr_Occurred()) return NULL;
  const char* s = qw_divergence_code_name((int)c);
  if (!s) return qwpy_value_error("%ld is not a divergence code (0 .. %d)", c, QW_DIV_COUNT - 1);
  return PyUnicode_FromString(s);
}

static PyObject* py_divergence_parse(PyObject* self, PyObject* arg) {
  (void)self;
  const char* s = PyUnicode_Check(arg) ? PyUnicode_AsUTF8(arg) : NULL;
  if (!s) {
    if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "a divergence name is a str");
    return NULL;
  }
  int c = qw_divergence_parse(s);
  if (c < 0) return qwpy_value_error("'%s' is not a divergence name", s);
  return PyLong_FromLong(c);
}

static PyObject* py_lanes_parse(PyObject* self, PyObject* arg) {
  (void)self;
  const char* s = arg == Py_None ? NULL : PyUnicode_AsUTF8(arg);
  if (!s && arg != Py_None) return NULL;
  return PyLong_FromLong(qw_fleet_lanes_parse(s));
}

static PyMethodDef module_methods[] = {
    {"params", qwpy_params, METH_NOARGS, "the parameter table"},
    {"divergence_name", py_divergence_name, METH_O, "describe a divergence code"},
    {"divergence_code_name", py_divergence_code_name, METH_O,
     "a divergence code's name in the files ('' for none, 'tilt', ...)"},
    {"divergence_parse", py_divergence_parse, METH_O, "the code of a divergence name"},
    {"lanes_parse", py_lanes_parse, METH_O,
     "the lane cap of a QUADWIND_LANES setting (None: the best width)"},
    {"wind", (PyCFunction)(void (*)(void))qwpy_wind, METH_VARARGS | METH_KEYWORDS,
     "the wind alone: (columns, rows) as quadwind wind writes"},
    {"sweep", (PyCFunction)(void (*)(void))qwpy_sweep, METH_VARARGS | METH_KEYWORDS,
     "sweep(models, seeds, threads, lanes, max_lanes): runs to their ends, the runs table"},
    {"set_aero_case", qwpy_set_aero_case, METH_VARARGS, "set_aero_case(model, name)"},
    {"aero_case", qwpy_aero_case, METH_O, "aero_case(model) -> name"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_core",
                                    "quadwind's C library (docs/python.md)", -1, module_methods,
                                    NULL, NULL, NULL, NULL};

// LEVELS, the DIV_* codes and DIVERGENCES (their names in the files) from the library's lists
static int add_lists(PyObject* mod) {
  PyObject* lv = PyTuple_New(QW_CMD_LEVELS);
  PyObject* dv = PyTuple_New(QW_DIV_COUNT);
  if (!lv || !dv) return -1;
  for (int i = 0; i < QW_CMD_LEVELS; i++)
    PyTuple_SET_ITEM(lv, i, PyUnicode_FromString(qw_cmd_level_name((qw_cmd_level)i)));
  for (int i = 0; i < QW_DIV_COUNT; i++)
    PyTuple_SET_ITEM(dv, i, PyUnicode_FromString(qw_divergence_code_name(i)));
  if (PyModule_AddObject(mod, "LEVELS", lv) || PyModule_AddObject(mod, "DIVERGENCES", dv)) return -1;
  int rc = 0;
  // QW_DIV_TILT -> DIV_TILT; QW_OK stays OK
#define QWPY_DIV_(e, v, name, text) rc |= PyModule_AddIntConstant(mod, #e + 3, v);
  QW_DIVERGENCE_LIST(QWPY_DIV_)
#undef QWPY_DIV_
  return rc;
}

PyMODINIT_FUNC PyInit__core(void) {
  import_array();
  if (PyType_Ready(&qwpy_ModelType) < 0 || PyType_Ready(&qwpy_SimType) < 0 ||
      PyType_Ready(&qwpy_BatchType) < 0)
    return NULL;
  PyObject* mod = PyModule_Create(&module);
  if (!mod) return NULL;
  Py_INCREF(&qwpy_ModelType);
  PyModule_AddObject(mod, "Model", (PyObject*)&qwpy_ModelType);
  Py_INCREF(&qwpy_SimType);
  PyModule_AddObject(mod, "Sim", (PyObject*)&qwpy_SimType);
  Py_INCREF(&qwpy_BatchType);
  PyModule_AddObject(mod, "Batch", (PyObject*)&qwpy_BatchType);
  PyModule_AddStringConstant(mod, "version", QW_VERSION_STRING);
  PyModule_AddIntConstant(mod, "OBS_SIZE", QWPY_OBS);
  PyModule_AddIntConstant(mod, "MAX_LANES", QW_FLEET_LANES);
  if (add_lists(mod)) {
    Py_DECREF(mod);
    return NULL;
  }
  return mod;
}
