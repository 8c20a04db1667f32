// quadwind campaign: the ranks of a build without MPI: one process, rank 0 of
// 1. exec_mpi.c takes this file's place with -DQUADWIND_MPI=ON.
#include <stdlib.h>
#include <string.h>

#include "exec.h"

void qwc_mpi_begin(int* argc, char*** argv, qwc_mpi* mp) {
  (void)argc, (void)argv;
  memset(mp, 0, sizeof *mp);
  mp->size = mp->local_size = 1;
}

void qwc_mpi_end(const qwc_mpi* mp) { (void)mp; }

void qwc_mpi_bcast_int(const qwc_mpi* mp, int* v) { (void)mp, (void)v; }

void qwc_mpi_bcast_bytes(const qwc_mpi* mp, void* buf, size_t n) {
  (void)mp, (void)buf, (void)n;
}

void qwc_ranks_open(qwc_ranks* rk) {
  rk->rank = 0;
  rk->size = 1;
  rk->mpi = NULL;
}

// one rank: nothing to share, serve or wait for
void qwc_ranks_share(const qwc_ranks* rk, int64_t* first, int jobs, int64_t* total) {
  (void)rk, (void)first;
  *total = jobs;
}
int qwc_ranks_serve_begin(qwc_ranks* rk) { return (void)rk, 0; }
void qwc_ranks_serve(qwc_ranks* rk, qwc_pool* sh, qwc_exec* e, int* cb_failed) {
  (void)rk, (void)sh, (void)e, (void)cb_failed;
}
int qwc_ranks_busy(qwc_ranks* rk) { return (void)rk, 0; }
void qwc_ranks_work(qwc_ranks* rk, qwc_pool* sh, qwc_rec* batch, int jobs) {
  (void)rk, (void)sh, (void)batch, (void)jobs;
}
void qwc_ranks_close(qwc_ranks* rk) { (void)rk; }
