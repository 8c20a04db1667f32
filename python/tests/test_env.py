"""The environment's API contract (Gymnasium's reset/step), seeding, termination and
truncation, and the vectorised form over the batch."""
import numpy as np
import pytest

import quadwind as qw
from quadwind.env import SEVERITIES, WINDS, HoverEnv, TrackEnv, VecQuadwindEnv


def hover_action(env):
    m = env.model
    return np.array([m["vehicle.mass"] * m["env.gravity"], 0.0, 0.0, 0.0])


def test_reset_and_step_shapes_and_types():
    env = HoverEnv(max_time=2.0)
    obs, info = env.reset(seed=3)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float64 and obs.shape == (13,)
    assert obs.shape == env.observation_space.shape and isinstance(info, dict)
    a = env.action_space.sample()
    assert env.action_space.contains(a) and a.shape == (4,)
    out = env.step(hover_action(env))
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.shape == (13,) and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert info["time"] == pytest.approx(env.dt)


@pytest.mark.parametrize("level,k", [("rotor", 4), ("wrench", 4), ("rates", 4), ("attitude", 4),
                                     ("velocity", 4), ("position", 7)])
def test_action_space_per_level(level, k):
    env = TrackEnv(level=level, max_time=1.0)
    assert env.action_space.shape == (k,)
    env.reset(seed=0)
    env.step(np.clip(env.action_space.sample(), -1e3, 1e3))


def test_seeding_reproduces():
    def roll(seed):
        env = HoverEnv(wind="von-karman", severity="moderate", max_time=3.0, wind_start=0.0)
        obs, _ = env.reset(seed=seed)
        traj = [obs]
        for _ in range(50):
            traj.append(env.step(hover_action(env))[0])
        return np.array(traj)

    a, b, c = roll(5), roll(5), roll(6)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)  # the seed reaches the turbulence


def test_truncation_at_the_time_limit():
    env = HoverEnv(wind="none", level="position", max_time=1.0)
    env.reset(seed=1)
    act = np.array([0.0, 0.0, -5.0, 0.0, 0.0, 0.0, 0.0])
    n = 0
    while True:
        obs, r, term, trunc, info = env.step(act)
        n += 1
        if term or trunc:
            break
    assert trunc and not term
    assert n == round(1.0 / env.dt)
    assert info["time"] == pytest.approx(1.0)


def test_termination_on_divergence():
    env = HoverEnv(wind="none", level="wrench", max_time=10.0)
    env.reset(seed=1)
    tq = np.array(env.model.limits()["torque_max"])
    act = np.array([hover_action(env)[0], tq[0], 0.0, 0.0])  # full roll moment: it flips
    for _ in range(2000):
        obs, r, term, trunc, info = env.step(act)
        if term or trunc:
            break
    assert term and not trunc
    assert info["code"] != 0 and info["reason"]
    # a non-finite action ends the run too, never a crash
    env.reset(seed=1)
    obs, r, term, trunc, info = env.step(np.array([np.nan, 0, 0, 0]))
    assert term and info["code"] == qw._core.DIV_COMMAND


def test_controller_frequency_sets_the_env_step():
    m = qw.Model.hover()
    m["controller.frequency"] = 100.0
    env = HoverEnv(model=m, max_time=1.0, level="attitude")
    env.reset(seed=0)
    env.step(hover_action(env))
    assert env.sim.steps == 10 and env.dt == pytest.approx(0.01)


def test_wind_options():
    for w in WINDS:
        HoverEnv(wind=w, max_time=1.0).reset(seed=0)
    for s in SEVERITIES:
        env = HoverEnv(wind="dryden", severity=s, max_time=1.0)
        assert env.model["wind.turbulence.severity"] == s
    with pytest.raises(ValueError):
        HoverEnv(wind="hurricane")
    with pytest.raises(ValueError):
        HoverEnv(wind="dryden", severity="apocalyptic")
    # a severity sets the turbulence: a wind without any refuses it, naming both
    for w in ("none", "shear", "gust"):
        with pytest.raises(ValueError, match=f"severity 'severe' needs a wind with turbulence, and wind '{w}'"):
            HoverEnv(wind=w, severity="severe")
    for w in ("paper", "dryden", "dryden-1797", "von-karman"):
        assert HoverEnv(wind=w, severity="severe", max_time=1.0).model["wind.turbulence.enabled"]


def test_actions_of_the_wrong_shape():
    """One rule for one env and many: an action of exactly the level's shape, else a
    ValueError naming the action, the level and both shapes (no broadcasting)."""
    env = HoverEnv(max_time=1.0)
    env.reset(seed=1)
    with pytest.raises(ValueError, match=r"action at level attitude must have shape \(4,\), not \(3,\)"):
        env.step(np.zeros(3))
    venv = VecQuadwindEnv(8, max_time=1.0)
    venv.reset(seed=1)
    with pytest.raises(ValueError, match=r"actions at level attitude must have shape \(8, 4\), not \(4,\)"):
        venv.step(np.array([14.2, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"shape \(8, 4\), not \(8, 3\)"):
        venv.step(np.zeros((8, 3)))
    with pytest.raises(TypeError, match="numbers"):
        env.step(np.array(["a", "b", "c", "d"]))
    assert env.step([hover_action(env)[0], 0, 0, 0])[2] is False  # a list of the shape: taken


@pytest.mark.parametrize("threads,lanes", [(1, 1), (2, 1), (2, 0)])
def test_vector_env_matches_single_envs(threads, lanes):
    """Bit for bit the single environments, one by one (lanes 0) and on the batched
    step's width 1 (its widths 4 and 8 are within the vector maths' bound: test_batch.py)."""
    n = 4
    venv = VecQuadwindEnv(n, wind="dryden", severity="light", max_time=0.5, wind_start=0.0,
                          threads=threads, lanes=lanes)
    obs, info = venv.reset(seed=11)
    assert obs.shape == (n, 13)
    seeds = info["seeds"]
    singles = [HoverEnv(wind="dryden", severity="light", max_time=0.5, wind_start=0.0)
               for _ in range(n)]
    for e, s in zip(singles, seeds):
        e.sim.reset(int(s))
    act = np.tile(hover_action(singles[0]), (n, 1))
    act[:, 1] = np.linspace(-0.05, 0.05, n)
    steps = round(0.5 / venv.model.limits()["ctrl_dt"])
    for k in range(steps):
        obs, rew, term, trunc, info = venv.step(act)
        for i, e in enumerate(singles):
            o, r, t, tr, _ = e.step(act[i])
            ref_obs = info["final_obs"][i] if (t or tr) else obs[i]
            assert np.array_equal(o, ref_obs)
            assert r == pytest.approx(rew[i], rel=0, abs=1e-12)  # numpy vs math: last bits
            assert t == term[i] and tr == trunc[i]
    assert trunc.all()  # every vehicle reached the limit at the last step and was reset
    assert (venv.batch.steps == 0).all()
