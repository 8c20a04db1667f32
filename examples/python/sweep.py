"""A campaign from Python: shear speed x aero case, 4 seeds each, on every core; the runs
table as a pandas DataFrame (or a dict of numpy arrays without pandas).

    python3 examples/python/sweep.py
"""
import os

import numpy as np

import quadwind as qw

base = qw.Model.hover()
grid = {"wind.shear.v_ref": [2.0, 5.0, 8.0], "aero.case": ["none", "both"]}
table = qw.sweep(base, grid, seeds=range(1, 5), threads=os.cpu_count() or 1)

try:
    import pandas  # noqa: F401
    print(table.groupby(["wind.shear.v_ref", "aero.case"])["position_std_m.x"].mean())
except ImportError:
    for v in grid["wind.shear.v_ref"]:
        for c in grid["aero.case"]:
            sel = (table["wind.shear.v_ref"] == v) & (table["aero.case"] == c)
            print(v, c, np.mean(table["position_std_m"][sel, 0]))
