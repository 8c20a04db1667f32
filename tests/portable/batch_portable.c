// The core and its batched step built for another architecture (scripts/hardening.sh arm64:
// AArch64 by a cross compiler, run under qemu-user): only the widths the target has (1 and
// 2, NEON; not 4 and 8, which are x86-64's), width 1 bit for bit qw_step, width 2 within
// 1e-9 relative of it, on 30 s of the paper's hover with five seeds. Plain C (no test
// framework, which the cross target lacks). Exit 0 pass, 1 fail.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"

int main(void) {
  qw_model m = qw_model_default();
  char err[256], key[64];
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    printf("FAIL: %s: %s\n", key, err);
    return 1;
  }
  enum { N = 5, STEPS = 30000 };
  uint64_t seeds[N];
  qw_data d[N];
  for (int j = 0; j < N; j++) {
    seeds[j] = 100 + (uint64_t)j;
    qw_reset(&m, &d[j], seeds[j]);
    for (int i = 0; i < STEPS; i++) qw_step(&m, &d[j]);
  }
  int have = qw_batch_widths(), bad = 0;
  printf("widths: %s%s%s%s\n", have & 2 ? "1 " : "", have & 4 ? "2 " : "", have & 16 ? "4 " : "",
         have & 256 ? "8" : "");
#if !defined(__x86_64__)
  if (have & (1 << 4 | 1 << 8)) printf("FAIL: x86-64's widths offered on another target\n"), bad = 1;
#endif
  if (!(have & (1 << 2))) printf("FAIL: no width 2\n"), bad = 1;
  for (int w = 1; w <= 2; w++) {
    qw_batch* b = qw_batch_new(&m, N, w, err, sizeof err);
    if (!b) {
      printf("FAIL: width %d: %s\n", w, err);
      return 1;
    }
    qw_batch_reset(b, seeds);
    for (int i = 0; i < STEPS; i++) qw_batch_step(b);
    double worst = 0.0;
    for (int j = 0; j < N; j++) {
      qw_data e;
      qw_batch_get(b, j, &e);
      const double* x = (const double*)&e.body;
      const double* y = (const double*)&d[j].body;
      if (w == 1 && memcmp(x, y, 13 * sizeof *x) != 0) printf("FAIL: width 1, vehicle %d: not qw_step's bits\n", j), bad = 1;
      for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(x[i] - y[i]) / fmax(fabs(y[i]), 1.0));
    }
    printf("width %d: largest relative position difference from qw_step %.3g\n", w, worst);
    if (!(worst <= 1e-9)) printf("FAIL: width %d strays past 1e-9\n", w), bad = 1;
    qw_batch_free(b);
  }
  // the flight moved: a check on a vehicle at rest would prove nothing
  if (!(fabs(d[0].body.pos[2] + 5.0) > 1e-9)) printf("FAIL: the vehicle did not move\n"), bad = 1;
  printf("%s\n", bad ? "batch_portable: FAIL" : "batch_portable: pass");
  return bad;
}
