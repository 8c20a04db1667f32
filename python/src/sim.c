// quadwind._core.Sim: one vehicle on a compiled copy of a model, flown by the library's
// qw_step1 / qw_step2 with the model's own controller, a Python controller at its instants or
// an action a step (act); the time series of timeseries.csv (io's qwio_series_*).
#include <math.h>
#include <string.h>

#include "qwpy.h"
#include "quadwind/io.h"

typedef struct {
  PyObject_HEAD
  qw_model m;
  qw_data d;
  qw_stats st;
  int level;            // act()'s command level
  int k;                // its value count
  PyTypeObject* mtype;  // the type of the model it was made from (Sim.model's)
} SimObject;

static void Sim_dealloc(SimObject* s) {
  Py_XDECREF(s->mtype);
  Py_TYPE(s)->tp_free((PyObject*)s);
}

// the vehicle is kept between qw_step1 and qw_step2: sensed, ref_pos and ctrl_due are those
// of the coming step. row: the time series row of the reset state (as the tool logs it)
static void sim_reset(SimObject* s, uint64_t seed, double* row) {
  qw_reset(&s->m, &s->d, seed);
  qw_stats_init(&s->st);
  if (row) qwio_series_row(&s->m, &s->d, row);
  qw_step1(&s->m, &s->d);
}

static qw_fleet_result sim_result(const SimObject* s) {
  qw_fleet_result r = {.diverged = s->d.diverged, .steps = s->d.step, .time = s->d.time,
                       .n_clamped = s->d.n_clamped, .stats = s->st};
  return r;
}

static int Sim_init(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"model", "seed", NULL};
  PyObject *mo, *so = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O|O", kwlist, &mo, &so)) return -1;
  uint64_t seed = 1;
  if (so && qwpy_seed(so, "seed", &seed)) return -1;
  if (qwpy_model_arg(mo, &self->m)) return -1;
  Py_XSETREF(self->mtype, (PyTypeObject*)Py_NewRef((PyObject*)Py_TYPE(mo)));
  self->level = QW_CMD_POSITION;
  self->k = qw_cmd_level_values(&self->m, QW_CMD_POSITION);
  sim_reset(self, seed, NULL);
  return 0;
}

static PyObject* Sim_reset(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"seed", NULL};
  PyObject* so = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|O", kwlist, &so)) return NULL;
  uint64_t seed = self->d.seed;
  if (so && so != Py_None && qwpy_seed(so, "seed", &seed)) return NULL;
  sim_reset(self, seed, NULL);
  Py_RETURN_NONE;
}

// ---------------------------------------------------------------- commands and controllers

// the values of a command at level into cmd->v from a sequence or a float64 array
static int command_values(const qw_model* m, int level, PyObject* vals, qw_command* cmd) {
  const int need = qw_cmd_level_values(m, (qw_cmd_level)level);
  const char* name = qw_cmd_level_name((qw_cmd_level)level);
  memset(cmd, 0, sizeof *cmd);
  cmd->level = (qw_cmd_level)level;
  const int fast = PyArray_Check(vals) && PyArray_TYPE((PyArrayObject*)vals) == NPY_DOUBLE &&
                   PyArray_NDIM((PyArrayObject*)vals) == 1 &&
                   PyArray_IS_C_CONTIGUOUS((PyArrayObject*)vals);
  const npy_intp na = fast ? PyArray_DIM((PyArrayObject*)vals, 0) : 0;
  if (fast && (na == need || (level == QW_CMD_POSITION && na == 4))) {  // a float64 array: copied
    memcpy(cmd->v, PyArray_DATA((PyArrayObject*)vals), (size_t)na * sizeof(double));
    return 0;
  }
  PyObject* seq = PyUnicode_Check(vals) || PyBytes_Check(vals) ? NULL : PySequence_Fast(vals, "");
  if (!seq) {
    PyErr_Clear();
    PyErr_Format(PyExc_TypeError, "a %s command is a sequence of %d numbers, not %s", name, need,
                 Py_TYPE(vals)->tp_name);
    return -1;
  }
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
  if (n != need && !(level == QW_CMD_POSITION && n == 4)) {
    Py_DECREF(seq);
    PyErr_Format(PyExc_ValueError, "a %s command takes %d values%s", name, need,
                 level == QW_CMD_POSITION ? " (or 4: no velocity feed-forward)" : "");
    return -1;
  }
  for (Py_ssize_t i = 0; i < n; i++) {
    cmd->v[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
    if (cmd->v[i] == -1.0 && PyErr_Occurred()) {
      Py_DECREF(seq);
      return -1;
    }
  }
  Py_DECREF(seq);
  return 0;
}

// a controller's answer: None (the model's own: 1), values at its level, or a (level,
// values) pair; 0 with cmd filled, or -1 with an exception
static int controller_answer(const qw_model* m, int level, PyObject* r, qw_command* cmd) {
  if (r == Py_None) return 1;
  if (PyTuple_Check(r) && PyTuple_GET_SIZE(r) == 2) {
    PyObject* l = PyTuple_GET_ITEM(r, 0);
    if (PyUnicode_Check(l) || (PyLong_Check(l) && !PyBool_Check(l))) {
      int lv = qwpy_level(l);
      if (lv < 0) return -1;
      r = PyTuple_GET_ITEM(r, 1);
      level = lv;
    }
  }
  if (PyUnicode_Check(r) || PyBytes_Check(r) || !PySequence_Check(r)) {
    PyErr_Format(PyExc_TypeError, "the controller returned a %s: expected the values of a %s "
                 "command (%d numbers), a (level, values) pair or None", Py_TYPE(r)->tp_name,
                 qw_cmd_level_name((qw_cmd_level)level), qw_cmd_level_values(m, (qw_cmd_level)level));
    return -1;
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
    k->level = qwpy_level(lv);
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
static int sim_step(SimObject* s, const ctl* k, double* row) {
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
  if (row) qwio_series_row(&s->m, d, row);
  if (r) return r;
  qw_stats_add(&s->m, d, &s->st);
  qw_step1(&s->m, d);
  return 0;
}

static PyObject* Sim_step(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"n", "controller", NULL};
  long long n = 1;
  PyObject* c = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|LO", kwlist, &n, &c)) return NULL;
  if (n < 0) return qwpy_value_error("n = %lld: steps must be >= 0", n);
  ctl k;
  if (ctl_from(c, &k)) return NULL;
  int r = self->d.diverged;
  if (!k.fn) {
    Py_BEGIN_ALLOW_THREADS
    for (long long i = 0; i < n && !r; i++) r = sim_step(self, NULL, NULL);
    Py_END_ALLOW_THREADS
  } else {
    for (long long i = 0; i < n && !r; i++) r = sim_step(self, &k, NULL);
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
                 qw_cmd_level_name((qw_cmd_level)self->level), self->k);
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

// the run's rows into out (rows: those kept; every 0: none, each step's row in row 0); the
// code, or -100 with an exception
static int run_rows(SimObject* self, const ctl* k, uint64_t every, double* row, npy_intp cols,
                    npy_intp* rows) {
  const uint64_t n = qwpy_steps(&self->m);
  int rc = 0;
  // each step's row is written into the next free row and kept if due (or at a divergence)
  if (!k->fn) {
    Py_BEGIN_ALLOW_THREADS
    for (uint64_t i = 1; i <= n && !rc; i++) {
      rc = sim_step(self, NULL, row + *rows * cols);
      if (every && (i % every == 0 || rc)) (*rows)++;
    }
    Py_END_ALLOW_THREADS
  } else {
    for (uint64_t i = 1; i <= n && !rc; i++) {
      rc = sim_step(self, k, row + *rows * cols);
      if (every && rc != -100 && (i % every == 0 || rc)) (*rows)++;
    }
  }
  return rc;
}

static PyObject* series_names(const qw_model* m) {
  const int n = qwio_series_cols(m);
  PyObject* l = PyList_New(n);
  char buf[64];
  for (int i = 0; l && i < n; i++) {
    PyObject* s = PyUnicode_FromString(qwio_series_name(m, i, buf, sizeof buf));
    if (!s) Py_CLEAR(l);
    else PyList_SET_ITEM(l, i, s);
  }
  return l;
}

static PyObject* Sim_run(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"seed", "controller", "every", NULL};
  PyObject *so = NULL, *c = NULL;
  long long every_in = 0;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOL", kwlist, &so, &c, &every_in)) return NULL;
  uint64_t seed = self->d.seed;
  if (so && so != Py_None && qwpy_seed(so, "seed", &seed)) return NULL;
  if (every_in < 0) return qwpy_value_error("every must be >= 0 (0: at scenario.log_rate)");
  ctl k;
  if (ctl_from(c, &k)) return NULL;
  const qw_model* m = &self->m;
  const uint64_t every = every_in > 0 ? (uint64_t)every_in : qwio_log_every(m);
  npy_intp dims[2] = {every ? (npy_intp)(qwpy_steps(m) / every + 2) : 1, qwio_series_cols(m)};
  PyArrayObject* out = (PyArrayObject*)PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
  if (!out) {
    Py_XDECREF(k.fn);
    return NULL;
  }
  npy_intp rows = every ? 1 : 0;
  sim_reset(self, seed, PyArray_DATA(out));
  const double t0 = qwio_now_s();
  const int rc = run_rows(self, &k, every, PyArray_DATA(out), dims[1], &rows);
  const double wall = qwio_now_s() - t0;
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
  const qw_fleet_result r = sim_result(self);
  PyObject* sum = qwpy_summary(m, &r, seed);
  if (sum) PyDict_SetItemString(sum, "wall_time_s", PyFloat_FromDouble(wall));
  return Py_BuildValue("(NNNi)", series_names(m), (PyObject*)out, sum, rc);
}

static PyObject* Sim_summary(SimObject* self, PyObject* noargs) {
  (void)noargs;
  const qw_fleet_result r = sim_result(self);
  return qwpy_summary(&self->m, &r, self->d.seed);
}

// a command's values as an array of the level's count
static PyObject* command_array(const qw_model* m, const qw_command* c) {
  npy_intp n = qw_cmd_level_values(m, c->level);
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (a) memcpy(PyArray_DATA((PyArrayObject*)a), c->v, (size_t)n * sizeof(double));
  return a;
}

static PyObject* Sim_control_builtin(SimObject* self, PyObject* noargs) {
  (void)noargs;
  qw_command cmd;
  memset(&cmd, 0, sizeof cmd);
  if (qw_control_builtin(&self->m, &self->d, &cmd)) {
    PyErr_SetString(PyExc_RuntimeError, "qw_control_builtin failed");
    return NULL;
  }
  return Py_BuildValue("(sN)", qw_cmd_level_name(cmd.level), command_array(&self->m, &cmd));
}

static PyObject* Sim_control_lower(SimObject* self, PyObject* args, PyObject* kw) {
  static char* kwlist[] = {"level", "values", "to", NULL};
  PyObject *lo, *vals, *to;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "OOO", kwlist, &lo, &vals, &to)) return NULL;
  const int level = qwpy_level(lo);
  if (level < 0) return NULL;
  const int tl = qwpy_level(to);
  if (tl < 0) return NULL;
  if (tl > level)
    return qwpy_value_error("cannot lower a %s command to %s (a higher level)",
                            qw_cmd_level_name((qw_cmd_level)level), qw_cmd_level_name((qw_cmd_level)tl));
  qw_command cmd, out;
  if (command_values(&self->m, level, vals, &cmd)) return NULL;
  if (qw_control_lower(&self->m, &self->d, &cmd, (qw_cmd_level)tl, &out))
    return qwpy_value_error("qw_control_lower refused the levels");
  return command_array(&self->m, &out);
}

static PyObject* Sim_get_level(SimObject* self, void* c) {
  (void)c;
  return PyUnicode_FromString(qw_cmd_level_name((qw_cmd_level)self->level));
}

static int Sim_set_level(SimObject* self, PyObject* v, void* c) {
  (void)c;
  if (!v) {
    PyErr_SetString(PyExc_TypeError, "level cannot be deleted");
    return -1;
  }
  int l = qwpy_level(v);
  if (l < 0) return -1;
  self->level = l;
  self->k = qw_cmd_level_values(&self->m, (qw_cmd_level)l);
  return 0;
}

// ---------------------------------------------------------------- the state as arrays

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
  return qwpy_view((PyObject*)self, (double*)((char*)&self->d + v->off),
                   v->n < 0 ? self->m.derived.n_rotor : v->n);
}

static PyObject* Sim_get_obs(SimObject* self, void* c) {
  (void)c;
  npy_intp n = QWPY_OBS;
  PyObject* a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
  if (a)
    qwpy_obs((const double*)&self->d.sensed.body, self->d.ref_pos, self->d.ref_vel,
             PyArray_DATA((PyArrayObject*)a));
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
  return PyLong_FromUnsignedLongLong(qwpy_steps(&self->m));
}
static PyObject* Sim_get_model(SimObject* self, void* c) {
  (void)c;
  PyTypeObject* t = self->mtype ? self->mtype : &qwpy_ModelType;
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

PyTypeObject qwpy_SimType = {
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
