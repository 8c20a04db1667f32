// quadwind-bench-sitl: the bridges' speed (docs/performance.md, "The SITL bridges"): one
// vehicle in lockstep with a peer that answers at once, a thread of this program over the
// loopback, flying its own hover controller. The paper's hover in the paper's wind, 60 s, the
// run folder written; beside it qw_step alone on the same scenario.
// Usage: quadwind-bench-sitl [SECONDS] (default 60)
#include <arpa/inet.h>
#include <math.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "mavlink.h"
#include "sitl_internal.h"

#define PI 3.14159265358979323846

static int port_free(int type) {
  int fd = socket(AF_INET, type, 0);
  struct sockaddr_in a = {0};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t l = sizeof a;
  int ok = bind(fd, (struct sockaddr*)&a, l) == 0 && getsockname(fd, (struct sockaddr*)&a, &l) == 0;
  close(fd);
  return ok ? ntohs(a.sin_port) : 45600;
}

// ---------------------------------------------------------------- the peers' controller

// position PID, attitude PD, the paper's plus quad in ArduPilot's quad plus-reversed order
// (right, left, front, back), u = omega / omega_max (tests/sitl/common.py, Hover)
typedef struct hover { double integ[3], dt; } hover;

static void hover_u(hover* h, const double p[3], const double v[3], const double q[4],
                    const double w[3], double u[4]) {
  const double m = 1.45, d = 0.225, ct = 8.517e-6, k = 2.026e-7 / 8.517e-6, g = 9.81;
  const double J[3] = {0.041, 0.041, 0.043}, tgt[3] = {0, 0, -6};
  double a[3], e[3];
  for (int i = 0; i < 3; i++) {
    double err = tgt[i] - p[i];
    h->integ[i] = fmax(-2.0, fmin(2.0, h->integ[i] + err * h->dt));
    a[i] = 2.0 * err + 0.8 * h->integ[i] - 2.8 * v[i];
  }
  qw_quat_to_euler(q, e);
  double cy = cos(e[2]), sy = sin(e[2]), fwd = cy * a[0] + sy * a[1], rt = -sy * a[0] + cy * a[1];
  double pc = fmax(-0.5, fmin(0.5, atan2(-fwd, g))), rc = fmax(-0.5, fmin(0.5, atan2(rt, g)));
  double th = m * (g - a[2]) / fmax(0.5, cos(e[0]) * cos(e[1]));
  double er[3] = {rc - e[0], pc - e[1], remainder(-e[2], 2 * PI)};
  const double kp[3] = {150, 150, 20}, kd[3] = {22, 22, 8};
  double mo[3];
  for (int i = 0; i < 3; i++) mo[i] = J[i] * (kp[i] * er[i] - kd[i] * w[i]);
  double t4 = th / 4, yaw = mo[2] / (4 * k);
  double t[4] = {t4 - mo[0] / (2 * d) - yaw, t4 + mo[0] / (2 * d) - yaw,
                 t4 + mo[1] / (2 * d) + yaw, t4 - mo[1] / (2 * d) + yaw};
  for (int i = 0; i < 4; i++) u[i] = fmin(1.0, sqrt(fmax(t[i], 0.0) / ct) / 914.0);
}

// ---------------------------------------------------------------- PX4's side

typedef struct peer { int port; long frames; unsigned rate; } peer;

static void ned_of(const double lla[3], double p[3]) {
  const double a = 6378137.0, e2 = 6.69437999014e-3, h0[3] = {47.397742, 8.545594, 488.0};
  double phi = h0[0] * PI / 180, s = sin(phi), w = sqrt(1 - e2 * s * s);
  p[0] = (lla[0] - h0[0]) * PI / 180 * (a * (1 - e2) / (w * w * w) + h0[2]);
  p[1] = (lla[1] - h0[1]) * PI / 180 * (a / w + h0[2]) * cos(phi);
  p[2] = h0[2] - lla[2];
}

static void px4_answer(int fd, hover* h, const qws_mav_frame* f, uint8_t seq) {
  const qws_msgdef* dq = qws_msg_find(QWS_MSG_HIL_STATE_QUATERNION);
  const qws_msgdef* da = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  double lla[3], p[3], v[3], q[4], w[3], u[4];
  lla[0] = qws_get(f->payload, dq, QWS_HQ_LAT, 0) * 1e-7;
  lla[1] = qws_get(f->payload, dq, QWS_HQ_LON, 0) * 1e-7;
  lla[2] = qws_get(f->payload, dq, QWS_HQ_ALT, 0) * 1e-3;
  ned_of(lla, p);
  for (int i = 0; i < 3; i++) {
    v[i] = qws_get(f->payload, dq, QWS_HQ_VX + i, 0) * 0.01;
    w[i] = qws_get(f->payload, dq, QWS_HQ_ROLLSPEED + i, 0);
  }
  for (int i = 0; i < 4; i++) q[i] = qws_get(f->payload, dq, QWS_HQ_QUAT, i);
  hover_u(h, p, v, q, w, u);
  uint8_t pl[256] = {0}, out[QWS_MAV_FRAME_MAX];
  for (int i = 0; i < 4; i++) qws_put(pl, da, QWS_HAC_CONTROLS, i, u[i]);
  qws_put(pl, da, QWS_HAC_MODE, 0, 129);
  qws_put_u64(pl, da, QWS_HAC_FLAGS, 1);
  int n = qws_mav_encode(out, da, pl, seq, 1, 1);
  qws_send_all(fd, out, (size_t)n);
}

static void* px4_peer(void* arg) {
  peer* pe = arg;
  int fd = socket(AF_INET, SOCK_STREAM, 0), yes = 1;
  struct sockaddr_in a = {0};
  a.sin_family = AF_INET;
  a.sin_port = htons((uint16_t)pe->port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  struct timespec ms = {0, 1000000};
  while (connect(fd, (struct sockaddr*)&a, sizeof a) != 0) nanosleep(&ms, NULL);
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  static qws_mav_reader r;
  qws_mav_reader_init(&r);
  hover h = {{0, 0, 0}, 0.004};
  qws_mav_frame f;
  for (;;) {
    ssize_t k = recv(fd, r.buf + r.n, qws_mav_room(&r), 0);
    if (k <= 0) break;
    r.n += (size_t)k;
    while (qws_mav_next(&r, &f))
      if (f.msgid == QWS_MSG_HIL_STATE_QUATERNION) px4_answer(fd, &h, &f, (uint8_t)pe->frames++);
  }
  close(fd);
  return NULL;
}

// ---------------------------------------------------------------- ArduPilot's side

static int num_list(const char* s, const char* key, double* v, int n) {
  const char* p = strstr(s, key);
  if (!p) return -1;
  p += strlen(key);
  for (int i = 0; i < n; i++) {
    char* e;
    v[i] = strtod(p, &e);
    p = e + 1;
  }
  return 0;
}

static void* ap_peer(void* arg) {
  peer* pe = arg;
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  struct sockaddr_in a = {0};
  a.sin_family = AF_INET;
  a.sin_port = htons((uint16_t)pe->port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  struct timeval tv = {0, 200000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  hover h = {{0, 0, 0}, 1.0 / pe->rate};
  double u[4] = {0, 0, 0, 0};
  for (uint32_t count = 1;;) {
    uint8_t pk[40] = {0x1A, 0x48, (uint8_t)pe->rate, (uint8_t)(pe->rate >> 8)};
    memcpy(pk + 4, &count, 4);
    for (int i = 0; i < 4; i++) {
      unsigned pwm = (unsigned)lround(1000 + 1000 * u[i]);
      pk[8 + 2 * i] = (uint8_t)pwm;
      pk[9 + 2 * i] = (uint8_t)(pwm >> 8);
    }
    sendto(fd, pk, sizeof pk, 0, (struct sockaddr*)&a, sizeof a);
    char js[1024];
    ssize_t n = recv(fd, js, sizeof js - 1, 0);
    if (n <= 0) {
      if (pe->frames) break;  // the bridge has ended
      continue;                // not bound yet: the same frame again
    }
    js[n] = '\0';
    double p[3], v[3], q[4], w[3];
    num_list(js, "\"position\":[", p, 3);
    num_list(js, "\"velocity\":[", v, 3);
    num_list(js, "\"quaternion\":[", q, 4);
    num_list(js, "\"gyro\":[", w, 3);
    hover_u(&h, p, v, q, w, u);
    pe->frames++;
    count++;
  }
  close(fd);
  return NULL;
}

// ---------------------------------------------------------------- the runs

static double run_bridge(const qw_model* m, const qws_config* c, int px4, unsigned rate,
                         const char* dir, long* frames, qws_result* r) {
  qws_options o = qws_options_default();
  o.port = port_free(px4 ? SOCK_STREAM : SOCK_DGRAM);
  o.out_dir = dir;
  o.quiet = 1;
  peer pe = {o.port, 0, rate};
  pthread_t t;
  pthread_create(&t, NULL, px4 ? px4_peer : ap_peer, &pe);
  char err[512];
  double t0 = qwio_now_s();
  int rc = px4 ? qws_px4_run(m, c, &o, r, err, sizeof err)
               : qws_ardupilot_run(m, c, &o, r, err, sizeof err);
  double wall = qwio_now_s() - t0;
  pthread_join(t, NULL);
  if (rc) fprintf(stderr, "quadwind-bench-sitl: %s\n", err);
  *frames = pe.frames;
  return rc ? -1.0 : wall;
}

int main(int argc, char** argv) {
  double seconds = argc > 1 ? atof(argv[1]) : 60.0;
  qw_model m = qw_model_default();
  m.scenario.duration = seconds > 1.0 ? seconds : 60.0;
  m.scenario.stats_t0 = 10.0;
  m.scenario.ref_offset[2] = -6.0;
  char key[96], msg[256];
  if (qw_model_compile(&m, key, sizeof key, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 2;
  qws_config c = qws_config_default();
  c.boot = 1;
  char dir[] = "/tmp/quadwind-bench-sitl-XXXXXX";
  if (!mkdtemp(dir)) return 2;
  qw_data d;
  qw_reset(&m, &d, 1);
  double t0 = qwio_now_s();
  while (!qw_step(&m, &d) && d.time < m.scenario.duration - 1e-9) {}
  double core = qwio_now_s() - t0;
  printf("quadwind-bench-sitl: the paper's hover in its wind, %g s, one vehicle\n",
         m.scenario.duration);
  printf("  qw_step alone                 %8.3f s wall  %8.0fx real time\n", core,
         m.scenario.duration / core);
  const struct { int px4; unsigned rate; } runs[] = {{1, 250}, {0, 250}, {0, 1000}};
  for (int i = 0; i < 3; i++) {
    long frames;
    qws_result r;
    double wall = run_bridge(&m, &c, runs[i].px4, runs[i].rate, dir, &frames, &r);
    if (wall < 0) return 1;
    printf("  %-9s bridge, %4u Hz  %8.3f s wall  %8.1fx real time  %8.0f frames/s  %s, "
           "max error after 10 s %.4f m\n", runs[i].px4 ? "px4" : "ardupilot", runs[i].rate, wall,
           r.run.t_end / wall, (double)frames / wall, qws_end_name(r.end),
           r.run.stats.err_norm.max);
  }
  static const char* const files[] = {"scenario.cfg", "model.json", "timeseries.csv",
                                      "summary.json", "sitl.json"};
  for (int i = 0; i < 5; i++) {
    char path[QWIO_PATH];
    qwio_join(path, sizeof path, dir, files[i]);
    remove(path);
  }
  return rmdir(dir) != 0;
}
