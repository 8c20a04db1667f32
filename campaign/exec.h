// quadwind campaign, the executor's parts shared by exec.c (the threads of one
// process) and the ranks: exec_mpi.c in an MPI build (-DQUADWIND_MPI=ON),
// exec_local.c (one rank) otherwise.
#ifndef QUADWIND_CAMPAIGN_EXEC_H
#define QUADWIND_CAMPAIGN_EXEC_H

#include <pthread.h>
#include <stdatomic.h>

#include "internal.h"

#define QWC_QCAP 1024  // finished records queued between the workers and the main thread
#define QWC_BATCH 256  // records taken from the queue (and sent to rank 0) at once
#define QWC_BLOCK 64   // consecutive pending runs a worker takes at once (flown as one batch)

// the runs of one execution and the queue of finished records
typedef struct qwc_pool {
  const qwc_campaign* c;
  const int64_t* list;  // every pending run (the same on every rank)
  int64_t nlist;
  int local;            // 1: take from `next` (no MPI, or rank 0); 0: from the grants
  atomic_llong next;    // the next position of list to fly (local == 1)
  atomic_int* stop;     // the caller's flag (signals)
  atomic_int halt;      // ours: an error, a signal, or rank 0 said stop
  pthread_mutex_t mu;
  pthread_cond_t not_empty, not_full, more;
  qwc_rec ring[QWC_QCAP];
  int head, count;
  int alive;            // workers still running
  // local == 0: positions of list granted by rank 0, taken in order
  int64_t* mine;
  int64_t avail, taken;
  int exhausted;        // rank 0 has nothing more to give
  char err[512];
  int failed;
} qwc_pool;

// 1 once the pool or the caller says stop
int qwc_pool_stopping(qwc_pool* sh);
// stop the workers (they finish the run in hand)
void qwc_pool_halt(qwc_pool* sh);
// halt if the caller's flag is up
void qwc_pool_check_stop(qwc_pool* sh);
// take up to max records; waits up to wait_s for the first. Returns the count,
// and *alive the workers still running.
int qwc_pool_drain(qwc_pool* sh, qwc_rec* out, int max, double wait_s, int* alive);
// rank 0: hand n finished records to the caller's on_rec, one at a time (a
// failing callback halts the pool and sets *cb_failed)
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
// rank 0's done bitmap (nbytes) to every rank
void qwc_ranks_share(const qwc_ranks* rk, uint8_t* done, size_t nbytes);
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
