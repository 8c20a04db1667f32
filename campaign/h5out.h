// quadwind campaign: runs.h5, the columnar copy of runs.csv (docs/campaigns.md,
// "runs.h5"): h5out.c with HDF5, h5out_none.c in a build without it.
#ifndef QUADWIND_CAMPAIGN_H5OUT_H
#define QUADWIND_CAMPAIGN_H5OUT_H

#include "campaign_internal.h"

typedef struct qwc_h5 qwc_h5;

// 1 if this build writes HDF5
int qwc_h5_available(void);
// a new file at path (replacing one) with an empty dataset per column; NULL with err
qwc_h5* qwc_h5_create(const qwc_campaign* c, const char* path, char* err, size_t err_sz);
// the file as it was at a checkpoint (generation gen, bytes long, rows rows):
// its journal played back, cut to bytes, reopened to append; NULL with err
qwc_h5* qwc_h5_reopen(const qwc_campaign* c, const char* path, uint64_t gen, int64_t bytes,
                      int64_t rows, char* err, size_t err_sz);
// the next row (runs come in run order); 0, or -1 with err
int qwc_h5_add(qwc_h5* h, const qwc_rec* r, char* err, size_t err_sz);
// every row added in the file, flushed and on disk; *bytes: its length
int qwc_h5_sync(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz);
// the checkpoint gen recorded the file at bytes: journal from there on
int qwc_h5_protect(qwc_h5* h, uint64_t gen, int64_t bytes, char* err, size_t err_sz);
// every row written and the file closed (a whole HDF5 file); frees h; *bytes: its length
int qwc_h5_close(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz);
// free h after a failure (the checkpoint's file stays recoverable)
void qwc_h5_abort(qwc_h5* h);
// a closed file's journal: generation gen, protecting bytes
int qwc_h5_journal_reset(const char* path, uint64_t gen, int64_t bytes, char* err,
                         size_t err_sz);

#endif
