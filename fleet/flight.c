// quadwind fleet: the lane policy, one run alone, a batch to its end, and a block of runs
// grouped into batches: the flying every executor of the project does (fleet_internal.h).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"

qw_fleet_options qw_fleet_defaults(void) {
  qw_fleet_options o = {1, QW_FLEET_LANES, 0, QW_FLEET_BLOCK, NULL};
  return o;
}

int qw_fleet_lanes_parse(const char* text) {
  if (!text || !*text) return QW_FLEET_LANES;
  char* end;
  long v = strtol(text, &end, 10);
  if (end == text || v <= 1) return 0;
  return v > QW_FLEET_LANES ? QW_FLEET_LANES : (int)v;
}

// where no vector width runs within the cap, the batch would fly at width 1: qw_step's bits,
// and slower than qw_step itself
int qf_batched(const qw_fleet_options* o) {
  return o->width > 0 || (o->lanes >= 2 && qw_batch_width_for(2, o->lanes) > 1);
}

int qf_width(const qw_fleet_options* o, int n) {
  return o->width > 0 ? o->width : qw_batch_width_for(n, o->lanes);
}

uint64_t qf_steps(const qw_model* m) {
  return (uint64_t)llround(m->scenario.duration / m->scenario.dt);
}

int qf_stopping(atomic_int* stop) {
  return stop && atomic_load_explicit(stop, memory_order_relaxed);
}

int qf_fly_one(const qw_model* m, uint64_t seed, atomic_int* stop, qw_fleet_result* r) {
  qw_data d;
  qw_reset(m, &d, seed);
  qw_stats_init(&r->stats);
  // the step count and loop of qwio_run (io/run.c): `quadwind run --seed S` flies it again
  const uint64_t n = qf_steps(m);
  int rc = QW_OK;
  for (uint64_t i = 1; i <= n; i++) {
    if ((i & 4095u) == 0 && qf_stopping(stop)) return 1;
    rc = qw_step(m, &d);
    if (rc) break;
    qw_stats_add(m, &d, &r->stats);
  }
  r->diverged = rc;
  r->steps = d.step;
  r->time = d.time;
  r->n_clamped = d.n_clamped;
  return 0;
}

int qf_fly_batch(qw_batch* b, const uint64_t* seeds, atomic_int* stop, qw_fleet_result* r) {
  qw_batch_reset(b, seeds);
  // the step count of qf_fly_one; each vehicle's statistics as it adds them
  const uint64_t n = qf_steps(qw_batch_model(b));
  for (uint64_t i = 1; i <= n; i++) {
    if ((i & 4095u) == 0 && qf_stopping(stop)) return 1;
    if (qw_batch_step(b) == 0) break;
  }
  for (int j = 0; j < qw_batch_size(b); j++) qw_batch_result_of(b, j, &r[j]);
  return 0;
}

int qf_scratch_init(qf_scratch* s, int cap) {
  memset(s, 0, sizeof *s);
  s->cap = cap;
  s->cls = malloc((size_t)cap * sizeof *s->cls);
  s->key = malloc((size_t)cap * sizeof *s->key);
  s->order = malloc((size_t)cap * sizeof *s->order);
  s->ms = malloc((size_t)cap * sizeof(const qw_model*));
  s->seeds = malloc((size_t)cap * sizeof *s->seeds);
  s->cres = malloc((size_t)cap * sizeof *s->cres);
  s->res = malloc((size_t)cap * sizeof *s->res);
  if (s->cls && s->key && s->order && s->ms && s->seeds && s->cres && s->res) return 0;
  qf_scratch_free(s);
  return -1;
}

void qf_scratch_free(qf_scratch* s) {
  free(s->cls);
  free(s->key);
  free(s->order);
  free(s->ms);
  free(s->seeds);
  free(s->cres);
  free(s->res);
  memset(s, 0, sizeof *s);
}

// each run's class: the first run of the block whose model is its own, or one it can share a
// batch with (qw_batch_key, then qw_batch_compatible)
static void classes(qf_scratch* s, const qw_fleet_run* runs, int k) {
  for (int i = 0; i < k; i++) {
    s->cls[i] = -1;
    for (int j = 0; j < i && s->cls[i] < 0; j++)
      if (runs[j].model == runs[i].model) s->cls[i] = s->cls[j];
    if (s->cls[i] >= 0) continue;
    s->cls[i] = i;
    s->key[i] = qw_batch_key(runs[i].model);
    for (int q = 0; q < i; q++)
      if (s->cls[q] == q && s->key[q] == s->key[i] &&
          qw_batch_compatible(runs[q].model, runs[i].model)) {
        s->cls[i] = q;
        break;
      }
  }
}

// the n runs gathered in s (ms, seeds) as one batch into s->cres; single: of one model. A
// class the batched step does not take (qw_batch_new refuses its models: the same for every
// class of them) flies run by run with qw_step.
static int fly_class(const qw_fleet_options* o, qf_scratch* s, int n, int single) {
  const int width = qf_width(o, n);
  qw_batch* b = single ? qw_batch_new(s->ms[0], n, width, NULL, 0)
                       : qw_batch_new_each(s->ms, n, width, NULL, 0);
  if (!b) {
    for (int j = 0; j < n; j++)
      if (qf_fly_one(s->ms[j], s->seeds[j], o->stop, &s->cres[j])) return 1;
    return 0;
  }
  int rc = qf_fly_batch(b, s->seeds, o->stop, s->cres);
  qw_batch_free(b);
  return rc;
}

int qf_fly_block(const qw_fleet_options* o, int batched, qf_scratch* s, const qw_fleet_run* runs,
                 int k) {
  if (!batched) {
    for (int i = 0; i < k; i++)
      if (qf_fly_one(runs[i].model, runs[i].seed, o->stop, &s->res[i])) return 1;
    return 0;
  }
  classes(s, runs, k);
  for (int c = 0; c < k; c++) {
    if (s->cls[c] != c) continue;
    int n = 0, single = 1;
    for (int i = c; i < k; i++)
      if (s->cls[i] == c) {
        s->order[n] = i;
        s->ms[n] = runs[i].model;
        s->seeds[n++] = runs[i].seed;
        single &= runs[i].model == runs[c].model;
      }
    int rc = fly_class(o, s, n, single);
    if (rc) return rc;
    for (int j = 0; j < n; j++) s->res[s->order[j]] = s->cres[j];
  }
  return 0;
}

// ---------------------------------------------------------------- qw_fleet_gains

static int cmp_ptr(const void* a, const void* b) {
  const uintptr_t x = (uintptr_t) * (const qw_model* const*)a;
  const uintptr_t y = (uintptr_t) * (const qw_model* const*)b;
  return x < y ? -1 : x > y;
}

typedef struct keyed {
  uint64_t key;
  const qw_model* m;
} keyed;

static int cmp_key(const void* a, const void* b) {
  const uint64_t x = ((const keyed*)a)->key, y = ((const keyed*)b)->key;
  return x < y ? -1 : x > y;
}

// 1 if two of the distinct models u[0..n-1] can share a batch
static int any_compatible(const qw_model** u, int64_t n) {
  keyed* k = malloc((size_t)(n > 0 ? n : 1) * sizeof *k);
  if (!k) return -1;
  for (int64_t i = 0; i < n; i++) k[i] = (keyed){qw_batch_key(u[i]), u[i]};
  qsort(k, (size_t)n, sizeof *k, cmp_key);
  int found = 0;
  // compatible models have equal keys: pairs within each run of equal keys
  for (int64_t a = 0; a < n && !found; a++)
    for (int64_t b = a + 1; b < n && k[b].key == k[a].key && !found; b++)
      found = qw_batch_compatible(k[a].m, k[b].m);
  free(k);
  return found;
}

int qw_fleet_gains(const qw_fleet_run* runs, int64_t n) {
  if (n < 2) return 0;
  const qw_model** u = malloc((size_t)n * sizeof(const qw_model*));
  if (!u) return -1;
  for (int64_t i = 0; i < n; i++) u[i] = runs[i].model;
  qsort(u, (size_t)n, sizeof(const qw_model*), cmp_ptr);
  int64_t m = 0;
  int twice = 0;
  for (int64_t i = 0; i < n; i++) {
    if (m > 0 && u[m - 1] == u[i]) twice = 1;
    else u[m++] = u[i];
  }
  int r = twice ? 1 : any_compatible(u, m);
  free(u);
  return r;
}
