#!/usr/bin/env bash
# The tables of controller/FRACTIONAL.md: the bounded fractional operators' errors against closed
# forms over 0..200 s, their steady-state response and the Caputo initial-value term, as printed
# by fractional_error_table for the memories and bands the doc compares. Deterministic (no timing).
#   deploy/bench/fractional-tables.sh [build dir] > deploy/bench/results-<date>-fractional.md
# About 1 min of CPU. Prints Markdown; the results file is exactly its output.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
tool="$build/bin/fractional_error_table"
[[ -x "$tool" ]] || { echo "no $tool: build the fractional_error_table target first" >&2; exit 1; }
source deploy/bench/results_header.sh
results_header "Fractional operators against closed forms (controller/FRACTIONAL.md)" \
  "deploy/bench/fractional-tables.sh $build"
echo
echo "Each section is one run of \`$tool\` with the options in its title; β ∈ {0.1065, 0.2587,"
echo "0.5, 0.9} (the tool's default), 0..200 s. Closed-form columns: relative error at t = 1, 10,"
echo "100, 200 s, then the largest absolute and relative error over t ∈ [1, 200] s."
runs=(
  "--dt 0.001 --windows 1 10"
  "--dt 0.001 --windows 0 --low 1e-5 --oustaloup-n 7"
  "--dt 0.01 --windows 10 100 200 --low 1e-5 --oustaloup-n 7"
  "--dt 0.001 --windows 0 --prewarp --table frequency"
  "--dt 0.01 --windows 0 --high 300 --table frequency"
  "--dt 0.01 --windows 0 --high 300 --prewarp --table frequency"
)
for args in "${runs[@]}"; do
  echo
  echo "## \`fractional_error_table $args\`"
  echo
  # shellcheck disable=SC2086  # the options are words
  "$tool" $args
done
