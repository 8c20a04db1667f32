// quadwind sitl: the sensors an autopilot needs beyond the IMU (docs/sitl.md, "Sensors"),
// from the true state: a barometer (ISA pressure, noise, a drifting offset), a
// magnetometer (a constant earth field, noise) and GPS (at its rate, a latency, noise), with
// their own generator. Every frame draws the same 11 normals, due or not: baro noise, baro
// drift, mag (3), GPS position (3), GPS velocity (3).
#include <math.h>
#include <string.h>

#include "sitl_internal.h"

#define PI 3.14159265358979323846

// ---------------------------------------------------------------- ISA, WGS-84

// the troposphere of the International Standard Atmosphere (ISO 2533): sea-level 288.15 K
// and 101325 Pa, lapse 6.5 K/km, g0 = 9.80665 m/s^2, R = 287.05287 J/(kg K)
#define ISA_T0 288.15
#define ISA_P0 101325.0
#define ISA_L 0.0065
#define ISA_EXP 5.255877  // g0 / (R L)

double qws_isa_temperature(double alt) { return ISA_T0 - ISA_L * alt; }

double qws_isa_pressure(double alt) { return ISA_P0 * pow(1.0 - ISA_L * alt / ISA_T0, ISA_EXP); }

double qws_isa_altitude(double p) {
  return ISA_T0 / ISA_L * (1.0 - pow(p / ISA_P0, 1.0 / ISA_EXP));
}

// a local tangent plane at the home: north and east over the WGS-84 radii of curvature there
void qws_geodetic(const qws_config* c, const double pos[3], double* lat, double* lon,
                  double* alt) {
  const double a = 6378137.0, e2 = 6.69437999014e-3;
  double phi = c->home[0] * PI / 180.0, s = sin(phi), w = sqrt(1.0 - e2 * s * s);
  double rn = a * (1.0 - e2) / (w * w * w) + c->home[2];  // meridian
  double re = a / w + c->home[2];                           // prime vertical
  *lat = c->home[0] + pos[0] / rn * 180.0 / PI;
  *lon = c->home[1] + pos[1] / (re * cos(phi)) * 180.0 / PI;
  *lon = remainder(*lon, 360.0);
  *alt = c->home[2] - pos[2];
}

// ---------------------------------------------------------------- the sensors

void qws_ap_reset(qws_ap* a, uint64_t seed) {
  memset(a, 0, sizeof *a);
  qw_rng_seed(&a->rng, seed);
  qw_rng_jump(&a->rng);  // past the run's stream
  qw_rng_jump(&a->rng);  // past the IMU's (src/sensors.c)
}

// due at t: the next sample at next (advanced by 1/rate from the last due time)
static int due(double t, double* next, double rate, double eps) {
  if (t + eps < *next) return 0;
  double step = 1.0 / rate;
  *next += step;
  if (*next < t) *next = t + step;  // after a gap: from now
  return 1;
}

static void earth_field(const qws_config* c, double b[3]) {
  double ci = cos(c->mag_inclination);
  b[0] = c->mag_strength * ci * cos(c->mag_declination);
  b[1] = c->mag_strength * ci * sin(c->mag_declination);
  b[2] = c->mag_strength * sin(c->mag_inclination);
}

static void gps_fix(qws_ap* a, const qws_config* c, const double n[6], qws_ap_out* o) {
  // the frame latency ago (the oldest kept, early in the run)
  uint64_t back = (uint64_t)llround(c->gps_latency * c->rate);
  if (back >= a->frames) back = a->frames - 1;
  int k = (int)((a->frames - 1 - back) % QWS_HIST);
  double p[3];
  for (int i = 0; i < 3; i++) {
    p[i] = a->hist_pos[k][i] + (i < 2 ? c->gps_noise_h : c->gps_noise_v) * n[i];
    o->gps_vel[i] = a->hist_vel[k][i] + c->gps_vel_noise * n[3 + i];
  }
  qws_geodetic(c, p, &o->lat, &o->lon, &o->alt);
}

void qws_ap_sample(qws_ap* a, const qw_model* m, const qws_config* c, const qw_data* d,
                   double frame_dt, qws_ap_out* o) {
  double n[11];
  for (int i = 0; i < 11; i++) n[i] = qw_rng_normal(&a->rng);
  const double t = d->time, eps = 1e-9;
  int k = (int)(a->frames % QWS_HIST);
  for (int i = 0; i < 3; i++) {
    a->hist_pos[k][i] = d->body.pos[i];
    a->hist_vel[k][i] = d->body.vel[i];
    o->accel[i] = d->sensed.accel[i];
    o->gyro[i] = d->sensed.rate[i];
  }
  a->frames++;
  // barometer: the offset walks every frame, sampled or not
  a->baro_bias += c->baro_drift * sqrt(frame_dt) * n[1];
  double alt = c->home[2] - d->body.pos[2];
  o->pressure = qws_isa_pressure(alt) + a->baro_bias + c->baro_noise * n[0];
  o->pressure_alt = qws_isa_altitude(o->pressure);
  o->temperature = qws_isa_temperature(alt) - 273.15;
  o->baro_new = due(t, &a->next_baro, c->baro_rate, eps);
  // magnetometer: the earth field in body FRD, R^T b
  double b[3], R[3][3];
  earth_field(c, b);
  qw_quat_to_dcm(d->body.quat, R);
  for (int i = 0; i < 3; i++)
    o->mag[i] = R[0][i] * b[0] + R[1][i] * b[1] + R[2][i] * b[2] + c->mag_noise * n[2 + i];
  o->mag_new = due(t, &a->next_mag, c->mag_rate, eps);
  o->gps_new = due(t, &a->next_gps, c->gps_rate, eps);
  gps_fix(a, c, n + 5, o);
  (void)m;
}
