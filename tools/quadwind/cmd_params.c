// `quadwind params`: every parameter key with its unit, value and meaning
// (aero.case, an alias of aero.flapping and aero.drag, is one of them): the
// built-in defaults, or the model of a scenario file and the run options; as a
// table or as the JSON of a run's model.json.
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "qwio_util.h"

static const char* const usage_params =
    "usage: quadwind params [FILE] [--set KEY=VALUE]... [--preset hover|track]\n"
    "                       [--case none|flapping|drag|both] [--json]\n"
    "\n"
    "Lists every parameter key, its unit, its value and what it is: the built-in\n"
    "defaults, or the model FILE and the options give (as quadwind run would fly it).\n"
    "  --json   the same as JSON, as a run's model.json (docs/output.md)\n";

int qwt_cmd_params(int argc, char** argv) {
  qwt_args a;
  int rc = qwt_args_get(argc, argv, "params", "FILE --set --preset --case --json", usage_params,
                        NULL, &a);
  if (rc >= 0) return rc;
  qw_model m;
  if (qwt_model_build(&a, "params", &m)) return 2;
  if (a.json) return qwio_write_model_json(stdout, &m) ? 2 : 0;
  int n;
  const qw_param* t = qw_params(&n);
  printf("%-34s %-14s %-28s %s\n", "key", "unit", a.file || a.n_sets || a.preset || a.aero_case
         ? "value" : "default", "meaning");
  for (int i = 0; i < n; i++) {
    char def[128] = "";
    size_t k = 0;
    for (int j = 0; j < t[i].count && k < sizeof def; j++) {
      double v = qw_param_get_number(&m, &t[i], j);
      if (t[i].type == QW_P_ENUM || t[i].type == QW_P_BOOL || t[i].type == QW_P_FLAGS)
        k += (size_t)snprintf(def + k, sizeof def - k, "%s", t[i].names[(int)v]);
      else
        k += (size_t)snprintf(def + k, sizeof def - k, "%s%.6g", j ? "," : "", v);
    }
    printf("%-34s %-14s %-28s %s\n", t[i].key, t[i].unit, def, t[i].help);
    if (strcmp(t[i].key, "wind.field.enabled") == 0) {  // the alias beside its switch
      const qwio_alias* al = qwio_alias_find("wind.field.file");
      const char* path = m.wind.field.data ? qwio_field_path(m.wind.field.data) : NULL;
      printf("%-34s %-14s %-28s %s\n", al->key, "", path ? path : "\"\"", al->help);
    }
  }
  return 0;
}
