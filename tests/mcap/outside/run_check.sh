#!/usr/bin/env bash
# Writes mcap_tool's self-test file and reads it with @mcap/core (check.mjs), and the same
# file after mcap_tool rewrite.
# Usage: run_check.sh MCAP_TOOL zstd|none. Exit 77 (skipped) when node or node_modules is missing.
#        run_check.sh --recording FILE EXPECTED_JSON: reads a recording (tests/rig/hil_record_test.sh)
#        against the expected counts recording_check wrote, then decodes every message with
#        Foxglove's omgidl packages (decode.mjs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tool=$1
compression=$2
if ! command -v node >/dev/null || [[ ! -d $here/node_modules/@mcap/core ]]; then
  echo "SKIP: $here/node_modules is not installed (deploy/install-deps.sh installs it)"
  exit 77
fi
if [[ $tool == --recording ]]; then
  node "$here/check.mjs" "$2" "$3"
  # As Foxglove decodes it: the omgidl schemas parsed, every message's CDR read.
  if [[ ! -d $here/node_modules/@foxglove/omgidl-serialization ]]; then
    echo "SKIP: decode.mjs: @foxglove/omgidl-* not installed (deploy/install-deps.sh installs them)"
    exit 0
  fi
  exec node "$here/decode.mjs" "$2" "$3"
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$tool" selftest-write "$dir/selftest.mcap" --compression "$compression" --expected "$dir/expected.json"
"$tool" verify "$dir/selftest.mcap"
node "$here/check.mjs" "$dir/selftest.mcap" "$dir/expected.json"
# mcap_tool rewrite (deploy/bench/record.sh's compression figures): the same records written
# again, which the reference library reads as it read the original.
"$tool" rewrite "$dir/selftest.mcap" --out "$dir/rewritten.mcap" --compression "$compression" \
  --chunk-bytes 32768  # selftest-write's chunks
node "$here/check.mjs" "$dir/rewritten.mcap" "$dir/expected.json"
# The other direction: a file the reference library wrote, read by ours.
expected=$(node "$here/write.mjs" "$dir/theirs.mcap")
"$tool" verify "$dir/theirs.mcap"
"$tool" info "$dir/theirs.mcap" | grep -q "^messages: $expected " ||
  { echo "mcap_tool info does not count $expected messages in theirs.mcap" >&2; exit 1; }
