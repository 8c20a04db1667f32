// Campaigns: one statistics-only flight, the per-run statistics, and their
// aggregation over seeds (mean, std, Student-t confidence interval).
#include <math.h>
#include <string.h>

#include "runner.h"
#define QWC_CAMPAIGN_INTERNAL
#include "sweep.h"

static const char* const stat_columns[QWC_NSTAT] = {
    "position_std_x_m",        "position_std_y_m",        "position_std_z_m",
    "position_mean_error_x_m", "position_mean_error_y_m", "position_mean_error_z_m",
    "max_position_error_m",
    "attitude_mean_roll_deg",  "attitude_mean_pitch_deg", "attitude_mean_yaw_deg",
    "attitude_std_roll_deg",   "attitude_std_pitch_deg",  "attitude_std_yaw_deg"};

const char* qwc_stat_column(int i) { return i >= 0 && i < QWC_NSTAT ? stat_columns[i] : "?"; }

static const char* const div_codes[] = {"", "nonfinite", "tilt", "position", "rate", "ground"};

const char* qwc_div_code(int code) {
  if (code >= 0 && code < (int)(sizeof div_codes / sizeof div_codes[0])) return div_codes[code];
  return "unknown";
}

int qwc_div_parse(const char* s) {
  for (int i = 0; i < (int)(sizeof div_codes / sizeof div_codes[0]); i++)
    if (strcmp(s, div_codes[i]) == 0) return i;
  return -1;
}

uint64_t qwc_derive_seed(uint64_t s, uint64_t i) {
  // output i (0-based) of a splitmix64 generator whose state starts at s
  uint64_t z = s + 0x9E3779B97F4A7C15ULL * (i + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// -0.0 and +0.0 print differently; keep one of them
static double clean(double v) { return v + 0.0; }

int qwc_campaign_fly(const qw_model* m, uint64_t seed, atomic_int* stop, qwc_rec* r) {
  qw_data d;
  qw_stats s;
  qw_reset(m, &d, seed);
  qw_stats_init(&s);
  // same step count and loop as qwc_run (runner.c), so a run can be reproduced
  // with `quadwind run --seed S`
  uint64_t n = (uint64_t)llround(m->scn.duration / m->scn.dt);
  int rc = QW_OK;
  for (uint64_t i = 1; i <= n; i++) {
    if ((i & 4095u) == 0 && stop && atomic_load_explicit(stop, memory_order_relaxed)) return 1;
    rc = qw_step(m, &d);
    if (rc) break;
    qw_stats_add(m, &d, &s);
  }
  r->steps = d.step;
  r->diverged = rc;
  r->pad_ = 0;
  r->t_div = rc ? clean(d.time) : NAN;
  for (int i = 0; i < 3; i++) {
    int has = s.pos_err[i].n > 0.0;
    r->v[QWC_ST_POS_STD_X + i] = has ? clean(qw_stat_std(&s.pos_err[i])) : NAN;
    r->v[QWC_ST_POS_MEAN_X + i] = has ? clean(s.pos_err[i].mean) : NAN;
    r->v[QWC_ST_ATT_MEAN_R + i] = has ? clean(s.euler[i].mean * QWC_DEG) : NAN;
    r->v[QWC_ST_ATT_STD_R + i] = has ? clean(qw_stat_std(&s.euler[i]) * QWC_DEG) : NAN;
  }
  r->v[QWC_ST_MAX_POS_ERR] = s.err_norm.n > 0.0 ? clean(s.err_norm.max) : NAN;
  return 0;
}

// ---------------------------------------------------------------- Student t

// continued fraction of the regularised incomplete beta function (modified Lentz)
static double betacf(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-16;
  double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 1000; m++) {
    int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    double del = d * c;
    h *= del;
    if (fabs(del - 1.0) < eps) break;
  }
  return h;
}

// I_x(a, b)
static double ibeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  double lbt = lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x);
  double bt = exp(lbt);
  if (x < (a + 1.0) / (a + b + 2.0)) return bt * betacf(a, b, x) / a;
  return 1.0 - bt * betacf(b, a, 1.0 - x) / b;
}

// P(T > t) for t >= 0
static double t_upper(double t, double df) { return 0.5 * ibeta(0.5 * df, 0.5, df / (df + t * t)); }

double qwc_t975(int64_t df) {
  if (df < 1) return NAN;
  if (df > 10000000) return 1.959963984540054;  // the normal quantile, to 1e-7
  double v = (double)df;
  // bracket: t(0.975, 1) = 12.706...; the quantile falls with df
  double lo = 1.959963984540054, hi = 12.8;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
    double mid = 0.5 * (lo + hi);
    if (t_upper(mid, v) > 0.025)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

void qwc_wilson95(int64_t k, int64_t n, double* lo, double* hi) {
  if (n < 1) {
    *lo = *hi = NAN;
    return;
  }
  const double z = 1.959963984540054;
  double nn = (double)n, p = (double)k / nn, z2 = z * z;
  double den = 1.0 + z2 / nn;
  double centre = (p + z2 / (2.0 * nn)) / den;
  double half = z * sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / den;
  *lo = k <= 0 ? 0.0 : clean(fmax(0.0, centre - half));
  *hi = k >= n ? 1.0 : clean(fmin(1.0, centre + half));
}

void qwc_aggregate_cached(const double* x, int64_t n, size_t stride, qwc_agg* out, double* tq,
                          int64_t* tq_df) {
  // two passes in index order: the same inputs always give the same bits
  int64_t k = 0;
  double sum = 0.0;
  for (int64_t i = 0; i < n; i++) {
    double v = x[(size_t)i * stride];
    if (isfinite(v)) {
      sum += v;
      k++;
    }
  }
  out->n = k;
  out->mean = out->std = out->ci_lo = out->ci_hi = NAN;
  if (k < 1) return;
  double mean = sum / (double)k;
  out->mean = clean(mean);
  if (k < 2) return;
  double ss = 0.0;
  for (int64_t i = 0; i < n; i++) {
    double v = x[(size_t)i * stride];
    if (isfinite(v)) ss += (v - mean) * (v - mean);
  }
  double sd = sqrt(ss / (double)(k - 1));
  if (*tq_df != k - 1) {
    *tq_df = k - 1;
    *tq = qwc_t975(k - 1);
  }
  double half = *tq * sd / sqrt((double)k);
  out->std = clean(sd);
  out->ci_lo = clean(mean - half);
  out->ci_hi = clean(mean + half);
}

void qwc_aggregate(const double* x, int64_t n, size_t stride, qwc_agg* out) {
  double tq = NAN;
  int64_t df = -1;
  qwc_aggregate_cached(x, n, stride, out, &tq, &df);
}
