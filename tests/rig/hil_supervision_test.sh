#!/usr/bin/env bash
# deploy/hil supervises its processes (realtime, model wheels, PD-SMC with the power-rate law):
#   1. --restart controller: the controller is SIGKILLed mid-run; plant_sim runs on in its
#      zero-torque fail-safe, the launcher starts a new controller, control resumes and the run
#      completes (exit 0) with the restart in events.log and the manifest.
#   2. no --restart: the same kill; plant_sim still runs the scenario to its end in fail-safe,
#      and the run fails at its end (exit 2), naming the killed process.
# Asserted only what holds on a loaded machine: counts and events, lower bounds with reasons,
# and the attitude at the end, never how fast the handover was (that is the fault campaign's).
# Usage: hil_supervision_test.sh <build bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
source "$repo/tests/rig/kill_mid_run.sh"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-supervision.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly DURATION_S=40 KILL_AFTER_S=8
fail=0

# Runs the launcher in the background; kills the controller once plant_sim's loop has run
# KILL_AFTER_S seconds. Sets rc and run.
run_with_kill() {  # case domain [launcher options...]
  local name="$1" domain="$2"; shift 2
  "$repo/deploy/hil" run --clock realtime --duration "$DURATION_S" --domain "$domain" \
    --controller "$repo/deploy/controllers/pd_smc_modified.yaml" --priority 0 --plant-priority 0 \
    --build-dir "$bin" --out "$out/$name" --csv-every 0.01 "$@" >"$out/$name.log" 2>&1 &
  local hil=$!
  kill_mid_run "$out/$name" plant_sim.log controller "$KILL_AFTER_S" ||
    { echo "FAIL($name): no controller pid in $run/pids"; fail=1; }
  wait "$hil"; rc=$?
  cat "$out/$name.log"
}

check() {  # case python-assertions (run folder in `run`, json helpers loaded)
  python3 - "$run" "$1" "$DURATION_S" "$KILL_AFTER_S" <<'PY' || fail=1
import json, os, sys
run, case, duration_s, kill_s = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
load = lambda n: json.load(open(os.path.join(run, n)))
plant, manifest, metrics = load("plant_stats.json"), load("manifest.json"), load("metrics.json")
events = open(os.path.join(run, "events.log")).read()
fail = []
if not plant["completed"]: fail.append("plant_sim did not run the scenario to its end")
if "controller ended by signal 9" not in events: fail.append(f"events.log lacks the kill: {events!r}")
# The kill leaves the plant without commands for at least its 50 ms deadline: one episode at
# least (a loaded machine may add others, so no upper bound).
if plant["zero_torque_episodes"] < 1: fail.append(f"no zero-torque episode: {plant['zero_torque_episodes']}")
err = metrics["values"]["final_attitude_error_deg"]
if case == "restart":
    if manifest["restarts"].get("controller") != 1: fail.append(f"restarts {manifest['restarts']}")
    if "controller restarted" not in events: fail.append(f"events.log lacks the restart: {events!r}")
    if manifest["result"] != "completed": fail.append(f"result {manifest['result']}: {manifest['failure']}")
    # Control resumed: the restarted controller's commands were used by the plant (its seq
    # starts at 1 again under a new writer) and the satellite ends near the reference: the
    # clean 40 s run ends at ~0.01 deg; 2 deg is the 2 % band of the 120 deg manoeuvre.
    if not err < 2.0: fail.append(f"final attitude error {err:.3f} deg after the restart")
else:
    if manifest["result"] != "failed" or "controller ended by signal 9" not in (manifest["failure"] or ""):
        fail.append(f"result {manifest['result']}, failure {manifest['failure']!r}")
    # No controller after the kill: zero torque for (almost) the rest of the run.
    rest_steps = (duration_s - kill_s - 2.0) * 1000  # 2 s of slack for start-up and the deadline
    if plant["zero_torque_steps"] < rest_steps:
        fail.append(f"only {plant['zero_torque_steps']} zero-torque steps after the kill (< {rest_steps:.0f})")
print(f"{case}: zero-torque episodes {plant['zero_torque_episodes']}, steps {plant['zero_torque_steps']}, "
      f"final error {err:.4f} deg, result {manifest['result']}")
for m in fail: print(f"FAIL({case}):", m)
sys.exit(1 if fail else 0)
PY
}

run_with_kill restart 130 --restart controller
[[ $rc -eq 0 ]] || { echo "FAIL(restart): deploy/hil exited $rc, expected 0"; fail=1; }
check restart
run_with_kill norestart 131
[[ $rc -eq 2 ]] || { echo "FAIL(norestart): deploy/hil exited $rc, expected 2"; fail=1; }
check norestart
[[ $fail -eq 0 ]] && echo "PASS: deploy/hil keeps the survivors in fail-safe and restarts the controller"
exit $fail
