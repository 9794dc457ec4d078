#!/usr/bin/env bash
# deploy/bench/soak.sh — a long realtime run of the rig with the monitor (issue #11 §4): does
# anything grow, and is every deadline miss explained by a host stall measured at the time?
#
#   deploy/bench/soak.sh [--duration S] [--every S] [--warmup S] [--scenario FILE]
#                        [--controller FILE] [--rate-hz N] [--domain N] [--stall-us N]
#                        [--build-dir DIR] [--work DIR] [--out FILE] [--check]
#
# Runs `deploy/hil run --clock realtime --monitor --duration S` (default 3600 s, the nominal
# scenario: the plant's --duration overrides the scenario's 200 s; after them the satellite
# holds its reference), and beside it cyclictest as the host-stall probe: one SCHED_FIFO 99
# thread per CPU waking every 1 ms (250 µs off the plant's and the controller's wake-ups),
# keeping every wake-up later than --stall-us (5000) with its CLOCK_MONOTONIC time. Every
# --every s (60) deploy/bench/soak_report.py samples each rig process (the launcher's children
# run from the build dir): VmRSS, open fds, threads, CPU time; and the machine's load. At the
# end it prints per process the least-squares slopes after --warmup s (120) (RSS MB/h, fds/h,
# threads/h), first/last values, overruns and deadline misses, each miss joined with the stalls
# of its ~1 s monitor record window, and a per-minute table; also into --out (a results file,
# e.g. deploy/bench/results-<date>-soak.md). Raw files stay in --work (default /tmp/soak.*),
# with copies of the executables and of deploy/ that the run uses (edits meanwhile do not mix in).
# Targets: RSS < 1 MB/h per process, flat fds and threads, no miss without a stall.
# --check: the CI soak (tests/soak): also asserts the properties that hold under load, exit 1
# if one fails. Needs plant_sim, controller, monitor built; root for SCHED_FIFO and mlockall
# (without mlockall the run-long records reserved at start are touched as they fill, and RSS
# then grows by design: the plant's ~24 B per 1 ms step, ~86 MB/h).
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
duration=3600 every=60 warmup=120 scenario="$REPO/deploy/scenarios/nominal.yaml"
controller="$REPO/deploy/controllers/pd_smc.yaml" rate_hz=100 domain=171 stall_us=5000
build_dir="" work="" out="" check=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --every) every="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --controller) controller="$2"; shift 2 ;;
    --rate-hz) rate_hz="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --stall-us) stall_us="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --check) check=--check; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "soak: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ -z "$build_dir" ]] && build_dir="$REPO/build/default/bin"
build_dir="$(cd "$build_dir" 2>/dev/null && pwd)" || { echo "soak: no build dir" >&2; exit 1; }
for exe in plant_sim controller monitor; do
  [[ -x "$build_dir/$exe" ]] || { echo "soak: $exe not built in $build_dir" >&2; exit 1; }
done
[[ -n "$work" ]] || work="$(mktemp -d /tmp/soak.XXXXXX)"
mkdir -p "$work" && work="$(cd "$work" && pwd)"
# A copy of the executables: a rebuild in the shared build dir during a long soak neither
# replaces nor deletes what runs (and the sampler finds the processes by this folder).
mkdir -p "$work/bin"
for exe in plant_sim controller monitor wheel_bridge wheel_emulator; do
  [[ -x "$build_dir/$exe" ]] && cp -p "$build_dir/$exe" "$work/bin/"
done
binaries="$(cd "$work/bin" && for f in plant_sim controller monitor; do
  printf '%s %s, ' "$f" "$(date -u -r "$f" +%FT%TZ)"; done)"
build_dir="$work/bin"
# And a copy of the launcher with what it reads at the end (deploy/: the QoS file, the report
# scripts; monitor/qos/): bash reads a script as it runs, so an edit of deploy/hil during a long
# soak would otherwise run half old, half new (it did once: the 1 h run's launcher died at its
# end on an unbound variable). GIT_DIR/GIT_WORK_TREE let its manifest name the real checkout.
mkdir -p "$work/src/monitor"
cp -a "$REPO/deploy" "$work/src/" && cp -a "$REPO/monitor/qos" "$work/src/monitor/"
report="$REPO/deploy/bench/soak_report.py"

probe_pid="" other_pid="" hil_pid="" sampler_pid=""
cleanup() {
  for p in "$sampler_pid" "$hil_pid" "$probe_pid" "$other_pid"; do [[ -n "$p" ]] && kill -INT "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap 'cleanup; exit 130' INT TERM

# The stall probes (rt-tests). stalls.txt: one SCHED_FIFO 99 thread per CPU, pinned: what it
# sees late, every thread of the machine waited for (the host stopping the VM, or the guest
# kernel not preempting). stalls_other.txt: SCHED_OTHER threads, not pinned: how long an
# ordinary thread (the monitor's, Fast DDS's in the monitor) waited for a CPU under the load.
# --default-system: they leave /dev/cpu_dma_latency alone, so the rig runs on the machine as it
# is. -q: the spikes are printed when they stop (SIGINT).
probe_cmd=(cyclictest -q -m -p 99 -t "$(nproc)" -a -d 0 -i 1000 --secaligned=250 --default-system
           "--spike=$stall_us" --spike-nodes=500000 "--json=$work/stalls.json")
other_cmd=(cyclictest -q -p 0 --policy other -t "$(nproc)" -d 0 -i 1000 --secaligned=250
           --default-system "--spike=$stall_us" --spike-nodes=500000 "--json=$work/stalls_other.json")
if command -v cyclictest >/dev/null; then
  "${probe_cmd[@]}" </dev/null >"$work/stalls.txt" 2>"$work/stalls.err" &
  probe_pid=$!
  "${other_cmd[@]}" </dev/null >"$work/stalls_other.txt" 2>"$work/stalls_other.err" &
  other_pid=$!
  sleep 1.5  # --secaligned: they start on the next whole second
  kill -0 "$probe_pid" 2>/dev/null || { echo "soak: cyclictest (SCHED_FIFO) did not start (see $work/stalls.err); no stall join" >&2; probe_pid=""; }
  kill -0 "$other_pid" 2>/dev/null || { echo "soak: cyclictest (SCHED_OTHER) did not start (see $work/stalls_other.err)" >&2; other_pid=""; }
else
  echo "soak: cyclictest missing (apt install rt-tests); no stall join" >&2
fi

[[ "$scenario" == "$REPO/"* ]] && scenario="$work/src/${scenario#"$REPO"/}"
[[ "$controller" == "$REPO/"* ]] && controller="$work/src/${controller#"$REPO"/}"
commit="$(git -C "$REPO" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$REPO" status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo true || echo false)"
hil_cmd=("$work/src/deploy/hil" run --clock realtime --monitor --duration "$duration" --rate-hz "$rate_hz"
         --scenario "$scenario" --controller "$controller" --domain "$domain"
         --build-dir "$build_dir" --out "$work/runs")
GIT_DIR="$REPO/.git" GIT_WORK_TREE="$REPO" "${hil_cmd[@]}" </dev/null >"$work/hil.out" 2>&1 &
hil_pid=$!
# The last sample 5 s before the plant's end: shutdown copies the run-long records to sort them.
python3 "$report" sample --launcher "$hil_pid" --build-dir "$build_dir" --every "$every" \
  --exclude "$probe_pid,$other_pid" --until "$(python3 -c "print(max(float('$duration') - 5, 1))")" --out "$work" &
sampler_pid=$!
echo "soak: ${duration} s realtime run, samples every ${every} s, raw files in $work"
wait "$hil_pid"; hil_rc=$?
hil_pid=""
wait "$sampler_pid"; sampler_pid=""
for p in "$probe_pid" "$other_pid"; do [[ -n "$p" ]] && kill -INT "$p" 2>/dev/null; done
for p in "$probe_pid" "$other_pid"; do [[ -n "$p" ]] && wait "$p" 2>/dev/null; done
probe_pid="" other_pid=""
run_dir="$(sed -n 's/^hil: run folder: //p' "$work/hil.out" | tail -1)"
[[ $hil_rc -eq 0 ]] || { echo "soak: the run failed (exit $hil_rc):" >&2; tail -5 "$work/hil.out" >&2; }

# What the report needs besides the raw files: the run, the commit, the clocks' offset (to put
# the monitor's log timestamps, CLOCK_REALTIME, on cyclictest's CLOCK_MONOTONIC).
M_WORK="$work" M_RUN="$run_dir" M_COMMIT="$commit" M_DIRTY="$dirty" M_DURATION="$duration" \
M_EVERY="$every" M_WARMUP="$warmup" M_STALL="$stall_us" M_RATE="$rate_hz" M_DOMAIN="$domain" \
M_SCENARIO="${scenario#"$work/src"/}" M_BINARIES="${binaries%, }" M_RC="$hil_rc" M_PROBE="${probe_cmd[*]}" M_OTHER="${other_cmd[*]}" \
M_CMD="deploy/bench/soak.sh --duration $duration --every $every --warmup $warmup --rate-hz $rate_hz --domain $domain${check:+ --check}" \
M_MACHINE="$(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')), $(uname -srm)" \
python3 - <<'PY'
import json, os, time
e = os.environ
meta = {"run_dir": e["M_RUN"], "commit": e["M_COMMIT"], "dirty": e["M_DIRTY"] == "true",
        "duration_s": float(e["M_DURATION"]), "every_s": float(e["M_EVERY"]),
        "warmup_s": float(e["M_WARMUP"]), "stall_us": int(e["M_STALL"]), "rate_hz": e["M_RATE"],
        "domain": e["M_DOMAIN"], "scenario": e["M_SCENARIO"], "hil_rc": int(e["M_RC"]),
        "probe_command": e["M_PROBE"].split(" --json")[0],
        "other_probe_command": e["M_OTHER"].split(" --json")[0], "command": e["M_CMD"],
        "machine": e["M_MACHINE"], "binaries_built": e["M_BINARIES"], "date": time.strftime("%Y-%m-%d", time.gmtime()),
        "real_minus_mono_s": time.clock_gettime(time.CLOCK_REALTIME) - time.clock_gettime(time.CLOCK_MONOTONIC)}
json.dump(meta, open(os.path.join(e["M_WORK"], "meta.json"), "w"), indent=2)
PY
python3 "$report" report --work "$work" ${out:+--out "$out"} $check
rc=$?
[[ -n "$out" ]] && echo "soak: results in $out"
[[ $hil_rc -eq 0 ]] || exit 2
exit $rc
