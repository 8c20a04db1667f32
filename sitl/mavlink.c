// quadwind sitl: MAVLink framing (docs/sitl.md, "MAVLink"). The fields of each message in
// the order of MAVLink's XML; the wire order, offsets and lengths derived from them as the
// specification says: the fields before <extensions/> sorted by element size, largest
// first (stable), the extensions after them as declared.
#include "mavlink.h"

#include <math.h>
#include <string.h>

// ---------------------------------------------------------------- the checksum

uint16_t qws_crc_byte(uint16_t crc, uint8_t b) {
  uint8_t t = (uint8_t)(b ^ (uint8_t)(crc & 0xFF));
  t = (uint8_t)(t ^ (uint8_t)(t << 4));
  return (uint16_t)((crc >> 8) ^ ((uint16_t)t << 8) ^ ((uint16_t)t << 3) ^ (t >> 4));
}

uint16_t qws_crc(uint16_t crc, const void* data, size_t n) {
  const uint8_t* p = data;
  for (size_t i = 0; i < n; i++) crc = qws_crc_byte(crc, p[i]);
  return crc;
}

// ---------------------------------------------------------------- the definitions

static const int k_size[] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
static const char* const k_type_name[] = {"uint8_t",  "int8_t",  "uint16_t", "int16_t",
                                          "uint32_t", "int32_t", "uint64_t", "int64_t",
                                          "float",    "double"};

int qws_type_size(qws_ftype t) { return k_size[t]; }

// minimal.xml
static const qws_field f_heartbeat[] = {
    {"type", QWS_U8, 1, 0},         {"autopilot", QWS_U8, 1, 0}, {"base_mode", QWS_U8, 1, 0},
    {"custom_mode", QWS_U32, 1, 0}, {"system_status", QWS_U8, 1, 0},
    {"mavlink_version", QWS_U8, 1, 0}};
// common.xml
static const qws_field f_command_long[] = {
    {"target_system", QWS_U8, 1, 0}, {"target_component", QWS_U8, 1, 0},
    {"command", QWS_U16, 1, 0},      {"confirmation", QWS_U8, 1, 0},
    {"param1", QWS_F32, 1, 0},       {"param2", QWS_F32, 1, 0},
    {"param3", QWS_F32, 1, 0},       {"param4", QWS_F32, 1, 0},
    {"param5", QWS_F32, 1, 0},       {"param6", QWS_F32, 1, 0},
    {"param7", QWS_F32, 1, 0}};
static const qws_field f_hil_actuator_controls[] = {{"time_usec", QWS_U64, 1, 0},
                                                    {"controls", QWS_F32, 16, 0},
                                                    {"mode", QWS_U8, 1, 0},
                                                    {"flags", QWS_U64, 1, 0}};
static const qws_field f_hil_sensor[] = {
    {"time_usec", QWS_U64, 1, 0},    {"xacc", QWS_F32, 1, 0},
    {"yacc", QWS_F32, 1, 0},         {"zacc", QWS_F32, 1, 0},
    {"xgyro", QWS_F32, 1, 0},        {"ygyro", QWS_F32, 1, 0},
    {"zgyro", QWS_F32, 1, 0},        {"xmag", QWS_F32, 1, 0},
    {"ymag", QWS_F32, 1, 0},         {"zmag", QWS_F32, 1, 0},
    {"abs_pressure", QWS_F32, 1, 0}, {"diff_pressure", QWS_F32, 1, 0},
    {"pressure_alt", QWS_F32, 1, 0}, {"temperature", QWS_F32, 1, 0},
    {"fields_updated", QWS_U32, 1, 0}, {"id", QWS_U8, 1, 1}};
static const qws_field f_hil_gps[] = {
    {"time_usec", QWS_U64, 1, 0}, {"fix_type", QWS_U8, 1, 0}, {"lat", QWS_I32, 1, 0},
    {"lon", QWS_I32, 1, 0},       {"alt", QWS_I32, 1, 0},     {"eph", QWS_U16, 1, 0},
    {"epv", QWS_U16, 1, 0},       {"vel", QWS_U16, 1, 0},     {"vn", QWS_I16, 1, 0},
    {"ve", QWS_I16, 1, 0},        {"vd", QWS_I16, 1, 0},      {"cog", QWS_U16, 1, 0},
    {"satellites_visible", QWS_U8, 1, 0}, {"id", QWS_U8, 1, 1}, {"yaw", QWS_U16, 1, 1}};
static const qws_field f_hil_state_quaternion[] = {
    {"time_usec", QWS_U64, 1, 0},       {"attitude_quaternion", QWS_F32, 4, 0},
    {"rollspeed", QWS_F32, 1, 0},       {"pitchspeed", QWS_F32, 1, 0},
    {"yawspeed", QWS_F32, 1, 0},        {"lat", QWS_I32, 1, 0},
    {"lon", QWS_I32, 1, 0},             {"alt", QWS_I32, 1, 0},
    {"vx", QWS_I16, 1, 0},              {"vy", QWS_I16, 1, 0},
    {"vz", QWS_I16, 1, 0},              {"ind_airspeed", QWS_U16, 1, 0},
    {"true_airspeed", QWS_U16, 1, 0},   {"xacc", QWS_I16, 1, 0},
    {"yacc", QWS_I16, 1, 0},            {"zacc", QWS_I16, 1, 0}};

#define DEF(id, name, extra, f) {id, name, extra, (int)(sizeof f / sizeof f[0]), f, {0}, 0, 0}
// CRC_EXTRA as published with the definitions (tests/sitl recomputes each)
static qws_msgdef k_msgs[] = {
    DEF(QWS_MSG_HEARTBEAT, "HEARTBEAT", 50, f_heartbeat),
    DEF(QWS_MSG_COMMAND_LONG, "COMMAND_LONG", 152, f_command_long),
    DEF(QWS_MSG_HIL_ACTUATOR_CONTROLS, "HIL_ACTUATOR_CONTROLS", 47, f_hil_actuator_controls),
    DEF(QWS_MSG_HIL_SENSOR, "HIL_SENSOR", 108, f_hil_sensor),
    DEF(QWS_MSG_HIL_GPS, "HIL_GPS", 124, f_hil_gps),
    DEF(QWS_MSG_HIL_STATE_QUATERNION, "HIL_STATE_QUATERNION", 4, f_hil_state_quaternion),
};
#define N_MSGS ((int)(sizeof k_msgs / sizeof k_msgs[0]))
static int laid_out;

// the wire order of d's fields before the extensions (stable by size, largest first)
static int wire_order(const qws_msgdef* d, int order[QWS_MAX_FIELDS]) {
  int n = 0;
  for (int sz = 8; sz >= 1; sz /= 2)
    for (int i = 0; i < d->n; i++)
      if (!d->f[i].ext && k_size[d->f[i].type] == sz) order[n++] = i;
  return n;
}

static void layout(qws_msgdef* d) {
  int order[QWS_MAX_FIELDS];
  int nb = wire_order(d, order), off = 0;
  for (int k = 0; k < nb; k++) {
    const qws_field* f = &d->f[order[k]];
    d->off[order[k]] = off;
    off += k_size[f->type] * f->count;
  }
  d->min_len = off;
  for (int i = 0; i < d->n; i++)
    if (d->f[i].ext) {
      d->off[i] = off;
      off += k_size[d->f[i].type] * d->f[i].count;
    }
  d->len = off;
}

void qws_mav_init(void) {
  if (laid_out) return;
  for (int i = 0; i < N_MSGS; i++) layout(&k_msgs[i]);
  laid_out = 1;
}

const qws_msgdef* qws_msg_find(uint32_t id) {
  qws_mav_init();
  for (int i = 0; i < N_MSGS; i++)
    if (k_msgs[i].id == id) return &k_msgs[i];
  return NULL;
}

const qws_msgdef* qws_msg_table(int* n) {
  qws_mav_init();
  *n = N_MSGS;
  return k_msgs;
}

uint8_t qws_crc_extra(const qws_msgdef* d) {
  int order[QWS_MAX_FIELDS];
  int nb = wire_order(d, order);
  uint16_t crc = qws_crc(0xFFFF, d->name, strlen(d->name));
  crc = qws_crc_byte(crc, ' ');
  for (int k = 0; k < nb; k++) {
    const qws_field* f = &d->f[order[k]];
    const char* t = k_type_name[f->type];
    crc = qws_crc(crc, t, strlen(t));
    crc = qws_crc_byte(crc, ' ');
    crc = qws_crc(crc, f->name, strlen(f->name));
    crc = qws_crc_byte(crc, ' ');
    if (f->count > 1) crc = qws_crc_byte(crc, (uint8_t)f->count);
  }
  return (uint8_t)((crc & 0xFF) ^ (crc >> 8));
}

// ---------------------------------------------------------------- payload fields

static void put_le(uint8_t* p, uint64_t v, int n) {
  for (int i = 0; i < n; i++) p[i] = (uint8_t)(v >> (8 * i));
}

static uint64_t get_le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; i++) v |= (uint64_t)p[i] << (8 * i);
  return v;
}

// v rounded into [lo, hi] (NaN: 0)
static int64_t to_int(double v, double lo, double hi) {
  if (!(v == v)) return 0;
  v = nearbyint(v);
  return (int64_t)(v < lo ? lo : v > hi ? hi : v);
}

void qws_put(uint8_t* p, const qws_msgdef* d, int field, int idx, double v) {
  const qws_field* f = &d->f[field];
  uint8_t* q = p + d->off[field] + idx * k_size[f->type];
  switch (f->type) {
    case QWS_U8: put_le(q, (uint64_t)to_int(v, 0, 255), 1); break;
    case QWS_I8: put_le(q, (uint64_t)to_int(v, -128, 127), 1); break;
    case QWS_U16: put_le(q, (uint64_t)to_int(v, 0, 65535), 2); break;
    case QWS_I16: put_le(q, (uint64_t)to_int(v, -32768, 32767), 2); break;
    case QWS_U32: put_le(q, (uint64_t)to_int(v, 0, 4294967295.0), 4); break;
    case QWS_I32: put_le(q, (uint64_t)to_int(v, -2147483648.0, 2147483647.0), 4); break;
    case QWS_F32: {
      float x = (float)v;
      uint32_t u;
      memcpy(&u, &x, 4);
      put_le(q, u, 4);
      break;
    }
    case QWS_F64: {
      uint64_t u;
      memcpy(&u, &v, 8);
      put_le(q, u, 8);
      break;
    }
    default: put_le(q, (uint64_t)to_int(v, -9.2e18, 9.2e18), 8); break;
  }
}

void qws_put_u64(uint8_t* p, const qws_msgdef* d, int field, uint64_t v) {
  put_le(p + d->off[field], v, 8);
}

double qws_get(const uint8_t* p, const qws_msgdef* d, int field, int idx) {
  const qws_field* f = &d->f[field];
  const uint8_t* q = p + d->off[field] + idx * k_size[f->type];
  uint64_t u = get_le(q, k_size[f->type]);
  switch (f->type) {
    case QWS_I8: return (double)(int8_t)u;
    case QWS_I16: return (double)(int16_t)u;
    case QWS_I32: return (double)(int32_t)u;
    case QWS_I64: return (double)(int64_t)u;
    case QWS_F32: {
      uint32_t w = (uint32_t)u;
      float x;
      memcpy(&x, &w, 4);
      return x;
    }
    case QWS_F64: {
      double x;
      memcpy(&x, &u, 8);
      return x;
    }
    default: return (double)u;
  }
}

uint64_t qws_get_u64(const uint8_t* p, const qws_msgdef* d, int field) {
  return get_le(p + d->off[field], 8);
}

// ---------------------------------------------------------------- frames

int qws_mav_encode(uint8_t* out, const qws_msgdef* d, const uint8_t* payload, uint8_t seq,
                   uint8_t sysid, uint8_t compid) {
  int len = d->len;
  while (len > 1 && payload[len - 1] == 0) len--;  // truncation: at least one byte stays
  out[0] = QWS_MAV_STX2;
  out[1] = (uint8_t)len;
  out[2] = 0;
  out[3] = 0;
  out[4] = seq;
  out[5] = sysid;
  out[6] = compid;
  put_le(out + 7, d->id, 3);
  memcpy(out + QWS_MAV_HDR2, payload, (size_t)len);
  uint16_t crc = qws_crc(0xFFFF, out + 1, (size_t)(QWS_MAV_HDR2 - 1 + len));
  crc = qws_crc_byte(crc, d->crc_extra);
  put_le(out + QWS_MAV_HDR2 + len, crc, 2);
  return QWS_MAV_HDR2 + len + 2;
}

void qws_mav_reader_init(qws_mav_reader* r) { memset(r, 0, sizeof *r); }

size_t qws_mav_room(qws_mav_reader* r) { return QWS_MAV_BUF - r->n; }

static void drop(qws_mav_reader* r, size_t k) {
  memmove(r->buf, r->buf + k, r->n - k);
  r->n -= k;
}

// the frame at p (n bytes available): its length on the wire, or 0 if incomplete
static size_t frame_need(const uint8_t* p, size_t n) {
  if (n < 3) return 0;
  size_t need = p[0] == QWS_MAV_STX2
                    ? QWS_MAV_HDR2 + (size_t)p[1] + 2 + ((p[2] & QWS_MAV_SIGNED) ? 13 : 0)
                    : 6 + (size_t)p[1] + 2;
  return need <= n ? need : 0;
}

// 0 valid, 1 wrong checksum, 2 unknown id, 3 unknown flags (a complete frame at p)
static int frame_check(const uint8_t* p, qws_mav_frame* f) {
  int v2 = p[0] == QWS_MAV_STX2;
  size_t hdr = v2 ? QWS_MAV_HDR2 : 6, len = p[1];
  if (v2 && (p[2] & ~QWS_MAV_SIGNED)) return 3;
  uint32_t id = v2 ? (uint32_t)get_le(p + 7, 3) : p[5];
  const qws_msgdef* d = qws_msg_find(id);
  if (!d) return 2;
  uint16_t crc = qws_crc(0xFFFF, p + 1, hdr - 1 + len);
  crc = qws_crc_byte(crc, d->crc_extra);
  if (crc != (uint16_t)get_le(p + hdr + len, 2)) return 1;
  if (f) {
    memset(f->payload, 0, sizeof f->payload);
    memcpy(f->payload, p + hdr, len);
    f->msgid = id;
    f->len = (int)len;
    f->version = v2 ? 2 : 1;
    f->seq = v2 ? p[4] : p[2];
    f->sysid = v2 ? p[5] : p[3];
    f->compid = v2 ? p[6] : p[4];
  }
  return 0;
}

// the first offset in (0, r->n) where a complete valid frame begins, or 0
static size_t valid_inside(const qws_mav_reader* r, size_t end) {
  for (size_t k = 1; k < end && k < r->n; k++) {
    if (r->buf[k] != QWS_MAV_STX2 && r->buf[k] != QWS_MAV_STX1) continue;
    if (frame_need(r->buf + k, r->n - k) && frame_check(r->buf + k, NULL) == 0) return k;
  }
  return 0;
}

// a frame start at r->buf: its message id is known and its flags are ours
static int plausible(const qws_mav_reader* r) {
  const uint8_t* p = r->buf;
  if (p[0] == QWS_MAV_STX1) return qws_msg_find(p[5]) != NULL;
  return !(p[2] & ~QWS_MAV_SIGNED) && qws_msg_find((uint32_t)get_le(p + 7, 3)) != NULL;
}

static int is_stx(uint8_t b) { return b == QWS_MAV_STX2 || b == QWS_MAV_STX1; }

// k bytes passed: garbage, but for those of a bad frame already counted (r->shadow)
static void pass(qws_mav_reader* r, size_t k) {
  size_t s = k < r->shadow ? k : r->shadow;
  r->shadow -= s;
  r->c.garbage += k - s;
  drop(r, k);
}

// the frame at the start failed (complete): counted once (not inside one counted already),
// then passed up to the next frame start inside it
static void failed(qws_mav_reader* r, size_t need, int ok) {
  if (!r->shadow) {
    if (r->buf[0] == QWS_MAV_STX2 && (r->buf[2] & ~QWS_MAV_SIGNED)) r->c.bad_flags++;
    else if (!ok) r->c.unknown++;
    else r->c.bad_crc++;
  }
  if (r->shadow < need) r->shadow = need;
  size_t k = 1;
  while (k < need && !is_stx(r->buf[k])) k++;
  r->shadow -= k;
  drop(r, k);
}

int qws_mav_next(qws_mav_reader* r, qws_mav_frame* f) {
  for (;;) {
    size_t k = 0;
    while (k < r->n && !is_stx(r->buf[k])) k++;
    pass(r, k);
    if (r->n < (r->buf[0] == QWS_MAV_STX2 ? (size_t)QWS_MAV_HDR2 : 6u)) return 0;
    size_t need = frame_need(r->buf, r->n);
    int ok = plausible(r);
    if (ok && need && frame_check(r->buf, f) == 0) {
      r->c.frames++;
      r->shadow = 0;
      drop(r, need);
      return 1;
    }
    // a valid frame beginning inside this one: it was cut short (a known id), or garbage
    size_t in = valid_inside(r, need ? need : r->n);
    if (in) {
      if (ok && !r->shadow) r->c.truncated++;
      else if (!r->shadow) r->c.garbage += in;
      r->shadow = 0;
      drop(r, in);
    } else if (!need) {
      return 0;  // more bytes first
    } else {
      failed(r, need, ok);
    }
  }
}

void qws_mav_finish(qws_mav_reader* r) {
  if (r->n > r->shadow) {
    if (is_stx(r->buf[0]) && !r->shadow) r->c.truncated++;
    else r->c.garbage += r->n - r->shadow;
  }
  r->n = r->shadow = 0;
}
