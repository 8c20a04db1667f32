// quadwind campaign: running the flights. The fleet's threads (include/quadwind/fleet.h)
// take blocks of up to QWC_BLOCK runs, fly each block's runs that can fly together (of one
// parameter point, or of points that differ only in values each vehicle may have of its own)
// as one batch (the vector lanes of include/quadwind/batch.h) and push each finished record
// into a bounded queue; the main thread
// drains it. On rank 0 the records pass through a bounded reorder window and
// reach the caller in run order; no run is handed out that would not fit in
// it, so the memory is that window's, whatever the number of runs. Without MPI (or on rank 0) the workers share an atomic counter
// over the list of pending runs. In an MPI build rank 0 also hands out blocks
// of that list on request (exec_mpi.c: smaller blocks as the end nears, so
// ranks of unequal speed finish together); the other ranks' main threads ask
// for work when their threads are about to run dry and send their records to
// rank 0, and only rank 0's main thread calls back the caller.
// One const qw_model per point of a worker's block, one qw_data per run: the
// memory of a worker does not grow with the flight or the campaign.
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "exec.h"
#include "quadwind/fleet.h"

int qwc_ncores(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : (n > 1024 ? 1024 : (int)n);
}

// ---------------------------------------------------------------- the queue

int qwc_pool_stopping(qwc_pool* sh) {
  return atomic_load_explicit(&sh->halt, memory_order_relaxed) ||
         (sh->stop && atomic_load_explicit(sh->stop, memory_order_relaxed));
}

void qwc_pool_halt(qwc_pool* sh) {
  atomic_store(&sh->halt, 1);
  pthread_mutex_lock(&sh->mu);
  pthread_cond_broadcast(&sh->more);
  pthread_mutex_unlock(&sh->mu);
}

void qwc_pool_check_stop(qwc_pool* sh) {
  if (sh->stop && atomic_load(sh->stop) && !atomic_load(&sh->halt)) qwc_pool_halt(sh);
}

int qwc_pool_window_wait(qwc_pool* sh, int64_t last) {
  if (last < atomic_load(&sh->limit)) return 0;
  pthread_mutex_lock(&sh->mu);
  atomic_fetch_add(&sh->waiting, 1);
  while (last >= atomic_load(&sh->limit) && !qwc_pool_stopping(sh))
    pthread_cond_wait(&sh->more, &sh->mu);
  atomic_fetch_sub(&sh->waiting, 1);
  pthread_mutex_unlock(&sh->mu);
  return qwc_pool_stopping(sh);
}

// up to max consecutive positions of the pending list to fly, into pos; 0 when there are
// none (or we stop)
static int take(qwc_pool* sh, int max, int64_t* pos) {
  if (qwc_pool_stopping(sh)) return 0;
  if (sh->local) {
    if (max > sh->block) max = sh->block;
    int64_t j = atomic_fetch_add(&sh->next, max);
    int k = 0;
    for (; k < max && j + k < sh->nlist; k++) pos[k] = j + k;
    return k > 0 && !qwc_pool_window_wait(sh, pos[k - 1]) ? k : 0;
  }
  // the blocks rank 0 granted lie inside its window already
  pthread_mutex_lock(&sh->mu);
  while (sh->ngrants == 0 && !sh->exhausted && !qwc_pool_stopping(sh))
    pthread_cond_wait(&sh->more, &sh->mu);
  int k = 0;
  while (k < max && sh->ngrants > 0 && !qwc_pool_stopping(sh)) {
    pos[k++] = sh->gstart[sh->ghead]++;
    sh->queued--;
    if (--sh->gcount[sh->ghead] == 0) {
      sh->ghead = (sh->ghead + 1) % QWC_GRANTS;
      sh->ngrants--;
    }
  }
  pthread_mutex_unlock(&sh->mu);
  return k;
}

static void fail(qwc_pool* sh, const char* err) {
  pthread_mutex_lock(&sh->mu);
  if (!sh->failed) snprintf(sh->err, sizeof sh->err, "%s", err);
  sh->failed = 1;
  pthread_mutex_unlock(&sh->mu);
  qwc_pool_halt(sh);
}

static void push(qwc_pool* sh, const qwc_rec* r) {
  pthread_mutex_lock(&sh->mu);
  while (sh->count == QWC_QCAP) pthread_cond_wait(&sh->not_full, &sh->mu);
  sh->ring[(sh->head + sh->count) % QWC_QCAP] = *r;
  sh->count++;
  pthread_cond_signal(&sh->not_empty);
  pthread_mutex_unlock(&sh->mu);
}

// 1 if runs of different points can fly in one batch: the first point and the next along
// some axis differ only in values each vehicle may have of its own (qw_batch_compatible)
static int points_share(const qwc_campaign* c) {
  if (qwc_campaign_points(c) < 2) return 0;
  qw_model* m = malloc(2 * sizeof *m);
  if (!m) return 0;
  char err[512];
  int share = 0;
  if (qwc_campaign_model(c, 0, &m[0], err, sizeof err) == 0)
    for (int k = 0; k < (c->zip ? 1 : c->naxes) && !share; k++) {
      if (!c->zip && c->ax[k].n < 2) continue;
      if (qwc_campaign_model(c, c->zip ? 1 : c->stride[k], &m[1], err, sizeof err) == 0)
        share = qw_batch_compatible(&m[0], &m[1]);
    }
  free(m);
  return share;
}

// the fleet's lane policy for the campaign: the caller's, but every run alone where every
// batch would be of one run (one seed a point, and no two points fly together): decided for
// the whole campaign, never by block or thread, so that no run's arithmetic depends on them
static int campaign_lanes(const qwc_exec* e) {
  return e->c->seeds < 2 && !points_share(e->c) ? 0 : e->lanes;
}

// ---------------------------------------------------------------- the fleet's feed
// The fleet's threads (include/quadwind/fleet.h) take blocks of the pending runs here, fly
// the runs of a block that can fly together as one batch and hand the records back.

// a thread's models: one per parameter point of its block
typedef struct wmodels {
  qw_model pm[QWC_BLOCK];
  int64_t point[QWC_BLOCK];
  int64_t pos[QWC_BLOCK];
} wmodels;

typedef struct feed {
  qwc_pool* sh;
  wmodels* wm[QW_FLEET_THREADS_MAX];
} feed;

static int feed_take(void* ctx, int t, qw_fleet_run* runs, int max) {
  feed* fd = ctx;
  qwc_pool* sh = fd->sh;
  if (!fd->wm[t] && !(fd->wm[t] = malloc(sizeof *fd->wm[t]))) {
    fail(sh, "out of memory (a worker's models)");
    return 0;
  }
  wmodels* wm = fd->wm[t];
  const int k = take(sh, max < QWC_BLOCK ? max : QWC_BLOCK, wm->pos);
  int np = 0;
  for (int i = 0; i < k; i++) {
    const int64_t run = qwc_pool_run(sh, wm->pos[i]), point = run / sh->c->seeds;
    int p = np - 1;
    while (p >= 0 && wm->point[p] != point) p--;
    if (p < 0) {
      char err[512];
      p = np++;
      wm->point[p] = point;
      if (qwc_campaign_model(sh->c, point, &wm->pm[p], err, sizeof err)) {
        fail(sh, err);
        return 0;
      }
    }
    runs[i] = (qw_fleet_run){&wm->pm[p], qwc_campaign_seed_of(sh->c, run), run};
  }
  return k;
}

static int feed_done(void* ctx, int t, const qw_fleet_run* runs, const qw_fleet_result* res,
                     int n) {
  (void)t;
  feed* fd = ctx;
  for (int i = 0; i < n; i++) {
    qwc_rec r;
    qwc_rec_of(runs[i].model, runs[i].id, &res[i], &r);
    push(fd->sh, &r);
  }
  return 0;
}

static void feed_fail(void* ctx, int t, const char* err) {
  (void)t;
  fail(((feed*)ctx)->sh, err);
}

static void feed_leave(void* ctx, int t) {
  feed* fd = ctx;
  qwc_pool* sh = fd->sh;
  free(fd->wm[t]);
  fd->wm[t] = NULL;
  pthread_mutex_lock(&sh->mu);
  sh->alive--;
  pthread_cond_signal(&sh->not_empty);
  pthread_mutex_unlock(&sh->mu);
}


int qwc_pool_drain(qwc_pool* sh, qwc_rec* out, int max, double wait_s, int* alive) {
  pthread_mutex_lock(&sh->mu);
  if (sh->count == 0 && sh->alive > 0 && wait_s > 0) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    long ns = ts.tv_nsec + (long)(wait_s * 1e9);
    ts.tv_sec += ns / 1000000000L;
    ts.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&sh->not_empty, &sh->mu, &ts);
  }
  int n = 0;
  while (n < max && sh->count > 0) {
    out[n++] = sh->ring[sh->head];
    sh->head = (sh->head + 1) % QWC_QCAP;
    sh->count--;
  }
  if (n) pthread_cond_broadcast(&sh->not_full);
  *alive = sh->alive;
  pthread_mutex_unlock(&sh->mu);
  return n;
}

void qwc_deliver(qwc_exec* e, qwc_pool* sh, const qwc_rec* recs, int n, int* cb_failed) {
  for (int i = 0; i < n; i++) {
    int64_t pos = recs[i].run - sh->first;
    // every position handed out lies in [wpos, wpos + wcap): it has its slot
    if (pos < sh->wpos || pos >= sh->wpos + sh->wcap || sh->wfull[pos % sh->wcap]) continue;
    e->finished++;
    e->steps += recs[i].steps;
    sh->win[pos % sh->wcap] = recs[i];
    sh->wfull[pos % sh->wcap] = 1;
  }
  int64_t w0 = sh->wpos;
  while (sh->wpos < sh->nlist && sh->wfull[sh->wpos % sh->wcap]) {
    int64_t slot = sh->wpos % sh->wcap;
    if (!*cb_failed && e->on_rec && e->on_rec(e->ctx, &sh->win[slot])) {
      *cb_failed = 1;
      qwc_pool_halt(sh);
    }
    sh->wfull[slot] = 0;
    sh->wpos++;
  }
  if (sh->wpos == w0) return;
  atomic_store(&sh->limit, sh->wpos + sh->wcap);
  if (atomic_load(&sh->waiting)) {
    pthread_mutex_lock(&sh->mu);
    pthread_cond_broadcast(&sh->more);
    pthread_mutex_unlock(&sh->mu);
  }
}

// ---------------------------------------------------------------- execute

// the reorder window: twice what can be in flight at once, over every rank
// (each thread's block, its rank's queue, the batch on its way to rank 0 and
// the positions granted ahead of its threads), so that the hand-out rarely
// waits for it
// (test hook: QUADWIND_TEST_WINDOW=N makes it N records, to see the hand-out wait)
static int64_t window_records(int64_t total_jobs, int ranks) {
  const char* t = getenv("QUADWIND_TEST_WINDOW");
  if (t && atoll(t) > 0) return atoll(t);
  int64_t w = 2 * (total_jobs * (QWC_BLOCK + 5) + (int64_t)ranks * (QWC_QCAP + QWC_BATCH));
  return w < QWC_WINDOW_MIN ? QWC_WINDOW_MIN : w;
}

static void pool_init(qwc_pool* sh, const qwc_campaign* c, int64_t first, int local,
                      atomic_int* stop) {
  sh->c = c;
  sh->first = first;
  sh->nlist = c->runs - first;
  sh->local = local;
  atomic_init(&sh->next, 0);
  atomic_init(&sh->limit, sh->wcap);
  atomic_init(&sh->waiting, 0);
  atomic_init(&sh->halt, 0);
  sh->stop = stop;
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_mutex_init(&sh->mu, NULL);
  pthread_cond_init(&sh->not_empty, &ca);
  pthread_cond_init(&sh->not_full, &ca);
  pthread_cond_init(&sh->more, &ca);
  pthread_condattr_destroy(&ca);
}

static void pool_destroy(qwc_pool* sh) {
  pthread_mutex_destroy(&sh->mu);
  pthread_cond_destroy(&sh->not_empty);
  pthread_cond_destroy(&sh->not_full);
  pthread_cond_destroy(&sh->more);
}

// the fleet's threads over the pending runs, jobs of them; *started: how many run
static qw_fleet_stream* start_fleet(const qwc_exec* e, qwc_pool* sh, feed* fd, int jobs,
                                    int* started) {
  *started = 0;
  if (jobs < 1) return NULL;
  qw_fleet_options o = qw_fleet_defaults();
  o.threads = jobs;
  o.lanes = campaign_lanes(e);
  o.block = QWC_BLOCK;
  o.stop = &sh->halt;
  const qw_fleet_feed f = {feed_take, feed_done, feed_fail, feed_leave, fd};
  fd->sh = sh;
  pthread_mutex_lock(&sh->mu);
  sh->alive = jobs;  // each thread leaves once (feed_leave)
  pthread_mutex_unlock(&sh->mu);
  char err[256];
  qw_fleet_stream* s = qw_fleet_stream_start(&o, &f, started, err, sizeof err);
  pthread_mutex_lock(&sh->mu);
  sh->alive -= jobs - *started;
  pthread_mutex_unlock(&sh->mu);
  return s;
}

// rank 0's main thread: records to the caller, the other ranks served, the
// ticks, until every worker here and every other rank is done
static void collect(qwc_exec* e, qwc_pool* sh, qwc_ranks* rk, qwc_rec* batch, int alive,
                    int* cb_failed) {
  double last_tick = qwio_now_s();
  int n = 0;
  for (;;) {
    qwc_pool_check_stop(sh);
    // records come fast (short flights): a millisecond's nap lets them gather,
    // rather than a wake-up per record; none: wait for the first
    if (n > 0 && n < QWC_BATCH) {
      struct timespec nap = {0, 1000000L};
      nanosleep(&nap, NULL);
    }
    n = qwc_pool_drain(sh, batch, QWC_BATCH, rk->size > 1 ? 0.002 : 0.1, &alive);
    qwc_deliver(e, sh, batch, n, cb_failed);
    if (rk->size > 1) qwc_ranks_serve(rk, sh, e, cb_failed);
    double t = qwio_now_s();
    if (e->on_tick && t - last_tick >= 0.1) {
      e->on_tick(e->ctx);
      last_tick = t;
    }
    if (alive > 0) continue;
    pthread_mutex_lock(&sh->mu);
    int left = sh->count;
    pthread_mutex_unlock(&sh->mu);
    if (left || qwc_ranks_busy(rk)) continue;
    break;
  }
}

// the result of an execution from what happened in it
static int outcome(qwc_pool* sh, int rc, int cb_failed, char* err, size_t err_sz) {
  if (sh->failed && rc == 0) {
    qwio_set_err(err, err_sz, "%s", sh->err);
    rc = -1;
  }
  if (cb_failed && rc == 0) {
    qwio_set_err(err, err_sz, "writing the results failed");
    rc = -1;
  }
  if (rc == 0 && sh->stop && atomic_load(sh->stop)) rc = 1;
  return rc;
}

int qwc_campaign_execute(qwc_exec* e, char* err, size_t err_sz) {
  qwc_ranks rk;
  qwc_ranks_open(&rk);
  e->finished = 0;
  e->steps = 0;
  int jobs = e->jobs < 1 ? 1 : e->jobs > QW_FLEET_THREADS_MAX ? QW_FLEET_THREADS_MAX : e->jobs;
  int64_t first = e->first < 0 ? 0 : e->first > e->c->runs ? e->c->runs : e->first, total = 0;
  qwc_ranks_share(&rk, &first, jobs, &total);
  qwc_pool* sh = calloc(1, sizeof *sh);
  qwc_rec* batch = malloc(QWC_BATCH * sizeof *batch);
  if (sh && rk.rank == 0) {
    sh->wcap = window_records(total, rk.size);
    int64_t blk = sh->wcap / (total > 0 ? total : 1);
    sh->block = blk < 1 ? 1 : blk > QWC_BLOCK ? QWC_BLOCK : (int)blk;
    sh->win = malloc((size_t)sh->wcap * sizeof *sh->win);
    sh->wfull = calloc((size_t)sh->wcap, 1);
  }
  if (!sh || !batch || (rk.rank == 0 && (!sh->win || !sh->wfull))) {
    if (sh) free(sh->win), free(sh->wfull);
    free(sh), free(batch);
    qwio_set_err(err, err_sz, "out of memory");
    return -1;
  }
  pool_init(sh, e->c, first, rk.rank == 0, e->stop);
  int64_t nl = sh->nlist;
  if (jobs > nl) jobs = nl > 0 ? (int)nl : 0;
  feed* fd = calloc(1, sizeof *fd);
  int started = 0;
  qw_fleet_stream* fleet = fd ? start_fleet(e, sh, fd, jobs, &started) : NULL;
  int rc = 0, cb_failed = 0;
  if (jobs > 0 && started == 0) {
    qwio_set_err(err, err_sz, "cannot start worker threads: %s", strerror(errno));
    rc = -1;
    qwc_pool_halt(sh);
  }
  if (rk.rank > 0) {
    qwc_ranks_work(&rk, sh, batch, jobs);
  } else {
    if (rk.size > 1 && qwc_ranks_serve_begin(&rk)) {
      qwio_set_err(err, err_sz, "out of memory");
      rc = -1;
      qwc_pool_halt(sh);
    }
    collect(e, sh, &rk, batch, started, &cb_failed);
  }
  qwc_ranks_close(&rk);
  if (fleet) qw_fleet_stream_join(fleet, NULL, 0);  // its failures are the pool's (feed_fail)
  free(fd);
  rc = outcome(sh, rc, cb_failed, err, err_sz);
  pool_destroy(sh);
  free(sh->win);
  free(sh->wfull);
  free(sh);
  free(batch);
  return rc;
}
