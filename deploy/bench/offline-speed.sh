#!/usr/bin/env bash
# Speed of the offline closed loop (controller/README.md): one plant step, one control step of each
# law, and whole nominal runs of 200 s and 2000 s at 1 kHz, from adcs_offline_bench
# (controller/offline/bench/closed_loop_bench.cpp; Google Benchmark, medians of the repetitions).
#   deploy/bench/offline-speed.sh [build dir] [repetitions] > deploy/bench/results-<date>-offline-speed.md
# Defaults: build/default, 3 repetitions (about 1 min). Prints Markdown; the results file is
# exactly its output. Targets: a 200 s run < 100 ms of CPU for PD-SMC and PD-SMC modified,
# < 300 ms for the PD^β laws; the 2000 s run costs 10× the 200 s one (per-step cost flat).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
reps="${2:-3}"
bench="$build/bin/adcs_offline_bench"
[[ -x "$bench" ]] || { echo "no $bench: build the adcs_offline_bench target first" >&2; exit 1; }
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
"$bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_format=json > "$json"
source deploy/bench/results_header.sh
results_header "Speed of the offline closed loop (controller/README.md)" \
  "deploy/bench/offline-speed.sh $build $reps"
results_build_line "$build"
echo
python3 - "$json" "$reps" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
med = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name = b["run_name"].replace("/real_time", "")
    med[name] = (b["cpu_time"] * scale[b["time_unit"]], b["real_time"] * scale[b["time_unit"]])
def cpu(n): return med[n][0]
def ns(n): return f"{cpu(n):.0f} ns"
def ms(n): return f"{cpu(n) / 1e6:.0f} ms"
def met(ok): return "met" if ok else "NOT met"
rows = [
    ("one plant step (RK4, 1 ms)", ns("PlantStep"), ""),
    ("one control step: PD-SMC / PD-SMC modified",
     f"{ns('LawStep/0')} / {ns('LawStep/1')}", ""),
    ("one control step: PD^β-SMC / PD^β-SMC modified (their presets' operators, 3 of them)",
     f"{ns('LawStep/2')} / {ns('LawStep/3')}", ""),
    ("200 s at 1 kHz, PD-SMC / PD-SMC modified",
     f"{ms('ClosedLoopRun/0/200')} / {ms('ClosedLoopRun/1/200')}",
     "< 100 ms: " + met(max(cpu("ClosedLoopRun/0/200"), cpu("ClosedLoopRun/1/200")) < 100e6)),
    ("200 s at 1 kHz, PD^β-SMC / PD^β-SMC modified",
     f"{ms('ClosedLoopRun/2/200')} / {ms('ClosedLoopRun/3/200')}",
     "< 300 ms: " + met(max(cpu("ClosedLoopRun/2/200"), cpu("ClosedLoopRun/3/200")) < 300e6)),
]
r0 = cpu("ClosedLoopRun/0/2000") / cpu("ClosedLoopRun/0/200")
r3 = cpu("ClosedLoopRun/3/2000") / cpu("ClosedLoopRun/3/200")
rows.append(("2000 s at 1 kHz, PD-SMC / PD^β-SMC modified",
             f"{ms('ClosedLoopRun/0/2000')} / {ms('ClosedLoopRun/3/2000')}",
             f"per-step cost flat: {r0:.1f}× / {r3:.1f}× the 200 s run"))
print("Medians of", sys.argv[2], "repetitions, CPU time. A run's step is one plant step (RK4,")
print("1 ms), one control step (1 kHz) and the metrics' bookkeeping.")
print()
print("| what | CPU time | target |")
print("|---|---:|---|")
for what, value, target in rows:
    print(f"| {what} | {value} | {target} |")
ratios = [w / c for c, w in med.values() if c > 0]
print()
print(f"Wall time was {min(ratios):.1f} to {max(ratios):.1f} times the CPU time "
      f"(the load average above is the machine's other work).")
print()
print("Every median (Google Benchmark names; CPU and wall time):")
print()
print("| benchmark | CPU | wall |")
print("|---|---:|---:|")
for name, (c, w) in med.items():
    print(f"| {name} | {c:.0f} ns | {w:.0f} ns |")
PY
