// The batched step's vector normals (src/lane/vrng.h) against src/rng.c's qw_rng_normal, at
// widths 1, 4 (AVX2) and 8 (AVX-512F/DQ), each where the processor has it: lanes of
// generators seeded apart, three normals per lane and step as the paper's Dryden draws them,
// over enough steps that the polar method rejects in some lanes and not in others; some
// lanes stop drawing (they must keep their state and get 0). The generators' state bit for
// bit at every width; the normals bit for bit at width 1 and within a few ulps (qv_log's
// error through the sqrt) at 4 and 8. The lanes' spare disagreeing: nothing drawn, 0 back.
// And the batched step's draws, vector and (the spare disagreeing) lane by lane, against
// each vehicle flown alone.
//
// This file is compiled five times (tests/core/CMakeLists.txt): with QWT_VRNG_W = 1, 2, 4,
// 8, the draw at that width (qwt_vrng_w1, _w2, _w4, _w8, with that width's instruction set, as
// src/batch/batch_w4.c and batch_w8.c set it), and once without, the tests.
#include <stdint.h>
#include <string.h>

#include "quadwind/batch.h"
#include "quadwind/quadwind.h"

// r[0..w): the lanes' generators; fly[l]: lane l draws; eta[i][l]: its i-th normal.
// Returns qv_rng_normal3's result; r is updated as the vector state is stored back.
int qwt_vrng_w1(qw_rng* r, const int* fly, double eta[3][8]);
int qwt_vrng_w2(qw_rng* r, const int* fly, double eta[3][8]);
int qwt_vrng_w4(qw_rng* r, const int* fly, double eta[3][8]);
int qwt_vrng_w8(qw_rng* r, const int* fly, double eta[3][8]);

#ifdef QWT_VRNG_W

#if QWT_VRNG_W == 4 || QWT_VRNG_W == 8
#if !(defined(__x86_64__) || defined(_M_X64))
#define QWT_VRNG_NONE 1  // not x86-64: the width is not built (nor run)
#elif defined(__clang__)
#if QWT_VRNG_W == 4
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq"))), apply_to = function)
#endif
#elif defined(__GNUC__)
#if QWT_VRNG_W == 4
#pragma GCC target("avx2")
#else
#pragma GCC target("avx512f,avx512dq")
#endif
#endif
#if QWT_VRNG_W == 4
#define QW_ISA_AVX 1
#else
#define QW_ISA_AVX512 1
#endif
#endif

#define QWT_CAT2(a, b) a##b
#define QWT_CAT(a, b) QWT_CAT2(a, b)

#ifdef QWT_VRNG_NONE
int QWT_CAT(qwt_vrng_w, QWT_VRNG_W)(qw_rng* r, const int* fly, double eta[3][8]) {
  (void)r, (void)fly, (void)eta;
  return -1;
}
#else
#define QW_W QWT_VRNG_W
#include "lane/lanes.h"
#include "lane/vmath.h"
#include "lane/vrng.h"

int QWT_CAT(qwt_vrng_w, QWT_VRNG_W)(qw_rng* r, const int* fly, double eta[3][8]) {
  qv_rng g;
  vi m = vi1(0);
  for (int l = 0; l < QW_W; l++) {
    for (int k = 0; k < 4; k++) QW_LANE(g.s[k], l) = r[l].s[k];
    QW_LANE(g.spare, l) = r[l].spare;
    QW_LANE(g.has, l) = r[l].has_spare ? 1.0 : 0.0;
    QW_LANE(m, l) = fly[l] ? -1 : 0;
  }
  vd e[3];
  int ok = qv_rng_normal3(&g, m, e);
  if (!ok) return 0;
  for (int l = 0; l < QW_W; l++) {
    for (int k = 0; k < 4; k++) r[l].s[k] = QW_LANE(g.s[k], l);
    r[l].spare = QW_LANE(g.spare, l);
    r[l].has_spare = QW_LANE(g.has, l) != 0.0;
    for (int i = 0; i < 3; i++) eta[i][l] = QW_LANE(e[i], l);
  }
  return ok;
}
#if defined(__clang__) && (QWT_VRNG_W == 4 || QWT_VRNG_W == 8)
#pragma clang attribute pop
#endif
#endif

#else  // the tests

#include <math.h>
#include <stdlib.h>

#include "test_util.h"
#include "batch/batch_internal.h"  // a vehicle's generator in the batch's rows (qb_rng_get, _put)

typedef int (*drawfn)(qw_rng*, const int*, double (*)[8]);

static int have_width(int w) {
  if (w == 1 || w == 2) return 1;
#if defined(__x86_64__) || defined(_M_X64)
  __builtin_cpu_init();
  if (w == 4) return __builtin_cpu_supports("avx2");
  if (w == 8) return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#endif
  return 0;
}

static uint64_t dbits(double x) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  return b;
}

// the uniforms a draw took: qw_rng_next calls from `before` to `after` (-1: none up to 64)
static int nexts_between(const qw_rng* before, const qw_rng* after) {
  qw_rng r = *before;
  for (int k = 0; k <= 64; k++) {
    if (!memcmp(r.s, after->s, sizeof r.s)) return k;
    qw_rng_next(&r);
  }
  return -1;
}

// ulps between a and b (same sign, finite)
static double ulps(double a, double b) {
  if (a == b) return 0.0;
  return fabs(a - b) / (nextafter(fabs(b), INFINITY) - fabs(b));
}

#define NSTEP 20000
#define ULP_MAX 4.0  // qv_log's 1 ulp, halved by the sqrt, plus the roundings around it

// width w over NSTEP steps: each lane against its own generator drawn by qw_rng_normal
static void check_width(int w, drawfn draw) {
  qw_rng v[8], ref[8];
  for (int l = 0; l < w; l++) {
    qw_rng_seed(&v[l], 1000u + 7u * (uint64_t)l);
    ref[l] = v[l];
  }
  int fly[8];
  for (int l = 0; l < 8; l++) fly[l] = 1;
  long rejected_apart = 0, stopped_steps = 0, draws = 0;
  double worst = 0.0;
  for (int step = 0; step < NSTEP; step++) {
    // lane w-1 stops drawing for good half way (as a diverged vehicle); from 3/4 on, every
    // lane but 0 stops too (only one lane draws)
    if (w > 1 && step == NSTEP / 2) fly[w - 1] = 0;
    if (w > 1 && step == 3 * NSTEP / 4)
      for (int l = 1; l < w; l++) fly[l] = 0;
    double eta[3][8];
    qw_rng before[8];
    memcpy(before, v, sizeof before);
    int ok = draw(v, fly, eta);
    if (!ok) fail_msg("width %d step %d: the lanes' spare disagrees", w, step);
    int took[8], anyrej = 0, allrej = 1;
    for (int l = 0; l < w; l++) {
      if (!fly[l]) {
        stopped_steps++;
        if (memcmp(&v[l], &before[l], sizeof v[l]) != 0)
          fail_msg("width %d step %d lane %d: drew though not flying", w, step, l);
        for (int i = 0; i < 3; i++)
          if (dbits(eta[i][l]) != 0) fail_msg("width %d lane %d: eta %g, not 0", w, l, eta[i][l]);
        continue;
      }
      double e[3];
      for (int i = 0; i < 3; i++) e[i] = qw_rng_normal(&ref[l]);
      draws += 3;
      if (memcmp(v[l].s, ref[l].s, sizeof v[l].s) != 0 || v[l].has_spare != ref[l].has_spare ||
          (w == 1 ? dbits(v[l].spare) != dbits(ref[l].spare)
                  : !(ulps(v[l].spare, ref[l].spare) <= ULP_MAX)))
        fail_msg("width %d step %d lane %d: generator state differs", w, step, l);
      for (int i = 0; i < 3; i++) {
        if (w == 1) {
          if (dbits(eta[i][l]) != dbits(e[i]))
            fail_msg("width 1 step %d: normal %.17g, qw_rng_normal %.17g", step, eta[i][l], e[i]);
        } else {
          double u = ulps(eta[i][l], e[i]);
          if (u > worst) worst = u;
          if (!(u <= ULP_MAX))
            fail_msg("width %d step %d lane %d: normal %.17g, qw_rng_normal %.17g (%g ulps)", w,
                     step, l, eta[i][l], e[i], u);
        }
      }
      // 4 uniforms a step with one pair, 2 with... : more than the pairs' 2 each is a rejection
      took[l] = nexts_between(&before[l], &v[l]);
      int pairs = before[l].has_spare ? 1 : 2;
      if (took[l] > 2 * pairs) anyrej = 1;
      else allrej = 0;
    }
    int nfly = 0;
    for (int l = 0; l < w; l++) nfly += fly[l];
    if (nfly > 1 && anyrej && !allrej) rejected_apart++;
  }
  print_message("width %d: %ld normals, %ld steps with a lane rejecting and another not, "
                "%ld lane-steps not drawing, worst %.2f ulps\n",
                w, draws, rejected_apart, stopped_steps, worst);
  if (w > 1) {
    assert_true(rejected_apart > 100);  // the masked loop: lanes apart
    assert_true(stopped_steps > 0);
  }
}

static void test_against_scalar(void** state) {
  (void)state;
  static const int ws[4] = {1, 2, 4, 8};
  static const drawfn fns[4] = {qwt_vrng_w1, qwt_vrng_w2, qwt_vrng_w4, qwt_vrng_w8};
  for (int k = 0; k < 4; k++) {
    if (!have_width(ws[k])) {
      print_message("width %d: not on this processor, not tested here\n", ws[k]);
      continue;
    }
    check_width(ws[k], fns[k]);
  }
}

// the flying lanes disagree on the spare: 0, nothing drawn; lanes not flying may disagree
static void test_spare_disagrees(void** state) {
  (void)state;
  static const int ws[4] = {1, 2, 4, 8};
  static const drawfn fns[4] = {qwt_vrng_w1, qwt_vrng_w2, qwt_vrng_w4, qwt_vrng_w8};
  for (int k = 1; k < 4; k++) {
    int w = ws[k];
    if (!have_width(w)) continue;
    qw_rng v[8], before[8];
    for (int l = 0; l < w; l++) qw_rng_seed(&v[l], 77u + (uint64_t)l);
    qw_rng_normal(&v[1]);  // lane 1 holds a spare, the others not
    memcpy(before, v, sizeof before);
    int fly[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    double eta[3][8];
    assert_int_equal(fns[k](v, fly, eta), 0);
    assert_memory_equal(v, before, sizeof v);
    fly[1] = 0;  // lane 1 not flying: the others agree
    assert_int_equal(fns[k](v, fly, eta), 1);
    assert_memory_equal(&v[1], &before[1], sizeof v[1]);
    for (int l = 0; l < w; l++) {
      if (l == 1) continue;
      qw_rng r = before[l];
      for (int i = 0; i < 3; i++) qw_rng_normal(&r);
      assert_memory_equal(v[l].s, r.s, sizeof r.s);
    }
    // no lane flying: nothing drawn, all 0
    for (int l = 0; l < 8; l++) fly[l] = 0;
    memcpy(before, v, sizeof before);
    assert_int_equal(fns[k](v, fly, eta), 1);
    assert_memory_equal(v, before, sizeof v);
    for (int l = 0; l < w; l++)
      for (int i = 0; i < 3; i++) assert_true(eta[i][l] == 0.0);
  }
}

// the batched step's own draws (src/batch/batch_kernel.h) in the paper's hover: every vehicle's
// generator as its flight alone's, bit for bit at every width; then one vehicle draws one
// normal more (in the batch and alone), so its spare disagrees with the others' from then on
// and the kernel draws lane by lane: still every generator as alone, the state bit for bit at
// width 1, to 1e-9 at 4 and 8
#define NB 5
static void test_batch_draws(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  char key[64], err[256];
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) fail_msg("%s", err);
  const long t_odd = 11000, t_end = 13000;  // the turbulence begins at 10 s (step 10000)
  uint64_t seeds[NB];
  for (int j = 0; j < NB; j++) seeds[j] = 500u + 3u * (uint64_t)j;
  static const int ws[4] = {1, 2, 4, 8};
  for (int k = 0; k < 4; k++) {
    int w = ws[k];
    if (!(qw_batch_widths() & (1 << w))) continue;
    qw_batch* b = qw_batch_new(&m, NB, w, err, sizeof err);
    if (!b) fail_msg("qw_batch_new: %s", err);
    assert_true(b->vector_turb);
    qw_batch_reset(b, seeds);
    qw_data* d = calloc(NB, sizeof *d);
    assert_non_null(d);
    for (int j = 0; j < NB; j++) qw_reset(&m, &d[j], seeds[j]);
    for (long i = 0; i < t_end; i++) {
      if (i == t_odd) {
        qw_rng r;
        qb_rng_get(b, 2, &r);
        qw_rng_normal(&r);
        qb_rng_put(b, 2, &r);
        qw_rng_normal(&d[2].rng);
      }
      assert_int_equal(qw_batch_step(b), NB);
      for (int j = 0; j < NB; j++) assert_int_equal(qw_step(&m, &d[j]), QW_OK);
      if (i == t_odd - 1 || i == t_end - 1)
        for (int j = 0; j < NB; j++) {
          qw_data g;
          assert_int_equal(qw_batch_get(b, j, &g), QW_OK);
          if (memcmp(g.rng.s, d[j].rng.s, sizeof g.rng.s) != 0 || g.rng.has_spare != d[j].rng.has_spare)
            fail_msg("width %d step %ld vehicle %d: the generator is not its flight alone's", w, i, j);
          const double* x = (const double*)&g.body;
          const double* y = (const double*)&d[j].body;
          for (int e = 0; e < 13; e++) {
            if (w == 1 && dbits(x[e]) != dbits(y[e]))
              fail_msg("width 1 step %ld vehicle %d: state %d %.17g, alone %.17g", i, j, e, x[e], y[e]);
            if (w > 1 && e < 3 && !(fabs(x[e] - y[e]) <= 1e-9 * fmax(fabs(y[e]), 1.0)))
              fail_msg("width %d step %ld vehicle %d: position %.17g, alone %.17g", w, i, j, x[e], y[e]);
          }
        }
    }
    free(d);
    qw_batch_free(b);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_against_scalar),
      cmocka_unit_test(test_spare_disagrees),
      cmocka_unit_test(test_batch_draws),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

#endif
