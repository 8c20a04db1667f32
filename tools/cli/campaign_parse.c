// Campaign files (libconfig syntax, like scenarios): a base scenario, seeds,
// sweeps over parameter keys, the statistics to collect. Everything is checked
// here, before anything runs: every parameter point is built and compiled.
#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define QWC_CAMPAIGN_INTERNAL
#include "config.h"
#include "sweep.h"

// ---------------------------------------------------------------- small helpers

static int line_of(const config_setting_t* s) { return s ? (int)config_setting_source_line(s) : 0; }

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

// "key: message", or the message alone when it starts with the key already
static void key_msg(char* out, size_t sz, const char* key, const char* msg) {
  size_t kl = strlen(key);
  if (strncmp(msg, key, kl) == 0 &&
      (msg[kl] == ' ' || msg[kl] == '[' || msg[kl] == '=' || msg[kl] == ':'))
    snprintf(out, sz, "%s", msg);
  else
    snprintf(out, sz, "%s: %s", key, msg);
}

// a number as a libconfig-free text that the parameter table reads
static int scalar_text(const config_setting_t* s, char* text, size_t tsz, char* json, size_t jsz,
                       int* is_string) {
  *is_string = 0;
  switch (config_setting_type(s)) {
    case CONFIG_TYPE_FLOAT:
      fmt_double(text, tsz, config_setting_get_float(s) + 0.0);
      snprintf(json, jsz, "%s", text);
      return 0;
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
      snprintf(text, tsz, "%lld", (long long)config_setting_get_int64(s));
      snprintf(json, jsz, "%s", text);
      return 0;
    case CONFIG_TYPE_BOOL:
      snprintf(text, tsz, "%s", config_setting_get_bool(s) ? "true" : "false");
      snprintf(json, jsz, "%s", text);
      return 0;
    case CONFIG_TYPE_STRING: {
      const char* v = config_setting_get_string(s);
      snprintf(text, tsz, "%s", v);
      size_t k = 0;
      json[k++] = '"';
      for (const char* p = v; *p && k + 8 < jsz; p++) {
        if (*p == '"' || *p == '\\') json[k++] = '\\';
        if ((unsigned char)*p < 0x20) continue;
        json[k++] = *p;
      }
      json[k++] = '"';
      json[k] = '\0';
      *is_string = 1;
      return 0;
    }
    default: return -1;
  }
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

// ---------------------------------------------------------------- applying values

int qwc_axis_apply(const qwc_axis* a, int vi, qw_model* m, char* msg, size_t msz) {
  const char* text = a->vals[vi].text;
  if (!a->p) {  // aero.case
    if (qw_aero_set_case(&m->aero, text)) {
      snprintf(msg, msz, "'%s': expected \"none\", \"flapping\", \"drag\" or \"both\"", text);
      return -1;
    }
    return 0;
  }
  if (a->elem >= 0) return qw_param_set_text(m, a->p, a->elem, text, msg, msz);
  char as[640];
  snprintf(as, sizeof as, "%s=%s", a->p->key, text);
  return qw_param_apply(m, as, msg, msz);
}

int qwc_campaign_model(const qwc_campaign* c, int64_t point, qw_model* m, char* err,
                       size_t err_sz) {
  *m = c->base;
  char msg[512];
  for (int k = 0; k < c->naxes; k++) {
    int vi = qwc_axis_index(c, point, k);
    if (qwc_axis_apply(&c->ax[k], vi, m, msg, sizeof msg)) {
      char km[768];
      key_msg(km, sizeof km, c->ax[k].key, msg);
      snprintf(err, err_sz, "%s:%d: %s", c->file, c->ax[k].vals[vi].line, km);
      return -1;
    }
  }
  char key[96];
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  // name the sweep entry responsible if there is one
  for (int k = 0; k < c->naxes; k++) {
    const qwc_axis* a = &c->ax[k];
    int hit = a->p ? strcmp(a->p->key, key) == 0
                   : (strcmp(key, "aero.flapping") == 0 || strcmp(key, "aero.drag") == 0);
    if (hit) {
      int vi = qwc_axis_index(c, point, k);
      char km[768];
      key_msg(km, sizeof km, a->p ? a->p->key : key, msg);
      snprintf(err, err_sz, "%s:%d: %s (sweep value %s)", c->file, a->vals[vi].line, km,
               a->vals[vi].text);
      return -1;
    }
  }
  char where[512] = "";
  size_t w = 0;
  for (int k = 0; k < c->naxes && w + 8 < sizeof where; k++)
    w += (size_t)snprintf(where + w, sizeof where - w, "%s%s=%s", k ? ", " : "", c->ax[k].key,
                          c->ax[k].vals[qwc_axis_index(c, point, k)].text);
  char km[768];
  key_msg(km, sizeof km, key, msg);
  snprintf(err, err_sz, "%s:%d: %s (at sweep point %lld: %s)", c->file, c->sweep_line, km,
           (long long)point, where);
  return -1;
}

int qwc_axis_index(const qwc_campaign* c, int64_t point, int k) {
  if (c->zip) return (int)point;
  return (int)((point / c->stride[k]) % c->ax[k].n);
}

// ---------------------------------------------------------------- the base scenario

// ---------------------------------------------------------------- sweeps

static int add_value(qwc_axis* a, const char* text, const char* json, int is_string, int line) {
  if (a->n >= a->cap) {
    int cap = a->cap ? 2 * a->cap : 16;
    qwc_value* v = realloc(a->vals, (size_t)cap * sizeof *v);
    if (!v) return -1;
    a->vals = v;
    a->cap = cap;
  }
  qwc_value* v = &a->vals[a->n];
  char csv[600];
  csv_field(csv, sizeof csv, text);
  v->text = xstrdup(text);
  v->json = xstrdup(json);
  v->csv = xstrdup(csv);
  v->is_string = is_string;
  v->line = line;
  if (!v->text || !v->json || !v->csv) return -1;
  a->n++;
  return 0;
}

#define FAILF(line, ...)                                              \
  do {                                                                \
    int n_ = snprintf(err, err_sz, "%s:%d: ", file, (line));          \
    if (n_ > 0 && (size_t)n_ < err_sz)                                \
      snprintf(err + n_, err_sz - (size_t)n_, __VA_ARGS__);           \
    return -1;                                                        \
  } while (0)

static int parse_key(qwc_axis* a, const char* key, const char* file, int line, char* err,
                     size_t err_sz) {
  snprintf(a->key, sizeof a->key, "%s", key);
  a->elem = -1;
  a->p = NULL;
  if (strcmp(key, "aero.case") == 0) return 0;
  char base[96];
  snprintf(base, sizeof base, "%s", key);
  char* br = strchr(base, '[');
  if (br) {
    char* end = NULL;
    long idx = strtol(br + 1, &end, 10);
    if (end == br + 1 || *end != ']' || end[1] != '\0' || idx < 0) {
      FAILF(line, "%s: expected KEY or KEY[INDEX] (an element of an array parameter)", key);
    }
    *br = '\0';
    a->elem = (int)idx;
  }
  a->p = qw_param_find(base);
  if (!a->p) FAILF(line, "%s: unknown parameter key in sweep (quadwind params lists them all)", key);
  if (a->elem >= a->p->count)
    FAILF(line, "%s: %s has %d element%s (indices 0 to %d)", key, a->p->key, a->p->count,
          a->p->count > 1 ? "s" : "", a->p->count - 1);
  return 0;
}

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

static int parse_axis(const config_setting_t* e, int idx, const char* file, qwc_axis* a,
                      char* err, size_t err_sz) {
  int line = line_of(e);
  a->line = line;
  if (config_setting_type(e) != CONFIG_TYPE_GROUP)
    FAILF(line, "sweep[%d]: expected a group { key = \"...\"; values = [...]; } or "
          "{ key = \"...\"; from = A; to = B; step = S; }", idx);
  const config_setting_t *key = NULL, *values = NULL, *from = NULL, *to = NULL, *step = NULL,
                         *count = NULL;
  int n = config_setting_length(e);
  for (int i = 0; i < n; i++) {
    const config_setting_t* s = config_setting_get_elem(e, (unsigned)i);
    const char* nm = config_setting_name(s);
    if (!strcmp(nm, "key")) key = s;
    else if (!strcmp(nm, "values")) values = s;
    else if (!strcmp(nm, "from")) from = s;
    else if (!strcmp(nm, "to")) to = s;
    else if (!strcmp(nm, "step")) step = s;
    else if (!strcmp(nm, "count")) count = s;
    else
      FAILF(line_of(s), "sweep[%d].%s: unknown setting (expected key, and values or from/to/step "
            "or from/to/count)", idx, nm);
  }
  if (!key || config_setting_type(key) != CONFIG_TYPE_STRING)
    FAILF(key ? line_of(key) : line, "sweep[%d].key: expected the parameter key in quotes", idx);
  if (parse_key(a, config_setting_get_string(key), file, line_of(key), err, err_sz)) return -1;
  const char* K = a->key;
  int is_vector = a->p && a->elem < 0 && a->p->count > 1;
  if (values && (from || to || step || count))
    FAILF(line_of(values), "%s: give either values or a range (from/to/step), not both", K);
  if (values) {
    int t = config_setting_type(values);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
      FAILF(line_of(values), "%s: values must be a list, e.g. [1.0, 2.0] or (\"a\", \"b\")", K);
    int nv = config_setting_length(values);
    if (nv == 0) FAILF(line_of(values), "%s: empty list of values", K);
    for (int i = 0; i < nv; i++) {
      const config_setting_t* v = config_setting_get_elem(values, (unsigned)i);
      int vl = line_of(v) ? line_of(v) : line_of(values);
      int vt = config_setting_type(v);
      char text[512], json[600];
      int is_str = 0;
      if (vt == CONFIG_TYPE_ARRAY || vt == CONFIG_TYPE_LIST) {
        if (!is_vector)
          FAILF(vl, "%s: value %d is a list, but %s takes one value", K, i + 1, K);
        int ne = config_setting_length(v);
        if (ne != a->p->count && ne != 1)
          FAILF(vl, "%s: value %d has %d elements, expected %d", K, i + 1, ne, a->p->count);
        size_t tk = 0, jk = 0;
        text[tk++] = '[';
        json[jk++] = '[';
        for (int j = 0; j < ne; j++) {
          char et[128], ej[160];
          int s2;
          if (scalar_text(config_setting_get_elem(v, (unsigned)j), et, sizeof et, ej, sizeof ej,
                          &s2))
            FAILF(vl, "%s: value %d: expected numbers", K, i + 1);
          tk += (size_t)snprintf(text + tk, sizeof text - tk, "%s%s", j ? "," : "", et);
          jk += (size_t)snprintf(json + jk, sizeof json - jk, "%s%s", j ? ", " : "", ej);
        }
        snprintf(text + tk, sizeof text - tk, "]");
        snprintf(json + jk, sizeof json - jk, "]");
      } else if (scalar_text(v, text, sizeof text, json, sizeof json, &is_str)) {
        FAILF(vl, "%s: value %d: expected a number, a name in quotes or true/false", K, i + 1);
      }
      if (add_value(a, text, json, is_str, vl)) FAILF(vl, "%s: out of memory", K);
    }
  } else {
    if (!from || !to || (!step && !count) || (step && count))
      FAILF(line, "%s: a sweep needs values = [...], or from, to and step (or from, to and "
            "count)", K);
    if (!a->p || a->p->type == QW_P_ENUM || a->p->type == QW_P_BOOL)
      FAILF(line, "%s: a range needs a numeric parameter; list the values instead", K);
    double f, tv, sv = 0.0;
    if (number_of(from, &f)) FAILF(line_of(from), "%s: from: expected a number", K);
    if (number_of(to, &tv)) FAILF(line_of(to), "%s: to: expected a number", K);
    int64_t nv;
    if (step) {
      if (number_of(step, &sv)) FAILF(line_of(step), "%s: step: expected a number", K);
      if (sv == 0.0) FAILF(line_of(step), "%s: range step is zero", K);
      if (!isfinite(sv)) FAILF(line_of(step), "%s: range step is not finite", K);
      double span = (tv - f) / sv;
      if (span < -1e-9)
        FAILF(line_of(step), "%s: range from %g to %g with step %g is empty (the step has the "
              "wrong sign)", K, f, tv, sv);
      if (span > (double)QWC_SWEEP_HARD_MAX_RUNS)
        FAILF(line_of(step), "%s: range from %g to %g with step %g has more than %lld values", K,
              f, tv, sv, (long long)QWC_SWEEP_HARD_MAX_RUNS);
      nv = (int64_t)floor(span + 1e-9) + 1;
    } else {
      if (config_setting_type(count) != CONFIG_TYPE_INT &&
          config_setting_type(count) != CONFIG_TYPE_INT64)
        FAILF(line_of(count), "%s: count: expected a whole number", K);
      nv = (int64_t)config_setting_get_int64(count);
      if (nv < 1) FAILF(line_of(count), "%s: count must be at least 1 (got %lld)", K, (long long)nv);
      if (nv > QWC_SWEEP_HARD_MAX_RUNS)
        FAILF(line_of(count), "%s: count is more than %lld", K, (long long)QWC_SWEEP_HARD_MAX_RUNS);
    }
    for (int64_t i = 0; i < nv; i++) {
      double v;
      if (step)
        v = round12(f + (double)i * sv);
      else
        v = nv == 1 ? f : (i == nv - 1 ? tv : round12(f + (double)i * (tv - f) / (double)(nv - 1)));
      char text[64];
      fmt_double(text, sizeof text, v + 0.0);
      if (add_value(a, text, text, 0, line)) FAILF(line, "%s: out of memory", K);
    }
  }
  return 0;
}

// ---------------------------------------------------------------- statistics selection

static const struct {
  const char* name;
  int first, count;
} stat_groups[] = {
    {"position_std", QWC_ST_POS_STD_X, 3},       {"position_mean_error", QWC_ST_POS_MEAN_X, 3},
    {"max_position_error", QWC_ST_MAX_POS_ERR, 1}, {"attitude_mean", QWC_ST_ATT_MEAN_R, 3},
    {"attitude_std", QWC_ST_ATT_STD_R, 3},       {"all", 0, QWC_NSTAT}};

static int parse_stats(const config_setting_t* s, const char* file, qwc_campaign* c, char* err,
                       size_t err_sz) {
  int t = config_setting_type(s);
  if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST)
    FAILF(line_of(s), "stats: expected a list of names, e.g. [\"position_std\", \"attitude_std\"]");
  int n = config_setting_length(s);
  if (n == 0) FAILF(line_of(s), "stats: empty list");
  int on[QWC_NSTAT] = {0};
  for (int i = 0; i < n; i++) {
    const config_setting_t* e = config_setting_get_elem(s, (unsigned)i);
    int el = line_of(e) ? line_of(e) : line_of(s);
    if (config_setting_type(e) != CONFIG_TYPE_STRING) FAILF(el, "stats: expected names in quotes");
    const char* nm = config_setting_get_string(e);
    int found = 0;
    for (size_t g = 0; g < sizeof stat_groups / sizeof stat_groups[0]; g++)
      if (!strcmp(nm, stat_groups[g].name)) {
        for (int k = 0; k < stat_groups[g].count; k++) on[stat_groups[g].first + k] = 1;
        found = 1;
      }
    for (int k = 0; k < QWC_NSTAT && !found; k++)
      if (!strcmp(nm, qwc_stat_column(k))) on[k] = found = 1;
    if (!found)
      FAILF(el, "stats: unknown statistic '%s' (position_std, position_mean_error, "
            "max_position_error, attitude_mean, attitude_std, all, or a column name such as "
            "position_std_x_m)", nm);
  }
  c->nsel = 0;
  for (int k = 0; k < QWC_NSTAT; k++)
    if (on[k]) c->sel[c->nsel++] = k;
  return 0;
}

// ---------------------------------------------------------------- the whole file

static const char* const top_keys =
    "name, seed, seeds, common_seeds, preset, base, set, sweep, combine, stats";

static int whole_int(const config_setting_t* s, long long* v) {
  int t = config_setting_type(s);
  if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64) return -1;
  *v = config_setting_get_int64(s);
  return 0;
}

static uint64_t fnv(uint64_t h, const void* p, size_t n) {
  const unsigned char* b = p;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

static int fingerprint(qwc_campaign* c) {
  char* buf = NULL;
  size_t len = 0;
  FILE* f = open_memstream(&buf, &len);
  if (!f) return -1;
  qwc_write_scenario(f, &c->base);
  fprintf(f, "seed=%llu;seeds=%lld;common_seeds=%d;combine=%s;points=%lld;\n",
          (unsigned long long)c->seed, (long long)c->seeds, c->common_seeds,
          c->zip ? "zip" : "grid", (long long)c->points);
  for (int k = 0; k < c->naxes; k++) {
    fprintf(f, "axis %s:", c->ax[k].key);
    for (int i = 0; i < c->ax[k].n; i++) fprintf(f, " %s", c->ax[k].vals[i].text);
    fputc('\n', f);
  }
  for (int k = 0; k < c->nsel; k++) fprintf(f, "stat %s\n", qwc_stat_column(c->sel[k]));
  if (fclose(f) != 0) {
    free(buf);
    return -1;
  }
  c->fingerprint = fnv(0xcbf29ce484222325ULL, buf, len);
  free(buf);
  return 0;
}

typedef struct set_note {
  char key[96];
  int line;
} set_note;

static void note_set(set_note* sets, int* n, const char* key, int line) {
  if (*n >= 64) return;
  snprintf(sets[*n].key, sizeof sets[*n].key, "%s", key);
  sets[*n].line = line;
  (*n)++;
}

static int load(config_t* cfg, int ok, const char* file, const char* base_dir, int force,
                qwc_campaign* c, char* err, size_t err_sz) {
  snprintf(c->file, sizeof c->file, "%s", file);
  if (!ok) {
    if (config_error_type(cfg) == CONFIG_ERR_FILE_IO)
      snprintf(err, err_sz, "%s: cannot read the file", file);
    else
      snprintf(err, err_sz, "%s:%d: syntax error: %s", file, config_error_line(cfg),
               config_error_text(cfg));
    return -1;
  }
  const config_setting_t* root = config_root_setting(cfg);
  const config_setting_t *s_name = NULL, *s_seed = NULL, *s_seeds = NULL, *s_common = NULL,
                         *s_preset = NULL, *s_base = NULL, *s_set = NULL, *s_sweep = NULL,
                         *s_combine = NULL, *s_stats = NULL;
  int n = config_setting_length(root);
  for (int i = 0; i < n; i++) {
    const config_setting_t* s = config_setting_get_elem(root, (unsigned)i);
    const char* nm = config_setting_name(s);
    if (!strcmp(nm, "name")) s_name = s;
    else if (!strcmp(nm, "seed")) s_seed = s;
    else if (!strcmp(nm, "seeds")) s_seeds = s;
    else if (!strcmp(nm, "common_seeds")) s_common = s;
    else if (!strcmp(nm, "preset")) s_preset = s;
    else if (!strcmp(nm, "base")) s_base = s;
    else if (!strcmp(nm, "set")) s_set = s;
    else if (!strcmp(nm, "sweep")) s_sweep = s;
    else if (!strcmp(nm, "combine")) s_combine = s;
    else if (!strcmp(nm, "stats")) s_stats = s;
    else if (qw_param_find(nm) || !strcmp(nm, "vehicle") || !strcmp(nm, "wind") ||
             !strcmp(nm, "controller") || !strcmp(nm, "scenario") || !strcmp(nm, "aero") ||
             !strcmp(nm, "env"))
      FAILF(line_of(s), "%s: scenario settings go inside base = { ... }; (or in a scenario file "
            "named by base = \"file.cfg\";)", nm);
    else
      FAILF(line_of(s), "%s: unknown campaign setting (expected one of: %s)", nm, top_keys);
  }

  // name
  if (s_name) {
    if (config_setting_type(s_name) != CONFIG_TYPE_STRING)
      FAILF(line_of(s_name), "name: expected a name in quotes");
    snprintf(c->name, sizeof c->name, "%s", config_setting_get_string(s_name));
  } else {
    const char* b = strrchr(file, '/');
    snprintf(c->name, sizeof c->name, "%s", b ? b + 1 : file);
    char* dot = strrchr(c->name, '.');
    if (dot && dot != c->name) *dot = '\0';
  }
  for (char* p = c->name; *p; p++)
    if (*p == '"' || *p == '\\' || *p == '/' || (unsigned char)*p < 0x20) *p = '_';
  if (!strcmp(c->name, ".") || !strcmp(c->name, "..") || !c->name[0]) snprintf(c->name, sizeof c->name, "_");
  // seeds
  long long v;
  c->seed = 1;
  if (s_seed) {
    if (whole_int(s_seed, &v) || v < 0)
      FAILF(line_of(s_seed), "seed: expected a non-negative whole number");
    c->seed = (uint64_t)v;
  }
  c->seeds = 1;
  if (s_seeds) {
    if (whole_int(s_seeds, &v) || v < 1)
      FAILF(line_of(s_seeds), "seeds: expected a whole number of runs per parameter point, >= 1");
    if (v > QWC_SWEEP_HARD_MAX_RUNS)
      FAILF(line_of(s_seeds), "seeds: more than %lld", (long long)QWC_SWEEP_HARD_MAX_RUNS);
    c->seeds = v;
  }
  if (s_common) {
    if (config_setting_type(s_common) != CONFIG_TYPE_BOOL)
      FAILF(line_of(s_common), "common_seeds: expected true or false");
    c->common_seeds = config_setting_get_bool(s_common);
  }
  if (s_combine) {
    const char* cm = config_setting_type(s_combine) == CONFIG_TYPE_STRING
                         ? config_setting_get_string(s_combine)
                         : "";
    if (!strcmp(cm, "grid")) c->zip = 0;
    else if (!strcmp(cm, "zip")) c->zip = 1;
    else FAILF(line_of(s_combine), "combine: expected \"grid\" (every combination) or \"zip\" "
               "(the sweeps side by side)");
  }

  // base scenario: defaults, preset, base (file or group), set
  c->base = qw_model_default();
  if (s_preset) {
    const char* pr = config_setting_type(s_preset) == CONFIG_TYPE_STRING
                         ? config_setting_get_string(s_preset)
                         : "";
    if (!strcmp(pr, "track")) qw_scenario_set_track(&c->base);
    else if (strcmp(pr, "hover"))
      FAILF(line_of(s_preset), "preset: expected \"hover\" or \"track\"");
  }
  qwc_origin* o = calloc(1, sizeof *o);
  if (!o) FAILF(1, "out of memory");
  int rc = -1;
  char base_file[1024] = "";
  if (s_base) {
    int t = config_setting_type(s_base);
    if (t == CONFIG_TYPE_STRING) {
      const char* bp = config_setting_get_string(s_base);
      if (bp[0] == '/' || !base_dir || !base_dir[0])
        snprintf(base_file, sizeof base_file, "%s", bp);
      else
        snprintf(base_file, sizeof base_file, "%s/%s", base_dir, bp);
      char e2[1024];
      if (qwc_load_file(base_file, &c->base, o, e2, sizeof e2)) {
        snprintf(err, err_sz, "%s:%d: base: %s", file, line_of(s_base), e2);
        goto done;
      }
    } else if (t == CONFIG_TYPE_GROUP) {
      snprintf(o->file, sizeof o->file, "%s", file);
      if (qwc_load_group(s_base, file, "base.", &c->base, o, err, err_sz)) goto done;
    } else {
      snprintf(err, err_sz, "%s:%d: base: expected a scenario file name in quotes or a group "
               "{ ... } of scenario settings", file, line_of(s_base));
      goto done;
    }
  }
  // set = ["key=value", ...]: like --set, after the base
  set_note sets[64];
  memset(sets, 0, sizeof sets);
  int nsets = 0;
  if (s_set) {
    int t = config_setting_type(s_set);
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST) {
      snprintf(err, err_sz, "%s:%d: set: expected a list of \"key=value\" strings", file,
               line_of(s_set));
      goto done;
    }
    int ns = config_setting_length(s_set);
    for (int i = 0; i < ns; i++) {
      const config_setting_t* e = config_setting_get_elem(s_set, (unsigned)i);
      int el = line_of(e) ? line_of(e) : line_of(s_set);
      if (config_setting_type(e) != CONFIG_TYPE_STRING) {
        snprintf(err, err_sz, "%s:%d: set: expected \"key=value\" strings", file, el);
        goto done;
      }
      const char* as = config_setting_get_string(e);
      char e2[512];
      if (qwc_apply_set(as, &c->base, NULL, e2, sizeof e2)) {
        // e2 reads "--set KEY=VALUE: message"
        const char* msg = strncmp(e2, "--set ", 6) == 0 ? e2 + 6 : e2;
        snprintf(err, err_sz, "%s:%d: set: %s", file, el, msg);
        goto done;
      }
      const char* eq = strchr(as, '=');
      size_t kl = eq ? (size_t)(eq - as) : strlen(as);
      while (kl > 0 && as[kl - 1] == ' ') kl--;
      char sk[96];
      if (kl >= sizeof sk) kl = sizeof sk - 1;
      memcpy(sk, as, kl);
      sk[kl] = '\0';
      if (!strcmp(sk, "aero.case")) {
        note_set(sets, &nsets, "aero.flapping", el);
        note_set(sets, &nsets, "aero.drag", el);
      } else {
        note_set(sets, &nsets, sk, el);
      }
    }
  }
  {
    qw_model chk = c->base;
    char key[96], msg[384];
    if (qw_model_compile(&chk, key, sizeof key, msg, sizeof msg)) {
      for (int i = nsets - 1; i >= 0; i--)
        if (!strcmp(sets[i].key, key)) {
          char km[768];
          key_msg(km, sizeof km, key, msg);
          snprintf(err, err_sz, "%s:%d: set: %s", file, sets[i].line, km);
          goto done;
        }
      char e2[1024];
      qwc_compile(&chk, o, e2, sizeof e2);
      if (s_base && config_setting_type(s_base) == CONFIG_TYPE_STRING)
        snprintf(err, err_sz, "%s:%d: base: %s", file, line_of(s_base), e2);
      else if (s_base && o->n > 0 && strncmp(e2, file, strlen(file)) == 0)
        snprintf(err, err_sz, "%s", e2);  // names this file and line already
      else
        snprintf(err, err_sz, "%s: %s", file, e2);
      goto done;
    }
  }

  // sweeps
  c->sweep_line = s_sweep ? line_of(s_sweep) : 1;
  if (s_sweep) {
    int t = config_setting_type(s_sweep);
    if (t == CONFIG_TYPE_GROUP) {
      // one sweep written as a group: sweep = { key = ...; values = ...; };
      c->naxes = 1;
      if (parse_axis(s_sweep, 0, file, &c->ax[0], err, err_sz)) goto done;
    } else if (t == CONFIG_TYPE_LIST) {
      int na = config_setting_length(s_sweep);
      if (na > QWC_SWEEP_MAX_AXES) {
        snprintf(err, err_sz, "%s:%d: sweep: more than %d sweeps", file, line_of(s_sweep),
                 QWC_SWEEP_MAX_AXES);
        goto done;
      }
      for (int k = 0; k < na; k++) {
        c->naxes = k + 1;
        if (parse_axis(config_setting_get_elem(s_sweep, (unsigned)k), k, file, &c->ax[k], err,
                       err_sz))
          goto done;
      }
    } else {
      snprintf(err, err_sz, "%s:%d: sweep: expected a list ( { key = \"...\"; values = [...]; }, "
               "... )", file, line_of(s_sweep));
      goto done;
    }
  }
  for (int k = 0; k < c->naxes; k++)
    for (int j = 0; j < k; j++)
      if (!strcmp(c->ax[k].key, c->ax[j].key) ||
          (c->ax[k].p && c->ax[k].p == c->ax[j].p &&
           (c->ax[k].elem < 0 || c->ax[j].elem < 0 || c->ax[k].elem == c->ax[j].elem))) {
        snprintf(err, err_sz, "%s:%d: %s: swept twice (also at line %d)", file, c->ax[k].line,
                 c->ax[k].key, c->ax[j].line);
        goto done;
      }
  // points and runs
  c->points = 1;
  if (c->zip && c->naxes > 0) {
    c->points = c->ax[0].n;
    for (int k = 1; k < c->naxes; k++)
      if (c->ax[k].n != c->ax[0].n) {
        snprintf(err, err_sz, "%s:%d: %s: combine = \"zip\" needs sweeps of the same length "
                 "(%d values here, %d in %s)", file, c->ax[k].line, c->ax[k].key, c->ax[k].n,
                 c->ax[0].n, c->ax[0].key);
        goto done;
      }
  } else {
    for (int k = c->naxes - 1; k >= 0; k--) {
      c->stride[k] = c->points;
      if ((double)c->points * (double)c->ax[k].n > (double)QWC_SWEEP_HARD_MAX_RUNS) {
        snprintf(err, err_sz, "%s:%d: %s: the grid has more than %lld parameter points", file,
                 c->ax[k].line, c->ax[k].key, (long long)QWC_SWEEP_HARD_MAX_RUNS);
        goto done;
      }
      c->points *= c->ax[k].n;
    }
  }
  {
    double runs = (double)c->points * (double)c->seeds;
    int ln = s_seeds ? line_of(s_seeds) : c->sweep_line;
    if (runs > (double)QWC_SWEEP_HARD_MAX_RUNS) {
      snprintf(err, err_sz, "%s:%d: seeds: %lld seeds x %lld points = %.0f runs, more than the "
               "limit of %lld", file, ln, (long long)c->seeds, (long long)c->points, runs,
               (long long)QWC_SWEEP_HARD_MAX_RUNS);
      goto done;
    }
    c->runs = c->points * c->seeds;
    if (!force && c->runs > QWC_SWEEP_MAX_RUNS) {
      snprintf(err, err_sz, "%s:%d: seeds: %lld seeds x %lld points = %lld runs, more than the "
               "maximum of %lld without --force", file, ln, (long long)c->seeds,
               (long long)c->points, (long long)c->runs, (long long)QWC_SWEEP_MAX_RUNS);
      goto done;
    }
  }
  // statistics
  c->nsel = QWC_NSTAT;
  for (int k = 0; k < QWC_NSTAT; k++) c->sel[k] = k;
  if (s_stats && parse_stats(s_stats, file, c, err, err_sz)) goto done;

  // every value on its own, then every point: nothing starts on bad input
  for (int k = 0; k < c->naxes; k++)
    for (int i = 0; i < c->ax[k].n; i++) {
      qw_model m = c->base;
      char msg[512];
      if (qwc_axis_apply(&c->ax[k], i, &m, msg, sizeof msg)) {
        char km[768];
        key_msg(km, sizeof km, c->ax[k].key, msg);
        snprintf(err, err_sz, "%s:%d: %s", file, c->ax[k].vals[i].line, km);
        goto done;
      }
    }
  for (int64_t p = 0; p < c->points; p++) {
    qw_model m;
    if (qwc_campaign_model(c, p, &m, err, err_sz)) goto done;
  }
  if (fingerprint(c)) {
    snprintf(err, err_sz, "%s: out of memory", file);
    goto done;
  }
  rc = 0;
done:
  free(o);
  return rc;
}

static void free_axes(qwc_campaign* c) {
  for (int k = 0; k < QWC_SWEEP_MAX_AXES; k++) {
    for (int i = 0; i < c->ax[k].n; i++) {
      free(c->ax[k].vals[i].text);
      free(c->ax[k].vals[i].json);
      free(c->ax[k].vals[i].csv);
    }
    free(c->ax[k].vals);
  }
}

void qwc_campaign_free(qwc_campaign* c) {
  if (!c) return;
  free_axes(c);
  free(c);
}

static int finish(config_t* cfg, int ok, const char* name, const char* base_dir, int force,
                  qwc_campaign** out, char* err, size_t err_sz) {
  qwc_campaign* c = calloc(1, sizeof *c);
  if (!c) {
    snprintf(err, err_sz, "out of memory");
    return -1;
  }
  int rc = load(cfg, ok, name, base_dir, force, c, err, err_sz);
  if (rc) {
    qwc_campaign_free(c);
    c = NULL;
  }
  *out = c;
  return rc;
}

int qwc_campaign_load(const char* path, int force, qwc_campaign** out, char* err, size_t err_sz) {
  config_t cfg;
  config_init(&cfg);
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", path);
  char* sl = strrchr(dir, '/');
  if (sl)
    *sl = '\0';
  else
    dir[0] = '\0';  // the current folder
  if (dir[0]) config_set_include_dir(&cfg, dir);
  int ok = config_read_file(&cfg, path) == CONFIG_TRUE;
  int rc = finish(&cfg, ok, path, dir, force, out, err, err_sz);
  config_destroy(&cfg);
  return rc;
}

int qwc_campaign_load_string(const char* text, const char* name, const char* base_dir, int force,
                             qwc_campaign** out, char* err, size_t err_sz) {
  config_t cfg;
  config_init(&cfg);
  int ok = config_read_string(&cfg, text) == CONFIG_TRUE;
  int rc = finish(&cfg, ok, name, base_dir, force, out, err, err_sz);
  config_destroy(&cfg);
  return rc;
}

// ---------------------------------------------------------------- accessors

int64_t qwc_campaign_runs(const qwc_campaign* c) { return c->runs; }
int64_t qwc_campaign_points(const qwc_campaign* c) { return c->points; }
int64_t qwc_campaign_seeds(const qwc_campaign* c) { return c->seeds; }
const char* qwc_campaign_name(const qwc_campaign* c) { return c->name; }
uint64_t qwc_campaign_fingerprint(const qwc_campaign* c) { return c->fingerprint; }

uint64_t qwc_campaign_seed_of(const qwc_campaign* c, int64_t run) {
  uint64_t i = c->common_seeds ? (uint64_t)(run % c->seeds) : (uint64_t)run;
  return qwc_derive_seed(c->seed, i);
}

uint64_t qwc_campaign_steps(const qwc_campaign* c, int64_t point) {
  qw_model m;
  char err[512];
  if (qwc_campaign_model(c, point, &m, err, sizeof err)) return 0;
  return (uint64_t)llround(m.scn.duration / m.scn.dt);
}
