// Sensors: what the controller sees (docs/controllers.md, "Sensors"). Off (the paper's
// case): the true state. On: gyro and accelerometer with white noise and a bias random
// walk, attitude with noise, position and velocity fixes with noise at their own rate, all
// drawn from the sensors' own stream (a jump of the run's generator: the wind of a seed
// is the same with sensors on or off).
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "sensors.h"
#include "wind/wind_internal.h"  // qw_turb_normal: the ziggurat normal deviate

_Static_assert(offsetof(qw_sensed, rate) == offsetof(qw_body, rate) &&
                   offsetof(qw_sensed, pos) == 0,
               "qw_sensed's pos, vel, quat, rate must be its qw_body, in its order");

void qw_sensors_reset(const qw_model* m, qw_data* d, uint64_t seed) {
  qw_sensor_state* s = &d->sensor;
  memset(s, 0, sizeof *s);
  qw_rng_seed(&s->rng, seed);
  qw_rng_jump(&s->rng);  // 2^128 draws from the wind's stream
  for (int i = 0; i < 3; i++) s->vel_prev[i] = d->body.vel[i];
  (void)m;
}

void qw_sensors_truth(const qw_model* m, qw_data* d) {
  qw_sensed* y = &d->sensed;
  const qw_body* b = &d->body;
  y->body = *b;
  for (int i = 0; i < 3; i++) y->euler[i] = d->euler[i];
  if (m->derived.n_rotor == 4)  // fixed trip count: the quad's copy unrolled
    for (int i = 0; i < 4; i++) y->omega[i] = d->omega[i];
  else
    for (int i = 0; i < m->derived.n_rotor; i++) y->omega[i] = d->omega[i];
  // specific force over the last step, earth NED, into body FRD: a_b = conj(q) a_e q
  const double* q = b->quat;
  double a0 = (b->vel[0] - d->sensor.vel_prev[0]) * m->derived.inv_dt;
  double a1 = (b->vel[1] - d->sensor.vel_prev[1]) * m->derived.inv_dt;
  double a2 = (b->vel[2] - d->sensor.vel_prev[2]) * m->derived.inv_dt - m->env.gravity;
  // t = 2 (a x u) with u the vector part of q; a_b = a + w t + t x u  (rotation by conj(q))
  double t0 = 2.0 * (a1 * q[3] - a2 * q[2]);
  double t1 = 2.0 * (a2 * q[1] - a0 * q[3]);
  double t2 = 2.0 * (a0 * q[2] - a1 * q[1]);
  y->accel[0] = a0 + q[0] * t0 + (t1 * q[3] - t2 * q[2]);
  y->accel[1] = a1 + q[0] * t1 + (t2 * q[1] - t0 * q[3]);
  y->accel[2] = a2 + q[0] * t2 + (t0 * q[2] - t1 * q[1]);
}

// a fixed QW_SENSOR_DRAWS normals per step, in this order: gyro bias, gyro noise, accel
// bias, accel noise, attitude, position, velocity (3 each; drawn whatever the values)
#define QW_SENSOR_DRAWS 21

void qw_sensors_update(const qw_model* m, qw_data* d) {
  const qw_sensors* p = &m->sensors;
  if (!p->enabled) {
    qw_sensors_truth(m, d);
    return;
  }
  qw_sensed* y = &d->sensed;
  double fix_pos[3], fix_vel[3];  // the last fix, held between fixes
  for (int i = 0; i < 3; i++) {
    fix_pos[i] = y->pos[i];
    fix_vel[i] = y->vel[i];
  }
  qw_sensors_truth(m, d);
  qw_sensor_state* s = &d->sensor;
  double n[QW_SENSOR_DRAWS];
  for (int k = 0; k < QW_SENSOR_DRAWS; k++) n[k] = qw_turb_normal(&s->rng);
  const double sq = sqrt(m->scenario.dt), isq = sqrt(m->derived.inv_dt);
  // bias random walk (first, as PX4's IMU plugin), then the white noise of density N: N/sqrt(dt)
  const double gb = p->gyro_bias_walk * sq, gn = p->gyro_noise * isq;
  const double ab = p->accel_bias_walk * sq, an = p->accel_noise * isq;
  for (int i = 0; i < 3; i++) {
    s->gyro_bias[i] += gb * n[i];
    y->rate[i] += s->gyro_bias[i] + gn * n[3 + i];
    s->accel_bias[i] += ab * n[6 + i];
    y->accel[i] += s->accel_bias[i] + an * n[9 + i];
  }
  // attitude: q (x) exp(th/2), th a body-frame rotation vector, att_noise per axis
  double th[3] = {p->att_noise * n[12], p->att_noise * n[13], p->att_noise * n[14]};
  double a = sqrt(th[0] * th[0] + th[1] * th[1] + th[2] * th[2]);
  if (a > 0.0) {
    double c = cos(0.5 * a), f = sin(0.5 * a) / a;
    double e[4] = {c, f * th[0], f * th[1], f * th[2]};
    const double* q = d->body.quat;
    y->quat[0] = q[0] * e[0] - q[1] * e[1] - q[2] * e[2] - q[3] * e[3];
    y->quat[1] = q[0] * e[1] + q[1] * e[0] + q[2] * e[3] - q[3] * e[2];
    y->quat[2] = q[0] * e[2] - q[1] * e[3] + q[2] * e[0] + q[3] * e[1];
    y->quat[3] = q[0] * e[3] + q[1] * e[2] - q[2] * e[1] + q[3] * e[0];
    qw_quat_to_euler(y->quat, y->euler);
  }
  // position and velocity: a fix every derived.pos_every steps, held in between
  if (s->fix_count == 0) {
    for (int i = 0; i < 3; i++) {
      y->pos[i] += p->pos_noise * n[15 + i];
      y->vel[i] += p->vel_noise * n[18 + i];
    }
    s->fix_count = m->derived.pos_every;
  } else {
    for (int i = 0; i < 3; i++) {
      y->pos[i] = fix_pos[i];
      y->vel[i] = fix_vel[i];
    }
  }
  s->fix_count--;
}
