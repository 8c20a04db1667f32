// The batched step's per-vehicle parameters (docs/performance.md, "Parameter points in a
// batch"): which of a model's values may differ between the vehicles of one batch, and those
// values as the kernel reads them, one row per parameter. Both lists are here, side by side:
// a value may be cleared by `normalise` only if the kernel reads it from the rows (qb_params)
// or only the scalar code reads it, through the vehicle's own model (qb_model_of).
#include <string.h>

#include "batch_internal.h"

// m with every value a vehicle may have of its own set to zero: two models fly in one batch
// when what is left is the same, byte for byte
static void normalise(qw_model* m) {
  qw_vehicle* v = &m->vehicle;
  v->mass = v->arm = v->k_flap = v->l_flap = v->c_thrust = v->c_torque = 0.0;
  v->omega_min = v->omega_max = 0.0;
  for (int i = 0; i < 3; i++) v->inertia[i] = v->c_drag[i] = v->area[i] = 0.0;
  v->motor_tau = v->motor_tau > 0.0 ? 1.0 : 0.0;  // a lag or none is shared
  m->env.rho = m->env.gravity = 0.0;
  qw_shear* sh = &m->wind.shear;
  sh->v_ref = sh->h_ref = sh->z0 = sh->azimuth = sh->alpha = sh->v_vertical = 0.0;
  qw_turbulence* tb = &m->wind.turb;
  for (int i = 0; i < 3; i++) tb->sigma[i] = tb->length[i] = 0.0;
  tb->v_floor = tb->v_fixed = tb->w20 = tb->h_min = tb->span = tb->v_tol = 0.0;
  tb->severity = 0;
  tb->poe_level = 0;
  qw_controller* k = &m->controller;
  for (int i = 0; i < 3; i++) {
    k->pos_kp[i] = k->att_kp[i] = k->vel_max[i] = k->rate_max[i] = 0.0;
    memset(&k->vel[i], 0, sizeof k->vel[i]);
    memset(&k->rate[i], 0, sizeof k->rate[i]);
  }
  k->d_tau = k->tilt_max = k->ff_velocity = 0.0;
  memset(&k->se3, 0, sizeof k->se3);    // the scalar controllers: each vehicle's own model
  memset(&k->indi, 0, sizeof k->indi);
  qw_sensors* se = &m->sensors;
  se->gyro_noise = se->gyro_bias_walk = se->accel_noise = se->accel_bias_walk = 0.0;
  se->att_noise = se->pos_noise = se->vel_noise = 0.0;
  qw_scenario* s = &m->scenario;
  s->yaw_cmd = s->max_tilt = s->max_pos_error = s->max_rate = s->ground_h = 0.0;
  for (int i = 0; i < 3; i++)
    s->init_pos[i] = s->init_vel[i] = s->init_euler[i] = s->init_rates[i] = 0.0;
  for (int i = 0; i < QW_ROTOR_MAX; i++) s->open_loop_omega[i] = 0.0;
  // what the compiler derives from them
  qw_derived* d = &m->derived;
  memset(d->rotor_pos, 0, sizeof d->rotor_pos);
  memset(d->rotor_c_thrust, 0, sizeof d->rotor_c_thrust);
  memset(d->rotor_c_torque, 0, sizeof d->rotor_c_torque);
  memset(d->rotor_w2_lo, 0, sizeof d->rotor_w2_lo);
  memset(d->rotor_w2_hi, 0, sizeof d->rotor_w2_hi);
  memset(d->mix, 0, sizeof d->mix);
  memset(d->unmix, 0, sizeof d->unmix);
  memset(d->torque_max, 0, sizeof d->torque_max);
  memset(d->omega_hover, 0, sizeof d->omega_hover);
  memset(d->turb_var, 0, sizeof d->turb_var);
  memset(d->inv_inertia, 0, sizeof d->inv_inertia);
  memset(d->drag_k, 0, sizeof d->drag_k);
  memset(d->inertia_diff, 0, sizeof d->inertia_diff);
  memset(d->shear_dir, 0, sizeof d->shear_dir);
  memset(d->turb_axes, 0, sizeof d->turb_axes);
  memset(d->turb_filter, 0, sizeof d->turb_filter);
  d->turb_axes_identity = 0;
  d->ln_h_ref_z0 = d->ln_z0 = d->d_alpha = d->thrust_max = d->inv_mass = 0.0;
  d->motor_a = d->motor_mean = d->cos_max_tilt = d->ln_h_ref = d->turb_p_scale = 0.0;
  // packed gusts past the counts (a recompiled model may keep earlier ones there)
  for (int g = d->n_gust_time; g < QW_GUST_MAX; g++) memset(&d->gust_time[g], 0, sizeof d->gust_time[g]);
  for (int g = d->n_gust_dist; g < QW_GUST_MAX; g++) memset(&d->gust_dist[g], 0, sizeof d->gust_dist[g]);
}

int qw_batch_compatible(const qw_model* a, const qw_model* b) {
  if (!a || !b || a->derived.compiled != QW_COMPILED || b->derived.compiled != QW_COMPILED) return 0;
  if (a == b) return 1;
  static _Thread_local qw_model na, nb;  // 7 kB each: off the caller's stack
  memcpy(&na, a, sizeof na);
  memcpy(&nb, b, sizeof nb);
  normalise(&na);
  normalise(&nb);
  // byte by byte (padding included: bytes that differ there only keep two models apart)
  const unsigned char *x = (const unsigned char*)&na, *y = (const unsigned char*)&nb;
  for (size_t i = 0; i < sizeof na; i++)
    if (x[i] != y[i]) return 0;
  return 1;
}

uint64_t qw_batch_key(const qw_model* m) {
  if (!m) return 0;
  static _Thread_local qw_model nm;
  memcpy(&nm, m, sizeof nm);
  normalise(&nm);
  const unsigned char* p = (const unsigned char*)&nm;
  uint64_t h = 0xcbf29ce484222325u;  // FNV-1a
  for (size_t i = 0; i < sizeof nm; i++) h = (h ^ p[i]) * 0x100000001b3u;
  return h;
}

// m's parameters into p[k * stride], k < QP_COUNT, each as the kernel would form it from m
void qb_params_fill(const qw_model* m, double* p, int stride) {
#define SET(k, x) p[(size_t)(k) * (size_t)stride] = (x)
  const qw_vehicle* v = &m->vehicle;
  const qw_derived* d = &m->derived;
  const qw_shear* sh = &m->wind.shear;
  const qw_turbulence* tb = &m->wind.turb;
  const qw_controller* k = &m->controller;
  const qw_scenario* s = &m->scenario;
  SET(QP_V_REF, sh->v_ref);
  SET(QP_ALPHA, sh->alpha);
  SET(QP_LN_H_REF, d->ln_h_ref);
  SET(QP_LN_Z0, d->ln_z0);
  SET(QP_LN_H_REF_Z0, d->ln_h_ref_z0);
  SET(QP_Z0, sh->z0);
  SET(QP_V_VERTICAL, sh->v_vertical != 0.0 ? sh->v_vertical : 0.0);  // x - +0 is x
  for (int i = 0; i < 3; i++) SET(QP_SHEAR_DIR + i, d->shear_dir[i]);
  for (int r = 0; r < 4; r++)
    for (int i = 0; i < QW_ROTOR_MAX; i++) SET(QP_MIX + r * QW_ROTOR_MAX + i, d->mix[r][i]);
  SET(QP_NEG_K_FLAP, -v->k_flap);
  SET(QP_L_FLAP, v->l_flap);
  SET(QP_NEG_L_FLAP, -v->l_flap);
  const double half_rho = 0.5 * m->env.rho;
  for (int i = 0; i < 3; i++) SET(QP_DRAG_Q + i, half_rho * v->c_drag[i] * v->area[i]);
  SET(QP_ARM, v->arm);
  SET(QP_INV_MASS, d->inv_mass);
  SET(QP_GRAVITY, m->env.gravity);
  SET(QP_MASS, v->mass);
  const double* J = v->inertia;
  SET(QP_J_DIFF + 0, J[2] - J[1]);
  SET(QP_J_DIFF + 1, J[0] - J[2]);
  SET(QP_J_DIFF + 2, J[1] - J[0]);
  for (int i = 0; i < 3; i++) SET(QP_INV_J + i, d->inv_inertia[i]);
  for (int l = 0; l < 6; l++) {
    const qw_pid* g = l < 3 ? &k->vel[l] : &k->rate[l - 3];
    int b = QP_PID + QP_PID_N * l;
    SET(b + QP_KP, g->kp);
    SET(b + QP_NEG_KD, -g->kd);
    SET(b + QP_KI, g->ki);
    SET(b + QP_I_LIMIT, g->i_limit);
    SET(b + QP_OUT_LIMIT, g->out_limit);
  }
  SET(QP_D_ALPHA, d->d_alpha);
  for (int i = 0; i < 3; i++) {
    SET(QP_POS_KP + i, k->pos_kp[i]);
    SET(QP_VEL_MAX + i, k->vel_max[i]);
    SET(QP_ATT_KP + i, k->att_kp[i]);
    SET(QP_RATE_MAX + i, k->rate_max[i]);
    SET(QP_TORQUE_MAX + i, d->torque_max[i]);
  }
  SET(QP_TILT_MAX, k->tilt_max);
  SET(QP_THRUST_MAX, d->thrust_max);
  for (int i = 0; i < QW_ROTOR_MAX; i++) {
    for (int c = 0; c < 4; c++) SET(QP_UNMIX + 4 * i + c, d->unmix[i][c]);
    SET(QP_W2_LO + i, d->rotor_w2_lo[i]);
    SET(QP_W2_HI + i, d->rotor_w2_hi[i]);
  }
  SET(QP_FF_VELOCITY, k->ff_velocity);
  SET(QP_YAW_CMD, s->yaw_cmd);
  double a = 0.0, mean = 0.0;
  if (v->motor_tau > 0.0) {
    double r = s->dt / v->motor_tau;
    a = exp(-r);
    mean = (1.0 - a) / r;
  }
  SET(QP_MOTOR_A, a);
  SET(QP_MOTOR_MEAN, mean);
  SET(QP_V_FIXED, tb->v_fixed);
  SET(QP_V_FLOOR, tb->v_floor);
  for (int i = 0; i < 3; i++) {
    SET(QP_TURB_TAU_L + i, (i == 0 ? 1.0 : 2.0 / 3.0) * tb->length[i]);
    SET(QP_TURB_VAR + i, d->turb_var[i]);
    for (int c = 0; c < 3; c++) SET(QP_TURB_AXES + 3 * i + c, d->turb_axes[i][c]);
  }
  SET(QP_TURB_IDENTITY, d->turb_axes_identity ? 1.0 : 0.0);
  SET(QP_MAX_RATE, s->max_rate);
  SET(QP_COS_MAX_TILT, d->cos_max_tilt);
  SET(QP_MAX_POS_ERR2, s->max_pos_error * s->max_pos_error);
  SET(QP_GROUND_H, s->ground_h);
  for (int i = 0; i < 3; i++) {
    SET(QP_INERTIA + i, v->inertia[i]);
    SET(QP_SE3_KX + i, k->se3.kx[i]);
    SET(QP_SE3_KV + i, k->se3.kv[i]);
    SET(QP_SE3_KR + i, k->se3.kr[i]);
    SET(QP_SE3_KW + i, k->se3.kw[i]);
  }
  double phi[2][2];
  qw_indi_filter_phi(k->indi.f_cut, k->indi.zeta, d->ctrl_dt, phi);
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 2; c++) SET(QP_INDI_PHI + 2 * r + c, phi[r][c]);
  for (int i = 0; i < 3; i++) SET(QP_INDI_K + i, k->indi.k_rate[i]);
  SET(QP_COS_YAW, cos(s->yaw_cmd));
  SET(QP_SIN_YAW, sin(s->yaw_cmd));
#undef SET
}
