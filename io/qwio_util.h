// quadwind io, the shared helpers of the tool side (not installed): time,
// paths and files, files written through a temporary and a rename, JSON
// (jansson) writing and reading, error messages, libconfig reading, and the parameter
// aliases of the command line. The one home of each: the campaign, plot and
// tool layers include this header (quadwind_io's include path) instead of
// writing their own.
#ifndef QUADWIND_IO_UTIL_H
#define QUADWIND_IO_UTIL_H

#include <jansson.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "quadwind/io.h"
#include "quadwind/quadwind.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__) || defined(__clang__)
#define QWIO_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define QWIO_PRINTF(f, a)
#endif

// ---------------------------------------------------------------- error messages

// vsnprintf into err; nothing if err is NULL or err_sz 0
void qwio_set_err(char* err, size_t err_sz, const char* fmt, ...) QWIO_PRINTF(3, 4);

// "file:line: " and the message into err
void qwio_err_at(char* err, size_t err_sz, const char* file, int line, const char* fmt, ...)
    QWIO_PRINTF(5, 6);
// the same as an expression worth -1, for `return qwio_fail_at(err, err_sz, file, line, ...);`
// (a macro, so that the analysers see the -1)
#define qwio_fail_at(...) (qwio_err_at(__VA_ARGS__), -1)

// msg without a leading "key: " (for a caller that names the key itself)
const char* qwio_after_key(const char* msg, const char* key);


// ---------------------------------------------------------------- suggestions

// edits (insert, delete, substitute, swap two neighbours) from a to b
int qwio_edit_distance(const char* a, const char* b);
// the candidate closest to word if it is close enough to be a likely typo
// (at most a third of word's length away, at least 1 edit), else NULL
const char* qwio_suggest(const char* word, const char* const* cands, int n);

// ---------------------------------------------------------------- paths and files

// longest path the helpers build
#define QWIO_PATH 4096

// dst = dir/name; 0, or -1 if it does not fit (dst then holds the cut text)
int qwio_join(char* dst, size_t sz, const char* dir, const char* name);

// make a folder and its parents; 0, or -1 with "bad output folder 'P'",
// "cannot create folder 'P': reason" or "'P' is not a folder" (err may be NULL;
// errno tells why)
int qwio_mkdir_p(const char* path, char* err, size_t err_sz);

int qwio_exists(const char* path);         // 1 if path names anything
int qwio_is_dir(const char* path);         // 1 if path is a folder
int qwio_file_nonempty(const char* path);  // 1 if path is a regular file of at least one byte

// read a whole file into a new NUL-terminated buffer (*text, caller frees);
// 0, or -1 with a message (err may be NULL)
int qwio_read_text(const char* path, char** text, size_t* len, char* err, size_t err_sz);

// ---------------------------------------------------------------- atomic files

// a file written as path.tmp and renamed onto path when complete, so a reader
// never sees half of it
typedef struct qwio_atomic {
  FILE* f;
  char tmp[QWIO_PATH + 8];
  char path[QWIO_PATH];
} qwio_atomic;

// open path.tmp for writing; 0, or -1 with "cannot write 'path.tmp': reason"
int qwio_atomic_open(qwio_atomic* a, const char* path, char* err, size_t err_sz);

// close the temporary, complete but not renamed yet (commit renames it);
// 0, or -1 (errno says why; the temporary removed)
int qwio_atomic_close(qwio_atomic* a);

// close (if not closed yet) and rename onto path (the temporary is removed on failure). 0; -1 if
// writing or closing failed, -2 if the rename failed; with err non-NULL the
// message "cannot write 'path': reason"
int qwio_atomic_commit(qwio_atomic* a, char* err, size_t err_sz);

// close and remove the temporary
void qwio_atomic_abort(qwio_atomic* a);

// write path atomically with fn(arg, f) (non-zero: failed); 0, or -1 with a message
int qwio_write_atomic(const char* path, int (*fn)(const void* arg, FILE* f), const void* arg,
                      char* err, size_t err_sz);

// ---------------------------------------------------------------- numbers in CSV

// v at digits significant digits ("%.9g" for 9) with ".0" after a whole number
// (timeseries.csv, the wind export: scenario.log_digits); returns the length written
size_t qwio_fmt_float(char* buf, size_t sz, double v, int digits);
// most bytes a value at digits takes in a row, its comma included
#define QWIO_VALUE_MAX(digits) ((size_t)(digits) + 8)

// ---------------------------------------------------------------- JSON (io/json.c)
// Through jansson: every key, string and number is jansson's text (one escaper);
// the writer lays the members out, a container's members one a line where it
// asks for it, so that a file can be streamed (aggregate.json) and each number
// keep its own precision. NaN and the infinities are written as null.

#define QWIO_JSON_DEPTH 8

typedef struct qwio_json_out {
  FILE* f;
  size_t flags;                    // more jansson flags for every value (e.g. JSON_ESCAPE_SLASH)
  int depth;                       // containers open
  char kind[QWIO_JSON_DEPTH];      // '{' or '[' of each
  int multi[QWIO_JSON_DEPTH];      // its members one a line
  long n[QWIO_JSON_DEPTH];         // members written in each
  int opened, failed;
} qwio_json_out;

// write one JSON value to f (then qwio_json_open, _put, ..., and qwio_json_end)
void qwio_json_begin(qwio_json_out* o, FILE* f);
// go on inside containers that an earlier writer left open in f: kinds from the
// outside in ("{[": an array in an object, each with its members one a line), n
// members written in the innermost
void qwio_json_resume(qwio_json_out* o, FILE* f, const char* kinds, long n);
// open an object ('{') or an array ('[') as member key (NULL in an array or at
// the top); one_a_line: its members each on a line (inside a one-line container
// everything stays on that line)
void qwio_json_open(qwio_json_out* o, const char* key, char kind, int one_a_line);
void qwio_json_close(qwio_json_out* o);
// member key (NULL in an array) = v, which is taken (json_decref); digits: the
// significant digits of the reals in v, 0 for the fewest that read back exactly
void qwio_json_put(qwio_json_out* o, const char* key, json_t* v, int digits);
void qwio_json_num(qwio_json_out* o, const char* key, double v, int digits);  // NaN: null
void qwio_json_str(qwio_json_out* o, const char* key, const char* s);
void qwio_json_int(qwio_json_out* o, const char* key, long long v);
void qwio_json_u64(qwio_json_out* o, const char* key, uint64_t v);  // the whole range
void qwio_json_bool(qwio_json_out* o, const char* key, int v);
// a newline after the value; 0 if all of it was written and closed, else -1
int qwio_json_end(qwio_json_out* o);

// a finite v as a jansson real, else null
json_t* qwio_json_real(double v);
// s as a jansson string; bytes that are not UTF-8 become '?'
json_t* qwio_json_text_of(const char* s);
// v (taken) written whole by jansson with flags; 0 or -1
int qwio_json_dump_tree(FILE* f, json_t* v, size_t flags);

// read path as JSON (jansson); NULL with "path:line: message" in err (err may be
// NULL). An integer beyond 64-bit signed (a seed above 2^63 - 1) is read as a real.
// The caller json_decref's the result.
json_t* qwio_json_load(const char* path, char* err, size_t err_sz);
// the value at a dotted path of objects ("position_std_m.x"), or NULL
json_t* qwio_json_at(const json_t* root, const char* path);
// 0 and *v for a number; else -1
int qwio_json_number(const json_t* root, const char* path, double* v);
// 0 and the string; else -1
int qwio_json_string(const json_t* root, const char* path, char* out, size_t out_sz);
// 0 and the value as text: a string without its quotes, else jansson's text (a
// real at 9 digits, as the files write them: 20.0, [20.0, 60.0], true, null; an
// integer above 2^63 - 1, read as a real, at 17: 1.8446744073709552e19); else -1
int qwio_json_text(const json_t* root, const char* path, char* out, size_t out_sz);

// ---------------------------------------------------------------- CSV (io/csv.c)
// The one reader of the tool's CSV files (timeseries.csv, runs.csv, aggregate.csv,
// paper_table.csv, quadwind wind's path): a header line, then a row a line, fields
// separated by commas. A field in double quotes may hold commas ("" is a quote in
// it); "\r\n" ends a line as "\n" does; blank lines are skipped; no field spans lines.

// row by row, for files of any length
typedef struct qwio_csv_row {
  int n;           // fields
  char** f;        // f[0..n-1], unquoted, valid until the next row
  long line;       // its line number (1: the file's first)
  int64_t offset;  // the byte offset of its line, and of the line after it
  int64_t end;
  int whole;       // it ended with a line end (0: the file's last line, perhaps cut short)
} qwio_csv_row;

typedef struct qwio_csv_reader {
  const char* path;
  FILE* f;
  qwio_csv_row row;  // the row qwio_csv_next read
  char* buf;
  size_t cap;
  char** fields;
  int fields_cap;
  int64_t pos;
  long line_no;
} qwio_csv_reader;

// open path; 0, or -1 with "path: cannot read the file: reason" (a folder: "path: is a
// directory, not a file")
int qwio_csv_open(qwio_csv_reader* r, const char* path, char* err, size_t err_sz);
// the next row into r->row: 1, 0 at the end, -1 with a message
int qwio_csv_next(qwio_csv_reader* r, char* err, size_t err_sz);
// go back (or on) to the line that starts at byte offset, line number line; 0 or -1
int qwio_csv_seek(qwio_csv_reader* r, int64_t offset, long line);
void qwio_csv_close(qwio_csv_reader* r);

// a whole table in memory: the header and the data rows
typedef struct qwio_csv_table {
  int cols;      // the header's fields
  long rows;     // data rows
  char** cell;   // (rows + 1) x cols, row by row, the header first
  long* line;    // each row's line number, the header first
  char* text;
} qwio_csv_table;

// qwio_csv_load flags: every row has the header's number of fields (else an error
// naming the line; without it a short row's missing fields are "" and a long row's
// extra ones dropped); a last line without its line end (a file being written) is
// not a row
#define QWIO_CSV_EXACT 1
#define QWIO_CSV_DROP_CUT 2

// read path into t; 0, or -1 with "path:line: ..." (t then holds nothing)
int qwio_csv_load(const char* path, int flags, qwio_csv_table* t, char* err, size_t err_sz);
// field col of data row row (-1: the header); "" out of range
const char* qwio_csv_cell(const qwio_csv_table* t, long row, int col);
// the column named name, or -1
int qwio_csv_col(const qwio_csv_table* t, const char* name);
// the line number of data row row (-1: the header), for messages
long qwio_csv_line(const qwio_csv_table* t, long row);
void qwio_csv_free(qwio_csv_table* t);

// one line of text split in place (its line end dropped): the first max fields into
// fields; returns how many it has (what both readers above do to each line)
int qwio_csv_split(char* line, char** fields, int max);

// a number field: 0 and *v (an empty field is NaN), or -1 if s is not a number
int qwio_csv_number(const char* s, double* v);

// ---------------------------------------------------------------- libconfig

// read a libconfig text: the file path, or text when path is NULL (name stands
// for it in messages); 0, or -1 with "NAME: cannot read the file: reason", "NAME: is a
// directory, not a file", "NAME:LINE: @include "FILE": cannot open the file: reason" or
// "NAME:LINE: syntax error[: ...]" (NAME: the @include'd file the error is in)
struct config_t;
int qwio_config_read(struct config_t* cfg, const char* path, const char* text, const char* name,
                     char* err, size_t err_sz);

// ---------------------------------------------------------------- blame

// set parameter key of m to its built-in default; 0, or -1 if key is unknown
int qwio_param_revert(qw_model* m, const char* key);

// 1 if alt compiles, or fails on another key or with another message than
// (key, msg): what alt changed is to blame for that failure
int qwio_blames(const qw_model* alt, const char* key, const char* msg);

// ---------------------------------------------------------------- parameter aliases
// Keys the command line accepts that the library's parameter table does not:
// aero.case, which sets aero.flapping and aero.drag, and wind.field.file, which reads
// a field (io/field_attach.c) and hands it to the model. Every use in io, campaign and
// the tool goes through these.

typedef struct qwio_alias {
  const char* key;        // "aero.case"
  const char* sets[2];    // the parameter keys it sets
  const char* def;        // default, for quadwind params
  const char* help;       // meaning, for quadwind params
  const char* expect;     // what a value must be: none, flapping, drag or both
  const char* expect_q;   // the same with the names in quotes (file syntax)
} qwio_alias;

// the alias named key, or NULL
const qwio_alias* qwio_alias_find(const char* key);
// every alias (count in *n)
const qwio_alias* qwio_aliases(int* n);
// set the alias's parameters from value (a path relative to base_file's folder, if given);
// 0, or -1 with a message "KEY: ..." (value not one of its names, a field not read)
int qwio_alias_apply(const qwio_alias* a, qw_model* m, const char* value, const char* base_file,
                     char* err, size_t err_sz);
// 1 if the alias sets the parameter key
int qwio_alias_sets(const qwio_alias* a, const char* key);
// note in o that each parameter the alias sets was set at line
void qwio_alias_note(const qwio_alias* a, qwio_origin* o, int line);

#ifdef __cplusplus
}
#endif
#endif
