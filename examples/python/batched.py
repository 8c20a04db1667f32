"""A batched rollout: 256 vehicles in turbulence stepped in C on every core, a policy in
numpy giving an (n, 4) attitude action every controller instant, vehicles that end reset
by mask (the vectorised environment does the same: quadwind.env.VecQuadwindEnv).

    python3 examples/python/batched.py
"""
import os
import time

import numpy as np

import quadwind as qw

n = 256
m = qw.Model.hover()
m["wind.turbulence.model"] = "von-karman"
m["wind.turbulence.t_start"] = 0.0
m["scenario.duration"] = 10.0
m["scenario.stats_t0"] = 2.0
b = qw.Batch(m, n, seeds=100, threads=os.cpu_count() or 1)
mass, g = m["vehicle.mass"], m["env.gravity"]

gains = np.linspace(0.5, 2.0, n)  # a different policy gain per vehicle
act = np.zeros((n, 4))
t0 = time.perf_counter()
steps, ended = 0, 0
while steps < 8000:
    e = b.obs[:, 0:3]                 # position error, earth NED (read-only, no copy)
    v = b.obs[:, 3:6]
    act[:, 0] = mass * g * (1 + 0.4 * e[:, 2] + 0.3 * v[:, 2])
    act[:, 1] = np.clip(-gains * (0.15 * e[:, 1] + 0.25 * v[:, 1]), -0.3, 0.3)  # roll
    act[:, 2] = np.clip(gains * (0.15 * e[:, 0] + 0.25 * v[:, 0]), -0.3, 0.3)  # pitch
    b.step(act, level="attitude")
    steps += 1
    if b.ended.any():
        ended += int(b.ended.sum())
        b.reset(mask=b.ended.copy(), seeds=np.arange(n, dtype=np.uint64) + 1000 + steps)
wall = time.perf_counter() - t0
print(f"{n} vehicles x {steps} steps in {wall:.2f} s: {n * steps / wall:.0f} vehicle-steps/s, "
      f"{ended} episodes ended")
err = np.linalg.norm(b.obs[:, 0:3], axis=1)
print(f"position error now: median {np.median(err):.3f} m, worst {err.max():.3f} m")
