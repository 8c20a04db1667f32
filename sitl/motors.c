// quadwind sitl: which rotor each firmware output drives, and a normalised command's rotor
// speed (docs/sitl.md, "Motor order"). The tables are the firmwares' motor numbering: each
// motor's azimuth (deg, from the nose toward the right, seen from above) and its spin
// (+1 counter-clockwise seen from above), as ArduPilot's AP_MotorsMatrix.cpp defines them;
// PX4's generic airframes number these frames the same way.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sitl_internal.h"

typedef struct motor_table {
  qws_frame frame;
  int n;
  double az[8];
  int spin[8];
} motor_table;

static const motor_table k_tables[] = {
    {QWS_FRAME_QUAD_X, 4, {45, -135, -45, 135}, {1, 1, -1, -1}},
    {QWS_FRAME_QUAD_PLUS, 4, {90, -90, 0, 180}, {1, 1, -1, -1}},
    {QWS_FRAME_QUAD_PLUS_REV, 4, {90, -90, 0, 180}, {-1, -1, 1, 1}},
    {QWS_FRAME_HEX_X, 6, {90, -90, -30, 150, 30, -150}, {-1, 1, -1, 1, 1, -1}},
    {QWS_FRAME_HEX_PLUS, 6, {0, 180, -120, 60, -60, 120}, {-1, 1, -1, 1, 1, -1}},
    {QWS_FRAME_OCTO_X, 8, {22.5, -157.5, 67.5, 157.5, -22.5, -112.5, -67.5, 112.5},
     {-1, -1, 1, 1, 1, 1, -1, -1}},
    {QWS_FRAME_OCTO_PLUS, 8, {0, 180, 45, 135, -45, -135, -90, 90}, {-1, -1, 1, 1, 1, 1, -1, -1}},
    {QWS_FRAME_OCTO_CW_X, 8, {22.5, 67.5, 112.5, 157.5, -157.5, -112.5, -67.5, -22.5},
     {1, -1, 1, -1, 1, -1, 1, -1}},
    {QWS_FRAME_OCTOQUAD_X, 8, {45, -45, -135, 135, -45, 45, 135, -135},
     {1, -1, 1, -1, 1, -1, 1, -1}},
};
#define N_TABLES ((int)(sizeof k_tables / sizeof k_tables[0]))

static const char* const k_names[] = {
#define QWS_FRAME_NAME_(e, name) name,
    QWS_FRAME_LIST(QWS_FRAME_NAME_)
#undef QWS_FRAME_NAME_
};

const char* qws_frame_name(qws_frame f) {
  return f >= 0 && f < QWS_FRAMES ? k_names[f] : "?";
}

static double azimuth_deg(const qw_model* m, int r) {
  return atan2(m->derived.rotor_pos[r][1], m->derived.rotor_pos[r][0]) * 180.0 / 3.14159265358979;
}

// the rotors t matches (azimuth within half the rotors' spacing, same spin): 0 with rot
// filled, or -1 with the first motor left without one in *bad
static int match(const qw_model* m, const motor_table* t, int rot[], int* bad) {
  int n = m->derived.n_rotor, used[QW_ROTOR_MAX] = {0};
  if (t->n != n) return *bad = -1, -1;
  double tol = 180.0 / n;
  for (int i = 0; i < n; i++) {
    int best = -1;
    double bd = tol;
    for (int r = 0; r < n; r++) {
      double da = fabs(remainder(azimuth_deg(m, r) - t->az[i], 360.0));
      int spin = m->derived.rotor_spin[r] > 0 ? 1 : -1;
      if (!used[r] && spin == t->spin[i] && da < bd) bd = da, best = r;
    }
    if (best < 0) return *bad = i, -1;
    used[best] = 1;
    rot[i] = best;
  }
  return 0;
}

static const motor_table* table_of(qws_frame f) {
  for (int i = 0; i < N_TABLES; i++)
    if (k_tables[i].frame == f) return &k_tables[i];
  return NULL;
}

static int from_order(const qw_model* m, const qws_config* c, qws_motors* mm, char* err,
                      size_t err_sz) {
  int n = m->derived.n_rotor, seen[QW_ROTOR_MAX] = {0};
  if (c->n_order != n)
    return qws_blame(c, "sitl.motor_order", err, err_sz, "names %d rotors; the vehicle has %d",
                     c->n_order, n);
  for (int i = 0; i < n; i++) {
    int r = c->motor_order[i] - 1;
    if (r < 0 || r >= n || seen[r]++)
      return qws_blame(c, "sitl.motor_order", err, err_sz, "rotor %d is %s", r + 1,
                       r < 0 || r >= n ? "not one of the vehicle's" : "named twice");
    mm->rotor[i] = r;
  }
  mm->n = n;
  mm->frame = QWS_FRAME_IDENTITY;
  mm->from_order = 1;
  return 0;
}

int qws_motors_build(const qw_model* m, const qws_config* c, qws_motors* mm, char* err,
                     size_t err_sz) {
  memset(mm, 0, sizeof *mm);
  int n = m->derived.n_rotor;
  if (c->n_order > 0) return from_order(m, c, mm, err, err_sz);
  mm->n = n;
  mm->frame = c->frame;
  if (c->frame == QWS_FRAME_IDENTITY) {
    for (int i = 0; i < n; i++) mm->rotor[i] = i;
    return 0;
  }
  int bad = -1;
  if (c->frame == QWS_FRAME_AUTO) {
    for (int i = 0; i < N_TABLES; i++)
      if (match(m, &k_tables[i], mm->rotor, &bad) == 0) {
        mm->frame = k_tables[i].frame;
        return 0;
      }
    return qws_blame(c, "sitl.frame", err, err_sz, "auto: no motor table fits the vehicle's %d "
                     "rotors (their azimuths and spins, docs/sitl.md \"Motor order\"): name the "
                     "firmware's outputs' rotors with sitl.motor_order, or sitl.frame = "
                     "\"identity\" with the firmware's geometry set to the vehicle's", n);
  }
  if (match(m, table_of(c->frame), mm->rotor, &bad) == 0) return 0;
  if (bad < 0)
    return qws_blame(c, "sitl.frame", err, err_sz, "%s has %d motors; the vehicle has %d rotors",
                     qws_frame_name(c->frame), table_of(c->frame)->n, n);
  return qws_blame(c, "sitl.frame", err, err_sz, "%s: no rotor of the vehicle sits at motor "
                   "%d's azimuth (%g deg) with its spin (%s)", qws_frame_name(c->frame), bad + 1,
                   table_of(c->frame)->az[bad], table_of(c->frame)->spin[bad] > 0 ? "ccw" : "cw");
}

double qws_motor_omega(const qw_model* m, qws_curve curve, int r, double u) {
  double lo = m->derived.par.omega_lo[r], hi = m->derived.par.omega_hi[r];
  if (curve == QWS_CURVE_THRUST) return sqrt(lo * lo + u * (hi * hi - lo * lo));
  return lo + u * (hi - lo);
}

void qws_motors_describe(const qw_model* m, const qws_motors* mm, char* out, size_t sz) {
  size_t k = 0;
  out[0] = '\0';
  for (int i = 0; i < mm->n && k < sz; i++) {
    int r = mm->rotor[i];
    k += (size_t)snprintf(out + k, sz - k, "%s%d -> rotor %d (%.0f deg, %s)", i ? "; " : "", i + 1,
                          r + 1, azimuth_deg(m, r), m->derived.rotor_spin[r] > 0 ? "ccw" : "cw");
  }
}
