// quadwind: the MIL-F-8785C / MIL-HDBK-1797 turbulence tables and formulas
// (docs/wind.md, "Parameters from the height"). Depends on libm only.
#ifndef QUADWIND_MIL_H
#define QUADWIND_MIL_H

#include "quadwind/types.h"

#ifdef __cplusplus
extern "C" {
#endif

// intensities (m/s) and filter lengths (MIL-F-8785C form, m) of the model at height h (m)
// by m->wind.turb.params; the p intensity (rad/s) in *sigma_p if not NULL
void qw_turb_params_at(const qw_model* m, double h, double sigma[3], double length[3],
                       double* sigma_p);

// MIL low-altitude rules (h < 1000 ft), h in ft: sigma per W20 (any speed unit) and
// lengths in ft, MIL-F-8785C form (L_u = L_v, L_w = h)
void qw_turb_low_altitude(double h_ft, double w20, double sigma[3], double length_ft[3]);

// probability-of-exceedance sigma (ft/s) at h (ft) for level 1..7; NaN if out of range
double qw_turb_poe_sigma(int level, double h_ft);

// the exact von Karman spectra (MIL-F-8785C form), one-sided, (m/s)^2 per rad/s: axis i
// (0 u, 1 v, 2 w), sigma (m/s), length L (m), speed V (m/s), at omega (rad/s)
double qw_von_karman_psd_exact(int i, double sigma, double L, double V, double omega);

#ifdef __cplusplus
}
#endif
#endif
