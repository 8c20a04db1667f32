// quadwind campaign: the ranks of an MPI build (-DQUADWIND_MPI=ON; exec_local.c
// without MPI). Rank 0 flies runs itself and hands out blocks of the pending
// list on request, smaller as the end nears (at most an (2 x ranks)th of what
// is left), so ranks of unequal speed finish together, and never past its
// reorder window (a request waits for room). The other ranks ask for
// a block when their threads are about to run dry, send their records in
// batches, and stop when rank 0 says so. Messages are raw bytes of fixed
// structs: every rank runs the same build.
#include <mpi.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "exec.h"

enum { TAG_RESULTS = 11, TAG_DONE = 12, TAG_STOP = 13, TAG_FINAL = 14, TAG_REQUEST = 15,
       TAG_GRANT = 16 };

// a millisecond's sleep while only waiting for messages (MPI's blocking calls
// poll at full speed and would take a core from the workers)
static void nap(void) {
  struct timespec ts = {0, 1000000L};
  nanosleep(&ts, NULL);
}

// ---------------------------------------------------------------- MPI for the command

void qwc_mpi_begin(int* argc, char*** argv, qwc_mpi* mp) {
  memset(mp, 0, sizeof *mp);
  mp->size = mp->local_size = 1;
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
}

void qwc_mpi_end(const qwc_mpi* mp) {
  if (mp->active) MPI_Finalize();
}

void qwc_mpi_bcast_int(const qwc_mpi* mp, int* v) {
  if (mp->active && mp->size > 1) MPI_Bcast(v, 1, MPI_INT, 0, MPI_COMM_WORLD);
}

void qwc_mpi_bcast_bytes(const qwc_mpi* mp, void* buf, size_t n) {
  if (!mp->active || mp->size < 2) return;
  char* p = buf;
  while (n > 0) {
    int k = n > (1u << 30) ? (1 << 30) : (int)n;
    MPI_Bcast(p, k, MPI_BYTE, 0, MPI_COMM_WORLD);
    p += k;
    n -= (size_t)k;
  }
}

// ---------------------------------------------------------------- one execution

// rank 0's bookkeeping
typedef struct serve {
  int ranks_done, stop_sent;
  MPI_Request* reqs;  // stop and final messages
  MPI_Request* greq;  // the grant in flight to each rank
  int64_t (*gbuf)[2];
  int64_t* defer;     // a request waiting for room in the window: what it asked (0: none)
  int nreq;
  qwc_rec* rbuf;      // records received
} serve;

void qwc_ranks_open(qwc_ranks* rk) {
  rk->rank = 0;
  rk->size = 1;
  rk->mpi = NULL;
  int on = 0, fin = 0;
  MPI_Initialized(&on);
  if (on) MPI_Finalized(&fin);
  if (!on || fin) return;
  MPI_Comm_rank(MPI_COMM_WORLD, &rk->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &rk->size);
}

void qwc_ranks_share(const qwc_ranks* rk, int64_t* first, int jobs, int64_t* total) {
  *total = jobs;
  if (rk->size < 2) return;
  long long f = *first, j = jobs, t = 0;
  MPI_Bcast(&f, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  MPI_Allreduce(&j, &t, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  *first = f;
  *total = t;
}

int qwc_ranks_serve_begin(qwc_ranks* rk) {
  serve* s = calloc(1, sizeof *s);
  if (!s) return -1;
  rk->mpi = s;
  s->reqs = calloc(2 * (size_t)rk->size, sizeof(MPI_Request));
  s->greq = malloc((size_t)rk->size * sizeof(MPI_Request));
  s->gbuf = calloc((size_t)rk->size, sizeof *s->gbuf);
  s->defer = calloc((size_t)rk->size, sizeof *s->defer);
  s->rbuf = malloc(QWC_BATCH * sizeof *s->rbuf);
  for (int r = 0; s->greq && r < rk->size; r++) s->greq[r] = MPI_REQUEST_NULL;
  return s->reqs && s->greq && s->gbuf && s->defer && s->rbuf ? 0 : -1;
}

// answer src's request for want runs: a block of the list, at most an (2 x
// ranks)th of what is left and what fits in the reorder window, at least one
// run; none (count 0) when nothing is left or the pool stops. 0, or 1 if the
// window is full (the request waits)
static int grant(qwc_ranks* rk, serve* s, qwc_pool* sh, int src, int64_t want) {
  int64_t start = 0, count = 0, nl = sh->nlist;
  if (!qwc_pool_stopping(sh)) {
    long long at = atomic_load(&sh->next);
    for (;;) {
      if (at >= nl) break;
      int64_t room = atomic_load(&sh->limit) - at;
      if (room <= 0) return 1;
      int64_t k = (nl - at) / (2 * rk->size);
      if (k > want) k = want;
      if (k > room) k = room;
      if (k < 1) k = 1;
      if (at + k > nl) k = nl - at;
      // the local workers take from next too
      if (atomic_compare_exchange_weak(&sh->next, &at, at + k)) {
        start = at;
        count = k;
        break;
      }
    }
  }
  if (s->greq[src] != MPI_REQUEST_NULL) MPI_Wait(&s->greq[src], MPI_STATUS_IGNORE);
  s->gbuf[src][0] = start;
  s->gbuf[src][1] = count;
  MPI_Isend(s->gbuf[src], (int)sizeof s->gbuf[src], MPI_BYTE, src, TAG_GRANT, MPI_COMM_WORLD,
            &s->greq[src]);
  return 0;
}

void qwc_ranks_serve(qwc_ranks* rk, qwc_pool* sh, qwc_exec* e, int* cb_failed) {
  serve* s = rk->mpi;
  if (!s || !s->rbuf || !s->greq || !s->gbuf || !s->reqs) return;
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) break;
    if (st.MPI_TAG == TAG_REQUEST) {
      int64_t want[2];
      MPI_Recv(want, (int)sizeof want, MPI_BYTE, st.MPI_SOURCE, TAG_REQUEST, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (want[0] < 1) want[0] = 1;
      if (grant(rk, s, sh, st.MPI_SOURCE, want[0])) s->defer[st.MPI_SOURCE] = want[0];
      continue;
    }
    int bytes = 0;
    MPI_Get_count(&st, MPI_BYTE, &bytes);
    MPI_Recv(s->rbuf, bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    qwc_deliver(e, sh, s->rbuf, bytes / (int)sizeof *s->rbuf, cb_failed);
    if (st.MPI_TAG == TAG_DONE) s->ranks_done++;
  }
  // the requests that waited for room in the window
  for (int r = 1; r < rk->size; r++)
    if (s->defer[r] && !grant(rk, s, sh, r, s->defer[r])) s->defer[r] = 0;
  if (!s->stop_sent && qwc_pool_stopping(sh)) {
    static const int64_t one[2] = {1, 0};
    for (int r = 1; r < rk->size; r++)
      MPI_Isend(one, (int)sizeof one, MPI_BYTE, r, TAG_STOP, MPI_COMM_WORLD, &s->reqs[s->nreq++]);
    s->stop_sent = 1;
  }
}

int qwc_ranks_busy(qwc_ranks* rk) {
  serve* s = rk->mpi;
  if (rk->size < 2 || rk->rank != 0 || !s || s->ranks_done >= rk->size - 1) return 0;
  nap();
  return 1;
}

// a worker rank: grants and stop from rank 0
static void take_grants(qwc_pool* sh, int* asked) {
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag || (st.MPI_TAG != TAG_GRANT && st.MPI_TAG != TAG_STOP)) break;
    int64_t msg[2] = {0, 0};
    MPI_Recv(msg, (int)sizeof msg, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == TAG_STOP) {
      qwc_pool_halt(sh);
      continue;
    }
    *asked = 0;
    pthread_mutex_lock(&sh->mu);
    if (msg[1] > 0) {
      // ask_for_work leaves room for it
      int t = (sh->ghead + sh->ngrants) % QWC_GRANTS;
      sh->gstart[t] = msg[0];
      sh->gcount[t] = msg[1];
      sh->ngrants++;
      sh->queued += msg[1];
    } else {
      sh->exhausted = 1;
    }
    pthread_cond_broadcast(&sh->more);
    pthread_mutex_unlock(&sh->mu);
  }
}

// a worker rank: ask rank 0 for more before the threads run dry
static void ask_for_work(qwc_pool* sh, int jobs, int* asked) {
  pthread_mutex_lock(&sh->mu);
  int64_t queued = sh->queued;
  int dry = sh->exhausted, full = sh->ngrants >= QWC_GRANTS;
  pthread_mutex_unlock(&sh->mu);
  if (dry || full || *asked || queued > jobs || qwc_pool_stopping(sh)) return;
  int64_t want[2] = {4 * (int64_t)(jobs > 0 ? jobs : 1), 0};
  MPI_Send(want, (int)sizeof want, MPI_BYTE, 0, TAG_REQUEST, MPI_COMM_WORLD);
  *asked = 1;
}

void qwc_ranks_work(qwc_ranks* rk, qwc_pool* sh, qwc_rec* batch, int jobs) {
  (void)rk;
  int nb = 0;     // records waiting to be sent
  int asked = 0;  // a request for work is out
  int alive = 1;
  double last_send = qwio_now_s();
  for (;;) {
    qwc_pool_check_stop(sh);
    ask_for_work(sh, jobs, &asked);
    nb += qwc_pool_drain(sh, batch + nb, QWC_BATCH - nb, 0.002, &alive);
    double t = qwio_now_s();
    if (nb == QWC_BATCH || (nb > 0 && t - last_send > 0.05) || alive == 0) {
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
    take_grants(sh, &asked);
  }
}

void qwc_ranks_close(qwc_ranks* rk) {
  if (rk->size < 2) return;
  static const int64_t zero[2] = {0, 0};
  serve* s = rk->mpi;
  if (rk->rank == 0 && s && s->reqs && s->greq) {
    for (int r = 1; r < rk->size; r++)
      MPI_Isend(zero, (int)sizeof zero, MPI_BYTE, r, TAG_FINAL, MPI_COMM_WORLD,
                &s->reqs[s->nreq++]);
    MPI_Waitall(s->nreq, s->reqs, MPI_STATUSES_IGNORE);
    MPI_Waitall(rk->size, s->greq, MPI_STATUSES_IGNORE);
  } else if (rk->rank > 0) {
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
  if (s) {
    free(s->reqs);
    free(s->greq);
    free(s->gbuf);
    free(s->defer);
    free(s->rbuf);
    free(s);
  }
  rk->mpi = NULL;
}
