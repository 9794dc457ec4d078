#!/usr/bin/env bash
# The fractional-memory table of controller/README.md: Table 3's PD^β-SMC-modified preset on the
# nominal case (200 s, 1 kHz, Riemann–Liouville form) with each fractional operator in turn,
# run offline by adcs_sim: final attitude error and 2 % settling time. Deterministic.
#   deploy/bench/fractional-memory.sh [build dir] > deploy/bench/results-<date>-fractional-memory.md
# About 15 s of CPU. Prints Markdown; the results file is exactly its output.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
sim="$build/bin/adcs_sim"
[[ -x "$sim" ]] || { echo "no $sim: build the adcs_sim target first" >&2; exit 1; }
preset=deploy/controllers/pd_beta_smc_modified.yaml
scenario=deploy/scenarios/nominal.yaml
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
source deploy/bench/results_header.sh
results_header "Fractional memory in the closed loop (controller/README.md)" \
  "deploy/bench/fractional-memory.sh $build"
echo
echo "\`$sim -s $scenario -c <preset> --metrics <file>\`, where <preset> is \`$preset\`"
echo "(Table 3 gains, β = 0.1065, form riemann_liouville) with its \`fractional:\` block set as in"
echo "the first column. Memory: 1/ω_b for Oustaloup, the window L·dt for Grünwald–Letnikov."
echo
echo "| operator | memory | final attitude error at the end [deg] | 2 % settling [s] |"
echo "|---|---|---:|---:|"
# method low[rad/s] N memory_s label memory
variants=(
  "oustaloup 1.0e-5 7 10.0|Oustaloup [1e-5, 1e3] rad/s, N = 7|1e5 s"
  "oustaloup 1.0e-3 5 10.0|Oustaloup [1e-3, 1e3] rad/s, N = 5|1e3 s"
  "oustaloup 1.0e-2 5 10.0|Oustaloup [1e-2, 1e3] rad/s, N = 5|100 s"
  "oustaloup 0.1 5 10.0|Oustaloup [0.1, 1e3] rad/s, N = 5 (the presets)|10 s"
  "grunwald_letnikov 0.1 5 10.0|Grünwald–Letnikov, 10 s window|10 s"
)
for v in "${variants[@]}"; do
  IFS='|' read -r params label memory <<<"$v"
  read -r method low order memory_s <<<"$params"
  sed -e "s/^\(  method:\) [a-z_]*/\1 $method/" \
      -e "s/^\(  oustaloup_low_radps:\) [0-9.e+-]*/\1 $low/" \
      -e "s/^\(  oustaloup_order:\) [0-9]*/\1 $order/" \
      -e "s/^\(  memory_s:\) [0-9.e+-]*/\1 $memory_s/" "$preset" > "$tmp/preset.yaml"
  grep -q "^  method: $method" "$tmp/preset.yaml" || { echo "could not set the method" >&2; exit 1; }
  "$sim" -s "$scenario" -c "$tmp/preset.yaml" --metrics "$tmp/metrics.json" > /dev/null
  python3 - "$tmp/metrics.json" "$label" "$memory" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))["values"]
err = v["final_attitude_error_deg"]
settle = v["settling_time_2pct_s"]
settle = "not settled" if settle is None else f"{settle:.1f}"
print(f"| {sys.argv[2]} | {sys.argv[3]} | {err:.4f} | {settle} |")
PY
done
