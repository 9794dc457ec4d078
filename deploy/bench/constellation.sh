#!/usr/bin/env bash
# deploy/bench/constellation.sh — N satellites in one rig (issue #15's benchmark), printed as
# Markdown tables (see deploy/RIG.md, "Many satellites").
#
#   deploy/bench/constellation.sh [--satellites 1,2,4,8,16,32,64] [--seconds 60]
#       [--lockstep-satellites 1,2,4,8] [--lockstep-duration S] [--domain 212]
#       [--discovery-timeout 30] [--discovery simple|server|static] [--build-dir DIR] [--out FILE]
#
# Realtime at 100 Hz, --seconds per N (deploy/hil run --satellites N): deadline misses, fail-safes,
# the controllers' wake-up latency next to cyclictest run alongside, CPU % and RSS of every
# plant_sim and controller, launch to all loops closed; the knee. Lockstep: aggregate simulated
# seconds per wall second against N, and the speed-up over N = 1 run N times. A run that fails
# or times out (realtime: after --seconds + 7 min) is a row with the launcher's reason. Default
# ≈ 20 minutes on 2 CPUs (N = 32 and 64 take minutes to launch). --discovery: simple (default:
# one host, Fast DDS's simple discovery), or a two-host namespaced rig (namespaces adcs-cb-sim,
# adcs-cb-flight, subnet 10.77.95.0/24; plants on sim, controllers on flight, security off) whose
# discovery is a Fast DDS discovery server on sim (server) or static peers (static: simple
# discovery to the hosts' unicast addresses), deploy/hil run --rig. Run as root
# (SCHED_FIFO); for figures to keep, hold the build lock: flock /tmp/adcs-build.lock ...
# Needs plant_sim and controller built, cyclictest (rt-tests). Uses domains D and D + 2 in turn
# (D + 1 and D + 3 kept free: above ~60 satellites participant ids reach the next domain's ports).
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="$REPO/deploy/bench"
satellites=1,2,4,8,16,32,64 seconds=60 lockstep_satellites=1,2,4,8 lockstep_duration=""
domain_base=212 discovery_timeout=30 discovery=simple build_dir="" out=""
rate_hz=100 priority=80 phase_us=500 csv_every=0.01  # priority, phase: deploy/hil's defaults
args=("$@")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --satellites) satellites="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --lockstep-satellites) lockstep_satellites="$2"; shift 2 ;;
    --lockstep-duration) lockstep_duration="$2"; shift 2 ;;
    --domain) domain_base="$2"; shift 2 ;;
    --discovery-timeout) discovery_timeout="$2"; shift 2 ;;
    --discovery) discovery="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "constellation: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ "$(id -u)" == 0 ]] || { echo "constellation: run as root (SCHED_FIFO for the loops and cyclictest)" >&2; exit 1; }
[[ -z "$build_dir" ]] && build_dir="$REPO/build/default/bin"
for exe in plant_sim controller; do
  [[ -x "$build_dir/$exe" ]] || { echo "constellation: $exe not built in $build_dir (pass --build-dir)" >&2; exit 1; }
done
command -v cyclictest >/dev/null || { echo "constellation: cyclictest missing (apt install rt-tests)" >&2; exit 1; }
source "$BENCH/results_header.sh"

work="$(mktemp -d /tmp/constellation.XXXXXX)"
runs=0
bg_pids=()
cleanup() { local p; for p in "${bg_pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
trap 'cleanup; exit 130' INT TERM
# --discovery server|static: every run on a two-host rig of that discovery (deploy/rigs/README.md).
rig_opts=() transport_note=adcs_udp_loopback discovery_note="simple (one host)"
case "$discovery" in
  simple) ;;
  server|static)
    disc="{mode: static}"
    [[ "$discovery" == server ]] && disc="{mode: server, servers: [{host: sim, port: 11811}]}"
    cat >"$work/rig.yaml" <<YAML
name: cons_bench
network: {subnet: 10.77.95.0/24}
hosts:
  sim:    {address: 10.77.95.11, interface: eth0, namespace: adcs-cb-sim}
  flight: {address: 10.77.95.12, interface: eth0, namespace: adcs-cb-flight}
discovery: $disc
security: off
place: {plant_sim: sim, controller: flight, monitor: sim}
YAML
    rig_opts=(--rig "$work/rig.yaml") transport_note="the rig's UDP profiles"
    discovery_note="$discovery, on a two-host rig (plants on sim, controllers on flight, their namespaces linked by veth; deploy/hil run --rig): discovery: $disc" ;;
  *) echo "constellation: --discovery '$discovery': simple, server or static" >&2; exit 1 ;;
esac
next_domain() { domain=$((domain_base + 2 * (runs % 2))); runs=$((runs + 1)); }

# The launcher's reason for a failed run (its FAILED line, else its last line), one table cell.
reason_of() {  # HIL_OUTPUT RC LIMIT_S
  local why
  if [[ "$2" == 124 || "$2" == 137 ]]; then why="timed out: the benchmark stopped the launcher after $3 s"
  else why="$(grep -m1 '^hil: FAILED' "$1" || grep '^hil: ' "$1" | grep -v '^hil: run folder' | tail -1)"
       [[ -z "$why" ]] && why="$(tail -1 "$1")"; why="${why#hil: }"; fi
  why="${why//|/\\|}"; why="${why//$work\//}"
  echo "${why:0:300}"
}
json_set() {  # FILE KEY=VALUE...: adds the keys (values as JSON, else as strings) to FILE's object
  python3 - "$@" <<'PY'
import json, sys
path = sys.argv[1]
try:
    d = json.load(open(path))
except (OSError, ValueError):
    d = {}
for kv in sys.argv[2:]:
    k, v = kv.split("=", 1)
    try:
        d[k] = json.loads(v)
    except ValueError:
        d[k] = v
json.dump(d, open(path, "w"))
PY
}

command_line="deploy/bench/constellation.sh${args[*]:+ ${args[*]}}"
header="$(results_header "Many satellites in one rig (deploy/bench/constellation.sh)" "$command_line")"  # load: now
kernel="$(uname -srm)"
echo "constellation: $(nproc) CPUs, $kernel; realtime N = $satellites, ${seconds} s each; lockstep N = $lockstep_satellites; work dir $work" >&2

# ---- 1. Realtime: N pairs at 100 Hz, cyclictest alongside, every process sampled.
for n in ${satellites//,/ }; do
  next_domain
  hil_out="$work/hil-rt-$n.out"
  echo "constellation: realtime N = $n (domain $domain)" >&2
  launch_s=$EPOCHREALTIME
  # The limit: the run, and a launch of up to 7 minutes (N = 64 on 2 CPUs took minutes).
  limit_s=$((seconds + 420))
  timeout -k 30 "$limit_s" "$REPO/deploy/hil" run --build-dir "$build_dir" "${rig_opts[@]}" \
    --out "$work/runs" --domain "$domain" --satellites "$n" --layout pairs --clock realtime --rate-hz "$rate_hz" \
    --duration "$seconds" --priority "$priority" --phase-us "$phase_us" --csv-every "$csv_every" \
    --discovery-timeout "$discovery_timeout" >"$hil_out" 2>&1 &
  hil_pid=$!; bg_pids=("$hil_pid")
  # cyclictest: the controllers' policy, priority, period and phase (their wake-ups on the same
  # grid: whole second + phase + k·period), one thread, from launch for --seconds.
  cyclictest -q -m -D "$seconds" -i $((1000000 / rate_hz)) --policy=fifo -p "$priority" -h 50000 \
    --secaligned="$phase_us" --histfile="$work/hist-$n" >/dev/null 2>&1 & cyclic_pid=$!
  bg_pids+=("$cyclic_pid")
  "$BENCH/match_loop_thread.py" "$cyclic_pid" fifo
  run=""
  for ((i = 0; i < 600; i++)); do  # the launcher names its run folder before it starts anything
    run="$(sed -n 's/^hil: run folder: //p' "$hil_out" | head -1)"
    [[ -n "$run" ]] && break
    kill -0 "$hil_pid" 2>/dev/null || break
    sleep 0.1
  done
  sampler_pid=""
  if [[ -n "$run" ]]; then
    "$BENCH/constellation_stats.py" sample "$run" "$(( seconds >= 30 ? 10 : 2 ))" "$work/samples-$n.json" "$hil_pid" &
    sampler_pid=$!; bg_pids+=("$sampler_pid")
  fi
  wait "$hil_pid"; rc=$?
  wait "$cyclic_pid"
  [[ -n "$sampler_pid" ]] && wait "$sampler_pid"
  bg_pids=()
  result=completed reason=""
  if [[ "$rc" != 0 ]]; then result="failed (exit $rc)"; reason="$(reason_of "$hil_out" "$rc" "$limit_s")"; fi
  "$BENCH/constellation_stats.py" realtime "${run:-/nonexistent}" "$n" "$rate_hz" "$seconds" "$launch_s" \
    "$work/samples-$n.json" >"$work/rt-$n.json"
  read -r _ c99 _ cmax _ < <("$BENCH/latency_stats.py" hist "$work/hist-$n" 2>/dev/null || echo "null null null null null")
  json_set "$work/rt-$n.json" n="$n" result="$result" reason="$reason" rate_hz="$rate_hz" seconds="$seconds" \
    cyclic_p99="${c99:-null}" cyclic_max="${cmax:-null}"
  [[ -n "$reason" ]] && echo "constellation: N = $n: $reason" >&2
  [[ -n "$run" ]] && rm -rf "$run"  # up to 64 trajectories; the figures are in rt-N.json
done

# ---- 2. Lockstep: N pairs, the whole run's wall time against N = 1's, measured here.
duration="$lockstep_duration"
[[ -z "$duration" ]] && duration="$(sed -n 's/^duration_s: *//p' "$REPO/deploy/scenarios/nominal.yaml")"
for n in ${lockstep_satellites//,/ }; do
  next_domain
  hil_out="$work/hil-ls-$n.out"
  echo "constellation: lockstep N = $n (domain $domain, $duration s)" >&2
  t0=$EPOCHREALTIME
  limit_s=$((n * 60 + 3 * discovery_timeout + 120))
  timeout -k 30 "$limit_s" "$REPO/deploy/hil" run --build-dir "$build_dir" "${rig_opts[@]}" \
    --out "$work/runs" --domain "$domain" --satellites "$n" --layout pairs --clock lockstep --rate-hz "$rate_hz" \
    --duration "$duration" --discovery-timeout "$discovery_timeout" >"$hil_out" 2>&1
  rc=$?
  wall="$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN{printf "%.3f", b - a}')"
  result=completed reason=""
  if [[ "$rc" != 0 ]]; then result="failed (exit $rc)"; reason="$(reason_of "$hil_out" "$rc" "$limit_s")"; fi
  json_set "$work/ls-$n.json" n="$n" result="$result" reason="$reason" rate_hz="$rate_hz" \
    duration_s="$duration" wall_s="$wall"
  run="$(sed -n 's/^hil: run folder: //p' "$hil_out" | head -1)"
  [[ -n "$run" ]] && rm -rf "$run"
done

# ---- 3. The report.
report="$header
$(results_build_line "$(cd "$build_dir/.." && pwd)" 2>/dev/null)

How measured:
- Discovery: $discovery_note
- Each N is one \`deploy/hil run --satellites N\` (default scenario nominal.yaml, pd_smc, $transport_note,
  controllers SCHED_FIFO $priority, plants SCHED_FIFO 70, --phase-us $phase_us, --discovery-timeout $discovery_timeout,
  --csv-every $csv_every); realtime runs --duration $seconds.
- Deadline misses: the plant's \`command_deadline_misses\` and the controller's (DDS deadlines, 50 ms, of the
  satellite's own instance; other satellites' instances count as \`foreign\`, left out). A controller runs on after
  its own plant ended until every plant has (the launcher stops them together), and its deadlines fire then: \"in
  the loop\" counts its SAFE MODE log lines stamped before its plant's loop ended (the plant's loop start + its
  simulated time + 40 ms) and the deadline misses the last of them names (a lower bound: misses inside an open
  episode are not logged); \"all\" is the stats' \`deadline_misses\` / \`safe_mode_episodes\`. Zero torque: the
  plant's \`zero_torque_episodes\` and \`zero_torque_steps\` × its step. Sample age: the controller's
  \`sample_age_ns\` p99 (sensor stamp to its use in the law). The knee needs every loop closed, the run completed
  and no deadline miss, the plants' and the controllers' in the loop.
- Wake-up latency: the controllers' \`timing.wake_latency_ns\`, p99 and max of each, median and max over
  satellites; cyclictest -i $((1000000 / rate_hz)) --policy=fifo -p $priority (one thread, timer slack 1 ns,
  --secaligned=$phase_us: the controllers' grid) from the launch for --seconds.
- CPU % and RSS: /proc/PID/stat (utime + stime over the wall time between samples; 100 % = one CPU) and
  VmRSS of every plant_sim_K and controller_K pid, every $(( seconds >= 30 ? 10 : 2 )) s of the run; per process the median,
  then the median over processes and the total (the sum of the 2N medians; the machine has $(nproc) CPUs = $(( 100 * $(nproc) )) %).
- Launch to loop closed, satellite K: from the benchmark's clock just before it starts deploy/hil to the wall time of
  plant K's first command: its \"loop thread\" log line (its realtime loop starts there) plus the simulated time of
  the first trajectory row with a nonzero commanded torque (resolution: $csv_every s rows, 1 ms log stamps).
- Lockstep: the scenario's ${duration} s per satellite; wall time of the whole deploy/hil run (launch, discovery,
  the steps, the summary); the N cases one after another = N × the N = 1 row's wall time, measured in this run.

$("$BENCH/constellation_stats.py" tables "$work")"
echo "$report"
[[ -n "$out" ]] && echo "$report" >"$out"
rm -rf "$work"
