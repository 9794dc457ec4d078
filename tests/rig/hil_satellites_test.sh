#!/usr/bin/env bash
# deploy/hil run --satellites N (issue #15): N pairs of plant_sim and controller on one domain.
#   1. usage: --satellites 0, 65 and abc exit 1 naming the option and the value, and start
#      nothing (no run folder); a combination not built yet (--standby) exits 1 "not yet".
#   2. lockstep, 4 satellites, 20 s at 100 Hz, two scenarios in the list (satellites 1 and 3
#      nominal, 2 and 4 inertia40_t0): every satellite's trajectory.csv is byte-identical to
#      adcs_sim's of its own scenario (the pairs are deterministic whatever N), satellites 1
#      and 2 differ (the list is used), every controller sent 2000 commands (20 s x 100 Hz),
#      satellites.csv has one completed row per satellite and the manifest each one's commands.
# Bytes and counts, no wall-time bound. DDS domain 70. Usage: hil_satellites_test.sh <bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-satellites.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly DURATION_S=20 RATE_HZ=100 CSV_EVERY_S=0.1 N=4
scenarios=("$repo/deploy/scenarios/nominal.yaml" "$repo/deploy/scenarios/inertia40_t0.yaml")
controller="$repo/deploy/controllers/pd_smc.yaml"
fail=0

# 1. Usage errors: exit 1, the message names --satellites and the value, no run folder.
for bad in 0 65 abc; do
  "$repo/deploy/hil" run --satellites "$bad" --clock lockstep --domain 70 --build-dir "$bin" \
    --out "$out/bad" >"$out/bad.log" 2>&1; rc=$?
  [[ $rc -eq 1 ]] || { echo "FAIL: --satellites $bad exited $rc, expected 1"; fail=1; }
  grep -q -- "--satellites must be an integer 1..64, not '$bad'" "$out/bad.log" ||
    { echo "FAIL: --satellites $bad: no usage message:"; cat "$out/bad.log"; fail=1; }
  [[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: --satellites $bad made a run folder"; fail=1; }
done
"$repo/deploy/hil" run --satellites 2 --standby --build-dir "$bin" --out "$out/bad" >"$out/bad.log" 2>&1; rc=$?
[[ $rc -eq 1 ]] && grep -q -- "--satellites 2 with --standby: not yet" "$out/bad.log" ||
  { echo "FAIL: --satellites 2 --standby exited $rc:"; cat "$out/bad.log"; fail=1; }
[[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: a refused run made a run folder"; fail=1; }

# 2. Lockstep, 4 satellites, and the reference: adcs_sim of each scenario with the options
# deploy/hil passes plant_sim (--rate-hz, --duration, --csv-every).
for s in "${scenarios[@]}"; do
  "$bin/adcs_sim" --scenario "$s" --controller "$controller" --rate-hz "$RATE_HZ" \
    --duration "$DURATION_S" --csv "$out/$(basename "$s" .yaml).csv" --csv-every "$CSV_EVERY_S" \
    >"$out/adcs_sim.log" 2>&1 || { echo "FAIL: adcs_sim $s:"; cat "$out/adcs_sim.log"; fail=1; }
done
list="$(IFS=,; echo "${scenarios[*]}")"
"$repo/deploy/hil" run --satellites "$N" --scenario "$list" --controller "$controller" \
  --clock lockstep --rate-hz "$RATE_HZ" --duration "$DURATION_S" --csv-every "$CSV_EVERY_S" \
  --priority 0 --plant-priority 0 --domain 70 --build-dir "$bin" --out "$out/lockstep" \
  >"$out/lockstep.log" 2>&1; rc=$?
cat "$out/lockstep.log"
[[ $rc -eq 0 ]] || { echo "FAIL: deploy/hil --satellites $N exited $rc, expected 0"; fail=1; }
run="$(ls -d "$out/lockstep"/*/ 2>/dev/null | head -1)"
for ((k = 1; k <= N; k++)); do
  s="${scenarios[(k - 1) % ${#scenarios[@]}]}"
  cmp "$out/$(basename "$s" .yaml).csv" "$run/satellite-$k/trajectory.csv" ||
    { echo "FAIL: satellite $k's trajectory.csv differs from adcs_sim's of $(basename "$s")"; fail=1; }
done
cmp -s "$run/satellite-1/trajectory.csv" "$run/satellite-2/trajectory.csv" &&
  { echo "FAIL: satellites 1 and 2 ran the same trajectory (the scenario list was not used)"; fail=1; }
python3 - "$run" "$N" "$((DURATION_S * RATE_HZ))" "${scenarios[@]}" <<'PY' || fail=1
import csv, json, os, sys
run, n, commands = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
scenarios = sys.argv[4:]
fail = []
rows = list(csv.DictReader(open(os.path.join(run, "satellites.csv"))))
if [r["id"] for r in rows] != [str(k) for k in range(1, n + 1)]: fail.append(f"satellites.csv ids {[r['id'] for r in rows]}")
manifest = json.load(open(os.path.join(run, "manifest.json")))
if manifest["result"] != "completed": fail.append(f"result {manifest['result']}: {manifest['failure']}")
sats = manifest.get("satellites", [])
if len(sats) != n: fail.append(f"{len(sats)} satellites in the manifest")
for k in range(1, n + 1):
    d = os.path.join(run, f"satellite-{k}")
    scenario = scenarios[(k - 1) % len(scenarios)]
    stats = json.load(open(os.path.join(d, "controller_stats.json")))
    if stats["commands"] != commands: fail.append(f"satellite {k}: controller sent {stats['commands']} commands, expected {commands}")
    if not json.load(open(os.path.join(d, "plant_stats.json")))["completed"]: fail.append(f"satellite {k}: plant_sim did not complete")
    row = rows[k - 1] if k <= len(rows) else {}
    if row.get("result") != "completed" or row.get("scenario") != os.path.basename(scenario): fail.append(f"satellites.csv row {k}: {row}")
    if not row.get("final_attitude_error_deg"): fail.append(f"satellites.csv row {k} has no final attitude error")
    s = sats[k - 1] if k <= len(sats) else {}
    for proc in ("plant_sim", "controller"):
        if f"--satellite {k} " not in s.get("commands", {}).get(proc, ""): fail.append(f"manifest: satellite {k}'s {proc} command lacks --satellite {k}")
    if s.get("scenario", {}).get("file") != scenario: fail.append(f"manifest: satellite {k}'s scenario {s.get('scenario')}")
print(f"lockstep: {len(rows)} rows in satellites.csv; " + ", ".join(
    f"{r['id']}: {r['scenario']} {r['result']} {r['controller_commands']} commands, error {r['final_attitude_error_deg']} deg" for r in rows))
for m in fail: print("FAIL(lockstep):", m)
sys.exit(1 if fail else 0)
PY

[[ $fail -eq 0 ]] && echo "PASS: $N satellites in lockstep each ran adcs_sim's trajectory of its own scenario; bad --satellites values exit 1"
exit $fail
