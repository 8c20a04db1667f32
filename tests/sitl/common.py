"""What the tests' peers share: the bridge as a user starts it (a subprocess on a free
loopback port), its files, and the checks."""

import json
import math
import os
import shutil
import socket
import subprocess
import sys
import threading
import time

G = 9.81  # env.gravity of the paper's model


class Fail(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Fail(what)


def near(a, b, tol, what):
    if not abs(a - b) <= tol:
        raise Fail("%s: %r, expected %r within %r" % (what, a, b, tol))


def free_port(kind):
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


class Bridge:
    """quadwind sitl PROTO as a subprocess; stderr kept, the 'listening' line awaited"""

    def __init__(self, qw, proto, work, args=(), kind=socket.SOCK_STREAM, port=None):
        self.out = os.path.join(work, "run")
        shutil.rmtree(self.out, ignore_errors=True)
        for attempt in range(5):
            self.port = port or free_port(kind)
            cmd = [qw, "sitl", proto, "--port", str(self.port), "--out", self.out,
                   "--set", "scenario.stats_t0=0"] + list(args)
            self.p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True)
            self.err = []
            line = self.p.stderr.readline()
            self.err.append(line)
            if "listening on" in line:
                break
            self.p.wait()
            if "cannot bind" not in line or port:
                raise Fail("the bridge did not start: %s%s" % (line, self.p.stderr.read()))
        self.t = threading.Thread(target=self._drain, daemon=True)
        self.t.start()

    def _drain(self):
        for line in self.p.stderr:
            self.err.append(line)

    def wait(self, timeout=60):
        try:
            rc = self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            raise Fail("the bridge did not end within %g s" % timeout)
        self.t.join(5)
        self.stdout = self.p.stdout.read()
        return rc

    def stderr(self):
        return "".join(self.err)

    def json(self, name):
        with open(os.path.join(self.out, name)) as f:
            return json.load(f)

    def series(self):
        with open(os.path.join(self.out, "timeseries.csv")) as f:
            head = f.readline().strip().split(",")
            rows = [list(map(float, l.split(","))) for l in f if l.strip()]
        return head, rows

    def kill(self):
        if self.p.poll() is None:
            self.p.kill()
            self.p.wait()


def geodetic_to_ned(lat, lon, alt, home):
    """the bridge's documented local tangent plane (docs/sitl.md, "Units"), inverted"""
    a, e2 = 6378137.0, 6.69437999014e-3
    phi = math.radians(home[0])
    w = math.sqrt(1 - e2 * math.sin(phi) ** 2)
    rn = a * (1 - e2) / w ** 3 + home[2]
    re = a / w + home[2]
    return (math.radians(lat - home[0]) * rn, math.radians(lon - home[1]) * re * math.cos(phi),
            home[2] - alt)


def isa_pressure(alt):
    return 101325.0 * (1 - 0.0065 * alt / 288.15) ** 5.255877


def quat_to_euler(q):
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


class Hover:
    """a hover controller of the peer's own: position PID to tilt and thrust, attitude PD to
    moments, the paper's plus quad (vehicles/paper.cfg) allocated in the firmware's motor
    order of ArduPilot's quad plus-reversed frame (outputs: right, left, front, back), the
    command u = omega / omega_max (sitl.motor_curve = speed)"""

    M, ARM, CT, CQ, WMAX = 1.45, 0.225, 8.517e-6, 2.026e-7, 914.0
    J = (0.041, 0.041, 0.043)

    def __init__(self, target, dt):
        self.target, self.dt, self.i = target, dt, [0.0, 0.0, 0.0]

    def update(self, pos, vel, q, rate):
        acc = []
        for k in range(3):
            e = self.target[k] - pos[k]
            self.i[k] = max(-2.0, min(2.0, self.i[k] + e * self.dt))
            acc.append(2.0 * e + 0.8 * self.i[k] - 2.8 * vel[k])
        roll, pitch, yaw = quat_to_euler(q)
        cy, sy = math.cos(yaw), math.sin(yaw)
        fwd, right = cy * acc[0] + sy * acc[1], -sy * acc[0] + cy * acc[1]
        pitch_c = max(-0.5, min(0.5, math.atan2(-fwd, G)))
        roll_c = max(-0.5, min(0.5, math.atan2(right, G)))
        tilt = max(0.5, math.cos(roll) * math.cos(pitch))
        thrust = self.M * (G - acc[2]) / tilt
        kp, kd = (150.0, 150.0, 20.0), (22.0, 22.0, 8.0)
        err = (roll_c - roll, pitch_c - pitch, math.remainder(-yaw, 2 * math.pi))
        mom = [self.J[k] * (kp[k] * err[k] - kd[k] * rate[k]) for k in range(3)]
        # plus frame: roll from left/right, pitch from front/back, yaw from the spins (front
        # and back turn counter-clockwise: their reaction turns the body clockwise, +yaw)
        k = self.CQ / self.CT
        t4 = thrust / 4
        front = t4 + mom[1] / (2 * self.ARM) + mom[2] / (4 * k)
        back = t4 - mom[1] / (2 * self.ARM) + mom[2] / (4 * k)
        left = t4 + mom[0] / (2 * self.ARM) - mom[2] / (4 * k)
        right = t4 - mom[0] / (2 * self.ARM) - mom[2] / (4 * k)
        u = []
        for t in (right, left, front, back):
            w = math.sqrt(max(t, 0.0) / self.CT)
            u.append(max(0.0, min(1.0, w / self.WMAX)))
        return u


def main(cases):
    """run the case named by argv[3]: argv[1] the quadwind program, argv[2] a work folder"""
    qw, work, name = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    try:
        cases[name](qw, work)
    except (Fail, ValueError, OSError) as e:
        print("FAIL: %s: %s: %s" % (name, type(e).__name__, e))
        sys.exit(1)
    print("ok: %s" % name)
