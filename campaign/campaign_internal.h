// quadwind campaign, internals shared by the library's files (campaign/*.c).
#ifndef QUADWIND_CAMPAIGN_INTERNAL_H
#define QUADWIND_CAMPAIGN_INTERNAL_H

#include "quadwind/campaign.h"
#include "qwio_util.h"

// one value of a sweep
typedef struct qwc_value {
  char* text;     // as applied (the value part of --set KEY=VALUE)
  json_t* json;   // as written in aggregate.json and campaign.json (jansson)
  char* csv;      // as written in the CSV files (quoted if needed)
  int is_string;
  int line;       // where it was written
} qwc_value;

// one sweep: a parameter key and its values
typedef struct qwc_axis {
  char key[96];              // as written: KEY, KEY[INDEX] or an alias (aero.case)
  const qw_param* p;         // NULL for an alias
  const qwio_alias* alias;   // the alias swept, or NULL
  int elem;                  // -1: the whole parameter, else the element swept
  int line;
  int n, cap;
  qwc_value* vals;
} qwc_axis;

struct qwc_campaign {
  char file[1024];
  char name[128];
  uint64_t seed;
  int64_t seeds;
  int common_seeds;
  int zip;               // combine = "zip"
  int naxes;
  qwc_axis ax[QWC_SWEEP_MAX_AXES];
  int64_t stride[QWC_SWEEP_MAX_AXES];
  int64_t points, runs;
  int sweep_line;
  int nsel;              // statistics collected, in column order
  int sel[QWC_NSTAT];
  qw_model base;         // defaults + preset + base + --set + set (compiled)
  const char* const* cli_sets;  // the command line's --set, while loading
  int n_cli_sets;
  uint64_t fingerprint;
};

// the name of sweep a's column in runs.csv and aggregate.csv: "KEY [UNIT]", or
// KEY for a parameter without a unit (docs/campaigns.md)
void qwc_axis_column(const qwc_axis* a, char* buf, size_t sz);
// the runs.csv header; units 0: the header of a folder written before the units
int qwc_campaign_runs_header_v(const qwc_campaign* c, FILE* f, int units);

// apply value vi of sweep a to m; 0 or -1 with a message
int qwc_axis_apply(const qwc_axis* a, int vi, qw_model* m, char* msg, size_t msz);
// the value index of sweep k at parameter point `point`
int qwc_axis_index(const qwc_campaign* c, int64_t point, int k);

// parsing a sweep (parse_axis.c): sweep entry e (index idx) of file into a
struct config_setting_t;
int qwc_parse_axis(const struct config_setting_t* e, int idx, const char* file, qwc_axis* a,
                   char* err, size_t err_sz);
// the setting's source line (0 for NULL)
int qwc_line_of(const struct config_setting_t* s);
// 1 if the setting is a list or an array
int qwc_is_list(const struct config_setting_t* s);
// element i of the list s if it is a string, else NULL; *line: its line (the
// list's if it has none)
const char* qwc_list_string(const struct config_setting_t* s, int i, int* line);
// the settings of group g picked by name: out[i] is the one named names[i], or
// NULL; returns the first setting whose name is none of names (NULL if none)
const struct config_setting_t* qwc_pick(const struct config_setting_t* g,
                                        const char* const* names, int n,
                                        const struct config_setting_t** out);

#endif
