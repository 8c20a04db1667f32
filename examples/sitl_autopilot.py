"""Your own code as the autopilot, through ArduPilot's JSON protocol (docs/sitl.md): a hover
controller of about sixty lines and Python's standard library flies the paper's quad in the
paper's wind, in lockstep with quadwind sitl ardupilot. The same loop is what a firmware
would run: read the state, command four PWM outputs.

    build/quadwind sitl ardupilot --port 9102 --set scenario.ref_offset=0,0,-6 &
    python3 examples/sitl_autopilot.py 9102
"""

import json
import math
import socket
import struct
import sys

PORT = int(sys.argv[1]) if len(sys.argv) > 1 else 9002
RATE = 250                      # frames a second (ArduPilot's SIM_RATE_HZ)
TARGET = (0.0, 0.0, -6.0)       # earth NED, m: 1 m above the stand
M, ARM, CT, CQ, WMAX, G = 1.45, 0.225, 8.517e-6, 2.026e-7, 914.0, 9.81  # vehicles/paper.cfg
J = (0.041, 0.041, 0.043)


def control(state, integ):
    """position PID -> tilt and thrust; attitude PD -> moments; the four PWM outputs in the
    firmware's quad plus-reversed order (right, left, front, back), u = omega / omega_max"""
    pos, vel, (w, x, y, z), rate = (state["position"], state["velocity"], state["quaternion"],
                                    state["imu"]["gyro"])
    acc = []
    for k in range(3):
        e = TARGET[k] - pos[k]
        integ[k] = max(-2.0, min(2.0, integ[k] + e / RATE))
        acc.append(2.0 * e + 0.8 * integ[k] - 2.8 * vel[k])
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    fwd = math.cos(yaw) * acc[0] + math.sin(yaw) * acc[1]
    right = -math.sin(yaw) * acc[0] + math.cos(yaw) * acc[1]
    want = (max(-0.5, min(0.5, math.atan2(right, G))), max(-0.5, min(0.5, math.atan2(-fwd, G))), 0.0)
    thrust = M * (G - acc[2]) / max(0.5, math.cos(roll) * math.cos(pitch))
    err = (want[0] - roll, want[1] - pitch, math.remainder(-yaw, 2 * math.pi))
    mom = [J[k] * ((150, 150, 20)[k] * err[k] - (22, 22, 8)[k] * rate[k]) for k in range(3)]
    t4, yw = thrust / 4, mom[2] / (4 * CQ / CT)
    thrusts = (t4 - mom[0] / (2 * ARM) - yw, t4 + mom[0] / (2 * ARM) - yw,
               t4 + mom[1] / (2 * ARM) + yw, t4 - mom[1] / (2 * ARM) + yw)
    return [int(round(1000 + 1000 * min(1.0, math.sqrt(max(t, 0.0) / CT) / WMAX))) for t in thrusts]


def main():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.settimeout(0.5)
    pwm, integ, frame, worst, tries = [1000] * 4, [0.0, 0.0, 0.0], 0, 0.0, 0
    while tries < 20:
        # the servo packet: magic 18458, frame rate, frame count, 16 PWM channels (us)
        s.sendto(struct.pack("<HHI16H", 18458, RATE, frame + 1, *(pwm + [0] * 12)), ("127.0.0.1", PORT))
        try:
            state = json.loads(s.recvfrom(4096)[0])
        except socket.timeout:
            if frame:
                break       # the bridge has ended (scenario.duration flown)
            tries += 1      # not listening yet: the same frame again, as ArduPilot does
            continue
        frame += 1
        pwm = control(state, integ)
        if state["timestamp"] > 5:
            worst = max(worst, math.dist(state["position"], TARGET))
    print("sitl_autopilot: %d frames (%.1f s), largest distance from the target after 5 s: "
          "%.3f m" % (frame, frame / RATE, worst))
    sys.exit(0 if frame and worst < 0.5 else 1)


if __name__ == "__main__":
    main()
