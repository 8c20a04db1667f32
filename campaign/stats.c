// quadwind campaign: a run's record (the per-run statistics), and their
// aggregation over seeds (mean, std, Student-t confidence interval).
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "campaign_internal.h"

// the per-run statistics are summary.json's (io's QWIO_SUMMARY_LIST), in its order: each
// group's column names are the field's name with the axis before the unit
// (position_std_m, x: position_std_x_m)
static const int k_stat_fields[] = {QWIO_SUMMARY_POS_STD, QWIO_SUMMARY_POS_MEAN,
                                    QWIO_SUMMARY_MAX_ERROR, QWIO_SUMMARY_ATT_MEAN,
                                    QWIO_SUMMARY_ATT_STD};
#define QWC_NGROUPS ((int)(sizeof k_stat_fields / sizeof k_stat_fields[0]))
_Static_assert(QWC_ST_MAX_POS_ERR == 6 && QWC_ST_ATT_STD_Y == QWC_NSTAT - 1,
               "the statistics follow summary.json's fields: 3 + 3 + 1 + 3 + 3");

static struct {
  char column[QWC_NSTAT][64];
  char group[QWC_NGROUPS][64];
  int first[QWC_NGROUPS], count[QWC_NGROUPS];
} g_stats;
static pthread_once_t g_stats_once = PTHREAD_ONCE_INIT;

static void stats_init(void) {
  qw_model m = qw_model_default();
  qwio_result r;
  memset(&r, 0, sizeof r);
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];
  qwio_summary(&m, 0, &r, f);  // the names and kinds only
  int k = 0;
  for (int g = 0; g < QWC_NGROUPS; g++) {
    const qwio_summary_field* x = &f[k_stat_fields[g]];
    const char* unit = strrchr(x->name, '_');
    int stem = (int)(unit - x->name);
    snprintf(g_stats.group[g], sizeof g_stats.group[g], "%.*s", stem, x->name);
    g_stats.first[g] = k;
    g_stats.count[g] = x->sub ? 3 : 1;
    for (int i = 0; i < g_stats.count[g]; i++, k++)
      if (x->sub)
        snprintf(g_stats.column[k], sizeof g_stats.column[k], "%.*s_%s%s", stem, x->name,
                 x->sub[i], unit);
      else
        snprintf(g_stats.column[k], sizeof g_stats.column[k], "%s", x->name);
  }
}

const char* qwc_stat_column(int i) {
  pthread_once(&g_stats_once, stats_init);
  return i >= 0 && i < QWC_NSTAT ? g_stats.column[i] : "?";
}

int qwc_stat_group(const char* name, int* first, int* count) {
  pthread_once(&g_stats_once, stats_init);
  for (int g = 0; g < QWC_NGROUPS; g++)
    if (!strcmp(name, g_stats.group[g])) {
      *first = g_stats.first[g];
      *count = g_stats.count[g];
      return 0;
    }
  return -1;
}

// the divergence codes' names: the core's one list (QW_DIVERGENCE_LIST)
const char* qwc_div_code(int code) {
  const char* s = qw_divergence_code_name(code);
  return s ? s : "unknown";
}

int qwc_div_parse(const char* s) { return qw_divergence_parse(s); }

uint64_t qwc_derive_seed(uint64_t s, uint64_t i) {
  // output i (0-based) of a splitmix64 generator whose state starts at s
  uint64_t z = s + 0x9E3779B97F4A7C15ULL * (i + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// -0.0 and +0.0 print differently; keep one of them
static double clean(double v) { return v + 0.0; }

void qwc_rec_of(const qw_model* m, int64_t run, const qw_fleet_result* res, qwc_rec* r) {
  memset(r, 0, sizeof *r);
  r->run = run;
  r->steps = res->steps;
  r->diverged = res->diverged;
  r->t_div = res->diverged ? clean(res->time) : NAN;
  qwio_result sum;
  memset(&sum, 0, sizeof sum);
  sum.stats = res->stats;
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];
  qwio_summary(m, 0, &sum, f);
  int k = 0;
  for (int g = 0; g < QWC_NGROUPS; g++) {
    const qwio_summary_field* x = &f[k_stat_fields[g]];
    for (int i = 0; i < (x->sub ? 3 : 1); i++) r->v[k++] = clean(x->v[i]);
  }
}

// ---------------------------------------------------------------- Student t

// P(|T| < t) for integer df, closed form (Abramowitz & Stegun 26.7.3/26.7.4):
// theta = atan(t / sqrt(df)); a finite sum in cos^2(theta). No special
// functions, no global state (lgamma would set signgam).
static double t_central(double t, int64_t df) {
  double th = atan(t / sqrt((double)df));
  double c = cos(th), s = sin(th), c2 = c * c;
  if (df == 1) return 2.0 / M_PI * th;
  double sum = 1.0, term = 1.0;
  if (df % 2 == 0) {
    // sin(th) (1 + 1/2 c^2 + 1*3/(2*4) c^4 + ... + 1*3..(df-3)/(2*4..(df-2)) c^(df-2))
    for (int64_t k = 2; k <= df - 2; k += 2) {
      term *= c2 * (double)(k - 1) / (double)k;
      sum += term;
    }
    return s * sum;
  }
  // 2/pi (th + sin cos (1 + 2/3 c^2 + ... + 2*4..(df-3)/(3*5..(df-2)) c^(df-3)))
  for (int64_t k = 3; k <= df - 2; k += 2) {
    term *= c2 * (double)(k - 1) / (double)k;
    sum += term;
  }
  return 2.0 / M_PI * (th + s * c * sum);
}

double qwc_t975(int64_t df) {
  if (df < 1) return NAN;
  const double z = 1.959963984540054;  // the normal 0.975 quantile
  if (df > 1000) {
    // Cornish-Fisher expansion in 1/df (error below 1e-15 here)
    double v = (double)df, z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
    return z + (z3 + z) / (4.0 * v) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v) +
           (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v * v * v) +
           (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) /
               (92160.0 * v * v * v * v);
  }
  // bisection for P(|T| < t) = 0.95; t(0.975, 1) = 12.706...
  double lo = z, hi = 12.8;
  for (int i = 0; i < 200 && hi - lo > 4e-16 * hi; i++) {
    double mid = 0.5 * (lo + hi);
    if (t_central(mid, df) < 0.95)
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

void qwc_acc_add(qwc_acc* a, double v) {
  // Welford's update, one value at a time in run order: the same values in the
  // same order always give the same bits, and nothing is kept but n, mean, m2
  if (!isfinite(v)) return;
  a->n++;
  double d = v - a->mean;
  a->mean += d / (double)a->n;
  a->m2 += d * (v - a->mean);
}

void qwc_acc_result(const qwc_acc* a, qwc_agg* out, double* tq, int64_t* tq_df) {
  int64_t k = a->n;
  out->n = k;
  out->mean = out->std = out->ci_lo = out->ci_hi = NAN;
  if (k < 1) return;
  double mean = a->mean;
  out->mean = clean(mean);
  if (k < 2) return;
  double sd = sqrt(a->m2 / (double)(k - 1));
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
  qwc_acc a = {0, 0.0, 0.0};
  for (int64_t i = 0; i < n; i++) qwc_acc_add(&a, x[(size_t)i * stride]);
  double tq = NAN;
  int64_t df = -1;
  qwc_acc_result(&a, out, &tq, &df);
}
