#!/usr/bin/env bash
# Command (2) of the README: installs what is missing, builds, and passes every test.
#   1. the default build (RelWithDebInfo) and all of its tests: unit, rig, vcan, monitor;
#   2. the ASan + UBSan build (Debug -O1) and its tests: unit, rig and monitor, the rig
#      processes included (every process a test starts gets the preset's ASAN_OPTIONS);
#   3. the ThreadSanitizer build (Debug -O1) of what its tests run, and those tests: the
#      threaded unit tests (ring, seqlock slot, LoopWakeup), rig and monitor.
# Left out of 2 and 3 (CMakePresets.json, deploy/sanitizers/test_labels.cmake): the tests
# labelled sanitizer_timing (wall-time and RSS bounds the instrumentation itself breaks), and
# vcan where vcan0 needs the user-mode Linux guest: a sanitized process cannot start there (the
# guest's address space ends at 512 GiB; ASan's shadow and TSan's heap sit above it). On a host
# with vcan0, step 2 runs the vcan tests too.
# Each step prints its time ("== time: ...").
# Usage: deploy/test.sh [extra ctest arguments for step 1, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh

step_start=0
begin() { echo "== $*"; step_start=$SECONDS; }
took() { echo "== time: $* $((SECONDS - step_start)) s"; }

host_has_vcan() {  # as deploy/vcan/with-vcan.sh decides: root, and vcan0 there or creatable
  [[ "$(id -u)" -eq 0 ]] || return 1
  if ! ip link show vcan0 >/dev/null 2>&1; then
    modprobe vcan >/dev/null 2>&1 || true
    ip link add dev vcan0 type vcan >/dev/null 2>&1 || return 1
  fi
  ip link set up vcan0 >/dev/null 2>&1
}

# A fresh build tree has no ctest cost data, and ctest -j2 then starts the tests in file order:
# a long test started last keeps the step waiting for it alone. Each preset's tree is seeded
# with the timings committed in .ci/ctest-costs/ (refresh.sh), so the longest start first; a
# tree that has its own data keeps it.
seed_test_costs() {  # PRESET
  local to="build/$1/Testing/Temporary/CTestCostData.txt"
  [[ -f "$to" || ! -f ".ci/ctest-costs/$1.txt" ]] && return 0
  mkdir -p "$(dirname "$to")" && cp ".ci/ctest-costs/$1.txt" "$to"
}

begin "build: default"
deploy/build.sh default
took "build default"
begin "test: default"
seed_test_costs default
ctest --preset default -j2 "$@"
took "test default"

begin "build: debug-asan"
deploy/build.sh debug-asan
took "build debug-asan"
begin "test: debug-asan"
seed_test_costs debug-asan
ctest --preset debug-asan -j2
if [[ "${ADCS_VCAN_FORCE_UML:-0}" != 1 ]] && host_has_vcan; then
  ctest --preset debug-asan-vcan
else
  echo "== debug-asan: vcan tests left out (no vcan0 on this host; the user-mode Linux guest cannot run ASan)"
fi
took "test debug-asan"

begin "build: tsan"
deploy/build.sh tsan
took "build tsan"
begin "test: tsan"
seed_test_costs tsan
ctest --preset tsan -j2
took "test tsan"
