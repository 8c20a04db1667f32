"""quadwind.fields: the wind-field NetCDF layout (write_field) and the converters from point
clouds, PALM, WRF and VTK (docs/wind-field-converters.md). Every input is made here."""
import datetime
import importlib.util
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

try:
    from quadwind import fields
except ImportError:  # the source tree without the C extension: the module needs only numpy
    _SRC = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        "quadwind", "fields.py")
    _spec = importlib.util.spec_from_file_location("quadwind_fields", _SRC)
    fields = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(fields)

with warnings.catch_warnings():  # Debian's netCDF4 says numpy's ndarray grew: harmless
    warnings.filterwarnings("ignore", "numpy.ndarray size changed", RuntimeWarning)
    import netCDF4  # noqa: E402  (python3-netcdf4)

G = 9.81


def read(path):
    """Every variable (values, dimensions, attributes) and the global attributes of a file."""
    with netCDF4.Dataset(path) as ds:
        ds.set_auto_mask(False)
        out = {"_global": {k: ds.getncattr(k) for k in ds.ncattrs()}, "_format": ds.file_format,
               "_dims": {k: len(d) for k, d in ds.dimensions.items()}}
        for name, var in ds.variables.items():
            out[name] = {"values": np.array(var[:]), "dims": var.dimensions,
                         "dtype": var.dtype, "attrs": {k: var.getncattr(k) for k in var.ncattrs()}}
    return out


def grid(nx=4, ny=3, nz=2):
    return np.arange(nx) * 2.0 - 1.0, np.arange(ny) * 3.0 + 0.5, np.arange(nz) * 5.0 + 1.0


# --- write_field: the layout -----------------------------------------------------------------

COORD_ATTRS = {"time": ("T", "s"), "x": ("X", "m"), "y": ("Y", "m"), "z": ("Z", "m"),
               "xu": ("X", "m"), "yv": ("Y", "m"), "zw": ("Z", "m")}
COMP_ATTRS = {"u": "eastward_wind", "v": "northward_wind", "w": "upward_air_velocity"}


def check_layout(f, dims):
    """Every attribute of the layout, and no fill value anywhere."""
    assert f["_format"] in ("NETCDF4", "NETCDF4_CLASSIC", "NETCDF3_CLASSIC", "NETCDF3_64BIT")
    for c, standard in COMP_ATTRS.items():
        assert f[c]["dims"] == dims[c]
        assert f[c]["dtype"] == np.float64
        assert f[c]["attrs"]["standard_name"] == standard
        assert f[c]["attrs"]["units"] == "m s-1"
        assert np.isfinite(f[c]["values"]).all()
    names = {d for c in COMP_ATTRS for d in dims[c]}
    assert set(f["_dims"]) == names
    for d in names:
        axis, units = COORD_ATTRS[d]
        v = f[d]
        assert v["dims"] == (d,) and v["dtype"] == np.float64
        assert v["attrs"]["axis"] == axis and v["attrs"]["units"] == units
        if axis == "Z":
            assert v["attrs"]["positive"] == "up"
        else:
            assert "positive" not in v["attrs"]
        assert v["values"].size == f["_dims"][d]
        assert np.all(np.diff(v["values"]) > 0)
    for name, v in f.items():
        if not name.startswith("_"):
            assert "_FillValue" not in v["attrs"] and "missing_value" not in v["attrs"], name


def test_write_field_centred_round_trip(tmp_path):
    x, y, z = grid()
    t = np.array([0.0, 0.5, 2.0])
    rng = np.random.default_rng(1)
    u, v, w = (rng.normal(size=(3, 2, 3, 4)) for _ in range(3))
    p = tmp_path / "f.nc"
    assert fields.write_field(p, x, y, z, u, v, w, t, attrs={"source": "test", "n": 3}) == p
    f = read(p)
    dims = {c: ("time", "z", "y", "x") for c in "uvw"}
    check_layout(f, dims)
    for name, a in (("x", x), ("y", y), ("z", z), ("time", t), ("u", u), ("v", v), ("w", w)):
        assert np.array_equal(f[name]["values"], a), name
    assert f["_global"]["source"] == "test" and f["_global"]["n"] == 3
    assert "comment" not in f["_global"]


def test_write_field_steady(tmp_path):
    x, y, z = grid()
    u = np.arange(24.0).reshape(2, 3, 4)
    for shape in ((2, 3, 4), (1, 2, 3, 4)):
        p = tmp_path / f"s{len(shape)}.nc"
        fields.write_field(p, x, y, z, u.reshape(shape), -u.reshape(shape), 2 * u.reshape(shape))
        f = read(p)
        check_layout(f, {c: ("time", "z", "y", "x") for c in "uvw"})
        assert f["time"]["values"].tolist() == [0.0]
        assert np.array_equal(f["u"]["values"][0], u) and np.array_equal(f["w"]["values"][0], 2 * u)
    p = tmp_path / "t1.nc"  # one frame at a given time: 3-D arrays too
    fields.write_field(p, x, y, z, u, u, u, [7.5])
    assert read(p)["time"]["values"].tolist() == [7.5]


def test_write_field_staggered_round_trip(tmp_path):
    x, y, z = grid()
    xu, yv, zw = np.arange(5) * 2.0 - 2.0, np.arange(4) * 3.0 - 1.0, np.arange(3) * 5.0 - 1.5
    t = np.array([10.0, 20.0])
    rng = np.random.default_rng(2)
    u = rng.normal(size=(2, 2, 3, 5))
    v = rng.normal(size=(2, 2, 4, 4))
    w = rng.normal(size=(2, 3, 3, 4))
    p = tmp_path / "c.nc"
    fields.write_field(p, x, y, z, u, v, w, t, xu=xu, yv=yv, zw=zw)
    f = read(p)
    check_layout(f, {"u": ("time", "z", "y", "xu"), "v": ("time", "z", "yv", "x"),
                     "w": ("time", "zw", "y", "x")})
    for name, a in (("xu", xu), ("yv", yv), ("zw", zw), ("u", u), ("v", v), ("w", w), ("z", z)):
        assert np.array_equal(f[name]["values"], a), name
    # x alone staggered (one component on its own grid, the others centred)
    p = tmp_path / "xu.nc"
    fields.write_field(p, x, y, z, u, v[:, :, :3], w[:, :2], t, xu=xu)
    f = read(p)
    check_layout(f, {"u": ("time", "z", "y", "xu"), "v": ("time", "z", "y", "x"),
                     "w": ("time", "z", "y", "x")})


def _good():
    x, y, z = grid()
    a = np.zeros((2, 2, 3, 4))
    return dict(x=x, y=y, z=z, u=a, v=a, w=a, time=[0.0, 1.0])


WRITE_BAD = [
    ("x", {"x": [0.0, 2.0, 1.0, 3.0]}, "increasing"),
    ("x", {"x": [0.0, 1.0, 1.0, 3.0]}, "increasing"),
    ("y", {"y": [0.0, np.nan, 1.0]}, "finite"),
    ("z", {"z": [[0.0, 1.0]]}, "1-D"),
    ("x", {"x": []}, "1-D"),
    ("x", {"x": ["a", "b", "c", "d"]}, "numbers"),
    ("u", {"u": np.zeros((2, 2, 3, 5))}, "shape"),
    ("v", {"v": np.full((2, 2, 3, 4), np.nan)}, "finite"),
    ("w", {"w": np.where(np.arange(4) == 3, np.inf, 0.0) * np.ones((2, 2, 3, 1))}, "finite"),
    ("u", {"u": np.zeros((2, 3, 4))}, "shape"),  # 3-D arrays are one frame, time has two
    ("time", {"time": [1.0, 0.0]}, "increasing"),
    ("time", {"time": None}, "steady"),
    ("u", {"time": [0.0, 1.0, 2.0]}, "shape"),
    ("u", {"xu": np.arange(5.0)}, "shape"),  # u is on x, not on the given xu
    ("xu", {"xu": [1.0, 0.0]}, "increasing"),
    ("yv", {"yv": [np.nan]}, "finite"),
    ("zw", {"zw": np.zeros((1, 1))}, "1-D"),
    ("u", {"u": np.full((2, 2, 3, 4), 9.969209968386869e36)}, "fill value"),  # netCDF's default
    ("x", {"x": [0.0, 1.0, 2.0, 9.969209968386869e36]}, "fill value"),
    ("attrs", {"attrs": ["comment"]}, "mapping"),
    ("attrs", {"attrs": {"comment": {"a": 1}}}, "string"),
    ("attrs", {"attrs": {1: "a"}}, "names"),
    ("u", {"u": np.full((2, 2, 3, 4), 1j)}, "real"),
]


@pytest.mark.parametrize("arg,change,word", WRITE_BAD)
def test_write_field_refuses(tmp_path, arg, change, word):
    kw = _good()
    kw.update(change)
    p = tmp_path / "bad.nc"
    with pytest.raises(ValueError) as e:
        fields.write_field(p, kw.pop("x"), kw.pop("y"), kw.pop("z"), kw.pop("u"), kw.pop("v"),
                           kw.pop("w"), kw.pop("time"), **kw)
    msg = str(e.value)
    assert msg.startswith(arg + ":") and word in msg, msg
    assert not p.exists()  # checked before the file is opened


# --- from_points ---------------------------------------------------------------------------

A0 = np.array([1.0, -2.0, 0.5])
A = np.array([[0.3, -0.2, 0.1], [0.05, 0.4, -0.3], [-0.1, 0.02, 0.25]])


def linear(p):
    """An analytic linear field (m/s) at positions p (N x 3, m)."""
    return A0 + p @ A.T


def box_cloud(n=400, lo=(0.0, 0.0, 0.0), hi=(10.0, 8.0, 5.0), seed=3):
    """Random points in a box and its corners (the hull is the box)."""
    rng = np.random.default_rng(seed)
    lo, hi = np.array(lo), np.array(hi)
    corners = np.array([[a, b, c] for a in (0, 1) for b in (0, 1) for c in (0, 1)], float)
    return np.vstack([lo + rng.random((n, 3)) * (hi - lo), lo + corners * (hi - lo)])


def grid_points(x, y, z):
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    return np.stack([xx, yy, zz], axis=-1)  # (nz, ny, nx, 3)


def test_from_points_linear_field(tmp_path):
    pts = box_cloud()
    x, y, z = np.linspace(0.5, 9.5, 7), np.linspace(0.5, 7.5, 5), np.linspace(0.25, 4.75, 4)
    p = tmp_path / "p.nc"
    fields.from_points(p, pts, linear(pts), x, y, z)
    f = read(p)
    check_layout(f, {c: ("time", "z", "y", "x") for c in "uvw"})
    want = linear(grid_points(x, y, z).reshape(-1, 3)).reshape(4, 5, 7, 3)
    for c, name in enumerate("uvw"):
        np.testing.assert_allclose(f[name]["values"][0], want[..., c], rtol=0, atol=1e-9)
    assert f["time"]["values"].tolist() == [0.0]
    assert "comment" not in f["_global"]
    assert f["_global"]["source"] == "point cloud of 408 points, griddata linear"


def test_from_points_outside_hull_fill(tmp_path):
    pts = box_cloud()
    x, y, z = np.array([1.0, 5.0, 12.0]), np.array([2.0, 4.0]), np.array([1.0, 7.0])
    inside = (x[None, None, :] < 10) & (z[:, None, None] < 5) & (y[None, :, None] < 8)
    want = linear(grid_points(x, y, z).reshape(-1, 3)).reshape(2, 2, 3, 3)
    for fill in (0.0, -1.5):
        p = tmp_path / f"f{fill}.nc"
        fields.from_points(p, pts, linear(pts), x, y, z, fill=fill)
        f = read(p)
        for c, name in enumerate("uvw"):
            got = f[name]["values"][0]
            np.testing.assert_allclose(got[inside], want[..., c][inside], atol=1e-9)
            assert np.all(got[~inside] == fill)
        n_out = int((~inside).sum())
        assert f["_global"]["comment"] == (f"{n_out} of 12 grid points outside the convex hull "
                                           f"of the points set to {fill:g} m s-1 (fill)")
    with pytest.raises(ValueError, match="fill: None refuses holes.*outside the convex hull"):
        fields.from_points(tmp_path / "n.nc", pts, linear(pts), x, y, z, fill=None)
    assert not (tmp_path / "n.nc").exists()
    # a user's comment is kept, the fill's appended
    p = tmp_path / "c.nc"
    fields.from_points(p, pts, linear(pts), x, y, z, attrs={"comment": "mine"})
    assert read(p)["_global"]["comment"].startswith("mine; 8 of 12 grid points")


def test_from_points_nearest_and_flat_cloud(tmp_path):
    pts = box_cloud(n=50)
    vel = linear(pts)
    x, y, z = np.array([-5.0, 3.0, 20.0]), np.array([1.0]), np.array([2.0, 9.0])
    p = tmp_path / "n.nc"
    fields.from_points(p, pts, vel, x, y, z, method="nearest", fill=None)  # no holes
    f = read(p)
    g = grid_points(x, y, z).reshape(-1, 3)
    nearest = np.argmin(((g[:, None, :] - pts[None]) ** 2).sum(-1), axis=1)
    for c, name in enumerate("uvw"):
        assert np.array_equal(f[name]["values"][0].ravel(), vel[nearest, c])
    # a horizontal slice (every z = 2): interpolated in x and y, other heights are holes
    rng = np.random.default_rng(4)
    sl = np.column_stack([rng.random(200) * 10, rng.random(200) * 8, np.full(200, 2.0)])
    sl = np.vstack([sl, [[0, 0, 2], [10, 0, 2], [0, 8, 2], [10, 8, 2]]])
    x, y = np.linspace(1, 9, 5), np.linspace(1, 7, 4)
    p = tmp_path / "s.nc"
    fields.from_points(p, sl, linear(sl), x, y, [2.0], fill=None)
    want = linear(grid_points(x, y, [2.0]).reshape(-1, 3)).reshape(1, 4, 5, 3)
    f = read(p)
    for c, name in enumerate("uvw"):
        np.testing.assert_allclose(f[name]["values"][0], want[..., c], atol=1e-9)
    p = tmp_path / "s2.nc"
    fields.from_points(p, sl, linear(sl), x, y, [1.0, 2.0])
    f = read(p)
    assert np.all(f["u"]["values"][0, 0] == 0.0)
    np.testing.assert_allclose(f["u"]["values"][0, 1], want[0, ..., 0], atol=1e-9)
    assert "20 of 40 grid points off the plane or line of the points" in f["_global"]["comment"]


def test_from_points_max_distance(tmp_path):
    pts = box_cloud(n=3000, seed=5)
    gap = np.all(np.abs(pts - [5.0, 4.0, 2.5]) < [2.0, 2.0, 1.5], axis=1)  # a "building"
    pts = pts[~gap]
    x, y, z = np.array([1.0, 5.0, 9.0]), np.array([4.0]), np.array([2.5])
    p = tmp_path / "d.nc"
    fields.from_points(p, pts, linear(pts), x, y, z, max_distance=1.0, fill=0.0)
    f = read(p)
    u = f["u"]["values"][0, 0, 0]
    want = linear(grid_points(x, y, z).reshape(-1, 3))[:, 0]
    assert u[1] == 0.0
    np.testing.assert_allclose(u[[0, 2]], want[[0, 2]], atol=1e-9)
    assert f["_global"]["comment"] == "1 of 3 grid points farther than 1 m from every point " \
                                      "set to 0 m s-1 (fill)"
    with pytest.raises(ValueError, match="farther than 1 m"):
        fields.from_points(tmp_path / "e.nc", pts, linear(pts), x, y, z, max_distance=1, fill=None)


def _pts_ok():
    pts = box_cloud(n=20)
    x, y, z = grid()
    return dict(points=pts, velocities=linear(pts), x=np.linspace(1, 9, 3), y=y, z=[1.0, 2.0])


POINTS_BAD = [
    ("points", {"points": np.zeros((10, 2))}, "N x 3"),
    ("points", {"points": np.zeros(3)}, "N x 3"),
    ("points", {"points": np.where(np.arange(28)[:, None] == 5, np.nan, box_cloud(n=20))}, "row 5"),
    ("velocities", {"velocities": np.zeros((27, 3))}, "rows"),
    ("velocities", {"velocities": np.full((28, 3), np.inf)}, "finite"),
    ("points", {"points": np.zeros((28, 3))}, "coincide"),
    ("points", {"points": np.array([[a, b, a + b] for a in range(4) for b in range(7)], float)},
     "triangulated"),  # all in the plane z = x + y
    ("method", {"method": "cubic"}, "cubic"),
    ("fill", {"fill": float("nan")}, "finite"),
    ("fill", {"fill": "zero"}, "number"),
    ("fill", {"fill": True}, "bool"),
    ("max_distance", {"max_distance": -1.0}, "> 0"),
    ("max_distance", {"max_distance": "far"}, "distance"),
    ("x", {"x": [3.0, 1.0]}, "increasing"),
    ("z", {"z": [np.inf]}, "finite"),
    ("attrs", {"attrs": 3}, "mapping"),
]


@pytest.mark.parametrize("arg,change,word", POINTS_BAD)
def test_from_points_refuses(tmp_path, arg, change, word):
    kw = _pts_ok()
    kw.update(change)
    p = tmp_path / "bad.nc"
    with pytest.raises(ValueError) as e:
        fields.from_points(p, kw.pop("points"), kw.pop("velocities"), kw.pop("x"), kw.pop("y"),
                           kw.pop("z"), **kw)
    msg = str(e.value)
    assert msg.startswith(arg + ":") and word in msg, msg
    assert not p.exists()


def test_from_points_csv(tmp_path):
    pts = box_cloud(n=100)
    vel = linear(pts)
    csv = tmp_path / "cloud.csv"
    with open(csv, "w") as fh:
        fh.write("# exported cloud\n\"W\", v ,u,id,z,x,y\n")
        for i, (q, s) in enumerate(zip(pts, vel)):
            fh.write(f"{s[2]!r},{s[1]!r},{s[0]!r},{i},{q[2]!r},{q[0]!r},{q[1]!r}\n")
    x, y, z = np.linspace(1, 9, 4), np.linspace(1, 7, 3), np.array([1.0, 4.0])
    fields.from_points_csv(tmp_path / "a.nc", csv, x, y, z)
    fields.from_points(tmp_path / "b.nc", pts, vel, x, y, z)
    a, b = read(tmp_path / "a.nc"), read(tmp_path / "b.nc")
    for name in "uvw":
        assert np.array_equal(a[name]["values"], b[name]["values"])
    assert a["_global"]["source"] == "cloud.csv: 108 points, griddata linear"


@pytest.mark.parametrize("text,word", [
    ("x,y,z,u,v\n0,0,0,1,1\n", "no column 'w'"),
    ("x,y,z,u,v,w,x\n0,0,0,1,1,1,0\n", "more than one column 'x'"),
    ("x,y,z,u,v,w\n0,0,0,1,a,1\n", "could not convert"),
    ("x,y,z,u,v,w\n", "no rows"),
    ("# nothing\n\n", "no header"),
])
def test_from_points_csv_refuses(tmp_path, text, word):
    csv = tmp_path / "c.csv"
    csv.write_text(text)
    with pytest.raises(ValueError) as e:
        fields.from_points_csv(tmp_path / "o.nc", csv, [0.0, 1.0], [0.0], [0.0])
    assert str(e.value).startswith("csv_path:") and word in str(e.value), str(e.value)


# --- PALM ----------------------------------------------------------------------------------

def make_palm(path, fill_attr=-9999.0, dtype="f4", nt=3):
    """A PALM-like 3-D output file: dx = 2, dy = 3, dz = 1; u, v, w on their own grids,
    values k + 10 j + 100 i + 1000 frame + the component (exact in float32), -9999 below the
    surface (k = 0) at one column, -999999 at one point of w."""
    nx, ny, nz = 5, 3, 4
    dx, dy, dz = 2.0, 3.0, 1.0
    coords = {"time": np.array([600.0, 1200.0, 1800.0][:nt]),
              "x": (np.arange(nx) + 0.5) * dx, "xu": np.arange(nx) * dx,
              "y": (np.arange(ny) + 0.5) * dy, "yv": np.arange(ny) * dy,
              "zu_3d": (np.arange(nz) - 0.5) * dz, "zw_3d": np.arange(nz) * dz}
    spec = {"u": ("time", "zu_3d", "y", "xu"), "v": ("time", "zu_3d", "yv", "x"),
            "w": ("time", "zw_3d", "y", "x")}
    values = {}
    with netCDF4.Dataset(path, "w") as ds:
        ds.title = "PALM   3d data"
        for name, a in coords.items():
            ds.createDimension(name, None if name == "time" else a.size)
            var = ds.createVariable(name, "f8", (name,))
            var.units = "seconds" if name == "time" else "meters"
            var[:] = a
        for c, dims in spec.items():
            shape = tuple(coords[d].size for d in dims)
            f, k, j, i = np.indices(shape)
            a = (k + 10 * j + 100 * i + 1000 * f + "uvw".index(c) * 0.25).astype(np.float64)
            if c != "w":
                a[:, 0, 1, 2] = -9999.0
            else:
                a[-1, 2, 0, 0] = -999999.0
            kw = {} if fill_attr is None else {"fill_value": fill_attr}
            var = ds.createVariable(c, dtype, dims, **kw)
            var.units = "m/s"
            var[:] = a
            values[c] = a
    return coords, values


def test_from_palm_staggered(tmp_path):
    src = tmp_path / "case_3d.000.nc"
    coords, values = make_palm(src)
    p = tmp_path / "palm.nc"
    fields.from_palm(p, src)
    f = read(p)
    check_layout(f, {"u": ("time", "z", "y", "xu"), "v": ("time", "z", "yv", "x"),
                     "w": ("time", "zw", "y", "x")})
    for mine, palm in (("x", "x"), ("xu", "xu"), ("y", "y"), ("yv", "yv"), ("z", "zu_3d"),
                       ("zw", "zw_3d"), ("time", "time")):
        assert np.array_equal(f[mine]["values"], coords[palm]), mine
    for c in "uvw":
        want = values[c].copy()
        want[(want == -9999.0) | (want == -999999.0)] = 0.0
        assert np.array_equal(f[c]["values"], want), c
    assert f["u"]["values"][1, 0, 1, 2] == 0.0 and f["u"]["values"][1, 1, 1, 2] == 1211.0
    assert f["_global"]["comment"] == ("PALM fill values (below the terrain or inside "
                                       "buildings) set to 0 m s-1 (fill): u 3, v 3, w 1 of 540 "
                                       "values")
    assert f["_global"]["source"] == "PALM 3-D output case_3d.000.nc"


@pytest.mark.parametrize("fill_attr,dtype", [(None, "f4"), (-9999.0, "f8"), (-1e30, "f4")])
def test_from_palm_fill_values(tmp_path, fill_attr, dtype):
    src = tmp_path / "in.nc"
    coords, values = make_palm(src, fill_attr=fill_attr, dtype=dtype)
    p = tmp_path / "o.nc"
    fields.from_palm(p, src, fill=2.5)
    f = read(p)
    assert f["u"]["values"][0, 0, 1, 2] == 2.5 and f["w"]["values"][2, 2, 0, 0] == 2.5
    assert np.sum(f["v"]["values"] == 2.5) == 3
    assert "set to 2.5 m s-1" in f["_global"]["comment"]
    with pytest.raises(ValueError, match=r"fill: None refuses holes.*'s u has 3 fill values"):
        fields.from_palm(tmp_path / "n.nc", src, fill=None)
    assert not (tmp_path / "n.nc").exists()


def test_from_palm_own_fill_value_and_times(tmp_path):
    src = tmp_path / "in.nc"
    coords, values = make_palm(src, fill_attr=-1e30)
    with netCDF4.Dataset(src, "a") as ds:  # the variable's own _FillValue marks a hole too
        ds.variables["w"][0, 3, 2, 4] = -1e30
    p = tmp_path / "o.nc"
    fields.from_palm(p, src, times=[0, 2], fill=-1.0)
    f = read(p)
    assert f["time"]["values"].tolist() == [600.0, 1800.0]
    assert f["w"]["values"][0, 3, 2, 4] == -1.0
    assert np.array_equal(f["v"]["values"][1], np.where(values["v"][2] == -9999.0, -1.0,
                                                        values["v"][2]))
    fields.from_palm(p, src, times=1, fill=0)
    f = read(p)
    assert f["time"]["values"].tolist() == [1200.0]
    assert np.array_equal(f["w"]["values"][0], values["w"][1])
    fields.from_palm(p, src, times=slice(1, None))
    assert read(p)["time"]["values"].tolist() == [1200.0, 1800.0]
    # PALM fills only in frame 0's w: the other frames convert with fill=None
    with netCDF4.Dataset(src, "a") as ds:
        for c in "uv":
            a = ds.variables[c][:]
            ds.variables[c][:] = np.where(a == -9999.0, 0.5, a)
    fields.from_palm(p, src, times=[1], fill=None)
    with pytest.raises(ValueError, match="fill: None"):
        fields.from_palm(p, src, times=[0], fill=None)


@pytest.mark.parametrize("times,word", [
    (5, "out of range"), ([2, 1], "increasing"), ([1, 1], "increasing"), (0.5, "indices"),
    (True, "indices"), (slice(3, None), "selects none"), ([[0]], "indices")])
def test_from_palm_bad_times(tmp_path, times, word):
    src = tmp_path / "in.nc"
    make_palm(src)
    with pytest.raises(ValueError) as e:
        fields.from_palm(tmp_path / "o.nc", src, times=times)
    assert str(e.value).startswith("times:") and word in str(e.value), str(e.value)


def test_from_palm_bad_files(tmp_path):
    src = tmp_path / "in.nc"
    with netCDF4.Dataset(src, "w") as ds:
        for d, n in (("time", 1), ("zu_3d", 2), ("y", 2), ("xu", 2), ("x", 2), ("yv", 2)):
            ds.createDimension(d, n)
            ds.createVariable(d, "f8", (d,))[:] = np.arange(n)
        ds.createVariable("u", "f4", ("time", "zu_3d", "y", "xu"))[:] = 0
        ds.createVariable("v", "f4", ("time", "zu_3d", "y", "x"))[:] = 0  # not on yv
    with pytest.raises(ValueError, match=r"palm_path: .*'s v is on \(time, zu_3d, y, x\), "
                                         r"expected \(time, zu_3d, yv, x\)"):
        fields.from_palm(tmp_path / "o.nc", src)
    with netCDF4.Dataset(src, "w") as ds:
        ds.createDimension("time", 1)
    with pytest.raises(ValueError, match="palm_path: .* has no variable 'u'"):
        fields.from_palm(tmp_path / "o.nc", src)


# --- WRF -----------------------------------------------------------------------------------

NK, NY, NX, DX, DY = 6, 3, 4, 1000.0, 1500.0
ZW = np.array([0.0, 20.0, 50.0, 100.0, 200.0, 400.0, 800.0])  # full levels at stretch 1


def wrf_heights(frame):
    """The test's height above ground (m) of the full levels (NK + 1, NY, NX): ZW stretched
    by a factor linear in i, j and the frame; the terrain HGT (NY, NX)."""
    j, i = np.indices((NY, NX))
    s = 1.0 + 0.05 * i + 0.1 * j + 0.02 * frame
    return ZW[:, None, None] * s[None], 100.0 + 10.0 * i + 5.0 * j


def wrf_coef(frame):
    """U = a + b h, V = c + d h, W = e + g h at height h (m) above ground, per frame."""
    return (2.0 + frame, 0.01, -1.0, 0.02 * (1 + frame), 0.1, -0.0005)


def make_wrf(path, nt=2, xtime=True, times=True, dtype="f8"):
    """A wrfout-like file with the variables from_wrf reads, U, V, W linear in height."""
    with netCDF4.Dataset(path, "w") as ds:
        for d, n in (("Time", None), ("DateStrLen", 19), ("bottom_top", NK),
                     ("bottom_top_stag", NK + 1), ("south_north", NY), ("south_north_stag", NY + 1),
                     ("west_east", NX), ("west_east_stag", NX + 1)):
            ds.createDimension(d, n)
        ds.DX, ds.DY = np.float32(DX), np.float32(DY)
        mk = lambda n, d: ds.createVariable(n, dtype, d)  # noqa: E731
        U = mk("U", ("Time", "bottom_top", "south_north", "west_east_stag"))
        V = mk("V", ("Time", "bottom_top", "south_north_stag", "west_east"))
        W = mk("W", ("Time", "bottom_top_stag", "south_north", "west_east"))
        PH = mk("PH", ("Time", "bottom_top_stag", "south_north", "west_east"))
        PHB = mk("PHB", ("Time", "bottom_top_stag", "south_north", "west_east"))
        HGT = mk("HGT", ("Time", "south_north", "west_east"))
        if xtime:
            xt = ds.createVariable("XTIME", "f4", ("Time",))
            xt.units = "minutes since 2020-06-01 00:00:00"
            xt[:] = np.arange(nt) * 60.0
        if times:
            tv = ds.createVariable("Times", "S1", ("Time", "DateStrLen"))
            t0 = datetime.datetime(2020, 6, 1, 6)
            for f in range(nt):
                s = (t0 + datetime.timedelta(minutes=30 * f)).strftime("%Y-%m-%d_%H:%M:%S")
                tv[f] = netCDF4.stringtochar(np.array([s], dtype="S19"))[0]
        for f in range(nt):
            hw, hgt = wrf_heights(f)
            geo = G * (hw + hgt[None])
            PHB[f] = 0.75 * geo
            PH[f] = geo - 0.75 * geo
            HGT[f] = hgt
            hm = 0.5 * (hw[:-1] + hw[1:])
            hu = np.concatenate([hm[..., :1], 0.5 * (hm[..., :-1] + hm[..., 1:]), hm[..., -1:]], 2)
            hv = np.concatenate([hm[:, :1], 0.5 * (hm[:, :-1] + hm[:, 1:]), hm[:, -1:]], 1)
            a, b, c, d, e, g = wrf_coef(f)
            U[f], V[f], W[f] = a + b * hu, c + d * hv, e + g * hw
    return path


def test_from_wrf_linear_in_height(tmp_path):
    src = make_wrf(tmp_path / "wrfout_d01")
    heights = np.array([15.0, 30.0, 75.0, 150.0, 300.0])
    p = tmp_path / "w.nc"
    fields.from_wrf(p, src, heights=heights)
    f = read(p)
    check_layout(f, {"u": ("time", "z", "y", "xu"), "v": ("time", "z", "yv", "x"),
                     "w": ("time", "z", "y", "x")})
    assert np.array_equal(f["z"]["values"], heights)
    np.testing.assert_allclose(f["x"]["values"], np.arange(NX) * DX, rtol=0, atol=1e-9)
    np.testing.assert_allclose(f["xu"]["values"], (np.arange(NX + 1) - 0.5) * DX, atol=1e-9)
    np.testing.assert_allclose(f["y"]["values"], np.arange(NY) * DY, atol=1e-9)
    np.testing.assert_allclose(f["yv"]["values"], (np.arange(NY + 1) - 0.5) * DY, atol=1e-9)
    assert f["time"]["values"].tolist() == [0.0, 3600.0]  # XTIME, minutes
    assert f["u"]["values"].shape == (2, 5, NY, NX + 1)
    assert f["v"]["values"].shape == (2, 5, NY + 1, NX)
    for fr in range(2):
        a, b, c, d, e, g = wrf_coef(fr)
        h = heights[:, None, None]
        for name, want, shape in (("u", a + b * h, (5, NY, NX + 1)),
                                  ("v", c + d * h, (5, NY + 1, NX)),
                                  ("w", e + g * h, (5, NY, NX))):
            np.testing.assert_allclose(f[name]["values"][fr], np.broadcast_to(want, shape),
                                       rtol=0, atol=1e-9)
    assert "comment" not in f["_global"]  # every height above every column's lowest level


def test_from_wrf_below_lowest_level_and_times(tmp_path):
    src = make_wrf(tmp_path / "wrfout", xtime=False)
    p = tmp_path / "w.nc"
    fields.from_wrf(p, src, heights=[0.0, 5.0, 40.0], times=[1])
    f = read(p)
    assert f["time"]["values"].tolist() == [1800.0]  # Times, after the file's first frame
    with netCDF4.Dataset(src) as ds:
        u_low, w_in = np.array(ds["U"][1, 0]), np.array(ds["W"][1])
    a, b, c, d, e, g = wrf_coef(1)
    # below the lowest mass level (10 m and more): that level's value; W starts at the ground
    assert np.array_equal(f["u"]["values"][0, 0], u_low)
    assert np.array_equal(f["u"]["values"][0, 1], u_low)
    np.testing.assert_allclose(f["u"]["values"][0, 2], a + b * 40.0, atol=1e-9)
    np.testing.assert_allclose(f["w"]["values"][0, 0], w_in[0], atol=1e-12)
    np.testing.assert_allclose(f["w"]["values"][0, 1], e + g * 5.0, atol=1e-9)
    n = 2 * (NY * (NX + 1) + (NY + 1) * NX)
    assert f["_global"]["comment"].startswith(f"{n} u and v values at heights below their "
                                              f"column's lowest mass level (10.2 to ")
    src2 = make_wrf(tmp_path / "wrfout2", nt=1, xtime=False, times=False, dtype="f4")
    fields.from_wrf(p, src2, heights=[50.0])
    f = read(p)
    assert f["time"]["values"].tolist() == [0.0]
    np.testing.assert_allclose(f["u"]["values"][0, 0], 2.0 + 0.01 * 50.0, rtol=1e-5)


@pytest.mark.parametrize("kw,word", [
    ({"heights": [10.0, 5.0]}, "heights: not strictly increasing"),
    ({"heights": [-1.0, 5.0]}, "heights: above ground"),
    ({"heights": [10.0, 700.0]}, "heights: 700 m is above the highest model level"),
    ({"heights": [np.nan]}, "heights: coordinate 0 is not finite"),
    ({"heights": [10.0], "times": [0, 2]}, "times: index 2 is out of range"),
])
def test_from_wrf_refuses(tmp_path, kw, word):
    src = make_wrf(tmp_path / "wrfout")
    with pytest.raises(ValueError) as e:
        fields.from_wrf(tmp_path / "o.nc", src, **kw)
    assert word in str(e.value), str(e.value)
    assert not (tmp_path / "o.nc").exists()


def test_from_wrf_bad_files(tmp_path):
    src = make_wrf(tmp_path / "wrfout")
    with netCDF4.Dataset(src, "a") as ds:
        ds.renameVariable("PH", "PH_")
    with pytest.raises(ValueError, match="wrf_path: .* has no variable 'PH'"):
        fields.from_wrf(tmp_path / "o.nc", src, heights=[10.0])
    src = make_wrf(tmp_path / "wrfout2")
    with netCDF4.Dataset(src, "a") as ds:
        ds.delncattr("DY")
    with pytest.raises(ValueError, match="wrf_path: .* has no global attribute DY"):
        fields.from_wrf(tmp_path / "o.nc", src, heights=[10.0])
    src = make_wrf(tmp_path / "wrfout3")
    with netCDF4.Dataset(src, "a") as ds:
        ds["PHB"][0, 3] = 0.0
    with pytest.raises(ValueError, match="wrf_path: .* do not increase upward at frame 0"):
        fields.from_wrf(tmp_path / "o.nc", src, heights=[10.0])


def test_interp_columns_is_numpy_interp():
    rng = np.random.default_rng(6)
    zc = np.cumsum(rng.random((7, 3, 5)) + 0.1, axis=0)
    vc = rng.normal(size=(7, 3, 5))
    h = np.array([0.0, 0.3, 1.0, 2.5, 4.0, 6.0, 100.0])
    got = fields._interp_columns(h, zc, vc)
    for j in range(3):
        for i in range(5):
            np.testing.assert_allclose(got[:, j, i], np.interp(h, zc[:, j, i], vc[:, j, i]),
                                       rtol=0, atol=1e-12)


# --- VTK (OpenFOAM) ------------------------------------------------------------------------

def write_legacy_vtk(path, xs, ys, zs):
    """A legacy ASCII VTK unstructured grid of hexahedra on the lattice xs x ys x zs, with the
    linear field as point data U and cell data U (at the cell centres), and a scalar p."""
    nx, ny, nz = len(xs), len(ys), len(zs)
    pid = lambda i, j, k: i + nx * (j + ny * k)  # noqa: E731
    pts = np.array([[xs[i], ys[j], zs[k]] for k in range(nz) for j in range(ny)
                    for i in range(nx)])
    cells = [[pid(i + di, j + dj, k + dk) for dk in (0, 1)
              for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1))]  # VTK's hexahedron order
             for k in range(nz - 1) for j in range(ny - 1) for i in range(nx - 1)]
    centres = pts[np.array(cells)].mean(axis=1)
    lines = ["# vtk DataFile Version 2.0", "quadwind test case", "ASCII",
             "DATASET UNSTRUCTURED_GRID", f"POINTS {len(pts)} double"]
    lines += [" ".join(repr(float(c)) for c in q) for q in pts]
    lines += [f"CELLS {len(cells)} {9 * len(cells)}"]
    lines += ["8 " + " ".join(map(str, c)) for c in cells]
    lines += [f"CELL_TYPES {len(cells)}"] + ["12"] * len(cells)
    lines += [f"POINT_DATA {len(pts)}", "VECTORS U double"]
    lines += [" ".join(repr(float(c)) for c in q) for q in linear(pts)]
    lines += ["SCALARS p double 1", "LOOKUP_TABLE default"] + ["1.0"] * len(pts)
    lines += [f"CELL_DATA {len(cells)}", "VECTORS U double"]
    lines += [" ".join(repr(float(c)) for c in q) for q in linear(centres)]
    path.write_text("\n".join(lines) + "\n")
    return pts, centres


READERS = [pytest.param("meshio", id="meshio"), pytest.param("vtk", id="vtk")]


def need_reader(reader):
    pkg = {"meshio": "python3-meshio", "vtk": "python3-vtk9"}[reader]
    pytest.importorskip(reader, reason=f"{reader} is not installed (Debian: {pkg})")


@pytest.mark.parametrize("reader", READERS)
def test_from_vtk_point_and_cell_data(tmp_path, reader):
    need_reader(reader)
    src = tmp_path / "case_100.vtk"
    write_legacy_vtk(src, [0.0, 2.0, 3.0, 6.0], [0.0, 1.5, 4.0], [0.0, 1.0, 2.5, 4.0])
    x, y, z = np.array([0.5, 2.5, 5.5, 8.0]), np.array([0.75, 3.0]), np.array([0.5, 3.0])
    want = linear(grid_points(x, y, z).reshape(-1, 3)).reshape(2, 2, 4, 3)
    inside = np.ones((2, 2, 4), bool)
    inside[..., 3] = False  # x = 8 is beyond the mesh
    p = tmp_path / "v.nc"
    fields.from_vtk(p, src, x, y, z, reader=reader)
    f = read(p)
    check_layout(f, {c: ("time", "z", "y", "x") for c in "uvw"})
    for c, name in enumerate("uvw"):
        got = f[name]["values"][0]
        np.testing.assert_allclose(got[inside], want[..., c][inside], rtol=0, atol=1e-9)
        assert np.all(got[~inside] == 0.0)
    assert f["_global"]["source"] == "case_100.vtk: point data U (48 points), griddata linear"
    assert f["_global"]["comment"] == ("4 of 16 grid points outside the convex hull of the "
                                       "points set to 0 m s-1 (fill)")
    # the cell data at the cell centres (hull x 1 .. 4.5, y 0.75 .. 2.75, z 0.5 .. 3.25)
    x, y, z = np.array([1.5, 4.0, 5.0]), np.array([1.0, 2.5]), np.array([0.6, 3.0])
    want = linear(grid_points(x, y, z).reshape(-1, 3)).reshape(2, 2, 3, 3)
    fields.from_vtk(p, src, x, y, z, location="cell", fill=-3.0, reader=reader)
    f = read(p)
    assert f["_global"]["source"] == "case_100.vtk: cell data U (18 cells), griddata linear"
    for c, name in enumerate("uvw"):
        got = f[name]["values"][0]
        np.testing.assert_allclose(got[..., :2], want[..., :2, c], rtol=0, atol=1e-9)
        assert np.all(got[..., 2] == -3.0)
    with pytest.raises(ValueError, match="fill: None refuses holes"):
        fields.from_vtk(tmp_path / "n.nc", src, x, y, z, location="cell", fill=None,
                        reader=reader)
    with pytest.raises(ValueError, match="array: 'T' is not among"):
        fields.from_vtk(tmp_path / "n.nc", src, x, y, z, array="T", reader=reader)
    with pytest.raises(ValueError, match="array: .*'p' has shape"):
        fields.from_vtk(tmp_path / "n.nc", src, x, y, z, array="p", reader=reader)
    assert not (tmp_path / "n.nc").exists()


@pytest.mark.parametrize("reader", READERS)
def test_from_vtk_vtu(tmp_path, reader):
    meshio = pytest.importorskip("meshio", reason="meshio is not installed (Debian: "
                                                  "python3-meshio)")
    need_reader(reader)
    src = tmp_path / "case.vtk"
    write_legacy_vtk(src, [0.0, 1.0, 2.0], [0.0, 2.0], [0.0, 1.0, 3.0])
    meshio.write(tmp_path / "case.vtu", meshio.read(src))
    x, y, z = np.array([0.5, 1.5]), np.array([1.0]), np.array([0.5, 2.0])
    fields.from_vtk(tmp_path / "a.nc", tmp_path / "case.vtu", x, y, z, reader=reader)
    want = linear(grid_points(x, y, z).reshape(-1, 3)).reshape(2, 1, 2, 3)
    f = read(tmp_path / "a.nc")
    for c, name in enumerate("uvw"):
        np.testing.assert_allclose(f[name]["values"][0], want[..., c], rtol=0, atol=1e-9)


def test_from_vtk_reader_choice(tmp_path, monkeypatch):
    src = tmp_path / "c.vtk"
    write_legacy_vtk(src, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0])
    monkeypatch.setitem(sys.modules, "meshio", None)
    if importlib.util.find_spec("vtk") is not None:  # no meshio: vtk reads it
        fields.from_vtk(tmp_path / "o.nc", src, [0.5], [0.5], [0.5])
        np.testing.assert_allclose(read(tmp_path / "o.nc")["u"]["values"].ravel(),
                                   linear(np.array([[0.5, 0.5, 0.5]]))[:, 0], atol=1e-12)
    monkeypatch.setitem(sys.modules, "vtk", None)
    with pytest.raises(ImportError, match="python3-meshio"):
        fields.from_vtk(tmp_path / "o.nc", src, [0.5], [0.5], [0.5])
    with pytest.raises(ImportError, match="needs the Python module meshio: install the Debian "
                                          "package python3-meshio"):
        fields.from_vtk(tmp_path / "o.nc", src, [0.5], [0.5], [0.5], reader="meshio")
    with pytest.raises(ImportError, match="python3-vtk9"):
        fields.from_vtk(tmp_path / "o.nc", src, [0.5], [0.5], [0.5], reader="vtk")


@pytest.mark.parametrize("kw,word", [
    ({"location": "face"}, "location:"), ({"reader": "paraview"}, "reader:"),
    ({"vtk_path": "missing.vtk"}, "vtk_path: "), ({"method": "spline"}, "method:"),
    ({"x": [1.0, 1.0]}, "x: not strictly increasing"),
])
def test_from_vtk_refuses(tmp_path, kw, word):
    src = tmp_path / "c.vtk"
    write_legacy_vtk(src, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0])
    args = {"vtk_path": src, "x": [0.5], "y": [0.5], "z": [0.5]}
    args.update(kw)
    if kw.get("vtk_path"):
        args["vtk_path"] = tmp_path / kw["vtk_path"]
    if "method" in kw:
        pytest.importorskip("meshio", reason="meshio is not installed (Debian: python3-meshio)")
    with pytest.raises(ValueError) as e:
        fields.from_vtk(tmp_path / "o.nc", args.pop("vtk_path"), args.pop("x"), args.pop("y"),
                        args.pop("z"), **args)
    assert str(e.value).startswith(word), str(e.value)


# --- imports -------------------------------------------------------------------------------

def test_module_imports_only_numpy():
    code = ("import importlib.util, sys\n"
            f"s = importlib.util.spec_from_file_location('f', {fields.__file__!r})\n"
            "m = importlib.util.module_from_spec(s); s.loader.exec_module(m)\n"
            "print(sorted({k.split('.')[0] for k in sys.modules} & "
            "{'netCDF4', 'scipy', 'meshio', 'vtk', 'quadwind'}))\n")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("module,call", [
    ("netCDF4", lambda p: fields.write_field(p, [0.0], [0.0], [0.0], [[[1.0]]], [[[1.0]]],
                                             [[[1.0]]])),
    ("scipy", lambda p: fields.from_points(p, box_cloud(n=5), box_cloud(n=5), [1.0], [1.0], [1.0])),
])
def test_missing_module_names_the_debian_package(tmp_path, monkeypatch, module, call):
    for k in [k for k in sys.modules if k == module or k.startswith(module + ".")]:
        monkeypatch.delitem(sys.modules, k)
    monkeypatch.setitem(sys.modules, module, None)
    with pytest.raises(ImportError, match=f"needs the Python module {module}: install the Debian "
                                          f"package python3-{module.lower()}"):
        call(tmp_path / "o.nc")
