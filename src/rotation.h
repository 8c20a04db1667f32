// Rotations of the step, the stages: the body-to-earth matrix and the Euler angles of a unit
// quaternion (docs/model.md, "Frames"); src/rotation.c has the scalar API (quadwind/util.h).
#ifndef QUADWIND_ROTATION_H
#define QUADWIND_ROTATION_H

#include "lane/lanes.h"
#include "lane/vmath.h"

// R_e^b of the unit quaternion Q (w, x, y, z)
static inline __attribute__((always_inline)) void qs_dcm(const vd Q[4], vd R[3][3]) {
  const vd w = Q[0], x = Q[1], y = Q[2], z = Q[3], one = v1(1.0), two = v1(2.0);
  R[0][0] = one - two * (y * y + z * z);
  R[0][1] = two * (x * y - w * z);
  R[0][2] = two * (x * z + w * y);
  R[1][0] = two * (x * y + w * z);
  R[1][1] = one - two * (x * x + z * z);
  R[1][2] = two * (y * z - w * x);
  R[2][0] = two * (x * z - w * y);
  R[2][1] = two * (y * z + w * x);
  R[2][2] = one - two * (x * x + y * y);
}

// roll, pitch, yaw (ZYX) of the unit quaternion q
static inline void qs_euler(const vd q[4], vd e[3]) {
  const vd one = v1(1.0), two = v1(2.0);
  e[0] = qv_atan2(two * (q[0] * q[1] + q[2] * q[3]), one - two * (q[1] * q[1] + q[2] * q[2]));
  e[1] = qv_asin(vclamp(two * (q[0] * q[2] - q[3] * q[1]), v1(-1.0), one));
  e[2] = qv_atan2(two * (q[0] * q[3] + q[1] * q[2]), one - two * (q[2] * q[2] + q[3] * q[3]));
}

#endif
