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
