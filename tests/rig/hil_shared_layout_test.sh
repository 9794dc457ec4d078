#!/usr/bin/env bash
# deploy/hil run --satellites N --layout shared (issue #15, deploy/RIG.md "Two layouts"): one
# plant_sim and one controller process for all N satellites.
#   1. usage: --layout bogus, --layout shared in lockstep with --monitor, --layout shared with
#      one satellite exit 1 naming why, and start nothing; so do plant_sim and controller
#      --satellites 2 with bus wheels, --standby, scenarios of different durations, an empty entry.
#   2. realtime, 4 satellites, 10 s, disturbance.yaml with --vary seed,attitude, --monitor and
#      --record: the run completes with two rig processes (pids: plant_sim and controller, no
#      plant_sim_K); each satellite has its folder (trajectory.csv, metrics.json, both stats
#      files), its trajectory starts at its own scenario's q_IB, and its eq. (30) cost is within
#      2 % of adcs_sim's of its own scenario copy (realtime against lockstep: the command
#      comes 0.5 ms after each sample; the satellites whose plant fell back to zero torque
#      for at most 0.3 s, at least one); no sample of another satellite reached either process; the
#      monitor has one row per satellite whose attitude count is at most the plant's own and at
#      least half of it (best effort).
#   3. the default layout: 32 satellites, realtime, --secure, 3 s: auto picks shared (the
#      manifest says so), every satellite completes and has its row in satellites.csv (32
#      satellites' lines passed the 128 KiB of one environment string once).
#   4. the shared controller SIGKILLed 3 s into the plant's loop (4 satellites, 12 s): a crash
#      hits every satellite: each plant slot falls back to zero torque for at least 4 s, the
#      plant runs to its end, and the launcher exits 2 naming the controller.
#   5. lockstep, 4 satellites, two scenarios alternating, 20 s: each trajectory.csv is
#      byte-identical to adcs_sim's of its own scenario.
# DDS domains 150, 151, 152. Counts and bounds with reasons, no wall-time bound.
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
source "$repo/tests/rig/kill_mid_run.sh"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-shared.XXXXXX)"
trap 'rm -rf "$out"' EXIT
hil=("$repo/deploy/hil" run --build-dir "$bin" --log-level warn)
fail=0

# 1. Usage.
check_usage() {  # WANT_MESSAGE ARGS...
  local want="$1"; shift
  "${hil[@]}" --out "$out/bad" "$@" >"$out/bad.log" 2>&1; local rc=$?
  [[ $rc -eq 1 ]] || { echo "FAIL: $* exited $rc, expected 1"; fail=1; }
  grep -qF -- "$want" "$out/bad.log" || { echo "FAIL: $*: no '$want' in:"; cat "$out/bad.log"; fail=1; }
  [[ -z "$(ls -A "$out/bad" 2>/dev/null)" ]] || { echo "FAIL: $* made a run folder"; fail=1; }
}
check_usage "--layout must be auto, pairs or shared, not 'bogus'" --satellites 4 --layout bogus
check_usage "--layout shared with --clock lockstep and --monitor or --record: not yet" \
  --satellites 4 --layout shared --clock lockstep --monitor
check_usage "--layout shared needs --satellites N with N > 1" --layout shared
# The processes themselves: what --satellites M cannot do exits 1 with the reason, before DDS.
sed 's/^duration_s: .*/duration_s: 100.0/' "$repo/deploy/scenarios/nominal.yaml" >"$out/short.yaml"
check_process() {  # WANT_MESSAGE PROGRAM ARGS...
  local want="$1" program="$2"; shift 2
  (cd "$repo" && "$bin/$program" --domain 152 --discovery-timeout 1 "$@") >"$out/bad.log" 2>&1; local rc=$?
  [[ $rc -eq 1 ]] && grep -qF -- "$want" "$out/bad.log" ||
    { echo "FAIL: $program $*: exit $rc, want 1 and '$want':"; cat "$out/bad.log"; fail=1; }
}
check_process "plant_sim --satellites 2: the plant's own wheel model only" plant_sim --satellites 2 --wheel-source bus
check_process "the plant step and duration of the first" plant_sim --satellites 2 \
  --scenario "deploy/scenarios/nominal.yaml,$out/short.yaml" --out "$out/bad-out"
check_process "empty entry in the file list" plant_sim --satellites 2 --scenario "deploy/scenarios/nominal.yaml,,x" --out "$out/bad-out"
check_process "controller --satellites 2: no --standby" controller --satellites 2 --standby

# 2. Four satellites, each its own varied scenario.
"${hil[@]}" --satellites 4 --layout shared --scenario "$repo/deploy/scenarios/disturbance.yaml" \
  --vary seed,attitude --clock realtime --duration 10 --domain 150 --monitor --record \
  --out "$out/four" >"$out/four.log" 2>&1; rc=$?
run="$(ls -d "$out/four"/*/ 2>/dev/null | head -1)"
if [[ $rc -ne 0 || -z "$run" ]]; then
  echo "FAIL: 4 satellites, shared: exit $rc"; cat "$out/four.log"; fail=1
else
  for k in 1 2 3 4; do
    (cd "$repo" && "$bin/adcs_sim" --scenario "$run/satellite-$k/scenario.yaml" --rate-hz 100 --duration 10 \
      --metrics "$out/sim-$k.json" >/dev/null 2>&1) || { echo "FAIL: adcs_sim of satellite $k"; fail=1; }
  done
  python3 - "$run" "$out" <<'PY' || fail=1
import csv, json, os, sys
import yaml
run, out = sys.argv[1], sys.argv[2]
fails = []
man = json.load(open(os.path.join(run, "manifest.json")))
if man.get("layout") != "shared" or man["result"] != "completed":
    fails.append(f"manifest: layout {man.get('layout')}, result {man['result']}")
procs = [l.split()[0] for l in open(os.path.join(run, "pids"))]
if sorted(p for p in procs if p.startswith(("plant_sim", "controller"))) != ["controller", "plant_sim"]:
    fails.append(f"rig processes {procs} (want one plant_sim, one controller)")
plant = json.load(open(os.path.join(run, "plant_stats.json")))
ctl = json.load(open(os.path.join(run, "controller_stats.json")))
for key, proc in (("foreign_commands", plant), ("rejected_commands", plant),
                  ("foreign_samples", ctl), ("rejected_samples", ctl)):
    if proc[key] != 0:
        fails.append(f"{proc['process']}: {key} = {proc[key]}")
compared = 0
monitor = {r["satellite"]: r for r in csv.DictReader(open(os.path.join(run, "monitor", "monitor_satellites.csv")))}
for k in range(1, 5):
    d = os.path.join(run, f"satellite-{k}")
    missing = [f for f in ("trajectory.csv", "metrics.json", "plant_stats.json", "controller_stats.json")
               if not os.path.isfile(os.path.join(d, f))]
    if missing:
        fails.append(f"satellite {k}: no {missing}")
        continue
    q0 = yaml.safe_load(open(os.path.join(d, "scenario.yaml")))["initial"]["q_IB"]
    row = next(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
    q = [float(row[c]) for c in ("q_x", "q_y", "q_z", "q_w")]
    if max(abs(a - b) for a, b in zip(q, q0)) > 1e-9:
        fails.append(f"satellite {k}: trajectory starts at {q}, its scenario at {q0}")
    stats = json.load(open(os.path.join(d, "plant_stats.json")))
    cost = json.load(open(os.path.join(d, "metrics.json")))["values"]["cost_eq30"]
    sim = json.load(open(os.path.join(out, f"sim-{k}.json")))["values"]["cost_eq30"]
    print(f"satellite {k}: cost {cost:.6g}, adcs_sim {sim:.6g}, zero-torque steps {stats['zero_torque_steps']}")
    # A host stall puts a satellite at zero torque for some steps (58 moved the cost 0.2 %):
    # compared up to 300 steps (0.3 s of the 10).
    if stats["zero_torque_steps"] <= 300:
        compared += 1
        if abs(cost - sim) > 0.02 * abs(sim):
            fails.append(f"satellite {k}: cost {cost} against adcs_sim's {sim} (want within 2 %)")
    sent = stats["control_steps"]  # one attitude sample per control step
    got = int(monitor.get(str(k), {}).get("attitude_received", -1))
    if not (sent // 2 <= got <= sent):
        fails.append(f"satellite {k}: monitor received {got} of {sent} attitude samples")
if compared == 0:
    fails.append("every satellite had > 300 zero-torque steps: nothing compared with adcs_sim")
if "total" not in monitor:
    fails.append("monitor: no total row")
if not os.path.isfile(os.path.join(run, "recording.mcap")) or man.get("recording", {}).get("recorded_in") != "recorder":
    fails.append("no recording by the recorder")
if fails:
    print("FAIL: " + "; ".join(fails))
    sys.exit(1)
print("PASS: 4 satellites in two processes, each on its own scenario")
PY
fi

# 3. The default for large N: shared, with security on.
"${hil[@]}" --satellites 32 --secure --clock realtime --duration 3 --domain 151 \
  --out "$out/many" >"$out/many.log" 2>&1; rc=$?
run="$(ls -d "$out/many"/*/ 2>/dev/null | head -1)"
python3 - "$run" "$rc" <<'PY' || { cat "$out/many.log"; fail=1; }
import csv, json, os, sys
run, rc = sys.argv[1], int(sys.argv[2])
try:
    man = json.load(open(os.path.join(run, "manifest.json")))
    rows = list(csv.DictReader(open(os.path.join(run, "satellites.csv"))))
except (OSError, ValueError) as e:
    sys.exit(f"FAIL: 32 satellites: exit {rc}, {e}")
ok = [s["id"] for s in man["satellites"] if s["result"] == "completed"]
if (rc != 0 or man.get("layout") != "shared" or not man["security"]["on"]
        or ok != list(range(1, 33)) or [int(r["id"]) for r in rows] != ok):
    sys.exit(f"FAIL: 32 satellites by default: exit {rc}, layout {man.get('layout')}, "
             f"security {man['security']['on']}, completed {ok}, {len(rows)} summary rows")
print("PASS: 32 satellites default to the shared layout, secure")
PY

# 4. The shared controller killed: every satellite falls back to zero torque.
# (log level info: kill_mid_run waits for the plant's "loop thread" line)
"${hil[@]}" --log-level info --satellites 4 --layout shared --clock realtime --duration 12 --domain 152 \
  --out "$out/kill" >"$out/kill.log" 2>&1 &
hil_pid=$!
kill_mid_run "$out/kill" plant_sim.log controller 3
wait "$hil_pid"; rc=$?
python3 - "$run" "$rc" <<'PY' || { cat "$out/kill.log"; fail=1; }
import json, os, sys
run, rc = sys.argv[1], int(sys.argv[2])
fails = []
man = json.load(open(os.path.join(run, "manifest.json")))
if rc != 2 or "controller ended by signal 9" not in (man["failure"] or ""):
    fails.append(f"exit {rc}, failure {man['failure']!r} (want 2, the controller's SIGKILL)")
if man["exit_codes"].get("plant_sim") != 0:
    fails.append(f"plant_sim exit {man['exit_codes'].get('plant_sim')} (want 0: it ran to its end)")
for k in range(1, 5):
    s = json.load(open(os.path.join(run, f"satellite-{k}", "plant_stats.json")))
    # Killed at >= 3 s of 12: at least 4 s (4000 plant steps) at zero torque, whatever the load.
    print(f"satellite {k}: zero torque {s['zero_torque_steps']} steps, {s['zero_torque_episodes']} episode(s)")
    if s["zero_torque_steps"] < 4000 or s["zero_torque_episodes"] < 1:
        fails.append(f"satellite {k}: {s['zero_torque_steps']} zero-torque steps (want >= 4000)")
if fails:
    sys.exit("FAIL: " + "; ".join(fails))
print("PASS: the shared controller's crash put every satellite's plant in its fail-safe")
PY
# 5. Lockstep: every satellite's trajectory.csv is byte-identical to adcs_sim's of its own
#    scenario (the list alternates two), 20 s at 100 Hz, whatever N (here 4).
"${hil[@]}" --satellites 4 --layout shared --clock lockstep --duration 20 --domain 152 \
  --scenario "$repo/deploy/scenarios/nominal.yaml,$repo/deploy/scenarios/inertia40_t0.yaml" \
  --out "$out/lockstep" >"$out/lockstep.log" 2>&1; rc=$?
run="$(ls -d "$out/lockstep"/*/ 2>/dev/null | head -1)"
if [[ $rc -ne 0 || -z "$run" ]]; then
  echo "FAIL: lockstep, shared: exit $rc"; cat "$out/lockstep.log"; fail=1
else
  for k in 1 2 3 4; do
    scen=nominal.yaml; ((k % 2 == 0)) && scen=inertia40_t0.yaml
    (cd "$repo" && "$bin/adcs_sim" --scenario "deploy/scenarios/$scen" --rate-hz 100 --duration 20 \
      --csv "$out/sim-ls-$k.csv" >/dev/null 2>&1)
    cmp -s "$out/sim-ls-$k.csv" "$run/satellite-$k/trajectory.csv" ||
      { echo "FAIL: lockstep satellite $k: trajectory.csv differs from adcs_sim's of $scen"; fail=1; }
  done
  cmp -s "$run/satellite-1/trajectory.csv" "$run/satellite-2/trajectory.csv" &&
    { echo "FAIL: lockstep satellites 1 and 2 alike: the scenario list was not used"; fail=1; }
  grep -q '"layout": "shared"' "$run/manifest.json" || { echo "FAIL: lockstep manifest: layout not shared"; fail=1; }
  [[ $fail -eq 0 ]] && echo "PASS: lockstep, shared: 4 trajectories identical to adcs_sim's"
fi
[[ $fail -eq 0 ]] && echo "PASS: hil shared layout"
exit $fail
