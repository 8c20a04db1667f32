// quadwind campaign: runs.h5 in a build without HDF5 (h5out.c with it):
// --format hdf5 and both are refused before anything starts (tools/quadwind).
#include "h5out.h"

int qwc_h5_available(void) { return 0; }

static void none(char* err, size_t err_sz) {
  qwio_set_err(err, err_sz, "this quadwind was built without HDF5 (Debian: apt-get install "
               "libhdf5-dev, then configure and build again)");
}

qwc_h5* qwc_h5_create(const qwc_campaign* c, const char* path, char* err, size_t err_sz) {
  (void)c, (void)path;
  none(err, err_sz);
  return NULL;
}

qwc_h5* qwc_h5_reopen(const qwc_campaign* c, const char* path, uint64_t gen, int64_t bytes,
                      int64_t rows, char* err, size_t err_sz) {
  (void)c, (void)path, (void)gen, (void)bytes, (void)rows;
  none(err, err_sz);
  return NULL;
}

int qwc_h5_add(qwc_h5* h, const qwc_rec* r, char* err, size_t err_sz) {
  (void)h, (void)r;
  none(err, err_sz);
  return -1;
}

int qwc_h5_sync(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz) {
  (void)h, (void)bytes;
  none(err, err_sz);
  return -1;
}

int qwc_h5_protect(qwc_h5* h, uint64_t gen, int64_t bytes, char* err, size_t err_sz) {
  (void)h, (void)gen, (void)bytes;
  none(err, err_sz);
  return -1;
}

int qwc_h5_close(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz) {
  (void)h, (void)bytes;
  none(err, err_sz);
  return -1;
}

void qwc_h5_abort(qwc_h5* h) { (void)h; }

int qwc_h5_journal_reset(const char* path, uint64_t gen, int64_t bytes, char* err,
                         size_t err_sz) {
  (void)path, (void)gen, (void)bytes;
  none(err, err_sz);
  return -1;
}
