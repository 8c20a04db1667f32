// instr_step: flies the default model (paper's hover, everything on) for the
// number of seconds given, no logging. scripts/instr-per-step.sh runs it under
// callgrind at two durations; the difference over the extra steps is the
// instructions per full-model step. Further arguments: "key=value" settings, or
// "callback" to fly the built-in controller as a user's callback (qw_step_with), "field" to
// fly it in a gridded wind field held in memory (bench_field), or
// "batch=N" to fly N vehicles (seeds 1..N) with the batched step instead, at the widest
// lane width (QUADWIND_LANES caps it; callgrind runs AVX2 but not AVX-512).
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"

// "field": a gridded wind field in memory, 41 x 41 x 21 points (4 m apart; z stretched) and
// 7 frames 10 s apart, a smooth flow of about 3 m/s with a vertical profile (docs/performance.md)
enum { FX = 41, FY = 41, FZ = 21, FT = 7 };
static double g_ax[3][FX], g_t[FT], g_v[3][FT * FZ * FY * FX];
static qw_field g_field;

static const qw_field* bench_field(void) {
  for (int i = 0; i < FX; i++) g_ax[0][i] = g_ax[1][i] = -80.0 + 4.0 * i;
  for (int k = 0; k < FZ; k++) g_ax[2][k] = 0.1 * k * k + 0.5 * k;
  for (int f = 0; f < FT; f++) g_t[f] = 10.0 * f;
  size_t q = 0;
  for (int f = 0; f < FT; f++)
    for (int k = 0; k < FZ; k++)
      for (int j = 0; j < FY; j++)
        for (int i = 0; i < FX; i++, q++) {
          const double x = g_ax[0][i], y = g_ax[1][j], z = g_ax[2][k], t = g_t[f];
          g_v[0][q] = (1.0 + 0.05 * z) * (2.0 + 0.5 * sin(0.05 * y + 0.1 * t));
          g_v[1][q] = 1.0 + 0.3 * cos(0.04 * x - 0.05 * t);
          g_v[2][q] = 0.1 * sin(0.03 * (x + y));
        }
  for (int c = 0; c < 3; c++) {
    g_field.grid[c] = (qw_field_grid){{FX, FY, FZ}, {g_ax[0], g_ax[1], g_ax[2]}};
    g_field.value[c] = g_v[c];
  }
  g_field.n_frames = FT;
  g_field.time = g_t;
  return &g_field;
}

static int builtin_cb(const qw_model* m, qw_data* d, qw_command* c, void* u) {
  (void)u;
  return qw_control_builtin(m, d, c);
}

int main(int argc, char** argv) {
  qw_model m = qw_model_default();
  m.scenario.duration = argc > 1 ? atof(argv[1]) : 60.0;
  char key[64], err[256];
  int callback = 0, nb = 0;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "callback") == 0) callback = 1;
    else if (strcmp(argv[i], "field") == 0) {
      if (qw_model_set_field(&m, bench_field(), err, sizeof err)) {
        fprintf(stderr, "instr_step: %s\n", err);
        return 2;
      }
    }
    else if (strncmp(argv[i], "batch=", 6) == 0) nb = atoi(argv[i] + 6);
    else if (qw_param_apply(&m, argv[i], err, sizeof err)) {
      fprintf(stderr, "instr_step: %s\n", err);
      return 2;
    }
  }
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    fprintf(stderr, "instr_step: %s\n", err);
    return 2;
  }
  long n = (long)(m.scenario.duration / m.scenario.dt + 0.5);
  if (nb > 0) {
    const char* cap = getenv("QUADWIND_LANES");
    qw_batch* b = qw_batch_new(&m, nb, qw_batch_width_for(nb, cap && *cap ? atoi(cap) : 0), err, sizeof err);
    if (!b) {
      fprintf(stderr, "instr_step: %s\n", err);
      return 2;
    }
    uint64_t* seeds = malloc((size_t)nb * sizeof *seeds);
    if (!seeds) return 2;
    for (int j = 0; j < nb; j++) seeds[j] = (uint64_t)j + 1;
    qw_batch_reset(b, seeds);
    for (long i = 0; i < n; i++)
      if (qw_batch_step(b) == 0) break;
    printf("%llu %.17g (width %d)\n", (unsigned long long)qw_batch_steps(b), qw_batch_row(b, QW_BF_POS, 0)[0],
           qw_batch_width(b));
    free(seeds);
    qw_batch_free(b);
    return 0;
  }
  qw_data d;
  qw_reset(&m, &d, 1);
  for (long i = 0; i < n; i++)
    if (callback ? qw_step_with(&m, &d, builtin_cb, NULL) : qw_step(&m, &d)) break;
  printf("%ld %.17g\n", (long)d.step, d.body.pos[0]);
  return 0;
}
