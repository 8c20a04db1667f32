// libFuzzer harness of the bridges' parsers (scripts/hardening.sh fuzz; the corpus replayed
// by ctest): the MAVLink stream reader, cut where the input's first byte says, ArduPilot's
// servo packet, and a --set sitl.KEY=VALUE of the input's text.
#include <stdint.h>
#include <string.h>

#include "mavlink.h"
#include "sitl_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static qws_mav_reader r;
  qws_mav_reader_init(&r);
  size_t cut = size ? 1 + data[0] % 64 : 1;
  qws_mav_frame f;
  for (size_t i = 0; i < size;) {
    size_t c = cut < size - i ? cut : size - i;
    if (c > qws_mav_room(&r)) c = qws_mav_room(&r);
    memcpy(r.buf + r.n, data + i, c);
    r.n += c;
    i += c;
    while (qws_mav_next(&r, &f))
      if (!qws_msg_find(f.msgid)) __builtin_trap();
  }
  qws_mav_finish(&r);
  unsigned rate;
  uint32_t count;
  double pwm[QWS_OUT_MAX];
  int nch;
  qws_servo_parse(data, size, &rate, &count, pwm, &nch);
  char text[600] = "sitl.";
  size_t n = size < sizeof text - 6 ? size : sizeof text - 6;
  memcpy(text + 5, data, n);
  text[5 + n] = '\0';
  qws_config c = qws_config_default();
  char err[512];
  qws_apply_set(text, &c, err, sizeof err);
  return 0;
}
