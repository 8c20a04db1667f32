"""Every divergence code comes through Sim, Batch, sweep and the summaries with its code and
its name in the files (the library's one list, QW_DIVERGENCE_LIST)."""
import atexit
import os
import tempfile

import numpy as np
import pytest

import quadwind as qw


def base():
    m = qw.Model.hover()
    m["scenario.duration"] = 3.0
    m["scenario.stats_t0"] = 0.0
    for k in ("wind.shear.t_start", "wind.gust.t_start", "wind.turbulence.t_start"):
        m[k] = 0.0
    return m


# each code, and what provokes it with the model's own controller
OWN = {
    "tilt": {"scenario.max_tilt": 0.5},
    "position": {"scenario.max_pos_error": 0.01},
    "rate": {"scenario.max_rate": 0.5},
    "ground": {"scenario.ground_h": 4.9, "scenario.init_vel": [0.0, 0.0, 2.0]},
    "nonfinite": {"wind.shear.v_vertical": 1e200},  # a wind whose drag overflows the state
}


# a measured wind series of 1 s (a field of one point): past its last frame, outside = stop
def _series():
    fd, path = tempfile.mkstemp(suffix=".csv")
    with os.fdopen(fd, "w") as f:
        f.write("t,u,v,w\n0,1,0,0\n1,2,0,0\n")
    atexit.register(os.remove, path)
    return path


OWN["field"] = {"wind.field.file": _series(), "wind.field.enabled": True, "wind.field.outside": "stop"}


def model(name):
    m = base()
    m.update(OWN[name])
    return m


def test_the_list():
    assert qw.DIVERGENCES[0] == ""
    assert set(qw.DIVERGENCES[1:]) == set(OWN) | {"command"}
    for code, name in enumerate(qw.DIVERGENCES):
        assert qw.divergence_code_name(code) == name
        assert qw.divergence_parse(name) == code
        if name:
            assert getattr(qw._core, "DIV_" + name.upper()) == code
    with pytest.raises(ValueError, match="not a divergence code"):
        qw.divergence_code_name(len(qw.DIVERGENCES))
    with pytest.raises(ValueError, match="'storm' is not a divergence name"):
        qw.divergence_parse("storm")


def check_summary(s, name):
    code = qw.divergence_parse(name)
    assert s["diverged"] is True
    assert s["divergence"]["code"] == code and s["divergence"]["name"] == name
    assert s["divergence"]["reason"] == qw.divergence_name(code)


@pytest.mark.parametrize("name", sorted(OWN))
def test_own_controller_codes(name):
    code = qw.divergence_parse(name)
    m = model(name)
    run = qw.Sim(m).run(seed=3)
    assert run.diverged == code
    check_summary(run.summary, name)
    for lanes in (0, None):  # alone and on the batched step
        b = qw.Batch(m, 3, seeds=3, threads=2, lanes=lanes)
        b.run()
        assert list(b.code) == [code] * 3 and b.ended.all()
        check_summary(b.summary(0), name)
        t = b.table(pandas=False)
        assert list(t["diverged"]) == [code] * 3 and list(t["divergence"]) == [name] * 3
    t = qw.sweep(base(), {k: [v] for k, v in OWN[name].items()}, seeds=[3, 4], pandas=False)
    assert list(t["diverged"]) == [code] * 2 and list(t["divergence"]) == [name] * 2


def test_command_code():
    """controller.on_limit = "stop": a command past the vehicle's limits ends the run."""
    m = base()
    m["controller.on_limit"] = "stop"
    over = 2.0 * m.limits()["thrust_max"]
    code = qw.divergence_parse("command")
    run = qw.Sim(m).run(seed=1, controller=lambda s, t: ("attitude", [over, 0.0, 0.0, 0.0]))
    assert run.diverged == code
    check_summary(run.summary, "command")
    for lanes in (0, 1):
        b = qw.Batch(m, 2, seeds=1, lanes=lanes)
        act = np.array([[over, 0, 0, 0], [m["vehicle.mass"] * m["env.gravity"], 0, 0, 0]])
        b.step(act, level="attitude", n=10)
        assert list(b.code) == [code, 0]
        check_summary(b.summary(0), "command")
        assert b.summary(1)["divergence"] is None
        assert list(b.table(pandas=False)["divergence"]) == ["command", ""]
