// Blade flapping and aerodynamic drag (docs/model.md, "Aerodynamics"): the scalar entry
// points of the stage qs_aero (src/aero.h).
#include "aero.h"
#include "rotation.h"

void qw_aero_forces(const qw_model* m, const double R_be[3][3], const double vk[3],
                    double force_e[3], double moment_b[3]) {
  const qw_aero* a = &m->aero;
  qs_aero(&m->derived.par, a->flapping, a->drag, a->drag_moment, R_be, vk, force_e, moment_b);
}

void qw_aero_parts(const qw_model* m, const qw_data* d, double flap[6], double drag[6]) {
  double R[3][3];
  qs_dcm(d->body.quat, R);
  const qw_step_par* p = &m->derived.par;
  const qw_drag_moment dm = m->aero.drag_moment;
  for (int i = 0; i < 6; i++) flap[i] = drag[i] = 0.0;
  if (m->aero.flapping) qs_aero(p, 1, 0, dm, (const double(*)[3])R, d->airspeed, flap, flap + 3);
  if (m->aero.drag) qs_aero(p, 0, 1, dm, (const double(*)[3])R, d->airspeed, drag, drag + 3);
}
