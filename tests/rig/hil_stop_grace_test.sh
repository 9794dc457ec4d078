#!/usr/bin/env bash
# deploy/hil's stop: SIGTERM to every process when the run ends, SIGKILL for one still running
# $ADCS_HIL_STOP_GRACE_S later, and a killed controller fails the run, saying so.
#   1. ADCS_HIL_STOP_GRACE_S=soon: refused (exit 1, the variable named), no run folder.
#   2. A 4 s realtime run with ADCS_HIL_STOP_GRACE_S=1 whose controller is SIGSTOPped 1 s into
#      the loop (a stand-in for one that hangs on its way out: a stopped process keeps SIGTERM
#      pending): plant_sim runs the scenario to its end in its zero-torque fail-safe, the
#      launcher kills the controller 1 s after its SIGTERM and exits 2 naming that, in its
#      output, events.log and the manifest.
# Usage: hil_stop_grace_test.sh <build bin dir>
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

ADCS_HIL_STOP_GRACE_S=1 "$repo/deploy/hil" run --clock realtime --duration 4 --domain 145 \
  --priority 0 --plant-priority 0 --build-dir "$bin" --out "$out/hung" >"$out/hung.log" 2>&1 &
hil=$!
run="" pid=""
for _ in $(seq 600); do  # the plant's loop up: at most 60 s of start-up and discovery
  run="$(ls -d "$out/hung"/*/ 2>/dev/null | head -1)"
  [[ -n "$run" ]] && grep -q "plant_sim: loop thread" "$run/plant_sim.log" 2>/dev/null && break
  sleep 0.1
done
sleep 1
pid="$(awk '$1 == "controller" {print $2}' "$run/pids" 2>/dev/null)"
[[ -n "$pid" ]] && kill -STOP "$pid" || { echo "FAIL(hung): no controller pid in $run/pids"; fail=1; }
wait "$hil"; rc=$?
cat "$out/hung.log"
[[ $rc -eq 2 ]] || { echo "FAIL(hung): deploy/hil exited $rc, expected 2"; fail=1; }
why="controller did not stop within 1 s of SIGTERM and was killed"
grep -q "FAILED: $why" "$out/hung.log" || { echo "FAIL(hung): the output does not say '$why'"; fail=1; }
grep -q "controller did not stop within 1 s of SIGTERM: killed (SIGKILL)" "$run/events.log" ||
  { echo "FAIL(hung): events.log lacks the kill:"; cat "$run/events.log"; fail=1; }
python3 - "$run" "$why" <<'PY' || fail=1
import json, os, sys
run, why = sys.argv[1], sys.argv[2]
m = json.load(open(os.path.join(run, "manifest.json")))
p = json.load(open(os.path.join(run, "plant_stats.json")))
fail = []
if m["result"] != "failed" or why not in (m["failure"] or ""): fail.append(f"manifest: {m['result']}, {m['failure']!r}")
if not p["completed"]: fail.append("plant_sim did not run the scenario to its end")
if p["zero_torque_episodes"] < 1: fail.append("no zero-torque episode after the controller stopped")
for f in fail: print("FAIL(hung):", f)
sys.exit(1 if fail else 0)
PY
[[ $fail -eq 0 ]] && echo "PASS: a process that does not stop is killed after the grace, and the run says so"
exit $fail
