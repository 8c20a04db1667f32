"""Parameters by dotted key, scenario files, presets; the bad-input table."""
import numpy as np
import pytest

import quadwind as qw
from conftest import ROOT


def test_get_set_by_key_in_file_units():
    m = qw.Model()
    assert m["wind.shear.v_ref"] == 5.0
    m["wind.shear.v_ref"] = 8
    assert m["wind.shear.v_ref"] == 8.0
    m["vehicle.inertia"] = [0.05, 0.05, 0.06]
    assert m["vehicle.inertia"] == (0.05, 0.05, 0.06)
    m["vehicle.inertia"] = 0.07  # one value: every element, as files
    assert m["vehicle.inertia"] == (0.07, 0.07, 0.07)
    m["wind.gust.azimuth"] = 45  # degrees at the edges
    assert m["wind.gust.azimuth"] == pytest.approx(45.0, abs=1e-12)
    m["wind.turbulence.model"] = "von-karman"
    assert m["wind.turbulence.model"] == "von-karman"
    m["wind.shear.enabled"] = False
    assert m["wind.shear.enabled"] is False
    m["scenario.integrator"] = "euler"
    assert m["scenario.integrator"] == "euler"
    assert "vehicle.mass" in m and "vehicle.nope" not in m
    assert len(m.keys()) == len(qw.params()) == len(m)


def test_presets_and_aero_cases():
    h, t = qw.Model.hover(), qw.Model.track()
    assert h["scenario.kind"] == "hover" and t["scenario.kind"] == "track"
    for case in ("none", "flapping", "drag", "both"):
        m = qw.Model.hover(case=case)
        assert m.aero_case == case
    assert set(["paper", "iris", "crazyflie", "hexacopter"]) <= set(qw.vehicles())
    hexa = qw.Model.vehicle("hexacopter")
    assert hexa.n_rotor == 6
    assert qw.Model.vehicle("paper") == qw.Model.hover()  # the default vehicle, written out


def test_save_load_roundtrip(tmp_path):
    m = qw.Model.vehicle("iris", preset="track")
    m["wind.gust.v_peak"] = 3.25
    p = tmp_path / "s.cfg"
    m.save(p)
    back = qw.Model.from_file(str(p))
    assert back == m
    assert back["wind.gust.v_peak"] == 3.25
    assert np.array_equal(qw.Sim(back).run(seed=2).data, qw.Sim(m).run(seed=2).data)


def test_scenario_files_of_the_repository():
    for name in ("paper_hover", "paper_track", "minimal_hover", "open_loop_example"):
        m = qw.Model.from_file(f"{ROOT}/scenarios/{name}.cfg")
        m.compile()
        assert m.compiled


def test_compile_error_names_the_key():
    m = qw.Model()
    m["vehicle.omega_min"] = 1000.0  # above omega_max: a check across keys
    with pytest.raises(ValueError) as e:
        m.compile()
    assert e.value.key == "vehicle.omega_min"
    assert "omega_max" in str(e.value)
    with pytest.raises(ValueError, match="omega_min"):
        qw.Sim(m)


def bad(fn):
    return fn


M = qw.Model.hover()
S = qw.Sim(M)
B = qw.Batch(M, 3)

# (call, exception, text the message must hold)
BAD = [
    (lambda: M["vehicle.nope"], KeyError, "unknown key 'vehicle.nope'"),
    (lambda: M.__setitem__("wind.nope", 1), KeyError, "unknown key"),
    (lambda: M[3], TypeError, "keys are str"),
    (lambda: M.__setitem__("vehicle.mass", "heavy"), ValueError, "vehicle.mass: 'heavy' is not a number"),
    (lambda: M.__setitem__("vehicle.mass", -1.0), ValueError, "vehicle.mass = -1 must be >= 0.001 kg"),
    (lambda: M.__setitem__("vehicle.mass", float("nan")), ValueError, "not a finite number"),
    (lambda: M.__setitem__("vehicle.inertia", [1, 2]), ValueError, "vehicle.inertia takes 3 values, got 2"),
    (lambda: M.__setitem__("wind.turbulence.model", "storm"), ValueError, "unknown value 'storm'"),
    (lambda: M.__setitem__("wind.turbulence.model", 2), TypeError, "by name"),
    (lambda: M.__setitem__("vehicle.mass", {"a": 1}), TypeError, "cannot take a dict"),
    (lambda: M.__setitem__("wind.shear.enabled", "maybe"), ValueError, "not true or false"),
    (lambda: M.__setitem__("vehicle.rotors", 4.5), ValueError, "not an integer"),
    (lambda: M.__setitem__("wind.gust.elevation", 120), ValueError, "must be <= 90"),
    (lambda: M.loads("vehicle = { mass = ; };"), ValueError, "<string>"),
    (lambda: M.loads("vehicle = { wings = 2; };"), ValueError, "vehicle.wings"),
    (lambda: M.load("/nonexistent/file.cfg"), FileNotFoundError, "no such file"),
    (lambda: qw.Model.vehicle("blimp"), KeyError, "unknown vehicle 'blimp'"),
    (lambda: setattr(M, "aero_case", "wings"), ValueError, "expected none, flapping, drag or both"),
    (lambda: qw.Sim("not a model"), TypeError, "expected a quadwind.Model"),
    (lambda: qw.Sim(M, seed=-1), ValueError, "seed"),
    (lambda: qw.Sim(M, seed=1.5), TypeError, "seed must be an int"),
    (lambda: S.act([1.0] * 7), TypeError, "float64 numpy array"),
    (lambda: S.act(np.zeros(7, dtype=np.float32)), TypeError, "float64"),
    (lambda: S.act(np.zeros(4)), ValueError, "shape (7,)"),
    (lambda: S.act(np.zeros(14)[::2]), ValueError, "contiguous"),
    (lambda: setattr(S, "level", "thrust"), ValueError, "unknown command level 'thrust'"),
    (lambda: setattr(S, "level", 9), ValueError, "out of range"),
    (lambda: S.step(-1), ValueError, "steps must be >= 0"),
    (lambda: S.step(controller=42), TypeError, "a controller is a callable"),
    (lambda: S.run(controller=lambda s, t: [1.0, 2.0]), ValueError, "a position command takes 7 values"),
    (lambda: S.run(controller=lambda s, t: ("rocket", [1.0])), ValueError, "unknown command level"),
    (lambda: S.run(controller=lambda s, t: "up"), TypeError, "the controller returned a str"),
    (lambda: S.control_lower("rates", [1, 0, 0, 0], "position"), ValueError, "higher level"),
    (lambda: B.step(np.zeros((3, 4)), level="wrench", n=-2), ValueError, "steps must be >= 0"),
    (lambda: B.step(np.zeros((3, 4))), TypeError, "give the actions' command level"),
    (lambda: B.step(np.zeros((3, 3)), level="wrench"), ValueError, "must have shape (3, 4)"),
    (lambda: B.step(np.zeros((2, 4)), level="wrench"), ValueError, "must have shape (3, 4)"),
    (lambda: B.step(np.zeros(12), level="wrench"), ValueError, "must have 2 dimensions"),
    (lambda: B.step(np.zeros((3, 4), dtype=np.int64), level="wrench"), TypeError, "dtype float64"),
    (lambda: B.step(np.zeros((4, 3)).T, level="wrench"), ValueError, "C-contiguous"),
    (lambda: B.step([[0.0] * 4] * 3, level="wrench"), TypeError, "numpy.ndarray"),
    (lambda: B.reset(mask=np.ones(3)), TypeError, "bool array"),
    (lambda: B.reset(mask=np.ones(2, dtype=bool)), ValueError, "shape (3,)"),
    (lambda: B.reset(seeds=np.zeros(5, dtype=np.int64)), ValueError, "shape (3,)"),
    (lambda: B.reset(seeds=np.zeros(3)), TypeError, "integer"),
    (lambda: B.summary(3), IndexError, "out of range"),
    (lambda: qw.Batch(M, 0), ValueError, "n must be >= 1"),
    (lambda: qw.Batch(M, 2, threads=0), ValueError, "threads = 0"),
    (lambda: qw.Batch([M, "x"]), TypeError, "models[1]"),
    (lambda: qw.Batch([M, M], n=3), ValueError, "2 models for n = 3"),
    (lambda: qw.wind(M, duration=-1), ValueError, "duration = -1 must be > 0 s"),
    (lambda: qw.wind(M, dt=0), ValueError, "dt = 0 must be > 0 s"),
    (lambda: qw.wind(M, rate=-2), ValueError, "rate = -2 must be >= 0 Hz"),
    (lambda: qw.Batch(M, 3, seeds=np.array([-1, 2, 3])), ValueError, "seeds[0] = -1"),
    (lambda: B.reset(seeds=np.array([1, -2, 3])), ValueError, "seeds[1] = -2"),
    (lambda: qw.Sim(M, seed=np.int64(-1)), ValueError, "seed must be an integer in 0 .. 2**64-1"),
    (lambda: qw.Batch(M, 3, seeds=[1.5, 2, 3]), TypeError, "integers"),
    (lambda: S.run(controller=lambda s, t: ("rates", "up")), TypeError, "the controller returned a str"),
    (lambda: S.run(controller=lambda s, t: 7.0), TypeError, "the controller returned a float"),
    (lambda: qw.Model.from_file(ROOT + "/scenarios"), IsADirectoryError, "is a directory"),
    (lambda: M.__setitem__("vehicle.inertia", np.zeros(2)), ValueError, "vehicle.inertia takes 3 values, got 2"),
    (lambda: M.__setitem__("vehicle.inertia", np.full((3, 1), 0.05)), ValueError,
     "vehicle.inertia takes 3 values, not an array of shape (3, 1)"),
    (lambda: M.__setitem__("scenario.init_pos", np.zeros(4)), ValueError, "scenario.init_pos takes 3 values, got 4"),
    (lambda: M.__setitem__("vehicle.mass", np.array([1.0, 2.0])), ValueError, "vehicle.mass takes 1 value, got 2"),
    (lambda: M.update({"vehicle.inertia": np.ones((2, 2))}), ValueError, "vehicle.inertia takes 3 values"),
    (lambda: qw.sweep(M, {"vehicle.inertia": [np.zeros(2)]}), ValueError, "vehicle.inertia takes 3 values"),
    (lambda: M["vehicle.mas"], KeyError, "did you mean 'vehicle.mass'"),
    (lambda: qw.wind(M, at=(1, 2)), ValueError, "at must be 3 numbers"),
    (lambda: qw.wind(M, path=(np.array([0.0, 1.0]), np.zeros((3, 3)))), ValueError, "path_pos must have shape"),
    (lambda: qw.wind(M, path=(np.array([1.0, 0.0]), np.zeros((2, 3)))), ValueError, "increase"),
    (lambda: qw.wind(M, path=(np.array([0.0, 1.0]), np.zeros((2, 3))), at=(0, 0, 0)), ValueError, "exclude"),
]


@pytest.mark.parametrize("call,exc,text", BAD, ids=[f"bad{i}" for i in range(len(BAD))])
def test_bad_input(call, exc, text):
    with pytest.raises(exc) as e:
        call()
    assert text in str(e.value)


def test_numpy_values_set_what_lists_set():
    """A numpy array (any numeric dtype), a 0-d array or a numpy scalar sets what a list or a
    number sets, for every way of setting a key (issue: only the first element was kept)."""
    m = qw.Model()
    m["vehicle.inertia"] = np.array([0.05, 0.05, 0.06])
    assert m["vehicle.inertia"] == (0.05, 0.05, 0.06)
    m["scenario.init_pos"] = np.array([1, 2, -30], dtype=np.int32)
    assert m["scenario.init_pos"] == (1.0, 2.0, -30.0)
    m["vehicle.inertia"] = np.array([0.04, 0.05, 0.07], dtype=np.float32)
    assert m["vehicle.inertia"] == tuple(float(x) for x in np.array([0.04, 0.05, 0.07], dtype=np.float32))
    m["vehicle.inertia"] = np.array(0.07)  # 0-d: every element, as one number
    assert m["vehicle.inertia"] == (0.07, 0.07, 0.07)
    m["vehicle.inertia"] = np.float64(0.08)
    assert m["vehicle.inertia"] == (0.08, 0.08, 0.08)
    m["vehicle.mass"] = np.float32(1.5)
    assert m["vehicle.mass"] == 1.5
    m["vehicle.rotors"] = np.int64(6)
    assert m["vehicle.rotors"] == 6
    m["wind.shear.enabled"] = np.bool_(False)
    assert m["wind.shear.enabled"] is False
    m["wind.turbulence.model"] = np.str_("von-karman")
    assert m["wind.turbulence.model"] == "von-karman"
    m.update({"wind.turbulence.sigma": np.array([1.0, 0.5, 0.25]), "scenario.init_vel": np.zeros(3)})
    assert m["wind.turbulence.sigma"] == (1.0, 0.5, 0.25)
    # every array parameter of doubles: a numpy array reads back element by element
    for p in qw.params():
        if p["type"] == "double" and p["count"] > 1:
            k = p["key"]
            x = qw.Model()
            vals = np.array(x[k], dtype=float)
            x[k] = vals[::-1].copy()
            assert x[k] == tuple(vals[::-1]), k


def test_numpy_values_in_a_sweep():
    """A grid value given as a numpy array flies as the list does, and the table's column holds
    the values flown."""
    base = qw.Model.hover()
    base["scenario.duration"] = 3.0
    base["scenario.stats_t0"] = 0.0
    base["wind.gust.t_start"] = 0.5
    a = qw.sweep(base, {"vehicle.inertia": [np.array([0.04, 0.04, 0.09])]}, seeds=[1], pandas=False)
    b = qw.sweep(base, {"vehicle.inertia": [[0.04, 0.04, 0.09]]}, seeds=[1], pandas=False)
    c = qw.sweep(base, {"vehicle.inertia": [0.04]}, seeds=[1], pandas=False)
    assert a["vehicle.inertia"].tolist() == [[0.04, 0.04, 0.09]]
    assert np.array_equal(a["attitude_std_deg"], b["attitude_std_deg"])
    assert not np.array_equal(a["attitude_std_deg"], c["attitude_std_deg"])
    assert c["vehicle.inertia"].tolist() == [[0.04, 0.04, 0.04]]
    if qw._pd is not None:
        df = qw.sweep(base, {"vehicle.inertia": [np.array([0.04, 0.04, 0.09])]}, seeds=[1])
        assert list(df["vehicle.inertia[2]"]) == [0.09]


def test_no_samples_no_deviation():
    """A run that diverges before the statistics window: every statistic is None / NaN (a
    standard deviation of no samples is not 0), in Sim's summary and Batch's table."""
    m = qw.Model.hover()
    m["scenario.duration"] = 6.0
    m["scenario.stats_t0"] = 5.0
    m["scenario.max_tilt"] = 0.5
    m["wind.gust.t_start"] = 0.0
    s = qw.Sim(m).run(seed=1).summary
    assert s["samples"] == 0 and s["diverged"]
    for key in ("position_std_m", "position_mean_error_m", "attitude_mean_deg", "attitude_std_deg"):
        assert all(v is None for v in s[key].values()), key
    assert s["max_position_error_m"] is None
    for lanes in (0, None):
        b = qw.Batch(m, 2, seeds=1, lanes=lanes)
        b.run()
        t = b.table(pandas=False)
        assert (t["samples"] == 0).all()
        for key in ("position_std_m", "attitude_std_deg", "position_mean_error_m"):
            assert np.isnan(t[key]).all(), (key, lanes)
        assert all(v is None for v in b.summary(0)["position_std_m"].values())


def test_bad_input_leaves_things_usable():
    m = qw.Model()
    with pytest.raises(ValueError):
        m["vehicle.inertia"] = [0.1, -1.0, 0.1]
    assert m["vehicle.inertia"] == (0.041, 0.041, 0.043)  # unchanged on failure
    S.reset(1)
    assert S.step(10) == 0
    assert len(BAD) >= 20


def test_sim_keeps_its_own_compiled_copy():
    m = qw.Model.track()
    sim = qw.Sim(m)
    m["wind.shear.v_ref"] = 9.0  # after the Sim was made: does not reach it
    got = sim.model
    assert isinstance(got, qw.Model) and got.compiled
    assert got["wind.shear.v_ref"] == 5.0 and got["scenario.kind"] == "track"
    assert isinstance(sim.run(seed=1).summary["samples"], int)
