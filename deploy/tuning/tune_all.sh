#!/usr/bin/env bash
# Tunes the four laws on eq. (30) and writes deploy/controllers/tuned/<law>.yaml and
# <law>_sat.yaml (same gains, saturation), plus a CSV log of every start in
# reports/tuning/<law>_starts.csv.
#   deploy/tuning/tune_all.sh [quick|full] [build dir]     (default: full, build/default)
# full = the paper's 500 random starts per law; quick = 32 starts. Seed 1, all cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode="${1:-full}"
build="${2:-build/default}"
tune="$build/bin/adcs_tune"
[[ -x "$tune" ]] || { echo "no $tune: build the adcs_tune target first" >&2; exit 1; }
out=deploy/controllers/tuned
logs=reports/tuning
mkdir -p "$out" "$logs"
# Each law tunes on its Table 3 preset: only the gains are replaced; the switching, the sign
# convention and the fractional operator (the presets' Oustaloup defaults) are kept.
for law in pd_smc pd_smc_modified pd_beta_smc pd_beta_smc_modified; do
  base="deploy/controllers/$law.yaml"
  "$tune" -c "$base" -s deploy/tuning/tuning_nominal_20ms.yaml --mode "$mode" --seed 1 \
    -o "$out/$law.yaml" --sat-output "$out/${law}_sat.yaml" --log "$logs/${law}_starts.csv"
done
