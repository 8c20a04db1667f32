// sitl/mavlink.c and the servo packet (cmocka): the checksum's check value, each message's
// CRC_EXTRA recomputed from its fields, the wire layout, frames through the stream reader
// (truncation, MAVLink 1, signed frames, one byte at a time), each bad input counted, and
// the parsers under 200000 random and mutated inputs.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mavlink.h"
#include "sitl_internal.h"

static void test_crc_check_value(void** st) {
  (void)st;
  // CRC-16/MCRF4XX of "123456789" (the catalogue's check value)
  assert_int_equal(qws_crc(0xFFFF, "123456789", 9), 0x6F91);
}

static void test_crc_extra(void** st) {
  (void)st;
  int n;
  const qws_msgdef* t = qws_msg_table(&n);
  assert_int_equal(n, 6);
  for (int i = 0; i < n; i++) {
    print_message("%s: CRC_EXTRA %d\n", t[i].name, qws_crc_extra(&t[i]));
    assert_int_equal(qws_crc_extra(&t[i]), t[i].crc_extra);
  }
}

static void test_layout(void** st) {
  (void)st;
  const struct { uint32_t id; int min_len, len; } want[] = {
      {QWS_MSG_HEARTBEAT, 9, 9},          {QWS_MSG_COMMAND_LONG, 33, 33},
      {QWS_MSG_HIL_ACTUATOR_CONTROLS, 81, 81}, {QWS_MSG_HIL_SENSOR, 64, 65},
      {QWS_MSG_HIL_GPS, 36, 39},          {QWS_MSG_HIL_STATE_QUATERNION, 64, 64}};
  for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
    const qws_msgdef* d = qws_msg_find(want[i].id);
    assert_non_null(d);
    assert_int_equal(d->min_len, want[i].min_len);
    assert_int_equal(d->len, want[i].len);
  }
  // the 8-byte fields first (in the XML's order), then the floats, then the byte
  const qws_msgdef* a = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  assert_int_equal(a->off[QWS_HAC_TIME], 0);
  assert_int_equal(a->off[QWS_HAC_FLAGS], 8);
  assert_int_equal(a->off[QWS_HAC_CONTROLS], 16);
  assert_int_equal(a->off[QWS_HAC_MODE], 80);
  const qws_msgdef* g = qws_msg_find(QWS_MSG_HIL_GPS);
  assert_int_equal(g->off[QWS_HG_LAT], 8);      // after time_usec
  assert_int_equal(g->off[QWS_HG_FIX], 34);     // the first byte field
  assert_int_equal(g->off[QWS_HG_ID], 36);      // the extensions after the rest
  assert_int_equal(g->off[QWS_HG_YAW], 37);
  const qws_msgdef* h = qws_msg_find(QWS_MSG_HEARTBEAT);
  assert_int_equal(h->off[QWS_HB_CUSTOM_MODE], 0);
  assert_int_equal(h->off[QWS_HB_TYPE], 4);
}

// a HIL_ACTUATOR_CONTROLS frame of value v on output 0
static int actuator_frame(uint8_t* out, double v, uint8_t seq) {
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  uint8_t pl[256] = {0};
  qws_put_u64(pl, d, QWS_HAC_TIME, 123456789ULL);
  qws_put(pl, d, QWS_HAC_CONTROLS, 0, v);
  qws_put(pl, d, QWS_HAC_MODE, 0, 129);
  return qws_mav_encode(out, d, pl, seq, 1, 1);
}

static int feed(qws_mav_reader* r, const uint8_t* b, size_t n, double* got, int max) {
  int k = 0;
  qws_mav_frame f;
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  while (n > 0) {
    size_t room = qws_mav_room(r), c = n < room ? n : room;
    memcpy(r->buf + r->n, b, c);
    r->n += c;
    b += c;
    n -= c;
    while (qws_mav_next(r, &f))
      if (k < max && f.msgid == QWS_MSG_HIL_ACTUATOR_CONTROLS)
        got[k++] = qws_get(f.payload, d, QWS_HAC_CONTROLS, 0);
  }
  return k;
}

static void test_roundtrip(void** st) {
  (void)st;
  uint8_t b[QWS_MAV_FRAME_MAX];
  int n = actuator_frame(b, 0.625, 9);
  assert_int_equal(b[0], 0xFD);
  assert_int_equal(b[1], 81);  // mode 129 is the last byte: no truncation
  qws_mav_reader r;
  qws_mav_reader_init(&r);
  double got[4];
  assert_int_equal(feed(&r, b, (size_t)n, got, 4), 1);
  assert_true(got[0] == 0.625);
  // a payload of zeros is cut to one byte, and read back as zeros
  const qws_msgdef* hb = qws_msg_find(QWS_MSG_HEARTBEAT);
  uint8_t pl[256] = {0};
  n = qws_mav_encode(b, hb, pl, 0, 1, 1);
  assert_int_equal(b[1], 1);
  assert_int_equal(n, 13);
  qws_mav_frame f;
  memcpy(r.buf, b, (size_t)n);
  r.n = (size_t)n;
  assert_int_equal(qws_mav_next(&r, &f), 1);
  assert_int_equal(f.msgid, 0);
  assert_int_equal(f.len, 1);
}

static void test_one_byte_at_a_time(void** st) {
  (void)st;
  uint8_t b[10 * QWS_MAV_FRAME_MAX];
  size_t n = 0;
  for (int i = 0; i < 10; i++) n += (size_t)actuator_frame(b + n, 0.1 * i, (uint8_t)i);
  qws_mav_reader r;
  qws_mav_reader_init(&r);
  double got[16] = {0};
  int k = 0;
  for (size_t i = 0; i < n; i++) k += feed(&r, b + i, 1, got + k, 16 - k);
  assert_int_equal(k, 10);
  for (int i = 0; i < 10; i++) assert_true(fabs(got[i] - 0.1 * i) < 1e-6);
  assert_int_equal(r.c.garbage + r.c.bad_crc + r.c.truncated + r.c.unknown, 0);
}

static void test_v1_and_signed(void** st) {
  (void)st;
  uint8_t b[2 * QWS_MAV_FRAME_MAX];
  // MAVLink 1: 0xFE, len, seq, sysid, compid, msgid, payload, crc
  const qws_msgdef* d = qws_msg_find(QWS_MSG_HIL_ACTUATOR_CONTROLS);
  uint8_t pl[256] = {0};
  qws_put(pl, d, QWS_HAC_CONTROLS, 0, 0.5);
  uint8_t v1[6 + 81 + 2] = {0xFE, 81, 3, 1, 1, 93};
  memcpy(v1 + 6, pl, 81);
  uint16_t crc = qws_crc_byte(qws_crc(0xFFFF, v1 + 1, 5 + 81), d->crc_extra);
  v1[87] = (uint8_t)crc;
  v1[88] = (uint8_t)(crc >> 8);
  // MAVLink 2, signed: the flag, and 13 bytes after the checksum
  int n = actuator_frame(b, 0.75, 1);
  b[2] = QWS_MAV_SIGNED;
  crc = qws_crc_byte(qws_crc(0xFFFF, b + 1, (size_t)n - 3), d->crc_extra);
  b[n - 2] = (uint8_t)crc;
  b[n - 1] = (uint8_t)(crc >> 8);
  memset(b + n, 0xAB, 13);
  n += 13;
  memcpy(b + n, v1, sizeof v1);
  n += (int)sizeof v1;
  qws_mav_reader r;
  qws_mav_reader_init(&r);
  double got[4];
  assert_int_equal(feed(&r, b, (size_t)n, got, 4), 2);
  assert_true(got[0] == 0.75 && got[1] == 0.5);
  assert_int_equal(r.c.garbage, 0);
}

static void test_bad_input_counted(void** st) {
  (void)st;
  uint8_t b[8 * QWS_MAV_FRAME_MAX], f[QWS_MAV_FRAME_MAX];
  size_t n = 0;
  int fl = actuator_frame(f, 0.25, 0);
  memcpy(b + n, "\x01\x02\x03", 3);  // garbage
  n += 3;
  memcpy(b + n, f, (size_t)fl);      // a wrong checksum
  b[n + (size_t)fl - 1] ^= 0xFF;
  n += (size_t)fl;
  n += (size_t)actuator_frame(b + n, 0.5, 1);
  memcpy(b + n, f, 20);              // cut short
  n += 20;
  n += (size_t)actuator_frame(b + n, 0.75, 2);
  uint8_t u[16] = {0xFD, 2, 0, 0, 0, 1, 1, 0x0F, 0x27, 0, 9, 9, 0x11, 0x22};  // id 9999
  memcpy(b + n, u, 14);
  n += 14;
  n += (size_t)actuator_frame(b + n, 1.0, 3);
  qws_mav_reader r;
  qws_mav_reader_init(&r);
  double got[8];
  assert_int_equal(feed(&r, b, n, got, 8), 3);
  assert_true(got[0] == 0.5 && got[1] == 0.75 && got[2] == 1.0);
  assert_int_equal(r.c.garbage, 3);
  assert_int_equal(r.c.bad_crc, 1);
  assert_int_equal(r.c.truncated, 1);
  assert_int_equal(r.c.unknown, 1);
  // unknown incompatibility flags: the frame is not read
  n = (size_t)actuator_frame(b, 0.5, 4);
  b[2] = 0x80;
  qws_mav_reader_init(&r);
  assert_int_equal(feed(&r, b, n, got, 8), 0);
  assert_int_equal(r.c.bad_flags, 1);
}

static void test_servo_packet(void** st) {
  (void)st;
  uint8_t p[72] = {0x1A, 0x48, 0xE8, 0x03, 7, 0, 0, 0};  // 18458, 1000 Hz, frame 7
  for (int i = 0; i < 16; i++) p[8 + 2 * i] = 0xDC, p[9 + 2 * i] = 0x05;  // 1500 us
  unsigned rate;
  uint32_t count;
  double pwm[QWS_OUT_MAX];
  int nch;
  assert_int_equal(qws_servo_parse(p, 40, &rate, &count, pwm, &nch), 0);
  assert_int_equal(rate, 1000);
  assert_int_equal(count, 7);
  assert_int_equal(nch, 16);
  assert_true(pwm[15] == 1500.0);
  assert_int_equal(qws_servo_parse(p, 39, &rate, &count, pwm, &nch), -1);  // a wrong length
  assert_int_equal(qws_servo_parse(p, 72, &rate, &count, pwm, &nch), -1);
  p[0] = 0x81, p[1] = 0x73;  // 29569: 32 channels
  assert_int_equal(qws_servo_parse(p, 72, &rate, &count, pwm, &nch), 0);
  assert_int_equal(nch, 32);
  assert_int_equal(qws_servo_parse(p, 40, &rate, &count, pwm, &nch), -1);
  p[0] = 0;  // a wrong magic
  assert_int_equal(qws_servo_parse(p, 72, &rate, &count, pwm, &nch), -1);
}

static uint64_t rs = 88172645463325252ULL;
static uint32_t rnd(void) {
  rs ^= rs << 13;
  rs ^= rs >> 7;
  rs ^= rs << 17;
  return (uint32_t)(rs >> 11);
}

// valid frames with random junk between them (frame starts and cut frames among it): every
// valid frame comes out, in order, whatever the junk and however the stream is cut
static void test_fuzz_stream(void** st) {
  (void)st;
  static uint8_t b[1 << 16];
  qws_mav_reader r;
  for (int trial = 0; trial < 2000; trial++) {
    size_t n = 0;
    int nf = 0;
    while (n < sizeof b - 4 * QWS_MAV_FRAME_MAX) {
      uint8_t f[QWS_MAV_FRAME_MAX];
      int fl = actuator_frame(f, nf + 1, (uint8_t)nf);
      int junk = (int)(rnd() % 40), kind = (int)(rnd() % 4);
      for (int i = 0; i < junk; i++) b[n++] = (uint8_t)rnd();
      if (kind == 0 && junk) b[n - (size_t)(rnd() % (unsigned)junk) - 1] = 0xFD;
      if (kind == 1) {  // a cut copy of a frame
        int cut = 1 + (int)(rnd() % (unsigned)(fl - 1));
        memcpy(b + n, f, (size_t)cut);
        n += (size_t)cut;
      }
      memcpy(b + n, f, (size_t)fl);
      n += (size_t)fl;
      nf++;
    }
    qws_mav_reader_init(&r);
    static double got[2048];
    int k = 0;
    for (size_t i = 0; i < n;) {
      size_t c = 1 + rnd() % 300;
      if (c > n - i) c = n - i;
      k += feed(&r, b + i, c, got + k, 2048 - k);
      i += c;
    }
    qws_mav_finish(&r);
    assert_int_equal(k, nf);
    for (int i = 0; i < k; i++) assert_true(got[i] == i + 1);
  }
}

// random bytes and mutated frames: no crash, no frame that is not valid
static void test_fuzz_random(void** st) {
  (void)st;
  uint8_t b[4096];
  for (int trial = 0; trial < 200000; trial++) {
    size_t n = 1 + rnd() % sizeof b;
    if (trial % 2) {
      for (size_t i = 0; i < n; i++) b[i] = (uint8_t)rnd();
    } else {
      n = 0;
      while (n < sizeof b - QWS_MAV_FRAME_MAX) n += (size_t)actuator_frame(b + n, rnd() % 7, 0);
      for (int m = 0; m < 1 + (int)(rnd() % 8); m++) b[rnd() % n] = (uint8_t)rnd();
    }
    qws_mav_reader r;
    qws_mav_reader_init(&r);
    qws_mav_frame f;
    size_t i = 0;
    while (i < n) {
      size_t c = qws_mav_room(&r) < n - i ? qws_mav_room(&r) : n - i;
      memcpy(r.buf + r.n, b + i, c);
      r.n += c;
      i += c;
      while (qws_mav_next(&r, &f)) assert_non_null(qws_msg_find(f.msgid));
    }
    qws_mav_finish(&r);
    unsigned rate;
    uint32_t count;
    double pwm[QWS_OUT_MAX];
    int nch;
    if (qws_servo_parse(b, n % 80, &rate, &count, pwm, &nch) == 0)
      assert_true(n % 80 == 40 || n % 80 == 72);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crc_check_value), cmocka_unit_test(test_crc_extra),
      cmocka_unit_test(test_layout),          cmocka_unit_test(test_roundtrip),
      cmocka_unit_test(test_one_byte_at_a_time), cmocka_unit_test(test_v1_and_signed),
      cmocka_unit_test(test_bad_input_counted), cmocka_unit_test(test_servo_packet),
      cmocka_unit_test(test_fuzz_stream),     cmocka_unit_test(test_fuzz_random),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
