#!/usr/bin/env bash
# deploy/bench/fair-slice.sh — what the fair-scheduler slice does for a SCHED_OTHER loop under
# load: latency_probe (common/rt's CyclicLoop, a DDS command write per cycle plus --spin-us of
# busy work standing in for the control law) next to cyclictest, both SCHED_OTHER with 1 ns
# timer slack, under stress-ng --cpu 2 --vm 1 --io 1. Prints a Markdown table (see
# deploy/RIG.md, "Benchmarks").
#
#   deploy/bench/fair-slice.sh [--seconds N] [--rate-hz R] [--repeats K] [--build-dir DIR]
#
# Rows: the DDS write alone and the write plus 35 µs of spin, each with the kernel's slice and
# with the 0.1 ms slice the rig's loops ask for. cyclictest keeps the kernel's slice in every
# row, so it is the same baseline throughout. Default: 1 kHz, 20 s per row, 2 repeats,
# ≈ 3.5 minutes. Needs root (another process's timer slack), cyclictest, stress-ng, and
# latency_probe built.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds=20 rate_hz=1000 repeats=2 build_dir="$REPO/build/default/bin"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --rate-hz) rate_hz="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "fair-slice: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ -x "$build_dir/latency_probe" ]] || { echo "fair-slice: latency_probe not built in $build_dir" >&2; exit 1; }
for tool in cyclictest stress-ng; do
  command -v "$tool" >/dev/null || { echo "fair-slice: $tool missing (deploy/install-deps.sh)" >&2; exit 1; }
done

work="$(mktemp -d /tmp/fair-slice.XXXXXX)"
stress_pid=""
cleanup() { [[ -n "$stress_pid" ]] && kill "$stress_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
trap 'exit 130' INT TERM
stats="$REPO/deploy/bench/latency_stats.py"
json_value() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }

# One row: spin [µs], slice asked [ns] (0 = the kernel's). Prints the table row.
row() {
  local spin_us="$1" slice_ns="$2" domain="$3" dir="$work/$1-$2-$3"
  mkdir -p "$dir"
  stress-ng --cpu 2 --vm 1 --vm-bytes 128M --io 1 --timeout $((seconds + 10)) >/dev/null 2>&1 &
  stress_pid=$!
  sleep 1
  cyclictest -q -m -D "$((seconds + 2))" -i "$((1000000 / rate_hz))" --policy=other -h 50000 \
    --histfile="$dir/hist" >/dev/null 2>&1 &
  local cyclic_pid=$!
  "$REPO/deploy/bench/match_loop_thread.py" "$cyclic_pid" other --fair-slice-ns 0
  "$build_dir/latency_probe" --qos "$REPO/deploy/qos/adcs_qos.xml" --domain "$domain" \
    --priority 0 --rate-hz "$rate_hz" --seconds "$seconds" --spin-us "$spin_us" \
    --fair-slice-ns "$slice_ns" --out "$dir" >"$dir/probe.log" 2>&1 ||
    { echo "fair-slice: latency_probe failed:" >&2; cat "$dir/probe.log" >&2; exit 1; }
  wait "$cyclic_pid"
  kill "$stress_pid" 2>/dev/null; wait "$stress_pid" 2>/dev/null; stress_pid=""
  local p50 p99 p999 pmax plate c50 c99 c999 cmax clate exec_us got_ns
  read -r p50 p99 p999 pmax plate < <("$stats" csv "$dir/probe_wake.csv" wake_latency_ns)
  read -r c50 c99 c999 cmax clate < <("$stats" hist "$dir/hist")
  exec_us="$(python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["exec_ns"]["p50"] / 1000))' "$dir/probe_summary.json")"
  got_ns="$(json_value "$dir/probe_summary.json" fair_slice_ns)"
  echo "| write + $spin_us µs ($exec_us µs) | $([[ "$slice_ns" == 0 ]] && echo "kernel's" || echo "$((slice_ns / 1000)) µs") ($((got_ns / 1000)) µs) | $p50 / $p99 / $p999 / $pmax | **$plate %** | $c50 / $c99 / $c999 / $cmax | $clate % |"
}

echo "fair-slice: $(nproc) CPUs, $(uname -sr), $rate_hz Hz, $seconds s per row, $repeats repeats" >&2
table="| loop body: DDS write + spin (exec p50) | slice asked (obtained) | loop p50 / p99 / p99.9 / max [µs] | loop wake-ups > 1 ms | cyclictest p50 / p99 / p99.9 / max [µs] | cyclictest > 1 ms |
|---|---|---|---|---|---|"
domain=190
for ((r = 1; r <= repeats; r++)); do
  for config in "0 0" "0 100000" "35 0" "35 100000"; do
    echo "fair-slice: repeat $r, spin/slice $config" >&2
    table+="
$(row $config "$domain")" || exit 1
    domain=$((domain + 1))
  done
done
echo "Machine: $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')), $(uname -srm), $(date -u +%F). SCHED_OTHER, $rate_hz Hz, $seconds s per row, under stress-ng --cpu 2 --vm 1 --io 1; every loop and cyclictest with 1 ns timer slack.

$table"
