#!/usr/bin/env bash
# Command (2) of the README: installs what is missing, builds, and passes every test.
#   1. the default build (RelWithDebInfo) and all of its tests: unit, rig, vcan, monitor;
#   2. the sanitizer build (ASan + UBSan, Debug) and its unit tests (the slow closed-loop runs
#      and the DDS/CAN process tests stay in step 1).
# Usage: deploy/test.sh [extra ctest arguments for step 1, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh

echo "== build: default"
deploy/build.sh default
echo "== test: default"
ctest --preset default -j2 "$@"

echo "== build: debug-asan (unit tests)"
deploy/build.sh debug-asan
echo "== test: debug-asan"
ctest --preset debug-asan -j2 -LE slow
