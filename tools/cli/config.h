// Scenario files (libconfig syntax) and --set overrides, on top of the
// library's parameter table.
#ifndef QUADWIND_CLI_CONFIG_H
#define QUADWIND_CLI_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "quadwind/quadwind.h"

#define QWC_MAX_KEYS 256

// where each key was set: for messages that name file and line
typedef struct qwc_origin {
  char file[256];
  int n;
  struct {
    char key[96];
    int line;  // 0: from --set
  } at[QWC_MAX_KEYS];
} qwc_origin;

// record that key was set at line (0: from --set)
void qwc_origin_note(qwc_origin* o, const char* key, int line);

// apply a libconfig group of scenario keys (as in a scenario file) to m; label
// is put before the keys in messages (e.g. "base." for a campaign's base)
struct config_setting_t;
int qwc_load_group(const struct config_setting_t* g, const char* file, const char* label,
                   qw_model* m, qwc_origin* o, char* err, size_t err_sz);

// load path into m (which holds the defaults to start from); 0 or -1 with
// "file:line: key: message" in err
int qwc_load_file(const char* path, qw_model* m, qwc_origin* o, char* err, size_t err_sz);

// parse a scenario from text (name stands for the file in messages)
int qwc_load_string(const char* text, const char* name, qw_model* m, qwc_origin* o, char* err,
                    size_t err_sz);

// apply one "key=value" override; 0 or -1 with a message
int qwc_apply_set(const char* assignment, qw_model* m, qwc_origin* o, char* err, size_t err_sz);

// compile m; on failure name the file and line where the offending key was set
int qwc_compile(qw_model* m, const qwc_origin* o, char* err, size_t err_sz);

// write every parameter of m as a scenario file (libconfig syntax)
int qwc_write_scenario(FILE* f, const qw_model* m);

#endif
