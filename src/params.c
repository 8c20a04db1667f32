// Every parameter of qw_model by dotted key: the one table the scenario files,
// --set and campaign sweeps all go through. Ranges here are checked by qw_model_compile.
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "internal.h"

#define OFF(f) offsetof(qw_model, f)
#define INF HUGE_VAL

static const char* const bool_names[] = {"false", "true", NULL};
static const char* const layout_names[] = {"plus", "x", "hex", "octo", "x8", "custom", NULL};
static const char* const spin_names[] = {"ccw", "cw", NULL};
static const char* const integrator_names[] = {"rk4", "euler", "rk4-richardson", NULL};
static const char* const turb_params_names[] = {"explicit", "mil", NULL};
static const char* const turb_severity_names[] = {"custom", "light", "moderate", "severe",
                                                  "shear", NULL};
static const char* const turb_axes_names[] = {"mean-wind", "earth", NULL};
static const char* const shear_profile_names[] = {"log", "power", NULL};
static const char* const gust_form_names[] = {"time", "distance", NULL};
static const char* const turb_speed_names[] = {"relative", "fixed", NULL};
static const char* const tilt_unit_names[] = {"deg", "rad", "accel", NULL};
static const char* const drag_moment_names[] = {"paper", "signed", "none", NULL};
static const char* const aero_case_names[] = {"none", "flapping", "drag", "both", NULL};
static const char* const kind_names[] = {"hover", "track", "open-loop", NULL};
static const char* const ctrl_type_names[] = {"cascade", "se3", "indi", NULL};
static const char* const on_limit_names[] = {"clamp", "stop", NULL};
static const char* const field_outside_names[] = {"clamp", "zero", "stop", NULL};

// positive, non-negative, any
#define POS (0.0, INF, 1)
#define NNEG (0.0, INF, 0)
#define ANY (-INF, INF, 0)
#define RANGE(lo, hi, open) (lo, hi, open)
#define UNPACK3(a, b, c) a, b, c
#define EXPAND(r) UNPACK3 r

// a parameter every vehicle of a batch shares; with V: one each may have of its own
// (qw_batch_compatible, src/batch/batch_params.c)
#define D(k, f, n, unit, range, help) {k, QW_P_DOUBLE, OFF(f), n, NULL, unit, EXPAND(range), help, 0}
#define A(k, f, n, unit, range, help) {k, QW_P_ANGLE, OFF(f), n, NULL, unit, EXPAND(range), help, 0}
#define B(k, f, help) {k, QW_P_BOOL, OFF(f), 1, bool_names, "", 0, 1, 0, help, 0}
#define E(k, f, names, help) {k, QW_P_ENUM, OFF(f), 1, names, "", EXPAND(ANY), help, 0}
#define F(k, f, names, help) {k, QW_P_FLAGS, OFF(f), 1, names, "", EXPAND(ANY), help, 0}
#define I(k, f, lo, hi, help) {k, QW_P_INT, OFF(f), 1, NULL, "", lo, hi, 0, help, 0}
#define VD(k, f, n, unit, range, help) {k, QW_P_DOUBLE, OFF(f), n, NULL, unit, EXPAND(range), help, 1}
#define VA(k, f, n, unit, range, help) {k, QW_P_ANGLE, OFF(f), n, NULL, unit, EXPAND(range), help, 1}
#define VE(k, f, names, help) {k, QW_P_ENUM, OFF(f), 1, names, "", EXPAND(ANY), help, 1}
#define VI(k, f, lo, hi, help) {k, QW_P_INT, OFF(f), 1, NULL, "", lo, hi, 0, help, 1}
// one gust of the schedule: "wind.gust" (the first) or "wind.gust2" .. "wind.gust8"
#define GUST(k, g)                                                                        \
  B(k ".enabled", g.enabled, "1-cosine gust on"),                                        \
  D(k ".t_start", g.t_start, 1, "s", NNEG, "gust start"),                                \
  D(k ".t_peak", g.t_peak, 1, "s", POS, "t_m, time from start to peak (form time)"),     \
  D(k ".v_peak", g.v_peak, 1, "m/s", RANGE(-200.0, 200.0, 0), "V_wtm, peak"),                              \
  A(k ".azimuth", g.azimuth, 1, "deg", ANY, "direction the air moves toward, from north"), \
  A(k ".elevation", g.elevation, 1, "deg", RANGE(-90.0, 90.0, 0), "above the horizon (air moving up)"), \
  E(k ".form", g.form, gust_form_names, "rise over time (t_peak) or distance flown through the air (d_m)"), \
  D(k ".d_m", g.d_m, 1, "m", POS, "d_m, rise length (form distance)"),                   \
  D(k ".hold", g.hold, 1, "s or m", NNEG, "at the peak before the fall (with decay > 0)"), \
  D(k ".decay", g.decay, 1, "s or m", NNEG, "1-cosine fall length (0: stays at the peak)")
#define PID(k, f)                                                                     \
  VD(k ".kp", f.kp, 1, "", NNEG, "proportional gain"),                                \
  VD(k ".ki", f.ki, 1, "", NNEG, "integral gain"),                                    \
  VD(k ".kd", f.kd, 1, "", NNEG, "derivative gain"),                                  \
  VD(k ".i_limit", f.i_limit, 1, "", NNEG, "largest integral term, output units"),    \
  VD(k ".out_limit", f.out_limit, 1, "", POS, "largest output, output units")

// one rotor of the custom layout: "vehicle.rotor1" .. "vehicle.rotor8"
#define ROTOR(k, r)                                                                               \
  D(k ".pos", r.pos, 3, "m", RANGE(-100.0, 100.0, 0), "custom layout: hub x, y, z, body FRD"),   \
  E(k ".spin", r.spin, spin_names, "custom layout: turning direction seen from above, ccw or cw"), \
  D(k ".c_thrust", r.c_thrust, 1, "N/(rad/s)^2", RANGE(0.0, 1.0, 0), "custom layout: c_T (0: vehicle.c_thrust)"), \
  D(k ".c_torque", r.c_torque, 1, "N m/(rad/s)^2", RANGE(0.0, 1.0, 0), "custom layout: c_Q (0: vehicle.c_torque)"), \
  D(k ".omega_min", r.omega_min, 1, "rad/s", RANGE(0.0, 1e5, 0), "custom layout: lowest speed (0: vehicle.omega_min)"), \
  D(k ".omega_max", r.omega_max, 1, "rad/s", RANGE(0.0, 1e5, 0), "custom layout: highest speed (0: vehicle.omega_max)")

static const qw_param table[] = {
    VD("vehicle.mass", vehicle.mass, 1, "kg", RANGE(1e-3, 1e4, 0), "m"),
    VD("vehicle.arm", vehicle.arm, 1, "m", RANGE(1e-3, 100.0, 0), "d, arm length, centre to rotor: places the preset layouts; the drag moment's lever"),
    VD("vehicle.inertia", vehicle.inertia, 3, "kg m^2", RANGE(1e-7, 1e4, 0), "J_x, J_y, J_z"),
    VD("vehicle.k_flap", vehicle.k_flap, 1, "N/(m/s)", RANGE(0.0, 1e3, 0), "k, blade-flapping coefficient"),
    VD("vehicle.l_flap", vehicle.l_flap, 1, "m", RANGE(-100.0, 100.0, 0), "l, rotor plane to centre of mass along Z_b"),
    VD("vehicle.c_thrust", vehicle.c_thrust, 1, "N/(rad/s)^2", RANGE(1e-12, 1.0, 0), "c_T"),
    VD("vehicle.c_torque", vehicle.c_torque, 1, "N m/(rad/s)^2", RANGE(1e-14, 1.0, 0), "c_Q"),
    VD("vehicle.c_drag", vehicle.c_drag, 3, "", RANGE(0.0, 100.0, 0), "c_x, c_y, c_z"),
    VD("vehicle.area", vehicle.area, 3, "m^2", RANGE(0.0, 1e4, 0), "S_x, S_y, S_z"),
    VD("vehicle.omega_min", vehicle.omega_min, 1, "rad/s", RANGE(0.0, 1e5, 0), "lowest rotor speed"),
    VD("vehicle.omega_max", vehicle.omega_max, 1, "rad/s", RANGE(0.0, 1e5, 1), "highest rotor speed"),
    VD("vehicle.motor_tau", vehicle.motor_tau, 1, "s", RANGE(0.0, 10.0, 0), "rotor speed lag (0: none)"),
    E("vehicle.layout", vehicle.layout, layout_names, "rotor layout: plus, x (quads), hex, octo, x8 (coaxial) from arm; custom: vehicle.rotors and rotor1..8"),
    I("vehicle.rotors", vehicle.rotors, 1.0, 8.0, "custom layout: rotor count (at least 4 to fly)"),
    ROTOR("vehicle.rotor1", vehicle.rotor[0]),
    ROTOR("vehicle.rotor2", vehicle.rotor[1]),
    ROTOR("vehicle.rotor3", vehicle.rotor[2]),
    ROTOR("vehicle.rotor4", vehicle.rotor[3]),
    ROTOR("vehicle.rotor5", vehicle.rotor[4]),
    ROTOR("vehicle.rotor6", vehicle.rotor[5]),
    ROTOR("vehicle.rotor7", vehicle.rotor[6]),
    ROTOR("vehicle.rotor8", vehicle.rotor[7]),

    VD("env.rho", env.rho, 1, "kg/m^3", RANGE(0.0, 100.0, 1), "air density"),
    VD("env.gravity", env.gravity, 1, "m/s^2", RANGE(0.0, 1000.0, 1), "g"),

    B("wind.shear.enabled", wind.shear.enabled, "mean wind (shear) on"),
    D("wind.shear.t_start", wind.shear.t_start, 1, "s", NNEG, "shear onset"),
    VD("wind.shear.v_ref", wind.shear.v_ref, 1, "m/s", RANGE(-200.0, 200.0, 0), "V'_wq, speed at h_ref"),
    VD("wind.shear.h_ref", wind.shear.h_ref, 1, "m", POS, "h', reference height"),
    VD("wind.shear.z0", wind.shear.z0, 1, "m", POS, "Z_0 (log law): 0.046 take-off/landing, 0.61 other"),
    VA("wind.shear.azimuth", wind.shear.azimuth, 1, "deg", ANY, "direction the air moves toward, from north"),
    E("wind.shear.profile", wind.shear.profile, shear_profile_names, "log law (z0) or power law (alpha)"),
    VD("wind.shear.alpha", wind.shear.alpha, 1, "", NNEG, "power-law exponent"),
    VD("wind.shear.v_vertical", wind.shear.v_vertical, 1, "m/s", ANY, "vertical mean wind (positive: air moving up)"),

    GUST("wind.gust", wind.gusts[0]),
    GUST("wind.gust2", wind.gusts[1]),
    GUST("wind.gust3", wind.gusts[2]),
    GUST("wind.gust4", wind.gusts[3]),
    GUST("wind.gust5", wind.gusts[4]),
    GUST("wind.gust6", wind.gusts[5]),
    GUST("wind.gust7", wind.gusts[6]),
    GUST("wind.gust8", wind.gusts[7]),

    B("wind.turbulence.enabled", wind.turb.enabled, "turbulence on"),
    E("wind.turbulence.model", wind.turb.model, qw_turb_model_names, "turbulence model"),
    D("wind.turbulence.t_start", wind.turb.t_start, 1, "s", NNEG, "turbulence onset"),
    VD("wind.turbulence.sigma", wind.turb.sigma, 3, "m/s", RANGE(0.0, 100.0, 0), "sigma_u, sigma_v, sigma_w (params explicit)"),
    VD("wind.turbulence.length", wind.turb.length, 3, "m", RANGE(0.0, 1e5, 1), "L_u, L_v, L_w, the model's convention (params explicit)"),
    E("wind.turbulence.speed", wind.turb.speed, turb_speed_names, "V: relative (to the mean wind) or fixed"),
    VD("wind.turbulence.v_floor", wind.turb.v_floor, 1, "m/s", POS, "lower bound on V"),
    VD("wind.turbulence.v_fixed", wind.turb.v_fixed, 1, "m/s", POS, "V when speed = fixed"),
    E("wind.turbulence.axes", wind.turb.axes, turb_axes_names, "u along the mean wind (mean-wind) or north (earth)"),
    E("wind.turbulence.params", wind.turb.params, turb_params_names, "sigma/length as given (explicit) or from the height (mil)"),
    VE("wind.turbulence.severity", wind.turb.severity, turb_severity_names, "mil: light, moderate, severe, custom (w20, poe_level), shear (W20 from the shear)"),
    VD("wind.turbulence.w20", wind.turb.w20, 1, "m/s", NNEG, "mil, custom: wind speed at 20 ft"),
    VI("wind.turbulence.poe_level", wind.turb.poe_level, 1.0, 7.0, "mil: probability-of-exceedance row, 1 (2e-1) .. 7 (1e-6)"),
    VD("wind.turbulence.h_min", wind.turb.h_min, 1, "m", POS, "mil: height floor of the formulas"),
    B("wind.turbulence.rates", wind.turb.rates, "angular-rate turbulence p, q, r (generated, not applied)"),
    VD("wind.turbulence.span", wind.turb.span, 1, "m", POS, "b, span for p, q, r"),
    VD("wind.turbulence.v_tol", wind.turb.v_tol, 1, "", RANGE(0.0, 0.1, 0), "relative change of V dt that recomputes the discrete filters"),
    B("wind.field.enabled", wind.field.enabled, "gridded wind field on (wind.field.file: the file)"),
    VD("wind.field.origin", wind.field.origin, 3, "m", RANGE(-1e7, 1e7, 0), "field axes' origin, earth NED"),
    VA("wind.field.heading", wind.field.heading, 1, "deg", RANGE(-720.0, 720.0, 0), "azimuth of the field's x axis (90: east)"),
    VD("wind.field.scale", wind.field.scale, 1, "m", RANGE(0.0, 1e6, 1), "metres per field length unit"),
    VD("wind.field.gain", wind.field.gain, 1, "", RANGE(-1e3, 1e3, 0), "factor on the field's velocities"),
    VD("wind.field.t_start", wind.field.t_start, 1, "s", RANGE(-1e7, 1e7, 0), "the field blows from then"),
    VD("wind.field.t_offset", wind.field.t_offset, 1, "s", RANGE(-1e9, 1e9, 0), "field time at t_start"),
    E("wind.field.outside", wind.field.outside, field_outside_names, "beyond the grid or frames: clamp, zero, stop"),

    F("aero.case", aero.flapping, aero_case_names, "the paper's aero cases: sets aero.flapping and aero.drag"),
    B("aero.flapping", aero.flapping, "blade flapping on"),
    B("aero.drag", aero.drag, "aerodynamic drag on"),
    E("aero.drag_moment", aero.drag_moment, drag_moment_names, "drag moment: paper, signed or none"),

    VD("controller.pos_kp", controller.pos_kp, 3, "1/s", NNEG, "X, Y, Z position P gains"),
    PID("controller.vel_x", controller.vel[0]),
    PID("controller.vel_y", controller.vel[1]),
    PID("controller.vel_z", controller.vel[2]),
    VD("controller.att_kp", controller.att_kp, 3, "1/s", NNEG, "roll, pitch, yaw angle P gains"),
    PID("controller.rate_roll", controller.rate[0]),
    PID("controller.rate_pitch", controller.rate[1]),
    PID("controller.rate_yaw", controller.rate[2]),
    E("controller.tilt_unit", controller.tilt_unit, tilt_unit_names, "unit of the X/Y velocity PID output"),
    VD("controller.d_tau", controller.d_tau, 1, "s", NNEG, "derivative low-pass time constant"),
    VA("controller.tilt_max", controller.tilt_max, 1, "deg", RANGE(0.0, 89.0, 1), "tilt command limit"),
    VD("controller.vel_max", controller.vel_max, 3, "m/s", POS, "velocity command limits"),
    VA("controller.rate_max", controller.rate_max, 3, "deg/s", POS, "rate command limits"),
    VD("controller.ff_velocity", controller.ff_velocity, 1, "", RANGE(0.0, 1.0, 0), "reference velocity feed-forward (0: paper)"),
    E("controller.type", controller.type, ctrl_type_names, "what qw_step flies: cascade (the paper's), se3 (geometric) or indi"),
    D("controller.frequency", controller.frequency, 1, "Hz", RANGE(0.0, 1e6, 0), "controller instants per second (0: every step); must divide the step rate"),
    I("controller.delay", controller.delay, 0.0, 32.0, "steps from a command's computation to the rotors"),
    E("controller.on_limit", controller.on_limit, on_limit_names, "a command past the vehicle's limits: clamp (and count) or stop the run"),
    // geometric SE(3) tracking (src/control_se3.c)
    VD("controller.se3.kx", controller.se3.kx, 3, "1/s^2", NNEG, "se3: position gain per earth axis, per unit mass"),
    VD("controller.se3.kv", controller.se3.kv, 3, "1/s", NNEG, "se3: velocity gain per earth axis, per unit mass"),
    VD("controller.se3.kr", controller.se3.kr, 3, "1/s^2", NNEG, "se3: attitude gain per body axis, per unit inertia"),
    VD("controller.se3.kw", controller.se3.kw, 3, "1/s", NNEG, "se3: angular-rate gain per body axis, per unit inertia"),
    // INDI rate loop (src/control_indi.c)
    VD("controller.indi.k_rate", controller.indi.k_rate, 3, "1/s", NNEG, "indi: angular acceleration per rate error"),
    VD("controller.indi.f_cut", controller.indi.f_cut, 1, "Hz", POS, "indi: cut-off of the gyro and rotor-speed filter"),
    VD("controller.indi.zeta", controller.indi.zeta, 1, "", RANGE(0.1, 10.0, 0), "indi: damping ratio of that filter"),

    // sensors (src/sensors.c)
    B("sensors.enabled", sensors.enabled, "the controller sees measurements (false: the true state)"),
    VD("sensors.gyro_noise", sensors.gyro_noise, 1, "rad/s/sqrt(Hz)", RANGE(0.0, 1.0, 0), "gyro white noise density"),
    VD("sensors.gyro_bias_walk", sensors.gyro_bias_walk, 1, "rad/s^2/sqrt(Hz)", RANGE(0.0, 1.0, 0), "gyro bias random walk"),
    VD("sensors.accel_noise", sensors.accel_noise, 1, "m/s^2/sqrt(Hz)", RANGE(0.0, 10.0, 0), "accelerometer white noise density"),
    VD("sensors.accel_bias_walk", sensors.accel_bias_walk, 1, "m/s^3/sqrt(Hz)", RANGE(0.0, 10.0, 0), "accelerometer bias random walk"),
    VA("sensors.att_noise", sensors.att_noise, 1, "deg", RANGE(0.0, 10.0, 0), "attitude estimate white noise per axis (standard deviation)"),
    VD("sensors.pos_noise", sensors.pos_noise, 1, "m", RANGE(0.0, 100.0, 0), "position fix noise per axis (standard deviation)"),
    VD("sensors.vel_noise", sensors.vel_noise, 1, "m/s", RANGE(0.0, 100.0, 0), "velocity fix noise per axis (standard deviation)"),
    D("sensors.pos_rate", sensors.pos_rate, 1, "Hz", RANGE(0.0, 1e6, 0), "position and velocity fixes per second (0: every step); must divide the step rate"),

    E("scenario.kind", scenario.kind, kind_names, "hover, track or open-loop"),
    D("scenario.duration", scenario.duration, 1, "s", RANGE(0.0, 1e7, 1), "flight time"),
    D("scenario.dt", scenario.dt, 1, "s", RANGE(0.0, 0.1, 1), "integration and control step"),
    E("scenario.integrator", scenario.integrator, integrator_names, "rk4, euler or rk4-richardson"),
    D("scenario.ref_offset", scenario.ref_offset, 3, "m", RANGE(-1e6, 1e6, 0), "reference offset, earth NED"),
    D("scenario.ref_amp", scenario.ref_amp, 3, "m", RANGE(-1e6, 1e6, 0), "reference sine amplitude, earth NED"),
    D("scenario.ref_omega", scenario.ref_omega, 3, "rad/s", RANGE(-1e3, 1e3, 0), "reference sine frequency"),
    A("scenario.ref_phase", scenario.ref_phase, 3, "deg", RANGE(-1e4, 1e4, 0), "reference sine phase"),
    VA("scenario.yaw_cmd", scenario.yaw_cmd, 1, "deg", RANGE(-720.0, 720.0, 0), "yaw command"),
    VD("scenario.init_pos", scenario.init_pos, 3, "m", RANGE(-1e6, 1e6, 0), "initial position, earth NED"),
    VD("scenario.init_vel", scenario.init_vel, 3, "m/s", RANGE(-1e3, 1e3, 0), "initial velocity, earth NED"),
    VA("scenario.init_euler", scenario.init_euler, 3, "deg", RANGE(-180.0, 180.0, 0), "initial roll, pitch, yaw"),
    VA("scenario.init_rates", scenario.init_rates, 3, "deg/s", RANGE(-1e5, 1e5, 0), "initial p, q, r"),
    VD("scenario.open_loop_omega", scenario.open_loop_omega, QW_ROTOR_MAX, "rad/s", RANGE(0.0, 1e5, 0), "rotor speeds in open-loop mode (a shorter list: rotors 1..len)"),
    D("scenario.stats_t0", scenario.stats_t0, 1, "s", NNEG, "statistics window start"),
    D("scenario.stats_t1", scenario.stats_t1, 1, "s", NNEG, "statistics window end (0: end of run)"),
    D("scenario.log_rate", scenario.log_rate, 1, "Hz", NNEG, "time series rate (0: none)"),
    I("scenario.log_digits", scenario.log_digits, 9, 17, "time series digits (17: every double exactly)"),
    VA("scenario.max_tilt", scenario.max_tilt, 1, "deg", RANGE(0.0, 180.0, 1), "divergence: tilt bound"),
    VD("scenario.max_pos_error", scenario.max_pos_error, 1, "m", POS, "divergence: position error bound"),
    VA("scenario.max_rate", scenario.max_rate, 1, "deg/s", POS, "divergence: body rate bound"),
    VD("scenario.ground_h", scenario.ground_h, 1, "m", ANY, "divergence: the ground, height"),
};

int qw_aero_set_case(qw_aero* a, const char* name) {
  for (int i = 0; aero_case_names[i]; i++)
    if (strcmp(name, aero_case_names[i]) == 0) {
      a->flapping = i & 1;
      a->drag = (i >> 1) & 1;
      return 0;
    }
  return -1;
}

const char* qw_aero_case_name(const qw_aero* a) {
  return aero_case_names[(a->flapping ? 1 : 0) | (a->drag ? 2 : 0)];
}

const qw_param* qw_params(int* count) {
  if (count) *count = (int)(sizeof table / sizeof table[0]);
  return table;
}

const qw_param* qw_param_find(const char* key) {
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
    if (strcmp(table[i].key, key) == 0) return &table[i];
  return NULL;
}

static double* dptr(qw_model* m, const qw_param* p, int idx) {
  return (double*)((char*)m + p->offset) + idx;
}
static int* iptr(qw_model* m, const qw_param* p) { return (int*)((char*)m + p->offset); }

static int n_names(const qw_param* p) {
  int n = 0;
  if (p->names)
    while (p->names[n]) n++;
  return n;
}

// QW_P_FLAGS: the int fields the bits of a choice index span
static int flag_fields(const qw_param* p) {
  int bits = 0;
  while ((1 << bits) < n_names(p)) bits++;
  return bits;
}

int qw_param_set_number(qw_model* m, const qw_param* p, int idx, double value, char* err,
                        size_t err_sz) {
  if (idx < 0 || idx >= p->count) {
    snprintf(err, err_sz, "%s takes %d value%s", p->key, p->count, p->count > 1 ? "s" : "");
    return -1;
  }
  if (!isfinite(value)) {
    snprintf(err, err_sz, "%s must be a finite number", p->key);
    return -1;
  }
  switch (p->type) {
    case QW_P_DOUBLE: *dptr(m, p, idx) = value; return 0;
    case QW_P_ANGLE: *dptr(m, p, idx) = value * QW_DEG; return 0;
    case QW_P_BOOL:
      if (value != 0.0 && value != 1.0) {
        snprintf(err, err_sz, "%s must be true or false", p->key);
        return -1;
      }
      *iptr(m, p) = (int)value;
      return 0;
    case QW_P_FLAGS:
      if (value != floor(value) || value < 0 || value >= n_names(p)) {
        snprintf(err, err_sz, "%s: %g is not a valid choice", p->key, value);
        return -1;
      }
      for (int b = 0; b < flag_fields(p); b++) iptr(m, p)[b] = ((int)value >> b) & 1;
      return 0;
    case QW_P_INT:
    case QW_P_ENUM: {
      int n = n_names(p);
      if (value != floor(value) || (p->names && (value < 0 || value >= n))) {
        snprintf(err, err_sz, "%s: %g is not a valid choice", p->key, value);
        return -1;
      }
      if (!p->names && (value < p->lo || value > p->hi || fabs(value) > 1e9)) {
        snprintf(err, err_sz, "%s = %g must be >= %g and <= %g", p->key, value, p->lo, p->hi);
        return -1;
      }
      *iptr(m, p) = (int)value;
      return 0;
    }
  }
  return -1;
}

double qw_param_get_number(const qw_model* m, const qw_param* p, int idx) {
  const char* base = (const char*)m + p->offset;
  switch (p->type) {
    case QW_P_DOUBLE: return ((const double*)base)[idx];
    case QW_P_ANGLE: return ((const double*)base)[idx] / QW_DEG;
    case QW_P_FLAGS: {
      int v = 0;
      for (int b = 0; b < flag_fields(p); b++) v |= (((const int*)base)[b] != 0) << b;
      return v;
    }
    default: return *(const int*)base;
  }
}

static void enum_list(const qw_param* p, char* buf, size_t sz) {
  buf[0] = '\0';
  for (int i = 0; p->names[i]; i++) {
    size_t len = strlen(buf);
    snprintf(buf + len, sz - len, "%s%s", i ? ", " : "", p->names[i]);
  }
}

int qw_param_set_text(qw_model* m, const qw_param* p, int idx, const char* text, char* err,
                      size_t err_sz) {
  while (isspace((unsigned char)*text)) text++;
  size_t n = strlen(text);
  while (n > 0 && isspace((unsigned char)text[n - 1])) n--;
  char buf[128];
  if (n == 0 || n >= sizeof buf) {
    snprintf(err, err_sz, "%s: %s value", p->key, n == 0 ? "empty" : "overlong");
    return -1;
  }
  memcpy(buf, text, n);
  buf[n] = '\0';
  if (n >= 2 && buf[0] == '"' && buf[n - 1] == '"') {
    memmove(buf, buf + 1, n - 2);
    buf[n - 2] = '\0';
  }
  if (p->type == QW_P_BOOL) {
    if (!strcasecmp(buf, "true") || !strcmp(buf, "1") || !strcasecmp(buf, "on"))
      return qw_param_set_number(m, p, idx, 1.0, err, err_sz);
    if (!strcasecmp(buf, "false") || !strcmp(buf, "0") || !strcasecmp(buf, "off"))
      return qw_param_set_number(m, p, idx, 0.0, err, err_sz);
    snprintf(err, err_sz, "%s: '%s' is not true or false", p->key, buf);
    return -1;
  }
  if (p->type == QW_P_ENUM || p->type == QW_P_FLAGS) {
    for (int i = 0; p->names[i]; i++)
      if (!strcasecmp(buf, p->names[i])) return qw_param_set_number(m, p, idx, i, err, err_sz);
    char list[256];
    enum_list(p, list, sizeof list);
    snprintf(err, err_sz, "%s: unknown value '%s' (one of: %s)", p->key, buf, list);
    return -1;
  }
  char* end = NULL;
  errno = 0;
  double v = strtod(buf, &end);
  if (end == buf || *end != '\0') {
    snprintf(err, err_sz, "%s: '%s' is not a number", p->key, buf);
    return -1;
  }
  if (errno == ERANGE || !isfinite(v)) {
    snprintf(err, err_sz, "%s: '%s' is not a finite number", p->key, buf);
    return -1;
  }
  return qw_param_set_number(m, p, idx, v, err, err_sz);
}

int qw_param_check(const qw_model* m, const qw_param* p, char* err, size_t err_sz) {
  char none[1];
  if (!err) err = none, err_sz = sizeof none;
  for (int j = 0; j < p->count; j++) {
    double v = qw_param_get_number(m, p, j);
    if (!isfinite(v)) return snprintf(err, err_sz, "%s must be a finite number", p->key), -1;
    if (p->type == QW_P_ENUM || p->type == QW_P_BOOL || p->type == QW_P_FLAGS) {
      if (v < 0 || v >= n_names(p)) return snprintf(err, err_sz, "%s: invalid choice %g", p->key, v), -1;
      continue;
    }
    if (p->lo_open ? !(v > p->lo) : !(v >= p->lo))
      return snprintf(err, err_sz, "%s = %g must be %s %g%s%s", p->key, v, p->lo_open ? ">" : ">=",
                      p->lo, p->unit[0] ? " " : "", p->unit), -1;
    if (!(v <= p->hi))
      return snprintf(err, err_sz, "%s = %g must be <= %g%s%s", p->key, v, p->hi,
                      p->unit[0] ? " " : "", p->unit), -1;
  }
  return 0;
}

int qw_param_apply(qw_model* m, const char* assignment, char* err, size_t err_sz) {
  const char* eq = strchr(assignment, '=');
  if (!eq) {
    snprintf(err, err_sz, "'%s': expected key=value", assignment);
    return -1;
  }
  char key[96];
  size_t kl = (size_t)(eq - assignment);
  while (kl > 0 && isspace((unsigned char)assignment[kl - 1])) kl--;
  const char* k0 = assignment;
  while (kl > 0 && isspace((unsigned char)*k0)) k0++, kl--;
  if (kl == 0 || kl >= sizeof key) {
    snprintf(err, err_sz, "'%s': bad key", assignment);
    return -1;
  }
  memcpy(key, k0, kl);
  key[kl] = '\0';
  const qw_param* p = qw_param_find(key);
  if (!p) {
    snprintf(err, err_sz, "unknown key '%s'", key);
    return -1;
  }
  char val[512];
  const char* v = eq + 1;
  while (isspace((unsigned char)*v)) v++;
  size_t vl = strlen(v);
  if (vl >= sizeof val) {
    snprintf(err, err_sz, "%s: overlong value", key);
    return -1;
  }
  memcpy(val, v, vl + 1);
  char* s = val;
  if (*s == '[' || *s == '(') {
    char close = *s == '[' ? ']' : ')';
    char* e = strrchr(s, close);
    if (!e) {
      snprintf(err, err_sz, "%s: missing '%c'", key, close);
      return -1;
    }
    *e = '\0';
    s++;
  }
  int idx = 0;
  char* save = NULL;
  qw_model tmp = *m;
  for (char* tok = strtok_r(s, ",", &save); tok; tok = strtok_r(NULL, ",", &save), idx++) {
    if (idx >= p->count) {
      snprintf(err, err_sz, "%s takes %d value%s", key, p->count, p->count > 1 ? "s" : "");
      return -1;
    }
    if (qw_param_set_text(&tmp, p, idx, tok, err, err_sz)) return -1;
  }
  if (idx == 0) {
    snprintf(err, err_sz, "%s: empty value", key);
    return -1;
  }
  // per-rotor lists (QW_ROTOR_MAX values) may stop early: rotors 1..idx
  if (idx != p->count && idx != 1 && p->count != QW_ROTOR_MAX) {
    snprintf(err, err_sz, "%s takes %d values, got %d", key, p->count, idx);
    return -1;
  }
  if (idx == 1 && p->count > 1) {
    // one value given for an array: applies to every element
    for (int i = 1; i < p->count; i++) *dptr(&tmp, p, i) = *dptr(&tmp, p, 0);
  }
  *m = tmp;
  return 0;
}
