// quadwind-bench: full-model closed-loop steps per second on one core
// (wind + aero + dynamics + controller, RK4, no logging). Median of repeats.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/quadwind.h"
#include "qwio_util.h"
int qw_bench_campaign(int runs, double duration_s, int max_jobs, FILE* out);  // bench_campaign.c
int qw_bench_batch(int n, double seconds, int reps, const char* const* kv, int nkv,
                   FILE* out);  // bench_batch.c

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static int builtin_cb(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)u;
  return qw_control_builtin(m, d, c);
}

// steps/s of one flight of m (callback: flown through qw_step_with, the built-in controller
// as a user's callback)
static double one_flight(const qw_model* m, uint64_t seed, double* checksum, int callback) {
  uint64_t n = (uint64_t)(m->scenario.duration / m->scenario.dt + 0.5);
  qw_data d;
  qw_reset(m, &d, seed);
  double t0 = qwio_now_s();
  if (callback) {
    for (uint64_t i = 0; i < n; i++)
      if (qw_step_with(m, &d, builtin_cb, NULL)) break;
  } else {
    for (uint64_t i = 0; i < n; i++)
      if (qw_step(m, &d)) break;
  }
  double t1 = qwio_now_s();
  *checksum += d.body.pos[0];
  return (double)d.step / (t1 - t0);
}

#define NV 9
#define MAXREPS 64
enum { CALLBACK = 5, CTRL0 = 6 };  // the variants: the callback, the first other controller

// the arguments; -1 to go on, else main's exit code (--campaign, --help, a bad one)
static int parse_args(int argc, char** argv, int* reps, int* batch, const char** kv, int* nkv) {
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
      *reps = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--set") && i + 1 < argc && *nkv < 32) {  // --batch's model
      kv[(*nkv)++] = argv[++i];
    } else if (!strcmp(argv[i], "--campaign")) {  // 1000 hover runs of 60 s, 1 and all cores
      return qw_bench_campaign(1000, 60.0, 0, stdout);
    } else if (!strcmp(argv[i], "--batch")) {  // the batched step, each width and core count
      int n = i + 1 < argc && argv[i + 1][0] != '-' ? atoi(argv[++i]) : 64;
      *batch = n > 0 ? n : 64;
    } else if (!strcmp(argv[i], "--help")) {
      printf("usage: quadwind-bench [--reps N] [--campaign] [--batch [N] [--set KEY=VALUE]...]\n"
             "Prints full-model closed-loop steps per second on one core (median of N\n"
             "60 s flights of the paper's hover, all wind and aero on, RK4, no logging),\n"
             "and the same for each standard turbulence model. --campaign: throughput of a\n"
             "1000-run hover campaign on 1 and on all cores. --batch: vehicle-steps per second\n"
             "of batches of N (64) vehicles at each lane width and on 1 .. all cores, beside\n"
             "the single-vehicle step, in one run (--reps rounds, default 15), on the paper's\n"
             "hover or that model changed by --set.\n");
      return 0;
    } else {
      fprintf(stderr, "quadwind-bench: unexpected argument '%s'\n", argv[i]);
      return 2;
    }
  }
  return -1;
}

static void report(const qw_model* v, const char* const* names, const char* const* sets,
                   const double* med, int reps) {
  printf("model: paper hover, shear + gust + dryden-paper turbulence, flapping + drag, RK4, "
         "dt = %g s, no logging; median of %d 60 s flights, one core\n", v[0].scenario.dt, reps);
  printf("steps_per_second: %.0f\n", med[0]);
  printf("seconds_per_60s_flight: %.4f\n", 60.0 / v[0].scenario.dt / med[0]);
  printf("target_3M: %s (%.0f%% of it)\n", med[0] >= 3e6 ? "met" : "missed", 100.0 * med[0] / 3e6);
  printf("steps_per_second_no_wind_no_aero: %.0f\n", med[1]);
  for (int k = 2; k < CALLBACK; k++)
    printf("steps_per_second_%s: %.0f (cost %+.1f%% over dryden-paper; target <= +20%%)\n",
           names[k], med[k], 100.0 * (med[0] / med[k] - 1.0));
  printf("steps_per_second_callback: %.0f (the cascade as a user's callback through "
         "qw_step_with: cost %+.1f%% over qw_step)\n", med[CALLBACK],
         100.0 * (med[0] / med[CALLBACK] - 1.0));
  for (int k = CTRL0; k < NV; k++)
    printf("steps_per_second_%s: %.0f (%s: cost %+.1f%% over the cascade)\n", names[k], med[k],
           sets[k], 100.0 * (med[0] / med[k] - 1.0));
  printf("bytes_per_run_state: %zu (qw_data; constant in the flight's duration)\n", sizeof(qw_data));
  printf("bytes_model: %zu (qw_model, shared by all runs)\n", sizeof(qw_model));
}

int main(int argc, char** argv) {
  int reps = 15, batch = 0, nkv = 0;
  const char* kv[32];
  const int rc = parse_args(argc, argv, &reps, &batch, kv, &nkv);
  if (rc >= 0) return rc;
  if (reps < 1) reps = 1;
  if (batch) return qw_bench_batch(batch, 0.0, reps, kv, nkv, stdout);
  char key[64], err[256];
  double sink = 0.0;

  // the variants, measured interleaved (one flight of each per round) so that
  // a change in the machine's load hits them alike; medians over the rounds
  const char* names[NV] = {"dryden-paper", "no_wind_no_aero", "dryden-mil-f-8785c",
                           "dryden-mil-hdbk-1797", "von-karman", "callback", "se3", "indi",
                           "sensors"};
  const char* sets[NV] = {NULL, NULL, "wind.turbulence.model=dryden-mil-f-8785c",
                          "wind.turbulence.model=dryden-mil-hdbk-1797",
                          "wind.turbulence.model=von-karman", NULL, "controller.type=se3",
                          "controller.type=indi", "sensors.enabled=true"};
  qw_model v[NV];
  for (int k = 0; k < NV; k++) {
    v[k] = qw_model_default();
    if (k == 1) {
      v[k].wind.shear.enabled = v[k].wind.gust.enabled = v[k].wind.turb.enabled = 0;
      v[k].aero.flapping = v[k].aero.drag = 0;
    }
    if (sets[k] && qw_param_apply(&v[k], sets[k], err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    if (qw_model_compile(&v[k], key, sizeof key, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
  }
  if (reps > MAXREPS) reps = MAXREPS;
  static double rates[NV][MAXREPS];
  for (int r = 0; r < reps; r++)
    for (int k = 0; k < NV; k++)
      rates[k][r] = one_flight(&v[k], (uint64_t)r + 1, &sink, k == CALLBACK);
  double med[NV];
  for (int k = 0; k < NV; k++) {
    qsort(rates[k], (size_t)reps, sizeof rates[k][0], cmp);
    med[k] = rates[k][reps / 2];
  }
  report(v, names, sets, med, reps);
  if (sink == 12345.678) printf("%g\n", sink);
  return 0;
}
