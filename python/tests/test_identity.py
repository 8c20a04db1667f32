"""The same scenario and seed from Python and from the C side give bit-identical runs."""
import json
import os
import subprocess

import numpy as np
import pytest

import quadwind as qw
from conftest import ROOT, fmt9, read_csv_text

CASES = [
    # (scenario file or None, preset, --set list, seed)
    (None, "hover", ["scenario.duration=24", "scenario.log_rate=1000"], 7),
    (None, "track", ["scenario.duration=22", "scenario.log_rate=200"], 3),
    (os.path.join(ROOT, "vehicles", "iris.cfg"), "hover",
     ["scenario.duration=22", "wind.turbulence.model=von-karman", "scenario.log_rate=500"], 11),
    (os.path.join(ROOT, "vehicles", "hexacopter.cfg"), "hover",
     ["scenario.duration=22", "wind.turbulence.model=dryden-mil-f-8785c", "wind.turbulence.params=mil",
      "wind.turbulence.severity=moderate", "scenario.log_rate=100"], 5),
]


def model_of(file, preset, sets):
    m = qw.Model.from_file(file, preset) if file else (
        qw.Model.track() if preset == "track" else qw.Model.hover())
    for s in sets:
        k, v = s.split("=", 1)
        m[k] = v
    return m


def tool_run(cli, out, file, preset, sets, seed):
    """`quadwind run` of the case into out: timeseries.csv's header and rows as text."""
    args = [cli, "run"] + ([file] if file else []) + ["--preset", preset, "--seed", str(seed),
                                                      "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    return read_csv_text(out / "timeseries.csv")


@pytest.mark.parametrize("file,preset,sets,seed", CASES)
def test_timeseries_equals_quadwind_run(cli, tmp_path, file, preset, sets, seed):
    out = tmp_path / "run"
    header, rows = tool_run(cli, out, file, preset, sets, seed)
    run = qw.Sim(model_of(file, preset, sets)).run(seed=seed)
    assert run.names == header
    assert len(run) == len(rows)
    mine = [[fmt9(x) for x in r] for r in run.data]
    assert mine == rows  # every value, as the tool prints it
    summ = json.loads((out / "summary.json").read_text())
    for key in ("scenario", "case", "seed", "samples", "diverged", "steps", "commands_clamped"):
        assert run.summary[key] == summ[key], key
    for key in ("position_std_m", "position_mean_error_m", "attitude_mean_deg", "attitude_std_deg"):
        for ax, v in summ[key].items():
            assert fmt9(run.summary[key][ax]) == fmt9(v), (key, ax)
    assert fmt9(run.summary["max_position_error_m"]) == fmt9(summ["max_position_error_m"])


@pytest.mark.parametrize("file,preset,sets,seed", CASES)
def test_full_precision_equals_the_cmake_library(fly_c, file, preset, sets, seed):
    """Every double of the state, the rotor speeds and the wind, every step, against the
    library as CMake builds it (LTO, Release), flown with qw_step from C."""
    if preset == "track":
        pytest.skip("the C reference starts from the hover preset")
    m = model_of(file, preset, sets)
    n = 4000
    t, state, omega, wind = fly_c(file, seed, n, sets, n_rotor=m.n_rotor)
    sim = qw.Sim(m, seed=seed)
    got_t, got_s, got_o, got_w = [sim.time], [sim.state.copy()], [sim.omega.copy()], [sim.wind.copy()]
    for _ in range(n):
        if sim.step():
            break
        got_t.append(sim.time)
        got_s.append(sim.state.copy())
        got_o.append(sim.omega.copy())
        got_w.append(sim.wind.copy())
    assert np.array_equal(np.array(got_t), t)
    assert np.array_equal(np.array(got_s), state)  # bit for bit (== on doubles)
    assert np.array_equal(np.array(got_o), omega)
    assert np.array_equal(np.array(got_w), wind)
    assert len(t) == n + 1


def test_divergence_row_as_the_tool(cli, tmp_path):
    """A run that diverges: the tool's last row is the diverged state, and so is ours."""
    sets = ["scenario.duration=30", "scenario.log_rate=10", "wind.gust.v_peak=60",
            "wind.gust.t_start=1"]
    out = tmp_path / "div"
    args = [cli, "run", "--seed", "2", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True)
    assert p.returncode == 3, p.stderr
    header, rows = read_csv_text(out / "timeseries.csv")
    run = qw.Sim(model_of(None, "hover", sets)).run(seed=2)
    assert run.diverged != 0 and run.summary["diverged"]
    assert [[fmt9(x) for x in r] for r in run.data] == rows
    summ = json.loads((out / "summary.json").read_text())
    assert summ["divergence"]["reason"] == run.summary["divergence"]["reason"]


def test_wind_equals_quadwind_wind(cli, tmp_path):
    out = tmp_path / "wind"  # --out is a folder: the tool writes wind/wind.csv
    sets = ["wind.turbulence.model=von-karman", "wind.turbulence.t_start=0"]
    args = [cli, "wind", "--seed", "4", "--duration", "8", "--rate", "50", "--at", "1,2,-30",
            "--vel", "3,0,0", "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    header, rows = read_csv_text(out / "wind.csv")
    m = model_of(None, "hover", sets)
    w = qw.wind(m, seed=4, duration=8, rate=50, at=(1, 2, -30), vel=(3, 0, 0))
    assert w.names == header
    assert [[fmt9(x) for x in r] for r in w.data] == rows


def test_wind_along_a_path_equals_quadwind_wind(cli, tmp_path):
    # a run's time series as the path, as docs/wind.md describes
    run_dir = tmp_path / "run"
    subprocess.run([cli, "run", "--seed", "9", "--out", str(run_dir), "--set",
                    "scenario.duration=24", "--set", "scenario.log_rate=1000"],
                   check=True, capture_output=True)
    out = tmp_path / "wind"
    subprocess.run([cli, "wind", "--seed", "9", "--path", str(run_dir / "timeseries.csv"),
                    "--set", "scenario.duration=24", "--rate", "0", "--out", str(out)],
                   check=True, capture_output=True)
    header, rows = read_csv_text(out / "wind.csv")
    m = qw.Model.hover()
    m["scenario.duration"] = 24
    m["scenario.log_rate"] = 1000
    run = qw.Sim(m).run(seed=9)
    # the path as the tool read it: from the CSV's text
    csv = np.array([[float(x) for x in r] for r in read_csv_text(run_dir / "timeseries.csv")[1]])
    i = {n: k for k, n in enumerate(run.names)}
    path = (np.ascontiguousarray(csv[:, i["t_s"]]),
            np.ascontiguousarray(csv[:, [i["x_m"], i["y_m"], i["z_m"]]]),
            np.ascontiguousarray(csv[:, [i["vx_mps"], i["vy_mps"], i["vz_mps"]]]))
    w = qw.wind(m, seed=9, rate=0, path=path)
    assert [[fmt9(x) for x in r] for r in w.data] == rows
    # and the wind the run flew in, at full precision (one row per step)
    assert np.array_equal(w["wind_x_mps"], run["wind_x_mps"]) or \
        np.max(np.abs(w["wind_x_mps"] - run["wind_x_mps"])) < 1e-6  # the path is 9-digit text


def test_log_rate_zero_as_the_tool(cli, tmp_path):
    # scenario.log_rate = 0: no time series, in the tool (no timeseries.csv) and in Sim.run()
    # (no rows), the same summary; every=k still keeps rows
    out = tmp_path / "run"
    subprocess.run([cli, "run", "--out", str(out), "--set", "scenario.duration=22", "--set",
                    "scenario.log_rate=0"], check=True, capture_output=True)
    assert not (out / "timeseries.csv").exists()
    m = qw.Model.hover()
    m["scenario.duration"] = 22
    m["scenario.log_rate"] = 0
    run = qw.Sim(m).run(seed=1)
    assert run.data.shape == (0, len(run.names))
    tool = json.loads((out / "summary.json").read_text())
    assert run.summary["position_std_m"]["x"] == pytest.approx(tool["position_std_m"]["x"], rel=1e-8)
    assert run.summary["steps"] == tool["steps"] == 22000
    assert qw.Sim(m).run(seed=1, every=1000).data.shape[0] == 23


@pytest.mark.parametrize("file,preset,sets,seed", CASES)
def test_seventeen_digits_equal_every_bit(cli, tmp_path, file, preset, sets, seed):
    """scenario.log_digits = 17: timeseries.csv carries every double of the run exactly, so
    the files show full identity (the default 9 digits show it at 9)."""
    sets = sets + ["scenario.log_digits=17"]
    out = tmp_path / "run"
    header, rows = tool_run(cli, out, file, preset, sets, seed)
    run = qw.Sim(model_of(file, preset, sets)).run(seed=seed)
    assert run.names == header
    tool = np.array([[float(x) for x in r] for r in rows])
    assert tool.shape == run.data.shape
    assert np.array_equal(tool, run.data)  # == on doubles: every bit
    assert any(len(x.lstrip("-").replace(".", "").split("e")[0]) > 9 for x in rows[-1])
