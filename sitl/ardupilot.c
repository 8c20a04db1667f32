// quadwind sitl: ArduPilot's JSON backend (docs/sitl.md, "ArduPilot"; ArduPilot's
// libraries/SITL/SIM_JSON.cpp and its examples/JSON/readme.md). The bridge binds UDP
// (127.0.0.1:9002 by default); ArduPilot sends a binary servo packet each frame (magic 18458
// and 16 PWM channels, or 29569 and 32), the bridge flies the frame and replies to the
// sender with one JSON line. A repeated frame count is a reply ArduPilot missed: the last
// one is sent again. A frame count going back is the firmware restarted: the run starts over.
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "sitl_internal.h"

#define MAGIC16 18458
#define MAGIC32 29569
// a new sender takes over from a peer silent this long (a restarted firmware's new port)
#define TAKEOVER_S 1.0

typedef struct ap {
  const qws_options* o;
  const qws_config* c;
  qws_result* r;
  qws_flight f;
  int fd;
  struct sockaddr_storage peer;
  socklen_t peer_len;
  int started;
  uint32_t last_count;
  double last_heard;     // wall time of the peer's last packet
  char refused_note[64]; // the last sender refused (one note per sender)
  char reply[1024];
  int nreply;
} ap;

int qws_servo_parse(const uint8_t* b, size_t n, unsigned* rate, uint32_t* count,
                    double pwm[QWS_OUT_MAX], int* nch) {
  if (n < 8) return -1;
  unsigned magic = (unsigned)b[0] | (unsigned)b[1] << 8;
  *nch = magic == MAGIC16 ? 16 : magic == MAGIC32 ? 32 : 0;
  if (!*nch || n != 8 + 2 * (size_t)*nch) return -1;
  *rate = (unsigned)b[2] | (unsigned)b[3] << 8;
  *count = (uint32_t)b[4] | (uint32_t)b[5] << 8 | (uint32_t)b[6] << 16 | (uint32_t)b[7] << 24;
  for (int i = 0; i < *nch; i++)
    pwm[i] = (double)((unsigned)b[8 + 2 * i] | (unsigned)b[9 + 2 * i] << 8);
  return 0;
}

static int same_peer(const ap* a, const struct sockaddr_storage* s, socklen_t sl) {
  return sl == a->peer_len && memcmp(s, &a->peer, sl) == 0;
}

static void json_reply(ap* a, double frame_dt) {
  qws_ap_out o;
  const qw_data* d = &a->f.d;
  qws_flight_sense(&a->f, frame_dt, &o);
  a->nreply = snprintf(
      a->reply, sizeof a->reply,
      "\n{\"timestamp\":%.6f,\"imu\":{\"gyro\":[%.9g,%.9g,%.9g],\"accel_body\":[%.9g,%.9g,%.9g]},"
      "\"position\":[%.9g,%.9g,%.9g],\"velocity\":[%.9g,%.9g,%.9g],"
      "\"quaternion\":[%.9g,%.9g,%.9g,%.9g]}\n",
      d->time, o.gyro[0], o.gyro[1], o.gyro[2], o.accel[0], o.accel[1], o.accel[2],
      d->body.pos[0], d->body.pos[1], d->body.pos[2], d->body.vel[0], d->body.vel[1],
      d->body.vel[2], d->body.quat[0], d->body.quat[1], d->body.quat[2], d->body.quat[3]);
}

static void send_reply(ap* a) {
  if (sendto(a->fd, a->reply, (size_t)a->nreply, 0, (struct sockaddr*)&a->peer, a->peer_len) ==
      a->nreply)
    a->r->n.frames_out++;
}

// one frame of the servo packet; 0, or -1 with the end in r
static int fly_frame(ap* a, unsigned rate, const double* pwm, int nch) {
  const qw_model* m = a->f.m;
  double u[QWS_OUT_MAX];
  for (int i = 0; i < nch; i++)
    u[i] = pwm[i] == 0.0 ? 0.0 : (pwm[i] - a->c->pwm[0]) / (a->c->pwm[1] - a->c->pwm[0]);
  qws_flight_command(&a->f, u, nch, &a->r->n.bad_values);
  a->r->n.frames_in++;
  double hz = rate > 0 ? (double)rate : a->c->rate;
  long steps = lround(1.0 / (hz * m->scenario.dt));
  if (steps < 1) steps = 1;
  int rc = qws_flight_fly(&a->f, (int)steps);
  if (rc) {
    a->r->end = QWS_END_DIVERGED;
    snprintf(a->r->why, sizeof a->r->why, "diverged at t = %.4f s: %s", a->f.d.time,
             qw_divergence_name(rc));
    return -1;
  }
  json_reply(a, (double)steps * m->scenario.dt);
  send_reply(a);
  return 0;
}

// a servo packet from the peer (count: its frame count); 0, or -1 with the end in r
static int take(ap* a, unsigned rate, uint32_t count, const double* pwm, int nch) {
  char err[256];
  if (a->started && count == a->last_count) {
    a->r->n.resent++;  // our reply was missed: the same again, nothing flown
    send_reply(a);
    return 0;
  }
  if (a->started && count < a->last_count) {
    a->r->n.resets++;
    qws_note(a->o, "quadwind sitl ardupilot: frame count %u after %u: the firmware restarted; "
             "the run starts over\n", (unsigned)count, (unsigned)a->last_count);
    if (qws_flight_reset(&a->f, err, sizeof err)) {
      a->r->end = QWS_END_PEER_CLOSED;
      snprintf(a->r->why, sizeof a->r->why, "%s", err);
      return -1;
    }
  } else if (a->started && count > a->last_count + 1) {
    a->r->n.lost += count - a->last_count - 1;
  }
  a->started = 1;
  a->last_count = count;
  return fly_frame(a, rate, pwm, nch);
}

// a datagram from s; 0, or -1 with the end in r
static int datagram(ap* a, const uint8_t* b, ssize_t n, const struct sockaddr_storage* s,
                    socklen_t sl) {
  unsigned rate;
  uint32_t count;
  double pwm[QWS_OUT_MAX];
  int nch;
  int valid = n >= 0 && qws_servo_parse(b, (size_t)n, &rate, &count, pwm, &nch) == 0;
  double now = qwio_now_s();
  if (a->peer_len && !same_peer(a, s, sl)) {
    if (!valid || now - a->last_heard < TAKEOVER_S) {
      char who[64];
      qws_addr_str((const struct sockaddr*)s, who, sizeof who);
      a->r->n.refused++;
      if (strcmp(who, a->refused_note))
        qws_note(a->o, "quadwind sitl ardupilot: refused a second peer from %s (the bridge has "
                 "%s)\n", who, a->r->peer);
      snprintf(a->refused_note, sizeof a->refused_note, "%s", who);
      return 0;
    }
    a->last_count = UINT32_MAX;  // a new sender after a silence: a restarted firmware
  }
  if (!valid) {
    a->r->n.bad_packets++;
    return 0;
  }
  if (!a->peer_len || !same_peer(a, s, sl)) {
    memcpy(&a->peer, s, sl);
    a->peer_len = sl;
    qws_addr_str((const struct sockaddr*)s, a->r->peer, sizeof a->r->peer);
    qws_note(a->o, "quadwind sitl ardupilot: peer %s\n", a->r->peer);
  }
  a->last_heard = now;
  return take(a, rate, count, pwm, nch);
}

static void fly(ap* a) {
  while (!qws_flight_done(&a->f)) {
    double t = a->started ? a->c->timeout : a->c->wait > 0.0 ? a->c->wait : -1.0;
    int w = qws_wait(a->fd, -1, t, NULL);
    if (w <= 0) {
      a->r->end = w < 0 ? QWS_END_SIGNAL : a->started ? QWS_END_PEER_SILENT : QWS_END_NO_PEER;
      if (w == 0 && a->started)
        snprintf(a->r->why, sizeof a->r->why, "the peer sent no servo packet for %g s "
                 "(sitl.timeout) at t = %.3f s", a->c->timeout, a->f.d.time);
      else if (w == 0)
        snprintf(a->r->why, sizeof a->r->why, "no peer within %g s (sitl.wait)", a->c->wait);
      return;
    }
    uint8_t b[512];
    struct sockaddr_storage s;
    socklen_t sl = sizeof s;
    ssize_t n = recvfrom(a->fd, b, sizeof b, 0, (struct sockaddr*)&s, &sl);
    if (n < 0) continue;
    if (datagram(a, b, n, &s, sl)) return;
  }
  a->r->end = QWS_END_DURATION;
  snprintf(a->r->why, sizeof a->r->why, "scenario.duration (%g s) flown",
           a->f.m->scenario.duration);
}

int qws_ardupilot_run(const qw_model* m, const qws_config* c, const qws_options* o,
                      qws_result* r, char* err, size_t err_sz) {
  static ap a;
  memset(&a, 0, sizeof a);
  memset(r, 0, sizeof *r);
  a.o = o;
  a.c = c;
  a.r = r;
  int port = o->port ? o->port : 9002;
  a.fd = qws_bind_udp(o->address, port, err, err_sz);
  if (a.fd < 0) return -1;
  qws_note(o, "quadwind sitl ardupilot: listening on %s:%d (UDP); start ArduPilot SITL with "
           "-f JSON:%s (docs/sitl.md)\n", o->address, port, o->address);
  if (qws_flight_open(&a.f, m, c, o->seed, o->out_dir, err, err_sz)) {
    close(a.fd);
    return -1;
  }
  fly(&a);
  close(a.fd);
  return qws_flight_close(&a.f, r, "ardupilot", err, err_sz);
}
