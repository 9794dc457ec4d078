#!/usr/bin/env bash
# Bridge latency benchmark: wheel_emulator + wheel_bridge on vcan0, torque commands from
# pattern_publisher over Fast DDS, for N seconds at R Hz. Prints the two latencies the bridge
# measures on every cycle (see wheel_bridge/node/bridge_node.h):
#   command -> frame : command sample received (listener) -> its CAN frames written [CLOCK_MONOTONIC]
#   frame -> sample  : WheelMotion kernel rx stamp (SO_TIMESTAMPNS) -> telemetry sample written
# with p50/p99/p99.9/max, the loop's wake-up latency, and the CAN bus load at that rate.
# Runs through deploy/vcan/with-vcan.sh: on a host without vcan it runs inside user-mode Linux,
# where the numbers are NOT meaningful (functional only); the table says which.
#
# Usage: deploy/can/bridge_latency.sh [--build-dir build/default] [--seconds 10] [--rate-hz 1000]
#                                     [--priority 80] [--domain 150]
set -euo pipefail

readonly ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$ROOT/build/default"
seconds=10
rate=1000
priority=80
domain=150
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="$(realpath "$2")"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --rate-hz) rate="$2"; shift 2 ;;
    --priority) priority="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "bridge_latency.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
for exe in bin/wheel_bridge bin/wheel_emulator bin/pattern_publisher \
           bin/wheel_codec_bench; do
  [[ -x "$build/$exe" ]] || { echo "bridge_latency.sh: missing $build/$exe (build the targets wheel_bridge wheel_emulator pattern_publisher wheel_codec_bench)" >&2; exit 2; }
done

if [[ -z "${ADCS_BRIDGE_LATENCY_INNER:-}" ]]; then
  exec "$ROOT/deploy/vcan/with-vcan.sh" env ADCS_BRIDGE_LATENCY_INNER=1 "$0" --build-dir "$build" \
    --seconds "$seconds" --rate-hz "$rate" --priority "$priority" --domain "$domain"
fi

where="host vcan0"
if grep -qi 'user mode linux\|model name.*UML' /proc/cpuinfo 2>/dev/null; then
  where="user-mode Linux guest (timing NOT meaningful, functional only)"
fi

tmp="$(mktemp -d /tmp/adcs-bridge-latency.XXXXXX)"
"$build/bin/wheel_emulator" --config "$ROOT/deploy/wheels/emulator.yaml" \
  --interface vcan0 --priority "$priority" > "$tmp/emulator.log" 2>&1 &
emulator=$!
trap 'kill $emulator 2>/dev/null || true' EXIT
"$build/bin/wheel_bridge" --interface vcan0 --rate-hz "$rate" --domain "$domain" \
  --priority "$priority" --duration "$((seconds + 3))" --stats "$tmp/bridge.json" \
  --qos "$ROOT/deploy/qos/adcs_qos.xml" > "$tmp/bridge.log" 2>&1 &
bridge=$!
sleep 1  # discovery between the publisher and the bridge
"$build/bin/pattern_publisher" --qos "$ROOT/deploy/qos/adcs_qos.xml" --domain "$domain" \
  --rate-hz "$rate" --seconds "$seconds" --with-commands > "$tmp/publisher.log" 2>&1 \
  || { echo "bridge_latency.sh: pattern_publisher failed:" >&2; cat "$tmp/publisher.log" >&2; exit 1; }
wait "$bridge" || { echo "bridge_latency.sh: wheel_bridge failed:" >&2; cat "$tmp/bridge.log" >&2; exit 1; }

echo "# wheel_bridge latency, $rate Hz, $seconds s, 3 wheels, on $where"
python3 - "$tmp/bridge.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
lat = j["latency_ns"]
t = j.get("timing", {})
print(f"# sched {j['sched']}, cycles {j['cycles']}, commands {j['commands_accepted']}, "
      f"rejected frames {sum(j['rejected_frames'].values())}, watchdog trips {j['watchdog']['trips']}")
print("# quantity               count      p50_us    p99_us  p99.9_us    max_us")
def row(name, d):
    print(f"{name:<22} {d['count']:>7} {d['p50']/1e3:>11.1f} {d['p99']/1e3:>9.1f} "
          f"{d['p999']/1e3:>9.1f} {d['max']/1e3:>9.1f}")
row("command->frame", lat["command_to_frame"])
row("frame->sample", lat["frame_to_sample"])
if "wake_latency_ns" in t:
    w = t["wake_latency_ns"]
    print(f"{'loop wake-up':<22} {t.get('cycles', 0):>7} {w['p50']/1e3:>11.1f} {w['p99']/1e3:>9.1f} "
          f"{w['p999']/1e3:>9.1f} {w['max']/1e3:>9.1f}")
PY
"$build/bin/wheel_codec_bench" --benchmark_filter=NONE 2>/dev/null | grep '^#\|^ '
echo "# logs and stats: $tmp"
