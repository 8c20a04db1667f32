// The paper's findings, reproduced with the default wind (shear 5 m/s at 6.096 m,
// 5 m/s gust rising over 3 s, Dryden turbulence, all from 10 s, the air moving
// toward north) and seed 1, statistics over the window 20..60 s:
//  1. shear + gust give a steady tilt offset (the mean pitch), only when the
//     airspeed couples into the vehicle (flapping, drag, both), none without;
//  2. turbulence adds jitter: the attitude std rises with turbulence on;
//  3. flapping and drag have comparable effects;
//  4. both together deviate more than either alone;
//  5. in hover the height deviation is far below the horizontal ones.
#include "test_util.h"

enum { NONE, FLAP, DRAG, BOTH };
static const char* const CASES[4] = {"none", "flapping", "drag", "both"};

typedef struct result {
  double pos_std[3], pos_norm;   // m
  double mean[3], std[3];        // roll, pitch, yaw, deg
  double att_std;                // |(roll std, pitch std)|, deg
} result;

static result fly(int track, int aero, int turbulence) {
  qw_model m = qw_model_default();
  if (track) qw_scenario_set_track(&m);
  assert_int_equal(qw_aero_set_case(&m.aero, CASES[aero]), 0);
  if (!turbulence) {
    const char* sets[] = {"wind.turbulence.enabled=false", NULL};
    qwt_apply(&m, sets);
  }
  qwt_compile(&m);
  qw_data d;
  qw_stats st;
  assert_int_equal(qwt_run(&m, 1, &d, &st), QW_OK);
  assert_near(st.t0, 20.0, 1e-9);
  assert_near(st.t1, 60.0, 1e-9);
  result r;
  double s2 = 0.0;
  for (int i = 0; i < 3; i++) {
    r.pos_std[i] = qw_stat_std(&st.pos_err[i]);
    s2 += r.pos_std[i] * r.pos_std[i];
    r.mean[i] = st.euler[i].mean / QWT_DEG;
    r.std[i] = qw_stat_std(&st.euler[i]) / QWT_DEG;
  }
  r.pos_norm = sqrt(s2);
  r.att_std = hypot(r.std[0], r.std[1]);
  print_message("%s %-8s turb %d: pos std (%.5f, %.5f, %.6f) m |%.5f|, mean roll %.3f pitch %.3f "
                "deg, std roll %.4f pitch %.4f deg\n", track ? "track" : "hover", CASES[aero],
                turbulence, r.pos_std[0], r.pos_std[1], r.pos_std[2], r.pos_norm, r.mean[0],
                r.mean[1], r.std[0], r.std[1]);
  return r;
}

static result H[4][2], T[4][2];  // [case][turbulence]

static int setup(void** state) {
  (void)state;
  for (int c = 0; c < 4; c++)
    for (int t = 0; t < 2; t++) {
      H[c][t] = fly(0, c, t);
      T[c][t] = fly(1, c, t);
    }
  return 0;
}

// 1. The wind blows toward north: it pushes the vehicle north, which holds its place
// by tilting its thrust south, i.e. nose up (positive pitch, FRD with yaw 0). The
// mean pitch over the window is > 1 deg with flapping, drag or both (measured 4.0,
// 2.7, 6.6 deg in hover) and ~0 when nothing couples the airspeed in.
static void test_steady_tilt_offset(void** state) {
  (void)state;
  for (int t = 0; t < 2; t++)
    for (int c = FLAP; c <= BOTH; c++) {
      assert_gt(H[c][t].mean[1], 1.0);
      assert_gt(T[c][t].mean[1], 1.0);
      // a north wind needs no roll to hold: |mean roll| well below the pitch offset
      assert_lt(fabs(H[c][t].mean[0]), 0.1 * H[c][t].mean[1]);
    }
  // none: the wind does not act on the vehicle at all
  for (int t = 0; t < 2; t++) {
    assert_lt(fabs(H[NONE][t].mean[1]), 1e-6);
    assert_lt(H[NONE][t].pos_norm, 1e-9);
    assert_lt(fabs(T[NONE][t].mean[1]), 0.2);  // tracking alone (measured 0.05 deg)
  }
  // the flapping and the drag offsets add up when both act (within 10 %)
  for (int t = 0; t < 2; t++) {
    assert_rel(H[BOTH][t].mean[1], H[FLAP][t].mean[1] + H[DRAG][t].mean[1], 0.1);
    assert_gt(H[BOTH][t].mean[1], fmax(H[FLAP][t].mean[1], H[DRAG][t].mean[1]));
  }
}

// 2. Turbulence adds high-frequency jitter: the roll/pitch std with turbulence is well
// above the one without. Hover: without turbulence the window holds a steady state
// (std 0.001..0.003 deg), with it 0.3..0.7 deg: require 10x. Tracking: the sine
// itself makes the attitude move (0.37..0.53 deg without turbulence, 0.54..0.91 deg
// with): require 1.2x.
static void test_turbulence_adds_jitter(void** state) {
  (void)state;
  for (int c = FLAP; c <= BOTH; c++) {
    assert_gt(H[c][1].att_std, 10.0 * H[c][0].att_std);
    assert_gt(T[c][1].att_std, 1.2 * T[c][0].att_std);
    assert_gt(H[c][1].pos_norm, 5.0 * H[c][0].pos_norm);
  }
}

// 3. Flapping and drag are comparable: position std (norm) and the mean pitch offset
// of the two cases within a factor 5 of each other (measured 1.35 and 1.5)
static void test_flapping_and_drag_comparable(void** state) {
  (void)state;
  double rp = H[FLAP][1].pos_norm / H[DRAG][1].pos_norm;
  double ra = H[FLAP][1].mean[1] / H[DRAG][1].mean[1];
  double rs = H[FLAP][1].att_std / H[DRAG][1].att_std;
  print_message("flapping / drag: position std %.3f, pitch offset %.3f, attitude std %.3f\n", rp,
                ra, rs);
  assert_true(rp > 0.2 && rp < 5.0);
  assert_true(ra > 0.2 && ra < 5.0);
  assert_true(rs > 0.2 && rs < 5.0);
}

// 4. Both together deviate more than either alone (position std norm and attitude
// jitter, hover with the full wind)
static void test_both_deviate_most(void** state) {
  (void)state;
  assert_gt(H[BOTH][1].pos_norm, H[FLAP][1].pos_norm);
  assert_gt(H[BOTH][1].pos_norm, H[DRAG][1].pos_norm);
  assert_gt(H[BOTH][1].att_std, H[FLAP][1].att_std);
  assert_gt(H[BOTH][1].att_std, H[DRAG][1].att_std);
  // tracking: the wind adds to the tracking error; the attitude jitter is largest with both
  assert_gt(T[BOTH][1].att_std, T[FLAP][1].att_std);
  assert_gt(T[BOTH][1].att_std, T[DRAG][1].att_std);
}

// 5. Hover: Z deviation far below X and Y (the paper: 0.0011 m against 0.0241, 0.0508
// m). Measured z / min(x, y) = 0.003 .. 0.011. (Not in tracking: there all three axes
// follow a 1 m sine with the same lag, ~0.13 m std each.)
static void test_height_deviation_small(void** state) {
  (void)state;
  for (int c = FLAP; c <= BOTH; c++) {
    const double* s = H[c][1].pos_std;
    assert_lt(s[2], 0.2 * fmin(s[0], s[1]));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_steady_tilt_offset),
      cmocka_unit_test(test_turbulence_adds_jitter),
      cmocka_unit_test(test_flapping_and_drag_comparable),
      cmocka_unit_test(test_both_deviate_most),
      cmocka_unit_test(test_height_deviation_small),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
