#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the build tree into a temporary prefix, then configures, builds and runs two consumer
# projects against it with the same compiler flags (e.g. the sanitizers):
#  - consumer/     find_package(frictionlab): every layer, a scenario kind of its own
#  - consumer_rt/  find_package(frictionlab COMPONENTS rt): must find Eigen and nothing else, and
#                  link no frictionlab dependency but the C++ runtime (checked on the link line,
#                  the CMake cache and ldd).
# Usage: run.sh BUILD_DIR SOURCE_DIR [CXX_FLAGS]
set -euo pipefail
build=$1 src=$2 flags=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/share/licenses/frictionlab/LICENSE" || { echo "LICENSE not installed"; exit 1; }
for project in consumer consumer_rt; do
  cmake -S "$src/tests/$project" -B "$work/$project" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
        -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
        -DFRICTIONLAB_EXAMPLE_SOURCE="$src/examples/03_servo_loop.cpp" \
        > "$work/$project.configure.log"
  cmake --build "$work/$project" > "$work/$project.build.log"
done
"$work/consumer/consumer"
"$work/consumer_rt/servo_loop"

# What the real-time consumer brought in.
cache="$work/consumer_rt/CMakeCache.txt"
for dep in Ceres SUNDIALS yaml-cpp fmt nlohmann_json CLI11; do
  if grep -q "^${dep}_DIR:PATH=/" "$cache"; then echo "consumer_rt found $dep: frictionlab::rt must need Eigen only"; exit 1; fi
done
grep -q "^Eigen3_DIR:PATH=/" "$cache" || { echo "consumer_rt did not look for Eigen"; exit 1; }
link=$(ninja -C "$work/consumer_rt" -t commands servo_loop | tail -1)
echo "consumer_rt link line: $link"
# Each word of the link line that names a library by its ending (.a, .so, .so.N): a folder of the
# path may itself hold ".a" (mktemp's tmp.aXXXX), so the whole word's ending decides, not a match inside it.
# read -a splits on blanks without expanding a word as a glob pattern (an unquoted $link would).
read -r -a words <<< "$link"
for word in "${words[@]}"; do
  case "$word" in
    *.a | *.so | *.so.[0-9]*) ;;
    *) continue ;;
  esac
  case "$(basename "$word")" in
    libfrictionlab_rt.a) ;;
    *) echo "consumer_rt links $word besides frictionlab::rt"; exit 1 ;;
  esac
done
ldd "$work/consumer_rt/servo_loop" > "$work/ldd.txt"
cat "$work/ldd.txt"
if grep -v -E 'linux-vdso|ld-linux|libstdc\+\+|libm\.so|libgcc_s|libc\.so|libasan|libubsan' "$work/ldd.txt" | grep -q '=>'; then
  echo "consumer_rt depends on a shared library besides the C++ runtime"; exit 1
fi
