#!/usr/bin/env bash
# vcan test of the whole wheel chain through the launcher: plant_sim (--wheel-source bus) ⇄
# controller → wheel_bridge ⇄ vcan0 ⇄ wheel_emulator, run by `deploy/hil run --wheels emulator
# --clock lockstep` on the nominal scenario inside deploy/vcan/with-vcan.sh (host vcan0 or
# user-mode Linux). Lockstep paces the chain by simulated time: each control period the plant
# waits for the command, the bridge sends its frames, the emulator steps one period on them and
# answers, and the plant integrates with the wheels' answer. So the outcome does not depend on
# how fast the guest runs that day; the chain's realtime behaviour is a benchmark
# (deploy/bench/wheel-chain-realtime.sh), not a test.
# Asserts: the run completed; every one of the N control periods was answered by the wheels
# (plant used exactly N measured samples, the bridge answered N commands and missed none);
# the satellite converged: PD-SMC with the power-rate law (Table 3 gains, 2 % settling 33 s
# offline) ends the 60 s nominal case within 0.1 deg of the reference. The run has --monitor:
# the monitor watches the bridge's adcs/wheel_telemetry_bus and must record the CAN hops
# (command → frame, frame → telemetry) and see the bus error active. The run has --record: the
# recording's can/vcan0 channel holds every frame on the bus, as many as the bridge and the
# emulator sent by their own counters, in kernel-time order; exported as candump -L text
# (mcap_tool candump), its first 1000 frames played back by can-utils' canplayer in a second
# guest are captured by candump identical (ids and data, in order). CAN replay, in the same
# second guest (tests/wheel_bridge/can_replay_guest.sh): the recording's wheel telemetry frames
# (ids 0x180-0x19F, the emulator's, from the first the bridge received; about REPLAY_FRAMES of
# them, cut after a command's answer) played by canplayer into a wheel_bridge with no emulator
# and no commands drive its telemetry to the values the bridge published in the run, in order
# (tests/rig/can_replay_check.cpp: every replayed wheel state equals the original's after the
# same frames, the last sample equals the original's after all of them), and the bridge
# received exactly the frames canplayer sent.
#
# Usage: hil_chain_vcan_test.sh <with-vcan.sh> <deploy/hil> <bin dir with the four executables>
#                               <can_replay_check>
set -uo pipefail
readonly WRAPPER="$1" HIL="$2" BIN="$3" CAN_REPLAY_CHECK="$4"
# The first wheel telemetry frames of the run: 3000 played 1 ms apart take seconds.
readonly REPLAY_FRAMES=3000
readonly DURATION_S=60
# 50 Hz: 3000 lockstep steps. Each step crosses six process hops inside the guest, which cost
# milliseconds each under user-mode Linux; the nominal case converges at 50 Hz as at 100 Hz
# (0.00076 deg after 60 s, 2 % settling 33.2 s, in both: `adcs_sim -c <this preset> --rate-hz 50
# --duration 60 --metrics m.json` prints them).
readonly RATE_HZ=50
readonly CONTROLLER="$(cd "$(dirname "$0")/../.." && pwd)/deploy/controllers/pd_smc_modified.yaml"
# --discovery-timeout 60: how long each process waits for its peers, not a figure under test;
# inside user-mode Linux on a loaded host each process takes seconds to start and discover.
# --answer-timeout 60 likewise: how long a lockstep step may take before the plant gives up;
# beside stress-ng and another guest one step took more than the default 5 s (c99d8dd).
out_dir="$(mktemp -d /tmp/adcs-hil-chain-test.XXXXXX)"
trap 'rm -rf "$out_dir"' EXIT

ADCS_VCAN_TIMEOUT_S=1150 "$WRAPPER" "$HIL" run --wheels emulator --can vcan0 --clock lockstep --rate-hz "$RATE_HZ" \
  --duration "$DURATION_S" --controller "$CONTROLLER" --priority 0 --plant-priority 0 \
  --build-dir "$BIN" --out "$out_dir" --monitor --record --discovery-timeout 60 --answer-timeout 60
rc=$?
run_dir="$(ls -d "$out_dir"/*/ 2>/dev/null | head -1)"
if [[ $rc -ne 0 || -z "$run_dir" ]]; then
  echo "FAIL: deploy/hil exited with $rc (run folder: '${run_dir:-none}')"
  for f in "$run_dir"/*.log; do [[ -f "$f" ]] && { echo "== $f"; tail -20 "$f"; }; done
  exit 1
fi
python3 - "$run_dir" "$DURATION_S" "$RATE_HZ" <<'PY'
import csv, json, math, os, sys
run, duration_s, rate_hz = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
fail = []
def load(name):
    with open(os.path.join(run, name)) as f:
        return json.load(f)
manifest, bridge, plant, metrics = (load(n) for n in
    ("manifest.json", "bridge_stats.json", "plant_stats.json", "metrics.json"))
if manifest["result"] != "completed": fail.append(f"manifest result {manifest['result']}")
if manifest["wheels"] != "emulator": fail.append(f"manifest wheels {manifest['wheels']}")
if not plant["completed"]: fail.append("plant_sim did not complete")
if plant["wheel_source"] != "bus": fail.append(f"plant wheel_source {plant['wheel_source']}")
# The bridge sent command frames (3 wheels per accepted command) and received telemetry.
if bridge["bus"]["tx_sent"] < 100: fail.append(f"bridge sent only {bridge['bus']['tx_sent']} frames")
if bridge["commands_accepted"] < 100: fail.append(f"bridge accepted {bridge['commands_accepted']} commands")
motion = [w["motion_frames"] for w in bridge["wheels"]]
if min(motion) < 100: fail.append(f"bridge received too little wheel telemetry: {motion}")
if bridge["bus"]["rx_frames"] < 100: fail.append(f"bridge rx_frames {bridge['bus']['rx_frames']}")
# Lockstep: every control period used the wheels' answer to its own command, and the bridge
# answered every command it accepted.
periods = round(duration_s * rate_hz)
used = plant["measured_wheels"]["samples_used"]
if plant["control_steps"] != periods: fail.append(f"plant ran {plant['control_steps']} control steps, not {periods}")
if used != periods: fail.append(f"plant used {used} measured-wheel samples, not one per period ({periods})")
if bridge.get("clock") != "lockstep": fail.append(f"bridge clock {bridge.get('clock')}")
lock = bridge.get("lockstep", {})
if lock.get("unanswered", -1) != 0: fail.append(f"bridge: {lock.get('unanswered')} commands unanswered by the wheels")
if lock.get("answered", 0) < periods: fail.append(f"bridge answered {lock.get('answered')} commands, fewer than {periods}")
# Nothing on the bus was rejected: in lockstep the emulator answers each frame in order.
rejected_total = sum(bridge["rejected_frames"].values())
if rejected_total != 0: fail.append(f"bridge rejected {rejected_total} frames: {bridge['rejected_frames']}")
# Attitude error: start (first CSV row) vs end (metrics), both 2·asin(|q_e vector|).
with open(os.path.join(run, "trajectory.csv")) as f:
    rows = list(csv.DictReader(f))
def err_deg(r):
    v = math.sqrt(sum(float(r[k]) ** 2 for k in ("qe_x", "qe_y", "qe_z")))
    return math.degrees(2.0 * math.asin(min(1.0, v)))
start_deg, end_csv_deg = err_deg(rows[0]), err_deg(rows[-1])
end_deg = metrics["values"]["final_attitude_error_deg"]
if not end_deg < start_deg: fail.append(f"attitude error did not shrink: {start_deg:.2f} -> {end_deg:.2f} deg")
if not end_csv_deg < start_deg: fail.append(f"CSV attitude error did not shrink: {start_deg:.2f} -> {end_csv_deg:.2f} deg")
CONVERGED_DEG = 0.1  # offline this case ends at 0.00076 deg; the chain adds CAN quantisation and lag
if not end_deg < CONVERGED_DEG: fail.append(f"did not converge: final attitude error {end_deg:.4f} deg")
# The monitor watched the bridge's telemetry and joined it exactly to the commands it answers.
monitor_cmd = manifest["commands"].get("monitor", "")
if "--wheel-telemetry-topic adcs/wheel_telemetry_bus" not in monitor_cmd:
    fail.append(f"monitor not started on the bridge's telemetry: '{monitor_cmd}'")
summary = load("monitor/monitor_summary.json")
e2e, bus = summary["end_to_end"], summary["wheel_bus"]
# Of the commands: the monitor's lockstep readers keep the last sample only (KEEP_LAST 1), so
# a monitor starved inside the guest misses joins (88 % of sensor → telemetry seen in one CI-like
# run under load); half is far above what a broken join gives (0).
MIN_HOPS = int(0.5 * periods)
for hop in ("command_to_frame", "frame_to_telemetry", "command_to_telemetry", "sensor_to_telemetry"):
    h = e2e[hop]
    if h["count"] < MIN_HOPS: fail.append(f"monitor recorded only {h['count']} {hop} hops")
    # One host, one CLOCK_MONOTONIC: a later event never has an earlier stamp.
    if h["negative"] != 0: fail.append(f"{hop}: {h['negative']} negative durations")
if not bus["seen"]: fail.append("monitor saw no wheel bus state")
if bus["samples_in_state"]["error_active"] < MIN_HOPS:
    fail.append(f"bus error active in only {bus['samples_in_state']['error_active']} samples: {bus}")
print(f"attitude error {start_deg:.2f} deg -> {end_deg:.2f} deg; bridge tx {bridge['bus']['tx_sent']} "
      f"frames, rx {bridge['bus']['rx_frames']}, motion {motion}, rejected {bridge['rejected_frames']}; plant used {used} measured samples, "
      f"{plant['measured_wheels']['stale_episodes']} stale episode(s)")
print("monitor hops (count, p50 us): " + ", ".join(
      f"{hop} {e2e[hop]['count']} {e2e[hop]['p50'] / 1e3:.0f}" for hop in
      ("command_to_frame", "frame_to_telemetry", "command_to_telemetry", "sensor_to_telemetry")) +
      f"; overtaken {e2e['commands_overtaken']}, answering older {e2e['telemetry_answering_older']}, "
      f"nothing {e2e['telemetry_answering_nothing']}; bus {bus['state']}, rejected {bus['frames_rejected']}")
for m in fail: print("FAIL:", m)
if not fail: print("PASS: the wheel chain ran end to end on vcan0, the satellite converged, the monitor recorded the CAN hops")
sys.exit(1 if fail else 0)
PY
fail=$?

# The recording's CAN channel against the senders' own counts, then canplayer.
"$BIN/mcap_tool" verify "$run_dir/recording.mcap" || fail=1
"$BIN/mcap_tool" candump "$run_dir/recording.mcap" --channel can/vcan0 >"$out_dir/dump.log" || fail=1
python3 - "$run_dir" "$out_dir/dump.log" <<'PY' || fail=1
import json, os, re, sys
run, dump = sys.argv[1], sys.argv[2]
lines = open(dump).read().splitlines()
bridge = json.load(open(os.path.join(run, "bridge_stats.json")))
emulator = re.findall(r"telemetry_sent=(\d+)", open(os.path.join(run, "wheel_emulator.log")).read())
fail = []
sent = bridge["bus"]["tx_sent"] + (int(emulator[-1]) if emulator else 0)
if not emulator: fail.append("wheel_emulator.log has no telemetry_sent count")
if len(lines) != sent: fail.append(f"can/vcan0 has {len(lines)} frames; the bridge sent {bridge['bus']['tx_sent']}, the emulator {emulator[-1:]}")
stamps = [float(l[1:l.index(")")]) for l in lines]
if stamps != sorted(stamps): fail.append("frames not in kernel-time order")
if any(not re.fullmatch(r"\(\d+\.\d{6}\) vcan0 [0-9A-F]{3,8}#[0-9A-F]*", l) for l in lines): fail.append("a line is not candump -L")
print(f"recording: can/vcan0 {len(lines)} frames = bridge {bridge['bus']['tx_sent']} + emulator {emulator[-1:]}")
for m in fail: print("FAIL(recording):", m)
sys.exit(1 if fail else 0)
PY
head -n 1000 "$out_dir/dump.log" >"$out_dir/play.log"
# The replay: the emulator's frames that the bridge received (it started after the emulator),
# cut after a wheel 2 answer (can_replay_check frames).
"$CAN_REPLAY_CHECK" frames "$run_dir/recording.mcap" "$run_dir/bridge_stats.json" "$REPLAY_FRAMES" \
  >"$out_dir/replay.log" || fail=1
profile="$(python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["commands"]["wheel_bridge"].split()
print(c[c.index("--profile") + 1])' "$run_dir/manifest.json")" || fail=1
mkdir -p "$out_dir/replay"
ADCS_VCAN_TIMEOUT_S=300 "$WRAPPER" "$(dirname "$0")/canplayer_guest.sh" "$out_dir/play.log" \
  "$out_dir/captured.log" "$out_dir/replay.log" "$BIN" "$out_dir/replay" "$profile" || fail=1
"$CAN_REPLAY_CHECK" compare "$run_dir/recording.mcap" "$run_dir/bridge_stats.json" "$out_dir/replay/replay.mcap" \
  "$out_dir/replay/replay_bridge_stats.json" "$(cat "$out_dir/replay/canplayer_sent" 2>/dev/null || echo 0)" ||
  fail=1
python3 - "$out_dir/play.log" "$out_dir/captured.log" <<'PY' || fail=1
import sys
want = [l.split(" ", 1)[1] for l in open(sys.argv[1]).read().splitlines()]
lines = [l for l in open(sys.argv[2]).read().splitlines() if l.startswith("(")]
starts = [i for i, l in enumerate(lines) if l.endswith(" 7FF#01")]
ends = [i for i, l in enumerate(lines) if l.endswith(" 7FF#02")]
got = [l.split(" ", 1)[1] for l in lines[starts[-1] + 1:ends[0]]] if starts and ends else []
ok = got == want
print(f"canplayer: {len(want)} recorded frames played back, candump captured {len(got)}"
      + (", the same" if ok else ", NOT the same"))
sys.exit(0 if ok else 1)
PY
exit $fail
