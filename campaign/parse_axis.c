// quadwind campaign: one sweep of a campaign file, a parameter key and its
// values (a list, or a range from/to/step or from/to/count), each kept as the
// text applied, the text of aggregate.json and the text of the CSV files.
#include <libconfig.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_internal.h"

int qwc_line_of(const config_setting_t* s) { return s ? (int)config_setting_source_line(s) : 0; }

int qwc_is_list(const config_setting_t* s) {
  int t = config_setting_type(s);
  return t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST;
}

const char* qwc_list_string(const config_setting_t* s, int i, int* line) {
  const config_setting_t* e = config_setting_get_elem(s, (unsigned)i);
  *line = qwc_line_of(e) ? qwc_line_of(e) : qwc_line_of(s);
  return config_setting_type(e) == CONFIG_TYPE_STRING ? config_setting_get_string(e) : NULL;
}

const config_setting_t* qwc_pick(const config_setting_t* g, const char* const* names, int n,
                                 const config_setting_t** out) {
  for (int k = 0; k < n; k++) out[k] = NULL;
  int len = config_setting_length(g);
  for (int i = 0; i < len; i++) {
    const config_setting_t* s = config_setting_get_elem(g, (unsigned)i);
    const char* nm = config_setting_name(s);
    int k = 0;
    while (k < n && strcmp(nm, names[k]) != 0) k++;
    if (k == n) return s;
    out[k] = s;
  }
  return NULL;
}

// ---------------------------------------------------------------- value texts

static char* xstrdup(const char* s) {
  size_t n = strlen(s) + 1;
  char* d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

// shortest %.Ng that reads back as the same double, without an exponent when
// one of up to 17 digits does without (10, not 1e+01)
static void fmt_double(char* buf, size_t sz, double v) {
  int prec = 1;
  for (; prec <= 17; prec++) {
    snprintf(buf, sz, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  if (!strchr(buf, 'e')) return;
  char alt[64];
  for (int p = prec + 1; p <= 17; p++) {
    snprintf(alt, sizeof alt, "%.*g", p, v);
    if (!strchr(alt, 'e') && strtod(alt, NULL) == v) {
      snprintf(buf, sz, "%s", alt);
      return;
    }
  }
}

// a value as libconfig-free text that the parameter table reads, and as JSON (*json,
// new, for aggregate.json and campaign.json)
static int scalar_text(const config_setting_t* s, char* text, size_t tsz, json_t** json,
                       int* is_string) {
  *is_string = 0;
  switch (config_setting_type(s)) {
    case CONFIG_TYPE_FLOAT:
      fmt_double(text, tsz, config_setting_get_float(s) + 0.0);
      *json = json_real(config_setting_get_float(s) + 0.0);
      break;
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
      snprintf(text, tsz, "%lld", (long long)config_setting_get_int64(s));
      *json = json_integer((json_int_t)config_setting_get_int64(s));
      break;
    case CONFIG_TYPE_BOOL:
      snprintf(text, tsz, "%s", config_setting_get_bool(s) ? "true" : "false");
      *json = json_boolean(config_setting_get_bool(s));
      break;
    case CONFIG_TYPE_STRING:
      snprintf(text, tsz, "%s", config_setting_get_string(s));
      *json = qwio_json_text_of(config_setting_get_string(s));
      *is_string = 1;
      break;
    default: return -1;
  }
  return *json ? 0 : -1;
}

// a CSV field: quoted when it holds a comma, a quote or a space
static void csv_field(char* out, size_t sz, const char* v) {
  if (!strpbrk(v, ",\"\n ")) {
    snprintf(out, sz, "%s", v);
    return;
  }
  size_t k = 0;
  out[k++] = '"';
  for (const char* p = v; *p && k + 3 < sz; p++) {
    if (*p == '"') out[k++] = '"';
    out[k++] = *p;
  }
  out[k++] = '"';
  out[k] = '\0';
}

// value text (and json, taken) onto sweep a; 0, or -1 out of memory
static int add_value(qwc_axis* a, const char* text, json_t* json, int is_string, int line) {
  if (!json) return -1;
  if (a->n >= a->cap) {
    int cap = a->cap ? 2 * a->cap : 16;
    qwc_value* v = realloc(a->vals, (size_t)cap * sizeof *v);
    if (!v) return json_decref(json), -1;
    a->vals = v;
    a->cap = cap;
  }
  qwc_value* v = &a->vals[a->n];
  char csv[600];
  csv_field(csv, sizeof csv, text);
  v->text = xstrdup(text);
  v->json = json;
  v->csv = xstrdup(csv);
  v->is_string = is_string;
  v->line = line;
  if (!v->text || !v->json || !v->csv) return -1;
  a->n++;
  return 0;
}

// ---------------------------------------------------------------- the key

static int parse_key(qwc_axis* a, const char* key, const char* file, int line, char* err,
                     size_t err_sz) {
  snprintf(a->key, sizeof a->key, "%s", key);
  a->elem = -1;
  a->p = NULL;
  a->alias = qwio_alias_find(key);
  if (a->alias) return 0;
  char base[96];
  snprintf(base, sizeof base, "%s", key);
  char* br = strchr(base, '[');
  if (br) {
    char* end = NULL;
    long idx = strtol(br + 1, &end, 10);
    if (end == br + 1 || *end != ']' || end[1] != '\0' || idx < 0)
      return qwio_fail_at(err, err_sz, file, line,
                          "%s: expected KEY or KEY[INDEX] (an element of an array parameter)", key);
    *br = '\0';
    a->elem = (int)idx;
  }
  a->p = qw_param_find(base);
  if (!a->p) {
    char dym[160];
    return qwio_fail_at(err, err_sz, file, line,
                        "%s: unknown parameter key in sweep%s (quadwind params lists them all)", key,
                        qwio_did_you_mean(dym, sizeof dym, qwio_suggest_key(base)));
  }
  if (a->elem >= a->p->count)
    return qwio_fail_at(err, err_sz, file, line, "%s: %s has %d element%s (indices 0 to %d)", key,
                        a->p->key, a->p->count, a->p->count > 1 ? "s" : "", a->p->count - 1);
  return 0;
}

// ---------------------------------------------------------------- values = [...]

// value i, a list: the elements of an array parameter ("[a,b,c]"; *json new)
static int vector_value(const qwc_axis* a, const config_setting_t* v, int i, int vl,
                        const char* file, char* text, size_t tsz, json_t** json, char* err,
                        size_t err_sz) {
  const char* K = a->key;
  if (!(a->p && a->elem < 0 && a->p->count > 1))
    return qwio_fail_at(err, err_sz, file, vl, "%s: value %d is a list, but %s takes one value", K,
                        i + 1, K);
  int ne = config_setting_length(v);
  if (ne != a->p->count && ne != 1)
    return qwio_fail_at(err, err_sz, file, vl, "%s: value %d has %d elements, expected %d", K,
                        i + 1, ne, a->p->count);
  size_t tk = 0;
  text[tk++] = '[';
  *json = json_array();
  for (int j = 0; j < ne; j++) {
    char et[128];
    json_t* ej = NULL;
    int s2;
    if (scalar_text(config_setting_get_elem(v, (unsigned)j), et, sizeof et, &ej, &s2) || s2) {
      json_decref(ej);
      json_decref(*json);
      return qwio_fail_at(err, err_sz, file, vl, "%s: value %d: expected numbers", K, i + 1);
    }
    tk += (size_t)snprintf(text + tk, tsz - tk, "%s%s", j ? "," : "", et);
    json_array_append_new(*json, ej);
  }
  snprintf(text + tk, tsz - tk, "]");
  return 0;
}

static int list_values(qwc_axis* a, const config_setting_t* values, const char* file, char* err,
                       size_t err_sz) {
  const char* K = a->key;
  int ln = qwc_line_of(values);
  if (!qwc_is_list(values))
    return qwio_fail_at(err, err_sz, file, ln,
                        "%s: values must be a list, e.g. [1.0, 2.0] or (\"a\", \"b\")", K);
  int nv = config_setting_length(values);
  if (nv == 0) return qwio_fail_at(err, err_sz, file, ln, "%s: empty list of values", K);
  for (int i = 0; i < nv; i++) {
    const config_setting_t* v = config_setting_get_elem(values, (unsigned)i);
    int vl = qwc_line_of(v) ? qwc_line_of(v) : ln;
    char text[512];
    json_t* json = NULL;
    int is_str = 0;
    if (qwc_is_list(v)) {
      if (vector_value(a, v, i, vl, file, text, sizeof text, &json, err, err_sz)) return -1;
    } else if (scalar_text(v, text, sizeof text, &json, &is_str)) {
      return qwio_fail_at(err, err_sz, file, vl,
                          "%s: value %d: expected a number, a name in quotes or true/false", K,
                          i + 1);
    }
    if (add_value(a, text, json, is_str, vl))
      return qwio_fail_at(err, err_sz, file, vl, "%s: out of memory", K);
  }
  return 0;
}

// ---------------------------------------------------------------- from / to / step or count

// round a range value to 12 significant digits (0.1 * 3 reads 0.3, not 0.30000000000000004)
static double round12(double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.12g", v);
  return strtod(buf, NULL) + 0.0;
}

static int number_of(const config_setting_t* s, double* v) {
  int t = config_setting_type(s);
  if (t == CONFIG_TYPE_FLOAT)
    *v = config_setting_get_float(s);
  else if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
    *v = (double)config_setting_get_int64(s);
  else
    return -1;
  return 0;
}

// the number of values of from f to tv by step s (sv its value)
static int step_count(const char* K, const config_setting_t* s, double f, double tv, double* sv,
                      int64_t* nv, const char* file, char* err, size_t err_sz) {
  int ln = qwc_line_of(s);
  if (number_of(s, sv))
    return qwio_fail_at(err, err_sz, file, ln, "%s: step: expected a number", K);
  if (*sv == 0.0) return qwio_fail_at(err, err_sz, file, ln, "%s: range step is zero", K);
  if (!isfinite(*sv)) return qwio_fail_at(err, err_sz, file, ln, "%s: range step is not finite", K);
  double span = (tv - f) / *sv;
  if (span < -1e-9)
    return qwio_fail_at(err, err_sz, file, ln,
                        "%s: range from %g to %g with step %g is empty (the step has the wrong "
                        "sign)", K, f, tv, *sv);
  if (span > (double)QWC_SWEEP_MAX_VALUES)
    return qwio_fail_at(err, err_sz, file, ln,
                        "%s: range from %g to %g with step %g has more than %lld values", K, f, tv,
                        *sv, (long long)QWC_SWEEP_MAX_VALUES);
  *nv = (int64_t)floor(span + 1e-9) + 1;
  return 0;
}

static int given_count(const char* K, const config_setting_t* count, int64_t* nv,
                       const char* file, char* err, size_t err_sz) {
  int ln = qwc_line_of(count);
  if (config_setting_type(count) != CONFIG_TYPE_INT &&
      config_setting_type(count) != CONFIG_TYPE_INT64)
    return qwio_fail_at(err, err_sz, file, ln, "%s: count: expected a whole number", K);
  *nv = (int64_t)config_setting_get_int64(count);
  if (*nv < 1)
    return qwio_fail_at(err, err_sz, file, ln, "%s: count must be at least 1 (got %lld)", K,
                        (long long)*nv);
  if (*nv > QWC_SWEEP_MAX_VALUES)
    return qwio_fail_at(err, err_sz, file, ln, "%s: count is more than %lld", K,
                        (long long)QWC_SWEEP_MAX_VALUES);
  return 0;
}

static int range_values(qwc_axis* a, const config_setting_t* const r[4], int line,
                        const char* file, char* err, size_t err_sz) {
  const config_setting_t *from = r[0], *to = r[1], *step = r[2], *count = r[3];
  const char* K = a->key;
  if (!from || !to || (!step && !count) || (step && count))
    return qwio_fail_at(err, err_sz, file, line,
                        "%s: a sweep needs values = [...], or from, to and step (or from, to and "
                        "count)", K);
  if (!a->p || a->p->type == QW_P_ENUM || a->p->type == QW_P_BOOL)
    return qwio_fail_at(err, err_sz, file, line,
                        "%s: a range needs a numeric parameter; list the values instead", K);
  double f, tv, sv = 0.0;
  if (number_of(from, &f))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(from), "%s: from: expected a number", K);
  if (number_of(to, &tv))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(to), "%s: to: expected a number", K);
  if (!isfinite(tv - f))  // -1e308 to 1e308 would give infinite and not-a-number values
    return qwio_fail_at(err, err_sz, file, line,
                        "%s: range from %g to %g spans more than the largest number (%g)", K, f,
                        tv, DBL_MAX);
  int64_t nv;
  if (step ? step_count(K, step, f, tv, &sv, &nv, file, err, err_sz)
           : given_count(K, count, &nv, file, err, err_sz))
    return -1;
  for (int64_t i = 0; i < nv; i++) {
    double v;
    if (step)
      v = round12(f + (double)i * sv);
    else
      v = nv == 1 ? f : (i == nv - 1 ? tv : round12(f + (double)i * (tv - f) / (double)(nv - 1)));
    char text[64];
    fmt_double(text, sizeof text, v + 0.0);
    int whole = a->p && a->p->type == QW_P_INT && v == nearbyint(v) && fabs(v) < 9e15;
    if (add_value(a, text, whole ? json_integer((json_int_t)v) : json_real(v + 0.0), 0, line))
      return qwio_fail_at(err, err_sz, file, line, "%s: out of memory", K);
  }
  return 0;
}

// ---------------------------------------------------------------- one sweep

int qwc_parse_axis(const config_setting_t* e, int idx, const char* file, qwc_axis* a, char* err,
                   size_t err_sz) {
  int line = qwc_line_of(e);
  a->line = line;
  if (config_setting_type(e) != CONFIG_TYPE_GROUP)
    return qwio_fail_at(err, err_sz, file, line,
                        "sweep[%d]: expected a group { key = \"...\"; values = [...]; } or "
                        "{ key = \"...\"; from = A; to = B; step = S; }", idx);
  enum { KEY, VALUES, FROM, TO, STEP, COUNT, N };
  static const char* const names[N] = {"key", "values", "from", "to", "step", "count"};
  const config_setting_t* s[N];
  const config_setting_t* bad = qwc_pick(e, names, N, s);
  if (bad)
    return qwio_fail_at(err, err_sz, file, qwc_line_of(bad),
                        "sweep[%d].%s: unknown setting (expected key, and values or from/to/step "
                        "or from/to/count)", idx, config_setting_name(bad));
  if (!s[KEY] || config_setting_type(s[KEY]) != CONFIG_TYPE_STRING)
    return qwio_fail_at(err, err_sz, file, s[KEY] ? qwc_line_of(s[KEY]) : line,
                        "sweep[%d].key: expected the parameter key in quotes", idx);
  if (parse_key(a, config_setting_get_string(s[KEY]), file, qwc_line_of(s[KEY]), err, err_sz))
    return -1;
  if (s[VALUES] && (s[FROM] || s[TO] || s[STEP] || s[COUNT]))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s[VALUES]),
                        "%s: give either values or a range (from/to/step), not both", a->key);
  if (s[VALUES]) return list_values(a, s[VALUES], file, err, err_sz);
  return range_values(a, s + FROM, line, file, err, err_sz);
}
