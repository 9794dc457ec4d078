#!/usr/bin/env bash
# Inside the vcan0 guest (deploy/vcan/with-vcan.sh): candump -L captures what can-utils'
# canplayer plays from PLAY_LOG, between two marker frames it sends itself (7FF#01 once candump
# is seen to receive, 7FF#02 after the playback), into CAPTURE_LOG. candump's socket gets a
# 16 MiB receive buffer: with the default, it dropped 300-400 of 1000 frames played 1-5 ms apart
# in user-mode Linux (candump -d counted them), which is its scheduling, not the recording's.
# With more arguments, then runs can_replay_guest.sh with them in the same guest (one boot).
# Usage: canplayer_guest.sh PLAY_LOG CAPTURE_LOG [REPLAY_LOG BIN_DIR OUT_DIR WHEEL_PROFILE]
set -u
play="$1" capture="$2"
shift 2
stdbuf -oL candump -d -r 16777216 -L vcan0 >"$capture" &
dump=$!
for _ in $(seq 100); do
  cansend vcan0 7FF#01
  grep -q ' 7FF#01$' "$capture" && break
  sleep 0.1
done
canplayer -t -g 1 -I "$play" || echo "canplayer exited $?"
cansend vcan0 7FF#02
for _ in $(seq 100); do grep -q ' 7FF#02$' "$capture" && break; sleep 0.1; done
kill -INT "$dump"
wait "$dump"
(($# == 0)) || exec "$(dirname "$0")/can_replay_guest.sh" "$@"
exit 0
