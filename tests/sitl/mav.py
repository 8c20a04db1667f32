"""MAVLink 2 for the tests' peers, with the standard library only: the checksum, frames,
and the messages of PX4's simulator protocol, written from MAVLink's common.xml and
minimal.xml and the serialization rules of mavlink.io ("Packet Serialization"). A second
implementation, apart from the bridge's C (sitl/mavlink.c): the tests check one against
the other."""

import struct

SIZES = {"uint8_t": 1, "int8_t": 1, "uint16_t": 2, "int16_t": 2, "uint32_t": 4,
         "int32_t": 4, "uint64_t": 8, "int64_t": 8, "float": 4, "double": 8}
CODES = {"uint8_t": "B", "int8_t": "b", "uint16_t": "H", "int16_t": "h", "uint32_t": "I",
         "int32_t": "i", "uint64_t": "Q", "int64_t": "q", "float": "f", "double": "d"}

# id: (name, CRC_EXTRA as published, fields in XML order: (type, name, count, extension))
MESSAGES = {
    0: ("HEARTBEAT", 50, [("uint8_t", "type", 1, 0), ("uint8_t", "autopilot", 1, 0),
                          ("uint8_t", "base_mode", 1, 0), ("uint32_t", "custom_mode", 1, 0),
                          ("uint8_t", "system_status", 1, 0),
                          ("uint8_t", "mavlink_version", 1, 0)]),
    76: ("COMMAND_LONG", 152, [("uint8_t", "target_system", 1, 0),
                               ("uint8_t", "target_component", 1, 0),
                               ("uint16_t", "command", 1, 0), ("uint8_t", "confirmation", 1, 0)]
         + [("float", "param%d" % i, 1, 0) for i in range(1, 8)]),
    93: ("HIL_ACTUATOR_CONTROLS", 47, [("uint64_t", "time_usec", 1, 0),
                                       ("float", "controls", 16, 0),
                                       ("uint8_t", "mode", 1, 0), ("uint64_t", "flags", 1, 0)]),
    107: ("HIL_SENSOR", 108, [("uint64_t", "time_usec", 1, 0)]
          + [("float", n, 1, 0) for n in ("xacc", "yacc", "zacc", "xgyro", "ygyro", "zgyro",
                                           "xmag", "ymag", "zmag", "abs_pressure",
                                           "diff_pressure", "pressure_alt", "temperature")]
          + [("uint32_t", "fields_updated", 1, 0), ("uint8_t", "id", 1, 1)]),
    113: ("HIL_GPS", 124, [("uint64_t", "time_usec", 1, 0), ("uint8_t", "fix_type", 1, 0),
                           ("int32_t", "lat", 1, 0), ("int32_t", "lon", 1, 0),
                           ("int32_t", "alt", 1, 0), ("uint16_t", "eph", 1, 0),
                           ("uint16_t", "epv", 1, 0), ("uint16_t", "vel", 1, 0),
                           ("int16_t", "vn", 1, 0), ("int16_t", "ve", 1, 0),
                           ("int16_t", "vd", 1, 0), ("uint16_t", "cog", 1, 0),
                           ("uint8_t", "satellites_visible", 1, 0), ("uint8_t", "id", 1, 1),
                           ("uint16_t", "yaw", 1, 1)]),
    115: ("HIL_STATE_QUATERNION", 4, [("uint64_t", "time_usec", 1, 0),
                                      ("float", "attitude_quaternion", 4, 0),
                                      ("float", "rollspeed", 1, 0), ("float", "pitchspeed", 1, 0),
                                      ("float", "yawspeed", 1, 0), ("int32_t", "lat", 1, 0),
                                      ("int32_t", "lon", 1, 0), ("int32_t", "alt", 1, 0),
                                      ("int16_t", "vx", 1, 0), ("int16_t", "vy", 1, 0),
                                      ("int16_t", "vz", 1, 0), ("uint16_t", "ind_airspeed", 1, 0),
                                      ("uint16_t", "true_airspeed", 1, 0),
                                      ("int16_t", "xacc", 1, 0), ("int16_t", "yacc", 1, 0),
                                      ("int16_t", "zacc", 1, 0)]),
}


def x25(data, crc=0xFFFF):
    """CRC-16/MCRF4XX over data (bytes)."""
    for b in data:
        t = (b ^ crc) & 0xFF
        t = (t ^ (t << 4)) & 0xFF
        crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xFFFF
    return crc


def wire(fields):
    """the wire order: fields before the extensions by element size, largest first
    (Python's sort is stable), then the extensions as declared"""
    base = sorted([f for f in fields if not f[3]], key=lambda f: -SIZES[f[0]])
    return base + [f for f in fields if f[3]]


def crc_extra(name, fields):
    crc = x25((name + " ").encode())
    for t, n, cnt, ext in wire(fields):
        if ext:
            continue
        crc = x25((t + " ").encode(), crc)
        crc = x25((n + " ").encode(), crc)
        if cnt > 1:
            crc = x25(bytes([cnt]), crc)
    return (crc & 0xFF) ^ (crc >> 8)


def fmt(fields):
    return "<" + "".join(CODES[t] * cnt for t, n, cnt, e in wire(fields))


def pack(msgid, values):
    """the payload (full length) of message msgid from a dict of field values"""
    name, extra, fields = MESSAGES[msgid]
    flat = []
    for t, n, cnt, e in wire(fields):
        v = values.get(n, [0] * cnt if cnt > 1 else 0)
        flat.extend(v if cnt > 1 else [v])
    return struct.pack(fmt(fields), *flat)


def unpack(msgid, payload):
    name, extra, fields = MESSAGES[msgid]
    f = fmt(fields)
    payload = payload + bytes(struct.calcsize(f) - len(payload))  # MAVLink 2 truncation
    flat = list(struct.unpack(f, payload[:struct.calcsize(f)]))
    out = {}
    for t, n, cnt, e in wire(fields):
        out[n] = flat[:cnt] if cnt > 1 else flat[0]
        del flat[:cnt]
    return out


def frame(msgid, payload, seq=0, sysid=1, compid=1, extra=None, truncate=True):
    """a MAVLink 2 frame"""
    if truncate:
        payload = payload.rstrip(b"\0") or b"\0"
    hdr = struct.pack("<BBBBBBB", 0xFD, len(payload), 0, 0, seq & 0xFF, sysid, compid)
    hdr += struct.pack("<I", msgid)[:3]
    if extra is None:
        extra = MESSAGES[msgid][1]
    crc = x25(bytes([extra]), x25(hdr[1:] + payload))
    return hdr + payload + struct.pack("<H", crc)


class Reader:
    """a byte stream into frames; every frame that is not valid fails the test"""

    def __init__(self):
        self.buf = b""

    def feed(self, data):
        self.buf += data

    def frames(self):
        out = []
        while len(self.buf) >= 12:
            if self.buf[0] != 0xFD:
                raise ValueError("byte 0x%02x where a frame should start" % self.buf[0])
            n = self.buf[1]
            if self.buf[2] != 0 or self.buf[3] != 0:
                raise ValueError("incompat/compat flags %d/%d" % (self.buf[2], self.buf[3]))
            end = 10 + n + 2
            if len(self.buf) < end:
                break
            raw = self.buf[:end]
            self.buf = self.buf[end:]
            msgid = raw[7] | raw[8] << 8 | raw[9] << 16
            if msgid not in MESSAGES:
                raise ValueError("unexpected message id %d" % msgid)
            crc = x25(bytes([MESSAGES[msgid][1]]), x25(raw[1:10 + n]))
            if crc != struct.unpack("<H", raw[-2:])[0]:
                raise ValueError("wrong checksum on message %d" % msgid)
            if n > 1 and raw[10 + n - 1] == 0:
                raise ValueError("message %d: a trailing zero not truncated" % msgid)
            out.append({"id": msgid, "seq": raw[4], "sysid": raw[5], "compid": raw[6],
                        "len": n, "msg": unpack(msgid, raw[10:10 + n])})
        return out


def check_crc_extras():
    """each message's CRC_EXTRA recomputed from its fields against the published value"""
    for msgid, (name, extra, fields) in MESSAGES.items():
        got = crc_extra(name, fields)
        if got != extra:
            raise AssertionError("%s: CRC_EXTRA %d, published %d" % (name, got, extra))
