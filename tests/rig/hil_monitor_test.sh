#!/usr/bin/env bash
# deploy/hil run --monitor: the monitor watches the whole run and the run gets its report page.
# Usage: hil_monitor_test.sh <build bin dir>. Fails (non-zero) on any missing piece.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$repo/deploy/hil" run --clock lockstep --duration 5 --domain 128 --monitor \
  --build-dir "$bin" --out "$out" --priority 0 --plant-priority 0
run="$(ls -d "$out"/*/ | head -n 1)"
for f in metrics.json monitor/monitor_summary.json report/index.md report/trajectory_rates.png; do
  [[ -s "$run/$f" ]] || { echo "missing $f in $run" >&2; exit 1; }
done
# The monitor saw the sensor stream of the 5 s lockstep run (500 control steps at 100 Hz) from
# its start (the launcher lets plant_sim meet the monitor before the steps begin), and with
# model wheels it watched plant_sim's adcs/wheel_telemetry, as before.
python3 - "$run/monitor/monitor_summary.json" "$run/manifest.json" <<'PY'
import json, sys
attitude = json.load(open(sys.argv[1]))["topics"]["attitude"]
STEPS = 500
# Its reader is best effort, KEEP_LAST 1: a sample is lost when the monitor's receive thread is
# not scheduled before the next step's sample. Beside stress-ng --cpu 1 it received 403 of 500
# (at 3a883a2), so the bound is half, as for the other best-effort readers; what it counts
# never exceeds what was sent.
assert 2 * attitude["received"] >= STEPS, \
    f"monitor received {attitude['received']} of {STEPS} attitude samples: {attitude}"
assert attitude["received"] + attitude["lost"] <= STEPS, \
    f"monitor counted more than the {STEPS} samples sent: {attitude}"
monitor_cmd = json.load(open(sys.argv[2]))["commands"]["monitor"]
assert "--wheel-telemetry-topic" not in monitor_cmd, f"model wheels, yet: {monitor_cmd}"
print(f"monitor: {attitude['received']} attitude samples, {attitude['lost']} lost")
PY
# deploy/run.sh's summary of the run: the 5 s run of pd_smc has not settled (offline it settles
# at 48 s), which it says in words next to the paper's 24.87 s, not as a number.
summary="$("$repo/deploy/report/run_summary.py" "$run")"
echo "$summary"
grep -Eq '^  settling 2 % \[s\] +not settled +24\.87$' <<<"$summary" ||
  { echo "run_summary: no 'not settled' next to the paper's 24.87 s" >&2; exit 1; }
grep -q 'settling_time_2pct_s: |q_e| was still outside the 2 % band' <<<"$summary" ||
  { echo "run_summary: the reason is missing" >&2; exit 1; }
echo "hil --monitor: run, monitor summary, report and run summary present"
