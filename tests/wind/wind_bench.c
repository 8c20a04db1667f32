// wind_bench: closed-loop steps per second of the paper's hover (RK4, all wind and aero,
// no logging) with each turbulence model, measured interleaved in one process so that
// the ratios to dryden-paper hold on a busy machine. Median of the repeats.
//   wind_bench [--reps N] [--rates] [--track]
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/quadwind.h"
#include "qwio_util.h"  // qwio_now_s

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

#define NM 5

int main(int argc, char** argv) {
  int reps = 11, rates = 0, track = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--rates"))
      rates = 1;
    else if (!strcmp(argv[i], "--track"))
      track = 1;
    else {
      fprintf(stderr, "usage: wind_bench [--reps N] [--rates] [--track]\n");
      return 2;
    }
  }
  if (reps < 1) reps = 1;
  if (reps > 64) reps = 64;
  static const char* const sets[NM][2] = {
      {"wind.turbulence.model=dryden-paper", NULL},
      {"wind.turbulence.model=dryden-mil-f-8785c", NULL},
      {"wind.turbulence.model=dryden-mil-hdbk-1797", NULL},
      {"wind.turbulence.model=von-karman", NULL},
      {"wind.turbulence.model=von-karman", "wind.turbulence.params=mil"}};
  static const char* const names[NM] = {"dryden-paper", "dryden-mil-f-8785c",
                                        "dryden-mil-hdbk-1797", "von-karman",
                                        "von-karman, params mil"};
  qw_model m[NM];
  char key[96], err[256];
  for (int k = 0; k < NM; k++) {
    m[k] = qw_model_default();
    if (track) qw_scenario_set_track(&m[k]);
    for (int j = 0; j < 2; j++)
      if (sets[k][j] && qw_param_apply(&m[k], sets[k][j], err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
    if (rates && k > 0 && qw_param_apply(&m[k], "wind.turbulence.rates=true", err, sizeof err))
      return 1;
    if (qw_model_compile(&m[k], key, sizeof key, err, sizeof err)) {
      fprintf(stderr, "%s: %s\n", key, err);
      return 1;
    }
  }
  static double rate[NM][64];
  static double disc[NM];
  double sink = 0.0;
  qw_data* d = malloc(sizeof *d);
  if (!d) return 1;
  uint64_t n = (uint64_t)(m[0].scenario.duration / m[0].scenario.dt + 0.5);
  for (int r = 0; r < reps; r++)
    for (int k = 0; k < NM; k++) {
      qw_reset(&m[k], d, (uint64_t)r + 1);
      double t0 = qwio_now_s();
      for (uint64_t i = 0; i < n; i++)
        if (qw_step(&m[k], d)) break;
      rate[k][r] = (double)d->step / (qwio_now_s() - t0);
      disc[k] = (double)d->wind_state.turb.n_discretise;
      sink += d->body.pos[0];
    }
  double med[NM];
  for (int k = 0; k < NM; k++) {
    qsort(rate[k], (size_t)reps, sizeof(double), cmp);
    med[k] = rate[k][reps / 2];
  }
  printf("paper %s, %g s at dt = %g s, shear + gust + turbulence%s, flapping + drag, RK4; "
         "median of %d\n", track ? "tracking" : "hover", m[0].scenario.duration, m[0].scenario.dt,
         rates ? " (with p, q, r)" : "", reps);
  printf("%-26s %14s %10s %12s %14s\n", "model", "steps_per_s", "ns_step", "vs_paper", "discretisations");
  for (int k = 0; k < NM; k++)
    printf("%-26s %14.0f %10.1f %11.1f%% %14.0f\n", names[k], med[k], 1e9 / med[k],
           100.0 * (med[0] / med[k] - 1.0), disc[k]);
  if (sink == 12345.678) printf("%g\n", sink);
  free(d);
  return 0;
}
