// `quadwind params`: every parameter key with its unit, default and meaning,
// (aero.case, an alias of aero.flapping and aero.drag, is one of them).
#include <stdio.h>

#include "cmd.h"
#include "qwio_util.h"

static const char* const usage_params =
    "usage: quadwind params\n"
    "\n"
    "Lists every parameter key, its unit, its default and what it is.\n";

int qwc_cmd_params(int argc, char** argv) {
  if (argc > 2 && qwc_is_help(argv[2])) return fputs(usage_params, stdout), 0;
  if (argc > 2) {
    fprintf(stderr, "quadwind params: unexpected argument '%s'\n", argv[2]);
    return 2;
  }
  qw_model m = qw_model_default();
  int n;
  const qw_param* t = qw_params(&n);
  printf("%-34s %-14s %-28s %s\n", "key", "unit", "default", "meaning");
  for (int i = 0; i < n; i++) {
    char def[128] = "";
    size_t k = 0;
    for (int j = 0; j < t[i].count; j++) {
      double v = qw_param_get_number(&m, &t[i], j);
      if (t[i].type == QW_P_ENUM || t[i].type == QW_P_BOOL || t[i].type == QW_P_FLAGS)
        k += (size_t)snprintf(def + k, sizeof def - k, "%s", t[i].names[(int)v]);
      else
        k += (size_t)snprintf(def + k, sizeof def - k, "%s%.6g", j ? "," : "", v);
    }
    printf("%-34s %-14s %-28s %s\n", t[i].key, t[i].unit, def, t[i].help);
  }
  return 0;
}
