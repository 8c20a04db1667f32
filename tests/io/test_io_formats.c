// The io library's file formats: the JSON writer and reader over jansson, the CSV
// reader, and the tables of timeseries.csv and summary.json.
// test_io_formats WORK_DIR
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "quadwind/io.h"
#include "qwio_util.h"

static const char* g_dir = "io_work";

static void path_of(char* p, size_t sz, const char* name) { snprintf(p, sz, "%s/%s", g_dir, name); }

static void write_file(const char* name, const char* text) {
  char p[512];
  path_of(p, sizeof p, name);
  FILE* f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

// what fn writes, as text (caller frees)
static char* written(void (*fn)(qwio_json_out*), int* rc) {
  char* buf = NULL;
  size_t len = 0;
  FILE* f = open_memstream(&buf, &len);
  assert_non_null(f);
  qwio_json_out o;
  qwio_json_begin(&o, f);
  fn(&o);
  *rc = qwio_json_end(&o);
  fclose(f);
  return buf;
}

// ---------------------------------------------------------------- writing

static void nested(qwio_json_out* o) {
  qwio_json_open(o, NULL, '{', 1);
  qwio_json_str(o, "name", "a\"b\\c\n\x01</script>");
  qwio_json_num(o, "nan", NAN, 9);
  qwio_json_num(o, "inf", -INFINITY, 9);
  qwio_json_num(o, "minus_zero", -0.0, 9);
  qwio_json_num(o, "nine", 0.1234567890123, 9);
  qwio_json_num(o, "tenth", 0.1, 0);
  qwio_json_num(o, "ten", 10.0, 0);
  qwio_json_num(o, "seventh", 1.0 / 7.0, 0);
  qwio_json_u64(o, "seed", UINT64_MAX);
  qwio_json_u64(o, "small", 42);
  qwio_json_put(o, "mixed", json_pack("[f,f,{s:f}]", 0.1, 1.0 / 3.0, "q", 2.5), 0);
  qwio_json_open(o, "xyz", '{', 0);
  qwio_json_num(o, "x", 1.5, 9);
  qwio_json_open(o, "inner", '[', 1);  // inside a one-line object: stays on the line
  qwio_json_int(o, NULL, 1);
  qwio_json_bool(o, NULL, 0);
  qwio_json_close(o);
  qwio_json_close(o);
  qwio_json_open(o, "list", '[', 1);
  qwio_json_str(o, NULL, "\xff not UTF-8");
  qwio_json_close(o);
  qwio_json_open(o, "empty", '{', 1);
  qwio_json_close(o);
  qwio_json_close(o);
}

static void test_writer_layout(void** state) {
  (void)state;
  int rc;
  char* s = written(nested, &rc);
  assert_int_equal(rc, 0);
  const char* want =
      "{\n"
      "  \"name\": \"a\\\"b\\\\c\\n\\u0001</script>\",\n"
      "  \"nan\": null,\n"
      "  \"inf\": null,\n"
      "  \"minus_zero\": 0.0,\n"
      "  \"nine\": 0.123456789,\n"
      "  \"tenth\": 0.1,\n"
      "  \"ten\": 10.0,\n"
      "  \"seventh\": 0.14285714285714285,\n"
      "  \"seed\": 18446744073709551615,\n"
      "  \"small\": 42,\n"
      "  \"mixed\": [0.1, 0.3333333333333333, {\"q\": 2.5}],\n"
      "  \"xyz\": {\"x\": 1.5, \"inner\": [1, false]},\n"
      "  \"list\": [\n"
      "    \"? not UTF-8\"\n"
      "  ],\n"
      "  \"empty\": {}\n"
      "}\n";
  assert_string_equal(s, want);
  // and jansson reads it back: the shortest digits are the same double
  json_error_t e;
  json_t* j = json_loads(s, JSON_DECODE_INT_AS_REAL, &e);
  assert_non_null(j);
  assert_true(json_real_value(json_object_get(j, "seventh")) == 1.0 / 7.0);
  assert_true(json_is_null(json_object_get(j, "nan")));
  json_decref(j);
  free(s);
}

static void unbalanced(qwio_json_out* o) {
  qwio_json_open(o, NULL, '{', 1);
  qwio_json_int(o, "a", 1);
}

static void two_values(qwio_json_out* o) {
  qwio_json_int(o, NULL, 1);
  qwio_json_int(o, NULL, 2);
}

static void test_writer_refuses(void** state) {
  (void)state;
  int rc;
  free(written(unbalanced, &rc));
  assert_int_equal(rc, -1);  // a container left open
  free(written(two_values, &rc));
  assert_int_equal(rc, -1);  // two values at the top
}

// an object with a list of three items written in one go, or in three writers
static void whole(qwio_json_out* o) {
  qwio_json_open(o, NULL, '{', 1);
  qwio_json_int(o, "n", 3);
  qwio_json_open(o, "items", '[', 1);
  for (int i = 0; i < 3; i++) {
    qwio_json_open(o, NULL, '{', 0);
    qwio_json_int(o, "i", i);
    qwio_json_close(o);
  }
  qwio_json_close(o);
  qwio_json_close(o);
}

static void test_writer_resume(void** state) {
  (void)state;
  int rc;
  char* one = written(whole, &rc);
  assert_int_equal(rc, 0);
  char* buf = NULL;
  size_t len = 0;
  FILE* f = open_memstream(&buf, &len);
  qwio_json_out o;
  qwio_json_begin(&o, f);
  qwio_json_open(&o, NULL, '{', 1);
  qwio_json_int(&o, "n", 3);
  qwio_json_open(&o, "items", '[', 1);  // left open, as aggregate.json.part is
  for (int i = 0; i < 3; i++) {
    qwio_json_resume(&o, f, "{[", i);
    qwio_json_open(&o, NULL, '{', 0);
    qwio_json_int(&o, "i", i);
    qwio_json_close(&o);
  }
  qwio_json_resume(&o, f, "{[", 3);
  qwio_json_close(&o);
  qwio_json_close(&o);
  assert_int_equal(qwio_json_end(&o), 0);
  fclose(f);
  assert_string_equal(buf, one);
  free(buf);
  free(one);
}

// ---------------------------------------------------------------- reading

static void test_reader(void** state) {
  (void)state;
  write_file("r.json", "{\"a\": 1, \"s\": \"x\\\"y\", \"o\": {\"x\": -2.5e-3, \"arr\": [1, {\"q\": 2}]},"
                       " \"n\": null, \"w\": [20.0, 60.0], \"last\": true, \"seed\": 1}\n");
  char p[512], t[64], err[512];
  path_of(p, sizeof p, "r.json");
  json_t* js = qwio_json_load(p, err, sizeof err);
  assert_non_null(js);
  double v;
  assert_int_equal(qwio_json_number(js, "a", &v), 0);
  assert_true(v == 1.0);
  assert_int_equal(qwio_json_number(js, "o.x", &v), 0);
  assert_true(v == -2.5e-3);
  assert_int_equal(qwio_json_text(js, "o.x", t, sizeof t), 0);
  assert_string_equal(t, "-0.0025");
  assert_int_equal(qwio_json_string(js, "s", t, sizeof t), 0);
  assert_string_equal(t, "x\"y");
  assert_int_equal(qwio_json_text(js, "w", t, sizeof t), 0);
  assert_string_equal(t, "[20.0, 60.0]");
  assert_int_equal(qwio_json_text(js, "last", t, sizeof t), 0);
  assert_string_equal(t, "true");
  assert_int_equal(qwio_json_text(js, "seed", t, sizeof t), 0);
  assert_string_equal(t, "1");
  assert_int_equal(qwio_json_number(js, "n", &v), -1);
  assert_int_equal(qwio_json_number(js, "missing", &v), -1);
  assert_int_equal(qwio_json_number(js, "o.arr", &v), -1);
  assert_int_equal(qwio_json_number(js, "a.b", &v), -1);
  assert_int_equal(qwio_json_string(js, "a", t, sizeof t), -1);
  json_decref(js);
  // broken: the file and line in the message
  write_file("bad.json", "{\n  \"a\": 1,\n  \"b\": \n}\n");
  path_of(p, sizeof p, "bad.json");
  assert_null(qwio_json_load(p, err, sizeof err));
  char want[600];
  snprintf(want, sizeof want, "%s:4: ", p);
  assert_memory_equal(err, want, strlen(want));
  path_of(p, sizeof p, "missing.json");
  assert_null(qwio_json_load(p, err, sizeof err));
  assert_non_null(strstr(err, "missing.json"));
  // a seed above 2^63 - 1 (jansson's integers): the rest of the file is still read
  write_file("big.json", "{\"seed\": 18446744073709551615, \"x\": 2.5}\n");
  path_of(p, sizeof p, "big.json");
  js = qwio_json_load(p, err, sizeof err);
  assert_non_null(js);
  assert_int_equal(qwio_json_number(js, "x", &v), 0);
  assert_true(v == 2.5);
  assert_int_equal(qwio_json_number(js, "seed", &v), 0);
  assert_true(v == 18446744073709551616.0);
  assert_int_equal(qwio_json_text(js, "seed", t, sizeof t), 0);
  assert_string_equal(t, "1.8446744073709552e19");  // a real's text, not a 9-digit one
  json_decref(js);
}

// ---------------------------------------------------------------- CSV

static void test_csv_table(void** state) {
  (void)state;
  write_file("t.csv", "a,b,\"c,d\"\r\n1,\"x \"\"q\"\" y\",3\n\n4,5\n6,7,8,9\n10,11,12");
  char p[512], err[512];
  path_of(p, sizeof p, "t.csv");
  qwio_csv_table t;
  assert_int_equal(qwio_csv_load(p, 0, &t, err, sizeof err), 0);
  assert_int_equal(t.cols, 3);
  assert_int_equal(t.rows, 4);
  assert_string_equal(qwio_csv_cell(&t, -1, 2), "c,d");
  assert_int_equal(qwio_csv_col(&t, "c,d"), 2);
  assert_int_equal(qwio_csv_col(&t, "z"), -1);
  assert_string_equal(qwio_csv_cell(&t, 0, 1), "x \"q\" y");
  assert_string_equal(qwio_csv_cell(&t, 1, 2), "");  // a short row
  assert_string_equal(qwio_csv_cell(&t, 2, 2), "8");  // a long row's extra field dropped
  assert_string_equal(qwio_csv_cell(&t, 3, 0), "10");  // a last line without its line end
  assert_int_equal(qwio_csv_line(&t, 1), 4);  // after the blank line
  assert_string_equal(qwio_csv_cell(&t, 9, 0), "");
  qwio_csv_free(&t);
  // a file being written: its cut last line is no row
  assert_int_equal(qwio_csv_load(p, QWIO_CSV_DROP_CUT, &t, err, sizeof err), 0);
  assert_int_equal(t.rows, 3);
  qwio_csv_free(&t);
  // every row the header's length, or the line that is not
  assert_int_equal(qwio_csv_load(p, QWIO_CSV_EXACT, &t, err, sizeof err), -1);
  char want[600];
  snprintf(want, sizeof want, "%s:4: 2 fields, the header has 3", p);
  assert_string_equal(err, want);
  write_file("empty.csv", "\n\n");
  path_of(p, sizeof p, "empty.csv");
  assert_int_equal(qwio_csv_load(p, 0, &t, err, sizeof err), -1);
  assert_non_null(strstr(err, "empty"));
  assert_int_equal(qwio_csv_load(g_dir, 0, &t, err, sizeof err), -1);
  assert_non_null(strstr(err, "is a directory, not a file"));
}

static void test_csv_rows(void** state) {
  (void)state;
  write_file("s.csv", "t_s,x_m\n0.0,1\n\n0.5,\"2,5\"\n1.0,3");
  char p[512], err[512];
  path_of(p, sizeof p, "s.csv");
  qwio_csv_reader r;
  assert_int_equal(qwio_csv_open(&r, p, err, sizeof err), 0);
  long lines[4];
  int64_t offs[4];
  int whole[4], n = 0;
  char last[4][16];
  while (qwio_csv_next(&r, err, sizeof err) == 1 && n < 4) {
    lines[n] = r.row.line;
    offs[n] = r.row.offset;
    whole[n] = r.row.whole;
    assert_int_equal(r.row.n, 2);
    snprintf(last[n], sizeof last[n], "%s", r.row.f[1]);
    n++;
  }
  assert_int_equal(n, 4);
  assert_int_equal(lines[0], 1);
  assert_int_equal(lines[2], 4);
  assert_int_equal(offs[1], 8);
  assert_string_equal(last[2], "2,5");
  assert_int_equal(whole[2], 1);
  assert_int_equal(whole[3], 0);
  // back to the second data row
  assert_int_equal(qwio_csv_seek(&r, offs[2], lines[2]), 0);
  assert_int_equal(qwio_csv_next(&r, err, sizeof err), 1);
  assert_int_equal(r.row.line, 4);
  assert_string_equal(r.row.f[0], "0.5");
  qwio_csv_close(&r);
  double v;
  assert_int_equal(qwio_csv_number("", &v), 0);
  assert_true(isnan(v));
  assert_int_equal(qwio_csv_number("1e-3", &v), 0);
  assert_true(v == 1e-3);
  assert_int_equal(qwio_csv_number("1e999", &v), -1);
  assert_int_equal(qwio_csv_number("2x", &v), -1);
  path_of(p, sizeof p, "missing.csv");
  assert_int_equal(qwio_csv_open(&r, p, err, sizeof err), -1);
  assert_non_null(strstr(err, "cannot read the file"));
}

// ---------------------------------------------------------------- the tables

static void test_series_table(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  char err[512];
  assert_int_equal(qwio_apply_set("vehicle.layout=hex", &m, NULL, err, sizeof err), 0);
  assert_int_equal(qwio_compile(&m, NULL, err, sizeof err), 0);
  assert_int_equal(m.derived.n_rotor, 6);
  assert_int_equal(qwio_series_cols(&m), QWIO_SERIES_FIXED + 6);
  char b[64];
  // every fixed column at its index, the rotors before x_cmd_m
  for (int id = 0; id < QWIO_SERIES_FIXED; id++) {
    int i = qwio_series_index(&m, id);
    assert_string_equal(qwio_series_name(&m, i, b, sizeof b), qwio_series_col_name(id));
  }
  assert_string_equal(qwio_series_name(&m, QWIO_COL_X_CMD, b, sizeof b), "omega1_radps");
  assert_string_equal(qwio_series_name(&m, QWIO_COL_X_CMD + 5, b, sizeof b), "omega6_radps");
  assert_string_equal(qwio_series_col_name(QWIO_COL_T), "t_s");
  assert_string_equal(qwio_series_col_name(QWIO_COL_DRAG_MZ), "drag_mz_Nm");
  assert_null(qwio_series_col_name(QWIO_SERIES_FIXED));
  assert_null(qwio_series_name(&m, qwio_series_cols(&m), b, sizeof b));
  assert_int_equal(qwio_series_index(&m, -1), -1);
}

// a run that ends before the statistics window: no samples, every statistic NaN
static void test_summary_table(void** state) {
  (void)state;
  qw_model m = qw_model_default();
  char err[512];
  assert_int_equal(qwio_apply_set("scenario.max_tilt=0.5", &m, NULL, err, sizeof err), 0);
  assert_int_equal(qwio_apply_set("wind.gust.v_peak=40", &m, NULL, err, sizeof err), 0);
  assert_int_equal(qwio_apply_set("wind.gust.t_start=1", &m, NULL, err, sizeof err), 0);
  assert_int_equal(qwio_compile(&m, NULL, err, sizeof err), 0);
  qwio_result r;
  assert_int_equal(qwio_run(&m, 7, g_dir, &r, err, sizeof err), 0);
  assert_int_equal(r.diverged, QW_DIV_TILT);
  assert_true(r.t_end < m.scenario.stats_t0);
  qwio_summary_field f[QWIO_SUMMARY_FIELDS];
  assert_int_equal(qwio_summary(&m, 7, &r, f), QWIO_SUMMARY_FIELDS);
  assert_int_equal(f[QWIO_SUMMARY_SAMPLES].count, 0);
  for (int i = 0; i < 3; i++) {
    assert_true(isnan(f[QWIO_SUMMARY_POS_STD].v[i]));
    assert_true(isnan(f[QWIO_SUMMARY_ATT_STD].v[i]));
    assert_true(isnan(f[QWIO_SUMMARY_POS_MEAN].v[i]));
  }
  assert_string_equal(f[QWIO_SUMMARY_ATT_STD].sub[2], "yaw");
  assert_int_equal(f[QWIO_SUMMARY_DIVERGENCE].count, QW_DIV_TILT);
  // summary.json: the table's fields, in its order, the statistics null
  char p[512];
  path_of(p, sizeof p, "summary.json");
  json_t* js = qwio_json_load(p, err, sizeof err);
  assert_non_null(js);
  assert_int_equal(json_object_size(js), QWIO_SUMMARY_FIELDS);
  const char* key;
  json_t* v;
  int i = 0;
  json_object_foreach(js, key, v) assert_string_equal(key, f[i++].name);
  static const char* const nulls[] = {"position_std_m.x", "position_std_m.z", "attitude_std_deg.roll",
                                      "attitude_std_deg.yaw", "position_mean_error_m.y",
                                      "max_position_error_m"};
  for (size_t k = 0; k < sizeof nulls / sizeof nulls[0]; k++)
    assert_true(json_is_null(qwio_json_at(js, nulls[k])));
  char t[64];
  assert_int_equal(qwio_json_string(js, "divergence.code", t, sizeof t), 0);
  assert_string_equal(t, "tilt");
  assert_int_equal(qw_divergence_parse(t), QW_DIV_TILT);
  assert_int_equal(qwio_json_text(js, "window_s", t, sizeof t), 0);
  assert_string_equal(t, "[null, null]");
  json_decref(js);
}

int main(int argc, char** argv) {
  if (argc > 1) g_dir = argv[1];
  if (mkdir(g_dir, 0777) != 0 && errno != EEXIST) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_writer_layout), cmocka_unit_test(test_writer_refuses),
      cmocka_unit_test(test_writer_resume), cmocka_unit_test(test_reader),
      cmocka_unit_test(test_csv_table),     cmocka_unit_test(test_csv_rows),
      cmocka_unit_test(test_series_table),  cmocka_unit_test(test_summary_table),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
