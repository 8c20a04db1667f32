// Vector maths of the batched step: exp, log, atan2, asin, sin, cos (and sin and cos
// together) lane by lane on the lanes of src/lane/lanes.h, which the includer includes first.
//
// QW_W == 1: each function is the libm call on the one lane, so the batch at width 1 is
// bit for bit the single-vehicle code.
//
// QW_W > 1: branch-free kernels, the same in every lane: a range reduction, a polynomial,
// special values by selects. No libm call and no table; the constants and the
// polynomials (minimax on the relative error of the result) come from
// scripts/vmath_coeffs.py. Plain adds and multiplies (the build contracts nothing into
// an FMA), so a width gives the same bits whatever instruction set it is compiled for.
// The results are not those of libm bit for bit; their error against the correctly
// rounded result, in ulps, measured by tests/core/test_vmath.c against the long double
// libm over sweeps of 10^6 points or more per domain (in brackets: the same sweeps with
// 25 times the points), and the bound that test asserts:
//
//   function   domains swept                              max error (25x)   bound  ops
//   qv_exp     [-708.4, 709.78]; |x| 1e-300..709, log;     0.963 (0.971)     1.1    42
//              [-1, 1]
//              [-745.2, -708.4] (subnormal results)        0.764 (0.761)     1.0 *
//   qv_log     all positive doubles (log); subnormals;     0.821 (0.854)     1.0    43
//              [0.5, 2]; 1 +- 10^[-16, -1]; [1, 1e6]
//   qv_atan2   all quadrants, |y/x| 1e-300..1e300;         1.452 (1.554)     1.8    69
//              by angle, radius 1e-3..1e3
//   qv_asin    [-1, 1]; |x| 1e-300..1; 1 - 10^[-16, -1]    1.091 (1.106)     1.2    47
//   qv_sin     [-1e5, 1e5]; [-10, 10]; |x| 1e-300..4.1e5   1.479 (1.508)     1.6    49
//   qv_cos     the same                                    1.474 (1.522)     1.6    50
//   qv_sincos  sin and cos, the same bits as each                                   56
//   * in ulps of the subnormal (2^-1074)
//
// The bounds are those of the error analysis, each at least the measured maximum:
// exp, log: the final rounding and the reduced argument's; sin, cos: r = x - k pi/2
// rounded once (k != 0), up to 1 ulp where sin r is in the binade below r, plus the
// final rounding; atan2: the division's rounding (and num + den's above t = 1/2); asin:
// sqrt's above |x| = 1/2. "ops" counts the vector operations of one call in the source:
// adds, multiplies, divides, square roots, compares, selects (one blend each), integer
// and bitwise ops (compiled for AVX-512 at width 8: 44 to 95 instructions a call, the
// constants' loads included).
//
// Special values as C99 Annex F (NaN in, NaN out; signs of zeros kept):
//   exp: +Inf above 709.78, 0 below -745.13, subnormal results rounded once (2^k is
//        applied as two normal factors); exp(+-Inf) = +Inf, 0.
//   log: log(+-0) = -Inf, log(x < 0) = NaN, log(+Inf) = +Inf; subnormals as normals.
//   atan2: all of Annex F's zeros and infinities (atan2(+-0, -0) = +-pi, atan2(+-Inf,
//        -Inf) = +-3pi/4, ...); huge and subnormal arguments without overflow.
//   asin: |x| > 1 -> NaN.
//   sin, cos: +-Inf -> NaN. k = rint(x 2/pi), r = x - k pi/2 with pi/2 in three parts
//        (Cody-Waite; 35, 35 and 53 bits) and the second difference's rounding carried
//        into the third: r is rounded once for |k| < 2^18, i.e. |x| < 4.1e5, where the
//        bound holds (swept to 4.1e5; the hardest arguments, the doubles nearest k pi/2,
//        in the test). Beyond, k pi/2's first part is rounded: r is off by up to half an
//        ulp of x, the result that of a neighbouring argument (relative accuracy lost
//        near the zeros); from |x| ~ 2^51 on the results are meaningless.
#ifndef QUADWIND_VMATH_H
#define QUADWIND_VMATH_H

#ifndef QUADWIND_LANES_H
#error "include lanes.h before vmath.h"
#endif

#include <math.h>
#include <stdint.h>

#if QW_W == 1

static inline vd qv_exp(vd x) { return exp(x); }
static inline vd qv_log(vd x) { return log(x); }
static inline vd qv_atan2(vd y, vd x) { return atan2(y, x); }
static inline vd qv_asin(vd x) { return asin(x); }
static inline vd qv_sin(vd x) { return sin(x); }
static inline vd qv_cos(vd x) { return cos(x); }
static inline void qv_sincos(vd x, vd* s, vd* c) {
  *s = sin(x);
  *c = cos(x);
}

#else

// each function once per translation unit, called: the batch's kernel stays small enough for
// the instruction cache (inlined at every call, it was several times larger and slower)
#define QV_OUTLINE __attribute__((noinline, unused))

static inline vu qv_u1_(uint64_t x) { return (vu){0} + x; }

// 1.5 * 2^52: (t + SHIFT) - SHIFT is t rounded to an integer k (ties to even, |t| < 2^51),
// and the low bits of t + SHIFT are k's
#define QV_SHIFT 6755399441055744.0
#define QV_SHIFT_BITS UINT64_C(0x4338000000000000)
#define QV_INF ((double)INFINITY)
#define QV_SIGN INT64_MIN

// reductions (scripts/vmath_coeffs.py)
#define QV_LOG2E 1.4426950408889634
#define QV_LN2_HI 0.69314718055989033  // 42 bits: k ln2_hi exact for |k| < 2^11
#define QV_LN2_LO 5.4979230187083712e-14
#define QV_2OPI 0.63661977236758138
#define QV_PIO2_1 1.5707963267923333  // 35 bits: k pio2_1 exact for |k| < 2^18
#define QV_PIO2_2 2.5633441515839558e-12  // 35 bits
#define QV_PIO2_3 1.0562999066987428e-23
#define QV_PIO2_HI 1.5707963267948966
#define QV_PIO2_LO 6.123233995736766e-17
#define QV_PIO4_HI 0.78539816339744828  // 50 bits: k pio4_hi exact for k <= 4
#define QV_PIO4_LO 3.061616997868383e-17

// e^x = 2^k e^r, k = rint(x / ln2), r = x - k ln2 (ln2 in two parts: |r| <= ln2/2, the
// first product and difference exact), e^r = 1 + r + r^2 Q(r) (Q: 10 terms, relative
// error 2^-57.8); 2^k as 2^(k>>1) 2^(k - (k>>1)), both normal, so a subnormal result is
// rounded once. x is clamped to [-746, 710] first: beyond, the same arithmetic gives 0
// or +Inf; NaN passes the clamp and propagates.
static inline vd qv_exp(vd x) {
  vd xc = vclamp(x, v1(-746.0), v1(710.0));
  vd t = xc * QV_LOG2E + QV_SHIFT;
  vd kd = t - QV_SHIFT;
  vd r = (xc - kd * QV_LN2_HI) - kd * QV_LN2_LO;
  vd q = v1(2.5020694730289756e-08);
  q = q * r + 2.7630718021611834e-07;
  q = q * r + 2.7557530735604185e-06;
  q = q * r + 2.4801491838192307e-05;
  q = q * r + 0.00019841269557690879;
  q = q * r + 0.0013888888944806003;
  q = q * r + 0.0083333333334759761;
  q = q * r + 0.041666666666525798;
  q = q * r + 0.16666666666666435;
  q = q * r + 0.50000000000000111;
  vd p = 1.0 + (r + (r * r) * q);
  vi k = (vi)((vu)t - QV_SHIFT_BITS);  // |k| <= 1077
  vi k1 = k >> 1, k2 = k - k1;
  vd s1 = (vd)(((vu)k1 + 1023u) << 52), s2 = (vd)(((vu)k2 + 1023u) << 52);
  return (p * s1) * s2;
}

// log x = e ln2 + log(1 + f), x = 2^e (1 + f), 1 + f in [sqrt(1/2), sqrt 2) (subnormals
// scaled by 2^54 first; f exact); with s = f / (2 + f), z = s^2,
// log(1 + f) = f - f^2/2 + s (f^2/2 + z P(z)) (P: 7 terms, error 2^-59.5 of 2s), ln2 in
// two parts (e ln2_hi exact).
static QV_OUTLINE vd qv_log(vd x) {
  const uint64_t sqrt_half = UINT64_C(0x3fe6a09e667f3bcd);  // sqrt(1/2), rounded
  vi sub = x < 0x1p-1022;
  vd xs = vsel(sub, x * 0x1p54, x);
  // + (1 - sqrt(1/2))'s mantissa: carries into the exponent when 1 + f >= sqrt 2
  vu u = (vu)xs + (UINT64_C(0x3ff0000000000000) - sqrt_half);
  vd m = (vd)((u & qv_u1_(UINT64_C(0x000fffffffffffff))) + sqrt_half);
  vu eb = (u >> 52) + (vu)visel(sub, vi1((int64_t)(QV_SHIFT_BITS - 1077)),
                                vi1((int64_t)(QV_SHIFT_BITS - 1023)));
  vd e = (vd)eb - QV_SHIFT;
  vd f = m - 1.0;
  vd hf = (0.5 * f) * f;
  vd s = f / (2.0 + f);
  vd z = s * s;
  vd q = v1(0.14795866777537531);
  q = q * z + 0.1531406384628605;
  q = q * z + 0.18183563570110084;
  q = q * z + 0.22222198593476419;
  q = q * z + 0.28571428742114535;
  q = q * z + 0.39999999999416408;
  q = q * z + 0.6666666666666734;
  vd rz = z * q;
  vd r = e * QV_LN2_HI + (f - (hf - (s * (hf + rz) + e * QV_LN2_LO)));
  return vsel(x > 0.0, vsel(x < QV_INF, r, x), vsel(x == 0.0, v1(-QV_INF), v1(NAN)));
}

// sin and cos of r = x - k pi/2, |r| <= pi/4, k = rint(x 2/pi) (low bits in *k):
// sin r = r + r z S(z), cos r = 1 - (z/2 - z^2 C(z)), z = r^2 (S, C: 6 terms, relative
// error 2^-57.9 and 2^-63.9)
static inline void qv_sincos_r_(vd x, vd* sr, vd* cr, vi* k) {
  vd t = x * QV_2OPI + QV_SHIFT;
  vd kd = t - QV_SHIFT;
  // t1 exact; t2 exact when |r| < 2^-20, else rounded: e2 = -(its error), exact
  vd t1 = x - kd * QV_PIO2_1, w2 = kd * QV_PIO2_2;
  vd t2 = t1 - w2, e2 = (t1 - t2) - w2;
  vd r = t2 - (kd * QV_PIO2_3 - e2);
  vd z = r * r;
  vd s = v1(1.5895433289228515e-10);
  s = s * z + -2.5050734389256567e-08;
  s = s * z + 2.7557313538514234e-06;
  s = s * z + -0.00019841269829358528;
  s = s * z + 0.0083333333333218407;
  s = s * z + -0.1666666666666663;
  // r's sign on the sum too: sin(-0) = -0 (the sum of -0 and the +0 of r z S is +0)
  *sr = (vd)((vi)(r + (r * z) * s) | ((vi)r & QV_SIGN));
  vd c = v1(-1.1358732776515407e-11);
  c = c * z + 2.0875705114999548e-09;
  c = c * z + -2.7557314215299134e-07;
  c = c * z + 2.4801587288997482e-05;
  c = c * z + -0.0013888888888873338;
  c = c * z + 0.041666666666666595;
  *cr = 1.0 - (0.5 * z - (z * z) * c);
  *k = (vi)t;
}

// the quadrant k: k odd takes the other polynomial, k & 2 flips the sign
static inline vd qv_quadrant_(vi k, vd sr, vd cr) {
  vd v = vsel((k & 1) != 0, cr, sr);
  return (vd)((vu)v ^ (((vu)k & 2u) << 62));
}

static QV_OUTLINE vd qv_sin(vd x) {
  vd sr, cr;
  vi k;
  qv_sincos_r_(x, &sr, &cr, &k);
  return qv_quadrant_(k, sr, cr);
}

static QV_OUTLINE vd qv_cos(vd x) {
  vd sr, cr;
  vi k;
  qv_sincos_r_(x, &sr, &cr, &k);
  return qv_quadrant_(k + 1, sr, cr);
}

static QV_OUTLINE void qv_sincos(vd x, vd* s, vd* c) {
  vd sr, cr;
  vi k;
  qv_sincos_r_(x, &sr, &cr, &k);
  *s = qv_quadrant_(k, sr, cr);
  *c = qv_quadrant_(k + 1, sr, cr);
}

// asin |x| = s + s z P(z) for |x| <= 1/2 (s = |x|, z = x^2), pi/2 - 2 (s + s z P(z)) above
// (z = (1 - |x|)/2 exact, s = sqrt z), P: 13 terms, relative error 2^-59.9; pi/2 in two
// parts. |x| > 1 makes z < 0 and sqrt z NaN.
static QV_OUTLINE vd qv_asin(vd x) {
  vd a = vabs(x);
  vi big = a > 0.5;
  vd z = vsel(big, 0.5 - 0.5 * a, a * a);
  vd s = vsel(big, vsqrt(z), a);
  vd q = v1(0.032626502595606767);
  q = q * z + -0.02099549696662566;
  q = q * z + 0.021704785928569829;
  q = q * z + 0.0037075703543793283;
  q = q * z + 0.010779924046907984;
  q = q * z + 0.011398975408017242;
  q = q * z + 0.013980812148075453;
  q = q * z + 0.017351612785587084;
  q = q * z + 0.022372214939452524;
  q = q * z + 0.03038194270975068;
  q = q * z + 0.044642857174562948;
  q = q * z + 0.074999999999708647;
  q = q * z + 0.1666666666666676;
  vd p = (s * z) * q;  // asin s - s
  // s = sh + sl, sh of 26 bits: pi/2_hi - 2 sh is exact
  vd sh = (vd)((vu)s & qv_u1_(UINT64_C(0xfffffffff8000000))), sl = s - sh;
  vd rb = (QV_PIO2_HI - 2.0 * sh) - (2.0 * (sl + p) - QV_PIO2_LO);
  return vcopysign(vsel(big, rb, s + p), x);
}

// atan2(y, x): t = num / den = min(|x|,|y|) / max(|x|,|y|) in [0, 1]; above 1/2,
// atan t = pi/4 + atan u with u = (num - den) / (num + den) in [-1/3, 0] (the numerator
// exact), else u = t; atan u = u + u z P(z), z = u^2, |u| <= 1/2 (P: 12 terms, relative
// error 2^-57.8). The angle is k pi/4 +- atan u, k in 0..4 (|y| > |x|: pi/2 - ..., x < 0
// or -0: pi - ...; pi/4 in two parts; k pi/4_hi + u's leading bits exact), y's sign. Special
// lanes before the division: both infinite -> 1/1, both zero -> 0/1; above 2^1022 both
// scaled by 1/4 so that num + den is finite.
static QV_OUTLINE vd qv_atan2(vd y, vd x) {
  vd ax = vabs(x), ay = vabs(y);
  vi sw = ay > ax;
  vd num = vsel(sw, ax, ay), den = vsel(sw, ay, ax);
  vi inf = (num == QV_INF) & (den == QV_INF);
  num = vsel(inf, v1(1.0), num);
  den = vsel(inf | (den == 0.0), v1(1.0), den);
  vd sc = vsel(den > 0x1p1022, v1(0.25), v1(1.0));
  num = num * sc;
  den = den * sc;
  vi m = num > 0.5 * den;  // num - den exact (Sterbenz)
  vd u = vsel(m, num - den, num) / vsel(m, num + den, den);
  vd z = u * u;
  vd q = v1(0.010115936394672094);
  q = q * z + -0.027433684019043187;
  q = q * z + 0.041864280559326374;
  q = q * z + -0.05121979671597978;
  q = q * z + 0.058582933199698338;
  q = q * z + -0.066638098395628204;
  q = q * z + 0.07692073842361391;
  q = q * z + -0.09090896240723724;
  q = q * z + 0.11111110659499768;
  q = q * z + -0.14285714276383435;
  q = q * z + 0.19999999999903093;
  q = q * z + -0.33333333333332982;
  vd t = (u * z) * q;  // atan u - u
  vd k = (vd)(m & (vi)v1(1.0));
  k = vsel(sw, 2.0 - k, k);
  vi xn = (vi)x < 0;
  k = vsel(xn, 4.0 - k, k);
  vi flip = (sw ^ xn) & QV_SIGN;
  u = (vd)((vi)u ^ flip);
  t = (vd)((vi)t ^ flip);
  // u = uh + ul, uh a multiple of 2^-50 as k pi/4_hi: their sum is exact
  vd uh = (u + 6.0) - 6.0, ul = u - uh;
  vd r = (k * QV_PIO4_HI + uh) + ((t + ul) + k * QV_PIO4_LO);  // in [0, pi]
  return (vd)((vi)r | ((vi)y & QV_SIGN));
}

#endif
#endif
