// Embedding with scenario files: load a .cfg through the io library (the
// command-line tool's own loader, with its file:line: key: messages), compile,
// fly it with the core library, print one line.
//   load_scenario [FILE]      (default scenarios/paper_hover.cfg)
// Link: -lquadwind_io -lquadwind -lconfig -ljansson -lm.
#include <stdio.h>
#include <stdlib.h>

#include <quadwind/io.h>
#include <quadwind/quadwind.h>

int main(int argc, char** argv) {
  const char* file = argc > 1 ? argv[1] : "scenarios/paper_hover.cfg";
  char err[1024];
  qw_model m = qw_model_default();  // what the file does not set
  qwio_origin* where = calloc(1, sizeof *where);  // file and line of each key, for messages
  if (!where) return 1;
  if (qwio_load_file(file, &m, where, err, sizeof err) ||
      qwio_compile(&m, where, err, sizeof err)) {
    fprintf(stderr, "load_scenario: %s\n", err);  // e.g. "my.cfg:3: vehicle.mass: ..."
    free(where);
    return 2;
  }
  free(where);

  qw_data d;
  qw_stats st;
  qw_reset(&m, &d, 1);  // seed
  qw_stats_init(&st);
  long n = (long)(m.scenario.duration / m.scenario.dt + 0.5);
  int rc = QW_OK;
  for (long i = 0; i < n && rc == QW_OK; i++)
    if ((rc = qw_step(&m, &d)) == QW_OK) qw_stats_add(&m, &d, &st);
  if (rc != QW_OK) {
    printf("%s: diverged at t = %.3f s: %s\n", file, d.time, qw_divergence_name(rc));
    return 3;
  }
  printf("%s: %s, case %s, %.0f s: position std x %.4f y %.4f z %.5f m, pitch std %.4f deg\n",
         file, qwio_scenario_name(&m), qw_aero_case_name(&m.aero), d.time,
         qw_stat_std(&st.pos_err[0]), qw_stat_std(&st.pos_err[1]), qw_stat_std(&st.pos_err[2]),
         qw_stat_std(&st.euler[1]) * QWIO_DEG);
  return 0;
}
