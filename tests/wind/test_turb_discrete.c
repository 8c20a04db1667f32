// The exact discretisation of the turbulence filters: the matrix exponential, Van Loan's
// noise covariance against the stationary identity Q = P - Phi P Phi^T, the stationary
// variance kept for any step (V dt / L from 1e-7 to 50) and for V changing every step,
// the cache of the discrete matrices (recomputed only past the tolerance), the paper's
// model unchanged, and independent runs.
#include "wind_test.h"
#include "spectra.h"

#define NX QW_TURB_NX

static double max_abs(int n, const double* a) {
  double m = 0.0;
  for (int i = 0; i < n * n; i++)
    if (fabs(a[i]) > m) m = fabs(a[i]);
  return m;
}

// exp([[0, 1], [-1, -2]] t) = e^-t [[1 + t, t], [-t, 1 - t]] (double pole at -1)
static void test_expm_against_closed_form(void** st) {
  (void)st;
  const double ts[] = {1e-7, 1e-3, 0.25, 1.0, 3.0, 40.0};
  for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
    double t = ts[k], a[4] = {0.0, t, -t, -2.0 * t}, e[4];
    qw_expm(2, a, e);
    double f = exp(-t), want[4] = {f * (1 + t), f * t, -f * t, f * (1 - t)};
    // scaling and squaring: relative accuracy ~1e-15 per squaring
    for (int i = 0; i < 4; i++) wt_near(e[i], want[i], 1e-11 * (fabs(want[i]) + f));
  }
  // a 3 x 3 with distinct eigenvalues: diag(-1, -2, -5) in another basis
  double S[9] = {1, 2, 0, 0, 1, 3, 1, 0, 1}, Si[9], D[9] = {0}, A[9], tmp[9], E[9];
  // inverse of S by cofactors
  double det = S[0] * (S[4] * S[8] - S[5] * S[7]) - S[1] * (S[3] * S[8] - S[5] * S[6]) +
               S[2] * (S[3] * S[7] - S[4] * S[6]);
  Si[0] = (S[4] * S[8] - S[5] * S[7]) / det;
  Si[1] = (S[2] * S[7] - S[1] * S[8]) / det;
  Si[2] = (S[1] * S[5] - S[2] * S[4]) / det;
  Si[3] = (S[5] * S[6] - S[3] * S[8]) / det;
  Si[4] = (S[0] * S[8] - S[2] * S[6]) / det;
  Si[5] = (S[2] * S[3] - S[0] * S[5]) / det;
  Si[6] = (S[3] * S[7] - S[4] * S[6]) / det;
  Si[7] = (S[1] * S[6] - S[0] * S[7]) / det;
  Si[8] = (S[0] * S[4] - S[1] * S[3]) / det;
  const double lam[3] = {-1.0, -2.0, -5.0};
  for (double t = 1e-4; t < 20.0; t *= 7.0) {
    for (int i = 0; i < 3; i++) D[4 * i] = lam[i] * t;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        tmp[3 * i + j] = 0.0;
        for (int k = 0; k < 3; k++) tmp[3 * i + j] += S[3 * i + k] * D[3 * k + j];
      }
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        A[3 * i + j] = 0.0;
        for (int k = 0; k < 3; k++) A[3 * i + j] += tmp[3 * i + k] * Si[3 * k + j];
      }
    qw_expm(3, A, E);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double want = 0.0;
        for (int k = 0; k < 3; k++) want += S[3 * i + k] * exp(lam[k] * t) * Si[3 * k + j];
        wt_near(E[3 * i + j], want, 1e-12 * (1.0 + fabs(want)));
      }
  }
}

static void filter_mats(const qw_turb_filter* f, double* A, double* P, double* BWB) {
  int n = f->n;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      A[i * n + j] = f->a[i][j];
      P[i * n + j] = f->p[i][j];
      BWB[i * n + j] = WT_PI * f->b[i] * f->b[j];
    }
}

// Van Loan's Q equals P - Phi P Phi^T for every channel of the standard models, from
// short steps to 0.3 scale lengths (beyond that Van Loan's exponential of the unstable
// block overflows its digits; the identity, which the library uses, holds for any step:
// test_every_step_keeps_the_covariance); and Van Loan's Phi is exp(A step)
static void test_van_loan_equals_stationary_identity(void** st) {
  (void)st;
  const qw_turb_model models[2] = {QW_TURB_DRYDEN_8785C, QW_TURB_VON_KARMAN};
  const double steps[] = {1e-6, 1e-4, 1e-2, 0.1, 0.3};
  for (int mi = 0; mi < 2; mi++)
    for (int ch = 0; ch < 4; ch++)
      for (int rate = 0; rate < 2; rate++) {
        if (rate && (ch == 0 || ch == 3)) continue;
        qw_turb_filter f;
        qw_turb_filter_build(models[mi], ch, rate ? 0.37 : 0.0, &f);
        int n = f.n;
        double A[NX * NX], P[NX * NX], BWB[NX * NX];
        filter_mats(&f, A, P, BWB);
        for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
          double h = steps[k], phi[NX * NX], q[NX * NX], Ah[NX * NX], E[NX * NX];
          qw_van_loan(n, A, BWB, h, phi, q);
          for (int i = 0; i < n * n; i++) Ah[i] = A[i] * h;
          qw_expm(n, Ah, E);
          for (int i = 0; i < n * n; i++) wt_near(phi[i], E[i], 1e-12 * (1.0 + max_abs(n, E)));
          for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
              double s = P[i * n + j];
              for (int a = 0; a < n; a++)
                for (int b = 0; b < n; b++) s -= E[i * n + a] * P[a * n + b] * E[j * n + b];
              // Van Loan's exponential of [[-A, W], [0, A^T]] loses digits on long steps
              wt_near(q[i * n + j], s, 1e-10 * max_abs(n, q) +
                                           1e-14 * max_abs(n, P));
            }
        }
      }
}

// the stationary variances: 1 for the MIL filters (sigma^2), the integral of |H|^2 for
// the von Karman approximations (about 0.97), and the Lyapunov solution satisfied
static void test_filter_variances(void** st) {
  (void)st;
  for (int ch = 0; ch < 4; ch++) {
    qw_turb_filter f;
    qw_turb_filter_build(QW_TURB_DRYDEN_8785C, ch, 0.0, &f);
    wt_near(f.var[0], 1.0, 1e-12);
  }
  sp_turb t = {SP_VK, {1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, 1.0, 0.0};
  for (int ch = 0; ch < 3; ch++) {
    qw_turb_filter f;
    qw_turb_filter_build(QW_TURB_VON_KARMAN, ch, 0.0, &f);
    double want = sp_variance(sp_velocity, &t, ch);
    wt_rel(f.var[0], want, 1e-4);
    printf("  von Karman %c: variance %.5f sigma^2\n", "uvw"[ch], f.var[0]);
    assert_true(f.var[0] > 0.95 && f.var[0] < 0.98);
    // A P + P A^T + pi B B^T = 0
    int n = f.n;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        double r = WT_PI * f.b[i] * f.b[j];
        for (int k = 0; k < n; k++) r += f.a[i][k] * f.p[k][j] + f.p[i][k] * f.a[j][k];
        wt_near(r, 0.0, 1e-12 * (1.0 + fabs(f.p[i][j])));
      }
  }
}

// the von Karman rational filters follow the exact spectra within 0.25 dB for
// omega L / V <= 10 (and fall as omega^-2 beyond, the exact as omega^-5/3)
static void test_von_karman_approximation(void** st) {
  (void)st;
  double worst[2] = {0.0, 0.0};
  for (double e = -3.0; e <= 1.0 + 1e-9; e += 0.01) {
    double x = pow(10.0, e);
    for (int i = 0; i < 2; i++) {
      double db = 10.0 * log10(qw_turb_psd(QW_TURB_VON_KARMAN, i, 1.0, 1.0, 1.0, x) /
                               qw_von_karman_psd_exact(i, 1.0, 1.0, 1.0, x));
      if (fabs(db) > fabs(worst[i])) worst[i] = db;
    }
  }
  printf("  von Karman rational / exact, omega L/V <= 10: u %+.3f dB, v %+.3f dB\n", worst[0],
         worst[1]);
  assert_true(fabs(worst[0]) < 0.25 && fabs(worst[1]) < 0.25);
  // the exact spectra integrate to sigma^2
  for (int i = 0; i < 2; i++) {
    double sum = 0.0, h = 1e-3;
    for (double e = -8.0; e < 8.0; e += h) {
      double w0 = pow(10.0, e), w1 = pow(10.0, e + h);
      sum += 0.5 * (qw_von_karman_psd_exact(i, 1.0, 1.0, 1.0, w0) +
                    qw_von_karman_psd_exact(i, 1.0, 1.0, 1.0, w1)) * (w1 - w0);
    }
    wt_rel(sum, 1.0, 2e-3);  // the omega^-5/3 tail beyond 1e8 is left out
  }
}

// a model of the turbulence alone: fixed V, explicit lengths, from t = 0
static qw_model turb_only(const char* model, double dt, double v, const char* lengths,
                          const char* extra) {
  char s_model[96], s_dt[64], s_v[64], s_len[128];
  snprintf(s_model, sizeof s_model, "wind.turbulence.model=%s", model);
  snprintf(s_dt, sizeof s_dt, "scenario.dt=%.17g", dt);
  snprintf(s_v, sizeof s_v, "wind.turbulence.v_fixed=%.17g", v);
  snprintf(s_len, sizeof s_len, "wind.turbulence.length=%s", lengths);
  const char* sets[] = {s_model, s_dt, s_v, s_len, "scenario.duration=1e6", "scenario.log_rate=0",
                        "scenario.stats_t0=0", "wind.shear.enabled=false",
                        "wind.gust.enabled=false", "wind.turbulence.t_start=0",
                        "wind.turbulence.speed=fixed", "wind.turbulence.sigma=1.0,0.8,0.5",
                        extra ? extra : "wind.turbulence.rates=false", NULL};
  return wt_model(sets);
}

// after a step, Phi P Phi^T + G G^T = P for every channel in use: the recursion keeps the
// stationary covariance exactly, whatever V dt / L (1e-7 .. 50)
static void test_every_step_keeps_the_covariance(void** st) {
  (void)st;
  const char* models[3] = {"dryden-mil-f-8785c", "dryden-mil-hdbk-1797", "von-karman"};
  const double vs[] = {1e-4, 1e-2, 1.0, 10.0, 100.0, 5e3, 5e4};
  double pos[3] = {0, 0, -5}, vel[3] = {0, 0, 0};
  for (int mi = 0; mi < 3; mi++)
    for (size_t k = 0; k < sizeof vs / sizeof vs[0]; k++) {
      qw_model m = turb_only(models[mi], 1e-3, vs[k], "1,1,1", "wind.turbulence.rates=true");
      qw_data* d = wt_data();
      qw_reset(&m, d, 3);
      wt_wind_step(&m, d, pos, vel);
      for (int ch = 0; ch < 4; ch++) {
        const qw_turb_filter* f = &d->wind_state.turb.f[ch];
        int n = f->n;
        assert_true(n > 0);
        double pmax = 0.0;
        for (int i = 0; i < n; i++)
          for (int j = 0; j < n; j++)
            if (fabs(f->p[i][j]) > pmax) pmax = fabs(f->p[i][j]);
        double cov[NX][NX];
        for (int i = 0; i < n; i++)
          for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int a = 0; a < n; a++)
              for (int b = 0; b < n; b++) s += d->wind_state.turb.phi[ch][i][a] * f->p[a][b] * d->wind_state.turb.phi[ch][j][b];
            cov[i][j] = s;
          }
        for (int i = 0; i < n; i++)  // G in the filter's order: row i is state order[i]
          for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int c = 0; c < n; c++) s += d->wind_state.turb.g[ch][i][c] * d->wind_state.turb.g[ch][j][c];
            cov[f->order[i]][f->order[j]] += s;
          }
        for (int i = 0; i < n; i++)
          for (int j = 0; j < n; j++) wt_near(cov[i][j], f->p[i][j], 1e-9 * pmax);
      }
      free(d);
    }
}

// steps far longer than the scale length (V dt / L = 5): samples nearly independent, the
// sample variance the model's variance
static void test_coarse_step_variance(void** st) {
  (void)st;
  const char* models[4] = {"dryden-paper", "dryden-mil-f-8785c", "dryden-mil-hdbk-1797",
                           "von-karman"};
  double pos[3] = {0, 0, -5}, vel[3] = {0, 0, 0};
  for (int mi = 0; mi < 4; mi++) {
    qw_model m = turb_only(models[mi], 0.02, 50.0, "0.2,0.2,0.2", NULL);
    qw_data* d = wt_data();
    qw_reset(&m, d, 11);
    const int N = 400000;
    double s2[3] = {0, 0, 0};
    for (int k = 0; k < N; k++) {
      wt_wind_step(&m, d, pos, vel);
      for (int i = 0; i < 3; i++) s2[i] += d->wind.turb_uvw[i] * d->wind.turb_uvw[i];
    }
    for (int i = 0; i < 3; i++) {
      printf("  %s %c: V dt/L = 5, variance %.4f, model %.4f\n", models[mi], "uvw"[i], s2[i] / N,
             m.derived.par.turb_var[i]);
      wt_rel(s2[i] / N, m.derived.par.turb_var[i], 0.03);
    }
    free(d);
  }
}

// V drawn anew every step (1 .. 40 m/s): the variance holds, and the lag-one covariance
// of the first-order u filter is sigma^2 E[exp(-V dt / L)]: the step is exact for the
// distance flown, whatever V did before
static void test_speed_changing_every_step(void** st) {
  (void)st;
  const char* models[3] = {"dryden-paper", "dryden-mil-f-8785c", "von-karman"};
  const char* tols[2] = {"wind.turbulence.v_tol=0", "wind.turbulence.v_tol=0.001"};
  double pos[3] = {0, 0, -5};
  for (int mi = 0; mi < 3; mi++)
    for (int ti = 0; ti < (mi == 0 ? 1 : 2); ti++) {
      char s_model[96];
      snprintf(s_model, sizeof s_model, "wind.turbulence.model=%s", models[mi]);
      const char* sets[] = {s_model, tols[ti], "scenario.dt=0.01", "scenario.duration=1e6",
                            "scenario.log_rate=0", "scenario.stats_t0=0",
                            "wind.shear.enabled=false", "wind.gust.enabled=false",
                            "wind.turbulence.t_start=0", "wind.turbulence.speed=relative",
                            "wind.turbulence.v_floor=0.5", "wind.turbulence.sigma=1.0,0.8,0.5",
                            "wind.turbulence.length=5,4,3", NULL};
      qw_model m = wt_model(sets);
      qw_data* d = wt_data();
      qw_reset(&m, d, 5);
      qw_rng r;
      qw_rng_seed(&r, 99);
      const int N = 2000000;
      double s2[3] = {0, 0, 0}, lag = 0.0, want_lag = 0.0, prev = d->wind_state.turb.uvw[0];
      for (int k = 0; k < N; k++) {
        double v = 1.0 + 39.0 * qw_rng_uniform(&r), vel[3] = {v, 0.0, 0.0};
        wt_wind_step(&m, d, pos, vel);
        const double* u = d->wind_state.turb.uvw;
        for (int i = 0; i < 3; i++) s2[i] += u[i] * u[i];
        lag += u[0] * prev;
        want_lag += exp(-d->wind_state.speed * 0.01 / 5.0);
        prev = u[0];
      }
      double var0 = m.derived.par.turb_var[0];
      for (int i = 0; i < 3; i++) {
        printf("  %s (%s) %c: variance %.4f, model %.4f\n", models[mi], tols[ti], "uvw"[i],
               s2[i] / N, m.derived.par.turb_var[i]);
        wt_rel(s2[i] / N, m.derived.par.turb_var[i], 0.03);
      }
      if (mi != 2) {  // first-order u (the paper's x too)
        printf("  %s lag-one covariance %.4f, expected %.4f\n", models[mi], lag / N,
               var0 * want_lag / N);
        wt_rel(lag / N, var0 * want_lag / N, 0.03);
      }
      free(d);
    }
}

// the discrete matrices are recomputed only when V dt moves past the tolerance
static void test_cache_tolerance(void** st) {
  (void)st;
  double pos[3] = {0, 0, -5};
  const char* tols[3] = {"wind.turbulence.v_tol=0.001", "wind.turbulence.v_tol=0",
                         "wind.turbulence.v_tol=0.01"};
  const int expect_lo[3] = {9, 1000, 1}, expect_hi[3] = {12, 1001, 2};
  for (int ti = 0; ti < 3; ti++) {
    const char* sets[] = {"wind.turbulence.model=von-karman", tols[ti], "scenario.stats_t0=0",
                          "wind.shear.enabled=false", "wind.gust.enabled=false",
                          "wind.turbulence.t_start=0", NULL};
    qw_model m = wt_model(sets);
    qw_data* d = wt_data();
    qw_reset(&m, d, 1);
    // V rises by 1e-5 (relative) a step: 1% in 1000 steps
    for (int k = 0; k < 1000; k++) {
      double vel[3] = {10.0 * (1.0 + 1e-5 * k), 0.0, 0.0};
      wt_wind_step(&m, d, pos, vel);
    }
    printf("  %s: %llu discretisations in 1000 steps\n", tols[ti],
           (unsigned long long)d->wind_state.turb.n_discretise);
    assert_in_range(d->wind_state.turb.n_discretise, expect_lo[ti], expect_hi[ti]);
    // at the cached V the step uses V dt within the tolerance
    double rel = fabs(d->wind_state.turb.ds - d->wind_state.speed * m.scenario.dt) / d->wind_state.turb.ds;
    assert_true(rel <= m.wind.turb.v_tol + 1e-15);
    // a constant V: no more discretisations
    uint64_t n0 = d->wind_state.turb.n_discretise;
    double vel[3] = {d->body.vel[0], 0.0, 0.0};
    for (int k = 0; k < 500; k++) wt_wind_step(&m, d, pos, vel);
    assert_true(d->wind_state.turb.n_discretise <= n0 + 1);
    free(d);
  }
}

// dryden-paper steps exactly as the core's qw_turb_advance (the default scenario's numbers)
static void test_paper_model_is_the_core_step(void** st) {
  (void)st;
  const char* sets[] = {"wind.turbulence.t_start=0", "scenario.stats_t0=0", NULL};
  qw_model m = wt_model(sets);
  qw_data* d = wt_data();
  qw_reset(&m, d, 42);
  qw_rng r;
  qw_rng_seed(&r, 42);
  double x[3];
  for (int i = 0; i < 3; i++) x[i] = sqrt(m.derived.par.turb_var[i]) * qw_rng_normal(&r);
  for (int i = 0; i < 3; i++) assert_true(d->wind_state.held[i] == x[i]);
  double pos[3] = {0, 0, -5};
  for (int k = 0; k < 20000; k++) {
    double vel[3] = {3.0 + sin(1e-3 * k), 0.5, -0.2};
    wt_wind_step(&m, d, pos, vel);
    qw_turb_advance(&m, d->wind_state.speed, m.scenario.dt, x, &r);
    for (int i = 0; i < 3; i++) assert_true(d->wind_state.held[i] == x[i]);
  }
  free(d);
}

// two runs of one model with the same seed, stepped in turn, give the same numbers; the
// model is not written during a run
static void test_runs_independent_model_const(void** st) {
  (void)st;
  const char* sets[] = {"wind.turbulence.model=von-karman", "wind.turbulence.params=mil",
                        "wind.turbulence.rates=true", "wind.gust2.enabled=true",
                        "wind.gust2.form=distance", "wind.gust2.t_start=11",
                        "scenario.duration=20", "scenario.stats_t0=0", NULL};
  qw_model m = wt_model(sets);
  qw_model copy = m;
  qw_data* a = wt_data();
  qw_data* b = wt_data();
  qw_data* c = wt_data();
  qw_reset(&m, a, 9);
  qw_reset(&m, b, 9);
  qw_reset(&m, c, 10);
  int differ = 0;
  for (int k = 0; k < 20000; k++) {
    assert_int_equal(qw_step(&m, a), QW_OK);
    assert_int_equal(qw_step(&m, c), QW_OK);
    assert_int_equal(qw_step(&m, b), QW_OK);
    assert_memory_equal(&a->body, &b->body, sizeof a->body);
    assert_memory_equal(a->wind.total, b->wind.total, sizeof a->wind.total);
    if (a->wind.turb[0] != c->wind.turb[0]) differ = 1;
  }
  assert_true(differ);
  assert_memory_equal(&m, &copy, sizeof m);
  free(a);
  free(b);
  free(c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_expm_against_closed_form),
      cmocka_unit_test(test_van_loan_equals_stationary_identity),
      cmocka_unit_test(test_filter_variances),
      cmocka_unit_test(test_von_karman_approximation),
      cmocka_unit_test(test_every_step_keeps_the_covariance),
      cmocka_unit_test(test_coarse_step_variance),
      cmocka_unit_test(test_speed_changing_every_step),
      cmocka_unit_test(test_cache_tolerance),
      cmocka_unit_test(test_paper_model_is_the_core_step),
      cmocka_unit_test(test_runs_independent_model_const),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
