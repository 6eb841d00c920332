#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds and runs the whole test suite: the Release build, then the same suite under
# AddressSanitizer + UndefinedBehaviorSanitizer (set FRICTIONLAB_SKIP_SANITIZE=1 to skip it).
# Benchmarks run briefly as a smoke test (never a timing gate).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FRICTIONLAB_JOBS:-$(nproc)}
cmake --preset release > /dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"
if [ "${FRICTIONLAB_SKIP_SANITIZE:-0}" != "1" ]; then
  cmake --preset sanitize > /dev/null
  cmake --build --preset sanitize -j "$jobs"
  ctest --preset sanitize -j "$jobs"
fi
