// quadwind campaign: the text of runs.csv, aggregate.csv, aggregate.json and
// campaign.json. Every number goes through one formatter, so identical results
// always give identical bytes.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

// runs.csv: %.17g (reads back bit for bit on --resume); empty for NaN
static int fmt17(char* buf, size_t sz, double v) {
  if (!isfinite(v)) {
    if (sz) buf[0] = '\0';
    return 0;
  }
  return (int)qwc_fmt17(buf, sz, v + 0.0);
}

// aggregates: %.9g; empty (CSV) or null (JSON) for NaN. Each value of vals
// preceded by a comma (CSV), or after the first by sep (JSON)
static void csv9(FILE* f, const double* vals, int n) {
  for (int i = 0; i < n; i++) {
    fputc(',', f);
    if (isfinite(vals[i])) fprintf(f, "%.9g", vals[i] + 0.0);
  }
}
static void json9(FILE* f, const double* vals, int n, const char* sep) {
  for (int i = 0; i < n; i++) {
    if (i) fputs(sep, f);
    qwio_json_num(f, vals[i] + 0.0);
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

// one number field; "" is NaN. Returns the end of the field or NULL.
static const char* field(const char* s, double* v) {
  const char* e = s;
  while (*e && *e != ',' && *e != '\n') e++;
  if (e == s) {
    *v = NAN;
    return e;
  }
  char buf[48];
  size_t n = (size_t)(e - s);
  if (n >= sizeof buf) return NULL;
  memcpy(buf, s, n);
  buf[n] = '\0';
  char* end = NULL;
  errno = 0;
  *v = strtod(buf, &end);
  if (*end != '\0' || errno == ERANGE || !isfinite(*v)) return NULL;
  return e;
}

int qwc_campaign_parse_row_tail(const qwc_campaign* c, const char* s, qwc_rec* r) {
  // diverged,divergence,divergence_time_s,stats...
  if ((s[0] != '0' && s[0] != '1') || s[1] != ',') return -1;
  int div = s[0] == '1';
  s += 2;
  const char* e = strchr(s, ',');
  if (!e) return -1;
  char code[32];
  size_t cl = (size_t)(e - s);
  if (cl >= sizeof code) return -1;
  memcpy(code, s, cl);
  code[cl] = '\0';
  int dc = qwc_div_parse(code);
  if (dc < 0 || (dc != 0) != div) return -1;
  r->diverged = dc;
  r->pad_ = 0;
  s = e + 1;
  double t;
  s = field(s, &t);
  if (!s || (div && !isfinite(t)) || (!div && isfinite(t))) return -1;
  r->t_div = t;
  for (int k = 0; k < QWC_NSTAT; k++) r->v[k] = NAN;
  for (int k = 0; k < c->nsel; k++) {
    if (*s != ',') return -1;
    s = field(s + 1, &r->v[c->sel[k]]);
    if (!s) return -1;
  }
  if (*s != '\n') return -1;
  return 0;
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

static void agg_json_head(const qwc_campaign* c, FILE* json) {
  fprintf(json, "{\n  \"quadwind_version\": \"%s\",\n  \"campaign\": \"%s\",\n", QW_VERSION_STRING,
          c->name);
  fprintf(json, "  \"fingerprint\": \"%016llx\",\n", (unsigned long long)c->fingerprint);
  fprintf(json, "  \"seeds\": %lld,\n  \"points\": %lld,\n  \"runs\": %lld,\n", (long long)c->seeds,
          (long long)c->points, (long long)c->runs);
  fputs("  \"confidence\": \"95% Student t interval of the mean over the runs that did not "
        "diverge; Wilson interval for the diverged share\",\n",
        json);
  fputs("  \"results\": [\n", json);
}

static void agg_json_entry(const qwc_campaign* c, int64_t p, const point_agg* a, FILE* json) {
  fprintf(json, "    {\"point\": %lld, \"parameters\": {", (long long)p);
  for (int k = 0; k < c->naxes; k++)
    fprintf(json, "%s\"%s\": %s", k ? ", " : "", c->ax[k].key,
            c->ax[k].vals[qwc_axis_index(c, p, k)].json);
  fprintf(json, "},\n     \"runs\": %lld, \"diverged\": %lld, \"diverged_share\": ",
          (long long)a->runs, (long long)a->diverged);
  json9(json, &a->share, 1, "");
  fputs(", \"diverged_share_ci95\": [", json);
  const double ci[2] = {a->share_lo, a->share_hi};
  json9(json, ci, 2, ", ");
  fputs("],\n     \"divergence_time_s\": {\"mean\": ", json);
  const double td[2] = {a->tdiv_mean, a->tdiv_min};
  json9(json, td, 2, ", \"min\": ");
  fprintf(json, "}, \"n\": %lld,\n     \"statistics\": {", (long long)(a->runs - a->diverged));
  for (int k = 0; k < c->nsel; k++) {
    const qwc_agg* g = &a->st[c->sel[k]];
    fprintf(json, "%s\n       \"%s\": {\"n\": %lld, \"mean\": ", k ? "," : "",
            qwc_stat_column(c->sel[k]), (long long)g->n);
    const double ms[2] = {g->mean, g->std};
    json9(json, ms, 2, ", \"std\": ");
    fputs(", \"ci95\": [", json);
    const double gci[2] = {g->ci_lo, g->ci_hi};
    json9(json, gci, 2, ", ");
    fputs("]}", json);
  }
  fprintf(json, "}}%s\n", p + 1 < c->points ? "," : "");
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

void qwc_campaign_agg_end(FILE* json) { fputs("  ]\n}\n", json); }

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
  qwc_campaign_agg_end(json);
  return ferror(csv) || ferror(json) ? -1 : 0;
}

int qwc_campaign_write_manifest(const qwc_campaign* c, FILE* f) {
  fprintf(f, "{\n  \"quadwind_version\": \"%s\",\n  \"campaign\": \"%s\",\n", QW_VERSION_STRING,
          c->name);
  fprintf(f, "  \"fingerprint\": \"%016llx\",\n", (unsigned long long)c->fingerprint);
  fprintf(f, "  \"seed\": %llu,\n  \"seeds\": %lld,\n  \"common_seeds\": %s,\n",
          (unsigned long long)c->seed, (long long)c->seeds, c->common_seeds ? "true" : "false");
  fprintf(f, "  \"combine\": \"%s\",\n  \"points\": %lld,\n  \"runs\": %lld,\n",
          c->zip ? "zip" : "grid", (long long)c->points, (long long)c->runs);
  fputs("  \"sweep\": [", f);
  for (int k = 0; k < c->naxes; k++) {
    char col[160];
    qwc_axis_column(&c->ax[k], col, sizeof col);
    fprintf(f, "%s\n    {\"key\": \"%s\", \"column\": \"%s\", \"unit\": \"%s\", \"values\": [",
            k ? "," : "", c->ax[k].key, col, c->ax[k].p && c->ax[k].p->unit ? c->ax[k].p->unit : "");
    for (int i = 0; i < c->ax[k].n; i++) fprintf(f, "%s%s", i ? ", " : "", c->ax[k].vals[i].json);
    fputs("]}", f);
  }
  fputs(c->naxes ? "\n  ],\n" : "],\n", f);
  fputs("  \"statistics\": [", f);
  for (int k = 0; k < c->nsel; k++) fprintf(f, "%s\"%s\"", k ? ", " : "", qwc_stat_column(c->sel[k]));
  fputs("],\n  \"base\": \"base.cfg\"\n}\n", f);
  return ferror(f) ? -1 : 0;
}

int qwc_campaign_write_base(const qwc_campaign* c, FILE* f) { return qwio_write_scenario(f, &c->base); }
