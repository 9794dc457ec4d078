#!/usr/bin/env bash
# vcan test "DBC interop": deploy/can/adcs_wheels.dbc read by an outside parser, canmatrix
# (Debian python3-canmatrix), against the bridge's own table and the bridge's own values.
#   1. The DBC loads in canmatrix and every frame and signal equals the signal table
#      (`dbc_gen --json`): ids, names, lengths, nodes, cycle times, start bits, sizes, byte
#      order, signedness, factors, offsets, ranges, units.
#   2. Inside deploy/vcan/with-vcan.sh (host vcan0 or user-mode Linux): candump -L vcan0
#      (bracketed by marker frames 0x7FF / 0x7FE), the real wheel_bridge and wheel_emulator in
#      lockstep (DDS domain 162), and dbc_interop_driver, which sends N torque commands one at
#      a time and records the telemetry sample the bridge publishes for each.
#   3. Every captured frame decoded with canmatrix and compared with what the bridge was sent
#      and published (dbc_interop_check.py --only frames; its docstring lists each check):
#      command torques, echoed commands, speeds, torques, currents, temperatures, counters, CRCs,
#      and the bridge's final values and frame counts. Frames the capture lost are not compared.
#   4. Negative controls: the same capture against DBCs with one definition wrong (a factor,
#      a sign, a byte order, a start bit) must fail the frame comparison, so it can fail.
#
# Usage: dbc_interop_vcan_test.sh <with-vcan.sh> <repo root> <wheel_bridge> <wheel_emulator>
#                                 <dbc_gen> <dbc_interop_driver>
#        dbc_interop_vcan_test.sh --guest <dir> <repo root> <wheel_bridge> <wheel_emulator>
#                                 <dbc_interop_driver>          (step 2, inside the guest)
set -uo pipefail
readonly COMMANDS=${ADCS_DBC_INTEROP_COMMANDS:-300}
readonly RATE_HZ=100   # lockstep: the emulator steps 1 / (rate * step_s) = 10 steps per command
readonly DOMAIN=162

# ---- step 2, inside the guest ----
send_marker_until_logged() {  # <capture> <id>: candump is listening and flushing
  local i
  for i in $(seq 100); do
    cansend vcan0 "$2#" 2>/dev/null
    sleep 0.1
    grep -q " $2#" "$1" && return 0
  done
  echo "FAIL: candump did not log marker $2"
  return 1
}

guest() {
  local dir="$1" repo="$2" bridge="$3" emulator="$4" driver="$5" rc=0
  local qos="$repo/deploy/qos/adcs_qos.xml"
  stdbuf -oL candump -L vcan0 >"$dir/capture.log" 2>"$dir/candump.err" &
  local candump_pid=$!
  send_marker_until_logged "$dir/capture.log" 7FF || return 1
  # The bridge first and stopped last: its stats are written after the emulator's last frame.
  "$bridge" --interface vcan0 --profile "$repo/deploy/wheels/torque_mode.yaml" --qos "$qos" \
    --transport adcs_udp_loopback --domain "$DOMAIN" --clock lockstep --rate-hz "$RATE_HZ" \
    --priority 0 --no-mlock --answer-timeout 30 --stats "$dir/bridge_stats.json" \
    >"$dir/bridge.log" 2>&1 &
  local bridge_pid=$!
  "$emulator" --config "$repo/deploy/wheels/emulator.yaml" --interface vcan0 --clock lockstep \
    --rate-hz "$RATE_HZ" --priority 0 >"$dir/emulator.log" 2>&1 &
  local emulator_pid=$!
  timeout 500 "$driver" --qos "$qos" --domain "$DOMAIN" --commands "$COMMANDS" --seed 12 \
    --out "$dir/driver.json" >"$dir/driver.log" 2>&1 || { echo "FAIL: dbc_interop_driver exited with $?"; rc=1; }
  sleep 0.5  # the emulator's idle repeats (every 0.1 s) put the final state on the bus
  kill -TERM "$emulator_pid"; wait "$emulator_pid" || { echo "FAIL: wheel_emulator exited with $?"; rc=1; }
  kill -TERM "$bridge_pid"; wait "$bridge_pid" || { echo "FAIL: wheel_bridge exited with $?"; rc=1; }
  send_marker_until_logged "$dir/capture.log" 7FE || rc=1
  kill -INT "$candump_pid"; wait "$candump_pid" 2>/dev/null
  return $rc
}

if [[ "${1:-}" == --guest ]]; then
  shift
  guest "$@"
  exit $?
fi

# ---- on the host ----
readonly WRAPPER="$1" REPO="$2" BRIDGE="$3" EMULATOR="$4" DBC_GEN="$5" DRIVER="$6"
readonly DBC="$REPO/deploy/can/adcs_wheels.dbc" HERE="$(cd "$(dirname "$0")" && pwd)"
readonly CHECK="$HERE/dbc_interop_check.py"
dir="$(mktemp -d /tmp/adcs-dbc-interop.XXXXXX)"
trap 'rm -rf "$dir"' EXIT

# canmatrix is a Debian package of the system Python (a pyenv or venv python3 may not see it).
py=""
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import canmatrix.formats' >/dev/null 2>&1; then py="$candidate"; break; fi
done
if [[ -z "$py" ]]; then
  echo "FAIL: no python3 with canmatrix; apt-get install python3-canmatrix (deploy/install-deps.sh)"
  exit 1
fi

"$DBC_GEN" --json -o "$dir/table.json" 2>/dev/null || { echo "FAIL: dbc_gen --json"; exit 1; }
echo "== 1. the DBC in canmatrix against the signal table"
"$py" "$CHECK" --dbc "$DBC" --table "$dir/table.json" --only table || exit 1

echo "== 2. wheel_bridge and wheel_emulator on vcan0 (lockstep, $COMMANDS commands), candump -L"
ADCS_VCAN_TIMEOUT_S=560 "$WRAPPER" "$0" --guest "$dir" "$REPO" "$BRIDGE" "$EMULATOR" "$DRIVER"
guest_rc=$?
for f in driver bridge emulator; do
  [[ -f "$dir/$f.log" ]] && { echo "-- $f.log (last lines)"; tail -n 3 "$dir/$f.log"; }
done
if [[ $guest_rc -ne 0 ]]; then
  echo "FAIL: the run inside with-vcan.sh failed ($guest_rc)"
  exit 1
fi

frames_check() {  # <dbc>
  "$py" "$CHECK" --dbc "$1" --table "$dir/table.json" --only frames --capture "$dir/capture.log" \
    --driver "$dir/driver.json" --stats "$dir/bridge_stats.json" \
    --emulator-log "$dir/emulator.log" --emulator-config "$REPO/deploy/wheels/emulator.yaml"
}
echo "== 3. every captured frame decoded by canmatrix against the bridge's values"
frames_check "$DBC" || exit 1

echo "== 4. negative controls: one definition wrong in a copy of the DBC must fail step 3"
fail=0
mutant() {  # <what> <sed expression>
  sed -E "$2" "$DBC" >"$dir/mutant.dbc"
  if cmp -s "$DBC" "$dir/mutant.dbc"; then echo "FAIL: mutation '$1' changed nothing"; fail=1; return; fi
  if frames_check "$dir/mutant.dbc" >"$dir/mutant.out" 2>&1; then
    echo "FAIL: with $1 the frame comparison still passed"; fail=1
  else
    echo "ok: $1 -> $(grep -c '^FAIL \[frames\]' "$dir/mutant.out") failure line(s), first: $(grep -m1 '^FAIL \[frames\]' "$dir/mutant.out")"
  fi
}
mutant "TorqueCmd factor 0.001 (x10)" 's/(SG_ TorqueCmd : 0\|16@1- )\(0\.0001,0\)/\1(0.001,0)/'
mutant "TorqueCmd offset 0.0003" 's/(SG_ TorqueCmd : 0\|16@1- )\(0\.0001,0\)/\1(0.0001,0.0003)/'
mutant "Speed factor 0.5 (x2)" 's/(SG_ Speed : 0\|24@1- )\(0\.25,0\)/\1(0.5,0)/'
mutant "WheelMotion Torque unsigned" 's/SG_ Torque : 32\|16@1-/SG_ Torque : 32|16@1+/'
mutant "WheelMotion Speed big endian" 's/SG_ Speed : 0\|24@1-/SG_ Speed : 7|24@0-/'
mutant "WheelHealth Current factor 0.01" 's/(SG_ Current : 0\|16@1- )\(0\.001,0\)/\1(0.01,0)/'
mutant "Counter start bit 40" 's/SG_ Counter : 48\|8@1\+/SG_ Counter : 40|8@1+/'
[[ $fail -eq 0 ]] || exit 1
echo "PASS: the DBC reads in canmatrix as the signal table, and decodes the bridge's and the emulator's frames to the bridge's values"
