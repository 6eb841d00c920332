#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian 12 package frictionlab needs to build, test, benchmark and plot.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev          # fixed-size state vectors and covariances
  libsundials-dev        # CVODE (BDF), the tight-tolerance reference integrator
  libceres-dev           # nonlinear least squares for friction identification
  libyaml-cpp-dev        # scenario files, with line numbers for error messages
  libcli11-dev           # command line
  libfmt-dev             # formatting of tables and messages
  nlohmann-json3-dev     # summary and study JSON
  libgtest-dev libgmock-dev
  libbenchmark-dev       # bench/ target
  gnuplot-nox            # PNG and SVG figures
  python3-numpy python3-scipy  # the scipy peer baseline in bench/
  pybind11-dev python3-dev python3-pytest python3-matplotlib python3-venv  # the Python package (python/)
  time                   # GNU /usr/bin/time: wall time and peak memory in scripts/performance.py
  clang                  # the release and sanitize presets' compiler; the libFuzzer targets (tests/fuzz/)
  libsqlite3-dev         # sweep databases
  libopenmpi-dev openmpi-bin   # sweep over MPI ranks (optional at build time: found or not)
  linuxcnc-uspace linuxcnc-uspace-dev  # flcomp/flplant HAL components and their halrun tests (linuxcnc/)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: installed ${missing[*]}"
