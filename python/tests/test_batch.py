"""Batched vehicles equal the same runs flown one by one, whatever the thread count."""
import numpy as np
import pytest

import quadwind as qw


def short(model=None, duration=24.0):
    m = model or qw.Model.hover()
    m["scenario.duration"] = duration
    return m


def one_by_one(models, seeds):
    out = []
    for m, s in zip(models, seeds):
        sim = qw.Sim(m, seed=int(s))
        sim.run(seed=int(s))
        out.append((sim.state.copy(), sim.time, sim.diverged, sim.summary()))
    return out


@pytest.mark.parametrize("threads", [1, 2, 3])
@pytest.mark.parametrize("lanes", [0, 1])
def test_batch_run_equals_one_by_one(threads, lanes):
    """One by one (lanes 0) and the batched step's width 1: bit for bit Sim."""
    m = short()
    n = 7
    b = qw.Batch(m, n, seeds=10, threads=threads, lanes=lanes)
    assert b.lanes == lanes
    b.run()
    ref = one_by_one([m] * n, range(10, 10 + n))
    for i, (state, t, code, summ) in enumerate(ref):
        assert np.array_equal(b.state[i], state)
        assert b.time[i] == t and b.code[i] == code
        assert b.summary(i) == summ
    assert b.ended.all()


@pytest.mark.parametrize("keys", [{"controller.type": "se3"}, {"controller.type": "indi"},
                                  {"sensors.enabled": True}])
def test_batch_lane_controllers_equal_one_by_one(keys):
    """SE(3), INDI and the sensors fly on the batched step too (the controllers in the
    kernel; the sensors vehicle by vehicle through the scalar code): bit for bit Sim at
    width 1."""
    m = short(duration=6.0)
    m["scenario.stats_t0"] = 1.0
    for k, v in keys.items():
        m[k] = v
    n = 5
    b = qw.Batch(m, n, seeds=30, threads=2, lanes=1)
    assert b.lanes == 1
    b.run()
    for i, (state, t, code, summ) in enumerate(one_by_one([m] * n, range(30, 30 + n))):
        assert np.array_equal(b.state[i], state)
        assert b.time[i] == t and b.code[i] == code
        assert b.summary(i) == summ


@pytest.mark.parametrize("threads", [1, 2])
def test_batch_best_width_near_one_by_one(threads):
    """The widest lanes the processor has: every vehicle within 1e-9 of Sim (the vector
    maths' bound), the same steps and codes; the same bits whatever the thread count."""
    m = short()
    n = 11
    b = qw.Batch(m, n, seeds=10, threads=threads)
    assert b.lanes in (2, 4, 8)
    b.run()
    ref = one_by_one([m] * n, range(10, 10 + n))
    for i, (state, t, code, summ) in enumerate(ref):
        assert np.allclose(b.state[i][:3], state[:3], rtol=0, atol=1e-9 * max(1.0, abs(state[:3]).max()))
        assert np.allclose(b.state[i][6:10], state[6:10], rtol=0, atol=1e-9)
        assert b.time[i] == t and b.code[i] == code
        assert b.summary(i)["samples"] == summ["samples"]
    one = qw.Batch(m, n, seeds=10, threads=1)
    one.run()
    assert np.array_equal(one.state, b.state)


def points(n, duration=13.0):
    """A sweep's points that can share a batch: the shear's speed, the mass, a gain."""
    out = []
    for i in range(n):
        m = short(duration=duration)
        m["scenario.stats_t0"] = 1.0
        m["wind.shear.v_ref"] = 2.0 + 1.5 * i
        m["vehicle.mass"] = m["vehicle.mass"] * (1.0 + 0.01 * i)
        m["controller.vel_x.kp"] = m["controller.vel_x.kp"] * (1.0 + 0.05 * i)
        out.append(m)
    return out


@pytest.mark.parametrize("threads", [1, 2])
def test_batch_points_fly_batched(threads):
    """Each vehicle its own parameter point flies on the batched step (qw_batch_new_each):
    bit for bit Sim at width 1; within 1e-9 at the best width, with the same bits whatever
    the thread count. Models that differ in what a batch shares fly one by one."""
    models = points(6)
    seeds = np.arange(6, dtype=np.uint64) + 50
    ref = one_by_one(models, seeds)
    b1 = qw.Batch(models, seeds=seeds, threads=threads, lanes=1)
    assert b1.lanes == 1
    b1.run()
    for i, (state, t, code, summ) in enumerate(ref):
        assert np.array_equal(b1.state[i], state), i
        assert b1.summary(i) == summ, i
    b = qw.Batch(models, seeds=seeds, threads=threads)
    assert b.lanes in (2, 4, 8)
    b.run()
    for i, (state, t, code, summ) in enumerate(ref):
        assert np.allclose(b.state[i][:3], state[:3], rtol=0, atol=1e-9 * max(1.0, abs(state[:3]).max()))
        assert b.time[i] == t and b.code[i] == code
    one = qw.Batch(models, seeds=seeds, threads=1)
    one.run()
    assert np.array_equal(one.state, b.state)
    assert len({tuple(x) for x in np.round(b.state[:, :3], 6)}) == 6  # the points flew apart
    apart = points(3)
    apart[1]["aero.case"] = "drag"
    assert qw.Batch(apart, seeds=1).lanes == 0


def test_batch_partial_reset_leaves_the_lockstep():
    """A reset of some vehicles: those fly again from their start, the others go on, on
    the one-by-one path, exactly as a batch that never was batched."""
    m = short(duration=3.0)
    m["scenario.stats_t0"] = 0.0
    mask = np.array([True, False, True, False, False])
    runs = []
    for lanes in (0, 1):
        b = qw.Batch(m, 5, seeds=4, lanes=lanes)
        b.step(n=700)
        b.reset(mask=mask, seeds=np.arange(5, dtype=np.uint64) + 40)
        assert b.lanes == 0
        b.step(n=500)
        runs.append((b.state.copy(), b.steps.copy(), b.table(pandas=False)["max_position_error_m"]))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.array_equal(runs[0][1], runs[1][1])
    assert np.array_equal(runs[0][2], runs[1][2])
    assert list(runs[0][1]) == [500, 1200, 500, 1200, 1200]


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_one_model_per_vehicle_with_actions(threads):
    """A sweep-like batch (vehicle presets, gust strengths) stepped with per-vehicle
    actions at the attitude level, against Sim.act one by one."""
    models = []
    for veh, v in [("paper", 3.0), ("iris", 5.0), ("crazyflie", 1.0), ("paper", 8.0)]:
        m = qw.Model.vehicle(veh)
        m["wind.gust.v_peak"] = v
        m["scenario.duration"] = 22
        models.append(m)
    n = len(models)
    b = qw.Batch(models, seeds=np.arange(n, dtype=np.uint64) + 3, threads=threads)
    hover = [np.array(qw.Sim(m).model.limits()["omega_hover"]) for m in models]
    thrust = np.array([m["vehicle.mass"] * m["env.gravity"] for m in models])
    sims = [qw.Sim(m, seed=3 + i) for i, m in enumerate(models)]
    for s in sims:
        s.level = "attitude"
    acts = np.zeros((n, 4))
    for k in range(300):
        acts[:, 0] = thrust
        acts[:, 1] = 0.02 * np.sin(0.01 * k)
        acts[:, 2] = -0.01
        acts[:, 3] = 0.0
        b.step(acts, level="attitude")
        for i, s in enumerate(sims):
            s.act(np.ascontiguousarray(acts[i]))
    for i, s in enumerate(sims):
        assert np.array_equal(b.state[i], s.state), i
        assert np.array_equal(b.obs[i], s.obs), i
        assert np.array_equal(b.wind[i], s.wind), i
    assert len(hover) == n


def test_masked_reset_and_divergence_per_vehicle():
    good = short()
    bad = short()
    bad["wind.gust.v_peak"] = 60.0  # a gust no controller holds
    bad["wind.gust.t_start"] = 1.0
    b = qw.Batch([good, bad, good], seeds=5, threads=2)
    b.run()
    assert b.code[0] == 0 and b.code[2] == 0
    assert b.code[1] != 0  # reported, not raised
    assert b.ended.all()
    first = b.state.copy()
    # reset only vehicle 1, with another seed; the others keep their end state
    b.reset(mask=np.array([False, True, False]), seeds=np.array([0, 42, 0], dtype=np.uint64))
    assert b.code[1] == 0 and b.steps[1] == 0 and b.seeds[1] == 42
    assert np.array_equal(b.state[0], first[0]) and np.array_equal(b.state[2], first[2])
    assert b.steps[0] == b.end_step[0]
    b.step(n=10)  # only vehicle 1 flies (the others have ended)
    assert b.steps[1] == 10 and b.steps[0] == b.end_step[0]


def test_arrays_are_owned_views_without_copy():
    b = qw.Batch(short(), 4, seeds=1)
    s = b.state
    assert s is b.state  # the same array every time, updated in place
    assert s.shape == (4, 13) and s.dtype == np.float64 and s.flags.c_contiguous
    assert not s.flags.writeable
    before = s.copy()
    b.step(n=5)
    assert not np.array_equal(before, s)  # the same object now holds the new state
    with pytest.raises(ValueError):
        s[0, 0] = 1.0


def test_sweep_table():
    base = short()
    grid = {"wind.shear.v_ref": [2.0, 6.0]}
    t = qw.sweep(base, grid, seeds=[1, 2], threads=2, pandas=False)
    t1 = qw.sweep(base, grid, seeds=[1, 2], threads=2, pandas=False, lanes=1)
    assert list(t["wind.shear.v_ref"]) == [2.0, 2.0, 6.0, 6.0]
    assert list(t["seed"]) == [1, 2, 1, 2]
    for i, (v, s) in enumerate([(2.0, 1), (2.0, 2), (6.0, 1), (6.0, 2)]):
        m = base.copy()
        m["wind.shear.v_ref"] = v
        summ = qw.Sim(m).run(seed=s).summary
        # the points fly together on the batched step: width 1 is Sim's bits, the best
        # width within the vector maths' bound
        assert t1["position_std_m"][i, 0] == summ["position_std_m"]["x"]
        assert t["position_std_m"][i, 0] == pytest.approx(summ["position_std_m"]["x"], rel=1e-9)
    # more wind, larger error (the statistics respond to the sweep)
    assert t["position_std_m"][2:, 0].mean() > t["position_std_m"][:2, 0].mean()


def test_batch_after_fork():
    """A batch whose workers were started, used in a forked child (multiprocessing)."""
    import os

    m = short(duration=22)
    b = qw.Batch(m, 4, seeds=1, threads=2, lanes=1)  # width 1: bit for bit one by one
    b.step(n=3)
    pid = os.fork()
    if pid == 0:  # the child: new workers, the same results
        try:
            b.run()
            ref = one_by_one([m] * 4, range(1, 5))
            ok = all(np.array_equal(b.state[i], ref[i][0]) for i in range(4))
            os._exit(0 if ok else 1)
        except BaseException:
            os._exit(2)
    _, status = os.waitpid(pid, 0)
    assert os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0


def test_lockstep_obs_are_what_the_controller_senses():
    """With the sensors on, the batched step's observations are the vehicles' readings (what
    the coming step's controller senses), as Sim's, bit for bit at width 1."""
    m = short(duration=4.0)
    m["scenario.stats_t0"] = 0.0
    m["sensors.enabled"] = True
    b = qw.Batch(m, 3, seeds=20, threads=2, lanes=1)
    sims = [qw.Sim(m, seed=20 + i) for i in range(3)]
    for _ in range(3):
        b.step(n=250)
        assert b.lanes == 1
        for i, s in enumerate(sims):
            s.step(250)
            assert np.array_equal(b.obs[i], s.obs), i
            assert np.array_equal(b.state[i], s.state), i
            assert not np.array_equal(s.sensed_pos, s.pos)  # the readings are not the truth


def test_lanes_from_the_environment(monkeypatch):
    """QUADWIND_LANES, read by the package as by the quadwind program: 0 or 1 every vehicle
    alone, W a cap on the width; lanes= overrides it."""
    m = short(duration=1.0)
    m["scenario.stats_t0"] = 0.0
    monkeypatch.setenv("QUADWIND_LANES", "0")
    assert qw.Batch(m, 4).lanes == 0
    monkeypatch.setenv("QUADWIND_LANES", "1")
    assert qw.Batch(m, 4).lanes == 0
    assert qw.Batch(m, 4, lanes=1).lanes == 1
    monkeypatch.setenv("QUADWIND_LANES", "2")
    assert qw.Batch(m, 8).lanes == 2
    monkeypatch.delenv("QUADWIND_LANES")
    assert qw.Batch(m, 8).lanes in (2, 4, 8)
    t0 = qw.sweep(m, {"wind.shear.v_ref": [3.0, 4.0]}, seeds=[1, 2], pandas=False, lanes=0)
    monkeypatch.setenv("QUADWIND_LANES", "0")
    t1 = qw.sweep(m, {"wind.shear.v_ref": [3.0, 4.0]}, seeds=[1, 2], pandas=False)
    assert np.array_equal(t0["position_std_m"], t1["position_std_m"])


def test_sweep_is_the_campaigns_flight():
    """qw.sweep flies as quadwind sweep does (the fleet): the same table at 1 and 2 threads,
    the points that share a batch together in it, each run's bits its own."""
    m = short(duration=6.0)
    m["scenario.stats_t0"] = 1.0
    m["wind.turbulence.t_start"] = 0.0
    grid = {"wind.shear.v_ref": [2.0, 6.0], "aero.case": ["none", "both"]}
    t1 = qw.sweep(m, grid, seeds=[1, 2], threads=1, pandas=False)
    t2 = qw.sweep(m, grid, seeds=[1, 2], threads=2, pandas=False)
    for k in ("position_std_m", "attitude_std_deg", "max_position_error_m", "samples"):
        assert np.array_equal(t1[k], t2[k]), k
    alone = qw.sweep(m, grid, seeds=[1, 2], threads=2, pandas=False, lanes=0)
    for i, (v, case, s) in enumerate([(v, c, s) for v in (2.0, 6.0) for c in ("none", "both")
                                      for s in (1, 2)]):
        x = m.copy()
        x["wind.shear.v_ref"] = v
        x["aero.case"] = case
        summ = qw.Sim(x).run(seed=s).summary
        assert alone["position_std_m"][i, 0] == summ["position_std_m"]["x"]
        assert t2["position_std_m"][i, 0] == pytest.approx(summ["position_std_m"]["x"], rel=1e-9)
        assert t2["commands_clamped"][i] == summ["commands_clamped"]
    assert not np.array_equal(alone["position_std_m"], t2["position_std_m"])  # t2 was batched
