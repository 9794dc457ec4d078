#!/usr/bin/env bash
# Command (1) of the README: installs what is missing, builds, and runs the main job — the
# paper's 200 s maneuver on the distributed rig (plant_sim and controller as separate processes
# over Fast DDS, lockstep clock: deterministic, identical to the offline simulator) with the
# controller the paper recommends, then prints the run's metrics.
# Usage: deploy/run.sh [deploy/hil run options, e.g. --clock realtime --controller FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
deploy/build.sh default >/dev/null
log="$(mktemp)"
deploy/hil run --scenario deploy/scenarios/nominal.yaml \
  --controller deploy/controllers/pd_beta_smc_modified.yaml --clock lockstep "$@" | tee "$log"
run_dir="$(sed -n 's/^.*run folder: *//p' "$log" | tail -n 1)"
rm -f "$log"
if [[ -n "$run_dir" && -f "$run_dir/metrics.json" ]]; then
  echo "== metrics ($run_dir/metrics.json; definitions inside)"
  sed -n '/"values"/,/^  }/p' "$run_dir/metrics.json"
fi
