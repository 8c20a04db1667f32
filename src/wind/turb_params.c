// Turbulence intensities and scale lengths from the situation (docs/wind.md,
// "Parameters from the height"): MIL-F-8785C / MIL-HDBK-1797 low altitude from h and W20,
// the probability-of-exceedance table above 2000 ft, linear interpolation of the
// parameters between 1000 and 2000 ft.
#include <math.h>

#include "wind/wind_internal.h"

// probability-of-exceedance table (JSBSim's): sigma in ft/s at these altitudes (ft);
// rows 1..7 = POE 2e-1, 1e-1, 1e-2 (light), 1e-3 (moderate), 1e-4, 1e-5 (severe), 1e-6
static const double poe_alt[12] = {500.0,   1750.0,  3750.0,  7500.0,  15000.0, 25000.0,
                                   35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0};
static const double poe_tab[7][12] = {
    {3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0},
    {8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0},
    {11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1},
    {15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1},
    {18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2}};

double qw_turb_poe_sigma(int level, double h_ft) {
  if (level < 1 || level > 7 || !isfinite(h_ft)) return NAN;
  const double* row = poe_tab[level - 1];
  if (h_ft <= poe_alt[0]) return row[0];
  for (int k = 1; k < 12; k++)
    if (h_ft <= poe_alt[k]) {
      double f = (h_ft - poe_alt[k - 1]) / (poe_alt[k] - poe_alt[k - 1]);
      return row[k - 1] + f * (row[k] - row[k - 1]);
    }
  return row[11];
}

void qw_turb_low_altitude(double h_ft, double w20, double sigma[3], double length_ft[3]) {
  double d = 0.177 + 0.000823 * h_ft;
  length_ft[0] = length_ft[1] = h_ft / pow(d, 1.2);
  length_ft[2] = h_ft;
  sigma[2] = 0.1 * w20;
  sigma[0] = sigma[1] = sigma[2] / pow(d, 0.4);
}

void qw_turb_filter_lengths(qw_turb_model model, const double given[3], double out[3]) {
  double f = model == QW_TURB_DRYDEN_1797 ? 2.0 : 1.0;
  out[0] = given[0];
  out[1] = f * given[1];
  out[2] = f * given[2];
}

double qw_turb_sigma_p(double sigma_w, double L_w, double b) {
  // integral over omega of |H_p|^2, H_p = sigma_w sqrt(0.8/V) (pi/4b)^(1/6) /
  // (L_w^(1/3) (1 + 4b s/(pi V))): V cancels
  return sigma_w * sqrt(0.8 * cbrt(QW_PI / (4.0 * b)) / cbrt(L_w * L_w) * QW_PI * QW_PI / (8.0 * b));
}

// W20 (m/s) and POE level of the severity
static void severity(const qw_model* m, double* w20, int* level) {
  const qw_turbulence* tb = &m->wind.turb;
  switch (tb->severity) {
    case QW_SEV_LIGHT: *w20 = 15.0 * QW_KT, *level = 3; break;
    case QW_SEV_MODERATE: *w20 = 30.0 * QW_KT, *level = 4; break;
    case QW_SEV_SEVERE: *w20 = 45.0 * QW_KT, *level = 6; break;
    case QW_SEV_SHEAR:
      *w20 = fabs(qw_shear_speed(&m->wind.shear, 20.0 * QW_FT));
      *level = tb->poe_level;
      break;
    case QW_SEV_CUSTOM:
    default: *w20 = tb->w20, *level = tb->poe_level; break;
  }
}

void qw_turb_params_at(const qw_model* m, double h, double sigma[3], double length[3],
                       double* sigma_p) {
  const qw_turbulence* tb = &m->wind.turb;
  if (tb->params != QW_TURB_PARAMS_MIL) {
    for (int i = 0; i < 3; i++) sigma[i] = tb->sigma[i];
    if (tb->model == QW_TURB_DRYDEN_PAPER)
      for (int i = 0; i < 3; i++) length[i] = tb->length[i];
    else
      qw_turb_filter_lengths(tb->model, tb->length, length);
  } else {
    double w20;
    int level;
    severity(m, &w20, &level);
    double h_ft = (h > tb->h_min ? h : tb->h_min) / QW_FT;
    double l_high = tb->model == QW_TURB_VON_KARMAN ? 2500.0 : 1750.0;  // ft
    double s_lo[3], l_lo[3];
    if (h_ft <= 1000.0) {
      qw_turb_low_altitude(h_ft, w20, s_lo, l_lo);
      for (int i = 0; i < 3; i++) {
        sigma[i] = s_lo[i];
        length[i] = l_lo[i] * QW_FT;
      }
    } else {
      double s_hi = qw_turb_poe_sigma(level, h_ft > 2000.0 ? h_ft : 2000.0) * QW_FT;
      double f = h_ft >= 2000.0 ? 1.0 : (h_ft - 1000.0) / 1000.0;
      qw_turb_low_altitude(1000.0, w20, s_lo, l_lo);
      for (int i = 0; i < 3; i++) {
        sigma[i] = s_lo[i] + f * (s_hi - s_lo[i]);
        length[i] = (l_lo[i] + f * (l_high - l_lo[i])) * QW_FT;
      }
    }
  }
  if (sigma_p)
    *sigma_p = tb->rates ? qw_turb_sigma_p(sigma[2], length[2], tb->span) : 0.0;
}
