#!/usr/bin/env bash
# Every program exits 1 (the documented code for a command line or file it cannot use) on a
# usage error, not CLI11's 105..115, and 0 on --help. Usage: usage_exit_test.sh <bin dir>
set -uo pipefail
bin="$1"
fail=0
for exe in plant_sim controller wheel_bridge wheel_emulator monitor adcs_sim; do
  [[ -x "$bin/$exe" ]] || { echo "FAIL: $bin/$exe missing"; fail=1; continue; }
  "$bin/$exe" --no-such-option >/dev/null 2>&1; rc=$?
  [[ $rc -eq 1 ]] || { echo "FAIL: $exe --no-such-option exited $rc, expected 1"; fail=1; }
  "$bin/$exe" --help >/dev/null 2>&1; rc=$?
  [[ $rc -eq 0 ]] || { echo "FAIL: $exe --help exited $rc, expected 0"; fail=1; }
done
"$bin/plant_sim" --rate-hz abc >/dev/null 2>&1; rc=$?
[[ $rc -eq 1 ]] || { echo "FAIL: plant_sim --rate-hz abc exited $rc, expected 1"; fail=1; }
[[ $fail -eq 0 ]] && echo "PASS: usage errors exit 1, --help exits 0"
exit $fail
