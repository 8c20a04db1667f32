// quadwind io: scenario files via libconfig. Every leaf setting's dotted path
// must be a key of the library's parameter table (qw_param_find) or one of the
// command line's aliases (qwio_alias_find: aero.case).
#include <libconfig.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qwio_util.h"

void qwio_origin_note(qwio_origin* o, const char* key, int line) {
  if (!o) return;
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->at[i].key, key) == 0) {
      o->at[i].line = line;
      return;
    }
  if (o->n >= QWIO_MAX_KEYS) return;
  snprintf(o->at[o->n].key, sizeof o->at[o->n].key, "%s", key);
  o->at[o->n].line = line;
  o->n++;
}

static int origin_line(const qwio_origin* o, const char* key) {
  if (!o) return -1;
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->at[i].key, key) == 0) return o->at[i].line;
  return -1;
}

int qwio_config_read(config_t* cfg, const char* path, const char* text, const char* name,
                     char* err, size_t err_sz) {
  int ok = (path ? config_read_file(cfg, path) : config_read_string(cfg, text)) == CONFIG_TRUE;
  if (ok) return 0;
  if (config_error_type(cfg) == CONFIG_ERR_FILE_IO)
    qwio_set_err(err, err_sz, "%s: cannot read the file", name);
  else
    qwio_set_err(err, err_sz, "%s:%d: syntax error: %s", name, config_error_line(cfg),
                 config_error_text(cfg));
  return -1;
}

// ---------------------------------------------------------------- one setting

static int set_number(qw_model* m, const qw_param* p, int idx, const config_setting_t* s,
                      char* msg, size_t sz) {
  int t = config_setting_type(s);
  if (p->type == QW_P_ENUM) {
    if (t != CONFIG_TYPE_STRING) {
      snprintf(msg, sz, "expected a name in quotes");
      return -1;
    }
    return qw_param_set_text(m, p, idx, config_setting_get_string(s), msg, sz);
  }
  if (p->type == QW_P_BOOL) {
    if (t != CONFIG_TYPE_BOOL) {
      snprintf(msg, sz, "expected true or false");
      return -1;
    }
    return qw_param_set_number(m, p, idx, config_setting_get_bool(s) ? 1.0 : 0.0, msg, sz);
  }
  double v;
  if (t == CONFIG_TYPE_FLOAT)
    v = config_setting_get_float(s);
  else if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
    v = (double)config_setting_get_int64(s);
  else {
    snprintf(msg, sz, "expected a number%s", p->count > 1 ? " or a list of numbers" : "");
    return -1;
  }
  return qw_param_set_number(m, p, idx, v, msg, sz);
}

// the value(s) of parameter p from the leaf setting s: a scalar sets every
// element, a list one each; "file:line: LABELkey: message" on failure
static int set_param(qw_model* m, const qw_param* p, const config_setting_t* s, const char* key,
                     const char* file, int line, const char* label, char* err, size_t err_sz) {
  int t = config_setting_type(s);
  int list = t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST;
  if (list) {
    int len = config_setting_length(s);
    // per-rotor lists (QW_ROTOR_MAX values) may stop early: rotors 1..len
    if (p->count == 1 || len > p->count || (len != p->count && p->count != QW_ROTOR_MAX) ||
        len < 1)
      return qwio_fail_at(err, err_sz, file, line, "%s%s: expected %d value%s, got a list of %d",
                          label, key, p->count, p->count > 1 ? "s" : "", len);
  } else if (p->count > 1 &&
             !(t == CONFIG_TYPE_FLOAT || t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)) {
    return qwio_fail_at(err, err_sz, file, line, "%s%s: expected a list of %d numbers", label, key,
                        p->count);
  }
  char msg[384];
  int n = list ? config_setting_length(s) : p->count;
  for (int j = 0; j < n; j++)
    if (set_number(m, p, j, list ? config_setting_get_elem(s, (unsigned)j) : s, msg, sizeof msg))
      return qwio_fail_at(err, err_sz, file, line, "%s%s: %s", label, key,
                          qwio_after_key(msg, key));
  return 0;
}

static int walk(const config_setting_t* g, const char* prefix, const char* file, const char* label,
                qw_model* m, qwio_origin* o, char* err, size_t err_sz) {
  int n = config_setting_length(g);
  for (int i = 0; i < n; i++) {
    const config_setting_t* s = config_setting_get_elem(g, (unsigned)i);
    const char* name = config_setting_name(s);
    int line = (int)config_setting_source_line(s);
    char key[160];
    snprintf(key, sizeof key, "%s%s%s", prefix, prefix[0] ? "." : "", name ? name : "?");
    int t = config_setting_type(s);
    if (t == CONFIG_TYPE_GROUP) {
      if (walk(s, key, file, label, m, o, err, err_sz)) return -1;
      continue;
    }
    const qwio_alias* al = qwio_alias_find(key);
    if (al) {
      if (t != CONFIG_TYPE_STRING || qwio_alias_apply(al, m, config_setting_get_string(s)))
        return qwio_fail_at(err, err_sz, file, line, "%s%s: expected %s", label, key, al->expect_q);
      qwio_alias_note(al, o, line);
      continue;
    }
    const qw_param* p = qw_param_find(key);
    if (!p)
      return qwio_fail_at(err, err_sz, file, line,
                          "%s%s: unknown key (quadwind params lists them all)", label, key);
    if (set_param(m, p, s, key, file, line, label, err, err_sz)) return -1;
    qwio_origin_note(o, key, line);
  }
  return 0;
}

// ---------------------------------------------------------------- whole files

int qwio_load_group(const config_setting_t* g, const char* file, const char* label, qw_model* m,
                    qwio_origin* o, char* err, size_t err_sz) {
  return walk(g, "", file, label, m, o, err, err_sz);
}

// path, or text when path is NULL
static int load(const char* path, const char* text, const char* name, qw_model* m,
                qwio_origin* o, char* err, size_t err_sz) {
  if (o) snprintf(o->file, sizeof o->file, "%s", name);
  config_t cfg;
  config_init(&cfg);
  int rc = qwio_config_read(&cfg, path, text, name, err, err_sz);
  if (rc == 0 && config_setting_length(config_root_setting(&cfg)) == 0) {
    // most likely the wrong file: say so rather than fly the defaults
    qwio_set_err(err, err_sz, "%s:1: the file holds no settings (an empty scenario)", name);
    rc = -1;
  }
  if (rc == 0) {
    qw_model tmp = *m;
    rc = walk(config_root_setting(&cfg), "", name, "", &tmp, o, err, err_sz);
    if (rc == 0) *m = tmp;
  }
  config_destroy(&cfg);
  return rc;
}

int qwio_load_file(const char* path, qw_model* m, qwio_origin* o, char* err, size_t err_sz) {
  return load(path, NULL, path, m, o, err, err_sz);
}

int qwio_load_string(const char* text, const char* name, qw_model* m, qwio_origin* o, char* err,
                     size_t err_sz) {
  return load(NULL, text, name, m, o, err, err_sz);
}

// ---------------------------------------------------------------- overrides and compile

int qwio_apply_set(const char* a, qw_model* m, qwio_origin* o, char* err, size_t err_sz) {
  char key[96];
  const char* eq = strchr(a, '=');
  size_t kl = eq ? (size_t)(eq - a) : 0;
  if (kl >= sizeof key) kl = sizeof key - 1;
  memcpy(key, a, kl);
  key[kl] = '\0';
  const qwio_alias* al = eq ? qwio_alias_find(key) : NULL;
  if (al) {
    if (qwio_alias_apply(al, m, eq + 1)) {
      qwio_set_err(err, err_sz, "--set %s: expected %s", a, al->expect);
      return -1;
    }
    qwio_alias_note(al, o, 0);
    return 0;
  }
  char msg[384];
  if (qw_param_apply(m, a, msg, sizeof msg)) {
    qwio_set_err(err, err_sz, "--set %s: %s", a, qwio_after_key(msg, key));
    return -1;
  }
  qwio_origin_note(o, key, 0);
  return 0;
}

int qwio_compile(qw_model* m, const qwio_origin* o, char* err, size_t err_sz) {
  char key[96], msg[384];
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  int line = origin_line(o, key);
  // messages from the library begin with the key; name it once
  const char* rest = qwio_after_key(msg, key);
  const char* sep = rest == msg ? "" : ": ";
  const char* k = rest == msg ? "" : key;
  if (line > 0)
    qwio_set_err(err, err_sz, "%s:%d: %s%s%s", o->file, line, k, sep, rest);
  else if (line == 0)
    qwio_set_err(err, err_sz, "--set %s%s%s", k[0] ? k : "", k[0] ? sep : "", rest);
  else
    qwio_set_err(err, err_sz, "%s%s%s (from the built-in defaults)", k, sep, rest);
  return -1;
}
