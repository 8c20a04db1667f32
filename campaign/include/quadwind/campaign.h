// quadwind campaign: Monte Carlo runs and parameter sweeps over many flights
// (the engine of `quadwind sweep`), on worker threads and, in an MPI build, over
// ranks. The library quadwind_campaign, on top of quadwind_io and the core.
// File format and semantics: docs/campaigns.md; the layers: docs/architecture.md.
#ifndef QUADWIND_CAMPAIGN_H
#define QUADWIND_CAMPAIGN_H

#include <signal.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "quadwind/quadwind.h"
#include "quadwind/batch.h"
#include "quadwind/fleet.h"

// ---------------------------------------------------------------- limits

// a campaign of more runs than this needs --force
#define QWC_SWEEP_MAX_RUNS 100000LL
// and never more than this: nothing in memory grows with the runs (a bounded
// reorder window, aggregates streamed), so this only keeps run indices, counts
// and the files' sizes far from any limit (docs/campaigns.md, "Limits")
#define QWC_SWEEP_HARD_MAX_RUNS 1000000000000LL
// values of one sweep (each is kept in memory, with its text)
#define QWC_SWEEP_MAX_VALUES 1000000LL
#define QWC_SWEEP_MAX_AXES 16

// ---------------------------------------------------------------- per-run statistics

// the statistics of one run, in the order of the columns of runs.csv
enum {
  QWC_ST_POS_STD_X, QWC_ST_POS_STD_Y, QWC_ST_POS_STD_Z,
  QWC_ST_POS_MEAN_X, QWC_ST_POS_MEAN_Y, QWC_ST_POS_MEAN_Z,
  QWC_ST_MAX_POS_ERR,
  QWC_ST_ATT_MEAN_R, QWC_ST_ATT_MEAN_P, QWC_ST_ATT_MEAN_Y,
  QWC_ST_ATT_STD_R, QWC_ST_ATT_STD_P, QWC_ST_ATT_STD_Y,
  QWC_NSTAT
};

// column name of statistic i (e.g. "position_std_x_m"): summary.json's field
// (io's QWIO_SUMMARY_LIST) with the axis before the unit
const char* qwc_stat_column(int i);
// the statistics of the group name (position_std, position_mean_error,
// max_position_error, attitude_mean, attitude_std: summary.json's field without its
// unit): 0 and the first and how many, or -1
int qwc_stat_group(const char* name, int* first, int* count);

// one finished run
typedef struct qwc_rec {
  int64_t run;         // run index
  uint64_t steps;      // steps flown
  int32_t diverged;    // QW_OK or a QW_DIV_* code
  int32_t pad_;
  double t_div;        // time of the divergence, s (NaN if none)
  double v[QWC_NSTAT]; // statistics (NaN where not defined); degrees for angles
} qwc_rec;

// short name of a divergence code for runs.csv ("tilt", "position", ...); "" for none
const char* qwc_div_code(int code);
// and back; -1 if unknown
int qwc_div_parse(const char* s);

// run `run`'s record from its fleet result (include/quadwind/fleet.h) flying m: the
// statistics of its summary.json (io's qwio_summary), NaN where it has no samples
void qwc_rec_of(const qw_model* m, int64_t run, const qw_fleet_result* res, qwc_rec* r);

// ---------------------------------------------------------------- aggregation

// mean, sample std and a 95% Student-t confidence interval of the mean
typedef struct qwc_agg {
  int64_t n;            // finite values used
  double mean, std;     // NaN if n < 1 (mean) or n < 2 (std)
  double ci_lo, ci_hi;  // mean -/+ t(0.975, n-1) std / sqrt(n); NaN if n < 2
} qwc_agg;

// aggregate the finite values among x[0], x[stride], ..., x[(n-1)*stride], in order
// (one pass, as qwc_acc_add)
void qwc_aggregate(const double* x, int64_t n, size_t stride, qwc_agg* out);

// the running state of one aggregate: finite values seen, their mean and the
// sum of squared deviations (Welford), updated one value at a time
typedef struct qwc_acc {
  int64_t n;
  double mean, m2;
} qwc_acc;
// add v (ignored unless finite)
void qwc_acc_add(qwc_acc* a, double v);
// the aggregate of what was added; *tq, *tq_df cache the last t quantile (start: -1)
void qwc_acc_result(const qwc_acc* a, qwc_agg* out, double* tq, int64_t* tq_df);

// what aggregate.csv says of one parameter point, gathered run by run
typedef struct qwc_point_acc {
  int64_t runs, diverged;
  double tsum, tmin;       // divergence times: sum and minimum (NaN: none yet)
  qwc_acc st[QWC_NSTAT];   // statistics over the runs that did not diverge
} qwc_point_acc;
void qwc_point_acc_reset(qwc_point_acc* a);
void qwc_point_acc_add(qwc_point_acc* a, const qwc_rec* r);

// the 0.975 quantile of Student's t with df degrees of freedom (df >= 1)
double qwc_t975(int64_t df);

// Wilson score 95% interval of a proportion k/n (n >= 1)
void qwc_wilson95(int64_t k, int64_t n, double* lo, double* hi);

// splitmix64: the seed of run index i (0-based) of a campaign with seed s
uint64_t qwc_derive_seed(uint64_t s, uint64_t i);

// ---------------------------------------------------------------- campaigns

typedef struct qwc_campaign qwc_campaign;

// load and validate a campaign file; every parameter point is built and
// compiled once. force: allow more than QWC_SWEEP_MAX_RUNS runs.
// 0, or -1 with "file:line: key: message" in err.
int qwc_campaign_load(const char* path, int force, qwc_campaign** out, char* err, size_t err_sz);

// the same with --set overrides (sets[0..n_sets-1], "key=value") applied to the
// base scenario after base and before the campaign's own set = [...]
int qwc_campaign_load_sets(const char* path, int force, const char* const* sets, int n_sets,
                           qwc_campaign** out, char* err, size_t err_sz);

// the same from text; name stands for the file in messages, base paths are
// relative to base_dir
int qwc_campaign_load_string(const char* text, const char* name, const char* base_dir, int force,
                             qwc_campaign** out, char* err, size_t err_sz);

void qwc_campaign_free(qwc_campaign* c);

int64_t qwc_campaign_runs(const qwc_campaign* c);
int64_t qwc_campaign_points(const qwc_campaign* c);
int64_t qwc_campaign_seeds(const qwc_campaign* c);
const char* qwc_campaign_name(const qwc_campaign* c);
// steps of one full flight (duration / dt) at point p
uint64_t qwc_campaign_steps(const qwc_campaign* c, int64_t point);
// the seed of run index run
uint64_t qwc_campaign_seed_of(const qwc_campaign* c, int64_t run);
// 64-bit fingerprint of everything that determines the results
uint64_t qwc_campaign_fingerprint(const qwc_campaign* c);

// build the compiled model of parameter point p (thread-safe); 0 or -1
int qwc_campaign_model(const qwc_campaign* c, int64_t point, qw_model* m, char* err,
                       size_t err_sz);

// ---- output formatting (deterministic: identical text for identical results)

// printf's "%.17g" of v into buf, byte for byte and about ten times faster
// (fmt17.c; sz >= 32 for the fast path); returns the length
size_t qwc_fmt17(char* buf, size_t sz, double v);
// runs.csv header line (with '\n')
int qwc_campaign_runs_header(const qwc_campaign* c, FILE* f);
// the deterministic start of run r's row: "run,point,seed_index,seed,values...,"
// into buf; returns its length
size_t qwc_campaign_row_prefix(const qwc_campaign* c, int64_t run, char* buf, size_t sz);
// a whole row (with '\n') into buf; returns its length
size_t qwc_campaign_format_row(const qwc_campaign* c, const qwc_rec* r, char* buf, size_t sz);
// a row of runs.csv (its fields f[0..n-1], as io's CSV reader splits them) into r: 0, or
// -1 unless it is a whole row of run r->run of this campaign (its run, point, seed and
// swept values as this campaign writes them)
int qwc_campaign_parse_row(const qwc_campaign* c, const char* const* f, int n, qwc_rec* r);
// 1 if f[0..n-1] is the header of c's runs.csv, 2 the header of a folder of an earlier
// build (the swept columns without their units), 0 neither
int qwc_campaign_header_is(const qwc_campaign* c, const char* const* f, int n);

// aggregate.csv and aggregate.json from all runs (recs[i].run == i for all i)
int qwc_campaign_write_aggregate(const qwc_campaign* c, const qwc_rec* recs, FILE* csv,
                                 FILE* json);
// the same as a stream: the headers, then each point in order as its runs are
// all in (tq, tq_df: a t-quantile cache, start -1), then the end of the JSON
void qwc_campaign_agg_begin(const qwc_campaign* c, FILE* csv, FILE* json);
void qwc_campaign_agg_point(const qwc_campaign* c, int64_t point, const qwc_point_acc* a,
                            FILE* csv, FILE* json, double* tq, int64_t* tq_df);
void qwc_campaign_agg_end(const qwc_campaign* c, FILE* json);
// campaign.json: what the campaign is, with its fingerprint
int qwc_campaign_write_manifest(const qwc_campaign* c, FILE* f);
// the base scenario, every parameter (libconfig syntax)
int qwc_campaign_write_base(const qwc_campaign* c, FILE* f);

// ---------------------------------------------------------------- execution

typedef struct qwc_exec {
  const qwc_campaign* c;
  int jobs;                      // worker threads in this process (>= 1)
  int lanes;                     // the widest lane width of the batched step (the fleet's
                                 // qw_fleet_options.lanes: QW_FLEET_LANES the best, 0 or 1
                                 // every run alone; quadwind reads it from QUADWIND_LANES)
  int64_t first;                 // the runs before it are done: fly first, first + 1, ...
                                 // (read on rank 0 only and sent to the others)
  atomic_int* stop;              // set non-zero to stop (finished runs are kept); may be
                                 // set from a signal handler (atomic_int is lock-free)
  // called on the main thread of rank 0 for each finished run, one at a time
  // and in run order (first, first + 1, ...): records finished out of order
  // wait in a bounded reorder window (docs/campaigns.md, "Memory")
  int (*on_rec)(void* ctx, const qwc_rec* r);
  // called on the main thread of rank 0 about every 100 ms
  void (*on_tick)(void* ctx);
  void* ctx;
  // filled on return (rank 0): runs finished in this call, steps flown
  int64_t finished;
  uint64_t steps;
} qwc_exec;

// fly every run from e->first on, on e->jobs threads in this process and, if MPI
// is running, on every rank. Collective over MPI ranks. 0, 1 if stopped, or -1
// with a message (e.g. on_rec failed).
int qwc_campaign_execute(qwc_exec* e, char* err, size_t err_sz);

// MPI: rank and size of this process (0 and 1 without MPI)
typedef struct qwc_mpi {
  int active;   // MPI_Init was called by qwc_mpi_begin
  int rank, size;
  int local_size;  // ranks on this machine
} qwc_mpi;

// start MPI if the process was started by mpirun (and this is an MPI build)
void qwc_mpi_begin(int* argc, char*** argv, qwc_mpi* mp);
void qwc_mpi_end(const qwc_mpi* mp);
// rank 0 broadcasts an int / a buffer to every rank (no-op without MPI)
void qwc_mpi_bcast_int(const qwc_mpi* mp, int* v);
void qwc_mpi_bcast_bytes(const qwc_mpi* mp, void* buf, size_t n);

// number of online processors
int qwc_ncores(void);

// ---------------------------------------------------------------- the results folder
// The runs reach the folder in run order and leave memory at once: a row of
// runs.csv and/or of runs.h5, and their parameter point's running aggregate,
// whose row goes to aggregate.csv.part / aggregate.json.part once the point's
// last seed is in. A checkpoint (DIR/checkpoint) every N runs or T seconds
// says how far the files are whole; --resume starts from it. At the end the
// parts become aggregate.csv and aggregate.json. campaign.json and base.cfg
// say what the campaign was. Nothing here grows with the number of runs.

// what the folder holds (--format)
enum { QWC_FMT_CSV = 1, QWC_FMT_HDF5 = 2, QWC_FMT_BOTH = 3 };

// 1 if this build writes runs.h5
int qwc_hdf5_available(void);

struct qwc_h5;

typedef struct qwc_results {
  const qwc_campaign* c;
  char dir[1024];
  char runs_path[1200];   // DIR/runs.csv
  char h5_path[1200];     // DIR/runs.h5
  int format;             // QWC_FMT_*, set by qwc_results_open
  int64_t ndone;          // runs 0 .. ndone - 1 are in the files; the next is run ndone
  int64_t nresumed;       // of them, from earlier invocations
  int64_t ndiverged;
  int64_t session;        // written in this invocation
  uint64_t steps;         // flown in this invocation
  int finished;           // the folder held a finished campaign: nothing to write
  int restarted;          // --resume found runs.h5 alone and no checkpoint: flying again from 0
  FILE* runs;             // runs.csv, appended
  struct qwc_h5* h5;      // runs.h5, appended
  FILE* agg_csv;          // aggregate.csv.part, a row per finished point
  FILE* agg_json;         // aggregate.json.part
  int tail_done;          // aggregate.json.part is complete (its closing brackets written)
  qwc_point_acc acc;      // the point being gathered
  double tq;              // t(0.975, tq_df), cached
  int64_t tq_df;
  uint64_t gen;           // the number of the last checkpoint
  int64_t ckpt_runs;      // ndone at the last checkpoint
  double ckpt_t, flush_t; // when the last checkpoint was written, and runs.csv flushed
  int64_t ckpt_every;     // a checkpoint every this many runs (QUADWIND_CHECKPOINT_RUNS)
  double ckpt_every_s;    // or seconds (QUADWIND_CHECKPOINT_SECONDS)
  int64_t ncheckpoints;   // written in this invocation
  char* line;
  size_t line_sz;
  int io_failed;          // a write failed: io_err says why
  char io_err[512];
  int lock_fd;            // DIR/.lock, held (fcntl lock) from open to free, if locked
  int locked;
} qwc_results;

// results of c in dir; 0, -1 out of memory, or -2 if dir is empty or does not
// fit in dir[] (never cut: the files would go to another folder)
int qwc_results_init(qwc_results* k, const qwc_campaign* c, const char* dir, char* err,
                     size_t err_sz);
// open the folder for this invocation, locked (DIR/.lock, held until
// qwc_results_free; another campaign holding it: 2, naming its pid): resume
// (from DIR/checkpoint, or else by reading runs.csv back; format 0: the
// folder's, another than the folder's: 2) or start (campaign.json, base.cfg,
// the files of format, 0 meaning CSV; where a campaign is already, only with
// force). 0; 2 bad input; 1 cannot write. Message in err.
int qwc_results_open(qwc_results* k, int resume, int force, int format, char* err,
                     size_t err_sz);
// the next run (an on_rec of qwc_exec; ctx is the qwc_results; r->run ==
// ndone): its rows, its point's aggregate, a checkpoint when due. 0, or -1
// with io_failed set.
int qwc_results_add(void* ctx, const qwc_rec* r);
// about every 100 ms: runs.csv's rows to the operating system, a checkpoint when due
void qwc_results_tick(qwc_results* k);
// the files closed (runs.h5 a whole HDF5 file) and a checkpoint of where
// they are; 0, or -1 with the message (io_err if a write failed)
int qwc_results_close(qwc_results* k, char* err, size_t err_sz);
// every run is in: aggregate.csv, then aggregate.json (after qwc_results_close)
int qwc_results_finish(qwc_results* k, char* err, size_t err_sz);
void qwc_results_free(qwc_results* k);

#endif
