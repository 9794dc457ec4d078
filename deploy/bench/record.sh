#!/usr/bin/env bash
# deploy/bench/record.sh — what the recorder and the replay cost (issue #16's benchmarks),
# printed as Markdown (monitor/recorder/README.md, "What it costs").
#
#   deploy/bench/record.sh [--repeats 5] [--minutes 10] [--domain 84] [--build-dir DIR] [--out FILE]
#
# 1. Recorder cost in lockstep: the paper's 200 s case at 100 Hz (20 000 steps), run --repeats
#    times without an observer, with --monitor, with --record and with both, in turn in the same
#    run: the plant's wall time and its lockstep round trip p50, medians, and the ratio
#    with/without --record (target <= 1.1x). With the monitor the plant also writes attitude,
#    body rate, wheel telemetry and receipts each step (only sensor sets without it); --record
#    alone records the loop's own topics in the controller (controller --record: readers on its
#    participant), --record --monitor every topic in the recorder process.
# 2. A --minutes realtime run at 1 kHz with --record: the recorder's RSS every 5 s (first
#    sample after 30 s, last, max), samples dropped from its queues and lost on the way (the
#    plant's steps against the recorded sensor samples), and the file size per simulated minute.
#    --minutes 0 leaves it out.
# 3. Replay speed in lockstep: deploy/hil replay of one of the recordings of 1, simulated seconds
#    per wall second, next to the recorded run's own (the rig in lockstep, the same run).
# 4. Whether compression pays: that recording's records written again by adcs::mcap::Writer
#    (mcap_tool rewrite) with zstd and without, 5 times each in turn: file size and the writer's
#    time per message (medians).
# Default ~16 min on 2 CPUs. Run as root (SCHED_FIFO); for figures to keep, hold the build lock
# and run nothing else: flock /tmp/adcs-build.lock deploy/bench/record.sh --out FILE
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
repeats=5 minutes=10 domain=84 build_dir="$REPO/build/default/bin" out=""
args=("$@")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeats) repeats="$2"; shift 2 ;;
    --minutes) minutes="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "record: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ "$(id -u)" == 0 ]] || { echo "record: run as root (SCHED_FIFO)" >&2; exit 1; }
for exe in plant_sim controller recorder adcs_replay mcap_tool; do
  [[ -x "$build_dir/$exe" ]] || { echo "record: $exe not built in $build_dir (pass --build-dir)" >&2; exit 1; }
done
source "$REPO/deploy/bench/results_header.sh"
work="$(mktemp -d /tmp/record-bench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
run_folder() { sed -n 's/^hil: run folder: //p' "$1" | head -1; }

{
results_header "Recorder and replay (deploy/bench/record.sh)" "deploy/bench/record.sh ${args[*]}"
results_build_line "$(dirname "$build_dir")"
echo

# 1. Lockstep, with and without --record, alternating.
: >"$work/lockstep.tsv"
for ((i = 1; i <= repeats; i++)); do
  for mode in plain monitor record both; do
    extra=(); [[ $mode == record ]] && extra=(--record); [[ $mode == monitor ]] && extra=(--monitor)
    [[ $mode == both ]] && extra=(--record --monitor)
    "$REPO/deploy/hil" run --clock lockstep --rate-hz 100 "${extra[@]}" --domain "$domain" \
      --build-dir "$build_dir" --out "$work/lockstep" >"$work/hil.log" 2>&1 ||
      { echo "record: the lockstep run ($mode) failed:" >&2; cat "$work/hil.log" >&2; exit 1; }
    run="$(run_folder "$work/hil.log")"
    echo -e "$mode\t$run" >>"$work/lockstep.tsv"
  done
done
# 3. Replay of the last recording, into its own preset.
last_recorded="$(awk -F'\t' '$1 == "record" {r = $2} END {print r}' "$work/lockstep.tsv")"
"$REPO/deploy/hil" replay "$last_recorded" --domain "$domain" --build-dir "$build_dir" \
  --out "$work/replay" >"$work/replay.log" 2>&1 ||
  { echo "record: the replay failed:" >&2; cat "$work/replay.log" >&2; exit 1; }

# 4. The same recording rewritten with and without zstd.
: >"$work/rewrite.txt"
for ((i = 1; i <= 5; i++)); do
  for c in zstd none; do
    "$build_dir/mcap_tool" rewrite "$last_recorded/recording.mcap" --out "$work/rewrite.mcap" \
      --compression "$c" >>"$work/rewrite.txt" 2>&1 ||
      { echo "record: mcap_tool rewrite failed:" >&2; cat "$work/rewrite.txt" >&2; exit 1; }
  done
done
rm -f "$work/rewrite.mcap"

# 2. Realtime at 1 kHz with --record, the recorder's RSS sampled every 5 s.
: >"$work/rss.tsv"
rt_rc="" rt_run=""
if ((minutes > 0)); then
"$REPO/deploy/hil" run --clock realtime --rate-hz 1000 --duration $((minutes * 60)) --record \
  --domain "$domain" --build-dir "$build_dir" --out "$work/realtime" >"$work/rt.log" 2>&1 &
hil=$!
start=$SECONDS pid=""
while kill -0 "$hil" 2>/dev/null; do
  sleep 5
  rt_run="$(run_folder "$work/rt.log")"
  [[ -z "$pid" && -n "$rt_run" ]] && pid="$(awk '$1 == "recorder" {print $2}' "$rt_run/pids" 2>/dev/null)"
  [[ -n "$pid" ]] && rss="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)" &&
    [[ -n "$rss" ]] && echo -e "$((SECONDS - start))\t$rss" >>"$work/rss.tsv"
done
wait "$hil"; rt_rc=$?
rt_run="$(run_folder "$work/rt.log")"
"$build_dir/mcap_tool" info "$rt_run/recording.mcap" >"$work/rt_info.txt" 2>&1
fi

python3 - "$work" "$rt_run" "$rt_rc" "$minutes" "$repeats" <<'PY'
import json, os, re, statistics, sys
work, rt_run, rt_rc, minutes, repeats = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
rows = [l.rstrip("\n").split("\t") for l in open(os.path.join(work, "lockstep.tsv"))]
modes = ("plain", "monitor", "record", "both")
wall, rtt = {m: [] for m in modes}, {m: [] for m in modes}
for mode, run in rows:
    p = json.load(open(os.path.join(run, "plant_stats.json")))
    wall[mode].append(p["wall_time_s"])
    rtt[mode].append(p["loop_round_trip_ns"]["p50"] / 1e3)
med = {m: (statistics.median(wall[m]), statistics.median(rtt[m])) for m in wall}
print("## 1. Recorder cost in lockstep (the paper's 200 s case, 100 Hz, 20 000 steps)")
print()
print(f"{repeats} runs each, in turn (none, --monitor, --record, --record --monitor) in this run; medians. "
      "--record alone records the loop's own topics (sensor sets, commands) in the controller process "
      "(controller --record: the recorder's readers on the controller's participant, no recorder process); "
      "with --monitor the plant also writes attitude, body rate, wheel telemetry and receipts, and the "
      "recorder process takes every topic.")
print()
print("| | plant wall time [s] | round trip p50 [µs] | runs (wall time) |")
print("|---|---|---|---|")
names = {"plain": "no observer", "monitor": "with --monitor", "record": "with --record",
         "both": "with --record --monitor"}
for m in modes:
    print(f"| {names[m]} | {med[m][0]:.2f} | {med[m][1]:.1f} | {', '.join(f'{w:.2f}' for w in wall[m])} |")
ratio_wall, ratio_rtt = med["record"][0] / med["plain"][0], med["record"][1] / med["plain"][1]
print(f"| --record / no observer | **{ratio_wall:.2f}×** | {ratio_rtt:.2f}× | target ≤ 1.1×: {'met' if ratio_wall <= 1.1 else 'NOT met'} |")
print(f"| --record --monitor / --monitor | {med['both'][0] / med['monitor'][0]:.2f}× | {med['both'][1] / med['monitor'][1]:.2f}× | |")
print()

r = json.load(open(os.path.join(work, "replay", "replay_report.json")))
rec_run = [run for mode, run in rows if mode == "record"][-1]
rec_wall = json.load(open(os.path.join(rec_run, "plant_stats.json")))["wall_time_s"]
sim_s = 200.0 * r["steps_replayed"] / 20000
print("## 3. Replay speed in lockstep")
print()
print("| | steps | wall [s] | simulated s per wall s |")
print("|---|---|---|---|")
print(f"| deploy/hil replay (adcs_replay → controller), identical: {r['identical']} | {r['steps_replayed']} | {r['wall_s']:.2f} | **{sim_s / r['wall_s']:.0f}** |")
print(f"| the recorded run itself (plant_sim ⇄ controller) | 20000 | {rec_wall:.2f} | {200.0 / rec_wall:.0f} |")
print()

rw = {"zstd": [], "none": []}
for line in open(os.path.join(work, "rewrite.txt")):
    m = re.search(r"(\d+) messages, (\d+) payload bytes, compression (\w+): (\d+) bytes in [\d.]+ s \((\d+) ns per message\)", line)
    if m: rw[m[3]].append((int(m[1]), int(m[2]), int(m[4]), int(m[5])))
print("## 4. Does compression pay? (the --record recording of 3, rewritten by mcap_tool rewrite)")
print()
print(f"{rw['zstd'][0][0]} messages, {rw['zstd'][0][1] / 2**20:.2f} MiB of CDR payload, 200 simulated s; 5 rewrites each, in turn; "
      "the writer's time per message is the median (file in the page cache, chunks of 1 MiB).")
print()
print("| compression | file [MiB] | MiB per simulated minute | writer time per message [ns] (runs) |")
print("|---|---|---|---|")
for c in ("zstd", "none"):
    size = rw[c][0][2]
    times = [t for _, _, _, t in rw[c]]
    print(f"| {c} | {size / 2**20:.2f} | {size / 2**20 / (200 / 60):.2f} | {statistics.median(times):.0f} ({', '.join(map(str, times))}) |")
print(f"| zstd / none | {rw['zstd'][0][2] / rw['none'][0][2]:.2f}× | | {statistics.median([t for *_, t in rw['zstd']]) / statistics.median([t for *_, t in rw['none']]):.2f}× |")
print()

if minutes == 0:
    print("## 2. Realtime at 1 kHz with --record: left out (--minutes 0)")
    sys.exit(0)
rss = [tuple(map(int, l.split("\t"))) for l in open(os.path.join(work, "rss.tsv")) if l.strip()]
plant = json.load(open(os.path.join(rt_run, "plant_stats.json"))) if rt_run else {}
controller = json.load(open(os.path.join(rt_run, "controller_stats.json"))) if rt_run else {}
info = open(os.path.join(work, "rt_info.txt")).read()
count = lambda topic: int((re.search(rf"{re.escape(topic)} \[cdr\] schema \d+: (\d+) messages", info) or [0, 0])[1])
log = open(os.path.join(rt_run, "recorder.log")).read() if rt_run else ""
m = re.search(r"(\d+) samples received, (\d+) written, (\d+) dropped", log)
size = os.path.getsize(os.path.join(rt_run, "recording.mcap")) if rt_run else 0
steps = plant.get("control_steps", 0)
print(f"## 2. Realtime at 1 kHz for {minutes} min with --record")
print()
print(f"- Launcher exit {rt_rc}; plant control steps {steps}.")
after30 = [k for t, k in rss if t >= 30]
if after30:
    print(f"- Recorder RSS: {after30[0] / 1024:.1f} MiB at {[t for t, k in rss if t >= 30][0]} s, "
          f"{after30[-1] / 1024:.1f} MiB at the end ({rss[-1][0]} s), max {max(k for t, k in rss) / 1024:.1f} MiB "
          f"({len(rss)} samples, every 5 s): growth after 30 s {(after30[-1] - after30[0]) / 1024:.2f} MiB.")
if m:
    print(f"- Samples received {m[1]}, written {m[2]}, **dropped from the queues {m[3]}**.")
for topic, sent, who in (("adcs/attitude", steps, "the plant's steps"), ("adcs/body_rate", steps, "the plant's steps"),
                         ("adcs/wheel_torque_command", controller.get("commands", 0), "the controller's commands")):
    n = count(topic)
    print(f"- `{topic}`: {n} recorded of {sent} sent ({who}; {sent - n} lost on the way, best effort).")
sim_min = steps / 1000 / 60 if steps else 0
if sim_min:
    print(f"- File: {size / 2**20:.1f} MiB (zstd) for {sim_min:.1f} simulated minutes: **{size / 2**20 / sim_min:.2f} MiB per simulated minute**.")
PY
} | tee "${out:-/dev/null}"
