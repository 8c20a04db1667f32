// quadwind io: the key wind.field.file. A field is read once per process and per file
// (by its real path) and kept until the process ends, shared by every model, vehicle and
// thread that names it (docs/wind.md, "Wind fields"); reading is serialised (libnetcdf is
// not thread-safe), flying needs no lock (a field is read-only once read).
#define _XOPEN_SOURCE 700  // realpath
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwio_util.h"
#include "quadwind/field_io.h"

typedef struct field_entry {
  char* path;  // its real path
  qw_field* f;
} field_entry;

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static field_entry* g_fields;
static int g_n, g_cap;

// path as named from base_file's folder (a relative path in a scenario file), into out
static int resolve(const char* path, const char* base_file, char* out, size_t sz) {
  const char* slash = base_file ? strrchr(base_file, '/') : NULL;
  if (path[0] == '/' || !slash) return snprintf(out, sz, "%s", path) >= (int)sz ? -1 : 0;
  return snprintf(out, sz, "%.*s/%s", (int)(slash - base_file), base_file, path) >= (int)sz ? -1 : 0;
}

const qw_field* qwio_field_get(const char* path, const char* base_file, char* err, size_t err_sz) {
  char named[QWIO_PATH], real[PATH_MAX];
  if (!path || !path[0]) return qwio_set_err(err, err_sz, "wind.field.file: no file named"), NULL;
  if (resolve(path, base_file, named, sizeof named))
    return qwio_set_err(err, err_sz, "wind.field.file: the path is too long"), NULL;
  if (!realpath(named, real)) {
    qwio_set_err(err, err_sz, "wind.field.file: '%s': cannot open: %s", named, strerror(errno));
    return NULL;
  }
  pthread_mutex_lock(&g_lock);
  const qw_field* got = NULL;
  for (int i = 0; i < g_n && !got; i++)
    if (strcmp(g_fields[i].path, real) == 0) got = g_fields[i].f;
  if (!got) {
    char msg[1024];
    qw_field* f = qwio_field_read(real, msg, sizeof msg);
    if (f && g_n == g_cap) {
      field_entry* grown = realloc(g_fields, (size_t)(g_cap * 2 + 4) * sizeof *g_fields);
      if (grown) g_fields = grown, g_cap = g_cap * 2 + 4;
    }
    char* kept = f && g_n < g_cap ? strdup(real) : NULL;
    if (!f) {
      qwio_set_err(err, err_sz, "wind.field.file: %s", msg);
    } else if (!kept) {
      qwio_set_err(err, err_sz, "wind.field.file: '%s': out of memory", real);
      qwio_field_free(f);
    } else {
      g_fields[g_n++] = (field_entry){kept, f};
      got = f;
    }
  }
  pthread_mutex_unlock(&g_lock);
  return got;
}

const char* qwio_field_path(const qw_field* f) {
  const char* p = NULL;
  pthread_mutex_lock(&g_lock);
  for (int i = 0; i < g_n && !p; i++)
    if (g_fields[i].f == f) p = g_fields[i].path;
  pthread_mutex_unlock(&g_lock);
  return p;
}

int qwio_model_field_file(qw_model* m, const char* path, const char* base_file, char* err,
                          size_t err_sz) {
  const qw_field* f = qwio_field_get(path, base_file, err, err_sz);
  if (!f) return -1;
  const int on = m->wind.field.enabled;  // the key names the file; wind.field.enabled turns it on
  if (qw_model_set_field(m, f, err, err_sz)) return -1;
  m->wind.field.enabled = on;
  return 0;
}
