"""Shared fixtures: the repository, the CMake build (QUADWIND_BUILD, default build/) and
the reference programs flown from C."""
import os
import subprocess

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("QUADWIND_BUILD", os.path.join(ROOT, "build"))
if not os.path.isabs(BUILD):
    BUILD = os.path.join(ROOT, BUILD)
CLI = os.path.join(BUILD, "quadwind")


@pytest.fixture(scope="session")
def cli():
    if not os.access(CLI, os.X_OK):
        pytest.skip(f"{CLI} not built (cmake --build build)")
    return CLI


@pytest.fixture(scope="session")
def fly_c(tmp_path_factory):
    """A function (file, seed, steps, sets) -> (time, state, omega, wind) arrays flown by the
    CMake-built static libraries."""
    libs = [os.path.join(BUILD, "io", "libquadwind_io.a"), os.path.join(BUILD, "libquadwind.a")]
    if not all(os.path.exists(p) for p in libs):
        pytest.skip("the CMake build's static libraries are missing")
    exe = str(tmp_path_factory.mktemp("flyc") / "fly_c")
    src = os.path.join(os.path.dirname(__file__), "fly_c.c")
    subprocess.run(["cc", "-std=c11", "-O2", "-o", exe, src, "-I" + os.path.join(ROOT, "include"),
                    "-I" + os.path.join(ROOT, "io", "include")] + libs +
                   ["-lconfig", "-ljansson", "-lnetcdf", "-lpthread", "-lm"],
                   check=True)

    def fly(file, seed, steps, sets=(), n_rotor=4):
        p = subprocess.run([exe, file or "-", str(seed), str(steps)] + list(sets),
                           check=True, capture_output=True)
        a = np.frombuffer(p.stdout, dtype=np.float64).reshape(-1, 1 + 13 + n_rotor + 3)
        return a[:, 0], a[:, 1:14], a[:, 14:14 + n_rotor], a[:, 14 + n_rotor:]

    return fly


def read_csv_text(path):
    """Header and rows of a CSV as lists of strings."""
    with open(path) as f:
        lines = f.read().splitlines()
    return lines[0].split(","), [ln.split(",") for ln in lines[1:]]


def fmt9(x):
    """A value as the tool writes it: %.9g, no negative zero, whole numbers with '.0'."""
    t = "%.9g" % (float(x) + 0.0)
    return t if any(c in t for c in ".eni") else t + ".0"
