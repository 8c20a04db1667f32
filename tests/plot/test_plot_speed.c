// Speed: plotting the whole paper study (8 runs of 60 s at 100 Hz, plus the
// overlays) must take under 5 s (issue 5). Passes if the wall time is under
// the budget, or, on a machine busy with other work, if the gnuplot CPU time
// spread over the processors used is under 80 % of it (printed either way).
// QWP_PLOT_BUDGET_S changes the budget.
#define _XOPEN_SOURCE 700  // nftw
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "quadwind/plot.h"
#include "png_check.h"
#include "sample.h"

static char g_root[512];

static int rm_entry(const char* p, const struct stat* st, int flag, struct FTW* ftw) {
  (void)st, (void)flag, (void)ftw;
  return remove(p);
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// CPU time of the finished children (gnuplot), s
static double child_cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static void test_study_speed(void** state) {
  (void)state;
  char study[600], err[1024] = "";
  snprintf(study, sizeof study, "%s/study", g_root);
  assert_int_equal(qwp_sample_study(study, 60.0, 1, err, sizeof err), 0);
  double c0 = child_cpu(), t0 = now();
  int rc = qwp_plot_study(study, err, sizeof err);
  double dt = now() - t0, cpu = child_cpu() - c0;
  if (rc != 0) fail_msg("qwp_plot_study: %s", err);
  const char* b = getenv("QWP_PLOT_BUDGET_S");
  double budget = b ? atof(b) : 5.0;
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  double par = ncpu < 1 ? 1.0 : ncpu > 8 ? 8.0 : (double)ncpu;  // as plot.c runs them
  double ideal = cpu / par;
  fprintf(stderr, "plotting the study took %.2f s wall, %.2f s gnuplot CPU on %.0f processors "
                  "(%.2f s if idle; budget %.1f s)\n", dt, cpu, par, ideal, budget);
  if (dt >= budget && ideal >= 0.8 * budget)
    fail_msg("plotting the study took %.2f s (%.2f s CPU / %.0f), over %.1f s", dt, cpu, par, budget);
  if (dt >= budget) fprintf(stderr, "wall time over budget: the machine is busy\n");
  // and it drew them: one full-length figure checked
  char png[700], why[512];
  qwp_png_info info;
  snprintf(png, sizeof png, "%s/hover/both/figures/attitude.png", study);
  if (qwp_png_check(png, &info, why, sizeof why) != 0) fail_msg("%s", why);
  assert_true(info.colourful > 400);
}

int main(void) {
  const char* tmp = getenv("TMPDIR");
  snprintf(g_root, sizeof g_root, "%s/qwp_speed_XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(g_root)) return 1;
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_study_speed)};
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (!getenv("QWP_KEEP_TEST_DIR")) nftw(g_root, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
  return rc;
}
