// quadwind io: gridded wind fields read from files into the core's qw_field
// (include/quadwind/field.h). The formats, the axis and unit conventions and every
// message: docs/wind-fields.md.
//
//   char err[1024];
//   qw_field* f = qwio_field_read("les.nc", err, sizeof err);
//   if (!f) { puts(err); ... }   // "les.nc: w: ..."
//   ...                          // f must outlive every model that points to it
//   qwio_field_free(f);
//
// NetCDF files (classic, 64-bit offset, CDF-5 and netCDF-4/HDF5; CF conventions): the
// velocity components u, v, w on their own grids (centred or staggered), steady or in
// frames. CSV series: a measured time series t,u,v,w at one point, a field of one point.
// A field is read whole into memory (doubles), in one block the reader owns.
//
// The readers go through libnetcdf, which is not thread-safe: read fields from one
// thread at a time (the field read may then be shared by any number of threads).
// Link: -lquadwind_io -lquadwind -lnetcdf -lconfig -ljansson -lm.
#ifndef QUADWIND_FIELD_IO_H
#define QUADWIND_FIELD_IO_H

#include <stddef.h>

#include "quadwind/field.h"

#ifdef __cplusplus
extern "C" {
#endif

// the field in the file at path, by its content (the NetCDF or HDF5 signature: NetCDF),
// else by its name (.csv: a series); NULL on failure with one message in err naming the
// file, the variable (or line) and the problem:
// "PATH: neither a NetCDF file nor a CSV series (t,u,v,w)", "PATH: cannot open: REASON",
// "PATH: is a directory", or a reader's message below
qw_field* qwio_field_read(const char* path, char* err, size_t err_sz);

// the field in the NetCDF file at path: u, v, w found by standard_name, else by name;
// each on its own grid (time, z, y, x) or (z, y, x); units converted to m, s and m/s;
// axes made increasing with z up. NULL on failure with "PATH: VARIABLE: problem" (or
// "PATH: not a NetCDF file (REASON)")
qw_field* qwio_field_read_netcdf(const char* path, char* err, size_t err_sz);

// the field of a CSV series at path: a header t,u,v,w (or t_s,u_mps,v_mps,w_mps), then
// one row per frame, t (s) strictly increasing, u, v, w (m/s) along the field's axes
// (east, north, up); every grid one point at 0. NULL on failure with "PATH:LINE: problem"
qw_field* qwio_field_read_series(const char* path, char* err, size_t err_sz);

// everything the reader allocated, f included (NULL: nothing)
void qwio_field_free(qw_field* f);

#ifdef __cplusplus
}
#endif

#endif
