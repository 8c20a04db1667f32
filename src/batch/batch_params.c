// The batched step's parameter points (docs/performance.md, "Parameter points in a batch"):
// which models may fly in one batch, and their values in the lanes. The one list of what a
// vehicle may have of its own is the parameter table's `own` flag (src/params.c); the one list
// of the values the step reads per vehicle is QW_STEP_PAR_LIST (include/quadwind/types.h),
// which every stage reads from qs_par and nothing else: what is not own is shared, and read
// from the batch's model.
#include <string.h>

#include "batch/batch_internal.h"

// the raw value k of parameter p in m, as bits (+0 for -0: equal values, equal bits)
static uint64_t raw(const qw_model* m, const qw_param* p, int k) {
  const char* base = (const char*)m + p->offset;
  if (p->type == QW_P_DOUBLE || p->type == QW_P_ANGLE) {
    double x = ((const double*)base)[k] + 0.0;
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
  }
  return (uint64_t)(int64_t)((const int*)base)[k];
}

// the fields a QW_P_FLAGS parameter spans (aero.case: aero.flapping and aero.drag, which have
// their own entries): none of its own
static int values(const qw_param* p) { return p->type == QW_P_FLAGS ? 0 : p->count; }

// what two compatible models share besides the table's shared parameters: a rotor lag or none
static int lag(const qw_model* m) { return m->vehicle.motor_tau > 0.0; }

const char* qw_batch_difference(const qw_model* a, const qw_model* b) {
  if (a == b) return NULL;
  if (lag(a) != lag(b)) return "vehicle.motor_tau";  // a rotor lag in one, none in the other
  if (a->wind.field.data != b->wind.field.data) return "wind.field.file";  // one field a batch
  int n;
  const qw_param* tab = qw_params(&n);
  for (int i = 0; i < n; i++) {
    if (tab[i].own) continue;
    for (int k = 0; k < values(&tab[i]); k++)
      if (raw(a, &tab[i], k) != raw(b, &tab[i], k)) return tab[i].key;
  }
  return NULL;
}

int qw_batch_compatible(const qw_model* a, const qw_model* b) {
  if (!a || !b || a->derived.compiled != QW_COMPILED || b->derived.compiled != QW_COMPILED) return 0;
  return qw_batch_difference(a, b) == NULL;
}

uint64_t qw_batch_key(const qw_model* m) {
  if (!m) return 0;
  uint64_t h = 0xcbf29ce484222325u;  // FNV-1a over the shared values
  int n;
  const qw_param* tab = qw_params(&n);
  for (int i = 0; i < n; i++) {
    if (tab[i].own) continue;
    for (int k = 0; k < values(&tab[i]); k++) {
      uint64_t u = raw(m, &tab[i], k);
      for (int b = 0; b < 8; b++) h = (h ^ ((u >> (8 * b)) & 0xFF)) * 0x100000001b3u;
    }
  }
  h = (h ^ (uint64_t)lag(m)) * 0x100000001b3u;
  return (h ^ (uint64_t)(uintptr_t)m->wind.field.data) * 0x100000001b3u;
}

void qb_params_fill(const qw_step_par* p, double* block, int lane, int width) {
  const double* x = (const double*)p;
  const size_t n = sizeof *p / sizeof(double);
  for (size_t i = 0; i < n; i++) block[i * (size_t)width + (size_t)lane] = x[i];
}
