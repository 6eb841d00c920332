#!/bin/sh
# SPDX-License-Identifier: MIT
# Compiler launcher that swaps the configured compiler for another (tests/CMakeLists.txt: the test
# code compiled by clang in a GCC build). CMake calls
#   compile_with.sh OTHER CONFIGURED [LAUNCHER...] CONFIGURED ARGS...
# and this runs [LAUNCHER...] OTHER ARGS...: the same arguments, the user's own launcher (ccache)
# kept. Only compiling goes through here; the configured compiler still links.
set -eu
other=$1 configured=$2
shift 2
launcher=""
while [ "$#" -gt 0 ] && [ "$1" != "$configured" ]; do
  launcher="$launcher $1"
  shift
done
if [ "$#" -eq 0 ]; then
  echo "compile_with.sh: the configured compiler $configured is not in the command" >&2
  exit 2
fi
shift
# shellcheck disable=SC2086  # the launcher's words are CMake's list, split on purpose
exec $launcher "$other" "$@"
