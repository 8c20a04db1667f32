// quadwind io, the field readers' shared internals (not installed): the one block a
// field lives in, and the NetCDF reader on bytes in memory (the fuzz harness's entry).
#ifndef QUADWIND_IO_FIELD_INTERNAL_H
#define QUADWIND_IO_FIELD_INTERNAL_H

#include <stddef.h>

#include "quadwind/field.h"

#ifdef __cplusplus
extern "C" {
#endif

// most values (all components and frames together) a reader holds in memory: 2^31
// doubles, 16 GiB
#define QWIO_FIELD_MAX_VALUES ((size_t)1 << 31)

// the writable view of a field's block: what the reader fills
typedef struct qwio_field_parts {
  double* time;        // [n_frames]
  double* axis[3][3];  // [component][axis], n[c][a] each
  double* value[3];    // [component], n_frames * n[c][0] * n[c][1] * n[c][2] each
} qwio_field_parts;

// a field of n_frames frames, component c with n[c][0..2] points, and its arrays in one
// block (qwio_field_free frees it); the counts set, the arrays uninitialised, their
// writable pointers in *p. NULL if a count is below 1 or the total is above max_values
// (*too_big set) or memory is short (*too_big 0).
qw_field* qwio_field_alloc(int n[3][3], int n_frames, size_t max_values, qwio_field_parts* p,
                           int* too_big);

// 0 if path names a file that can be opened for reading, else -1 with "PATH: cannot open:
// REASON" or "PATH: is a directory"
int qwio_field_openable(const char* path, char* err, size_t err_sz);

// the NetCDF reader on the size bytes at data (a file's image; copied, data is left
// alone), name standing for the file in messages, at most max_values values
qw_field* qwio_field_read_netcdf_mem(const char* name, const void* data, size_t size,
                                     size_t max_values, char* err, size_t err_sz);

#ifdef __cplusplus
}
#endif

#endif
