#!/usr/bin/env bash
# deploy/hil run --secure (deploy/security/README.md): only the rig's own processes get in.
# A stranger on the rig's domain — pattern_publisher, a participant without the rig CA's
# identity — publishes torque commands for satellite 1 at 500 Hz (and sensor samples) for the
# whole run. The same 10 s realtime run twice, on DDS domain 44:
#   1. without --secure: the stranger's commands reach the plant (it uses more commands than
#      the controller sent: the check below could fail, and does without security);
#   2. with --secure (and --monitor): the plant uses no command the controller did not send,
#      rejects none, and the controller rejects no sample: the stranger got nothing in. The run's
#      manifest says security was on, each process had its own identity, and the monitor (role
#      monitor) saw the rig.
# Counts only, compared with the controller's own (no timing). Usage: secure_run_test.sh <bin>
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d)"
stranger_pid=""
trap '[[ -n "$stranger_pid" ]] && kill "$stranger_pid" 2>/dev/null; rm -rf "$out"' EXIT
domain=44

run() {  # run NAME [hil options]: a 10 s realtime run beside the stranger; prints its folder
  local name="$1"; shift
  "$bin/pattern_publisher" --qos "$repo/deploy/qos/adcs_qos.xml" --domain "$domain" \
    --satellite 1 --rate-hz 500 --seconds 60 --with-commands >"$out/$name-stranger.log" 2>&1 &
  stranger_pid=$!
  "$repo/deploy/hil" run --clock realtime --duration 10 --domain "$domain" --build-dir "$bin" \
    --out "$out/$name" --priority 0 --plant-priority 0 "$@" >"$out/$name-hil.log" 2>&1 ||
    { cat "$out/$name-hil.log" >&2; echo "FAIL: deploy/hil run $* failed" >&2; exit 1; }
  kill "$stranger_pid" 2>/dev/null; wait "$stranger_pid" 2>/dev/null || true; stranger_pid=""
  ls -d "$out/$name"/*/ | head -n 1
}

open_run="$(run open)"
secure_run="$(run secure --secure --monitor)"
python3 - "$open_run" "$secure_run" <<'PY'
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
PY
echo "hil --secure: the stranger's commands reached the open rig, not the secure one"
