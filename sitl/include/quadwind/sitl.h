// quadwind sitl: PX4 and ArduPilot fly the simulator's vehicle in its wind, each through its
// own simulator protocol (docs/sitl.md): PX4's MAVLink over TCP in lockstep, ArduPilot's
// JSON backend over UDP. The library quadwind_sitl, over io and the core:
//
//   qw_model m;  qws_config c = qws_config_default();   // m built and compiled as usual
//   qws_options o = qws_options_default();               // 127.0.0.1, the protocol's port
//   qws_result r;  char err[1024];
//   if (qws_px4_run(&m, &c, &o, &r, err, sizeof err)) { puts(err); ... }
//
// The autopilot's sensors (barometer, magnetometer, GPS) are computed here from the true
// state with their own generator; the IMU is the core's (d->sensed, sensors.*). The rotor
// commands go in through qw_step2 at QW_CMD_ROTOR. Link: -lquadwind_sitl -lquadwind_io
// -lquadwind -lconfig -ljansson -lm.
#ifndef QUADWIND_SITL_H
#define QUADWIND_SITL_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "quadwind/io.h"

#ifdef __cplusplus
extern "C" {
#endif

// most firmware outputs a bridge reads (ArduPilot's 32-channel packet)
#define QWS_OUT_MAX 32

// the motor tables (docs/sitl.md, "Motor order"); QWS_FRAME_AUTO picks the one the
// vehicle's geometry matches
#define QWS_FRAME_LIST(X)                                                                \
  X(QWS_FRAME_AUTO, "auto")                                                              \
  X(QWS_FRAME_IDENTITY, "identity")                                                      \
  X(QWS_FRAME_QUAD_X, "quad_x")                                                          \
  X(QWS_FRAME_QUAD_PLUS, "quad_plus")                                                    \
  X(QWS_FRAME_QUAD_PLUS_REV, "quad_plus_rev")                                            \
  X(QWS_FRAME_HEX_X, "hex_x")                                                            \
  X(QWS_FRAME_HEX_PLUS, "hex_plus")                                                      \
  X(QWS_FRAME_OCTO_X, "octo_x")                                                          \
  X(QWS_FRAME_OCTO_PLUS, "octo_plus")                                                    \
  X(QWS_FRAME_OCTO_CW_X, "octo_cw_x")                                                    \
  X(QWS_FRAME_OCTOQUAD_X, "octoquad_x")
#define QWS_FRAME_ENUM_(e, name) e,
typedef enum qws_frame { QWS_FRAME_LIST(QWS_FRAME_ENUM_) QWS_FRAMES } qws_frame;
#undef QWS_FRAME_ENUM_

// a normalised command u in [0, 1] to a rotor speed between the rotor's limits
typedef enum qws_curve {
  QWS_CURVE_SPEED = 0,  // omega linear in u
  QWS_CURVE_THRUST = 1  // omega^2 (thrust) linear in u
} qws_curve;

// the keys sitl.* (docs/sitl.md, "Keys"): units as named; angles in radians here, degrees
// in files
typedef struct qws_config {
  double home[3];          // geodetic position of the origin (earth NED 0, 0, 0): latitude,
                           // longitude (deg, WGS-84), altitude above mean sea level (m)
  double rate;             // PX4: HIL_SENSOR frames per second, Hz
  int boot;                // PX4: 0 until the first answer, real time without waiting (PX4
                           // boots on the simulation's clock); 1 lockstep from the first frame
  double timeout;          // s of wall time without the peer before the run ends
  double wait;             // s of wall time to wait for the first peer (0: for ever)
  int stand;               // the vehicle rests on a stand at its start until its rotors lift it
  qws_frame frame;         // the firmware's motor table
  int motor_order[QWS_OUT_MAX];  // firmware output i drives rotor motor_order[i] (1-based;
  int n_order;                   // n_order 0: from frame)
  qws_curve curve;         // normalised command to rotor speed
  double pwm[2];           // ArduPilot: the PWM of u = 0 and u = 1, us
  double baro_rate;        // Hz
  double baro_noise;       // Pa, standard deviation per sample
  double baro_drift;       // Pa/sqrt(s), random walk of the pressure's offset
  double mag_rate;         // Hz
  double mag_noise;        // gauss, standard deviation per sample and axis
  double mag_declination;  // rad, east of true north
  double mag_inclination;  // rad, below the horizon
  double mag_strength;     // gauss, the field's magnitude
  double gps_rate;         // Hz
  double gps_latency;      // s: a fix reports the state this long before it is sent
  double gps_noise_h;      // m, standard deviation per horizontal axis
  double gps_noise_v;      // m, vertical
  double gps_vel_noise;    // m/s, per axis
  int gps_sats;            // satellites reported
  // where each key was set, for messages (qws_keys order): -1 default, 0 --set, else a line
  char at_file[256];
  int at_line[32];
} qws_config;

qws_config qws_config_default(void);

// one key of qws_config
typedef enum qws_ktype { QWS_K_DOUBLE, QWS_K_ANGLE, QWS_K_INT, QWS_K_BOOL, QWS_K_ENUM,
                         QWS_K_ORDER } qws_ktype;
typedef struct qws_key {
  const char* key;         // "sitl.gps_rate"
  qws_ktype type;
  size_t offset;           // into qws_config
  int count;               // values (home 3, pwm 2; motor_order up to QWS_OUT_MAX)
  const char* const* names;  // QWS_K_ENUM choices
  const char* unit;        // in files (degrees for angles)
  double lo, hi;           // allowed range in unit
  int lo_open;             // 1: value must be > lo
  const char* help;
} qws_key;

// the table of keys, and its length
const qws_key* qws_keys(int* n);
const qws_key* qws_key_find(const char* key);

// a scenario file with an optional group sitl = { ... }: the group into c, every other key
// into m (io's loader, with o recording lines); messages "file:line: key: message"
int qws_load_file(const char* path, qw_model* m, qwio_origin* o, qws_config* c, char* err,
                  size_t err_sz);
// "sitl.KEY=VALUE" into c ("--set ...: key: message"); 1 if the key is not sitl.*, c unchanged
int qws_apply_set(const char* assignment, qws_config* c, char* err, size_t err_sz);
// c against m: the rates against the step, the motor map against the vehicle; 0 or -1
int qws_config_check(const qws_config* c, const qw_model* m, char* err, size_t err_sz);

// what a bridge is told from the command line
typedef struct qws_options {
  const char* address;   // the address to bind (default 127.0.0.1: the loopback only)
  int port;              // 0: the protocol's (PX4 4560 TCP, ArduPilot 9002 UDP)
  const char* out_dir;   // the run folder (NULL: nothing written)
  uint64_t seed;
  int quiet;             // no notes on standard error
} qws_options;

qws_options qws_options_default(void);

// how a bridged run ended
typedef enum qws_end {
  QWS_END_DURATION = 0,  // scenario.duration flown
  QWS_END_DIVERGED,      // a divergence (r->run.diverged)
  QWS_END_PEER_CLOSED,   // the peer closed the connection
  QWS_END_PEER_SILENT,   // the peer sent nothing for sitl.timeout
  QWS_END_NO_PEER,       // no peer within sitl.wait
  QWS_END_SIGNAL         // interrupted (SIGINT, SIGTERM)
} qws_end;

// what a bridge counts (docs/sitl.md, "Bad input")
typedef struct qws_counts {
  uint64_t frames_out;   // sensor frames sent (HIL_SENSOR; JSON lines)
  uint64_t frames_in;    // commands taken (HIL_ACTUATOR_CONTROLS; servo packets)
  uint64_t garbage;      // bytes skipped before a frame start
  uint64_t bad_crc;      // frames with a wrong checksum
  uint64_t truncated;    // frames cut short
  uint64_t unknown;      // frames of an unknown message id
  uint64_t bad_flags;    // frames with unknown incompatibility flags
  uint64_t bad_packets;  // ArduPilot packets of a wrong magic or length
  uint64_t bad_values;   // command values out of range (clamped) or not finite (held)
  uint64_t extra;        // commands beyond one per frame (PX4; the last one is used)
  uint64_t resent;       // ArduPilot: a frame count repeated, the last reply sent again
  uint64_t lost;         // ArduPilot: frame counts skipped
  uint64_t resets;       // ArduPilot: the frame count went back, the run started over
  uint64_t refused;      // second peers refused
  uint64_t other;        // valid frames of other messages (HEARTBEAT, COMMAND_LONG)
} qws_counts;

typedef struct qws_result {
  qwio_result run;   // as quadwind run's (summary.json)
  qws_end end;
  char why[256];     // the end, in words
  qws_counts n;
  char peer[64];     // address:port of the peer
} qws_result;

// fly m (compiled) with c through PX4's protocol / ArduPilot's: bind, wait for the peer, fly
// scenario.duration or until the peer goes; the run folder as quadwind run writes it, and
// sitl.json. 0 with r filled, or -1 with a message (a port that cannot be bound, a folder
// that cannot be written)
int qws_px4_run(const qw_model* m, const qws_config* c, const qws_options* o, qws_result* r,
                char* err, size_t err_sz);
int qws_ardupilot_run(const qw_model* m, const qws_config* c, const qws_options* o,
                      qws_result* r, char* err, size_t err_sz);

// set non-zero (a SIGINT or SIGTERM handler may): a bridge ends its run at its next wait, as
// if the peer had gone (r->end QWS_END_SIGNAL)
extern volatile sig_atomic_t qws_stop;

// the end's name in sitl.json ("duration", "diverged", "peer_closed", ...)
const char* qws_end_name(qws_end e);

#ifdef __cplusplus
}
#endif
#endif
