#!/usr/bin/env bash
# Inside the vcan0 guest (deploy/vcan/with-vcan.sh), after canplayer_guest.sh: CAN replay into
# the bridge's telemetry path. wheel_bridge runs on vcan0 with no emulator and no controller
# (realtime, DDS domain 87): no command ever comes, so it stays fail safe and sends zero-torque
# frames, and it still decodes and publishes the wheels' telemetry. Its telemetry timeout is the
# longest the option takes (10 s): played frames come at canplayer's pace, and a gap longer than
# the timeout would make a wheel form a new presence run, which the original bridge never did.
# A recorder (realtime) records the bridge's adcs/wheel_telemetry_bus. Once the bridge's socket
# is open and the recorder has matched its telemetry writer, canplayer -v plays REPLAY_LOG (the
# original run's wheel telemetry frames, candump -L) into vcan0; its printed frames are its own
# count. The bridge's socket gets a 16 MiB receive queue (--can-receive-buffer): the bridge
# drains at most 64 frames a cycle, and with the default a guest that ran its loop late dropped
# half of 3000 frames played 1 ms apart (counted as lost by their counters). After the
# playback the bridge runs on for as many cycles as its drain needs for every played frame, plus
# 20 (its command frames on 0x100 count its cycles, however slow the guest), so its last samples
# carry every played frame; then both stop on SIGTERM.
# Leaves in OUT_DIR: replay.mcap, replay_bridge_stats.json, canplayer_sent (a number), the logs.
# Usage: can_replay_guest.sh REPLAY_LOG BIN_DIR OUT_DIR WHEEL_PROFILE
set -u
play="$1" bin="$2" out="$3" profile="$4"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
readonly DOMAIN=87
# wait_for FILE PATTERN: up to 120 s for a line of FILE matching PATTERN (discovery in a loaded
# guest takes seconds).
wait_for() {
  for _ in $(seq 1200); do
    grep -q -- "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "can_replay_guest: no '$2' in $1 within 120 s"
  return 1
}
common=(--qos "$repo/deploy/qos/adcs_qos.xml" --transport adcs_udp_loopback --domain "$DOMAIN"
        --clock realtime)
"$bin/recorder" "${common[@]}" --monitor-qos "$repo/monitor/qos/monitor_qos.xml" \
  --out "$out/replay.mcap" >"$out/replay_recorder.log" 2>&1 &
recorder=$!
"$bin/wheel_bridge" "${common[@]}" --rate-hz 100 --interface vcan0 --profile "$profile" \
  --telemetry-topic adcs/wheel_telemetry_bus --telemetry-timeout-ms 10000 --priority 0 \
  --can-receive-buffer 16777216 \
  --stats "$out/replay_bridge_stats.json" >"$out/replay_bridge.log" 2>&1 &
bridge=$!
rc=0
# The bridge logs its first line once its CAN socket is bound.
wait_for "$out/replay_bridge.log" "telemetry on" || rc=1
stdbuf -oL candump -L vcan0,100:7FF >"$out/replay_cycles.log" &
cycles=$!
wait_for "$out/replay_recorder.log" "adcs/wheel_telemetry_bus: 1 writer(s) matched" || rc=1
if ((rc == 0)); then
  canplayer -v -t -g 1 -I "$play" >"$out/canplayer.out" || { echo "canplayer exited $?"; rc=1; }
  grep -c . "$out/canplayer.out" >"$out/canplayer_sent"
  want=$(($(grep -c . "$out/replay_cycles.log") + $(cat "$out/canplayer_sent") / 64 + 20))
  for _ in $(seq 1200); do
    (($(grep -c . "$out/replay_cycles.log") >= want)) && break
    sleep 0.1
  done
fi
kill -TERM "$bridge"
wait "$bridge" || { echo "can_replay_guest: wheel_bridge exited $?"; rc=1; }
kill -TERM "$recorder"
wait "$recorder" || { echo "can_replay_guest: recorder exited $?"; rc=1; }
kill -INT "$cycles"
wait "$cycles"
((rc == 0)) || tail -5 "$out/replay_bridge.log" "$out/replay_recorder.log"
exit "$rc"
