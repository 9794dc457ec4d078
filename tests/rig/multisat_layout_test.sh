#!/usr/bin/env bash
# adcs_multisat_plant + adcs_multisat_controller (issue #15's alternative layout, deploy/RIG.md
# "Two layouts"): 12 satellites in one plant process and one controller process, the plant's loop
# for 2 s (12: more instances per writer than Fast DDS's default limit of 10, which refused the
# 11th's writes before the rt writer profiles set 256). Every satellite's plant received commands of its own id only: at least half of what
# the controller counted as sent to that satellite (best-effort commands, and those sent after
# the plant's loop ended are never counted), none of a foreign id, none rejected; the controller
# got no sample of a foreign id either. DDS domain 223 (the brief's 233..235 are past Fast DDS's
# last domain, 232: their ports would pass 65535).
set -u -o pipefail
BIN="$1"
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1  # the scenario and preset paths
DOMAIN=223
work="$(mktemp -d /tmp/multisat_layout.XXXXXX)"
trap 'kill "$ctl_pid" 2>/dev/null; rm -rf "$work"' EXIT
common=(--satellites 12 --first-id 1 --rate-hz 100 --domain "$DOMAIN" --log-level warn
        --discovery-timeout 20)
# The controller stops when the plant has left (or after 30 s).
"$BIN/adcs_multisat_controller" "${common[@]}" --seconds 30 >"$work/controller.out" 2>&1 &
ctl_pid=$!
"$BIN/adcs_multisat_plant" "${common[@]}" --seconds 2 >"$work/plant.out" 2>&1
plant_rc=$?
wait "$ctl_pid"; ctl_rc=$?
if [[ "$plant_rc" != 0 || "$ctl_rc" != 0 ]]; then
  echo "FAIL: exit codes plant $plant_rc, controller $ctl_rc"; cat "$work/plant.out" "$work/controller.out"; exit 1
fi
python3 - "$work/plant.out" "$work/controller.out" <<'PY'
import json, sys
def last_json(path):
    lines = [l for l in open(path) if l.startswith("{")]
    if not lines:
        sys.exit(f"FAIL: no JSON line in {path}:\n" + open(path).read())
    return json.loads(lines[-1])
plant, ctl = last_json(sys.argv[1]), last_json(sys.argv[2])
fails = []
sent = {s["id"]: s["commands_sent"] for s in ctl["per_satellite"]}
got = {s["id"]: s["commands_received"] for s in plant["per_satellite"]}
ids = list(range(1, 13))
if sorted(got) != ids or sorted(sent) != ids:
    fails.append(f"satellite ids: plant {sorted(got)}, controller {sorted(sent)}")
for sid in sorted(got):
    s = sent.get(sid, 0)
    print(f"satellite {sid}: controller sent {s}, plant received {got[sid]}")
    if got[sid] < max(1, s // 2) or got[sid] > s:
        fails.append(f"satellite {sid}: plant received {got[sid]} of {s} sent (want [half, all])")
for key, proc in (("foreign_commands", plant), ("rejected_commands", plant), ("failed_writes", plant),
                  ("foreign_samples", ctl), ("rejected_samples", ctl), ("failed_writes", ctl)):
    if proc[key] != 0:
        fails.append(f"{proc['process']}: {key} = {proc[key]} (want 0)")
if plant["loops_closed"] != len(ids):
    fails.append(f"loops closed: {plant['loops_closed']} of {len(ids)}")
if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print(f"PASS: {len(ids)} satellites, each plant slot got its own satellite's commands only")
PY
