// libFuzzer harness: bytes as the image of a NetCDF file through the wind-field reader
// (qwio_field_read_netcdf_mem, io/field_netcdf.c): the classic formats' header check, the
// variables and dimensions found, units, packing, no-data values, reversed axes. A file
// it reads must be a field the core accepts and interpolates to finite values; one it
// refuses must say why, naming the file. Classic formats only (CDF-1, CDF-2, CDF-5):
// netCDF-4's files are parsed by the HDF5 library, not by quadwind.
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "field_internal.h"
#include "quadwind/field_io.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4 || memcmp(data, "CDF", 3) != 0) return 0;
  char err[1024] = "";
  qw_field* f = qwio_field_read_netcdf_mem("fuzz.nc", data, size, (size_t)1 << 20, err, sizeof err);
  if (!f) {
    if (strncmp(err, "fuzz.nc: ", 9) != 0 || !err[9]) abort();
    return 0;
  }
  char msg[512];
  if (qw_field_check(f, msg, sizeof msg)) abort();
  // each component at its grid's corners, its middle and beyond, at the frames' ends and
  // between: finite
  for (int c = 0; c < 3; c++) {
    const qw_field_grid* g = &f->grid[c];
    const double t[3] = {f->time[0] - 1.0, 0.5 * (f->time[0] + f->time[f->n_frames - 1]),
                         f->time[f->n_frames - 1] + 1.0};
    for (int q = 0; q < 27; q++) {
      double x[3];
      for (int a = 0, r = q; a < 3; a++, r /= 3) {
        const double lo = g->axis[a][0], hi = g->axis[a][g->n[a] - 1];
        x[a] = r % 3 == 0 ? lo - 1.0 : r % 3 == 1 ? 0.5 * (lo + hi) : hi + 1.0;
      }
      if (!isfinite(qw_field_value(f, c, x, t[q % 3], NULL))) abort();
    }
  }
  qwio_field_free(f);
  return 0;
}
