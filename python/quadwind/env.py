"""Gymnasium-style environments: hover-in-wind and track-in-wind (docs/python.md).

    env = HoverEnv(wind="dryden", severity="moderate", level="attitude")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(action)

The API is Gymnasium's (reset(seed=...) -> (obs, info); step -> (obs, reward, terminated,
truncated, info)) without requiring it; its spaces are used when gymnasium is importable.
One env step is one controller period (controller.frequency; every sim step when 0).
"""
import math

import numpy as np

from . import OBS_SIZE, Batch, Model, Sim, divergence_name

try:  # optional
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - gymnasium is not a Debian package
    _spaces = None

__all__ = ["Box", "QuadwindEnv", "HoverEnv", "TrackEnv", "VecQuadwindEnv", "WINDS", "SEVERITIES"]


class _Box:
    """A minimal stand-in for gymnasium.spaces.Box: low, high, shape, dtype, sample, contains."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
        self.shape = shape
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return self.np_random.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


def Box(low, high, shape=None, dtype=np.float64):
    """gymnasium.spaces.Box when gymnasium is importable, else the package's own."""
    if _spaces is not None:
        return _spaces.Box(low=np.asarray(low, dtype=dtype), high=np.asarray(high, dtype=dtype),
                           shape=shape, dtype=dtype)
    return _Box(low, high, shape, dtype)


# the wind options: name -> keys set on the paper's scenario
WINDS = {
    "none": {"wind.shear.enabled": False, "wind.gust.enabled": False,
             "wind.turbulence.enabled": False},
    "paper": {},  # shear, one gust, dryden-paper turbulence from 10 s (the defaults)
    "shear": {"wind.gust.enabled": False, "wind.turbulence.enabled": False},
    "gust": {"wind.shear.enabled": False, "wind.turbulence.enabled": False},
    "dryden": {"wind.turbulence.model": "dryden-mil-f-8785c"},
    "dryden-1797": {"wind.turbulence.model": "dryden-mil-hdbk-1797"},
    "von-karman": {"wind.turbulence.model": "von-karman"},
}
# a severity sets the turbulence from the MIL tables (wind.turbulence.params = mil)
SEVERITIES = ("light", "moderate", "severe")


def make_model(task="hover", wind="paper", severity=None, max_time=30.0, wind_start=None,
               model=None):
    """The model of a task: the paper's hover or track with the wind option, run for
    max_time seconds (the truncation), statistics over the whole run."""
    if model is not None:
        m = model.copy()
    elif task == "hover":
        m = Model.hover()
    elif task == "track":
        m = Model.track()
    else:
        raise ValueError(f"task '{task}': expected hover or track")
    if wind not in WINDS:
        raise ValueError(f"wind '{wind}': one of {', '.join(WINDS)}")
    m.update(WINDS[wind])
    if severity is not None:
        if severity not in SEVERITIES:
            raise ValueError(f"severity '{severity}': one of {', '.join(SEVERITIES)}")
        if not m["wind.turbulence.enabled"]:
            raise ValueError(f"severity '{severity}' needs a wind with turbulence, and wind "
                             f"'{wind}' has none (one of: "
                             f"{', '.join(w for w in WINDS if WINDS[w].get('wind.turbulence.enabled', True))})")
        if m["wind.turbulence.model"] == "dryden-paper":
            m["wind.turbulence.model"] = "dryden-mil-f-8785c"
        m["wind.turbulence.params"] = "mil"
        m["wind.turbulence.severity"] = severity
    if wind_start is not None:
        for k in ("wind.shear.t_start", "wind.gust.t_start", "wind.turbulence.t_start"):
            m[k] = wind_start
    if max_time is not None:
        m["scenario.duration"] = max_time
    m["scenario.stats_t0"] = 0.0
    m["scenario.stats_t1"] = 0.0
    m.compile()
    return m


def _action_bounds(lim, level, n_rotor):
    inf, pi = math.inf, math.pi
    T = lim["thrust_max"]
    if level == "rotor":
        return np.array(lim["omega_min"]), np.array(lim["omega_max"])
    if level == "wrench":
        tq = np.array(lim["torque_max"])
        return np.r_[0.0, -tq], np.r_[T, tq]
    if level == "rates":
        r = np.array(lim["rate_max"])
        return np.r_[0.0, -r], np.r_[T, r]
    if level == "attitude":
        a = lim["tilt_max"]
        return np.array([0.0, -a, -a, -pi]), np.array([T, a, a, pi])
    if level == "velocity":
        v = np.array(lim["vel_max"])
        return np.r_[-v, -pi], np.r_[v, pi]
    return np.full(7, -inf), np.full(7, inf)  # position


def _action(out, action, level):
    """action into out (float64, the shape out has: (k,) for one vehicle, (n, k) for n), as
    one rule for every env: numbers of exactly that shape, else a ValueError naming the
    action, its level and both shapes (no broadcasting: one action is not n of them)."""
    a = np.asarray(action)
    if a.shape != out.shape:
        what = "action" if out.ndim == 1 else "actions"
        raise ValueError(f"{what} at level {level} must have shape {out.shape}, not {a.shape}")
    if not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise TypeError(f"actions at level {level} are numbers, not {a.dtype}")
    np.copyto(out, a, casting="unsafe")


def _reward(obs, max_err):
    """1 per step held, less the position error (in units of scenario.max_pos_error) and a
    little of the velocity error and body rates."""
    e = np.linalg.norm(obs[..., 0:3], axis=-1) / max_err
    ev = np.linalg.norm(obs[..., 3:6], axis=-1)
    w = np.linalg.norm(obs[..., 10:13], axis=-1)
    return 1.0 - e - 0.05 * ev - 0.01 * w


class QuadwindEnv:
    """One vehicle in wind. Observation (13, float64): position error (3, earth NED, m),
    velocity error (3, m/s), attitude quaternion (4), body rates (3, rad/s), all as the
    controller sees them (sensors). Action: a command at `level` in SI units (radians);
    action_space gives the vehicle's limits (past them the command is clamped and counted).
    terminated: the run diverged (tilt, position error, rates, ground, a bad command);
    truncated: max_time reached. info: time, code, reason, n_clamped."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, task="hover", wind="paper", severity=None, level="attitude",
                 max_time=30.0, wind_start=None, model=None):
        self.model = make_model(task, wind, severity, max_time, wind_start, model)
        self.task, self.wind, self.severity, self.level = task, wind, severity, level
        self.sim = Sim(self.model, seed=0)
        self.sim.level = level
        lim = self.model.limits()
        self._every = lim["ctrl_every"]
        lo, hi = _action_bounds(lim, self.sim.level, self.model.n_rotor)
        self.action_space = Box(lo, hi, dtype=np.float64)
        self.observation_space = Box(np.full(OBS_SIZE, -np.inf), np.full(OBS_SIZE, np.inf),
                                     dtype=np.float64)
        self._act = np.zeros(lo.shape[0])
        self._max_err = self.model["scenario.max_pos_error"]
        self._rng = np.random.default_rng()
        self._done = False
        self._end = self.sim.end_step
        self.dt = lim["ctrl_dt"]

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            run_seed = int(seed)
        else:
            run_seed = int(self._rng.integers(0, 2**63))
        self.sim.reset(run_seed)
        self._done = False
        return self.sim.obs, self._info()

    def _info(self):
        code = self.sim.diverged
        return {"time": self.sim.time, "code": code, "seed": self.sim.seed,
                "reason": None if code == 0 else divergence_name(code),
                "n_clamped": self.sim.n_clamped}

    def step(self, action):
        _action(self._act, action, self.level)
        sim, code = self.sim, 0
        for _ in range(self._every):
            code = sim.act(self._act)
            if code:
                break
        obs = sim.obs
        terminated = code != 0
        truncated = (not terminated) and sim.steps >= self._end
        if terminated:
            reward = -10.0
        else:  # _reward on one vehicle, without numpy's per-call cost
            o = obs.tolist()
            reward = (1.0 - math.sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) / self._max_err
                      - 0.05 * math.sqrt(o[3] * o[3] + o[4] * o[4] + o[5] * o[5])
                      - 0.01 * math.sqrt(o[10] * o[10] + o[11] * o[11] + o[12] * o[12]))
        return obs, reward, terminated, truncated, self._info()

    def close(self):
        pass


class HoverEnv(QuadwindEnv):
    """Hold the paper's hover point in wind."""

    def __init__(self, **kw):
        super().__init__(task="hover", **kw)


class TrackEnv(QuadwindEnv):
    """Follow the paper's sinusoidal track in wind."""

    def __init__(self, **kw):
        super().__init__(task="track", **kw)


class VecQuadwindEnv:
    """num_envs vehicles of one task stepped together in C (quadwind.Batch, `threads`
    threads). step(actions (num_envs, k)) -> obs (num_envs, 13), reward, terminated,
    truncated (num_envs,), info. A vehicle that ends is reset in the same call (seed drawn
    from the env's generator); its last observation is in info["final_obs"][i]. lanes: the
    Batch's (None: the batched step's best width while the vehicles are in lockstep)."""

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}

    def __init__(self, num_envs, task="hover", wind="paper", severity=None, level="attitude",
                 max_time=30.0, wind_start=None, model=None, threads=1, lanes=None):
        self.model = make_model(task, wind, severity, max_time, wind_start, model)
        self.num_envs = int(num_envs)
        self.level = level
        self.batch = Batch(self.model, self.num_envs, seeds=0, threads=threads, lanes=lanes)
        lim = self.model.limits()
        self._every = lim["ctrl_every"]
        lo, hi = _action_bounds(lim, level, self.model.n_rotor)
        self.single_action_space = Box(lo, hi, dtype=np.float64)
        self.single_observation_space = Box(np.full(OBS_SIZE, -np.inf), np.full(OBS_SIZE, np.inf),
                                            dtype=np.float64)
        self.action_space = Box(np.tile(lo, (self.num_envs, 1)), np.tile(hi, (self.num_envs, 1)),
                                dtype=np.float64)
        self.observation_space = Box(np.full((self.num_envs, OBS_SIZE), -np.inf),
                                     np.full((self.num_envs, OBS_SIZE), np.inf), dtype=np.float64)
        self._act = np.zeros((self.num_envs, lo.shape[0]))
        self._max_err = self.model["scenario.max_pos_error"]
        self._rng = np.random.default_rng()

    def _seeds(self):
        return self._rng.integers(0, 2**63, size=self.num_envs, dtype=np.uint64)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.batch.reset(seeds=self._seeds())
        return self.batch.obs.copy(), {"seeds": self.batch.seeds.copy()}

    def step(self, actions):
        _action(self._act, actions, self.level)
        b = self.batch
        b.step(self._act, level=self.level, n=self._every)
        obs = b.obs.copy()
        code = b.code.copy()
        terminated = code != 0
        truncated = (~terminated) & (b.steps >= b.end_step)
        reward = np.where(terminated, -10.0, _reward(obs, self._max_err))
        info = {"code": code, "time": b.time.copy()}
        done = terminated | truncated
        if done.any():
            info["final_obs"] = obs.copy()
            b.reset(mask=done, seeds=self._seeds())
            obs[done] = b.obs[done]
        return obs, reward, terminated, truncated, info

    def close(self):
        pass
