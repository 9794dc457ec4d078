#!/usr/bin/env bash
# deploy/hil's stop: SIGTERM to every process when the run ends, SIGKILL for one still running
# $ADCS_HIL_STOP_GRACE_S later (the monitor: SIGINT, 12 times as long), and a killed process
# fails the run, saying so.
#   1. ADCS_HIL_STOP_GRACE_S=soon: refused (exit 1, the variable named), no run folder.
#   2. A 4 s realtime run with ADCS_HIL_STOP_GRACE_S=1 whose controller is SIGSTOPped 1 s into
#      the loop (a stand-in for one that hangs on its way out: a stopped process keeps SIGTERM
#      pending): plant_sim runs the scenario to its end in its zero-torque fail-safe, the
#      launcher kills the controller 1 s after its SIGTERM and exits 2 naming that, in its
#      output, events.log and the manifest.
#   3. The same with a hot standby (--standby) SIGSTOPped: killed at the stop, the run fails.
#   4. The same with the monitor (--monitor) SIGSTOPped: killed 12 s after its SIGINT, the run
#      fails and the launcher does not hang.
# DDS domains 145-147. Usage: hil_stop_grace_test.sh <build bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-stop-grace.XXXXXX)"
trap 'rm -rf "$out"' EXIT
fail=0

ADCS_HIL_STOP_GRACE_S=soon "$repo/deploy/hil" run --build-dir "$bin" --out "$out/bad" --duration 1 \
  >"$out/bad.log" 2>&1; rc=$?
[[ $rc -eq 1 ]] || { echo "FAIL(bad): exit $rc, expected 1"; fail=1; }
grep -q "ADCS_HIL_STOP_GRACE_S must be whole seconds, not 'soon'" "$out/bad.log" ||
  { echo "FAIL(bad): no message naming the variable:"; cat "$out/bad.log"; fail=1; }
[[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL(bad): a run folder was made"; fail=1; }

# hung LABEL PROCESS WHY_EVENT WHY ARGS...: a realtime run with ADCS_HIL_STOP_GRACE_S=1 whose
# PROCESS is SIGSTOPped 1 s into the plant's loop; deploy/hil must exit 2 with "FAILED: ...WHY",
# WHY_EVENT in events.log and WHY in the manifest, and the plant must have run to its end.
hung() {
  local label=$1 process=$2 why_event=$3 why=$4; shift 4
  ADCS_HIL_STOP_GRACE_S=1 "$repo/deploy/hil" run --clock realtime --priority 0 --plant-priority 0 \
    --build-dir "$bin" --out "$out/$label" "$@" >"$out/$label.log" 2>&1 &
  local hil=$! run="" pid="" rc
  for _ in $(seq 600); do  # the plant's loop up: at most 60 s of start-up and discovery
    run="$(ls -d "$out/$label"/*/ 2>/dev/null | head -1)"
    [[ -n "$run" ]] && grep -q "plant_sim: loop thread" "$run/plant_sim.log" 2>/dev/null && break
    sleep 0.1
  done
  sleep 1
  pid="$(awk -v p="$process" '$1 == p {print $2}' "$run/pids" 2>/dev/null)"
  [[ -n "$pid" ]] && kill -STOP "$pid" || { echo "FAIL($label): no $process pid in $run/pids"; fail=1; }
  wait "$hil"; rc=$?
  cat "$out/$label.log"
  [[ $rc -eq 2 ]] || { echo "FAIL($label): deploy/hil exited $rc, expected 2"; fail=1; }
  grep -q "FAILED: .*$why" "$out/$label.log" || { echo "FAIL($label): the output does not say '$why'"; fail=1; }
  grep -q "$why_event" "$run/events.log" ||
    { echo "FAIL($label): events.log lacks '$why_event':"; cat "$run/events.log"; fail=1; }
  python3 - "$run" "$why" "$label" <<'PY' || fail=1
import json, os, sys
run, why, label = sys.argv[1], sys.argv[2], sys.argv[3]
m = json.load(open(os.path.join(run, "manifest.json")))
p = json.load(open(os.path.join(run, "plant_stats.json")))
fail = []
if m["result"] != "failed" or why not in (m["failure"] or ""): fail.append(f"manifest: {m['result']}, {m['failure']!r}")
if not p["completed"]: fail.append("plant_sim did not run the scenario to its end")
if label == "hung" and p["zero_torque_episodes"] < 1: fail.append("no zero-torque episode after the controller stopped")
for f in fail: print(f"FAIL({label}):", f)
sys.exit(1 if fail else 0)
PY
}

# 2. The controller: plant_sim runs on in its zero-torque fail-safe, the controller is killed.
hung hung controller "controller did not stop within 1 s of SIGTERM: killed (SIGKILL)" \
  "controller did not stop within 1 s of SIGTERM and was killed" --duration 4 --domain 145
# 3. A hot standby (any other process stop_all kills fails the run too): the primary's commands
#    keep the loop, the standby is killed at the stop.
hung standby controller_standby "controller_standby did not stop within 1 s of SIGTERM: killed (SIGKILL)" \
  "controller_standby did not stop within 1 s of SIGTERM and was killed" --standby --duration 3 --domain 146
# 4. The monitor: 12 times the grace after its SIGINT (it writes its summary then), then killed.
hung monitor monitor "monitor did not stop within 12 s of SIGINT: killed (SIGKILL)" \
  "the monitor did not stop within 12 s of SIGINT and was killed" --monitor --duration 3 --domain 147
[[ $fail -eq 0 ]] && echo "PASS: a process that does not stop is killed after the grace, and the run says so"
exit $fail
