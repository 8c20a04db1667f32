// quadwind sitl: the keys sitl.* (docs/sitl.md, "Keys"): defaults, the group sitl = { ... }
// of a scenario file, --set sitl.KEY=VALUE, and the checks against the model. Messages as
// io's: "file:line: key: message", "--set ASSIGNMENT: key: message".
#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "qwio_util.h"
#include "quadwind/sitl.h"
#include "sitl_internal.h"

#define DEG (3.14159265358979323846 / 180.0)

static const char* const k_frames[] = {
#define QWS_FRAME_NAME_(e, name) name,
    QWS_FRAME_LIST(QWS_FRAME_NAME_)
#undef QWS_FRAME_NAME_
    NULL};
static const char* const k_curves[] = {"speed", "thrust", NULL};
static const char* const k_bool[] = {"false", "true", NULL};
static const char* const k_boots[] = {"realtime", "lockstep", NULL};

#define OFF(f) offsetof(qws_config, f)
static const qws_key k_keys[] = {
    {"sitl.home", QWS_K_DOUBLE, OFF(home), 3, NULL, "deg, deg, m", -1e4, 1e5, 0,
     "latitude, longitude (WGS-84) and altitude above mean sea level of the origin"},
    {"sitl.rate", QWS_K_DOUBLE, OFF(rate), 1, NULL, "Hz", 0, 1e4, 1,
     "PX4: sensor frames (HIL_SENSOR) per second"},
    {"sitl.boot", QWS_K_ENUM, OFF(boot), 1, k_boots, "", 0, 1, 0,
     "PX4: realtime (until the first answer, real time without waiting) or lockstep"},
    {"sitl.timeout", QWS_K_DOUBLE, OFF(timeout), 1, NULL, "s", 0, 3600, 1,
     "wall time without a word from the peer before the run ends"},
    {"sitl.wait", QWS_K_DOUBLE, OFF(wait), 1, NULL, "s", 0, 1e6, 0,
     "wall time to wait for the first peer (0: for ever)"},
    {"sitl.stand", QWS_K_BOOL, OFF(stand), 1, k_bool, "", 0, 1, 0,
     "the vehicle rests at its start until its rotors lift it"},
    {"sitl.frame", QWS_K_ENUM, OFF(frame), 1, k_frames, "", 0, QWS_FRAMES - 1, 0,
     "the firmware's motor table (auto: the one the vehicle matches)"},
    {"sitl.motor_order", QWS_K_ORDER, OFF(motor_order), QWS_OUT_MAX, NULL, "", 1, QW_ROTOR_MAX,
     0, "rotor driven by firmware output 1, 2, ... (overrides sitl.frame)"},
    {"sitl.motor_curve", QWS_K_ENUM, OFF(curve), 1, k_curves, "", 0, 1, 0,
     "speed: omega linear in the command; thrust: omega^2 linear"},
    {"sitl.pwm", QWS_K_DOUBLE, OFF(pwm), 2, NULL, "us", 0, 3000, 0,
     "ArduPilot: the PWM of a stopped and of a full rotor"},
    {"sitl.baro_rate", QWS_K_DOUBLE, OFF(baro_rate), 1, NULL, "Hz", 0, 1000, 1, "barometer rate"},
    {"sitl.baro_noise", QWS_K_DOUBLE, OFF(baro_noise), 1, NULL, "Pa", 0, 1000, 0,
     "pressure noise, standard deviation per sample"},
    {"sitl.baro_drift", QWS_K_DOUBLE, OFF(baro_drift), 1, NULL, "Pa/sqrt(s)", 0, 100, 0,
     "random walk of the pressure's offset"},
    {"sitl.mag_rate", QWS_K_DOUBLE, OFF(mag_rate), 1, NULL, "Hz", 0, 1000, 1,
     "magnetometer rate"},
    {"sitl.mag_noise", QWS_K_DOUBLE, OFF(mag_noise), 1, NULL, "gauss", 0, 1, 0,
     "field noise, standard deviation per sample and axis"},
    {"sitl.mag_declination", QWS_K_ANGLE, OFF(mag_declination), 1, NULL, "deg", -180, 180, 0,
     "the field's declination, east of true north"},
    {"sitl.mag_inclination", QWS_K_ANGLE, OFF(mag_inclination), 1, NULL, "deg", -90, 90, 0,
     "the field's inclination, below the horizon"},
    {"sitl.mag_strength", QWS_K_DOUBLE, OFF(mag_strength), 1, NULL, "gauss", 0, 2, 1,
     "the field's magnitude"},
    {"sitl.gps_rate", QWS_K_DOUBLE, OFF(gps_rate), 1, NULL, "Hz", 0, 100, 1, "GPS fixes per second"},
    {"sitl.gps_latency", QWS_K_DOUBLE, OFF(gps_latency), 1, NULL, "s", 0, 1, 0,
     "age of the state a fix reports"},
    {"sitl.gps_noise_h", QWS_K_DOUBLE, OFF(gps_noise_h), 1, NULL, "m", 0, 100, 0,
     "horizontal position noise per axis"},
    {"sitl.gps_noise_v", QWS_K_DOUBLE, OFF(gps_noise_v), 1, NULL, "m", 0, 100, 0,
     "vertical position noise"},
    {"sitl.gps_vel_noise", QWS_K_DOUBLE, OFF(gps_vel_noise), 1, NULL, "m/s", 0, 10, 0,
     "velocity noise per axis"},
    {"sitl.gps_sats", QWS_K_INT, OFF(gps_sats), 1, NULL, "", 0, 64, 0, "satellites reported"},
};
#define N_KEYS ((int)(sizeof k_keys / sizeof k_keys[0]))
_Static_assert(N_KEYS <= 32, "qws_config.at_line holds 32 keys");

const qws_key* qws_keys(int* n) {
  *n = N_KEYS;
  return k_keys;
}

const qws_key* qws_key_find(const char* key) {
  for (int i = 0; i < N_KEYS; i++)
    if (!strcmp(k_keys[i].key, key)) return &k_keys[i];
  return NULL;
}

qws_config qws_config_default(void) {
  qws_config c;
  memset(&c, 0, sizeof c);
  // PX4's default home (Zurich) as its simulators use it
  c.home[0] = 47.397742;
  c.home[1] = 8.545594;
  c.home[2] = 488.0;
  c.rate = 250.0;
  c.timeout = 10.0;
  c.wait = 0.0;
  c.stand = 1;
  c.frame = QWS_FRAME_AUTO;
  c.curve = QWS_CURVE_SPEED;
  c.pwm[0] = 1000.0;
  c.pwm[1] = 2000.0;
  c.baro_rate = 50.0;
  c.baro_noise = 1.0;
  c.baro_drift = 0.0;
  c.mag_rate = 100.0;
  c.mag_noise = 0.002;
  c.mag_declination = 3.0 * DEG;
  c.mag_inclination = 63.5 * DEG;
  c.mag_strength = 0.48;
  c.gps_rate = 10.0;
  c.gps_latency = 0.01;  // EKF2_GPS_DELAY as PX4 sets it for its simulators
  c.gps_noise_h = 0.3;
  c.gps_noise_v = 0.5;
  c.gps_vel_noise = 0.05;
  c.gps_sats = 10;
  for (int i = 0; i < 32; i++) c.at_line[i] = -1;
  return c;
}

// ---------------------------------------------------------------- one value

// the key's field in c, by its offset
static double* dval(qws_config* c, const qws_key* k, int i) {
  void* p = (char*)c + k->offset;
  return (double*)p + i;
}
static int* ival(qws_config* c, const qws_key* k, int i) {
  void* p = (char*)c + k->offset;
  return (int*)p + i;
}

// value v (in the key's unit) as element i of k; 0, or -1 with "key ..." in msg
static int set_number(qws_config* c, const qws_key* k, int i, double v, char* msg, size_t sz) {
  if (!isfinite(v)) return snprintf(msg, sz, "%s must be a finite number", k->key), -1;
  if (k->type == QWS_K_ENUM || k->type == QWS_K_BOOL) {
    *ival(c, k, i) = (int)v;
    return 0;
  }
  if (k->type == QWS_K_INT || k->type == QWS_K_ORDER) {
    if (v != floor(v)) return snprintf(msg, sz, "%s = %g must be a whole number", k->key, v), -1;
  }
  if (k->lo_open ? !(v > k->lo) : !(v >= k->lo))
    return snprintf(msg, sz, "%s = %g must be %s %g%s%s", k->key, v, k->lo_open ? ">" : ">=",
                    k->lo, k->unit[0] ? " " : "", k->unit), -1;
  if (!(v <= k->hi))
    return snprintf(msg, sz, "%s = %g must be <= %g%s%s", k->key, v, k->hi,
                    k->unit[0] ? " " : "", k->unit), -1;
  if (k->type == QWS_K_INT || k->type == QWS_K_ORDER)
    *ival(c, k, i) = (int)v;
  else
    *dval(c, k, i) = k->type == QWS_K_ANGLE ? v * DEG : v;
  return 0;
}

static int name_index(const char* const* names, const char* s) {
  for (int j = 0; names[j]; j++)
    if (!strcasecmp(names[j], s)) return j;
  return -1;
}

// a choice's names as "a, b or c"
static void name_list(const char* const* names, char* out, size_t sz) {
  size_t n = 0;
  out[0] = '\0';
  for (int j = 0; names[j] && n < sz; j++)
    n += (size_t)snprintf(out + n, sz - n, "%s%s", j == 0 ? "" : names[j + 1] ? ", " : " or ",
                          names[j]);
}

// element i of k from text
static int set_text(qws_config* c, const qws_key* k, int i, const char* s, char* msg,
                    size_t sz) {
  while (*s == ' ') s++;
  if (k->type == QWS_K_ENUM || k->type == QWS_K_BOOL) {
    char t[64];
    snprintf(t, sizeof t, "%s", s);
    for (char* e = t + strlen(t); e > t && e[-1] == ' '; e--) e[-1] = '\0';
    int j = name_index(k->names, t);
    if (j < 0 && k->type == QWS_K_BOOL && (!strcmp(t, "0") || !strcmp(t, "1"))) j = t[0] - '0';
    if (j >= 0) return set_number(c, k, i, j, msg, sz);
    char list[512];
    name_list(k->names, list, sizeof list);
    return snprintf(msg, sz, "%s: '%s' is not one of %s", k->key, t, list), -1;
  }
  char* end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  while (end && *end == ' ') end++;
  if (end == s || *end || errno) return snprintf(msg, sz, "%s: '%s' is not a number", k->key, s), -1;
  return set_number(c, k, i, v, msg, sz);
}

// the count of values k takes from a list of n, or -1 (with msg)
static int check_count(const qws_key* k, int n, char* msg, size_t sz) {
  if (k->type == QWS_K_ORDER) {
    if (n >= 1 && n <= k->count) return n;
    return snprintf(msg, sz, "%s: expected 1 to %d rotor numbers, got %d", k->key, k->count, n), -1;
  }
  if (n == k->count) return n;
  return snprintf(msg, sz, "%s: expected %d value%s, got %d", k->key, k->count,
                  k->count > 1 ? "s" : "", n), -1;
}

static void note(qws_config* c, const qws_key* k, int line) {
  c->at_line[k - k_keys] = line;
}

static void set_count(qws_config* c, const qws_key* k, int n) {
  if (k->type == QWS_K_ORDER) c->n_order = n;
}

// ---------------------------------------------------------------- --set

int qws_apply_set(const char* a, qws_config* c, char* err, size_t err_sz) {
  const char* eq = strchr(a, '=');
  if (strncmp(a, "sitl.", 5) != 0) return 1;
  char key[64], msg[512];
  size_t kl = eq ? (size_t)(eq - a) : strlen(a);
  snprintf(key, sizeof key, "%.*s", (int)(kl < sizeof key ? kl : sizeof key - 1), a);
  const qws_key* k = qws_key_find(key);
  if (!k) {
    char dym[160];
    qwio_set_err(err, err_sz, "--set %s: unknown key '%s'%s (docs/sitl.md lists the sitl keys)", a,
                 key, qwio_did_you_mean(dym, sizeof dym, qws_suggest(key)));
    return -1;
  }
  if (!eq) {
    qwio_set_err(err, err_sz, "--set %s: expected %s=VALUE", a, key);
    return -1;
  }
  char val[512];
  snprintf(val, sizeof val, "%s", eq + 1);
  char* s = val;
  if (*s == '[') {
    char* e = strrchr(s, ']');
    if (!e) return qwio_set_err(err, err_sz, "--set %s: %s: missing ']'", a, key), -1;
    *e = '\0';
    s++;
  }
  qws_config tmp = *c;
  int n = 0;
  char* save = NULL;
  for (char* tok = strtok_r(s, ",", &save); tok; tok = strtok_r(NULL, ",", &save), n++)
    if (n >= k->count || set_text(&tmp, k, n, tok, msg, sizeof msg)) {
      if (n >= k->count) check_count(k, n + 1, msg, sizeof msg);
      qwio_set_err(err, err_sz, "--set %s: %s", a, msg);
      return -1;
    }
  if (check_count(k, n, msg, sizeof msg) < 0) {
    qwio_set_err(err, err_sz, "--set %s: %s", a, msg);
    return -1;
  }
  set_count(&tmp, k, n);
  note(&tmp, k, 0);
  *c = tmp;
  return 0;
}

// ---------------------------------------------------------------- the file's group

// one element from a libconfig setting
static int set_setting(qws_config* c, const qws_key* k, int i, const config_setting_t* s,
                       char* msg, size_t sz) {
  int t = config_setting_type(s);
  if (k->type == QWS_K_ENUM) {
    if (t != CONFIG_TYPE_STRING)
      return snprintf(msg, sz, "%s: expected a name in quotes", k->key), -1;
    return set_text(c, k, i, config_setting_get_string(s), msg, sz);
  }
  if (k->type == QWS_K_BOOL) {
    if (t != CONFIG_TYPE_BOOL) return snprintf(msg, sz, "%s: expected true or false", k->key), -1;
    return set_number(c, k, i, config_setting_get_bool(s) ? 1 : 0, msg, sz);
  }
  if (t == CONFIG_TYPE_FLOAT) return set_number(c, k, i, config_setting_get_float(s), msg, sz);
  if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
    return set_number(c, k, i, (double)config_setting_get_int64(s), msg, sz);
  return snprintf(msg, sz, "%s: expected a number%s", k->key,
                  k->count > 1 ? " or a list of numbers" : ""), -1;
}

static int load_key(qws_config* c, const config_setting_t* s, const char* file, char* err,
                    size_t err_sz) {
  char key[96], msg[512], dym[160];
  snprintf(key, sizeof key, "sitl.%s", config_setting_name(s) ? config_setting_name(s) : "?");
  int line = (int)config_setting_source_line(s);
  const char* sf = config_setting_source_file(s);
  if (sf) file = sf;  // an @include'd file's own name
  const qws_key* k = qws_key_find(key);
  if (!k || config_setting_type(s) == CONFIG_TYPE_GROUP)
    return qwio_fail_at(err, err_sz, file, line, "%s: unknown key%s (docs/sitl.md lists the sitl "
                        "keys)", key, qwio_did_you_mean(dym, sizeof dym, qws_suggest(key)));
  int t = config_setting_type(s);
  int list = t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST;
  int n = list ? config_setting_length(s) : 1;
  if (!list && k->count > 1 && k->type != QWS_K_ORDER)
    return qwio_fail_at(err, err_sz, file, line, "%s: expected a list of %d numbers", key,
                        k->count);
  if (check_count(k, n, msg, sizeof msg) < 0) return qwio_fail_at(err, err_sz, file, line, "%s", msg);
  for (int j = 0; j < n; j++)
    if (set_setting(c, k, j, list ? config_setting_get_elem(s, (unsigned)j) : s, msg, sizeof msg))
      return qwio_fail_at(err, err_sz, file, line, "%s", msg);
  set_count(c, k, n);
  note(c, k, line);
  return 0;
}

int qws_load_file(const char* path, qw_model* m, qwio_origin* o, qws_config* c, char* err,
                  size_t err_sz) {
  config_t cfg;
  config_init(&cfg);
  int rc = qwio_config_read(&cfg, path, NULL, path, err, err_sz);
  config_setting_t* root = config_root_setting(&cfg);
  if (rc == 0 && config_setting_length(root) == 0) {
    qwio_set_err(err, err_sz, "%s:1: the file holds no settings (an empty scenario)", path);
    rc = -1;
  }
  config_setting_t* g = rc == 0 ? config_setting_get_member(root, "sitl") : NULL;
  qws_config tc = *c;
  snprintf(tc.at_file, sizeof tc.at_file, "%s", path);
  if (g && config_setting_type(g) != CONFIG_TYPE_GROUP) {
    rc = qwio_fail_at(err, err_sz, path, (int)config_setting_source_line(g),
                      "sitl: expected a group, sitl = { ... }");
  } else if (g) {
    for (int i = 0; rc == 0 && i < config_setting_length(g); i++)
      rc = load_key(&tc, config_setting_get_elem(g, (unsigned)i), path, err, err_sz);
    if (rc == 0) config_setting_remove(root, "sitl");
  }
  if (rc == 0) {
    qw_model tm = *m;
    if (o) snprintf(o->file, sizeof o->file, "%s", path);
    rc = qwio_load_group(root, path, "", &tm, o, err, err_sz);
    if (rc == 0) *m = tm;
  }
  if (rc == 0) *c = tc;
  config_destroy(&cfg);
  return rc;
}

// ---------------------------------------------------------------- against the model

int qws_blame(const qws_config* c, const char* key, char* err, size_t err_sz, const char* fmt,
              ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  const qws_key* k = qws_key_find(key);
  int line = k ? c->at_line[k - k_keys] : -1;
  if (line > 0)
    qwio_set_err(err, err_sz, "%s:%d: %s: %s", c->at_file, line, key, msg);
  else if (line == 0)
    qwio_set_err(err, err_sz, "--set %s: %s", key, msg);
  else
    qwio_set_err(err, err_sz, "%s: %s (the built-in default)", key, msg);
  return -1;
}

const char* qws_suggest(const char* key) {
  const char* cands[N_KEYS];
  for (int i = 0; i < N_KEYS; i++) cands[i] = k_keys[i].key;
  return qwio_suggest(key, cands, N_KEYS);
}

int qws_config_check(const qws_config* c, const qw_model* m, char* err, size_t err_sz) {
  if (fabs(c->home[0]) > 90.0)
    return qws_blame(c, "sitl.home", err, err_sz, "latitude %g deg is outside [-90, 90]", c->home[0]);
  if (fabs(c->home[1]) > 180.0)
    return qws_blame(c, "sitl.home", err, err_sz, "longitude %g deg is outside [-180, 180]",
                     c->home[1]);
  if (c->home[2] < -500.0 || c->home[2] > 11000.0)
    return qws_blame(c, "sitl.home", err, err_sz, "altitude %g m is outside the barometer's "
                     "troposphere, [-500, 11000] m", c->home[2]);
  if (!(c->pwm[1] > c->pwm[0]))
    return qws_blame(c, "sitl.pwm", err, err_sz, "the full rotor's PWM (%g us) must be above the "
                     "stopped one's (%g us)", c->pwm[1], c->pwm[0]);
  double dt = m->scenario.dt, steps = 1.0 / (c->rate * dt);
  if (fabs(steps - nearbyint(steps)) > 1e-6 * steps || steps < 0.5)
    return qws_blame(c, "sitl.rate", err, err_sz, "%g Hz is not a whole division of the step "
                     "rate (scenario.dt = %g s: 1/dt = %g Hz)", c->rate, dt, 1.0 / dt);
  static const char* const rk[] = {"sitl.baro_rate", "sitl.mag_rate", "sitl.gps_rate"};
  const double rv[] = {c->baro_rate, c->mag_rate, c->gps_rate};
  for (int i = 0; i < 3; i++)
    if (rv[i] > c->rate)
      return qws_blame(c, rk[i], err, err_sz, "%g Hz is above sitl.rate (%g Hz)", rv[i], c->rate);
  if (c->gps_latency * c->rate >= QWS_HIST - 1)
    return qws_blame(c, "sitl.gps_latency", err, err_sz, "%g s is more than %d frames at "
                     "sitl.rate", c->gps_latency, QWS_HIST - 2);
  if (m->scenario.kind == QW_SCN_OPEN_LOOP)
    return qwio_set_err(err, err_sz, "scenario.kind = open-loop: in a bridge the autopilot flies "
                        "the vehicle (hover or track)"), -1;
  qws_motors mm;
  return qws_motors_build(m, c, &mm, err, err_sz);
}
