// plot/viewer.c without a browser: the pages it writes from small run and
// campaign folders, and its messages on bad input (file, line, column).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "quadwind/viewer.h"

static const char* const k_cols =
    "t_s,x_m,y_m,z_m,x_cmd_m,y_cmd_m,z_cmd_m,roll_deg,pitch_deg,yaw_deg,roll_cmd_deg,"
    "pitch_cmd_deg,yaw_cmd_deg,omega1_radps,omega2_radps,omega3_radps,omega4_radps,"
    "shear_x_mps,shear_y_mps,shear_z_mps,gust_x_mps,gust_y_mps,gust_z_mps,turb_x_mps,"
    "turb_y_mps,turb_z_mps,wind_x_mps,wind_y_mps,wind_z_mps";
#define NCOL 29

static char g_dir[256];

static void put(const char* name, const char* text) {
  char p[512];
  snprintf(p, sizeof p, "%s/%s", g_dir, name);
  FILE* f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

static char* slurp(const char* name) {
  char p[512];
  snprintf(p, sizeof p, "%s/%s", g_dir, name);
  FILE* f = fopen(p, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = malloc((size_t)n + 1);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = '\0';
  fclose(f);
  return s;
}

// a timeseries.csv of rows samples at 100 Hz; row bad (1-based data row) one field short
static void series(int rows, int bad) {
  size_t cap = (size_t)(rows + 2) * 400;
  char* s = malloc(cap);
  size_t n = (size_t)snprintf(s, cap, "%s\n", k_cols);
  for (int i = 0; i < rows; i++) {
    n += (size_t)snprintf(s + n, cap - n, "%.2f", 0.01 * i);
    for (int k = 1; k < NCOL - (i + 1 == bad); k++) n += (size_t)snprintf(s + n, cap - n, ",%d", k + i);
    s[n++] = '\n';
    s[n] = '\0';
  }
  put("timeseries.csv", s);
  free(s);
}

static int setup(void** state) {
  (void)state;
  snprintf(g_dir, sizeof g_dir, "/tmp/qw_viewer_test_%d", (int)getpid());
  mkdir(g_dir, 0755);
  return 0;
}

static int teardown(void** state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

static void run_page_decimates(void** state) {
  (void)state;
  char err[512] = "";
  series(7001, 0);
  put("summary.json", "{\"scenario\": \"hover\", \"divergence\": {\"reason\": \"</script>\"}}");
  put("scenario.cfg", "vehicle = {\n  arm = 0.3;\n  layout = \"x\";\n};\n");
  assert_int_equal(qwp_viewer_run_page(g_dir, err, sizeof err), 0);
  char* page = slurp(QWP_VIEWER_PAGE);
  assert_non_null(page);
  // every 3rd row of 7001 and the last: 2334 + 1; the tag inside the JSON is escaped
  assert_non_null(strstr(page, "{\"stride\":3,\"rows\":7001,"));
  assert_null(strstr(page, "\"</script>\""));
  assert_non_null(strstr(page, "<\\/script>"));
  // the X quad's rotors at (+-d/sqrt 2, +-d/sqrt 2), body FRD, from the compiled scenario.cfg
  char veh[256];
  double a = 0.3 / sqrt(2.0);
  snprintf(veh, sizeof veh, "{\"arm_m\":0.3,\"rotors\":[[%.6g,%.6g,1.0],[%.6g,%.6g,1.0],"
           "[%.6g,%.6g,-1.0],[%.6g,%.6g,-1.0]]}", a, a, -a, -a, a, -a, -a, a);
  assert_non_null(strstr(page, veh));
  const char* t = strstr(page, "\"data\":[[");
  assert_non_null(t);
  int commas = 0;
  for (t += 9; *t != ']'; t++) commas += *t == ',';
  assert_int_equal(commas + 1, 2334 + 1);
  free(page);
}

static void run_page_bad_input(void** state) {
  (void)state;
  char err[512] = "";
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -f %s/*", g_dir);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(qwp_viewer_run_page(g_dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "timeseries.csv"));
  series(10, 4);  // data row 4 is line 5
  assert_int_equal(qwp_viewer_run_page(g_dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "timeseries.csv:5: 28 fields, the header has 29"));
  put("timeseries.csv", "t_s,x_m\n0,1\n");
  assert_int_equal(qwp_viewer_run_page(g_dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "timeseries.csv:1: no column y_m"));
  put("timeseries.csv", "t_s,x_m,y_m,z_m,x_cmd_m,y_cmd_m,z_cmd_m,roll_deg,pitch_deg,yaw_deg,"
                        "roll_cmd_deg,pitch_cmd_deg,yaw_cmd_deg,omega1_radps,omega2_radps,"
                        "omega3_radps,omega4_radps,shear_x_mps,shear_y_mps,shear_z_mps,"
                        "gust_x_mps,gust_y_mps,gust_z_mps,turb_x_mps,turb_y_mps,turb_z_mps,"
                        "wind_x_mps,wind_y_mps,wind_z_mps\n"
                        "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,"
                        "25,26,27,x28\n");
  assert_int_equal(qwp_viewer_run_page(g_dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "timeseries.csv:2: column wind_z_mps is not a number"));
  char* page = slurp(QWP_VIEWER_PAGE);
  assert_null(page);  // nothing half-written left behind
}

static void campaign_page(void** state) {
  (void)state;
  char err[512] = "";
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -f %s/*", g_dir);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(qwp_viewer_is_campaign(g_dir), 0);
  put("aggregate.csv", "point,aero.case,runs,diverged_share,max_position_error_m_mean\n"
                       "0,drag,4,0,0.5\n1,both,4,0.25,\n");
  assert_int_equal(qwp_viewer_is_campaign(g_dir), 0);  // no campaign.json yet
  put("campaign.json", "{\"campaign\": \"t\", \"sweep\": [{\"key\": \"aero.case\"}]}");
  assert_int_equal(qwp_viewer_is_campaign(g_dir), 1);
  assert_int_equal(qwp_viewer_campaign_page(g_dir, "9.9", err, sizeof err), 0);
  char* page = slurp("report.html");
  assert_non_null(page);
  assert_non_null(strstr(page, "[\"drag\",\"both\"]"));
  assert_non_null(strstr(page, "[0.5,null]"));
  free(page);
  put("aggregate.csv", "point,aero.case\n0\n");
  assert_int_equal(qwp_viewer_campaign_page(g_dir, "9.9", err, sizeof err), -1);
  assert_non_null(strstr(err, "aggregate.csv:2: 1 fields, the header has 2"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(run_page_decimates),
      cmocka_unit_test(run_page_bad_input),
      cmocka_unit_test(campaign_page),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
