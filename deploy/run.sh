#!/usr/bin/env bash
# Command (1) of the README: installs what is missing, builds, and runs the main job — the
# paper's 200 s maneuver on the distributed rig (plant_sim and controller as separate processes
# over Fast DDS, lockstep clock: deterministic, identical to the offline simulator) with the
# controller the paper recommends, then prints a summary next to the paper's numbers and
# writes the run's plots (attitude, rate, wheel torque, S) into the run folder.
# Usage: deploy/run.sh [deploy/hil run options, e.g. --clock realtime --controller FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
echo "== 1/3 install: Debian packages that are missing (deploy/install-deps.sh)"
deploy/install-deps.sh
echo "== 2/3 build: preset default (deploy/build.sh; about 11 min on a fresh 2-core machine)"
deploy/build.sh default | deploy/build-progress.sh
echo "== 3/3 run: deploy/hil run, the paper's case 1 in lockstep${*:+ (with: $*)}"
log="$(mktemp)"
deploy/hil run --scenario deploy/scenarios/nominal.yaml \
  --controller deploy/controllers/pd_beta_smc_modified.yaml --clock lockstep "$@" | tee "$log"
run_dir="$(sed -n 's/^.*run folder: *//p' "$log" | tail -n 1)"
rm -f "$log"
if [[ -n "$run_dir" && -f "$run_dir/metrics.json" ]]; then
  deploy/report/run_summary.py "$run_dir"
  deploy/report/rig-report.sh "$run_dir" >/dev/null
  echo "== plots: $run_dir/report/trajectory_rates.png (rate, attitude),"
  echo "          $run_dir/report/trajectory_torque.png (wheel torque, S)"
  echo "== all metrics with their definitions: $run_dir/metrics.json"
fi
