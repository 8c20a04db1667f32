// Campaigns: running the flights. Worker threads take runs one at a time from
// this process's list (an atomic counter) and push each finished record into a
// bounded queue; the main thread drains it. In an MPI build the pending runs are
// dealt to the ranks in interleaved blocks, the other ranks' main threads send
// their records to rank 0, and only rank 0's main thread calls back the caller.
// One const qw_model per worker and parameter point, one qw_data per run: the
// memory of a worker does not grow with the flight or the campaign.
#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define QWC_CAMPAIGN_INTERNAL
#include "sweep.h"

#ifdef QUADWIND_MPI
#include <mpi.h>
#endif

int qwc_ncores(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : (n > 1024 ? 1024 : (int)n);
}

#ifdef QUADWIND_MPI
// a millisecond's sleep while only waiting for messages (MPI's blocking calls
// poll at full speed and would take a core from the workers)
static void nap(void) {
  struct timespec ts = {0, 1000000L};
  nanosleep(&ts, NULL);
}
#endif

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// ---------------------------------------------------------------- MPI helpers

void qwc_mpi_begin(int* argc, char*** argv, qwc_mpi* mp) {
  memset(mp, 0, sizeof *mp);
  mp->size = mp->local_size = 1;
#ifdef QUADWIND_MPI
  // only under a launcher: a plain `quadwind sweep` stays a threaded run
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK")) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  mp->active = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &mp->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &mp->size);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, mp->rank, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &mp->local_size);
  MPI_Comm_free(&local);
#else
  (void)argc;
  (void)argv;
#endif
}

void qwc_mpi_end(const qwc_mpi* mp) {
#ifdef QUADWIND_MPI
  if (mp->active) MPI_Finalize();
#else
  (void)mp;
#endif
}

void qwc_mpi_bcast_int(const qwc_mpi* mp, int* v) {
#ifdef QUADWIND_MPI
  if (mp->active && mp->size > 1) MPI_Bcast(v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
  (void)mp;
  (void)v;
#endif
}

void qwc_mpi_bcast_bytes(const qwc_mpi* mp, void* buf, size_t n) {
#ifdef QUADWIND_MPI
  if (!mp->active || mp->size < 2) return;
  char* p = buf;
  while (n > 0) {
    int k = n > (1u << 30) ? (1 << 30) : (int)n;
    MPI_Bcast(p, k, MPI_BYTE, 0, MPI_COMM_WORLD);
    p += k;
    n -= (size_t)k;
  }
#else
  (void)mp;
  (void)buf;
  (void)n;
#endif
}

// ---------------------------------------------------------------- the queue

#define QCAP 1024
#define BATCH 256

typedef struct shared {
  const qwc_campaign* c;
  const int64_t* list;
  int64_t nlist;
  atomic_llong next;
  atomic_int* stop;   // the caller's flag (signals)
  atomic_int halt;    // ours: an error, or rank 0 said stop
  pthread_mutex_t mu;
  pthread_cond_t not_empty, not_full;
  qwc_rec ring[QCAP];
  int head, count;
  int alive;          // workers still running
  char err[512];
  int failed;
} shared;

static int stopping(shared* sh) {
  return atomic_load_explicit(&sh->halt, memory_order_relaxed) ||
         (sh->stop && atomic_load_explicit(sh->stop, memory_order_relaxed));
}

static void* worker(void* arg) {
  shared* sh = arg;
  qw_model m;
  int64_t cur = -1;
  for (;;) {
    if (stopping(sh)) break;
    int64_t j = atomic_fetch_add(&sh->next, 1);
    if (j >= sh->nlist) break;
    int64_t run = sh->list[j];
    int64_t point = run / sh->c->seeds;
    if (point != cur) {
      char err[512];
      if (qwc_campaign_model(sh->c, point, &m, err, sizeof err)) {
        pthread_mutex_lock(&sh->mu);
        if (!sh->failed) snprintf(sh->err, sizeof sh->err, "%s", err);
        sh->failed = 1;
        pthread_mutex_unlock(&sh->mu);
        atomic_store(&sh->halt, 1);
        break;
      }
      cur = point;
    }
    qwc_rec r;
    memset(&r, 0, sizeof r);
    r.run = run;
    if (qwc_campaign_fly(&m, qwc_campaign_seed_of(sh->c, run), &sh->halt, &r)) break;
    pthread_mutex_lock(&sh->mu);
    while (sh->count == QCAP) pthread_cond_wait(&sh->not_full, &sh->mu);
    sh->ring[(sh->head + sh->count) % QCAP] = r;
    sh->count++;
    pthread_cond_signal(&sh->not_empty);
    pthread_mutex_unlock(&sh->mu);
  }
  pthread_mutex_lock(&sh->mu);
  sh->alive--;
  pthread_cond_signal(&sh->not_empty);
  pthread_mutex_unlock(&sh->mu);
  return NULL;
}

// take up to max records; waits up to wait_s for the first. Returns the count,
// and *alive the workers still running.
static int drain(shared* sh, qwc_rec* out, int max, double wait_s, int* alive) {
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
    sh->head = (sh->head + 1) % QCAP;
    sh->count--;
  }
  if (n) pthread_cond_broadcast(&sh->not_full);
  *alive = sh->alive;
  pthread_mutex_unlock(&sh->mu);
  return n;
}

// ---------------------------------------------------------------- execute

enum { TAG_RESULTS = 11, TAG_DONE = 12, TAG_STOP = 13, TAG_FINAL = 14 };

int qwc_campaign_execute(qwc_exec* e, char* err, size_t err_sz) {
  const qwc_campaign* c = e->c;
  int rank = 0, size = 1;
#ifdef QUADWIND_MPI
  int mpi_on = 0;
  MPI_Initialized(&mpi_on);
  if (mpi_on) {
    int fin = 0;
    MPI_Finalized(&fin);
    if (fin) mpi_on = 0;
  }
  if (mpi_on) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
#endif
  e->finished = 0;
  e->steps = 0;
  int64_t runs = c->runs;
  size_t nbytes = (size_t)((runs + 7) / 8);
  uint8_t* done = calloc(nbytes ? nbytes : 1, 1);
  if (!done) {
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  if (rank == 0 && e->done) memcpy(done, e->done, nbytes);
#ifdef QUADWIND_MPI
  if (size > 1) {
    qwc_mpi mp = {1, rank, size, 1};
    qwc_mpi_bcast_bytes(&mp, done, nbytes);
  }
#endif
  // this rank's share of the pending runs: blocks of 8, dealt round the ranks
  int64_t npend = 0;
  for (int64_t i = 0; i < runs; i++)
    if (!(done[i >> 3] & (1u << (i & 7)))) npend++;
  int64_t* list = malloc((size_t)(npend > 0 ? npend : 1) * sizeof *list);
  shared* sh = calloc(1, sizeof *sh);
  qwc_rec* batch = malloc(BATCH * sizeof *batch);
  if (!list || !sh || !batch) {
    free(done), free(list), free(sh), free(batch);
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  int64_t nl = 0, j = 0;
  for (int64_t i = 0; i < runs; i++) {
    if (done[i >> 3] & (1u << (i & 7))) continue;
    if ((j / 8) % size == rank) list[nl++] = i;
    j++;
  }
  free(done);

  sh->c = c;
  sh->list = list;
  sh->nlist = nl;
  atomic_init(&sh->next, 0);
  atomic_init(&sh->halt, 0);
  sh->stop = e->stop;
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_mutex_init(&sh->mu, NULL);
  pthread_cond_init(&sh->not_empty, &ca);
  pthread_cond_init(&sh->not_full, &ca);
  pthread_condattr_destroy(&ca);

  int jobs = e->jobs < 1 ? 1 : e->jobs;
  if (jobs > nl) jobs = nl > 0 ? (int)nl : 0;
  pthread_t* th = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *th);
  sh->alive = 0;
  int started = 0;
  for (int t = 0; th && t < jobs; t++) {
    pthread_mutex_lock(&sh->mu);
    sh->alive++;
    pthread_mutex_unlock(&sh->mu);
    if (pthread_create(&th[t], NULL, worker, sh) != 0) {
      pthread_mutex_lock(&sh->mu);
      sh->alive--;
      pthread_mutex_unlock(&sh->mu);
      break;
    }
    started++;
  }
  int rc = 0;
  if (jobs > 0 && started == 0) {
    snprintf(err, err_sz, "cannot start worker threads: %s", strerror(errno));
    rc = -1;
    atomic_store(&sh->halt, 1);
  }

  double last_tick = now_s();
  int alive = started;
  int cb_failed = 0;
#ifdef QUADWIND_MPI
  int ranks_done = 0, stop_sent = 0;
  MPI_Request* reqs = NULL;
  int nreq = 0;
  if (size > 1 && rank == 0) reqs = calloc((size_t)(2 * size), sizeof *reqs);
  qwc_rec* rbuf = size > 1 && rank == 0 ? malloc(BATCH * sizeof *rbuf) : NULL;
  int nb = 0;  // records waiting to be sent (rank > 0)
  double last_send = last_tick;
#endif
  for (;;) {
    // 1. our own workers
    int n;
#ifdef QUADWIND_MPI
    if (rank > 0) {
      n = drain(sh, batch + nb, BATCH - nb, 0.005, &alive);
      nb += n;
      double t = now_s();
      if (nb == BATCH || (nb > 0 && t - last_send > 0.05) || (alive == 0 && sh->count == 0)) {
        int last = alive == 0;
        pthread_mutex_lock(&sh->mu);
        last = last && sh->count == 0;
        pthread_mutex_unlock(&sh->mu);
        MPI_Send(batch, nb * (int)sizeof *batch, MPI_BYTE, 0, last ? TAG_DONE : TAG_RESULTS,
                 MPI_COMM_WORLD);
        nb = 0;
        last_send = t;
        if (last) break;
      }
      int flag = 0;
      MPI_Iprobe(0, TAG_STOP, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
      if (flag) {
        int dummy;
        MPI_Recv(&dummy, 1, MPI_INT, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        atomic_store(&sh->halt, 1);
      }
      if (sh->stop && atomic_load(sh->stop)) atomic_store(&sh->halt, 1);
      continue;
    }
#endif
    n = drain(sh, batch, BATCH, size > 1 ? 0.002 : 0.1, &alive);
    for (int i = 0; i < n; i++) {
      e->finished++;
      e->steps += batch[i].steps;
      if (!cb_failed && e->on_rec && e->on_rec(e->ctx, &batch[i])) {
        cb_failed = 1;
        atomic_store(&sh->halt, 1);
      }
    }
#ifdef QUADWIND_MPI
    // 2. the other ranks
    if (size > 1) {
      for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) break;
        int bytes = 0;
        MPI_Get_count(&st, MPI_BYTE, &bytes);
        MPI_Recv(rbuf, bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        int k = bytes / (int)sizeof *rbuf;
        for (int i = 0; i < k; i++) {
          e->finished++;
          e->steps += rbuf[i].steps;
          if (!cb_failed && e->on_rec && e->on_rec(e->ctx, &rbuf[i])) {
            cb_failed = 1;
            atomic_store(&sh->halt, 1);
          }
        }
        if (st.MPI_TAG == TAG_DONE) ranks_done++;
      }
      if (!stop_sent && stopping(sh)) {
        static const int one = 1;
        for (int r = 1; r < size; r++)
          MPI_Isend(&one, 1, MPI_INT, r, TAG_STOP, MPI_COMM_WORLD, &reqs[nreq++]);
        stop_sent = 1;
      }
    }
#endif
    double t = now_s();
    if (e->on_tick && t - last_tick >= 0.1) {
      e->on_tick(e->ctx);
      last_tick = t;
    }
    if (alive == 0) {
      pthread_mutex_lock(&sh->mu);
      int left = sh->count;
      pthread_mutex_unlock(&sh->mu);
      if (left) continue;
#ifdef QUADWIND_MPI
      if (size > 1 && ranks_done < size - 1) {
        nap();
        continue;
      }
#endif
      break;
    }
  }
#ifdef QUADWIND_MPI
  if (size > 1) {
    static const int zero = 0;
    if (rank == 0) {
      for (int r = 1; r < size; r++)
        MPI_Isend(&zero, 1, MPI_INT, r, TAG_FINAL, MPI_COMM_WORLD, &reqs[nreq++]);
      MPI_Waitall(nreq, reqs, MPI_STATUSES_IGNORE);
    } else {
      // consume what rank 0 still sends (a late stop) until it says final
      for (;;) {
        int dummy, flag = 0;
        MPI_Status st;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
          nap();
          continue;
        }
        MPI_Recv(&dummy, 1, MPI_INT, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == TAG_FINAL) break;
      }
    }
    free(reqs);
    free(rbuf);
  }
#endif
  for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
  free(th);
  if (sh->failed && rc == 0) {
    snprintf(err, err_sz, "%s", sh->err);
    rc = -1;
  }
  if (cb_failed && rc == 0) {
    snprintf(err, err_sz, "writing the results failed");
    rc = -1;
  }
  if (rc == 0 && sh->stop && atomic_load(sh->stop)) rc = 1;
  pthread_mutex_destroy(&sh->mu);
  pthread_cond_destroy(&sh->not_empty);
  pthread_cond_destroy(&sh->not_full);
  free(sh);
  free(list);
  free(batch);
  return rc;
}
