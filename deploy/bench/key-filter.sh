#!/usr/bin/env bash
# deploy/bench/key-filter.sh — what it costs a reader to take only its own satellite's samples
# of adcs/attitude (keyed by satellite_id) with N satellites on one domain (issue #15, "Keys at
# work"): the rig's reader with its key check (plain) against a ContentFilteredTopic
# "satellite_id = %0" (filter), with the rig's QoS profiles. Each trial runs in its own network
# and mount namespace (unshare -n -m, loopback only, a private /dev/shm), so /proc/net/snmp
# counts only its own datagrams and no other process shares its DDS domain:
# min(N,4) writer processes publish satellites 1..N at 100 Hz, one reader process follows
# satellite 1 (common/rigbench/key_filter_bench.cpp). Satellite 2 goes silent half-way through
# (its writer stays matched), so the foreign-deadline-miss column shows whether a silent
# instance of another satellite reaches the reader. Rows "filter, infinite lease": the writers'
# and the reader's liveliness lease overridden to infinite — Fast DDS 2.9.1 filters on the writer
# side only then (the rig's profiles have a 1 s lease).
# Rows with DDS Security: the secure set-up of deploy/security (make-pki.sh, a fresh PKI).
# Median of --repeats runs per row. Prints a Markdown report (to --out too). Root (namespaces).
#
#   deploy/bench/key-filter.sh [--satellites 1,4,16,64] [--seconds S] [--repeats R]
#                              [--build-dir DIR] [--out FILE]          [defaults: 3 s, 3 repeats]
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
satellites="1,4,16,64" seconds=3 repeats=3 build_dir="$REPO/build/default/bin" out=""
command_line="deploy/bench/key-filter.sh $*"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --satellites) satellites="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "key-filter: unknown option '$1'" >&2; exit 1 ;;
  esac
done
bench="$build_dir/adcs_key_filter_bench"
[[ -x "$bench" ]] || { echo "key-filter: $bench not built (pass --build-dir)" >&2; exit 1; }
source "$REPO/deploy/bench/results_header.sh"
work="$(mktemp -d /tmp/key-filter.XXXXXX)"
trap 'rm -rf "$work"' EXIT
trap 'exit 130' INT TERM
export ADCS_QOS_PROFILE="$REPO/deploy/qos/adcs_qos.xml"

# One trial in a fresh network namespace; prints the reader's JSON line (or nothing).
# trial MODE N TRANSPORT LEASE DOMAIN [SECURITY_DIR]
trial() {
  local mode="$1" n="$2" transport="$3" lease="$4" domain="$5" sec="${6:-}"
  unshare -n -m bash -c '
    bench="$1" mode="$2" n="$3" transport="$4" lease="$5" domain="$6" seconds="$7" sec="$8"
    ip link set lo up && mount --make-rprivate / && mount -t tmpfs tmpfs /dev/shm || exit 1
    secopt=(); [[ -n "$sec" ]] && secopt=(--security-dir "$sec")
    w=$(( n < 4 ? n : 4 )) pids=()
    for ((p = 0; p < w; p++)); do
      ids=""; for ((k = p + 1; k <= n; k += w)); do ids+="${ids:+,}$k"; done
      "$bench" --role writer --ids "$ids" --rate-hz 100 --lease "$lease" --domain "$domain" \
        --transport "$transport" --quiet-id 2 --quiet-after "$(( 1 + seconds / 2 ))" "${secopt[@]}" \
        >/dev/null 2>&1 &
      pids+=($!)
    done
    "$bench" --role reader --mode "$mode" --lease "$lease" --satellites "$n" --seconds "$seconds" --warmup 1 \
      --domain "$domain" --transport "$transport" "${secopt[@]}"
    rc=$?
    for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
    wait
    exit $rc
  ' _ "$bench" "$mode" "$n" "$transport" "$lease" "$domain" "$seconds" "$sec" 2>>"$work/stderr.log"
}

# row LABEL MODE N TRANSPORT LEASE DOMAIN [SECURITY_DIR]: the median of the repeats as a table row.
row() {
  local label="$1"; shift
  local r f="$work/row.jsonl"; : >"$f"
  echo "key-filter: $label, N=$2 ($3)" >&2
  for ((r = 0; r < repeats; r++)); do trial "$@" >>"$f" || true; done
  python3 - "$f" "$label" "$2" "$3" "$repeats" <<'PY'
import json, statistics, sys
path, label, n, transport, repeats = sys.argv[1:]
runs = [json.loads(l) for l in open(path) if l.startswith("{")]
if not runs:
    print(f"| {label} | {n} | {transport} | failed (no run matched its writers: see below) | | | | | |")
    sys.exit()
m = lambda k: statistics.median(r[k] for r in runs)
print(f"| {label} | {n} | {transport} | {m('cpu_percent'):.2f} | {m('delivered_per_s'):.0f} | "
      f"{m('admitted_per_s'):.0f} | {m('udp_datagrams_per_s'):.0f} | "
      f"{'/'.join(str(r['foreign_misses']) for r in runs)} | {len(runs)}/{repeats} |")
PY
}

{
  results_header "Keyed readers: key check against ContentFilteredTopic (issue #15)" "$command_line"
  results_build_line "$(dirname "$build_dir")"
  echo "- Each row: median of $repeats runs of ${seconds} s (1 s warm-up after all writers matched), 100 Hz per satellite, min(N,4) writer processes, one reader for satellite 1; rig profiles rt_sensor_writer / rt_sensor_reader"
  echo
  echo "| reader | N | transport | reader CPU [%] | delivered [1/s] | admitted [1/s] | UDP datagrams received in the namespace [1/s] | foreign deadline misses (each run) | runs |"
  echo "|---|---|---|---|---|---|---|---|---|"
  row "plain (baseline)" plain 1 adcs_udp_loopback profile 0
  for n in ${satellites//,/ }; do
    [[ "$n" == 1 ]] && continue
    row "plain: dds::Reader + key check" plain "$n" adcs_udp_loopback profile 0
    row "filter" filter "$n" adcs_udp_loopback profile 0
    row "filter, infinite lease" filter "$n" adcs_udp_loopback infinite 0
  done
  row "plain: dds::Reader + key check" plain 16 adcs_shm profile 0
  row "filter" filter 16 adcs_shm profile 0
  row "filter, infinite lease" filter 16 adcs_shm infinite 0
  # DDS Security (the committed governance covers domains 0..232).
  if "$REPO/deploy/security/make-pki.sh" "$work/pki" >/dev/null 2>&1; then
    row "secure plain" plain 16 adcs_udp_loopback profile 0 "$work/pki"
    row "secure filter" filter 16 adcs_udp_loopback profile 0 "$work/pki"
    row "secure filter, infinite lease" filter 16 adcs_udp_loopback infinite 0 "$work/pki"
  else
    echo "| secure | | | make-pki.sh failed | | | | | |"
  fi
  echo
  if [[ -s "$work/stderr.log" ]]; then
    echo "First lines the processes logged (stderr):"
    echo
    echo '```'
    sort "$work/stderr.log" | uniq -c | sort -rn | head -15
    echo '```'
  fi
} | tee ${out:+"$out"}
