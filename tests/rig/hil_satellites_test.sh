#!/usr/bin/env bash
# deploy/hil run --satellites N (issue #15): N pairs of plant_sim and controller on one domain
# (the pairs layout; the shared one: hil_shared_layout_test.sh).
#   1. usage: --satellites 0, 65 and abc exit 1 naming the option and the value, and start
#      nothing (no run folder, no process); a combination not built yet (--wheels emulator)
#      exits 1 "not yet".
#   2. lockstep, 4 satellites, 20 s at 100 Hz, two scenarios in the list (satellites 1 and 3
#      nominal, 2 and 4 inertia40_t0): every satellite's trajectory.csv is byte-identical to
#      adcs_sim's of its own scenario (the pairs are deterministic whatever N), satellites 1
#      and 2 differ (the list is used), every controller sent 2000 commands (20 s x 100 Hz),
#      satellites.csv has one completed row per satellite and the manifest each one's commands;
#      one monitor (--monitor) accounts for every satellite's 2000 commands in its own row.
#      Each satellite's processes are in a DDS partition of their own (deploy/RIG.md): no
#      controller received a sample with another satellite's id, nor any plant a command
#      (both rejected ~3 x 2000 of them when all shared one partition).
#      Then 12 satellites, 2 s: every pair finds its peer (the launcher widens Fast DDS's
#      initial-peer range, deploy/RIG.md).
#      Then --vary (section 2c): per-satellite seeds and attitudes, each pair identical to
#      adcs_sim of its own varied copy.
#   3. realtime, 3 satellites, 20 s, satellite 2's controller SIGKILLed 5 s into its plant's
#      loop: only satellite 2 is hit. The launcher exits 2 naming satellite 2, events.log has
#      the kill as satellite 2's event, satellite 2's plant runs to its end in its fail-safe
#      (zero torque for at least 10 of the 15 s after the kill), satellites 1 and 3 for less
#      than 2 s in all, and they complete; their controllers saw no other satellite's instance
#      (no foreign deadline miss, no wrong satellite id). Then --standby --restart controller (2 satellites,
#      12 s): satellite 2's plant hands over to its standby, its killed controller is started
#      again and the run completes.
# Two ctest entries run it: rig.hil_satellites the part "core" (1, 2, 3: DDS domains 70 and 71)
# and rig.hil_satellites_scale the part "scale" (2b, 2c, 3b: domains 80 and 81), so ctest -j
# runs them side by side and the sanitizer runs can leave the scale part out (up to 24
# instrumented processes at once on 2 cores, with no code path the core part lacks).
# Bytes and counts, no wall-time bound.
# Usage: hil_satellites_test.sh <bin dir> [core|scale|all]
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
source "$repo/tests/rig/kill_mid_run.sh"
bin="$1"
part="${2:-all}"
[[ "$part" =~ ^(core|scale|all)$ ]] || { echo "usage: $0 <bin dir> [core|scale|all]"; exit 2; }
runs() { [[ "$part" == all || "$part" == "$1" ]]; }
# The part's DDS domains: lockstep, realtime.
if [[ "$part" == scale ]]; then lockstep_domain=80 realtime_domain=81; else lockstep_domain=70 realtime_domain=71; fi
out="$(mktemp -d /tmp/adcs-hil-satellites.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly DURATION_S=20 RATE_HZ=100 CSV_EVERY_S=0.1 N=4
scenarios=("$repo/deploy/scenarios/nominal.yaml" "$repo/deploy/scenarios/inertia40_t0.yaml")
controller="$repo/deploy/controllers/pd_smc.yaml"
fail=0

if runs core; then
# 1. Usage errors: exit 1, the message names --satellites and the value, no run folder.
for bad in 0 65 abc; do
  "$repo/deploy/hil" run --satellites "$bad" --clock lockstep --domain "$lockstep_domain" --build-dir "$bin" \
    --out "$out/bad" >"$out/bad.log" 2>&1; rc=$?
  [[ $rc -eq 1 ]] || { echo "FAIL: --satellites $bad exited $rc, expected 1"; fail=1; }
  grep -q -- "--satellites must be an integer 1..64, not '$bad'" "$out/bad.log" ||
    { echo "FAIL: --satellites $bad: no usage message:"; cat "$out/bad.log"; fail=1; }
  [[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: --satellites $bad made a run folder"; fail=1; }
  ! pgrep -f -- "$out/bad" >/dev/null || { echo "FAIL: --satellites $bad left processes running"; fail=1; }
done
"$repo/deploy/hil" run --satellites 2 --wheels emulator --build-dir "$bin" --out "$out/bad" >"$out/bad.log" 2>&1; rc=$?
[[ $rc -eq 1 ]] && grep -q -- "--satellites 2 with --wheels emulator: not yet" "$out/bad.log" ||
  { echo "FAIL: --satellites 2 --wheels emulator exited $rc:"; cat "$out/bad.log"; fail=1; }
[[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: a refused run made a run folder"; fail=1; }

# 2. Lockstep, 4 satellites, and the reference: adcs_sim of each scenario with the options
# deploy/hil passes plant_sim (--rate-hz, --duration, --csv-every).
for s in "${scenarios[@]}"; do
  "$bin/adcs_sim" --scenario "$s" --controller "$controller" --rate-hz "$RATE_HZ" \
    --duration "$DURATION_S" --csv "$out/$(basename "$s" .yaml).csv" --csv-every "$CSV_EVERY_S" \
    >"$out/adcs_sim.log" 2>&1 || { echo "FAIL: adcs_sim $s:"; cat "$out/adcs_sim.log"; fail=1; }
done
list="$(IFS=,; echo "${scenarios[*]}")"
"$repo/deploy/hil" run --satellites "$N" --monitor --scenario "$list" --controller "$controller" \
  --clock lockstep --rate-hz "$RATE_HZ" --duration "$DURATION_S" --csv-every "$CSV_EVERY_S" \
  --priority 0 --plant-priority 0 --domain "$lockstep_domain" --build-dir "$bin" --out "$out/lockstep" \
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
    plant = json.load(open(os.path.join(d, "plant_stats.json")))
    if not plant["completed"]: fail.append(f"satellite {k}: plant_sim did not complete")
    # Partitions: another satellite's samples never reach this pair.
    wrong = sum(reasons.get("wrong satellite id", 0) for reasons in stats["rejected"].values())
    if wrong != 0: fail.append(f"satellite {k}: its controller received {wrong} samples of another satellite")
    if plant["rejected_commands"] != 0: fail.append(f"satellite {k}: its plant rejected {plant['rejected_commands']} commands")
    row = rows[k - 1] if k <= len(rows) else {}
    if row.get("result") != "completed" or row.get("scenario") != os.path.basename(scenario): fail.append(f"satellites.csv row {k}: {row}")
    if not row.get("final_attitude_error_deg"): fail.append(f"satellites.csv row {k} has no final attitude error")
    s = sats[k - 1] if k <= len(sats) else {}
    for proc in ("plant_sim", "controller"):
        if f"--satellite {k} " not in s.get("commands", {}).get(proc, ""): fail.append(f"manifest: satellite {k}'s {proc} command lacks --satellite {k}")
    if s.get("scenario", {}).get("file") != scenario: fail.append(f"manifest: satellite {k}'s scenario {s.get('scenario')}")
# The one monitor: a row per satellite and the total; each controller's commands are accounted
# for at the monitor (received + lost + sent before it matched), never more than the sender's
# count and at least half of it: its readers are best effort, and a loss after the last
# sample it received leaves no gap to count (1991 of 2000 once, in a fresh clone's suite).
mon = list(csv.DictReader(open(os.path.join(run, "monitor", "monitor_satellites.csv"))))
if [r["satellite"] for r in mon] != [str(k) for k in range(1, n + 1)] + ["total"]: fail.append(f"monitor rows {[r['satellite'] for r in mon]}")
for k, r in enumerate(mon[:n], 1):
    seen = sum(int(r[f"torque_cmd_{c}"]) for c in ("received", "lost", "before_first"))
    if not commands // 2 <= seen <= commands: fail.append(f"monitor: satellite {k}: {seen} commands accounted for, its controller sent {commands}")
if mon and int(mon[-1]["torque_cmd_received"]) != sum(int(r["torque_cmd_received"]) for r in mon[:n]): fail.append("monitor: total is not the sum")
print(f"lockstep: {len(rows)} rows in satellites.csv; " + ", ".join(
    f"{r['id']}: {r['scenario']} {r['result']} {r['controller_commands']} commands, error {r['final_attitude_error_deg']} deg" for r in rows))
for m in fail: print("FAIL(lockstep):", m)
sys.exit(1 if fail else 0)
PY

# 3. Realtime, 3 satellites, satellite 2's controller killed. Default priorities: SCHED_FIFO
# where allowed. Compared by zero-torque steps (1 ms plant steps), not episodes: satellite 2's
# plant holds zero torque for the rest of the run (about 15 s, at least 10 s); a loaded host's
# stall can cost satellites 1 and 3 an episode of a few steps, never seconds.
readonly KILL_AFTER_S=5
"$repo/deploy/hil" run --satellites 3 --clock realtime --duration "$DURATION_S" --domain "$realtime_domain" \
  --controller "$controller" --build-dir "$bin" --out "$out/realtime" >"$out/realtime.log" 2>&1 &
hil=$!
kill_mid_run "$out/realtime" satellite-2/plant_sim.log controller_2 "$KILL_AFTER_S" ||
  { echo "FAIL(realtime): no controller_2 pid in $run/pids"; fail=1; }
rt_run="$run"
wait "$hil"; rc=$?
cat "$out/realtime.log"
[[ $rc -eq 2 ]] || { echo "FAIL(realtime): deploy/hil exited $rc, expected 2 (satellite 2 failed)"; fail=1; }
grep -q "hil: FAILED: satellite 2: controller ended by signal 9" "$out/realtime.log" ||
  { echo "FAIL(realtime): the failure does not name satellite 2's controller"; fail=1; }
python3 - "$rt_run" "$((DURATION_S - KILL_AFTER_S))" <<'PY' || fail=1
import csv, json, os, sys
run, after_kill_s = sys.argv[1], int(sys.argv[2])
fail = []
events = open(os.path.join(run, "events.log")).read()
if "satellite 2: controller ended by signal 9" not in events: fail.append(f"events.log lacks satellite 2's kill: {events!r}")
for k in (1, 3):
    if f"satellite {k}: controller" in events: fail.append(f"events.log has an event of satellite {k}'s controller")
rows = {r["id"]: r for r in csv.DictReader(open(os.path.join(run, "satellites.csv")))}
failure = json.load(open(os.path.join(run, "manifest.json")))["failure"] or ""
if "satellite 1" in failure or "satellite 3" in failure: fail.append(f"failure: {failure}")
report = []
for k in (1, 2, 3):
    plant = json.load(open(os.path.join(run, f"satellite-{k}", "plant_stats.json")))
    episodes, result = plant["zero_torque_episodes"], rows[str(k)]["result"]
    steps = plant["zero_torque_steps"]
    report.append(f"{k}: {result}, {episodes} zero-torque episode(s), {steps} step(s)")
    if not plant["completed"]: fail.append(f"satellite {k}: plant_sim did not run to its end")
    if k != 2:  # satellite 2's controller, SIGKILLed, writes no stats
        ctrl = json.load(open(os.path.join(run, f"satellite-{k}", "controller_stats.json")))
        wrong = sum(reasons.get("wrong satellite id", 0) for reasons in ctrl["rejected"].values())
        if wrong != 0 or ctrl["foreign_deadline_misses"] != 0:
            fail.append(f"satellite {k}: its controller received {wrong} samples of another satellite, "
                        f"{ctrl['foreign_deadline_misses']} foreign deadline misses")
    if k == 2:
        if episodes < 1: fail.append("satellite 2: no zero-torque episode after its controller's kill")
        if steps < (after_kill_s - 5) * 1000: fail.append(f"satellite 2: only {steps} zero-torque steps after its controller's kill")
        if result != "failed": fail.append(f"satellites.csv: satellite 2 {result}")
    else:
        if steps >= 2000: fail.append(f"satellite {k}: {steps} zero-torque steps; its controller was not killed")
        if result != "completed": fail.append(f"satellites.csv: satellite {k} {result}")
print("realtime: " + "; ".join(report))
for m in fail: print("FAIL(realtime):", m)
sys.exit(1 if fail else 0)
PY

fi

if runs scale; then
# 2b. 12 satellites (24 participants), 2 s lockstep: every pair finds its peer and uses its
# samples. Fast DDS tries only participant ids 0..4 of an initial peer without a port unless
# the launcher widens it (satellites 5..8 of 8 ended without their peer then), and a reader
# keeps 10 instances unless its profile says more (with 14, several pairs failed then).
"$repo/deploy/hil" run --satellites 12 --clock lockstep --duration 2 --priority 0 --plant-priority 0 \
  --domain "$lockstep_domain" --build-dir "$bin" --out "$out/twelve" >"$out/twelve.log" 2>&1; rc=$?
twelve="$(ls -d "$out/twelve"/*/ 2>/dev/null | head -1)"
completed="$(grep -c ',completed,' "$twelve/satellites.csv" 2>/dev/null)"
[[ $rc -eq 0 && "$completed" == 12 ]] ||
  { echo "FAIL(twelve): deploy/hil --satellites 12 exited $rc, $completed of 12 completed:"; cat "$out/twelve.log"; fail=1; }
echo "twelve: $completed of 12 satellites completed"

# 2c. --vary: each satellite its own disturbance seed and initial attitude, in its own copy
# of the scenario (3 s with the disturbance on from 0.5 to 2.5 s). Every satellite's
# trajectory.csv is byte-identical to adcs_sim's of its folder's copy, no two are alike, the
# copies hold seeds 1, 2, 3 and satellite 1 the file's attitude; --vary seed alone (2
# satellites, with --secure: every process authenticates) changes only the seed. Refused:
# --vary seed on a scenario with no disturbance, --vary without --satellites N > 1, an
# unknown WHAT; no run folder then.
sed -e 's/^duration_s: .*/duration_s: 3.0/' -e 's/^  start_s: .*/  start_s: 0.5/' \
  -e 's/^  end_s: .*/  end_s: 2.5/' "$repo/deploy/scenarios/disturbance.yaml" >"$out/short.yaml"
for what in seed,attitude seed; do
  n=3 secure=(); [[ "$what" == seed ]] && n=2 secure=(--secure)
  "$repo/deploy/hil" run --satellites "$n" --vary "$what" "${secure[@]}" --scenario "$out/short.yaml" \
    --controller "$controller" --clock lockstep --rate-hz "$RATE_HZ" --csv-every "$CSV_EVERY_S" \
    --priority 0 --plant-priority 0 --domain "$lockstep_domain" --build-dir "$bin" --out "$out/vary-$what" \
    >"$out/vary.log" 2>&1; rc=$?
  [[ $rc -eq 0 ]] || { echo "FAIL(vary $what): deploy/hil exited $rc:"; cat "$out/vary.log"; fail=1; }
  varied="$(ls -d "$out/vary-$what"/*/ 2>/dev/null | head -1)"
  for ((k = 1; k <= n; k++)); do
    "$bin/adcs_sim" --scenario "$varied/satellite-$k/scenario.yaml" --controller "$controller" \
      --rate-hz "$RATE_HZ" --csv "$out/vary-$k.csv" --csv-every "$CSV_EVERY_S" >"$out/adcs_sim.log" 2>&1 ||
      { echo "FAIL(vary $what): adcs_sim of satellite $k's copy:"; cat "$out/adcs_sim.log"; fail=1; }
    cmp "$out/vary-$k.csv" "$varied/satellite-$k/trajectory.csv" ||
      { echo "FAIL(vary $what): satellite $k's trajectory.csv differs from adcs_sim's of its copy"; fail=1; }
  done
  python3 - "$varied" "$n" "$what" <<'PY' || fail=1
import filecmp, itertools, json, os, sys, yaml
run, n, what = sys.argv[1], int(sys.argv[2]), sys.argv[3]
fail = []
manifest = json.load(open(os.path.join(run, "manifest.json")))
sats = manifest["satellites"]
if manifest["security"]["on"] != (what == "seed"): fail.append(f"security {manifest['security']}")
if what == "seed" and any("--security-dir" not in s["commands"][p] for s in sats for p in ("plant_sim", "controller")):
    fail.append("a pair of the secure run ran without --security-dir")
copies = [yaml.safe_load(open(os.path.join(run, f"satellite-{k}", "scenario.yaml"))) for k in range(1, n + 1)]
seeds = [c["disturbance"]["seed"] for c in copies]
attitudes = [c["initial"]["q_IB"] for c in copies]
if seeds != list(range(1, n + 1)): fail.append(f"seeds {seeds}")
if [s["varied"]["seed"] for s in sats] != seeds: fail.append(f"manifest seeds {[s['varied'] for s in sats]}")
if attitudes[0] != [0.5, 0.5, 0.5, 0.5]: fail.append(f"satellite 1's attitude {attitudes[0]}")
if what == "seed" and any(a != attitudes[0] for a in attitudes): fail.append(f"--vary seed changed an attitude: {attitudes}")
if what != "seed":
    if len({tuple(a) for a in attitudes}) != n: fail.append(f"attitudes not all different: {attitudes}")
    if any(abs(sum(c * c for c in a) - 1) > 1e-12 for a in attitudes): fail.append(f"not unit: {attitudes}")
for a, b in itertools.combinations(range(1, n + 1), 2):
    if filecmp.cmp(*(os.path.join(run, f"satellite-{k}", "trajectory.csv") for k in (a, b)), shallow=False):
        fail.append(f"satellites {a} and {b} ran the same trajectory")
print(f"vary {what}: seeds {seeds}, attitudes {attitudes}")
for m in fail: print(f"FAIL(vary {what}):", m)
sys.exit(1 if fail else 0)
PY
done
for bad in "--satellites 2 --vary seed --scenario $repo/deploy/scenarios/nominal.yaml|no disturbance switched on" \
           "--satellites 1 --vary seed --scenario $out/short.yaml|--vary needs --satellites N with N > 1" \
           "--satellites 2 --vary spin --scenario $out/short.yaml|--vary 'spin': a comma-separated list"; do
  # shellcheck disable=SC2086  # the options are words
  "$repo/deploy/hil" run ${bad%%|*} --clock lockstep --domain "$lockstep_domain" --build-dir "$bin" --out "$out/bad" \
    >"$out/bad.log" 2>&1; rc=$?
  [[ $rc -eq 1 ]] && grep -qF -- "${bad#*|}" "$out/bad.log" ||
    { echo "FAIL: ${bad%%|*} exited $rc, expected 1 with '${bad#*|}':"; cat "$out/bad.log"; fail=1; }
  [[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: ${bad%%|*} made a run folder"; fail=1; }
done

# 3b. Realtime, 2 satellites, each with a hot standby (--standby), --restart controller,
# satellite 2's controller SIGKILLed 3 s in: satellite 2's plant hands its command stream to
# its standby (a handover counted), the launcher starts the controller again and the run
# completes (exit 0); the restart is satellite 2's event and in the manifest; the new
# controller sent commands (its stats file is the new process's: the killed one never wrote
# one); every standby ran; satellite 1 has no event.
"$repo/deploy/hil" run --satellites 2 --standby --clock realtime --duration 12 --domain "$realtime_domain" --restart controller \
  --controller "$controller" --build-dir "$bin" --out "$out/restart" >"$out/restart.log" 2>&1 &
hil=$!
kill_mid_run "$out/restart" satellite-2/plant_sim.log controller_2 3 ||
  { echo "FAIL(restart): no controller_2 pid in $run/pids"; fail=1; }
wait "$hil"; rc=$?
cat "$out/restart.log"
[[ $rc -eq 0 ]] || { echo "FAIL(restart): deploy/hil exited $rc, expected 0 (satellite 2's controller restarted)"; fail=1; }
python3 - "$run" <<'PY' || fail=1
import json, os, sys
run = sys.argv[1]
fail = []
events = open(os.path.join(run, "events.log")).read()
manifest = json.load(open(os.path.join(run, "manifest.json")))
if "satellite 2: controller restarted (restart 1 of at most 5)" not in events: fail.append(f"events.log: {events!r}")
if "satellite 1: controller" in events: fail.append("events.log has an event of satellite 1's controller")
if manifest["restarts"] != {"controller_2": 1}: fail.append(f"restarts {manifest['restarts']}")
if manifest["result"] != "completed": fail.append(f"result {manifest['result']}: {manifest['failure']}")
new = json.load(open(os.path.join(run, "satellite-2", "controller_stats.json")))
plant2 = json.load(open(os.path.join(run, "satellite-2", "plant_stats.json")))
plant1 = json.load(open(os.path.join(run, "satellite-1", "plant_stats.json")))
if new["commands"] < 1: fail.append(f"the restarted controller sent {new['commands']} commands")
if plant2["command_handovers"] < 1: fail.append("satellite 2: its plant counted no handover to the standby")
for k in (1, 2):
    standby = json.load(open(os.path.join(run, f"satellite-{k}", "controller_standby_stats.json")))
    if standby["commands"] < 1: fail.append(f"satellite {k}'s standby sent {standby['commands']} commands")
    if "controller_standby" not in manifest["satellites"][k - 1]["commands"]: fail.append(f"manifest: no standby of satellite {k}")
if plant2["zero_torque_episodes"] < 1: fail.append("satellite 2: no zero-torque episode after the kill")
if plant1["zero_torque_steps"] >= 2000: fail.append(f"satellite 1: {plant1['zero_torque_steps']} zero-torque steps")
print(f"restart: the new controller sent {new['commands']} commands; satellite 2 {plant2['command_handovers']} handovers, {plant2['zero_torque_steps']} "
      f"zero-torque steps, satellite 1 {plant1['zero_torque_steps']}")
for m in fail: print("FAIL(restart):", m)
sys.exit(1 if fail else 0)
PY

fi

[[ $fail -eq 0 ]] && echo "PASS ($part)"
exit $fail
