#!/usr/bin/env bash
# Command (1) of the README: installs what is missing, builds, and runs the main job — the
# paper's 200 s maneuver with the recommended controller, printing its metrics.
# Usage: deploy/run.sh [--scenario FILE] [--controller FILE] (any adcs_sim option)
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
deploy/build.sh default >/dev/null
out="runs/offline-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
build/default/bin/adcs_sim --scenario deploy/scenarios/nominal.yaml \
  --controller deploy/controllers/pd_beta_smc_modified.yaml \
  --csv "$out/trajectory.csv" --metrics "$out/metrics.json" "$@"
echo "run folder: $out"
