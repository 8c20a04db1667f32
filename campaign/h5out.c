// quadwind campaign: runs.h5, the columns of runs.csv as HDF5 datasets (one
// per column, 1-D, chunked, shuffled and deflated, the unit and CSV column name
// as attributes), appended chunk by chunk as the runs stream in run order. The
// file is written through the journaling driver of h5journal.c, so that a
// checkpoint can always be returned to.
#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "h5journal.h"
#include "h5out.h"

#define CHUNK 16384  // rows per chunk: 128 kB of each column of doubles
#define DEFLATE 1    // zlib level: the statistics' low bits do not compress at any level

enum { K_RUN, K_POINT, K_SEED_INDEX, K_SEED, K_AXIS, K_DIVERGED, K_DIVERGENCE, K_TDIV, K_STAT };

typedef struct col {
  char name[128];    // the dataset
  char column[192];  // the column of runs.csv
  const char* unit;
  int kind, arg;
  hid_t type;        // in memory and in the file
  size_t size;
  hid_t ds;
  unsigned char* buf;  // the rows of the current chunk
} col;

struct qwc_h5 {
  const qwc_campaign* c;
  char path[1200];
  hid_t file;
  int ncols;
  col cols[4 + QWC_SWEEP_MAX_AXES + 3 + QWC_NSTAT];
  double* axis_num[QWC_SWEEP_MAX_AXES];  // the values of a numeric sweep, else NULL
  int64_t rows;    // rows added
  int64_t cstart;  // the first row of the chunk in buf
};

int qwc_h5_available(void) { return 1; }

static void quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

static void say(char* err, size_t err_sz, const char* what, const char* path) {
  int e = qwc_h5j_errno();
  if (e)
    qwio_set_err(err, err_sz, "cannot %s '%s': %s", what, path, strerror(e));
  else
    qwio_set_err(err, err_sz, "cannot %s '%s' (HDF5 error)", what, path);
}

static hid_t str_type(size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, n > 0 ? n : 1);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  return t;
}

static const char* stat_unit(int s) {
  return s >= QWC_ST_ATT_MEAN_R ? "deg" : "m";
}

// the columns of c, in the order of runs.csv
static int columns(qwc_h5* h) {
  const qwc_campaign* c = h->c;
  col* k = h->cols;
  int n = 0;
  static const char* const fixed[4] = {"run", "point", "seed_index", "seed"};
  for (int i = 0; i < 4; i++, n++) {
    snprintf(k[n].name, sizeof k[n].name, "%s", fixed[i]);
    snprintf(k[n].column, sizeof k[n].column, "%s", fixed[i]);
    k[n].unit = "";
    k[n].kind = K_RUN + i;
    k[n].type = H5Tcopy(i == 3 ? H5T_NATIVE_UINT64 : H5T_NATIVE_INT64);
  }
  for (int a = 0; a < c->naxes; a++, n++) {
    const qwc_axis* ax = &c->ax[a];
    snprintf(k[n].name, sizeof k[n].name, "%s", ax->key);
    qwc_axis_column(ax, k[n].column, sizeof k[n].column);
    k[n].unit = ax->p && ax->p->unit ? ax->p->unit : "";
    k[n].kind = K_AXIS;
    k[n].arg = a;
    // numbers as doubles; names, booleans and arrays as their text
    int numeric = 1;
    size_t longest = 1;
    for (int v = 0; v < ax->n; v++) {
      char* end = NULL;
      (void)strtod(ax->vals[v].text, &end);
      if (ax->vals[v].is_string || end == ax->vals[v].text || *end) numeric = 0;
      size_t l = strlen(ax->vals[v].text);
      if (l > longest) longest = l;
    }
    if (numeric) {
      h->axis_num[a] = malloc((size_t)ax->n * sizeof(double));
      if (!h->axis_num[a]) return -1;
      for (int v = 0; v < ax->n; v++) h->axis_num[a][v] = strtod(ax->vals[v].text, NULL);
      k[n].type = H5Tcopy(H5T_NATIVE_DOUBLE);
    } else {
      k[n].type = str_type(longest);
    }
  }
  static const char* const div[3] = {"diverged", "divergence", "divergence_time_s"};
  for (int i = 0; i < 3; i++, n++) {
    snprintf(k[n].name, sizeof k[n].name, "%s", div[i]);
    snprintf(k[n].column, sizeof k[n].column, "%s", div[i]);
    k[n].unit = i == 2 ? "s" : "";
    k[n].kind = K_DIVERGED + i;
    k[n].type = i == 0 ? H5Tcopy(H5T_NATIVE_UINT8) : i == 1 ? str_type(9) : H5Tcopy(H5T_NATIVE_DOUBLE);
  }
  for (int s = 0; s < c->nsel; s++, n++) {
    snprintf(k[n].name, sizeof k[n].name, "%s", qwc_stat_column(c->sel[s]));
    snprintf(k[n].column, sizeof k[n].column, "%s", k[n].name);
    k[n].unit = stat_unit(c->sel[s]);
    k[n].kind = K_STAT;
    k[n].arg = c->sel[s];
    k[n].type = H5Tcopy(H5T_NATIVE_DOUBLE);
  }
  h->ncols = n;
  for (int i = 0; i < n; i++) {
    k[i].ds = H5I_INVALID_HID;
    k[i].size = H5Tget_size(k[i].type);
    k[i].buf = calloc(CHUNK, k[i].size);
    if (!k[i].buf) return -1;
  }
  return 0;
}

static void free_h5(qwc_h5* h) {
  for (int i = 0; i < h->ncols; i++) {
    if (h->cols[i].ds >= 0) H5Dclose(h->cols[i].ds);
    H5Tclose(h->cols[i].type);
    free(h->cols[i].buf);
  }
  for (int a = 0; a < QWC_SWEEP_MAX_AXES; a++) free(h->axis_num[a]);
  if (h->file >= 0) H5Fclose(h->file);
  free(h);
}

static qwc_h5* new_h5(const qwc_campaign* c, const char* path) {
  quiet();
  // HDF5 keeps freed blocks for reuse, a list per size (compressed chunks
  // come in many): at most 1 MB of them in all, whatever the runs
  H5set_free_list_limits(1 << 20, 1 << 18, 1 << 20, 1 << 18, 1 << 20, 1 << 18);
  qwc_h5* h = calloc(1, sizeof *h);
  if (!h) return NULL;
  h->c = c;
  h->file = H5I_INVALID_HID;
  snprintf(h->path, sizeof h->path, "%s", path);
  if (columns(h)) {
    free_h5(h);
    return NULL;
  }
  return h;
}

// a text attribute (variable-length UTF-8: Python reads it as str)
static int attr_str(hid_t obj, const char* name, const char* value) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  int bad = a < 0 || H5Awrite(a, t, &value) < 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  return bad ? -1 : 0;
}

static int attr_i64(hid_t obj, const char* name, long long v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  int bad = a < 0 || H5Awrite(a, H5T_NATIVE_LLONG, &v) < 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  return bad ? -1 : 0;
}

// the file's attributes: what campaign, and the columns of runs.csv in order
static int file_attrs(qwc_h5* h) {
  const qwc_campaign* c = h->c;
  char fp[32];
  snprintf(fp, sizeof fp, "%016llx", (unsigned long long)c->fingerprint);
  size_t cap = 256;
  for (int i = 0; i < h->ncols; i++) cap += strlen(h->cols[i].column) + 1;
  char* cols = malloc(cap);
  if (!cols) return -1;
  size_t n = 0;
  for (int i = 0; i < h->ncols; i++)
    n += (size_t)snprintf(cols + n, cap - n, "%s%s", i ? "," : "", h->cols[i].column);
  hid_t root = h->file;
  int bad = attr_str(root, "quadwind_version", QW_VERSION_STRING) ||
            attr_str(root, "campaign", c->name) || attr_str(root, "fingerprint", fp) ||
            attr_i64(root, "runs", (long long)c->runs) ||
            attr_i64(root, "seeds", (long long)c->seeds) ||
            attr_i64(root, "points", (long long)c->points) || attr_str(root, "columns", cols);
  free(cols);
  return bad;
}

qwc_h5* qwc_h5_create(const qwc_campaign* c, const char* path, char* err, size_t err_sz) {
  qwc_h5* h = new_h5(c, path);
  if (!h) {
    qwio_set_err(err, err_sz, "out of memory");
    return NULL;
  }
  hid_t fapl = qwc_h5j_fapl(path, 0, 0);
  if (qwc_h5j_reset(path, 0, 0) == 0 && fapl >= 0)
    h->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (fapl >= 0) H5Pclose(fapl);
  int bad = h->file < 0 || file_attrs(h);
  hsize_t zero = 0, unlim = H5S_UNLIMITED, ch = CHUNK;
  for (int i = 0; !bad && i < h->ncols; i++) {
    col* k = &h->cols[i];
    hid_t sp = H5Screate_simple(1, &zero, &unlim);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &ch);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, DEFLATE);
    hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    H5Pset_chunk_cache(dapl, 0, 0, 1.0);  // whole chunks are written: no cache
    k->ds = H5Dcreate2(h->file, k->name, k->type, sp, H5P_DEFAULT, dcpl, dapl);
    bad = k->ds < 0 || attr_str(k->ds, "unit", k->unit) || attr_str(k->ds, "column", k->column);
    H5Pclose(dapl);
    H5Pclose(dcpl);
    H5Sclose(sp);
  }
  if (bad) {
    say(err, err_sz, "write", path);
    qwc_h5_abort(h);
    return NULL;
  }
  return h;
}

// rows [from, to) of every column from the datasets into the chunk buffer
static int read_rows(qwc_h5* h, int64_t from, int64_t to) {
  if (to <= from) return 0;
  hsize_t off = (hsize_t)from, cnt = (hsize_t)(to - from);
  for (int i = 0; i < h->ncols; i++) {
    col* k = &h->cols[i];
    hid_t fs = H5Dget_space(k->ds);
    hid_t ms = H5Screate_simple(1, &cnt, NULL);
    int bad = fs < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, &off, NULL, &cnt, NULL) < 0 ||
              H5Dread(k->ds, k->type, ms, fs, H5P_DEFAULT, k->buf) < 0;
    H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (bad) return -1;
  }
  return 0;
}

qwc_h5* qwc_h5_reopen(const qwc_campaign* c, const char* path, uint64_t gen, int64_t bytes,
                      int64_t rows, char* err, size_t err_sz) {
  if (qwc_h5j_undo(path, gen, bytes, err, err_sz)) return NULL;
  qwc_h5* h = new_h5(c, path);
  if (!h) {
    qwio_set_err(err, err_sz, "out of memory");
    return NULL;
  }
  hid_t fapl = qwc_h5j_fapl(path, gen, bytes);
  if (qwc_h5j_reset(path, gen, bytes) == 0 && fapl >= 0)
    h->file = H5Fopen(path, H5F_ACC_RDWR, fapl);
  if (fapl >= 0) H5Pclose(fapl);
  int bad = h->file < 0;
  for (int i = 0; !bad && i < h->ncols; i++) {
    col* k = &h->cols[i];
    hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    H5Pset_chunk_cache(dapl, 0, 0, 1.0);
    k->ds = H5Dopen2(h->file, k->name, dapl);
    H5Pclose(dapl);
    hsize_t n = 0;
    hid_t fs = k->ds < 0 ? H5I_INVALID_HID : H5Dget_space(k->ds);
    bad = fs < 0 || H5Sget_simple_extent_dims(fs, &n, NULL) != 1 || (int64_t)n != rows;
    if (fs >= 0) H5Sclose(fs);
    if (!bad && H5Tget_size(H5Dget_type(k->ds)) != k->size) bad = 1;
  }
  h->rows = rows;
  h->cstart = rows / CHUNK * CHUNK;
  if (bad || read_rows(h, h->cstart, rows)) {
    if (!bad)
      say(err, err_sz, "read", path);
    else
      qwio_set_err(err, err_sz, "'%s' does not hold the %lld rows of its checkpoint", path,
                   (long long)rows);
    qwc_h5_abort(h);
    return NULL;
  }
  return h;
}

// the rows of the chunk buffer, [cstart, rows), into the datasets
static int write_chunk(qwc_h5* h) {
  if (h->rows <= h->cstart) return 0;
  hsize_t off = (hsize_t)h->cstart, cnt = (hsize_t)(h->rows - h->cstart), n = (hsize_t)h->rows;
  for (int i = 0; i < h->ncols; i++) {
    col* k = &h->cols[i];
    if (H5Dset_extent(k->ds, &n) < 0) return -1;
    hid_t fs = H5Dget_space(k->ds);
    hid_t ms = H5Screate_simple(1, &cnt, NULL);
    int bad = fs < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, &off, NULL, &cnt, NULL) < 0 ||
              H5Dwrite(k->ds, k->type, ms, fs, H5P_DEFAULT, k->buf) < 0;
    H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (bad) return -1;
  }
  return 0;
}

int qwc_h5_add(qwc_h5* h, const qwc_rec* r, char* err, size_t err_sz) {
  const qwc_campaign* c = h->c;
  size_t at = (size_t)(h->rows - h->cstart);
  int64_t point = r->run / c->seeds;
  for (int i = 0; i < h->ncols; i++) {
    col* k = &h->cols[i];
    unsigned char* p = k->buf + at * k->size;
    int64_t i64;
    uint64_t u64;
    double d;
    switch (k->kind) {
      case K_RUN: i64 = r->run; memcpy(p, &i64, 8); break;
      case K_POINT: i64 = point; memcpy(p, &i64, 8); break;
      case K_SEED_INDEX: i64 = r->run % c->seeds; memcpy(p, &i64, 8); break;
      case K_SEED: u64 = qwc_campaign_seed_of(c, r->run); memcpy(p, &u64, 8); break;
      case K_AXIS: {
        int vi = qwc_axis_index(c, point, k->arg);
        if (h->axis_num[k->arg]) {
          memcpy(p, &h->axis_num[k->arg][vi], 8);
        } else {
          memset(p, 0, k->size);
          const char* t = c->ax[k->arg].vals[vi].text;
          for (size_t q = 0; q < k->size && t[q]; q++) p[q] = (unsigned char)t[q];  // fixed length, no terminator
        }
        break;
      }
      case K_DIVERGED: *p = r->diverged ? 1 : 0; break;
      case K_DIVERGENCE: {
        memset(p, 0, k->size);
        const char* t = qwc_div_code(r->diverged);
        for (size_t q = 0; q < k->size && t[q]; q++) p[q] = (unsigned char)t[q];  // fixed length, no terminator
        break;
      }
      case K_TDIV: d = r->diverged ? r->t_div : NAN; memcpy(p, &d, 8); break;
      default: d = r->v[k->arg]; if (!isfinite(d)) d = NAN; memcpy(p, &d, 8); break;
    }
  }
  h->rows++;
  if (h->rows - h->cstart == CHUNK) {
    if (write_chunk(h)) {
      say(err, err_sz, "write", h->path);
      return -1;
    }
    h->cstart = h->rows;
  }
  return 0;
}

int qwc_h5_sync(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz) {
  // a part chunk is written now and again, whole, when it is full
  if (write_chunk(h) || H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0 || qwc_h5j_sync(h->file, bytes)) {
    say(err, err_sz, "write", h->path);
    return -1;
  }
  return 0;
}

int qwc_h5_protect(qwc_h5* h, uint64_t gen, int64_t bytes, char* err, size_t err_sz) {
  if (qwc_h5j_protect(h->file, gen, bytes)) {
    say(err, err_sz, "write the journal of", h->path);
    return -1;
  }
  return 0;
}

int qwc_h5_close(qwc_h5* h, int64_t* bytes, char* err, size_t err_sz) {
  int bad = write_chunk(h) || H5Fflush(h->file, H5F_SCOPE_LOCAL) < 0;
  if (bad) qwc_h5j_discard(h->file);
  for (int i = 0; i < h->ncols; i++) {
    if (h->cols[i].ds >= 0 && H5Dclose(h->cols[i].ds) < 0) bad = 1;
    h->cols[i].ds = H5I_INVALID_HID;
  }
  if (H5Fclose(h->file) < 0) bad = 1;
  h->file = H5I_INVALID_HID;
  char path[1200];
  snprintf(path, sizeof path, "%s", h->path);
  free_h5(h);
  if (bad) {
    say(err, err_sz, "write", path);
    return -1;
  }
  struct stat st;
  if (stat(path, &st) != 0) {
    qwio_set_err(err, err_sz, "cannot read '%s': %s", path, strerror(errno));
    return -1;
  }
  *bytes = (int64_t)st.st_size;
  return 0;
}

void qwc_h5_abort(qwc_h5* h) {
  if (!h) return;
  if (h->file >= 0) qwc_h5j_discard(h->file);
  free_h5(h);
}

int qwc_h5_journal_reset(const char* path, uint64_t gen, int64_t bytes, char* err,
                         size_t err_sz) {
  if (qwc_h5j_reset(path, gen, bytes)) {
    qwio_set_err(err, err_sz, "cannot write '%s.journal': %s", path, strerror(qwc_h5j_errno()));
    return -1;
  }
  return 0;
}
