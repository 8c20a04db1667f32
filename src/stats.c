// Running statistics over the window (Welford), no per-step storage.
#include <math.h>

#include "sim.h"

static void stat_init(qw_stat* s) {
  s->n = s->mean = s->m2 = 0.0;
  s->min = HUGE_VAL;
  s->max = -HUGE_VAL;
}

static void stat_add(qw_stat* s, double x) {
  s->n += 1.0;
  qs_stat_add(&s->mean, &s->m2, &s->min, &s->max, x, s->n, 1);
}

// one sample: 0; none: NaN (a run that ended before its window is not a perfect hold)
double qw_stat_std(const qw_stat* s) {
  return s->n > 1.0 ? sqrt(s->m2 / (s->n - 1.0)) : s->n > 0.0 ? 0.0 : NAN;
}

void qw_stats_init(qw_stats* s) {
  for (int i = 0; i < 3; i++) {
    stat_init(&s->pos_err[i]);
    stat_init(&s->euler[i]);
  }
  stat_init(&s->err_norm);
  s->t0 = s->t1 = 0.0;
}

int qw_stats_due(const qw_model* m, double t) {
  const double t0 = m->scenario.stats_t0, t1 = m->scenario.stats_t1;
  return !(t < t0 - 1e-9 || (t1 > 0.0 && t > t1 + 1e-9));
}

void qw_stats_add(const qw_model* m, const qw_data* d, qw_stats* s) {
  const double t = d->time;
  if (!qw_stats_due(m, t)) return;
  if (s->err_norm.n == 0.0) s->t0 = t;
  s->t1 = t;
  // the command at time t (the controller's ref_pos is one step old)
  double ref[3], xs[7];
  qw_reference(&m->scenario, t, ref, NULL);
  qs_stat_sample(d->body.x, d->euler, ref, xs);
  for (int i = 0; i < 3; i++) {
    stat_add(&s->pos_err[i], xs[i]);
    stat_add(&s->euler[i], xs[3 + i]);
  }
  stat_add(&s->err_norm, xs[6]);
}
