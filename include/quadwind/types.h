// quadwind: model (const description) and data (per-run state) types.
// Units SI, angles in radians. Frames: earth NED (x north, y east, z down,
// height h = -z); body FRD (x forward, y right, z down).
#ifndef QUADWIND_TYPES_H
#define QUADWIND_TYPES_H

#include <stdint.h>

#include "quadwind/field.h"

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------- enums

// rotor layout (docs/model.md, "Rotors and mixer"): a preset places the rotors from
// vehicle.arm; custom takes them from vehicle.rotor[]
typedef enum qw_layout {
  QW_LAYOUT_PLUS = 0,    // quad, rotor 1 on the nose (the paper's)
  QW_LAYOUT_X = 1,       // quad, rotors at +-45 deg from the nose (PX4 numbering)
  QW_LAYOUT_HEX = 2,     // hexacopter, flat, rotors at 30 + 60 k deg, alternating spin
  QW_LAYOUT_OCTO = 3,    // octocopter, flat, rotors at 22.5 + 45 k deg, alternating spin
  QW_LAYOUT_X8 = 4,      // coaxial octocopter: an X quad with two rotors per arm
  QW_LAYOUT_CUSTOM = 5   // vehicle.rotors rotors as given in vehicle.rotor[]
} qw_layout;

// most rotors of a vehicle
#define QW_ROTOR_MAX 8

// rotor spin seen from above (from body -z)
typedef enum qw_spin { QW_SPIN_CCW = 0, QW_SPIN_CW = 1 } qw_spin;

// fixed-step integrator
typedef enum qw_integrator {
  QW_INT_RK4 = 0,        // classical Runge-Kutta, order 4 (default)
  QW_INT_EULER = 1,      // explicit Euler, order 1 (for comparison only)
  QW_INT_RK4_RICH = 2    // RK4 + Richardson extrapolation, order 5 (reference)
} qw_integrator;

// turbulence model (docs/wind.md)
typedef enum qw_turb_model {
  QW_TURB_DRYDEN_PAPER = 0,   // the paper's first-order G_x, G_y, G_z
  QW_TURB_DRYDEN_8785C = 1,   // MIL-F-8785C Dryden: first-order u, second-order v and w
  QW_TURB_DRYDEN_1797 = 2,    // the same filters, lengths in MIL-HDBK-1797's half-length form
  QW_TURB_VON_KARMAN = 3,     // rational approximations of the von Karman spectra
  QW_TURB_COUNT
} qw_turb_model;

// what the turbulence filters (and the distance-domain gusts) take as V
typedef enum qw_turb_speed {
  QW_TURB_V_RELATIVE = 0,  // |V_e - (V_wq + V_wt)|, floored at v_floor
  QW_TURB_V_FIXED = 1      // the constant v_fixed
} qw_turb_speed;

// where the turbulence intensities and scale lengths come from
typedef enum qw_turb_params {
  QW_TURB_PARAMS_EXPLICIT = 0,  // sigma[] and length[] as given
  QW_TURB_PARAMS_MIL = 1        // from the height (MIL low altitude, POE table above 2000 ft)
} qw_turb_params;

// MIL severity: W20 and probability-of-exceedance level
typedef enum qw_turb_severity {
  QW_SEV_CUSTOM = 0,    // w20 and poe_level as given
  QW_SEV_LIGHT = 1,     // W20 = 15 kt, POE 1e-2 (level 3)
  QW_SEV_MODERATE = 2,  // W20 = 30 kt, POE 1e-3 (level 4)
  QW_SEV_SEVERE = 3,    // W20 = 45 kt, POE 1e-5 (level 6)
  QW_SEV_SHEAR = 4      // W20 from the shear profile at 20 ft, poe_level as given
} qw_turb_severity;

// axes of the turbulence components u, v, w
typedef enum qw_turb_axes {
  QW_TURB_AXES_MEAN_WIND = 0,  // u along the mean wind (wind.shear.azimuth), v to its right, w down
  QW_TURB_AXES_EARTH = 1       // u north, v east, w down
} qw_turb_axes;

// mean-wind profile over height
typedef enum qw_shear_profile {
  QW_SHEAR_LOG = 0,   // V' ln(h/Z0) / ln(h'/Z0) (paper, MIL-F-8785C)
  QW_SHEAR_POWER = 1  // V' (h/h')^alpha
} qw_shear_profile;

// what a 1-cosine gust rises over
typedef enum qw_gust_form {
  QW_GUST_TIME = 0,     // time since the start, rise t_m (paper: x = V0 t, d_m = V0 t_m)
  QW_GUST_DISTANCE = 1  // distance flown through the air since the start, rise d_m (MIL)
} qw_gust_form;

// most 1-cosine gusts in a schedule
#define QW_GUST_MAX 8

// largest turbulence filter state (v, w with their angular-rate states)
#define QW_TURB_NX 4

// unit of the horizontal velocity PID output
typedef enum qw_tilt_unit {
  QW_TILT_DEG = 0,    // output is the tilt command in degrees (default)
  QW_TILT_RAD = 1,    // output is the tilt command in radians
  QW_TILT_ACCEL = 2   // output is acceleration, m/s^2, tilt = atan(a/g)
} qw_tilt_unit;

// the drag moment M_wb
typedef enum qw_drag_moment {
  QW_DRAG_MOMENT_PAPER = 0,   // as the paper writes it: +1/2 rho V^2 c d S, no sign
  QW_DRAG_MOMENT_SIGNED = 1,  // the paper's form times sgn(V_k): odd in V
  QW_DRAG_MOMENT_NONE = 2     // drag force only
} qw_drag_moment;

// scenario kind
typedef enum qw_scenario_kind {
  QW_SCN_HOVER = 0,    // hold a fixed point
  QW_SCN_TRACK = 1,    // follow offset + amplitude * sin(omega t) per axis
  QW_SCN_OPEN_LOOP = 2 // rotor speeds fixed by the scenario, no controller
} qw_scenario_kind;

// the controller qw_step flies (controller.type; docs/controllers.md)
typedef enum qw_ctrl_type {
  QW_CTRL_CASCADE = 0,  // the paper's cascade PID (Table 2), the default
  QW_CTRL_SE3 = 1,      // geometric tracking on SE(3) (Lee, Leok and McClamroch 2010)
  QW_CTRL_INDI = 2      // the cascade's outer loops over INDI of the angular acceleration
} qw_ctrl_type;

// what a command that breaks the vehicle's limits does (controller.on_limit)
typedef enum qw_on_limit {
  QW_LIMIT_CLAMP = 0,   // clamped to the limit and counted in qw_data.n_clamped (default)
  QW_LIMIT_STOP = 1     // the run ends with QW_DIV_COMMAND
} qw_on_limit;

// the levels a command is given at: the one list of them (docs/controllers.md, "Command
// levels"), as X(enum, value, name, values: the count a command of the level carries, 0 for
// the model's rotor count). Each level is closed by the built-in loops below it.
//   rotor:    v[0..n_rotor-1]: rotor speeds, rad/s
//   wrench:   v[0]: collective thrust, N (along body -z); v[1..3]: moments about body FRD
//             x, y, z, N m; the mixer allocates them
//   rates:    v[0]: thrust, N; v[1..3]: body rates p, q, r (FRD), rad/s; the rate loop
//             closes (PID, or INDI with controller.type indi)
//   attitude: v[0]: thrust, N; v[1..3]: roll, pitch, yaw (Z-Y-X Euler angles of body FRD to
//             earth NED), rad; attitude P and rate loop close
//   velocity: v[0..2]: velocity, earth NED, m/s; v[3]: yaw, rad; velocity PID, attitude P
//             and rate loop close
//   position: v[0..2]: position, earth NED, m; v[3]: yaw, rad; v[4..6]: velocity
//             feed-forward, earth NED, m/s; the whole cascade closes
#define QW_CMD_LEVEL_LIST(X)            \
  X(QW_CMD_ROTOR, 0, "rotor", 0)        \
  X(QW_CMD_WRENCH, 1, "wrench", 4)      \
  X(QW_CMD_RATES, 2, "rates", 4)        \
  X(QW_CMD_ATTITUDE, 3, "attitude", 4)  \
  X(QW_CMD_VELOCITY, 4, "velocity", 4)  \
  X(QW_CMD_POSITION, 5, "position", 7)

#define QW_CMD_LEVEL_ENUM_(e, v, name, n) e = v,
typedef enum qw_cmd_level { QW_CMD_LEVEL_LIST(QW_CMD_LEVEL_ENUM_) QW_CMD_LEVELS } qw_cmd_level;
#undef QW_CMD_LEVEL_ENUM_

// values of one command
#define QW_CMD_MAX 8

// most steps of controller delay (controller.delay)
#define QW_DELAY_MAX 32

// ---------------------------------------------------------------- model

// one rotor of a custom layout (0 in a coefficient or limit: the vehicle-wide value)
typedef struct qw_rotor {
  double pos[3];      // hub position, body FRD, m (z does not enter the moments)
  qw_spin spin;       // turning direction seen from above
  double c_thrust;    // c_T, N/(rad/s)^2 (0: vehicle.c_thrust)
  double c_torque;    // c_Q, N m/(rad/s)^2 (0: vehicle.c_torque)
  double omega_min;   // rad/s (0: vehicle.omega_min)
  double omega_max;   // rad/s (0: vehicle.omega_max)
} qw_rotor;

// vehicle: Table 1 of the paper
typedef struct qw_vehicle {
  double mass;          // m, kg
  double arm;           // d, rotor arm length (centre to rotor), m
  double inertia[3];    // J_x, J_y, J_z about body FRD axes, kg m^2
  double k_flap;        // k, blade-flapping coefficient, N/(m/s)
  double l_flap;        // l, rotor plane to centre of mass along Z_b, m
  double c_thrust;      // c_T, N/(rad/s)^2
  double c_torque;      // c_Q, N m/(rad/s)^2
  double c_drag[3];     // c_x, c_y, c_z, drag coefficients
  double area[3];       // S_x, S_y, S_z, characteristic areas, m^2
  double omega_min;     // rotor speed limits, rad/s
  double omega_max;
  double motor_tau;     // rotor speed first-order lag, s (0: instantaneous)
  qw_layout layout;     // rotor layout
  int rotors;           // rotor count of the custom layout, 1..QW_ROTOR_MAX
  qw_rotor rotor[QW_ROTOR_MAX];  // the custom layout's rotors (presets ignore them)
} qw_vehicle;

// environment
typedef struct qw_env {
  double rho;      // air density, kg/m^3
  double gravity;  // g, m/s^2 (acts along earth +z, NED down)
} qw_env;

// mean wind V_wq: horizontal profile over height plus a vertical component
// (fields after azimuth: zero keeps the paper's log law)
typedef struct qw_shear {
  int enabled;
  double t_start;  // s
  double v_ref;    // V'_wq, wind speed at h_ref, m/s
  double h_ref;    // h', m
  double z0;       // Z_0, surface roughness, m (log law)
  double azimuth;  // direction the air moves toward, from north (earth x) to east, rad
  qw_shear_profile profile;  // log (default) or power law
  double alpha;      // power-law exponent
  double v_vertical; // vertical mean wind, m/s, positive: air moves up (earth -z)
} qw_shear;

// one 1-cosine discrete gust V_wt: rise, optional hold at the peak, optional fall
// (fields after elevation: zero keeps the paper's time-domain gust that never ends)
typedef struct qw_gust {
  int enabled;
  double t_start;    // s
  double t_peak;     // t_m, time from start to peak, s (form time)
  double v_peak;     // V_wtm, m/s
  double azimuth;    // direction the air moves toward, rad
  double elevation;  // above the horizon (positive: air moves up, earth -z), rad
  qw_gust_form form; // time (t_m) or distance (d_m)
  double d_m;        // rise length, m (form distance)
  double hold;       // time (s) or distance (m) at the peak before the fall
  double decay;      // length of the 1-cosine fall, s or m (0: the gust stays at its peak)
} qw_gust;

// a gridded wind field's placement in earth NED and its use (docs/wind.md, "Wind fields");
// the field itself (include/quadwind/field.h) is handed to the model by qw_model_set_field or
// by the io library's reader (wind.field.file)
typedef enum qw_field_outside {
  QW_FIELD_CLAMP,  // beyond the grid or the frames: the nearest edge's value
  QW_FIELD_ZERO,   // no field wind there
  QW_FIELD_STOP    // the run ends (QW_DIV_FIELD)
} qw_field_outside;

typedef struct qw_wind_field {
  int enabled;
  double origin[3];    // the field axes' origin, earth NED, m
  double heading;      // azimuth of the field's x axis from north, rad (pi/2: x east, y north,
                       // z up: the files' east-north-up); its y axis is 90 deg to its left
  double scale;        // metres per field length unit (the field's geometric scale)
  double gain;         // factor on the field's velocities
  double t_start;      // the field blows from this time on, s (before it: none)
  double t_offset;     // field time at t_start, s
  qw_field_outside outside;
  const qw_field* data;  // the field (not owned; shared by every copy of the model)
} qw_wind_field;

// turbulence V_wd (fields after v_fixed left at zero keep the paper model's behaviour)
typedef struct qw_turbulence {
  int enabled;
  qw_turb_model model;
  double t_start;     // s
  double sigma[3];    // sigma_u, sigma_v, sigma_w (paper: x, y, z), m/s
  double length[3];   // L_u, L_v, L_w in the model's own convention, m
  qw_turb_speed speed;
  double v_floor;     // lower bound on V, m/s
  double v_fixed;     // V when speed == QW_TURB_V_FIXED, m/s
  qw_turb_axes axes;  // axes of u, v, w
  qw_turb_params params;      // explicit sigma/length, or MIL from the height
  qw_turb_severity severity;  // for params == MIL
  double w20;         // wind speed at 20 ft, m/s (severity custom)
  int poe_level;      // probability-of-exceedance row 1..7 (severity custom or shear)
  double h_min;       // height floor of the MIL formulas, m
  int rates;          // also generate angular-rate turbulence p, q, r
  double span;        // b, rotor-to-rotor span for p, q, r, m
  double v_tol;       // relative change of V dt (or of the parameters) that recomputes the
                      // discrete filters (0: whenever it changes)
} qw_turbulence;

// the whole wind field
typedef struct qw_wind {
  qw_shear shear;
  union {
    qw_gust gust;                  // the first gust of the schedule (the paper's)
    qw_gust gusts[QW_GUST_MAX];    // the schedule; gusts[0] is gust
  };
  qw_turbulence turb;
  qw_wind_field field;
} qw_wind;

// aerodynamic effects switched on
typedef struct qw_aero {
  int flapping;                // blade flapping force and moment
  int drag;                    // aerodynamic drag force (and moment)
  qw_drag_moment drag_moment;  // how the drag moment is formed
} qw_aero;

// one PID loop: u = kp e + ki int(e) - kd d(y)/dt (derivative on measurement,
// through a first-order low-pass of time constant d_tau)
typedef struct qw_pid {
  double kp, ki, kd;
  double i_limit;    // |ki * int(e)| <= i_limit (output units)
  double out_limit;  // |u| <= out_limit (output units)
} qw_pid;

// gains of the geometric SE(3) tracking controller (src/control_se3.c)
typedef struct qw_se3_gains {
  double kx[3];      // position gain per earth NED axis, 1/s^2 (times the mass: N/m)
  double kv[3];      // velocity gain per earth NED axis, 1/s (times the mass: N s/m)
  double kr[3];      // attitude gain per body axis, 1/s^2 (times the inertia: N m/rad)
  double kw[3];      // angular-rate gain per body axis, 1/s (times the inertia: N m s/rad)
} qw_se3_gains;

// gains of the INDI rate loop (src/control_indi.c)
typedef struct qw_indi_gains {
  double k_rate[3];  // angular acceleration per rate error, body FRD, 1/s
  double f_cut;      // cut-off of the second-order filter on gyro and rotor speeds, Hz
  double zeta;       // damping ratio of that filter
} qw_indi_gains;

// cascade controller: Table 2 of the paper
typedef struct qw_controller {
  double pos_kp[3];       // X, Y, Z position P gains: m -> m/s
  qw_pid vel[3];          // X, Y velocity (-> tilt), Z velocity (-> m/s^2)
  double att_kp[3];       // roll, pitch, yaw angle P gains: rad -> rad/s
  qw_pid rate[3];         // roll, pitch, yaw rate: rad/s -> fraction of max torque
  qw_tilt_unit tilt_unit; // unit of the horizontal velocity PID output
  double d_tau;           // derivative low-pass time constant, s (0: none)
  double tilt_max;        // tilt command limit, rad
  double vel_max[3];      // velocity command limit per earth axis, m/s
  double rate_max[3];     // rate command limit, rad/s
  double ff_velocity;     // 1: feed the reference velocity forward, 0: not (paper)
  qw_ctrl_type type;      // what qw_step flies: cascade (paper), se3 or indi
  double frequency;       // controller instants per second, Hz (0: every step); must divide
                          // the step rate
  int delay;              // steps between a command's computation and its reaching the rotors
  qw_on_limit on_limit;   // a command past the vehicle's limits: clamp and count, or stop
  qw_se3_gains se3;       // controller.type se3
  qw_indi_gains indi;     // controller.type indi (and its rate loop for any command level)
} qw_controller;

// what the controller sees (src/sensors.c; docs/controllers.md, "Sensors").
// With enabled = 0 it sees the true state, as in the paper.
typedef struct qw_sensors {
  int enabled;
  double gyro_noise;       // gyro white noise density, rad/s/sqrt(Hz)
  double gyro_bias_walk;   // gyro bias random walk, rad/s^2/sqrt(Hz)
  double accel_noise;      // accelerometer white noise density, m/s^2/sqrt(Hz)
  double accel_bias_walk;  // accelerometer bias random walk, m/s^3/sqrt(Hz)
  double att_noise;        // attitude estimate white noise per axis, rad (standard deviation)
  double pos_noise;        // position fix noise per earth axis, m (standard deviation)
  double vel_noise;        // velocity fix noise per earth axis, m/s (standard deviation)
  double pos_rate;         // position and velocity fixes per second, Hz (0: every step)
} qw_sensors;

// scenario: what is flown, for how long, and what is measured
typedef struct qw_scenario {
  qw_scenario_kind kind;
  double duration;       // s
  double dt;             // integration and control step, s
  qw_integrator integrator;
  double ref_offset[3];  // reference = offset + amp * sin(omega t + phase), earth NED, m
  double ref_amp[3];     // m
  double ref_omega[3];   // rad/s
  double ref_phase[3];   // rad
  double yaw_cmd;        // rad
  double init_pos[3];    // earth NED, m
  double init_vel[3];    // earth NED, m/s
  double init_euler[3];  // roll, pitch, yaw, rad
  double init_rates[3];  // p, q, r, rad/s
  double open_loop_omega[QW_ROTOR_MAX];  // rotor speeds in open-loop mode, rad/s
  double stats_t0;       // statistics window start, s
  double stats_t1;       // window end, s (<= 0: to the end of the run)
  double log_rate;       // time series samples per second (0: no time series)
  int log_digits;        // significant digits of its values (9; 17: every double exactly)
  // divergence bounds
  double max_tilt;       // rad
  double max_pos_error;  // m
  double max_rate;       // rad/s
  double ground_h;       // the vehicle reaching this height (m) ends the run
} qw_scenario;

// one turbulence channel as a normalised filter: unit sigma, unit white noise of one-sided
// PSD 1, distance flown through the air in units of its scale length (docs/wind.md,
// "Discretisation"). Channels: 0 u, 1 v (+ r), 2 w (+ q), 3 p.
typedef struct qw_turb_filter {
  int n;                              // state size (0: channel unused)
  int nout;                           // outputs: 1, or 2 with an angular rate
  double a[QW_TURB_NX][QW_TURB_NX];   // dx/ds = a x + b noise, s in scale lengths
  double b[QW_TURB_NX];
  double c[2][QW_TURB_NX];            // output rows: velocity per sigma; rate per sigma/L
  double p[QW_TURB_NX][QW_TURB_NX];   // stationary covariance
  double p_chol[QW_TURB_NX][QW_TURB_NX];  // its lower Cholesky factor (start-up draw)
  double var[2];                      // stationary variance of each output row
  int order[QW_TURB_NX];              // state order of the noise factor: the states the
                                      // noise reaches first (largest step covariance) first
} qw_turb_filter;

// an enabled gust as the wind pipeline reads it (qw_wind_compile packs them)
typedef struct qw_gust_packed {
  double t_start;    // s
  double rise;       // t_m (s, form time) or d_m (m, form distance)
  double v_peak;     // m/s
  double hold;       // s or m, as rise
  double decay;      // s or m, as rise (0: no fall)
  double dir[3];     // unit vector, earth NED
  int index;         // its place in the schedule, qw_wind.gusts
} qw_gust_packed;

// the values the step reads for one vehicle, formed by qw_model_compile into derived.par:
// the one list of them, as X(name, dims) (dims empty for one value). The vehicles of a batch
// may each have their own (include/quadwind/batch.h); what every vehicle shares, the step
// reads from the model itself. Units SI; frames as named.
#define QW_STEP_PAR_LIST(X)                                                                  \
  /* vehicle and body */                                                                    \
  X(mass, )                          /* m, kg */                                            \
  X(inv_mass, )                      /* 1/m, 1/kg */                                        \
  X(gravity, )                       /* g, m/s^2 */                                         \
  X(inertia, [3])                    /* J_x, J_y, J_z, kg m^2 */                            \
  X(inv_inertia, [3])                /* 1/J, 1/(kg m^2) */                                  \
  X(inertia_diff, [3])               /* J_z - J_y, J_x - J_z, J_y - J_x, kg m^2 */          \
  X(neg_k_flap, )                    /* -k, N/(m/s) */                                      \
  X(l_flap, )                        /* l, m */                                             \
  X(neg_l_flap, )                    /* -l, m */                                            \
  X(drag_k, [3])                     /* 1/2 rho c_drag area per earth axis, kg/m */         \
  X(arm, )                           /* d, the drag moment's lever, m */                    \
  /* rotors */                                                                              \
  X(mix, [4][QW_ROTOR_MAX])          /* effectiveness B: [U1 .. U4] = B [w1^2 .. wn^2] */   \
  X(unmix, [QW_ROTOR_MAX][4])        /* allocation: B^-1 (n = 4), B^T (B B^T)^-1 */         \
  X(w2_lo, [QW_ROTOR_MAX])           /* omega_min^2 of each rotor, (rad/s)^2 */             \
  X(w2_hi, [QW_ROTOR_MAX])           /* omega_max^2 of each rotor, (rad/s)^2 */             \
  X(omega_lo, [QW_ROTOR_MAX])        /* omega_min of each rotor, rad/s */                   \
  X(omega_hi, [QW_ROTOR_MAX])        /* omega_max of each rotor, rad/s */                   \
  X(torque_max, [3])                 /* largest roll, pitch, yaw moment, N m */             \
  X(thrust_max, )                    /* sum of c_T omega_max^2, N */                        \
  X(motor_a, )                       /* rotor lag over a step, exp(-dt/tau) */              \
  X(motor_mean, )                    /* the lag's mean over the step, (1 - a) tau/dt */     \
  X(open_loop_omega, [QW_ROTOR_MAX]) /* scenario.open_loop_omega, rad/s */                  \
  /* mean wind */                                                                           \
  X(v_ref, )                         /* V'_wq, m/s */                                       \
  X(alpha, )                         /* power-law exponent */                               \
  X(z0, )                            /* Z_0, m */                                           \
  X(ln_z0, )                         /* ln(Z0) */                                           \
  X(ln_h_ref, )                      /* ln(h') */                                           \
  X(ln_h_ref_z0, )                   /* ln(h'/Z0) */                                        \
  X(v_vertical, )                    /* vertical mean wind, up, m/s (+0 for none) */        \
  X(shear_dir, [3])                  /* unit vector, earth NED */                           \
  /* the gridded field (wind.field) */                                                      \
  X(field_origin, [3])               /* its axes' origin, earth NED, m */                   \
  X(field_axes, [3][3])              /* row a: field axis a in earth NED, divided by scale */ \
  X(field_gain, [3][3])              /* column a: field axis a in earth NED times gain */    \
  X(field_t0, )                      /* wind.field.t_start, s */                            \
  X(field_toff, )                    /* wind.field.t_offset, s */                           \
  /* turbulence (the paper's filters with explicit sigma and length) */                     \
  X(turb_tau_l, [3])                 /* T_i V: L_u, 2/3 L_v, 2/3 L_w, m */                  \
  X(turb_var, [3])                   /* stationary variance of each axis, (m/s)^2 */        \
  X(turb_axes, [3][3])               /* turbulence axes (columns u, v, w) in earth NED */   \
  X(turb_identity, )                 /* 1: turb_axes is the identity, else 0 */             \
  X(v_floor, )                       /* lower bound on V, m/s */                            \
  X(v_fixed, )                       /* V when speed = fixed, m/s */                        \
  /* controller: PID loops velocity x, y, z, rate p, q, r */                                \
  X(pid_kp, [6])                     /* proportional gain */                                \
  X(pid_neg_kd, [6])                 /* -derivative gain */                                 \
  X(pid_ki, [6])                     /* integral gain */                                    \
  X(pid_i_limit, [6])                /* largest integral term, output units */              \
  X(pid_out_limit, [6])              /* largest output, output units */                     \
  X(d_alpha, )                       /* derivative low-pass gain, 1 - exp(-ctrl_dt/d_tau) */ \
  X(pos_kp, [3])                     /* position P, 1/s */                                  \
  X(vel_max, [3])                    /* velocity command limits, m/s */                     \
  X(att_kp, [3])                     /* attitude P, 1/s */                                  \
  X(rate_max, [3])                   /* rate command limits, rad/s */                       \
  X(tilt_max, )                      /* tilt command limit, rad */                          \
  X(ff_velocity, )                   /* reference velocity feed-forward, 1 or 0 */          \
  X(yaw_cmd, )                       /* scenario.yaw_cmd, rad */                            \
  X(cos_yaw, )                       /* its cosine */                                       \
  X(sin_yaw, )                       /* its sine */                                         \
  X(se3_kx, [3])                     /* controller.se3, per unit mass or inertia */         \
  X(se3_kv, [3])                                                                            \
  X(se3_kr, [3])                                                                            \
  X(se3_kw, [3])                                                                            \
  X(indi_phi, [2][2])                /* INDI filter transition over a controller period */  \
  X(indi_k, [3])                     /* controller.indi.k_rate, 1/s */                      \
  /* divergence bounds */                                                                   \
  X(max_rate, )                      /* rad/s */                                            \
  X(cos_max_tilt, )                  /* cos(scenario.max_tilt) */                           \
  X(max_pos_err2, )                  /* scenario.max_pos_error^2, m^2 */                    \
  X(ground_h, )                      /* m */

#define QW_STEP_PAR_FIELD_(name, dims) double name dims;
typedef struct qw_step_par {
  QW_STEP_PAR_LIST(QW_STEP_PAR_FIELD_)
} qw_step_par;
#undef QW_STEP_PAR_FIELD_

// derived quantities filled by qw_model_compile (do not set by hand)
typedef struct qw_derived {
  qw_step_par par;          // what the step reads per vehicle (QW_STEP_PAR_LIST)
  int n_rotor;              // rotors in use, 4..QW_ROTOR_MAX
  double rotor_pos[QW_ROTOR_MAX][3];  // rotor hub, body FRD, m
  double rotor_spin[QW_ROTOR_MAX];    // +1: turns counter-clockwise seen from above, -1: clockwise
  double rotor_c_thrust[QW_ROTOR_MAX];  // c_T of each rotor, N/(rad/s)^2
  double rotor_c_torque[QW_ROTOR_MAX];  // c_Q of each rotor, N m/(rad/s)^2
  double omega_hover[QW_ROTOR_MAX];  // each rotor's speed in a level hover, rad/s
  double inv_dt;            // 1/dt, 1/s
  int ref_still;            // the reference has no sine (scenario.ref_amp all 0)
  int ctrl_every;           // steps between controller instants (controller.frequency)
  double ctrl_dt;           // controller period, s
  double ctrl_inv_dt;       // 1/ctrl_dt, 1/s
  int pos_every;            // steps between position fixes (sensors.pos_rate)
  // wind (src/wind/wind.c, qw_wind_compile)
  int n_gust_time;          // enabled time-domain gusts
  qw_gust_packed gust_time[QW_GUST_MAX];  // them, in schedule order
  int n_gust_dist;          // enabled distance-domain gusts
  qw_gust_packed gust_dist[QW_GUST_MAX];  // them, in schedule order
  double gust_dist_t0;      // earliest start of a distance-domain gust, s
  double mean_final[QW_GUST_MAX][3];  // each time-domain gust's v dir once it changes no more
  double mean_final_sum[3];           // their sum (in schedule order), earth NED, m/s
  double turb_p_scale;      // 4b/pi, the p channel's scale length, m
  qw_turb_filter turb_filter[4];  // normalised filters at the explicit lengths
  int compiled;             // QW_COMPILED once qw_model_compile has succeeded
} qw_derived;

// the const description of a run
typedef struct qw_model {
  qw_vehicle vehicle;
  qw_env env;
  qw_wind wind;
  qw_aero aero;
  qw_controller controller;
  qw_sensors sensors;
  qw_scenario scenario;
  qw_derived derived;
} qw_model;

// ---------------------------------------------------------------- data

// rigid-body state
typedef struct qw_body {
  union {
    struct {
      double pos[3];    // earth NED, m
      double vel[3];    // V_e, earth NED, m/s
      double quat[4];   // body-to-earth attitude, (w, x, y, z), unit
      double rate[3];   // p, q, r, body FRD, rad/s
    };
    double x[13];       // the four above as the integrated state
  };
} qw_body;

// one PID loop's memory
typedef struct qw_pid_state {
  double integ;     // integral of the error
  double d_filt;    // filtered derivative of the measurement
  double prev;      // previous measurement
  int primed;       // prev is valid
} qw_pid_state;

// seeded random number generator (xoshiro256**), with a spare normal
typedef struct qw_rng {
  uint64_t s[4];
  double spare;
  int has_spare;
} qw_rng;

// wind at one instant, all earth NED, m/s (air velocity)
typedef struct qw_wind_sample {
  double shear[3];   // V_wq (with the vertical component)
  double gust[3];    // V_wt, every gust of the schedule
  double turb[3];    // V_wd
  double field[3];   // the gridded field's wind (wind.field)
  double total[3];   // V_w
  double turb_uvw[3];  // V_wd in the turbulence axes (u, v, w), m/s
  double turb_pqr[3];  // angular-rate turbulence p, q, r about the turbulence axes, rad/s
                       // (generated, not applied to the dynamics)
} qw_wind_sample;

// the turbulence's state in one run (src/wind/turbulence.c; part of qw_wind_state)
typedef struct qw_turb_state {
  int started;          // the turbulence has begun (its onset drawn)
  double h;             // height the parameters are for, m (-1: none yet)
  double sigma[3];      // sigma_u, sigma_v, sigma_w in use, m/s
  double length[3];     // filter lengths L_u, L_v, L_w in use (MIL-F-8785C form), m
  double sigma_p;       // p intensity in use, rad/s
  double ds;            // V dt the discrete matrices are for, m (0: none yet)
  uint64_t n_discretise;  // how often the discrete matrices were computed
  qw_turb_filter f[4];  // the filters in use
  double phi[4][QW_TURB_NX][QW_TURB_NX];  // state transition of each channel over ds, 1
  double g[4][QW_TURB_NX][QW_TURB_NX];    // lower factor of its noise covariance, per sigma,
                                          // in the filter's order (state f.order[i]: row i)
  double x[4][QW_TURB_NX];  // filter states of the standard models, per sigma (normalised)
  double uvw[3];        // output, turbulence axes, m/s (dryden-paper: its filter states)
  double pqr[3];        // angular rates, turbulence axes, rad/s
  double earth[3];      // uvw in earth NED, m/s
} qw_turb_state;

// the wind pipeline's per-run state (src/wind/wind.c): what a step keeps between its start,
// its integrator stages and its end
typedef struct qw_wind_state {
  double held[3];       // the wind held over a step, earth NED, m/s: turbulence V_wd plus
                        // the distance-domain gusts (each stage adds it to the mean wind)
  int held_live;        // held is live (turbulence started or a distance gust begun)
  int mean_final;       // the mean wind's shear and time-domain gusts change no more
  double speed;         // V of the turbulence filters and distance gusts this step, m/s
  double h;             // height (earth -z) at the start of this step, m
  double log_h[3];      // shear log cache: height h0 (m), 1/h0 (1/m), ln(h0 / 1 m)
  double gust_dist[QW_GUST_MAX];  // distance flown through the air since each gust of the
                                  // schedule began, m (distance-domain gusts only)
  qw_turb_state turb;   // the turbulence (src/wind/turbulence.c)
} qw_wind_state;

// one command to the vehicle, at one of the levels (units and frames: qw_cmd_level)
typedef struct qw_command {
  qw_cmd_level level;
  double v[QW_CMD_MAX];
} qw_command;

// what the controller sees at an instant (src/sensors.c): the true state with sensors off
typedef struct qw_sensed {
  union {
    qw_body body;    // the four below as one qw_body
    struct {
      double pos[3];   // position, earth NED, m (the last fix)
      double vel[3];   // velocity, earth NED, m/s (the last fix)
      double quat[4];  // attitude estimate, body to earth, (w, x, y, z)
      double rate[3];  // gyro: body rates p, q, r, body FRD, rad/s
    };
  };
  double euler[3];   // roll, pitch, yaw of quat, rad
  double accel[3];   // accelerometer: specific force (acceleration minus gravity) over the
                     // last step, body FRD, m/s^2
  double omega[QW_ROTOR_MAX];  // rotor speeds (as applied over the last step), rad/s
} qw_sensed;

// the sensors' per-run state (src/sensors.c)
typedef struct qw_sensor_state {
  double gyro_bias[3];   // body FRD, rad/s
  double accel_bias[3];  // body FRD, m/s^2
  double vel_prev[3];    // true velocity at the start of the last step, earth NED, m/s
  int fix_count;         // steps until the next position and velocity fix
  qw_rng rng;            // noise stream, seeded from the run's seed, apart from the wind's
} qw_sensor_state;

// what the built-in loops commanded at the last controller instant (qw_data.trace)
typedef struct qw_ctl_trace {
  double vel_cmd[3];    // velocity command, earth NED, m/s
  double att_cmd[3];    // roll, pitch, yaw command, rad
  double rate_cmd[3];   // p, q, r command, rad/s
  double u[4];          // U1 thrust N, U2..U4 moments N m (as commanded)
} qw_ctl_trace;

// the INDI rate loop's memory (src/control_indi.c): the second-order low-pass of the gyro
// and of the rotor moments, each as (value, derivative)
typedef struct qw_indi_state {
  double rate_f[3][2];    // filtered gyro and its derivative, body FRD, rad/s and rad/s^2
  double moment_f[3][2];  // filtered rotor moments B omega^2 (rows 1..3) and their
                          // derivative, body FRD, N m and N m/s
  int primed;             // the filters hold a sample
} qw_indi_state;

// per-run state
typedef struct qw_data {
  double time;          // s
  uint64_t step;        // steps taken
  qw_body body;
  double omega[QW_ROTOR_MAX];      // rotor speeds applied (the first n_rotor), rad/s
  double omega_cmd[QW_ROTOR_MAX];  // rotor speeds commanded, rad/s
  // controller
  qw_pid_state vel_pid[3];
  qw_pid_state rate_pid[3];
  double ref_pos[3];    // position command, earth NED, m
  double ref_vel[3];    // reference velocity, earth NED, m/s
  union {
    qw_ctl_trace trace;   // the four below as one struct
    struct {
      double vel_cmd[3];    // velocity command, earth NED, m/s
      double att_cmd[3];    // roll, pitch, yaw command, rad
      double rate_cmd[3];   // p, q, r command, rad/s
      double u[4];          // U1 thrust N, U2..U4 moments N m (as commanded)
    };
  };
  // control interface (src/control.c)
  qw_command cmd;       // the command of the last controller instant, as given
  int ctrl_due;         // this step is a controller instant (set by qw_step1)
  int ctrl_count;       // steps until the next controller instant
  double omega_ctrl[QW_ROTOR_MAX];  // the controller's rotor speeds, before the delay, rad/s
  double delay_line[QW_DELAY_MAX][QW_ROTOR_MAX];  // rotor speeds on their way, rad/s
  int delay_head;       // oldest entry of delay_line
  uint64_t n_clamped;   // command values clamped to the vehicle's limits
  uint64_t fault_step;  // QW_DIV_COMMAND: the step, value index and value of the fault
  int fault_index;
  double fault_value;
  qw_sensed sensed;     // what the controller saw at the last step (src/sensors.c)
  qw_sensor_state sensor;
  qw_indi_state indi;
  qw_wind_state wind_state;  // the wind pipeline's state (src/wind/wind.c)
  qw_rng rng;
  uint64_t seed;
  // outputs of the last step
  qw_wind_sample wind;  // wind at data->time
  double airspeed[3];   // V_k = V_e - V_w, earth NED, m/s
  double euler[3];      // roll gamma, pitch theta, yaw psi, rad
  int diverged;         // 0, or a QW_DIV_* code
} qw_data;

// qw_derived.compiled of a compiled model (a zeroed or default model has 0)
#define QW_COMPILED 0x51C0DE

// how a run ends: the one list of the divergence codes, as X(enum, value, name, description);
// the name is what the files write (runs.csv, runs.h5, summary.json: "" for none) and
// qw_divergence_parse reads; the description is qw_divergence_name's
#define QW_DIVERGENCE_LIST(X)                                                                  \
  X(QW_OK, 0, "", "none")                                                                      \
  X(QW_DIV_NONFINITE, 1, "nonfinite", "state not finite (NaN or Inf)")                         \
  X(QW_DIV_TILT, 2, "tilt", "tilt past scenario.max_tilt")                                     \
  X(QW_DIV_POSITION, 3, "position", "position error past scenario.max_pos_error")              \
  X(QW_DIV_RATE, 4, "rate", "body rate past scenario.max_rate")                                \
  X(QW_DIV_GROUND, 5, "ground", "reached the ground (scenario.ground_h)")                      \
  X(QW_DIV_COMMAND, 6, "command",                                                              \
    "command not finite, past a limit (controller.on_limit stop) or refused")                  \
  X(QW_DIV_FIELD, 7, "field", "left the wind field's grid or frames (wind.field.outside stop)")

// the codes (and QW_ERR_NOT_COMPILED: a usage error, not a flight's)
#define QW_DIVERGENCE_ENUM_(e, v, name, text) e = v,
enum {
  QW_ERR_NOT_COMPILED = -1,  // qw_reset or qw_step on a model qw_model_compile did not accept
  QW_DIVERGENCE_LIST(QW_DIVERGENCE_ENUM_)
  QW_DIV_COUNT               // codes 0 .. QW_DIV_COUNT - 1
};
#undef QW_DIVERGENCE_ENUM_

// running statistics over the window (Welford)
typedef struct qw_stat {
  double n, mean, m2, min, max;
} qw_stat;

typedef struct qw_stats {
  qw_stat pos_err[3];   // position - command, earth NED, m
  qw_stat euler[3];     // roll, pitch, yaw, rad
  qw_stat err_norm;     // |position - command|, m
  double t0, t1;        // window actually covered, s
} qw_stats;

#ifdef __cplusplus
}
#endif
#endif
