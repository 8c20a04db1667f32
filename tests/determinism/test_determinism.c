// Bitwise determinism: a turbulent 60 s hover (the paper's defaults, case
// both, seed 1) hashed at every step and at the end, against golden values.
// Same version, seed and architecture must give these exact bits in every
// build type and with either compiler. `test_determinism --print` prints the
// hashes (to update the golden values after an intended change of the physics).
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "quadwind/quadwind.h"

// FNV-1a over the bytes of doubles
static uint64_t fnv(uint64_t h, const double* x, size_t n) {
  const unsigned char* p = (const unsigned char*)x;
  for (size_t i = 0; i < n * sizeof(double); i++) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

#define GOLDEN_SERIES 0xc46225f9dd5fc8b5ull
#define GOLDEN_FINAL 0xc51f0bf340d5df40ull

int main(int argc, char** argv) {
  qw_model m = qw_model_default();
  char key[64], err[256];
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  qw_data d;
  qw_reset(&m, &d, 1);
  uint64_t hs = 0xcbf29ce484222325ull;
  uint64_t n = (uint64_t)(m.scenario.duration / m.scenario.dt + 0.5);
  for (uint64_t i = 0; i < n; i++) {
    if (qw_step(&m, &d)) {
      fprintf(stderr, "diverged at step %llu\n", (unsigned long long)i);
      return 1;
    }
    hs = fnv(hs, (const double*)&d.body, sizeof d.body / sizeof(double));
    hs = fnv(hs, d.wind.total, 3);
    hs = fnv(hs, d.omega, 4);
  }
  uint64_t hf = fnv(0xcbf29ce484222325ull, (const double*)&d.body, sizeof d.body / sizeof(double));
  if (argc > 1 && strcmp(argv[1], "--print") == 0) {
    printf("#define GOLDEN_SERIES 0x%016llxull\n#define GOLDEN_FINAL 0x%016llxull\n",
           (unsigned long long)hs, (unsigned long long)hf);
    printf("final x = %.17g\n", d.body.pos[0]);
    return 0;
  }
  int ok = hs == GOLDEN_SERIES && hf == GOLDEN_FINAL;
  printf("series 0x%016llx (golden 0x%016llx), final 0x%016llx (golden 0x%016llx): %s\n",
         (unsigned long long)hs, (unsigned long long)GOLDEN_SERIES, (unsigned long long)hf,
         (unsigned long long)GOLDEN_FINAL, ok ? "1 passed, 0 failed" : "0 passed, 1 failed");
  return ok ? 0 : 1;
}
