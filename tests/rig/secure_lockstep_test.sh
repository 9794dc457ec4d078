#!/usr/bin/env bash
# Issue #14, test 1, by the trajectory: a participant with no certificate discovers nothing of a
# secure rig, and its commands do not change plant_sim's trajectory. The stranger,
# pattern_publisher --forge-lockstep-answers, reads the plant's lockstep sensor sets and answers
# each at once with its own command (0.0123 N m on every wheel), racing the controller; the
# plant uses the first answer to a step that passes its checks. Two lockstep runs of the
# paper's 200 s default case (nominal, pd_smc, 100 Hz) beside it, on DDS domain 73 (200 s, not
# less: a 20 s case ends in half a second of wall time, once before the stranger had discovered
# the plant):
#   1. without --secure: the trajectory is not adcs_sim's (the stranger steered the rig; the
#      check of run 2 could fail, and does without security);
#   2. with --secure: the trajectory is adcs_sim's byte for byte, the plant matched one command
#      writer, and the stranger answered no sensor set (it never received one, in a run that
#      lasts ~10 s, longer than the slow discovery the open run allows for).
# Lockstep: bytes and counts, no timing. Usage: secure_lockstep_test.sh <bin>
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d)"
stranger_pid=""
trap '[[ -n "$stranger_pid" ]] && kill "$stranger_pid" 2>/dev/null; rm -rf "$out"' EXIT
domain=73 duration_s=200 rate_hz=100

"$bin/adcs_sim" --scenario "$repo/deploy/scenarios/nominal.yaml" \
  --controller "$repo/deploy/controllers/pd_smc.yaml" --rate-hz "$rate_hz" \
  --duration "$duration_s" --csv "$out/adcs_sim.csv" --csv-every 0.1 >"$out/adcs_sim.log" 2>&1 ||
  { cat "$out/adcs_sim.log" >&2; echo "FAIL: adcs_sim failed" >&2; exit 1; }

run() {  # run NAME [hil options]: a lockstep run beside the stranger; prints the run folder
  local name="$1"; shift
  # Started first, and the rig once its reader and writer exist: it is on the domain before
  # the loop's first step.
  "$bin/pattern_publisher" --qos "$repo/deploy/qos/adcs_qos.xml" --domain "$domain" \
    --satellite 1 --seconds 120 --forge-lockstep-answers --forged-torque 0.0123 \
    >"$out/$name-stranger.log" 2>&1 &
  stranger_pid=$!
  for ((i = 0; i < 300; i++)); do
    grep -q "forging lockstep answers" "$out/$name-stranger.log" && break
    kill -0 "$stranger_pid" 2>/dev/null ||
      { cat "$out/$name-stranger.log" >&2; echo "FAIL: the stranger did not start" >&2; exit 1; }
    sleep 0.1
  done
  "$repo/deploy/hil" run --clock lockstep --rate-hz "$rate_hz" --duration "$duration_s" \
    --scenario "$repo/deploy/scenarios/nominal.yaml" \
    --controller "$repo/deploy/controllers/pd_smc.yaml" \
    --domain "$domain" --build-dir "$bin" --out "$out/$name" --priority 0 --plant-priority 0 \
    --csv-every 0.1 "$@" >"$out/$name-hil.log" 2>&1 ||
    { cat "$out/$name-hil.log" >&2; echo "FAIL: deploy/hil run $* failed" >&2; exit 1; }
  kill -INT "$stranger_pid"; wait "$stranger_pid" || true; stranger_pid=""
  ls -d "$out/$name"/*/ | head -n 1
}
answered() { sed -n 's/.*pattern_publisher: \([0-9]*\) sensor sets answered.*/\1/p' "$1"; }

# Without security the stranger must have found the plant within the run: on loopback Fast DDS
# 2.9.1 sometimes takes a few seconds to match two processes' endpoints (once in six here), as
# long as the open 200 s case lasts (~4 s). So the open run is repeated, up to 5 times, until
# the stranger answered a sensor set; that is the test's precondition, not its result.
for attempt in 1 2 3 4 5; do
  open_run="$(run "open$attempt")"
  n="$(answered "$out/open$attempt-stranger.log")"
  [[ "${n:-0}" -gt 0 ]] && break
  echo "the stranger found no plant within open run $attempt; again" >&2
done
[[ "${n:-0}" -gt 0 ]] || { echo "FAIL: the stranger found no plant in 5 open runs" >&2; exit 1; }
if cmp -s "$out/adcs_sim.csv" "$open_run/trajectory.csv"; then
  echo "FAIL: without security the stranger answered $n sensor sets, the trajectory is adcs_sim's" >&2
  exit 1
fi
echo "without --secure: the stranger answered $n sensor sets and the trajectory is not adcs_sim's"

secure_run="$(run secure --secure)"
cmp "$out/adcs_sim.csv" "$secure_run/trajectory.csv" ||
  { echo "FAIL: with --secure the trajectory is not adcs_sim's" >&2; exit 1; }
n="$(answered "$out/secure-stranger.log")"
[[ "$n" == 0 ]] || { echo "FAIL: with --secure the stranger answered ${n:-?} sensor sets" >&2; exit 1; }
python3 - "$secure_run" <<'PY'
import json, os, sys
plant = json.load(open(os.path.join(sys.argv[1], "plant_stats.json")))
manifest = json.load(open(os.path.join(sys.argv[1], "manifest.json")))
assert manifest["security"]["on"], manifest.get("security")
assert plant["command_writers_matched"] == 1, f"command writers matched: {plant['command_writers_matched']}"
assert plant["rejected_commands"] == 0, plant["rejected_commands"]
PY
echo "with --secure: the trajectory is adcs_sim's byte for byte; the stranger received no sensor set"
