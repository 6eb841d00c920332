#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds and runs the whole test suite: the Release build, then the same suite under
# AddressSanitizer + UndefinedBehaviorSanitizer (set FRICTIONLAB_SKIP_SANITIZE=1 to skip it).
# Benchmarks run briefly as a smoke test (never a timing gate).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FRICTIONLAB_JOBS:-$(nproc)}
# One ctest job more than there are cores: the extra one is for a test that mostly waits (the
# LinuxCNC sessions); every other test claims one of $jobs "cpu" slots (cmake/test_resources.cmake).
cpus() {
  mkdir -p "build/$1"
  printf '{"version": {"major": 1, "minor": 0}, "local": [{"cpu": [{"id": "cores", "slots": %d}]}]}\n' "$jobs" \
    > "build/$1/ctest-cpus.json"
  echo "$PWD/build/$1/ctest-cpus.json"  # ctest reads it from the build folder
}
cmake --preset release > /dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$((jobs + 1))" --resource-spec-file "$(cpus release)"
if [ "${FRICTIONLAB_SKIP_SANITIZE:-0}" != "1" ]; then
  cmake --preset sanitize > /dev/null
  cmake --build --preset sanitize -j "$jobs"
  ctest --preset sanitize -j "$((jobs + 1))" --resource-spec-file "$(cpus sanitize)"
fi
