// quadwind, the command-line tool: one file per command (cmd_*.c), each a thin
// layer over the libraries (io, campaign, plot); main.c dispatches. To add a
// command: write cmd_NAME.c with its usage text and int qwc_cmd_NAME(int argc,
// char** argv), declare it here, add a line to main.c's table and the file to
// tools/quadwind/CMakeLists.txt (docs/architecture.md).
#ifndef QUADWIND_TOOL_CMD_H
#define QUADWIND_TOOL_CMD_H

#include <stdint.h>

#include "quadwind/io.h"

// every command: argv[1] is its name; returns the process exit code
// (0 success, 2 bad input or usage, 3 the simulation diverged; sweep: see its help)
int qwc_cmd_run(int argc, char** argv);
int qwc_cmd_paper(int argc, char** argv);
int qwc_cmd_plot(int argc, char** argv);
int qwc_cmd_check(int argc, char** argv);
int qwc_cmd_sweep(int argc, char** argv);
int qwc_cmd_wind(int argc, char** argv);
int qwc_cmd_params(int argc, char** argv);

// ---------------------------------------------------------------- shared options (args.c)

#define QWC_MAX_SETS 256

// the options of run, paper and check (and the scenario part of wind)
typedef struct qwc_args {
  const char* file;
  const char* out;
  const char* preset;
  const char* aero_case;
  const char* sets[QWC_MAX_SETS];
  int n_sets;
  uint64_t seed;
  int no_plots;
} qwc_args;

// 1 for --help or -h
int qwc_is_help(const char* a);

// a non-negative decimal integer; 0, or -1
int qwc_parse_seed(const char* s, uint64_t* out);

// the options of command cmd from argv[2...]: those named in allowed (e.g.
// "FILE --set --seed"), seed 1 and out by default. Returns -1 to go on, else
// the exit code (0 after printing usage for --help, 2 after a message).
int qwc_args_get(int argc, char** argv, const char* cmd, const char* allowed, const char* usage,
                 const char* out, qwc_args* a);

// the model of the options, not compiled: defaults, preset, file, case, --set
// (o records where each key was set). 0, or -1 after a message on stderr.
int qwc_model_begin(const qwc_args* a, const char* cmd, qw_model* m, qwio_origin* o);

// qwc_model_begin and qwio_compile; 0, or -1 after a message on stderr
int qwc_model_build(const qwc_args* a, const char* cmd, qw_model* m);

#endif
