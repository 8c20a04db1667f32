#!/usr/bin/env bash
# Builds quadwind (Release, warnings as errors) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
# MPI on when OpenMPI is installed (scripts/install-deps.sh), so the MPI campaign test runs
mpi=OFF; command -v mpicc >/dev/null && mpi=ON
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DQUADWIND_WERROR=ON -DQUADWIND_MPI=$mpi ${CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)"
# the Python package (python/, docs/python.md): built offline into a venv over Debian's
# numpy and pytest, its tests against this build
PY=/usr/bin/python3; [ -x "$PY" ] || PY=python3
VENV="$BUILD/python-venv"
[ -x "$VENV/bin/python" ] || "$PY" -m venv --system-site-packages "$VENV"
# setup.py builds the extension with CMake in python/build/ (kept: a rebuild is incremental)
QUADWIND_WERROR=1 "$VENV/bin/pip" install -q --no-build-isolation --no-index ./python
QUADWIND_BUILD="$BUILD" "$VENV/bin/python" -m pytest -q -p no:cacheprovider python/tests
