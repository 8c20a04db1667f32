// Lanes: the values the step's stages work on (docs/architecture.md, "One physics"). A
// translation unit defines QW_W (1, 2, 4 or 8) before including this header; the stages
// (aero.h, rigid_body.h, ...) are then compiled for that many vehicles at once:
//   QW_W 1: vd is a plain double, vi an int mask (0 or 1), libm: the single-vehicle step
//           (qw_step) and the batch's width 1, the same arithmetic and the same bits;
//   QW_W 2, 4, 8: GCC/Clang generic vectors (masks -1 or 0), the batch's wider kernels
//           (src/batch/batch_w2.c, _w4.c with AVX2, _w8.c with AVX-512F), whose includer sets the
//           instruction set.
// Everything but the few operations below is plain C arithmetic, rounded lane by lane as the
// scalar code rounds it. Masks are combined with & and |, negated with vnot (not ~).
#ifndef QUADWIND_LANES_H
#define QUADWIND_LANES_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#ifndef QW_W
#define QW_W 1
#endif
#if QW_W != 1 && QW_W != 2 && QW_W != 4 && QW_W != 8
#error "QW_W must be 1, 2, 4 or 8"
#endif

#if QW_W == 1

typedef double vd;
typedef int64_t vi;  // a mask: 0 or 1
typedef uint64_t vu;

#define QW_LANE(x, l) (*((void)(l), &(x)))  // lane l of x (an lvalue)

static inline vd v1(double x) { return x; }
static inline vi vi1(int64_t x) { return x; }
static inline vd vload(const double* p) { return *p; }
static inline void vstore(double* p, vd v) { *p = v; }
static inline vd vsel(vi m, vd a, vd b) { return m ? a : b; }
static inline vi visel(vi m, vi a, vi b) { return m ? a : b; }
static inline int vany(vi m) { return m != 0; }
static inline int vall(vi m) { return m != 0; }
static inline vi vnot(vi m) { return !m; }
static inline vd vabs(vd x) { return fabs(x); }
static inline vd vcopysign(vd a, vd b) { return copysign(a, b); }
static inline vd vsqrt(vd x) { return sqrt(x); }
static inline vd vrint(vd x) { return rint(x); }
static inline vi visfinite(vd x) { return fabs(x) <= DBL_MAX; }

#else

// the instruction set: the compiler's (-m flags, #pragma GCC target) or the includer's
// QW_ISA_AVX512 / QW_ISA_AVX (src/batch/batch_w8.c, batch_w4.c: clang's target attribute sets no macro)
#if defined(__AVX512F__) || defined(QW_ISA_AVX512)
#define QW_AVX512 1
#endif
#if defined(__AVX__) || defined(QW_ISA_AVX) || defined(QW_AVX512)
#define QW_AVX 1
#endif
#if defined(QW_AVX)
#include <immintrin.h>
#endif

typedef double vd __attribute__((vector_size(8 * QW_W)));   // QW_W doubles
typedef int64_t vi __attribute__((vector_size(8 * QW_W)));  // QW_W integers; masks: -1 or 0
typedef uint64_t vu __attribute__((vector_size(8 * QW_W)));

#define QW_LANE(x, l) ((x)[l])

// every lane x (a broadcast: `(vd){0} + x` would add, and -0 + 0 is +0)
static inline vd v1(double x) {
#if QW_W == 8 && defined(QW_AVX512)
  return (vd)_mm512_set1_pd(x);
#elif QW_W == 4 && defined(QW_AVX)
  return (vd)_mm256_set1_pd(x);
#else
  vd r = {0};
  for (int i = 0; i < QW_W; i++) r[i] = x;
  return r;
#endif
}
static inline vi vi1(int64_t x) {
#if QW_W == 8 && defined(QW_AVX512)
  return (vi)_mm512_set1_epi64(x);
#elif QW_W == 4 && defined(QW_AVX)
  return (vi)_mm256_set1_epi64x(x);
#else
  vi r = {0};
  for (int i = 0; i < QW_W; i++) r[i] = x;
  return r;
#endif
}
// loads and stores of doubles (any 8-byte alignment), typed as doubles: a store through them
// cannot change a pointer or an integer, so the compiler keeps such values (the batch's row
// addresses) in registers across them, which it cannot across memcpy's
typedef double vd_u8 __attribute__((vector_size(8 * QW_W), aligned(8)));
static inline vd vload(const double* p) { return *(const vd_u8*)p; }
static inline void vstore(double* p, vd v) { *(vd_u8*)p = v; }

// m ? a : b, lane by lane (m from a comparison: -1 or 0)
static inline vd vsel(vi m, vd a, vd b) {
#if QW_W == 8 && defined(QW_AVX512)
  return (vd)_mm512_mask_blend_pd(_mm512_movepi64_mask((__m512i)m), (__m512d)b, (__m512d)a);
#elif QW_W == 4 && defined(QW_AVX)
  return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)m);
#else
  return (vd)((m & (vi)a) | (~m & (vi)b));
#endif
}
static inline vi visel(vi m, vi a, vi b) { return (m & a) | (~m & b); }
// some lane's mask set; every lane's
static inline int vany(vi m) {
#if QW_W == 8 && defined(QW_AVX512)
  return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#elif QW_W == 4 && defined(QW_AVX)
  return _mm256_movemask_pd((__m256d)m) != 0;
#else
  int64_t r = 0;
  for (int i = 0; i < QW_W; i++) r |= m[i];
  return r != 0;
#endif
}
static inline int vall(vi m) {
#if QW_W == 8 && defined(QW_AVX512)
  return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) == 0xFF;
#elif QW_W == 4 && defined(QW_AVX)
  return _mm256_movemask_pd((__m256d)m) == 0xF;
#else
  int64_t r = -1;
  for (int i = 0; i < QW_W; i++) r &= m[i];
  return r != 0;
#endif
}
static inline vi vnot(vi m) { return ~m; }

static inline vd vabs(vd x) { return (vd)((vi)x & vi1(INT64_MAX)); }
// |a| with the sign of b, as copysign
static inline vd vcopysign(vd a, vd b) {
  return (vd)(((vi)a & vi1(INT64_MAX)) | ((vi)b & vi1(INT64_MIN)));
}
// finite: not NaN, not +-Inf
static inline vi visfinite(vd x) { return vabs(x) <= v1(DBL_MAX); }

// correctly rounded square root (IEEE), as sqrt()
static inline vd vsqrt(vd x) {
#if QW_W == 8 && defined(QW_AVX512)
  return (vd)_mm512_sqrt_pd((__m512d)x);
#elif QW_W == 4 && defined(QW_AVX)
  return (vd)_mm256_sqrt_pd((__m256d)x);
#else
  vd r = x;
  for (int i = 0; i < QW_W; i++) r[i] = sqrt(x[i]);
  return r;
#endif
}

// round to the nearest integer, ties to even (as rint in the default rounding mode): the
// 2^52 trick, exact for |x| < 2^52 (x itself beyond), the same at every width
static inline vd vrint(vd x) {
  const vd big = v1(4503599627370496.0);
  vd a = vabs(x), r = (a + big) - big;
  return vsel(a < big, vcopysign(r, x), x);
}

#endif

// as the scalar code's ternaries: a < b ? a : b, a > b ? a : b; qw_clamp(x, lo, hi):
// x < lo ? lo : (x > hi ? hi : x) (at width 1 the ternaries themselves, which compile to
// minsd and maxsd where a mask would not)
#if QW_W == 1
static inline vd vmin(vd a, vd b) { return a < b ? a : b; }
static inline vd vmax(vd a, vd b) { return a > b ? a : b; }
static inline vd vclamp(vd x, vd lo, vd hi) { return x < lo ? lo : (x > hi ? hi : x); }
#else
static inline vd vmin(vd a, vd b) { return vsel(a < b, a, b); }
static inline vd vmax(vd a, vd b) { return vsel(a > b, a, b); }
static inline vd vclamp(vd x, vd lo, vd hi) { return vsel(x < lo, lo, vsel(x > hi, hi, x)); }
#endif

// W consecutive rows' lanes: n rows of the batch's structure of arrays (stride doubles
// apart, from p) into n lane values, and back (the stages' state structs are made of vd only)
static inline void vload_rows(vd* x, const double* p, size_t stride, int n) {
  for (int k = 0; k < n; k++) x[k] = vload(p + (size_t)k * stride);
}
static inline void vstore_rows(double* p, size_t stride, const vd* x, int n) {
  for (int k = 0; k < n; k++) vstore(p + (size_t)k * stride, x[k]);
}

#endif
