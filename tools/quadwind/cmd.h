// quadwind, the command-line tool: one file per command (cmd_*.c), each a thin
// layer over the libraries (io, campaign, plot); main.c dispatches. To add a
// command: write cmd_NAME.c with its usage text and int qwt_cmd_NAME(int argc,
// char** argv), declare it here, add a line to main.c's table and the file to
// tools/quadwind/CMakeLists.txt (docs/architecture.md).
#ifndef QUADWIND_TOOL_CMD_H
#define QUADWIND_TOOL_CMD_H

#include <stdint.h>

#include "quadwind/io.h"

// every command: argv[1] is its name; returns the process exit code
// (0 success, 2 bad input or usage, 3 the simulation diverged; sweep: see its help)
int qwt_cmd_run(int argc, char** argv);
int qwt_cmd_paper(int argc, char** argv);
int qwt_cmd_plot(int argc, char** argv);
int qwt_cmd_check(int argc, char** argv);
int qwt_cmd_sweep(int argc, char** argv);
int qwt_cmd_wind(int argc, char** argv);
int qwt_cmd_params(int argc, char** argv);
int qwt_cmd_sitl(int argc, char** argv);

// ---------------------------------------------------------------- shared options (args.c)

#define QWT_MAX_SETS 256

// above this, run and paper say on stderr how large timeseries.csv will be
// before writing it (docs/cli.md; the limit that refuses is QWIO_MAX_OUTPUT_DEFAULT)
#define QWT_NOTICE_BYTES 1e8

// the options of run, and of check, which validates what run would fly
#define QWT_RUN_OPTS "FILE --set --seed --out --preset --case --max-output --force"

// every command's options (args.c, docs/cli.md); each command takes some of them
typedef struct qwt_args {
  const char* file;        // FILE (DIR for plot)
  const char* out;         // --out DIR
  const char* preset;      // --preset hover|track
  const char* aero_case;   // --case
  const char* sets[QWT_MAX_SETS];  // --set KEY=VALUE, in order
  int n_sets;
  uint64_t seed;           // --seed (1 by default)
  int has_seed;
  int no_plots;            // paper --no-plots
  const char* max_output;  // --max-output SIZE (also set as QUADWIND_MAX_OUTPUT)
  int jobs;                // sweep --jobs (0: not given)
  int resume, force, dry;  // sweep --resume, --dry-run; --force (sweep, run, sitl)
  const char* format;      // sweep --format csv|hdf5|both (NULL: not given)
  int json;                // params --json
  const char* path_file;   // wind --path
  double duration, dt, rate;  // wind --duration, --dt, --rate (-1: not given)
  double at[3], vel[3];    // wind --at, --vel
  int has_at, has_vel;
  const char* address;     // sitl --address
  const char* port;        // sitl --port (checked by sitl)
} qwt_args;

// 1 for --help or -h
int qwt_is_help(const char* a);

// a non-negative decimal integer; 0, or -1
int qwt_parse_seed(const char* s, uint64_t* out);

// the options of command cmd from argv[2...]: those named in allowed (e.g.
// "FILE --set --seed"; FILE or DIR: one positional argument), seed 1 and out by
// default. --opt=value is --opt value. An option not in allowed, a bad value or
// a second positional argument is an error (with "did you mean" for a
// misspelt option). Returns -1 to go on, else the exit code (0 after printing
// usage for --help, 2 after a message).
int qwt_args_get(int argc, char** argv, const char* cmd, const char* allowed, const char* usage,
                 const char* out, qwt_args* a);

// non-zero: qwt_args_get prints nothing (the MPI ranks other than 0)
void qwt_args_quiet(int q);

// the model of the options, not compiled: defaults, preset, file, case, --set
// (o records where each key was set). 0, or -1 after a message on stderr.
int qwt_model_begin(const qwt_args* a, const char* cmd, qw_model* m, qwio_origin* o);

// qwt_model_begin and qwio_compile; 0, or -1 after a message on stderr
int qwt_model_build(const qwt_args* a, const char* cmd, qw_model* m);

// the time series of m within the output limit (--max-output, QUADWIND_MAX_OUTPUT,
// 1 GB): 0, with a note on stderr above QWT_NOTICE_BYTES if say; or -1 after a message
int qwt_output_check(const qw_model* m, const char* cmd, int say);

// the kinds of output folder: a run's (run, sitl: summary.json, timeseries.csv, ...) and a
// campaign's (sweep: runs.csv, campaign.json, ...)
typedef enum qwt_folder { QWT_FOLDER_RUN, QWT_FOLDER_CAMPAIGN } qwt_folder;
// dir for output of kind `kind`: 0 if it holds none of the other kind's files (or force),
// else -1 after a message naming the file found (the two would mix in one folder)
int qwt_folder_check(const char* dir, qwt_folder kind, int force, const char* cmd, int say);


#endif
