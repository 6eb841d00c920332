#!/bin/sh
# SPDX-License-Identifier: MIT
# Compiler launcher for the fuzz targets that link the library (tests/CMakeLists.txt): CMake calls
#   clang.sh compile|link CLANGXX <the configured compiler> <its arguments...>
# and this runs CLANGXX (through ccache when there is one) with the same arguments and libFuzzer's
# instrumentation (compile) or runtime (link), ASan and UBSan. Only the sources a fuzz target lists
# are instrumented; the rest of the library comes from the ordinary (GCC) build.
set -eu
mode=$1 clangxx=$2
shift 3
case $mode in
  compile) san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g" ;;
  link) san="-fsanitize=fuzzer,address,undefined" ;;
  *) echo "clang.sh: unknown mode $mode" >&2; exit 2 ;;
esac
if command -v ccache >/dev/null 2>&1 && [ "$mode" = compile ]; then
  exec ccache "$clangxx" "$@" $san
fi
exec "$clangxx" "$@" $san
