// quadwind io: paths, folders, whole files, and files written through a
// temporary and a rename.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "qwio_util.h"

int qwio_join(char* dst, size_t sz, const char* dir, const char* name) {
  int n = snprintf(dst, sz, "%s/%s", dir, name);
  return n < 0 || (size_t)n >= sz ? -1 : 0;
}

int qwio_mkdir_p(const char* path, char* err, size_t err_sz) {
  char buf[1024];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) {
    qwio_set_err(err, err_sz, "bad output folder '%s'", path);
    return -1;
  }
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        qwio_set_err(err, err_sz, "cannot create folder '%s': %s", buf, strerror(errno));
        return -1;
      }
      buf[i] = c;
    }
  }
  if (!qwio_is_dir(path)) {
    qwio_set_err(err, err_sz, "'%s' is not a folder", path);
    return -1;
  }
  return 0;
}

int qwio_exists(const char* path) {
  struct stat st;
  return stat(path, &st) == 0;
}

int qwio_is_dir(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

int qwio_file_nonempty(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

int qwio_read_text(const char* path, char** text, size_t* len, char* err, size_t err_sz) {
  *text = NULL;
  FILE* f = fopen(path, "rb");
  if (!f) {
    qwio_set_err(err, err_sz, "cannot open %s: %s", path, strerror(errno));
    return -1;
  }
  size_t cap = 4096, n = 0;
  char* buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - 1 - n, f);
    if (n < cap - 1) break;
    char* nb = realloc(buf, cap * 2);
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (!buf || bad) {
    free(buf);
    qwio_set_err(err, err_sz, bad ? "cannot read %s" : "out of memory reading %s", path);
    return -1;
  }
  buf[n] = '\0';
  *text = buf;
  if (len) *len = n;
  return 0;
}

// ---------------------------------------------------------------- atomic files

int qwio_atomic_open(qwio_atomic* a, const char* path, char* err, size_t err_sz) {
  memset(a, 0, sizeof *a);
  snprintf(a->path, sizeof a->path, "%s", path);
  snprintf(a->tmp, sizeof a->tmp, "%s.tmp", path);
  a->f = fopen(a->tmp, "w");
  if (!a->f) {
    qwio_set_err(err, err_sz, "cannot write '%s': %s", a->tmp, strerror(errno));
    return -1;
  }
  return 0;
}

int qwio_atomic_close(qwio_atomic* a) {
  if (!a->f) return 0;
  int bad = ferror(a->f) != 0;
  bad |= fclose(a->f) != 0;
  a->f = NULL;
  if (bad) {
    int e = errno ? errno : EIO;
    remove(a->tmp);
    errno = e;
    return -1;
  }
  return 0;
}

int qwio_atomic_commit(qwio_atomic* a, char* err, size_t err_sz) {
  errno = 0;
  int rc = qwio_atomic_close(a) ? -1 : rename(a->tmp, a->path) != 0 ? -2 : 0;
  if (rc) {
    int e = errno ? errno : EIO;
    qwio_set_err(err, err_sz, "cannot write '%s': %s", a->path, strerror(e));
    remove(a->tmp);
    errno = e;
  }
  return rc;
}

void qwio_atomic_abort(qwio_atomic* a) {
  if (a->f) fclose(a->f);
  a->f = NULL;
  remove(a->tmp);
}

int qwio_write_atomic(const char* path, int (*fn)(const void* arg, FILE* f), const void* arg,
                      char* err, size_t err_sz) {
  qwio_atomic a;
  if (qwio_atomic_open(&a, path, err, err_sz)) return -1;
  if (fn(arg, a.f) != 0) {
    int e = errno ? errno : EIO;
    qwio_atomic_abort(&a);
    qwio_set_err(err, err_sz, "cannot write '%s': %s", path, strerror(e));
    return -1;
  }
  return qwio_atomic_commit(&a, err, err_sz) ? -1 : 0;
}
