#!/usr/bin/env bash
# Cost of one Step of the bounded fractional operators (controller/FRACTIONAL.md, "Cost"):
# adcs_control_bench (controller/bench/fractional_bench.cpp; Google Benchmark), β = 0.2587,
# 3 axes per Step, medians of the repetitions.
#   deploy/bench/fractional-cost.sh [build dir] [repetitions] > deploy/bench/results-<date>-fractional-cost.md
# Defaults: build/default, 5 repetitions (about 30 s). Prints Markdown; the results file is
# exactly its output.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
reps="${2:-5}"
bench="$build/bin/adcs_control_bench"
[[ -x "$bench" ]] || { echo "no $bench: build the adcs_control_bench target first" >&2; exit 1; }
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
"$bench" --benchmark_filter='Grunwald|Oustaloup' --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_format=json > "$json"
source deploy/bench/results_header.sh
results_header "Cost of the fractional operators (controller/FRACTIONAL.md)" \
  "deploy/bench/fractional-cost.sh $build $reps"
results_build_line "$build"
echo
python3 - "$json" "$reps" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
rows = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") not in ("median", "cv"):
        continue
    k = scale[b["time_unit"]]
    rows.setdefault(b["run_name"], {})[b["aggregate_name"]] = b
def human(ns):
    return f"{ns / 1e3:.2f} µs" if ns >= 1e3 else f"{ns:.1f} ns"
labels = {
    "BM_GrunwaldLetnikovStep/L:1000": ("GL, L = 1 000", "1 001"),
    "BM_GrunwaldLetnikovStep/L:10000": ("GL, L = 10 000", "10 001"),
    "BM_GrunwaldLetnikovStep/L:20000": ("GL, L = 20 000", "20 001"),
    "BM_CaputoGrunwaldLetnikovStep/L:1000": ("GL Caputo, L = 1 000", "1 001 (+1 subtraction)"),
    "BM_OustaloupStep/N:5": ("Oustaloup N = 5 (11 sections)", "34"),
    "BM_OustaloupStep/N:7": ("Oustaloup N = 7 (15 sections)", "46"),
}
print(f"Median of {sys.argv[2]} repetitions of one `Step` (3 axes); CPU time, and the wall time beside it.")
print()
print("| operator | per Step (CPU) | wall | CPU time's coefficient of variation | multiply-adds per axis |")
print("|---|---:|---:|---:|---|")
for name, r in rows.items():
    m = r["median"]
    k = scale[m["time_unit"]]
    label, madds = labels.get(name, (name, ""))
    cv = r.get("cv", {}).get("cpu_time")
    cv = f"{100 * cv:.1f} %" if cv is not None else "–"
    print(f"| {label} | {human(m['cpu_time'] * k)} | {human(m['real_time'] * k)} | {cv} | {madds} |")
PY
