// quadwind io: scenario files in and out, and a flight's output folder.
//
// The library quadwind_io (libconfig) on top of the core. For a program that
// embeds quadwind and wants the scenario files of the command-line tool:
//
//   qw_model m = qw_model_default();
//   char err[1024];
//   if (qwio_load_file("my.cfg", &m, NULL, err, sizeof err) ||
//       qwio_compile(&m, NULL, err, sizeof err)) { puts(err); ... }
//
// Errors go into the caller's buffer as "file:line: key: message" (the shape of
// MuJoCo's mj_loadXML(file, vfs, error, error_sz)); every function returns 0 on
// success and -1 on failure. Link: -lquadwind_io -lquadwind -lconfig -ljansson -lnetcdf -lpthread -lm.
// File formats: docs/output.md (run folders), the README (scenario files).
#ifndef QUADWIND_IO_H
#define QUADWIND_IO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "quadwind/quadwind.h"

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------- scenario files

#define QWIO_MAX_KEYS 256

// where each key was set: for messages that name file and line. Optional
// everywhere (NULL): the messages then name no line.
typedef struct qwio_origin {
  char file[256];
  int n;
  struct {
    char key[96];
    int line;  // 0: from --set
  } at[QWIO_MAX_KEYS];
} qwio_origin;

// record that key was set at line (0: from --set)
void qwio_origin_note(qwio_origin* o, const char* key, int line);

// load the scenario file path into m (which holds the defaults to start from,
// e.g. qw_model_default()); every leaf setting's dotted path must be a
// parameter key (quadwind params). m is unchanged on failure.
int qwio_load_file(const char* path, qw_model* m, qwio_origin* o, char* err, size_t err_sz);

// the same from text; name stands for the file in messages
int qwio_load_string(const char* text, const char* name, qw_model* m, qwio_origin* o, char* err,
                     size_t err_sz);

// apply a libconfig group of scenario keys (as in a scenario file) to m; label
// is put before the keys in messages (e.g. "base." for a campaign's base)
struct config_setting_t;
int qwio_load_group(const struct config_setting_t* g, const char* file, const char* label,
                    qw_model* m, qwio_origin* o, char* err, size_t err_sz);

// apply one "key=value" override (the tool's --set); message "--set A: ..."
int qwio_apply_set(const char* assignment, qw_model* m, qwio_origin* o, char* err, size_t err_sz);

// qw_model_compile; on failure name the file and line where the offending key was set
int qwio_compile(qw_model* m, const qwio_origin* o, char* err, size_t err_sz);

// write every parameter of m as a scenario file (libconfig syntax) that loads back
// to the same values
int qwio_write_scenario(FILE* f, const qw_model* m);

// ---------------------------------------------------------------- one flight and its folder

typedef struct qwio_result {
  qw_stats stats;
  int diverged;        // QW_OK or a QW_DIV_* code
  double t_end;        // s
  uint64_t steps;
  double wall_s;
  char state[256];     // the state at divergence, for the message
  uint64_t commands_clamped;  // command values clamped to the vehicle's limits (qw_data.n_clamped)
} qwio_result;

// fly m (compiled) from seed; out_dir NULL: statistics only, nothing written.
// Else out_dir (made with its parents) gets scenario.cfg, model.json, timeseries.csv (at
// scenario.log_rate; none if 0) and summary.json (docs/output.md). A divergence
// is a result (r->diverged), not an error.
int qwio_run(const qw_model* m, uint64_t seed, const char* out_dir, qwio_result* r, char* err,
             size_t err_sz);

// every parameter of m (qw_params) as a JSON object, {"vehicle.mass": {"value":
// 1.2, "unit": "kg"}, ...}: values in the table's unit, arrays as lists, choices
// by name, booleans as true/false (model.json, docs/output.md); 0 or -1
int qwio_write_model_json(FILE* f, const qw_model* m);

// timeseries.csv's columns (docs/output.md), the one list: all but the rotor speeds, in
// the file's order, as COL(id, name). The rotor speeds, QWIO_SERIES_ROTOR_FMT with 1 .. N
// (omega1_radps ..), come before QWIO_COL_X_CMD.
#define QWIO_SERIES_LIST(COL)                                                                 \
  COL(T, "t_s") COL(X, "x_m") COL(Y, "y_m") COL(Z, "z_m") COL(H, "h_m")                       \
  COL(VX, "vx_mps") COL(VY, "vy_mps") COL(VZ, "vz_mps")                                       \
  COL(ROLL, "roll_deg") COL(PITCH, "pitch_deg") COL(YAW, "yaw_deg")                           \
  COL(P, "p_dps") COL(Q, "q_dps") COL(R, "r_dps")                                             \
  COL(X_CMD, "x_cmd_m") COL(Y_CMD, "y_cmd_m") COL(Z_CMD, "z_cmd_m")                           \
  COL(ROLL_CMD, "roll_cmd_deg") COL(PITCH_CMD, "pitch_cmd_deg") COL(YAW_CMD, "yaw_cmd_deg")   \
  COL(THRUST_CMD, "thrust_cmd_N")                                                             \
  COL(SHEAR_X, "shear_x_mps") COL(SHEAR_Y, "shear_y_mps") COL(SHEAR_Z, "shear_z_mps")         \
  COL(GUST_X, "gust_x_mps") COL(GUST_Y, "gust_y_mps") COL(GUST_Z, "gust_z_mps")               \
  COL(TURB_X, "turb_x_mps") COL(TURB_Y, "turb_y_mps") COL(TURB_Z, "turb_z_mps")               \
  COL(WIND_X, "wind_x_mps") COL(WIND_Y, "wind_y_mps") COL(WIND_Z, "wind_z_mps")               \
  COL(AIRSPEED_X, "airspeed_x_mps") COL(AIRSPEED_Y, "airspeed_y_mps")                         \
  COL(AIRSPEED_Z, "airspeed_z_mps")                                                           \
  COL(FLAP_FX, "flap_fx_N") COL(FLAP_FY, "flap_fy_N") COL(FLAP_FZ, "flap_fz_N")               \
  COL(FLAP_MX, "flap_mx_Nm") COL(FLAP_MY, "flap_my_Nm") COL(FLAP_MZ, "flap_mz_Nm")            \
  COL(DRAG_FX, "drag_fx_N") COL(DRAG_FY, "drag_fy_N") COL(DRAG_FZ, "drag_fz_N")               \
  COL(DRAG_MX, "drag_mx_Nm") COL(DRAG_MY, "drag_my_Nm") COL(DRAG_MZ, "drag_mz_Nm")

// each column's id, QWIO_COL_T .. QWIO_COL_DRAG_MZ; QWIO_SERIES_FIXED of them
#define QWIO_SERIES_ENUM_(id, name) QWIO_COL_##id,
enum { QWIO_SERIES_LIST(QWIO_SERIES_ENUM_) QWIO_SERIES_FIXED };
#undef QWIO_SERIES_ENUM_

// the name of rotor speed i (1-based): printf format, and its sscanf reading
#define QWIO_SERIES_ROTOR_FMT "omega%d_radps"
// with wind.field on, three more columns at the end: the gridded field's wind, earth NED
#define QWIO_SERIES_FIELD_NAMES {"field_x_mps", "field_y_mps", "field_z_mps"}
// the most columns a model's series has
#define QWIO_SERIES_MAX (QWIO_SERIES_FIXED + QW_ROTOR_MAX + 3)

// the name of column id (QWIO_COL_*), or NULL
const char* qwio_series_col_name(int id);
// the position of column id in m's timeseries.csv (0-based), or -1
int qwio_series_index(const qw_model* m, int id);

// timeseries.csv's columns for m: their count, the name of column i (into buf; NULL if
// i is out of range), and one row at d's state, unrounded, into v (qwio_series_cols(m)
// values)
int qwio_series_cols(const qw_model* m);
const char* qwio_series_name(const qw_model* m, int i, char* buf, size_t sz);
void qwio_series_row(const qw_model* m, const qw_data* d, double* v);
// timeseries.csv's header line, and the line of d's row at scenario.log_digits, into f
void qwio_series_write_header(FILE* f, const qw_model* m);
void qwio_series_write_row(FILE* f, const qw_model* m, const qw_data* d);

// ---------------------------------------------------------------- the wind alone (io/wind_series.c)
// what `quadwind wind` writes (docs/wind.md): QWIO_WIND_COLS columns, named by qwio_wind_name

#define QWIO_WIND_COLS 31
const char* qwio_wind_name(int i);  // NULL if i is out of range

// n rows of time (s), position (earth NED, m) and velocity (earth NED, m/s)
typedef struct qwio_wind_path {
  int n;
  const double* t;
  const double (*p)[3];
  const double (*v)[3];
} qwio_wind_path;

// position and velocity at t along p: linear between rows, held beyond the ends (hint: a
// row index kept between calls, 0 at first)
void qwio_wind_path_at(const qwio_wind_path* p, double t, int* hint, double pos[3], double vel[3]);

// one row of d's wind sample at pos, unrounded
void qwio_wind_row(const qw_data* d, const double pos[3], double* v);

// step the wind of m from seed (starting at scenario.init_pos and init_vel) along p (NULL or
// empty: at the point) for scenario.duration, handing row() every row at scenario.log_rate
// (every step at 0) and the first; d is the caller's (no allocation). 0, or -1 if row() did
int qwio_wind_fly(const qw_model* m, const qwio_wind_path* p, uint64_t seed, qw_data* d,
                  int (*row)(void* ctx, const double* v), void* ctx);

// the most bytes timeseries.csv of m can take (0 without a time series)
double qwio_series_bytes(const qw_model* m);

// a row of the time series every this many steps at scenario.log_rate; 0 at log_rate 0 (none)
uint64_t qwio_log_every(const qw_model* m);

// the limit qwio_run puts on timeseries.csv, in bytes, without QUADWIND_MAX_OUTPUT
#define QWIO_MAX_OUTPUT_DEFAULT 1e9

// 0 if timeseries.csv of m fits the limit (QUADWIND_MAX_OUTPUT, else 1 GB), else
// -1 with a message (what qwio_run checks before writing anything)
int qwio_check_output(const qw_model* m, char* err, size_t err_sz);

// a size in bytes: a number, optionally with k, M, G or T (powers of 1000);
// "none" or 0: no limit (+inf). 0, or -1 if s is not one
int qwio_parse_size(const char* s, double* bytes);

// ---------------------------------------------------------------- summary.json (io/run.c)
// A run's summary, field by field (docs/output.md): the one list of summary.json's
// fields, in the file's order, as X(id, name, kind). What the file
// writes and what a binding's summary is built from.

#define QWIO_SUMMARY_LIST(X)                        \
  X(VERSION, "quadwind_version", TEXT)              \
  X(SCENARIO, "scenario", TEXT)                     \
  X(CASE, "case", TEXT)                             \
  X(SEED, "seed", COUNT)                            \
  X(WINDOW, "window_s", PAIR)                       \
  X(SAMPLES, "samples", COUNT)                      \
  X(POS_STD, "position_std_m", XYZ)                 \
  X(POS_MEAN, "position_mean_error_m", XYZ)         \
  X(MAX_ERROR, "max_position_error_m", NUMBER)      \
  X(ATT_MEAN, "attitude_mean_deg", RPY)             \
  X(ATT_STD, "attitude_std_deg", RPY)               \
  X(DIVERGED, "diverged", BOOL)                     \
  X(DIVERGENCE, "divergence", DIVERGENCE)           \
  X(ONSET, "wind_onset_s", NUMBER)                  \
  X(CLAMPED, "commands_clamped", COUNT)             \
  X(DURATION, "duration_s", NUMBER)                 \
  X(STEPS, "steps", COUNT)                          \
  X(WALL, "wall_time_s", NUMBER)

// each field's index: QWIO_SUMMARY_SEED, QWIO_SUMMARY_POS_STD, ...
#define QWIO_SUMMARY_ENUM_(id, name, kind) QWIO_SUMMARY_##id,
enum { QWIO_SUMMARY_LIST(QWIO_SUMMARY_ENUM_) QWIO_SUMMARY_FIELDS };
#undef QWIO_SUMMARY_ENUM_

// what a field holds
typedef enum qwio_summary_kind {
  QWIO_SUM_TEXT,       // a string: text
  QWIO_SUM_COUNT,      // a whole number: count
  QWIO_SUM_NUMBER,     // a number: v[0], NaN where it is not defined (null in the file)
  QWIO_SUM_BOOL,       // true or false: count (1 or 0)
  QWIO_SUM_PAIR,       // a list of two numbers: v[0], v[1] (NaN: null)
  QWIO_SUM_XYZ,        // an object of three numbers, "x", "y", "z" (sub): v[0..2] (NaN: null)
  QWIO_SUM_RPY,        // the same named "roll", "pitch", "yaw"
  QWIO_SUM_DIVERGENCE  // count 0: null; else the code (QW_DIV_*) with its time v[0] (s),
                       // its description text and its name (qw_divergence_code_name)
} qwio_summary_kind;

typedef struct qwio_summary_field {
  const char* name;        // "position_std_m"
  qwio_summary_kind kind;
  const char* const* sub;  // XYZ, RPY: the three members' names
  const char* text;        // static strings
  uint64_t count;
  double v[3];
} qwio_summary_field;

// the summary of a run of m (compiled) from seed with result r, into
// f[QWIO_SUMMARY_FIELDS] in summary.json's order; returns QWIO_SUMMARY_FIELDS. A
// statistic without samples (a run that diverged before the window) is NaN, standard
// deviations too.
int qwio_summary(const qw_model* m, uint64_t seed, const qwio_result* r, qwio_summary_field* f);

// summary.json's text of that summary to f; 0 or -1
int qwio_write_summary_json(FILE* f, const qw_model* m, uint64_t seed, const qwio_result* r);

// write dir/summary.json atomically (tmp + rename)
int qwio_write_summary(const char* dir, const qw_model* m, uint64_t seed, const qwio_result* r,
                       char* err, size_t err_sz);

// the wind onset: the earliest start of an enabled wind component (0 if none)
double qwio_wind_onset(const qw_model* m);

// name of the scenario kind: "hover", "track" or "open-loop"
const char* qwio_scenario_name(const qw_model* m);

// degrees per radian
#define QWIO_DEG 57.29577951308232

// ---------------------------------------------------------------- for front ends
// (the quadwind tool and the Python package word their messages with these)

// seconds on the monotonic clock
double qwio_now_s(void);
// "key: message", or the message alone when it starts with the key already
// (followed by ' ', '[', '=' or ':')
void qwio_key_msg(char* out, size_t sz, const char* key, const char* msg);
// the parameter key (qw_params) or alias nearest a mistyped key (at most a third of its
// length away, at least 1 edit), also the key whose last part is key's last part
// (vehicle.mass for mass); else NULL
const char* qwio_suggest_key(const char* key);
// "; did you mean 'best'?" into buf, or "" when best is NULL; returns buf
const char* qwio_did_you_mean(char* buf, size_t sz, const char* best);

// ---------------------------------------------------------------- wind fields (io/field_attach.c)
// The key wind.field.file: each file's field read once per process (by its real path,
// include/quadwind/field_io.h's reader) and kept until the process ends, shared by every
// model and thread.

// the field of the file path (relative: to base_file's folder, if given); NULL with a message
const qw_field* qwio_field_get(const char* path, const char* base_file, char* err, size_t err_sz);
// the real path the field f was read from, or NULL (not read by qwio_field_get)
const char* qwio_field_path(const qw_field* f);
// m's field from the file path (qwio_field_get), wind.field.enabled left as it is; 0 or -1
int qwio_model_field_file(qw_model* m, const char* path, const char* base_file, char* err,
                          size_t err_sz);

#ifdef __cplusplus
}
#endif
#endif
