// Scenario files via libconfig: every leaf setting's dotted path must be a key of
// the library's parameter table (qw_param_find); "aero.case" is the one alias.
#include "config.h"

#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void qwc_origin_note(qwc_origin* o, const char* key, int line) {
  if (!o) return;
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->at[i].key, key) == 0) {
      o->at[i].line = line;
      return;
    }
  if (o->n >= QWC_MAX_KEYS) return;
  snprintf(o->at[o->n].key, sizeof o->at[o->n].key, "%s", key);
  o->at[o->n].line = line;
  o->n++;
}

static int origin_line(const qwc_origin* o, const char* key) {
  if (!o) return -1;
  for (int i = 0; i < o->n; i++)
    if (strcmp(o->at[i].key, key) == 0) return o->at[i].line;
  return -1;
}

// msg without a leading "key: " (the caller names the key itself)
static const char* after_key(const char* msg, const char* key) {
  size_t n = strlen(key);
  if (strncmp(msg, key, n) == 0 && msg[n] == ':' && msg[n + 1] == ' ') return msg + n + 2;
  return msg;
}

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

static int walk(const config_setting_t* g, const char* prefix, const char* file, const char* label,
                qw_model* m, qwc_origin* o, char* err, size_t err_sz) {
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
    char msg[384];
    if (strcmp(key, "aero.case") == 0) {
      if (t != CONFIG_TYPE_STRING || qw_aero_set_case(&m->aero, config_setting_get_string(s))) {
        snprintf(err, err_sz, "%s:%d: %saero.case: expected \"none\", \"flapping\", \"drag\" or \"both\"",
                 file, line, label);
        return -1;
      }
      qwc_origin_note(o, "aero.flapping", line);
      qwc_origin_note(o, "aero.drag", line);
      continue;
    }
    const qw_param* p = qw_param_find(key);
    if (!p) {
      snprintf(err, err_sz, "%s:%d: %s%s: unknown key (quadwind params lists them all)", file, line,
               label, key);
      return -1;
    }
    if (t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST) {
      int len = config_setting_length(s);
      // per-rotor lists (QW_ROTOR_MAX values) may stop early: rotors 1..len
      if (p->count == 1 || len > p->count || (len != p->count && p->count != QW_ROTOR_MAX) ||
          len < 1) {
        snprintf(err, err_sz, "%s:%d: %s%s: expected %d value%s, got a list of %d", file, line, label, key,
                 p->count, p->count > 1 ? "s" : "", len);
        return -1;
      }
      for (int j = 0; j < len; j++)
        if (set_number(m, p, j, config_setting_get_elem(s, (unsigned)j), msg, sizeof msg)) {
          snprintf(err, err_sz, "%s:%d: %s%s: %s", file, line, label, key, after_key(msg, key));
          return -1;
        }
    } else {
      if (p->count > 1 && !(t == CONFIG_TYPE_FLOAT || t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)) {
        snprintf(err, err_sz, "%s:%d: %s%s: expected a list of %d numbers", file, line, label, key,
                 p->count);
        return -1;
      }
      for (int j = 0; j < p->count; j++)
        if (set_number(m, p, j, s, msg, sizeof msg)) {
          snprintf(err, err_sz, "%s:%d: %s%s: %s", file, line, label, key, after_key(msg, key));
          return -1;
        }
    }
    qwc_origin_note(o, key, line);
  }
  return 0;
}

int qwc_load_group(const config_setting_t* g, const char* file, const char* label, qw_model* m,
                   qwc_origin* o, char* err, size_t err_sz) {
  return walk(g, "", file, label, m, o, err, err_sz);
}

static int load(config_t* cfg, int ok, const char* name, qw_model* m, qwc_origin* o, char* err,
                size_t err_sz) {
  if (o) {
    snprintf(o->file, sizeof o->file, "%s", name);
  }
  if (!ok) {
    if (config_error_type(cfg) == CONFIG_ERR_FILE_IO)
      snprintf(err, err_sz, "%s: cannot read the file", name);
    else
      snprintf(err, err_sz, "%s:%d: syntax error: %s", name, config_error_line(cfg),
               config_error_text(cfg));
    return -1;
  }
  if (config_setting_length(config_root_setting(cfg)) == 0) {
    // most likely the wrong file: say so rather than fly the defaults
    snprintf(err, err_sz, "%s:1: the file holds no settings (an empty scenario)", name);
    return -1;
  }
  qw_model tmp = *m;
  int rc = walk(config_root_setting(cfg), "", name, "", &tmp, o, err, err_sz);
  if (rc == 0) *m = tmp;
  return rc;
}

int qwc_load_file(const char* path, qw_model* m, qwc_origin* o, char* err, size_t err_sz) {
  config_t cfg;
  config_init(&cfg);
  int ok = config_read_file(&cfg, path) == CONFIG_TRUE;
  int rc = load(&cfg, ok, path, m, o, err, err_sz);
  config_destroy(&cfg);
  return rc;
}

int qwc_load_string(const char* text, const char* name, qw_model* m, qwc_origin* o, char* err,
                    size_t err_sz) {
  config_t cfg;
  config_init(&cfg);
  int ok = config_read_string(&cfg, text) == CONFIG_TRUE;
  int rc = load(&cfg, ok, name, m, o, err, err_sz);
  config_destroy(&cfg);
  return rc;
}

int qwc_apply_set(const char* a, qw_model* m, qwc_origin* o, char* err, size_t err_sz) {
  char msg[384];
  if (strncmp(a, "aero.case=", 10) == 0) {
    if (qw_aero_set_case(&m->aero, a + 10)) {
      snprintf(err, err_sz, "--set %s: expected none, flapping, drag or both", a);
      return -1;
    }
    qwc_origin_note(o, "aero.flapping", 0);
    qwc_origin_note(o, "aero.drag", 0);
    return 0;
  }
  char key[96];
  const char* eq = strchr(a, '=');
  size_t kl = eq ? (size_t)(eq - a) : 0;
  if (kl >= sizeof key) kl = sizeof key - 1;
  memcpy(key, a, kl);
  key[kl] = '\0';
  if (qw_param_apply(m, a, msg, sizeof msg)) {
    snprintf(err, err_sz, "--set %s: %s", a, after_key(msg, key));
    return -1;
  }
  qwc_origin_note(o, key, 0);
  return 0;
}

int qwc_compile(qw_model* m, const qwc_origin* o, char* err, size_t err_sz) {
  char key[96], msg[384];
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  int line = origin_line(o, key);
  // messages from the library begin with the key; name it once
  const char* rest = after_key(msg, key);
  const char* sep = rest == msg ? "" : ": ";
  const char* k = rest == msg ? "" : key;
  if (line > 0)
    snprintf(err, err_sz, "%s:%d: %s%s%s", o->file, line, k, sep, rest);
  else if (line == 0)
    snprintf(err, err_sz, "--set %s%s%s", k[0] ? k : "", k[0] ? sep : "", rest);
  else
    snprintf(err, err_sz, "%s%s%s (from the built-in defaults)", k, sep, rest);
  return -1;
}

// ---------------------------------------------------------------- writing

static void write_value(FILE* f, const qw_model* m, const qw_param* p, int j) {
  double v = qw_param_get_number(m, p, j);
  if (p->type == QW_P_ENUM)
    fprintf(f, "\"%s\"", p->names[(int)v]);
  else if (p->type == QW_P_INT)
    fprintf(f, "%d", (int)v);
  else if (p->type == QW_P_BOOL)
    fprintf(f, "%s", v != 0.0 ? "true" : "false");
  else {
    // the shortest text that reads back to the same stored value
    char buf[64];
    qw_model probe = *m;
    const double* stored = (const double*)((const char*)m + p->offset) + j;
    for (int prec = 15; prec <= 17; prec++) {
      snprintf(buf, sizeof buf, "%.*g", prec, v);
      char e[64];
      if (qw_param_set_number(&probe, p, j, strtod(buf, NULL), e, sizeof e) == 0 &&
          ((const double*)((const char*)&probe + p->offset))[j] == *stored)
        break;
    }
    fprintf(f, "%s", buf);
    if (!strpbrk(buf, ".eEn")) fputs(".0", f);
  }
}

int qwc_write_scenario(FILE* f, const qw_model* m) {
  int n;
  const qw_param* tab = qw_params(&n);
  char open[8][48];
  int depth = 0;
  fprintf(f, "# quadwind %s: the full parameter set of this run\n", QW_VERSION_STRING);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &tab[i];
    char parts[8][48];
    int np = 0;
    const char* s = p->key;
    while (*s && np < 8) {
      const char* dot = strchr(s, '.');
      size_t l = dot ? (size_t)(dot - s) : strlen(s);
      if (l >= sizeof parts[0]) l = sizeof parts[0] - 1;
      memcpy(parts[np], s, l);
      parts[np][l] = '\0';
      np++;
      s = dot ? dot + 1 : s + l;
    }
    int common = 0;
    while (common < depth && common < np - 1 && strcmp(open[common], parts[common]) == 0) common++;
    while (depth > common) {
      depth--;
      fprintf(f, "%*s};\n", 2 * depth, "");
    }
    while (depth < np - 1) {
      fprintf(f, "%*s%s = {\n", 2 * depth, "", parts[depth]);
      snprintf(open[depth], sizeof open[depth], "%s", parts[depth]);
      depth++;
    }
    fprintf(f, "%*s%s = ", 2 * depth, "", parts[np - 1]);
    if (p->count > 1) {
      fputc('[', f);
      for (int j = 0; j < p->count; j++) {
        if (j) fputs(", ", f);
        write_value(f, m, p, j);
      }
      fputc(']', f);
    } else {
      write_value(f, m, p, 0);
    }
    fprintf(f, ";  # %s%s%s%s\n", p->help, p->unit[0] ? " (" : "", p->unit, p->unit[0] ? ")" : "");
  }
  while (depth > 0) {
    depth--;
    fprintf(f, "%*s};\n", 2 * depth, "");
  }
  return ferror(f) ? -1 : 0;
}
