#!/usr/bin/env bash
# deploy/latency/campaign.sh — the standard latency campaign: the controller loop's wake-up
# latency next to cyclictest's, run alongside on the same machine, over rates x transports x
# load x scheduling. Writes reports/latency/<UTC stamp>/report.md (Markdown table, machine,
# ratios) and PNG plots (gnuplot). See monitor/README.md, "A latency campaign".
set -u -o pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HERE="$REPO/deploy/latency"

usage() {
  cat <<'USAGE'
Usage: deploy/latency/campaign.sh [options]

Each row runs the subject loop and cyclictest (same period, priority and policy, and the loop
threads' timer slack and SCHED_OTHER slice: deploy/bench/match_loop_thread.py) at the
same time for --seconds, idle or under stress-ng, and records wake-up latency (time woken -
intended wake-up, CLOCK_MONOTONIC) p50/p99/p99.9/max of both.

Options (defaults in brackets):
  --seconds S          measuring time per row [10]  (16 rows: about 4 minutes in all)
  --rates "R ..."      loop rates [Hz] ["100 1000"]
  --transports "T ..." participant profiles ["adcs_shm adcs_udp_loopback"]
  --loads "L ..."      idle and/or stress ["idle stress"]
  --scheds "S ..."     fifo and/or other ["fifo other"]
  --priority N         SCHED_FIFO priority of the subject and of cyclictest [80]
  --phase-us N         the subject wakes N µs after each multiple of its period on
                       CLOCK_MONOTONIC, and so does cyclictest (--secaligned) [500]
  --subject NAME       controller: the real rig (deploy/hil: plant_sim + controller, realtime
                       clock), its loop's numbers from controller_stats.json;
                       probe: monitor's latency_probe (common/rt CyclicLoop, the controller's
                       loop code, reading attitude and writing commands over DDS) fed by
                       pattern_publisher; per-cycle values, so its CDFs are complete [controller]
  --build-dir DIR      folder with the executables [build/default/bin, else newest build/*/bin]
  --out DIR            report folder [reports/latency/<UTC stamp>]
  --domain-base N      DDS domain of the first row; +1 per row [80]
  --report-only DIR    only rebuild report.md and the plots of an earlier campaign folder
  --publish DIR        also copy report.md and the plots (not the raw rows) into DIR,
                       replacing the ones there: deploy/latency/results is the committed copy
  -h, --help           this text
USAGE
}

seconds=10 rates="100 1000" transports="adcs_shm adcs_udp_loopback" loads="idle stress"
scheds="fifo other" priority=80 subject=controller build_dir="" out="" domain_base=80
phase_us=500
report_only="" publish=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
  esac
  [[ $# -ge 2 ]] || { echo "campaign: option $1 needs a value" >&2; usage >&2; exit 1; }
  case "$1" in
    --seconds) seconds="$2" ;;
    --rates) rates="$2" ;;
    --transports) transports="$2" ;;
    --loads) loads="$2" ;;
    --scheds) scheds="$2" ;;
    --priority) priority="$2" ;;
    --phase-us) phase_us="$2" ;;
    --subject) subject="$2" ;;
    --build-dir) build_dir="$2" ;;
    --out) out="$2" ;;
    --domain-base) domain_base="$2" ;;
    --report-only) report_only="$2" ;;
    --publish) publish="$2" ;;
    *) echo "campaign: unknown option '$1'" >&2; usage >&2; exit 1 ;;
  esac
  shift 2
done
[[ "$subject" == controller || "$subject" == probe ]] || { echo "campaign: --subject must be controller or probe" >&2; exit 1; }
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 2 ]] || { echo "campaign: --seconds must be an integer >= 2" >&2; exit 1; }
for tool in cyclictest stress-ng gnuplot python3; do
  command -v "$tool" >/dev/null || { echo "campaign: $tool not found (deploy/install-deps.sh installs it)" >&2; exit 1; }
done

make_report() {  # campaign folder
  python3 "$HERE/summarize.py" --campaign "$1" --subject "$subject" --priority "$priority" \
    --seconds "$seconds" || { echo "campaign: summarize failed" >&2; return 2; }
  local plot
  for plot in cdf over_time p99_bars; do
    (cd "$1" && gnuplot -e "datadir='$1/plotdata'" "$HERE/$plot.gp") 2>>"$1/gnuplot.log" ||
      echo "campaign: gnuplot $plot.gp failed (see $1/gnuplot.log)" >&2
  done
  echo "campaign: report $1/report.md"
  if [[ -n "$publish" ]]; then
    mkdir -p "$publish" && rm -f "$publish"/report.md "$publish"/*.png &&
      cp "$1/report.md" "$1"/*.png "$publish"/ && echo "campaign: published to $publish"
  fi
}
if [[ -n "$report_only" ]]; then
  [[ -f "$report_only/rows.tsv" ]] || { echo "campaign: '$report_only' is not a campaign folder (no rows.tsv)" >&2; exit 1; }
  [[ -f "$report_only/campaign.env" ]] && . "$report_only/campaign.env"
  make_report "$(cd "$report_only" && pwd)"; exit $?
fi

needed=(monitor)
[[ "$subject" == controller ]] && needed+=(plant_sim controller) || needed+=(latency_probe pattern_publisher)
has_all() { local d="$1" x; for x in "${needed[@]}"; do [[ -x "$d/$x" ]] || return 1; done; }
if [[ -z "$build_dir" ]]; then
  if has_all "$REPO/build/default/bin"; then build_dir="$REPO/build/default/bin"
  else build_dir="$(ls -td "$REPO"/build/*/bin 2>/dev/null | while read -r d; do has_all "$d" && { echo "$d"; break; }; done)"; fi
fi
[[ -n "$build_dir" ]] && has_all "$build_dir" || { echo "campaign: ${needed[*]} not found; build them or pass --build-dir" >&2; exit 1; }

[[ -z "$out" ]] && out="$REPO/reports/latency/$(date -u +%Y%m%dT%H%M%SZ)-$subject"
mkdir -p "$out" || exit 1
out="$(cd "$out" && pwd)"
qos="$REPO/deploy/qos/adcs_qos.xml"
echo "campaign: subject $subject from $build_dir, $seconds s per row, report in $out"

# Background helpers of the current row, ended by pid (never by name).
row_pids=()
cleanup_row() { local p; for p in "${row_pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
                for p in "${row_pids[@]}"; do wait "$p" 2>/dev/null; done; row_pids=(); }
trap 'cleanup_row; echo "campaign: interrupted" >&2; exit 130' INT TERM

run_row() {  # rate transport load sched domain dir
  local rate="$1" transport="$2" load="$3" sched="$4" domain="$5" dir="$6"
  local period_us=$((1000000 / rate)) prio="$priority" policy=fifo
  [[ "$sched" == other ]] && { prio=0; policy=other; }
  mkdir -p "$dir"
  fastdds shm clean >/dev/null 2>&1 || true
  if [[ "$load" == stress ]]; then
    stress-ng --cpu 2 --io 1 --vm 1 --vm-bytes 64M --timeout "$((seconds + 15))s" --quiet \
      >"$dir/stress-ng.log" 2>&1 &
    row_pids+=($!)
    sleep 1
  fi
  "$build_dir/monitor" --qos "$qos" --transport "$transport" --domain "$domain" \
    --rate-hz "$rate" --duration "$((seconds + 6))" --out "$dir/monitor" --quiet \
    >"$dir/monitor.log" 2>&1 &
  local monitor_pid=$!
  # cyclictest: one thread, absolute sleeps on CLOCK_MONOTONIC, every value in ns (-N -v).
  # --secaligned: cyclictest wakes on the subject's grid (whole second + phase + k·period).
  cyclictest -m -N -v -d 0 -i "$period_us" -p "$prio" --policy "$policy" -D "$((seconds + 2))" \
    --secaligned="$phase_us" \
    >"$dir/cyclictest.txt" 2>"$dir/cyclictest.log" &
  local cyclic_pid=$!
  # Its thread gets the loop threads' timer slack (and SCHED_OTHER slice): same settings.
  "$REPO/deploy/bench/match_loop_thread.py" "$cyclic_pid" "$policy" 2>>"$dir/cyclictest.log"
  if [[ "$subject" == controller ]]; then
    "$REPO/deploy/hil" run --clock realtime --rate-hz "$rate" --duration "$seconds" \
      --transport "$transport" --domain "$domain" --priority "$prio" --build-dir "$build_dir" \
      --qos "$qos" --phase-us "$phase_us" --out "$dir" >"$dir/hil.log" 2>&1
    local rc=$?
    local run; run="$(ls -td "$dir"/*/ 2>/dev/null | grep -v '/monitor/$' | head -1)"
    [[ -n "$run" && -f "$run/controller_stats.json" ]] && cp "$run/controller_stats.json" "$dir/subject.json"
    [[ $rc -eq 0 ]] || echo "campaign: row $dir: deploy/hil exited $rc (see $dir/hil.log)" >&2
  else
    "$build_dir/pattern_publisher" --qos "$qos" --transport "$transport" --domain "$domain" \
      --rate-hz "$rate" --seconds "$((seconds + 3))" >"$dir/publisher.log" 2>&1 &
    local pub_pid=$!
    "$build_dir/latency_probe" --qos "$qos" --transport "$transport" --domain "$domain" \
      --rate-hz "$rate" --seconds "$seconds" --priority "$prio" --phase-us "$phase_us" --out "$dir" \
      >"$dir/probe.log" 2>&1 || echo "campaign: row $dir: latency_probe failed (see $dir/probe.log)" >&2
    wait "$pub_pid" 2>/dev/null
    [[ -f "$dir/probe_summary.json" ]] && cp "$dir/probe_summary.json" "$dir/subject.json"
  fi
  wait "$cyclic_pid" 2>/dev/null
  wait "$monitor_pid" 2>/dev/null
  cleanup_row
  printf '%s\t%s\t%s\t%s\t%s\n' "$rate" "$transport" "$load" "$sched" "$dir" >>"$out/rows.tsv"
}

: >"$out/rows.tsv"
printf 'subject=%s\npriority=%s\nseconds=%s\n' "$subject" "$priority" "$seconds" >"$out/campaign.env"
domain="$domain_base"
for rate in $rates; do
  for transport in $transports; do
    for load in $loads; do
      for sched in $scheds; do
        name="${rate}hz-${transport#adcs_}-${load}-${sched}"
        echo "campaign: row $name (domain $domain)"
        run_row "$rate" "$transport" "$load" "$sched" "$domain" "$out/rows/$name"
        domain=$((domain + 1))
      done
    done
  done
done

make_report "$out"
