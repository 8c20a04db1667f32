// Vector normals for the batched step: src/rng.c's qw_rng_next (xoshiro256**),
// qw_rng_uniform and qw_rng_normal (the Marsaglia polar method with a spare) in each lane of
// src/lane/lanes.h at once, on each lane's own generator. The includer includes lanes.h and
// vmath.h first.
//
// Every lane's generator goes through exactly the states of its qw_rng_normal calls (the
// same uniforms, the same rejections): the state is bit for bit at every width. The normals
// are too at width 1 (qv_log is libm's log there); at widths 4 and 8 they differ from
// qw_rng_normal's only by qv_log's error (1 ulp), through the sqrt, a few ulps at most.
// The polar method's rejection is a masked loop: a lane that has its pair keeps its state
// while the others draw again. tests/core/test_vrng.c checks all of it.
#ifndef QUADWIND_VRNG_H
#define QUADWIND_VRNG_H

#include "lane/lanes.h"
#include "lane/vmath.h"
#include "quadwind/util.h"

// the generators of QW_W lanes: xoshiro256**'s four words, the spare normal and whether it
// is held (1.0 or 0.0), as qw_rng's s, spare and has_spare
typedef struct qv_rng {
  vu s[4];
  vd spare, has;
} qv_rng;

#if QW_W == 1

// width 1: the scalar generator itself (src/rng.c), three calls
static inline int qv_rng_normal3(qv_rng* g, vi fly, vd eta[3]) {
  if (!fly) {
    eta[0] = eta[1] = eta[2] = 0.0;
    return 1;
  }
  qw_rng r;
  for (int k = 0; k < 4; k++) r.s[k] = g->s[k];
  r.spare = g->spare;
  r.has_spare = g->has != 0.0;
  for (int k = 0; k < 3; k++) eta[k] = qw_rng_normal(&r);
  for (int k = 0; k < 4; k++) g->s[k] = r.s[k];
  g->spare = r.spare;
  g->has = r.has_spare ? 1.0 : 0.0;
  return 1;
}

#else

static inline vu qv_rotl_(vu x, int k) { return (x << k) | (x >> (64 - k)); }

// qw_rng_next in every lane: the output, s advanced (x * 5 and x * 9 as shifts and adds:
// no 64-bit multiply below AVX-512DQ)
static inline vu qv_rng_next_(vu s[4]) {
  const vu s1 = s[1];
  const vu r = qv_rotl_(s1 + (s1 << 2), 7);
  const vu result = r + (r << 3);
  const vu t = s1 << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = qv_rotl_(s[3], 45);
  return result;
}

// qw_rng_uniform of an output x: (x >> 11) 2^-53, the conversion exact (x >> 11 < 2^53)
static inline vd qv_rng_uniform_(vu x) {
  const vu y = x >> 11;
#if QW_W == 1
  return (vd){(double)y[0] * 0x1.0p-53};
#elif QW_W == 8 && defined(QW_AVX512)
  return __builtin_convertvector(y, vd) * 0x1.0p-53;  // AVX-512DQ's vcvtuqq2pd
#else
  // y's high 21 bits as 2^84 + hi 2^32, its low 32 as 2^52 + lo (magic exponents); the
  // first difference and the sum are exact: hi 2^32 + lo
  const vd hi = (vd)((y >> 32) | UINT64_C(0x4530000000000000)) - (0x1.0p84 + 0x1.0p52);
  const vd lo = (vd)((y & UINT64_C(0xffffffff)) | UINT64_C(0x4330000000000000));
  return (hi + lo) * 0x1.0p-53;
#endif
}

// one pair of the polar method in the lanes of `draw` (a mask): u f and v f, the two
// normals qw_rng_normal returns and keeps as the spare; the other lanes' state unchanged,
// their pair 0
static inline __attribute__((always_inline)) void qv_rng_polar_(qv_rng* g, vi draw, vd* a,
                                                                vd* b) {
  vd u = v1(0.0), v = v1(0.0), q = v1(1.0);
  vi need = draw;
  while (vany(need)) {
    vu n[4] = {g->s[0], g->s[1], g->s[2], g->s[3]};
    vd un = v1(2.0) * qv_rng_uniform_(qv_rng_next_(n)) - v1(1.0);
    vd vn = v1(2.0) * qv_rng_uniform_(qv_rng_next_(n)) - v1(1.0);
    vd qn = un * un + vn * vn;
    for (int k = 0; k < 4; k++) g->s[k] = (vu)visel(need, (vi)n[k], (vi)g->s[k]);
    u = vsel(need, un, u);
    v = vsel(need, vn, v);
    q = vsel(need, qn, q);
    need &= (qn >= v1(1.0)) | (qn == v1(0.0));
  }
  vd f = vsqrt(v1(-2.0) * qv_log(q) / q);
  *a = vsel(draw, u * f, v1(0.0));
  *b = vsel(draw, v * f, v1(0.0));
}

// three qw_rng_normal calls in each lane of `fly` (a mask), into eta[0..2]; the other lanes
// draw nothing (state unchanged, eta 0). The flying lanes must agree on whether they hold a
// spare (they do when each has drawn the same count): 1 and eta drawn, else 0 and nothing
// drawn (the caller draws lane by lane).
static inline int qv_rng_normal3(qv_rng* g, vi fly, vd eta[3]) {
  // (by vany of ands: at width 1, gcc 12.2 -O2 got `vall(~fly | held)` wrong here, true for
  // fly = -1, held = 0; -fno-tree-vrp or clang got it right)
  const int held = vany(fly & (g->has != v1(0.0))), bare = vany(fly & (g->has == v1(0.0)));
  if (held && bare) return 0;
  if (!held && !bare) {  // no lane flying
    eta[0] = eta[1] = eta[2] = v1(0.0);
    return 1;
  }
  if (bare) {
    // no spare: a pair (the first normal and the second, the spare), a pair (the third, its
    // spare held)
    vd sp;
    qv_rng_polar_(g, fly, &eta[0], &eta[1]);
    qv_rng_polar_(g, fly, &eta[2], &sp);
    g->spare = vsel(fly, sp, g->spare);
    g->has = vsel(fly, v1(1.0), g->has);
  } else {
    // the spare, then a pair (the second of which qw_rng_normal keeps as the spare and
    // hands out at once: the value stays, not held)
    eta[0] = vsel(fly, g->spare, v1(0.0));
    qv_rng_polar_(g, fly, &eta[1], &eta[2]);
    g->spare = vsel(fly, eta[2], g->spare);
    g->has = vsel(fly, v1(0.0), g->has);
  }
  return 1;
}

#endif  // QW_W

// qv_rng_normal3, or where the flying lanes disagree on the spare, qw_rng_normal lane by lane
// (the same normals, each lane its own generator's)
static inline void qv_rng_normals3(qv_rng* g, vi fly, vd eta[3]) {
  if (qv_rng_normal3(g, fly, eta)) return;
  for (int l = 0; l < QW_W; l++) {
    for (int i = 0; i < 3; i++) QW_LANE(eta[i], l) = 0.0;
    if (!QW_LANE(fly, l)) continue;
    qw_rng r;
    for (int k = 0; k < 4; k++) r.s[k] = QW_LANE(g->s[k], l);
    r.spare = QW_LANE(g->spare, l);
    r.has_spare = QW_LANE(g->has, l) != 0.0;
    for (int i = 0; i < 3; i++) QW_LANE(eta[i], l) = qw_rng_normal(&r);
    for (int k = 0; k < 4; k++) QW_LANE(g->s[k], l) = r.s[k];
    QW_LANE(g->spare, l) = r.spare;
    QW_LANE(g->has, l) = r.has_spare ? 1.0 : 0.0;
  }
}

#endif
