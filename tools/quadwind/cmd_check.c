// `quadwind check`: build and validate what `quadwind run` would fly with the
// same options, fly nothing.
#include <stdio.h>

#include "cmd.h"

static const char* const usage_check =
    "usage: quadwind check [FILE] [--set KEY=VALUE]... [--seed N] [--out DIR]\n"
    "                      [--preset hover|track] [--case none|flapping|drag|both]\n"
    "                      [--max-output SIZE] [--force]\n"
    "\n"
    "Takes the options of quadwind run and checks what run would fly with them: the\n"
    "file, the preset, the case and every --set, the model compiled, and the size of\n"
    "the time series against the output limit, and DIR (a campaign's folder is refused\n"
    "without --force). Prints 'ok' or the first problem (file:line: key: message) and\n"
    "exits 2. Writes nothing.\n";

int qwt_cmd_check(int argc, char** argv) {
  qwt_args a;
  int rc = qwt_args_get(argc, argv, "check", QWT_RUN_OPTS, usage_check, "results/run", &a);
  if (rc >= 0) return rc;
  qw_model m;
  if (qwt_model_build(&a, "check", &m) || qwt_output_check(&m, "check", 0) ||
      qwt_folder_check(a.out, QWT_FOLDER_RUN, a.force, "check", 1))
    return 2;
  printf("ok\n");
  return 0;
}
