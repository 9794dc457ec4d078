#!/usr/bin/env bash
# Refreshes .ci/ctest-costs/<preset>.txt from this checkout's build trees: each preset's ctest
# cost data (Testing/Temporary/CTestCostData.txt: name, runs, average seconds), kept for the
# tests the preset has now. deploy/test.sh seeds a fresh tree with it, so that ctest -j starts
# the longest tests first instead of in file order. Usage: .ci/ctest-costs/refresh.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
for preset in default debug-asan tsan; do
  from="build/$preset/Testing/Temporary/CTestCostData.txt"
  [[ -f "$from" ]] || { echo "refresh: no $from (run ctest --preset $preset first)" >&2; exit 1; }
  ctest --preset "$preset" -N | sed -n 's/^ *Test *#[0-9]*: //p' | sort >"/tmp/ctest-names.$$"
  # (A name can appear more than once in ctest's file: the last line counts.)
  awk 'NR == FNR {want[$1] = 1; next} /^---/ {exit} ($1 in want) && NF == 3 {line[$1] = $0}
       END {for (n in line) print line[n]}' "/tmp/ctest-names.$$" "$from" | sort >".ci/ctest-costs/$preset.txt"
  echo "---" >>".ci/ctest-costs/$preset.txt"
  echo "refresh: .ci/ctest-costs/$preset.txt: $(($(wc -l <".ci/ctest-costs/$preset.txt") - 1)) of $(wc -l <"/tmp/ctest-names.$$") tests"
  rm -f "/tmp/ctest-names.$$"
done
