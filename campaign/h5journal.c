// quadwind campaign: the file driver under runs.h5 (an HDF5 virtual file
// driver, POSIX pread/pwrite like HDF5's sec2) that makes the file resumable
// after a kill at any moment. HDF5 rewrites its metadata in place, so cutting
// the file back to a length is not enough to return to a checkpoint; this
// driver keeps an undo journal beside the file (runs.h5.journal): before any
// byte below the checkpoint's length is overwritten, its old content is
// appended to the journal. On --resume the journal is played backwards and the
// file cut to that length, which gives back the file exactly as it was at the
// checkpoint, whatever HDF5 was doing when the process died.
//
// The journal: a header (magic "QWJ1", the checkpoint's generation and
// length), then entries (magic "QWJE", offset, length, the old bytes), each
// written whole before the bytes it saves are overwritten. A journal of
// another generation, or a torn last entry, saves nothing that was overwritten.
//
// Test hook: QUADWIND_TEST_H5_FULL_AFTER=BYTES makes every write that would
// end past BYTES in runs.h5 fail with ENOSPC, as a full disk would
// (tests/campaign, test campaign_full).
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "h5journal.h"

#define J_HEAD "QWJ1"
#define J_ENTRY "QWJE"

typedef struct jinfo {
  char journal[1280];
  uint64_t gen;
  int64_t protect;
} jinfo;

typedef struct jfile {
  H5FD_t pub;  // first: HDF5 sees an H5FD_t
  jinfo info;
  int fd, jfd;
  haddr_t eoa, eof;
  dev_t dev;
  ino_t ino;
  int64_t protect;     // bytes below it are journaled before they are overwritten
  int64_t full_after;  // test hook: writes past it fail (0: off)
  int discard;         // after a failure: nothing more reaches the disk
} jfile;

static int g_errno;  // the last system error of the driver

int qwc_h5j_errno(void) { return g_errno; }

static herr_t fail(int e) {
  g_errno = e ? e : EIO;
  return -1;
}

// write all n bytes at off (fd may be O_APPEND: off is then ignored)
static int write_all(int fd, const void* buf, size_t n, off_t off, int append) {
  const char* p = buf;
  while (n > 0) {
    ssize_t w = append ? write(fd, p, n) : pwrite(fd, p, n, off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return -1;
    p += w;
    n -= (size_t)w;
    off += w;
  }
  return 0;
}

static int read_all(int fd, void* buf, size_t n, off_t off) {
  char* p = buf;
  while (n > 0) {
    ssize_t r = pread(fd, p, n, off);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    if (r == 0) {
      memset(p, 0, n);  // past the end: zeros, as HDF5 expects
      return 0;
    }
    p += r;
    n -= (size_t)r;
    off += r;
  }
  return 0;
}

static void put64(unsigned char* p, uint64_t v) {
  for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static uint64_t get64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; i++) v |= (uint64_t)p[i] << (8 * i);
  return v;
}

// ---------------------------------------------------------------- the driver

static void* j_fapl_get(H5FD_t* f);
static H5FD_t* j_open(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr);
static herr_t j_close(H5FD_t* f);
static int j_cmp(const H5FD_t* a, const H5FD_t* b);
static herr_t j_query(const H5FD_t* f, unsigned long* flags);
static haddr_t j_get_eoa(const H5FD_t* f, H5FD_mem_t type);
static herr_t j_set_eoa(H5FD_t* f, H5FD_mem_t type, haddr_t addr);
static haddr_t j_get_eof(const H5FD_t* f, H5FD_mem_t type);
static herr_t j_get_handle(H5FD_t* f, hid_t fapl, void** handle);
static herr_t j_read(H5FD_t* f, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size, void* buf);
static herr_t j_write(H5FD_t* f, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                      const void* buf);
static herr_t j_truncate(H5FD_t* f, hid_t dxpl, hbool_t closing);

static const H5FD_class_t j_class = {
#ifdef H5FD_CLASS_VERSION
    .version = H5FD_CLASS_VERSION,
    .value = (H5FD_class_value_t)311,
#endif
    .name = "quadwind_journal",
    .maxaddr = (haddr_t)INT64_MAX,
    .fc_degree = H5F_CLOSE_WEAK,
    .fapl_size = sizeof(jinfo),
    .fapl_get = j_fapl_get,
    .open = j_open,
    .close = j_close,
    .cmp = j_cmp,
    .query = j_query,
    .get_eoa = j_get_eoa,
    .set_eoa = j_set_eoa,
    .get_eof = j_get_eof,
    .get_handle = j_get_handle,
    .read = j_read,
    .write = j_write,
    .truncate = j_truncate,
    .fl_map = H5FD_FLMAP_DICHOTOMY,
};

static hid_t g_driver = H5I_INVALID_HID;

static hid_t driver(void) {
  if (g_driver < 0 || H5Iis_valid(g_driver) <= 0) g_driver = H5FDregister(&j_class);
  return g_driver;
}

static void* j_fapl_get(H5FD_t* f) {
  jinfo* i = malloc(sizeof *i);
  if (i) *i = ((jfile*)f)->info;
  return i;
}

static H5FD_t* j_open(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
  (void)maxaddr;
  const jinfo* info = H5Pget_driver_info(fapl);
  if (!info) return NULL;
  int o = (flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY;
  if (flags & H5F_ACC_TRUNC) o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT) o |= O_CREAT;
  if (flags & H5F_ACC_EXCL) o |= O_EXCL;
  int fd = open(name, o | O_CLOEXEC, 0666);
  if (fd < 0) {
    g_errno = errno;
    return NULL;
  }
  struct stat st;
  int jfd = -1;
  if (fstat(fd, &st) != 0 ||
      ((flags & H5F_ACC_RDWR) &&
       (jfd = open(info->journal, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666)) < 0)) {
    g_errno = errno;
    close(fd);
    return NULL;
  }
  jfile* f = calloc(1, sizeof *f);
  if (!f) {
    close(fd);
    if (jfd >= 0) close(jfd);
    return NULL;
  }
  f->info = *info;
  f->fd = fd;
  f->jfd = jfd;
  f->eof = (haddr_t)st.st_size;
  f->dev = st.st_dev;
  f->ino = st.st_ino;
  f->protect = info->protect;
  const char* hook = getenv("QUADWIND_TEST_H5_FULL_AFTER");
  f->full_after = hook && *hook ? strtoll(hook, NULL, 10) : 0;
  return &f->pub;
}

static herr_t j_close(H5FD_t* pf) {
  jfile* f = (jfile*)pf;
  int bad = close(f->fd) != 0;
  if (f->jfd >= 0) bad |= close(f->jfd) != 0;
  free(f);
  return bad ? fail(errno) : 0;
}

static int j_cmp(const H5FD_t* pa, const H5FD_t* pb) {
  const jfile* a = (const jfile*)pa;
  const jfile* b = (const jfile*)pb;
  if (a->dev != b->dev) return a->dev < b->dev ? -1 : 1;
  if (a->ino != b->ino) return a->ino < b->ino ? -1 : 1;
  return 0;
}

static herr_t j_query(const H5FD_t* f, unsigned long* flags) {
  (void)f;
  *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
           H5FD_FEAT_AGGREGATE_SMALLDATA;
  return 0;
}

static haddr_t j_get_eoa(const H5FD_t* f, H5FD_mem_t type) {
  (void)type;
  return ((const jfile*)f)->eoa;
}

static herr_t j_set_eoa(H5FD_t* f, H5FD_mem_t type, haddr_t addr) {
  (void)type;
  ((jfile*)f)->eoa = addr;
  return 0;
}

static haddr_t j_get_eof(const H5FD_t* f, H5FD_mem_t type) {
  (void)type;
  return ((const jfile*)f)->eof;
}

// the driver's own state: qwc_h5j_sync and qwc_h5j_protect reach it through
// H5Fget_vfd_handle
static herr_t j_get_handle(H5FD_t* f, hid_t fapl, void** handle) {
  (void)fapl;
  *handle = f;
  return 0;
}

static herr_t j_read(H5FD_t* pf, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                     void* buf) {
  (void)type, (void)dxpl;
  jfile* f = (jfile*)pf;
  return read_all(f->fd, buf, size, (off_t)addr) ? fail(errno) : 0;
}

// save the bytes [addr, addr + n) (below the protected length) in the journal
static int journal(jfile* f, haddr_t addr, size_t n) {
  unsigned char* e = malloc(24 + n);
  if (!e) return fail(ENOMEM);
  for (int i = 0; i < 4; i++) e[i] = (unsigned char)J_ENTRY[i];  // the tag, no terminator
  memset(e + 4, 0, 4);
  put64(e + 8, (uint64_t)addr);
  put64(e + 16, (uint64_t)n);
  int bad = read_all(f->fd, e + 24, n, (off_t)addr) || write_all(f->jfd, e, 24 + n, 0, 1);
  int err = errno;
  free(e);
  return bad ? fail(err) : 0;
}

static herr_t j_write(H5FD_t* pf, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                      const void* buf) {
  (void)type, (void)dxpl;
  jfile* f = (jfile*)pf;
  if (f->discard) return 0;
  if (f->jfd < 0) return fail(EBADF);
  if (f->full_after > 0 && (int64_t)(addr + size) > f->full_after) return fail(ENOSPC);
  if ((int64_t)addr < f->protect) {
    haddr_t end = addr + size < (haddr_t)f->protect ? addr + size : (haddr_t)f->protect;
    if (journal(f, addr, (size_t)(end - addr))) return -1;
  }
  if (write_all(f->fd, buf, size, (off_t)addr, 0)) return fail(errno);
  if (addr + size > f->eof) f->eof = addr + size;
  return 0;
}

static herr_t j_truncate(H5FD_t* pf, hid_t dxpl, hbool_t closing) {
  (void)dxpl, (void)closing;
  jfile* f = (jfile*)pf;
  if (f->discard) return 0;
  // never below the protected length: the checkpoint's bytes stay
  haddr_t to = f->eoa > (haddr_t)f->protect ? f->eoa : (haddr_t)f->protect;
  if (to == f->eof) return 0;
  if (f->full_after > 0 && (int64_t)to > f->full_after) return fail(ENOSPC);
  if (ftruncate(f->fd, (off_t)to) != 0) return fail(errno);
  f->eof = to;
  return 0;
}

// ---------------------------------------------------------------- for h5out.c

hid_t qwc_h5j_fapl(const char* h5path, uint64_t gen, int64_t protect) {
  jinfo info;
  memset(&info, 0, sizeof info);
  snprintf(info.journal, sizeof info.journal, "%s.journal", h5path);
  info.gen = gen;
  info.protect = protect;
  hid_t id = driver();
  hid_t fapl = id < 0 ? H5I_INVALID_HID : H5Pcreate(H5P_FILE_ACCESS);
  if (fapl >= 0 && H5Pset_driver(fapl, id, &info) < 0) {
    H5Pclose(fapl);
    fapl = H5I_INVALID_HID;
  }
  // a small metadata cache: the chunk index grows with the runs, the memory must not
  H5AC_cache_config_t mdc;
  memset(&mdc, 0, sizeof mdc);
  mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (fapl >= 0 && H5Pget_mdc_config(fapl, &mdc) >= 0) {
    mdc.set_initial_size = 1;
    mdc.initial_size = 1 << 20;
    mdc.min_size = 1 << 18;
    mdc.max_size = 2 << 20;
    H5Pset_mdc_config(fapl, &mdc);
  }
  return fapl;
}

static jfile* of(hid_t file) {
  void* h = NULL;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &h) < 0) return NULL;
  return h;
}

int qwc_h5j_sync(hid_t file, int64_t* bytes) {
  jfile* f = of(file);
  if (!f) return fail(EIO);
  // the file as long as HDF5's end of allocation (it may not have written
  // the last bytes it allocated)
  if (f->eoa > f->eof) {
    if (f->full_after > 0 && (int64_t)f->eoa > f->full_after) return fail(ENOSPC);
    if (ftruncate(f->fd, (off_t)f->eoa) != 0) return fail(errno);
    f->eof = f->eoa;
  }
  if (fdatasync(f->fd) != 0) return fail(errno);
  *bytes = (int64_t)f->eof;
  return 0;
}

// the journal's header alone: generation gen protecting bytes
static int reset(int jfd, uint64_t gen, int64_t bytes) {
  unsigned char h[24];
  for (int i = 0; i < 4; i++) h[i] = (unsigned char)J_HEAD[i];  // the tag, no terminator
  memset(h + 4, 0, 4);
  put64(h + 8, gen);
  put64(h + 16, (uint64_t)bytes);
  if (ftruncate(jfd, 0) != 0 || write_all(jfd, h, sizeof h, 0, 1)) return fail(errno);
  return 0;
}

void qwc_h5j_discard(hid_t file) {
  jfile* f = of(file);
  if (f) f->discard = 1;
}

int qwc_h5j_protect(hid_t file, uint64_t gen, int64_t bytes) {
  jfile* f = of(file);
  if (!f || f->jfd < 0) return fail(EBADF);
  if (reset(f->jfd, gen, bytes)) return -1;
  f->protect = bytes;
  return 0;
}

int qwc_h5j_reset(const char* h5path, uint64_t gen, int64_t bytes) {
  char jp[1280];
  snprintf(jp, sizeof jp, "%s.journal", h5path);
  int jfd = open(jp, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
  if (jfd < 0) return fail(errno);
  int bad = reset(jfd, gen, bytes);
  bad |= close(jfd) != 0;
  return bad ? -1 : 0;
}

int qwc_h5j_undo(const char* h5path, uint64_t gen, int64_t bytes, char* err, size_t err_sz) {
  char jp[1280];
  snprintf(jp, sizeof jp, "%s.journal", h5path);
  int fd = open(h5path, O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    qwio_set_err(err, err_sz, "cannot open '%s': %s", h5path, strerror(errno));
    return -1;
  }
  struct stat st;
  if (fstat(fd, &st) != 0 || st.st_size < bytes) {
    qwio_set_err(err, err_sz, "'%s' is shorter (%lld bytes) than at its checkpoint (%lld)",
                 h5path, (long long)st.st_size, (long long)bytes);
    close(fd);
    return -1;
  }
  int jfd = open(jp, O_RDONLY | O_CLOEXEC);
  int64_t n = 0, cap = 0;
  int64_t(*ent)[3] = NULL;  // journal offset of the data, file offset, length
  unsigned char h[24];
  int bad = 0;
  if (jfd >= 0 && read(jfd, h, sizeof h) == (ssize_t)sizeof h && !memcmp(h, J_HEAD, 4) &&
      get64(h + 8) == gen && (int64_t)get64(h + 16) == bytes) {
    struct stat js;
    bad = fstat(jfd, &js) != 0;
    for (off_t at = (off_t)sizeof h; !bad && at + 24 <= js.st_size;) {
      unsigned char e[24];
      if (pread(jfd, e, sizeof e, at) != (ssize_t)sizeof e || memcmp(e, J_ENTRY, 4)) break;
      int64_t off = (int64_t)get64(e + 8), len = (int64_t)get64(e + 16);
      if (len < 0 || off < 0 || at + 24 + len > js.st_size) break;  // torn: nothing overwritten yet
      if (n == cap) {
        cap = cap ? 2 * cap : 64;
        void* p = realloc(ent, (size_t)cap * sizeof *ent);
        if (!p) {
          bad = 1;
          break;
        }
        ent = p;
      }
      ent[n][0] = at + 24;
      ent[n][1] = off;
      ent[n][2] = len;
      n++;
      at += 24 + len;
    }
  }
  // backwards: the oldest content of every byte wins
  for (int64_t i = n - 1; !bad && i >= 0; i--) {
    char buf[65536];
    for (int64_t d = 0; !bad && d < ent[i][2]; d += (int64_t)sizeof buf) {
      size_t k = (size_t)(ent[i][2] - d < (int64_t)sizeof buf ? ent[i][2] - d : (int64_t)sizeof buf);
      bad = pread(jfd, buf, k, (off_t)(ent[i][0] + d)) != (ssize_t)k ||
            write_all(fd, buf, k, (off_t)(ent[i][1] + d), 0);
    }
  }
  free(ent);
  if (jfd >= 0) close(jfd);
  if (!bad) bad = ftruncate(fd, (off_t)bytes) != 0 || fsync(fd) != 0;
  int e = errno;
  bad |= close(fd) != 0;
  if (bad) {
    qwio_set_err(err, err_sz, "cannot restore '%s' to its checkpoint: %s", h5path,
                 strerror(e ? e : EIO));
    return -1;
  }
  return 0;
}
