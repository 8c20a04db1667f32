// `quadwind sweep`: run a campaign file, write runs.csv (and/or runs.h5) in run
// order as runs finish, and aggregate.csv / aggregate.json at the end; --resume
// picks an interrupted campaign up from its checkpoint. See docs/campaigns.md. The campaign library does
// the work (loading, flying, the results folder); this file is the options,
// the signals, the progress line and the messages.
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "quadwind/campaign.h"
#include "cmd.h"
#include "qwio_util.h"

static const char* const usage_sweep =
    "usage: quadwind sweep FILE [--set KEY=VALUE]... [--jobs N] [--out DIR] [--resume]\n"
    "                           [--force] [--dry-run] [--format csv|hdf5|both]\n"
    "\n"
    "Runs the campaign in FILE (docs/campaigns.md): every parameter point of its\n"
    "sweeps, each with its number of seeds, statistics only. Writes DIR/runs.csv\n"
    "(one row per run, in run order as the runs finish), DIR/aggregate.csv and\n"
    "DIR/aggregate.json (mean, std and 95% confidence interval over the seeds of\n"
    "each statistic, and the diverged share, per parameter point), DIR/campaign.json\n"
    "and DIR/base.cfg.\n"
    "  --set KEY=VALUE  override a parameter of the base scenario (before the\n"
    "               campaign's own set = [...]); a resume needs the same --set\n"
    "  --jobs N     worker threads (default: all cores; under MPI, the cores of each\n"
    "               machine shared among its ranks)\n"
    "  --out DIR    output folder (default results/sweep/NAME)\n"
    "  --resume     continue the campaign in DIR from its checkpoint\n"
    "  --force      allow more than 100000 runs, start over in a DIR that holds a\n"
    "               campaign, or write into one that holds a run's files\n"
    "  --dry-run    check FILE, print the number of runs, fly nothing\n"
    "  --format F   the per-run results: csv (runs.csv, the default), hdf5 (runs.h5)\n"
    "               or both; --resume keeps the folder's\n"
    "Exit codes: 0 done (diverged runs are results, not errors), 1 cannot write the\n"
    "results, 2 bad input (or DIR in use by another campaign), 130/143 stopped by\n"
    "SIGINT/SIGTERM (continue with --resume).\n"
    "Under mpirun (MPI build), the runs are shared among the ranks.\n";

// set by the signal handler: the signal number
static atomic_int g_stop;

static void on_signal(int sig) { atomic_store(&g_stop, sig); }

// the options (args.c), FILE required
static int parse_opts(int argc, char** argv, qwt_args* o, int say) {
  qwt_args_quiet(!say);
  int rc = qwt_args_get(argc, argv, "sweep", "FILE --set --jobs --out --resume --force --dry-run --format",
                        usage_sweep, NULL, o);
  qwt_args_quiet(0);
  if (rc >= 0) return rc == 0 ? 1 : -1;
  if (!o->file) {
    if (say) fprintf(stderr, "quadwind sweep: a campaign FILE is needed (see quadwind help sweep)\n");
    return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- progress (rank 0)

typedef struct ui {
  qwc_results res;
  int tty;
  double t0;
  double main_cpu;  // processor seconds of this (the main) thread: collecting and writing
  double open_s;    // seconds to open the folder (on --resume: to pick the campaign up)
} ui;

// the processor time of the calling thread
static double thread_cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int on_rec(void* ctx, const qwc_rec* r) { return qwc_results_add(&((ui*)ctx)->res, r); }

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

static void progress(ui* u, int final) {
  if (!u->tty) return;
  const qwc_results* k = &u->res;
  double el = qwio_now_s() - u->t0;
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
}

static void on_tick(void* ctx) {
  qwc_results_tick(&((ui*)ctx)->res);
  progress(ctx, 0);
}

// ---------------------------------------------------------------- the command

// --dry-run: what the campaign would fly
static void dry_run(const qwc_campaign* c) {
  uint64_t steps = 0;
  for (int64_t p = 0; p < qwc_campaign_points(c); p++) steps += qwc_campaign_steps(c, p);
  steps *= (uint64_t)qwc_campaign_seeds(c);
  printf("%s: %lld parameter point%s x %lld seeds = %lld runs, %.4g vehicle-steps at most\n",
         qwc_campaign_name(c), (long long)qwc_campaign_points(c),
         qwc_campaign_points(c) == 1 ? "" : "s", (long long)qwc_campaign_seeds(c),
         (long long)qwc_campaign_runs(c), (double)steps);
}

// fly the runs not yet done, SIGINT / SIGTERM stopping the start of new ones
// (a second signal ends the process at once); returns as qwc_campaign_execute,
// *sig the signal that stopped it (0 if none), *wall the seconds
static int fly(ui* u, int jobs, int* sig, double* wall, char* err, size_t err_sz) {
  atomic_store(&g_stop, 0);
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = (int)SA_RESETHAND;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  u->t0 = qwio_now_s();
  double c0 = thread_cpu_s();
  qwc_exec e;
  memset(&e, 0, sizeof e);
  e.c = u->res.c;
  e.jobs = jobs;
  e.lanes = qw_fleet_lanes_parse(getenv("QUADWIND_LANES"));  // a cap on the lane width
  e.first = u->res.ndone;
  e.stop = &g_stop;
  e.on_rec = on_rec;
  e.on_tick = on_tick;
  e.ctx = u;
  // collective under MPI: every rank calls it, even with nothing left to fly
  int rc = qwc_campaign_execute(&e, err, err_sz);
  *wall = qwio_now_s() - u->t0;
  u->main_cpu += thread_cpu_s() - c0;
  *sig = atomic_load(&g_stop);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  return rc;
}

// rank 0 after the flights: the files and the closing message; the exit code
static int finish(ui* u, const qwt_args* o, const qwc_mpi* mp, int jobs, int rc, int sig, double wall,
                  char* err, size_t err_sz) {
  qwc_results* k = &u->res;
  const qwc_campaign* c = k->c;
  int64_t runs = qwc_campaign_runs(c);
  if (u->tty) progress(u, 1);
  double c0 = thread_cpu_s();
  int closed = qwc_results_close(k, err, err_sz);
  u->main_cpu += thread_cpu_s() - c0;
  if (closed || rc < 0) {
    fprintf(stderr, "quadwind sweep: %s\n", err);
    return 1;
  }
  if (k->ndone != runs) {
    // sig 0: another rank was stopped
    int s = sig ? sig : SIGTERM;
    fprintf(stderr, "quadwind sweep: stopped by %s: %lld of %lld runs done and kept in %s; "
            "continue with: quadwind sweep %s",
            sig == 0 ? "a signal to another rank" : s == SIGTERM ? "SIGTERM" : "SIGINT",
            (long long)k->ndone, (long long)runs,
            k->format & QWC_FMT_CSV ? k->runs_path : k->h5_path, o->file);
    for (int i = 0; i < o->n_sets; i++) fprintf(stderr, " --set '%s'", o->sets[i]);
    fprintf(stderr, " --out %s --resume\n", k->dir);
    return 128 + s;
  }
  // complete: the aggregates
  c0 = thread_cpu_s();
  int done = qwc_results_finish(k, err, err_sz);
  u->main_cpu += thread_cpu_s() - c0;
  if (done) {
    fprintf(stderr, "quadwind sweep: %s\n", err);
    return 1;
  }
  char where[64] = "";
  if (mp->size > 1)
    snprintf(where, sizeof where, "%d ranks x %d threads", mp->size, jobs);
  else
    snprintf(where, sizeof where, "%d thread%s", jobs, jobs > 1 ? "s" : "");
  const long long np = (long long)qwc_campaign_points(c), ns = (long long)qwc_campaign_seeds(c);
  printf("%s: %lld run%s (%lld point%s x %lld seed%s), %lld diverged", qwc_campaign_name(c),
         (long long)runs, runs == 1 ? "" : "s", np, np == 1 ? "" : "s", ns, ns == 1 ? "" : "s",
         (long long)k->ndiverged);
  if (k->nresumed)
    printf(", %lld from an earlier invocation (picked up in %.2f s)", (long long)k->nresumed,
           u->open_s);
  printf("\n%lld flown in %.2f s on %s: %.3g vehicle-steps/s\n", (long long)k->session, wall,
         where, wall > 0 ? (double)k->steps / wall : 0.0);
  // the main thread's processor time: collecting the records, writing them,
  // the checkpoints (and the progress line)
  printf("results in %s/ (%s%s%s)", k->dir, k->format & QWC_FMT_CSV ? "runs.csv" : "",
         k->format == QWC_FMT_BOTH ? ", " : "", k->format & QWC_FMT_HDF5 ? "runs.h5" : "");
  if (k->session > 0)
    printf(": written by the main thread in %.2f processor-s (%.1f%% of the wall time), %lld "
           "checkpoint%s", u->main_cpu, wall > 0 ? 100.0 * u->main_cpu / wall : 0.0,
           (long long)k->ncheckpoints, k->ncheckpoints == 1 ? "" : "s");
  putchar('\n');
  return 0;
}

// under mpirun but built without MPI: say so rather than run K copies
static int mpi_missing(const qwc_mpi* mp) {
  const char* ws = mp->active ? NULL : getenv("OMPI_COMM_WORLD_SIZE");
  if (!ws || atoi(ws) <= 1) return 0;
  fprintf(stderr, "quadwind sweep: started by mpirun with %s ranks, but this quadwind was "
          "built without MPI (cmake -DQUADWIND_MPI=ON)\n", ws);
  return 1;
}

static int sweep_main(int argc, char** argv, const qwc_mpi* mp) {
  int root = mp->rank == 0;
  qwt_args o;
  int pr = parse_opts(argc, argv, &o, root);
  if (pr) return pr > 0 ? 0 : 2;
  if (mpi_missing(mp)) return 2;
  int format = !o.format ? 0 : !strcmp(o.format, "csv") ? QWC_FMT_CSV
               : !strcmp(o.format, "hdf5") ? QWC_FMT_HDF5 : QWC_FMT_BOTH;
  if ((format & QWC_FMT_HDF5) && !qwc_hdf5_available()) {
    if (root)
      fprintf(stderr, "quadwind sweep: --format %s: this quadwind was built without HDF5 "
              "(Debian: apt-get install libhdf5-dev, then configure and build again); "
              "--format csv works\n", o.format);
    return 2;
  }
  char err[2048];
  qwc_campaign* c = NULL;
  if (qwc_campaign_load_sets(o.file, o.force, o.sets, o.n_sets, &c, err, sizeof err)) {
    if (root) fprintf(stderr, "quadwind sweep: %s\n", err);
    return 2;
  }
  if (o.dry) {
    if (root) dry_run(c);
    qwc_campaign_free(c);
    return 0;
  }
  int jobs = o.jobs;
  if (jobs < 1) {
    jobs = qwc_ncores() / (mp->local_size > 0 ? mp->local_size : 1);
    if (jobs < 1) jobs = 1;
  }
  char dir[sizeof ((qwc_results*)NULL)->dir];  // as long as the results keep
  int dn = o.out ? snprintf(dir, sizeof dir, "%s", o.out)
                 : snprintf(dir, sizeof dir, "results/sweep/%s", qwc_campaign_name(c));
  if (dn < 0 || (size_t)dn >= sizeof dir) {
    // a cut name would put the files in another folder
    if (root)
      fprintf(stderr, "quadwind sweep: the output folder's name is %d characters long; the "
              "most is %zu (use a shorter --out)\n", dn, sizeof dir - 1);
    qwc_campaign_free(c);
    return 2;
  }
  ui u;
  memset(&u, 0, sizeof u);
  u.res.c = c;
  int code = 0;
  if (root) {
    // out of memory: 1; a bad folder name: 2; the folder: 0, 1 or 2
    double t_open = qwio_now_s();
    int ir = qwt_folder_check(dir, QWT_FOLDER_CAMPAIGN, o.force, "sweep", 1) ? -3
             : qwc_results_init(&u.res, c, dir, err, sizeof err);
    code = ir == -2 || ir == -3 ? 2 : ir ? 1 : qwc_results_open(&u.res, o.resume, o.force, format, err, sizeof err);
    u.open_s = qwio_now_s() - t_open;
    if (code && ir != -3) fprintf(stderr, "quadwind sweep: %s\n", err);
    if (!code && u.res.restarted)
      fprintf(stderr, "quadwind sweep: %s has no checkpoint to resume runs.h5 from: every run "
              "is flown again\n", dir);
  }
  qwc_mpi_bcast_int(mp, &code);
  if (code == 0) {
    u.tty = root && isatty(STDERR_FILENO);
    int sig = 0;
    double wall = 0.0;
    int rc = fly(&u, jobs, &sig, &wall, err, sizeof err);
    if (root) code = finish(&u, &o, mp, jobs, rc, sig, wall, err, sizeof err);
    qwc_mpi_bcast_int(mp, &code);
  }
  qwc_results_free(&u.res);
  qwc_campaign_free(c);
  return code;
}

int qwt_cmd_sweep(int argc, char** argv) {
  qwc_mpi mp;
  qwc_mpi_begin(&argc, &argv, &mp);
  int rc = sweep_main(argc, argv, &mp);
  qwc_mpi_end(&mp);
  return rc;
}
