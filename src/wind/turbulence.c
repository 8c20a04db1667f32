// Turbulence: the models' names, their normalised filters and the derived fields, their
// exact discretisation, the per-run cache of the discrete matrices, start-up and stepping
// (docs/wind.md, "Discretisation"). Called by the wind pipeline (src/wind/wind.c), which owns
// the step order; nothing here calls back into it.
//
// Every standard channel is a filter H(s) = sigma sqrt(T) k N(z)/D(z), z = T s, T = L/V,
// driven by white noise of one-sided PSD 1. In the distance flown through the air,
// measured in scale lengths (s_hat = V t / L), the state obeys dx = A x ds_hat + B dW with
// A, B free of V, L and sigma, so one step of V dt is exactly
//   x <- Phi x + G eta,  Phi = exp(A V dt / L),  G G^T = Q = P - Phi P Phi^T,
// P the stationary covariance (A P + P A^T + pi B B^T = 0; Q equals Van Loan's integral).
// The variance stays sigma^2 (C P C^T) for any step and any change of V between steps.
#include <math.h>
#include <string.h>

#include "wind/wind_internal.h"
#include "wind/wind_stage.h"

#define NX QW_TURB_NX

const char* const qw_turb_model_names[QW_TURB_COUNT + 1] = {
    "dryden-paper", "dryden-mil-f-8785c", "dryden-mil-hdbk-1797", "von-karman", NULL};

const char* qw_turb_model_name(qw_turb_model model) {
  return model >= 0 && model < QW_TURB_COUNT ? qw_turb_model_names[model] : "unknown";
}

// ---------------------------------------------------------------- filters

void qw_turb_filter_build(qw_turb_model model, int ch, double beta, qw_turb_filter* f) {
  memset(f, 0, sizeof *f);
  qw_tf t = model == QW_TURB_VON_KARMAN ? qw_von_karman_tf(ch) : qw_dryden_mil_tf(ch);
  int n = t.n;
  double lead = t.den[n];
  // controllable canonical form of k N(z) / D(z) (D made monic)
  for (int i = 0; i + 1 < n; i++) f->a[i][i + 1] = 1.0;
  for (int j = 0; j < n; j++) f->a[n - 1][j] = -t.den[j] / lead;
  f->b[n - 1] = 1.0;
  for (int j = 0; j < n; j++) f->c[0][j] = t.k * t.num[j] / lead;
  f->nout = 1;
  if (beta > 0.0 && (ch == 1 || ch == 2)) {
    // rate filter: x_f' = (y - x_f)/beta, rate = sign (y - x_f)/beta (per sigma/L):
    // (s/V) / (1 + beta T s) applied to the velocity, in z = T s
    double sign = ch == 2 ? 1.0 : -1.0;  // q = +dw/dx, r = -dv/dx
    for (int j = 0; j < n; j++) {
      f->a[n][j] = f->c[0][j] / beta;
      f->c[1][j] = sign * f->c[0][j] / beta;
    }
    f->a[n][n] = -1.0 / beta;
    f->c[1][n] = -sign / beta;
    n++;
    f->nout = 2;
  }
  f->n = n;
  double A[NX * NX], Q[NX * NX], P[NX * NX] = {0.0}, L[NX * NX];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      A[i * n + j] = f->a[i][j];
      Q[i * n + j] = QW_PI * f->b[i] * f->b[j];  // unit one-sided PSD: intensity pi
    }
  qw_lyap_n(n, A, Q, P);
  qw_chol_n(n, P, L);
  // the noise factor's order: by the step covariance at a short step, largest first, so
  // that the factor's small pivots (a noise reaching a state only through integrations,
  // covariance ~ step^3, ^5) come last and the factor is continuous in the step
  double Phi[NX * NX], Qd[NX * NX];
  qw_van_loan(n, A, Q, 1e-3, Phi, Qd);
  for (int i = 0; i < n; i++) f->order[i] = i;
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && Qd[f->order[j] * (n + 1)] > Qd[f->order[j - 1] * (n + 1)]; j--) {
      int tmp = f->order[j];
      f->order[j] = f->order[j - 1];
      f->order[j - 1] = tmp;
    }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      f->p[i][j] = P[i * n + j];
      f->p_chol[i][j] = L[i * n + j];
    }
  for (int r = 0; r < f->nout; r++) {
    double v = 0.0;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) v += f->c[r][i] * f->p[i][j] * f->c[r][j];
    f->var[r] = v;
  }
}

double qw_turb_psd(qw_turb_model model, int i, double sigma, double L, double V, double omega) {
  double given[3] = {L, L, L}, lf[3];
  qw_turb_filter_lengths(model, given, lf);
  switch (model) {
    case QW_TURB_DRYDEN_PAPER: return qw_dryden_paper_psd(i, sigma, L, V, omega);
    case QW_TURB_VON_KARMAN: return qw_von_karman_psd_rational(i, sigma, lf[i], V, omega);
    default: return qw_dryden_mil_psd(i, sigma, lf[i], V, omega);
  }
}

void qw_turb_rate_betas(double b, const double length[3], double beta[3]) {
  beta[0] = 0.0;
  beta[1] = 3.0 * b / (QW_PI * length[1]);
  beta[2] = 4.0 * b / (QW_PI * length[2]);
}

// the filters of channels ch0..ch1 at span ratios beta (p: none)
static void build_filters(qw_turb_model model, const double beta[3], int ch0, int ch1,
                          qw_turb_filter f[4]) {
  for (int ch = ch0; ch <= ch1; ch++) qw_turb_filter_build(model, ch, ch == 3 ? 0.0 : beta[ch], &f[ch]);
}

void qw_turb_compile(qw_model* m) {
  const qw_turbulence* tb = &m->wind.turb;
  qw_derived* der = &m->derived;
  qw_step_par* p = &der->par;
  qw_turb_variance(tb, p->turb_var);
  for (int i = 0; i < 3; i++) p->turb_tau_l[i] = (i == 0 ? 1.0 : 2.0 / 3.0) * tb->length[i];
  p->v_floor = tb->v_floor;
  p->v_fixed = tb->v_fixed;
  double az = tb->axes == QW_TURB_AXES_EARTH ? 0.0 : m->wind.shear.azimuth;
  double ca = cos(az), sa = sin(az);
  double R[3][3] = {{ca, -sa, 0.0}, {sa, ca, 0.0}, {0.0, 0.0, 1.0}};
  memcpy(p->turb_axes, R, sizeof R);
  p->turb_identity = ca == 1.0 && sa == 0.0 ? 1.0 : 0.0;
  der->turb_p_scale = 4.0 * tb->span / QW_PI;
  memset(der->turb_filter, 0, sizeof der->turb_filter);
  if (tb->model == QW_TURB_DRYDEN_PAPER) return;
  double lf[3], beta[3] = {0.0, 0.0, 0.0};
  qw_turb_filter_lengths(tb->model, tb->length, lf);
  if (tb->rates) qw_turb_rate_betas(tb->span, lf, beta);
  build_filters(tb->model, beta, 0, 3, der->turb_filter);
  for (int i = 0; i < 3; i++) p->turb_var[i] = der->turb_filter[i].var[0] * tb->sigma[i] * tb->sigma[i];
}

// ---------------------------------------------------------------- the run's turbulence

// scale length of channel ch, m
static double channel_scale(const qw_model* m, const qw_turb_state* ts, int ch) {
  return ch < 3 ? ts->length[ch] : m->derived.turb_p_scale;
}

// parameters at height h; returns 1 if the filter lengths changed
static int set_params(const qw_model* m, qw_turb_state* ts, double h) {
  double sigma[3], length[3], sp;
  qw_turb_params_at(m, h, sigma, length, &sp);
  int paper = m->wind.turb.model == QW_TURB_DRYDEN_PAPER;
  if (paper && ts->started)
    for (int i = 0; i < 3; i++)  // the paper's states are in m/s: keep their variance
      if (ts->sigma[i] > 0.0) ts->uvw[i] *= sigma[i] / ts->sigma[i];
  int changed = 0;
  for (int i = 0; i < 3; i++) {
    if (length[i] != ts->length[i]) changed = 1;
    ts->sigma[i] = sigma[i];
    ts->length[i] = length[i];
  }
  ts->sigma_p = sp;
  ts->h = h;
  if (changed && !paper && m->wind.turb.rates && m->wind.turb.params == QW_TURB_PARAMS_MIL) {
    // the rate filters depend on span / length: rebuild them (the state carries over)
    double beta[3];
    qw_turb_rate_betas(m->wind.turb.span, ts->length, beta);
    build_filters(m->wind.turb.model, beta, 1, 2, ts->f);
  }
  if (changed) ts->ds = 0.0;
  return changed;
}

// refresh the parameters if the height moved by more than the tolerance
static void update_params(const qw_model* m, qw_turb_state* ts, double h) {
  const qw_turbulence* tb = &m->wind.turb;
  if (tb->params != QW_TURB_PARAMS_MIL) return;
  double hc = h > tb->h_min ? h : tb->h_min, ho = ts->h > tb->h_min ? ts->h : tb->h_min;
  if (hc == ho) return;
  if (fabs(hc - ho) > tb->v_tol * ho) set_params(m, ts, h);
}

// the discrete matrices of every channel for a step of ds = V dt through the air
static void discretise(const qw_model* m, qw_turb_state* ts, double ds) {
  for (int ch = 0; ch < 4; ch++) {
    const qw_turb_filter* f = &ts->f[ch];
    int n = f->n;
    if (n == 0) continue;
    double delta = ds / channel_scale(m, ts, ch);
    double A[NX * NX], E[NX * NX], PE[NX * NX], Q[NX * NX], Qo[NX * NX], G[NX * NX],
        P[NX * NX];
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        A[i * n + j] = f->a[i][j] * delta;
        P[i * n + j] = f->p[i][j];
      }
    qw_expm(n, A, E);
    // Q = P - E P E^T
    qw_mat_mul_n(n, E, P, PE);
    for (int i = 0; i < n; i++)
      for (int j = 0; j <= i; j++) {
        double s = 0.0;
        for (int k = 0; k < n; k++) s += PE[i * n + k] * E[j * n + k];
        Q[i * n + j] = Q[j * n + i] = P[i * n + j] - s;
      }
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) Qo[i * n + j] = Q[f->order[i] * n + f->order[j]];
    qw_chol_n(n, Qo, G);
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        ts->phi[ch][i][j] = E[i * n + j];
        ts->g[ch][i][j] = G[i * n + j];
      }
  }
  ts->ds = ds;
  ts->n_discretise++;
}

// the turbulence axes to earth NED (src/wind/wind_stage.h)
static inline void rotate(const qw_model* m, qw_turb_state* ts) {
  qs_turb_earth(&m->derived.par, ts->uvw, ts->earth);
}

// outputs from the filter states (at the onset; qw_turb_step forms them as it steps)
static void outputs(const qw_model* m, qw_turb_state* ts) {
  if (m->wind.turb.model != QW_TURB_DRYDEN_PAPER) {
    for (int ch = 0; ch < 3; ch++) {
      const qw_turb_filter* f = &ts->f[ch];
      double y = 0.0;
      for (int j = 0; j < f->n; j++) y += f->c[0][j] * ts->x[ch][j];
      ts->uvw[ch] = ts->sigma[ch] * y;
    }
    if (m->wind.turb.rates) {
      double y[3] = {0.0, 0.0, 0.0};
      for (int j = 0; j < ts->f[3].n; j++) y[0] += ts->f[3].c[0][j] * ts->x[3][j];
      for (int ch = 1; ch < 3; ch++)
        for (int j = 0; j < ts->f[ch].n; j++) y[ch] += ts->f[ch].c[1][j] * ts->x[ch][j];
      ts->pqr[0] = ts->sigma_p * y[0];
      ts->pqr[1] = ts->sigma[2] / ts->length[2] * y[2];  // q from w
      ts->pqr[2] = ts->sigma[1] / ts->length[1] * y[1];  // r from v
    }
  }
  rotate(m, ts);
}

void qw_turb_start(const qw_model* m, qw_turb_state* ts, double h, qw_rng* r) {
  const qw_turbulence* tb = &m->wind.turb;
  memset(ts->length, 0, sizeof ts->length);
  set_params(m, ts, h);
  if (tb->model == QW_TURB_DRYDEN_PAPER) {
    qw_dryden_paper_start(ts, r);
  } else {
    if (!(tb->rates && tb->params == QW_TURB_PARAMS_MIL)) {
      memcpy(ts->f, m->derived.turb_filter, sizeof ts->f);
    } else {
      double beta[3];
      qw_turb_rate_betas(tb->span, ts->length, beta);
      build_filters(tb->model, beta, 0, 3, ts->f);
    }
    if (!tb->rates) ts->f[3].n = 0;
    for (int ch = 0; ch < 4; ch++) {
      const qw_turb_filter* f = &ts->f[ch];
      double eta[NX];
      for (int j = 0; j < f->n; j++) eta[j] = qw_turb_normal(r);
      for (int i = 0; i < f->n; i++) {
        double s = 0.0;
        for (int j = 0; j <= i; j++) s += f->p_chol[i][j] * eta[j];
        ts->x[ch][i] = s;
      }
    }
    ts->ds = 0.0;
  }
  ts->started = 1;
  outputs(m, ts);
}

// one exact step of a channel of n states: x <- phi x + G eta (G in the filter's order);
// y[r] = c[r] x afterwards. n is a constant at each call, so the loops unroll.
static inline void channel_step(const int n, const int nout, const qw_turb_filter* f,
                                double phi[NX][NX], double g[NX][NX], double* x,
                                qw_rng* r, double y[2]) {
  double eta[NX], xn[NX];
  for (int j = 0; j < n; j++) eta[j] = qw_turb_normal(r);
  for (int i = 0; i < n; i++) {
    double s = 0.0;
    for (int j = 0; j < n; j++) s += phi[i][j] * x[j];
    xn[i] = s;
  }
  for (int i = 0; i < n; i++) {
    double s = 0.0;
    for (int j = 0; j <= i; j++) s += g[i][j] * eta[j];
    xn[f->order[i]] += s;
  }
  for (int k = 0; k < nout; k++) {
    double s = 0.0;
    for (int i = 0; i < n; i++) s += f->c[k][i] * xn[i];
    y[k] = s;
  }
  for (int i = 0; i < n; i++) x[i] = xn[i];
}

void qw_turb_step(const qw_model* m, qw_turb_state* ts, double h, double v, double dt,
                  qw_rng* r) {
  const qw_turbulence* tb = &m->wind.turb;
  update_params(m, ts, h);
  if (tb->model == QW_TURB_DRYDEN_PAPER) {
    if (tb->params == QW_TURB_PARAMS_EXPLICIT) {
      qw_turb_advance(m, v, dt, ts->uvw, r);  // the step's own (the batch's vector path)
    } else {
      qw_dryden_paper_step(ts, v, dt, r);
    }
    rotate(m, ts);
    return;
  }
  double ds = v * dt;
  if (!(ts->ds > 0.0) || fabs(ds - ts->ds) > tb->v_tol * ts->ds) discretise(m, ts, ds);
  double y[4][2] = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
  for (int ch = 0; ch < 4; ch++) {
    const qw_turb_filter* f = &ts->f[ch];
    switch (f->n * 2 + f->nout - 1) {  // (states, outputs)
      case 2: channel_step(1, 1, f, ts->phi[ch], ts->g[ch], ts->x[ch], r, y[ch]); break;
      case 4: channel_step(2, 1, f, ts->phi[ch], ts->g[ch], ts->x[ch], r, y[ch]); break;
      case 6: channel_step(3, 1, f, ts->phi[ch], ts->g[ch], ts->x[ch], r, y[ch]); break;
      case 7: channel_step(3, 2, f, ts->phi[ch], ts->g[ch], ts->x[ch], r, y[ch]); break;
      case 9: channel_step(4, 2, f, ts->phi[ch], ts->g[ch], ts->x[ch], r, y[ch]); break;
      default: break;  // unused channel
    }
  }
  for (int i = 0; i < 3; i++) ts->uvw[i] = ts->sigma[i] * y[i][0];
  if (tb->rates) {
    ts->pqr[0] = ts->sigma_p * y[3][0];
    ts->pqr[1] = ts->sigma[2] / ts->length[2] * y[2][1];  // q from w
    ts->pqr[2] = ts->sigma[1] / ts->length[1] * y[1][1];  // r from v
  }
  rotate(m, ts);
}
