// quadwind fleet: vehicles kept in memory (qw_fleet_new), stepped together on the fleet's
// workers. In lockstep (every vehicle at the same step, models that share a batch, lanes on)
// thread w flies the consecutive vehicles [eng_lo[w], eng_lo[w + 1]) on one batch, its
// "engine"; otherwise each vehicle flies alone on its qw_data, kept between the step's two
// halves. A partial reset or another thread count ends the lockstep (the engines' vehicles
// are taken into their qw_data and fly on alone); a reset of all of them starts it again.
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fleet_internal.h"

typedef struct qf_job {
  qw_fleet* f;
  int lo, hi;          // vehicles [lo, hi)
  int64_t nsteps;
  const double* cmd;   // n rows of stride doubles at level, or NULL: the models' own
  size_t stride;
  qw_cmd_level level;
  int eng;             // -1, or the engine that flies [lo, hi)
} qf_job;

// workers that wait for a generation of jobs, run theirs and report; job 0 is the caller's
typedef struct qf_pool {
  int nw;
  pthread_t th[QW_FLEET_THREADS_MAX];
  int started;
  pthread_mutex_t mu;
  pthread_cond_t go, done;
  uint64_t gen;
  int pending, quit;
  pid_t pid;  // the process that started them (a fork's child has none)
  qf_job jobs[QW_FLEET_THREADS_MAX];
  struct qf_warg {
    struct qf_pool* p;
    int w;
  } args[QW_FLEET_THREADS_MAX];
} qf_pool;

struct qw_fleet {
  int n, nm;
  qw_model* models;    // nm compiled models
  int* model_of;       // n: vehicle -> model
  qw_data* data;       // n: the vehicles flown alone, between the halves of a step
  qw_stats* stats;     // n: and their statistics
  uint64_t* end;       // n: steps of each vehicle's scenario
  qw_fleet_options o;
  int share;           // every model can share a batch with models[0]
  int neng;            // engines (0: none)
  qw_batch* eng[QW_FLEET_THREADS_MAX];
  int eng_lo[QW_FLEET_THREADS_MAX + 1];
  int sync;            // in lockstep: the state is in the engines (not in data, stats)
  qf_pool* pool;
};

// ---------------------------------------------------------------- the engines

static void eng_free(qw_fleet* f) {
  for (int w = 0; w < f->neng; w++) qw_batch_free(f->eng[w]);
  f->neng = 0;
  f->sync = 0;
}

// the engine and lane of vehicle i (in lockstep)
static void eng_locate(const qw_fleet* f, int i, int* w, int* j) {
  int a = 0;
  while (a + 1 < f->neng && i >= f->eng_lo[a + 1]) a++;
  *w = a;
  *j = i - f->eng_lo[a];
}

// engine w over the vehicles [lo, lo + nw)
static qw_batch* eng_new(qw_fleet* f, int lo, int nw) {
  const int width = qf_width(&f->o, nw);
  if (f->nm == 1) return qw_batch_new(&f->models[0], nw, width, NULL, 0);
  const qw_model** ms = malloc((size_t)nw * sizeof(const qw_model*));
  if (!ms) return NULL;
  for (int j = 0; j < nw; j++) ms[j] = &f->models[f->model_of[lo + j]];
  qw_batch* b = qw_batch_new_each(ms, nw, width, NULL, 0);
  free(ms);
  return b;
}

// (re)start the lockstep from seeds; where the batched step does not take the models (or
// there is no memory for it) the vehicles fly alone. 0
static int eng_start(qw_fleet* f, const uint64_t* seeds) {
  f->sync = 0;
  if (!f->share || !qf_batched(&f->o)) return 0;
  const int t = f->o.threads < f->n ? f->o.threads : f->n;
  if (f->neng != t) {
    eng_free(f);
    for (int w = 0; w < t; w++) {
      f->eng_lo[w] = (int)((long long)f->n * w / t);
      f->eng_lo[w + 1] = (int)((long long)f->n * (w + 1) / t);
      f->eng[w] = eng_new(f, f->eng_lo[w], f->eng_lo[w + 1] - f->eng_lo[w]);
      if (!f->eng[w]) {
        eng_free(f);
        return 0;
      }
      f->neng = w + 1;
    }
  }
  for (int w = 0; w < f->neng; w++) qw_batch_reset(f->eng[w], seeds + f->eng_lo[w]);
  f->sync = 1;
  return 0;
}

int qw_fleet_get(const qw_fleet* f, int i, qw_data* d) {
  if (i < 0 || i >= f->n) return -1;
  if (!f->sync) {
    *d = f->data[i];
    return QW_OK;
  }
  int w, j;
  eng_locate(f, i, &w, &j);
  qw_batch_result r;
  qw_batch_get(f->eng[w], j, d);
  qw_batch_result_of(f->eng[w], j, &r);
  d->diverged = r.diverged;
  if (!r.diverged) qw_step1(&f->models[f->model_of[i]], d);
  return QW_OK;
}

int qw_fleet_result_of(const qw_fleet* f, int i, qw_fleet_result* r) {
  if (i < 0 || i >= f->n) return -1;
  if (f->sync) {
    int w, j;
    eng_locate(f, i, &w, &j);
    return qw_batch_result_of(f->eng[w], j, r);
  }
  const qw_data* d = &f->data[i];
  r->diverged = d->diverged;
  r->steps = d->step;
  r->time = d->time;
  r->n_clamped = d->n_clamped;
  r->stats = f->stats[i];
  return QW_OK;
}

// from here on every vehicle flies alone, from where the engines left it
static void eng_leave(qw_fleet* f) {
  if (!f->sync) return;
  for (int i = 0; i < f->n; i++) {
    qw_fleet_result r;
    qw_fleet_get(f, i, &f->data[i]);
    qw_fleet_result_of(f, i, &r);
    f->stats[i] = r.stats;
  }
  f->sync = 0;
}

// ---------------------------------------------------------------- new, reset

static void reset_one(qw_fleet* f, int i, uint64_t seed) {
  const qw_model* m = &f->models[f->model_of[i]];
  qw_reset(m, &f->data[i], seed);
  qw_stats_init(&f->stats[i]);
  qw_step1(m, &f->data[i]);
}

int qw_fleet_reset(qw_fleet* f, const uint64_t* seeds, const unsigned char* mask) {
  int all = 1;
  for (int i = 0; mask && i < f->n; i++) all &= mask[i] != 0;
  if (!all) eng_leave(f);  // some vehicles only: they all leave the lockstep
  for (int i = 0; i < f->n; i++)
    if (!mask || mask[i]) reset_one(f, i, seeds[i]);
  return all ? eng_start(f, seeds) : 0;
}

static int check_new(const qw_model* const* ms, int n, const qw_fleet_options* o, char* err,
                     size_t err_sz) {
  if (!ms || n < 1) return snprintf(err, err_sz, "a fleet needs n >= 1 vehicles"), -1;
  if (o->threads < 1 || o->threads > QW_FLEET_THREADS_MAX)
    return snprintf(err, err_sz, "threads = %d must be in 1..%d", o->threads, QW_FLEET_THREADS_MAX), -1;
  const int w = o->width;
  if (w != 0 && ((w != 1 && w != 2 && w != 4 && w != 8) || !(qw_batch_widths() & (1 << w))))
    return snprintf(err, err_sz, "width = %d: this processor does not run that width", w), -1;
  for (int i = 0; i < n; i++)
    if (!ms[i] || ms[i]->derived.compiled != QW_COMPILED)
      return snprintf(err, err_sz, "vehicle %d: the model is not compiled (qw_model_compile)", i), -1;
  return 0;
}

// the models (one copy for consecutive vehicles of one pointer), the ends, whether they share
static void take_models(qw_fleet* f, const qw_model* const* ms) {
  f->nm = 0;
  for (int i = 0; i < f->n; i++) {
    if (i == 0 || ms[i] != ms[i - 1]) f->models[f->nm++] = *ms[i];
    f->model_of[i] = f->nm - 1;
    f->end[i] = qf_steps(ms[i]);
  }
  f->share = 1;
  for (int k = 1; k < f->nm && f->share; k++)
    f->share = qw_batch_compatible(&f->models[0], &f->models[k]);
}

qw_fleet* qw_fleet_new(const qw_model* const* ms, int n, const uint64_t* seeds,
                       const qw_fleet_options* o, char* err, size_t err_sz) {
  if (check_new(ms, n, o, err, err_sz)) return NULL;
  qw_fleet* f = calloc(1, sizeof *f);
  uint64_t* s1 = seeds ? NULL : malloc((size_t)n * sizeof *s1);
  if (f) {
    f->n = n;
    f->o = *o;
    f->models = malloc((size_t)n * sizeof *f->models);
    f->model_of = malloc((size_t)n * sizeof *f->model_of);
    f->data = malloc((size_t)n * sizeof *f->data);
    f->stats = malloc((size_t)n * sizeof *f->stats);
    f->end = malloc((size_t)n * sizeof *f->end);
  }
  if (!f || (!seeds && !s1) || !f->models || !f->model_of || !f->data || !f->stats || !f->end) {
    free(s1);
    qw_fleet_free(f);
    snprintf(err, err_sz, "out of memory (a fleet of %d vehicles)", n);
    return NULL;
  }
  take_models(f, ms);
  for (int i = 0; s1 && i < n; i++) s1[i] = 1 + (uint64_t)i;
  qw_fleet_reset(f, seeds ? seeds : s1, NULL);
  free(s1);
  return f;
}

static void pool_free(qf_pool* p);

void qw_fleet_free(qw_fleet* f) {
  if (!f) return;
  eng_free(f);
  if (f->pool && f->pool->pid == getpid()) pool_free(f->pool);
  free(f->models);
  free(f->model_of);
  free(f->data);
  free(f->stats);
  free(f->end);
  free(f);
}

int qw_fleet_size(const qw_fleet* f) { return f->n; }

const qw_model* qw_fleet_model_of(const qw_fleet* f, int i) {
  return i >= 0 && i < f->n ? &f->models[f->model_of[i]] : NULL;
}

uint64_t qw_fleet_end(const qw_fleet* f, int i) { return i >= 0 && i < f->n ? f->end[i] : 0; }

int qw_fleet_threads(const qw_fleet* f) { return f->o.threads; }

int qw_fleet_set_threads(qw_fleet* f, int threads) {
  if (threads < 1 || threads > QW_FLEET_THREADS_MAX) return -1;
  f->o.threads = threads;
  return 0;
}

int qw_fleet_width(const qw_fleet* f) {
  return f->sync && f->neng > 0 ? qw_batch_width(f->eng[0]) : 0;
}

// ---------------------------------------------------------------- steps

static void job_run(const qf_job* j) {
  qw_fleet* f = j->f;
  if (j->eng >= 0) {
    qw_batch* e = f->eng[j->eng];
    const uint64_t end = f->end[j->lo];  // one batch: one scenario's timing
    const double* cmd = j->cmd ? j->cmd + (size_t)j->lo * j->stride : NULL;
    for (int64_t s = 0; s < j->nsteps && qw_batch_steps(e) < end; s++)
      if ((cmd ? qw_batch_step_cmd(e, j->level, cmd, j->stride) : qw_batch_step(e)) == 0) break;
    return;
  }
  for (int i = j->lo; i < j->hi; i++) {
    const qw_model* m = &f->models[f->model_of[i]];
    qw_data* d = &f->data[i];
    qw_command c, *cp = NULL;
    if (j->cmd) {
      memset(&c, 0, sizeof c);
      c.level = j->level;
      const int k = qw_cmd_level_values(m, j->level);
      memcpy(c.v, j->cmd + (size_t)i * j->stride, (size_t)k * sizeof(double));
      cp = &c;
    }
    for (int64_t s = 0; s < j->nsteps && !d->diverged && d->step < f->end[i]; s++) {
      if (qw_step2(m, d, cp)) break;
      qw_stats_add(m, d, &f->stats[i]);
      qw_step1(m, d);
    }
  }
}

static void* pool_worker(void* arg) {
  struct qf_warg* a = arg;
  qf_pool* p = a->p;
  uint64_t seen = 0;
  pthread_mutex_lock(&p->mu);
  for (;;) {
    while (p->gen == seen && !p->quit) pthread_cond_wait(&p->go, &p->mu);
    if (p->quit) break;
    seen = p->gen;
    pthread_mutex_unlock(&p->mu);
    job_run(&p->jobs[a->w + 1]);
    pthread_mutex_lock(&p->mu);
    if (--p->pending == 0) pthread_cond_signal(&p->done);
  }
  pthread_mutex_unlock(&p->mu);
  return NULL;
}

static void pool_free(qf_pool* p) {
  if (!p) return;
  pthread_mutex_lock(&p->mu);
  p->quit = 1;
  pthread_cond_broadcast(&p->go);
  pthread_mutex_unlock(&p->mu);
  for (int w = 0; w < p->started; w++) pthread_join(p->th[w], NULL);
  pthread_mutex_destroy(&p->mu);
  pthread_cond_destroy(&p->go);
  pthread_cond_destroy(&p->done);
  free(p);
}

// nw workers, or NULL
static qf_pool* pool_new(int nw) {
  qf_pool* p = calloc(1, sizeof *p);
  if (!p) return NULL;
  p->nw = nw;
  p->pid = getpid();
  pthread_mutex_init(&p->mu, NULL);
  pthread_cond_init(&p->go, NULL);
  pthread_cond_init(&p->done, NULL);
  for (int w = 0; w < nw; w++) {
    p->args[w] = (struct qf_warg){p, w};
    if (pthread_create(&p->th[w], NULL, pool_worker, &p->args[w])) {
      pool_free(p);
      return NULL;
    }
    p->started = w + 1;
  }
  return p;
}

// the workers for t jobs (t - 1 of them), or NULL: the caller then runs every job itself
static qf_pool* pool_for(qw_fleet* f, int t) {
  if (f->pool && f->pool->pid != getpid()) f->pool = NULL;  // forked: its workers are not here
  if (t > 1 && (!f->pool || f->pool->nw != t - 1)) {
    pool_free(f->pool);
    f->pool = pool_new(t - 1);
  }
  return t > 1 ? f->pool : NULL;
}

// Each vehicle is stepped by one thread alone, in the same order of calls, over the same
// shares whether the workers run or not: the results do not depend on the thread count.
int qw_fleet_step(qw_fleet* f, int64_t nsteps, qw_cmd_level level, const double* cmd,
                  size_t stride) {
  const int t = f->o.threads < f->n ? f->o.threads : f->n;
  if (t < 1) return 0;
  qf_pool* p = pool_for(f, t);
  if (f->sync && f->neng != t) eng_leave(f);  // engines of another thread count: alone
  qf_job local[QW_FLEET_THREADS_MAX];
  qf_job* jobs = p ? p->jobs : local;
  for (int w = 0; w < t; w++) {
    const int lo = f->sync ? f->eng_lo[w] : (int)((long long)f->n * w / t);
    const int hi = f->sync ? f->eng_lo[w + 1] : (int)((long long)f->n * (w + 1) / t);
    jobs[w] = (qf_job){f, lo, hi, nsteps, cmd, stride, level, f->sync ? w : -1};
  }
  if (p) {
    pthread_mutex_lock(&p->mu);
    p->pending = p->nw;
    p->gen++;
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
  }
  job_run(&jobs[0]);
  for (int w = 1; !p && w < t; w++) job_run(&jobs[w]);
  if (p) {
    pthread_mutex_lock(&p->mu);
    while (p->pending > 0) pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
  }
  return 0;
}

int qw_fleet_finish(qw_fleet* f) {
  uint64_t most = 0;
  for (int i = 0; i < f->n; i++)
    if (f->end[i] > most) most = f->end[i];
  return qw_fleet_step(f, (int64_t)most, QW_CMD_POSITION, NULL, 0);
}

// ---------------------------------------------------------------- reading

static void view_of(const qw_fleet_view* v, int i, const qw_data* d, uint64_t end) {
  if (v->body) memcpy(v->body + (size_t)i * 13, &d->body, 13 * sizeof(double));
  if (v->wind) memcpy(v->wind + (size_t)i * 3, d->wind.total, 3 * sizeof(double));
  if (v->ref_pos) memcpy(v->ref_pos + (size_t)i * 3, d->ref_pos, 3 * sizeof(double));
  if (v->ref_vel) memcpy(v->ref_vel + (size_t)i * 3, d->ref_vel, 3 * sizeof(double));
  if (v->sensed) memcpy(v->sensed + (size_t)i * 13, &d->sensed, 13 * sizeof(double));
  if (v->time) v->time[i] = d->time;
  if (v->steps) v->steps[i] = d->step;
  if (v->code) v->code[i] = d->diverged;
  if (v->ended) v->ended[i] = d->diverged != 0 || d->step >= end;
}

// the rows of engine w; a vehicle that diverged, or one whose sensors draw (what the coming
// step senses is not in the rows), through qw_fleet_get (tmp: room for one qw_data)
static void view_engine(const qw_fleet* f, const qw_fleet_view* v, int w, qw_data* tmp) {
  const qw_batch* e = f->eng[w];
  const int lo = f->eng_lo[w];
  const qw_model* m = &f->models[f->model_of[lo]];  // one timing and reference in a batch
  const double t = qw_batch_time(e);
  const uint64_t steps = qw_batch_steps(e);
  double rp[3], rv[3] = {0, 0, 0};
  if (m->derived.ref_still)  // as qw_step1 leaves a vehicle's reference
    memcpy(rp, m->scenario.ref_offset, sizeof rp);
  else
    qw_reference(&m->scenario, t, rp, rv);
  const double* row[13];
  for (int k = 0; k < 3; k++) {
    row[k] = qw_batch_row(e, QW_BF_POS, k);
    row[3 + k] = qw_batch_row(e, QW_BF_VEL, k);
    row[10 + k] = qw_batch_row(e, QW_BF_RATE, k);
  }
  for (int k = 0; k < 4; k++) row[6 + k] = qw_batch_row(e, QW_BF_QUAT, k);
  const double* alive = qw_batch_row(e, QW_BF_ALIVE, 0);
  for (int j = 0, i = lo; i < f->eng_lo[w + 1]; j++, i++) {
    if (alive[j] == 0.0 || f->models[f->model_of[i]].sensors.enabled) {
      qw_fleet_get(f, i, tmp);
      view_of(v, i, tmp, f->end[i]);
      continue;
    }
    double x[13];
    for (int k = 0; k < 13; k++) x[k] = row[k][j];
    if (v->body) memcpy(v->body + (size_t)i * 13, x, sizeof x);
    if (v->sensed) memcpy(v->sensed + (size_t)i * 13, x, sizeof x);  // sensors off: the truth
    for (int k = 0; v->wind && k < 3; k++)
      v->wind[i * 3 + k] = qw_batch_row(e, QW_BF_SHEAR, k)[j] + qw_batch_row(e, QW_BF_GUST, k)[j] +
                           qw_batch_row(e, QW_BF_TURB, k)[j];
    if (v->ref_pos) memcpy(v->ref_pos + (size_t)i * 3, rp, sizeof rp);
    if (v->ref_vel) memcpy(v->ref_vel + (size_t)i * 3, rv, sizeof rv);
    if (v->time) v->time[i] = t;
    if (v->steps) v->steps[i] = steps;
    if (v->code) v->code[i] = 0;
    if (v->ended) v->ended[i] = steps >= f->end[i];
  }
}

void qw_fleet_read(const qw_fleet* f, const qw_fleet_view* v) {
  if (!f->sync) {
    for (int i = 0; i < f->n; i++) view_of(v, i, &f->data[i], f->end[i]);
    return;
  }
  qw_data tmp;
  for (int w = 0; w < f->neng; w++) view_engine(f, v, w, &tmp);
}
