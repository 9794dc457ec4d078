#!/usr/bin/env bash
# deploy/hil run --record --monitor: a 3 s lockstep run at 100 Hz (300 control steps, DDS domain
# 78) leaves <run>/recording.mcap, which mcap_tool verifies and recording_check compares with the
# rig's own files (plant steps, trajectory CSV rows, the monitor's counts, the CSV's torque).
# Usage: hil_record_test.sh BIN_DIR RECORDING_CHECK OUT_DIR. Leaves OUT_DIR/recording.mcap and
# OUT_DIR/expected.json for the outside check (rig.hil_record_outside).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1" check="$2" out="$3"
rm -rf "$out"
mkdir -p "$out/runs"
# --csv-every 0.01: one CSV row per control step.
"$repo/deploy/hil" run --clock lockstep --duration 3 --rate-hz 100 --csv-every 0.01 --domain 78 \
  --record --monitor --build-dir "$bin" --out "$out/runs" --priority 0 --plant-priority 0
run="$(ls -d "$out"/runs/*/ | head -n 1)"
run="${run%/}"
[[ -s "$run/recording.mcap" && -s "$run/recorder.log" ]] || { echo "no recording or recorder log in $run" >&2; exit 1; }
grep -q '"recording"' "$run/manifest.json" || { echo "the manifest does not list the recording" >&2; exit 1; }
grep -q 'recorder: .* 0 dropped' "$run/recorder.log" || { echo "the recorder's last line reports drops" >&2; cat "$run/recorder.log" >&2; exit 1; }
"$bin/mcap_tool" verify "$run/recording.mcap"
"$check" "$run" "$repo/idl" "$out/expected.json"
cp "$run/recording.mcap" "$out/recording.mcap"
echo "hil --record: recording verified against the plant, the CSV and the monitor"
