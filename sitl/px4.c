// quadwind sitl: PX4's simulator protocol (docs/sitl.md, "PX4"). The bridge listens on TCP
// (127.0.0.1:4560 by default) and PX4 connects; each frame it sends HIL_SENSOR (time_usec
// the simulation's), HIL_GPS when a fix is due, HIL_STATE_QUATERNION (the truth) and a
// HEARTBEAT each simulated second; PX4 answers with HIL_ACTUATOR_CONTROLS. Until the first
// answer the bridge flies at real time without waiting (PX4 boots on its clock; sitl.boot
// lockstep waits from the first frame); from then on in lockstep, one answer per frame
// before the next.
#include <math.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "mavlink.h"
#include "sitl_internal.h"

#define SYSID 1
#define COMPID 25  // MAV_COMP_ID_USER1

typedef struct px4 {
  const qws_options* o;
  const qws_config* c;
  qws_result* r;
  qws_flight f;
  int lfd, pfd;         // the listener, the peer
  qws_mav_reader rd;
  uint8_t seq;
  int locked;           // the peer has answered: one answer per frame from now on
  int got;              // answers this frame
  double u[16];         // the last answer's outputs
  int steps;            // core steps per frame
  double next_hb;       // simulated time of the next heartbeat, s
  double wall0;         // wall time of the first frame, for the real-time pace
  uint8_t out[4 * QWS_MAV_FRAME_MAX];
  size_t nout;
} px4;

// ---------------------------------------------------------------- sending

static void add(px4* p, int id, const uint8_t* payload) {
  p->nout += (size_t)qws_mav_encode(p->out + p->nout, qws_msg_find((uint32_t)id), payload,
                                    p->seq++, SYSID, COMPID);
}

static void add_sensor(px4* p, const qws_ap_out* a, uint64_t t_us) {
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_SENSOR);
  uint8_t pl[256] = {0};
  qws_put_u64(pl, d, QWS_HS_TIME, t_us);
  for (int i = 0; i < 3; i++) {
    qws_put(pl, d, QWS_HS_XACC + i, 0, a->accel[i]);
    qws_put(pl, d, QWS_HS_XGYRO + i, 0, a->gyro[i]);
    qws_put(pl, d, QWS_HS_XMAG + i, 0, a->mag[i]);
  }
  qws_put(pl, d, QWS_HS_ABS_PRESSURE, 0, a->pressure * 0.01);  // hPa
  qws_put(pl, d, QWS_HS_PRESSURE_ALT, 0, a->pressure_alt);
  qws_put(pl, d, QWS_HS_TEMPERATURE, 0, a->temperature);
  unsigned fl = QWS_HS_ACCEL | QWS_HS_GYRO | (a->mag_new ? QWS_HS_MAG : 0u) |
                (a->baro_new ? QWS_HS_BARO : 0u);
  qws_put(pl, d, QWS_HS_FIELDS, 0, fl);
  add(p, QWS_MSG_HIL_SENSOR, pl);
}

static void add_gps(px4* p, const qws_ap_out* a, uint64_t t_us) {
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_GPS);
  const qws_config* c = p->c;
  uint8_t pl[256] = {0};
  const double* v = a->gps_vel;
  double gs = hypot(v[0], v[1]), cog = atan2(v[1], v[0]) * QWIO_DEG;
  qws_put_u64(pl, d, QWS_HG_TIME, t_us);
  qws_put(pl, d, QWS_HG_FIX, 0, 3);  // 3D
  qws_put(pl, d, QWS_HG_LAT, 0, a->lat * 1e7);
  qws_put(pl, d, QWS_HG_LON, 0, a->lon * 1e7);
  qws_put(pl, d, QWS_HG_ALT, 0, a->alt * 1e3);
  qws_put(pl, d, QWS_HG_EPH, 0, fmax(1.0, 100.0 * c->gps_noise_h));
  qws_put(pl, d, QWS_HG_EPV, 0, fmax(1.0, 100.0 * c->gps_noise_v));
  qws_put(pl, d, QWS_HG_VEL, 0, 100.0 * gs);
  for (int i = 0; i < 3; i++) qws_put(pl, d, QWS_HG_VN + i, 0, 100.0 * v[i]);
  qws_put(pl, d, QWS_HG_COG, 0, 100.0 * (cog < 0.0 ? cog + 360.0 : cog));
  qws_put(pl, d, QWS_HG_SATS, 0, c->gps_sats);
  add(p, QWS_MSG_HIL_GPS, pl);
}

// the truth: attitude, rates, position, velocity, airspeed, specific force (mG, body FRD)
static void add_truth(px4* p, uint64_t t_us) {
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_STATE_QUATERNION);
  const qw_model* m = p->f.m;
  const qw_data* s = &p->f.d;
  uint8_t pl[256] = {0};
  double lat, lon, alt, R[3][3], a[3];
  qws_geodetic(p->c, s->body.pos, &lat, &lon, &alt);
  qw_quat_to_dcm(s->body.quat, R);
  for (int i = 0; i < 3; i++)
    a[i] = (s->body.vel[i] - s->sensor.vel_prev[i]) * m->derived.inv_dt -
           (i == 2 ? m->env.gravity : 0.0);
  qws_put_u64(pl, d, QWS_HQ_TIME, t_us);
  for (int i = 0; i < 4; i++) qws_put(pl, d, QWS_HQ_QUAT, i, s->body.quat[i]);
  for (int i = 0; i < 3; i++) {
    qws_put(pl, d, QWS_HQ_ROLLSPEED + i, 0, s->body.rate[i]);
    qws_put(pl, d, QWS_HQ_VX + i, 0, 100.0 * s->body.vel[i]);
    double ab = R[0][i] * a[0] + R[1][i] * a[1] + R[2][i] * a[2];
    qws_put(pl, d, QWS_HQ_XACC + i, 0, ab / 9.80665 * 1000.0);
  }
  qws_put(pl, d, QWS_HQ_LAT, 0, lat * 1e7);
  qws_put(pl, d, QWS_HQ_LON, 0, lon * 1e7);
  qws_put(pl, d, QWS_HQ_ALT, 0, alt * 1e3);
  double tas = sqrt(s->airspeed[0] * s->airspeed[0] + s->airspeed[1] * s->airspeed[1] +
                    s->airspeed[2] * s->airspeed[2]);
  qws_put(pl, d, QWS_HQ_TAS, 0, 100.0 * tas);
  qws_put(pl, d, QWS_HQ_IAS, 0, 100.0 * tas * sqrt(m->env.rho / 1.225));
  add(p, QWS_MSG_HIL_STATE_QUATERNION, pl);
}

static void add_heartbeat(px4* p) {
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HEARTBEAT);
  uint8_t pl[256] = {0};
  qws_put(pl, d, QWS_HB_TYPE, 0, 0);       // MAV_TYPE_GENERIC
  qws_put(pl, d, QWS_HB_AUTOPILOT, 0, 8);  // MAV_AUTOPILOT_INVALID: not a flight controller
  qws_put(pl, d, QWS_HB_STATUS, 0, 4);     // MAV_STATE_ACTIVE
  qws_put(pl, d, QWS_HB_VERSION, 0, 3);
  add(p, QWS_MSG_HEARTBEAT, pl);
}

// one frame's messages at the state of now; 0, or -1 (the peer went away)
static int send_frame(px4* p) {
  qws_ap_out a;
  double frame_dt = p->steps * p->f.m->scenario.dt;
  qws_flight_sense(&p->f, frame_dt, &a);
  uint64_t t_us = (uint64_t)llround(p->f.d.time * 1e6);
  p->nout = 0;
  if (p->f.d.time + 1e-9 >= p->next_hb) {
    add_heartbeat(p);
    p->next_hb += 1.0;
  }
  add_sensor(p, &a, t_us);
  if (a.gps_new) add_gps(p, &a, t_us);
  add_truth(p, t_us);
  p->r->n.frames_out++;
  return qws_send_all(p->pfd, p->out, p->nout);
}

// ---------------------------------------------------------------- receiving

static void take_frame(px4* p, const qws_mav_frame* fr) {
  if (fr->msgid != QWS_MSG_HIL_ACTUATOR_CONTROLS) {
    p->r->n.other++;
    return;
  }
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  for (int i = 0; i < 16; i++) p->u[i] = qws_get(fr->payload, d, QWS_HAC_CONTROLS, i);
  if (p->got++) p->r->n.extra++;
  p->r->n.frames_in++;
  p->locked = 1;
}

// what the peer sent; 0, or -1 when it closed the connection
static int read_peer(px4* p) {
  ssize_t k = recv(p->pfd, p->rd.buf + p->rd.n, qws_mav_room(&p->rd), 0);
  if (k <= 0) return -1;
  p->rd.n += (size_t)k;
  qws_mav_frame fr;
  while (qws_mav_next(&p->rd, &fr)) take_frame(p, &fr);
  return 0;
}

static void refuse(px4* p) {
  struct sockaddr_storage sa;
  socklen_t sl = sizeof sa;
  int fd = accept(p->lfd, (struct sockaddr*)&sa, &sl);
  if (fd < 0) return;
  char who[64];
  qws_addr_str((struct sockaddr*)&sa, who, sizeof who);
  close(fd);
  p->r->n.refused++;
  qws_note(p->o, "quadwind sitl px4: refused a second peer from %s (the bridge has %s)\n", who,
           p->r->peer);
}

// until timeout (s; locked: until an answer too): 0, or -1 with the end in r
static int listen_for(px4* p, double timeout) {
  double t_end = qwio_now_s() + timeout;
  for (;;) {
    if (p->locked && p->got) return 0;
    double left = t_end - qwio_now_s();
    int which = 0, w = qws_wait(p->pfd, p->lfd, left > 0.0 ? left : 0.0, &which);
    if (w < 0) {
      p->r->end = QWS_END_SIGNAL;
      return -1;
    }
    if (w == 0) {
      if (!p->locked) return 0;
      p->r->end = QWS_END_PEER_SILENT;
      snprintf(p->r->why, sizeof p->r->why, "the peer sent no HIL_ACTUATOR_CONTROLS for %g s "
               "(sitl.timeout) at t = %.3f s", p->c->timeout, p->f.d.time);
      return -1;
    }
    if (which == 1) {
      refuse(p);
    } else if (read_peer(p)) {
      p->r->end = QWS_END_PEER_CLOSED;
      snprintf(p->r->why, sizeof p->r->why, "the peer closed the connection at t = %.3f s",
               p->f.d.time);
      return -1;
    }
  }
}

// ---------------------------------------------------------------- the run

static int accept_peer(px4* p) {
  int which = 0, w = qws_wait(p->lfd, -1, p->c->wait > 0.0 ? p->c->wait : -1.0, &which);
  if (w <= 0) {
    p->r->end = w < 0 ? QWS_END_SIGNAL : QWS_END_NO_PEER;
    if (w == 0)
      snprintf(p->r->why, sizeof p->r->why, "no peer connected within %g s (sitl.wait)",
               p->c->wait);
    return -1;
  }
  struct sockaddr_storage sa;
  socklen_t sl = sizeof sa;
  p->pfd = accept(p->lfd, (struct sockaddr*)&sa, &sl);
  if (p->pfd < 0) return p->r->end = QWS_END_PEER_CLOSED, -1;
  int yes = 1;
  setsockopt(p->pfd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  qws_addr_str((struct sockaddr*)&sa, p->r->peer, sizeof p->r->peer);
  qws_note(p->o, "quadwind sitl px4: peer %s connected\n", p->r->peer);
  return 0;
}

// frames until the end; the end in r
static void fly(px4* p) {
  p->wall0 = qwio_now_s();
  p->locked = p->c->boot == 1;
  while (!qws_flight_done(&p->f)) {
    p->got = 0;
    if (send_frame(p)) {
      p->r->end = QWS_END_PEER_CLOSED;
      snprintf(p->r->why, sizeof p->r->why, "the peer went away at t = %.3f s", p->f.d.time);
      return;
    }
    // not locked yet: real time, without waiting for an answer
    double pace = p->wall0 + p->f.d.time + p->steps * p->f.m->scenario.dt - qwio_now_s();
    if (listen_for(p, p->locked ? p->c->timeout : fmax(pace, 0.0))) return;
    if (p->got) qws_flight_command(&p->f, p->u, 16, &p->r->n.bad_values);
    int rc = qws_flight_fly(&p->f, p->steps);
    if (rc) {
      p->r->end = QWS_END_DIVERGED;
      snprintf(p->r->why, sizeof p->r->why, "diverged at t = %.4f s: %s", p->f.d.time,
               qw_divergence_name(rc));
      return;
    }
  }
  p->r->end = QWS_END_DURATION;
  snprintf(p->r->why, sizeof p->r->why, "scenario.duration (%g s) flown",
           p->f.m->scenario.duration);
}

// DIR/px4_rotors.txt: the geometry PX4's control allocation needs for this vehicle in the
// bridge's motor order, as pxh shell commands (docs/sitl.md, "PX4")
static void write_rotors(const px4* p, const char* dir) {
  char path[QWIO_PATH];
  if (!dir || qwio_join(path, sizeof path, dir, "px4_rotors.txt")) return;
  FILE* f = fopen(path, "w");
  if (!f) return;
  const qw_model* m = p->f.m;
  const qws_motors* mm = &p->f.mot;
  fprintf(f, "# PX4's rotor geometry for this vehicle (CA_ROTORn: n = firmware output - 1), "
          "in the bridge's motor order (%s)\nparam set CA_ROTOR_COUNT %d\n",
          qws_frame_name(mm->frame), mm->n);
  for (int i = 0; i < mm->n; i++) {
    int r = mm->rotor[i];
    const double* pos = m->derived.rotor_pos[r];
    double km = m->derived.rotor_spin[r] * m->derived.rotor_c_torque[r] / m->derived.rotor_c_thrust[r];
    fprintf(f, "param set CA_ROTOR%d_PX %.4f\nparam set CA_ROTOR%d_PY %.4f\nparam set CA_ROTOR%d_KM "
            "%.4f\n", i, pos[0], i, pos[1], i, km);
  }
  fclose(f);
}

static void add_counts(qws_counts* n, const qws_mav_counts* c) {
  n->garbage += c->garbage;
  n->bad_crc += c->bad_crc;
  n->truncated += c->truncated;
  n->unknown += c->unknown;
  n->bad_flags += c->bad_flags;
}

int qws_px4_run(const qw_model* m, const qws_config* c, const qws_options* o, qws_result* r,
                char* err, size_t err_sz) {
  static px4 p;  // large (the reader's buffer): not on the stack
  memset(&p, 0, sizeof p);
  memset(r, 0, sizeof *r);
  p.o = o;
  p.c = c;
  p.r = r;
  p.pfd = -1;
  p.steps = (int)llround(1.0 / (c->rate * m->scenario.dt));
  qws_mav_init();
  qws_mav_reader_init(&p.rd);
  p.lfd = qws_listen_tcp(o->address, o->port ? o->port : 4560, err, err_sz);
  if (p.lfd < 0) return -1;
  qws_note(o, "quadwind sitl px4: listening on %s:%d (TCP); start PX4 SITL (docs/sitl.md)\n",
           o->address, o->port ? o->port : 4560);
  if (qws_flight_open(&p.f, m, c, o->seed, o->out_dir, err, err_sz)) {
    close(p.lfd);
    return -1;
  }
  write_rotors(&p, o->out_dir);
  if (accept_peer(&p) == 0) fly(&p);
  if (p.pfd >= 0) {
    qws_mav_finish(&p.rd);
    close(p.pfd);
  }
  close(p.lfd);
  add_counts(&r->n, &p.rd.c);
  return qws_flight_close(&p.f, r, "px4", err, err_sz);
}
