#!/usr/bin/env bash
# plant_sim --satellites 12 + controller --satellites 12 (issue #15's shared layout, deploy/RIG.md
# "Two layouts"): 12 satellites in one plant process and one controller process, 2 s of plant
# time (12: more instances per writer than Fast DDS's default limit of 10, which refused the
# 11th's writes before the rt writer profiles set 256). Every satellite's plant received
# commands of its own id only: at least half of what the controller counted as sent to that
# satellite (best-effort commands; those sent after the plant's loop ended are never counted)
# and no more, none of a foreign id, none rejected; the controller got no sample of a foreign
# id either. Each satellite has its own folder with trajectory.csv, metrics.json and both
# stats files. DDS domain 223.
set -u -o pipefail
BIN="$1"
cd "$(dirname "${BASH_SOURCE[0]}")/../.." || exit 1  # the scenario and preset paths
DOMAIN=223
work="$(mktemp -d /tmp/multisat_layout.XXXXXX)"
trap 'kill "$ctl_pid" 2>/dev/null; rm -rf "$work"' EXIT
common=(--satellites 12 --satellite 1 --rate-hz 100 --domain "$DOMAIN" --log-level warn
        --discovery-timeout 20 --scenario deploy/scenarios/nominal.yaml)
"$BIN/controller" "${common[@]}" --stats "$work/controller_stats.json" >"$work/controller.out" 2>&1 &
ctl_pid=$!
"$BIN/plant_sim" "${common[@]}" --duration 2 --out "$work" >"$work/plant.out" 2>&1
plant_rc=$?
kill -TERM "$ctl_pid"  # the controller runs until stopped, as under deploy/hil
wait "$ctl_pid"; ctl_rc=$?
if [[ "$plant_rc" != 0 || "$ctl_rc" != 0 ]]; then
  echo "FAIL: exit codes plant $plant_rc, controller $ctl_rc"; cat "$work/plant.out" "$work/controller.out"; exit 1
fi
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
plant = json.load(open(os.path.join(work, "plant_stats.json")))
ctl = json.load(open(os.path.join(work, "controller_stats.json")))
fails = []
sent = {s["id"]: s["commands"] for s in ctl["per_satellite"]}
got = {s["id"]: s["commands_received"] for s in plant["per_satellite"]}
ids = list(range(1, 13))
if sorted(got) != ids or sorted(sent) != ids:
    fails.append(f"satellite ids: plant {sorted(got)}, controller {sorted(sent)}")
for sid in sorted(got):
    s = sent.get(sid, 0)
    print(f"satellite {sid}: controller sent {s}, plant received {got[sid]}")
    if got[sid] < max(1, s // 2) or got[sid] > s:
        fails.append(f"satellite {sid}: plant received {got[sid]} of {s} sent (want [half, all])")
    d = os.path.join(work, f"satellite-{sid}")
    for f in ("trajectory.csv", "metrics.json", "plant_stats.json", "controller_stats.json"):
        if not os.path.isfile(os.path.join(d, f)):
            fails.append(f"satellite {sid}: no {f}")
    if os.path.isfile(os.path.join(d, "controller_stats.json")):
        c = json.load(open(os.path.join(d, "controller_stats.json")))
        if c["satellite_id"] != sid or c["commands"] != s:
            fails.append(f"satellite {sid}: its controller_stats.json says {c['satellite_id']}, {c['commands']}")
    if os.path.isfile(os.path.join(d, "trajectory.csv")):
        rows = sum(1 for _ in open(os.path.join(d, "trajectory.csv"))) - 1
        if rows < 20:  # 2 s at one row per 0.1 s (plant time: the loop ran to the end)
            fails.append(f"satellite {sid}: {rows} trajectory rows (want >= 20)")
for key, proc in (("foreign_commands", plant), ("rejected_commands", plant), ("failed_writes", plant),
                  ("dropped_trajectory_samples", plant),
                  ("foreign_samples", ctl), ("rejected_samples", ctl), ("failed_writes", ctl)):
    if proc[key] != 0:
        fails.append(f"{proc['process']}: {key} = {proc[key]} (want 0)")
if plant["loops_closed"] != len(ids):
    fails.append(f"loops closed: {plant['loops_closed']} of {len(ids)}")
if not plant["completed"]:
    fails.append("plant_sim did not complete")
if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print(f"PASS: {len(ids)} satellites, each plant slot got its own satellite's commands only")
PY
