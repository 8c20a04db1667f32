// quadwind._core.Batch: N vehicles in a fleet of the library (include/quadwind/fleet.h),
// stepped on its threads with the GIL released; its state read into numpy arrays the batch
// owns. sweep(): a list of runs flown to their ends by the fleet, as a campaign flies them.
#include <string.h>

#include "qwpy.h"

typedef struct {
  PyObject_HEAD
  qw_fleet* f;
  int n;
  int n_rotor;       // the rotor count of every vehicle (0: they differ)
  double* scratch;   // n x 16: what each vehicle senses (13) and its reference velocity (3)
  // owned arrays, read-only to Python, filled after each step
  PyArrayObject *state, *wind, *obs, *time, *code, *ended, *seeds, *steps, *ref;
} BatchObject;

static void Batch_dealloc(BatchObject* b) {
  qw_fleet_free(b->f);
  PyMem_RawFree(b->scratch);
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

// the arrays from the fleet
static void batch_read(BatchObject* b) {
  const int n = b->n;
  double* sensed = b->scratch;
  double* ref_vel = b->scratch + (size_t)n * 13;
  const qw_fleet_view v = {PyArray_DATA(b->state), PyArray_DATA(b->wind), PyArray_DATA(b->ref),
                           ref_vel, sensed, PyArray_DATA(b->time), PyArray_DATA(b->steps),
                           PyArray_DATA(b->code), PyArray_DATA(b->ended)};
  qw_fleet_read(b->f, &v);
  const double* ref = PyArray_DATA(b->ref);
  double* obs = PyArray_DATA(b->obs);
  for (int i = 0; i < n; i++)
    qwpy_obs(sensed + (size_t)i * 13, ref + (size_t)i * 3, ref_vel + (size_t)i * 3,
             obs + (size_t)i * QWPY_OBS);
}

// the fleet's lane policy from lanes (None: the best width within cap, the environment's
// QUADWIND_LANES as the package reads it; 0: none; 1, 2, 4, 8: that width); -1 with ValueError
static int lanes_arg(PyObject* lo, int cap, qw_fleet_options* o) {
  o->lanes = cap;
  o->width = 0;
  if (lo == Py_None) return 0;
  long l = PyLong_Check(lo) && !PyBool_Check(lo) ? PyLong_AsLong(lo) : -2;
  if (l != 0 && l != 1 && l != 2 && l != 4 && l != 8) {
    PyErr_Clear();
    qwpy_value_error("lanes must be None (the best), 0 (no batched step), 1, 2, 4 or 8");
    return -1;
  }
  if (l > 0 && !(qw_batch_widths() & (1 << l))) {
    qwpy_value_error("lanes = %ld: this processor does not run that width", l);
    return -1;
  }
  if (l == 0) o->lanes = 0;
  o->width = (int)l;
  return 0;
}

// the compiled models of a Model (n vehicles) or of a sequence of them, vehicle by vehicle:
// ms[i] points into *store (consecutive vehicles of one Model object share a copy: a sweep's
// seeds of a point). *n: the vehicles. -1 with an exception naming the model.
static int models_arg(PyObject* mo, int* n, const qw_model*** ms, qw_model** store) {
  PyObject* list = NULL;
  if (Model_Check(mo)) {
    if (*n < 1) return qwpy_value_error("Batch(model, n): n must be >= 1"), -1;
  } else {
    if (!(list = PySequence_Fast(mo, ""))) {
      PyErr_Clear();
      PyErr_SetString(PyExc_TypeError, "Batch(models): a Model, or a sequence of Models (one per vehicle)");
      return -1;
    }
    const int nm = (int)PySequence_Fast_GET_SIZE(list);
    if (nm < 1 || (*n >= 0 && *n != nm)) {
      Py_DECREF(list);
      return qwpy_value_error("Batch: %d models for n = %d vehicles", nm, *n), -1;
    }
    *n = nm;
  }
  *ms = PyMem_RawMalloc((size_t)*n * sizeof(const qw_model*));
  *store = PyMem_RawMalloc((size_t)(list ? *n : 1) * sizeof **store);
  if (!*ms || !*store) {
    Py_XDECREF(list);
    return PyErr_NoMemory(), -1;
  }
  int k = -1;
  for (int i = 0; i < *n; i++) {
    PyObject* o = list ? PySequence_Fast_GET_ITEM(list, i) : mo;
    if (k < 0 || (list && o != PySequence_Fast_GET_ITEM(list, i - 1))) {
      if (qwpy_model_arg(o, &(*store)[++k])) {
        if (list) {
          PyObject *t, *v, *tb;
          PyErr_Fetch(&t, &v, &tb);
          PyErr_Format(t, "models[%d]: %S", i, v);
          Py_XDECREF(t), Py_XDECREF(v), Py_XDECREF(tb);
        }
        Py_XDECREF(list);
        return -1;
      }
    }
    (*ms)[i] = &(*store)[k];
  }
  Py_XDECREF(list);
  return 0;
}

static PyArrayObject* owned(int nd, npy_intp* dims, int type) {
  PyArrayObject* a = (PyArrayObject*)PyArray_ZEROS(nd, dims, type, 0);
  if (a) PyArray_CLEARFLAGS(a, NPY_ARRAY_WRITEABLE);
  return a;
}

static int arrays_new(BatchObject* b) {
  const int n = b->n;
  npy_intp d2[2] = {n, 13}, d1 = n;
  b->state = owned(2, d2, NPY_DOUBLE);
  b->obs = owned(2, d2, NPY_DOUBLE);
  d2[1] = 3;
  b->wind = owned(2, d2, NPY_DOUBLE);
  b->ref = owned(2, d2, NPY_DOUBLE);
  b->time = owned(1, &d1, NPY_DOUBLE);
  b->code = owned(1, &d1, NPY_INT32);
  b->ended = owned(1, &d1, NPY_BOOL);
  b->seeds = owned(1, &d1, NPY_UINT64);
  b->steps = owned(1, &d1, NPY_UINT64);
  b->scratch = PyMem_RawMalloc((size_t)n * 16 * sizeof(double));
  if (!b->scratch) PyErr_NoMemory();
  return b->state && b->obs && b->wind && b->ref && b->time && b->code && b->ended && b->seeds &&
                 b->steps && b->scratch ? 0 : -1;
}

// the fleet of ms with seeds (the seeds array keeps them)
static int fleet_new(BatchObject* b, const qw_model* const* ms, PyObject* so, const qw_fleet_options* o) {
  uint64_t* seeds = PyArray_DATA(b->seeds);
  for (int i = 0; i < b->n; i++) seeds[i] = 1 + (uint64_t)i;
  if (qwpy_seeds(so, b->n, seeds)) return -1;
  char err[512];
  b->f = qw_fleet_new(ms, b->n, seeds, o, err, sizeof err);
  if (!b->f) return qwpy_value_error("%s", err), -1;
  b->n_rotor = ms[0]->derived.n_rotor;
  for (int i = 1; i < b->n; i++)
    if (ms[i]->derived.n_rotor != b->n_rotor) b->n_rotor = 0;
  batch_read(b);
  return 0;
}

static int Batch_init(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"models", "n", "seeds", "threads", "lanes", "max_lanes", NULL};
  PyObject *mo, *so = NULL, *lo = Py_None;
  int n = -1, threads = 1, cap = QW_FLEET_LANES;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|iOiOi", kwlist, &mo, &n, &so, &threads, &lo, &cap))
    return -1;
  if (self->f) {
    PyErr_SetString(PyExc_RuntimeError, "Batch is already initialised");
    return -1;
  }
  qw_fleet_options o = qw_fleet_defaults();
  if (lanes_arg(lo, cap, &o)) return -1;
  if (threads < 1 || threads > QW_FLEET_THREADS_MAX)
    return qwpy_value_error("threads = %d must be in 1..%d", threads, QW_FLEET_THREADS_MAX), -1;
  o.threads = threads;
  const qw_model** ms = NULL;
  qw_model* store = NULL;
  int rc = models_arg(mo, &n, &ms, &store);
  if (rc == 0) {
    self->n = n;
    rc = arrays_new(self) ? -1 : fleet_new(self, ms, so, &o);
  }
  PyMem_RawFree(ms);
  PyMem_RawFree(store);
  return rc;
}

static PyObject* Batch_step(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"actions", "level", "n", NULL};
  PyObject *ao = Py_None, *lo = NULL;
  long long n = 1;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOL", kwlist, &ao, &lo, &n)) return NULL;
  if (n < 0) return qwpy_value_error("n = %lld: steps must be >= 0", n);
  const double* act = NULL;
  int level = QW_CMD_POSITION, k = 0;
  if (ao != Py_None) {
    if (!lo) {
      PyErr_SetString(PyExc_TypeError, "step(actions, level): give the actions' command level");
      return NULL;
    }
    if ((level = qwpy_level(lo)) < 0) return NULL;
    if (level == QW_CMD_ROTOR && self->n_rotor == 0)
      return qwpy_value_error("rotor-level actions need one rotor count in the batch");
    k = qw_cmd_level_values(qw_fleet_model_of(self->f, 0), (qw_cmd_level)level);
    PyArrayObject* a = qwpy_want_f64(ao, 2, "actions");
    if (!a) return NULL;
    if (PyArray_DIM(a, 0) != self->n || PyArray_DIM(a, 1) != k)
      return qwpy_value_error("actions at level %s must have shape (%d, %d), not (%zd, %zd)",
                              qw_cmd_level_name((qw_cmd_level)level), self->n, k,
                              (Py_ssize_t)PyArray_DIM(a, 0), (Py_ssize_t)PyArray_DIM(a, 1));
    act = PyArray_DATA(a);
  } else if (lo && lo != Py_None) {
    PyErr_SetString(PyExc_TypeError, "step(level=...) without actions");
    return NULL;
  }
  Py_BEGIN_ALLOW_THREADS
  qw_fleet_step(self->f, n, (qw_cmd_level)level, act, (size_t)k);
  Py_END_ALLOW_THREADS
  batch_read(self);
  return Py_NewRef((PyObject*)self->code);
}

// every vehicle to its end (or divergence) on the models' own controllers
static PyObject* Batch_run(BatchObject* self, PyObject* noargs) {
  (void)noargs;
  Py_BEGIN_ALLOW_THREADS
  qw_fleet_finish(self->f);
  Py_END_ALLOW_THREADS
  batch_read(self);
  Py_RETURN_NONE;
}

// a mask argument: NULL for None, else n bools; -1 with an exception
static int mask_arg(PyObject* mo, int n, const npy_bool** mask) {
  *mask = NULL;
  if (mo == Py_None) return 0;
  if (!PyArray_Check(mo) || PyArray_TYPE((PyArrayObject*)mo) != NPY_BOOL) {
    PyErr_SetString(PyExc_TypeError, "mask must be a numpy bool array of shape (n,)");
    return -1;
  }
  PyArrayObject* a = (PyArrayObject*)mo;
  if (PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n)
    return qwpy_value_error("mask must have shape (%d,)", n), -1;
  if (!PyArray_IS_C_CONTIGUOUS(a)) return qwpy_value_error("mask must be C-contiguous"), -1;
  *mask = PyArray_DATA(a);
  return 0;
}

static PyObject* Batch_reset(BatchObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"mask", "seeds", NULL};
  PyObject *mo = Py_None, *so = Py_None;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OO", kwlist, &mo, &so)) return NULL;
  const npy_bool* mask;
  if (mask_arg(mo, self->n, &mask)) return NULL;
  uint64_t* seeds = PyMem_RawMalloc((size_t)self->n * sizeof(uint64_t));
  if (!seeds) return PyErr_NoMemory();
  uint64_t* kept = PyArray_DATA(self->seeds);
  memcpy(seeds, kept, (size_t)self->n * sizeof(uint64_t));
  if (qwpy_seeds(so, self->n, seeds)) {
    PyMem_RawFree(seeds);
    return NULL;
  }
  for (int i = 0; i < self->n; i++)
    if (!mask || mask[i]) kept[i] = seeds[i];
  int rc;
  Py_BEGIN_ALLOW_THREADS
  rc = qw_fleet_reset(self->f, seeds, mask);
  Py_END_ALLOW_THREADS
  PyMem_RawFree(seeds);
  batch_read(self);
  if (rc) return PyErr_NoMemory();
  Py_RETURN_NONE;
}

// the statistics of every vehicle (the runs table of a sweep)
static PyObject* Batch_table(BatchObject* self, PyObject* noargs) {
  (void)noargs;
  qw_fleet_result* r = PyMem_RawMalloc((size_t)self->n * sizeof *r);
  const qw_model** ms = PyMem_RawMalloc((size_t)self->n * sizeof *ms);
  PyObject* t = NULL;
  if (r && ms) {
    for (int i = 0; i < self->n; i++) {
      qw_fleet_result_of(self->f, i, &r[i]);
      ms[i] = qw_fleet_model_of(self->f, i);
    }
    t = qwpy_table(ms, r, PyArray_DATA(self->seeds), self->n);
  } else {
    PyErr_NoMemory();
  }
  PyMem_RawFree(r);
  PyMem_RawFree(ms);
  return t;
}

static PyObject* Batch_summary(BatchObject* self, PyObject* args) {
  int i;
  if (!PyArg_ParseTuple(args, "i", &i)) return NULL;
  if (i < 0 || i >= self->n) {
    PyErr_Format(PyExc_IndexError, "vehicle %d out of range 0..%d", i, self->n - 1);
    return NULL;
  }
  qw_fleet_result r;
  qw_fleet_result_of(self->f, i, &r);
  return qwpy_summary(qw_fleet_model_of(self->f, i), &r, ((uint64_t*)PyArray_DATA(self->seeds))[i]);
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
  return PyLong_FromLong(qw_fleet_threads(self->f));
}

static int Batch_set_threads(BatchObject* self, PyObject* v, void* c) {
  (void)c;
  if (!v || !PyLong_Check(v) || PyBool_Check(v)) {
    PyErr_SetString(PyExc_TypeError, "threads must be an int");
    return -1;
  }
  long t = PyLong_AsLong(v);
  if (t == -1 && PyErr_Occurred()) return -1;
  if (qw_fleet_set_threads(self->f, t < 1 || t > QW_FLEET_THREADS_MAX ? -1 : (int)t)) {
    qwpy_value_error("threads = %ld must be in 1..%d", t, QW_FLEET_THREADS_MAX);
    return -1;
  }
  return 0;
}

static PyObject* Batch_get_lanes(BatchObject* self, void* c) {
  (void)c;
  return PyLong_FromLong(qw_fleet_width(self->f));
}

static PyObject* Batch_get_end(BatchObject* self, void* c) {
  (void)c;
  npy_intp n = self->n;
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_UINT64);
  for (int i = 0; a && i < self->n; i++)
    ((uint64_t*)PyArray_DATA((PyArrayObject*)a))[i] = qw_fleet_end(self->f, i);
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

PyTypeObject qwpy_BatchType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "quadwind._core.Batch",
    .tp_basicsize = sizeof(BatchObject),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "N vehicles stepped in C on threads (a fleet of the library)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Batch_init,
    .tp_dealloc = (destructor)Batch_dealloc,
    .tp_methods = Batch_methods,
    .tp_getset = Batch_getset,
};

// ---------------------------------------------------------------- sweep

// sweep(models, seeds, threads=1, lanes=None, max_lanes=8): run j flies models[j] from
// seeds[j] to its end; the runs table
PyObject* qwpy_sweep(PyObject* self, PyObject* args, PyObject* kw) {
  (void)self;
  static char* kwlist[] = {"models", "seeds", "threads", "lanes", "max_lanes", NULL};
  PyObject *mo, *so, *lo = Py_None;
  int threads = 1, cap = QW_FLEET_LANES, n = -1;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "OO|iOi", kwlist, &mo, &so, &threads, &lo, &cap))
    return NULL;
  qw_fleet_options o = qw_fleet_defaults();
  if (lanes_arg(lo, cap, &o)) return NULL;
  if (threads < 1 || threads > QW_FLEET_THREADS_MAX)
    return qwpy_value_error("threads = %d must be in 1..%d", threads, QW_FLEET_THREADS_MAX);
  o.threads = threads;
  const qw_model** ms = NULL;
  qw_model* store = NULL;
  qw_fleet_run* runs = NULL;
  qw_fleet_result* res = NULL;
  uint64_t* seeds = NULL;
  PyObject* t = NULL;
  if (models_arg(mo, &n, &ms, &store) == 0 && (runs = PyMem_RawMalloc((size_t)n * sizeof *runs)) &&
      (res = PyMem_RawMalloc((size_t)n * sizeof *res)) &&
      (seeds = PyMem_RawMalloc((size_t)n * sizeof *seeds)) && qwpy_seeds(so, n, seeds) == 0) {
    for (int j = 0; j < n; j++) runs[j] = (qw_fleet_run){ms[j], seeds[j], j};
    char err[512];
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = qw_fleet_fly(&o, runs, n, res, err, sizeof err);
    Py_END_ALLOW_THREADS
    t = rc ? qwpy_value_error("%s", err) : qwpy_table(ms, res, seeds, n);
  } else if (!PyErr_Occurred()) {
    PyErr_NoMemory();
  }
  PyMem_RawFree(ms);
  PyMem_RawFree(store);
  PyMem_RawFree(runs);
  PyMem_RawFree(res);
  PyMem_RawFree(seeds);
  return t;
}
