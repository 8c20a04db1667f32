// quadwind io: the one reader of the tool's CSV files (timeseries.csv, runs.csv,
// aggregate.csv, paper_table.csv, the path of quadwind wind): row by row from a
// stream (qwio_csv_open, _next), or a whole table in memory (qwio_csv_load). Both
// split a line with split_fields below.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwio_util.h"

// split line s (NUL-terminated, no line end) in place into fields: the first max of
// them into out; returns how many the line has. A field in double quotes may hold
// commas, "" is a quote inside it; text after its closing quote is kept.
static int split_fields(char* s, char** out, int max) {
  int n = 0;
  for (;;) {
    char* w = s;  // where the field's text goes (behind s once a quote is dropped)
    if (n < max) out[n] = w;
    n++;
    if (*s == '"') {
      for (s++; *s; s++) {
        if (*s == '"' && s[1] != '"') {
          s++;
          break;
        }
        if (*s == '"') s++;  // "" -> "
        *w++ = *s;
      }
    }
    while (*s && *s != ',') *w++ = *s++;
    int more = *s == ',';
    *w = '\0';
    if (!more) return n;
    s++;
  }
}

// the fields split_fields finds in s, s unchanged
static int count_fields(const char* s) {
  int n = 1, quoted = 0;
  for (const char* p = s; *p; p++) {
    if (*p == '"' && (quoted || p == s || p[-1] == ',')) {
      if (quoted && p[1] == '"') p++;
      else quoted = !quoted;
    } else if (*p == ',' && !quoted) {
      n++;
    }
  }
  return n;
}

// the line end of s dropped ("\n", "\r\n"); its length
static size_t chop(char* s, size_t len) {
  if (len && s[len - 1] == '\n') s[--len] = '\0';
  if (len && s[len - 1] == '\r') s[--len] = '\0';
  return len;
}

int qwio_csv_split(char* line, char** fields, int max) {
  chop(line, strlen(line));
  return split_fields(line, fields, max);
}

int qwio_csv_number(const char* s, double* v) {
  if (!*s) {
    *v = NAN;
    return 0;
  }
  char* end = NULL;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || *end || errno == ERANGE) return -1;
  *v = x;
  return 0;
}

// ---------------------------------------------------------------- row by row

int qwio_csv_open(qwio_csv_reader* r, const char* path, char* err, size_t err_sz) {
  memset(r, 0, sizeof *r);
  r->path = path;
  if (qwio_is_dir(path)) {
    qwio_set_err(err, err_sz, "%s: is a directory, not a file", path);
    return -1;
  }
  r->f = fopen(path, "r");
  if (!r->f) {
    qwio_set_err(err, err_sz, "%s: cannot read the file: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

int qwio_csv_seek(qwio_csv_reader* r, int64_t offset, long line) {
  if (fseeko(r->f, (off_t)offset, SEEK_SET) != 0) return -1;
  r->pos = offset;
  r->line_no = line - 1;
  return 0;
}

int qwio_csv_next(qwio_csv_reader* r, char* err, size_t err_sz) {
  ssize_t len;
  while ((len = getline(&r->buf, &r->cap, r->f)) > 0) {
    r->row.offset = r->pos;
    r->pos += len;
    r->row.end = r->pos;
    r->row.line = ++r->line_no;
    r->row.whole = r->buf[len - 1] == '\n';
    if (chop(r->buf, (size_t)len) == 0) continue;  // a blank line
    int n = count_fields(r->buf);
    if (n > r->fields_cap) {
      char** f = realloc(r->fields, (size_t)n * sizeof *f);
      if (!f) {
        qwio_set_err(err, err_sz, "%s:%ld: out of memory", r->path, r->row.line);
        return -1;
      }
      r->fields = f;
      r->fields_cap = n;
    }
    r->row.n = split_fields(r->buf, r->fields, r->fields_cap);
    r->row.f = r->fields;
    return 1;
  }
  if (ferror(r->f)) {
    qwio_set_err(err, err_sz, "%s: cannot read the file: %s", r->path, strerror(errno));
    return -1;
  }
  return 0;
}

void qwio_csv_close(qwio_csv_reader* r) {
  if (r->f) fclose(r->f);
  free(r->buf);
  free(r->fields);
  memset(r, 0, sizeof *r);
}

// ---------------------------------------------------------------- a whole table

void qwio_csv_free(qwio_csv_table* t) {
  free(t->text);
  free(t->cell);
  free(t->line);
  memset(t, 0, sizeof *t);
}

// the rows of t->text (len bytes) into t; 0, or -1 with a message
static int split_table(qwio_csv_table* t, size_t len, int flags, const char* path, char* err,
                       size_t err_sz) {
  long lines = 1;
  for (size_t i = 0; i < len; i++) lines += t->text[i] == '\n';
  char* p = t->text;
  long row = 0, line_no = 0;
  while (p < t->text + len) {
    char* nl = memchr(p, '\n', (size_t)(t->text + len - p));
    if (!nl && (flags & QWIO_CSV_DROP_CUT)) break;  // a last line cut short: not a row
    char* next = nl ? nl + 1 : t->text + len;
    if (nl) *nl = '\0';
    line_no++;
    size_t ll = chop(p, strlen(p));
    if (ll == 0) {
      p = next;
      continue;
    }
    if (row == 0) {
      t->cols = count_fields(p);
      t->cell = calloc((size_t)lines * (size_t)t->cols, sizeof *t->cell);
      t->line = calloc((size_t)lines, sizeof *t->line);
      if (!t->cell || !t->line) {
        qwio_set_err(err, err_sz, "%s: out of memory", path);
        return -1;
      }
    }
    char** dst = t->cell + (size_t)row * (size_t)t->cols;
    int n = split_fields(p, dst, t->cols);
    if (n != t->cols && (flags & QWIO_CSV_EXACT)) {
      qwio_set_err(err, err_sz, "%s:%ld: %d fields, the header has %d", path, line_no, n, t->cols);
      return -1;
    }
    for (int k = n; k < t->cols; k++) dst[k] = p + ll;  // a short row: empty fields
    t->line[row++] = line_no;
    p = next;
  }
  if (row == 0) {
    qwio_set_err(err, err_sz, "%s is empty: no header line", path);
    return -1;
  }
  t->rows = row - 1;
  return 0;
}

int qwio_csv_load(const char* path, int flags, qwio_csv_table* t, char* err, size_t err_sz) {
  memset(t, 0, sizeof *t);
  size_t len = 0;
  if (qwio_is_dir(path)) {
    qwio_set_err(err, err_sz, "%s: is a directory, not a file", path);
    return -1;
  }
  if (qwio_read_text(path, &t->text, &len, err, err_sz) == 0 &&
      split_table(t, len, flags, path, err, err_sz) == 0)
    return 0;
  qwio_csv_free(t);
  return -1;
}

const char* qwio_csv_cell(const qwio_csv_table* t, long row, int col) {
  if (row < -1 || row >= t->rows || col < 0 || col >= t->cols) return "";
  return t->cell[(size_t)(row + 1) * (size_t)t->cols + (size_t)col];
}

int qwio_csv_col(const qwio_csv_table* t, const char* name) {
  for (int c = 0; c < t->cols; c++)
    if (strcmp(t->cell[c], name) == 0) return c;
  return -1;
}

long qwio_csv_line(const qwio_csv_table* t, long row) {
  return row >= -1 && row < t->rows ? t->line[row + 1] : 0;
}
