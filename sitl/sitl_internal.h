// quadwind sitl, what the library's files share (not installed; the tests and the benchmark
// include it): the motor map, the autopilot's sensors, one bridged flight, the sockets.
#ifndef QUADWIND_SITL_INTERNAL_H
#define QUADWIND_SITL_INTERNAL_H

#include <signal.h>
#include <stdio.h>
#include <sys/socket.h>

#include "qwio_util.h"
#include "quadwind/sitl.h"
#include "quadwind/util.h"

// frames of true state kept for the GPS latency
#define QWS_HIST 4096

// "file:line: key: message" for a key of c (where it was set), or "--set key: ..."; -1
int qws_blame(const qws_config* c, const char* key, char* err, size_t err_sz, const char* fmt,
              ...) QWIO_PRINTF(5, 6);
// the sitl key closest to key, or NULL
const char* qws_suggest(const char* key);

// ---------------------------------------------------------------- the motor map (motors.c)

typedef struct qws_motors {
  int n;                     // firmware outputs used (the vehicle's rotor count)
  int rotor[QWS_OUT_MAX];    // output i drives rotor[i] (0-based)
  qws_frame frame;           // the table (QWS_FRAME_IDENTITY for sitl.motor_order)
  int from_order;            // 1: from sitl.motor_order
} qws_motors;

// the map of c for m: sitl.motor_order, else sitl.frame (auto: the table the geometry
// matches); 0, or -1 naming the key
int qws_motors_build(const qw_model* m, const qws_config* c, qws_motors* mm, char* err,
                     size_t err_sz);
// the speed (rad/s) of rotor r for a command u in [0, 1]
double qws_motor_omega(const qw_model* m, qws_curve curve, int r, double u);
// "1 -> rotor 1 (front right, ccw); 2 -> ..." into out
void qws_motors_describe(const qw_model* m, const qws_motors* mm, char* out, size_t sz);
const char* qws_frame_name(qws_frame f);

// ---------------------------------------------------------------- the autopilot's sensors (apsense.c)

typedef struct qws_ap {
  qw_rng rng;          // the run's seed, two jumps from the run's stream (one past the IMU's)
  double baro_bias;    // Pa
  double next_baro, next_mag, next_gps;  // time of the next sample, s
  uint64_t frames;     // frames sampled
  double hist_pos[QWS_HIST][3], hist_vel[QWS_HIST][3];  // true state per frame, for latency
} qws_ap;

typedef struct qws_ap_out {
  double accel[3], gyro[3];  // the core's IMU (d->sensed): m/s^2, rad/s, body FRD
  double mag[3];             // gauss, body FRD
  double pressure;           // Pa
  double pressure_alt;       // m, ISA altitude of the pressure
  double temperature;        // deg C, ISA at the true altitude
  int baro_new, mag_new, gps_new;
  double lat, lon, alt;      // the GPS fix: deg, deg, m above mean sea level
  double gps_vel[3];         // m/s, earth NED
} qws_ap_out;

void qws_ap_reset(qws_ap* a, uint64_t seed);
// the sensors at d->time (one frame of period frame_dt: the draws of one frame, whatever is due)
void qws_ap_sample(qws_ap* a, const qw_model* m, const qws_config* c, const qw_data* d,
                   double frame_dt, qws_ap_out* o);
// earth NED pos (m) to latitude, longitude (deg) and altitude (m) about c->home
void qws_geodetic(const qws_config* c, const double pos[3], double* lat, double* lon, double* alt);
// ISA troposphere: pressure (Pa) at an altitude (m), the altitude of a pressure, temperature (K)
double qws_isa_pressure(double alt);
double qws_isa_altitude(double p);
double qws_isa_temperature(double alt);

// ---------------------------------------------------------------- one bridged flight (flight.c)

typedef struct qws_flight {
  const qw_model* m;
  const qws_config* c;
  qws_motors mot;
  uint64_t seed;
  qw_data d;
  qws_ap ap;
  qw_command cmd;             // QW_CMD_ROTOR: the rotor speeds of the last command
  double u[QWS_OUT_MAX];      // the last valid command of each output, [0, 1]
  int pending;                // qw_step1 is done for the step at d.time
  int resting;                // on the stand
  double stand_z, stand_quat[4];  // the stand's height (earth z, m), the attitude resting
  double rest_xy[2];          // where the vehicle rests, earth NED, m
  uint64_t n_steps;           // scenario.duration in steps
  const char* out_dir;        // NULL: nothing written
  FILE* ts;                   // timeseries.csv
  char* ts_buf;
  uint64_t every;             // a row every this many steps
  qwio_result r;
  double wall0;
} qws_flight;

int qws_flight_open(qws_flight* f, const qw_model* m, const qws_config* c, uint64_t seed,
                    const char* out_dir, char* err, size_t err_sz);
// back to the start: state, sensors, stand, time series (a firmware restart)
int qws_flight_reset(qws_flight* f, char* err, size_t err_sz);
// the sensors at d.time (qw_step1 first if not done)
void qws_flight_sense(qws_flight* f, double frame_dt, qws_ap_out* o);
// outputs u[0..n-1] (normalised) to the rotor command; values out of [0, 1] are clamped and
// not finite held, each counted in *bad
void qws_flight_command(qws_flight* f, const double* u, int n, uint64_t* bad);
// steps with the command: QW_OK, or the divergence that ended the run
int qws_flight_fly(qws_flight* f, int steps);
int qws_flight_done(const qws_flight* f);  // scenario.duration flown
// time series closed, summary.json and sitl.json written (r: the bridge's counts and end)
int qws_flight_close(qws_flight* f, qws_result* r, const char* protocol, char* err,
                     size_t err_sz);

// ---------------------------------------------------------------- ArduPilot (ardupilot.c)

// ArduPilot's servo packet (magic 18458 and 16 channels, or 29569 and 32: n must be 40 or
// 72): 0 with its frame rate (Hz), frame count and PWM (us) filled, or -1 if it is not one
int qws_servo_parse(const uint8_t* b, size_t n, unsigned* rate, uint32_t* count,
                    double pwm[QWS_OUT_MAX], int* nch);

// ---------------------------------------------------------------- sockets (net.c)

// a TCP listener / a UDP socket bound to address:port (numeric address); fd or -1
int qws_listen_tcp(const char* address, int port, char* err, size_t err_sz);
int qws_bind_udp(const char* address, int port, char* err, size_t err_sz);
// 1 when fd (or fd2 >= 0; *which says which: 0, 1) is readable within timeout_s (< 0: for
// ever), 0 on timeout, -1 when stopped (qws_stop) or on error
int qws_wait(int fd, int fd2, double timeout_s, int* which);
// the whole buffer; 0, or -1 (the peer went away)
int qws_send_all(int fd, const void* buf, size_t n);
void qws_addr_str(const struct sockaddr* a, char* out, size_t sz);
// a note on standard error unless quiet
void qws_note(const qws_options* o, const char* fmt, ...) QWIO_PRINTF(2, 3);

#endif
