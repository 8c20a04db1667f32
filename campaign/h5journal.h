// quadwind campaign: the journaling file driver under runs.h5 (h5journal.c),
// for h5out.c.
#ifndef QUADWIND_CAMPAIGN_H5JOURNAL_H
#define QUADWIND_CAMPAIGN_H5JOURNAL_H

#include <hdf5.h>
#include <stdint.h>

#include "campaign_internal.h"

// a file access property list for h5path through the driver: bytes below
// protect are saved in h5path.journal (generation gen) before being overwritten
hid_t qwc_h5j_fapl(const char* h5path, uint64_t gen, int64_t protect);
// after H5Fflush: the file as long as HDF5 allocated, on disk; *bytes its length
int qwc_h5j_sync(hid_t file, int64_t* bytes);
// a checkpoint gen recorded the file at bytes: an empty journal protecting them
int qwc_h5j_protect(hid_t file, uint64_t gen, int64_t bytes);
// the same for a closed file
int qwc_h5j_reset(const char* h5path, uint64_t gen, int64_t bytes);
// the file back to checkpoint gen: the journal played backwards, cut to bytes
int qwc_h5j_undo(const char* h5path, uint64_t gen, int64_t bytes, char* err, size_t err_sz);
// after a failure: the file's writes from now on are dropped, so that HDF5
// can close it cleanly and the disk keeps what the journal can return to
void qwc_h5j_discard(hid_t file);
// the system error of the driver's last failure
int qwc_h5j_errno(void);

#endif
