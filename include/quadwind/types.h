// quadwind: model (const description) and data (per-run state) types.
// Units SI, angles in radians. Frames: earth NED (x north, y east, z down,
// height h = -z); body FRD (x forward, y right, z down).
#ifndef QUADWIND_TYPES_H
#define QUADWIND_TYPES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------- enums

// rotor layout of the mixer
typedef enum qw_layout { QW_LAYOUT_PLUS = 0, QW_LAYOUT_X = 1 } qw_layout;

// fixed-step integrator
typedef enum qw_integrator {
  QW_INT_RK4 = 0,        // classical Runge-Kutta, order 4 (default)
  QW_INT_EULER = 1,      // explicit Euler, order 1 (for comparison only)
  QW_INT_RK4_RICH = 2    // RK4 + Richardson extrapolation, order 5 (reference)
} qw_integrator;

// turbulence model
typedef enum qw_turb_model {
  QW_TURB_DRYDEN_PAPER = 0,  // the paper's first-order G_x, G_y, G_z
  QW_TURB_COUNT
} qw_turb_model;

// what the turbulence filters take as V
typedef enum qw_turb_speed {
  QW_TURB_V_RELATIVE = 0,  // |V_e - (V_wq + V_wt)|, floored at v_floor
  QW_TURB_V_FIXED = 1      // the constant v_fixed
} qw_turb_speed;

// unit of the horizontal velocity PID output
typedef enum qw_tilt_unit {
  QW_TILT_DEG = 0,    // output is the tilt command in degrees (default)
  QW_TILT_RAD = 1,    // output is the tilt command in radians
  QW_TILT_ACCEL = 2   // output is acceleration, m/s^2, tilt = atan(a/g)
} qw_tilt_unit;

// the drag moment M_wb
typedef enum qw_drag_moment {
  QW_DRAG_MOMENT_PAPER = 0,   // as the paper writes it: +1/2 rho V^2 c d S, no sign
  QW_DRAG_MOMENT_SIGNED = 1,  // with sgn(V_k) like the drag force
  QW_DRAG_MOMENT_NONE = 2     // drag force only
} qw_drag_moment;

// scenario kind
typedef enum qw_scenario_kind {
  QW_SCN_HOVER = 0,    // hold a fixed point
  QW_SCN_TRACK = 1,    // follow offset + amplitude * sin(omega t) per axis
  QW_SCN_OPEN_LOOP = 2 // rotor speeds fixed by the scenario, no controller
} qw_scenario_kind;

// ---------------------------------------------------------------- model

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
} qw_vehicle;

// environment
typedef struct qw_env {
  double rho;      // air density, kg/m^3
  double gravity;  // g, m/s^2 (acts along earth +z, NED down)
} qw_env;

// log-law wind shear V_wq
typedef struct qw_shear {
  int enabled;
  double t_start;  // s
  double v_ref;    // V'_wq, wind speed at h_ref, m/s
  double h_ref;    // h', m
  double z0;       // Z_0, surface roughness, m
  double azimuth;  // direction the air moves toward, from north (earth x) to east, rad
} qw_shear;

// 1-cosine discrete gust V_wt (time-domain form)
typedef struct qw_gust {
  int enabled;
  double t_start;    // s
  double t_peak;     // t_m, time from start to peak, s
  double v_peak;     // V_wtm, m/s
  double azimuth;    // direction the air moves toward, rad
  double elevation;  // above the horizon (positive: air moves up, earth -z), rad
} qw_gust;

// turbulence V_wd
typedef struct qw_turbulence {
  int enabled;
  qw_turb_model model;
  double t_start;     // s
  double sigma[3];    // sigma_x, sigma_y, sigma_z, m/s
  double length[3];   // L_x, L_y, L_z, m
  qw_turb_speed speed;
  double v_floor;     // lower bound on V, m/s
  double v_fixed;     // V when speed == QW_TURB_V_FIXED, m/s
} qw_turbulence;

// the whole wind field
typedef struct qw_wind {
  qw_shear shear;
  qw_gust gust;
  qw_turbulence turb;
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
} qw_controller;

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
  double open_loop_omega[4];  // rotor speeds in open-loop mode, rad/s
  double stats_t0;       // statistics window start, s
  double stats_t1;       // window end, s (<= 0: to the end of the run)
  double log_rate;       // time series samples per second (0: no time series)
  // divergence bounds
  double max_tilt;       // rad
  double max_pos_error;  // m
  double max_rate;       // rad/s
  double ground_h;       // the vehicle reaching this height (m) ends the run
} qw_scenario;

// derived quantities filled by qw_model_compile (do not set by hand)
typedef struct qw_derived {
  double rotor_pos[4][2];   // rotor (x, y) in body FRD, m
  double rotor_spin[4];     // +1: turns counter-clockwise seen from above
  double mix[4][4];         // [U1 U2 U3 U4] = mix * [w1^2 .. w4^2]
  double unmix[4][4];       // inverse of mix
  double torque_max[3];     // largest roll, pitch, yaw moment, N m
  double omega_hover;       // rad/s
  double ln_h_ref_z0;       // ln(h'/Z0)
  double ln_z0;             // ln(Z0)
  double turb_var[3];       // stationary variance of each turbulence axis, (m/s)^2
  double d_alpha;           // derivative low-pass gain per step, 1 - exp(-dt/d_tau)
  double thrust_max;        // 4 c_T omega_max^2, N
  double inv_mass;          // 1/m, 1/kg
  double inv_inertia[3];    // 1/J_x, 1/J_y, 1/J_z
  double inv_dt;            // 1/dt, 1/s
  double cos_max_tilt;      // cos(scenario.max_tilt)
  double shear_dir[3];      // unit vector, earth NED
  double gust_dir[3];       // unit vector, earth NED
  int compiled;
} qw_derived;

// the const description of a run
typedef struct qw_model {
  qw_vehicle vehicle;
  qw_env env;
  qw_wind wind;
  qw_aero aero;
  qw_controller ctrl;
  qw_scenario scn;
  qw_derived der;
} qw_model;

// ---------------------------------------------------------------- data

// rigid-body state
typedef struct qw_body {
  double pos[3];    // earth NED, m
  double vel[3];    // V_e, earth NED, m/s
  double quat[4];   // body-to-earth attitude, (w, x, y, z), unit
  double rate[3];   // p, q, r, body FRD, rad/s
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
  double shear[3];   // V_wq
  double gust[3];    // V_wt
  double turb[3];    // V_wd
  double total[3];   // V_w
} qw_wind_sample;

// per-run state
typedef struct qw_data {
  double time;          // s
  uint64_t step;        // steps taken
  qw_body body;
  double omega[4];      // rotor speeds applied, rad/s
  double omega_cmd[4];  // rotor speeds commanded, rad/s
  // controller
  qw_pid_state vel_pid[3];
  qw_pid_state rate_pid[3];
  double ref_pos[3];    // position command, earth NED, m
  double ref_vel[3];    // reference velocity, earth NED, m/s
  double vel_cmd[3];    // velocity command, earth NED, m/s
  double att_cmd[3];    // roll, pitch, yaw command, rad
  double rate_cmd[3];   // p, q, r command, rad/s
  double u[4];          // U1 thrust N, U2..U4 moments N m (as commanded)
  // turbulence
  double turb_state[3]; // filter output, turbulence axes, m/s
  double turb_v;        // V used by the filters this step, m/s
  int turb_started;
  qw_rng rng;
  uint64_t seed;
  // outputs of the last step
  qw_wind_sample wind;  // wind at data->time
  double airspeed[3];   // V_k = V_e - V_w, earth NED, m/s
  double euler[3];      // roll gamma, pitch theta, yaw psi, rad
  int diverged;         // 0, or a QW_DIV_* code
} qw_data;

// divergence codes
enum {
  QW_OK = 0,
  QW_DIV_NONFINITE = 1,
  QW_DIV_TILT = 2,
  QW_DIV_POSITION = 3,
  QW_DIV_RATE = 4,
  QW_DIV_GROUND = 5
};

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
