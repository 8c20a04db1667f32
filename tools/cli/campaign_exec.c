// Campaigns: running the flights. Worker threads take runs one at a time and
// push each finished record into a bounded queue; the main thread drains it.
// Without MPI (or on rank 0) the workers share an atomic counter over the list
// of pending runs. In an MPI build rank 0 also hands out blocks of that list
// on request (smaller blocks as the end nears, so ranks of unequal speed
// finish together); the other ranks' main threads ask for work when their
// threads are about to run dry and send their records to rank 0, and only
// rank 0's main thread calls back the caller.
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
  const int64_t* list;  // every pending run (the same on every rank)
  int64_t nlist;
  int local;            // 1: take from `next` (no MPI, or rank 0); 0: from the grants
  atomic_llong next;    // the next position of list to fly (local == 1)
  atomic_int* stop;     // the caller's flag (signals)
  atomic_int halt;      // ours: an error, a signal, or rank 0 said stop
  pthread_mutex_t mu;
  pthread_cond_t not_empty, not_full, more;
  qwc_rec ring[QCAP];
  int head, count;
  int alive;            // workers still running
  // local == 0: positions of list granted by rank 0, taken in order
  int64_t* mine;
  int64_t avail, taken;
  int exhausted;        // rank 0 has nothing more to give
  char err[512];
  int failed;
} shared;

static int stopping(shared* sh) {
  return atomic_load_explicit(&sh->halt, memory_order_relaxed) ||
         (sh->stop && atomic_load_explicit(sh->stop, memory_order_relaxed));
}

static void halt_all(shared* sh) {
  atomic_store(&sh->halt, 1);
  pthread_mutex_lock(&sh->mu);
  pthread_cond_broadcast(&sh->more);
  pthread_mutex_unlock(&sh->mu);
}

// the next position of list to fly, or -1 when there is none (or we stop)
static int64_t take(shared* sh) {
  if (stopping(sh)) return -1;
  if (sh->local) {
    int64_t j = atomic_fetch_add(&sh->next, 1);
    return j < sh->nlist ? j : -1;
  }
  pthread_mutex_lock(&sh->mu);
  while (sh->taken >= sh->avail && !sh->exhausted && !stopping(sh))
    pthread_cond_wait(&sh->more, &sh->mu);
  int64_t j = sh->taken < sh->avail && !stopping(sh) ? sh->mine[sh->taken++] : -1;
  pthread_mutex_unlock(&sh->mu);
  return j;
}

static void* worker(void* arg) {
  shared* sh = arg;
  qw_model m;
  int64_t cur = -1;
  for (;;) {
    int64_t j = take(sh);
    if (j < 0) break;
    int64_t run = sh->list[j];
    int64_t point = run / sh->c->seeds;
    if (point != cur) {
      char err[512];
      if (qwc_campaign_model(sh->c, point, &m, err, sizeof err)) {
        pthread_mutex_lock(&sh->mu);
        if (!sh->failed) snprintf(sh->err, sizeof sh->err, "%s", err);
        sh->failed = 1;
        pthread_mutex_unlock(&sh->mu);
        halt_all(sh);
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

enum { TAG_RESULTS = 11, TAG_DONE = 12, TAG_STOP = 13, TAG_FINAL = 14, TAG_REQUEST = 15,
       TAG_GRANT = 16 };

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
  // the pending runs, in run order, identical on every rank
  int64_t npend = 0;
  for (int64_t i = 0; i < runs; i++)
    if (!(done[i >> 3] & (1u << (i & 7)))) npend++;
  int64_t* list = malloc((size_t)(npend > 0 ? npend : 1) * sizeof *list);
  shared* sh = calloc(1, sizeof *sh);
  qwc_rec* batch = malloc(BATCH * sizeof *batch);
  int64_t* mine = rank > 0 ? malloc((size_t)(npend > 0 ? npend : 1) * sizeof *mine) : NULL;
  if (!list || !sh || !batch || (rank > 0 && !mine)) {
    free(done), free(list), free(sh), free(batch), free(mine);
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  int64_t nl = 0;
  for (int64_t i = 0; i < runs; i++)
    if (!(done[i >> 3] & (1u << (i & 7)))) list[nl++] = i;
  free(done);

  sh->c = c;
  sh->list = list;
  sh->nlist = nl;
  sh->local = rank == 0;
  sh->mine = mine;
  atomic_init(&sh->next, 0);
  atomic_init(&sh->halt, 0);
  sh->stop = e->stop;
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_mutex_init(&sh->mu, NULL);
  pthread_cond_init(&sh->not_empty, &ca);
  pthread_cond_init(&sh->not_full, &ca);
  pthread_cond_init(&sh->more, &ca);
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
    halt_all(sh);
  }

  double last_tick = now_s();
  int alive = started;
  int cb_failed = 0;
#ifdef QUADWIND_MPI
  int ranks_done = 0, stop_sent = 0;
  MPI_Request* reqs = NULL;  // stop and final messages (rank 0)
  MPI_Request* greq = NULL;  // the grant in flight to each rank (rank 0)
  int64_t(*gbuf)[2] = NULL;
  int nreq = 0;
  if (size > 1 && rank == 0) {
    reqs = calloc((size_t)(2 * size), sizeof *reqs);
    greq = malloc((size_t)size * sizeof *greq);
    gbuf = calloc((size_t)size, sizeof *gbuf);
    for (int r = 0; greq && r < size; r++) greq[r] = MPI_REQUEST_NULL;
  }
  qwc_rec* rbuf = size > 1 && rank == 0 ? malloc(BATCH * sizeof *rbuf) : NULL;
  int nb = 0;           // records waiting to be sent (rank > 0)
  int asked = 0;        // a request for work is out (rank > 0)
  double last_send = last_tick;
  if (size > 1 && rank == 0 && (!reqs || !greq || !gbuf || !rbuf)) {
    snprintf(err, err_sz, "out of memory");
    rc = -1;
    halt_all(sh);
  }
#endif
  for (;;) {
    if (sh->stop && atomic_load(sh->stop) && !atomic_load(&sh->halt)) halt_all(sh);
    int n;
#ifdef QUADWIND_MPI
    if (rank > 0) {
      // ask rank 0 for more before the threads run dry
      pthread_mutex_lock(&sh->mu);
      int64_t queued = sh->avail - sh->taken;
      int dry = sh->exhausted;
      pthread_mutex_unlock(&sh->mu);
      if (!dry && !asked && queued <= jobs && !stopping(sh)) {
        int64_t want[2] = {4 * (int64_t)(jobs > 0 ? jobs : 1), 0};
        MPI_Send(want, (int)sizeof want, MPI_BYTE, 0, TAG_REQUEST, MPI_COMM_WORLD);
        asked = 1;
      }
      n = drain(sh, batch + nb, BATCH - nb, 0.002, &alive);
      nb += n;
      double t = now_s();
      if (nb == BATCH || (nb > 0 && t - last_send > 0.05) || alive == 0) {
        pthread_mutex_lock(&sh->mu);
        int last = alive == 0 && sh->count == 0;
        pthread_mutex_unlock(&sh->mu);
        if (nb > 0 || last) {
          MPI_Send(batch, nb * (int)sizeof *batch, MPI_BYTE, 0, last ? TAG_DONE : TAG_RESULTS,
                   MPI_COMM_WORLD);
          nb = 0;
          last_send = t;
        }
        if (last) break;
      }
      // grants and stop from rank 0
      for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag || (st.MPI_TAG != TAG_GRANT && st.MPI_TAG != TAG_STOP)) break;
        int64_t msg[2] = {0, 0};
        MPI_Recv(msg, (int)sizeof msg, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == TAG_STOP) {
          halt_all(sh);
          continue;
        }
        asked = 0;
        pthread_mutex_lock(&sh->mu);
        for (int64_t k = 0; k < msg[1]; k++) sh->mine[sh->avail++] = msg[0] + k;
        if (msg[1] == 0) sh->exhausted = 1;
        pthread_cond_broadcast(&sh->more);
        pthread_mutex_unlock(&sh->mu);
      }
      continue;
    }
#endif
    n = drain(sh, batch, BATCH, size > 1 ? 0.002 : 0.1, &alive);
    for (int i = 0; i < n; i++) {
      e->finished++;
      e->steps += batch[i].steps;
      if (!cb_failed && e->on_rec && e->on_rec(e->ctx, &batch[i])) {
        cb_failed = 1;
        halt_all(sh);
      }
    }
#ifdef QUADWIND_MPI
    // the other ranks: records, requests for work
    if (size > 1 && rbuf) {
      for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) break;
        int src = st.MPI_SOURCE;
        if (st.MPI_TAG == TAG_REQUEST) {
          int64_t want[2];
          MPI_Recv(want, (int)sizeof want, MPI_BYTE, src, TAG_REQUEST, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE);
          // a block of the list: what was asked, at most an (2 x ranks)th of
          // what is left, at least one run
          int64_t start = 0, count = 0;
          if (!stopping(sh)) {
            int64_t left = nl - atomic_load(&sh->next);
            int64_t k = left / (2 * size);
            if (k > want[0]) k = want[0];
            if (k < 1) k = 1;
            start = atomic_fetch_add(&sh->next, k);
            count = start < nl ? (start + k <= nl ? k : nl - start) : 0;
          }
          if (greq[src] != MPI_REQUEST_NULL) MPI_Wait(&greq[src], MPI_STATUS_IGNORE);
          gbuf[src][0] = start;
          gbuf[src][1] = count;
          MPI_Isend(gbuf[src], (int)sizeof gbuf[src], MPI_BYTE, src, TAG_GRANT, MPI_COMM_WORLD,
                    &greq[src]);
          continue;
        }
        int bytes = 0;
        MPI_Get_count(&st, MPI_BYTE, &bytes);
        MPI_Recv(rbuf, bytes, MPI_BYTE, src, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        int k = bytes / (int)sizeof *rbuf;
        for (int i = 0; i < k; i++) {
          e->finished++;
          e->steps += rbuf[i].steps;
          if (!cb_failed && e->on_rec && e->on_rec(e->ctx, &rbuf[i])) {
            cb_failed = 1;
            halt_all(sh);
          }
        }
        if (st.MPI_TAG == TAG_DONE) ranks_done++;
      }
      if (!stop_sent && stopping(sh)) {
        static const int64_t one[2] = {1, 0};
        for (int r = 1; r < size; r++)
          MPI_Isend(one, (int)sizeof one, MPI_BYTE, r, TAG_STOP, MPI_COMM_WORLD, &reqs[nreq++]);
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
    static const int64_t zero[2] = {0, 0};
    if (rank == 0) {
      for (int r = 1; r < size; r++)
        MPI_Isend(zero, (int)sizeof zero, MPI_BYTE, r, TAG_FINAL, MPI_COMM_WORLD, &reqs[nreq++]);
      MPI_Waitall(nreq, reqs, MPI_STATUSES_IGNORE);
      MPI_Waitall(size, greq, MPI_STATUSES_IGNORE);
    } else {
      // consume what rank 0 still sends (a late stop or grant) until it says final
      for (;;) {
        int64_t msg[2];
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
          nap();
          continue;
        }
        MPI_Recv(msg, (int)sizeof msg, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == TAG_FINAL) break;
      }
    }
    free(reqs);
    free(greq);
    free(gbuf);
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
  pthread_cond_destroy(&sh->more);
  free(sh);
  free(list);
  free(mine);
  free(batch);
  return rc;
}
