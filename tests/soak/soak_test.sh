#!/usr/bin/env bash
# The 2-minute CI version of deploy/bench/soak.sh (tests/soak/CMakeLists.txt says what it
# asserts and why that holds under load). Usage: soak_test.sh <build bin dir>.
# Keeps its raw files (samples, stalls, the run folder) only when it fails.
set -u -o pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
for exe in plant_sim controller monitor; do
  [[ -x "$bin/$exe" ]] || { echo "soak_test: $exe not built in $bin" >&2; exit 1; }
done
work="$(mktemp -d /tmp/soak-ci.XXXXXX)"
"$repo/deploy/bench/soak.sh" --duration 120 --every 5 --warmup 30 --domain 172 \
  --build-dir "$bin" --work "$work" --check
rc=$?
if [[ $rc -eq 0 ]]; then
  rm -rf "$work"
else
  echo "soak_test: FAILED (exit $rc); raw files kept in $work" >&2
fi
exit $rc
