// quadwind campaign: the text of runs.csv, aggregate.csv, aggregate.json and
// campaign.json. Every number goes through one formatter, so identical results
// always give identical bytes.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_internal.h"

// runs.csv: %.17g (reads back bit for bit on --resume); empty for NaN
static int fmt17(char* buf, size_t sz, double v) {
  if (!isfinite(v)) {
    if (sz) buf[0] = '\0';
    return 0;
  }
  return (int)qwc_fmt17(buf, sz, v + 0.0);
}

// aggregates: %.9g, empty for NaN; each value of vals preceded by a comma
static void csv9(FILE* f, const double* vals, int n) {
  for (int i = 0; i < n; i++) {
    fputc(',', f);
    if (isfinite(vals[i])) fprintf(f, "%.9g", vals[i] + 0.0);
  }
}
void qwc_axis_column(const qwc_axis* a, char* buf, size_t sz) {
  const char* u = a->p && a->p->unit ? a->p->unit : "";
  if (u[0])
    snprintf(buf, sz, "%s [%s]", a->key, u);
  else
    snprintf(buf, sz, "%s", a->key);
}

// the swept columns: ",KEY [UNIT]" (units 0: ",KEY", the header of earlier builds)
static void axis_columns(const qwc_campaign* c, FILE* f, int units) {
  char col[160];
  for (int k = 0; k < c->naxes; k++) {
    if (units)
      qwc_axis_column(&c->ax[k], col, sizeof col);
    else
      snprintf(col, sizeof col, "%s", c->ax[k].key);
    fprintf(f, ",%s", col);
  }
}

int qwc_campaign_runs_header(const qwc_campaign* c, FILE* f) {
  return qwc_campaign_runs_header_v(c, f, 1);
}

int qwc_campaign_runs_header_v(const qwc_campaign* c, FILE* f, int units) {
  fputs("run,point,seed_index,seed", f);
  axis_columns(c, f, units);
  fputs(",diverged,divergence,divergence_time_s", f);
  for (int k = 0; k < c->nsel; k++) fprintf(f, ",%s", qwc_stat_column(c->sel[k]));
  fputc('\n', f);
  return ferror(f) ? -1 : 0;
}

// text appended to a buffer of sz bytes (always terminated; what does not fit is dropped)
typedef struct sbuf {
  char* p;
  size_t n, sz;
} sbuf;

static void add_s(sbuf* b, const char* s, size_t len) {
  if (b->n + len >= b->sz) len = b->n + 1 < b->sz ? b->sz - b->n - 1 : 0;
  memcpy(b->p + b->n, s, len);
  b->n += len;
  b->p[b->n] = '\0';
}

static void add_c(sbuf* b, char ch) { add_s(b, &ch, 1); }

static void add_u(sbuf* b, uint64_t v) {
  char t[24];
  int i = 24;
  do t[--i] = (char)('0' + v % 10); while (v /= 10);
  add_s(b, t + i, (size_t)(24 - i));
}

// a %.17g number (nothing for NaN)
static void add_17(sbuf* b, double v) {
  if (!isfinite(v)) return;
  if (b->n + 40 < b->sz) {
    b->n += qwc_fmt17(b->p + b->n, b->sz - b->n, v + 0.0);
    return;
  }
  char num[40];
  fmt17(num, sizeof num, v);
  add_s(b, num, strlen(num));
}

static size_t row_prefix(const qwc_campaign* c, int64_t run, sbuf* b) {
  int64_t point = run / c->seeds, si = run % c->seeds;
  add_u(b, (uint64_t)run);
  add_c(b, ',');
  add_u(b, (uint64_t)point);
  add_c(b, ',');
  add_u(b, (uint64_t)si);
  add_c(b, ',');
  add_u(b, qwc_campaign_seed_of(c, run));
  add_c(b, ',');
  for (int k = 0; k < c->naxes; k++) {
    const char* v = c->ax[k].vals[qwc_axis_index(c, point, k)].csv;
    add_s(b, v, strlen(v));
    add_c(b, ',');
  }
  return b->n;
}

size_t qwc_campaign_row_prefix(const qwc_campaign* c, int64_t run, char* buf, size_t sz) {
  if (!sz) return 0;
  sbuf b = {buf, 0, sz};
  buf[0] = '\0';
  return row_prefix(c, run, &b);
}

size_t qwc_campaign_format_row(const qwc_campaign* c, const qwc_rec* r, char* buf, size_t sz) {
  if (!sz) return 0;
  sbuf b = {buf, 0, sz};
  buf[0] = '\0';
  row_prefix(c, r->run, &b);
  add_c(&b, r->diverged ? '1' : '0');
  add_c(&b, ',');
  const char* code = qwc_div_code(r->diverged);
  add_s(&b, code, strlen(code));
  add_c(&b, ',');
  if (r->diverged) add_17(&b, r->t_div);
  for (int k = 0; k < c->nsel; k++) {
    add_c(&b, ',');
    add_17(&b, r->v[c->sel[k]]);
  }
  add_c(&b, '\n');
  return b.n;
}

// field s, a %.17g number of runs.csv; "" is NaN. 0, or -1
static int number17(const char* s, double* v) {
  return qwio_csv_number(s, v) == 0 && (!*s || isfinite(*v)) ? 0 : -1;
}

// 1 if field s is the whole number u as format_row writes it
static int is_count(const char* s, uint64_t u) {
  char b[24];
  snprintf(b, sizeof b, "%llu", (unsigned long long)u);
  return strcmp(s, b) == 0;
}

int qwc_campaign_parse_row(const qwc_campaign* c, const char* const* f, int n, qwc_rec* r) {
  memset(r, 0, sizeof *r);
  // run,point,seed_index,seed,values...,diverged,divergence,divergence_time_s,stats...
  const int tail = 4 + c->naxes;
  if (n != tail + 3 + c->nsel) return -1;
  char* end = NULL;
  long long run = strtoll(f[0], &end, 10);
  if (end == f[0] || *end || run < 0 || run >= c->runs) return -1;
  int64_t point = run / c->seeds;
  if (!is_count(f[0], (uint64_t)run) || !is_count(f[1], (uint64_t)point) ||
      !is_count(f[2], (uint64_t)(run % c->seeds)) || !is_count(f[3], qwc_campaign_seed_of(c, run)))
    return -1;
  for (int k = 0; k < c->naxes; k++)
    if (strcmp(f[4 + k], c->ax[k].vals[qwc_axis_index(c, point, k)].text) != 0) return -1;
  const char* const* t = f + tail;
  int div = !strcmp(t[0], "1");
  int dc = qwc_div_parse(t[1]);
  if ((!div && strcmp(t[0], "0")) || dc < 0 || (dc != 0) != div) return -1;
  r->run = run;
  r->diverged = dc;
  if (number17(t[2], &r->t_div) || isfinite(r->t_div) != div) return -1;
  for (int k = 0; k < QWC_NSTAT; k++) r->v[k] = NAN;
  for (int k = 0; k < c->nsel; k++)
    if (number17(t[3 + k], &r->v[c->sel[k]])) return -1;
  return 0;
}

int qwc_campaign_header_is(const qwc_campaign* c, const char* const* f, int n) {
  const int tail = 4 + c->naxes;
  static const char* const head[4] = {"run", "point", "seed_index", "seed"};
  static const char* const div[3] = {"diverged", "divergence", "divergence_time_s"};
  if (n != tail + 3 + c->nsel) return 0;
  int units = 1, plain = 1;
  for (int k = 0; k < 4; k++)
    if (strcmp(f[k], head[k])) return 0;
  for (int k = 0; k < c->naxes; k++) {
    char col[160];
    qwc_axis_column(&c->ax[k], col, sizeof col);
    units &= !strcmp(f[4 + k], col);
    plain &= !strcmp(f[4 + k], c->ax[k].key);
  }
  for (int k = 0; k < 3; k++)
    if (strcmp(f[tail + k], div[k])) return 0;
  for (int k = 0; k < c->nsel; k++)
    if (strcmp(f[tail + 3 + k], qwc_stat_column(c->sel[k]))) return 0;
  return units ? 1 : plain ? 2 : 0;
}

// ---------------------------------------------------------------- aggregates

typedef struct point_agg {
  int64_t runs, diverged;
  double share, share_lo, share_hi, tdiv_mean, tdiv_min;
  qwc_agg st[QWC_NSTAT];
} point_agg;

void qwc_point_acc_reset(qwc_point_acc* a) {
  memset(a, 0, sizeof *a);
  a->tmin = NAN;
}

void qwc_point_acc_add(qwc_point_acc* a, const qwc_rec* r) {
  a->runs++;
  if (r->diverged) {
    a->diverged++;
    a->tsum += r->t_div;
    if (!(r->t_div >= a->tmin)) a->tmin = r->t_div;
    return;
  }
  // the statistics over the runs that did not diverge
  for (int s = 0; s < QWC_NSTAT; s++) qwc_acc_add(&a->st[s], r->v[s]);
}

static void aggregate_point(const qwc_campaign* c, const qwc_point_acc* pa, double* tq_cache,
                            int64_t* tq_df, point_agg* a) {
  int64_t n = pa->runs;
  a->runs = n;
  a->diverged = pa->diverged;
  a->tdiv_min = pa->tmin;
  a->share = (double)a->diverged / (double)n;
  qwc_wilson95(a->diverged, n, &a->share_lo, &a->share_hi);
  a->tdiv_mean = a->diverged ? pa->tsum / (double)a->diverged : NAN;
  for (int k = 0; k < c->nsel; k++) {
    int s = c->sel[k];
    qwc_acc_result(&pa->st[s], &a->st[s], tq_cache, tq_df);
  }
}

static void agg_csv_header(const qwc_campaign* c, FILE* csv) {
  fputs("point", csv);
  axis_columns(c, csv, 1);
  fputs(",runs,diverged,diverged_share,diverged_share_ci95_lo,diverged_share_ci95_hi,"
        "divergence_time_mean_s,divergence_time_min_s,n",
        csv);
  for (int k = 0; k < c->nsel; k++) {
    const char* col = qwc_stat_column(c->sel[k]);
    fprintf(csv, ",%s_mean,%s_std,%s_ci95_lo,%s_ci95_hi", col, col, col, col);
  }
  fputc('\n', csv);
}

static void agg_csv_row(const qwc_campaign* c, int64_t p, const point_agg* a, FILE* csv) {
  fprintf(csv, "%lld", (long long)p);
  for (int k = 0; k < c->naxes; k++)
    fprintf(csv, ",%s", c->ax[k].vals[qwc_axis_index(c, p, k)].csv);
  fprintf(csv, ",%lld,%lld", (long long)a->runs, (long long)a->diverged);
  const double share[5] = {a->share, a->share_lo, a->share_hi, a->tdiv_mean, a->tdiv_min};
  csv9(csv, share, 5);
  fprintf(csv, ",%lld", (long long)(a->runs - a->diverged));
  for (int k = 0; k < c->nsel; k++) {
    const qwc_agg* g = &a->st[c->sel[k]];
    const double v[4] = {g->mean, g->std, g->ci_lo, g->ci_hi};
    csv9(csv, v, 4);
  }
  fputc('\n', csv);
}

// what every JSON file of the folder starts with
static void json_intro(qwio_json_out* o, const qwc_campaign* c) {
  char fp[24];
  snprintf(fp, sizeof fp, "%016llx", (unsigned long long)c->fingerprint);
  qwio_json_str(o, "quadwind_version", QW_VERSION_STRING);
  qwio_json_str(o, "campaign", c->name);
  qwio_json_str(o, "fingerprint", fp);
}

// aggregate.json up to its list of results, left open
static void agg_json_head(const qwc_campaign* c, FILE* json) {
  qwio_json_out o;
  qwio_json_begin(&o, json);
  qwio_json_open(&o, NULL, '{', 1);
  json_intro(&o, c);
  qwio_json_int(&o, "seeds", (long long)c->seeds);
  qwio_json_int(&o, "points", (long long)c->points);
  qwio_json_int(&o, "runs", (long long)c->runs);
  qwio_json_str(&o, "confidence", "95% Student t interval of the mean over the runs that did "
                                  "not diverge; Wilson interval for the diverged share");
  qwio_json_open(&o, "results", '[', 1);
}

// a list of two numbers at 9 digits
static void json_pair(qwio_json_out* o, const char* key, double a, double b) {
  qwio_json_open(o, key, '[', 0);
  qwio_json_num(o, NULL, a, 9);
  qwio_json_num(o, NULL, b, 9);
  qwio_json_close(o);
}

// point p's entry in the list of results (the points before it written)
static void agg_json_entry(const qwc_campaign* c, int64_t p, const point_agg* a, FILE* json) {
  qwio_json_out o;
  qwio_json_resume(&o, json, "{[", (long)p);
  qwio_json_open(&o, NULL, '{', 1);
  qwio_json_int(&o, "point", (long long)p);
  qwio_json_open(&o, "parameters", '{', 0);
  for (int k = 0; k < c->naxes; k++)
    qwio_json_put(&o, c->ax[k].key, json_incref(c->ax[k].vals[qwc_axis_index(c, p, k)].json), 0);
  qwio_json_close(&o);
  qwio_json_int(&o, "runs", (long long)a->runs);
  qwio_json_int(&o, "diverged", (long long)a->diverged);
  qwio_json_num(&o, "diverged_share", a->share, 9);
  json_pair(&o, "diverged_share_ci95", a->share_lo, a->share_hi);
  qwio_json_open(&o, "divergence_time_s", '{', 0);
  qwio_json_num(&o, "mean", a->tdiv_mean, 9);
  qwio_json_num(&o, "min", a->tdiv_min, 9);
  qwio_json_close(&o);
  qwio_json_int(&o, "n", (long long)(a->runs - a->diverged));
  qwio_json_open(&o, "statistics", '{', 1);
  for (int k = 0; k < c->nsel; k++) {
    const qwc_agg* g = &a->st[c->sel[k]];
    qwio_json_open(&o, qwc_stat_column(c->sel[k]), '{', 0);
    qwio_json_int(&o, "n", (long long)g->n);
    qwio_json_num(&o, "mean", g->mean, 9);
    qwio_json_num(&o, "std", g->std, 9);
    json_pair(&o, "ci95", g->ci_lo, g->ci_hi);
    qwio_json_close(&o);
  }
  qwio_json_close(&o);
  qwio_json_close(&o);
}

void qwc_campaign_agg_begin(const qwc_campaign* c, FILE* csv, FILE* json) {
  agg_csv_header(c, csv);
  agg_json_head(c, json);
}

void qwc_campaign_agg_point(const qwc_campaign* c, int64_t point, const qwc_point_acc* pa,
                            FILE* csv, FILE* json, double* tq, int64_t* tq_df) {
  point_agg a;
  aggregate_point(c, pa, tq, tq_df, &a);
  agg_csv_row(c, point, &a, csv);
  agg_json_entry(c, point, &a, json);
}

void qwc_campaign_agg_end(const qwc_campaign* c, FILE* json) {
  qwio_json_out o;
  qwio_json_resume(&o, json, "{[", (long)c->points);
  qwio_json_close(&o);
  qwio_json_close(&o);
  qwio_json_end(&o);
}

int qwc_campaign_write_aggregate(const qwc_campaign* c, const qwc_rec* recs, FILE* csv,
                                 FILE* json) {
  double tq = NAN;
  int64_t tq_df = -1;
  qwc_campaign_agg_begin(c, csv, json);
  for (int64_t p = 0; p < c->points; p++) {
    qwc_point_acc a;
    qwc_point_acc_reset(&a);
    for (int64_t i = 0; i < c->seeds; i++) qwc_point_acc_add(&a, &recs[p * c->seeds + i]);
    qwc_campaign_agg_point(c, p, &a, csv, json, &tq, &tq_df);
  }
  qwc_campaign_agg_end(c, json);
  return ferror(csv) || ferror(json) ? -1 : 0;
}

int qwc_campaign_write_manifest(const qwc_campaign* c, FILE* f) {
  qwio_json_out o;
  qwio_json_begin(&o, f);
  qwio_json_open(&o, NULL, '{', 1);
  json_intro(&o, c);
  qwio_json_u64(&o, "seed", c->seed);
  qwio_json_int(&o, "seeds", (long long)c->seeds);
  qwio_json_bool(&o, "common_seeds", c->common_seeds);
  qwio_json_str(&o, "combine", c->zip ? "zip" : "grid");
  qwio_json_int(&o, "points", (long long)c->points);
  qwio_json_int(&o, "runs", (long long)c->runs);
  qwio_json_open(&o, "sweep", '[', 1);
  for (int k = 0; k < c->naxes; k++) {
    const qwc_axis* a = &c->ax[k];
    char col[160];
    qwc_axis_column(a, col, sizeof col);
    qwio_json_open(&o, NULL, '{', 0);
    qwio_json_str(&o, "key", a->key);
    qwio_json_str(&o, "column", col);
    qwio_json_str(&o, "unit", a->p && a->p->unit ? a->p->unit : "");
    qwio_json_open(&o, "values", '[', 0);
    for (int i = 0; i < a->n; i++) qwio_json_put(&o, NULL, json_incref(a->vals[i].json), 0);
    qwio_json_close(&o);
    qwio_json_close(&o);
  }
  qwio_json_close(&o);
  qwio_json_open(&o, "statistics", '[', 0);
  for (int k = 0; k < c->nsel; k++) qwio_json_str(&o, NULL, qwc_stat_column(c->sel[k]));
  qwio_json_close(&o);
  qwio_json_str(&o, "base", "base.cfg");
  qwio_json_close(&o);
  return qwio_json_end(&o);
}

int qwc_campaign_write_base(const qwc_campaign* c, FILE* f) { return qwio_write_scenario(f, &c->base); }
