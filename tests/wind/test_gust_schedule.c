// A schedule of three 1-cosine gusts: the paper's (time domain, never ends), one with a
// hold and a fall (time domain, 3-D direction, negative peak), and one in the distance
// domain (MIL: x = distance flown through the air), against the closed forms at every
// step; the timing at start, peak, hold and end; the distance accumulated from V.
#include "wind_test.h"

// (Vm/2)(1 - cos(pi x / r)) rising over r, held for `hold`, falling over `fall` (0: never)
static double shape(double vm, double r, double hold, double fall, double x) {
  if (x < 0.0) return 0.0;
  if (x <= r) return 0.5 * vm * (1.0 - cos(WT_PI * x / r));
  if (fall <= 0.0 || x <= r + hold) return vm;
  double y = x - r - hold;
  if (y >= fall) return 0.0;
  return 0.5 * vm * (1.0 + cos(WT_PI * y / fall));
}

static void dir(double az_deg, double el_deg, double out[3]) {
  double az = az_deg * WT_DEG, el = el_deg * WT_DEG;
  out[0] = cos(el) * cos(az);
  out[1] = cos(el) * sin(az);
  out[2] = -sin(el);
}

static const char* const schedule[] = {
    // 1: the paper's gust (defaults: 10 s, t_m 3 s, 5 m/s, north)
    // 2: from 20 s, rise 1.5 s, hold 2 s, fall 2.5 s, -2 m/s toward east and 30 deg up
    "wind.gust2.enabled=true", "wind.gust2.t_start=20", "wind.gust2.t_peak=1.5",
    "wind.gust2.v_peak=-2", "wind.gust2.azimuth=90", "wind.gust2.elevation=30",
    "wind.gust2.hold=2", "wind.gust2.decay=2.5",
    // 3: from 25.0004 s (inside a step), over 30 m flown, hold 10 m, fall 20 m, 3 m/s
    // toward 200 deg, 10 deg down
    "wind.gust3.enabled=true", "wind.gust3.form=distance", "wind.gust3.t_start=25.0004",
    "wind.gust3.d_m=30", "wind.gust3.v_peak=3", "wind.gust3.azimuth=200",
    "wind.gust3.elevation=-10", "wind.gust3.hold=10", "wind.gust3.decay=20",
    "wind.shear.enabled=false", "wind.turbulence.enabled=false",
    // V of the distance gust: fixed 6 m/s
    "wind.turbulence.speed=fixed", "wind.turbulence.v_fixed=6", "scenario.duration=60", NULL};

static void test_three_gusts_against_closed_forms(void** st) {
  (void)st;
  qw_model m = wt_model(schedule);
  qw_data* d = wt_data();
  qw_reset(&m, d, 1);
  double d1[3], d2[3], d3[3];
  dir(0.0, 0.0, d1);
  dir(90.0, 30.0, d2);
  dir(200.0, -10.0, d3);
  double pos[3] = {0, 0, -5}, vel[3] = {0, 0, 0};
  double worst = 0.0;
  for (int k = 0; k < 60000; k++) {
    wt_wind_step(&m, d, pos, vel);
    double t = d->time;
    double g1 = shape(5.0, 3.0, 0.0, 0.0, t - 10.0);
    double g2 = shape(-2.0, 1.5, 2.0, 2.5, t - 20.0);
    double g3 = shape(3.0, 30.0, 10.0, 20.0, 6.0 * (t - 25.0004));  // x = V (t - t0)
    for (int i = 0; i < 3; i++) {
      double want = g1 * d1[i] + g2 * d2[i] + g3 * d3[i];
      double e = fabs(d->wind.gust[i] - want);
      if (e > worst) worst = e;
      wt_near(d->wind.gust[i], want, 1e-9);
      wt_near(d->wind.total[i], want, 1e-9);
    }
  }
  printf("  three gusts: worst |gust - closed form| %.3g m/s over 60 s\n", worst);
  free(d);
}

// the timing: zero before each start, the peak at start + rise, held, zero at the end
static void test_gust_timing(void** st) {
  (void)st;
  qw_model m = wt_model(schedule);
  const qw_gust* g2 = &m.wind.gusts[1];
  assert_true(qw_gust_shape(g2, 19.9999 - g2->t_start) == 0.0);
  wt_near(qw_gust_shape(g2, 20.75 - g2->t_start), -1.0, 1e-12);  // half the peak at half the rise
  wt_near(qw_gust_shape(g2, 21.5 - g2->t_start), -2.0, 1e-12);
  assert_true(qw_gust_shape(g2, 22.7 - g2->t_start) == -2.0);      // hold
  assert_true(qw_gust_shape(g2, 23.5 - g2->t_start) == -2.0);
  wt_near(qw_gust_shape(g2, 23.5 + 1.25 - g2->t_start), -1.0, 1e-12);
  assert_true(qw_gust_shape(g2, 26.0 - g2->t_start) == 0.0);       // ended
  assert_true(qw_gust_shape(g2, 100.0 - g2->t_start) == 0.0);
  // continuous at the corners
  const double knots[4] = {20.0, 21.5, 23.5, 26.0};
  for (int k = 0; k < 4; k++)
    wt_near(qw_gust_shape(g2, knots[k] - 1e-9 - g2->t_start), qw_gust_shape(g2, knots[k] + 1e-9 - g2->t_start), 1e-8);
  // the paper's gust has no end
  assert_true(qw_gust_shape(&m.wind.gust, 1e6 - m.wind.gust.t_start) == 5.0);
  // the distance form: the shape in metres
  const qw_gust* g3 = &m.wind.gusts[2];
  wt_near(qw_gust_shape(g3, 15.0), 1.5, 1e-12);
  assert_true(qw_gust_shape(g3, 35.0) == 3.0);
  wt_near(qw_gust_shape(g3, 50.0), 1.5, 1e-12);
  assert_true(qw_gust_shape(g3, 60.0) == 0.0);
}

// distance through the air from the relative speed: flying north at 15 m/s into a
// distance gust blowing east, x grows by V dt with V = |V_e - mean wind| at each step's
// start; the gust is the shape at that x
static void test_distance_from_relative_speed(void** st) {
  (void)st;
  const char* sets[] = {"wind.gust.enabled=false", "wind.shear.enabled=false",
                        "wind.turbulence.enabled=false", "wind.gust2.enabled=true",
                        "wind.gust2.form=distance", "wind.gust2.t_start=1",
                        "wind.gust2.d_m=40", "wind.gust2.v_peak=8", "wind.gust2.azimuth=90",
                        NULL};
  qw_model m = wt_model(sets);
  qw_data* d = wt_data();
  qw_reset(&m, d, 1);
  double x = 0.0, vel[3] = {15.0, 0.0, 0.0};
  for (int k = 0; k < 6000; k++) {
    double pos[3] = {15.0 * k * m.scenario.dt, 0.0, -5.0};
    double g = d->wind.gust[1];  // the gust at the step's start
    double v = sqrt(15.0 * 15.0 + g * g);
    wt_wind_step(&m, d, pos, vel);
    if (d->time > 1.0 + 1e-12) x += v * m.scenario.dt;
    wt_near(d->wind_state.gust_dist[1], x, 1e-9 * (1.0 + x));
    wt_near(d->wind.gust[1], shape(8.0, 40.0, 0.0, 0.0, x), 1e-9);
    wt_near(d->wind.gust[0], 0.0, 1e-15);
  }
  // 5 s flown at 15..17 m/s: past the rise, at the peak
  assert_true(x > 75.0 && x < 86.0);
  wt_near(d->wind.gust[1], 8.0, 0.0);
  free(d);
}

// bad schedules: a zero rise, a negative hold, an elevation past 90 degrees
static void test_gust_bad_input(void** st) {
  (void)st;
  char key[96], err[256];
  const char* a[] = {"wind.gust2.enabled=true", "wind.gust2.t_peak=0", NULL};
  assert_int_equal(wt_compile(a, key, err), -1);
  assert_string_equal(key, "wind.gust2.t_peak");
  const char* b[] = {"wind.gust3.enabled=true", "wind.gust3.form=distance", "wind.gust3.d_m=0",
                     NULL};
  assert_int_equal(wt_compile(b, key, err), -1);
  assert_string_equal(key, "wind.gust3.d_m");
  const char* c[] = {"wind.gust.t_peak=0", NULL};
  assert_int_equal(wt_compile(c, key, err), -1);
  assert_string_equal(key, "wind.gust.t_peak");
  const char* e[] = {"wind.gust8.hold=-1", NULL};
  assert_int_equal(wt_compile(e, key, err), -1);
  assert_string_equal(key, "wind.gust8.hold");
  const char* f[] = {"wind.gust4.elevation=95", NULL};
  assert_int_equal(wt_compile(f, key, err), -1);
  assert_string_equal(key, "wind.gust4.elevation");
  printf("  e.g. %s\n", err);
}

// the pipeline's two views agree: the wind an integrator stage takes at the step's end
// (qw_wind_stage: mean wind + the held turbulence and distance gust) equals the sample
// (qw_wind_eval) at the same time and point, once turbulence and the distance gust run
static void test_stage_equals_sample(void** st) {
  (void)st;
  const char* sets[] = {"wind.shear.t_start=0", "wind.gust.t_start=0.5",
                        "wind.turbulence.model=von-karman", "wind.turbulence.t_start=1",
                        "wind.gust2.enabled=true", "wind.gust2.form=distance",
                        "wind.gust2.t_start=1.5", "wind.gust2.d_m=8", "wind.gust2.v_peak=2",
                        "wind.gust2.azimuth=60", NULL};
  qw_model m = wt_model(sets);
  qw_data* d = wt_data();
  qw_reset(&m, d, 3);
  double pos[3] = {0.0, 0.0, -7.0}, vel[3] = {2.0, -1.0, 0.0};
  double turb_max = 0.0, dist_max = 0.0;
  for (int k = 0; k < 4000; k++) {
    wt_wind_step(&m, d, pos, vel);
    double w[3];
    qw_wind_stage(&m, d, d->time, pos, w);
    for (int i = 0; i < 3; i++) wt_near(w[i], d->wind.total[i], 1e-12);
    if (fabs(d->wind.turb[0]) > turb_max) turb_max = fabs(d->wind.turb[0]);
    if (d->wind_state.gust_dist[1] > dist_max) dist_max = d->wind_state.gust_dist[1];
  }
  assert_true(d->wind_state.held_live);
  assert_true(turb_max > 0.05);  // the turbulence took part
  assert_true(dist_max > 8.0);  // and the distance gust reached its peak
  free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_three_gusts_against_closed_forms),
      cmocka_unit_test(test_gust_timing),
      cmocka_unit_test(test_distance_from_relative_speed),
      cmocka_unit_test(test_gust_bad_input),
      cmocka_unit_test(test_stage_equals_sample),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
