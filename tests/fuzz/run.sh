#!/bin/sh
# SPDX-License-Identifier: MIT
# A short libFuzzer run of FUZZER over the checked-in CORPUS (ctest): RUNS inputs, new ones kept in
# a scratch folder (never in the source tree). Usage: run.sh FUZZER CORPUS SCRATCH RUNS
set -eu
fuzzer=$1 corpus=$2 scratch=$3 runs=$4
rm -rf "$scratch"
mkdir -p "$scratch"
exec "$fuzzer" -seed=1 -runs="$runs" -max_len=4096 -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 \
  -artifact_prefix="$scratch/" \
  "$scratch" "$corpus"
