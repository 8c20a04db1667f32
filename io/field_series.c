// quadwind io: the one block a field read from a file lives in (qwio_field_alloc,
// qwio_field_free), the check that a path can be opened, and the CSV series reader: a
// measured time series t,u,v,w at one point as a field of one point (docs/wind-fields.md,
// "CSV series").
#include <errno.h>
#include <math.h>
#include <stdalign.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "field_internal.h"
#include "quadwind/field_io.h"
#include "qwio_util.h"

// ---------------------------------------------------------------- the block

// the qw_field first, then the doubles: time, and for each component its three axes
// and its values
typedef union block_head {
  qw_field f;
  max_align_t align;
} block_head;

// a * b into *out; 0, or -1 if it does not fit in a size_t
static int mul(size_t a, size_t b, size_t* out) {
  if (b && a > SIZE_MAX / b) return -1;
  *out = a * b;
  return 0;
}

qw_field* qwio_field_alloc(int n[3][3], int n_frames, size_t max_values, qwio_field_parts* p,
                           int* too_big) {
  *too_big = 0;
  if (n_frames < 1) return NULL;
  size_t values[3], total = (size_t)n_frames, nvalues = 0;
  for (int c = 0; c < 3; c++) {
    values[c] = (size_t)n_frames;
    for (int a = 0; a < 3; a++) {
      if (n[c][a] < 1) return NULL;
      total += (size_t)n[c][a];  // at most 9 * INT_MAX: no overflow
      if (mul(values[c], (size_t)n[c][a], &values[c])) return *too_big = 1, NULL;
    }
    if (values[c] > max_values - nvalues) return *too_big = 1, NULL;
    nvalues += values[c];
  }
  total += nvalues;  // nvalues <= max_values <= SIZE_MAX / 16
  size_t bytes;
  if (mul(total, sizeof(double), &bytes) || bytes > SIZE_MAX - sizeof(block_head))
    return *too_big = 1, NULL;
  block_head* h = malloc(sizeof *h + bytes);
  if (!h) return NULL;
  memset(&h->f, 0, sizeof h->f);
  double* d = (double*)(h + 1);
  h->f.n_frames = n_frames;
  h->f.time = p->time = d;
  d += n_frames;
  for (int c = 0; c < 3; c++) {
    for (int a = 0; a < 3; a++) {
      h->f.grid[c].n[a] = n[c][a];
      h->f.grid[c].axis[a] = p->axis[c][a] = d;
      d += n[c][a];
    }
    h->f.value[c] = p->value[c] = d;
    d += values[c];
  }
  return &h->f;
}

void qwio_field_free(qw_field* f) {
  // f is the block's head (qwio_field_alloc)
  free(f);
}

int qwio_field_openable(const char* path, char* err, size_t err_sz) {
  struct stat st;
  if (stat(path, &st) != 0) {
    qwio_set_err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  if (S_ISDIR(st.st_mode)) {
    qwio_set_err(err, err_sz, "%s: is a directory", path);
    return -1;
  }
  FILE* f = fopen(path, "rb");
  if (!f) {
    qwio_set_err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  fclose(f);
  return 0;
}

// ---------------------------------------------------------------- the CSV series

static const char* const k_bare[4] = {"t", "u", "v", "w"};
static const char* const k_unit[4] = {"t_s", "u_mps", "v_mps", "w_mps"};

// s without its leading and trailing blanks (in place)
static char* trim(char* s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
  return s;
}

// 0 if the row is the header t,u,v,w (each name bare or with its unit), else -1
static int header_ok(const qwio_csv_row* row) {
  if (row->n != 4) return -1;
  for (int c = 0; c < 4; c++) {
    char* s = row->f[c];
    if (c == 0 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
      s += 3;  // a UTF-8 byte order mark
    s = trim(s);
    if (strcmp(s, k_bare[c]) != 0 && strcmp(s, k_unit[c]) != 0) return -1;
  }
  return 0;
}

// the header as the file has it, for the message (fields joined by commas, cut to fit)
static void header_text(const qwio_csv_row* row, char* out, size_t sz) {
  size_t at = 0;
  out[0] = '\0';
  for (int c = 0; c < row->n && at + 1 < sz; c++) {
    int w = snprintf(out + at, sz - at, "%s%s", c ? "," : "", row->f[c]);
    if (w < 0) break;
    at += (size_t)w;
  }
}

// the four numbers of a data row into v; 0, or -1 with a message
static int row_values(const char* path, const qwio_csv_row* row, double v[4], char* err,
                      size_t err_sz) {
  if (row->n != 4)
    return qwio_fail_at(err, err_sz, path, (int)row->line,
                        "%d field%s where a row has 4 (t,u,v,w)", row->n, row->n == 1 ? "" : "s");
  for (int c = 0; c < 4; c++) {
    const char* s = trim(row->f[c]);
    if (!*s) return qwio_fail_at(err, err_sz, path, (int)row->line, "%s is empty", k_bare[c]);
    if (qwio_csv_number(s, &v[c]))
      return qwio_fail_at(err, err_sz, path, (int)row->line, "%s is not a number: '%s'", k_bare[c], s);
    if (!isfinite(v[c]))
      return qwio_fail_at(err, err_sz, path, (int)row->line, "%s is not finite: '%s'", k_bare[c], s);
  }
  return 0;
}

qw_field* qwio_field_read_series(const char* path, char* err, size_t err_sz) {
  if (qwio_field_openable(path, err, err_sz)) return NULL;
  qwio_csv_reader r;
  if (qwio_csv_open(&r, path, err, err_sz)) return NULL;
  double(*rows)[4] = NULL;
  size_t n = 0, cap = 0;
  long prev_line = 0;
  qw_field* f = NULL;
  int got = qwio_csv_next(&r, err, err_sz);
  if (got == 0) qwio_set_err(err, err_sz, "%s: empty: no header line (t,u,v,w)", path);
  if (got != 1) goto done;
  if (header_ok(&r.row)) {
    char h[256];
    header_text(&r.row, h, sizeof h);
    qwio_err_at(err, err_sz, path, (int)r.row.line,
                "the header is '%s', not t,u,v,w (or t_s,u_mps,v_mps,w_mps)", h);
    goto done;
  }
  while ((got = qwio_csv_next(&r, err, err_sz)) == 1) {
    double v[4];
    if (row_values(path, &r.row, v, err, err_sz)) goto done;
    if (n && !(v[0] > rows[n - 1][0])) {
      qwio_err_at(err, err_sz, path, (int)r.row.line,
                  "t = %.15g s is not after t = %.15g s of line %ld: t must increase", v[0],
                  rows[n - 1][0], prev_line);
      goto done;
    }
    if (n == cap) {
      size_t c2 = cap ? 2 * cap : 64;
      if (c2 > (size_t)INT32_MAX) c2 = (size_t)INT32_MAX;
      if (n == c2) {
        qwio_err_at(err, err_sz, path, (int)r.row.line, "more than %zu rows", n);
        goto done;
      }
      void* m = realloc(rows, c2 * sizeof *rows);
      if (!m) {
        qwio_err_at(err, err_sz, path, (int)r.row.line, "out of memory");
        goto done;
      }
      rows = m;
      cap = c2;
    }
    memcpy(rows[n++], v, sizeof v);
    prev_line = r.row.line;
  }
  if (got < 0) goto done;
  if (n == 0) {
    qwio_set_err(err, err_sz, "%s: no rows after the header", path);
    goto done;
  }
  int one[3][3] = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  qwio_field_parts p;
  int too_big;
  f = qwio_field_alloc(one, (int)n, QWIO_FIELD_MAX_VALUES, &p, &too_big);
  if (!f) {
    qwio_set_err(err, err_sz, "%s: %s (%zu rows)", path, too_big ? "too large" : "out of memory", n);
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    p.time[i] = rows[i][0];
    for (int c = 0; c < 3; c++) p.value[c][i] = rows[i][c + 1];
  }
  for (int c = 0; c < 3; c++)
    for (int a = 0; a < 3; a++) p.axis[c][a][0] = 0.0;
  char msg[512];
  if (qw_field_check(f, msg, sizeof msg)) {
    qwio_set_err(err, err_sz, "%s: %s", path, msg);
    qwio_field_free(f);
    f = NULL;
  }
done:
  free(rows);
  qwio_csv_close(&r);
  return f;
}
