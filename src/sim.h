// The step's own stages (docs/model.md, "Time step"): the rotors' lag, the outputs' Euler
// angles, the divergence checks and the statistics' running sums. The single-vehicle step
// (src/sim.c) and the batch's kernel (src/batch/batch_kernel.h) are the drivers.
#ifndef QUADWIND_SIM_H
#define QUADWIND_SIM_H

#include "rotation.h"
#include "stage.h"

// t is in the statistics' window (src/stats.c)
int qw_stats_due(const qw_model* m, double t);

// the rotors over a step from om (the speeds at its start, updated to its end) toward the
// commanded om_cmd: with a lag, the exact first-order response, the step flown on its mean
// (into fly); without, om_cmd itself. Returns the speeds the step is flown on.
static inline const vd* qs_rotor_lag(const qs_ctx* c, const vd* om_cmd, vd* om, vd* fly) {
  const int n = c->nr;
  if (!(c->m->vehicle.motor_tau > 0.0)) {
    if (n == 4)  // fixed trip count: the quad's copy unrolled
      for (int i = 0; i < 4; i++) om[i] = om_cmd[i];
    else
      for (int i = 0; i < n; i++) om[i] = om_cmd[i];
    return om;
  }
  const vd a = QP(c->p, motor_a), mean = QP(c->p, motor_mean);
  for (int i = 0; i < n; i++) {
    const vd e = om[i] - om_cmd[i];
    fly[i] = om_cmd[i] + e * mean;
    om[i] = om_cmd[i] + e * a;
  }
  return fly;
}

// x - x is NaN exactly when x is not finite (and 0 otherwise: no overflow)
static inline vd qs_inf(vd x) { return x - x; }

// the divergence checks on the state x against the position command ref (earth NED): a mask
// of the lanes that diverged, and in code (where a lane did) the first that failed of
// nonfinite, tilt, position (not in the open loop), rate, ground. A first test of every bound
// negated (a NaN or an infinity fails it too) covers them all; only where it fails are they
// told apart.
static inline vi qs_diverged(const qs_ctx* c, const vd x[QS_NX], const double ref[3], vi code[1]) {
  const qs_par* p = c->p;
  const int open = c->m->scenario.kind == QW_SCN_OPEN_LOOP;
  // tilt of the body z axis from the vertical: cos = R[2][2] = 1 - 2(x^2 + y^2)
  const vd ct = v1(1.0) - v1(2.0) * (x[7] * x[7] + x[8] * x[8]);
  vd e2 = v1(0.0);
  for (int i = 0; i < 3; i++) e2 = e2 + (x[i] - v1(ref[i])) * (x[i] - v1(ref[i]));
  // what the bounds do not see: the velocity, q0 and q3 (and in the open loop the position)
  vd z = qs_inf(x[3]) + qs_inf(x[4]) + qs_inf(x[5]) + qs_inf(x[6]) + qs_inf(x[9]);
  if (open) z = z + qs_inf(x[0]) + qs_inf(x[1]) + qs_inf(x[2]);
  const vi rate = vnot((vabs(x[10]) <= QP(p, max_rate)) & (vabs(x[11]) <= QP(p, max_rate)) &
                       (vabs(x[12]) <= QP(p, max_rate)));
  const vi seen = vnot(ct >= QP(p, cos_max_tilt)) | (z != z) | rate | vnot(-x[2] > QP(p, ground_h)) |
                  (open ? vi1(0) : vnot(e2 <= QP(p, max_pos_err2)));
  if (!vany(seen)) return seen;
  // told apart, in the order of the codes
  vd s = x[0] * v1(0.0);
  for (int i = 1; i < QS_NX; i++) s = s + x[i] * v1(0.0);
  const vi nonfinite = s != s, tilt = ct < QP(p, cos_max_tilt);
  const vi pos = open ? vi1(0) : e2 > QP(p, max_pos_err2), ground = -x[2] <= QP(p, ground_h);
  const vi bad = nonfinite | tilt | pos | rate | ground;
  const vi k = vi1(QW_DIV_NONFINITE), t = vi1(QW_DIV_TILT), ps = vi1(QW_DIV_POSITION);
  code[0] = visel(nonfinite, k, visel(tilt, t, visel(pos, ps, visel(rate, vi1(QW_DIV_RATE), vi1(QW_DIV_GROUND)))));
  return bad;
}

// one sample x added to a running mean, sum of squared deviations, min and max (Welford), the
// count after it n (the same for every lane), in the lanes of `add`
static inline void qs_stat_add(vd* mean, vd* m2, vd* mn, vd* mx, vd x, vd n, vi add) {
  const vd dlt = x - *mean;
  const vd nmean = *mean + dlt / n;
  const vd nm2 = *m2 + dlt * (x - nmean);
  *mean = vsel(add, nmean, *mean);
  *m2 = vsel(add, nm2, *m2);
  *mn = vsel(add & (x < *mn), x, *mn);
  *mx = vsel(add & (x > *mx), x, *mx);
}

// the statistics' seven samples of the state x and Euler angles eu against the command at the
// sample's time ref: position error x, y, z, roll, pitch, yaw, |position error|
static inline void qs_stat_sample(const vd x[QS_NX], const vd eu[3], const double ref[3],
                                  vd xs[7]) {
  vd e2 = v1(0.0);
  for (int i = 0; i < 3; i++) {
    const vd e = x[i] - v1(ref[i]);
    xs[i] = e;
    xs[3 + i] = eu[i];
    e2 = e2 + e * e;
  }
  xs[6] = vsqrt(e2);
}

#endif
