// The step's stages over lanes (docs/architecture.md, "One physics"): what every stage
// header (aero.h, rotation.h, rigid_body.h, integrator.h, wind/wind_stage.h,
// control_cascade.h, control_indi.h, control_se3.h, mixer.h, control.h, sim.h) works on. A stage is a static inline
// function of values: the per-vehicle values of its lanes (qs_par), what every lane shares
// (the model's switches and timing), its inputs and its state, written once and compiled at
// each lane width (src/lane/lanes.h): at width 1 by src/sim.c for qw_step, at 1, 2, 4 and 8 by the
// batch's kernel (src/batch/batch_kernel.h). A stage reads a per-vehicle value only from qs_par and
// a shared one only from the model.
#ifndef QUADWIND_STAGE_H
#define QUADWIND_STAGE_H

#include "lane/lanes.h"
#include "lane/vmath.h"
#include "internal.h"

// the per-vehicle values of the lanes, read by the stages as QP(p, field): at width 1, and
// in a batch of one model (QS_PAR_LANES 0), qw_step_par itself (the model's derived.par),
// each value broadcast to the lanes as it is read; in a batch of many models (QS_PAR_LANES
// 1), qw_step_par with a lane for each double (each lane its own vehicle's value)
#if QW_W > 1 && defined(QS_PAR_LANES) && QS_PAR_LANES
#define QS_PAR_FIELD_(name, dims) vd name dims;
typedef struct qs_par {
  QW_STEP_PAR_LIST(QS_PAR_FIELD_)
} qs_par;
#undef QS_PAR_FIELD_
_Static_assert(sizeof(qs_par) == QW_W * sizeof(qw_step_par), "qs_par: a lane for each double");
#define QP(p, field) ((p)->field)
#else
typedef qw_step_par qs_par;
#define QP(p, field) v1((p)->field)
#endif

// a stage only some models run (SE(3), INDI): inline for one vehicle, out of line in the
// batch's kernels, which then stay small enough for the instruction cache
#if QW_W == 1
#define QS_SOMETIMES static inline
#else
#define QS_SOMETIMES static __attribute__((noinline, unused))
#endif

// a stage's context: the shared model, the lanes' values, and each lane's own as scalar code
// (the mixer's saturation, the command check) reads them
typedef struct qs_ctx {
  const qw_model* m;            // what every lane shares: switches, timing, layout, gusts
  const qs_par* p;              // the lanes' values
  const qw_step_par* lp[QW_W];  // lane l's values, as a plain struct
  int nr;                       // the model's rotor count (a constant where a driver knows it)
} qs_ctx;

// the context of one vehicle's model (width 1)
#define QS_CTX1(model) {(model), &(model)->derived.par, {&(model)->derived.par}, (model)->derived.n_rotor}

// ---------------------------------------------------------------- the lanes' state
// Each is the public struct at width 1 (the single step works in qw_data itself) and a
// struct of lanes with the same fields, made of vd only, at the batch's widths (loaded from
// and stored to consecutive rows, src/batch/batch_internal.h).

#if QW_W == 1
typedef qw_body qs_body;
typedef qw_pid_state qs_pid;
typedef qw_indi_state qs_indi;
typedef qw_ctl_trace qs_trace;
typedef qw_sensed qs_sensed;
#else
typedef struct qs_body {
  union {
    struct {
      vd pos[3], vel[3], quat[4], rate[3];
    };
    vd x[13];
  };
} qs_body;
typedef struct qs_pid {  // primed: shared by the lanes, an argument
  vd integ, d_filt, prev;
} qs_pid;
typedef struct qs_indi {  // primed: shared by the lanes, an argument
  vd rate_f[3][2], moment_f[3][2];
} qs_indi;
typedef struct qs_trace {
  vd vel_cmd[3], att_cmd[3], rate_cmd[3], u[4];
} qs_trace;
typedef struct qs_sensed {
  union {
    qs_body body;
    struct {
      vd pos[3], vel[3], quat[4], rate[3];
    };
  };
  vd euler[3], accel[3], omega[QW_ROTOR_MAX];
} qs_sensed;
#endif

// the integrated state's size (qs_body.x: pos, vel, quat, rate)
#define QS_NX 13

#endif
