// quadwind fleet: streams of runs on threads. Each thread takes a block of runs from the
// feed, flies it (flight.c: its classes as batches, or each run alone) and hands the results
// back, until the feed has none left. qw_fleet_fly is a stream over a list.
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fleet_internal.h"

typedef struct qf_arg {
  struct qw_fleet_stream* s;
  int t;
} qf_arg;

struct qw_fleet_stream {
  qw_fleet_options o;
  qw_fleet_feed feed;
  int batched;
  int started;
  pthread_t th[QW_FLEET_THREADS_MAX];
  qf_arg args[QW_FLEET_THREADS_MAX];
  pthread_mutex_t mu;
  int failed, stopped;
  char err[512];
};

static void stream_fail(qw_fleet_stream* s, int t, const char* err) {
  pthread_mutex_lock(&s->mu);
  if (!s->failed) snprintf(s->err, sizeof s->err, "%s", err);
  s->failed = 1;
  pthread_mutex_unlock(&s->mu);
  if (s->feed.fail) s->feed.fail(s->feed.ctx, t, err);
}

static void stream_stopped(qw_fleet_stream* s) {
  pthread_mutex_lock(&s->mu);
  s->stopped = 1;
  pthread_mutex_unlock(&s->mu);
}

// blocks until the feed is dry, a stop or a done that says end
static void stream_loop(qw_fleet_stream* s, int t, qf_scratch* sc, qw_fleet_run* runs) {
  const int block = sc->cap;
  for (;;) {
    if (qf_stopping(s->o.stop)) {
      stream_stopped(s);
      return;
    }
    int k = s->feed.take(s->feed.ctx, t, runs, block);
    if (k <= 0) return;
    if (k > block) k = block;
    if (qf_fly_block(&s->o, s->batched, sc, runs, k)) {
      stream_stopped(s);
      return;
    }
    if (s->feed.done(s->feed.ctx, t, runs, sc->res, k)) return;
  }
}

static void* stream_thread(void* arg) {
  qf_arg* a = arg;
  qw_fleet_stream* s = a->s;
  const int block = s->o.block;
  qf_scratch sc;
  qw_fleet_run* runs = malloc((size_t)block * sizeof *runs);
  if (runs && qf_scratch_init(&sc, block) == 0) {
    stream_loop(s, a->t, &sc, runs);
    qf_scratch_free(&sc);
  } else {
    stream_fail(s, a->t, "out of memory (a fleet thread's block)");
  }
  free(runs);
  if (s->feed.leave) s->feed.leave(s->feed.ctx, a->t);
  return NULL;
}

qw_fleet_stream* qw_fleet_stream_start(const qw_fleet_options* o, const qw_fleet_feed* feed,
                                       int* started, char* err, size_t err_sz) {
  *started = 0;
  if (o->threads < 1 || o->threads > QW_FLEET_THREADS_MAX || !feed->take || !feed->done) {
    snprintf(err, err_sz, "fleet: threads = %d must be in 1..%d, and the feed needs take and done",
             o->threads, QW_FLEET_THREADS_MAX);
    return NULL;
  }
  qw_fleet_stream* s = calloc(1, sizeof *s);
  if (!s) {
    snprintf(err, err_sz, "out of memory");
    return NULL;
  }
  s->o = *o;
  if (s->o.block < 1) s->o.block = QW_FLEET_BLOCK;
  s->feed = *feed;
  s->batched = qf_batched(o);
  pthread_mutex_init(&s->mu, NULL);
  for (int t = 0; t < o->threads; t++) {
    s->args[t] = (qf_arg){s, t};
    if (pthread_create(&s->th[t], NULL, stream_thread, &s->args[t]) != 0) break;
    s->started = t + 1;
  }
  *started = s->started;
  if (s->started == 0) {
    snprintf(err, err_sz, "cannot start the fleet's threads");
    pthread_mutex_destroy(&s->mu);
    free(s);
    return NULL;
  }
  return s;
}

int qw_fleet_stream_join(qw_fleet_stream* s, char* err, size_t err_sz) {
  if (!s) return -1;
  for (int t = 0; t < s->started; t++) pthread_join(s->th[t], NULL);
  int rc = s->failed ? -1 : s->stopped ? 1 : 0;
  if (s->failed && err) snprintf(err, err_sz, "%s", s->err);
  pthread_mutex_destroy(&s->mu);
  free(s);
  return rc;
}

// ---------------------------------------------------------------- a list

typedef struct qf_list {
  const qw_fleet_run* runs;
  int64_t n;
  atomic_llong next;
  qw_fleet_result* out;
} qf_list;

static int list_take(void* ctx, int thread, qw_fleet_run* runs, int max) {
  (void)thread;
  qf_list* l = ctx;
  const int64_t j = atomic_fetch_add(&l->next, max);
  int k = 0;
  for (; k < max && j + k < l->n; k++) {
    runs[k] = l->runs[j + k];
    runs[k].id = j + k;
  }
  return k;
}

static int list_done(void* ctx, int thread, const qw_fleet_run* runs, const qw_fleet_result* res,
                     int n) {
  (void)thread;
  qf_list* l = ctx;
  for (int j = 0; j < n; j++) l->out[runs[j].id] = res[j];
  return 0;
}

int qw_fleet_fly(const qw_fleet_options* o, const qw_fleet_run* runs, int64_t n,
                 qw_fleet_result* out, char* err, size_t err_sz) {
  for (int64_t j = 0; j < n; j++)
    if (!runs[j].model || runs[j].model->derived.compiled != QW_COMPILED) {
      snprintf(err, err_sz, "run %lld: the model is not compiled (qw_model_compile)", (long long)j);
      return -1;
    }
  if (n < 1) return 0;
  qw_fleet_options lo = *o;
  const int gains = qw_fleet_gains(runs, n);
  if (gains < 0) {
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  if (!gains && lo.width == 0) lo.lanes = 0;
  // blocks that share the runs among the threads (no run's bits depend on its block)
  const int64_t most = lo.block > 0 ? lo.block : QW_FLEET_BLOCK, t = lo.threads > 0 ? lo.threads : 1;
  const int64_t per = (n + t - 1) / t;
  lo.block = (int)(per < most ? per : most);
  if (lo.threads > n) lo.threads = (int)n;
  qf_list l = {runs, n, 0, out};
  qw_fleet_feed feed = {list_take, list_done, NULL, NULL, &l};
  int started;
  qw_fleet_stream* s = qw_fleet_stream_start(&lo, &feed, &started, err, err_sz);
  return s ? qw_fleet_stream_join(s, err, err_sz) : -1;
}
