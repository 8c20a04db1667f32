// Sample run folders: a short flight written by the io library (qwio_run:
// timeseries.csv, summary.json and scenario.cfg of docs/output.md), and a
// study folder of eight of them with its paper table.
#include "sample.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/io.h"
#include "qwio_util.h"

int qwp_sample_run(const char* dir, const char* scenario, const char* aero_case,
                   double duration, uint64_t seed, char* err, size_t err_sz) {
  qw_model m = qw_model_default();
  if (strcmp(scenario, "track") == 0) qw_scenario_set_track(&m);
  else if (strcmp(scenario, "hover") != 0) {
    snprintf(err, err_sz, "unknown scenario %s", scenario);
    return -1;
  }
  if (qw_aero_set_case(&m.aero, aero_case) != 0) {
    snprintf(err, err_sz, "unknown case %s", aero_case);
    return -1;
  }
  m.scenario.duration = duration;
  if (m.scenario.stats_t0 >= duration) m.scenario.stats_t0 = duration / 2.0;
  char key[64];
  if (qw_model_compile(&m, key, sizeof key, err, err_sz) != 0) return -1;
  qwio_result r;
  return qwio_run(&m, seed, dir, &r, err, err_sz);
}

// ---------------------------------------------------------------- study

// one number of a summary.json, by dotted path; NaN if it has none
static double json_num(const json_t* js, const char* path) {
  double v;
  return qwio_json_number(js, path, &v) == 0 ? v : NAN;
}

int qwp_sample_study(const char* dir, double duration, uint64_t seed, char* err, size_t err_sz) {
  static const char* const scn[2] = {"hover", "track"};
  static const char* const cases[4] = {"none", "flapping", "drag", "both"};
  if (qwio_mkdir_p(dir, NULL, 0) != 0) {
    snprintf(err, err_sz, "cannot create %s", dir);
    return -1;
  }
  char path[4096], csv[4096], md[4096];
  snprintf(csv, sizeof csv, "%s/paper_table.csv", dir);
  snprintf(md, sizeof md, "%s/paper_table.md", dir);
  FILE* fc = fopen(csv, "w");
  FILE* fm = fopen(md, "w");
  if (!fc || !fm) {
    snprintf(err, err_sz, "cannot write the paper table in %s", dir);
    if (fc) fclose(fc);
    if (fm) fclose(fm);
    return -1;
  }
  fprintf(fc, "scenario,case,pos_std_x_m,pos_std_y_m,pos_std_z_m,pitch_std_deg,roll_std_deg,"
              "max_err_m,paper_pos_std_x_m,paper_pos_std_y_m,paper_pos_std_z_m,paper_pitch_std_deg\n");
  fprintf(fm, "| scenario | case | std x m | std y m | std z m | pitch std deg | roll std deg | max err m | paper x | paper y | paper z | paper pitch |\n");
  fprintf(fm, "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int rc = 0;
  for (int s = 0; s < 2 && rc == 0; s++)
    for (int c = 0; c < 4 && rc == 0; c++) {
      snprintf(path, sizeof path, "%s/%s/%s", dir, scn[s], cases[c]);
      if (qwp_sample_run(path, scn[s], cases[c], duration, seed, err, err_sz) != 0) {
        rc = -1;
        break;
      }
      snprintf(path, sizeof path, "%s/%s/%s/summary.json", dir, scn[s], cases[c]);
      json_t* js = qwio_json_load(path, err, err_sz);
      if (!js) {
        rc = -1;
        break;
      }
      double v[6] = {json_num(js, "position_std_m.x"), json_num(js, "position_std_m.y"),
                     json_num(js, "position_std_m.z"), json_num(js, "attitude_std_deg.pitch"),
                     json_num(js, "attitude_std_deg.roll"), json_num(js, "max_position_error_m")};
      json_decref(js);
      int paper = s == 0 && c == 3;
      const char* pv = paper ? "0.0241,0.0508,0.0011,0.4842" : ",,,";
      fprintf(fc, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", scn[s], cases[c], v[0], v[1], v[2],
              v[3], v[4], v[5], pv);
      fprintf(fm, "| %s | %s | %.6g | %.6g | %.6g | %.6g | %.6g | %.6g | %s |\n", scn[s], cases[c],
              v[0], v[1], v[2], v[3], v[4], v[5],
              paper ? "0.0241 | 0.0508 | 0.0011 | 0.4842" : " |  |  | ");
    }
  int bad = ferror(fc) || ferror(fm);
  if (fclose(fc) != 0) bad = 1;
  if (fclose(fm) != 0) bad = 1;
  if (rc == 0 && bad) {
    snprintf(err, err_sz, "write error on the paper table in %s", dir);
    rc = -1;
  }
  return rc;
}
