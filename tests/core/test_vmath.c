// Vector maths (src/lane/vmath.h). At width 4 (generic vectors, no instruction-set flags: the
// arithmetic is the same, nothing is contracted): the error of each function against the
// long double libm (64-bit mantissa) in ulps of the correctly rounded double, over sweeps
// of 10^6 points or more per domain, within the bounds vmath.h states; the special values
// of C99 Annex F, each in every lane beside others. At width 1: libm bit for bit (that
// half is this file compiled a second time with QWT_VMATH_W1, tests/core/CMakeLists.txt).
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

// the width-1 kernels, defined by the QWT_VMATH_W1 half
double qwt_w1_exp(double x);
double qwt_w1_log(double x);
double qwt_w1_atan2(double y, double x);
double qwt_w1_asin(double x);
double qwt_w1_sin(double x);
double qwt_w1_cos(double x);
void qwt_w1_sincos(double x, double* s, double* c);

#ifdef QWT_VMATH_W1

#define QW_W 1
#include "lane/lanes.h"
#include "lane/vmath.h"

double qwt_w1_exp(double x) { return qv_exp(x); }
double qwt_w1_log(double x) { return qv_log(x); }
double qwt_w1_atan2(double y, double x) { return qv_atan2(y, x); }
double qwt_w1_asin(double x) { return qv_asin(x); }
double qwt_w1_sin(double x) { return qv_sin(x); }
double qwt_w1_cos(double x) { return qv_cos(x); }
void qwt_w1_sincos(double x, double* s, double* c) { qv_sincos(x, s, c); }

#else

#define QW_W 4
#include "lane/lanes.h"
#include "lane/vmath.h"
#include "test_util.h"

// the bounds of vmath.h's table, in ulps (of the subnormal result for exp's subnormals)
#define QWT_ULP_EXP 1.1
#define QWT_ULP_EXP_SUB 1.0
#define QWT_ULP_LOG 1.0
#define QWT_ULP_ATAN2 1.8
#define QWT_ULP_ASIN 1.2
#define QWT_ULP_SIN 1.6
#define QWT_ULP_COS 1.6

// points per sweep (-DQWT_VMATH_NPT=... for a longer run)
#ifndef QWT_VMATH_NPT
#define QWT_VMATH_NPT 1000000L
#endif
#define NPT QWT_VMATH_NPT

// splitmix64: the sweeps' points
static uint64_t qwt_s = 0x9e3779b97f4a7c15u;
static uint64_t rnd64(void) {
  uint64_t z = (qwt_s += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  return z ^ (z >> 31);
}
static double rnd_unit(void) { return (double)(rnd64() >> 11) * 0x1p-53; }
static double uniform(double lo, double hi) { return lo + (hi - lo) * rnd_unit(); }
// sign * 10^e, e uniform in [elo, ehi]: log-spaced
static double logspaced(double elo, double ehi, int random_sign) {
  double v = pow(10.0, uniform(elo, ehi));
  return random_sign && (rnd64() & 1) ? -v : v;
}
static uint64_t bits(double x) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  return b;
}
static double from_bits(uint64_t b) {
  double x;
  memcpy(&x, &b, sizeof x);
  return x;
}

// |r - ref| in ulps of the double nearest ref (ulp of ref's binade, 2^-1074 at least);
// NaN against NaN and equal infinities are 0
static double ulp_err(double r, long double ref) {
  if (isnan(ref)) return isnan(r) ? 0.0 : INFINITY;
  if (isnan(r)) return INFINITY;
  double rd = (double)ref;
  if (isinf(rd) || isinf(r)) return r == rd ? 0.0 : INFINITY;
  int e;
  frexpl(fabsl(ref), &e);
  if (e - 53 < -1074) e = -1074 + 53;
  return (double)(fabsl((long double)r - ref) / ldexpl(1.0L, e - 53));
}

typedef struct {
  const char* name;
  double max, x, y;  // the worst point
  long n;
} qwt_acc;

static void acc_add(qwt_acc* a, double err, double x, double y) {
  a->n++;
  if (!(err <= a->max)) {  // NaN or larger
    a->max = err;
    a->x = x;
    a->y = y;
  }
}

static void acc_check(const qwt_acc* a, double bound) {
  print_message("vmath %-40s %8ld points: max %.3f ulp (at %.17g, %.17g)\n", a->name, a->n,
                a->max, a->x, a->y);
  if (!(a->max <= bound)) {
    print_error("%s: %.3f ulp > bound %.3f\n", a->name, a->max, bound);
    fail();
  }
}

// one-argument sweep: n points from gen, kernel f at width 4 against ref
static void sweep1(qwt_acc* a, vd (*f)(vd), long double (*ref)(long double), double (*gen)(void*),
                   void* ctx, long n, int only_subnormal_results) {
  for (long i = 0; i < n; i += QW_W) {
    double xs[QW_W];
    for (int l = 0; l < QW_W; l++) xs[l] = gen(ctx);
    vd r = f(vload(xs));
    for (int l = 0; l < QW_W; l++) {
      long double rf = ref(xs[l]);
      int sub = fabsl(rf) < (long double)DBL_MIN;
      if (only_subnormal_results >= 0 && sub != only_subnormal_results) continue;
      acc_add(a, ulp_err(r[l], rf), xs[l], 0.0);
    }
  }
}

typedef struct {
  double lo, hi;
  int logsp, sign;
} qwt_range;
static double gen_range(void* ctx) {
  const qwt_range* g = ctx;
  return g->logsp ? logspaced(g->lo, g->hi, g->sign) : uniform(g->lo, g->hi);
}
// positive finite doubles, every bit pattern alike: log-spaced over 2^-1074 .. DBL_MAX
static double gen_positive(void* ctx) {
  uint64_t top = *(const uint64_t*)ctx;
  return from_bits(1 + rnd64() % top);
}
// 1 - 10^e or 1 + 10^e (e uniform in [-16, -1]): near 1
static double gen_near1(void* ctx) {
  (void)ctx;
  double d = logspaced(-16.0, -1.0, 1);
  return 1.0 + d;
}
static double gen_asin_near1(void* ctx) {
  (void)ctx;
  double v = 1.0 - logspaced(-16.0, -1.0, 0);
  return rnd64() & 1 ? -v : v;
}
static double gen_list(void* ctx) {
  const double** p = ctx;
  return *(*p)++;
}

static vd k_exp(vd x) { return qv_exp(x); }
static vd k_log(vd x) { return qv_log(x); }
static vd k_asin(vd x) { return qv_asin(x); }
static vd k_sin(vd x) { return qv_sin(x); }
static vd k_cos(vd x) { return qv_cos(x); }
static vd k_sin2(vd x) {  // sincos's sine
  vd s, c;
  qv_sincos(x, &s, &c);
  return s;
}
static vd k_cos2(vd x) {
  vd s, c;
  qv_sincos(x, &s, &c);
  return c;
}
static long double r_exp(long double x) { return expl(x); }
static long double r_log(long double x) { return logl(x); }
static long double r_asin(long double x) { return asinl(x); }
static long double r_sin(long double x) { return sinl(x); }
static long double r_cos(long double x) { return cosl(x); }

static void test_exp(void** state) {
  (void)state;
  qwt_acc n = {"exp uniform [-708.39, 709.78]", 0, 0, 0, 0};
  qwt_acc s = {"exp uniform [-745.2, -708.39] (subnormal)", 0, 0, 0, 0};
  qwt_acc l = {"exp log-spaced |x| 1e-300 .. 709", 0, 0, 0, 0};
  qwt_acc u1 = {"exp uniform [-1, 1]", 0, 0, 0, 0};
  qwt_range r1 = {-745.2, 709.78, 0, 0}, r2 = {-745.2, -708.39, 0, 0},
            r3 = {-300.0, log10(709.0), 1, 1}, r4 = {-1.0, 1.0, 0, 0};
  sweep1(&n, k_exp, r_exp, gen_range, &r1, 2 * NPT, 0);
  sweep1(&s, k_exp, r_exp, gen_range, &r2, NPT, 1);
  sweep1(&l, k_exp, r_exp, gen_range, &r3, NPT, 0);
  sweep1(&u1, k_exp, r_exp, gen_range, &r4, NPT, -1);
  acc_check(&n, QWT_ULP_EXP);
  acc_check(&s, QWT_ULP_EXP_SUB);
  acc_check(&l, QWT_ULP_EXP);
  acc_check(&u1, QWT_ULP_EXP);
}

static void test_log(void** state) {
  (void)state;
  qwt_acc a = {"log all positive doubles (log-spaced)", 0, 0, 0, 0};
  qwt_acc b = {"log subnormals", 0, 0, 0, 0};
  qwt_acc c = {"log uniform [0.5, 2]", 0, 0, 0, 0};
  qwt_acc d = {"log 1 +- 10^[-16, -1]", 0, 0, 0, 0};
  qwt_acc e = {"log uniform [1, 1e6]", 0, 0, 0, 0};
  uint64_t all = bits(DBL_MAX), subn = bits(DBL_MIN) - 1;
  qwt_range r3 = {0.5, 2.0, 0, 0}, r5 = {1.0, 1e6, 0, 0};
  sweep1(&a, k_log, r_log, gen_positive, &all, 2 * NPT, -1);
  sweep1(&b, k_log, r_log, gen_positive, &subn, NPT, -1);
  sweep1(&c, k_log, r_log, gen_range, &r3, NPT, -1);
  sweep1(&d, k_log, r_log, gen_near1, NULL, NPT, -1);
  sweep1(&e, k_log, r_log, gen_range, &r5, NPT, -1);
  acc_check(&a, QWT_ULP_LOG);
  acc_check(&b, QWT_ULP_LOG);
  acc_check(&c, QWT_ULP_LOG);
  acc_check(&d, QWT_ULP_LOG);
  acc_check(&e, QWT_ULP_LOG);
}

static void test_asin(void** state) {
  (void)state;
  qwt_acc a = {"asin uniform [-1, 1]", 0, 0, 0, 0};
  qwt_acc b = {"asin log-spaced |x| 1e-300 .. 1", 0, 0, 0, 0};
  qwt_acc c = {"asin +-(1 - 10^[-16, -1])", 0, 0, 0, 0};
  qwt_range r1 = {-1.0, 1.0, 0, 0}, r2 = {-300.0, 0.0, 1, 1};
  sweep1(&a, k_asin, r_asin, gen_range, &r1, 2 * NPT, -1);
  sweep1(&b, k_asin, r_asin, gen_range, &r2, NPT, -1);
  sweep1(&c, k_asin, r_asin, gen_asin_near1, NULL, NPT, -1);
  acc_check(&a, QWT_ULP_ASIN);
  acc_check(&b, QWT_ULP_ASIN);
  acc_check(&c, QWT_ULP_ASIN);
}

// the doubles of |x| <= 4.1e5 nearest a multiple of pi/2 (scripts/vmath_coeffs.py
// --check-reduction): the smallest reduced arguments, sin or cos ~ +-r there
static const double qwt_hard[] = {
    45.553093477052, 91.106186954104, 182.212373908208, 364.424747816416, 728.849495632832,
    1457.698991265664, 2915.397982531328, 321307.9594422229, 1.5707963267948966,
    5830.795965062656, 3.141592653589793, 46066.74387591393, 11661.591930125313,
    1.5707963267948968, 22743.560015663308, 4.71238898038469, 91553.86390724055,
    51.83627878423159, 6.283185307179586, 39.269908169872416, 92133.48775182787,
    1.5707963267948963, 7.853981633974483, 229174.47169039503,
};

static void sincos_sweeps(const char* fn, vd (*f)(vd), long double (*ref)(long double),
                          double bound) {
  char name[5][64];
  const char* what[5] = {"uniform [-1e5, 1e5]", "uniform [-10, 10]",
                         "log-spaced |x| 1e-300 .. 1e5", "near k pi/2 (hardest)",
                         "log-spaced |x| 1e5 .. 4.1e5"};
  qwt_acc a[5];
  for (int i = 0; i < 5; i++) {
    snprintf(name[i], sizeof name[i], "%s %s", fn, what[i]);
    a[i] = (qwt_acc){name[i], 0, 0, 0, 0};
  }
  qwt_range r1 = {-1e5, 1e5, 0, 0}, r2 = {-10.0, 10.0, 0, 0}, r3 = {-300.0, 5.0, 1, 1};
  sweep1(&a[0], f, ref, gen_range, &r1, 2 * NPT, -1);
  sweep1(&a[1], f, ref, gen_range, &r2, NPT, -1);
  sweep1(&a[2], f, ref, gen_range, &r3, NPT, -1);
  qwt_range r4 = {5.0, log10(4.1e5), 1, 1};  // to the end of the reduction's range
  sweep1(&a[4], f, ref, gen_range, &r4, NPT, -1);
  // the hard list, each with both signs and its two neighbours
  double hard[4 * 6 * (sizeof qwt_hard / sizeof qwt_hard[0])];
  size_t nh = 0;
  for (size_t i = 0; i < sizeof qwt_hard / sizeof qwt_hard[0]; i++)
    for (int sg = -1; sg <= 1; sg += 2) {
      double x = sg * qwt_hard[i];
      hard[nh++] = x;
      hard[nh++] = nextafter(x, 0.0);
      hard[nh++] = nextafter(x, 2.0 * x);
    }
  while (nh % QW_W) hard[nh++] = 0.0;
  const double* p = hard;
  sweep1(&a[3], f, ref, gen_list, &p, (long)nh, -1);
  for (int i = 0; i < 5; i++) acc_check(&a[i], bound);
}

static void test_sin(void** state) {
  (void)state;
  sincos_sweeps("sin", k_sin, r_sin, QWT_ULP_SIN);
}
static void test_cos(void** state) {
  (void)state;
  sincos_sweeps("cos", k_cos, r_cos, QWT_ULP_COS);
}
// sincos: the same bits as sin and cos
static void test_sincos(void** state) {
  (void)state;
  qwt_range r1 = {-1e5, 1e5, 0, 0};
  for (long i = 0; i < NPT; i += QW_W) {
    double xs[QW_W];
    for (int l = 0; l < QW_W; l++) xs[l] = gen_range(&r1);
    vd x = vload(xs), s = k_sin2(x), c = k_cos2(x), s1 = qv_sin(x), c1 = qv_cos(x);
    for (int l = 0; l < QW_W; l++) {
      assert_true(bits(s[l]) == bits(s1[l]));
      assert_true(bits(c[l]) == bits(c1[l]));
    }
  }
}

// atan2 over all four quadrants: |x| and |y| log-spaced about a centre 10^[-4, 4], their
// ratio 10^[-300, 300]; and by angle (uniform in (-pi, pi]) and radius (10^[-3, 3])
static void test_atan2(void** state) {
  (void)state;
  qwt_acc a = {"atan2 |y/x| 1e-300 .. 1e300, all quadrants", 0, 0, 0, 0};
  qwt_acc b = {"atan2 by angle, radius 1e-3 .. 1e3", 0, 0, 0, 0};
  qwt_acc c = {"atan2 |y/x| 0.1 .. 10, |x| 1e-300 .. 1e300", 0, 0, 0, 0};
  for (int pass = 0; pass < 3; pass++) {
    qwt_acc* acc = pass == 0 ? &a : pass == 1 ? &b : &c;
    long n = pass == 0 ? 2 * NPT : NPT;
    for (long i = 0; i < n; i += QW_W) {
      double xs[QW_W], ys[QW_W];
      for (int l = 0; l < QW_W; l++) {
        if (pass == 0) {
          double cen = uniform(-4.0, 4.0), d = uniform(-300.0, 300.0);
          xs[l] = pow(10.0, cen - d / 2);
          ys[l] = pow(10.0, cen + d / 2);
        } else if (pass == 1) {
          double th = uniform(-QWT_PI, QWT_PI), rad = pow(10.0, uniform(-3.0, 3.0));
          xs[l] = rad * cos(th);
          ys[l] = rad * sin(th);
        } else {
          xs[l] = pow(10.0, uniform(-300.0, 300.0));
          ys[l] = xs[l] * pow(10.0, uniform(-1.0, 1.0));
        }
        if (pass != 1) {
          if (rnd64() & 1) xs[l] = -xs[l];
          if (rnd64() & 1) ys[l] = -ys[l];
        }
      }
      vd r = qv_atan2(vload(ys), vload(xs));
      for (int l = 0; l < QW_W; l++)
        acc_add(acc, ulp_err(r[l], atan2l(ys[l], xs[l])), ys[l], xs[l]);
    }
  }
  acc_check(&a, QWT_ULP_ATAN2);
  acc_check(&b, QWT_ULP_ATAN2);
  acc_check(&c, QWT_ULP_ATAN2);
}

// special values: each in every lane, the other lanes holding the next ones of the list;
// equal to libm bit for bit (NaN: any NaN), or within the bound where marked
static int same(double a, double b) { return (isnan(a) && isnan(b)) || bits(a) == bits(b); }

static void check_lanes1(const char* fn, vd (*f)(vd), double (*lib)(double),
                         long double (*ref)(long double), double bound, const double* xs,
                         size_t n) {
  for (size_t i = 0; i < n; i++)
    for (int l = 0; l < QW_W; l++) {
      double v[QW_W];
      for (int j = 0; j < QW_W; j++) v[j] = xs[(i + n + (size_t)j - (size_t)l) % n];
      double r = f(vload(v))[l], want = lib(xs[i]);
      // zeros, infinities, NaN: exactly libm's; others within the bound
      int exact = want == 0.0 || isinf(want) || isnan(want);
      if (exact ? !same(r, want) : !(ulp_err(r, ref(xs[i])) <= bound)) {
        print_error("%s(%a) = %a (lane %d), libm %a\n", fn, xs[i], r, l, want);
        fail();
      }
    }
}

static void test_special(void** state) {
  (void)state;
  const double inf = INFINITY, nan = NAN;
  const double e_x[] = {nan, -nan, inf, -inf, 0.0, -0.0, 710.0, 709.79, 1e300, -746.0,
                        -1e300, 0x1p-1074, -0x1p-1074, 1.0, -1.0, 0.5, 2.0, -745.2};
  check_lanes1("qv_exp", k_exp, exp, r_exp, QWT_ULP_EXP, e_x, sizeof e_x / sizeof e_x[0]);
  const double l_x[] = {nan, -nan, inf, -inf, 0.0, -0.0, -1.0, -0x1p-1074, 1.0, 2.0, 4.0,
                        0.5, 0x1p-1074, 0x1p-1022, 0x1p1023, 8.0, 0x1p-1060, -DBL_MAX};
  check_lanes1("qv_log", k_log, log, r_log, QWT_ULP_LOG, l_x, sizeof l_x / sizeof l_x[0]);
  const double a_x[] = {nan, -nan, inf, -inf, 0.0, -0.0, 1.0, -1.0, 0.5, -0.5,
                        nextafter(1.0, 2.0), -nextafter(1.0, 2.0), 2.0, -3.0, 0x1p-1074,
                        -0x1p-1074, 0x1p-600, 1e300};
  check_lanes1("qv_asin", k_asin, asin, r_asin, QWT_ULP_ASIN, a_x, sizeof a_x / sizeof a_x[0]);
  const double s_x[] = {nan, -nan, inf, -inf, 0.0, -0.0, 0x1p-1074, -0x1p-1074, 0x1p-1022,
                        -0x1p-600, 0x1p-30, -0x1p-27};
  check_lanes1("qv_sin", k_sin, sin, r_sin, QWT_ULP_SIN, s_x, sizeof s_x / sizeof s_x[0]);
  check_lanes1("qv_cos", k_cos, cos, r_cos, QWT_ULP_COS, s_x, sizeof s_x / sizeof s_x[0]);
  check_lanes1("qv_sincos sin", k_sin2, sin, r_sin, QWT_ULP_SIN, s_x, sizeof s_x / sizeof s_x[0]);
  check_lanes1("qv_sincos cos", k_cos2, cos, r_cos, QWT_ULP_COS, s_x, sizeof s_x / sizeof s_x[0]);

  // atan2: every pair of these, Annex F's cases among them
  const double t_v[] = {nan, inf, -inf, 0.0, -0.0, 1.0, -1.0, 2.5, -0.75, 0x1p-1074,
                        -0x1p-1070, DBL_MAX, -DBL_MAX, 1e308, 3e-320};
  const size_t nt = sizeof t_v / sizeof t_v[0];
  for (size_t i = 0; i < nt * nt; i++) {
    double y = t_v[i / nt], x = t_v[i % nt];
    for (int l = 0; l < QW_W; l++) {
      double vy[QW_W], vx[QW_W];
      for (int j = 0; j < QW_W; j++) {
        size_t o = (i + nt * nt * 4 + (size_t)j - (size_t)l) % (nt * nt);
        vy[j] = t_v[o / nt];
        vx[j] = t_v[o % nt];
      }
      double r = qv_atan2(vload(vy), vload(vx))[l], want = atan2(y, x);
      int ok = isinf(x) || isinf(y) || y == 0.0 || x == 0.0 || isnan(x) || isnan(y)
                   ? same(r, want)  // Annex F's exact cases
                   : ulp_err(r, atan2l(y, x)) <= QWT_ULP_ATAN2;
      if (!ok) {
        print_error("qv_atan2(%a, %a) = %a (lane %d), libm %a\n", y, x, r, l, want);
        fail();
      }
    }
  }
}

// the boundaries: exp at overflow and the subnormals' end, log and asin at their limits
static void test_edges(void** state) {
  (void)state;
  const double over = 709.782712893383973096;  // log(DBL_MAX)
  double xs[] = {over, nextafter(over, 0), nextafter(over, 800), 709.78,
                 -708.396418532264, -745.1332191019411, -745.13321910194122,
                 -744.44007192138122, -745.0, -740.0, -720.0, -708.4};
  for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
    double r = qv_exp(v1(xs[i]))[0];
    long double ref = expl(xs[i]);
    double e = ulp_err(r, ref);
    double b = fabsl(ref) < (long double)DBL_MIN ? QWT_ULP_EXP_SUB : QWT_ULP_EXP;
    if (!(e <= b) && !(isinf(r) && isinf(exp(xs[i])))) {
      print_error("qv_exp(%.17g) = %a, libm %a, %.3f ulp\n", xs[i], r, exp(xs[i]), e);
      fail();
    }
  }
  double ls[] = {DBL_MAX, DBL_MIN, 0x1p-1074, 0x1.fffffffffffffp-1023, nextafter(1.0, 0),
                 nextafter(1.0, 2), sqrt(2.0), sqrt(0.5), nextafter(sqrt(2.0), 0)};
  for (size_t i = 0; i < sizeof ls / sizeof ls[0]; i++)
    assert_true(ulp_err(qv_log(v1(ls[i]))[0], logl(ls[i])) <= QWT_ULP_LOG);
  double as[] = {1.0, -1.0, 0.5, nextafter(0.5, 1), nextafter(0.5, 0), nextafter(1.0, 0)};
  for (size_t i = 0; i < sizeof as / sizeof as[0]; i++)
    assert_true(ulp_err(qv_asin(v1(as[i]))[0], asinl(as[i])) <= QWT_ULP_ASIN);
}

// width 1 is libm, bit for bit
static void test_width1(void** state) {
  (void)state;
  qwt_range re = {-745.2, 709.9, 0, 0}, rs = {-1e5, 1e5, 0, 0}, ra = {-1.0, 1.0, 0, 0};
  uint64_t all = bits(DBL_MAX);
  for (long i = 0; i < NPT / 4; i++) {
    double x = gen_range(&re), lx = gen_positive(&all), sx = gen_range(&rs),
           ax = gen_range(&ra), ty = logspaced(-300, 300, 1), tx = logspaced(-300, 300, 1);
    assert_true(bits(qwt_w1_exp(x)) == bits(exp(x)));
    assert_true(bits(qwt_w1_log(lx)) == bits(log(lx)));
    assert_true(bits(qwt_w1_sin(sx)) == bits(sin(sx)));
    assert_true(bits(qwt_w1_cos(sx)) == bits(cos(sx)));
    assert_true(bits(qwt_w1_asin(ax)) == bits(asin(ax)));
    assert_true(bits(qwt_w1_atan2(ty, tx)) == bits(atan2(ty, tx)));
    double s, c;
    qwt_w1_sincos(sx, &s, &c);
    assert_true(bits(s) == bits(sin(sx)) && bits(c) == bits(cos(sx)));
  }
  const double sp[] = {0.0, -0.0, INFINITY, -INFINITY, 0x1p-1074, -1.0, 1.0, 2.0};
  for (size_t i = 0; i < sizeof sp / sizeof sp[0]; i++) {
    double x = sp[i];
    assert_true(same(qwt_w1_exp(x), exp(x)) && same(qwt_w1_log(x), log(x)));
    assert_true(same(qwt_w1_sin(x), sin(x)) && same(qwt_w1_cos(x), cos(x)));
    assert_true(same(qwt_w1_asin(x), asin(x)));
    for (size_t j = 0; j < sizeof sp / sizeof sp[0]; j++)
      assert_true(same(qwt_w1_atan2(x, sp[j]), atan2(x, sp[j])));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exp),     cmocka_unit_test(test_log),
      cmocka_unit_test(test_asin),    cmocka_unit_test(test_sin),
      cmocka_unit_test(test_cos),     cmocka_unit_test(test_sincos),
      cmocka_unit_test(test_atan2),   cmocka_unit_test(test_special),
      cmocka_unit_test(test_edges),   cmocka_unit_test(test_width1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

#endif
