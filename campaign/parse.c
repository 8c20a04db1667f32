// quadwind campaign: campaign files (libconfig syntax, like scenarios): a base
// scenario, seeds, sweeps over parameter keys (parse_axis.c), the statistics
// to collect. Everything is checked here, before anything runs: every
// parameter point is built and compiled.
#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_internal.h"

// ---------------------------------------------------------------- applying values

int qwc_axis_apply(const qwc_axis* a, int vi, qw_model* m, char* msg, size_t msz) {
  const char* text = a->vals[vi].text;
  if (a->alias) {
    char why[1024];
    if (qwio_alias_apply(a->alias, m, text, NULL, why, sizeof why)) {
      if (strcmp(a->alias->key, "wind.field.file") == 0) snprintf(msg, msz, "%s", why);
      else snprintf(msg, msz, "'%s': expected %s", text, a->alias->expect_q);
      return -1;
    }
    return 0;
  }
  if (a->elem >= 0) return qw_param_set_text(m, a->p, a->elem, text, msg, msz);
  char as[640];
  snprintf(as, sizeof as, "%s=%s", a->p->key, text);
  return qw_param_apply(m, as, msg, msz);
}

int qwc_axis_index(const qwc_campaign* c, int64_t point, int k) {
  if (c->zip) return (int)point;
  return (int)((point / c->stride[k]) % c->ax[k].n);
}

// point's model did not compile (key, msg): name the sweep entry responsible
// if there is one, else the sweep and the point's values
static int point_error(const qwc_campaign* c, int64_t point, const char* key, const char* msg,
                       char* err, size_t err_sz) {
  char km[768];
  for (int k = 0; k < c->naxes; k++) {
    const qwc_axis* a = &c->ax[k];
    if (a->alias ? !qwio_alias_sets(a->alias, key) : strcmp(a->p->key, key) != 0) continue;
    const qwc_value* v = &a->vals[qwc_axis_index(c, point, k)];
    qwio_key_msg(km, sizeof km, a->p ? a->p->key : key, msg);
    return qwio_fail_at(err, err_sz, c->file, v->line, "%s (sweep value %s)", km, v->text);
  }
  char where[512] = "";
  size_t w = 0;
  for (int k = 0; k < c->naxes && w + 8 < sizeof where; k++)
    w += (size_t)snprintf(where + w, sizeof where - w, "%s%s=%s", k ? ", " : "", c->ax[k].key,
                          c->ax[k].vals[qwc_axis_index(c, point, k)].text);
  qwio_key_msg(km, sizeof km, key, msg);
  return qwio_fail_at(err, err_sz, c->file, c->sweep_line, "%s (at sweep point %lld: %s)", km,
                      (long long)point, where);
}

int qwc_campaign_model(const qwc_campaign* c, int64_t point, qw_model* m, char* err,
                       size_t err_sz) {
  *m = c->base;
  char msg[512], km[768];
  for (int k = 0; k < c->naxes; k++) {
    int vi = qwc_axis_index(c, point, k);
    if (qwc_axis_apply(&c->ax[k], vi, m, msg, sizeof msg)) {
      qwio_key_msg(km, sizeof km, c->ax[k].key, msg);
      return qwio_fail_at(err, err_sz, c->file, c->ax[k].vals[vi].line, "%s", km);
    }
  }
  char key[96];
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  return point_error(c, point, key, msg, err, err_sz);
}

// ---------------------------------------------------------------- statistics selection

// switch on the statistics named nm (a group, all, or a column); 0, or -1 if unknown
static int select_stat(const char* nm, int on[QWC_NSTAT]) {
  int first = 0, count = QWC_NSTAT;
  if (strcmp(nm, "all") && qwc_stat_group(nm, &first, &count)) {
    for (count = 1; first < QWC_NSTAT && strcmp(nm, qwc_stat_column(first)); first++) continue;
    if (first == QWC_NSTAT) return -1;
  }
  for (int k = 0; k < count; k++) on[first + k] = 1;
  return 0;
}

static int parse_stats(const config_setting_t* s, const char* file, qwc_campaign* c, char* err,
                       size_t err_sz) {
  int ln = qwc_line_of(s);
  if (!qwc_is_list(s))
    return qwio_fail_at(err, err_sz, file, ln,
                        "stats: expected a list of names, e.g. [\"position_std\", "
                        "\"attitude_std\"]");
  int n = config_setting_length(s);
  if (n == 0) return qwio_fail_at(err, err_sz, file, ln, "stats: empty list");
  int on[QWC_NSTAT] = {0};
  for (int i = 0; i < n; i++) {
    int el;
    const char* nm = qwc_list_string(s, i, &el);
    if (!nm) return qwio_fail_at(err, err_sz, file, el, "stats: expected names in quotes");
    if (select_stat(nm, on))
      return qwio_fail_at(err, err_sz, file, el,
                          "stats: unknown statistic '%s' (position_std, position_mean_error, "
                          "max_position_error, attitude_mean, attitude_std, all, or a column name "
                          "such as position_std_x_m)", nm);
  }
  c->nsel = 0;
  for (int k = 0; k < QWC_NSTAT; k++)
    if (on[k]) c->sel[c->nsel++] = k;
  return 0;
}

// ---------------------------------------------------------------- the fingerprint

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
  qwio_write_scenario(f, &c->base);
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

// ---------------------------------------------------------------- the top level

enum { S_NAME, S_SEED, S_SEEDS, S_COMMON, S_PRESET, S_BASE, S_SET, S_SWEEP, S_COMBINE, S_STATS,
       S_N };
static const char* const top_names[S_N] = {"name", "seed", "seeds", "common_seeds", "preset",
                                           "base", "set", "sweep", "combine", "stats"};
static const char* const top_keys =
    "name, seed, seeds, common_seeds, preset, base, set, sweep, combine, stats";

// a campaign file's top-level settings; an unknown one (or a scenario setting
// outside base) is an error
static int pick_top(const config_setting_t* root, const config_setting_t** s, const char* file,
                    char* err, size_t err_sz) {
  const config_setting_t* bad = qwc_pick(root, top_names, S_N, s);
  if (!bad) return 0;
  const char* nm = config_setting_name(bad);
  if (qw_param_find(nm) || !strcmp(nm, "vehicle") || !strcmp(nm, "wind") ||
      !strcmp(nm, "controller") || !strcmp(nm, "scenario") || !strcmp(nm, "aero") ||
      !strcmp(nm, "env"))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(bad),
                        "%s: scenario settings go inside base = { ... }; (or in a scenario file "
                        "named by base = \"file.cfg\";)", nm);
  char dym[160];
  return qwio_fail_at(err, err_sz, file, qwc_line_of(bad),
                      "%s: unknown campaign setting%s (expected one of: %s)", nm,
                      qwio_did_you_mean(dym, sizeof dym, qwio_suggest(nm, top_names, S_N)), top_keys);
}

static void parse_name(qwc_campaign* c, const config_setting_t* s_name, const char* file) {
  if (s_name) {
    snprintf(c->name, sizeof c->name, "%s", config_setting_get_string(s_name));
  } else {
    const char* b = strrchr(file, '/');
    snprintf(c->name, sizeof c->name, "%s", b ? b + 1 : file);
    char* dot = strrchr(c->name, '.');
    if (dot && dot != c->name) *dot = '\0';
  }
  for (char* p = c->name; *p; p++)
    if (*p == '"' || *p == '\\' || *p == '/' || (unsigned char)*p < 0x20) *p = '_';
  if (!strcmp(c->name, ".") || !strcmp(c->name, "..") || !c->name[0])
    snprintf(c->name, sizeof c->name, "_");
}

static int whole_int(const config_setting_t* s, long long* v) {
  int t = config_setting_type(s);
  if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64) return -1;
  *v = config_setting_get_int64(s);
  return 0;
}

// name, seed, seeds, common_seeds, combine
static int parse_header(qwc_campaign* c, const config_setting_t* const* s, const char* file,
                        char* err, size_t err_sz) {
  if (s[S_NAME] && config_setting_type(s[S_NAME]) != CONFIG_TYPE_STRING)
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s[S_NAME]),
                        "name: expected a name in quotes");
  parse_name(c, s[S_NAME], file);
  long long v;
  c->seed = 1;
  if (s[S_SEED]) {
    if (whole_int(s[S_SEED], &v) || v < 0)
      return qwio_fail_at(err, err_sz, file, qwc_line_of(s[S_SEED]),
                          "seed: expected a non-negative whole number");
    c->seed = (uint64_t)v;
  }
  c->seeds = 1;
  if (s[S_SEEDS]) {
    int ln = qwc_line_of(s[S_SEEDS]);
    if (whole_int(s[S_SEEDS], &v) || v < 1)
      return qwio_fail_at(err, err_sz, file, ln,
                          "seeds: expected a whole number of runs per parameter point, >= 1");
    if (v > QWC_SWEEP_HARD_MAX_RUNS)
      return qwio_fail_at(err, err_sz, file, ln, "seeds: more than %lld",
                          (long long)QWC_SWEEP_HARD_MAX_RUNS);
    c->seeds = v;
  }
  if (s[S_COMMON]) {
    if (config_setting_type(s[S_COMMON]) != CONFIG_TYPE_BOOL)
      return qwio_fail_at(err, err_sz, file, qwc_line_of(s[S_COMMON]),
                          "common_seeds: expected true or false");
    c->common_seeds = config_setting_get_bool(s[S_COMMON]);
  }
  if (s[S_COMBINE]) {
    const char* cm = config_setting_type(s[S_COMBINE]) == CONFIG_TYPE_STRING
                         ? config_setting_get_string(s[S_COMBINE])
                         : "";
    if (!strcmp(cm, "grid")) c->zip = 0;
    else if (!strcmp(cm, "zip")) c->zip = 1;
    else return qwio_fail_at(err, err_sz, file, qwc_line_of(s[S_COMBINE]),
                             "combine: expected \"grid\" (every combination) or \"zip\" "
                             "(the sweeps side by side)");
  }
  return 0;
}

// ---------------------------------------------------------------- the base scenario

// the line of each key set by set = [...]
typedef struct set_notes {
  int n;
  struct {
    char key[96];
    int line;
  } at[64];
} set_notes;

static void note_set(set_notes* sn, const char* key, int line) {
  if (sn->n >= 64 || !key) return;
  snprintf(sn->at[sn->n].key, sizeof sn->at[sn->n].key, "%s", key);
  sn->at[sn->n].line = line;
  sn->n++;
}

// defaults, preset, then base: a scenario file (relative to base_dir) or a group
static int load_base(qwc_campaign* c, const config_setting_t* const* s, const char* file,
                     const char* base_dir, qwio_origin* o, char* err, size_t err_sz) {
  c->base = qw_model_default();
  const config_setting_t* s_preset = s[S_PRESET];
  const config_setting_t* s_base = s[S_BASE];
  if (s_preset) {
    const char* pr = config_setting_type(s_preset) == CONFIG_TYPE_STRING
                         ? config_setting_get_string(s_preset)
                         : "";
    if (!strcmp(pr, "track")) qw_scenario_set_track(&c->base);
    else if (strcmp(pr, "hover"))
      return qwio_fail_at(err, err_sz, file, qwc_line_of(s_preset),
                          "preset: expected \"hover\" or \"track\"");
  }
  if (!s_base) return 0;
  int t = config_setting_type(s_base);
  if (t == CONFIG_TYPE_GROUP) {
    snprintf(o->file, sizeof o->file, "%s", file);
    return qwio_load_group(s_base, file, "base.", &c->base, o, err, err_sz);
  }
  if (t != CONFIG_TYPE_STRING)
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s_base),
                        "base: expected a scenario file name in quotes or a group "
                        "{ ... } of scenario settings");
  char base_file[1024];
  const char* bp = config_setting_get_string(s_base);
  if (bp[0] == '/' || !base_dir || !base_dir[0])
    snprintf(base_file, sizeof base_file, "%s", bp);
  else
    snprintf(base_file, sizeof base_file, "%s/%s", base_dir, bp);
  char e2[1024];
  if (qwio_load_file(base_file, &c->base, o, e2, sizeof e2))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s_base), "base: %s", e2);
  return 0;
}

// set = ["key=value", ...]: like --set, after the base
static int apply_sets(qwc_campaign* c, const config_setting_t* s_set, const char* file,
                      set_notes* sn, char* err, size_t err_sz) {
  if (!qwc_is_list(s_set))
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s_set),
                        "set: expected a list of \"key=value\" strings");
  int ns = config_setting_length(s_set);
  for (int i = 0; i < ns; i++) {
    int el;
    const char* as = qwc_list_string(s_set, i, &el);
    if (!as) return qwio_fail_at(err, err_sz, file, el, "set: expected \"key=value\" strings");
    char e2[512];
    if (qwio_apply_set(as, &c->base, NULL, e2, sizeof e2)) {
      // e2 reads "--set KEY=VALUE: message"
      const char* msg = strncmp(e2, "--set ", 6) == 0 ? e2 + 6 : e2;
      return qwio_fail_at(err, err_sz, file, el, "set: %s", msg);
    }
    const char* eq = strchr(as, '=');
    size_t kl = eq ? (size_t)(eq - as) : strlen(as);
    while (kl > 0 && as[kl - 1] == ' ') kl--;
    char sk[96];
    if (kl >= sizeof sk) kl = sizeof sk - 1;
    memcpy(sk, as, kl);
    sk[kl] = '\0';
    const qwio_alias* al = qwio_alias_find(sk);
    for (int j = 0; j < (al ? 2 : 1); j++) note_set(sn, al ? al->sets[j] : sk, el);
  }
  return 0;
}

// the base must compile on its own: name the set entry, the base file or the
// base group's line that is to blame
static int check_base(const qwc_campaign* c, const config_setting_t* s_base, const set_notes* sn,
                      const qwio_origin* o, const char* file, char* err, size_t err_sz) {
  qw_model chk = c->base;
  char key[96], msg[384], km[768];
  if (qw_model_compile(&chk, key, sizeof key, msg, sizeof msg) == 0) return 0;
  for (int i = sn->n - 1; i >= 0; i--)
    if (!strcmp(sn->at[i].key, key)) {
      qwio_key_msg(km, sizeof km, key, msg);
      if (sn->at[i].line == 0) return qwio_set_err(err, err_sz, "--set %s", km), -1;
      return qwio_fail_at(err, err_sz, file, sn->at[i].line, "set: %s", km);
    }
  // a set entry that makes a default invalid: name the entry
  qwio_key_msg(km, sizeof km, key, msg);
  for (int i = sn->n - 1; i >= 0; i--) {
    qw_model alt = c->base;
    if (qwio_param_revert(&alt, sn->at[i].key) != 0 || !qwio_blames(&alt, key, msg)) continue;
    if (sn->at[i].line == 0)
      return qwio_set_err(err, err_sz, "--set %s: %s (%s is the built-in default)",
                          sn->at[i].key, km, key), -1;
    return qwio_fail_at(err, err_sz, file, sn->at[i].line, "set: %s: %s (%s is the built-in default)",
                        sn->at[i].key, km, key);
  }
  char e2[1024];
  qwio_compile(&chk, o, e2, sizeof e2);
  if (s_base && config_setting_type(s_base) == CONFIG_TYPE_STRING)
    return qwio_fail_at(err, err_sz, file, qwc_line_of(s_base), "base: %s", e2);
  if (s_base && o->n > 0 && strncmp(e2, file, strlen(file)) == 0)
    qwio_set_err(err, err_sz, "%s", e2);  // names this file and line already
  else
    qwio_set_err(err, err_sz, "%s: %s", file, e2);
  return -1;
}

static int build_base(qwc_campaign* c, const config_setting_t* const* s, const char* file,
                      const char* base_dir, char* err, size_t err_sz) {
  qwio_origin* o = calloc(1, sizeof *o);
  if (!o) return qwio_fail_at(err, err_sz, file, 1, "out of memory");
  set_notes sn;
  memset(&sn, 0, sizeof sn);
  int rc = load_base(c, s, file, base_dir, o, err, err_sz);
  for (int i = 0; rc == 0 && i < c->n_cli_sets; i++) {
    // the command line's --set: messages as run's ("--set KEY=VALUE: ..."); line 0
    rc = qwio_apply_set(c->cli_sets[i], &c->base, o, err, err_sz);
    const char* eq = strchr(c->cli_sets[i], '=');
    size_t kl = eq ? (size_t)(eq - c->cli_sets[i]) : 0;
    char sk[96];
    if (kl >= sizeof sk) kl = sizeof sk - 1;
    memcpy(sk, c->cli_sets[i], kl);
    sk[kl] = '\0';
    const qwio_alias* al = qwio_alias_find(sk);
    for (int j = 0; rc == 0 && j < (al ? 2 : 1); j++) note_set(&sn, al ? al->sets[j] : sk, 0);
  }
  if (rc == 0 && s[S_SET]) rc = apply_sets(c, s[S_SET], file, &sn, err, err_sz);
  if (rc == 0) rc = check_base(c, s[S_BASE], &sn, o, file, err, err_sz);
  free(o);
  return rc;
}

// ---------------------------------------------------------------- sweeps and points

static int parse_sweeps(qwc_campaign* c, const config_setting_t* s_sweep, const char* file,
                        char* err, size_t err_sz) {
  c->sweep_line = s_sweep ? qwc_line_of(s_sweep) : 1;
  if (!s_sweep) return 0;
  int t = config_setting_type(s_sweep);
  if (t == CONFIG_TYPE_GROUP) {
    // one sweep written as a group: sweep = { key = ...; values = ...; };
    c->naxes = 1;
    return qwc_parse_axis(s_sweep, 0, file, &c->ax[0], err, err_sz);
  }
  if (t != CONFIG_TYPE_LIST)
    return qwio_fail_at(err, err_sz, file, c->sweep_line,
                        "sweep: expected a list ( { key = \"...\"; values = [...]; }, ... )");
  int na = config_setting_length(s_sweep);
  if (na > QWC_SWEEP_MAX_AXES)
    return qwio_fail_at(err, err_sz, file, c->sweep_line, "sweep: more than %d sweeps",
                        QWC_SWEEP_MAX_AXES);
  for (int k = 0; k < na; k++) {
    c->naxes = k + 1;
    if (qwc_parse_axis(config_setting_get_elem(s_sweep, (unsigned)k), k, file, &c->ax[k], err,
                       err_sz))
      return -1;
  }
  return 0;
}

static int check_twice(const qwc_campaign* c, const char* file, char* err, size_t err_sz) {
  for (int k = 0; k < c->naxes; k++)
    for (int j = 0; j < k; j++) {
      const qwc_axis *a = &c->ax[k], *b = &c->ax[j];
      if (!strcmp(a->key, b->key) ||
          (a->p && a->p == b->p && (a->elem < 0 || b->elem < 0 || a->elem == b->elem)))
        return qwio_fail_at(err, err_sz, file, a->line, "%s: swept twice (also at line %d)",
                            a->key, b->line);
    }
  return 0;
}

// parameter points (grid or zip) and runs, within the limits
static int count_runs(qwc_campaign* c, const config_setting_t* s_seeds, int force,
                      const char* file, char* err, size_t err_sz) {
  c->points = 1;
  if (c->zip && c->naxes > 0) {
    c->points = c->ax[0].n;
    for (int k = 1; k < c->naxes; k++)
      if (c->ax[k].n != c->ax[0].n)
        return qwio_fail_at(err, err_sz, file, c->ax[k].line,
                            "%s: combine = \"zip\" needs sweeps of the same length (%d values "
                            "here, %d in %s)", c->ax[k].key, c->ax[k].n, c->ax[0].n, c->ax[0].key);
  } else {
    for (int k = c->naxes - 1; k >= 0; k--) {
      c->stride[k] = c->points;
      if ((double)c->points * (double)c->ax[k].n > (double)QWC_SWEEP_HARD_MAX_RUNS)
        return qwio_fail_at(err, err_sz, file, c->ax[k].line,
                            "%s: the grid has more than %lld parameter points", c->ax[k].key,
                            (long long)QWC_SWEEP_HARD_MAX_RUNS);
      c->points *= c->ax[k].n;
    }
  }
  double runs = (double)c->points * (double)c->seeds;
  int ln = s_seeds ? qwc_line_of(s_seeds) : c->sweep_line;
  if (runs > (double)QWC_SWEEP_HARD_MAX_RUNS)
    return qwio_fail_at(err, err_sz, file, ln,
                        "seeds: %lld seeds x %lld points = %.0f runs, more than the limit of %lld",
                        (long long)c->seeds, (long long)c->points, runs,
                        (long long)QWC_SWEEP_HARD_MAX_RUNS);
  c->runs = c->points * c->seeds;
  if (!force && c->runs > QWC_SWEEP_MAX_RUNS)
    return qwio_fail_at(err, err_sz, file, ln,
                        "seeds: %lld seeds x %lld points = %lld runs, more than the maximum of "
                        "%lld without --force", (long long)c->seeds, (long long)c->points,
                        (long long)c->runs, (long long)QWC_SWEEP_MAX_RUNS);
  return 0;
}

// every value on its own, then every point: nothing starts on bad input
static int check_points(const qwc_campaign* c, const char* file, char* err, size_t err_sz) {
  for (int k = 0; k < c->naxes; k++)
    for (int i = 0; i < c->ax[k].n; i++) {
      qw_model m = c->base;
      char msg[512], km[768];
      if (qwc_axis_apply(&c->ax[k], i, &m, msg, sizeof msg)) {
        qwio_key_msg(km, sizeof km, c->ax[k].key, msg);
        return qwio_fail_at(err, err_sz, file, c->ax[k].vals[i].line, "%s", km);
      }
    }
  for (int64_t p = 0; p < c->points; p++) {
    qw_model m;
    if (qwc_campaign_model(c, p, &m, err, err_sz)) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------- the whole file

static int load(const config_t* cfg, const char* file, const char* base_dir, int force,
                qwc_campaign* c, char* err, size_t err_sz) {
  const config_setting_t* s[S_N];
  if (pick_top(config_root_setting(cfg), s, file, err, err_sz) ||
      parse_header(c, s, file, err, err_sz) || build_base(c, s, file, base_dir, err, err_sz) ||
      parse_sweeps(c, s[S_SWEEP], file, err, err_sz) || check_twice(c, file, err, err_sz) ||
      count_runs(c, s[S_SEEDS], force, file, err, err_sz))
    return -1;
  c->nsel = QWC_NSTAT;
  for (int k = 0; k < QWC_NSTAT; k++) c->sel[k] = k;
  if (s[S_STATS] && parse_stats(s[S_STATS], file, c, err, err_sz)) return -1;
  if (check_points(c, file, err, err_sz)) return -1;
  if (fingerprint(c)) {
    qwio_set_err(err, err_sz, "%s: out of memory", file);
    return -1;
  }
  return 0;
}

static void free_axes(qwc_campaign* c) {
  for (int k = 0; k < QWC_SWEEP_MAX_AXES; k++) {
    for (int i = 0; i < c->ax[k].n; i++) {
      free(c->ax[k].vals[i].text);
      json_decref(c->ax[k].vals[i].json);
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

// read path (or text when path is NULL) and load it
static int load_any(const char* path, const char* text, const char* name, const char* base_dir,
                    int force, const char* const* sets, int n_sets, qwc_campaign** out,
                    char* err, size_t err_sz) {
  *out = NULL;
  qwc_campaign* c = calloc(1, sizeof *c);
  if (!c) {
    qwio_set_err(err, err_sz, "out of memory");
    return -1;
  }
  snprintf(c->file, sizeof c->file, "%s", name);
  c->cli_sets = sets;
  c->n_cli_sets = n_sets;
  config_t cfg;
  config_init(&cfg);
  if (path && base_dir && base_dir[0]) config_set_include_dir(&cfg, base_dir);
  int rc = qwio_config_read(&cfg, path, text, name, err, err_sz);
  if (rc == 0 && config_setting_length(config_root_setting(&cfg)) == 0) {
    // most likely the wrong file: say so rather than fly the defaults
    qwio_set_err(err, err_sz, "%s:1: the file holds no settings (an empty campaign)", name);
    rc = -1;
  }
  if (rc == 0) rc = load(&cfg, name, base_dir, force, c, err, err_sz);
  config_destroy(&cfg);
  c->cli_sets = NULL;
  c->n_cli_sets = 0;
  if (rc)
    qwc_campaign_free(c);
  else
    *out = c;
  return rc;
}

int qwc_campaign_load(const char* path, int force, qwc_campaign** out, char* err, size_t err_sz) {
  return qwc_campaign_load_sets(path, force, NULL, 0, out, err, err_sz);
}

int qwc_campaign_load_sets(const char* path, int force, const char* const* sets, int n_sets,
                           qwc_campaign** out, char* err, size_t err_sz) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", path);
  char* sl = strrchr(dir, '/');
  if (sl)
    *sl = '\0';
  else
    dir[0] = '\0';  // the current folder
  return load_any(path, NULL, path, dir, force, sets, n_sets, out, err, err_sz);
}

int qwc_campaign_load_string(const char* text, const char* name, const char* base_dir, int force,
                             qwc_campaign** out, char* err, size_t err_sz) {
  return load_any(NULL, text, name, base_dir, force, NULL, 0, out, err, err_sz);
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
  return (uint64_t)llround(m.scenario.duration / m.scenario.dt);
}
