// The batched step's internals (src/batch.c, src/batch_kernel.h): the structure of arrays
// and what the kernels of each width share. Not installed.
#ifndef QUADWIND_BATCH_INTERNAL_H
#define QUADWIND_BATCH_INTERNAL_H

#include <string.h>

#include "internal.h"
#include "quadwind/batch.h"

// rows of the structure of arrays, each b->np doubles (vehicle j at row[j])
enum {
  QB_POS = 0,                         // earth NED, m (the four body rows in qw_body order)
  QB_VEL = 3,                         // earth NED, m/s
  QB_QUAT = 6,                        // body to earth (w, x, y, z)
  QB_RATE = 10,                       // body FRD, rad/s
  QB_OMEGA = 13,                      // rotor speeds applied, rad/s
  QB_OMEGA_CMD = QB_OMEGA + QW_ROTOR_MAX,     // commanded (after the delay), rad/s
  QB_OMEGA_CTRL = QB_OMEGA_CMD + QW_ROTOR_MAX,  // the controller's, rad/s
  QB_EULER = QB_OMEGA_CTRL + QW_ROTOR_MAX,      // roll, pitch, yaw, rad
  QB_VPID = QB_EULER + 3,             // velocity PIDs: 3 x (integ, d_filt, prev)
  QB_RPID = QB_VPID + 9,              // rate PIDs: 3 x (integ, d_filt, prev)
  QB_U = QB_RPID + 9,                 // thrust N, moments N m (as commanded)
  QB_VEL_CMD = QB_U + 4,              // earth NED, m/s
  QB_ATT_CMD = QB_VEL_CMD + 3,        // rad
  QB_RATE_CMD = QB_ATT_CMD + 3,       // rad/s
  QB_SHEAR = QB_RATE_CMD + 3,         // outputs of the last step: wind shear, earth NED, m/s
  QB_GUST = QB_SHEAR + 3,             // gusts, earth NED, m/s
  QB_HELD = QB_GUST + 3,              // the wind held over a step, earth NED, m/s
  QB_SPEED = QB_HELD + 3,             // V of the turbulence filters this step, m/s
  QB_H = QB_SPEED + 1,                // height at the step's start, m
  QB_LOGH = QB_H + 1,                 // shear log cache: h0, 1/h0, ln h0
  QB_GDIST = QB_LOGH + 3,             // distance flown since each gust of the schedule began, m
  QB_TURB = QB_GDIST + QW_GUST_MAX,   // turbulence in its axes (u, v, w), m/s
  QB_TEARTH = QB_TURB + 3,            // turbulence in earth NED, m/s
  QB_ST = QB_TEARTH + 3,              // statistics: 7 x (mean, m2, min, max): position error
                                      // x, y, z, roll, pitch, yaw, |position error|
  QB_RNG = QB_ST + 28,                // the generator (qw_rng): s[0..3] (their bits), spare,
  QB_RNG_SPARE = QB_RNG + 4,          // has_spare (1.0 or 0.0); copied into lane[j].rng
  QB_RNG_HAS = QB_RNG_SPARE + 1,      // only where scalar code draws or reads it
  QB_ALIVE = QB_RNG_HAS + 1,          // 1 flying, 0 diverged
  QB_INDI = QB_ALIVE + 1,             // INDI filters: 3 x (rate, its derivative), then
                                      // 3 x (rotor moment, its derivative) (qw_indi_state)
  QB_SENSE = QB_INDI + 12,            // sensors on: what the controller sees at the step's
                                      // start (qw_sensed): position, velocity, quaternion,
                                      // rates as QB_POS .. QB_RATE, then roll, pitch, yaw
  QB_DELAY = QB_SENSE + 16,           // delay line: controller.delay x QW_ROTOR_MAX
  QB_FIELDS = QB_DELAY                // rows without the delay line
};

// per-vehicle parameters (src/batch_params.c): the model values the kernel reads, as it
// forms them, in blocks of QP_COUNT rows of one chunk's lanes (qw_batch.par)
enum {
  QP_V_REF = 0, QP_ALPHA, QP_LN_H_REF, QP_LN_Z0, QP_LN_H_REF_Z0, QP_Z0, QP_V_VERTICAL,
  QP_SHEAR_DIR,                          // 3: earth NED
  QP_MIX = QP_SHEAR_DIR + 3,             // 4 x QW_ROTOR_MAX: qw_derived.mix
  QP_NEG_K_FLAP = QP_MIX + 4 * QW_ROTOR_MAX, QP_L_FLAP, QP_NEG_L_FLAP,
  QP_DRAG_Q,                             // 3: rho/2 c_drag area
  QP_ARM = QP_DRAG_Q + 3, QP_INV_MASS, QP_GRAVITY, QP_MASS,
  QP_J_DIFF,                             // 3: J_z - J_y, J_x - J_z, J_y - J_x
  QP_INV_J = QP_J_DIFF + 3,              // 3
  QP_PID = QP_INV_J + 3,                 // 6 loops (velocity x, y, z; rate p, q, r) of:
  QP_KP = 0, QP_NEG_KD, QP_KI, QP_I_LIMIT, QP_OUT_LIMIT, QP_PID_N,
  QP_D_ALPHA = QP_PID + 6 * QP_PID_N,
  QP_POS_KP, QP_VEL_MAX = QP_POS_KP + 3, QP_ATT_KP = QP_VEL_MAX + 3, QP_RATE_MAX = QP_ATT_KP + 3,
  QP_TORQUE_MAX = QP_RATE_MAX + 3, QP_TILT_MAX = QP_TORQUE_MAX + 3, QP_THRUST_MAX,
  QP_UNMIX,                              // QW_ROTOR_MAX x 4: qw_derived.unmix
  QP_W2_LO = QP_UNMIX + 4 * QW_ROTOR_MAX,  // QW_ROTOR_MAX
  QP_W2_HI = QP_W2_LO + QW_ROTOR_MAX,      // QW_ROTOR_MAX
  QP_FF_VELOCITY = QP_W2_HI + QW_ROTOR_MAX, QP_YAW_CMD, QP_MOTOR_A, QP_MOTOR_MEAN,
  QP_V_FIXED, QP_V_FLOOR,
  QP_TURB_TAU_L,                         // 3: L_u, 2/3 L_v, 2/3 L_w (tau = this / V)
  QP_TURB_VAR = QP_TURB_TAU_L + 3,       // 3
  QP_TURB_AXES = QP_TURB_VAR + 3,        // 3 x 3: qw_derived.turb_axes
  QP_TURB_IDENTITY = QP_TURB_AXES + 9,   // 1: turb_axes is the identity (not applied)
  QP_MAX_RATE, QP_COS_MAX_TILT, QP_MAX_POS_ERR2, QP_GROUND_H,
  QP_INERTIA,                            // 3: J_x, J_y, J_z
  QP_SE3_KX = QP_INERTIA + 3,            // 3 each: controller.se3
  QP_SE3_KV = QP_SE3_KX + 3, QP_SE3_KR = QP_SE3_KV + 3, QP_SE3_KW = QP_SE3_KR + 3,
  QP_COS_YAW = QP_SE3_KW + 3, QP_SIN_YAW,  // of scenario.yaw_cmd
  QP_INDI_PHI,                           // 2 x 2: the INDI filter's transition (qw_indi_state)
  QP_INDI_K = QP_INDI_PHI + 4,           // 3: controller.indi.k_rate
  QP_COUNT = QP_INDI_K + 3
};

// m's parameters into p[k * stride] (src/batch_params.c)
void qb_params_fill(const qw_model* m, double* p, int stride);

// the batch
struct qw_batch {
  qw_model m;             // the batch's own copy of its first vehicle's model: what every
                          // vehicle shares is read from it (qw_batch_compatible)
  qw_model* models;       // the distinct models, copied (models[0] is m)
  qw_data* inits;         // each one's start from seed 0: a benign state for a lane that
                          // does not fly (diverged, or padding)
  int nmodels;
  int* mi;                // per vehicle: its model, models[mi[j]] (the scalar code reads it)
  double* par;            // the parameters: one block of QP_COUNT x width (every vehicle
                          // of one model), or one per chunk (par_each)
  int par_each;
  int any_v_vertical;     // some vehicle has a vertical mean wind
  int all_axes_identity;  // every vehicle's turbulence axes are the identity
  int n, np, width;       // vehicles, rows' length (n rounded up to the width), lane width
  int nrows;              // rows allocated
  double* soa;            // nrows x np
  qw_data* lane;          // per vehicle: its cold state (turbulence filters, counters; its
                          // generator is in the rows, QB_RNG) and, once it diverged, its
                          // state where it did
  qw_batch_result* res;   // per vehicle
  // shared by every vehicle (lockstep)
  uint64_t step;
  double time;
  int ctrl_count, ctrl_due;
  int vpid_primed, rpid_primed;  // the velocity and rate PIDs hold a previous measurement
  int turb_started;       // the turbulence has begun (at the step's start)
  int turb_live_end;      // it has by the step's end
  int held_live;          // the held wind is live
  int vector_turb;        // the paper's Dryden with explicit parameters: in the kernel
  int indi_vec;           // INDI in the kernel (its filters in QB_INDI)
  int indi_primed;        // the INDI filters hold a sample
  int lane_sense;         // sensors on: each vehicle's sensors step by step (src/sensors.c)
  int delay_head;
  int alive;              // vehicles still flying
  double ref_pos[3], ref_vel[3];  // the reference at the step's start, earth NED
  double ref_acc[3];      // and its acceleration as the SE(3) controller forms it, m/s^2
  double cmd_ref_pos[3], cmd_ref_vel[3];  // the reference at the last controller instant
  int cmd_kind;           // the last instant's command: 0 none yet, 1 the model's own
                          // controller's, 2 given (qw_batch_step_cmd)
  double gst[3][3][QW_GUST_MAX];  // time-domain gust values at each rk4 call's t, t+h/2, t+h
  double gust_end[3];     // the time-domain gusts at the step's end, earth NED, m/s
  // statistics: the window's samples so far (the same for every vehicle flying)
  double stats_n, stats_t0, stats_t1;
  int stats_due;          // this step's end is in the window
  double stats_n_next;    // stats_n after this step's sample
  double stats_ref[3];    // the reference at the step's end, earth NED, m
};

// vehicle j's model (j < n), or the first (padding)
static inline const qw_model* qb_model_of(const qw_batch* b, int j) {
  return j < b->n ? &b->models[b->mi[j]] : &b->m;
}

static inline double* qb_row(const qw_batch* b, int f) { return b->soa + (size_t)f * (size_t)b->np; }

// vehicle j's generator from its rows, and into them
static inline void qb_rng_get(const qw_batch* b, int j, qw_rng* r) {
  for (int k = 0; k < 4; k++) memcpy(&r->s[k], qb_row(b, QB_RNG + k) + j, sizeof r->s[k]);
  r->spare = qb_row(b, QB_RNG_SPARE)[j];
  r->has_spare = qb_row(b, QB_RNG_HAS)[j] != 0.0;
}
static inline void qb_rng_put(qw_batch* b, int j, const qw_rng* r) {
  for (int k = 0; k < 4; k++) memcpy(qb_row(b, QB_RNG + k) + j, &r->s[k], sizeof r->s[k]);
  qb_row(b, QB_RNG_SPARE)[j] = r->spare;
  qb_row(b, QB_RNG_HAS)[j] = r->has_spare ? 1.0 : 0.0;
}

// what the kernel is asked: the command level and values (NULL: the built-in controller)
typedef struct qb_cmd {
  const double* v;
  size_t stride;
  qw_cmd_level level;
} qb_cmd;

// the kernels: one step of vehicles [j0, j1) (multiples of the width); shared state is
// read from b and updated by the caller (src/batch.c)
void qb_step_w1(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w2(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w4(qw_batch* b, int j0, int j1, const qb_cmd* c);
void qb_step_w8(qw_batch* b, int j0, int j1, const qb_cmd* c);

// per-vehicle work the kernels hand to scalar code (src/batch.c)
void qb_lane_turb(qw_batch* b, int j);                        // turbulence step or onset
void qb_lane_mixer(const qw_batch* b, int j, const double u[4], double* omega);
int qb_lane_check(qw_batch* b, int j, qw_command* c);         // the command check
// end vehicle j's flight with code after `steps` steps (its lane then flies on masked)
void qb_lane_diverged(qw_batch* b, int j, int code, uint64_t steps);

#endif
