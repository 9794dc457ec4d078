#!/usr/bin/env bash
# Builds the libFuzzer target of the wheel frame decoders with clang (fuzzer + ASan + UBSan)
# and runs it.
# Usage: deploy/can/fuzz.sh [out_dir] [libFuzzer options...]
#   out_dir   where the binary and the corpus go (default build/fuzz)
#   options   default: -runs=200000 -max_total_time=20
# Exit status: 0 when the run found nothing; libFuzzer's status (and a crash-* file) otherwise.
set -euo pipefail

readonly ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$(realpath -m "${1:-$ROOT/build/fuzz}")"
shift || true
[[ $# -gt 0 ]] || set -- -runs=200000 -max_total_time=20

CXX="${CXX_FUZZ:-$(command -v clang++ || true)}"
[[ -n "$CXX" ]] || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }

mkdir -p "$out/corpus"
bin="$out/wheel_frame_decoder_fuzz"
"$CXX" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$ROOT/wheel_bridge/include" -I "$ROOT/common/include" -I "$ROOT/common/rt/include" \
  "$ROOT/wheel_bridge/fuzz/frame_decoder_fuzz.cpp" \
  "$ROOT/wheel_bridge/protocol/codec.cpp" \
  "$ROOT/wheel_bridge/protocol/signal_codec.cpp" \
  "$ROOT/wheel_bridge/protocol/counter_tracker.cpp" \
  "$ROOT/wheel_bridge/core/telemetry_receiver.cpp" \
  -o "$bin"
# Seeds: valid frames captured from wheel_emulator (candump -L): 180#00000000000000D3 (motion,
# wheel 0) and 190#00001905000000ED (health, wheel 0), as id (LE) + len + data.
printf '\x80\x01\x00\x00\x08\x00\x00\x00\x00\x00\x00\x00\xD3' > "$out/corpus/seed_motion"
printf '\x90\x01\x00\x00\x08\x00\x00\x19\x05\x00\x00\x00\xED' > "$out/corpus/seed_health"
cd "$out"
exec "$bin" "$@" corpus
