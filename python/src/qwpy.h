// quadwind._core: what the binding's files share (the objects' types, argument parsing,
// arrays, summaries). Binding code only: every step, table and check is the library's
// (the core, io, the fleet); docs/python.md describes the package.
#ifndef QWPY_H
#define QWPY_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL qwpy_ARRAY_API
#ifndef QWPY_IMPORT_ARRAY  // module.c imports numpy's C API, the others use it
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include <stdint.h>

#include "quadwind/fleet.h"
#include "quadwind/quadwind.h"

#define QWPY_OBS 13  // observation: position error, velocity error, quaternion, rates

// ---------------------------------------------------------------- the objects

typedef struct {
  PyObject_HEAD
  qw_model m;
} ModelObject;

extern PyTypeObject qwpy_ModelType, qwpy_SimType, qwpy_BatchType;
#define Model_Check(o) PyObject_TypeCheck(o, &qwpy_ModelType)

// ---------------------------------------------------------------- arguments (common.c)

// ValueError with printf's formatting (PyErr_Format has no %g); NULL
PyObject* qwpy_value_error(const char* fmt, ...);
// a seed: an int in 0 .. 2**64-1 (what names it in messages); 0 or -1 with an exception
int qwpy_seed(PyObject* o, const char* what, uint64_t* seed);
// n seeds from an int s (vehicle i gets s + i) or an (n,) integer array; None leaves out as
// it is; 0 or -1 with an exception
int qwpy_seeds(PyObject* o, int n, uint64_t* out);
// a command level from a name or an int (QW_CMD_LEVEL_LIST); -1 with an exception
int qwpy_level(PyObject* o);
// a float64, C-contiguous, aligned array of ndim dimensions; NULL with TypeError/ValueError
PyArrayObject* qwpy_want_f64(PyObject* o, int ndim, const char* what);
// a read-only 1-D view of n doubles at p, kept alive by base
PyObject* qwpy_view(PyObject* base, double* p, npy_intp n);
// a tuple of n floats
PyObject* qwpy_tuple(const double* v, int n);
// a finite value as a float, anything else as None (as JSON writes them)
PyObject* qwpy_num(double v);

// ---------------------------------------------------------------- models (model.c)

// raise ValueError (with .key) for a model that does not compile; 0 if it does
int qwpy_compile(qw_model* m);
// a compiled copy of a Model argument; -1 with an exception
int qwpy_model_arg(PyObject* o, qw_model* out);
// steps of m's scenario (duration / dt, as qwio_run counts them)
uint64_t qwpy_steps(const qw_model* m);

// ---------------------------------------------------------------- results (summary.c)

// summary.json of a flight: its model, result and seed; NaN -> None
PyObject* qwpy_summary(const qw_model* m, const qw_fleet_result* r, uint64_t seed);
// the runs table: models, results and seeds of n runs, column by column
PyObject* qwpy_table(const qw_model* const* ms, const qw_fleet_result* r, const uint64_t* seeds,
                     int n);
// the observation from what the controller senses (the body's 13 values) and the reference
void qwpy_obs(const double* sensed, const double* ref_pos, const double* ref_vel, double* obs);

// ---------------------------------------------------------------- functions of the module

PyObject* qwpy_params(PyObject* self, PyObject* noargs);      // model.c
PyObject* qwpy_set_aero_case(PyObject* self, PyObject* args);  // model.c
PyObject* qwpy_aero_case(PyObject* self, PyObject* mo);        // model.c
PyObject* qwpy_wind(PyObject* self, PyObject* args, PyObject* kw);   // wind.c
PyObject* qwpy_sweep(PyObject* self, PyObject* args, PyObject* kw);  // batch.c

#endif
