// quadwind-bench --batch: the batched step's vehicle-steps per second at each lane width the
// processor has, and on 1 .. all cores, beside the single-vehicle qw_step, in one run
// (rounds interleaved, medians), so that the machine's load falls on all alike.
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"
#include "qwio_util.h"

int qwc_ncores(void);  // campaign/exec.c

static int cmpd(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

// vehicle-steps per second of `steps` steps of a batch of n at width w (0: qw_step one by one)
typedef struct bjob {
  const qw_model* m;
  const qw_model* const* ms;  // each vehicle its own model (qw_batch_new_each), or NULL
  int n, width;
  long steps;
  double rate;
  double sink;
} bjob;

static void* bjob_run(void* arg) {
  bjob* j = arg;
  uint64_t* seeds = malloc((size_t)j->n * sizeof *seeds);
  if (!seeds) return NULL;
  for (int i = 0; i < j->n; i++) seeds[i] = (uint64_t)i + 1;
  double t0, t1;
  if (j->width == 0) {
    qw_data d;
    int flights = j->n < 8 ? j->n : 8;  // whole flights, as the batch flies them
    t0 = qwio_now_s();
    for (int k = 0; k < flights; k++) {
      qw_reset(j->m, &d, seeds[k]);
      for (long i = 0; i < j->steps; i++) qw_step(j->m, &d);
      j->sink += d.body.pos[0];
    }
    t1 = qwio_now_s();
    j->rate = (double)j->steps * flights / (t1 - t0);
  } else {
    qw_batch* b = j->ms ? qw_batch_new_each(j->ms, j->n, j->width, NULL, 0)
                        : qw_batch_new(j->m, j->n, j->width, NULL, 0);
    if (!b) {
      free(seeds);
      j->rate = 0.0;
      return NULL;
    }
    qw_batch_reset(b, seeds);
    t0 = qwio_now_s();
    for (long i = 0; i < j->steps; i++) qw_batch_step(b);
    t1 = qwio_now_s();
    j->rate = (double)j->steps * j->n / (t1 - t0);
    j->sink += qw_batch_row(b, QW_BF_POS, 0)[0];
    qw_batch_free(b);
  }
  free(seeds);
  return NULL;
}

// one measurement on `threads` threads, each its own batch (or its own vehicles one by one)
static double measure(const qw_model* m, const qw_model* const* ms, int n, int width, long steps,
                      int threads, double* sink) {
  bjob j[64];
  pthread_t th[64];
  if (threads < 1) threads = 1;
  if (threads > 64) threads = 64;
  for (int t = 0; t < 64; t++) j[t] = (bjob){m, ms, n, width, steps, 0.0, 0.0};
  for (int t = 1; t < threads; t++) pthread_create(&th[t], NULL, bjob_run, &j[t]);
  bjob_run(&j[0]);
  double sum = j[0].rate;
  for (int t = 1; t < threads; t++) {
    pthread_join(th[t], NULL);
    sum += j[t].rate;
  }
  for (int t = 0; t < threads; t++) *sink += j[t].sink;
  return sum;
}

// n copies of m, each vehicle its own point: its mass and velocity gains moved apart
// (qw_batch_new_each); 0, or -1 with a message
static int make_points(const qw_model* m, int n, qw_model** pts_out, const qw_model*** ms_out) {
  char key[64], err[256];
  qw_model* pts = malloc((size_t)n * sizeof *pts);
  const qw_model** ms = malloc((size_t)n * sizeof(qw_model*));  // NOLINT(bugprone-sizeof-expression)
  if (!pts || !ms) {
    fprintf(stderr, "quadwind-bench: out of memory\n");
    free(pts);
    free(ms);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    pts[i] = *m;
    pts[i].vehicle.mass *= 1.0 + 1e-3 * (i % 7);
    for (int a = 0; a < 3; a++) pts[i].controller.vel[a].kp *= 1.0 + 2e-3 * (i % 5);
    if (qw_model_compile(&pts[i], key, sizeof key, err, sizeof err)) {
      fprintf(stderr, "quadwind-bench: point %d: %s\n", i, err);
      free(pts);
      free(ms);
      return -1;
    }
    ms[i] = &pts[i];
  }
  *pts_out = pts;
  *ms_out = ms;
  return 0;
}

// the figures: each variant's median, and the bytes per vehicle
static void report(const qw_model* m, const qw_model* const* ms, int n, long steps, int reps,
                   const char* const* kv, int nkv, const int* width, const int* threads, int nv,
                   int pv, const double* med, FILE* out) {
  const int best = qw_batch_best_width();
  fprintf(out, "model: paper hover, everything on (as quadwind-bench)");
  for (int i = 0; i < nkv; i++) fprintf(out, "%s %s", i ? "," : "; with", kv[i]);
  fprintf(out, "; whole %g s flights, "
               "batches of %d vehicles, qw_step on up to 8 flights; median of %d rounds\n",
          (double)steps * m->scenario.dt, n, reps);
  fprintf(out, "single_vehicle_steps_per_second: %.0f (qw_step, one core)\n", med[0]);
  int bv = 0;  // the best width, one model, one core
  for (int v = 1; v < pv; v++)
    if (width[v] == best && threads[v] == 1) bv = v;
  for (int v = 1; v < nv; v++) {
    if (v == pv)
      fprintf(out, "batch_width_%d_points_vehicle_steps_per_second: %.0f (one core, each vehicle its "
                   "own mass and velocity gains; %.2f x single, %.2f x one model)\n",
              width[v], med[v], med[v] / med[0], med[v] / med[bv]);
    else if (threads[v] == 1)
      fprintf(out, "batch_width_%d_vehicle_steps_per_second: %.0f (one core; %.2f x single)\n",
              width[v], med[v], med[v] / med[0]);
    else
      fprintf(out, "batch_width_%d_cores_%d_vehicle_steps_per_second: %.0f (%.2f x single on one core)\n",
              width[v], threads[v], med[v], med[v] / med[0]);
  }
  qw_batch* b = qw_batch_new(m, 1, 1, NULL, 0);
  if (b) fprintf(out, "bytes_per_vehicle: %zu (rows, cold state, result; constant in the flight)\n",
                 qw_batch_bytes_per_vehicle(b));
  qw_batch_free(b);
  b = qw_batch_new_each(ms, n, best, NULL, 0);
  if (b) fprintf(out, "bytes_per_vehicle_points: %zu (each its own model: its parameters too; and each "
                      "distinct model once, %zu)\n",
                 qw_batch_bytes_per_vehicle(b), sizeof(qw_model) + sizeof(qw_data));
  qw_batch_free(b);
}

int qw_bench_batch(int n, double seconds, int reps, const char* const* kv, int nkv, FILE* out) {
  qw_model m = qw_model_default();
  char key[64], err[256];
  for (int i = 0; i < nkv; i++)
    if (qw_param_apply(&m, kv[i], err, sizeof err)) {
      fprintf(stderr, "quadwind-bench: --set %s: %s\n", kv[i], err);
      return 2;
    }
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    fprintf(stderr, "quadwind-bench: %s\n", err);
    return 1;
  }
  long steps = (long)((seconds > 0.0 ? seconds : m.scenario.duration) / m.scenario.dt + 0.5);
  int have = qw_batch_widths(), cores = qwc_ncores();
  if (cores > 64) cores = 64;
  enum { MAXR = 32, MAXV = 5 + 64 };
  if (reps > MAXR) reps = MAXR;
  if (reps < 1) reps = 1;
  // variants: qw_step, widths 1, 4, 8 on one core; the best width on 2 .. cores cores
  int width[MAXV], threads[MAXV], nv = 0;
  width[nv] = 0, threads[nv++] = 1;
  for (int w = 1; w <= 8; w *= 2)
    if (have & (1 << w)) width[nv] = w, threads[nv++] = 1;
  int best = qw_batch_best_width();
  for (int c = 2; c <= cores; c++) width[nv] = best, threads[nv++] = c;
  // and the best width on one core with each vehicle its own point: its mass and velocity
  // gains moved apart (qw_batch_new_each)
  qw_model* pts = NULL;
  const qw_model** ms = NULL;
  if (make_points(&m, n, &pts, &ms)) return 1;
  const int pv = nv;  // the points' variant
  width[nv] = best, threads[nv++] = 1;
  static double r[MAXV][MAXR];
  double sink = 0.0;
  for (int k = 0; k < reps; k++)
    for (int v = 0; v < nv; v++)
      r[v][k] = measure(&m, v == pv ? ms : NULL, n, width[v], steps, threads[v], &sink);
  double med[MAXV] = {0.0};
  for (int v = 0; v < nv; v++) {
    qsort(r[v], (size_t)reps, sizeof r[v][0], cmpd);
    med[v] = r[v][reps / 2];
  }
  report(&m, ms, n, steps, reps, kv, nkv, width, threads, nv, pv, med, out);
  free(pts);
  free(ms);
  if (sink == 12345.678) fprintf(out, "%g\n", sink);
  return 0;
}
