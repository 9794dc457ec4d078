#!/usr/bin/env bash
# deploy/bench/stall-phase.sh — does a loop's phase set its p99 under load? Runs three
# latency_probes (common/rt's CyclicLoop, SCHED_FIFO 80, 100 Hz) at once, waking 0.5, 3.7 and
# 6.2 ms after each multiple of 10 ms on CLOCK_MONOTONIC, under stress-ng --cpu 2 --vm 1
# --io 1, and prints each one's wake-up latency (see deploy/RIG.md, "The VM's stalls").
#
#   deploy/bench/stall-phase.sh [--seconds N] [--build-dir DIR]      (default 30 s)
#
# On a machine whose stalls come at random, the three rows agree within noise. On this VM,
# whose host stops it for up to 10-15 ms once every 100 ms under load, each phase meets the
# stalls at its own point and the p99s differ by milliseconds. Needs root for SCHED_FIFO.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds=30 build_dir="$REPO/build/default/bin"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "stall-phase: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ -x "$build_dir/latency_probe" ]] || { echo "stall-phase: latency_probe not built in $build_dir" >&2; exit 1; }
command -v stress-ng >/dev/null || { echo "stall-phase: stress-ng missing (deploy/install-deps.sh)" >&2; exit 1; }
work="$(mktemp -d /tmp/stall-phase.XXXXXX)"
stress-ng --cpu 2 --vm 1 --vm-bytes 128M --io 1 --timeout $((seconds + 10)) >/dev/null 2>&1 &
stress_pid=$!
trap 'kill "$stress_pid" 2>/dev/null; wait; rm -rf "$work"' EXIT
sleep 1
phases_us=(500 3700 6200) probes=() domain=205
for phase in "${phases_us[@]}"; do
  "$build_dir/latency_probe" --qos "$REPO/deploy/qos/adcs_qos.xml" --domain "$domain" \
    --priority 80 --rate-hz 100 --seconds "$seconds" --phase-us "$phase" --out "$work/$phase" \
    >"$work/$phase.log" 2>&1 &
  probes+=($!) domain=$((domain + 1))
done
for pid in "${probes[@]}"; do
  wait "$pid" || { echo "stall-phase: a latency_probe failed:" >&2; cat "$work"/*.log >&2; exit 1; }
done
echo "Machine: $(nproc) CPUs, $(uname -srm), $(date -u +%F). Three SCHED_FIFO 80 loops at 100 Hz at once, under stress-ng, $seconds s.

| phase after each multiple of 10 ms | p50 / p99 / p99.9 / max [µs] | wake-ups > 1 ms |
|---|---|---|"
for phase in "${phases_us[@]}"; do
  read -r p50 p99 p999 pmax late < <("$REPO/deploy/bench/latency_stats.py" csv "$work/$phase/probe_wake.csv" wake_latency_ns)
  echo "| $phase µs | $p50 / $p99 / $p999 / $pmax | $late % |"
done
