#!/usr/bin/env bash
# Installs what quadwind needs to build, test and plot on Debian 12.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake pkg-config \
  libconfig-dev libjansson-dev libcmocka-dev libfftw3-dev zlib1g-dev \
  gnuplot-nox openmpi-bin libopenmpi-dev \
  libhdf5-dev python3-h5py libnetcdf-dev netcdf-bin \
  chromium python3 strace >/dev/null  # chromium, python3: the viewer test (tests/viewer); strace: the write-order check of tests/cli/cli_output_test.sh; libhdf5-dev: quadwind sweep --format hdf5, python3-h5py: its tests; libnetcdf-dev: wind fields from NetCDF files (io/field_netcdf.c), netcdf-bin: ncgen, which writes the tests' NetCDF files
# the Python package (python/, docs/python.md); pandas is optional; python3-netcdf4,
# python3-scipy: the wind-field converters, python3-netcdf4 also the field reader's
# cross-read test (tests/io/test_field_io.c)
$SUDO apt-get install -y -qq --no-install-recommends \
  python3-dev python3-numpy python3-pytest python3-setuptools python3-pip python3-venv \
  python3-pandas python3-netcdf4 python3-scipy >/dev/null
# quadwind sitl's test of PX4's protocol against an independent MAVLink implementation
# (tests/sitl/node: node-mavlink from npm, pinned by its package-lock.json)
command -v npm >/dev/null || $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
npm ci --prefix "$(dirname "$0")/../tests/sitl/node" --no-audit --no-fund --loglevel=error
echo "install-deps: done"
