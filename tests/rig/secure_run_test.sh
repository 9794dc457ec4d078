#!/usr/bin/env bash
# deploy/hil run --secure (deploy/security/README.md): only the rig's own processes get in.
# A stranger on the rig's domain — pattern_publisher, a participant without the rig CA's
# identity — publishes torque commands for satellite 1 at 500 Hz (and sensor samples) for the
# whole run, with ownership strength 1000, above the rig's 10 (exclusive ownership is
# arbitration, not protection: a stranger picks its strength). The same 10 s realtime run
# three times, on DDS domain 44:
#   1. without --secure: the stranger's commands reach the plant (it uses more commands than
#      the controller sent: the check below could fail, and does without security);
#   2. with --secure (and --monitor): the plant uses no command the controller did not send,
#      rejects none, and the controller rejects no sample: the stranger got nothing in. The run's
#      manifest says security was on, each process had its own identity, and the monitor (role
#      monitor) saw the rig;
#   3. without --secure, a second writer of commands that is weaker (strength 1) and starts
#      once the loop is closed (issue #14, test 5): exclusive ownership ignores it. The plant
#      counts it as a writer, uses no more commands than the controller sent and sees no
#      handover. In the same run, a burst of 100 samples of satellite 2 (sensors and commands,
#      1 s at 100 Hz), then silence (issue #14, test 7): its quiet instance misses its deadline
#      about 20 times a second at the controller and the plant, counted apart; neither goes
#      into safe mode for it (before the fix, each of those misses was a safe-mode episode).
# Counts only, compared with the controller's own (no timing). Usage: secure_run_test.sh <bin>
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d)"
stranger_pid=""
trap '[[ -n "$stranger_pid" ]] && kill "$stranger_pid" 2>/dev/null; rm -rf "$out"' EXIT
domain=44

run() {  # run NAME STRENGTH DELAY_S [hil options]: a 10 s realtime run beside the stranger,
  # which starts DELAY_S after the launcher; prints the run folder
  local name="$1" strength="$2" delay_s="$3"; shift 3
  (sleep "$delay_s"; exec "$bin/pattern_publisher" --qos "$repo/deploy/qos/adcs_qos.xml" \
    --domain "$domain" --satellite 1 --rate-hz 500 --seconds 60 --with-commands \
    --ownership-strength "$strength") >"$out/$name-stranger.log" 2>&1 &
  stranger_pid=$!
  "$repo/deploy/hil" run --clock realtime --duration 10 --domain "$domain" --build-dir "$bin" \
    --out "$out/$name" --priority 0 --plant-priority 0 "$@" >"$out/$name-hil.log" 2>&1 ||
    { cat "$out/$name-hil.log" >&2; echo "FAIL: deploy/hil run $* failed" >&2; exit 1; }
  kill "$stranger_pid" 2>/dev/null; wait "$stranger_pid" 2>/dev/null || true; stranger_pid=""
  ls -d "$out/$name"/*/ | head -n 1
}

open_run="$(run open 1000 0)"
secure_run="$(run secure 1000 0 --secure --monitor)"
# 3 s: the launcher's start-up and discovery take about 1 s here; a slower start only makes
# the weaker writer arrive earlier, which exclusive ownership also ignores once the
# controller's first command is in (the handover check below allows that one).
# The burst starts once its writers have matched the rig's readers (--wait-readers 1: the
# controller's sensor readers, the plant's command reader): a burst sent before that reaches
# nobody, as under ASan and beside stress-ng at f51e029, where the plant or both saw none.
# It writes satellite 2's id from satellite 1's DDS partition (--partition-of 1): from its own
# partition it would never reach satellite 1's processes (deploy/RIG.md "Many satellites").
(sleep 3; exec "$bin/pattern_publisher" --qos "$repo/deploy/qos/adcs_qos.xml" --domain "$domain" \
  --satellite 2 --partition-of 1 --rate-hz 100 --seconds 1 --with-commands --wait-readers 1) >"$out/burst.log" 2>&1 &
burst_pid=$!
owned_run="$(run owned 1 3)"
wait "$burst_pid" || { cat "$out/burst.log" >&2; echo "FAIL: the satellite-2 burst failed" >&2; exit 1; }
python3 - "$open_run" "$secure_run" "$owned_run" <<'PY'
import json, os, sys
def load(run, name): return json.load(open(os.path.join(run, name)))
def counts(run):
    plant, ctrl = load(run, "plant_stats.json"), load(run, "controller_stats.json")
    rejected_by_controller = sum(sum(v.values()) for v in ctrl["rejected"].values())
    return plant["commands_used"], plant["rejected_commands"], ctrl["commands"], rejected_by_controller
used, rejected, sent, ctrl_rejected = counts(sys.argv[1])
print(f"without --secure: plant used {used} commands (rejected {rejected}), the controller sent {sent}")
# The stranger gets in without security: the plant takes its commands too.
assert used > sent, f"without security the stranger's commands did not reach the plant ({used} <= {sent})"
used, rejected, sent, ctrl_rejected = counts(sys.argv[2])
print(f"with --secure: plant used {used} commands (rejected {rejected}), the controller sent {sent} "
      f"(rejected {ctrl_rejected} samples)")
assert sent > 0 and used > 0, "the secure rig did not close its loop"
assert used <= sent, f"with security the plant used {used} commands, more than the controller's {sent}"
assert rejected == 0, f"with security the plant rejected {rejected} commands: someone else's got in"
assert ctrl_rejected == 0, f"with security the controller rejected {ctrl_rejected} samples"
manifest = load(sys.argv[2], "manifest.json")
assert manifest["security"]["on"], manifest.get("security")
sec = manifest["security"]["dir"]
for proc in ("controller", "plant_sim"):
    cmd = manifest["commands"][proc]
    assert f"--security-dir {sec}" in cmd, f"{proc} ran without the run's PKI: {cmd}"
for role in ("plant_sim", "controller"):
    assert os.path.isfile(os.path.join(sec, role, "permissions.p7s")), role
assert not load(sys.argv[1], "manifest.json")["security"]["on"]
# The monitor, with its own role, watched the secure rig (best effort: at least half of the
# ~1 000 attitude samples of 10 s at 100 Hz, a bound a loaded machine keeps).
assert f"--security-dir {sec}" in manifest["commands"]["monitor"], manifest["commands"]["monitor"]
seen = load(sys.argv[2], "monitor/monitor_summary.json")["topics"]["attitude"]["received"]
assert seen >= 500, f"the secure monitor received {seen} attitude samples"
print(f"with --secure the monitor received {seen} attitude samples")
plant = load(sys.argv[3], "plant_stats.json")
used, rejected, sent, ctrl_rejected = counts(sys.argv[3])
print(f"a weaker second writer: plant used {used} commands, the controller sent {sent}; "
      f"{plant['command_writers_matched']} command writers matched, "
      f"{plant['command_handovers']} handover(s)")
assert plant["command_writers_matched"] >= 2, "the second writer never matched: nothing was tested"
assert used <= sent, f"the plant used {used} commands, more than the controller's {sent}"
# The controller owns the stream from its first command on; the weaker writer never takes it
# (at most one handover: the stranger's samples before the controller's first, on a start
# slower than the 3 s delay).
assert plant["command_handovers"] <= 1, plant["command_handovers"]
assert plant["completed"], "the run with a second writer did not complete"
ctrl = load(sys.argv[3], "controller_stats.json")
print(f"after satellite 2's burst: foreign deadline misses {ctrl['foreign_deadline_misses']} at the "
      f"controller, {plant['command_foreign_deadline_misses']} at the plant; safe-mode episodes "
      f"{ctrl['safe_mode_episodes']}, zero-torque episodes {plant['zero_torque_episodes']}")
# ~6 s of silence after the burst at ~20 misses a second; 30 leaves room for a late burst.
assert ctrl["foreign_deadline_misses"] >= 30, "satellite 2's instance never went quiet at the controller"
assert plant["command_foreign_deadline_misses"] >= 30, "satellite 2's commands never went quiet at the plant"
# Ours only: a loaded host may stall the rig into a few episodes of its own, never one per miss.
assert ctrl["safe_mode_episodes"] <= 10, ctrl["safe_mode_episodes"]
assert plant["zero_torque_episodes"] <= 10, plant["zero_torque_episodes"]
PY
echo "hil --secure: the stranger's commands reached the open rig, not the secure one; a weaker second writer was ignored"
