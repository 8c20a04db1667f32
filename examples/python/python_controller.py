"""Your controller in Python: called at the controller's instants (controller.frequency)
with the sim (what it senses: sim.sensed_pos, sim.sensed_vel, sim.sensed_euler,
sim.sensed_rate, the reference sim.ref_pos, sim.ref_vel) and the time; it returns a
command at its level, closed to rotor speeds by the built-in loops below it.

Here: a PD position loop written in Python that gives an attitude command (thrust, roll,
pitch, yaw), flown beside the built-in cascade.

    python3 examples/python/python_controller.py
"""
import math

import numpy as np

import quadwind as qw

m = qw.Model.hover()
m["controller.frequency"] = 250.0  # Hz: the Python controller runs every 4th step
mass, g = m["vehicle.mass"], m["env.gravity"]


class PDAttitude:
    level = "attitude"  # what update() returns: [thrust N, roll rad, pitch rad, yaw rad]

    def __init__(self, kp=1.2, kd=1.6, kz=4.0, kvz=3.0, tilt=math.radians(20)):
        self.kp, self.kd, self.kz, self.kvz, self.tilt = kp, kd, kz, kvz, tilt

    def update(self, sim, t):
        e = sim.ref_pos - sim.sensed_pos       # earth NED, m
        de = sim.ref_vel - sim.sensed_vel
        a = self.kp * e + self.kd * de         # wanted acceleration, north and east
        yaw = sim.sensed_euler[2]
        c, s = math.cos(yaw), math.sin(yaw)
        fwd, right = c * a[0] + s * a[1], -s * a[0] + c * a[1]
        pitch = float(np.clip(-math.atan2(fwd, g), -self.tilt, self.tilt))
        roll = float(np.clip(math.atan2(right, g), -self.tilt, self.tilt))
        az = self.kz * e[2] + self.kvz * de[2]  # down
        thrust = mass * (g - az) / (math.cos(roll) * math.cos(pitch))
        return [thrust, roll, pitch, 0.0]


sim = qw.Sim(m)
mine = sim.run(seed=1, controller=PDAttitude())
builtin = sim.run(seed=1)
for name, r in (("python PD", mine), ("built-in cascade", builtin)):
    s = r.summary
    print(f"{name:18s} diverged {s['diverged']!s:5s} position std x {s['position_std_m']['x']:.4f} "
          f"y {s['position_std_m']['y']:.4f} z {s['position_std_m']['z']:.4f} m")

# the built-in cascade through the same interface: bit for bit the built-in run
same = sim.run(seed=1, controller=lambda s, t: s.control_builtin())
print("built-in cascade through Python == built-in:", np.array_equal(same.data, builtin.data))
