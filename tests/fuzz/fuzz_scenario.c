// libFuzzer harness: scenario text through the libconfig loader and the
// parameter table, then qw_model_compile; and the bytes as --set overrides.
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/io.h"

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
    }
  }

  // every line as a --set override
  qw_model m2 = qw_model_default();
  char* save = NULL;
  for (char* line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save))
    qwio_apply_set(line, &m2, o, err, sizeof err);
  char key[96];
  qw_model_compile(&m2, key, sizeof key, err, sizeof err);
  free(o);
  free(text);
  return 0;
}
