#!/usr/bin/env bash
# deploy/hil replay (issue #16): a controller re-driven from a lockstep run's recording.mcap.
#   1. deploy/hil run --clock lockstep --record (pd_smc, 40 s at 100 Hz: 4000 steps; the loop's
#      own topics, two chunks of the recorder's 1 MiB): the run folder has recording.mcap, written
#      by the controller (no recorder process), which took every step's sensor set and command.
#   2. deploy/hil replay RUN into the same preset: exit 0, every replayed command identical to
#      the recorded one, one replayed step per recorded sensor set (in order, seqs within the
#      run's 4000 steps; at least half written: a full ring drops, by design), replay.csv one row
#      a step, replay.svg.
#   3. into pd_beta_smc: exit 4 and a reported divergence (seq within the run, an axis).
#   4. the recording cut inside its last chunk (a recorder killed mid-write): exit 0, identical
#      up to the damage (the first chunk's steps), and the message says the file is damaged,
#      at which byte.
#   5. --satellite 2 of this satellite-1 recording, a folder without a manifest, one without a
#      recording: exit 1 with a message naming what is wrong. (A realtime run replays:
#      hil_replay_realtime_test.sh.)
# Bytes and counts, no wall-time bound. DDS domains 82 (the run) and 83 (the replays).
# Usage: hil_record_replay_test.sh <bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-replay.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly STEPS=4000
fail=0
hil() { "$repo/deploy/hil" "$@" --build-dir "$bin"; }

# 1. The recorded run.
hil run --record --clock lockstep --duration 40 --controller "$repo/deploy/controllers/pd_smc.yaml" \
  --priority 0 --plant-priority 0 --domain 82 --out "$out/runs" >"$out/run.log" 2>&1; rc=$?
run="$(ls -d "$out/runs"/*/ 2>/dev/null | head -1)"; run="${run%/}"
[[ $rc -eq 0 && -s "$run/recording.mcap" ]] ||
  { echo "FAIL: the recorded run exited $rc (recording: $(ls -l "$run/recording.mcap" 2>&1)):"; cat "$out/run.log"; exit 1; }
# Without --monitor the loop's own topics: sensor sets and commands, no observer copy, recorded
# by the controller (controller --record): its readers share its participant, so they took every
# sensor set the controller answered (same datagram) and every command it wrote (in-process).
python3 - "$run" <<'PY' || fail=1
import json, os, sys
run = sys.argv[1]
m, c = json.load(open(os.path.join(run, "manifest.json"))), json.load(open(os.path.join(run, "controller_stats.json")))
steps = json.load(open(os.path.join(run, "plant_stats.json")))["control_steps"]
fail = []
if m.get("recording", {}).get("recorded_in") != "controller": fail.append(f"manifest recording {m.get('recording')}")
if "recorder" in m["commands"]: fail.append("a recorder process ran")
ch = c.get("recording", {}).get("channels", {})
sets, cmds = ch.get("adcs/sensor_set", {}), ch.get("adcs/wheel_torque_command", {})
if sets.get("received") != steps: fail.append(f"{sets.get('received')} sensor sets taken of the plant's {steps} steps")
if cmds.get("received") != c["commands"]: fail.append(f"{cmds.get('received')} commands taken of the controller's {c['commands']}")
for name, x in (("sensor_set", sets), ("command", cmds)):
    if x and x["written"] + x["dropped"] != x["received"]: fail.append(f"{name}: written {x['written']} + dropped {x['dropped']} != received {x['received']}")
print(f"recorded in the controller: {sets.get('received')} sensor sets of {steps} steps, {cmds.get('received')} commands of {c['commands']}")
for f in fail: print("FAIL:", f)
sys.exit(1 if fail else 0)
PY
"$bin/mcap_tool" info "$run/recording.mcap" >"$out/info.txt" 2>&1
grep -q " adcs/sensor_set \[" "$out/info.txt" && ! grep -q " adcs/attitude \[" "$out/info.txt" ||
  { echo "FAIL: not the loop's topics alone (sensor sets, no attitude):"; cat "$out/info.txt"; fail=1; }

# Checks one replay's report: check_report DIR EXPECT_IDENTICAL MIN_STEPS DAMAGED
check_report() {
  python3 - "$@" "$STEPS" <<'PY'
import csv, json, os, sys
d, identical, min_steps, damaged, steps = sys.argv[1], sys.argv[2] == "1", int(sys.argv[3]), sys.argv[4] == "1", int(sys.argv[5])
r = json.load(open(os.path.join(d, "replay_report.json")))
rows = list(csv.DictReader(open(os.path.join(d, "replay.csv"))))
fail = []
if r["identical"] != identical: fail.append(f"identical {r['identical']}, expected {identical}: {r['first_divergence']}")
if r["steps_replayed"] != r["sensor_sets_recorded"]: fail.append(f"{r['steps_replayed']} steps replayed of {r['sensor_sets_recorded']} recorded sets")
if r["steps_replayed"] < min_steps: fail.append(f"only {r['steps_replayed']} steps replayed, expected at least {min_steps}")
if len(rows) != r["steps_replayed"]: fail.append(f"replay.csv has {len(rows)} rows for {r['steps_replayed']} steps")
seqs = [int(x["seq"]) for x in rows]
if seqs != sorted(set(seqs)) or (seqs and not 1 <= seqs[0] <= seqs[-1] <= steps): fail.append(f"seqs not increasing within 1..{steps}: {seqs[:5]}..{seqs[-5:]}")
if r["recording_complete"] == damaged: fail.append(f"recording_complete {r['recording_complete']} ({r['recording_damage']!r})")
if damaged and "at byte" not in r["recording_damage"]: fail.append(f"damage does not name a byte: {r['recording_damage']!r}")
if not identical:
    dv = r["first_divergence"] or {}
    if not (1 <= dv.get("seq", 0) <= steps and dv.get("axis") in ("x", "y", "z", "safe_mode")): fail.append(f"first divergence {dv}")
    if not r["max_abs_difference_nm"] > 0: fail.append(f"max difference {r['max_abs_difference_nm']}")
if not os.path.getsize(os.path.join(d, "replay.svg")) > 0: fail.append("no replay.svg")
print(f"{os.path.basename(d)}: {r['steps_replayed']} steps, identical {r['identical']}, first divergence {r['first_divergence']}, damaged {not r['recording_complete']}")
for m in fail: print("FAIL:", m)
sys.exit(1 if fail else 0)
PY
}

# 2. Into the same preset: identical.
hil replay "$run" --domain 83 --out "$out/same" >"$out/same.log" 2>&1; rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: replay into pd_smc exited $rc, expected 0:"; cat "$out/same.log"; fail=1; }
check_report "$out/same" 1 $((STEPS / 2)) 0 || fail=1
grep -q "hil replay: identical" "$out/same.log" || { echo "FAIL: no 'identical' line:"; cat "$out/same.log"; fail=1; }

# 3. Into another preset: a reported divergence.
hil replay "$run" --controller "$repo/deploy/controllers/pd_beta_smc.yaml" --domain 83 \
  --out "$out/other" >"$out/other.log" 2>&1; rc=$?
[[ $rc -eq 4 ]] || { echo "FAIL: replay into pd_beta_smc exited $rc, expected 4:"; cat "$out/other.log"; fail=1; }
check_report "$out/other" 0 $((STEPS / 2)) 0 || fail=1
grep -q "hil replay: diverged at seq" "$out/other.log" || { echo "FAIL: no 'diverged' line:"; cat "$out/other.log"; fail=1; }

# 4. A truncated recording: replayed up to the damage.
cp -r "$run" "$out/cut"
# The offset of the last Chunk record (opcode 0x06): MCAP records are opcode, uint64 length, body.
cut_at="$(python3 - "$run/recording.mcap" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
at, chunks = 8, []
while at + 9 <= len(data):
    op, length = data[at], struct.unpack_from("<Q", data, at + 1)[0]
    if op == 0x06: chunks.append(at)
    if op == 0x0F: break  # Data End
    at += 9 + length
print(chunks[-1] + 100 if len(chunks) >= 2 else "")
PY
)"
[[ -n "$cut_at" ]] || { echo "FAIL: the recording has fewer than 2 chunks: nothing to cut inside the data"; exit 1; }
head -c "$cut_at" "$run/recording.mcap" >"$out/cut/recording.mcap"
hil replay "$out/cut" --domain 83 --out "$out/cut-replay" >"$out/cut.log" 2>&1; rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: replay of the cut recording exited $rc, expected 0:"; cat "$out/cut.log"; fail=1; }
check_report "$out/cut-replay" 1 1 1 || fail=1
grep -q "the recording is damaged (at byte" "$out/cut.log" || { echo "FAIL: the damage is not reported:"; cat "$out/cut.log"; fail=1; }

# 5. Refusals: exit 1 naming what is wrong.
check_refused() {  # check_refused EXPECTED_TEXT ARGS...
  local want="$1"; shift
  hil replay "$@" --domain 83 >"$out/bad.log" 2>&1; local rc=$?
  [[ $rc -eq 1 ]] && grep -qF -- "$want" "$out/bad.log" ||
    { echo "FAIL: replay $* exited $rc, expected 1 with '$want':"; cat "$out/bad.log"; fail=1; }
}
check_refused "no sensor set of satellite 2 (the recording has satellite(s) 1)" "$run" --satellite 2 --out "$out/sat2"
mkdir -p "$out/empty"
check_refused "is not a run folder (no manifest.json)" "$out/empty"
cp -r "$run" "$out/norec" && rm "$out/norec/recording.mcap"
check_refused "has no recording.mcap" "$out/norec"

[[ $fail -eq 0 ]] && echo "PASS: a lockstep recording replays identically into its preset, diverges into another, replays up to its damage, and bad input is refused"
exit $fail
