"""Gridded wind fields from Python: the key wind.field.file, a file written by
quadwind.fields flown by Sim and Batch as `quadwind run` and `quadwind sweep` fly it."""
import os
import subprocess

import numpy as np
import pytest

import quadwind as qw
from conftest import read_csv_text

netCDF4 = pytest.importorskip("netCDF4")
from quadwind import fields  # noqa: E402


@pytest.fixture(scope="module")
def field_file(tmp_path_factory):
    """A staggered field of two frames: u rising with height, v varying with x, w small."""
    d = tmp_path_factory.mktemp("field")
    x = np.linspace(-60.0, 60.0, 13)
    y = np.linspace(-60.0, 60.0, 11)
    z = np.array([0.0, 2.0, 5.0, 10.0, 20.0, 40.0])  # stretched
    xu = np.concatenate([[x[0] - 5.0], 0.5 * (x[1:] + x[:-1]), [x[-1] + 5.0]])
    t = np.array([0.0, 40.0])
    zz, yy, xx = np.meshgrid(z, y, xu, indexing="ij")
    u = np.stack([2.0 + 0.2 * zz + 0.01 * yy, 2.5 + 0.25 * zz + 0.01 * yy])
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    v = np.stack([0.5 * np.sin(0.05 * xx), 0.6 * np.sin(0.05 * xx)])
    w = np.stack([0.05 * np.cos(0.1 * yy), 0.05 * np.cos(0.1 * yy)])
    path = str(d / "f.nc")
    fields.write_field(path, x, y, z, u, v, w, time=t, xu=xu)
    return path


def model(path, **sets):
    m = qw.Model.hover()
    m["wind.field.file"] = path
    m["wind.field.enabled"] = True
    m["wind.shear.enabled"] = False
    m["scenario.duration"] = 25.0
    m["scenario.stats_t0"] = 5.0
    m.update(sets)
    return m


def test_the_key(field_file, tmp_path):
    m = model(field_file)
    assert m["wind.field.file"] == os.path.realpath(field_file)
    assert "wind.field.file" in m
    assert qw.Model.hover()["wind.field.file"] == ""
    # the model's text names it, and reads back to the same model
    m2 = qw.Model.hover()
    m2.load(str(_save(m, tmp_path)))
    assert m2["wind.field.file"] == m["wind.field.file"] and m2 == m


def _save(m, tmp_path):
    p = tmp_path / "m.cfg"
    m.save(str(p))
    return p


@pytest.mark.parametrize("bad,exc,word", [
    ("nothere.nc", FileNotFoundError, "cannot open"),
    (3, TypeError, "str"),
])
def test_bad_files(bad, exc, word):
    m = qw.Model.hover()
    with pytest.raises(exc, match=word):
        m["wind.field.file"] = bad
    assert m["wind.field.file"] == ""


def test_not_netcdf(tmp_path):
    p = tmp_path / "junk.nc"
    p.write_bytes(os.urandom(200))
    with pytest.raises(ValueError, match="not a NetCDF file"):
        qw.Model.hover()["wind.field.file"] = str(p)


def test_enabled_without_file():
    m = qw.Model.hover()
    m["wind.field.enabled"] = True
    with pytest.raises(ValueError, match="no field given"):
        qw.Sim(m)


def test_sim_equals_quadwind_run(cli, field_file, tmp_path):
    """Every bit of the time series (17 digits), the field's columns included."""
    sets = ["wind.field.file=" + field_file, "wind.field.enabled=true", "wind.shear.enabled=false",
            "scenario.duration=25", "scenario.stats_t0=5", "wind.field.heading=60",
            "scenario.log_digits=17"]
    out = tmp_path / "run"
    args = [cli, "run", "--seed", "4", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    header, rows = read_csv_text(out / "timeseries.csv")
    m = model(field_file, **{"wind.field.heading": 60.0, "scenario.log_digits": 17})
    run = qw.Sim(m).run(seed=4)
    assert run.names == header and header[-3:] == ["field_x_mps", "field_y_mps", "field_z_mps"]
    assert np.array_equal(np.array([[float(x) for x in r] for r in rows]), run.data)
    assert np.abs(run["field_x_mps"]).max() > 1.0  # the field blows


def test_batch_places_each_vehicle(field_file):
    """A batch of placements (each vehicle its own origin and gain) equals each flown alone."""
    ms = []
    for j in range(5):
        ms.append(model(field_file, **{"wind.field.origin": (3.0 * j, -2.0 * j, 0.0),
                                       "wind.field.gain": 0.6 + 0.2 * j}))
    b = qw.Batch(ms, seeds=[1, 2, 3, 4, 5], lanes=1)
    b.run()
    t = b.table(pandas=False)
    for j, m in enumerate(ms):
        s = qw.Sim(m).run(seed=j + 1).summary
        assert t["position_std_m"][j, 0] == s["position_std_m"]["x"]
    assert len(set(t["position_std_m"][:, 0])) == 5  # the placements differ
