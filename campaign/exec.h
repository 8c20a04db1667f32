// quadwind campaign, the executor's parts shared by exec.c (the threads of one
// process) and the ranks: exec_mpi.c in an MPI build (-DQUADWIND_MPI=ON),
// exec_local.c (one rank) otherwise.
#ifndef QUADWIND_CAMPAIGN_EXEC_H
#define QUADWIND_CAMPAIGN_EXEC_H

#include <pthread.h>
#include <stdatomic.h>

#include "campaign_internal.h"

#define QWC_BLOCK 64   // consecutive positions of the pending runs a worker takes at once
                       // (their runs of one point fly as one batch)
#define QWC_QCAP 1024  // finished records queued between the workers and the main thread
#define QWC_BATCH 256  // records taken from the queue (and sent to rank 0) at once
#define QWC_GRANTS 4   // blocks of positions granted by rank 0 and queued on another rank
#define QWC_WINDOW_MIN 4096  // the reorder window holds at least this many records

// the runs of one execution, the queue of finished records and, on rank 0,
// the reorder window that hands them to the caller in run order.
// The pending runs are first, first + 1, ..., first + nlist - 1 (position j
// of the list is run first + j): every rank knows them from `first` alone.
typedef struct qwc_pool {
  const qwc_campaign* c;
  int64_t first;        // the first pending run
  int64_t nlist;        // pending runs
  int local;            // 1: take from `next` (no MPI, or rank 0); 0: from the grants
  atomic_llong next;    // the next position to fly (local == 1; rank 0 grants from it too)
  atomic_llong limit;   // rank 0: no position at or past it is handed out (the window)
  atomic_int waiting;   // workers waiting for room in the window
  atomic_int* stop;     // the caller's flag (signals)
  atomic_int halt;      // ours: an error, a signal, or rank 0 said stop
  pthread_mutex_t mu;
  pthread_cond_t not_empty, not_full, more;
  qwc_rec ring[QWC_QCAP];
  int head, count;
  int alive;            // workers still running
  // local == 0: blocks of positions granted by rank 0 ([start, start + count)),
  // taken in order
  int64_t gstart[QWC_GRANTS], gcount[QWC_GRANTS];
  int ghead, ngrants;
  int64_t queued;       // positions granted and not yet taken
  int exhausted;        // rank 0 has nothing more to give
  char err[512];
  int failed;
  // rank 0: the reorder window, wcap records: position p waits in slot
  // p % wcap until every position before it is delivered
  qwc_rec* win;
  uint8_t* wfull;
  int64_t wcap;
  int block;            // rank 0: positions a worker takes at once (QWC_BLOCK, or fewer where
                        // the window is small: a block always fits in it)
  int64_t wpos;         // the next position to deliver
} qwc_pool;

// the run at position j of the pending list
static inline int64_t qwc_pool_run(const qwc_pool* sh, int64_t j) { return sh->first + j; }
// wait until positions up to last fit in rank 0's reorder window (local
// workers, after taking them); 0, or 1 if the pool stops meanwhile
int qwc_pool_window_wait(qwc_pool* sh, int64_t last);

// 1 once the pool or the caller says stop
int qwc_pool_stopping(qwc_pool* sh);
// stop the workers (they finish the run in hand)
void qwc_pool_halt(qwc_pool* sh);
// halt if the caller's flag is up
void qwc_pool_check_stop(qwc_pool* sh);
// take up to max records; waits up to wait_s for the first. Returns the count,
// and *alive the workers still running.
int qwc_pool_drain(qwc_pool* sh, qwc_rec* out, int max, double wait_s, int* alive);
// rank 0: n finished records into the reorder window, and every record that
// is next in run order from it to the caller's on_rec, one at a time (a
// failing callback halts the pool and sets *cb_failed); the window's limit moves on
void qwc_deliver(qwc_exec* e, qwc_pool* sh, const qwc_rec* recs, int n, int* cb_failed);

// ---------------------------------------------------------------- the ranks
// Rank 0 flies runs itself and hands out blocks of the pending list on
// request; the other ranks fly the blocks and send their records back.

typedef struct qwc_ranks {
  int rank, size;  // 0 and 1 without MPI
  void* mpi;       // exec_mpi.c's bookkeeping (NULL without MPI)
} qwc_ranks;

// rank and size of this execution: MPI's if it is initialised and not
// finalised, else 0 and 1
void qwc_ranks_open(qwc_ranks* rk);
// rank 0's first pending run to every rank; *total: the worker threads of
// every rank (jobs: this rank's)
void qwc_ranks_share(const qwc_ranks* rk, int64_t* first, int jobs, int64_t* total);
// rank 0 of several: the bookkeeping for requests and messages; 0, or -1 out of memory
int qwc_ranks_serve_begin(qwc_ranks* rk);
// rank 0, each pass of its main loop: the other ranks' records and requests
// for work; the stop, sent once when the pool stops
void qwc_ranks_serve(qwc_ranks* rk, qwc_pool* sh, qwc_exec* e, int* cb_failed);
// rank 0: 1 (after a short nap) while another rank is still flying
int qwc_ranks_busy(qwc_ranks* rk);
// the other ranks: their whole main loop (ask for blocks before the threads
// run dry, send records, obey a stop) until their workers are done; batch
// holds QWC_BATCH records
void qwc_ranks_work(qwc_ranks* rk, qwc_pool* sh, qwc_rec* batch, int jobs);
// the end of an execution, collective: rank 0 says final, the others read
// what is left until then; frees the bookkeeping
void qwc_ranks_close(qwc_ranks* rk);

#endif
