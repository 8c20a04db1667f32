// sitl/apsense.c and the motor map (cmocka): the ISA barometer against the standard's
// table, its noise and drift against their keys, the earth field turned with the vehicle,
// the GPS's latency in frames and its noise, the tangent plane against WGS-84's radii, the
// frames each fix and baro sample is due; the motor tables against the vehicles.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sitl_internal.h"

#define PI 3.14159265358979323846

static void test_isa(void** st) {
  (void)st;
  // ISO 2533's troposphere: 101325 Pa at 0 m, 89874.6 Pa at 1000 m, 54019.9 Pa at 5000 m
  assert_true(fabs(qws_isa_pressure(0.0) - 101325.0) < 1e-9);
  assert_true(fabs(qws_isa_pressure(1000.0) - 89874.6) < 0.5);
  assert_true(fabs(qws_isa_pressure(5000.0) - 54019.9) < 0.5);
  assert_true(fabs(qws_isa_temperature(1000.0) - 281.65) < 1e-9);
  for (double h = -400; h < 11000; h += 731)
    assert_true(fabs(qws_isa_altitude(qws_isa_pressure(h)) - h) < 1e-6);
}

static void test_geodetic(void** st) {
  (void)st;
  qws_config c = qws_config_default();
  double lat, lon, alt, p[3] = {0, 0, -5};
  qws_geodetic(&c, p, &lat, &lon, &alt);
  assert_true(lat == c.home[0] && lon == c.home[1] && alt == c.home[2] + 5.0);
  // 1 km north and east at 47.4 deg: the meridian and prime-vertical radii of WGS-84
  double q[3] = {1000, 1000, 0};
  qws_geodetic(&c, q, &lat, &lon, &alt);
  double phi = c.home[0] * PI / 180, w = sqrt(1 - 6.69437999014e-3 * sin(phi) * sin(phi));
  double rn = 6378137.0 * (1 - 6.69437999014e-3) / (w * w * w), re = 6378137.0 / w;
  assert_true(fabs((lat - c.home[0]) * PI / 180 * (rn + 488) - 1000) < 1e-6);
  assert_true(fabs((lon - c.home[1]) * PI / 180 * (re + 488) * cos(phi) - 1000) < 1e-6);
  assert_true(fabs(rn - 6370064.3) < 1 && fabs(re - 6389735.4) < 1);  // the radii at 47.4 deg
}

// a model at rest at 5 m, compiled, and its data
static void rest(qw_model* m, qw_data* d) {
  *m = qw_model_default();
  char k[96], e[256];
  assert_int_equal(qw_model_compile(m, k, sizeof k, e, sizeof e), 0);
  qw_reset(m, d, 7);
}

static void test_baro_noise_drift(void** st) {
  (void)st;
  qw_model m;
  static qw_data d;
  rest(&m, &d);
  qws_config c = qws_config_default();
  c.baro_noise = 2.0;
  static qws_ap a;
  qws_ap_reset(&a, 7);
  qws_ap_out o;
  double s = 0, s2 = 0, p0 = qws_isa_pressure(493.0);
  const int n = 20000;
  for (int i = 0; i < n; i++) {
    qws_ap_sample(&a, &m, &c, &d, 0.004, &o);
    s += o.pressure - p0;
    s2 += (o.pressure - p0) * (o.pressure - p0);
  }
  double mean = s / n, sd = sqrt(s2 / n - mean * mean);
  assert_true(fabs(mean) < 0.1 && fabs(sd - 2.0) < 0.06);  // 3 % with 20000 samples
  // the drift: the offset's variance after T is drift^2 T (1000 runs of 10 s, noise off)
  c.baro_noise = 0.0;
  c.baro_drift = 0.5;
  double v = 0;
  for (int r = 0; r < 1000; r++) {
    qws_ap_reset(&a, (uint64_t)r + 100);
    for (int i = 0; i < 2500; i++) qws_ap_sample(&a, &m, &c, &d, 0.004, &o);
    v += (o.pressure - p0) * (o.pressure - p0);
  }
  assert_true(fabs(v / 1000 - 0.25 * 10.0) < 0.5);  // 4.5 standard deviations of the estimate
}

static void test_mag_turns(void** st) {
  (void)st;
  qw_model m;
  static qw_data d;
  rest(&m, &d);
  qws_config c = qws_config_default();
  c.mag_noise = 0.0;
  static qws_ap a;
  qws_ap_reset(&a, 1);
  qws_ap_out o;
  qws_ap_sample(&a, &m, &c, &d, 0.004, &o);
  double h = c.mag_strength * cos(c.mag_inclination);
  assert_true(fabs(o.mag[0] - h * cos(c.mag_declination)) < 1e-12);
  assert_true(fabs(o.mag[1] - h * sin(c.mag_declination)) < 1e-12);
  assert_true(fabs(o.mag[2] - c.mag_strength * sin(c.mag_inclination)) < 1e-12);
  // nose east (yaw 90 deg): the field's north is on the body's left (-y)
  qw_quat_from_euler(0, 0, PI / 2, d.body.quat);
  qws_ap_sample(&a, &m, &c, &d, 0.004, &o);
  assert_true(fabs(o.mag[0] - h * sin(c.mag_declination)) < 1e-12);
  assert_true(fabs(o.mag[1] + h * cos(c.mag_declination)) < 1e-12);
}

static void test_gps_latency_rates(void** st) {
  (void)st;
  qw_model m;
  static qw_data d;
  rest(&m, &d);
  qws_config c = qws_config_default();
  c.gps_noise_h = c.gps_noise_v = c.gps_vel_noise = 0.0;
  c.gps_latency = 0.1;  // 25 frames at 250 Hz
  static qws_ap a;
  qws_ap_reset(&a, 1);
  qws_ap_out o;
  int fixes = 0, baros = 0, mags = 0;
  for (int k = 0; k < 500; k++) {
    d.time = k * 0.004;
    d.body.pos[0] = k;  // 1 m a frame north
    qws_ap_sample(&a, &m, &c, &d, 0.004, &o);
    fixes += o.gps_new;
    baros += o.baro_new;
    mags += o.mag_new;
    // the fix reports the state 25 frames before (the first frame's, before the 25th)
    double p[3] = {k >= 25 ? k - 25 : 0, 0, 0}, lat, lon, alt;
    qws_geodetic(&c, p, &lat, &lon, &alt);
    assert_true(fabs(o.lat - lat) < 1e-12);
  }
  assert_int_equal(fixes, 20);  // 10 Hz over 2 s
  assert_int_equal(baros, 100);
  assert_int_equal(mags, 200);
}

static void test_motor_tables(void** st) {
  (void)st;
  const struct { int layout; qws_frame frame; int order[8]; } want[] = {
      {QW_LAYOUT_PLUS, QWS_FRAME_QUAD_PLUS_REV, {2, 4, 1, 3}},
      {QW_LAYOUT_X, QWS_FRAME_QUAD_X, {1, 2, 3, 4}},
      {QW_LAYOUT_HEX, QWS_FRAME_HEX_X, {2, 5, 6, 3, 1, 4}},
      {QW_LAYOUT_OCTO, QWS_FRAME_OCTO_CW_X, {1, 2, 3, 4, 5, 6, 7, 8}},
      {QW_LAYOUT_X8, QWS_FRAME_OCTOQUAD_X, {1, 3, 2, 4, 7, 5, 8, 6}}};
  for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
    qw_model m = qw_model_default();
    m.vehicle.layout = (qw_layout)want[i].layout;
    char k[96], e[256];
    assert_int_equal(qw_model_compile(&m, k, sizeof k, e, sizeof e), 0);
    qws_config c = qws_config_default();
    qws_motors mm;
    assert_int_equal(qws_motors_build(&m, &c, &mm, e, sizeof e), 0);
    assert_int_equal(mm.frame, want[i].frame);
    for (int j = 0; j < mm.n; j++) assert_int_equal(mm.rotor[j] + 1, want[i].order[j]);
    // a table of another rotor count, or of other spins, is refused by name
    c.frame = want[i].layout == QW_LAYOUT_X ? QWS_FRAME_QUAD_PLUS : QWS_FRAME_QUAD_X;
    assert_int_equal(qws_motors_build(&m, &c, &mm, e, sizeof e), -1);
    assert_non_null(strstr(e, "sitl.frame"));
  }
  // the speed of a command: linear in speed, or in thrust
  qw_model m = qw_model_default();
  char k[96], e[256];
  assert_int_equal(qw_model_compile(&m, k, sizeof k, e, sizeof e), 0);
  assert_true(fabs(qws_motor_omega(&m, QWS_CURVE_SPEED, 0, 0.5) - 457.0) < 1e-9);
  assert_true(fabs(qws_motor_omega(&m, QWS_CURVE_THRUST, 0, 0.5) - 914.0 / sqrt(2.0)) < 1e-9);
  assert_true(qws_motor_omega(&m, QWS_CURVE_SPEED, 0, 0.0) == 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_isa),           cmocka_unit_test(test_geodetic),
      cmocka_unit_test(test_baro_noise_drift), cmocka_unit_test(test_mag_turns),
      cmocka_unit_test(test_gps_latency_rates), cmocka_unit_test(test_motor_tables),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
