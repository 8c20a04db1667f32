// quadwind campaign: the results folder of a campaign (docs/campaigns.md).
// The runs arrive in run order (the executor's reorder window) and leave
// memory at once: a row of runs.csv and/or runs.h5, and their parameter
// point's running aggregate, written to aggregate.csv.part and
// aggregate.json.part as soon as the point's last seed is in. Every N runs or
// T seconds a checkpoint (DIR/checkpoint) records how many runs are done, the
// running aggregate and the length of every file, everything it counts on disk
// first; --resume starts from it, the files cut back to those lengths (runs.h5
// through its undo journal, h5journal.c). Without a checkpoint (a folder of an
// earlier build) --resume reads runs.csv back. When every run is in, the parts
// become aggregate.csv, then aggregate.json.
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "h5out.h"
#include "campaign_internal.h"

#define CKPT_RUNS 50000  // a checkpoint every this many runs
#define CKPT_SECONDS 10.0  // or seconds, whichever comes first

int qwc_hdf5_available(void) { return qwc_h5_available(); }

// DIR/name into buf (1200 bytes)
static void at(const qwc_results* k, const char* name, char* buf) {
  qwio_join(buf, 1200, k->dir, name);
}

static int64_t file_size(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 ? (int64_t)st.st_size : -1;
}

// a write failed: io_err names the file; -1
static int io_fail(qwc_results* k, const char* path) {
  if (!k->io_failed)
    snprintf(k->io_err, sizeof k->io_err, "cannot write '%s': %s", path,
             strerror(errno ? errno : EIO));
  k->io_failed = 1;
  return -1;
}

static double env_num(const char* name, double dflt) {
  const char* v = getenv(name);
  char* end = NULL;
  double x = v && *v ? strtod(v, &end) : 0.0;
  return v && *v && end && !*end && x > 0 ? x : dflt;
}

int qwc_results_init(qwc_results* k, const qwc_campaign* c, const char* dir, char* err,
                     size_t err_sz) {
  memset(k, 0, sizeof *k);
  k->c = c;
  size_t dl = strlen(dir);
  if (dl == 0 || dl >= sizeof k->dir) {
    if (dl == 0)
      qwio_set_err(err, err_sz, "the output folder's name is empty");
    else
      qwio_set_err(err, err_sz, "the output folder's name is %zu characters long; the most is %zu",
                   dl, sizeof k->dir - 1);
    return -2;
  }
  snprintf(k->dir, sizeof k->dir, "%s", dir);
  at(k, "runs.csv", k->runs_path);
  at(k, "runs.h5", k->h5_path);
  qwc_point_acc_reset(&k->acc);
  k->tq = NAN;
  k->tq_df = -1;
  k->ckpt_every = (int64_t)env_num("QUADWIND_CHECKPOINT_RUNS", CKPT_RUNS);
  k->ckpt_every_s = env_num("QUADWIND_CHECKPOINT_SECONDS", CKPT_SECONDS);
  k->line_sz = 65536;
  k->line = malloc(k->line_sz);
  if (!k->line) {
    qwio_set_err(err, err_sz, "out of memory");
    return -1;
  }
  return 0;
}

static void close_files(qwc_results* k) {
  if (k->runs) fclose(k->runs);
  if (k->agg_csv) fclose(k->agg_csv);
  if (k->agg_json) fclose(k->agg_json);
  k->runs = k->agg_csv = k->agg_json = NULL;
  qwc_h5_abort(k->h5);
  k->h5 = NULL;
}

void qwc_results_free(qwc_results* k) {
  close_files(k);
  if (k->locked) close(k->lock_fd);  // releases the lock; the file stays
  k->locked = 0;
  free(k->line);
  k->line = NULL;
}

// ---------------------------------------------------------------- one run

// run r (the next in run order) into the files (runs.csv unless it has the
// row already) and its point's aggregate
static int put(qwc_results* k, const qwc_rec* r, int csv) {
  const qwc_campaign* c = k->c;
  if (k->runs && csv) {
    size_t n = qwc_campaign_format_row(c, r, k->line, k->line_sz);
    if (fwrite(k->line, 1, n, k->runs) != n) return io_fail(k, k->runs_path);
  }
  if (k->h5 && qwc_h5_add(k->h5, r, k->io_err, sizeof k->io_err)) {
    k->io_failed = 1;
    return -1;
  }
  qwc_point_acc_add(&k->acc, r);
  if (r->diverged) k->ndiverged++;
  k->ndone++;
  if (k->ndone % c->seeds == 0) {
    qwc_campaign_agg_point(c, k->ndone / c->seeds - 1, &k->acc, k->agg_csv, k->agg_json, &k->tq,
                           &k->tq_df);
    qwc_point_acc_reset(&k->acc);
    char p[1200];
    if (ferror(k->agg_csv)) return at(k, "aggregate.csv.part", p), io_fail(k, p);
    if (ferror(k->agg_json)) return at(k, "aggregate.json.part", p), io_fail(k, p);
  }
  return 0;
}

// ---------------------------------------------------------------- the checkpoint

typedef struct ckpt {
  uint64_t fingerprint, gen;
  int format, complete;
  int64_t runs_done, diverged;
  int64_t csv_bytes, h5_bytes, aggc_bytes, aggj_bytes;
  qwc_point_acc acc;
} ckpt;

// the text of a checkpoint (doubles in C99 hex, which read back bit for bit)
static void ckpt_text(FILE* f, const ckpt* ck) {
  fprintf(f, "quadwind checkpoint 1\nfingerprint %016" PRIx64 "\ngeneration %" PRIu64
             "\nformat %d\ncomplete %d\nruns_done %" PRId64 "\ndiverged %" PRId64
             "\nruns.csv %" PRId64 "\nruns.h5 %" PRId64 "\naggregate.csv.part %" PRId64
             "\naggregate.json.part %" PRId64 "\n",
          ck->fingerprint, ck->gen, ck->format, ck->complete, ck->runs_done, ck->diverged,
          ck->csv_bytes, ck->h5_bytes, ck->aggc_bytes, ck->aggj_bytes);
  fprintf(f, "point %" PRId64 " %" PRId64 " %a %a\n", ck->acc.runs, ck->acc.diverged, ck->acc.tsum,
          ck->acc.tmin);
  for (int s = 0; s < QWC_NSTAT; s++)
    fprintf(f, "stat %d %" PRId64 " %a %a\n", s, ck->acc.st[s].n, ck->acc.st[s].mean,
            ck->acc.st[s].m2);
  fputs("end\n", f);
}

// DIR/checkpoint into ck; 0, or -1 if there is none or it is damaged
static int ckpt_read(const qwc_results* k, ckpt* ck) {
  char p[1200], line[256];
  at(k, "checkpoint", p);
  FILE* f = fopen(p, "r");
  if (!f) return -1;
  memset(ck, 0, sizeof *ck);
  int got = 0, ended = 0, magic = 0;
  while (fgets(line, sizeof line, f)) {
    char key[64];
    long long a = 0, b = 0;
    unsigned long long u = 0;
    int s = 0, n = 0;
    if (!strcmp(line, "quadwind checkpoint 1\n")) magic = 1;
    else if (!strcmp(line, "end\n")) ended = 1;
    else if (sscanf(line, "fingerprint %llx", &u) == 1) ck->fingerprint = u, got++;
    else if (sscanf(line, "generation %llu", &u) == 1) ck->gen = u, got++;
    else if (sscanf(line, "point %lld %lld %n", &a, &b, &n) == 2) {
      char* e = NULL;
      ck->acc.runs = a;
      ck->acc.diverged = b;
      ck->acc.tsum = strtod(line + n, &e);
      ck->acc.tmin = strtod(e, NULL);
      got++;
    } else if (sscanf(line, "stat %d %lld %n", &s, &a, &n) == 2 && s >= 0 && s < QWC_NSTAT) {
      char* e = NULL;
      ck->acc.st[s].n = a;
      ck->acc.st[s].mean = strtod(line + n, &e);
      ck->acc.st[s].m2 = strtod(e, NULL);
      got++;
    } else if (sscanf(line, "%63s %lld", key, &a) == 2) {
      if (!strcmp(key, "format")) ck->format = (int)a;
      else if (!strcmp(key, "complete")) ck->complete = (int)a;
      else if (!strcmp(key, "runs_done")) ck->runs_done = a;
      else if (!strcmp(key, "diverged")) ck->diverged = a;
      else if (!strcmp(key, "runs.csv")) ck->csv_bytes = a;
      else if (!strcmp(key, "runs.h5")) ck->h5_bytes = a;
      else if (!strcmp(key, "aggregate.csv.part")) ck->aggc_bytes = a;
      else if (!strcmp(key, "aggregate.json.part")) ck->aggj_bytes = a;
      else continue;
      got++;
    }
  }
  fclose(f);
  return magic && ended && got == 11 + QWC_NSTAT ? 0 : -1;
}

// an open file's buffered bytes on disk; 0 or -1
static int sync_file(FILE* f) { return fflush(f) != 0 || fdatasync(fileno(f)) != 0 ? -1 : 0; }

// write ck as DIR/checkpoint: a temporary, synced, renamed, the folder synced
static int ckpt_write(qwc_results* k, const ckpt* ck) {
  char p[1200], tmp[1210];
  at(k, "checkpoint", p);
  snprintf(tmp, sizeof tmp, "%s.tmp", p);
  FILE* f = fopen(tmp, "w");
  if (!f) return io_fail(k, tmp);
  ckpt_text(f, ck);
  int bad = ferror(f) != 0 || sync_file(f) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, p) != 0) {
    int e = errno;
    remove(tmp);
    errno = e;
    return io_fail(k, p);
  }
  int dfd = open(k->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)fsync(dfd);
    close(dfd);
  }
  return 0;
}

// a checkpoint of where the files are now: everything it counts on disk
// first, then the checkpoint, then runs.h5's journal starts again from it
static int checkpoint(qwc_results* k) {
  if (k->io_failed) return -1;
  char pc[1200], pj[1200];
  at(k, "aggregate.csv.part", pc);
  at(k, "aggregate.json.part", pj);
  if (k->runs && sync_file(k->runs)) return io_fail(k, k->runs_path);
  if (k->agg_csv && sync_file(k->agg_csv)) return io_fail(k, pc);
  if (k->agg_json && sync_file(k->agg_json)) return io_fail(k, pj);
  int64_t h5b = 0;
  if (k->h5 && qwc_h5_sync(k->h5, &h5b, k->io_err, sizeof k->io_err)) {
    k->io_failed = 1;
    return -1;
  }
  if (!k->h5 && (k->format & QWC_FMT_HDF5)) h5b = file_size(k->h5_path);
  ckpt ck;
  memset(&ck, 0, sizeof ck);
  ck.fingerprint = qwc_campaign_fingerprint(k->c);
  ck.gen = k->gen + 1;
  ck.format = k->format;
  ck.complete = k->tail_done;
  ck.runs_done = k->ndone;
  ck.diverged = k->ndiverged;
  ck.csv_bytes = (k->format & QWC_FMT_CSV) ? file_size(k->runs_path) : 0;
  ck.h5_bytes = h5b;
  ck.aggc_bytes = file_size(pc);
  ck.aggj_bytes = file_size(pj);
  ck.acc = k->acc;
  if (ck.csv_bytes < 0 || ck.h5_bytes < 0 || ck.aggc_bytes < 0 || ck.aggj_bytes < 0)
    return io_fail(k, k->dir);
  if (ckpt_write(k, &ck)) return -1;
  k->gen = ck.gen;
  int bad = 0;
  if (k->h5)
    bad = qwc_h5_protect(k->h5, ck.gen, h5b, k->io_err, sizeof k->io_err);
  else if (k->format & QWC_FMT_HDF5)
    bad = qwc_h5_journal_reset(k->h5_path, ck.gen, h5b, k->io_err, sizeof k->io_err);
  if (bad) {
    k->io_failed = 1;
    return -1;
  }
  k->ckpt_runs = k->ndone;
  k->ckpt_t = k->flush_t = qwio_now_s();
  k->ncheckpoints++;
  return 0;
}

// ---------------------------------------------------------------- as the campaign runs

int qwc_results_add(void* ctx, const qwc_rec* r) {
  qwc_results* k = ctx;
  if (k->io_failed) return -1;
  if (r->run != k->ndone) return 0;  // the executor hands every run once, in order
  int rc = put(k, r, 1);
  k->session++;
  k->steps += r->steps;
  if (rc == 0 && k->ndone - k->ckpt_runs >= k->ckpt_every) rc = checkpoint(k);
  return rc;
}

void qwc_results_tick(qwc_results* k) {
  if (k->io_failed || k->finished) return;
  double t0 = qwio_now_s();
  if (t0 - k->ckpt_t >= k->ckpt_every_s && k->ndone > k->ckpt_runs) {
    checkpoint(k);
  } else if (k->runs && t0 - k->flush_t >= 0.1) {
    if (fflush(k->runs) != 0) io_fail(k, k->runs_path);
    k->flush_t = t0;
  }
}

int qwc_results_close(qwc_results* k, char* err, size_t err_sz) {
  if (k->finished) return 0;
  int changed = k->ndone != k->ckpt_runs;
  if (!k->io_failed && k->h5) {
    // a whole HDF5 file, and a checkpoint that knows it
    int64_t b = 0;
    struct qwc_h5* h = k->h5;
    k->h5 = NULL;
    if (qwc_h5_close(h, &b, k->io_err, sizeof k->io_err)) k->io_failed = 1;
    changed = 1;
  }
  if (!k->io_failed && changed) checkpoint(k);
  int bad = k->io_failed;
  if (k->runs && fclose(k->runs) != 0 && !bad) bad = io_fail(k, k->runs_path);
  char p[1200];
  if (k->agg_csv && fclose(k->agg_csv) != 0 && !bad)
    bad = (at(k, "aggregate.csv.part", p), io_fail(k, p));
  if (k->agg_json && fclose(k->agg_json) != 0 && !bad)
    bad = (at(k, "aggregate.json.part", p), io_fail(k, p));
  k->runs = k->agg_csv = k->agg_json = NULL;
  qwc_h5_abort(k->h5);
  k->h5 = NULL;
  if (bad) {
    qwio_set_err(err, err_sz, "%s", k->io_err);
    return -1;
  }
  return 0;
}

// aggregate.csv and aggregate.json: the parts complete and in a checkpoint,
// then aggregate.csv.part renamed, then aggregate.json.part. aggregate.json is
// the mark of a finished campaign: where it is, aggregate.csv is too, and of
// the same runs; a kill between the two renames leaves aggregate.csv alone
// (and --resume finishes the job)
int qwc_results_finish(qwc_results* k, char* err, size_t err_sz) {
  if (k->finished) return 0;
  char pc[1200], pj[1200], fc[1200], fj[1200];
  at(k, "aggregate.csv.part", pc);
  at(k, "aggregate.json.part", pj);
  at(k, "aggregate.csv", fc);
  at(k, "aggregate.json", fj);
  int bad = 0;
  if (!k->tail_done) {
    FILE* f = fopen(pj, "a");
    if (!f) {
      bad = io_fail(k, pj);
    } else {
      qwc_campaign_agg_end(k->c, f);
      bad = ferror(f) != 0 || sync_file(f) != 0;
      bad |= fclose(f) != 0;
      if (bad) io_fail(k, pj);
    }
    if (!bad) {
      k->tail_done = 1;
      bad = checkpoint(k) != 0;
    }
  }
  if (!bad && qwio_exists(pc) && rename(pc, fc) != 0) bad = io_fail(k, fc);
  if (!bad && rename(pj, fj) != 0) bad = io_fail(k, fj);
  if (!bad && (k->format & QWC_FMT_HDF5)) {
    char jp[1220];
    snprintf(jp, sizeof jp, "%s.journal", k->h5_path);
    remove(jp);  // the file is whole: nothing to undo
  }
  if (bad) {
    qwio_set_err(err, err_sz, "cannot write the aggregates in '%s': %s", k->dir, k->io_err);
    return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- starting and resuming

// the fingerprint in DIR/campaign.json; 0 if none
static uint64_t read_fingerprint(const char* path) {
  json_t* man = qwio_json_load(path, NULL, 0);
  char hex[24];
  uint64_t fp = 0;
  if (man && qwio_json_string(man, "fingerprint", hex, sizeof hex) == 0)
    fp = strtoull(hex, NULL, 16);
  json_decref(man);
  return fp;
}

// a row of runs.csv (io's CSV reader) into r; 0, or -1 if damaged or of another campaign
static int parse_row(const qwc_campaign* c, const qwio_csv_row* row, qwc_rec* r) {
  return qwc_campaign_parse_row(c, (const char* const*)row->f, row->n, r);
}

// ---------------------------------------------------------------- the lock

// DIR/.lock: an advisory lock (fcntl) held until qwc_results_free, so that two
// campaigns never share a folder; the file holds the holder's pid. 0, or 2
// with a message naming the holder
static int lock_dir(qwc_results* k, char* err, size_t err_sz) {
  char p[1200];
  qwio_join(p, sizeof p, k->dir, ".lock");
  int fd = open(p, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    qwio_set_err(err, err_sz, "cannot open the lock file '%s': %s", p, strerror(errno));
    return 2;
  }
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;  // l_start = l_len = 0: the whole file
  if (fcntl(fd, F_SETLK, &fl) != 0) {
    int e = errno, busy = e == EACCES || e == EAGAIN;
    char pid[32] = "";
    ssize_t n = busy ? pread(fd, pid, sizeof pid - 1, 0) : -1;
    pid[n > 0 ? n : 0] = '\0';
    pid[strcspn(pid, "\n")] = '\0';
    close(fd);
    if (busy)
      qwio_set_err(err, err_sz, "'%s' is in use by another campaign (pid %s, lock file %s): "
                   "wait for it to end, or use another --out", k->dir, pid[0] ? pid : "unknown", p);
    else
      qwio_set_err(err, err_sz, "cannot lock '%s': %s", p, strerror(e));
    return 2;
  }
  char pid[32];
  int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)n, 0) != n) {
    qwio_set_err(err, err_sz, "cannot write the lock file '%s': %s", p, strerror(errno));
    close(fd);
    return 2;
  }
  k->lock_fd = fd;
  k->locked = 1;
  return 0;
}

// the files of this invocation opened for appending; the aggregate parts
// fresh (with their headers) if fresh
static int open_files(qwc_results* k, int fresh) {
  char pc[1200], pj[1200];
  at(k, "aggregate.csv.part", pc);
  at(k, "aggregate.json.part", pj);
  if (k->format & QWC_FMT_CSV) {
    k->runs = fopen(k->runs_path, fresh ? "w" : "a");
    if (!k->runs) return io_fail(k, k->runs_path);
    setvbuf(k->runs, NULL, _IOFBF, 1 << 18);
    if (fresh && qwc_campaign_runs_header(k->c, k->runs)) return io_fail(k, k->runs_path);
  }
  k->agg_csv = fopen(pc, fresh ? "w" : "a");
  if (!k->agg_csv) return io_fail(k, pc);
  k->agg_json = fopen(pj, fresh ? "w" : "a");
  if (!k->agg_json) return io_fail(k, pj);
  if (fresh) qwc_campaign_agg_begin(k->c, k->agg_csv, k->agg_json);
  return 0;
}

// remove the files of the folder named in names, in that order
static void remove_all(const qwc_results* k, const char* const* names, size_t n) {
  char p[1200];
  for (size_t i = 0; i < n; i++) {
    at(k, names[i], p);
    remove(p);
  }
}

// the temporaries a killed invocation may have left
static void remove_tmp(const qwc_results* k) {
  static const char* const tmp[] = {"checkpoint.tmp", "aggregate.json.tmp", "aggregate.csv.tmp",
                                    "runs.csv.tmp", "campaign.json.tmp", "base.cfg.tmp"};
  remove_all(k, tmp, sizeof tmp / sizeof tmp[0]);
}

// aggregates exist only for a finished campaign: aggregate.json (the mark)
// goes first; and nothing that refers to other files (the checkpoint) stays
static void remove_results(const qwc_results* k) {
  static const char* const old[] = {"checkpoint", "aggregate.json", "aggregate.csv",
                                    "aggregate.json.part", "aggregate.csv.part"};
  remove_all(k, old, sizeof old / sizeof old[0]);
  remove_tmp(k);
}

typedef struct writer {
  const qwc_results* k;
  int what;
} writer;

static int write_part(const void* arg, FILE* f) {
  const writer* w = arg;
  return w->what ? qwc_campaign_write_base(w->k->c, f) : qwc_campaign_write_manifest(w->k->c, f);
}

// a new campaign: campaign.json, base.cfg, the files of k->format, a first checkpoint
static int start(qwc_results* k, char* err, size_t err_sz) {
  remove_results(k);
  char jp[1220];
  snprintf(jp, sizeof jp, "%s.journal", k->h5_path);
  if (!(k->format & QWC_FMT_CSV)) remove(k->runs_path);
  if (!(k->format & QWC_FMT_HDF5)) remove(k->h5_path), remove(jp);
  char p[1200];
  writer w = {k, 0};
  at(k, "campaign.json", p);
  if (qwio_write_atomic(p, write_part, &w, err, err_sz)) return 2;
  w.what = 1;
  at(k, "base.cfg", p);
  if (qwio_write_atomic(p, write_part, &w, err, err_sz)) return 2;
  if (open_files(k, 1)) {
    qwio_set_err(err, err_sz, "%s", k->io_err);
    return 2;
  }
  if ((k->format & QWC_FMT_HDF5) &&
      !(k->h5 = qwc_h5_create(k->c, k->h5_path, err, err_sz)))
    return 2;
  if (checkpoint(k)) {
    qwio_set_err(err, err_sz, "%s", k->io_err);
    return 1;
  }
  return 0;
}

// cut path back to bytes (it must be at least that long); 0 or -1
static int cut(const char* path, int64_t bytes) {
  int64_t n = file_size(path);
  if (n < bytes) return -1;
  return n == bytes || truncate(path, (off_t)bytes) == 0 ? 0 : -1;
}

// the files are at least as long as ck says (a checkpoint whose files were
// lost in a power cut, or changed by hand, is not used)
static int ckpt_usable(const qwc_results* k, const ckpt* ck) {
  char pc[1200], pj[1200], fc[1200], fj[1200];
  at(k, "aggregate.csv.part", pc);
  at(k, "aggregate.json.part", pj);
  at(k, "aggregate.csv", fc);
  at(k, "aggregate.json", fj);
  if (ck->fingerprint != qwc_campaign_fingerprint(k->c) || ck->format < 1 || ck->format > 3 ||
      ck->runs_done < 0 || ck->runs_done > qwc_campaign_runs(k->c) ||
      ck->runs_done != ck->acc.runs + ck->runs_done / k->c->seeds * k->c->seeds)
    return 0;
  if ((ck->format & QWC_FMT_CSV) && file_size(k->runs_path) < ck->csv_bytes) return 0;
  if ((ck->format & QWC_FMT_HDF5) && file_size(k->h5_path) < ck->h5_bytes) return 0;
  // a finished campaign has aggregate.csv and aggregate.json for the parts
  // (and a finish cut between its renames, aggregate.csv and aggregate.json.part)
  if (file_size(pj) < ck->aggj_bytes && !(ck->complete && file_size(fj) == ck->aggj_bytes))
    return 0;
  if (file_size(pc) < ck->aggc_bytes && !(ck->complete && file_size(fc) == ck->aggc_bytes))
    return 0;
  return 1;
}

// the line number of byte off of path (for a message)
static long long line_at(const char* path, int64_t off) {
  FILE* f = fopen(path, "r");
  long long n = 1;
  int ch;
  for (int64_t i = 0; f && i < off && (ch = getc(f)) != EOF; i++) n += ch == '\n';
  if (f) fclose(f);
  return n;
}

// the whole rows runs.csv has past its checkpoint (at byte from), in run
// order from ndone: into runs.h5 and the aggregates; the file cut after the
// last of them (a row cut short by a kill is flown again). 0; 2 (err)
static int reread_tail(qwc_results* k, int64_t from, char* err, size_t err_sz) {
  qwio_csv_reader rd;
  if (qwio_csv_open(&rd, k->runs_path, err, err_sz)) return 1;
  if (qwio_csv_seek(&rd, from, 0)) {
    qwio_set_err(err, err_sz, "cannot read '%s': %s", k->runs_path, strerror(errno));
    qwio_csv_close(&rd);
    return 1;
  }
  int64_t good = from;
  int rc = 0, got;
  while ((got = qwio_csv_next(&rd, err, err_sz)) > 0 && rd.row.whole) {
    qwc_rec r;
    if (parse_row(k->c, &rd.row, &r) || r.run != k->ndone) {
      qwio_set_err(err, err_sz, "%s:%lld: this row is damaged or belongs to another campaign",
                   k->runs_path, line_at(k->runs_path, rd.row.offset));
      rc = 2;
      break;
    }
    if (put(k, &r, 0)) {
      qwio_set_err(err, err_sz, "%s", k->io_err);
      rc = 1;
      break;
    }
    good = rd.row.end;
  }
  if (got < 0) rc = 1;
  qwio_csv_close(&rd);
  if (rc == 0 && fflush(k->runs) == 0 && cut(k->runs_path, good)) {
    qwio_set_err(err, err_sz, "cannot truncate '%s': %s", k->runs_path, strerror(errno));
    rc = 1;
  }
  return rc;
}

// --resume from the checkpoint ck: the files cut back to it
static int resume_ckpt(qwc_results* k, const ckpt* ck, char* err, size_t err_sz) {
  char pc[1200], pj[1200], fc[1200], fj[1200];
  at(k, "aggregate.csv.part", pc);
  at(k, "aggregate.json.part", pj);
  at(k, "aggregate.csv", fc);
  at(k, "aggregate.json", fj);
  k->format = ck->format;
  k->ndone = k->nresumed = k->ckpt_runs = ck->runs_done;
  k->ndiverged = ck->diverged;
  k->acc = ck->acc;
  k->gen = ck->gen;
  k->tail_done = ck->complete;
  k->ckpt_t = k->flush_t = qwio_now_s();
  remove_tmp(k);
  if (ck->complete && qwio_exists(fj) && qwio_exists(fc)) {
    k->finished = 1;  // nothing to fly, nothing to write
    return 0;
  }
  if (ck->complete) {
    // a finish cut short: the parts as they were, the renames done again
    if (!qwio_exists(pc) && rename(fc, pc) != 0) {
      qwio_set_err(err, err_sz, "cannot rename '%s': %s", fc, strerror(errno));
      return 1;
    }
  } else {
    remove(fj);
    remove(fc);
  }
  // (runs.csv's rows past the checkpoint are read again below)
  if (((k->format & QWC_FMT_CSV) && ck->complete && cut(k->runs_path, ck->csv_bytes)) ||
      cut(pc, ck->aggc_bytes) || cut(pj, ck->aggj_bytes)) {
    qwio_set_err(err, err_sz, "cannot cut the files of '%s' back to their checkpoint: %s", k->dir,
                 strerror(errno));
    return 1;
  }
  if (ck->complete) return 0;  // runs.h5 was closed whole before the last checkpoint
  if (open_files(k, 0)) {
    qwio_set_err(err, err_sz, "%s", k->io_err);
    return 1;
  }
  if ((k->format & QWC_FMT_HDF5) &&
      !(k->h5 = qwc_h5_reopen(k->c, k->h5_path, ck->gen, ck->h5_bytes, ck->runs_done, err, err_sz)))
    return 1;
  if (k->format & QWC_FMT_CSV) {
    int rc = reread_tail(k, ck->csv_bytes, err, err_sz);
    if (rc) return rc;
    k->nresumed = k->ndone;
  }
  return 0;
}

// reading runs.csv back without a checkpoint
typedef struct reread {
  qwio_csv_reader rd;
  int64_t* off;  // rows out of run order (an earlier build's folder): where each run is
} reread;

// the row just read into r; 0, or -1 (err)
static int row_of(qwc_results* k, const reread* rr, qwc_rec* r, char* err, size_t err_sz) {
  if (parse_row(k->c, &rr->rd.row, r) == 0) return 0;
  qwio_set_err(err, err_sz, "%s:%ld: this row is damaged or belongs to another campaign",
               rr->rd.path, rr->rd.row.line);
  return -1;
}

// a row out of run order: remember where it is (the first of each run)
static int keep_offset(qwc_results* k, reread* rr, const qwc_rec* r, char* err, size_t err_sz) {
  int64_t runs = qwc_campaign_runs(k->c);
  if (!rr->off) {
    rr->off = malloc((size_t)runs * sizeof *rr->off);
    if (!rr->off) {
      qwio_set_err(err, err_sz, "out of memory for the rows of '%s'", rr->rd.path);
      return -1;
    }
    for (int64_t i = 0; i < runs; i++) rr->off[i] = -1;
  }
  if (rr->off[r->run] < 0) rr->off[r->run] = rr->rd.row.offset;
  return 0;
}

// the rows kept out of order, in run order from ndone on, as far as they follow
static int put_kept(qwc_results* k, reread* rr, char* err, size_t err_sz) {
  int64_t runs = qwc_campaign_runs(k->c);
  while (rr->off && k->ndone < runs && rr->off[k->ndone] >= 0) {
    qwc_rec r;
    if (qwio_csv_seek(&rr->rd, rr->off[k->ndone], 0) || qwio_csv_next(&rr->rd, err, err_sz) <= 0) {
      qwio_set_err(err, err_sz, "cannot read '%s': %s", rr->rd.path, strerror(errno));
      return -1;
    }
    if (parse_row(k->c, &rr->rd.row, &r) || put(k, &r, 1)) {
      qwio_set_err(err, err_sz, "%s", k->io_failed ? k->io_err : "cannot read the rows again");
      return -1;
    }
  }
  return 0;
}

// the runs of runs.csv from the first on, in run order, into the new files:
// rows in run order go straight through; from the first out of order on (a
// folder of an earlier build, whose rows came as runs finished), where each
// run's row is, and then those rows in run order. A repeated run keeps its
// first row; a last row cut short is dropped; the first run missing ends it.
// 0, or -1 (err); *lines: the lines read
static int reread_rows(qwc_results* k, reread* rr, long* lines, char* err, size_t err_sz) {
  int got;
  while ((got = qwio_csv_next(&rr->rd, err, err_sz)) > 0) {
    const qwio_csv_row* row = &rr->rd.row;
    *lines = row->line;
    if (!row->whole) break;  // cut short by a kill: run again
    if (row->line == 1) {
      if (!qwc_campaign_header_is(k->c, (const char* const*)row->f, row->n)) {
        qwio_set_err(err, err_sz, "%s:1: the columns are not those of this campaign", rr->rd.path);
        return -1;
      }
      continue;
    }
    qwc_rec r;
    if (row_of(k, rr, &r, err, err_sz)) return -1;
    if (!rr->off && r.run == k->ndone) {
      if (put(k, &r, 1)) return -1;
      continue;
    }
    if (r.run < k->ndone) continue;  // a repeat
    if (keep_offset(k, rr, &r, err, err_sz)) return -1;
  }
  if (got < 0) return -1;
  return put_kept(k, rr, err, err_sz);
}

// --resume without a checkpoint: runs.csv read back, from the first run on as
// far as the runs follow each other, into a new runs.csv (and runs.h5, and
// aggregate parts); a half-written last row dropped. 0; 2 bad input; 1 (err)
static int resume_reparse(qwc_results* k, char* err, size_t err_sz) {
  remove_results(k);
  reread rr;
  memset(&rr, 0, sizeof rr);
  char keep[1200];
  memcpy(keep, k->runs_path, sizeof keep);
  if (qwio_csv_open(&rr.rd, keep, err, err_sz)) return 2;
  char tmp[1210];
  snprintf(tmp, sizeof tmp, "%s.tmp", k->runs_path);
  // the rows go to runs.csv.tmp, renamed onto runs.csv once read
  snprintf(k->runs_path, sizeof k->runs_path, "%s", tmp);
  int rc = open_files(k, 1) ? (qwio_set_err(err, err_sz, "%s", k->io_err), 1) : 0;
  if (rc == 0 && (k->format & QWC_FMT_HDF5) &&
      !(k->h5 = qwc_h5_create(k->c, k->h5_path, err, err_sz)))
    rc = 1;
  long lines = 0;
  if (rc == 0 && reread_rows(k, &rr, &lines, err, err_sz)) rc = k->io_failed ? 1 : 2;
  if (rc == 0 && lines == 0) {
    qwio_set_err(err, err_sz, "%s is empty", keep);
    rc = 2;
  }
  memcpy(k->runs_path, keep, sizeof keep);
  qwio_csv_close(&rr.rd);
  free(rr.off);
  if (rc == 0 && (fflush(k->runs) != 0 || rename(tmp, k->runs_path) != 0)) {
    qwio_set_err(err, err_sz, "cannot write '%s': %s", k->runs_path, strerror(errno));
    rc = 1;
  }
  if (rc) {
    close_files(k);
    remove(tmp);
    return rc;
  }
  k->nresumed = k->ndone;
  k->session = 0;
  if (checkpoint(k)) {
    qwio_set_err(err, err_sz, "%s", k->io_err);
    return 1;
  }
  return 0;
}

int qwc_results_open(qwc_results* k, int resume, int force, int format, char* err,
                     size_t err_sz) {
  const qwc_campaign* c = k->c;
  const char* dir = k->dir;
  char p[1200];
  // the folder (a missing or unwritable one is bad input, exit 2, before any
  // run), then its lock, then what it holds
  if (qwio_mkdir_p(dir, err, err_sz)) return 2;
  if (!k->locked && lock_dir(k, err, err_sz)) return 2;
  at(k, "checkpoint", p);
  int have_csv = qwio_exists(k->runs_path), have_h5 = qwio_exists(k->h5_path);
  int have = have_csv || have_h5 || qwio_exists(p);
  if (have && !resume && !force) {
    qwio_set_err(err, err_sz, "'%s' holds a campaign already (%s): add --resume to continue it "
                 "or --force to start over", dir, have_csv ? "runs.csv" : have_h5 ? "runs.h5" : "checkpoint");
    return 2;
  }
  if (!(have && resume)) {
    k->format = format ? format : QWC_FMT_CSV;
    return start(k, err, err_sz);
  }
  qwio_join(p, sizeof p, dir, "campaign.json");
  uint64_t fp = read_fingerprint(p);
  if (fp != qwc_campaign_fingerprint(c)) {
    qwio_set_err(err, err_sz, "'%s' holds %s (campaign.json fingerprint %016llx, this campaign "
                 "%016llx): not resuming; use another --out, or --force without --resume to "
                 "start over", dir, fp ? "a different campaign" : "no campaign.json",
                 (unsigned long long)fp, (unsigned long long)qwc_campaign_fingerprint(c));
    return 2;
  }
  ckpt ck;
  int usable = ckpt_read(k, &ck) == 0 && ckpt_usable(k, &ck);
  int theirs = usable ? ck.format : (have_csv ? QWC_FMT_CSV : 0) | (have_h5 ? QWC_FMT_HDF5 : 0);
  static const char* const names[4] = {"", "csv", "hdf5", "both"};
  if (format && theirs && format != theirs) {
    qwio_set_err(err, err_sz, "'%s' holds a campaign written as --format %s: resume it with "
                 "--format %s, or without --format", dir, names[theirs], names[theirs]);
    return 2;
  }
  k->format = theirs ? theirs : format ? format : QWC_FMT_CSV;
  if ((k->format & QWC_FMT_HDF5) && !qwc_h5_available()) {
    qwio_set_err(err, err_sz, "'%s' holds runs.h5, and this quadwind was built without HDF5", dir);
    return 2;
  }
  if (usable) return resume_ckpt(k, &ck, err, err_sz);
  if (k->format & QWC_FMT_CSV) return resume_reparse(k, err, err_sz);
  // runs.h5 alone and no checkpoint to return to: every run again
  k->restarted = 1;
  return start(k, err, err_sz);
}
