// The scenario's reference trajectory: offset + amplitude sin(omega t + phase) per
// earth axis (docs/model.md, "Scenarios").
#include <math.h>

#include "internal.h"

void qw_reference(const qw_scenario* s, double t, double pos[3], double vel[3]) {
  for (int i = 0; i < 3; i++) {
    if (s->ref_amp[i] != 0.0) {
      double ph = s->ref_omega[i] * t + s->ref_phase[i];
      pos[i] = s->ref_offset[i] + s->ref_amp[i] * sin(ph);
      if (vel) vel[i] = s->ref_amp[i] * s->ref_omega[i] * cos(ph);
    } else {
      pos[i] = s->ref_offset[i];
      if (vel) vel[i] = 0.0;
    }
  }
}

void qw_reference_acc(const qw_scenario* s, double t, double acc[3]) {
  for (int i = 0; i < 3; i++)
    acc[i] = s->ref_amp[i] != 0.0
                 ? -s->ref_amp[i] * qw_sq(s->ref_omega[i]) * sin(s->ref_omega[i] * t + s->ref_phase[i])
                 : 0.0;
}
