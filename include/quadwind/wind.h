// quadwind: the wind field on its own (docs/wind.md): shear V_wq, 1-cosine gusts V_wt and
// turbulence V_wd, earth NED, for `quadwind wind` and for other simulators. Depends on
// libm only; nothing here allocates.
//
// Stand-alone use, per step of m->scenario.dt (the order qw_step keeps, docs/wind.md "Step order"):
//   qw_model m = qw_model_default();  ... set m.wind ...;  qw_model_compile(&m, ...);
//   qw_reset(&m, d, seed);                  // seeds d->rng, calls qw_wind_reset
//   loop: set d->body.pos, d->body.vel      // the point the wind is wanted at
//         qw_wind_prepare(&m, d);
//         d->step++; d->time = d->step * m.scenario.dt;
//         qw_wind_advance(&m, d);
//         qw_wind_eval(&m, d, d->time, d->body.pos, &d->wind);
#ifndef QUADWIND_WIND_H
#define QUADWIND_WIND_H

#include <stddef.h>

#include "quadwind/types.h"

#ifdef __cplusplus
extern "C" {
#endif

// ---------------------------------------------------------------- description

// the paper's wind (shear, one gust, dryden-paper turbulence from 10 s) and the
// defaults of everything else in the wind
qw_wind qw_wind_default(void);

// validate m->wind and fill its derived fields (called by qw_model_compile);
// 0 on success, else -1 with the offending key and a message
int qw_wind_compile(qw_model* m, char* key, size_t key_sz, char* err, size_t err_sz);

// ---------------------------------------------------------------- the pipeline (src/wind/wind.c)

// the wind's state at d->time after a reset of d (turbulence due at once started with a
// stationary draw from d->rng); qw_reset calls it
void qw_wind_reset(const qw_model* m, qw_data* d);

// the step's start: the height, the shear's log cache and the wind's V
// (d->wind_state.speed) from d->body and d->wind; call before the body moves
void qw_wind_prepare(const qw_model* m, qw_data* d);

// the wind at an integrator stage at time t (s) and the point pos (earth NED, m), earth NED,
// m/s: the mean wind (shear, the gridded field, time-domain gusts) plus the part held over
// the step
void qw_wind_stage(const qw_model* m, const qw_data* d, double t, const double pos[3], double out[3]);

// the step's end (d->time already advanced): distance-domain gusts, the turbulence (or
// its onset), then the held wind
void qw_wind_advance(const qw_model* m, qw_data* d);

// the full wind at time t at position pos (earth NED); turbulence and distance-domain
// gusts from d's state
void qw_wind_eval(const qw_model* m, const qw_data* d, double t, const double pos[3],
                  qw_wind_sample* w);

// ---------------------------------------------------------------- evaluators

// horizontal mean-wind speed (m/s) at height h (m) by the shear's profile: log law (0 for
// h <= Z0) or power law (0 for h <= 0); the vertical component is not included
double qw_shear_speed(const qw_shear* s, double h);

// the gust's speed (m/s) at x since its start (x: s for form time, m for form distance)
double qw_gust_shape(const qw_gust* g, double x);

// ---------------------------------------------------------------- turbulence models

// the models' names, by qw_turb_model, NULL-terminated
extern const char* const qw_turb_model_names[QW_TURB_COUNT + 1];

// name of a turbulence model ("dryden-paper", "dryden-mil-f-8785c", ...)
const char* qw_turb_model_name(qw_turb_model model);

// analytic one-sided PSD ((m/s)^2 per rad/s, per unit of one-sided white noise) of axis
// i (0 u, 1 v, 2 w) of the model's filter, sigma (m/s), length L (model's convention, m),
// speed V (m/s), at omega (rad/s)
double qw_turb_psd(qw_turb_model model, int i, double sigma, double L, double V, double omega);

#ifdef __cplusplus
}
#endif
#endif
