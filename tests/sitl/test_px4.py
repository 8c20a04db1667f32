"""quadwind sitl px4 against a peer of the tests' own (tests/sitl/mav.py, the standard
library only), on the loopback: the frames, fields, units and frames of reference, lockstep,
a hover in the paper's wind, and each bad input. Run: test_px4.py QUADWIND WORK CASE."""

import json
import math
import os
import shutil
import socket
import struct
import subprocess
import sys
import time

import common
import mav
from common import Bridge, Fail, check, near

HOME = (47.397742, 8.545594, 488.0)  # sitl.home's default
FRAME_US = 4000                      # sitl.rate 250 Hz


def bridge(qw, work, args):
    """the PX4 bridge in lockstep from its first frame (sitl.boot), so that frame k is
    answered by the peer's answer k"""
    return Bridge(qw, "px4", work, ["--set", "sitl.boot=lockstep"] + list(args))


def connect(port, timeout=10.0):
    t_end = time.time() + timeout
    while True:
        try:
            s = socket.create_connection(("127.0.0.1", port), timeout=5)
            s.settimeout(10)
            return s
        except OSError:
            if time.time() > t_end:
                raise Fail("no connection to the bridge on port %d" % port)
            time.sleep(0.05)


class Peer:
    """PX4's side: reads a frame's messages up to its HIL_SENSOR, answers"""

    def __init__(self, port):
        self.s = connect(port)
        self.rd = mav.Reader()
        self.pending = []
        self.seq = 0

    def frame(self):
        """the next frame's messages: everything up to and with the next HIL_STATE_QUATERNION"""
        msgs = []
        while True:
            while self.pending:
                m = self.pending.pop(0)
                msgs.append(m)
                if m["id"] == 115:
                    return msgs
            data = self.s.recv(65536)
            if not data:
                return msgs or None
            self.rd.feed(data)
            self.pending.extend(self.rd.frames())

    def answer(self, controls, raw=b"", flags=1, armed=True):
        p = mav.pack(93, {"time_usec": 0, "controls": list(controls) + [0.0] * (16 - len(controls)),
                          "mode": 129 if armed else 1, "flags": flags})
        self.s.sendall(raw + mav.frame(93, p, self.seq))
        self.seq += 1


def find(msgs, msgid):
    return [m["msg"] for m in msgs if m["id"] == msgid]


def fly_zero(peer, n, check_frame=None):
    """n frames answered with zero commands (the vehicle rests on its stand)"""
    frames = []
    for k in range(n):
        msgs = peer.frame()
        if msgs is None:
            raise Fail("the bridge closed the connection at frame %d" % k)
        if check_frame:
            check_frame(k, msgs)
        frames.append(msgs)
        peer.answer([0.0] * 4)
    return frames


def case_frames(qw, work):
    """every frame parses with a valid checksum; one HIL_SENSOR per frame, time_usec by the
    frame; fields_updated as the rates say; units and frames (at rest: -g on z, FRD; the
    home in 1e7 deg; mm; hPa)"""
    mav.check_crc_extras()
    b = bridge(qw, work, ["--set", "scenario.duration=2", "--set", "sitl.timeout=5"])
    peer = Peer(b.port)
    seqs, counts = [], {0: 0, 107: 0, 113: 0, 115: 0}
    frames = fly_zero(peer, 500)
    check(peer.frame() is None, "the bridge did not close at the end of scenario.duration")
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    for k, msgs in enumerate(frames):
        for m in msgs:
            counts[m["id"]] += 1
            seqs.append(m["seq"])
            check(m["sysid"] == 1 and m["compid"] == 25, "sysid/compid %d/%d" % (m["sysid"], m["compid"]))
        hs = find(msgs, 107)
        check(len(hs) == 1, "frame %d: %d HIL_SENSOR" % (k, len(hs)))
        s = hs[0]
        check(s["time_usec"] == k * FRAME_US, "frame %d: time_usec %d" % (k, s["time_usec"]))
        fu = s["fields_updated"]
        check(fu & 0x3F == 0x3F, "frame %d: accel and gyro not flagged (0x%x)" % (k, fu))
        check(fu & 0x1C0 in (0, 0x1C0) and fu & 0x1A00 in (0, 0x1A00) and not fu & 0x400,
              "frame %d: fields_updated 0x%x: a group flagged in part, or diff_pressure" % (k, fu))
        t = k * FRAME_US * 1e-6
        # mag at 100 Hz, baro at 50 Hz, GPS at 10 Hz: due at each multiple of the period
        check(bool(fu & 0x1C0) == (math.floor(t * 100 + 1e-6) != math.floor((t - 0.004) * 100 + 1e-6) or k == 0),
              "frame %d: mag flag %d" % (k, bool(fu & 0x1C0)))
        check(bool(fu & 0x1A00) == (k % 5 == 0), "frame %d: baro flag" % k)
        check(len(find(msgs, 113)) == (1 if k % 25 == 0 else 0), "frame %d: HIL_GPS count" % k)
        check(len(find(msgs, 0)) == (1 if k % 250 == 0 else 0), "frame %d: HEARTBEAT count" % k)
        for g in find(msgs, 113):
            check(g["time_usec"] == s["time_usec"], "HIL_GPS time_usec")
        units_at_rest(k, s, msgs)
    check(all((seqs[i + 1] - seqs[i]) % 256 == 1 for i in range(len(seqs) - 1)), "seq not by one")
    check(counts[107] == 500 and counts[115] == 500 and counts[113] == 20 and counts[0] == 2,
          "message counts %s" % counts)
    j = b.json("sitl.json")
    check(j["frames_out"] == 500 and j["frames_in"] == 500, "sitl.json frames %s" % j)
    for k in ("garbage_bytes", "bad_crc", "truncated", "unknown_id", "bad_values", "extra_commands"):
        check(j[k] == 0, "sitl.json %s = %d" % (k, j[k]))
    check(j["end"] == "duration" and j["motor_order"] == [2, 4, 1, 3] and j["frame"] == "quad_plus_rev",
          "sitl.json end/motor map %s" % j)
    s = b.json("summary.json")
    check(s["steps"] == 2000 and not s["diverged"], "summary.json %s" % s)


def units_at_rest(k, s, msgs):
    """the vehicle on its stand at 5 m, level, nose north, sensors off (the true state)"""
    near(s["xacc"], 0.0, 1e-6, "xacc")
    near(s["zacc"], -common.G, 1e-5, "frame %d: zacc (FRD: -g at rest)" % k)
    for a in ("xgyro", "ygyro", "zgyro"):
        near(s[a], 0.0, 1e-6, a)
    inc, dec, st = math.radians(63.5), math.radians(3.0), 0.48
    near(s["xmag"], st * math.cos(inc) * math.cos(dec), 0.02, "xmag (gauss, north)")
    near(s["ymag"], st * math.cos(inc) * math.sin(dec), 0.02, "ymag (east)")
    near(s["zmag"], st * math.sin(inc), 0.02, "zmag (down)")
    near(s["abs_pressure"], common.isa_pressure(HOME[2] + 5.0) / 100.0, 0.06, "abs_pressure (hPa)")
    near(s["pressure_alt"], HOME[2] + 5.0, 0.6, "pressure_alt (m)")
    near(s["temperature"], 15.0 - 0.0065 * (HOME[2] + 5.0), 0.01, "temperature (degC)")
    for g in find(msgs, 113):
        check(g["fix_type"] == 3 and g["satellites_visible"] == 10, "HIL_GPS fix/sats")
        near(g["lat"], HOME[0] * 1e7, 200, "HIL_GPS lat (1e7 deg)")
        near(g["lon"], HOME[1] * 1e7, 300, "HIL_GPS lon (1e7 deg)")
        near(g["alt"], (HOME[2] + 5.0) * 1000, 3000, "HIL_GPS alt (mm)")
        check(g["eph"] == 30 and g["epv"] == 50, "HIL_GPS eph/epv %d/%d" % (g["eph"], g["epv"]))
        for v in ("vn", "ve", "vd"):
            near(g[v], 0, 30, "HIL_GPS %s (cm/s)" % v)
    q = find(msgs, 115)[0]
    near(q["attitude_quaternion"][0], 1.0, 1e-6, "quaternion w")
    check(q["lat"] == round(HOME[0] * 1e7) and q["lon"] == round(HOME[1] * 1e7),
          "HIL_STATE_QUATERNION lat/lon %d %d" % (q["lat"], q["lon"]))
    check(q["alt"] == round((HOME[2] + 5.0) * 1000), "HIL_STATE_QUATERNION alt (mm) %d" % q["alt"])
    near(q["zacc"], -common.G / 9.80665 * 1000, 1.0, "HIL_STATE_QUATERNION zacc (mG)")


def hover(qw, work, seconds, extra=()):
    """the peer's own controller on the truth (HIL_STATE_QUATERNION), in lockstep"""
    b = bridge(qw, work, ["--set", "scenario.duration=%g" % seconds,
                                 "--set", "scenario.stats_t0=5",
                                 "--set", "scenario.ref_offset=0,0,-6"] + list(extra))
    peer = Peer(b.port)
    ctl = common.Hover((0.0, 0.0, -6.0), FRAME_US * 1e-6)
    last_t = -1
    while True:
        msgs = peer.frame()
        if msgs is None:
            break
        s = find(msgs, 107)[0]
        check(s["time_usec"] == last_t + FRAME_US or last_t < 0, "time_usec %d after %d" % (s["time_usec"], last_t))
        last_t = s["time_usec"]
        q = find(msgs, 115)[0]
        pos = common.geodetic_to_ned(q["lat"] * 1e-7, q["lon"] * 1e-7, q["alt"] * 1e-3, HOME)
        vel = (q["vx"] / 100.0, q["vy"] / 100.0, q["vz"] / 100.0)
        rate = (q["rollspeed"], q["pitchspeed"], q["yawspeed"])
        peer.answer(ctl.update(pos, vel, q["attitude_quaternion"], rate))
    check(b.wait(120) == 0, "exit code: %s" % b.stderr())
    return b


def case_hover(qw, work):
    """the vehicle lifts off its stand (at 5 m) and holds its hover 1 m above it for 30 s in
    the paper's wind (shear, gust, Dryden turbulence from 10 s), flown by the peer"""
    b = hover(qw, work, 30)
    s = b.json("summary.json")
    check(not s["diverged"], "diverged: %s" % s)
    check(s["max_position_error_m"] < 0.5, "max position error %g m" % s["max_position_error_m"])
    for a in ("x", "y", "z"):
        check(s["position_std_m"][a] < 0.2, "position std %s %g m" % (a, s["position_std_m"][a]))
    head, rows = b.series()
    check(rows[-1][0] == 30.0 and len(rows) == 3001, "timeseries.csv: %d rows to t = %g" % (len(rows), rows[-1][0]))
    z = head.index("z_m")
    check(all(r[z] < -5.5 for r in rows if r[0] >= 5.0), "not airborne above the stand after 5 s")
    w = head.index("turb_x_mps")
    check(max(abs(r[w]) for r in rows) > 0.1, "no turbulence in the time series")
    check(b.json("sitl.json")["frames_in"] == 7500, "frames_in")


def case_second_peer(qw, work):
    """a second peer is refused (closed at once), the first flies on in lockstep"""
    b = bridge(qw, work, ["--set", "scenario.duration=1"])
    peer = Peer(b.port)
    fly_zero(peer, 10)
    s2 = connect(b.port)
    s2.settimeout(5)
    try:
        data = s2.recv(100)
    except OSError:
        data = b""
    check(data == b"", "the second peer was sent %d bytes" % len(data))
    fly_zero(peer, 240)
    check(peer.frame() is None, "no end")
    check(b.wait() == 0, "exit code %s" % b.stderr())
    j = b.json("sitl.json")
    check(j["peers_refused"] == 1 and j["frames_in"] == 250, "sitl.json %s" % j)
    check("refused a second peer" in b.stderr(), "no note of the refusal: %s" % b.stderr())


def listening_address(port, table="/proc/net/tcp"):
    with open(table) as f:
        for line in f.readlines()[1:]:
            col = line.split()
            addr, p = col[1].split(":")
            if int(p, 16) == port and (table.endswith("udp") or col[3] == "0A"):
                return addr
    return None


def case_loopback(qw, work):
    """the bridge listens on 127.0.0.1 unless --address says otherwise"""
    b = bridge(qw, work, ["--set", "sitl.wait=1"])
    check(listening_address(b.port) == "0100007F", "bound to %s" % listening_address(b.port))
    check(b.wait() == 4 and b.json("sitl.json")["end"] == "no_peer", "no_peer end: %s" % b.stderr())
    b = bridge(qw, work, ["--set", "sitl.wait=1", "--address", "0.0.0.0"])
    check(listening_address(b.port) == "00000000", "--address 0.0.0.0: %s" % listening_address(b.port))
    b.wait()


def case_silent(qw, work):
    """a peer that stops answering: the run ends after sitl.timeout, its files written"""
    b = bridge(qw, work, ["--set", "sitl.timeout=1"])
    peer = Peer(b.port)
    fly_zero(peer, 20)
    t0 = time.time()
    rc = b.wait(10)
    check(rc == 4 and time.time() - t0 < 5, "exit %d after %.1f s" % (rc, time.time() - t0))
    check(b.json("sitl.json")["end"] == "peer_silent", "end")
    check("sitl.timeout" in b.stderr(), "message: %s" % b.stderr())
    check(b.json("summary.json")["steps"] == 80, "steps in summary.json")


def case_disconnect(qw, work):
    """a peer that disconnects: the run ends with a message, its files written"""
    b = bridge(qw, work, [])
    peer = Peer(b.port)
    fly_zero(peer, 30)
    peer.s.close()
    check(b.wait(10) == 4, "exit code")
    check(b.json("sitl.json")["end"] == "peer_closed", "end")
    check("closed the connection" in b.stderr(), "message: %s" % b.stderr())
    head, rows = b.series()
    check(rows[-1][0] == 0.12, "the time series ends at %g s" % rows[-1][0])


def bad_input(qw, work, raw_of, counter, n=50, expect=1):
    """n frames answered each with raw_of(k) before a valid answer: counted, lockstep kept"""
    b = bridge(qw, work, ["--set", "scenario.duration=%g" % (n * FRAME_US * 1e-6),
                                 "--set", "sitl.timeout=3"])
    peer = Peer(b.port)
    for k in range(n):
        if peer.frame() is None:
            raise Fail("the bridge closed at frame %d: %s" % (k, b.stderr()))
        peer.answer([0.0] * 4, raw=raw_of(k))
    check(peer.frame() is None, "no end")
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    j = b.json("sitl.json")
    check(j[counter] == expect * n, "sitl.json %s = %d, expected %d (%s)" % (counter, j[counter], expect * n, j))
    check(j["frames_in"] == n, "frames_in %d" % j["frames_in"])
    return b, j


def case_garbage(qw, work):
    """bytes that are no frame before each answer (frame starts 0xFD and 0xFE among them)"""
    junk = bytearray((37 * i + 11) % 256 for i in range(64))
    junk[5] = junk[50] = 0xFD
    junk[30] = 0xFE
    junk = bytes(junk)
    bad_input(qw, work, lambda k: junk, "garbage_bytes", expect=64)


def case_bad_crc(qw, work):
    f = bytearray(mav.frame(93, mav.pack(93, {"controls": [0.5] * 16}), 7))
    f[-1] ^= 0x5A
    b, j = bad_input(qw, work, lambda k: bytes(f), "bad_crc")
    check(j["truncated"] == 0, "bad_crc counted as truncated")


def case_truncated(qw, work):
    f = mav.frame(93, mav.pack(93, {"controls": [0.5] * 16, "time_usec": 123}), 7)
    b, j = bad_input(qw, work, lambda k: f[:30], "truncated")
    check(j["bad_crc"] == 0, "truncated counted as bad_crc")


def case_unknown_id(qw, work):
    hdr = struct.pack("<BBBBBBB", 0xFD, 3, 0, 0, 7, 1, 1) + struct.pack("<I", 9999)[:3]
    raw = hdr + b"\x01\x02\x03"
    raw += struct.pack("<H", mav.x25(bytes([0]), mav.x25(raw[1:])))
    bad_input(qw, work, lambda k: raw, "unknown_id")


def case_bad_values(qw, work):
    """NaN and out-of-range outputs: counted, clamped or held; no crash"""
    b = bridge(qw, work, ["--set", "scenario.duration=0.2"])
    peer = Peer(b.port)
    values = ([float("nan")] * 4, [1.5, -0.2, 0.3, 2.0], [float("inf"), 0.1, 0.1, 0.1])
    n = 0
    while peer.frame() is not None:
        peer.answer(values[n % 3])
        n += 1
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    j = b.json("sitl.json")
    check(n == 50 and j["bad_values"] == 4 * 17 + 3 * 17 + 1 * 16, "bad_values %d after %d frames" % (j["bad_values"], n))
    check("out of range or not finite" in b.stderr(), "not reported: %s" % b.stderr())


def drain(peer):
    """the frames waiting in the socket, without blocking"""
    peer.s.setblocking(False)
    try:
        while True:
            data = peer.s.recv(65536)
            if not data:
                break
            peer.rd.feed(data)
    except BlockingIOError:
        pass
    peer.s.setblocking(True)
    peer.pending.extend(peer.rd.frames())
    return [m["msg"] for m in peer.pending if m["id"] == 107]


def case_boot(qw, work):
    """sitl.boot realtime (the default, for PX4's boot): until the first answer the frames
    come at real time without waiting; from the first answer on, one frame per answer"""
    b = Bridge(qw, "px4", work, ["--set", "scenario.duration=3", "--set", "sitl.timeout=5"])
    peer = Peer(b.port)
    t0 = time.time()
    time.sleep(0.5)
    sensors = drain(peer)
    wall = time.time() - t0
    t_sim = sensors[-1]["time_usec"] * 1e-6 if sensors else -1
    check(abs(t_sim - wall) < 0.25, "before the first answer: %.3f s simulated in %.3f s of wall "
          "time (real time expected)" % (t_sim, wall))
    # the first answer locks: the frames sent until it arrived are dropped (PX4 reads every
    # frame as it comes), then each answer brings exactly one frame, the next
    peer.answer([0.0] * 4)
    time.sleep(0.3)
    peer.pending = []
    last = drain(peer)[-1]["time_usec"]
    peer.pending = []
    for k in range(200):
        peer.answer([0.0] * 4)
        s = find(peer.frame(), 107)[0]
        check(s["time_usec"] == last + FRAME_US, "after the lock: %d after %d" % (s["time_usec"], last))
        last = s["time_usec"]
    time.sleep(0.3)
    check(drain(peer) == [], "frames sent without an answer in lockstep")
    peer.s.close()
    check(b.wait() == 4, "exit code")


def case_node_mavlink(qw, work):
    """an independent MAVLink implementation plays PX4 (tests/sitl/node/px4_peer.js over the
    npm package node-mavlink): every frame parses with a valid checksum, the fields, units
    and frames hold, and its own hover controller holds the vehicle for 30 s in the paper's
    wind. Skipped (77) without node or without the package (scripts/install-deps.sh)"""
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "node")
    node = shutil.which("node") or shutil.which("nodejs")
    if not node or not os.path.isdir(os.path.join(here, "node_modules", "node-mavlink")):
        print("skip: node or node-mavlink missing (npm ci --prefix tests/sitl/node)")
        sys.exit(77)
    b = bridge(qw, work, ["--set", "scenario.duration=30", "--set", "scenario.stats_t0=5",
                          "--set", "scenario.ref_offset=0,0,-6"])
    r = subprocess.run([node, os.path.join(here, "px4_peer.js"), str(b.port), "30"],
                       capture_output=True, text=True, timeout=120)
    check(b.wait(120) == 0, "bridge exit code: %s" % b.stderr())
    check(r.returncode == 0, "node-mavlink's peer: %s %s" % (r.stdout, r.stderr))
    seen = json.loads(r.stdout.strip().splitlines()[-1])
    check(seen["frames"] == 7500 and seen["valid"] == 7500 * 2 + 300 + 30, "node saw %s" % seen)
    s = b.json("summary.json")
    check(not s["diverged"] and s["max_position_error_m"] < 0.5, "summary %s" % s)


CASES = {name[5:]: f for name, f in list(globals().items()) if name.startswith("case_")}

if __name__ == "__main__":
    common.main(CASES)
