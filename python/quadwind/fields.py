"""Gridded wind fields: the NetCDF layout quadwind reads, and converters to it from what
users have (docs/wind-field-converters.md).

    from quadwind import fields
    fields.write_field("f.nc", x, y, z, u, v, w)                    # arrays (nz, ny, nx), m/s
    fields.from_points_csv("f.nc", "cloud.csv", x, y, z)            # columns x,y,z,u,v,w
    fields.from_palm("f.nc", "case_3d.000.nc")                      # PALM 3-D output, staggered
    fields.from_wrf("f.nc", "wrfout_d01", heights=[10, 20, 50])     # WRF, heights above ground
    fields.from_vtk("f.nc", "case_1000.vtk", x, y, z)               # OpenFOAM's foamToVTK

Frames: the field's axes are x east, y north, z up (m); u, v, w are the air's velocity along
them (m/s); times are in s. Where the field sits in the simulator's earth frame is the
model's wind.field.* keys. The file holds no fill value and no NaN: holes in what is
converted (grid points outside the data, points below the terrain or inside buildings) are
filled with `fill` (m/s, said in the file's `comment` attribute) or refused (`fill=None`:
ValueError).

Only numpy is imported here: netCDF4, scipy, meshio or vtk are imported by the functions
that need them (Debian: python3-netcdf4, python3-scipy, python3-meshio, python3-vtk9).
"""
import datetime
import importlib
import os
import warnings

import numpy as np

__all__ = ["write_field", "from_points", "from_points_csv", "from_palm", "from_wrf", "from_vtk"]

_DEBIAN = {"netCDF4": "python3-netcdf4", "scipy": "python3-scipy", "meshio": "python3-meshio",
           "vtk": "python3-vtk9"}

# PALM's fill values (below the terrain, inside buildings), besides a variable's own
# _FillValue / missing_value attributes
_PALM_FILLS = (-9999.0, -999999.0)
# netCDF's default fill value for doubles; anything this large is a fill, not a wind
_NC_FILL_DOUBLE = 9.9692099683868690e36

# g as WRF defines it (geopotential / g = height)
_WRF_G = 9.81

_COMPONENTS = (
    # name, standard_name, long_name
    ("u", "eastward_wind", "air velocity along x (east)"),
    ("v", "northward_wind", "air velocity along y (north)"),
    ("w", "upward_air_velocity", "air velocity along z (up)"),
)


def _need(module, what):
    """The module, or an ImportError naming the Debian package that has it."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        top = module.split(".")[0]
        pkg = _DEBIAN.get(top, top)
        raise ImportError(f"quadwind.fields.{what} needs the Python module {top}: install the "
                          f"Debian package {pkg} (apt-get install {pkg})") from e


# ---------------------------------------------------------------------------------------------
# checks


def _floats(name, a):
    try:
        if np.asarray(a).dtype.kind not in "biufO":  # complex, strings, dates
            raise TypeError
        return np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: not an array of real numbers") from None


def _axis(name, a):
    """A coordinate: 1-D, at least one value, finite, strictly increasing."""
    a = _floats(name, a)
    if a.ndim != 1 or a.size < 1:
        raise ValueError(f"{name}: a 1-D array of at least one coordinate is needed, "
                         f"not shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise ValueError(f"{name}: coordinate {bad[0]} is not finite ({a[bad[0]]})")
    bad = np.flatnonzero(a == _NC_FILL_DOUBLE)
    if bad.size:
        raise ValueError(f"{name}: coordinate {bad[0]} is netCDF's default fill value (no data)")
    down = np.flatnonzero(np.diff(a) <= 0)
    if down.size:
        i = down[0] + 1
        raise ValueError(f"{name}: not strictly increasing: {name}[{i}] = {a[i]!r} after "
                         f"{name}[{i - 1}] = {a[i - 1]!r}")
    return a


def _component(name, a, nt, shape, dims):
    """A velocity component as (nt,) + shape, finite; 3-D arrays are one frame."""
    a = _floats(name, a)
    if a.ndim == 3 and nt == 1:
        a = a[np.newaxis]
    want = (nt,) + tuple(shape)
    if a.shape != want:
        raise ValueError(f"{name}: shape {a.shape}, expected {want} ({', '.join(dims)})"
                         + (" or the 3-D shape of one frame" if nt == 1 else ""))
    bad = ~np.isfinite(a) | (a == _NC_FILL_DOUBLE)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"{name}: {int(bad.sum())} values are not finite (NaN or inf) or are "
                         f"netCDF's default fill value, the first at ({', '.join(dims)}) index "
                         f"{first}: the reader refuses them (fill or drop the holes first)")
    return a


def _fill_value(fill):
    """fill as a float (m/s), or None (refuse holes)."""
    if fill is None:
        return None
    if isinstance(fill, bool):
        raise ValueError("fill: a number (m/s) or None, not a bool")
    try:
        f = float(fill)
    except (TypeError, ValueError):
        raise ValueError(f"fill: a number (m/s) or None, not {fill!r}") from None
    if not np.isfinite(f):
        raise ValueError(f"fill: {f} is not finite (the reader refuses NaN and inf); "
                         f"None refuses holes instead")
    return f


def _attrs(attrs):
    if attrs is None:
        return {}
    if not hasattr(attrs, "items"):
        raise ValueError("attrs: a mapping of global attribute names to values")
    out = {}
    for k, v in attrs.items():
        if not isinstance(k, str) or not k:
            raise ValueError(f"attrs: attribute names are non-empty strings, not {k!r}")
        if not isinstance(v, str):
            a = np.asarray(v)
            if a.dtype.kind not in "biuf" or a.ndim > 1:
                raise ValueError(f"attrs: {k!r} must be a string, a number or a 1-D array of "
                                 f"numbers, not {v!r}")
        out[k] = v
    return out


def _add_comment(attrs, text):
    """attrs with text appended to its comment attribute."""
    if text:
        attrs["comment"] = f"{attrs['comment']}; {text}" if attrs.get("comment") else text
    return attrs


def _frames(times, nt):
    """The frame indices that times selects (None: all; an int; a slice; ints)."""
    every = np.arange(nt)
    if times is None:
        idx = every
    elif isinstance(times, slice):
        idx = every[times]
    else:
        a = np.atleast_1d(np.asarray(times))
        if isinstance(times, bool) or a.dtype.kind not in "iu" or a.ndim != 1:
            raise ValueError(f"times: frame indices (an int, a sequence of ints or a slice) "
                             f"or None, not {times!r}")
        idx = np.where(a < 0, a + nt, a)
        out = (idx < 0) | (idx >= nt)
        if out.any():
            raise ValueError(f"times: index {int(a[out][0])} is out of range for {nt} frames")
    if idx.size == 0:
        raise ValueError(f"times: {times!r} selects none of the {nt} frames")
    if np.any(np.diff(idx) <= 0):
        raise ValueError("times: frame indices must be strictly increasing (time order)")
    return idx


# ---------------------------------------------------------------------------------------------
# the layout


def write_field(path, x, y, z, u, v, w, time=None, *, xu=None, yv=None, zw=None, attrs=None):
    """Write a gridded wind field in the layout quadwind reads (NetCDF-4, CF-style).

    x, y, z: the grid's coordinates (m, field axes x east, y north, z height up), 1-D,
    strictly increasing. u, v, w: the air's velocity along x, y, z (m/s), shaped
    (nt, nz, ny, nx), or (nz, ny, nx) for a steady field. time: the frames' times (s,
    strictly increasing, nt of them); None: one frame at time 0 (a steady field).

    A staggered (Arakawa-C) field keeps each component on its own grid: u on xu instead of
    x (u shaped (nt, nz, ny, len(xu))), v on yv instead of y, w on zw instead of z; any of
    the three may be given alone (WRF interpolated to heights staggers x and y only).

    attrs: global attributes (str -> str or number) such as title, source, comment.

    Written: variables u, v, w (float64; standard_name eastward_wind, northward_wind,
    upward_air_velocity; units "m s-1") on dimensions (time, z, y, x) or their staggered
    names; a 1-D coordinate variable for every dimension (axis T/X/Y/Z, units "s" or "m",
    z and zw with positive = "up"); no fill value. Every check raises ValueError naming the
    argument. Returns path.
    """
    x, y, z = _axis("x", x), _axis("y", y), _axis("z", z)
    grids = {"x": x, "y": y, "z": z}
    if xu is not None:
        grids["xu"] = _axis("xu", xu)
    if yv is not None:
        grids["yv"] = _axis("yv", yv)
    if zw is not None:
        grids["zw"] = _axis("zw", zw)
    if time is None:
        nt = np.shape(u)[0] if np.ndim(u) == 4 else 1
        if nt != 1:
            raise ValueError(f"time: None makes a steady field (one frame), but u has {nt} "
                             f"frames: pass their times (s)")
        time = np.zeros(1)
    else:
        time = _axis("time", time)
    nt = time.size
    xu_n = "xu" if xu is not None else "x"
    yv_n = "yv" if yv is not None else "y"
    zw_n = "zw" if zw is not None else "z"
    dims = {"u": ("time", "z", "y", xu_n), "v": ("time", "z", yv_n, "x"),
            "w": ("time", zw_n, "y", "x")}
    values = {}
    for name, a in (("u", u), ("v", v), ("w", w)):
        d = dims[name]
        values[name] = _component(name, a, nt, tuple(grids[n].size for n in d[1:]), d)
    attrs = _attrs(attrs)

    nc = _need("netCDF4", "write_field")
    with nc.Dataset(os.fspath(path), "w", format="NETCDF4") as ds:
        ds.title = "wind field"
        ds.setncattr("quadwind_frames", "x east, y north, z up (m); u, v, w along them (m s-1)")
        for k, a in attrs.items():
            ds.setncattr(k, a)

        def coord(name, a, axis, units, long_name):
            ds.createDimension(name, a.size)
            var = ds.createVariable(name, "f8", (name,), fill_value=False)
            var.axis = axis
            var.units = units
            var.long_name = long_name
            if axis == "Z":
                var.positive = "up"
            var[:] = a

        coord("time", time, "T", "s", "time")
        coord("z", z, "Z", "m", "height")
        coord("y", y, "Y", "m", "y (north)")
        coord("x", x, "X", "m", "x (east)")
        if zw is not None:
            coord("zw", grids["zw"], "Z", "m", "height of w (staggered)")
        if yv is not None:
            coord("yv", grids["yv"], "Y", "m", "y of v (staggered, north)")
        if xu is not None:
            coord("xu", grids["xu"], "X", "m", "x of u (staggered, east)")
        for name, standard, long_name in _COMPONENTS:
            var = ds.createVariable(name, "f8", dims[name], fill_value=False)
            var.standard_name = standard
            var.long_name = long_name
            var.units = "m s-1"
            var[:] = values[name]
    return path


# ---------------------------------------------------------------------------------------------
# point clouds


def _cloud(name, a, n=None):
    a = _floats(name, a)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] < 1:
        raise ValueError(f"{name}: an N x 3 array is needed, not shape {a.shape}")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: {a.shape[0]} rows for {n} points")
    bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
    if bad.size:
        raise ValueError(f"{name}: row {bad[0]} is not finite ({a[bad[0]].tolist()}); drop "
                         f"such rows first")
    return a


def _resample(points, velocities, x, y, z, method, max_distance, what):
    """velocities at the points resampled to the grid: values (nz*ny*nx, 3) in (z, y, x)
    order and the mask of the grid points that have no value (holes), with why."""
    if method not in ("linear", "nearest"):
        raise ValueError(f"method: {method!r} is not 'linear' or 'nearest' (scipy's griddata "
                         f"has no cubic interpolation in 3-D)")
    if max_distance is not None:
        try:
            max_distance = float(max_distance)
        except (TypeError, ValueError):
            raise ValueError(f"max_distance: a distance (m) or None, not "
                             f"{max_distance!r}") from None
        if not (np.isfinite(max_distance) and max_distance > 0):
            raise ValueError(f"max_distance: {max_distance} must be finite and > 0 m")
    interpolate = _need("scipy.interpolate", what)
    zz, yy, xx = np.meshgrid(z, y, x, indexing="ij")
    grid = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = 0.5 * (lo + hi)  # conditioning: Qhull on coordinates near 0
    scale = max(float(np.max(hi - lo)), float(np.max(np.abs(centre))), 1.0)
    flat = (hi - lo) <= 1e-12 * scale  # a cloud in a plane (or on a line) along an axis
    if flat.all():
        raise ValueError(f"points: all {len(points)} points coincide: nothing to interpolate")
    hole = np.zeros(len(grid), dtype=bool)
    why = []
    if method == "linear":
        off = np.zeros(len(grid), dtype=bool)
        for a in np.flatnonzero(flat):
            off |= np.abs(grid[:, a] - lo[a]) > 1e-9 * scale
        if off.any():
            why.append("off the plane or line of the points")
        hole |= off
    keep = ~flat
    try:
        val = interpolate.griddata(points[:, keep] - centre[keep], velocities,
                                   grid[:, keep] - centre[keep], method=method)
    except Exception as e:  # Qhull's errors (degenerate clouds) are not ValueErrors
        if type(e).__name__ != "QhullError":
            raise
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ValueError(f"points: the cloud of {len(points)} points cannot be triangulated "
                         f"(too few, or all in a plane not along an axis): {first}") from None
    val = np.asarray(val, dtype=np.float64).reshape(len(grid), 3)
    outside = np.isnan(val).any(axis=1) & ~hole
    if outside.any():
        why.append("outside the convex hull of the points")
    hole |= outside
    if max_distance is not None:
        spatial = _need("scipy.spatial", what)
        d, _ = spatial.cKDTree(points).query(grid, distance_upper_bound=max_distance)
        far = (d > max_distance) & ~hole
        if far.any():
            why.append(f"farther than {max_distance:g} m from every point")
        hole |= far
    return val, hole, " or ".join(why)


def _fill_holes(val, hole, fill, why, grid_shape):
    """The three components (nz, ny, nx) with the holes filled, and the comment saying so;
    ValueError if there are holes and fill is None."""
    n = int(hole.sum())
    comment = ""
    if n:
        if fill is None:
            i = int(np.flatnonzero(hole)[0])
            k, j, ii = np.unravel_index(i, grid_shape)
            raise ValueError(f"fill: None refuses holes, and {n} of {hole.size} grid points "
                             f"are {why} (the first at (z, y, x) index ({k}, {j}, {ii})); "
                             f"pass fill=<m/s> or change the grid")
        val = val.copy()
        val[hole] = fill
        comment = f"{n} of {hole.size} grid points {why} set to {fill:g} m s-1 (fill)"
    return [val[:, c].reshape(grid_shape) for c in range(3)], comment


def from_points(path, points, velocities, x, y, z, *, method="linear", fill=0.0,
                max_distance=None, attrs=None):
    """A point cloud resampled to a regular grid and written with write_field (steady).

    points: N x 3 positions (m, x east, y north, z up); velocities: N x 3 air velocities at
    them (m/s, along x, y, z). x, y, z: the grid's coordinates (m, strictly increasing).
    method: scipy.interpolate.griddata's "linear" (barycentric in the points' Delaunay
    tetrahedra: exact for a linear field) or "nearest". A cloud flat along an axis (a
    horizontal slice: every z the same) is interpolated in the other axes; grid points off
    its plane are holes (with "linear").

    Holes: grid points outside the convex hull of the points ("linear"), and with
    max_distance (m) those farther than that from every point (gaps in a non-convex cloud,
    e.g. buildings). They are set to fill (m/s, every component; said in the comment
    attribute), or refused with ValueError if fill is None. Returns path.
    """
    points = _cloud("points", points)
    velocities = _cloud("velocities", velocities, n=len(points))
    x, y, z = _axis("x", x), _axis("y", y), _axis("z", z)
    fill = _fill_value(fill)
    attrs = _attrs(attrs)
    val, hole, why = _resample(points, velocities, x, y, z, method, max_distance, "from_points")
    (u, v, w), comment = _fill_holes(val, hole, fill, why, (z.size, y.size, x.size))
    attrs.setdefault("source", f"point cloud of {len(points)} points, griddata {method}")
    return write_field(path, x, y, z, u, v, w, attrs=_add_comment(attrs, comment))


def _read_csv(csv_path):
    """Positions and velocities of a CSV with a header naming x, y, z, u, v, w."""
    header, at = None, 0
    with open(csv_path) as f:
        for at, line in enumerate(f):
            if line.strip() and not line.lstrip().startswith("#"):
                header = [h.strip().strip('"').strip().lower() for h in line.split(",")]
                break
    if header is None:
        raise ValueError(f"csv_path: {csv_path} has no header (x,y,z,u,v,w)")
    cols = []
    for c in ("x", "y", "z", "u", "v", "w"):
        if header.count(c) != 1:
            raise ValueError(f"csv_path: {csv_path}'s header {','.join(header)} has "
                             f"{'no' if c not in header else 'more than one'} column {c!r} "
                             f"(x,y,z,u,v,w are needed)")
        cols.append(header.index(c))
    try:
        with warnings.catch_warnings():  # no rows: said below
            warnings.simplefilter("ignore", UserWarning)
            data = np.loadtxt(csv_path, delimiter=",", comments="#", skiprows=at + 1,
                              usecols=cols, ndmin=2, dtype=np.float64)
    except ValueError as e:
        raise ValueError(f"csv_path: {csv_path}: {e}") from None
    if data.shape[0] == 0:
        raise ValueError(f"csv_path: {csv_path} has a header and no rows")
    return data[:, :3], data[:, 3:]


def from_points_csv(path_out, csv_path, x, y, z, *, method="linear", fill=0.0,
                    max_distance=None, attrs=None):
    """from_points on a CSV file: a header naming the columns x, y, z, u, v, w (in any order,
    others ignored, case and quotes ignored; lines starting with # skipped), then one point
    a row (m, m/s; x east, y north, z up). Returns path_out."""
    points, velocities = _read_csv(csv_path)
    attrs = _attrs(attrs)
    attrs.setdefault("source", f"{os.path.basename(os.fspath(csv_path))}: {len(points)} "
                               f"points, griddata {method}")
    return from_points(path_out, points, velocities, x, y, z, method=method, fill=fill,
                       max_distance=max_distance, attrs=attrs)


# ---------------------------------------------------------------------------------------------
# NetCDF inputs


def _var(ds, name, dims, path, what):
    var = ds.variables.get(name)
    if var is None:
        raise ValueError(f"{what}: {path} has no variable {name!r}")
    if tuple(var.dimensions) != tuple(dims):
        raise ValueError(f"{what}: {path}'s {name} is on ({', '.join(var.dimensions)}), "
                         f"expected ({', '.join(dims)})")
    return var


def _coord(ds, name, path, what):
    var = ds.variables.get(name)
    if var is None:
        raise ValueError(f"{what}: {path} has no coordinate variable {name!r}")
    return _axis(f"{what}: {path}'s {name}", var[:])


def _palm_holes(var, a):
    """The mask of PALM's fill values in a (the variable's own and -9999, -999999)."""
    fills = list(_PALM_FILLS)
    for att in ("_FillValue", "missing_value"):
        if att in var.ncattrs():
            fills.extend(np.ravel(np.asarray(var.getncattr(att), dtype=np.float64)).tolist())
    hole = ~np.isfinite(a) | (np.abs(a) >= 0.99 * _NC_FILL_DOUBLE)
    for f in fills:
        hole |= a == f
    return hole


def from_palm(path_out, palm_path, *, times=None, fill=0.0, attrs=None):
    """PALM's 3-D NetCDF output (DATA_3D_NETCDF, e.g. <case>_3d.000.nc) as a staggered field.

    Read: u (time, zu_3d, y, xu), v (time, zu_3d, yv, x), w (time, zw_3d, y, x) and their
    coordinate variables (m; PALM's x east, y north, z up above the model's bottom) and time
    (s of simulated time, kept: the field's time; wind.field.t_offset shifts it). Written:
    u on (z, y, xu), v on (z, yv, x), w on (zw, y, x) with z = zu_3d, zw = zw_3d: each
    component keeps its own grid and its values exactly.

    times: the frames to convert: None (all), an index, a sequence of indices (increasing)
    or a slice. fill: what PALM's fill values (below the terrain, inside buildings: the
    variable's _FillValue or missing_value, -9999, -999999) become (m/s; said in the comment
    attribute); None refuses them (ValueError). Returns path_out.
    """
    what = "palm_path"
    fill = _fill_value(fill)
    attrs = _attrs(attrs)
    nc = _need("netCDF4", "from_palm")
    spec = {"u": ("time", "zu_3d", "y", "xu"), "v": ("time", "zu_3d", "yv", "x"),
            "w": ("time", "zw_3d", "y", "x")}
    with nc.Dataset(os.fspath(palm_path)) as ds:
        ds.set_auto_mask(False)
        vars_ = {c: _var(ds, c, d, palm_path, what) for c, d in spec.items()}
        co = {c: _coord(ds, c, palm_path, what)
              for c in ("time", "x", "xu", "y", "yv", "zu_3d", "zw_3d")}
        idx = _frames(times, co["time"].size)
        values, counts, total = {}, [], 0
        for c, var in vars_.items():
            a = np.asarray(var[idx, ...], dtype=np.float64)
            hole = _palm_holes(var, a)
            n = int(hole.sum())
            total += a.size
            if n:
                if fill is None:
                    first = tuple(int(i) for i in np.argwhere(hole)[0])
                    raise ValueError(f"fill: None refuses holes, and {palm_path}'s {c} has {n} "
                                     f"fill values (below the terrain or inside buildings), the "
                                     f"first at ({', '.join(spec[c])}) index {first}; pass "
                                     f"fill=<m/s> to replace them")
                a[hole] = fill
                counts.append(f"{c} {n}")
            values[c] = a
    comment = ""
    if counts:
        comment = (f"PALM fill values (below the terrain or inside buildings) set to {fill:g} "
                   f"m s-1 (fill): {', '.join(counts)} of {total} values")
    attrs.setdefault("source", f"PALM 3-D output {os.path.basename(os.fspath(palm_path))}")
    return write_field(path_out, co["x"], co["y"], co["zu_3d"], values["u"], values["v"],
                       values["w"], co["time"][idx], xu=co["xu"], yv=co["yv"], zw=co["zw_3d"],
                       attrs=_add_comment(attrs, comment))


def _stagger(a, axis):
    """Values at the n mass points along axis -> at the n + 1 faces: interior faces the mean of
    their two neighbours, the two edge faces their one neighbour's value."""
    a = np.moveaxis(a, axis, -1)
    out = np.empty(a.shape[:-1] + (a.shape[-1] + 1,))
    out[..., 1:-1] = 0.5 * (a[..., :-1] + a[..., 1:])
    out[..., 0] = a[..., 0]
    out[..., -1] = a[..., -1]
    return np.moveaxis(out, -1, axis)


def _interp_columns(heights, zc, vc):
    """Each column of vc (nk, ...) at its heights zc (nk, ..., increasing along the first
    axis) linearly interpolated to heights (nh,): (nh, ...), numpy.interp's result for every
    column (below the lowest height: the lowest value; above the highest: the highest)."""
    nk = zc.shape[0]
    out = np.empty((heights.size,) + zc.shape[1:])
    if nk == 1:
        out[:] = vc[0]
        return out
    for i, h in enumerate(heights):
        k = np.clip(np.sum(zc <= h, axis=0) - 1, 0, nk - 2)[np.newaxis]
        z0 = np.take_along_axis(zc, k, 0)[0]
        z1 = np.take_along_axis(zc, k + 1, 0)[0]
        v0 = np.take_along_axis(vc, k, 0)[0]
        v1 = np.take_along_axis(vc, k + 1, 0)[0]
        t = np.clip((h - z0) / (z1 - z0), 0.0, 1.0)
        out[i] = v0 + t * (v1 - v0)
    return out


def _wrf_times(ds, nc, nt, path):
    """The frames' times (s): XTIME (minutes since the simulation's start) * 60, else Times
    relative to the file's first frame, else 0 for one frame."""
    if "XTIME" in ds.variables:
        var = ds.variables["XTIME"]
        units = str(getattr(var, "units", "minutes")).strip().lower()
        per = {"minutes": 60.0, "minute": 60.0, "seconds": 1.0, "second": 1.0, "hours": 3600.0,
               "hour": 3600.0, "days": 86400.0, "day": 86400.0}.get(units.split(" ")[0])
        if per is None:
            raise ValueError(f"wrf_path: {path}'s XTIME has units {units!r} (minutes expected)")
        t = np.ravel(np.asarray(var[:], dtype=np.float64)) * per
    elif "Times" in ds.variables:
        raw = ds.variables["Times"][:]
        if raw.dtype.kind == "S" and raw.ndim == 2:
            raw = nc.chartostring(raw)
        strs = [s.decode() if isinstance(s, bytes) else str(s) for s in np.ravel(raw)]
        try:
            stamps = [datetime.datetime.strptime(s.strip(), "%Y-%m-%d_%H:%M:%S") for s in strs]
        except ValueError:
            raise ValueError(f"wrf_path: {path}'s Times {strs[:3]} are not "
                             f"YYYY-MM-DD_hh:mm:ss") from None
        t = np.array([(s - stamps[0]).total_seconds() for s in stamps])
    elif nt == 1:
        t = np.zeros(1)
    else:
        raise ValueError(f"wrf_path: {path} has {nt} frames and neither XTIME nor Times")
    if t.size != nt:
        raise ValueError(f"wrf_path: {path} has {t.size} times for {nt} frames")
    return t


def from_wrf(path_out, wrf_path, *, heights, times=None, attrs=None):
    """WRF output (wrfout) interpolated to heights above ground, as a field staggered in x
    and y.

    Read (WRF's names): U (Time, bottom_top, south_north, west_east_stag), V (Time,
    bottom_top, south_north_stag, west_east), W (Time, bottom_top_stag, south_north,
    west_east), PH and PHB (geopotential, m2 s-2, on bottom_top_stag), HGT (terrain height,
    m), the global attributes DX and DY (m), XTIME (minutes) or Times.

    Each column's height above ground is (PH + PHB) / 9.81 - HGT on the full (w) levels,
    the mean of two full levels on the mass (u, v) levels, the mean of the two neighbouring
    columns at the staggered u and v columns (the edge columns: their one neighbour). Every
    column of U, V, W is interpolated linearly to heights (m above ground, increasing, >= 0;
    numpy.interp's result); heights below a column's lowest level take that level's value
    (said in the comment attribute); a height above the highest mass level of any column is
    refused (ValueError).

    Written: u on (z, y, xu), v on (z, yv, x), w on (z, y, x) with z = heights,
    x = i * DX, y = j * DY (mass points, i, j from 0), xu = (i - 1/2) * DX,
    yv = (j - 1/2) * DY (m); the velocities are WRF's grid-relative ones (along the
    projection's x and y; wind.field.heading turns them). Times: XTIME * 60 (s since the
    simulation's start; wind.field.t_offset shifts them), else Times (s after the file's
    first frame). times: None (all frames), an index, indices (increasing) or a slice.
    Returns path_out.
    """
    what = "wrf_path"
    heights = _axis("heights", heights)
    if heights[0] < 0:
        raise ValueError(f"heights: above ground, >= 0 m (heights[0] = {heights[0]!r})")
    attrs = _attrs(attrs)
    nc = _need("netCDF4", "from_wrf")
    with nc.Dataset(os.fspath(wrf_path)) as ds:
        ds.set_auto_mask(False)
        U = _var(ds, "U", ("Time", "bottom_top", "south_north", "west_east_stag"), wrf_path, what)
        V = _var(ds, "V", ("Time", "bottom_top", "south_north_stag", "west_east"), wrf_path, what)
        W = _var(ds, "W", ("Time", "bottom_top_stag", "south_north", "west_east"), wrf_path, what)
        PH = _var(ds, "PH", ("Time", "bottom_top_stag", "south_north", "west_east"), wrf_path, what)
        PHB = _var(ds, "PHB", ("Time", "bottom_top_stag", "south_north", "west_east"), wrf_path,
                   what)
        HGT = ds.variables.get("HGT")
        if HGT is None:
            raise ValueError(f"{what}: {wrf_path} has no variable 'HGT'")
        if tuple(HGT.dimensions) not in (("Time", "south_north", "west_east"),
                                         ("south_north", "west_east")):
            raise ValueError(f"{what}: {wrf_path}'s HGT is on ({', '.join(HGT.dimensions)}), "
                             f"expected (Time, south_north, west_east)")
        spacing = []
        for att in ("DX", "DY"):
            if att not in ds.ncattrs():
                raise ValueError(f"{what}: {wrf_path} has no global attribute {att} (m)")
            d = float(np.ravel(ds.getncattr(att))[0])
            if not (np.isfinite(d) and d > 0):
                raise ValueError(f"{what}: {wrf_path}'s {att} = {d} is not a spacing > 0 m")
            spacing.append(d)
        dx, dy = spacing
        nt, nk, ny, nxu = U.shape
        nx = nxu - 1
        for name, var, want in (("V", V, (nt, nk, ny + 1, nx)), ("W", W, (nt, nk + 1, ny, nx)),
                                ("PH", PH, (nt, nk + 1, ny, nx)),
                                ("PHB", PHB, (nt, nk + 1, ny, nx))):
            if var.shape != want:
                raise ValueError(f"{what}: {wrf_path}'s {name} has shape {var.shape}, "
                                 f"expected {want} from U's {U.shape}")
        if HGT.shape[-2:] != (ny, nx) or (HGT.ndim == 3 and HGT.shape[0] != nt):
            raise ValueError(f"{what}: {wrf_path}'s HGT has shape {HGT.shape}")
        t_all = _wrf_times(ds, nc, nt, wrf_path)
        idx = _frames(times, nt)
        out = {c: np.empty((idx.size, heights.size) + s)
               for c, s in (("u", (ny, nx + 1)), ("v", (ny + 1, nx)), ("w", (ny, nx)))}
        low = [np.inf, -np.inf]
        n_below = 0
        for o, f in enumerate(idx):
            hgt = np.asarray(HGT[f] if HGT.ndim == 3 else HGT[:], dtype=np.float64)
            zw = (np.asarray(PH[f], dtype=np.float64) + np.asarray(PHB[f], dtype=np.float64)) \
                / _WRF_G - hgt
            if not np.isfinite(zw).all():
                raise ValueError(f"{what}: {wrf_path}'s PH + PHB - HGT is not finite (frame {f})")
            rise = np.diff(zw, axis=0)
            if (rise <= 0).any():
                k, j, i = (int(a) for a in np.argwhere(rise <= 0)[0])
                raise ValueError(f"{what}: {wrf_path}'s heights (PH + PHB) / g do not increase "
                                 f"upward at frame {f}, column (j, i) = ({j}, {i}), level {k + 1}")
            zm = 0.5 * (zw[:-1] + zw[1:])
            zu, zv = _stagger(zm, 2), _stagger(zm, 1)
            top = min(zu[-1].min(), zv[-1].min())
            if heights[-1] > top:
                raise ValueError(f"heights: {heights[-1]:g} m is above the highest model level "
                                 f"of some column ({top:g} m above ground, frame {f})")
            for zc in (zu, zv):
                below = heights[:, None, None] < zc[0][None]
                n_below += int(below.sum())
                low = [min(low[0], zc[0].min()), max(low[1], zc[0].max())]
            out["u"][o] = _interp_columns(heights, zu, np.asarray(U[f], dtype=np.float64))
            out["v"][o] = _interp_columns(heights, zv, np.asarray(V[f], dtype=np.float64))
            out["w"][o] = _interp_columns(heights, zw, np.asarray(W[f], dtype=np.float64))
    comment = ""
    if n_below:
        comment = (f"{n_below} u and v values at heights below their column's lowest mass "
                   f"level ({low[0]:.4g} to {low[1]:.4g} m above ground) hold that level's "
                   f"value")
    x = np.arange(nx) * dx
    y = np.arange(ny) * dy
    xu = (np.arange(nx + 1) - 0.5) * dx
    yv = (np.arange(ny + 1) - 0.5) * dy
    attrs.setdefault("source", f"WRF output {os.path.basename(os.fspath(wrf_path))} at "
                               f"heights above ground")
    return write_field(path_out, x, y, heights, out["u"], out["v"], out["w"], t_all[idx],
                       xu=xu, yv=yv, attrs=_add_comment(attrs, comment))


# ---------------------------------------------------------------------------------------------
# VTK (OpenFOAM)


def _flat_ids(cell):
    """A cell's point indices, flattened (polyhedra are nested lists of faces)."""
    if isinstance(cell, (list, tuple)):
        parts = [_flat_ids(c) for c in cell]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)
    return np.ravel(np.asarray(cell, dtype=np.int64))


def _centres(points, data):
    """The mean of each cell's points (a hexahedron's centre)."""
    if isinstance(data, np.ndarray) and data.dtype != object and data.ndim == 2:
        return points[data].mean(axis=1)
    return np.array([points[np.unique(_flat_ids(c))].mean(axis=0) for c in data]).reshape(-1, 3)


def _vector(name, a, n, path):
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] != n:
        raise ValueError(f"array: {path}'s {name!r} has shape {a.shape}, not {n} x 3 (a vector "
                         f"at each point or cell)")
    return a


def _vtk_meshio(meshio, path, array, location):
    mesh = meshio.read(path)
    pts = np.asarray(mesh.points, dtype=np.float64)
    if pts.ndim == 2 and pts.shape[1] == 2:
        pts = np.column_stack([pts, np.zeros(len(pts))])
    point_names, cell_names = sorted(mesh.point_data), sorted(mesh.cell_data)
    if location in ("auto", "point") and array in mesh.point_data:
        return pts, _vector(array, mesh.point_data[array], len(pts), path), "point"
    if location in ("auto", "cell") and array in mesh.cell_data:
        centres, vals = [], []
        for block, data in zip(mesh.cells, mesh.cell_data[array]):
            c = _centres(pts, block.data)
            centres.append(c)
            vals.append(_vector(array, data, len(c), path))
        return np.concatenate(centres), np.concatenate(vals), "cell"
    raise ValueError(f"array: {array!r} is not among {path}'s "
                     f"{'' if location == 'auto' else location + ' '}data (point data: "
                     f"{point_names}, cell data: {cell_names})")


def _vtk_vtk(vtk, path, array, location):
    from vtk.util.numpy_support import vtk_to_numpy

    legacy = str(path).lower().endswith(".vtk")
    r = vtk.vtkGenericDataObjectReader() if legacy else vtk.vtkXMLGenericDataObjectReader()
    r.SetFileName(str(path))
    r.Update()
    ds = r.GetOutput()
    if ds is None or not ds.IsA("vtkDataSet"):
        raise ValueError(f"vtk_path: {path} is not one VTK data set (a multi-block file? "
                         f"convert one block)")

    def names(data):
        return sorted(data.GetArrayName(i) for i in range(data.GetNumberOfArrays()))

    n = ds.GetNumberOfPoints()
    if location in ("auto", "point") and ds.GetPointData().GetArray(array) is not None:
        pts = ds.GetPoints()
        pts = vtk_to_numpy(pts.GetData()) if pts is not None else \
            np.array([ds.GetPoint(i) for i in range(n)])
        vals = vtk_to_numpy(ds.GetPointData().GetArray(array))
        return np.asarray(pts, dtype=np.float64), _vector(array, vals, n, path), "point"
    if location in ("auto", "cell") and ds.GetCellData().GetArray(array) is not None:
        f = vtk.vtkCellCenters()
        f.SetInputData(ds)
        f.Update()
        pts = vtk_to_numpy(f.GetOutput().GetPoints().GetData())
        vals = vtk_to_numpy(ds.GetCellData().GetArray(array))
        return np.asarray(pts, dtype=np.float64), _vector(array, vals, len(pts), path), "cell"
    raise ValueError(f"array: {array!r} is not among {path}'s "
                     f"{'' if location == 'auto' else location + ' '}data (point data: "
                     f"{names(ds.GetPointData())}, cell data: {names(ds.GetCellData())})")


def from_vtk(path_out, vtk_path, x, y, z, *, array="U", fill=0.0, method="linear",
             location="auto", max_distance=None, reader=None, attrs=None):
    """OpenFOAM output as VTK (foamToVTK: legacy .vtk, or .vtu), resampled to the grid x, y, z
    with from_points' method and written with write_field (steady).

    array: the velocity array (m/s, a 3-vector; OpenFOAM's U). location: "point" (the point
    data), "cell" (the cell data at the cells' centres: the mean of each cell's points), or
    "auto" (point data if the file has the array there, else cell data). The mesh's x, y, z
    are taken as east, north, up (m): a case with another up axis must be rotated first.
    method, fill, max_distance: from_points' (grid points outside the hull of the points, or
    farther than max_distance m from every point, become fill m/s, or ValueError if fill is
    None). reader: "meshio" (python3-meshio), "vtk" (python3-vtk9), or None: meshio if
    importable, else vtk. Returns path_out.
    """
    if location not in ("auto", "point", "cell"):
        raise ValueError(f"location: {location!r} is not 'auto', 'point' or 'cell'")
    if reader not in (None, "meshio", "vtk"):
        raise ValueError(f"reader: {reader!r} is not 'meshio', 'vtk' or None")
    x, y, z = _axis("x", x), _axis("y", y), _axis("z", z)
    fill = _fill_value(fill)
    attrs = _attrs(attrs)
    path = os.fspath(vtk_path)
    if not os.path.exists(path):
        raise ValueError(f"vtk_path: {path} does not exist")
    if reader is None:
        try:
            mod, reader = importlib.import_module("meshio"), "meshio"
        except ImportError:
            try:
                mod, reader = importlib.import_module("vtk"), "vtk"
            except ImportError:
                raise ImportError("quadwind.fields.from_vtk needs the Python module meshio or "
                                  "vtk: install the Debian package python3-meshio (or "
                                  "python3-vtk9)") from None
    else:
        mod = _need(reader, "from_vtk")
    read = _vtk_meshio if reader == "meshio" else _vtk_vtk
    pts, vals, where = read(mod, path, array, location)
    bad = ~(np.isfinite(pts).all(axis=1) & np.isfinite(vals).all(axis=1))
    if bad.any():
        raise ValueError(f"vtk_path: {path}'s {array} or positions are not finite at "
                         f"{int(bad.sum())} {where}s")
    attrs.setdefault("source", f"{os.path.basename(path)}: {where} data {array} "
                               f"({len(pts)} {where}s), griddata {method}")
    return from_points(path_out, pts, vals, x, y, z, method=method, fill=fill,
                       max_distance=max_distance, attrs=attrs)
