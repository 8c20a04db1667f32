// The batched step's kernel, written once over lanes of QW_W vehicles (src/lanes.h) and
// compiled at each width by src/batch_w1.c, batch_w4.c, batch_w8.c. It is qw_step (src/sim.c)
// lane by lane, in its order and with its arithmetic, operation for operation, so that at
// width 1 a vehicle's flight is bit-identical to qw_step's; the vector maths (src/vmath.h)
// is the only difference at widths 4 and 8. What is the same for every vehicle (time,
// controller instants, reference, time-domain gusts) is computed once by src/batch.c.
// docs/performance.md, "Batched step".
#include "batch_internal.h"
#include "lanes.h"
#include "vmath.h"
#include "vrng.h"
#include "wind_internal.h"

// the rotor arrays are filled to the model's rotor count, which the compiler cannot see
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#define QB_CAT2(a, b) a##b
#define QB_CAT(a, b) QB_CAT2(a, b)
#define QB_STEP QB_CAT(qb_step_w, QW_W)

// one chunk of QW_W vehicles: its rows at column j
typedef struct chunk {
  qw_batch* b;
  const qw_model* m;   // what every vehicle shares (the first's model)
  const double* par;   // the lanes' parameters (QP_*): the chunk's block, or (each = 0)
                       // the one model's, a value each
  int j;
  int each;            // each lane its own parameters
} chunk;

// parameter k of the chunk's lanes (src/batch_params.c)
static inline vd P(const chunk* c, int k) {
  return c->each ? vload(c->par + (size_t)k * QW_W) : v1(c->par[k]);
}

static inline vd ld(const chunk* c, int f) { return vload(qb_row(c->b, f) + c->j); }
static inline void st(const chunk* c, int f, vd v) { vstore(qb_row(c->b, f) + c->j, v); }
// rows of integers (their bits in the doubles' place: the generators')
static inline vu ldu(const chunk* c, int f) {
  vu v;
  memcpy(&v, qb_row(c->b, f) + c->j, sizeof v);
  return v;
}
static inline void stu(const chunk* c, int f, vu v) { memcpy(qb_row(c->b, f) + c->j, &v, sizeof v); }

// row f of the state as the controller sees it (QB_POS .. QB_RATE, QB_EULER): the sensed
// rows with the sensors on (src/batch.c, lane_sense), else the true state
static inline vd ldy(const chunk* c, int f) {
  if (!c->b->lane_sense) return ld(c, f);
  return ld(c, f >= QB_EULER ? QB_SENSE + 13 + (f - QB_EULER) : QB_SENSE + f);
}

// sgn as src/aero.c: 1, -1 or 0
static inline vd vsgn(vd x) {
  return vsel(x > v1(0.0), v1(1.0), vsel(x < v1(0.0), v1(-1.0), v1(0.0)));
}

// a packed gust's 1-cosine profile at x (wind_internal.h, qw_one_cosine)
static inline vd qv_one_cosine(const qw_gust_packed* g, vd x) {
  const double vp = g->v_peak, rise = g->rise, hold = g->hold, decay = g->decay;
  vi in_rise = (x >= v1(0.0)) & (x <= v1(rise));
  vd r = vsel(x < v1(0.0), v1(0.0), v1(vp));
  if (vany(in_rise))
    r = vsel(in_rise, v1(0.5 * vp) * (v1(1.0) - qv_cos(v1(QW_PI) * x / v1(rise))), r);
  if (decay > 0.0) {
    vd y = x - v1(rise) - v1(hold);
    vi after = x > v1(rise);
    vi gone = after & (y >= v1(decay));
    vi fall = after & (y > v1(0.0)) & (y < v1(decay));
    r = vsel(gone, v1(0.0), r);
    if (vany(fall)) r = vsel(fall, v1(0.5 * vp) * (v1(1.0) + qv_cos(v1(QW_PI) * y / v1(decay))), r);
  }
  return r;
}

// ---------------------------------------------------------------- wind at a stage

// ln h from the step's cache (src/wind.c, cached_log)
static inline vd cached_log(const vd lc[3], vd h) {
  vd u = (h - lc[0]) * lc[1];
  vi ok = (lc[0] > v1(0.0)) & (vabs(u) < v1(1e-4));
  vd s = lc[2] + u * (v1(1.0) - u * (v1(0.5) - u * (v1(1.0 / 3.0) - u * v1(0.25))));
  if (vall(ok)) return s;
  return vsel(ok, s, qv_log(h));
}

// the shear's horizontal speed at h (wind_internal.h, qw_shear_eval with the cached logs)
static inline vd shear_speed(const chunk* c, const vd lc[3], vd h) {
  if (c->m->wind.shear.profile == QW_SHEAR_POWER) {
    vd r = P(c, QP_V_REF) * qv_exp(P(c, QP_ALPHA) * (cached_log(lc, h) - P(c, QP_LN_H_REF)));
    return vsel(h <= v1(0.0), v1(0.0), r);
  }
  vd r = P(c, QP_V_REF) * (cached_log(lc, h) - P(c, QP_LN_Z0)) / P(c, QP_LN_H_REF_Z0);
  return vsel(h <= P(c, QP_Z0), v1(0.0), r);
}

// the mean wind at stage time t and height h plus the held wind (src/wind.c, qw_wind_stage);
// gst: the time-domain gusts' values at t (src/batch.c)
static inline void stage_wind(const chunk* c, double t, const double* gst, vd h, const vd lc[3],
                              const vd held[3], vd w[3]) {
  const qw_model* m = c->m;
  const qw_shear* sh = &m->wind.shear;
  w[0] = w[1] = w[2] = v1(0.0);
  if (sh->enabled && t >= sh->t_start) {
    vd s = shear_speed(c, lc, h);
    for (int i = 0; i < 3; i++) w[i] = w[i] + s * P(c, QP_SHEAR_DIR + i);
    if (c->b->any_v_vertical) w[2] = w[2] - P(c, QP_V_VERTICAL);  // x - +0 is x
  }
  const qw_gust_packed* g = m->derived.gust_time;
  for (int k = 0; k < m->derived.n_gust_time; k++)
    if (t >= g[k].t_start)
      for (int i = 0; i < 3; i++) w[i] = w[i] + v1(gst[k]) * v1(g[k].dir[i]);
  if (c->b->held_live)
    for (int i = 0; i < 3; i++) w[i] = w[i] + held[i];
}

// ---------------------------------------------------------------- dynamics

// body to earth of the unit quaternion Q (src/internal.h, qw_dcm_of_quat)
static inline void dcm(const vd* Q, vd R[3][3]) {
  vd qw = Q[0], qx = Q[1], qy = Q[2], qz = Q[3];
  vd one = v1(1.0), two = v1(2.0);
  R[0][0] = one - two * (qy * qy + qz * qz);
  R[0][1] = two * (qx * qy - qw * qz);
  R[0][2] = two * (qx * qz + qw * qy);
  R[1][0] = two * (qx * qy + qw * qz);
  R[1][1] = one - two * (qx * qx + qz * qz);
  R[1][2] = two * (qy * qz - qw * qx);
  R[2][0] = two * (qx * qz - qw * qy);
  R[2][1] = two * (qy * qz + qw * qx);
  R[2][2] = one - two * (qx * qx + qy * qy);
}

// U1..U4 from the rotor speeds (src/rigid_body.c, qw_rotor_wrench)
static inline void rotor_wrench(const chunk* c, const vd* om, vd U[4]) {
  const int n = c->m->derived.n_rotor;
  vd w2[QW_ROTOR_MAX];
  for (int i = 0; i < 4; i++) w2[i] = om[i] * om[i];  // n >= 4 (qw_model_compile)
  for (int i = 4; i < n; i++) w2[i] = om[i] * om[i];
  for (int k = 0; k < 4; k++) {
    vd s = P(c, QP_MIX + k * QW_ROTOR_MAX) * w2[0];
    for (int i = 1; i < n; i++) s = s + P(c, QP_MIX + k * QW_ROTOR_MAX + i) * w2[i];
    U[k] = s;
  }
}

// the state derivative (src/rigid_body.c, qw_body_deriv_u, with src/aero.c)
static inline void body_deriv(const chunk* c, const vd* x, const vd U[4], const vd w[3],
                              vd* dx) {
  const qw_model* m = c->m;
  const vd* Q = x + 6;
  vd R[3][3];
  dcm(Q, R);
  vd vk[3] = {x[3] - w[0], x[4] - w[1], x[5] - w[2]};
  vd fa[3], ma[3];
  for (int i = 0; i < 3; i++) fa[i] = ma[i] = v1(0.0);
  if (m->aero.flapping) {
    vd vkb[3], fhe[3];
    for (int i = 0; i < 3; i++) vkb[i] = R[0][i] * vk[0] + R[1][i] * vk[1] + R[2][i] * vk[2];
    vd fhb[3] = {P(c, QP_NEG_K_FLAP) * vkb[0], P(c, QP_NEG_K_FLAP) * vkb[1], v1(0.0)};
    for (int i = 0; i < 3; i++) fhe[i] = R[i][0] * fhb[0] + R[i][1] * fhb[1] + R[i][2] * fhb[2];
    for (int i = 0; i < 3; i++) fa[i] = fa[i] + fhe[i];
    ma[0] = ma[0] + P(c, QP_L_FLAP) * fhb[1];
    ma[1] = ma[1] + P(c, QP_NEG_L_FLAP) * fhb[0];
  }
  if (m->aero.drag) {
    for (int i = 0; i < 3; i++) {
      vd q = P(c, QP_DRAG_Q + i) * vk[i] * vk[i];
      fa[i] = fa[i] - q * vsgn(vk[i]);
      if (m->aero.drag_moment == QW_DRAG_MOMENT_PAPER)
        ma[i] = ma[i] + q * P(c, QP_ARM);
      else if (m->aero.drag_moment == QW_DRAG_MOMENT_SIGNED)
        ma[i] = ma[i] + q * P(c, QP_ARM) * vsgn(vk[i]);
    }
  }
  vd inv_m = P(c, QP_INV_MASS);
  for (int i = 0; i < 3; i++) {
    dx[i] = x[3 + i];
    dx[3 + i] = (-U[0] * R[i][2] + fa[i]) * inv_m;
  }
  dx[5] = dx[5] + P(c, QP_GRAVITY);
  vd p = x[10], q = x[11], r = x[12];
  dx[10] = (U[1] + ma[0] - P(c, QP_J_DIFF) * q * r) * P(c, QP_INV_J);
  dx[11] = (U[2] + ma[1] - P(c, QP_J_DIFF + 1) * p * r) * P(c, QP_INV_J + 1);
  dx[12] = (U[3] + ma[2] - P(c, QP_J_DIFF + 2) * p * q) * P(c, QP_INV_J + 2);
  vd h = v1(0.5);
  dx[6] = h * (-Q[1] * p - Q[2] * q - Q[3] * r);
  dx[7] = h * (Q[0] * p + Q[2] * r - Q[3] * q);
  dx[8] = h * (Q[0] * q - Q[1] * r + Q[3] * p);
  dx[9] = h * (Q[0] * r + Q[1] * q - Q[2] * p);
}

// the integrator's context: the step's wind and wrench
typedef struct istep {
  const chunk* c;
  vd U[4], lc[3], held[3];
  const double (*gst)[3][QW_GUST_MAX];  // time-domain gusts at each rk4 call's t, t+h/2, t+h
} istep;

static inline void deriv(const istep* s, double t, const double* gst, const vd* x, vd* dx) {
  vd w[3];
  stage_wind(s->c, t, gst, -x[2], s->lc, s->held, w);
  body_deriv(s->c, x, s->U, w, dx);
}

// src/integrator.c, rk4; call k of the step (its gusts in s->gst[k])
static inline void rk4(const istep* s, int k, double t, double h, vd* x) {
  vd k1[13], k2[13], k3[13], k4[13], y[13];
  const double(*g)[QW_GUST_MAX] = s->gst[k];
  deriv(s, t, g[0], x, k1);
  for (int i = 0; i < 13; i++) y[i] = x[i] + v1(0.5 * h) * k1[i];
  deriv(s, t + 0.5 * h, g[1], y, k2);
  for (int i = 0; i < 13; i++) y[i] = x[i] + v1(0.5 * h) * k2[i];
  deriv(s, t + 0.5 * h, g[1], y, k3);
  for (int i = 0; i < 13; i++) y[i] = x[i] + v1(h) * k3[i];
  deriv(s, t + h, g[2], y, k4);
  vd h6 = v1(h / 6.0), two = v1(2.0);
  for (int i = 0; i < 13; i++) x[i] = x[i] + h6 * (k1[i] + two * k2[i] + two * k3[i] + k4[i]);
}

static inline void integrate(const istep* s, vd* x) {
  const qw_model* m = s->c->m;
  double h = m->scenario.dt, t = s->c->b->time;
  switch (m->scenario.integrator) {
    case QW_INT_EULER: {
      vd dx[13];
      deriv(s, t, s->gst[0][0], x, dx);
      for (int i = 0; i < 13; i++) x[i] = x[i] + v1(h) * dx[i];
      break;
    }
    case QW_INT_RK4_RICH: {
      vd full[13], half[13];
      for (int i = 0; i < 13; i++) full[i] = half[i] = x[i];
      rk4(s, 0, t, h, full);
      rk4(s, 1, t, 0.5 * h, half);
      rk4(s, 2, t + 0.5 * h, 0.5 * h, half);
      for (int i = 0; i < 13; i++) x[i] = half[i] + (half[i] - full[i]) / v1(15.0);
      break;
    }
    case QW_INT_RK4:
    default:
      rk4(s, 0, t, h, x);
      break;
  }
  vd* q = x + 6;
  vd nq = v1(1.0) / vsqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] = q[i] * nq;
}

// ---------------------------------------------------------------- controller

// src/controller.c, pid_update; gains at parameter g (QP_PID + QP_PID_N x loop), state
// rows f (integ, d_filt, prev)
static inline vd pid(const chunk* c, int g, int f, int primed, vd e, vd y, double dt,
                     double inv_dt) {
  vd integ = ld(c, f), d_filt = ld(c, f + 1);
  if (primed) {
    vd raw = (y - ld(c, f + 2)) * v1(inv_dt);
    d_filt = d_filt + P(c, QP_D_ALPHA) * (raw - d_filt);
    st(c, f + 1, d_filt);
  }
  st(c, f + 2, y);
  const vd ki = P(c, g + QP_KI), i_limit = P(c, g + QP_I_LIMIT), out_limit = P(c, g + QP_OUT_LIMIT);
  vd p = P(c, g + QP_KP) * e;
  vd d = P(c, g + QP_NEG_KD) * d_filt;
  vd i_new = integ + e * v1(dt);
  vd i_term = ki * i_new;
  vi over = vabs(i_term) > i_limit;
  if (vany(over)) {
    vd it = vcopysign(i_limit, i_term);
    i_term = vsel(over, it, i_term);
    i_new = vsel(over, vsel(ki != v1(0.0), it / ki, v1(0.0)), i_new);
  }
  vd u = p + i_term + d;
  vi sat = (vabs(u) > out_limit) & (u * e > v1(0.0));
  if (vany(sat)) {
    vd u2 = p + ki * integ + d;
    u = vsel(sat, u2, u);
    st(c, f, vsel(sat, integ, i_new));
  } else {
    st(c, f, i_new);
  }
  return vclamp(u, -out_limit, out_limit);
}

// remainder(a, 2 pi) (src/controller.c, wrap_pi): exact as remainder for |a| <= 5 pi away
// from the half-way points; elsewhere remainder itself, lane by lane
static inline vd wrap_pi(vd a) {
#if QW_W == 1
  return v1(remainder(a[0], 2.0 * QW_PI));
#else
  const double c = 2.0 * QW_PI;
  vd qn = a / v1(c), n = vrint(qn);
  vi odd = (vabs(a) > v1(5.0 * QW_PI)) | (vabs(vabs(qn - n) - v1(0.5)) < v1(1e-9));
  vd r = a - n * v1(c);
  if (vany(odd))
    for (int i = 0; i < QW_W; i++)
      if (odd[i]) r[i] = remainder(a[i], c);
  return r;
#endif
}

// the cascade from `level` down to rotor speeds (src/control.c, lower, and the loops of
// src/controller.c); v: the command's values
static inline void lower(const chunk* c, qw_cmd_level level, vd* v, vd* om) {
  const qw_model* m = c->m;
  const qw_controller* k = &m->controller;
  const qw_derived* der = &m->derived;
  if (level == QW_CMD_POSITION) {
    for (int i = 0; i < 3; i++) {
      vd x = P(c, QP_POS_KP + i) * (v[i] - ldy(c, QB_POS + i)) + v[4 + i];
      v[i] = vclamp(x, -P(c, QP_VEL_MAX + i), P(c, QP_VEL_MAX + i));
    }
    level = QW_CMD_VELOCITY;
  }
  if (level == QW_CMD_VELOCITY) {
    const vd g = P(c, QP_GRAVITY);
    vd u[3];
    for (int i = 0; i < 3; i++) {
      st(c, QB_VEL_CMD + i, v[i]);
      vd vel = ldy(c, QB_VEL + i);
      u[i] = pid(c, QP_PID + QP_PID_N * i, QB_VPID + 3 * i, c->b->vpid_primed, v[i] - vel, vel,
                 der->ctrl_dt, der->ctrl_inv_dt);
    }
    vd q0 = ldy(c, QB_QUAT), q1 = ldy(c, QB_QUAT + 1), q2 = ldy(c, QB_QUAT + 2), q3 = ldy(c, QB_QUAT + 3);
    vd hc = v1(1.0) - v1(2.0) * (q2 * q2 + q3 * q3), hs = v1(2.0) * (q0 * q3 + q1 * q2);
    vd hn = vsqrt(hc * hc + hs * hs);
    vi pos = hn > v1(0.0);
    vd cy = vsel(pos, hc / hn, v1(1.0)), sy = vsel(pos, hs / hn, v1(0.0));
    vd fwd = cy * u[0] + sy * u[1];
    vd right = -sy * u[0] + cy * u[1];
    vd pitch, roll;
    switch (k->tilt_unit) {
      case QW_TILT_ACCEL:
        pitch = qv_atan2(-fwd, g);
        roll = qv_atan2(right * qv_cos(pitch), g);
        break;
      case QW_TILT_RAD:
        pitch = -fwd;
        roll = right;
        break;
      case QW_TILT_DEG:
      default:
        pitch = -fwd * v1(QW_DEG);
        roll = right * v1(QW_DEG);
        break;
    }
    vd tilt = vsqrt(pitch * pitch + roll * roll);
    const vd tilt_max = P(c, QP_TILT_MAX);
    vi big = tilt > tilt_max;
    if (vany(big)) {
      pitch = vsel(big, pitch * (tilt_max / tilt), pitch);
      roll = vsel(big, roll * (tilt_max / tilt), roll);
    }
    vd tc = v1(1.0) - v1(2.0) * (q1 * q1 + q2 * q2);
    tc = vsel(tc < v1(0.2), v1(0.2), tc);
    vd thrust = P(c, QP_MASS) * (g - u[2]) / tc;
    v[0] = vclamp(thrust, v1(0.0), P(c, QP_THRUST_MAX));
    v[1] = roll;
    v[2] = pitch;
    level = QW_CMD_ATTITUDE;
  }
  if (level == QW_CMD_ATTITUDE) {
    st(c, QB_U, v[0]);
    for (int i = 0; i < 3; i++) st(c, QB_ATT_CMD + i, v[i + 1]);
    vd e[3] = {v[1] - ldy(c, QB_EULER), v[2] - ldy(c, QB_EULER + 1), wrap_pi(v[3] - ldy(c, QB_EULER + 2))};
    for (int i = 0; i < 3; i++) {
      vd r = P(c, QP_ATT_KP + i) * e[i];
      v[i + 1] = vclamp(r, -P(c, QP_RATE_MAX + i), P(c, QP_RATE_MAX + i));
    }
    level = QW_CMD_RATES;
  }
  if (level == QW_CMD_RATES && k->type == QW_CTRL_INDI) {
    // the INDI rate loop (src/control_indi.c, qw_indi_rates) on the true rates and rotor speeds
    const int n = der->n_rotor;
    vd mo[3], w2[QW_ROTOR_MAX];
    for (int i = 0; i < n; i++) {
      vd o = ld(c, QB_OMEGA + i);
      w2[i] = o * o;
    }
    for (int r = 0; r < 3; r++) {
      mo[r] = v1(0.0);
      for (int i = 0; i < n; i++) mo[r] = mo[r] + P(c, QP_MIX + (r + 1) * QW_ROTOR_MAX + i) * w2[i];
    }
    if (!c->b->indi_primed)  // the filters at rest at the current sample
      for (int r = 0; r < 3; r++) {
        st(c, QB_INDI + 2 * r, ldy(c, QB_RATE + r));
        st(c, QB_INDI + 6 + 2 * r, mo[r]);
        st(c, QB_INDI + 2 * r + 1, v1(0.0));
        st(c, QB_INDI + 6 + 2 * r + 1, v1(0.0));
      }
    const vd p00 = P(c, QP_INDI_PHI), p01 = P(c, QP_INDI_PHI + 1), p10 = P(c, QP_INDI_PHI + 2),
             p11 = P(c, QP_INDI_PHI + 3);
    for (int r = 0; r < 3; r++) {
      vd u[2] = {ldy(c, QB_RATE + r), mo[r]}, x0[2], x1[2];
      for (int f = 0; f < 2; f++) {  // filter_step: the rate's, then the moment's
        const int row = QB_INDI + 6 * f + 2 * r;
        vd dx = ld(c, row) - u[f], vv = ld(c, row + 1);
        x0[f] = u[f] + p00 * dx + p01 * vv;
        x1[f] = p10 * dx + p11 * vv;
        st(c, row, x0[f]);
        st(c, row + 1, x1[f]);
      }
      st(c, QB_RATE_CMD + r, v[r + 1]);
      vd alpha_cmd = P(c, QP_INDI_K + r) * (v[r + 1] - x0[0]);
      v[r + 1] = x0[1] + P(c, QP_INERTIA + r) * (alpha_cmd - x1[0]);
    }
    level = QW_CMD_WRENCH;
  }
  if (level == QW_CMD_RATES) {
    for (int i = 0; i < 3; i++) {
      st(c, QB_RATE_CMD + i, v[i + 1]);
      vd rate = ldy(c, QB_RATE + i);
      vd f = pid(c, QP_PID + QP_PID_N * (3 + i), QB_RPID + 3 * i, c->b->rpid_primed,
                 v[i + 1] - rate, rate, der->ctrl_dt, der->ctrl_inv_dt);
      v[i + 1] = f * P(c, QP_TORQUE_MAX + i);
    }
    level = QW_CMD_WRENCH;
  }
  const int n = der->n_rotor;
  if (level == QW_CMD_WRENCH) {
    for (int i = 0; i < 4; i++) st(c, QB_U + i, v[i]);
    // the mixer (src/mixer.c): unsaturated lanes here, the others by qw_mixer_solve
    vd w2[QW_ROTOR_MAX];
    vi ok = vi1(-1);
    for (int i = 0; i < n; i++) {
      const int a = QP_UNMIX + 4 * i;
      w2[i] = P(c, a) * v[0] + P(c, a + 1) * v[1] + P(c, a + 2) * v[2] + P(c, a + 3) * v[3];
      ok &= (w2[i] >= P(c, QP_W2_LO + i)) & (w2[i] <= P(c, QP_W2_HI + i));
    }
    for (int i = 0; i < n; i++) om[i] = vsqrt(w2[i]);
    if (!vall(ok))
      for (int l = 0; l < QW_W; l++)
        if (!ok[l]) {
          double u4[4] = {v[0][l], v[1][l], v[2][l], v[3][l]}, o[QW_ROTOR_MAX];
          qb_lane_mixer(c->b, c->j + l, u4, o);
          for (int i = 0; i < n; i++) om[i][l] = o[i];
        }
    return;
  }
  // rotor level: the command is the rotor speeds
  for (int i = 0; i < n; i++) om[i] = v[i];
  vd U[4];
  rotor_wrench(c, om, U);
  for (int i = 0; i < 4; i++) st(c, QB_U + i, U[i]);
}

static inline void vcross(const vd a[3], const vd b[3], vd c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline vd vnorm3(const vd a[3]) { return vsqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// the SE(3) controller's wrench from the true state (src/control_se3.c, qw_se3_update, operation
// for operation: no transcendental function of a lane, so the same bits at every width)
static inline void se3(const chunk* c, vd wrench[4]) {
  const qw_batch* b = c->b;
  const vd mass = P(c, QP_MASS), g = P(c, QP_GRAVITY);
  vd Q[4], R[3][3];
  for (int i = 0; i < 4; i++) Q[i] = ldy(c, QB_QUAT + i);
  dcm(Q, R);
  vd A[3];
  for (int i = 0; i < 3; i++) {
    vd ex = ldy(c, QB_POS + i) - v1(b->ref_pos[i]), ev = ldy(c, QB_VEL + i) - v1(b->ref_vel[i]);
    A[i] = mass * (-P(c, QP_SE3_KX + i) * ex - P(c, QP_SE3_KV + i) * ev + v1(b->ref_acc[i]));
  }
  A[2] = A[2] - mass * g;
  vd b3d[3], b2d[3], b1d[3], cy[3] = {P(c, QP_COS_YAW), P(c, QP_SIN_YAW), v1(0.0)};
  vd na = vnorm3(A);
  vi big = na > v1(1e-9);
  for (int i = 0; i < 3; i++) b3d[i] = vsel(big, -A[i] / na, R[i][2]);
  vcross(b3d, cy, b2d);
  vd n2 = vnorm3(b2d);
  vi along = n2 < v1(1e-9);
  if (vany(along)) {  // heading along b3d: keep the current b1's
    vd b1[3] = {R[0][0], R[1][0], R[2][0]}, alt[3];
    vcross(b3d, b1, alt);
    vd n2a = vnorm3(alt);
    for (int i = 0; i < 3; i++) b2d[i] = vsel(along, alt[i], b2d[i]);
    n2 = vsel(along, n2a, n2);
  }
  for (int i = 0; i < 3; i++) b2d[i] = b2d[i] / n2;
  vcross(b2d, b3d, b1d);
  const vd* Rd[3] = {b1d, b2d, b3d};  // Rd[col][row]: the columns b1d, b2d, b3d
  wrench[0] = -(A[0] * R[0][2] + A[1] * R[1][2] + A[2] * R[2][2]);
  vd E[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) E[i][j] = Rd[i][0] * R[0][j] + Rd[i][1] * R[1][j] + Rd[i][2] * R[2][j];
  vd eR[3] = {v1(0.5) * (E[2][1] - E[1][2]), v1(0.5) * (E[0][2] - E[2][0]), v1(0.5) * (E[1][0] - E[0][1])};
  vd W[3], JW[3], WJW[3];
  for (int i = 0; i < 3; i++) {
    W[i] = ldy(c, QB_RATE + i);
    JW[i] = P(c, QP_INERTIA + i) * W[i];
  }
  vcross(W, JW, WJW);
  for (int i = 0; i < 3; i++)
    wrench[i + 1] = -P(c, QP_INERTIA + i) * (P(c, QP_SE3_KR + i) * eR[i] + P(c, QP_SE3_KW + i) * W[i]) + WJW[i];
}

// a benign command at `level` for a lane that does not fly (diverged, or padding)
static inline void benign(const qw_batch* b, int j, qw_cmd_level level, qw_command* q) {
  const qw_model* m = qb_model_of(b, j);
  memset(q, 0, sizeof *q);
  q->level = level;
  switch (level) {
    case QW_CMD_ROTOR:
      for (int i = 0; i < m->derived.n_rotor; i++) q->v[i] = m->derived.omega_hover[i];
      break;
    case QW_CMD_POSITION:
      for (int i = 0; i < 3; i++) q->v[i] = b->ref_pos[i];
      break;
    case QW_CMD_VELOCITY:
      break;
    default:
      q->v[0] = m->vehicle.mass * m->env.gravity;
      break;
  }
}

// a controller instant: the command of each vehicle (built-in or given), checked, closed to
// rotor speeds in QB_OMEGA_CTRL (src/control.c, qw_control_apply)
static inline void control(const chunk* c, const qb_cmd* cmd) {
  const qw_model* m = c->m;
  qw_batch* b = c->b;
  const int n = m->derived.n_rotor;
  vd v[QW_CMD_MAX];
  qw_cmd_level level;
  if (!cmd->v && m->scenario.kind != QW_SCN_OPEN_LOOP && m->controller.type == QW_CTRL_SE3) {
    // SE(3)'s wrench, checked against the limits (qw_control_apply): vehicle by vehicle only
    // where a lane's is not finite or past a limit
    level = QW_CMD_WRENCH;
    for (int i = 4; i < QW_CMD_MAX; i++) v[i] = v1(0.0);
    se3(c, v);
    vi ok = (v[0] >= v1(0.0)) & (v[0] <= P(c, QP_THRUST_MAX));
    for (int i = 0; i < 3; i++)
      ok &= (v[i + 1] >= -P(c, QP_TORQUE_MAX + i)) & (v[i + 1] <= P(c, QP_TORQUE_MAX + i));
    const vd alive = ld(c, QB_ALIVE);
    if (!vall(ok | (alive == v1(0.0))))
      for (int l = 0; l < QW_W; l++) {
        int j = c->j + l;
        if (ok[l] || j >= b->n || alive[l] == 0.0) continue;
        qw_command q;
        memset(&q, 0, sizeof q);
        q.level = level;
        for (int i = 0; i < 4; i++) q.v[i] = v[i][l];
        int r = qb_lane_check(b, j, &q);
        if (r) {
          qb_lane_diverged(b, j, r, b->step);
          benign(b, j, level, &q);
        }
        for (int i = 0; i < 4; i++) v[i][l] = q.v[i];
      }
  } else if (!cmd->v && m->scenario.kind != QW_SCN_OPEN_LOOP) {
    // the built-in cascade's command (qw_control_builtin): finite, no limits at its level
    level = QW_CMD_POSITION;
    for (int i = 0; i < 3; i++) {
      v[i] = v1(b->ref_pos[i]);
      v[4 + i] = P(c, QP_FF_VELOCITY) * v1(b->ref_vel[i]);
    }
    v[3] = P(c, QP_YAW_CMD);
    v[7] = v1(0.0);
  } else {
    // given commands, or the open loop's rotor speeds: checked vehicle by vehicle
    level = cmd->v ? cmd->level : QW_CMD_ROTOR;
    for (int l = 0; l < QW_W; l++) {
      int j = c->j + l;
      qw_command q;
      if (j < b->n && qb_row(b, QB_ALIVE)[j] != 0.0) {
        memset(&q, 0, sizeof q);
        q.level = level;
        if (cmd->v) {
          const double* row = cmd->v + (size_t)j * cmd->stride;
          size_t nv = cmd->stride < QW_CMD_MAX ? cmd->stride : QW_CMD_MAX;
          for (size_t i = 0; i < nv; i++) q.v[i] = row[i];
        } else {
          for (int i = 0; i < n; i++) q.v[i] = qb_model_of(b, j)->scenario.open_loop_omega[i];
        }
        int r = qb_lane_check(b, j, &q);
        if (r) {
          qb_lane_diverged(b, j, r, b->step);
          benign(b, j, level, &q);
        }
      } else {
        benign(b, j, level, &q);
      }
      for (int i = 0; i < QW_CMD_MAX; i++) v[i][l] = q.v[i];
    }
  }
  vd om[QW_ROTOR_MAX];
  lower(c, level, v, om);
  for (int i = 0; i < n; i++) st(c, QB_OMEGA_CTRL + i, om[i]);
}

// ---------------------------------------------------------------- the step

// nr: the rotor count, a constant in the quadrotor's copy
static inline __attribute__((always_inline)) void chunk_step(const chunk* c0, const qb_cmd* cmd,
                                                             const int nr, const int each) {
  const chunk cc = {c0->b, c0->m, c0->par, c0->j, each}, *c = &cc;
  qw_batch* b = c->b;
  const qw_model* m = c->m;
  const qw_scenario* s = &m->scenario;
  const qw_derived* der = &m->derived;
  const int n = nr;
  if (b->ctrl_due) control(c, cmd);
  // the delay (src/control.c, qw_control_delay)
  vd ocmd[QW_ROTOR_MAX];
  if (m->controller.delay == 0) {
    for (int i = 0; i < n; i++) ocmd[i] = ld(c, QB_OMEGA_CTRL + i);
  } else {
    int slot = QB_DELAY + b->delay_head * QW_ROTOR_MAX;
    for (int i = 0; i < n; i++) {
      ocmd[i] = ld(c, slot + i);
      st(c, slot + i, ld(c, QB_OMEGA_CTRL + i));
    }
  }
  for (int i = 0; i < n; i++) st(c, QB_OMEGA_CMD + i, ocmd[i]);
  // rotors (src/sim.c)
  vd om[QW_ROTOR_MAX], wf[QW_ROTOR_MAX];
  if (m->vehicle.motor_tau > 0.0) {
    const vd a = P(c, QP_MOTOR_A), mean = P(c, QP_MOTOR_MEAN);
    for (int i = 0; i < n; i++) {
      vd e = ld(c, QB_OMEGA + i) - ocmd[i];
      wf[i] = ocmd[i] + e * mean;
      om[i] = ocmd[i] + e * a;
    }
  } else {
    for (int i = 0; i < n; i++) wf[i] = om[i] = ocmd[i];
  }
  for (int i = 0; i < n; i++) st(c, QB_OMEGA + i, om[i]);

  vd x[13];
  for (int i = 0; i < 13; i++) x[i] = ld(c, QB_POS + i);
  // the wind's V and the log cache at the step's start (src/wind.c, qw_wind_prepare)
  istep is;
  is.c = c;
  is.gst = (const double(*)[3][QW_GUST_MAX])b->gst;
  vd h0 = -x[2];
  st(c, QB_H, h0);
  if (m->wind.shear.enabled) {
    vi pos = h0 > v1(0.0);
    is.lc[0] = h0;
    is.lc[1] = vsel(pos, v1(1.0) / h0, v1(0.0));
    is.lc[2] = vsel(pos, qv_log(h0), v1(0.0));
    for (int i = 0; i < 3; i++) st(c, QB_LOGH + i, is.lc[i]);
  } else {
    for (int i = 0; i < 3; i++) is.lc[i] = ld(c, QB_LOGH + i);
  }
  vd speed = ld(c, QB_SPEED);
  if (b->turb_started || (der->n_gust_dist > 0 && b->time + s->dt > der->gust_dist_t0)) {
    vd vr2 = v1(0.0);
    for (int i = 0; i < 3; i++) {
      vd dv = x[3 + i] - ld(c, QB_SHEAR + i) - ld(c, QB_GUST + i);
      vr2 = vr2 + dv * dv;
    }
    const qw_turbulence* tb = &m->wind.turb;
    if (tb->speed == QW_TURB_V_FIXED) {
      speed = P(c, QP_V_FIXED);
    } else {
      vd vr = vsqrt(vr2);
      speed = vsel(vr > P(c, QP_V_FLOOR), vr, P(c, QP_V_FLOOR));
    }
    st(c, QB_SPEED, speed);
  }
  for (int i = 0; i < 3; i++) is.held[i] = ld(c, QB_HELD + i);
  rotor_wrench(c, wf, is.U);
  integrate(&is, x);
  for (int i = 0; i < 13; i++) st(c, QB_POS + i, x[i]);
  const double t1 = (double)(b->step + 1) * s->dt, t0 = t1 - s->dt;  // the step's end

  // the step's end (src/wind.c, qw_wind_advance): distance gusts, turbulence, the held wind
  for (int k = 0; k < der->n_gust_dist; k++) {
    double ts = der->gust_dist[k].t_start;
    if (t1 > ts) {
      int f = QB_GDIST + der->gust_dist[k].index;
      st(c, f, ld(c, f) + speed * v1(t1 - (t0 > ts ? t0 : ts)));
    }
  }
  if (b->vector_turb && b->turb_started) {
    // the paper's Dryden, explicit parameters (src/dryden_paper.c, qw_turb_advance)
    // its three normals, drawn in every flying lane at once (src/vrng.h) from the generators'
    // rows; lane by lane if the lanes disagree on the spare (they cannot while every flying
    // lane has drawn as many normals). Lanes not flying (diverged, padding) draw nothing.
    vd eta[3];
    const vi fly = ld(c, QB_ALIVE) != v1(0.0);
    qv_rng g;
    for (int k = 0; k < 4; k++) g.s[k] = ldu(c, QB_RNG + k);
    g.spare = ld(c, QB_RNG_SPARE);
    g.has = ld(c, QB_RNG_HAS);
    if (qv_rng_normal3(&g, fly, eta)) {
      for (int k = 0; k < 4; k++) stu(c, QB_RNG + k, g.s[k]);
      st(c, QB_RNG_SPARE, g.spare);
      st(c, QB_RNG_HAS, g.has);
    } else {
      for (int l = 0; l < QW_W; l++) {
        int j = c->j + l;
        qw_rng r;
        if (!fly[l]) {
          for (int i = 0; i < 3; i++) eta[i][l] = 0.0;
          continue;
        }
        qb_rng_get(b, j, &r);
        for (int i = 0; i < 3; i++) eta[i][l] = qw_rng_normal(&r);
        qb_rng_put(b, j, &r);
      }
    }
    vd u[3];
    for (int i = 0; i < 3; i++) {
      vd tau = P(c, QP_TURB_TAU_L + i) / speed;
      vd a = qv_exp(v1(-s->dt) / tau);
      vd var = P(c, QP_TURB_VAR + i);
      u[i] = a * ld(c, QB_TURB + i) + vsqrt(var * (v1(1.0) - a * a)) * eta[i];
      st(c, QB_TURB + i, u[i]);
    }
    if (b->all_axes_identity) {
      for (int i = 0; i < 3; i++) st(c, QB_TEARTH + i, u[i]);
    } else {  // the lanes whose axes are the identity take u as it is (src/turbulence.c)
      const vi ident = P(c, QP_TURB_IDENTITY) != v1(0.0);
      for (int i = 0; i < 3; i++) {
        const int a = QP_TURB_AXES + 3 * i;
        vd e = P(c, a) * u[0] + P(c, a + 1) * u[1] + P(c, a + 2) * u[2];
        st(c, QB_TEARTH + i, vsel(ident, u[i], e));
      }
    }
  } else if (b->turb_live_end) {
    // the other models, every onset, and the paper's with MIL parameters: vehicle by vehicle
    for (int l = 0; l < QW_W; l++) {
      int j = c->j + l;
      if (j < b->n && qb_row(b, QB_ALIVE)[j] != 0.0) {
        qb_row(b, QB_H)[j] = h0[l];
        qb_row(b, QB_SPEED)[j] = speed[l];
        qb_lane_turb(b, j);
      }
    }
  }
  // the distance-domain gusts begun by t1 (src/wind.c, dist_gusts), each added in turn
  vd gv[QW_GUST_MAX];
  const qw_gust_packed* gdp[QW_GUST_MAX];
  int ng = 0;
  for (int k = 0; k < der->n_gust_dist; k++) {
    const qw_gust_packed* g = &der->gust_dist[k];
    if (t1 < g->t_start) continue;
    gv[ng] = qv_one_cosine(g, ld(c, QB_GDIST + g->index));
    gdp[ng++] = g;
  }
  // the held wind (src/wind.c, hold)
  const int live = b->turb_live_end;
  if (live || der->n_gust_dist > 0)
    for (int i = 0; i < 3; i++) {
      vd hv = live ? ld(c, QB_TEARTH + i) : v1(0.0);
      for (int k = 0; k < ng; k++) hv = hv + gv[k] * v1(gdp[k]->dir[i]);
      st(c, QB_HELD + i, hv);
    }

  // outputs (src/sim.c, update_outputs): Euler angles, the wind at t1
  const vd* q = x + 6;
  vd eu[3];
  eu[0] = qv_atan2(v1(2.0) * (q[0] * q[1] + q[2] * q[3]), v1(1.0) - v1(2.0) * (q[1] * q[1] + q[2] * q[2]));
  eu[1] = qv_asin(vclamp(v1(2.0) * (q[0] * q[2] - q[3] * q[1]), v1(-1.0), v1(1.0)));
  eu[2] = qv_atan2(v1(2.0) * (q[0] * q[3] + q[1] * q[2]), v1(1.0) - v1(2.0) * (q[2] * q[2] + q[3] * q[3]));
  for (int i = 0; i < 3; i++) st(c, QB_EULER + i, eu[i]);
  {
    const qw_shear* sh = &m->wind.shear;
    vd sw[3] = {v1(0.0), v1(0.0), v1(0.0)};
    if (sh->enabled && t1 >= sh->t_start) {
      vd sp = shear_speed(c, is.lc, -x[2]);
      for (int i = 0; i < 3; i++) sw[i] = sw[i] + sp * P(c, QP_SHEAR_DIR + i);
      if (b->any_v_vertical) sw[2] = sw[2] - P(c, QP_V_VERTICAL);
    }
    for (int i = 0; i < 3; i++) {
      st(c, QB_SHEAR + i, sw[i]);
      vd gw = v1(b->gust_end[i]);
      for (int k = 0; k < ng; k++) gw = gw + gv[k] * v1(gdp[k]->dir[i]);
      st(c, QB_GUST + i, gw);
    }
  }

  // divergence checks (src/sim.c, check)
  vi fin = vi1(-1);
  for (int i = 0; i < 13; i++) fin &= visfinite(x[i]);
  vd ct = v1(1.0) - v1(2.0) * (q[1] * q[1] + q[2] * q[2]);
  vd err2 = v1(0.0);
  for (int i = 0; i < 3; i++) {
    vd e = x[i] - v1(b->ref_pos[i]);
    err2 = err2 + e * e;
  }
  vi rate_bad = vi1(0);
  for (int i = 0; i < 3; i++) rate_bad |= vabs(x[10 + i]) > P(c, QP_MAX_RATE);
  vi tilt_bad = ct < P(c, QP_COS_MAX_TILT);
  vi pos_bad = s->kind != QW_SCN_OPEN_LOOP ? err2 > P(c, QP_MAX_POS_ERR2) : vi1(0);
  vi ground = -x[2] <= P(c, QP_GROUND_H);
  vi bad = ~fin | tilt_bad | pos_bad | rate_bad | ground;
  vd alive = ld(c, QB_ALIVE);
  if (vany(bad & (alive != v1(0.0)))) {
    for (int l = 0; l < QW_W; l++) {
      int j = c->j + l;
      if (j >= b->n || alive[l] == 0.0 || !bad[l]) continue;
      int code = !fin[l]       ? QW_DIV_NONFINITE
                 : tilt_bad[l] ? QW_DIV_TILT
                 : pos_bad[l]  ? QW_DIV_POSITION
                 : rate_bad[l] ? QW_DIV_RATE
                               : QW_DIV_GROUND;
      qb_lane_diverged(b, j, code, b->step + 1);
    }
    alive = ld(c, QB_ALIVE);
    for (int i = 0; i < 13; i++) x[i] = ld(c, QB_POS + i);
    for (int i = 0; i < 3; i++) eu[i] = ld(c, QB_EULER + i);
  }

  // statistics of the vehicles flying (src/stats.c, qw_stats_add)
  if (b->stats_due) {
    const vd n_new = v1(b->stats_n_next);
    const vi fly = alive != v1(0.0);
    vd xs[7], e2 = v1(0.0);
    for (int i = 0; i < 3; i++) {
      vd e = x[i] - v1(b->stats_ref[i]);
      xs[i] = e;
      xs[3 + i] = eu[i];
      e2 = e2 + e * e;
    }
    xs[6] = vsqrt(e2);
    for (int k = 0; k < 7; k++) {
      int f = QB_ST + 4 * k;
      vd mean = ld(c, f), m2 = ld(c, f + 1), mn = ld(c, f + 2), mx = ld(c, f + 3);
      vd dlt = xs[k] - mean;
      vd nmean = mean + dlt / n_new;
      vd nm2 = m2 + dlt * (xs[k] - nmean);
      st(c, f, vsel(fly, nmean, mean));
      st(c, f + 1, vsel(fly, nm2, m2));
      st(c, f + 2, vsel(fly & (xs[k] < mn), xs[k], mn));
      st(c, f + 3, vsel(fly & (xs[k] > mx), xs[k], mx));
    }
  }
}

void QB_STEP(qw_batch* b, int j0, int j1, const qb_cmd* cmd) {
  chunk c = {b, &b->m, b->par, 0, b->par_each};
  const int n = b->m.derived.n_rotor;
  for (int j = j0; j < j1; j += QW_W) {
    c.j = j;
    if (b->par_each) {
      c.par = b->par + (size_t)(j / QW_W) * QP_COUNT * QW_W;
      chunk_step(&c, cmd, n, 1);
    } else if (n == 4) {
      chunk_step(&c, cmd, 4, 0);
    } else {
      chunk_step(&c, cmd, n, 0);
    }
  }
}
