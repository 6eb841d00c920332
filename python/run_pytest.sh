#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs pytest with Debian's interpreter; "no tests collected" (exit 5) is a failure, not a pass.
# usage: run_pytest.sh PYTHON TESTDIR...
set -u
python="$1"; shift
"$python" -m pytest -q -p no:cacheprovider "$@"
rc=$?
if [ "$rc" -eq 5 ]; then
  echo "run_pytest.sh: pytest collected no tests: failing" >&2
  exit 1
fi
exit "$rc"
