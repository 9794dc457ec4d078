#!/usr/bin/env bash
# deploy/hil run --standby (issue #14): a hot standby controller beside the primary, realtime,
# PD-SMC with the power-rate law, 40 s. The primary is SIGKILLed 8 s into the plant's loop.
#   1. failover: plant_sim's command stream passes to the standby (exclusive ownership: the
#      primary's instance misses the reader's deadline, the standby is the strongest writer
#      left). The run completes (exit 0), the plant counts and logs the handover, uses the
#      standby's commands (at least half of all the standby sent: without the handover it
#      could use none of them after the kill, about a fifth in all) and the satellite converges.
#      The longest zero-torque stretch stays under 0.5 s: the switch comes at the 50 ms
#      deadline plus one period; the liveliness lease (1 s) would take longer, and a missing
#      switch for ever (0.5 s leaves ten deadlines for a loaded host's stalls).
#   2. return: the same with --restart controller: the restarted primary (strength 10 over the
#      standby's 5) takes the stream back with its first command: two handovers at least after
#      the kill. (Handovers are counted from plant_sim's log lines, each stamped, against the
#      kill's time: at the start the standby's first command may come before the primary's,
#      which then takes the stream, one handover more that says nothing of the kill.)
# Counts compared with the senders' own, the attitude at the end, one generous bound; no
# latency. Usage: hil_standby_test.sh <build bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
source "$repo/tests/rig/kill_mid_run.sh"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-standby.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly DURATION_S=40 KILL_AFTER_S=8
fail=0

run_with_kill() {  # case domain [launcher options...]; sets rc and run
  local name="$1" domain="$2"; shift 2
  "$repo/deploy/hil" run --clock realtime --duration "$DURATION_S" --domain "$domain" --standby \
    --controller "$repo/deploy/controllers/pd_smc_modified.yaml" --priority 0 --plant-priority 0 \
    --build-dir "$bin" --out "$out/$name" "$@" >"$out/$name.log" 2>&1 &
  local hil=$!
  kill_mid_run "$out/$name" plant_sim.log controller "$KILL_AFTER_S" ||
    { echo "FAIL($name): no controller pid in $run/pids"; fail=1; }
  wait "$hil"; rc=$?
  cat "$out/$name.log"
}

check() {  # case
  python3 - "$run" "$1" "$DURATION_S" "$kill_epoch" <<'PY' || fail=1
import datetime, json, os, re, sys
run, case, duration_s, kill_epoch = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
load = lambda n: json.load(open(os.path.join(run, n)))
plant, manifest, metrics = load("plant_stats.json"), load("manifest.json"), load("metrics.json")
standby = load("controller_standby_stats.json")
events = open(os.path.join(run, "events.log")).read()
plant_log = open(os.path.join(run, "plant_sim.log")).read()
fail = []
if manifest["result"] != "completed": fail.append(f"result {manifest['result']}: {manifest['failure']}")
if not plant["completed"]: fail.append("plant_sim did not run the scenario to its end")
if "controller ended by signal 9" not in events: fail.append(f"events.log lacks the kill: {events!r}")
if not standby["standby"] or standby["process"] != "controller_standby": fail.append(f"standby stats {standby['process']}")
used, sent = plant["commands_used"], standby["commands"]
# The handover count the plant had logged before the kill (spdlog stamps in local time).
before = 0
for stamp, n in re.findall(r"^\[([0-9-]+ [0-9:.]+)\] .*ownership handover (\d+)",
                           open(os.path.join(run, "plant_sim.log")).read(), re.M):
    if datetime.datetime.strptime(stamp, "%Y-%m-%d %H:%M:%S.%f").timestamp() < kill_epoch:
        before = max(before, int(n))
handovers = plant["command_handovers"] - before  # after the kill
if plant["command_writers_matched"] < 2: fail.append(f"{plant['command_writers_matched']} command writers matched")
if "ownership handover" not in plant_log: fail.append("plant_sim.log does not log the handover")
err = metrics["values"]["final_attitude_error_deg"]
# The clean 40 s run ends well inside the 2 % band of the 120 deg manoeuvre (2 deg).
if not err < 2.0: fail.append(f"final attitude error {err:.3f} deg")
gap_s = plant["zero_torque_longest_steps"] * duration_s / max(plant["plant_steps"], 1)  # plant steps in s
if case == "failover":
    if "controller_standby's commands are used now" not in events: fail.append(f"events.log lacks the handover: {events!r}")
    if handovers < 1: fail.append(f"no handover at the plant after the kill ({handovers})")
    if used < sent / 2: fail.append(f"the plant used {used} commands; the standby sent {sent}")
    if gap_s > 0.5: fail.append(f"the longest zero-torque stretch lasted {gap_s:.3f} s")
else:
    if manifest["restarts"].get("controller") != 1: fail.append(f"restarts {manifest['restarts']}")
    if handovers < 2: fail.append(f"{handovers} handover(s) after the kill: the restarted primary did not take the stream back")
print(f"{case}: plant used {used} commands, the standby sent {sent}; {handovers} handover(s) after the kill; "
      f"longest zero torque {gap_s * 1e3:.0f} ms; final error {err:.4f} deg; result {manifest['result']}")
for m in fail: print(f"FAIL({case}):", m)
sys.exit(1 if fail else 0)
PY
}

run_with_kill failover 56
[[ $rc -eq 0 ]] || { echo "FAIL(failover): deploy/hil exited $rc, expected 0"; fail=1; }
check failover
run_with_kill return 57 --restart controller
[[ $rc -eq 0 ]] || { echo "FAIL(return): deploy/hil exited $rc, expected 0"; fail=1; }
check return
[[ $fail -eq 0 ]] && echo "PASS: the standby took the command stream when the primary died, and gave it back"
exit $fail
