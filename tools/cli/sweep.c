// `quadwind sweep`: run a campaign file, write runs.csv as runs finish, and
// aggregate.csv / aggregate.json at the end; --resume picks an interrupted
// campaign up from runs.csv. See docs/campaigns.md.
#include "sweep.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "runner.h"

static const char* const usage_sweep =
    "usage: quadwind sweep FILE [--jobs N] [--out DIR] [--resume] [--force] [--dry-run]\n"
    "\n"
    "Runs the campaign in FILE (docs/campaigns.md): every parameter point of its\n"
    "sweeps, each with its number of seeds, statistics only. Writes DIR/runs.csv\n"
    "(one row per run, written as each finishes), DIR/aggregate.csv and\n"
    "DIR/aggregate.json (mean, std and 95% confidence interval over the seeds of\n"
    "each statistic, and the diverged share, per parameter point), DIR/campaign.json\n"
    "and DIR/base.cfg.\n"
    "  --jobs N     worker threads (default: all cores; under MPI, the cores of each\n"
    "               machine shared among its ranks)\n"
    "  --out DIR    output folder (default results/sweep/NAME)\n"
    "  --resume     continue the campaign in DIR from its runs.csv\n"
    "  --force      allow more than 100000 runs, and start over in a DIR that holds\n"
    "               a campaign\n"
    "  --dry-run    check FILE, print the number of runs, fly nothing\n"
    "Exit codes: 0 done (diverged runs are results, not errors), 1 cannot write the\n"
    "results, 2 bad input, 130/143 stopped by SIGINT/SIGTERM (continue with --resume).\n"
    "Under mpirun (MPI build), the runs are shared among the ranks.\n";

// set by the signal handler: the signal number
static atomic_int g_stop;

static void on_signal(int sig) { atomic_store(&g_stop, sig); }

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct opts {
  const char* file;
  const char* out;
  int jobs;
  int resume, force, dry;
} opts;

static int parse_opts(int argc, char** argv, opts* o, int say) {
  memset(o, 0, sizeof *o);
  for (int i = 2; i < argc; i++) {
    const char* s = argv[i];
    if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
      if (say) fputs(usage_sweep, stdout);
      return 1;
    } else if (!strcmp(s, "--jobs") || !strcmp(s, "-j")) {
      char* end = NULL;
      long v = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : 0;
      if (i + 1 >= argc || *end || v < 1 || v > 4096) {
        if (say) fprintf(stderr, "quadwind sweep: --jobs needs a whole number from 1 to 4096\n");
        return -1;
      }
      o->jobs = (int)v;
      i++;
    } else if (!strcmp(s, "--out")) {
      if (i + 1 >= argc) {
        if (say) fprintf(stderr, "quadwind sweep: --out needs a folder\n");
        return -1;
      }
      o->out = argv[++i];
    } else if (!strcmp(s, "--resume")) {
      o->resume = 1;
    } else if (!strcmp(s, "--force")) {
      o->force = 1;
    } else if (!strcmp(s, "--dry-run")) {
      o->dry = 1;
    } else if (s[0] != '-' && !o->file) {
      o->file = s;
    } else {
      if (say)
        fprintf(stderr, "quadwind sweep: unexpected argument '%s' (see quadwind sweep --help)\n", s);
      return -1;
    }
  }
  if (!o->file) {
    if (say) fprintf(stderr, "quadwind sweep: a campaign FILE is needed (see quadwind sweep --help)\n");
    return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- files

static void join(char* buf, size_t sz, const char* dir, const char* name) {
  snprintf(buf, sz, "%s/%s", dir, name);
}

static int exists(const char* path) {
  struct stat st;
  return stat(path, &st) == 0;
}

typedef int (*writer_fn)(const qwc_campaign* c, const void* arg, FILE* f);

// write dir/name through name.tmp and a rename
static int write_atomic(const char* dir, const char* name, const qwc_campaign* c, writer_fn fn,
                        const void* arg, char* err, size_t err_sz) {
  char tmp[1200], fin[1200];
  snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir, name);
  join(fin, sizeof fin, dir, name);
  FILE* f = fopen(tmp, "w");
  if (!f) {
    snprintf(err, err_sz, "cannot write '%s': %s", tmp, strerror(errno));
    return -1;
  }
  int bad = fn(c, arg, f) != 0;
  bad |= ferror(f) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, fin) != 0) {
    snprintf(err, err_sz, "cannot write '%s': %s", fin, strerror(errno ? errno : EIO));
    remove(tmp);
    return -1;
  }
  return 0;
}

static int w_manifest(const qwc_campaign* c, const void* arg, FILE* f) {
  (void)arg;
  return qwc_campaign_write_manifest(c, f);
}
static int w_base(const qwc_campaign* c, const void* arg, FILE* f) {
  (void)arg;
  return qwc_campaign_write_base(c, f);
}
static int w_header(const qwc_campaign* c, const void* arg, FILE* f) {
  (void)arg;
  return qwc_campaign_runs_header(c, f);
}

typedef struct sorted_arg {
  const qwc_rec* recs;
  char* line;
  size_t line_sz;
} sorted_arg;

static int w_sorted(const qwc_campaign* c, const void* arg, FILE* f) {
  const sorted_arg* a = arg;
  if (qwc_campaign_runs_header(c, f)) return -1;
  int64_t n = qwc_campaign_runs(c);
  for (int64_t i = 0; i < n; i++) {
    size_t k = qwc_campaign_format_row(c, &a->recs[i], a->line, a->line_sz);
    if (fwrite(a->line, 1, k, f) != k) return -1;
  }
  return 0;
}

// aggregate.csv and aggregate.json together: both from the same pass
static int write_aggregates(const char* dir, const qwc_campaign* c, const qwc_rec* recs,
                            char* err, size_t err_sz) {
  char tc[1200], tj[1200], fc[1200], fj[1200];
  snprintf(tc, sizeof tc, "%s/aggregate.csv.tmp", dir);
  snprintf(tj, sizeof tj, "%s/aggregate.json.tmp", dir);
  join(fc, sizeof fc, dir, "aggregate.csv");
  join(fj, sizeof fj, dir, "aggregate.json");
  FILE* a = fopen(tc, "w");
  FILE* b = a ? fopen(tj, "w") : NULL;
  if (!a || !b) {
    snprintf(err, err_sz, "cannot write '%s': %s", a ? tj : tc, strerror(errno));
    if (a) fclose(a);
    return -1;
  }
  int bad = qwc_campaign_write_aggregate(c, recs, a, b) != 0;
  bad |= fclose(a) != 0;
  bad |= fclose(b) != 0;
  if (bad || rename(tc, fc) != 0 || rename(tj, fj) != 0) {
    snprintf(err, err_sz, "cannot write the aggregates in '%s': %s", dir,
             strerror(errno ? errno : EIO));
    remove(tc);
    remove(tj);
    return -1;
  }
  return 0;
}

// the fingerprint in DIR/campaign.json; 0 if none
static uint64_t read_fingerprint(const char* path) {
  FILE* f = fopen(path, "r");
  if (!f) return 0;
  char line[512];
  uint64_t fp = 0;
  while (fgets(line, sizeof line, f)) {
    const char* p = strstr(line, "\"fingerprint\": \"");
    if (p) {
      fp = strtoull(p + 16, NULL, 16);
      break;
    }
  }
  fclose(f);
  return fp;
}

// ---------------------------------------------------------------- the collector (rank 0)

typedef struct coll {
  const qwc_campaign* c;
  qwc_rec* recs;      // one per run, indexed by run
  uint8_t* done;      // bitmap
  int64_t ndone;      // runs with a record (earlier invocations + this one)
  int64_t nresumed;   // from runs.csv at the start
  int64_t ndiverged;
  FILE* runs;         // runs.csv, appending
  char* line;
  size_t line_sz;
  int io_failed;
  char io_err[512];
  const char* runs_path;
  // progress
  int tty;
  double t0;
  int64_t session;    // finished in this invocation
  uint64_t steps;
  int shown;
} coll;

static int on_rec(void* ctx, const qwc_rec* r) {
  coll* k = ctx;
  if (r->run < 0 || r->run >= qwc_campaign_runs(k->c)) return 0;
  if (k->done[r->run >> 3] & (1u << (r->run & 7))) return 0;
  k->recs[r->run] = *r;
  k->done[r->run >> 3] |= (uint8_t)(1u << (r->run & 7));
  k->ndone++;
  k->session++;
  k->steps += r->steps;
  if (r->diverged) k->ndiverged++;
  size_t n = qwc_campaign_format_row(k->c, r, k->line, k->line_sz);
  if (fwrite(k->line, 1, n, k->runs) != n || fflush(k->runs) != 0) {
    snprintf(k->io_err, sizeof k->io_err, "cannot write '%s': %s", k->runs_path, strerror(errno));
    k->io_failed = 1;
    return -1;
  }
  return 0;
}

static void fmt_hms(char* buf, size_t sz, double s) {
  if (!isfinite(s) || s < 0) {
    snprintf(buf, sz, "--:--");
    return;
  }
  long t = (long)(s + 0.5);
  if (t >= 3600)
    snprintf(buf, sz, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    snprintf(buf, sz, "%ld:%02ld", t / 60, t % 60);
}

static void progress(coll* k, int final) {
  if (!k->tty) return;
  double el = now_s() - k->t0;
  int64_t total = qwc_campaign_runs(k->c);
  double rate = el > 0 ? (double)k->session / el : 0.0;
  double left = rate > 0 ? (double)(total - k->ndone) / rate : NAN;
  char eta[32], ela[32];
  fmt_hms(eta, sizeof eta, left);
  fmt_hms(ela, sizeof ela, el);
  fprintf(stderr, "\r  %lld/%lld runs (%.0f%%)  %.1f runs/s  %.3g vehicle-steps/s  elapsed %s  ETA %s   ",
          (long long)k->ndone, (long long)total, total ? 100.0 * (double)k->ndone / (double)total : 100.0,
          rate, el > 0 ? (double)k->steps / el : 0.0, ela, final ? "0:00" : eta);
  if (final) fputc('\n', stderr);
  fflush(stderr);
  k->shown = 1;
}

static void on_tick(void* ctx) { progress(ctx, 0); }

// read DIR/runs.csv into k; truncates a half-written last row. 0, or -1 (err)
static int load_runs(coll* k, const char* path, char* err, size_t err_sz) {
  const qwc_campaign* c = k->c;
  FILE* f = fopen(path, "r");
  if (!f) {
    snprintf(err, err_sz, "cannot read '%s': %s", path, strerror(errno));
    return -1;
  }
  char* hdr = NULL;
  size_t hlen = 0;
  FILE* hm = open_memstream(&hdr, &hlen);
  if (!hm) {
    fclose(f);
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  qwc_campaign_runs_header(c, hm);
  fclose(hm);
  char* line = NULL;
  size_t cap = 0;
  ssize_t len;
  long long lineno = 0;
  off_t good = 0;
  int rc = 0;
  char prefix[16384];
  int64_t runs = qwc_campaign_runs(c);
  while ((len = getline(&line, &cap, f)) > 0) {
    lineno++;
    if (line[len - 1] != '\n') break;  // cut short by a kill: run again
    if (lineno == 1) {
      if (strcmp(line, hdr) != 0) {
        snprintf(err, err_sz, "%s:1: the columns are not those of this campaign", path);
        rc = -1;
        break;
      }
      good += len;
      continue;
    }
    char* end = NULL;
    long long run = strtoll(line, &end, 10);
    qwc_rec r;
    memset(&r, 0, sizeof r);
    size_t pl = 0;
    int ok = end != line && *end == ',' && run >= 0 && run < runs;
    if (ok) {
      pl = qwc_campaign_row_prefix(c, run, prefix, sizeof prefix);
      ok = strncmp(line, prefix, pl) == 0 && qwc_campaign_parse_row_tail(c, line + pl, &r) == 0;
    }
    if (!ok) {
      snprintf(err, err_sz, "%s:%lld: this row is damaged or belongs to another campaign", path,
               lineno);
      rc = -1;
      break;
    }
    r.run = run;
    r.steps = 0;
    good += len;
    if (k->done[run >> 3] & (1u << (run & 7))) continue;  // a repeat: keep the first
    k->recs[run] = r;
    k->done[run >> 3] |= (uint8_t)(1u << (run & 7));
    k->ndone++;
    if (r.diverged) k->ndiverged++;
  }
  free(line);
  free(hdr);
  fclose(f);
  if (rc == 0 && lineno == 0) {
    snprintf(err, err_sz, "%s is empty", path);
    rc = -1;
  }
  if (rc == 0) {
    struct stat st;
    if (stat(path, &st) == 0 && st.st_size > good && truncate(path, good) != 0) {
      snprintf(err, err_sz, "cannot truncate '%s': %s", path, strerror(errno));
      rc = -1;
    }
  }
  k->nresumed = k->ndone;
  return rc;
}

// rank 0: output folder, resume. 0 ok, 2 bad input, 1 I/O
static int prepare(const opts* o, const char* dir, coll* k, char* err, size_t err_sz) {
  const qwc_campaign* c = k->c;
  char p_runs[1200], p_man[1200], p[1200];
  join(p_runs, sizeof p_runs, dir, "runs.csv");
  join(p_man, sizeof p_man, dir, "campaign.json");
  int have = exists(p_runs);
  if (have && !o->resume && !o->force) {
    snprintf(err, err_sz, "'%s' holds a campaign already (runs.csv): add --resume to continue it "
             "or --force to start over", dir);
    return 2;
  }
  int resume = have && o->resume;
  if (resume) {
    uint64_t fp = read_fingerprint(p_man);
    if (fp != qwc_campaign_fingerprint(c)) {
      snprintf(err, err_sz, "'%s' holds %s (campaign.json fingerprint %016llx, this campaign "
               "%016llx): not resuming; use another --out, or --force without --resume to start "
               "over", dir, fp ? "a different campaign" : "no campaign.json",
               (unsigned long long)fp, (unsigned long long)qwc_campaign_fingerprint(c));
      return 2;
    }
    if (load_runs(k, p_runs, err, err_sz)) return 2;
  } else {
    // a missing or unwritable output folder is bad input (exit 2), before any run
    if (qwc_mkdir_p(dir, err, err_sz)) return 2;
    if (write_atomic(dir, "campaign.json", c, w_manifest, NULL, err, err_sz)) return 2;
    if (write_atomic(dir, "base.cfg", c, w_base, NULL, err, err_sz)) return 2;
    if (write_atomic(dir, "runs.csv", c, w_header, NULL, err, err_sz)) return 2;
  }
  // aggregates exist only for a finished campaign
  join(p, sizeof p, dir, "aggregate.csv");
  remove(p);
  join(p, sizeof p, dir, "aggregate.json");
  remove(p);
  k->runs = fopen(p_runs, "a");
  if (!k->runs) {
    snprintf(err, err_sz, "cannot write '%s': %s", p_runs, strerror(errno));
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------- the command

static int sweep_main(int argc, char** argv, const qwc_mpi* mp) {
  int root = mp->rank == 0;
  opts o;
  int pr = parse_opts(argc, argv, &o, root);
  if (pr) return pr > 0 ? 0 : 2;
  if (!mp->active) {
    const char* ws = getenv("OMPI_COMM_WORLD_SIZE");
    if (ws && atoi(ws) > 1) {
      fprintf(stderr, "quadwind sweep: started by mpirun with %s ranks, but this quadwind was "
              "built without MPI (cmake -DQUADWIND_MPI=ON)\n", ws);
      return 2;
    }
  }
  char err[2048];
  qwc_campaign* c = NULL;
  if (qwc_campaign_load(o.file, o.force, &c, err, sizeof err)) {
    if (root) fprintf(stderr, "quadwind sweep: %s\n", err);
    return 2;
  }
  int64_t runs = qwc_campaign_runs(c);
  if (o.dry) {
    if (root) {
      uint64_t steps = 0;
      for (int64_t p = 0; p < qwc_campaign_points(c); p++) steps += qwc_campaign_steps(c, p);
      steps *= (uint64_t)qwc_campaign_seeds(c);
      printf("%s: %lld parameter point%s x %lld seeds = %lld runs, %.4g vehicle-steps at most\n",
             qwc_campaign_name(c), (long long)qwc_campaign_points(c), qwc_campaign_points(c) == 1 ? "" : "s",
             (long long)qwc_campaign_seeds(c), (long long)runs, (double)steps);
    }
    qwc_campaign_free(c);
    return 0;
  }
  int jobs = o.jobs;
  if (jobs < 1) {
    jobs = qwc_ncores() / (mp->local_size > 0 ? mp->local_size : 1);
    if (jobs < 1) jobs = 1;
  }
  char dir[1024];
  if (o.out)
    snprintf(dir, sizeof dir, "%s", o.out);
  else
    snprintf(dir, sizeof dir, "results/sweep/%s", qwc_campaign_name(c));
  char p_runs[1200];
  join(p_runs, sizeof p_runs, dir, "runs.csv");

  coll k;
  memset(&k, 0, sizeof k);
  k.c = c;
  k.runs_path = p_runs;
  int status = 0;
  if (root) {
    k.recs = calloc((size_t)runs, sizeof *k.recs);
    k.done = calloc((size_t)((runs + 7) / 8), 1);
    k.line_sz = 65536;
    k.line = malloc(k.line_sz);
    if (!k.recs || !k.done || !k.line) {
      snprintf(err, sizeof err, "out of memory for %lld run records", (long long)runs);
      status = 1;
    } else {
      status = prepare(&o, dir, &k, err, sizeof err);
    }
    if (status) fprintf(stderr, "quadwind sweep: %s\n", err);
  }
  qwc_mpi_bcast_int(mp, &status);
  if (status) {
    if (k.runs) fclose(k.runs);
    free(k.recs), free(k.done), free(k.line);
    qwc_campaign_free(c);
    return status;
  }

  // SIGINT / SIGTERM: stop starting runs, keep everything written
  atomic_store(&g_stop, 0);
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = (int)SA_RESETHAND;  // a second signal ends the process at once
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  k.tty = root && isatty(STDERR_FILENO);
  k.t0 = now_s();
  qwc_exec e;
  memset(&e, 0, sizeof e);
  e.c = c;
  e.jobs = jobs;
  e.done = k.done;
  e.stop = &g_stop;
  e.on_rec = on_rec;
  e.on_tick = on_tick;
  e.ctx = &k;
  int rc = 0;
  // collective under MPI: every rank calls it, even with nothing left to fly
  rc = qwc_campaign_execute(&e, err, sizeof err);
  double wall = now_s() - k.t0;
  int sig = atomic_load(&g_stop);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);

  int code = 0;
  if (root) {
    if (k.tty) progress(&k, 1);
    int bad = fclose(k.runs) != 0;
    if (k.io_failed || bad) {
      fprintf(stderr, "quadwind sweep: %s\n", k.io_failed ? k.io_err : "cannot write runs.csv");
      code = 1;
    } else if (rc < 0) {
      fprintf(stderr, "quadwind sweep: %s\n", err);
      code = 1;
    } else if (k.ndone == runs) {
      // complete: runs.csv in run order, then the aggregates
      sorted_arg sa2 = {k.recs, k.line, k.line_sz};
      if (write_atomic(dir, "runs.csv", c, w_sorted, &sa2, err, sizeof err) ||
          write_aggregates(dir, c, k.recs, err, sizeof err)) {
        fprintf(stderr, "quadwind sweep: %s\n", err);
        code = 1;
      } else {
        char where[64] = "";
        if (mp->size > 1)
          snprintf(where, sizeof where, "%d ranks x %d threads", mp->size, jobs);
        else
          snprintf(where, sizeof where, "%d thread%s", jobs, jobs > 1 ? "s" : "");
        printf("%s: %lld runs (%lld points x %lld seeds), %lld diverged", qwc_campaign_name(c),
               (long long)runs, (long long)qwc_campaign_points(c),
               (long long)qwc_campaign_seeds(c), (long long)k.ndiverged);
        if (k.nresumed) printf(", %lld from an earlier invocation", (long long)k.nresumed);
        printf("\n%lld flown in %.2f s on %s: %.3g vehicle-steps/s\nresults in %s/\n",
               (long long)k.session, wall, where, wall > 0 ? (double)k.steps / wall : 0.0, dir);
      }
    } else {
      // sig 0: another rank was stopped
      int s = sig ? sig : SIGTERM;
      fprintf(stderr, "quadwind sweep: stopped by %s: %lld of %lld runs done and kept in %s; "
              "continue with: quadwind sweep %s --out %s --resume\n",
              sig == 0 ? "a signal to another rank" : s == SIGTERM ? "SIGTERM" : "SIGINT",
              (long long)k.ndone, (long long)runs, p_runs, o.file, dir);
      code = 128 + s;
    }
  }
  qwc_mpi_bcast_int(mp, &code);
  free(k.recs), free(k.done), free(k.line);
  qwc_campaign_free(c);
  return code;
}

int qwc_cmd_sweep(int argc, char** argv) {
  qwc_mpi mp;
  qwc_mpi_begin(&argc, &argv, &mp);
  int rc = sweep_main(argc, argv, &mp);
  qwc_mpi_end(&mp);
  return rc;
}
