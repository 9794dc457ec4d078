#!/usr/bin/env bash
# deploy/bench/constellation-discovery.sh — issue #15's "discovery at scale": the same realtime
# constellation runs (one plant_sim and one controller process per satellite) with each
# discovery, in one run, printed as Markdown (deploy/RIG.md, "Many satellites").
#
#   deploy/bench/constellation-discovery.sh [--satellites 16,24,32] [--seconds 30]
#       [--modes simple,server,static] [--build-dir DIR] [--out FILE]
#
# Each mode is one deploy/bench/constellation.sh --discovery MODE run (realtime only): simple
# is Fast DDS's simple discovery on one host (the baseline); server and static run on a
# two-host namespaced rig, with a Fast DDS discovery server or static unicast peers. ≈ 15
# minutes with the defaults. Run as root; for figures to keep: flock /tmp/adcs-build.lock ...
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BENCH="$REPO/deploy/bench"
satellites=16,24,32 seconds=30 modes=simple,server,static build_dir="" out=""
args=("$@")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --satellites) satellites="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --modes) modes="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "constellation-discovery: unknown option '$1'" >&2; exit 1 ;;
  esac
done
[[ -z "$build_dir" ]] && build_dir="$REPO/build/default/bin"
source "$BENCH/results_header.sh"
work="$(mktemp -d /tmp/constellation-discovery.XXXXXX)"
trap 'rm -rf "$work"' EXIT
header="$(results_header "Discovery at scale: N satellites, one process per plant and per controller (deploy/bench/constellation-discovery.sh)" \
  "deploy/bench/constellation-discovery.sh${args[*]:+ ${args[*]}}")"
report="$header
$(results_build_line "$(cd "$build_dir/.." && pwd)" 2>/dev/null)

Each section is one \`deploy/bench/constellation.sh --satellites $satellites --seconds $seconds --lockstep-satellites '' --discovery MODE\`
run, one after another in this run (its \"How measured\" is in deploy/bench/constellation.sh and the first
section). simple: one host, Fast DDS's simple discovery (multicast on loopback), the baseline. server: a
two-host namespaced rig (plants on sim, controllers on flight), every participant a client of one Fast DDS
discovery server on sim. static: the same rig, simple discovery to the hosts' unicast addresses (no
multicast). The discovery server's own CPU is not in the totals."
first=1
for mode in ${modes//,/ }; do
  echo "constellation-discovery: $mode" >&2
  "$BENCH/constellation.sh" --satellites "$satellites" --seconds "$seconds" --lockstep-satellites "" \
    --discovery "$mode" --build-dir "$build_dir" --out "$work/$mode.md" >/dev/null
  if [[ -n "$first" ]]; then  # How measured (with its Discovery line), once
    body="$(sed -n '/^How measured:/,/^### /p' "$work/$mode.md" | sed '$d')"
    first=""
  else
    body="$(sed -n '/^- Discovery:/p' "$work/$mode.md")"
  fi
  body+=$'\n\n'"$(sed -n '/^### /,$p' "$work/$mode.md" | sed 's/^### /#### /')"
  report+=$'\n\n'"## Discovery: $mode"$'\n\n'"$body"
done
echo "$report"
[[ -n "$out" ]] && echo "$report" >"$out"
