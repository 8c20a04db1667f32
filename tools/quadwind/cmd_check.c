// `quadwind check`: load and validate a scenario file and its overrides, fly nothing.
#include <stdio.h>

#include "cmd.h"

static const char* const usage_check =
    "usage: quadwind check FILE [--set KEY=VALUE]...\n"
    "\n"
    "Loads and validates FILE and the overrides; prints 'ok' or the first problem\n"
    "(file:line: key: message) and exits 2.\n";

int qwc_cmd_check(int argc, char** argv) {
  qwc_args a;
  int rc = qwc_args_get(argc, argv, "check", "FILE --set", usage_check, NULL, &a);
  if (rc >= 0) return rc;
  if (!a.file) {
    fprintf(stderr, "quadwind check: a scenario FILE is needed (see quadwind check --help)\n");
    return 2;
  }
  qw_model m;
  if (qwc_model_build(&a, "check", &m)) return 2;
  printf("ok\n");
  return 0;
}
