// libFuzzer harness: scenario text through the libconfig loader and the
// parameter table, then qw_model_compile; and the bytes as --set overrides.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/io.h"

// the batched step on the same model, and (when it compiles and may share the batch) on it
// beside a point with another mass and velocity gain (qw_batch_new_each): at width 1 every
// vehicle equals qw_step on its model bit for bit, at the other widths it must not crash
static void fly_batch(const qw_model* m) {
  enum { N = 3, STEPS = 20 };
  uint64_t seeds[N] = {1, 2, 3};
  qw_model p = *m;
  p.vehicle.mass *= 1.01;
  p.controller.vel[0].kp *= 1.1;
  char key[96], err[256];
  int points = qw_model_compile(&p, key, sizeof key, err, sizeof err) == 0 && qw_batch_compatible(m, &p);
  const qw_model* ms[N] = {m, &p, m};
  int have = qw_batch_widths();
  for (int each = 0; each <= points; each++)
    for (int w = 1; w <= 8; w *= 2) {
      if (!(have & (1 << w))) continue;
      qw_batch* b = each ? qw_batch_new_each(ms, N, w, NULL, 0) : qw_batch_new(m, N, w, NULL, 0);
      if (!b) return;  // out of memory
      qw_batch_reset(b, seeds);
      for (int i = 0; i < STEPS; i++)
        if (qw_batch_step(b) == 0) break;
      if (w == 1)
        for (int j = 0; j < N; j++) {
          const qw_model* mj = each ? ms[j] : m;
          qw_data d, e;
          qw_reset(mj, &d, seeds[j]);
          for (int i = 0; i < STEPS; i++)
            if (qw_step(mj, &d)) break;
          qw_batch_get(b, j, &e);
          if (memcmp(&d.body, &e.body, sizeof d.body) != 0 || d.step != e.step) abort();
        }
      qw_batch_free(b);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  char* text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  char err[1024];

  qw_model m = qw_model_default();
  qwio_origin* o = calloc(1, sizeof *o);
  if (o && qwio_load_string(text, "fuzz.cfg", &m, o, err, sizeof err) == 0) {
    if (qwio_compile(&m, o, err, sizeof err) == 0) {
      // a compiled model must fly a few steps without crashing
      qw_data d;
      qw_reset(&m, &d, 1);
      for (int i = 0; i < 20; i++)
        if (qw_step(&m, &d)) break;
      fly_batch(&m);
    }
  }

  // every line as a --set override
  qw_model m2 = qw_model_default();
  char* save = NULL;
  for (char* line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save))
    qwio_apply_set(line, &m2, o, err, sizeof err);
  char key[96];
  if (qw_model_compile(&m2, key, sizeof key, err, sizeof err) == 0 && m.derived.compiled == QW_COMPILED)
    (void)qw_batch_compatible(&m, &m2);  // any two compiled models: an answer, no crash
  free(o);
  free(text);
  return 0;
}
