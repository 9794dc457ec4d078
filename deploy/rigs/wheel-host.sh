#!/usr/bin/env bash
# deploy/rigs/wheel-host.sh — the wheel host of a rig, inside its user-mode Linux guest (the
# command deploy/rigs/uml-guest.sh runs there; deploy/rigs/README.md, "The wheel host").
#
#   wheel-host.sh JOB ADDRESS/PREFIX LOG_DIR NAME...
#
# Gives eth0 the host's address (no route beyond the rig's subnet), then starts each process
# NAME, in order, from JOB/NAME.cmd (a shell-quoted command line) with its output in
# LOG_DIR/NAME.log, and waits. When JOB/stop appears (the launcher stops the rig), each gets
# SIGTERM (they write their statistics) and SIGKILL after 3 s. A process that ends by itself
# before that ends the others too. Exit status: 0 when stopped by JOB/stop with every process
# ending cleanly; else the first non-zero exit code (its NAME in the output).
set -uo pipefail
[[ $# -ge 4 ]] || { echo "wheel-host: usage: wheel-host.sh JOB ADDRESS/PREFIX LOG_DIR NAME..." >&2; exit 125; }
job="$1" address="$2" log_dir="$3"
shift 3
readonly KILL_AFTER_DS=30  # 3 s, in 0.1 s steps

ip addr add "$address" dev eth0 && ip link set eth0 up ||
  { echo "wheel-host: cannot give eth0 the address $address" >&2; exit 125; }
echo "wheel-host: eth0 $address; $(ip -br link show vcan0 2>&1)"

declare -A pid_of=() rc_of=()
for name in "$@"; do
  [[ -s "$job/$name.cmd" ]] || { echo "wheel-host: no command for $name ($job/$name.cmd)" >&2; exit 125; }
  eval "exec $(cat "$job/$name.cmd")" </dev/null >>"$log_dir/$name.log" 2>&1 &
  pid_of[$name]=$!
  echo "wheel-host: started $name, pid ${pid_of[$name]}"
done

first_failure="" stopped=""
while :; do
  [[ -e "$job/stop" ]] && { stopped=1; break; }
  for name in "$@"; do
    if ! kill -0 "${pid_of[$name]}" 2>/dev/null; then
      wait "${pid_of[$name]}"; rc_of[$name]=$?
      echo "wheel-host: $name ended by itself with code ${rc_of[$name]} (see $log_dir/$name.log)" >&2
      first_failure="$name"
      break 2
    fi
  done
  sleep 0.1
done

for name in "$@"; do [[ -z "${rc_of[$name]:-}" ]] && kill -TERM "${pid_of[$name]}" 2>/dev/null; done
for ((i = 0; i < KILL_AFTER_DS; i++)); do
  alive=""
  for name in "$@"; do [[ -z "${rc_of[$name]:-}" ]] && kill -0 "${pid_of[$name]}" 2>/dev/null && alive=1; done
  [[ -z "$alive" ]] && break
  sleep 0.1
done
for name in "$@"; do
  [[ -n "${rc_of[$name]:-}" ]] && continue
  kill -KILL "${pid_of[$name]}" 2>/dev/null
  wait "${pid_of[$name]}"; rc_of[$name]=$?
  echo "wheel-host: $name ended with code ${rc_of[$name]}"
  [[ -z "$first_failure" && "${rc_of[$name]}" != 0 ]] && first_failure="$name"
done
# Where a frame or datagram could have been lost in the guest: vcan0's and eth0's drop counters
# and the kernel's input backlog (softnet_stat: per CPU, processed and dropped, hex).
echo "wheel-host: at exit: $(ip -s -o link show vcan0 | tr -s ' ')"
echo "wheel-host: at exit: $(ip -s -o link show eth0 | tr -s ' ')"
echo "wheel-host: at exit: /proc/net/can/stats: $(grep -E 'frames|matches' /proc/net/can/stats 2>&1 | tr -s ' ' | tr '\n' ';')"
echo "wheel-host: at exit: softnet_stat $(awk '{printf "cpu%d processed %s dropped %s; ", NR - 1, $1, $2}' /proc/net/softnet_stat)"
[[ -n "$first_failure" ]] && exit "${rc_of[$first_failure]}"
[[ -n "$stopped" ]] && exit 0
exit 125
