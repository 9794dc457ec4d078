#!/usr/bin/env bash
# deploy/bench/rig-hosts.sh — the rig across namespaced hosts next to baselines measured in the
# same run, as Markdown tables (deploy/rigs/README.md, "Benchmarks"):
#   1. round trip and rate: a bare Fast DDS ping-pong between two namespaced hosts (the rig's
#      payload, the rig's participant profiles) against the rig's lockstep loop between the
#      same two hosts (plant → controller → plant), 20 000 round trips each (the rig: the
#      paper's 200 s at 100 Hz); targets p50 ≤ 1.3×, rate ≥ 0.75×;
#   2. time from launch to a closed loop across three hosts, through the discovery server and
#      with static peers: `deploy/hil run` started → plant_sim logs "controller matched" (its
#      first step follows at once in lockstep); target ≤ 2 s. Median of --repeat runs.
# Root (namespaces). Nothing else should run meanwhile.
#
#   deploy/bench/rig-hosts.sh [--repeat N] [--build-dir DIR] [--out FILE]      [defaults: 5]
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
repeat=5 build_dir="$REPO/build/default/bin" out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeat) repeat="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "rig-hosts: unknown option '$1'" >&2; exit 1 ;;
  esac
done
for exe in plant_sim controller adcs_dds_pingpong; do
  [[ -x "$build_dir/$exe" ]] || { echo "rig-hosts: $exe not built (pass --build-dir)" >&2; exit 1; }
done
rigpy="$REPO/deploy/rigs/rig.py"
work="$(mktemp -d /tmp/rig-hosts.XXXXXX)"
# Two hosts for the round trip (the server on the plant's), three for the launch times.
cat >"$work/two.yaml" <<'EOF'
name: bench_two
network: {subnet: 10.77.70.0/24}
hosts:
  sim:    {address: 10.77.70.11, namespace: adcs-b2-sim}
  flight: {address: 10.77.70.12, namespace: adcs-b2-flight}
discovery: {servers: [{host: sim, port: 11811}]}
place: {plant_sim: sim, controller: flight}
EOF
cleanup() { python3 "$rigpy" down "$work/two.yaml" >/dev/null 2>&1; rm -rf "$work"; }
trap cleanup EXIT
trap 'exit 130' INT TERM
pct() { python3 -c 'import json,sys
d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d=d[k]
print(d)' "$1" "$2"; }
us() { python3 -c "print(f'{float(\"$1\") / 1000:.0f}')"; }
ratio() { python3 -c "import sys; a,b=float(sys.argv[1]),float(sys.argv[2]); print(f'{a/b:.2f}' if b>0 else 'n/a')" "$1" "$2"; }

# ---- 1. Bare ping-pong between the two hosts, then the rig's lockstep loop between them.
echo "rig-hosts: bare Fast DDS ping-pong across two namespaced hosts" >&2
python3 "$rigpy" up "$work/two.yaml" --owner $$ >&2 || exit 1
python3 "$rigpy" qos "$work/two.yaml" "$REPO/deploy/qos/adcs_qos.xml" "$work/qos.xml" || exit 1
ip netns exec adcs-b2-sim fast-discovery-server -i 0 -l 10.77.70.11 -p 11811 >/dev/null 2>&1 &
server=$!
ip netns exec adcs-b2-flight "$build_dir/adcs_dds_pingpong" --role pong --qos "$work/qos.xml" \
  --transport adcs_rig_controller >/dev/null 2>&1 &
pong=$!
ip netns exec adcs-b2-sim "$build_dir/adcs_dds_pingpong" --role ping --qos "$work/qos.xml" \
  --transport adcs_rig_plant_sim --count 20000 >"$work/pp.json" 2>"$work/pp.err" ||
  { echo "rig-hosts: ping failed:" >&2; cat "$work/pp.err" >&2; exit 1; }
kill "$pong" "$server" 2>/dev/null; wait "$pong" "$server" 2>/dev/null
python3 "$rigpy" down "$work/two.yaml"
echo "rig-hosts: the rig in lockstep across the same two hosts" >&2
"$REPO/deploy/hil" run --rig "$work/two.yaml" --clock lockstep --duration 200 --csv-every 1 \
  --build-dir "$build_dir" --out "$work/runs" >"$work/hil.out" 2>&1 ||
  { echo "rig-hosts: hil failed:" >&2; cat "$work/hil.out" >&2; exit 1; }
run="$(sed -n 's/^hil: run folder: //p' "$work/hil.out" | tail -1)"
p50="$(pct "$work/pp.json" round_trip_ns.p50)" p99="$(pct "$work/pp.json" round_trip_ns.p99)"
prate="$(pct "$work/pp.json" rate_per_s)"
l50="$(pct "$run/plant_stats.json" loop_round_trip_ns.p50)"
l99="$(pct "$run/plant_stats.json" loop_round_trip_ns.p99)"
lrate="$(pct "$run/plant_stats.json" control_steps_per_s)"
rt_table="| path, two namespaced hosts | p50 / p99 [µs] | rate [1/s] | p50 ratio (target ≤ 1.3) | rate ratio (target ≥ 0.75) |
|---|---|---|---|---|
| bare Fast DDS ping-pong (the rig's payload and profiles) | $(us "$p50") / $(us "$p99") | $(printf %.0f "$prate") | 1.00 | 1.00 |
| rig lockstep, plant → controller → plant | $(us "$l50") / $(us "$l99") | $(printf %.0f "$lrate") | $(ratio "$l50" "$p50") | $(ratio "$lrate" "$prate") |"

# ---- 2. Launch → closed loop across three hosts.
launch_table="| discovery | launch → loop closed [s], median of $repeat (min–max) | target |
|---|---|---|"
# Both plain: the static rig is secure by default across hosts, and the cost of security is
# deploy/security/bench.sh's; here its copy says security: off.
sed 's/^# DDS Security on .*//' "$REPO/deploy/rigs/three_hosts_static.yaml" >"$work/three_hosts_static.yaml"
echo "security: off" >>"$work/three_hosts_static.yaml"
for rig in three_hosts three_hosts_static; do
  echo "rig-hosts: launch to closed loop, $rig ($repeat runs)" >&2
  rig_file="$REPO/deploy/rigs/$rig.yaml"
  [[ $rig == three_hosts_static ]] && rig_file="$work/three_hosts_static.yaml"
  times=()
  for ((i = 1; i <= repeat; i++)); do
    t0=$EPOCHREALTIME
    "$REPO/deploy/hil" run --rig "$rig_file" --clock lockstep --duration 1 \
      --build-dir "$build_dir" --out "$work/launch" >"$work/l.out" 2>&1 ||
      { echo "rig-hosts: hil failed:" >&2; cat "$work/l.out" >&2; exit 1; }
    run="$(sed -n 's/^hil: run folder: //p' "$work/l.out" | tail -1)"
    # plant_sim's log: "[2026-12-21 20:03:22.594] [info] plant_sim: controller matched"
    times+=("$(python3 - "$run/plant_sim.log" "$t0" <<'PY'
import datetime, sys
for line in open(sys.argv[1]):
    if "controller matched" in line:
        t = datetime.datetime.strptime(line[1:24], "%Y-%m-%d %H:%M:%S.%f").timestamp()
        print(f"{t - float(sys.argv[2]):.2f}")
        break
PY
)")
  done
  summary="$(printf '%s\n' "${times[@]}" | sort -n | awk '{v[NR]=$1} END {printf "%.2f (%.2f–%.2f)", v[int((NR+1)/2)], v[1], v[NR]}')"
  launch_table+="
| $([[ $rig == three_hosts ]] && echo "discovery server (three_hosts.yaml)" || echo "static peers (three_hosts_static.yaml, security off)") | $summary | ≤ 2 s |"
done

report="Printed by \`deploy/bench/rig-hosts.sh --repeat $repeat\` at commit $(git -C "$REPO" rev-parse --short HEAD)$(git -C "$REPO" status --porcelain --untracked-files=no | grep -q . && echo ' (with uncommitted changes)').

Machine: $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')), $(uname -sr), $(date -u +%F).

### Round trip between two namespaced hosts (UDPv4 over veth and a bridge)
$rt_table

### Launch to a closed loop across three namespaced hosts
$launch_table

The lockstep step rate under a link delay: deploy/bench/link-delay.sh."
echo "$report"
[[ -n "$out" ]] && echo "$report" >"$out"
exit 0
