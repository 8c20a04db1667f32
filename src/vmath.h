// TEMPORARY stub: libm lane by lane
#ifndef QUADWIND_VMATH_H
#define QUADWIND_VMATH_H
#include "lanes.h"
#define QV_MAP1(name, f) static inline vd name(vd x) { vd r = v1(0.0); for (int i = 0; i < QW_W; i++) r[i] = f(x[i]); return r; }
QV_MAP1(qv_exp, exp)
QV_MAP1(qv_log, log)
QV_MAP1(qv_asin, asin)
QV_MAP1(qv_sin, sin)
QV_MAP1(qv_cos, cos)
static inline vd qv_atan2(vd y, vd x) { vd r = v1(0.0); for (int i = 0; i < QW_W; i++) r[i] = atan2(y[i], x[i]); return r; }
#endif
