// quadwind-bench --campaign: throughput of a hover campaign (the engine of
// `quadwind sweep`, statistics only, no files) on 1 core and on all cores.
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "quadwind/campaign.h"
#include "qwio_util.h"

int qw_bench_campaign(int runs, double duration_s, int max_jobs, FILE* out);

typedef struct keep {
  qwc_rec* recs;
  int64_t n;
} keep;

static int keep_rec(void* ctx, const qwc_rec* r) {
  keep* k = ctx;
  if (r->run >= 0 && r->run < k->n) k->recs[r->run] = *r;
  return 0;
}

static double cpu_s(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

// the 1-minute load average before we start (Linux), or -1
static double load1(void) {
  FILE* f = fopen("/proc/loadavg", "r");
  double v = -1.0;
  if (f) {
    if (fscanf(f, "%lf", &v) != 1) v = -1.0;
    fclose(f);
  }
  return v;
}

// bit for bit (NaN where NaN)
static int same_double(double x, double y) {
  uint64_t u, v;
  memcpy(&u, &x, sizeof u);
  memcpy(&v, &y, sizeof v);
  return u == v;
}

static int same_rec(const qwc_rec* x, const qwc_rec* y) {
  if (x->run != y->run || x->diverged != y->diverged || x->steps != y->steps ||
      !same_double(x->t_div, y->t_div))
    return 0;
  for (int k = 0; k < QWC_NSTAT; k++)
    if (!same_double(x->v[k], y->v[k])) return 0;
  return 1;
}

// one campaign on `jobs` threads; vehicle-steps per second, or -1; *cpu: the
// processor time it took (all threads)
static double run_once(const qwc_campaign* c, int jobs, qwc_rec* recs, double* wall,
                       double* cpu) {
  keep k = {recs, qwc_campaign_runs(c)};
  qwc_exec e;
  memset(&e, 0, sizeof e);
  e.c = c;
  e.jobs = jobs;
  e.lanes = qw_fleet_lanes_parse(getenv("QUADWIND_LANES"));  // a cap on the lane width
  e.on_rec = keep_rec;
  e.ctx = &k;
  char err[512];
  double c0 = cpu_s(), t0 = qwio_now_s();
  int rc = qwc_campaign_execute(&e, err, sizeof err);
  *wall = qwio_now_s() - t0;
  *cpu = cpu_s() - c0;
  if (rc) {
    fprintf(stderr, "quadwind-bench: %s\n", err);
    return -1.0;
  }
  return (double)e.steps / *wall;
}

// Runs `runs` flights of the paper's hover (all wind and aero on, RK4, dt 1 ms)
// of duration_s each, first on one worker thread, then on max_jobs threads (0:
// all cores), and prints vehicle-steps per second, speed-up and parallel
// efficiency. Returns 0, or 1 on failure (including results that differ).
int qw_bench_campaign(int runs, double duration_s, int max_jobs, FILE* out) {
  if (runs < 1) runs = 1;
  int cores = max_jobs > 0 ? max_jobs : qwc_ncores();
  char text[512], err[1024];
  snprintf(text, sizeof text,
           "name = \"bench-hover\";\nseed = 1;\nseeds = %d;\n"
           "base = { scenario = { duration = %.17g; log_rate = 0.0; }; };\n",
           runs, duration_s);
  qwc_campaign* c = NULL;
  if (qwc_campaign_load_string(text, "bench-hover", ".", 1, &c, err, sizeof err)) {
    fprintf(stderr, "quadwind-bench: %s\n", err);
    return 1;
  }
  qwc_rec* a = calloc((size_t)runs, sizeof *a);
  qwc_rec* b = calloc((size_t)runs, sizeof *b);
  if (!a || !b) {
    free(a), free(b);
    qwc_campaign_free(c);
    return 1;
  }
  double w1 = 0, wn = 0, c1 = 0, cn = 0, la = load1();
  double s1 = run_once(c, 1, a, &w1, &c1);
  double sn = cores > 1 ? run_once(c, cores, b, &wn, &cn) : s1;
  if (cores == 1) {
    wn = w1;
    cn = c1;
    memcpy(b, a, (size_t)runs * sizeof *a);
  }
  int same = 1;
  for (int i = 0; i < runs && same; i++) same = same_rec(&a[i], &b[i]);
  int64_t div = 0;
  for (int i = 0; i < runs; i++) div += a[i].diverged != 0;
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  double speedup = s1 > 0 ? sn / s1 : 0.0;
  double eff = speedup / cores;
  // the 10,000-flight, 60 s target, extrapolated from this campaign's rate
  double steps10k = 10000.0 * 60.0 / 0.001;
  fprintf(out, "campaign: %d runs of the paper's hover, %g s each, dt = 0.001 s, statistics only "
          "(%lld diverged)\n", runs, duration_s, (long long)div);
  fprintf(out, "campaign_steps_per_second_1_thread: %.0f\n", s1);
  fprintf(out, "campaign_steps_per_second_%d_threads: %.0f\n", cores, sn);
  fprintf(out, "campaign_wall_s_1_thread: %.3f\n", w1);
  fprintf(out, "campaign_wall_s_%d_threads: %.3f\n", cores, wn);
  // processor time per wall second: below the thread count, other processes
  // had part of the cores (the speed-up then says more about the machine)
  fprintf(out, "campaign_cores_busy_1_thread: %.2f\n", w1 > 0 ? c1 / w1 : 0.0);
  fprintf(out, "campaign_cores_busy_%d_threads: %.2f\n", cores, wn > 0 ? cn / wn : 0.0);
  fprintf(out, "campaign_steps_per_cpu_second_1_thread: %.0f\n", c1 > 0 ? s1 * w1 / c1 : 0.0);
  fprintf(out, "campaign_steps_per_cpu_second_%d_threads: %.0f\n", cores,
          cn > 0 ? sn * wn / cn : 0.0);
  if (la >= 0) fprintf(out, "load_average_before: %.2f\n", la);
  fprintf(out, "campaign_speedup: %.3f\n", speedup);
  fprintf(out, "campaign_parallel_efficiency: %.3f\n", eff);
  fprintf(out, "campaign_identical_results: %s\n", same ? "yes" : "NO");
  fprintf(out, "campaign_peak_rss_kib: %ld\n", ru.ru_maxrss);
  fprintf(out, "campaign_10000x60s_estimate_s: %.1f (from the %d-thread rate)\n",
          sn > 0 ? steps10k / sn : NAN, cores);
  if (cores == 2)
    fprintf(out, "target_2_cores_1.8x: %s\n", speedup >= 1.8 ? "met" : "missed");
  fprintf(out, "target_10000_flights_under_120s: %s\n",
          sn > 0 && steps10k / sn < 120.0 ? "met" : "missed");
  free(a);
  free(b);
  qwc_campaign_free(c);
  return same && s1 > 0 && sn > 0 ? 0 : 1;
}
