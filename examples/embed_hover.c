// Embedding libquadwind: fly the paper's hover in each aero case on two
// threads at once, one shared const model per case, one qw_data per run.
#include <pthread.h>
#include <stdio.h>

#include <quadwind/quadwind.h>

typedef struct job {
  const qw_model* m;
  uint64_t seed;
  qw_stats stats;
  int rc;
} job;

static void* fly(void* arg) {
  job* j = arg;
  qw_data d;  // per-run state: on this thread's stack, nothing shared
  qw_reset(j->m, &d, j->seed);
  qw_stats_init(&j->stats);
  uint64_t n = (uint64_t)(j->m->scenario.duration / j->m->scenario.dt + 0.5);
  j->rc = QW_OK;
  for (uint64_t i = 0; i < n && j->rc == QW_OK; i++) {
    j->rc = qw_step(j->m, &d);
    qw_stats_add(j->m, &d, &j->stats);
  }
  return NULL;
}

int main(void) {
  static const char* const cases[] = {"none", "flapping", "drag", "both"};
  for (int c = 0; c < 4; c++) {
    qw_model m = qw_model_default();
    qw_aero_set_case(&m.aero, cases[c]);
    char key[64], err[256];
    if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    job jobs[2] = {{.m = &m, .seed = 1}, {.m = &m, .seed = 2}};
    pthread_t th[2];
    for (int i = 0; i < 2; i++) pthread_create(&th[i], NULL, fly, &jobs[i]);
    for (int i = 0; i < 2; i++) pthread_join(th[i], NULL);
    for (int i = 0; i < 2; i++)
      printf("%-8s seed %llu: %s, position std x %.4f y %.4f z %.5f m\n", cases[c],
             (unsigned long long)jobs[i].seed, jobs[i].rc ? "diverged" : "ok",
             qw_stat_std(&jobs[i].stats.pos_err[0]), qw_stat_std(&jobs[i].stats.pos_err[1]),
             qw_stat_std(&jobs[i].stats.pos_err[2]));
  }
  return 0;
}
