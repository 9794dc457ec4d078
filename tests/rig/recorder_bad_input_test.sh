#!/usr/bin/env bash
# The recorder refuses bad input with a clear message and a non-zero exit, before any DDS:
# an --out in a folder that does not exist, an unknown option, a bad --compression, no --out,
# a --can interface that does not exist;
# the controller refuses --record in realtime and into a folder that does not exist; and
# deploy/hil refuses --record with a rig file that places no monitor (the recorder runs on the
# monitor's host).
# Usage: recorder_bad_input_test.sh BIN_DIR
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
fails=0
expect_refused() {  # PATTERN COMMAND...: non-zero exit and PATTERN in its output
  local pattern="$1"; shift
  local output rc
  output="$("$@" 2>&1)"; rc=$?
  if [[ $rc -eq 0 ]] || ! grep -q -- "$pattern" <<<"$output"; then
    echo "FAIL: '$*' gave exit $rc and: $output (wanted non-zero and '$pattern')" >&2
    fails=$((fails + 1))
  else
    echo "ok: '$*' refused (exit $rc): $(head -n 1 <<<"$output")"
  fi
}
expect_refused "no folder /nonexistent-adcs-dir" "$bin/recorder" --domain 79 --out /nonexistent-adcs-dir/x.mcap
expect_refused "bogus" "$bin/recorder" --domain 79 --out /tmp/x.mcap --bogus
expect_refused "compression" "$bin/recorder" --domain 79 --out /tmp/x.mcap --compression lz4
expect_refused "out" "$bin/recorder" --domain 79
# A CAN interface that does not exist (or no CAN in this kernel): named, before any DDS.
expect_refused "recorder: --can can9: " "$bin/recorder" --domain 79 --out /tmp/x.mcap --can can9
# The controller's own recorder (lockstep only).
expect_refused "record needs --clock lockstep" "$bin/controller" --domain 79 --record /tmp/x.mcap
expect_refused "record /nonexistent-adcs-dir/x.mcap: no folder /nonexistent-adcs-dir" \
  "$bin/controller" --domain 79 --clock lockstep --record /nonexistent-adcs-dir/x.mcap
rig="$(mktemp /tmp/adcs-recorder-rig.XXXXXX.yaml)"
trap 'rm -f "$rig"' EXIT
sed '/^  monitor: /d' "$repo/deploy/rigs/three_hosts.yaml" >"$rig"
expect_refused "places no monitor, whose host the recorder runs on" "$repo/deploy/hil" run --record --rig "$rig" --build-dir "$bin"
exit $((fails > 0))
