#!/usr/bin/env bash
# deploy/hil replay of a realtime run (issue #16): the sensor topics at their recorded spacing.
#   1. deploy/hil run --clock realtime --record (pd_smc, 4 s at 100 Hz: 400 steps): recording.mcap.
#   2. deploy/hil replay RUN into the same preset: exit 0, identical over the seqs answered in
#      both runs (pd_smc is memoryless: the same inputs give the same command, whatever the
#      timing), every recorded sample sent, and at least 5 seqs compared. A seq is compared when
#      each run has a command of that instant's inputs (README: the controller's cycle came after
#      the instant's three samples and before the next instant's), and how many are depends on
#      the host's load only: 231 of 400 on this 2-core host beside other builds, 12 of 118 beside
#      a two-job ASan build (the recorder and the SCHED_OTHER controllers then lose much). So the
#      bound is only "some": each compared seq is a bit-exact match of a command computed anew.
#      replay.csv one row per answered seq, replay.svg, and the answered-sequence fields.
#   3. into pd_beta_smc: exit 4 and a divergence (a seq among the recorded ones, an axis).
#   4. --satellite 2 of this satellite-1 recording: exit 1 naming what is missing; the same run
#      folder with a standby in its manifest (a --standby run): exit 1 naming the standby.
# Counts and bytes, no wall-time bound. DDS domains 85 (the run) and 86 (the replays).
# KEEP=1 keeps the temporary folder (its path is /tmp/adcs-hil-replay-rt.*).
# Usage: hil_replay_realtime_test.sh <bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-replay-rt.XXXXXX)"
trap '[[ -n "${KEEP:-}" ]] || rm -rf "$out"' EXIT
fail=0
hil() { "$repo/deploy/hil" "$@" --build-dir "$bin"; }

# 1. The recorded run.
hil run --record --clock realtime --duration 4 --controller "$repo/deploy/controllers/pd_smc.yaml" \
  --priority 0 --plant-priority 0 --domain 85 --out "$out/runs" >"$out/run.log" 2>&1; rc=$?
run="$(ls -d "$out/runs"/*/ 2>/dev/null | head -1)"; run="${run%/}"
[[ $rc -eq 0 && -s "$run/recording.mcap" ]] ||
  { echo "FAIL: the recorded run exited $rc (recording: $(ls -l "$run/recording.mcap" 2>&1)):"; cat "$out/run.log"; exit 1; }

# Checks one replay's report: check_report DIR EXPECT_IDENTICAL
check_report() {
  python3 - "$@" <<'PY'
import csv, json, os, sys
d, identical = sys.argv[1], sys.argv[2] == "1"
r = json.load(open(os.path.join(d, "replay_report.json")))
rows = list(csv.DictReader(open(os.path.join(d, "replay.csv"))))
fail = []
n = r["attitude_samples_recorded"]
if r.get("clock") != "realtime": fail.append(f"clock {r.get('clock')}")
if r["identical"] != identical: fail.append(f"identical {r['identical']}, expected {identical}: {r['first_divergence']}")
if r["samples_sent"] != r["samples_recorded"]: fail.append(f"{r['samples_sent']} samples sent of {r['samples_recorded']} recorded")
if r["steps_compared"] < 5: fail.append(f"only {r['steps_compared']} seqs compared of {n} attitude samples recorded")
if r["steps_compared"] + r["steps_without_recorded_command"] != r["steps_replayed"]: fail.append("compared + replayed-only != replayed")
if len(rows) != r["steps_replayed"]: fail.append(f"replay.csv has {len(rows)} rows for {r['steps_replayed']} steps")
seqs = [int(x["seq"]) for x in rows]
if seqs != sorted(set(seqs)) or not seqs or seqs[0] < 1: fail.append(f"seqs not increasing from 1: {seqs[:5]}..{seqs[-5:]}")
for key in ("answered_sequence_identical", "answered_sequence_length", "answered_sequence_first_difference",
            "commands_before_first_sample", "samples_late", "max_late_us"):
    if key not in r: fail.append(f"no {key} in the report")
if r["answered_sequence_identical"] != (r["answered_sequence_first_difference"] is None): fail.append("answered-sequence fields disagree")
if not identical:
    dv = r["first_divergence"] or {}
    if not (seqs and seqs[0] <= dv.get("seq", 0) <= seqs[-1] and dv.get("axis") in ("x", "y", "z", "safe_mode")): fail.append(f"first divergence {dv}")
    if not r["max_abs_difference_nm"] > 0: fail.append(f"max difference {r['max_abs_difference_nm']}")
if not os.path.getsize(os.path.join(d, "replay.svg")) > 0: fail.append("no replay.svg")
print(f"{os.path.basename(d)}: {r['samples_sent']} samples sent ({r['samples_late']} late), {r['steps_compared']} of {n} seqs compared, "
      f"identical {r['identical']}, first divergence {r['first_divergence']}, answered sequence identical {r['answered_sequence_identical']}")
for m in fail: print("FAIL:", m)
sys.exit(1 if fail else 0)
PY
}

# 2. Into the same preset: identical over the commonly answered seqs.
hil replay "$run" --domain 86 --out "$out/same" >"$out/same.log" 2>&1; rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: replay into pd_smc exited $rc, expected 0:"; cat "$out/same.log"; fail=1; }
check_report "$out/same" 1 || fail=1
grep -q "hil replay: identical" "$out/same.log" || { echo "FAIL: no 'identical' line:"; cat "$out/same.log"; fail=1; }
grep -q "hil replay: realtime: " "$out/same.log" || { echo "FAIL: no 'realtime' line:"; cat "$out/same.log"; fail=1; }

# 3. Into another preset: a reported divergence.
hil replay "$run" --controller "$repo/deploy/controllers/pd_beta_smc.yaml" --domain 86 \
  --out "$out/other" >"$out/other.log" 2>&1; rc=$?
[[ $rc -eq 4 ]] || { echo "FAIL: replay into pd_beta_smc exited $rc, expected 4:"; cat "$out/other.log"; fail=1; }
check_report "$out/other" 0 || fail=1
grep -q "hil replay: diverged at seq" "$out/other.log" || { echo "FAIL: no 'diverged' line:"; cat "$out/other.log"; fail=1; }

# 4. Another satellite: refused.
hil replay "$run" --satellite 2 --domain 86 --out "$out/sat2" >"$out/bad.log" 2>&1; rc=$?
want="no 'adcs/attitude' sample of satellite 2 (the recording has satellite(s) 1)"
[[ $rc -eq 1 ]] && grep -qF -- "$want" "$out/bad.log" ||
  { echo "FAIL: replay --satellite 2 exited $rc, expected 1 with '$want':"; cat "$out/bad.log"; fail=1; }

mkdir -p "$out/standby"
cp -r "$run/config" "$run/recording.mcap" "$out/standby/"
python3 -c 'import json, sys; m = json.load(open(sys.argv[1])); m["standby"] = {"stats": "controller_standby_stats.json"}; json.dump(m, open(sys.argv[2], "w"))' \
  "$run/manifest.json" "$out/standby/manifest.json"
hil replay "$out/standby" --domain 86 --out "$out/standby-replay" >"$out/standby.log" 2>&1; rc=$?
want="a realtime run with --standby"
[[ $rc -eq 1 ]] && grep -qF -- "$want" "$out/standby.log" ||
  { echo "FAIL: replay of a --standby run exited $rc, expected 1 with '$want':"; cat "$out/standby.log"; fail=1; }

[[ $fail -eq 0 ]] && echo "PASS: a realtime recording replays identically into its (memoryless) preset over the seqs both answered, diverges into pd_beta_smc, another satellite and a --standby run are refused"
exit $fail
