// quadwind campaign: printf's "%.17g" of a double, byte for byte, about ten
// times faster (runs.csv writes 14 numbers a run). The 17 significant digits
// are the exact value v * 10^q (q = 16 - floor(log10 v)) rounded to the
// nearest integer, with 10^q taken to 128 bits: the product's error is below
// 2^-70, so the rounding is decided unless the fraction lies within 2^-64 of
// one half, and there (and for anything unusual) snprintf itself answers.
// tests/campaign/test_campaign_stats.c compares the two on millions of values.
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "campaign_internal.h"

#define QMIN (-292)  // 10^q for q in [QMIN, QMAX]: every finite double's 17 digits
#define QMAX 341
#define NQ (QMAX - QMIN + 1)

__extension__ typedef unsigned __int128 u128;

static struct {
  u128 c;  // floor(10^q * 2^-b), in [2^127, 2^128)
  int b;
} pow10_[NQ];

static atomic_uchar ready[NQ];

// ---- the table, with exact big integers (little-endian 64-bit words)

enum { W = 24 };  // 1536 bits: 10^341 and 2^1280 / 10^292 fit
typedef struct big {
  uint64_t w[W];
} big;

static int bits(const big* x) {
  for (int i = W - 1; i >= 0; i--)
    if (x->w[i]) return 64 * i + 64 - __builtin_clzll(x->w[i]);
  return 0;
}

static void mul10(big* x) {
  u128 carry = 0;
  for (int i = 0; i < W; i++) {
    u128 p = (u128)x->w[i] * 10u + carry;
    x->w[i] = (uint64_t)p;
    carry = p >> 64;
  }
}

static int bit(const big* x, int i) { return (int)((x->w[i / 64] >> (i % 64)) & 1u); }

// the 128 bits of x from bit `top` down (top + 1 = bits(x))
static u128 top128(const big* x, int top) {
  u128 c = 0;
  for (int i = top; i > top - 128; i--) c = (c << 1) | (u128)(unsigned)(i >= 0 ? bit(x, i) : 0);
  return c;
}

static int ge(const big* a, const big* b) {
  for (int i = W - 1; i >= 0; i--)
    if (a->w[i] != b->w[i]) return a->w[i] > b->w[i];
  return 1;
}

static void sub(big* a, const big* b) {
  uint64_t borrow = 0;
  for (int i = 0; i < W; i++) {
    uint64_t x = a->w[i], y = b->w[i];
    uint64_t d = x - y - borrow;
    borrow = (x < y) || (x - y < borrow);
    a->w[i] = d;
  }
}

static void shl1(big* a) {
  for (int i = W - 1; i > 0; i--) a->w[i] = (a->w[i] << 1) | (a->w[i - 1] >> 63);
  a->w[0] <<= 1;
}

// entry q of the table (each worked out once, when first needed; two threads
// working one out at once write the same bits)
static void entry(int q) {
  big p;
  memset(&p, 0, sizeof p);
  p.w[0] = 1;
  for (int i = 0; i < (q < 0 ? -q : q); i++) mul10(&p);
  if (q >= 0) {
    // the top 128 bits of the integer 10^q
    int n = bits(&p);
    pow10_[q - QMIN].c = top128(&p, n - 1);
    pow10_[q - QMIN].b = n - 128;
  } else {
    // 1 / 10^-q by long division of 2^e, e where the quotient has 128 bits:
    // shift-and-subtract from the remainder 1
    big r;
    memset(&r, 0, sizeof r);
    r.w[0] = 1;
    int k = bits(&p) - 1 + 128;
    u128 qt = 0;
    int got = 0, e = 0;
    for (int i = 0; i <= k + 1 && got < 128; i++) {
      if (ge(&r, &p)) {
        sub(&r, &p);
        qt = (qt << 1) | 1u;
        got++;
      } else if (got) {
        qt <<= 1;
        got++;
      }
      e = i;
      shl1(&r);
    }
    // qt = floor(2^e / 10^-q) with 128 bits: 10^q = qt * 2^-e
    pow10_[q - QMIN].c = qt;
    pow10_[q - QMIN].b = -e;
  }
  atomic_store_explicit(&ready[q - QMIN], 1, memory_order_release);
}

// ---- formatting

static const char pairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// the 8 digits of n < 10^8 into d
static void digits8(uint32_t n, char* d) {
  for (int i = 6; i >= 0; i -= 2) {
    memcpy(d + i, pairs + 2 * (n % 100), 2);
    n /= 100;
  }
}

// the 17 digits of n < 10^17 (leading zeros kept) into d
static void digits17(uint64_t n, char* d) {
  d[0] = (char)('0' + n / 10000000000000000ULL);
  n %= 10000000000000000ULL;
  digits8((uint32_t)(n / 100000000u), d + 1);
  digits8((uint32_t)(n % 100000000u), d + 9);
}

// the 64 bits of w (192 bits, w[3] = 0) from bit s (< 192) up
static uint64_t bits64(const uint64_t* w, int s) {
  int i = s / 64, o = s % 64;
  return o ? (w[i] >> o) | (w[i + 1] << (64 - o)) : w[i];
}

// v > 0 finite: the 17 digits (d) and the decimal exponent (*x) of %.17g; 0,
// or -1 if the rounding is too close to call
static int seventeen(double v, char* d, int* x) {
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  int ex = (int)((u >> 52) & 0x7ff);
  uint64_t m = u & ((1ULL << 52) - 1);
  int e2;
  if (ex == 0) {
    e2 = -1074;
  } else {
    m |= 1ULL << 52;
    e2 = ex - 1075;
  }
  int k = 63 - __builtin_clzll(m) + e2;  // 2^k <= v < 2^(k + 1)
  int E = (int)floor((double)k * 0.30102999566398119521);
  for (int tries = 0; tries < 3; tries++) {
    int q = 16 - E;
    if (q < QMIN || q > QMAX) return -1;
    if (!atomic_load_explicit(&ready[q - QMIN], memory_order_acquire)) entry(q);
    u128 c = pow10_[q - QMIN].c;
    // m * c: 53 x 128 bits into three words
    u128 lo = (u128)m * (uint64_t)c, hi = (u128)m * (uint64_t)(c >> 64);
    uint64_t w0 = (uint64_t)lo;
    u128 mid = (lo >> 64) + (uint64_t)hi;
    uint64_t w1 = (uint64_t)mid;
    uint64_t w2 = (uint64_t)((hi >> 64) + (mid >> 64));
    int f = -(e2 + pow10_[q - QMIN].b);  // fraction bits of m * c * 2^(e2 + b)
    if (f < 64 || f > 191) return -1;
    const uint64_t w[4] = {w0, w1, w2, 0};
    if (f < 128 && (w2 >> (f - 64))) {  // the integer part needs more than 64 bits
      E++;
      continue;
    }
    uint64_t ip = bits64(w, f), fr = bits64(w, f - 64);
    if (ip >= 100000000000000000ULL && ip < 1000000000000000000ULL) {
      // E one too small (a third of the time): t / 10, its fraction exact to
      // the same 2^-64, rather than the product again
      u128 r = ((u128)(ip % 10) << 64) | fr;
      ip /= 10;
      fr = (uint64_t)(r / 10);
      E++;
    }
    if (ip >= 100000000000000000ULL) {
      E++;
      continue;
    }
    if (ip < 10000000000000000ULL) {
      E--;
      continue;
    }
    // the true fraction lies in [fr, fr + 2^-70) (units of 2^-64): close to
    // one half, the exact value decides (ties go to even): snprintf
    const uint64_t half = 1ULL << 63;
    if (fr >= half - 4 && fr <= half + 4) return -1;
    uint64_t n = ip + (fr > half ? 1 : 0);
    if (n == 100000000000000000ULL) {
      n = 10000000000000000ULL;
      E++;
    }
    digits17(n, d);
    *x = E;
    return 0;
  }
  return -1;
}

size_t qwc_fmt17(char* buf, size_t sz, double v) {
  char d[17];
  int x = 0;
  if (sz < 32 || !isfinite(v) || v == 0.0 || seventeen(fabs(v), d, &x)) {
    int n = snprintf(buf, sz, "%.17g", v);
    return n < 0 ? 0 : (size_t)n < sz ? (size_t)n : sz - 1;
  }
  char* p = buf;
  if (signbit(v)) *p++ = '-';
  int nd = 17;
  while (nd > 1 && d[nd - 1] == '0') nd--;  // %g drops trailing zeros
  if (x >= -4 && x < 17) {
    // fixed: x + 1 digits before the point (at least a 0)
    if (x < 0) {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -x - 1; i++) *p++ = '0';
      memcpy(p, d, (size_t)nd);
      p += nd;
    } else {
      int ip = x + 1;
      memcpy(p, d, (size_t)ip);
      p += ip;
      if (nd > ip) {
        *p++ = '.';
        memcpy(p, d + ip, (size_t)(nd - ip));
        p += nd - ip;
      }
    }
  } else {
    *p++ = d[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, d + 1, (size_t)(nd - 1));
      p += nd - 1;
    }
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    int a = x < 0 ? -x : x;
    if (a >= 100) *p++ = (char)('0' + a / 100);
    *p++ = (char)('0' + a / 10 % 10);
    *p++ = (char)('0' + a % 10);
  }
  *p = '\0';
  return (size_t)(p - buf);
}
