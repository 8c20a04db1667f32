"""quadwind sitl ardupilot against a peer of the tests' own (socket, struct, json), on the
loopback: the servo packet in, the JSON line out (fields, units, frames), the reply to the
sender, a frame-count reset, a missed reply, a hover in the paper's wind, and each bad
input. Run: test_ardupilot.py QUADWIND WORK CASE."""

import json
import math
import os
import socket
import subprocess
import struct
import time

import common
from common import Bridge, Fail, check, near

MAGIC16, MAGIC32 = 18458, 29569


class Peer:
    """ArduPilot's side: a servo packet out, the JSON line back"""

    def __init__(self, port, rate=1000):
        self.port, self.rate, self.count = port, rate, 0
        self.s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.s.bind(("127.0.0.1", 0))
        self.s.settimeout(5)

    def packet(self, pwm, count=None, magic=MAGIC16, channels=16):
        if count is None:
            self.count += 1
            count = self.count
        pwm = list(pwm) + [0] * (channels - len(pwm))
        return struct.pack("<HHI%dH" % channels, magic, self.rate, count, *pwm)

    def send(self, data):
        self.s.sendto(data, ("127.0.0.1", self.port))

    def reply(self, timeout=5):
        self.s.settimeout(timeout)
        try:
            data, addr = self.s.recvfrom(4096)
        except socket.timeout:
            return None
        check(addr[1] == self.port, "a reply from port %d" % addr[1])
        text = data.decode()
        check(text.startswith("\n{") and text.endswith("}\n"), "not one JSON line between newlines: %r" % text)
        return json.loads(text)

    def step(self, pwm, **kw):
        self.send(self.packet(pwm, **kw))
        r = self.reply()
        if r is None:
            raise Fail("no reply to frame %d" % self.count)
        return r


def at_rest(j, t):
    """on the stand at 5 m, level, nose north, the true state (sensors off)"""
    near(j["timestamp"], t, 1e-9, "timestamp (s)")
    for k in range(3):
        near(j["imu"]["gyro"][k], 0.0, 1e-9, "gyro")
    near(j["imu"]["accel_body"][2], -common.G, 1e-6, "accel_body z (FRD: -g at rest)")
    near(j["imu"]["accel_body"][0], 0.0, 1e-6, "accel_body x")
    check(j["position"] == [0, 0, -5] and j["velocity"] == [0, 0, 0], "position/velocity %s %s" % (j["position"], j["velocity"]))
    check(j["quaternion"] == [1, 0, 0, 0], "quaternion %s" % j["quaternion"])


def case_frames(qw, work):
    """the fields, units and frames of each reply; the time by the frame; 32 channels too"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.5"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    for k in range(1, 201):
        j = p.step([1000] * 4)
        check(set(j) == {"timestamp", "imu", "position", "velocity", "quaternion"}, "fields %s" % list(j))
        check(set(j["imu"]) == {"gyro", "accel_body"}, "imu fields")
        at_rest(j, k * 0.001)
    p.rate = 250  # a frame of 4 ms is 4 steps
    for k in range(1, 76):
        j = p.step([1000] * 4, magic=MAGIC32, channels=32)
        at_rest(j, 0.2 + k * 0.004)
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    j = b.json("sitl.json")
    check(j["frames_in"] == 275 and j["frames_out"] == 275 and j["bad_packets"] == 0, "sitl.json %s" % j)
    check(j["frame"] == "quad_plus_rev" and j["motor_order"] == [2, 4, 1, 3], "motor map %s" % j)
    check(b.json("summary.json")["steps"] == 500, "steps")


def case_reset(qw, work):
    """the frame count going back is a restarted firmware: the run starts over"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.2"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    up = [1800] * 4  # above the weight: the vehicle lifts off
    for k in range(150):
        j = p.step(up)
    check(j["position"][2] < -5.01, "not climbing: %s" % j["position"])
    p.count = 0
    j = p.step([1000] * 4)
    at_rest(j, 0.001)
    for k in range(199):
        j = p.step([1000] * 4)
    at_rest(j, 0.2)
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    check("the firmware restarted" in b.stderr(), "no note: %s" % b.stderr())
    j = b.json("sitl.json")
    check(j["resets"] == 1 and j["frames_in"] == 350, "sitl.json %s" % j)
    head, rows = b.series()
    check(len(rows) == 21 and rows[0][0] == 0.0 and rows[-1][0] == 0.2,
          "timeseries.csv not restarted: %d rows, %g .. %g" % (len(rows), rows[0][0], rows[-1][0]))


def case_missed(qw, work):
    """a repeated frame count (ArduPilot's resend after a missed reply): the last reply
    again, nothing flown"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.05"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    for k in range(10):
        j = p.step([1500] * 4)
    again = p.step([1500] * 4, count=p.count)
    check(again == j, "the resent reply differs: %s / %s" % (again, j))
    j2 = p.step([1500] * 4)
    near(j2["timestamp"], 0.011, 1e-9, "the next frame's time")
    for k in range(39):
        p.step([1500] * 4)
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    j = b.json("sitl.json")
    check(j["replies_resent"] == 1 and j["frames_in"] == 50, "sitl.json %s" % j)


def case_lost(qw, work):
    """frame counts skipped: counted, flown on"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.02"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    for k in range(10):
        p.step([1000] * 4)
    p.count += 5
    for k in range(10):
        p.step([1000] * 4)
    check(b.wait() == 0, "exit code")
    check(b.json("sitl.json")["frames_lost"] == 5, "frames_lost")


def bad_packet(qw, work, data):
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.01"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    p.step([1000] * 4)
    for k in range(7):
        p.send(data)
        check(p.reply(0.3) is None, "a reply to a bad packet")
    for k in range(9):
        p.step([1000] * 4)
    check(b.wait() == 0, "exit code: %s" % b.stderr())
    j = b.json("sitl.json")
    check(j["bad_packets"] == 7 and j["frames_in"] == 10, "sitl.json %s" % j)
    check("packets of a wrong magic or length" in b.stderr(), "not reported: %s" % b.stderr())


def case_bad_magic(qw, work):
    bad_packet(qw, work, struct.pack("<HHI16H", 12345, 1000, 99, *([1500] * 16)))


def case_bad_length(qw, work):
    bad_packet(qw, work, struct.pack("<HHI16H", MAGIC16, 1000, 99, *([1500] * 16))[:-2])


def case_garbage(qw, work):
    bad_packet(qw, work, bytes(range(256)))


def case_bad_values(qw, work):
    """PWM out of [sitl.pwm]: counted and clamped; 0 (an output not driven) is a stopped rotor"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.01"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    for k in range(10):
        p.step([2500, 500, 0, 1500] + [65535] * 12)
    check(b.wait() == 0, "exit code")
    check(b.json("sitl.json")["bad_values"] == 20, "bad_values %d" % b.json("sitl.json")["bad_values"])


def case_second_peer(qw, work):
    """packets from a second sender while the first flies are refused, not answered"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=0.02"], kind=socket.SOCK_DGRAM)
    p, q = Peer(b.port), Peer(b.port)
    for k in range(10):
        p.step([1000] * 4)
        q.send(q.packet([2000] * 4))
        check(q.reply(0.05) is None, "the second peer was answered")
    for k in range(10):
        p.step([1000] * 4)
    check(b.wait() == 0, "exit code")
    j = b.json("sitl.json")
    check(j["peers_refused"] == 10 and j["frames_in"] == 20, "sitl.json %s" % j)
    check(b.stderr().count("refused a second peer") == 1, "one note per sender: %s" % b.stderr())


def case_silent(qw, work):
    b = Bridge(qw, "ardupilot", work, ["--set", "sitl.timeout=1"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port)
    for k in range(10):
        p.step([1000] * 4)
    check(b.wait(10) == 4, "exit code")
    check(b.json("sitl.json")["end"] == "peer_silent", "end")
    check("sitl.timeout" in b.stderr(), "message: %s" % b.stderr())


def case_loopback(qw, work):
    b = Bridge(qw, "ardupilot", work, ["--set", "sitl.wait=0.5"], kind=socket.SOCK_DGRAM)
    import test_px4
    check(test_px4.listening_address(b.port, "/proc/net/udp") == "0100007F", "not on 127.0.0.1")
    check(b.wait() == 4 and b.json("sitl.json")["end"] == "no_peer", "no_peer")


def case_hover(qw, work):
    """the peer's controller on the JSON state holds a hover 1 m above the stand for 30 s in
    the paper's wind, 250 frames a second"""
    b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=30", "--set", "scenario.stats_t0=5",
                                       "--set", "scenario.ref_offset=0,0,-6"], kind=socket.SOCK_DGRAM)
    p = Peer(b.port, rate=250)
    ctl = common.Hover((0.0, 0.0, -6.0), 0.004)
    j = p.step([1000] * 4)
    for k in range(7499):
        u = ctl.update(j["position"], j["velocity"], j["quaternion"], j["imu"]["gyro"])
        j = p.step([int(round(1000 + 1000 * x)) for x in u])
    check(b.wait(60) == 0, "exit code: %s" % b.stderr())
    s = b.json("summary.json")
    check(not s["diverged"] and s["max_position_error_m"] < 0.5, "summary %s" % s)
    head, rows = b.series()
    z = head.index("z_m")
    check(all(r[z] < -5.5 for r in rows if r[0] >= 5.0), "not airborne above the stand")
    # the folder is a run folder: the report and the viewer's replay
    r = subprocess.run([qw, "plot", b.out], capture_output=True, text=True)
    check(r.returncode == 0, "quadwind plot: %s" % r.stderr)
    page = os.path.join(b.out, "viewer.html")
    check(os.path.getsize(page) > 100000 and os.path.exists(os.path.join(b.out, "report.html")),
          "no viewer.html or report.html")


def case_winds(qw, work):
    """every wind of the simulator flies in the bridge: MIL Dryden and von Karman
    turbulence (MIL parameters, moderate), a power-law shear, a second gust"""
    winds = [["--set", "wind.turbulence.model=dryden-mil-f-8785c"],
             ["--set", "wind.turbulence.model=von-karman", "--set", "wind.shear.profile=power",
              "--set", "wind.gust2.enabled=true", "--set", "wind.gust2.t_start=4"]]
    for extra in winds:
        b = Bridge(qw, "ardupilot", work, ["--set", "scenario.duration=10", "--set", "scenario.stats_t0=3",
                                           "--set", "scenario.ref_offset=0,0,-6",
                                           "--set", "wind.turbulence.params=mil",
                                           "--set", "wind.turbulence.severity=moderate",
                                           "--set", "wind.turbulence.t_start=3",
                                           "--set", "wind.shear.t_start=3",
                                           "--set", "wind.gust.t_start=3"] + extra,
                   kind=socket.SOCK_DGRAM)
        p = Peer(b.port, rate=250)
        ctl = common.Hover((0.0, 0.0, -6.0), 0.004)
        j = p.step([1000] * 4)
        for k in range(2499):
            u = ctl.update(j["position"], j["velocity"], j["quaternion"], j["imu"]["gyro"])
            j = p.step([int(round(1000 + 1000 * x)) for x in u])
        check(b.wait(60) == 0, "exit code %s: %s" % (extra, b.stderr()))
        s = b.json("summary.json")
        check(not s["diverged"] and s["max_position_error_m"] < 1.0, "%s: summary %s" % (extra, s))
        head, rows = b.series()
        w = head.index("turb_y_mps")
        check(max(abs(r[w]) for r in rows) > 0.1, "%s: no turbulence" % extra)


CASES = {name[5:]: f for name, f in list(globals().items()) if name.startswith("case_")}

if __name__ == "__main__":
    common.main(CASES)
