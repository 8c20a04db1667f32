// quadwind io: scenario files via libconfig. Every leaf setting's dotted path
// must be a key of the library's parameter table (qw_param_find) or one of the
// command line's aliases (qwio_alias_find: aero.case).
#include <ctype.h>
#include <errno.h>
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

// ---------------------------------------------------------------- integer literals
// libconfig 1.5 wraps an integer without the L suffix to 32 bits (4294967298
// reads as 2) and saturates one beyond 64 bits: refuse both before it reads.

static int name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '*' || c == '.';
}

// digits d (n of them, leading zeros allowed) above the decimal limit lim
static int above(const char* d, size_t n, const char* lim) {
  while (n > 1 && *d == '0') d++, n--;
  size_t ln = strlen(lim);
  return n != ln ? n > ln : strncmp(d, lim, n) > 0;
}

static int scan_file(const char* path, const char* name, const char* inc_dir, int depth, char* err,
                     size_t err_sz);

// one integer token at p (a digit); its end, or NULL with a message
static const char* scan_number(const char* p, const char* name, int line, int neg, char* err,
                               size_t err_sz) {
  const char* q = p;
  int hex = q[0] == '0' && (q[1] == 'x' || q[1] == 'X');
  if (hex) q += 2;
  while (hex ? isxdigit((unsigned char)*q) : isdigit((unsigned char)*q)) q++;
  if (!hex && (*q == '.' || *q == 'e' || *q == 'E')) {  // a real number
    while (isalnum((unsigned char)*q) || *q == '.' || *q == '+' || *q == '-') q++;
    return q;
  }
  int l64 = *q == 'L';
  size_t n = (size_t)(q - p);
  int bad;
  if (hex)
    bad = n - 2 > (l64 ? 16u : 8u) || (!l64 && n - 2 == 8 && p[2] > '7');
  else
    bad = above(p, n, l64 ? (neg ? "9223372036854775808" : "9223372036854775807")
                          : (neg ? "2147483648" : "2147483647"));
  if (!bad) return q + l64;
  if (l64)
    qwio_set_err(err, err_sz, "%s:%d: the integer %s%.*sL is beyond 64 bits", name, line,
                 neg ? "-" : "", (int)n, p);
  else
    qwio_set_err(err, err_sz,
                 "%s:%d: the integer %s%.*s is beyond 32 bits and would not be read as written: "
                 "write %s%.*sL to mean it (or %s%.*s.0 for a real number)",
                 name, line, neg ? "-" : "", (int)n, p, neg ? "-" : "", (int)n, p, neg ? "-" : "",
                 (int)n, p);
  return NULL;
}

// 1 with "NAME:LINE: @include "FILE": why" if the included file path cannot be read
// (libconfig says only "cannot open include file")
static int unreadable(const char* path, const char* name, int line, int n, const char* as,
                      char* err, size_t err_sz) {
  FILE* f = qwio_is_dir(path) ? NULL : fopen(path, "r");
  if (f) {
    fclose(f);
    return 0;
  }
  int dir = qwio_is_dir(path);
  const char* why = dir ? "is a directory, not a file" : strerror(errno);
  const char* f0 = dir ? "" : "cannot open the file: ";
  if (strncmp(path, as, (size_t)n) == 0 && path[n] == '\0')
    qwio_set_err(err, err_sz, "%s:%d: @include \"%.*s\": %s%s", name, line, n, as, f0, why);
  else
    qwio_set_err(err, err_sz, "%s:%d: @include \"%.*s\" (%s): %s%s", name, line, n, as, path, f0,
                 why);
  return 1;
}

// scan a libconfig text for integers libconfig would not read as written, and
// the @include'd files likewise; 0, or -1 with "NAME:LINE: ..."
static int scan_text(const char* t, const char* name, const char* inc_dir, int depth, char* err,
                     size_t err_sz) {
  int line = 1;
  for (const char* p = t; *p;) {
    if (*p == '\n') {
      line++, p++;
    } else if (*p == '#' || (p[0] == '/' && p[1] == '/')) {
      while (*p && *p != '\n') p++;
    } else if (p[0] == '/' && p[1] == '*') {
      for (p += 2; *p && !(p[0] == '*' && p[1] == '/'); p++) line += *p == '\n';
      if (*p) p += 2;
    } else if (*p == '"') {
      for (p++; *p && *p != '"'; p++) {
        if (*p == '\\' && p[1]) p++;
        line += *p == '\n';
      }
      if (*p) p++;
    } else if (strncmp(p, "@include", 8) == 0) {
      const char* a = strchr(p, '"');
      const char* b = a ? strchr(a + 1, '"') : NULL;
      const char* nl = strchr(p, '\n');
      if (!b || (nl && a > nl)) return 0;  // libconfig says what is wrong
      char inc[1024];
      int rel = inc_dir && a[1] != '/';  // libconfig 1.5: relative to the include folder
      snprintf(inc, sizeof inc, "%s%s%.*s", rel ? inc_dir : "", rel ? "/" : "", (int)(b - a - 1),
               a + 1);
      if (unreadable(inc, name, line, (int)(b - a - 1), a + 1, err, err_sz)) return -1;
      if (depth < 10 && scan_file(inc, inc, inc_dir, depth + 1, err, err_sz)) return -1;
      p = b + 1;
    } else if (isdigit((unsigned char)*p) && (p == t || !name_char(p[-1]))) {
      int neg = p > t && p[-1] == '-' && (p - 1 == t || !name_char(p[-2]));
      p = scan_number(p, name, line, neg, err, err_sz);
      if (!p) return -1;
    } else if (name_char(*p)) {
      while (name_char(*p) || *p == '-') p++;  // a name, digits and all
    } else {
      p++;
    }
  }
  return 0;
}

static int scan_file(const char* path, const char* name, const char* inc_dir, int depth, char* err,
                     size_t err_sz) {
  char* text = NULL;
  size_t len = 0;
  if (qwio_read_text(path, &text, &len, NULL, 0)) return 0;  // libconfig says why
  int rc = scan_text(text, name, inc_dir, depth, err, err_sz);
  free(text);
  return rc;
}

int qwio_config_read(config_t* cfg, const char* path, const char* text, const char* name,
                     char* err, size_t err_sz) {
  const char* inc_dir = config_get_include_dir(cfg);
  if (path && qwio_is_dir(path)) {
    qwio_set_err(err, err_sz, "%s: is a directory, not a file", name);
    return -1;
  }
  if (path ? scan_file(path, name, inc_dir, 0, err, err_sz)
           : scan_text(text, name, inc_dir, 0, err, err_sz))
    return -1;
  int ok = (path ? config_read_file(cfg, path) : config_read_string(cfg, text)) == CONFIG_TRUE;
  if (ok) return 0;
  // an error inside an @include'd file is that file's, at its line
  const char* ef = config_error_file(cfg);
  const char* where = ef && (!path || strcmp(ef, path) != 0) ? ef : name;
  const char* et = config_error_text(cfg);
  if (config_error_type(cfg) == CONFIG_ERR_FILE_IO) {
    FILE* f = fopen(ef ? ef : (path ? path : name), "r");
    const char* why = f ? "unreadable" : strerror(errno);
    if (f) fclose(f);
    qwio_set_err(err, err_sz, "%s: cannot read the file: %s", ef ? ef : name, why);
  } else if (!et || strcmp(et, "syntax error") == 0)
    qwio_set_err(err, err_sz, "%s:%d: syntax error", where, config_error_line(cfg));
  else
    qwio_set_err(err, err_sz, "%s:%d: syntax error: %s", where, config_error_line(cfg), et);
  return -1;
}

// the file a setting was read from: an @include'd file's name, else file
static const char* file_of(const config_setting_t* s, const char* file) {
  const char* sf = config_setting_source_file(s);
  return sf && strcmp(sf, file) != 0 ? sf : file;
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

// the setting s of p on the built-in defaults must compile; else "file:line: LABELkey: ..."
static int check_alone(const qw_param* p, const config_setting_t* s, const char* key,
                       const char* file, int line, const char* label, char* err, size_t err_sz) {
  qw_model d = qw_model_default();
  char k2[96], msg[384], km[512];
  if (set_param(&d, p, s, key, file, line, label, err, err_sz)) return -1;
  if (qw_model_compile(&d, k2, sizeof k2, msg, sizeof msg) == 0 || strcmp(k2, key) != 0) return 0;
  qwio_key_msg(km, sizeof km, key, msg);
  return qwio_fail_at(err, err_sz, file, line, "%s%s", label, km);
}

static int walk(const config_setting_t* g, const char* prefix, const char* file, const char* label,
                qw_model* m, qwio_origin* o, char* err, size_t err_sz) {
  int n = config_setting_length(g);
  for (int i = 0; i < n; i++) {
    const config_setting_t* s = config_setting_get_elem(g, (unsigned)i);
    const char* name = config_setting_name(s);
    const char* sfile = file_of(s, file);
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
      char why[1024];
      if (t != CONFIG_TYPE_STRING)
        return qwio_fail_at(err, err_sz, sfile, line, "%s%s: expected %s", label, key, al->expect_q);
      if (qwio_alias_apply(al, m, config_setting_get_string(s), sfile, why, sizeof why))
        return qwio_fail_at(err, err_sz, sfile, line, "%s%s", label, why);
      qwio_alias_note(al, o, line);
      continue;
    }
    const qw_param* p = qw_param_find(key);
    if (!p) {
      char dym[160];
      return qwio_fail_at(err, err_sz, sfile, line,
                          "%s%s: unknown key%s (quadwind params lists them all)", label, key,
                          qwio_did_you_mean(dym, sizeof dym, qwio_suggest_key(key)));
    }
    if (set_param(m, p, s, key, sfile, line, label, err, err_sz)) return -1;
    // an @include'd file's line is not kept for the compile: check it alone now
    if (sfile != file && check_alone(p, s, key, sfile, line, label, err, err_sz)) return -1;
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
    char why[1024];
    if (qwio_alias_apply(al, m, eq + 1, NULL, why, sizeof why)) {
      qwio_set_err(err, err_sz, "--set %s: %s", a, qwio_after_key(why, key));
      return -1;
    }
    qwio_alias_note(al, o, 0);
    return 0;
  }
  char msg[384];
  if (qw_param_apply(m, a, msg, sizeof msg)) {
    char dym[200] = "";
    if (strncmp(msg, "unknown key '", 13) == 0) {
      // the key as the library read it (trimmed), and its likely spelling
      char k2[96];
      snprintf(k2, sizeof k2, "%s", msg + 13);
      char* q = strrchr(k2, '\'');
      if (q) *q = '\0';
      qwio_did_you_mean(dym, sizeof dym, qwio_suggest_key(k2));
      // as for a key in a file
      snprintf(dym + strlen(dym), sizeof dym - strlen(dym), " (quadwind params lists them all)");
    }
    qwio_set_err(err, err_sz, "--set %s: %s%s", a, qwio_after_key(msg, key), dym);
    return -1;
  }
  qwio_origin_note(o, key, 0);
  return 0;
}

int qwio_param_revert(qw_model* m, const char* key) {
  const qw_param* p = qw_param_find(key);
  if (!p) return -1;
  qw_model d = qw_model_default();
  char msg[256];
  for (int j = 0; j < p->count; j++)
    if (qw_param_set_number(m, p, j, qw_param_get_number(&d, p, j), msg, sizeof msg)) return -1;
  return 0;
}

int qwio_blames(const qw_model* alt, const char* key, const char* msg) {
  qw_model c = *alt;
  char k2[96], m2[384];
  if (qw_model_compile(&c, k2, sizeof k2, m2, sizeof m2) == 0) return 1;
  return strcmp(k2, key) != 0 || strcmp(m2, msg) != 0;
}

// the last key of o whose built-in default would lift the failure (key, msg) of m; -1 if none
static int blame(const qw_model* m, const qwio_origin* o, const char* key, const char* msg) {
  for (int i = o ? o->n - 1 : -1; i >= 0; i--) {
    qw_model alt = *m;
    if (qwio_param_revert(&alt, o->at[i].key) == 0 && qwio_blames(&alt, key, msg)) return i;
  }
  return -1;
}

int qwio_compile(qw_model* m, const qwio_origin* o, char* err, size_t err_sz) {
  char key[96], msg[384];
  qw_model keep = *m;
  if (qw_model_compile(m, key, sizeof key, msg, sizeof msg) == 0) return 0;
  int line = origin_line(o, key);
  // messages from the library begin with the key; name it once
  const char* rest = qwio_after_key(msg, key);
  const char* sep = rest == msg ? "" : ": ";
  const char* k = rest == msg ? "" : key;
  int b = line < 0 ? blame(&keep, o, key, msg) : -1;
  char km[512];
  qwio_key_msg(km, sizeof km, key, msg);
  if (b >= 0 && o->at[b].line > 0)
    qwio_set_err(err, err_sz, "%s:%d: %s: %s (%s is the built-in default)", o->file,
                 o->at[b].line, o->at[b].key, km, key);
  else if (b >= 0)
    qwio_set_err(err, err_sz, "--set %s: %s (%s is the built-in default)", o->at[b].key, km, key);
  else if (line > 0)
    qwio_set_err(err, err_sz, "%s:%d: %s%s%s", o->file, line, k, sep, rest);
  else if (line == 0)
    qwio_set_err(err, err_sz, "--set %s%s%s", k[0] ? k : "", k[0] ? sep : "", rest);
  else
    qwio_set_err(err, err_sz, "%s%s%s (from the built-in defaults)", k, sep, rest);
  return -1;
}
