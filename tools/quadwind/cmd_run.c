// `quadwind run`: fly one scenario and write its folder (io: qwio_run).
#include <stdio.h>

#include "cmd.h"

static const char* const usage_run =
    "usage: quadwind run [FILE] [--set KEY=VALUE]... [--seed N] [--out DIR]\n"
    "                    [--preset hover|track] [--case none|flapping|drag|both]\n"
    "                    [--max-output SIZE] [--force]\n"
    "\n"
    "Flies one scenario and writes DIR/timeseries.csv, DIR/scenario.cfg and\n"
    "DIR/model.json (every parameter used) and DIR/summary.json (docs/output.md).\n"
    "  FILE              scenario file (libconfig syntax); without it the paper's defaults\n"
    "  --preset NAME     start from the paper's hover (default) or track scenario\n"
    "  --case NAME       aero case: none, flapping, drag, both (default: both)\n"
    "  --set KEY=VALUE   override any parameter (quadwind params lists them)\n"
    "  --seed N          turbulence seed (default 1)\n"
    "  --out DIR         output folder (default results/run)\n"
    "  --max-output SIZE refuse a time series larger than SIZE (e.g. 500M, 2G; none: no\n"
    "                    limit; default 1G, or QUADWIND_MAX_OUTPUT)\n"
    "  --force           write into a DIR that holds a campaign's files (refused without)\n"
    "Every option also as --opt=value; docs/cli.md describes them all.\n";

int qwt_cmd_run(int argc, char** argv) {
  qwt_args a;
  int rc = qwt_args_get(argc, argv, "run", QWT_RUN_OPTS, usage_run,
                        "results/run", &a);
  if (rc >= 0) return rc;
  qw_model m;
  if (qwt_model_build(&a, "run", &m) || qwt_output_check(&m, "run", 1) ||
      qwt_folder_check(a.out, QWT_FOLDER_RUN, a.force, "run", 1))
    return 2;
  char err[1024];
  qwio_result r;
  if (qwio_run(&m, a.seed, a.out, &r, err, sizeof err)) {
    fprintf(stderr, "quadwind run: %s\n", err);
    return 2;
  }
  if (r.commands_clamped)
    fprintf(stderr, "quadwind run: %llu command values were clamped to the vehicle's limits "
            "(controller.on_limit = stop ends the run at the first)\n",
            (unsigned long long)r.commands_clamped);
  if (r.diverged) {
    fprintf(stderr, "quadwind run: diverged at t = %.4f s: %s; %s\n", r.t_end,
            qw_divergence_name(r.diverged), r.state);
    if (m.scenario.log_rate > 0.0)
      fprintf(stderr, "quadwind run: the time series up to then is in %s/timeseries.csv\n", a.out);
    return 3;
  }
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];  // summary.json's numbers
  qwio_summary(&m, a.seed, &r, f);
  const double* std = f[QWIO_SUMMARY_POS_STD].v;
  printf("%s, case %s, seed %llu: %.0f s in %.3f s; position std x %.4f y %.4f z %.5f m, "
         "pitch std %.4f deg\nresults in %s/\n",
         qwio_scenario_name(&m), qw_aero_case_name(&m.aero), (unsigned long long)a.seed,
         m.scenario.duration, r.wall_s, std[0], std[1], std[2], f[QWIO_SUMMARY_ATT_STD].v[1],
         a.out);
  return 0;
}
