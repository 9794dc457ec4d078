#!/usr/bin/env bash
# deploy/bench/wheel-chain-realtime.sh — the wheel chain (plant_sim ⇄ controller → wheel_bridge ⇄
# vcan0 ⇄ wheel_emulator) paced by the wall clock, next to the same chain in lockstep in the
# same run, printed as a Markdown table. The vcan test (vcan.hil_wheel_chain) checks the chain's
# function in lockstep; this measures how the realtime chain fares on this machine: how many
# control periods the plant could use a fresh wheel measurement, the stale episodes, frames
# the bridge rejected, and the final attitude error. Inside user-mode Linux (a kernel without
# CAN) these figures say how fast the guest ran, not how the rig would on real hardware.
#
#   deploy/bench/wheel-chain-realtime.sh [--duration S] [--build-dir DIR] [--out FILE]
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
duration=60 build_dir="$REPO/build/default/bin" out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "wheel-chain-realtime: unknown option '$1'" >&2; exit 1 ;;
  esac
done
work="$(mktemp -d /tmp/wheel-chain-bench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
rows=()
for clock in lockstep realtime; do
  "$REPO/deploy/vcan/with-vcan.sh" "$REPO/deploy/hil" run --wheels emulator --can vcan0 \
    --clock "$clock" --rate-hz 100 --duration "$duration" \
    --controller "$REPO/deploy/controllers/pd_smc_modified.yaml" --priority 0 --plant-priority 0 \
    --build-dir "$build_dir" --out "$work/$clock" --discovery-timeout 60 >"$work/$clock.log" 2>&1
  rc=$?
  run="$(ls -d "$work/$clock"/*/ 2>/dev/null | head -1)"
  [[ $rc -ne 0 ]] && { echo "wheel-chain-realtime: $clock run failed ($rc):" >&2; tail -5 "$work/$clock.log" >&2; }
  rows+=("$(python3 - "$clock" "$rc" "${run:-none}" "$duration" <<'PY'
import json, os, sys
clock, rc, run, duration = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
def load(n):
    try:
        return json.load(open(os.path.join(run, n)))
    except (OSError, ValueError):
        return {}
plant, bridge, metrics = load("plant_stats.json"), load("bridge_stats.json"), load("metrics.json")
mw = plant.get("measured_wheels", {})
periods = round(duration * 100)
rej = sum(bridge.get("rejected_frames", {}).values()) if bridge else "–"
err = metrics.get("values", {}).get("final_attitude_error_deg")
print(f"| {clock} | {rc} | {mw.get('samples_used', '–')} / {periods} | {mw.get('stale_episodes', '–')} "
      f"| {rej} | {err if err is None else f'{err:.4f}'} | {plant.get('wall_time_s', 0):.1f} |")
PY
)")
done
table() {
  echo "# Wheel chain, realtime against lockstep — $(date -u +%F), commit $(git -C "$REPO" rev-parse --short HEAD)"
  echo
  echo "Host: $(uname -sr), $(nproc) CPUs; vcan via deploy/vcan/with-vcan.sh; nominal scenario, PD-SMC (modified), 100 Hz, ${duration} s."
  echo
  echo "| clock | hil exit | measured-wheel samples used / periods | stale episodes | frames rejected | final attitude error [deg] | plant wall time [s] |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
}
if [[ -n "$out" ]]; then table >"$out"; cat "$out"; else table; fi
