#!/usr/bin/env bash
# deploy/bench/link-delay.sh — the lockstep step rate across two namespaced hosts (plant_sim on
# sim, controller on flight, the discovery server on sim) with the link emulator delaying the
# flight computer's link by d each way, next to the bound 1/(2d): each step's sample and its
# command cross that link once each (deploy/rigs/README.md, "Benchmarks"). Rows: no emulator,
# the emulator with no delay (its own cost), and d = 1, 2, 5 ms (no jitter). One run of the
# paper's scenario per row, --duration S of simulated time at 100 Hz. Prints a Markdown report.
# Root (namespaces). Refuses a working tree with uncommitted changes: the report names a commit.
#
#   deploy/bench/link-delay.sh [--duration S] [--build-dir DIR] [--out FILE]   [defaults: 20]
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
duration=20 build_dir="$REPO/build/default/bin" out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "link-delay: unknown option '$1'" >&2; exit 1 ;;
  esac
done
for exe in plant_sim controller adcs_link_emulator; do
  [[ -x "$build_dir/$exe" ]] || { echo "link-delay: $exe not built (pass --build-dir)" >&2; exit 1; }
done
if git -C "$REPO" status --porcelain --untracked-files=no | grep -q .; then
  echo "link-delay: the working tree has uncommitted changes; commit them first (the report names the commit)" >&2
  exit 1
fi
source "$REPO/deploy/bench/results_header.sh"
work="$(mktemp -d /tmp/link-delay.XXXXXX)"
cat >"$work/two.yaml" <<'EOF'
name: bench_delay
network: {subnet: 10.77.71.0/24}
hosts:
  sim:    {address: 10.77.71.11, namespace: adcs-b3-sim}
  flight: {address: 10.77.71.12, namespace: adcs-b3-flight}
discovery: {servers: [{host: sim, port: 11811}]}
place: {plant_sim: sim, controller: flight}
EOF
cleanup() { python3 "$REPO/deploy/rigs/rig.py" down "$work/two.yaml" >/dev/null 2>&1; rm -rf "$work"; }
trap cleanup EXIT
trap 'exit 130' INT TERM
stat() { python3 -c 'import json,sys
d=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d=d[k]
print(d)' "$1" "$2"; }

table="| flight link | bound 1/(2d) [steps/s] | steps/s | of the bound | round trip p50 / p99 [ms] | frames delayed (from / to flight) |
|---|---|---|---|---|---|"
for d_ms in none 0 1 2 5; do
  impair=()
  [[ "$d_ms" != none ]] && impair=(--impair "flight:delay=${d_ms}ms")
  echo "link-delay: delay ${d_ms} ms" >&2
  "$REPO/deploy/hil" run --rig "$work/two.yaml" --clock lockstep --rate-hz 100 \
    --duration "$duration" --csv-every 1 --build-dir "$build_dir" --out "$work/runs" \
    "${impair[@]}" >"$work/hil.out" 2>&1 ||
    { echo "link-delay: hil failed:" >&2; cat "$work/hil.out" >&2; exit 1; }
  run="$(sed -n 's/^hil: run folder: //p' "$work/hil.out" | tail -1)"
  rate="$(stat "$run/plant_stats.json" control_steps_per_s)"
  p50="$(stat "$run/plant_stats.json" loop_round_trip_ns.p50)"
  p99="$(stat "$run/plant_stats.json" loop_round_trip_ns.p99)"
  read -r bound of_bound delayed < <(python3 - "$d_ms" "$rate" "$run/network.json" <<'PY'
import json, sys
d, rate = sys.argv[1], float(sys.argv[2])
emu = json.load(open(sys.argv[3]))["flight"].get("emulator")
delayed = f"{emu['from_host']['delayed']}/{emu['to_host']['delayed']}" if emu else "–"
if d in ("none", "0"):
    print("–", "–", delayed)
else:
    bound = 1000.0 / (2 * float(d))
    print(f"{bound:.0f}", f"{rate / bound:.2f}", delayed)
PY
)
  case "$d_ms" in
    none) label="no emulator (the bridge)" ;;
    0) label="emulator, d = 0" ;;
    *) label="emulator, d = $d_ms ms" ;;
  esac
  table+="
| $label | $bound | $(printf %.0f "$rate") | $of_bound | $(python3 -c "print(f'{$p50/1e6:.2f} / {$p99/1e6:.2f}')") | $delayed |"
done

{
  results_header "Lockstep step rate under a link delay (deploy/bench/link-delay.sh)" \
    "deploy/bench/link-delay.sh --duration $duration"
  results_build_line "$(dirname "$build_dir")"
  echo
  echo "plant_sim on sim, controller on flight, two namespaced hosts, lockstep at 100 Hz, the"
  echo "paper's scenario for $duration s of simulated time ($((duration * 100)) steps) per row;"
  echo "adcs_link_emulator delays each frame on the flight computer's link by d each way (no"
  echo "jitter, dup or reorder). Each step's sample and command cross that link once each, so a"
  echo "step takes at least 2d: the bound is 1/(2d). The round trip is plant_sim's (sensor instant"
  echo "→ the command back, on its clock)."
  echo
  echo "$table"
} | tee "$work/report.md"
[[ -n "$out" ]] && cp "$work/report.md" "$out"
exit 0
