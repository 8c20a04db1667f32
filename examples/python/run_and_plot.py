"""One run of the paper's hover in a stronger shear, its statistics, and a figure.

    python3 examples/python/run_and_plot.py [out.png]

The figure needs matplotlib (python3-matplotlib); without it the time series is written
as CSV beside (the columns of timeseries.csv).
"""
import sys

import numpy as np

import quadwind as qw

m = qw.Model.hover(case="both")
m["wind.shear.v_ref"] = 8.0          # m/s at 6.096 m
m["wind.shear.azimuth"] = 90.0       # degrees: the air moves east
m["scenario.log_rate"] = 100.0       # rows per second
run = qw.Sim(m).run(seed=1)

s = run.summary
print(f"{s['scenario']}, case {s['case']}, seed {s['seed']}: position std "
      f"x {s['position_std_m']['x']:.4f} y {s['position_std_m']['y']:.4f} "
      f"z {s['position_std_m']['z']:.5f} m, pitch std {s['attitude_std_deg']['pitch']:.3f} deg")

out = sys.argv[1] if len(sys.argv) > 1 else "run.png"
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    csv = out.rsplit(".", 1)[0] + ".csv"
    np.savetxt(csv, run.data, delimiter=",", header=",".join(run.names), comments="", fmt="%.17g")
    print(f"matplotlib not installed: time series in {csv}")
    sys.exit(0)

t = run["t_s"]
fig, ax = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
for c in ("x_m", "y_m"):
    ax[0].plot(t, run[c], label=c)
ax[0].set_ylabel("position, m")
ax[0].legend()
for c in ("roll_deg", "pitch_deg"):
    ax[1].plot(t, run[c], label=c)
ax[1].set_ylabel("attitude, deg")
ax[1].legend()
for c in ("wind_x_mps", "wind_y_mps", "wind_z_mps"):
    ax[2].plot(t, run[c], label=c)
ax[2].set_ylabel("wind, m/s")
ax[2].set_xlabel("t, s")
ax[2].legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"figure in {out}")
