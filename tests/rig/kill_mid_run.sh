# Sourced by the launcher tests that kill a rig process mid-run (hil_supervision_test.sh,
# hil_standby_test.sh, hil_satellites_test.sh).
# kill_mid_run PARENT PLANT_LOG PROCESS AFTER_S: waits until the run folder the launcher made
# under PARENT has PLANT_LOG (relative to it) saying the plant's loop is up (at most 60 s of
# start-up and discovery), sleeps AFTER_S, then SIGKILLs PROCESS, its pid read from the run's
# `pids`. Sets `run` (the run folder) and `kill_epoch` (the time of the kill); returns 1 when the
# run has no pid for PROCESS.
kill_mid_run() {
  local parent="$1" plant_log="$2" process="$3" after_s="$4" pid=""
  for _ in $(seq 600); do
    run="$(ls -d "$parent"/*/ 2>/dev/null | head -1)"
    [[ -n "$run" ]] && grep -q "plant_sim: loop thread" "$run/$plant_log" 2>/dev/null && break
    sleep 0.1
  done
  sleep "$after_s"
  pid="$(awk -v p="$process" '$1 == p {print $2}' "$run/pids" 2>/dev/null)"
  kill_epoch="$(date +%s.%N)"
  [[ -n "$pid" ]] && kill -KILL "$pid"
}
