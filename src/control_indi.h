// Incremental nonlinear dynamic inversion of the angular acceleration, the stage (Smeur, Chu
// and de Croon 2016; docs/controllers.md, "INDI"); the filter's transition is formed by
// qw_indi_filter_phi (src/control_indi.c) when the model is compiled.
#ifndef QUADWIND_CONTROL_INDI_H
#define QUADWIND_CONTROL_INDI_H

#include "control_cascade.h"

// the filter's transition over h seconds (natural frequency f_cut Hz, damping zeta), and the
// rate loop on d's filters and sensed state: thrust and body rates to thrust and moments
void qw_indi_filter_phi(double f_cut, double zeta, double h, double phi[2][2]);
void qw_indi_rates(const qw_model* m, qw_data* d, const double* in, double* out);

// one period of the filter on x = (value, derivative), input u held over the period
static inline void qs_indi_filter(const qs_par* p, vd x[2], vd u) {
  const vd dx = x[0] - u, v = x[1];
  x[0] = u + QP(p, indi_phi[0][0]) * dx + QP(p, indi_phi[0][1]) * v;
  x[1] = QP(p, indi_phi[1][0]) * dx + QP(p, indi_phi[1][1]) * v;
}

// INDI rate loop: in = thrust (N), body rates (rad/s); out = thrust, moments (N m), from the
// gyro and the rotor speeds (y->omega) through the filter (in and out may alias)
QS_SOMETIMES void qs_indi_rates(const qs_ctx* c, const qs_loops* L, const vd* in, vd* out) {
  const qs_par* p = c->p;
  const qs_sensed* y = L->y;
  qs_indi* s = L->indi;
  const int n = c->nr;
  vd mo[3] = {v1(0.0), v1(0.0), v1(0.0)};  // rows 1..3 of B omega^2
  for (int i = 0; i < n; i++) {
    const vd w2 = y->omega[i] * y->omega[i];
    for (int k = 0; k < 3; k++) mo[k] = mo[k] + QP(p, mix[k + 1][i]) * w2;
  }
  if (!L->indi_primed)  // the filters at rest at the current sample
    for (int k = 0; k < 3; k++) {
      s->rate_f[k][0] = y->rate[k];
      s->moment_f[k][0] = mo[k];
      s->rate_f[k][1] = s->moment_f[k][1] = v1(0.0);
    }
  out[0] = in[0];
  for (int k = 0; k < 3; k++) {
    qs_indi_filter(p, s->rate_f[k], y->rate[k]);
    qs_indi_filter(p, s->moment_f[k], mo[k]);
    L->trace->rate_cmd[k] = in[k + 1];
    const vd alpha_cmd = QP(p, indi_k[k]) * (in[k + 1] - s->rate_f[k][0]);
    out[k + 1] = s->moment_f[k][0] + QP(p, inertia[k]) * (alpha_cmd - s->rate_f[k][1]);
  }
}

#endif
