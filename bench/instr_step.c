// instr_step: flies the default model (paper's hover, everything on) for the
// number of seconds given, no logging. scripts/instr-per-step.sh runs it under
// callgrind at two durations; the difference over the extra steps is the
// instructions per full-model step. Further arguments: "key=value" settings, or
// "callback" to fly the built-in controller as a user's callback (qw_step_with), or
// "batch=N" to fly N vehicles (seeds 1..N) with the batched step instead, at the widest
// lane width (QUADWIND_LANES caps it; callgrind runs AVX2 but not AVX-512).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"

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
