#!/usr/bin/env bash
# deploy/bench/rig-bench.sh — the rig's timing next to baselines measured in the same run on
# the same machine, printed as Markdown tables (see deploy/RIG.md, "Benchmarks").
#
#   deploy/bench/rig-bench.sh [--long] [--seconds N] [--build-dir DIR] [--out FILE]
#
# Default run ≈ 2–3 minutes: 4 s per wake-up-latency row, the 1 kHz 200 s lockstep case
# extrapolated from 20 s. --long: 30 s per row and the full 200 s case at both rates.
# Needs: plant_sim, controller, adcs_dds_pingpong, adcs_udp_pingpong built; cyclictest
# (rt-tests) and stress-ng. Run as root for SCHED_FIFO.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds=4 long="" build_dir="" out=""
phase_us=500  # the controller's wake-up phase after the plant's sensor instants (its default)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --long) long=1; seconds=30; shift ;;
    --seconds) seconds="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "rig-bench: unknown option '$1'" >&2; exit 1 ;;
  esac
done
if [[ -z "$build_dir" ]]; then
  build_dir="$(ls -td "$REPO"/build/*/bin 2>/dev/null | while read -r d; do
    [[ -x "$d/plant_sim" && -x "$d/controller" && -x "$d/adcs_dds_pingpong" ]] && { echo "$d"; break; }; done)"
fi
for exe in plant_sim controller adcs_dds_pingpong adcs_udp_pingpong; do
  [[ -x "$build_dir/$exe" ]] || { echo "rig-bench: $exe not built (pass --build-dir)" >&2; exit 1; }
done
command -v cyclictest >/dev/null || { echo "rig-bench: cyclictest missing (apt install rt-tests)" >&2; exit 1; }
command -v stress-ng >/dev/null || { echo "rig-bench: stress-ng missing (apt install stress-ng)" >&2; exit 1; }

work="$(mktemp -d /tmp/rig-bench.XXXXXX)"
domain=150
stress_pid=""
cleanup() { [[ -n "$stress_pid" ]] && kill "$stress_pid" 2>/dev/null; wait 2>/dev/null; }
trap cleanup EXIT
trap 'cleanup; exit 130' INT TERM

hil() { "$REPO/deploy/hil" run --build-dir "$build_dir" --out "$work/runs" --domain "$domain" "$@" \
          >"$work/hil.out" 2>&1 || { echo "rig-bench: hil failed:" >&2; cat "$work/hil.out" >&2; exit 1; }
        domain=$((domain + 1)); sed -n 's/^hil: run folder: //p' "$work/hil.out" | tail -1; }

# Percentiles [µs] from a JSON file's path (e.g. timing.wake_latency_ns).
json_percentiles() {
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."):
    d = d[k]
print(" ".join(f"{d[k] / 1000:.0f}" for k in ("p50", "p99", "p999", "max")))
PY
}
json_value() { python3 -c 'import json,sys
d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d=d[k]
print(d)' "$1" "$2"; }
ratio() { python3 -c "import sys; a,b=float(sys.argv[1]),float(sys.argv[2]); print(f'{a/b:.2f}' if b>0 else 'n/a')" "$1" "$2"; }

start_stress() { stress-ng --cpu 2 --vm 1 --vm-bytes 128M --io 1 --timeout 600 >/dev/null 2>&1 & stress_pid=$!; sleep 1; }
stop_stress() { kill "$stress_pid" 2>/dev/null; wait "$stress_pid" 2>/dev/null; stress_pid=""; sleep 1; }

kernel="$(uname -srm)"; cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
echo "rig-bench: $(nproc) CPUs ($cpu), $kernel, ${seconds} s per latency row; work dir $work" >&2

# ---- 1. Wake-up latency: controller loop vs cyclictest, same period, priority, timer slack and
# (SCHED_OTHER) slice.
lat_table="| Rate | Policy | Load | cyclictest p50 / p99 / p99.9 / max [µs] | controller loop p50 / p99 / p99.9 / max [µs] | p99 ratio (target ≤ 1.2) |
|---|---|---|---|---|---|"
for rate in 100 1000; do
  interval_us=$((1000000 / rate))
  for policy in fifo other; do
    for load in idle stress-ng; do
      [[ "$load" == stress-ng ]] && start_stress
      if [[ "$policy" == fifo ]]; then prio=80; plant_prio=70; cpol=(--policy=fifo -p 80); else prio=0; plant_prio=0; cpol=(--policy=other); fi
      echo "rig-bench: latency $rate Hz $policy $load" >&2
      # cyclictest runs alongside the rig (same moments, same load), a little longer than the
      # controller's loop so that it covers the whole of it.
      # --secaligned: its wake-ups on the controller's grid (whole second + phase + k·period),
      # so both sit at one phase to the VM's own periodic stalls (see deploy/RIG.md).
      cyclictest -q -m -D "$((seconds + 3))" -i "$interval_us" "${cpol[@]}" -h 50000 \
        --secaligned="$phase_us" --histfile="$work/hist" >/dev/null 2>&1 & cyclic_pid=$!
      "$REPO/deploy/bench/match_loop_thread.py" "$cyclic_pid" "$policy"
      run="$(hil --clock realtime --rate-hz "$rate" --duration "$seconds" --priority "$prio" --plant-priority "$plant_prio" --phase-us "$phase_us")" || exit 1
      wait "$cyclic_pid"
      read -r c50 c99 c999 cmax _ < <("$REPO/deploy/bench/latency_stats.py" hist "$work/hist")
      read -r r50 r99 r999 rmax < <(json_percentiles "$run/controller_stats.json" timing.wake_latency_ns)
      got="$(json_value "$run/controller_stats.json" sched)"
      [[ "$load" == stress-ng ]] && stop_stress
      lat_table+="
| $rate Hz | ${got% *} | $load | $c50 / $c99 / $c999 / $cmax | $r50 / $r99 / $r999 / $rmax | $(ratio "$r99" "$c99") |"
    done
  done
done

# ---- 2. Loop round trip (lockstep) vs bare Fast DDS ping-pong vs raw UDP.
rt_table="| Path | p50 / p99 / p99.9 / max [µs] | rate [1/s] | p50 ratio to bare DDS (target ≤ 1.3) |
|---|---|---|---|"
tp_table="| Transport | rig lockstep steps/s | bare DDS ping-pong rate [1/s] | ratio (target ≥ 0.75) |
|---|---|---|---|"
for transport in adcs_udp_loopback adcs_shm; do
  echo "rig-bench: round trip $transport" >&2
  "$build_dir/adcs_dds_pingpong" --role pong --domain "$domain" --transport "$transport" >/dev/null 2>&1 & pong=$!
  "$build_dir/adcs_dds_pingpong" --role ping --domain "$domain" --transport "$transport" --count 2000 >"$work/pp.json" 2>"$work/pp.err"
  kill "$pong" 2>/dev/null; wait "$pong" 2>/dev/null; domain=$((domain + 1))
  read -r p50 p99 p999 pmax < <(json_percentiles "$work/pp.json" round_trip_ns)
  prate="$(json_value "$work/pp.json" rate_per_s)"
  run="$(hil --clock lockstep --rate-hz 100 --duration 20 --transport "$transport" --csv-every 1)" || exit 1
  read -r l50 l99 l999 lmax < <(json_percentiles "$run/plant_stats.json" loop_round_trip_ns)
  lrate="$(json_value "$run/plant_stats.json" control_steps_per_s)"
  rt_table+="
| bare Fast DDS ping-pong, $transport | $p50 / $p99 / $p999 / $pmax | $(printf %.0f "$prate") | 1.00 |
| rig lockstep (plant → controller → plant), $transport | $l50 / $l99 / $l999 / $lmax | $(printf %.0f "$lrate") | $(ratio "$l50" "$p50") |"
  tp_table+="
| $transport | $(printf %.0f "$lrate") | $(printf %.0f "$prate") | $(ratio "$lrate" "$prate") |"
done
"$build_dir/adcs_udp_pingpong" --role pong >/dev/null 2>&1 & upong=$!
sleep 0.2
"$build_dir/adcs_udp_pingpong" --role ping --count 2000 >"$work/udp.json"
kill "$upong" 2>/dev/null; wait "$upong" 2>/dev/null
read -r u50 u99 u999 umax < <(json_percentiles "$work/udp.json" round_trip_ns)
rt_table+="
| raw UDP ping-pong (100 B, loopback) | $u50 / $u99 / $u999 / $umax | $(printf %.0f "$(json_value "$work/udp.json" rate_per_s)") | — |"

# ---- 3. The 200 s paper case in lockstep (default transport).
case_table="| Control rate | control steps | wall time [s] | how |
|---|---|---|---|"
for rate in 100 1000; do
  if [[ -n "$long" || "$rate" == 100 ]]; then dur=200; how=measured; else dur=20; how="extrapolated ×10 from 20 s"; fi
  echo "rig-bench: 200 s case, $rate Hz ($how)" >&2
  run="$(hil --clock lockstep --rate-hz "$rate" --duration "$dur" --csv-every 1)" || exit 1
  wall="$(json_value "$run/plant_stats.json" wall_time_s)"
  [[ "$dur" != 200 ]] && wall="$(python3 -c "print(float('$wall') * 200 / $dur)")"
  case_table+="
| $rate Hz | $((200 * rate)) | $(printf %.1f "$wall") | $how |"
done

report="Machine: $(nproc) CPUs ($cpu), $kernel, $(date -u +%F). Latency rows: ${seconds} s each.

### Wake-up latency (woke − intended wake-up, as cyclictest)
$lat_table

### Loop round trip (attitude stamped at the plant → torque command received back at the plant)
$rt_table

### Lockstep throughput
$tp_table

### The 200 s paper case in lockstep (adcs_udp_loopback)
$case_table"
echo "$report"
[[ -n "$out" ]] && echo "$report" >"$out"
rm -rf "$work"
