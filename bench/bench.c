// quadwind-bench: full-model closed-loop steps per second on one core
// (wind + aero + dynamics + controller, RK4, no logging). Median of repeats.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "quadwind/quadwind.h"
int qw_bench_campaign(int runs, double duration_s, int max_jobs, FILE* out);  // bench_campaign.c

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

// median steps/s over reps flights of m
static double measure(const qw_model* m, int reps, double* checksum) {
  double rates[64];
  if (reps > 64) reps = 64;
  uint64_t n = (uint64_t)(m->scn.duration / m->scn.dt + 0.5);
  qw_data d;
  for (int r = 0; r < reps; r++) {
    qw_reset(m, &d, (uint64_t)r + 1);
    double t0 = now_s();
    for (uint64_t i = 0; i < n; i++)
      if (qw_step(m, &d)) break;
    double t1 = now_s();
    rates[r] = (double)d.step / (t1 - t0);
    *checksum += d.body.pos[0];
  }
  qsort(rates, (size_t)reps, sizeof rates[0], cmp);
  return rates[reps / 2];
}

int main(int argc, char** argv) {
  int reps = 15;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--campaign")) {  // 1000 hover runs of 60 s, 1 and all cores
      return qw_bench_campaign(1000, 60.0, 0, stdout);
    } else if (!strcmp(argv[i], "--help")) {
      printf("usage: quadwind-bench [--reps N]\n"
             "Prints full-model closed-loop steps per second on one core (median of N\n"
             "60 s flights of the paper's hover, all wind and aero on, RK4, no logging).\n");
      return 0;
    } else {
      fprintf(stderr, "quadwind-bench: unexpected argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (reps < 1) reps = 1;
  char key[64], err[256];
  double sink = 0.0;

  qw_model full = qw_model_default();
  if (qw_model_compile(&full, key, sizeof key, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  qw_model calm = full;
  calm.wind.shear.enabled = calm.wind.gust.enabled = calm.wind.turb.enabled = 0;
  calm.aero.flapping = calm.aero.drag = 0;
  qw_model_compile(&calm, key, sizeof key, err, sizeof err);

  double sps = measure(&full, reps, &sink);
  double sps_calm = measure(&calm, reps, &sink);
  printf("model: paper hover, shear + gust + dryden-paper turbulence, flapping + drag, RK4, dt = %g s\n",
         full.scn.dt);
  printf("steps_per_second: %.0f\n", sps);
  printf("steps_per_second_no_wind_no_aero: %.0f\n", sps_calm);
  printf("seconds_per_60s_flight: %.4f\n", 60.0 / full.scn.dt / sps);
  printf("target_3M: %s\n", sps >= 3e6 ? "met" : "missed");
  if (sink == 12345.678) printf("%g\n", sink);
  return 0;
}
