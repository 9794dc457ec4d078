#!/usr/bin/env bash
# deploy/bench/constellation-layouts.sh — issue #15's two layouts of N satellites side by side,
# printed as one Markdown table (deploy/RIG.md, "Two layouts").
#
#   deploy/bench/constellation-layouts.sh [--satellites 16,24,32,64] [--seconds 30]
#       [--layouts pairs,shared] [--lockstep-satellites 4,16,32] [--lockstep-duration 20]
#       [--domain 225] [--discovery-timeout 30] [--build-dir DIR] [--out FILE]
#
# For each N, realtime at 100 Hz for --seconds:
#   (a) per satellite: deploy/bench/constellation.sh --satellites N (N plant_sim + N controller
#       processes, each satellite in its own partition), no lockstep; its figures are taken from
#       its tables;
#   (b) shared: one plant_sim --satellites N (SCHED_FIFO 70, as under deploy/hil) and one
#       controller --satellites N (SCHED_FIFO 80, --phase-us 500); CPU and RSS sampled from
#       /proc every second.
# Then lockstep (--lockstep-satellites, "" for none): for each N, deploy/hil run --clock lockstep
# --satellites N --layout L for each layout, and one satellite alone, --lockstep-duration s of
# nominal.yaml each: the aggregate simulated seconds per wall second, and the speed-up over
# running the N cases one after another (N times the one satellite's wall time, measured here).
# --layouts names the ones to run (pairs = (a)). Run as root (SCHED_FIFO). Needs plant_sim,
# controller (and cyclictest, for (a)) built. Uses DDS domain D (and D + 2, in (a)); for
# figures to keep, hold the build lock: flock /tmp/adcs-build.lock ...
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="$REPO/deploy/bench"
satellites=16,24,32,64 seconds=30 layouts=pairs,shared lockstep_satellites=4,16,32 lockstep_duration=20 domain=225 discovery_timeout=30 build_dir="" out=""
rate_hz=100
args=("$@")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --satellites) satellites="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --layouts) layouts="$2"; shift 2 ;;
    --lockstep-satellites) lockstep_satellites="$2"; shift 2 ;;
    --lockstep-duration) lockstep_duration="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --discovery-timeout) discovery_timeout="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "constellation-layouts: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ "$(id -u)" == 0 ]] || { echo "constellation-layouts: run as root (SCHED_FIFO)" >&2; exit 1; }
[[ -z "$build_dir" ]] && build_dir="$REPO/build/default/bin"
[[ ",$layouts," =~ ,(pairs|shared), ]] || { echo "constellation-layouts: --layouts: pairs and/or shared" >&2; exit 1; }
runs() { [[ ",$layouts," == *",$1,"* ]]; }
for exe in plant_sim controller; do
  [[ -x "$build_dir/$exe" ]] || { echo "constellation-layouts: $exe not built in $build_dir (pass --build-dir)" >&2; exit 1; }
done
source "$BENCH/results_header.sh"
cd "$REPO" || exit 1  # the processes read deploy/scenarios, deploy/controllers

work="$(mktemp -d /tmp/constellation-layouts.XXXXXX)"
bg_pids=()
cleanup() { local p; for p in "${bg_pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
trap 'cleanup; exit 130' INT TERM

command_line="deploy/bench/constellation-layouts.sh${args[*]:+ ${args[*]}}"
header="$(results_header "Two layouts of N satellites (deploy/bench/constellation-layouts.sh)" "$command_line")"
echo "constellation-layouts: N = $satellites, ${seconds} s each; work dir $work" >&2

# /proc samples of PIDs once a second while the first one lives: "t pid utime+stime[ticks] rss[kB]".
sample_procs() {  # OUT PID...
  local out="$1" p; shift
  while kill -0 "$1" 2>/dev/null; do
    for p in "$@"; do
      [[ -r /proc/$p/stat ]] || continue
      echo "$EPOCHREALTIME $p $(awk '{print $14 + $15}' "/proc/$p/stat" 2>/dev/null) $(awk '/^VmRSS/ {print $2}' "/proc/$p/status" 2>/dev/null)"
    done >>"$out"
    sleep 1
  done
}

for n in ${satellites//,/ }; do
  # ---- (a) one process per satellite and role: constellation.sh's realtime part.
  if runs pairs; then
  echo "constellation-layouts: N = $n, per satellite (constellation.sh)" >&2
  "$BENCH/constellation.sh" --satellites "$n" --seconds "$seconds" --lockstep-satellites "" \
    --domain "$domain" --discovery-timeout "$discovery_timeout" --build-dir "$build_dir" \
    >"$work/per-satellite-$n.md" 2>"$work/per-satellite-$n.err"
  echo "$?" >"$work/per-satellite-$n.rc"
  fi
  runs shared || continue

  # ---- (b) one process per role for all N satellites.
  echo "constellation-layouts: N = $n, shared (one plant, one controller process)" >&2
  common=(--satellites "$n" --satellite 1 --rate-hz "$rate_hz" --domain "$domain" --log-level warn
          --discovery-timeout "$discovery_timeout" --scenario deploy/scenarios/nominal.yaml)
  mkdir -p "$work/shared-$n"
  launch_s=$EPOCHREALTIME
  # The controller runs until stopped (as under deploy/hil).
  "$build_dir/controller" "${common[@]}" --priority 80 --phase-us 500 \
    --stats "$work/shared-$n/controller_stats.json" >"$work/ctl-$n.out" 2>&1 &
  ctl_pid=$!
  "$build_dir/plant_sim" "${common[@]}" --priority 70 --duration "$seconds" --out "$work/shared-$n" \
    >"$work/plant-$n.out" 2>&1 &
  plant_pid=$!; bg_pids=("$ctl_pid" "$plant_pid")
  sample_procs "$work/samples-$n.txt" "$plant_pid" "$ctl_pid" &
  bg_pids+=("$!")
  wait "$plant_pid"; plant_rc=$?
  kill -TERM "$ctl_pid" 2>/dev/null
  wait "$ctl_pid"; ctl_rc=$?
  bg_pids=()
  echo "$launch_s $plant_rc $ctl_rc" >"$work/multisat-$n.run"
done

# ---- Lockstep: the whole deploy/hil run's wall time (launch, discovery, the run, the summary).
lockstep_rows=""
lockstep_run() {  # N LAYOUT: prints "wall_s rc"
  local t0=$EPOCHREALTIME rc
  local -a layout=(); [[ "$1" -gt 1 ]] && layout=(--layout "$2")
  "$REPO/deploy/hil" run --build-dir "$build_dir" --out "$work/ls-runs" --domain "$domain" \
    --satellites "$1" "${layout[@]}" --clock lockstep --rate-hz "$rate_hz" --duration "$lockstep_duration" \
    --discovery-timeout "$discovery_timeout" --log-level warn >"$work/ls-$1-$2.out" 2>&1
  rc=$?
  rm -rf "$work/ls-runs"
  awk -v a="$t0" -v b="$EPOCHREALTIME" -v rc="$rc" 'BEGIN{printf "%.3f %d\n", b - a, rc}'
}
if [[ -n "$lockstep_satellites" ]]; then
  echo "constellation-layouts: lockstep, one satellite" >&2
  read -r one_wall one_rc < <(lockstep_run 1 pairs)
  for n in ${lockstep_satellites//,/ }; do
    for layout in ${layouts//,/ }; do
      echo "constellation-layouts: lockstep N = $n, $layout" >&2
      read -r wall rc < <(lockstep_run "$n" "$layout")
      lockstep_rows+="$(awk -v n="$n" -v l="$layout" -v w="$wall" -v rc="$rc" -v d="$lockstep_duration" -v one="$one_wall" \
        'BEGIN{printf "| %d | %s | %.2f | %.1f | %.2f× | %s |\n", n, l, w, n * d / w, n * one / w, rc == 0 ? "completed" : "failed (exit " rc ")"}')"$'\n'
    done
  done
  lockstep_table="Lockstep, ${lockstep_duration} s of nominal.yaml per satellite at ${rate_hz} Hz: one satellite alone took ${one_wall} s (exit ${one_rc}).

| N | layout | wall time [s] | aggregate simulated s per wall s | speed-up over N runs one after another | run |
|---|---|---|---|---|---|
${lockstep_rows%$'\n'}"
else
  lockstep_table=""
fi

table="$(python3 - "$work" "$satellites" "$layouts" <<'PY'
import json, os, statistics, sys
work, ns, layouts = sys.argv[1], [int(n) for n in sys.argv[2].split(",") if n], sys.argv[3].split(",")
if not ns:  # --satellites "": lockstep only
    sys.exit(0)

def cells(md, header_word, n):
    """The cells of row N of constellation.sh's table whose header names header_word."""
    table = None
    for line in md.splitlines():
        if line.startswith("| N |"):
            table = header_word in line
        elif table and line.startswith("| "):
            c = [x.strip() for x in line.strip().strip("|").split("|")]
            if c[0].split()[0] == str(n):
                return c
    return None

def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None

rows = []
for n in ns:
  if "pairs" in layouts:
    md = open(os.path.join(work, f"per-satellite-{n}.md")).read()
    rc = open(os.path.join(work, f"per-satellite-{n}.rc")).read().strip()
    a, b = cells(md, "deadline misses", n), cells(md, "wake-up p99", n)
    if a and b:
        # a: N, run, controllers' misses, plants' misses, overruns, safe mode, zero-torque episodes,
        #    zero-torque time, sample age; b: N, wake p99, wake max, cyclictest, CPU/process,
        #    total CPU, RSS/process, total RSS, launch to closed.
        rows.append(f"| {n} | per satellite | {2 * n} | plants {a[3]}; controllers {a[2]} | "
                    f"zero torque {a[7]} s (episodes {a[6]}) | {b[1]} (median / max) | {b[5]} | {b[7]} | "
                    f"{b[8]} (first / last) | {a[1]} |")
    else:
        err = open(os.path.join(work, f"per-satellite-{n}.err")).read().strip().splitlines()
        rows.append(f"| {n} | per satellite | {2 * n} | | | | | | | constellation.sh exit {rc}: "
                    f"{(err[-1] if err else 'no table').replace('|', '/')[:200]} |")

  if "shared" in layouts:
    launch_s, plant_rc, ctl_rc = open(os.path.join(work, f"multisat-{n}.run")).read().split()
    plant = load(os.path.join(work, f"shared-{n}", "plant_stats.json"))
    ctl = load(os.path.join(work, f"shared-{n}", "controller_stats.json"))
    if plant is None or ctl is None:
        tail = [l for l in open(os.path.join(work, f"plant-{n}.out")).read().splitlines() if l][-1:] or ["no output"]
        rows.append(f"| {n} | shared | 2 | | | | | | | failed (plant exit {plant_rc}, controller exit "
                    f"{ctl_rc}): {tail[0].replace('|', '/')[:200]} |")
        continue
    # CPU %: over the samples from 2 s after the last loop closed to the last sample (steady
    # state, as constellation.sh's per-process medians); RSS: each process's median sample.
    samples = {}
    for line in open(os.path.join(work, f"samples-{n}.txt")):
        f = line.split()
        if len(f) == 4:
            samples.setdefault(f[1], []).append((float(f[0]), int(f[2]), int(f[3])))
    hz = os.sysconf("SC_CLK_TCK")
    start = plant["last_loop_closed_real_s"] + 2.0
    cpu, rss = 0.0, 0.0
    for s in samples.values():
        s = [x for x in s if x[0] >= start] or s
        if len(s) >= 2 and s[-1][0] > s[0][0]:
            cpu += 100.0 * (s[-1][1] - s[0][1]) / hz / (s[-1][0] - s[0][0])
        rss += statistics.median(x[2] for x in s) / 1024.0
    closed = plant["last_loop_closed_real_s"] - float(launch_s) if plant["loops_closed"] else None
    plant_misses = [x["deadline_misses"] for x in plant["per_satellite"]]
    ctl_misses = sum(x["deadline_misses"] for x in ctl["per_satellite"])
    stale = sum(x["zero_torque_steps"] for x in plant["per_satellite"])
    result = "completed" if plant_rc == "0" and ctl_rc == "0" else f"failed (plant exit {plant_rc}, controller exit {ctl_rc})"
    rows.append(f"| {n} | shared | 2 | plants {sum(plant_misses)} / {max(plant_misses)}; "
                f"controllers {ctl['deadline_misses']} ({ctl_misses}) | "
                f"stale steps {stale}, plant overruns {plant['timing']['overruns']}, controller overruns "
                f"{ctl['timing']['overruns']}, failed writes {plant['failed_writes'] + ctl['failed_writes']} | "
                f"{ctl['timing']['wake_latency_ns']['p99'] * 1e-3:.0f} | {cpu:.0f} | {rss:.0f} | "
                f"{'n/a' if closed is None else f'{closed:.2f}'} ({plant['loops_closed']} / {n} closed) | {result} |")

print("| N | layout | processes | deadline misses: plants total / max per satellite; controllers in the loop (all) | "
      "fail-safe | controllers' wake-up p99 [µs] | CPU % total | RSS total [MiB] | launch to loops closed [s] | run |")
print("|---|---|---|---|---|---|---|---|---|---|")
print("\n".join(rows))
PY
)"

report="$header
$(results_build_line "$(cd "$build_dir/.." && pwd)" 2>/dev/null)

How measured:
- Realtime, ${rate_hz} Hz, ${seconds} s per N, DDS domain $domain, adcs_udp_loopback, nominal.yaml, pd_smc.
- per satellite: \`deploy/bench/constellation.sh --satellites N --seconds $seconds --lockstep-satellites \"\"\`
  (deploy/hil run --satellites N: N plant_sim + N controller processes); its cells as it prints them (see its
  \"How measured\": controllers' misses counted in the loop, CPU and RSS the sums of per-process medians, launch to
  the first and the last satellite's first command; zero-torque time total / max [s]).
- shared: one plant_sim --satellites N (SCHED_FIFO 70, one loop at the plant step, 1 ms, integrating the N plants)
  and one controller --satellites N (SCHED_FIFO 80, one loop at the control period, N laws, --phase-us 500), each
  one participant in the N satellites' partitions, one writer and one reader per topic, one keyed instance per
  satellite (plant_sim/node/multisat_plant_node.cpp, controller/node/multisat_controller_node.cpp). Deadline misses: the plant's command reader's per satellite (50 ms,
  total / max per satellite); the controller's while its plant was matched (in parentheses: all, including after
  the plant left). Stale steps: plant steps of zero torque after a satellite's first command. Failed writes:
  samples Fast DDS refused, both processes. Overruns: whole
  periods the loop skipped (the rig's definition). Wake-up p99: the controller loop's (actual − intended wake,
  cyclictest's measure). CPU %: /proc/PID/stat of both processes from 2 s after the last loop closed to the end
  (100 % = one CPU; $(nproc) CPUs here); RSS: the median VmRSS sample of each, summed. Launch to loops closed:
  from just before both start to the plant's receipt of the last satellite's first command.

$table

$lockstep_table"
echo "$report"
[[ -n "$out" ]] && echo "$report" >"$out"
rm -rf "$work"
