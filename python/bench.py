"""Speed of the Python package beside the C library (figures for docs/performance.md).

    .venv/bin/python python/bench.py [--vehicles 1000] [--duration 60] [--threads N] [--no-c]

1. Batched from Python: N vehicles of the paper's hover (60 s, dt 1 ms, all wind and aero
   on) flown by Batch.run() on 1 and on N threads, vehicle-steps per second, beside the C
   campaign (build/quadwind-bench --campaign: the same 1000 runs through `quadwind sweep`'s
   engine) measured in the same invocation.
2. Batched with a Python action array every step (Batch.step(actions, level)).
3. One vehicle with a Python action every step (Sim.act on a preallocated array), one
   vehicle with a Python controller callback, one vehicle stepped by C alone (Sim.step(n)),
   and the environment's step; the call overhead is the difference per step.
"""
import argparse
import os
import re
import subprocess
import sys
import time

import numpy as np

# the installed package, not the source folder beside this script
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import quadwind as qw  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# CPU seconds of this process (every thread): on a shared machine other processes' load
# changes the wall time, much less the CPU time a step takes. Both are printed.
clock = time.process_time


def best(f, reps):
    """The shortest (CPU, wall) time of reps calls of f (the least disturbed)."""
    t = []
    for _ in range(reps):
        c0, w0 = clock(), time.perf_counter()
        f()
        t.append((clock() - c0, time.perf_counter() - w0))
    return min(t)


def batched(n, duration, threads, reps):
    m = qw.Model.hover()
    m["scenario.duration"] = duration
    m["scenario.log_rate"] = 0
    b = qw.Batch(m, n, seeds=1, threads=threads)

    def go():
        b.reset()
        b.run()

    c, w = best(go, reps)
    steps = int(b.steps.sum())
    return steps / c, steps / w, w, int((b.code != 0).sum())


def batched_actions(n, threads, steps=2000):
    m = qw.Model.hover()
    b = qw.Batch(m, n, seeds=1, threads=threads)
    act = np.zeros((n, 4))
    act[:, 0] = m["vehicle.mass"] * m["env.gravity"]
    t0 = clock()
    for _ in range(steps):
        b.step(act, level="attitude")
    return n * steps / (clock() - t0)


def c_campaign(build):
    exe = os.path.join(build, "quadwind-bench")
    if not os.access(exe, os.X_OK):
        return None
    out = subprocess.run([exe, "--campaign"], capture_output=True, text=True, check=True).stdout
    rates = {int(k): float(v) for k, v in
             re.findall(r"campaign_steps_per_cpu_second_(\d+)_threads?: (\d+)", out)}
    wall = {int(k): float(v) for k, v in
            re.findall(r"campaign_steps_per_second_(\d+)_threads?: (\d+)", out)}
    return rates, wall, out


def one_vehicle(steps=300000):
    m = qw.Model.hover()
    m["scenario.duration"] = 400
    sim = qw.Sim(m, seed=1)
    sim.level = "position"
    lv, v = sim.control_builtin()
    a = np.ascontiguousarray(v)  # the preallocated action
    act = sim.act
    t0 = clock()
    for _ in range(steps):
        act(a)
    r_act = steps / (clock() - t0)

    sim.reset(1)
    t0 = clock()
    sim.step(steps)
    r_c = steps / (clock() - t0)

    sim.reset(1)
    t0 = clock()
    for _ in range(steps):
        sim.step()
    r_step = steps / (clock() - t0)

    def ctrl(s, t):
        return a

    sim.reset(1)
    t0 = clock()
    sim.step(steps, controller=ctrl)
    r_cb = steps / (clock() - t0)

    from quadwind.env import HoverEnv
    env = HoverEnv(level="position", max_time=400.0)
    env.reset(seed=1)
    k = steps // 3
    t0 = clock()
    for _ in range(k):
        env.step(a)
    r_env = k / (clock() - t0)
    return r_act, r_c, r_step, r_cb, r_env


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vehicles", type=int, default=1000)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--no-c", action="store_true", help="skip the C campaign")
    a = ap.parse_args()

    print(f"quadwind {qw.__version__}, python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"{os.cpu_count()} cpus, load {os.getloadavg()[0]:.2f}")
    print("vehicle-steps per CPU second (wall-clock rate in brackets)")
    r1, q1, w1, d1 = batched(a.vehicles, a.duration, 1, a.reps)
    rn, qn, wn, dn = batched(a.vehicles, a.duration, a.threads, a.reps)
    print(f"python_batch_1_thread: {r1:.0f} ({q1:.0f}; {a.vehicles} x {a.duration:g} s "
          f"in {w1:.2f} s, {d1} diverged)")
    print(f"python_batch_{a.threads}_threads: {rn:.0f} ({qn:.0f}; in {wn:.2f} s)")
    if not a.no_c:
        c = c_campaign(a.build)
        if c is None:
            print("c_campaign: build/quadwind-bench not built")
        else:
            rates, wall, _ = c
            for t, r in sorted(rates.items()):
                py = r1 if t == 1 else rn if t == a.threads else None
                ratio = f"  python/C {py / r:.3f}" if py else ""
                print(f"c_campaign_{t}_thread{'s' if t > 1 else ''}: {r:.0f} ({wall.get(t, 0):.0f}){ratio}")
    ra1 = batched_actions(a.vehicles, 1)
    ran = batched_actions(a.vehicles, a.threads)
    print(f"python_batch_actions_every_step_1_thread: {ra1:.0f}")
    print(f"python_batch_actions_every_step_{a.threads}_threads: {ran:.0f}")
    r_act, r_c, r_step, r_cb, r_env = one_vehicle()
    print(f"one_vehicle_python_action_every_step (Sim.act): {r_act:.0f} steps/s")
    print(f"one_vehicle_python_step_call (Sim.step()): {r_step:.0f} steps/s")
    print(f"one_vehicle_python_controller_callback: {r_cb:.0f} steps/s")
    print(f"one_vehicle_env_step (HoverEnv.step): {r_env:.0f} steps/s")
    print(f"one_vehicle_in_c (Sim.step(n)): {r_c:.0f} steps/s")
    print(f"python_call_overhead_per_step_us (act - C): {1e6 / r_act - 1e6 / r_c:.3f}")


if __name__ == "__main__":
    main()
