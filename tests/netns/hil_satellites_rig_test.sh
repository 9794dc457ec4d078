#!/usr/bin/env bash
# deploy/hil run --satellites N --rig (issue #15): N pairs across the namespaced hosts of a rig,
# every plant_sim_K on the rig's plant host and every controller_K on its controller host.
#   1. discovery server, plain, `satellites: 2` in the rig file: 2 pairs in lockstep;
#   2. static peers, secure (the default across hosts), --satellites 3 overriding the file's 2,
#      --vary seed: 3 pairs in lockstep, every process authenticated, with --record: the
#      recorder, on the monitor's host with the monitor's identity, records every satellite's
#      every step (mcap_tool verify; each pair's commands, counted by its own plant, are in the file).
# Each satellite's trajectory.csv is byte-identical to adcs_sim's of its own scenario copy (a
# 3 s disturbance case): lockstep is deterministic across hosts too. The manifest has each
# pair's commands inside its host's namespace. Bytes and counts only. Namespaces adcs-sr-*,
# subnet 10.77.81.0/24, DDS domain 0 inside them. Usage: hil_satellites_rig_test.sh <bin dir>
set -uo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp -d /tmp/adcs-hil-satellites-rig.XXXXXX)"
trap 'rm -rf "$out"' EXIT
readonly RATE_HZ=100 CSV_EVERY_S=0.1
controller="$repo/deploy/controllers/pd_smc.yaml"
fail=0
sed -e 's/^duration_s: .*/duration_s: 3.0/' -e 's/^  start_s: .*/  start_s: 0.5/' \
  -e 's/^  end_s: .*/  end_s: 2.5/' "$repo/deploy/scenarios/disturbance.yaml" >"$out/short.yaml"
rig() {  # FILE DISCOVERY-YAML: two hosts, plant_sim on sim and the controllers on flight
  cat >"$1" <<YAML
name: sat_rig
network: {subnet: 10.77.81.0/24}
hosts:
  sim:    {address: 10.77.81.11, interface: eth0, namespace: adcs-sr-sim}
  flight: {address: 10.77.81.12, interface: eth0, namespace: adcs-sr-flight}
discovery: $2
place: {plant_sim: sim, controller: flight, monitor: sim}
satellites: 2
YAML
}
rig "$out/server.yaml" "{mode: server, servers: [{host: sim, port: 11811}]}"
rig "$out/static.yaml" "{mode: static}"

for case in server static; do
  opts=(); n=2
  [[ "$case" == static ]] && opts=(--satellites 3 --vary seed --record) n=3
  "$repo/deploy/hil" run --rig "$out/$case.yaml" "${opts[@]}" --scenario "$out/short.yaml" \
    --controller "$controller" --clock lockstep --rate-hz "$RATE_HZ" --csv-every "$CSV_EVERY_S" \
    --priority 0 --plant-priority 0 --build-dir "$bin" --out "$out/$case" >"$out/$case.log" 2>&1; rc=$?
  cat "$out/$case.log"
  [[ $rc -eq 0 ]] || { echo "FAIL($case): deploy/hil exited $rc, expected 0"; fail=1; }
  run="$(ls -d "$out/$case"/*/ 2>/dev/null | head -1)"
  if [[ "$case" == static ]]; then
    "$bin/mcap_tool" verify "$run/recording.mcap" >"$out/verify.log" 2>&1 ||
      { echo "FAIL(static): mcap_tool verify:"; cat "$out/verify.log"; fail=1; }
    grep -q 'recorder: .* 0 dropped' "$run/recorder.log" ||
      { echo "FAIL(static): the recorder reports drops:"; cat "$run/recorder.log"; fail=1; }
    # Its readers are best effort: between half and all of the commands the plants used.
    recorded="$("$bin/mcap_tool" info "$run/recording.mcap" | awk '$2 == "adcs/wheel_torque_command" {print $(NF-1)}')"
    used="$(python3 -c 'import json,sys; print(sum(json.load(open(f))["commands_used"] for f in sys.argv[1:]))' "$run"/satellite-*/plant_stats.json)"
    echo "static: $recorded commands recorded, $used used by the plants"
    [[ -n "$recorded" && -n "$used" ]] && ((used > 0 && 2 * recorded >= used && recorded <= used)) ||
      { echo "FAIL(static): $recorded commands recorded of the plants' $used"; fail=1; }
  fi
  for ((k = 1; k <= n; k++)); do
    "$bin/adcs_sim" --scenario "$run/satellite-$k/scenario.yaml" --controller "$controller" \
      --rate-hz "$RATE_HZ" --csv "$out/ref-$k.csv" --csv-every "$CSV_EVERY_S" >"$out/adcs_sim.log" 2>&1 ||
      { echo "FAIL($case): adcs_sim of satellite $k's copy:"; cat "$out/adcs_sim.log"; fail=1; }
    cmp "$out/ref-$k.csv" "$run/satellite-$k/trajectory.csv" ||
      { echo "FAIL($case): satellite $k's trajectory.csv differs from adcs_sim's of its copy"; fail=1; }
  done
  python3 - "$run" "$case" "$n" <<'PY' || fail=1
import json, os, sys
run, case, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
fail = []
m = json.load(open(os.path.join(run, "manifest.json")))
if m["result"] != "completed": fail.append(f"result {m['result']}: {m['failure']}")
if len(m["satellites"]) != n: fail.append(f"{len(m['satellites'])} satellites")
if m["security"]["on"] != (case == "static"): fail.append(f"security {m['security']}")
for s in m["satellites"]:
    k = s["id"]
    for proc, ns in (("plant_sim", "adcs-sr-sim"), ("controller", "adcs-sr-flight")):
        c = s["commands"][proc]
        if not c.startswith(f"ip netns exec {ns} "): fail.append(f"satellite {k}'s {proc} not in {ns}: {c[:60]}")
        if f"--transport adcs_rig_{proc}_{k} " not in c: fail.append(f"satellite {k}'s {proc} without its own profile")
print(f"{case}: {len(m['satellites'])} satellites {m['result']}, security {m['security']['on']}")
for x in fail: print(f"FAIL({case}):", x)
sys.exit(1 if fail else 0)
PY
done
ip netns list | grep -q adcs-sr- && { echo "FAIL: the rig's namespaces are left"; fail=1; }
[[ $fail -eq 0 ]] && echo "PASS: N pairs across the rig's hosts, each byte-identical to adcs_sim of its own scenario"
exit $fail
