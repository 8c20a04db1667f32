"""runs.h5 of `quadwind sweep --format both`, read with h5py as a user would
(docs/campaigns.md, "runs.h5"): the same runs as runs.csv, column by column and
bit for bit, with their units, chunked and compressed."""
import csv
import os
import subprocess

import numpy as np
import pytest

from conftest import ROOT

h5py = pytest.importorskip("h5py", reason="h5py not installed (apt-get install python3-h5py)")

CFG = os.path.join(ROOT, "tests", "campaign", "layouts.cfg")


@pytest.fixture(scope="module")
def folder(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "layouts"
    p = subprocess.run([cli, "sweep", CFG, "--format", "both", "--jobs", "2", "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    if p.returncode == 2 and "without HDF5" in p.stderr:
        pytest.skip("this quadwind was built without HDF5")
    assert p.returncode == 0, p.stderr
    return out


def test_h5_is_the_csv(folder):
    with open(folder / "runs.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    with h5py.File(folder / "runs.h5", "r") as f:
        assert f.attrs["columns"].split(",") == header
        assert f.attrs["runs"] == len(rows) == 320
        assert f.attrs["campaign"] == "layouts"
        by_column = {f[name].attrs["column"]: f[name] for name in f}
        assert sorted(by_column) == sorted(header)
        for j, column in enumerate(header):
            data = by_column[column][:]
            text = [r[j] for r in rows]
            if data.dtype.kind == "f":
                # empty fields are NaN; every other value is the CSV's, bit for bit
                want = np.array([float(t) if t else np.nan for t in text])
                assert np.array_equal(data, want, equal_nan=True), column
            elif data.dtype.kind in "iu":
                assert [int(v) for v in data] == [int(t) for t in text], column
            else:
                assert [v.decode() for v in data] == text, column


def test_h5_units_and_layout(folder):
    with h5py.File(folder / "runs.h5", "r") as f:
        assert f["position_std_x_m"].attrs["unit"] == "m"
        assert f["attitude_std_roll_deg"].attrs["unit"] == "deg"
        assert f["divergence_time_s"].attrs["unit"] == "s"
        assert f["wind.shear.v_ref"].attrs["unit"] == "m/s"
        assert f["wind.shear.v_ref"].attrs["column"] == "wind.shear.v_ref [m/s]"
        assert f["aero.case"].attrs["unit"] == ""
        assert f["run"].dtype == np.int64 and f["seed"].dtype == np.uint64
        for name in f:
            d = f[name]
            assert d.ndim == 1 and d.maxshape == (None,), name
            assert d.chunks is not None and d.compression == "gzip" and d.shuffle, name
        # the runs that diverged have a reason and a time; the others neither
        div = f["diverged"][:].astype(bool)
        assert div.any() and not div.all()
        assert np.all(np.isnan(f["divergence_time_s"][:][~div]))
        assert np.all(np.isfinite(f["divergence_time_s"][:][div]))
        assert set(v.decode() for v in f["divergence"][:][div]) <= {"tilt", "position", "rate",
                                                                   "ground", "nonfinite"}
        assert set(f["divergence"][:][~div]) == {b""}
