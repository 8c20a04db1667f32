"""quadwind: quadcopter flight in wind shear, gusts and turbulence, from Python.

The C library (libquadwind) does every step; this package binds it (docs/python.md).

    import quadwind as qw
    m = qw.Model.hover()
    m["wind.shear.v_ref"] = 8
    run = qw.Sim(m).run(seed=1)
    run["x_m"], run.summary["position_std_m"]
"""
import os

import numpy as np

from . import _core
from ._core import (DIVERGENCES, LEVELS, OBS_SIZE, divergence_code_name, divergence_name,
                    divergence_parse)

__all__ = ["Model", "Sim", "Batch", "Run", "Wind", "wind", "sweep", "params", "vehicles",
           "LEVELS", "OBS_SIZE", "DIVERGENCES", "divergence_name", "divergence_code_name",
           "divergence_parse", "STATE_NAMES", "OBS_NAMES", "__version__"]
__version__ = _core.version

_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")

STATE_NAMES = ("x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r")
OBS_NAMES = ("ex", "ey", "ez", "evx", "evy", "evz", "qw", "qx", "qy", "qz", "p", "q", "r")

try:  # optional
    import pandas as _pd
except ImportError:  # pragma: no cover
    _pd = None


def _lanes_cap():
    """The widest lane width Batch and sweep may use: QUADWIND_LANES as the quadwind program
    reads it (unset: the best the processor has; 0 or 1: none, vehicle by vehicle)."""
    return _core.lanes_parse(os.environ.get("QUADWIND_LANES"))


def params():
    """The parameter table: a list of dicts (key, type, count, unit, lo, hi, names, help)."""
    return _core.params()


def vehicles():
    """Names of the vehicle presets (vehicles/*.cfg)."""
    d = os.path.join(_DATA, "vehicles")
    return sorted(f[:-4] for f in os.listdir(d) if f.endswith(".cfg")) if os.path.isdir(d) else []


class Model(_core.Model):
    """A quadwind model: every parameter by its dotted key, as in scenario files.

    m["vehicle.mass"] -> 1.45; m["wind.shear.v_ref"] = 8. Units are the files' (degrees for
    angles); an unknown key raises KeyError, a bad value ValueError (with the library's
    message). Sim, Batch and wind() fly a compiled copy: later changes do not reach them.
    """

    @classmethod
    def hover(cls, case=None):
        """The paper's point hover (the defaults); case: aero case."""
        m = cls()
        if case is not None:
            m.aero_case = case
        return m

    @classmethod
    def track(cls, case=None):
        """The paper's trajectory tracking scenario."""
        m = cls()
        m._set_track()
        if case is not None:
            m.aero_case = case
        return m

    @classmethod
    def from_file(cls, path, preset="hover"):
        """A scenario file loaded over the paper's hover (or track) preset, as quadwind run."""
        m = cls.track() if preset == "track" else cls.hover() if preset == "hover" else None
        if m is None:
            raise ValueError(f"preset '{preset}': expected hover or track")
        m.load(path)
        return m

    @classmethod
    def from_string(cls, text, preset="hover"):
        m = cls.track() if preset == "track" else cls.hover()
        m.loads(text)
        return m

    @classmethod
    def vehicle(cls, name, preset="hover"):
        """The paper's scenario flown by a vehicle preset (vehicles/NAME.cfg)."""
        m = cls.track() if preset == "track" else cls.hover()
        m.set_vehicle(name)
        return m

    def set_vehicle(self, name):
        """Load the vehicle preset NAME (quadwind.vehicles() lists them)."""
        path = os.path.join(_DATA, "vehicles", f"{name}.cfg")
        if not isinstance(name, str) or not os.path.isfile(path):
            raise KeyError(f"unknown vehicle '{name}' (one of: {', '.join(vehicles())})")
        self.load(path)

    def load(self, path):
        """Apply a scenario file (libconfig syntax) to this model."""
        path = os.fspath(path)
        if os.path.isdir(path):
            raise IsADirectoryError(f"{path}: is a directory, not a scenario file")
        if not os.path.isfile(path):
            raise FileNotFoundError(f"{path}: no such file")
        super().load(path)

    def save(self, path):
        """Write every parameter as a scenario file that loads back to the same values."""
        text = self.dumps()
        with open(path, "w") as f:
            f.write(text)

    @property
    def aero_case(self):
        return _core.aero_case(self)

    @aero_case.setter
    def aero_case(self, name):
        _core.set_aero_case(self, name)

    def keys(self):
        return [p["key"] for p in _core.params()]

    def items(self):
        return [(k, self[k]) for k in self.keys()]

    def get(self, key, default=None):
        try:
            return self[key]
        except KeyError:
            return default

    def update(self, values=(), **kw):
        """Set several keys: a dict or pairs (keys with dots cannot be keywords)."""
        for k, v in dict(values, **kw).items():
            self[k] = v

    def copy(self):
        c = super().copy()
        return c

    def __iter__(self):
        return iter(self.keys())

    def __len__(self):
        return len(_core.params())

    def __eq__(self, other):
        return isinstance(other, _core.Model) and self.dumps() == other.dumps()

    __hash__ = None

    def __repr__(self):
        return (f"quadwind.Model({self['scenario.kind']}, case {self.aero_case}, "
                f"vehicle.mass {self['vehicle.mass']} kg)")


class Run:
    """A whole run: the columns of timeseries.csv at full precision, and summary.json."""

    def __init__(self, names, data, summary, code):
        self.names = list(names)
        self.data = data  # (rows, columns) float64
        self.summary = summary
        self.diverged = code
        self._index = {n: i for i, n in enumerate(self.names)}

    def __getitem__(self, name):
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.names)})") from None

    def __len__(self):
        return self.data.shape[0]

    def keys(self):
        return list(self.names)

    @property
    def arrays(self):
        return {n: self.data[:, i] for i, n in enumerate(self.names)}

    def to_dataframe(self):
        if _pd is None:
            raise ImportError("pandas is not installed (apt-get install python3-pandas)")
        return _pd.DataFrame(self.data, columns=self.names)

    @property
    def df(self):
        return self.to_dataframe()

    def __repr__(self):
        return f"quadwind.Run({len(self)} rows, diverged {self.diverged})"


class Sim(_core.Sim):
    """One vehicle flying a compiled copy of a model.

    The vehicle is kept between the step's two halves (qw_step1, qw_step2): sensed values,
    ref_pos and ctrl_due are those the coming step's controller sees.
    """

    def __init__(self, model, seed=1):
        super().__init__(model, seed)

    def run(self, seed=None, controller=None, every=0):
        """Reset (seed: the last one if None) and fly to scenario.duration or a divergence.

        Rows every `every` steps (0: at scenario.log_rate; none when that is 0, as the tool
        then writes no timeseries.csv), plus the row of a divergence, as timeseries.csv.
        controller: see Sim.step.
        """
        names, data, summary, code = self._run(seed=seed, controller=controller, every=every)
        return Run(names, data, summary, code)


def _table_out(t, pandas):
    """A runs table (dict of arrays from the C side) as a dict, or a DataFrame with a column
    per axis of the (n, 3) statistics and per element of an array parameter."""
    t["divergence"] = np.array(t["divergence"], dtype=str)
    use = (_pd is not None) if pandas is None else pandas
    if not use:
        return t
    if _pd is None:
        raise ImportError("pandas is not installed (apt-get install python3-pandas)")
    cols = {}
    for k, v in t.items():
        if isinstance(v, np.ndarray) and v.ndim == 2:
            if k.startswith("attitude"):
                names = ("roll", "pitch", "yaw")
            elif k.startswith("position"):
                names = ("x", "y", "z")
            else:  # a swept array parameter: KEY[INDEX], as campaign files name elements
                names = [f"[{j}]" for j in range(v.shape[1])]
            for j, a in enumerate(names):
                cols[f"{k}.{a}" if not a.startswith("[") else f"{k}{a}"] = v[:, j]
        else:
            cols[k] = v
    return _pd.DataFrame(cols)


class Batch(_core.Batch):
    """N vehicles (one model, or one per vehicle) stepped in C on `threads` threads.

    Batch(model, n, seeds=1, threads=1) or Batch([models...], seeds=..., threads=...).
    seeds: an int s (vehicle i gets s + i) or an (n,) integer array. Arrays state, wind, obs,
    ref, time, code, ended, seeds, steps belong to the batch, are read-only and are updated
    in place by step(), run() and reset(). lanes: None (the batched step at the best width,
    within QUADWIND_LANES), 0 (every vehicle alone), 1, 2, 4 or 8 (that width).
    """

    def __init__(self, models, n=-1, seeds=None, threads=1, lanes=None):
        super().__init__(models, n, seeds, threads, lanes, _lanes_cap())

    def table(self, pandas=None):
        """The statistics of every vehicle (summary.json's fields): dict of arrays, or a
        DataFrame with pandas=True (default: when pandas is installed)."""
        return _table_out(self._table(), pandas)


class Wind:
    """The wind alone, as `quadwind wind` writes it (columns of the CSV, full precision)."""

    def __init__(self, names, data):
        self.names = list(names)
        self.data = data
        self._index = {n: i for i, n in enumerate(self.names)}

    def __getitem__(self, name):
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column '{name}'") from None

    def __len__(self):
        return self.data.shape[0]

    def keys(self):
        return list(self.names)

    def to_dataframe(self):
        if _pd is None:
            raise ImportError("pandas is not installed")
        return _pd.DataFrame(self.data, columns=self.names)


def wind(model, seed=1, duration=None, dt=None, rate=None, at=None, vel=None, path=None):
    """Step the wind of model on its own (quadwind wind): at a fixed point `at` (default
    scenario.init_pos) moving with `vel`, or along `path` = (t, pos[, vel]) arrays."""
    kw = {}
    if duration is not None:
        kw["duration"] = float(duration)
    if dt is not None:
        kw["dt"] = float(dt)
    if rate is not None:
        kw["rate"] = float(rate)
    if path is not None:
        if not isinstance(path, (tuple, list)) or len(path) not in (2, 3):
            raise TypeError("path = (t, pos) or (t, pos, vel) arrays")
        kw["path_t"] = path[0]
        kw["path_pos"] = path[1]
        if len(path) == 3:
            kw["path_vel"] = path[2]
    names, data = _core.wind(model, seed=seed, at=at, vel=vel, **kw)
    return Wind(names, data)


def sweep(base, grid=None, seeds=(1,), threads=1, pandas=None, lanes=None):
    """A campaign from Python (quadwind sweep): every combination of grid's values (a dict
    key -> list), each with every seed, flown to its end by the library's fleet on threads
    (the runs that can share the batched step fly together in it, as a campaign's do; lanes
    as Batch's); returns the runs table with a column per swept key, holding the values the
    runs flew (an array parameter: a column per element in a DataFrame)."""
    import itertools

    grid = dict(grid or {})
    keys = list(grid)
    models, run_seeds = [], []
    for combo in itertools.product(*(list(grid[k]) for k in keys)):
        m = base.copy()
        for k, v in zip(keys, combo):
            m[k] = v
        for s in seeds:
            models.append(m)
            run_seeds.append(s)
    if not models:
        raise ValueError("sweep: no runs (empty grid or seeds)")
    t = _core.sweep(models, np.asarray(run_seeds), threads=threads, lanes=lanes,
                    max_lanes=_lanes_cap())
    out = {k: np.array([m[k] for m in models]) for k in keys}
    out.update(t)
    return _table_out(out, pandas)
