// quadwind io: the NetCDF wind-field reader and the readers' dispatch (docs/wind-fields.md).
// A velocity variable per component (u, v, w) on its own grid; each of its dimensions a 1-D
// coordinate variable of the same name. Reading goes in two passes: first the plan of each
// component (its variable, its coordinates read and converted to m and s, made increasing
// with z up, its packing, units and no-data values), then its values frame by frame
// through read_frame, the one place that reads values. A field is read whole today; a
// reader of a window of frames would keep the plans and call read_frame for the window.
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <netcdf.h>
#include <netcdf_mem.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "field_internal.h"
#include "quadwind/field_io.h"
#include "qwio_util.h"

enum { RX, RY, RZ, RT, RNONE };  // what a dimension is
static const char* const k_role[5] = {"x", "y", "z", "time", "?"};
static const char* const k_comp[3] = {"u", "v", "w"};
// the standard names of each component, then its names
static const char* const k_std[3][2] = {
    {"eastward_wind", "x_wind"}, {"northward_wind", "y_wind"}, {"upward_air_velocity", NULL}};
static const char* const k_name[3][2] = {{"u", "U"}, {"v", "V"}, {"w", "W"}};

typedef struct nc_ctx {
  int ncid;
  const char* file;  // for messages
  char* err;
  size_t err_sz;
  size_t max_values;
} nc_ctx;

// one dimension of a velocity variable and its coordinate
typedef struct nc_coord {
  int dimid, varid;
  char name[NC_MAX_NAME + 1];
  size_t len;
  int role;     // RX .. RT
  int down;     // a z positive down: its coordinates are negated (and w)
  int reverse;  // decreasing once converted: reversed, and the values along it
  double* val;  // len values, m or s, increasing
} nc_coord;

// the plan of one component
typedef struct nc_comp {
  int varid;
  char name[NC_MAX_NAME + 1];
  int by_std;      // found by its standard_name
  int ndims;       // 4: (time, z, y, x); 3: (z, y, x), steady
  nc_coord d[4];   // as stored
  nc_coord* ax[3]; // the x, y and z among d
  nc_coord* t;     // the time among d, NULL if steady
  double scale, offset;  // unpacking: raw * scale + offset
  double factor;         // then * factor: m/s along the field's axis (the sign included)
  double bad[10];        // raw values that mean no data, and which attribute says so
  const char* bad_what[10];
  int n_bad;
} nc_comp;

static int fail(const nc_ctx* x, const char* fmt, ...) QWIO_PRINTF(2, 3);
static int fail(const nc_ctx* x, const char* fmt, ...) {
  char msg[900];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  qwio_set_err(x->err, x->err_sz, "%s: %s", x->file, msg);
  return -1;
}

// a library error while reading variable var
static int nc_fail(const nc_ctx* x, const char* var, int status) {
  return fail(x, "%s: cannot read: %s", var, nc_strerror(status));
}

// ---------------------------------------------------------------- attributes

// text s[0..n) without blanks or NULs around it into out (cut to sz)
static void copy_trim(const char* s, size_t n, char* out, size_t sz) {
  while (n && (*s == ' ' || *s == '\t' || *s == '\0')) s++, n--;
  size_t k = 0;
  while (k < n && s[k]) k++;  // up to a NUL inside
  while (k && (s[k - 1] == ' ' || s[k - 1] == '\t')) k--;
  if (k >= sz) k = sz - 1;
  memcpy(out, s, k);
  out[k] = '\0';
}

// the text attribute att of varid into out, trimmed; 1 if it is there as text, else 0
static int text_att(int ncid, int varid, const char* att, char* out, size_t sz) {
  nc_type t;
  size_t len;
  out[0] = '\0';
  if (nc_inq_att(ncid, varid, att, &t, &len) != NC_NOERR) return 0;
  if (t == NC_CHAR) {
    char* buf = malloc(len + 1);
    if (!buf) return 0;
    int ok = nc_get_att_text(ncid, varid, att, buf) == NC_NOERR;
    if (ok) copy_trim(buf, len, out, sz);
    free(buf);
    return ok;
  }
  if (t == NC_STRING && len >= 1) {
    char** s = calloc(len, sizeof *s);
    if (!s) return 0;
    int ok = nc_get_att_string(ncid, varid, att, s) == NC_NOERR;
    if (ok && s[0]) copy_trim(s[0], strlen(s[0]), out, sz);
    if (ok) nc_free_string(len, s);
    free(s);
    return ok;
  }
  return 0;
}

static int numeric(nc_type t) {
  return (t >= NC_BYTE && t <= NC_DOUBLE && t != NC_CHAR) || (t >= NC_UBYTE && t <= NC_UINT64);
}

// the numeric attribute att of varid: up to max values into v, their count in *n (0: absent);
// 0, or -1 with a message if it is there but not numbers
static int num_att(const nc_ctx* x, int varid, const char* var, const char* att, double* v,
                   int max, int* n) {
  nc_type t;
  size_t len;
  *n = 0;
  if (nc_inq_att(x->ncid, varid, att, &t, &len) != NC_NOERR) return 0;
  if (!numeric(t) || len == 0) return fail(x, "%s: its %s is not a number", var, att);
  double* buf = malloc(len * sizeof *buf);
  if (!buf) return fail(x, "%s: out of memory", var);
  int st = nc_get_att_double(x->ncid, varid, att, buf);
  if (st != NC_NOERR) {
    free(buf);
    return nc_fail(x, var, st);
  }
  *n = len < (size_t)max ? (int)len : max;
  memcpy(v, buf, (size_t)*n * sizeof *v);
  free(buf);
  return 0;
}

// ---------------------------------------------------------------- units

typedef struct unit_word {
  const char* w;
  double f;
} unit_word;

// the factor of the word s[0..n) in the table, 0 if it is not there
static double lookup(const unit_word* k, size_t nk, const char* s, size_t n) {
  for (size_t i = 0; i < nk; i++)
    if (strlen(k[i].w) == n && strncmp(s, k[i].w, n) == 0) return k[i].f;
  return 0.0;
}

static const unit_word k_length[] = {
    {"m", 1.0},          {"meter", 1.0},         {"meters", 1.0},       {"metre", 1.0},
    {"metres", 1.0},     {"km", 1000.0},         {"kilometer", 1000.0}, {"kilometers", 1000.0},
    {"kilometre", 1000.0}, {"kilometres", 1000.0}, {"cm", 0.01},        {"centimeter", 0.01},
    {"centimeters", 0.01}, {"centimetre", 0.01},  {"centimetres", 0.01}};
static const unit_word k_time[] = {
    {"s", 1.0},       {"sec", 1.0},       {"secs", 1.0},     {"second", 1.0},  {"seconds", 1.0},
    {"min", 60.0},    {"mins", 60.0},     {"minute", 60.0},  {"minutes", 60.0}, {"h", 3600.0},
    {"hr", 3600.0},   {"hrs", 3600.0},    {"hour", 3600.0},  {"hours", 3600.0}, {"d", 86400.0},
    {"day", 86400.0}, {"days", 86400.0}};
#define NWORDS(k) (sizeof k / sizeof k[0])

static size_t letters(const char* s) {
  size_t n = 0;
  while ((s[n] >= 'a' && s[n] <= 'z') || (s[n] >= 'A' && s[n] <= 'Z')) n++;
  return n;
}

static const char* blanks(const char* s) {
  while (*s == ' ' || *s == '\t') s++;
  return s;
}

// metres in one of the length unit u, 0 if it is not one
static double length_unit(const char* u) {
  size_t n = letters(u);
  return *blanks(u + n) ? 0.0 : lookup(k_length, NWORDS(k_length), u, n);
}

// seconds in one of the time unit u ("UNIT" or "UNIT since DATE", the date ignored), 0 if
// it is not one
static double time_unit(const char* u) {
  size_t n = letters(u);
  double f = lookup(k_time, NWORDS(k_time), u, n);
  const char* rest = blanks(u + n);
  if (!*rest) return f;
  return strncmp(rest, "since", 5) == 0 && (rest[5] == ' ' || rest[5] == '\0') ? f : 0.0;
}

// metres per second in one of the speed unit u: LENGTH/TIME, LENGTH TIME-1, LENGTH.TIME-1
// (the exponent also ^-1 or **-1), knots; 0 if it is not one
static double speed_unit(const char* u) {
  static const unit_word k_knots[] = {
      {"knot", 1852.0 / 3600.0}, {"knots", 1852.0 / 3600.0}, {"kt", 1852.0 / 3600.0},
      {"kts", 1852.0 / 3600.0}};
  size_t n = letters(u);
  if (!*blanks(u + n)) return lookup(k_knots, NWORDS(k_knots), u, n);
  double lf = lookup(k_length, NWORDS(k_length), u, n);
  const char* p = u + n;
  const char* q = blanks(p);
  int slash = *q == '/';
  if (slash) p = blanks(q + 1);
  else if (*p == '.') p++;
  else if (q != p) p = q;
  else return 0.0;  // "ms-1": no separator
  size_t m = letters(p);
  double tf = lookup(k_time, NWORDS(k_time), p, m);
  p += m;
  if (!slash) {
    if (strncmp(p, "-1", 2) == 0) p += 2;
    else if (strncmp(p, "^-1", 3) == 0) p += 3;
    else if (strncmp(p, "**-1", 4) == 0) p += 4;
    else return 0.0;
  }
  return lf > 0.0 && tf > 0.0 && !*blanks(p) ? lf / tf : 0.0;
}

// ---------------------------------------------------------------- no-data values

// the default fill value of type t (what the library writes where nothing was written);
// 0 for the types whose every value may be data
static int default_fill(nc_type t, double* v) {
  switch (t) {
    case NC_SHORT: *v = NC_FILL_SHORT; return 1;
    case NC_INT: *v = NC_FILL_INT; return 1;
    case NC_FLOAT: *v = NC_FILL_FLOAT; return 1;
    case NC_DOUBLE: *v = NC_FILL_DOUBLE; return 1;
    case NC_USHORT: *v = NC_FILL_USHORT; return 1;
    case NC_UINT: *v = NC_FILL_UINT; return 1;
    case NC_INT64: *v = (double)NC_FILL_INT64; return 1;
    case NC_UINT64: *v = (double)NC_FILL_UINT64; return 1;
    default: return 0;
  }
}

// the raw values of variable varid (type t) that mean no data: _FillValue (else the
// type's default fill) and missing_value's
static int bad_values(const nc_ctx* x, int varid, const char* var, nc_type t, double* bad,
                      const char** what, int* n_bad) {
  int n;
  *n_bad = 0;
  if (num_att(x, varid, var, "_FillValue", bad, 1, &n)) return -1;
  if (n) {
    what[0] = "_FillValue";
    *n_bad = 1;
  } else if (default_fill(t, bad)) {
    what[0] = "the default fill value";
    *n_bad = 1;
  }
  if (num_att(x, varid, var, "missing_value", bad + *n_bad, 8, &n)) return -1;
  for (int i = 0; i < n; i++) what[*n_bad + i] = "missing_value";
  *n_bad += n;
  return 0;
}

// unpacking: scale_factor and add_offset (1 and 0 when absent)
static int packing(const nc_ctx* x, int varid, const char* var, double* scale, double* offset) {
  int n;
  *scale = 1.0;
  *offset = 0.0;
  if (num_att(x, varid, var, "scale_factor", scale, 1, &n) ||
      num_att(x, varid, var, "add_offset", offset, 1, &n))
    return -1;
  if (!isfinite(*scale) || !isfinite(*offset))
    return fail(x, "%s: scale_factor %g and add_offset %g must be finite", var, *scale, *offset);
  return 0;
}

// ---------------------------------------------------------------- coordinates

// what a coordinate named name is by its name alone: time, WRF's names, else the first letter
static int name_role(const char* name) {
  static const struct {
    const char* name;
    int role;
  } k[] = {{"time", RT},        {"Time", RT},        {"t", RT},
           {"west_east", RX},   {"west_east_stag", RX}, {"south_north", RY},
           {"south_north_stag", RY}, {"bottom_top", RZ}, {"bottom_top_stag", RZ}};
  for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
    if (!strcmp(name, k[i].name)) return k[i].role;
  static const char letters_xyz[] = "xXyYzZ";
  const char* first = name[0] ? strchr(letters_xyz, name[0]) : NULL;
  return first ? (int)(first - letters_xyz) / 2 : RNONE;
}

// what the coordinate variable varid, named name, is: its axis attribute, else its
// standard_name, else units "UNIT since DATE" (time), else its name; *down for a z
// positive down
static int coord_role(int ncid, int varid, const char* name, int* down) {
  char a[64], sn[128], pos[64], units[128];
  int role = RNONE;
  int has_sn = text_att(ncid, varid, "standard_name", sn, sizeof sn);
  if (text_att(ncid, varid, "axis", a, sizeof a)) {
    if (!strcasecmp(a, "X")) role = RX;
    else if (!strcasecmp(a, "Y")) role = RY;
    else if (!strcasecmp(a, "Z")) role = RZ;
    else if (!strcasecmp(a, "T")) role = RT;
  }
  if (role == RNONE && has_sn) {
    if (!strcmp(sn, "projection_x_coordinate")) role = RX;
    else if (!strcmp(sn, "projection_y_coordinate")) role = RY;
    else if (!strcmp(sn, "height") || !strcmp(sn, "altitude") || !strcmp(sn, "depth")) role = RZ;
    else if (!strcmp(sn, "time")) role = RT;
  }
  if (role == RNONE && text_att(ncid, varid, "units", units, sizeof units) &&
      strstr(units, " since ") && time_unit(units) > 0.0)
    role = RT;  // CF's time coordinate: "UNIT since DATE"
  if (role == RNONE) role = name_role(name);
  *down = 0;
  if (role == RZ) {
    if (text_att(ncid, varid, "positive", pos, sizeof pos)) *down = !strcasecmp(pos, "down");
    else *down = has_sn && !strcmp(sn, "depth");
  }
  return role;
}

// dimension dimid of variable var: its length, its coordinate variable and what it is
static int coord_find(const nc_ctx* x, const char* var, int dimid, nc_coord* d) {
  int st = nc_inq_dim(x->ncid, dimid, d->name, &d->len);
  if (st != NC_NOERR) return nc_fail(x, var, st);
  d->dimid = dimid;
  if (d->len == 0) return fail(x, "%s: its dimension '%s' has length 0", var, d->name);
  if (d->len > (size_t)INT_MAX)
    return fail(x, "%s: its dimension '%s' is too long (%zu)", var, d->name, d->len);
  if (nc_inq_varid(x->ncid, d->name, &d->varid) != NC_NOERR)
    return fail(x, "%s: its dimension '%s' has no coordinate variable (a 1-D variable '%s' along it)",
                var, d->name, d->name);
  int nd, dim0;
  nc_type t;
  st = nc_inq_varndims(x->ncid, d->varid, &nd);
  if (st != NC_NOERR) return nc_fail(x, d->name, st);
  if (nd != 1) return fail(x, "%s: coordinate variable '%s' is not 1-D (%d dimensions)", var, d->name, nd);
  if ((st = nc_inq_vardimid(x->ncid, d->varid, &dim0)) != NC_NOERR ||
      (st = nc_inq_vartype(x->ncid, d->varid, &t)) != NC_NOERR)
    return nc_fail(x, d->name, st);
  if (dim0 != dimid)
    return fail(x, "%s: coordinate variable '%s' is not along its dimension '%s'", var, d->name, d->name);
  if (!numeric(t)) return fail(x, "%s: coordinate variable '%s' is not numeric", var, d->name);
  d->role = coord_role(x->ncid, d->varid, d->name, &d->down);
  return 0;
}

static void reverse(double* a, size_t n) {
  for (size_t i = 0, j = n - 1; i < j; i++, j--) {
    double s = a[i];
    a[i] = a[j];
    a[j] = s;
  }
}

// the values of coordinate d (of variable var) into d->val: unpacked, checked, in m or s,
// negated if positive down, made increasing
static int coord_read(const nc_ctx* x, const char* var, nc_coord* d) {
  char units[128];
  double factor = 1.0;
  if (text_att(x->ncid, d->varid, "units", units, sizeof units)) {
    factor = d->role == RT ? time_unit(units) : length_unit(units);
    if (factor == 0.0)
      return fail(x, "%s: units '%s' cannot be converted to %s (the %s coordinate of %s)", d->name,
                  units, d->role == RT ? "s" : "m", k_role[d->role], var);
  }
  double scale, offset, bad[10];
  const char* what[10];
  int n_bad;
  nc_type t;
  int st = nc_inq_vartype(x->ncid, d->varid, &t);
  if (st != NC_NOERR) return nc_fail(x, d->name, st);
  if (packing(x, d->varid, d->name, &scale, &offset) ||
      bad_values(x, d->varid, d->name, t, bad, what, &n_bad))
    return -1;
  d->val = malloc(d->len * sizeof *d->val);
  if (!d->val) return fail(x, "%s: out of memory", d->name);
  if ((st = nc_get_var_double(x->ncid, d->varid, d->val)) != NC_NOERR) return nc_fail(x, d->name, st);
  double* v = d->val;
  for (size_t i = 0; i < d->len; i++) {
    for (int b = 0; b < n_bad; b++)
      if (v[i] == bad[b]) return fail(x, "%s: %s (%g) at index %zu", d->name, what[b], bad[b], i);
    if (!isfinite(v[i])) return fail(x, "%s: not finite (%g) at index %zu", d->name, v[i], i);
    if (scale != 1.0 || offset != 0.0) v[i] = v[i] * scale + offset;
  }
  if (d->len > 1) {
    const double dir = v[1] > v[0] ? 1.0 : -1.0;
    for (size_t i = 1; i < d->len; i++)
      if (!((v[i] - v[i - 1]) * dir > 0.0))
        return fail(x, "%s: not strictly monotonic at index %zu (%g after %g)", d->name, i, v[i],
                    v[i - 1]);
  }
  for (size_t i = 0; i < d->len; i++) {
    v[i] *= d->down ? -factor : factor;
    if (v[i] == 0.0) v[i] = 0.0;  // no -0
  }
  d->reverse = d->len > 1 && v[1] < v[0];
  if (d->reverse) reverse(v, d->len);
  return 0;
}

// ---------------------------------------------------------------- components

// the variable of component c: by standard_name (one with 3 or 4 dimensions), else by name
static int find_var(const nc_ctx* x, int c, nc_comp* k) {
  int nvars, st = nc_inq_nvars(x->ncid, &nvars);
  if (st != NC_NOERR) return nc_fail(x, k_comp[c], st);
  int good = -1, any = -1;
  for (int v = 0; v < nvars; v++) {
    char sn[128];
    if (!text_att(x->ncid, v, "standard_name", sn, sizeof sn)) continue;
    if (strcmp(sn, k_std[c][0]) != 0 && !(k_std[c][1] && strcmp(sn, k_std[c][1]) == 0)) continue;
    int nd = 0;
    nc_inq_varndims(x->ncid, v, &nd);
    if (any < 0) any = v;
    if (nd != 3 && nd != 4) continue;
    if (good >= 0) {
      char a[NC_MAX_NAME + 1], b[NC_MAX_NAME + 1];
      nc_inq_varname(x->ncid, good, a);
      nc_inq_varname(x->ncid, v, b);
      return fail(x, "%s: both '%s' and '%s' have the standard_name of %s; keep one", k_comp[c], a,
                  b, k_comp[c]);
    }
    good = v;
  }
  k->by_std = 1;
  if (good >= 0) {
    k->varid = good;
  } else if (nc_inq_varid(x->ncid, k_name[c][0], &k->varid) == NC_NOERR ||
             nc_inq_varid(x->ncid, k_name[c][1], &k->varid) == NC_NOERR) {
    k->by_std = 0;
  } else if (any >= 0) {
    k->varid = any;  // its dimensions are wrong: the message says so
  } else {
    return fail(x, "no %s variable (looked for the standard_name %s%s%s, then the names %s and %s)",
                k_comp[c], k_std[c][0], k_std[c][1] ? " or " : "", k_std[c][1] ? k_std[c][1] : "",
                k_name[c][0], k_name[c][1]);
  }
  st = nc_inq_varname(x->ncid, k->varid, k->name);
  return st == NC_NOERR ? 0 : nc_fail(x, k_comp[c], st);
}

// "(a, b, c)" of the n names into out
static void list(char* out, size_t sz, const char* const* names, int n) {
  size_t at = 0;
  out[0] = '\0';
  for (int i = 0; i < n && at + 1 < sz; i++) {
    int w = snprintf(out + at, sz - at, "%s%s%s", i ? ", " : "(", names[i], i == n - 1 ? ")" : "");
    if (w < 0) break;
    at += (size_t)w;
  }
}

// the plan of component c: its variable, dimensions, coordinates, packing, units, no-data values
static int comp_plan(const nc_ctx* x, int c, nc_comp* k) {
  if (find_var(x, c, k)) return -1;
  nc_type t;
  int dimids[NC_MAX_VAR_DIMS];
  int st = nc_inq_varndims(x->ncid, k->varid, &k->ndims);
  if (st == NC_NOERR && k->ndims > NC_MAX_VAR_DIMS) st = NC_EMAXDIMS;
  if (st != NC_NOERR || (st = nc_inq_var(x->ncid, k->varid, NULL, &t, &k->ndims, dimids, NULL)) != NC_NOERR)
    return nc_fail(x, k->name, st);
  if (!numeric(t)) return fail(x, "%s: not numeric", k->name);
  if (k->ndims != 3 && k->ndims != 4) {
    const char* names[8];
    char dn[8][NC_MAX_NAME + 1], dims[512];
    int n = k->ndims < 8 ? k->ndims : 8;
    for (int i = 0; i < n; i++) {
      if (nc_inq_dimname(x->ncid, dimids[i], dn[i]) != NC_NOERR) strcpy(dn[i], "?");
      names[i] = dn[i];
    }
    list(dims, sizeof dims, names, n);
    return fail(x, "%s: %d dimensions %s; a velocity has (time, z, y, x) or (z, y, x)", k->name,
                k->ndims, n ? dims : "()");
  }
  for (int i = 0; i < k->ndims; i++)
    if (coord_find(x, k->name, dimids[i], &k->d[i])) return -1;
  static const int want4[4] = {RT, RZ, RY, RX}, want3[3] = {RZ, RY, RX};
  const int* want = k->ndims == 4 ? want4 : want3;
  for (int i = 0; i < k->ndims; i++)
    if (k->d[i].role != want[i]) {
      const char *names[4], *roles[4];
      char dims[4 * (NC_MAX_NAME + 2) + 4], seen[64];
      for (int j = 0; j < k->ndims; j++) {
        names[j] = k->d[j].name;
        roles[j] = k_role[k->d[j].role];
      }
      list(dims, sizeof dims, names, k->ndims);
      list(seen, sizeof seen, roles, k->ndims);
      return fail(x, "%s%s: dimensions read as %s, not (time, z, y, x) or (z, y, x)%s", k->name, dims,
                  seen, k->d[i].role == RNONE ? " (an axis attribute X, Y, Z or T on a coordinate "
                                                "variable says which it is)" : "");
    }
  size_t values = 1;  // counted before any coordinate is read: a count too large allocates nothing
  for (int i = 0; i < k->ndims; i++) {
    if (values > x->max_values / k->d[i].len)
      return fail(x, "%s: too large: more than %zu values", k->name, x->max_values);
    values *= k->d[i].len;
  }
  const int o = k->ndims - 3;
  k->t = o ? &k->d[0] : NULL;
  for (int a = 0; a < 3; a++) k->ax[a] = &k->d[o + 2 - a];
  for (int i = 0; i < k->ndims; i++)
    if (coord_read(x, k->name, &k->d[i])) return -1;
  char units[128];
  k->factor = 1.0;
  if (text_att(x->ncid, k->varid, "units", units, sizeof units) &&
      (k->factor = speed_unit(units)) == 0.0)
    return fail(x, "%s: units '%s' cannot be converted to m/s", k->name, units);
  // a w along a z positive down points down: negated (a w by standard_name points up)
  if (c == 2 && k->ax[2]->down && !k->by_std) k->factor = -k->factor;
  if (packing(x, k->varid, k->name, &k->scale, &k->offset) ||
      bad_values(x, k->varid, k->name, t, k->bad, k->bad_what, &k->n_bad))
    return -1;
  return 0;
}

static void comp_free(nc_comp* k) {
  for (int i = 0; i < 4; i++) free(k->d[i].val);
}

// the times of component k (steady: one at 0), their count
static const double* comp_times(const nc_comp* k, size_t* n) {
  static const double zero = 0.0;
  *n = k->t ? k->t->len : 1;
  return k->t ? k->t->val : &zero;
}

// the n values of a swapped with those of b
static void swap_blocks(double* a, double* b, size_t n) {
  for (size_t i = 0; i < n; i++) {
    double s = a[i];
    a[i] = b[i];
    b[i] = s;
  }
}

// frame f of component k (the field's frame: times increasing) into out: its
// n[0] * n[1] * n[2] values in the field's order (x fastest, every axis increasing), in
// m/s. The one reader of values: one nc_get_vara_double per frame.
static int read_frame(const nc_ctx* x, const nc_comp* k, size_t f, double* out) {
  const size_t nx = k->ax[0]->len, ny = k->ax[1]->len, nz = k->ax[2]->len, n = nx * ny * nz;
  const size_t ff = k->t && k->t->reverse ? k->t->len - 1 - f : f;  // the file's frame
  size_t start[4] = {0, 0, 0, 0}, count[4];
  int o = 0;
  if (k->t) {
    start[0] = ff;
    count[0] = 1;
    o = 1;
  }
  count[o] = nz;
  count[o + 1] = ny;
  count[o + 2] = nx;
  int st = nc_get_vara_double(x->ncid, k->varid, start, count, out);
  if (st != NC_NOERR) return nc_fail(x, k->name, st);
  const int unpack = k->scale != 1.0 || k->offset != 0.0;
  for (size_t i = 0; i < n; i++) {
    const double r = out[i];
    int b = 0;
    while (b < k->n_bad && r != k->bad[b]) b++;
    if (b < k->n_bad || !isfinite(r)) {
      char v[64];
      if (b < k->n_bad) snprintf(v, sizeof v, "%s (%g)", k->bad_what[b], r);
      else snprintf(v, sizeof v, "not finite (%g)", r);
      return fail(x, "%s: %s at frame %zu, point (i, j, k) = (%zu, %zu, %zu) (along %s, %s, %s as stored)",
                  k->name, v, ff, i % nx, i / nx % ny, i / (nx * ny), k->ax[0]->name,
                  k->ax[1]->name, k->ax[2]->name);
    }
    out[i] = (unpack ? r * k->scale + k->offset : r) * k->factor;
  }
  if (k->ax[0]->reverse)
    for (size_t row = 0; row < ny * nz; row++) reverse(out + row * nx, nx);
  if (k->ax[1]->reverse)
    for (size_t z = 0; z < nz; z++)
      for (size_t j = 0; j < ny / 2; j++)
        swap_blocks(out + (z * ny + j) * nx, out + (z * ny + ny - 1 - j) * nx, nx);
  if (k->ax[2]->reverse)
    for (size_t z = 0; z < nz / 2; z++) swap_blocks(out + z * nx * ny, out + (nz - 1 - z) * nx * ny, nx * ny);
  return 0;
}

// the field of the open file x->ncid
static qw_field* read_field(const nc_ctx* x) {
  nc_comp k[3];
  memset(k, 0, sizeof k);
  qw_field* f = NULL;
  for (int c = 0; c < 3; c++)
    if (comp_plan(x, c, &k[c])) goto done;
  size_t nt0, nt;
  const double* t0 = comp_times(&k[0], &nt0);
  for (int c = 1; c < 3; c++) {
    const double* t = comp_times(&k[c], &nt);
    if (nt != nt0) {
      fail(x, "%s: %zu frame%s, %s has %zu: all components must have the same times", k[c].name, nt,
           nt == 1 ? "" : "s", k[0].name, nt0);
      goto done;
    }
    for (size_t i = 0; i < nt; i++)
      if (t[i] != t0[i]) {
        fail(x, "%s: frame %zu is at %g s, %s's at %g s: all components must have the same times",
             k[c].name, i, t[i], k[0].name, t0[i]);
        goto done;
      }
  }
  int n[3][3];
  for (int c = 0; c < 3; c++)
    for (int a = 0; a < 3; a++) n[c][a] = (int)k[c].ax[a]->len;
  qwio_field_parts p;
  int too_big;
  f = qwio_field_alloc(n, (int)nt0, x->max_values, &p, &too_big);
  if (!f) {
    if (too_big) fail(x, "too large: more than %zu values", x->max_values);
    else fail(x, "out of memory");
    goto done;
  }
  memcpy(p.time, t0, nt0 * sizeof *t0);
  for (int c = 0; c < 3; c++) {
    for (int a = 0; a < 3; a++) memcpy(p.axis[c][a], k[c].ax[a]->val, (size_t)n[c][a] * sizeof(double));
    const size_t per = (size_t)n[c][0] * (size_t)n[c][1] * (size_t)n[c][2];
    for (size_t fr = 0; fr < nt0; fr++)
      if (read_frame(x, &k[c], fr, p.value[c] + fr * per)) {
        qwio_field_free(f);
        f = NULL;
        goto done;
      }
  }
  char msg[512];
  if (qw_field_check(f, msg, sizeof msg)) {
    fail(x, "%s", msg);
    qwio_field_free(f);
    f = NULL;
  }
done:
  for (int c = 0; c < 3; c++) comp_free(&k[c]);
  return f;
}

// ---------------------------------------------------------------- truncated classic files

// The library reads a classic file (CDF-1, CDF-2, CDF-5) cut short as if the missing bytes
// were zeros, and allocates what a damaged header's counts ask. The header says where each
// variable begins and how large it is: a file shorter than its last variable's end is
// truncated; a header whose counts go beyond its bytes is damaged. The header, as the format's
// specification lays it out: magic, numrecs, the dimensions, the global attributes, the
// variables (name, dimension ids, attributes, type, vsize, begin); counts, ids and lengths
// of 4 bytes (8 in CDF-5), begin of 4 bytes in CDF-1 (else 8), all big-endian.

typedef struct hdr {
  const unsigned char* p;
  size_t n, at;
  int big;  // 8-byte counts (CDF-5)
} hdr;

// the next k bytes as a big-endian number; 0, or 1 if the header ends first
static int hdr_uint(hdr* h, size_t k, uint64_t* v) {
  if (h->n - h->at < k) return 1;
  *v = 0;
  for (size_t i = 0; i < k; i++) *v = *v << 8 | h->p[h->at + i];
  h->at += k;
  return 0;
}

static int hdr_count(hdr* h, uint64_t* v) { return hdr_uint(h, h->big ? 8 : 4, v); }

// skip k bytes rounded up to 4; 0, or 1 if the header ends first
static int hdr_skip(hdr* h, uint64_t k) {
  uint64_t padded = k + (4 - k % 4) % 4;
  if (k > UINT64_MAX - 4 || h->n - h->at < padded) return 1;
  h->at += (size_t)padded;
  return 0;
}

static int hdr_name(hdr* h) {
  uint64_t len;
  return hdr_count(h, &len) || hdr_skip(h, len);
}

// the bytes of one value of external type t, 0 if t is not a classic type
static uint64_t type_size(uint64_t t) {
  static const uint64_t sz[12] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
  return t < 12 ? sz[t] : 0;
}

// an attribute list; 0, 1 if the header ends first, -1 if it is not one
static int hdr_atts(hdr* h) {
  uint64_t tag, n, t, len;
  if (hdr_uint(h, 4, &tag) || hdr_count(h, &n)) return 1;
  if (tag == 0) return n == 0 ? 0 : -1;
  if (tag != 0x0C) return -1;
  for (uint64_t i = 0; i < n; i++) {
    if (hdr_name(h) || hdr_uint(h, 4, &t) || hdr_count(h, &len)) return 1;
    const uint64_t ts = type_size(t);
    if (!ts || len > (h->n - h->at) / ts) return ts ? 1 : -1;
    if (hdr_skip(h, len * ts)) return 1;
  }
  return 0;
}

// a * b + c into *out; 0, or -1 on overflow
static int mul_add(uint64_t a, uint64_t b, uint64_t c, uint64_t* out) {
  if (b && a > (UINT64_MAX - c) / b) return -1;
  *out = a * b + c;
  return 0;
}

// the least size of the classic file whose first n bytes are p: 0 and *need (0: not
// known), 1 if the header goes on beyond n bytes, -1 if it is not a header (a count, an id
// or a type out of place), 2 if p is not a classic file. A header read here has every
// count within its bytes: the library, reading it next, allocates no more than the file's
// size says.
static int classic_need(const unsigned char* p, size_t n, uint64_t* need) {
  if (n < 4 || p[0] != 'C' || p[1] != 'D' || p[2] != 'F') return 2;
  if (p[3] != 1 && p[3] != 2 && p[3] != 5) return 2;
  hdr h = {p, n, 4, p[3] == 5};
  const size_t off = p[3] == 1 ? 4 : 8;
  uint64_t numrecs, tag, ndims, nvars;
  if (hdr_count(&h, &numrecs)) return 1;
  if (numrecs == (h.big ? UINT64_MAX : 0xFFFFFFFFu)) numrecs = 0;  // streaming: no count
  if (hdr_uint(&h, 4, &tag) || hdr_count(&h, &ndims)) return 1;
  if ((tag == 0 && ndims) || (tag != 0 && tag != 0x0A) || ndims > (n - h.at) / 8) return tag ? 1 : -1;
  uint64_t* len = malloc((size_t)(ndims ? ndims : 1) * sizeof *len);
  uint64_t* var = NULL;  // per variable: record or not, per-record (or whole) bytes, begin
  int rc = 1;
  if (!len) return 2;  // out of memory: the library judges the file alone
  for (uint64_t i = 0; i < ndims; i++)
    if (hdr_name(&h) || hdr_count(&h, &len[i])) goto done;
  if ((rc = hdr_atts(&h)) != 0) goto done;
  rc = 1;
  if (hdr_uint(&h, 4, &tag) || hdr_count(&h, &nvars)) goto done;
  rc = -1;
  if ((tag == 0 && nvars) || (tag != 0 && tag != 0x0B)) goto done;
  rc = 1;
  if (nvars > (n - h.at) / 16) goto done;
  var = malloc((size_t)(nvars ? nvars : 1) * 3 * sizeof *var);
  rc = 2;
  if (!var) goto done;
  uint64_t recsize = 0, nrec = 0;
  for (uint64_t v = 0; v < nvars; v++) {
    uint64_t nd, id, t, vsize, begin, bytes = 1;
    int record = 0;
    rc = 1;
    if (hdr_name(&h) || hdr_count(&h, &nd) || nd > (h.n - h.at) / 4) goto done;
    for (uint64_t d = 0; d < nd; d++) {
      if (hdr_count(&h, &id)) goto done;
      rc = -1;
      if (id >= ndims) goto done;
      if (d == 0 && len[id] == 0) record = 1;
      else if (mul_add(bytes, len[id], 0, &bytes)) goto done;
      rc = 1;
    }
    if ((rc = hdr_atts(&h)) != 0) goto done;
    rc = 1;
    if (hdr_uint(&h, 4, &t) || hdr_count(&h, &vsize) || hdr_uint(&h, off, &begin)) goto done;
    rc = -1;
    if (!type_size(t) || mul_add(bytes, type_size(t), 0, &bytes)) goto done;
    var[3 * v] = (uint64_t)record;
    var[3 * v + 1] = bytes;
    var[3 * v + 2] = begin;
    if (record) {
      nrec++;
      if (mul_add(1, bytes, (4 - bytes % 4) % 4, &bytes) || bytes > UINT64_MAX - recsize) goto done;
      recsize += bytes;
    }
  }
  if (nrec == 1)  // one record variable: its records are not padded
    for (uint64_t v = 0; v < nvars; v++)
      if (var[3 * v]) recsize = var[3 * v + 1];
  *need = 0;
  rc = -1;
  for (uint64_t v = 0; v < nvars; v++) {
    uint64_t end = var[3 * v + 2];
    if (var[3 * v]) {
      if (numrecs == 0) continue;
      if (mul_add(numrecs - 1, recsize, end, &end)) goto done;
    }
    if (var[3 * v + 1] > UINT64_MAX - end) goto done;
    end += var[3 * v + 1];
    if (end > *need) *need = end;
  }
  rc = 0;
done:
  free(len);
  free(var);
  return rc;
}

// 0 if the file of size bytes whose first n bytes are p is a whole classic file (or not a
// classic file: the library judges it), else -1 with "NAME: not a NetCDF file (...)";
// 1 if the header goes on beyond n bytes
static int check_whole(const char* name, const unsigned char* p, size_t n, uint64_t size,
                       char* err, size_t err_sz) {
  uint64_t need = 0;
  int rc = classic_need(p, n, &need);
  if (rc == 1 && n < size) return 1;
  if (rc == 1)
    qwio_set_err(err, err_sz, "%s: not a NetCDF file (truncated or damaged: its header goes on "
                 "beyond its %" PRIu64 " bytes)", name, size);
  else if (rc == -1)
    qwio_set_err(err, err_sz, "%s: not a NetCDF file (a damaged header)", name);
  else if (rc == 0 && size < need)
    qwio_set_err(err, err_sz, "%s: not a NetCDF file (truncated: %" PRIu64 " bytes where its header "
                 "says %" PRIu64 ")", name, size, need);
  else
    return 0;
  return -1;
}

// check_whole on the file at path, reading as much of its header as it takes
static int file_whole(const char* path, char* err, size_t err_sz) {
  FILE* fp = fopen(path, "rb");
  if (!fp) return 0;  // nc_open says why
  int rc = 0;
  if (fseeko(fp, 0, SEEK_END) == 0) {
    const off_t end = ftello(fp);
    rewind(fp);
    unsigned char* buf = NULL;
    size_t have = 0;
    for (size_t want = 4096; end > 0; want *= 2) {
      if (want > (size_t)end) want = (size_t)end;
      unsigned char* b = realloc(buf, want);
      if (!b) break;
      buf = b;
      have += fread(buf + have, 1, want - have, fp);
      if (have < want) break;  // a read error: nc_open says why
      rc = check_whole(path, buf, have, (uint64_t)end, err, err_sz);
      if (rc != 1 || want == (size_t)end) break;
    }
    if (rc == 1) rc = 0;
    free(buf);
  }
  fclose(fp);
  return rc;
}

// ---------------------------------------------------------------- opening

// the message of a failed open: the file is not one the library reads, or the system said no
static void open_failed(const char* name, int st, char* err, size_t err_sz) {
  if (st > 0) qwio_set_err(err, err_sz, "%s: cannot open: %s", name, strerror(st));
  else qwio_set_err(err, err_sz, "%s: not a NetCDF file (%s)", name, nc_strerror(st));
}

static qw_field* read_and_close(nc_ctx* x) {
  qw_field* f = read_field(x);
  int st = nc_close(x->ncid);
  if (f && st != NC_NOERR) {
    qwio_set_err(x->err, x->err_sz, "%s: cannot close: %s", x->file, nc_strerror(st));
    qwio_field_free(f);
    f = NULL;
  }
  return f;
}

qw_field* qwio_field_read_netcdf(const char* path, char* err, size_t err_sz) {
  if (qwio_field_openable(path, err, err_sz)) return NULL;
  if (file_whole(path, err, err_sz)) return NULL;
  nc_ctx x = {0, path, err, err_sz, QWIO_FIELD_MAX_VALUES};
  int st = nc_open(path, NC_NOWRITE, &x.ncid);
  if (st != NC_NOERR) {
    open_failed(path, st, err, err_sz);
    return NULL;
  }
  return read_and_close(&x);
}

qw_field* qwio_field_read_netcdf_mem(const char* name, const void* data, size_t size,
                                     size_t max_values, char* err, size_t err_sz) {
  if (size < 4) {
    qwio_set_err(err, err_sz, "%s: not a NetCDF file (%zu bytes)", name, size);
    return NULL;
  }
  if (check_whole(name, data, size, size, err, err_sz) < 0) return NULL;
  void* copy = malloc(size);  // the library's own; freed after nc_close
  if (!copy) {
    qwio_set_err(err, err_sz, "%s: out of memory", name);
    return NULL;
  }
  memcpy(copy, data, size);
  nc_ctx x = {0, name, err, err_sz, max_values};
  int st = nc_open_mem(name, NC_NOWRITE, size, copy, &x.ncid);
  qw_field* f = NULL;
  if (st != NC_NOERR) open_failed(name, st, err, err_sz);
  else f = read_and_close(&x);
  free(copy);
  return f;
}

// ---------------------------------------------------------------- dispatch

// 1 if the 4 bytes m start a NetCDF classic, 64-bit offset, CDF-5 or HDF5 (netCDF-4) file
static int netcdf_magic(const unsigned char* m) {
  if (m[0] == 'C' && m[1] == 'D' && m[2] == 'F') return m[3] == 1 || m[3] == 2 || m[3] == 5;
  return m[0] == 0x89 && m[1] == 'H' && m[2] == 'D' && m[3] == 'F';
}

// 1 if the file name of path ends in ext (any case)
static int ends_in(const char* path, const char* ext) {
  size_t n = strlen(path), e = strlen(ext);
  return n > e && strcasecmp(path + n - e, ext) == 0 && path[n - e - 1] != '/';
}

qw_field* qwio_field_read(const char* path, char* err, size_t err_sz) {
  if (qwio_field_openable(path, err, err_sz)) return NULL;
  FILE* fp = fopen(path, "rb");
  if (!fp) {
    qwio_set_err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  unsigned char m[4];
  size_t got = fread(m, 1, sizeof m, fp);
  fclose(fp);
  if ((got == sizeof m && netcdf_magic(m)) || ends_in(path, ".nc") || ends_in(path, ".nc4") ||
      ends_in(path, ".cdf"))
    return qwio_field_read_netcdf(path, err, err_sz);
  if (ends_in(path, ".csv")) return qwio_field_read_series(path, err, err_sz);
  qwio_set_err(err, err_sz, "%s: neither a NetCDF file nor a CSV series (t,u,v,w)", path);
  return NULL;
}
