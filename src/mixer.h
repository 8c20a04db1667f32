// The mixer, the stage (docs/model.md, "Rotors and mixer"): rotor speeds for a commanded
// thrust and moments through the allocation of B ([U1 U2 U3 U4] = B omega^2, src/model.c).
// A lane some rotor cannot follow is saturated by priority, lane by lane, by
// qw_mixer_saturate (src/mixer.c).
#ifndef QUADWIND_MIXER_H
#define QUADWIND_MIXER_H

#include "stage.h"

// derived.n_rotor rotor speeds for thrust U1 and moments U2..U4 within the rotors' limits
void qw_mixer_solve(const qw_model* m, const double u[4], double* omega);

// omega_min^2 <= w2 <= omega_max^2 for each rotor: else thrust and roll/pitch kept and yaw
// given up first, then roll/pitch (one lane: its values p, n rotors; omega may not alias u)
void qw_mixer_saturate(const qw_step_par* p, int n, const double u[4], double* omega);

// the n rotor speeds om for thrust and moments u (om may not alias u)
static inline __attribute__((always_inline)) void qs_mixer_n(const qs_ctx* c, const int n,
                                                             const vd u[4], vd* om) {
  const qs_par* p = c->p;
  vd w2[QW_ROTOR_MAX];
  vi ok = vi1(-1);
  for (int i = 0; i < n; i++) {
    w2[i] = QP(p, unmix[i][0]) * u[0] + QP(p, unmix[i][1]) * u[1] + QP(p, unmix[i][2]) * u[2] +
            QP(p, unmix[i][3]) * u[3];
    ok = ok & (w2[i] >= QP(p, w2_lo[i])) & (w2[i] <= QP(p, w2_hi[i]));
  }
  for (int i = 0; i < n; i++) om[i] = vsqrt(w2[i]);
  if (vall(ok)) return;
  for (int l = 0; l < QW_W; l++) {
    if (QW_LANE(ok, l)) continue;
    double ul[4] = {QW_LANE(u[0], l), QW_LANE(u[1], l), QW_LANE(u[2], l), QW_LANE(u[3], l)};
    double o[QW_ROTOR_MAX];
    qw_mixer_saturate(c->lp[l], n, ul, o);
    for (int i = 0; i < n; i++) QW_LANE(om[i], l) = o[i];
  }
}

static inline __attribute__((always_inline)) void qs_mixer(const qs_ctx* c, const vd u[4], vd* om) {
  if (c->nr == 4)
    qs_mixer_n(c, 4, u, om);
  else
    qs_mixer_n(c, c->nr, u, om);
}

#endif
