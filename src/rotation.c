// Attitude: the paper's R_b^e (ZYX Euler: yaw psi, pitch theta, roll gamma)
// and the body-to-earth unit quaternion (w, x, y, z) the state is kept in.
#include <math.h>

#include "internal.h"
#include "rotation.h"

void qw_dcm_earth_to_body(double roll, double pitch, double yaw, double R[3][3]) {
  double cg = cos(roll), sg = sin(roll);
  double ct = cos(pitch), st = sin(pitch);
  double cp = cos(yaw), sp = sin(yaw);
  R[0][0] = ct * cp;
  R[0][1] = ct * sp;
  R[0][2] = -st;
  R[1][0] = st * cp * sg - sp * cg;
  R[1][1] = st * sp * sg + cp * cg;
  R[1][2] = ct * sg;
  R[2][0] = st * cp * cg + sp * sg;
  R[2][1] = st * sp * cg - cp * sg;
  R[2][2] = ct * cg;
}

void qw_quat_from_euler(double roll, double pitch, double yaw, double q[4]) {
  double cr = cos(0.5 * roll), sr = sin(0.5 * roll);
  double cp = cos(0.5 * pitch), sp = sin(0.5 * pitch);
  double cy = cos(0.5 * yaw), sy = sin(0.5 * yaw);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
}

void qw_quat_to_euler(const double q[4], double e[3]) { qs_euler(q, e); }

void qw_quat_to_dcm(const double q[4], double R[3][3]) { qs_dcm(q, R); }
