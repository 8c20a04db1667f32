// quadwind sitl: MAVLink 2 framing and the messages of PX4's simulator protocol, written
// from the specification (mavlink.io, "Packet Serialization") and the message definitions
// of MAVLink's common.xml and minimal.xml (docs/sitl.md). Not installed: the bridges, the
// tests and the benchmark include it.
#ifndef QUADWIND_SITL_MAVLINK_H
#define QUADWIND_SITL_MAVLINK_H

#include <stddef.h>
#include <stdint.h>

// ---------------------------------------------------------------- the checksum

// CRC-16/MCRF4XX (MAVLink's "X.25"): polynomial 0x1021 reflected, start 0xFFFF, no final
// xor; one byte into crc
uint16_t qws_crc_byte(uint16_t crc, uint8_t b);
// n bytes into crc
uint16_t qws_crc(uint16_t crc, const void* data, size_t n);

// ---------------------------------------------------------------- message definitions

// field types of the XML, in the order of qws_type_size
typedef enum qws_ftype {
  QWS_U8, QWS_I8, QWS_U16, QWS_I16, QWS_U32, QWS_I32, QWS_U64, QWS_I64, QWS_F32, QWS_F64
} qws_ftype;

// one field as the XML declares it
typedef struct qws_field {
  const char* name;
  qws_ftype type;
  int count;  // 1, or the array length
  int ext;    // 1: after <extensions/> (not reordered, not in CRC_EXTRA)
} qws_field;

#define QWS_MAX_FIELDS 24

// one message: its fields in the XML's order, and what the wire layout derives
typedef struct qws_msgdef {
  uint32_t id;
  const char* name;
  uint8_t crc_extra;  // as MAVLink publishes it; qws_crc_extra recomputes it (tests)
  int n;
  const qws_field* f;
  // filled by qws_msg_layout
  int off[QWS_MAX_FIELDS];  // byte offset of field i (XML order) in the payload
  int len;                  // payload with the extensions, bytes
  int min_len;              // without them
} qws_msgdef;

// the messages of the bridge (ids)
enum {
  QWS_MSG_HEARTBEAT = 0,
  QWS_MSG_COMMAND_LONG = 76,
  QWS_MSG_HIL_ACTUATOR_CONTROLS = 93,
  QWS_MSG_HIL_SENSOR = 107,
  QWS_MSG_HIL_GPS = 113,
  QWS_MSG_HIL_STATE_QUATERNION = 115
};

// the definitions, laid out (the table is built once, on first use; not thread-safe before
// that first call, which qws_mav_init makes)
const qws_msgdef* qws_msg_find(uint32_t id);
const qws_msgdef* qws_msg_table(int* n);
void qws_mav_init(void);

// CRC_EXTRA from the definition: the name, then each field before the extensions in wire
// order, its type and name (and array length)
uint8_t qws_crc_extra(const qws_msgdef* d);

// bytes of one element of a type
int qws_type_size(qws_ftype t);

// ---------------------------------------------------------------- frames

#define QWS_MAV_STX2 0xFD
#define QWS_MAV_STX1 0xFE
#define QWS_MAV_HDR2 10      // magic, len, incompat, compat, seq, sysid, compid, msgid[3]
#define QWS_MAV_SIGNED 0x01  // incompat flag: 13 bytes of signature follow the checksum
#define QWS_MAV_FRAME_MAX (QWS_MAV_HDR2 + 255 + 2 + 13)

// one frame as read
typedef struct qws_mav_frame {
  uint32_t msgid;
  uint8_t sysid, compid, seq, version;  // version 1 or 2
  int len;                              // bytes on the wire
  uint8_t payload[256];                 // zero-filled past len (MAVLink 2 truncation)
} qws_mav_frame;

// a MAVLink 2 frame of payload (full length; trailing zeros are cut as the specification
// asks) into out (QWS_MAV_FRAME_MAX bytes); its length
int qws_mav_encode(uint8_t* out, const qws_msgdef* d, const uint8_t* payload, uint8_t seq,
                   uint8_t sysid, uint8_t compid);

// what the stream reader counts
typedef struct qws_mav_counts {
  uint64_t frames;       // valid frames
  uint64_t garbage;      // bytes skipped before a frame start
  uint64_t bad_crc;      // frames with a wrong checksum
  uint64_t truncated;    // frames cut short (a valid frame began inside them)
  uint64_t unknown;      // frames of a message id the bridge does not know (skipped)
  uint64_t bad_flags;    // MAVLink 2 frames with incompatibility flags the bridge lacks
} qws_mav_counts;

#define QWS_MAV_BUF 8192

// a byte stream cut into frames (TCP)
typedef struct qws_mav_reader {
  uint8_t buf[QWS_MAV_BUF];
  size_t n;
  size_t shadow;  // bytes at buf that belong to a bad frame counted already
  qws_mav_counts c;
} qws_mav_reader;

void qws_mav_reader_init(qws_mav_reader* r);
// room for more bytes at r->buf + r->n: how many (the reader drops its oldest bytes, as
// garbage, to make room if it must)
size_t qws_mav_room(qws_mav_reader* r);
// the next valid frame into f: 1, or 0 when more bytes are needed
int qws_mav_next(qws_mav_reader* r, qws_mav_frame* f);
// the bytes left at the end of a stream: a frame cut short, or garbage (counted)
void qws_mav_finish(qws_mav_reader* r);

// ---------------------------------------------------------------- payload fields

void qws_put(uint8_t* p, const qws_msgdef* d, int field, int idx, double v);
void qws_put_u64(uint8_t* p, const qws_msgdef* d, int field, uint64_t v);
double qws_get(const uint8_t* p, const qws_msgdef* d, int field, int idx);
uint64_t qws_get_u64(const uint8_t* p, const qws_msgdef* d, int field);

// field indices (XML order) of the messages the bridge writes or reads
enum { QWS_HB_TYPE, QWS_HB_AUTOPILOT, QWS_HB_BASE_MODE, QWS_HB_CUSTOM_MODE, QWS_HB_STATUS,
       QWS_HB_VERSION };
enum { QWS_HAC_TIME, QWS_HAC_CONTROLS, QWS_HAC_MODE, QWS_HAC_FLAGS };
enum { QWS_HS_TIME, QWS_HS_XACC, QWS_HS_YACC, QWS_HS_ZACC, QWS_HS_XGYRO, QWS_HS_YGYRO,
       QWS_HS_ZGYRO, QWS_HS_XMAG, QWS_HS_YMAG, QWS_HS_ZMAG, QWS_HS_ABS_PRESSURE,
       QWS_HS_DIFF_PRESSURE, QWS_HS_PRESSURE_ALT, QWS_HS_TEMPERATURE, QWS_HS_FIELDS,
       QWS_HS_ID };
enum { QWS_HG_TIME, QWS_HG_FIX, QWS_HG_LAT, QWS_HG_LON, QWS_HG_ALT, QWS_HG_EPH, QWS_HG_EPV,
       QWS_HG_VEL, QWS_HG_VN, QWS_HG_VE, QWS_HG_VD, QWS_HG_COG, QWS_HG_SATS, QWS_HG_ID,
       QWS_HG_YAW };
enum { QWS_HQ_TIME, QWS_HQ_QUAT, QWS_HQ_ROLLSPEED, QWS_HQ_PITCHSPEED, QWS_HQ_YAWSPEED,
       QWS_HQ_LAT, QWS_HQ_LON, QWS_HQ_ALT, QWS_HQ_VX, QWS_HQ_VY, QWS_HQ_VZ, QWS_HQ_IAS,
       QWS_HQ_TAS, QWS_HQ_XACC, QWS_HQ_YACC, QWS_HQ_ZACC };

// HIL_SENSOR fields_updated bits (HIL_SENSOR_UPDATED_FLAGS)
#define QWS_HS_ACCEL 0x007u
#define QWS_HS_GYRO 0x038u
#define QWS_HS_MAG 0x1C0u
#define QWS_HS_BARO 0x1A00u  // abs_pressure, pressure_alt, temperature
#define QWS_HS_DIFF 0x400u

#endif
