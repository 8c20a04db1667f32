// Geometric tracking control on SE(3) (Lee, Leok and McClamroch 2010; docs/controllers.md,
// "SE(3) geometric tracking"): the scalar entry point of the stage qs_se3 (src/control_se3.h).
#include "control_se3.h"

void qw_se3_update(const qw_model* m, qw_data* d, double wrench[4]) {
  const qs_ctx c = QS_CTX1(m);
  double acc[3];
  qw_reference_acc(&m->scenario, d->time, acc);
  qs_se3(&c, &d->sensed, d->ref_pos, d->ref_vel, acc, wrench);
}
