#!/usr/bin/env bash
# deploy/bench/suite-stability.sh — does the README's test command pass on this machine, again
# and again, and under load? (issue #11: "a suite that passes on any machine").
#   1. FRESH times: git clone of HEAD into a new folder, then deploy/test.sh (the README's test
#      command, exactly what CI runs), each from its own clone;
#   2. STRESSED times: the default ctest in an existing build, with `stress-ng --cpu 1` beside.
# Prints one Markdown row per run (pass/fail, tests passed/total, minutes, the time of each step
# deploy/test.sh printed) and the failing tests, into --out (a results file that names the
# commit). A failed run's log is kept next to --out.
#
#   deploy/bench/suite-stability.sh [--fresh N] [--stressed M] [--out FILE]   [defaults: 5, 3]
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fresh=5 stressed=3 out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --fresh) fresh="$2"; shift 2 ;;
    --stressed) stressed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "suite-stability: unknown option '$1'" >&2; exit 1 ;;
  esac
done
commit="$(git -C "$REPO" rev-parse --short HEAD)"
work="$(mktemp -d /tmp/suite-stability.XXXXXX)"
stress_pid=""
trap '[[ -n "$stress_pid" ]] && kill "$stress_pid" 2>/dev/null; rm -rf "$work"' EXIT
rows=()
table() {
  echo "# Suite stability — $(date -u +%F), commit $commit"
  echo
  echo "Host: $(uname -sr), $(nproc) CPUs, $(free -g | awk '/Mem:/{print $2}') GiB."
  echo
  echo "| run | # | result | ctest summary | minutes | steps [min] | failed tests |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
}
# --out is rewritten after every run, so a run stopped by hand keeps the rows it finished.
save() { [[ -n "$out" ]] && table >"$out"; return 0; }
# ctest's summary line: "100% tests passed, 0 tests failed out of 288"
summarize() {  # log kind index rc seconds
  local log="$1" kind="$2" i="$3" rc="$4" s="$5" line failed
  line="$(grep -E 'tests passed, [0-9]+ tests failed out of' "$log" | tr '\n' ';' | sed 's/;$//')"
  failed="$(grep -E '^\s+[0-9]+ - .*\((Failed|Timeout|Subprocess)' "$log" | sed 's/^ *//' | tr '\n' ';')"
  # deploy/test.sh's "== time: build default 796 s" lines, as "build default 13.3"
  steps="$(sed -n 's/^== time: \(.*\) \([0-9]*\) s$/\1 \2/p' "$log" |
           awk '{t=$NF; $NF=""; printf "%s%s%.1f", (NR>1?"; ":""), $0, t/60}')"
  rows+=("| $kind | $i | $([[ $rc -eq 0 ]] && echo pass || echo "FAIL ($rc)") | ${line:-none} | $(awk "BEGIN{printf \"%.1f\", $s/60}") | ${steps:-—} | ${failed:-} |")
  echo "suite-stability: $kind $i: rc $rc, ${line:-no ctest summary}, $((s / 60)) min" >&2
  save
}
for ((i = 1; i <= fresh; i++)); do
  clone="$work/clone-$i"
  git clone -q "$REPO" "$clone"
  start=$SECONDS
  (cd "$clone" && bash .ci/run </dev/null) >"$work/fresh-$i.log" 2>&1
  rc=$?
  summarize "$work/fresh-$i.log" "fresh clone, deploy/test.sh" "$i" "$rc" $((SECONDS - start))
  [[ $rc -ne 0 ]] && cp "$work/fresh-$i.log" "$(dirname "${out:-$REPO/deploy/bench/x}")/suite-stability-fail-$commit-fresh-$i.log"
  rm -rf "$clone"
done
if ((stressed > 0)); then
  "$REPO/deploy/build.sh" default >/dev/null
  stress-ng --cpu 1 --timeout 0 >/dev/null 2>&1 &
  stress_pid=$!
  for ((i = 1; i <= stressed; i++)); do
    start=$SECONDS
    (cd "$REPO" && ctest --preset default -j2) >"$work/stressed-$i.log" 2>&1
    rc=$?
    summarize "$work/stressed-$i.log" "default ctest + stress-ng --cpu 1" "$i" "$rc" $((SECONDS - start))
    [[ $rc -ne 0 ]] && cp "$work/stressed-$i.log" "$(dirname "${out:-$REPO/deploy/bench/x}")/suite-stability-fail-$commit-stressed-$i.log"
  done
  kill "$stress_pid" 2>/dev/null; stress_pid=""
fi
if [[ -n "$out" ]]; then table >"$out"; cat "$out"; else table; fi
