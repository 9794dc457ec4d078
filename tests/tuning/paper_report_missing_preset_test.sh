#!/usr/bin/env bash
# adcs_paper_report with a preset that has no file: exit 1 naming the file, no table written
# (a report with a row missing would look complete).
# Usage: paper_report_missing_preset_test.sh <adcs_paper_report> <source dir>
set -uo pipefail
exe="$1"
cd "$2" || exit 1
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
log="$("$exe" --presets pd_smc no_such_preset --out "$out" 2>&1)"
rc=$?
echo "$log"
[[ $rc -eq 1 ]] || { echo "FAIL: exit $rc, expected 1" >&2; exit 1; }
grep -q "preset 'no_such_preset' has no Table 3 file 'deploy/controllers/no_such_preset.yaml'" <<<"$log" ||
  { echo "FAIL: the message does not name the missing file" >&2; exit 1; }
[[ ! -e "$out/table.md" ]] || { echo "FAIL: a table was written" >&2; exit 1; }
echo "adcs_paper_report: a missing preset is an error naming its file"
