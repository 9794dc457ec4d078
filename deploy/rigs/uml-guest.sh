#!/usr/bin/env bash
# deploy/rigs/uml-guest.sh — boots a rig host that is a user-mode Linux guest (a rig file's
# `hosts.NAME.guest: uml`; deploy/rigs/README.md, "The wheel host") and runs one command in it.
# deploy/hil starts it inside the host's namespace, never in the root namespace:
#
#   ip netns exec NS deploy/rigs/uml-guest.sh JOB TAP MAC COMMAND [ARGS...]
#
# The guest is Debian's linux.uml with this machine's filesystem as its root (hostfs), as in
# deploy/vcan/with-vcan.sh, and deploy/vcan/uml-init.sh as its init (can, can-raw and vcan
# loaded, vcan0 up). Its one network interface, eth0 (MAC), is the TAP device TAP, which must
# exist in this namespace (rig.py up makes it and bridges it to the host's link): the guest
# reaches the rig's switch and nothing else. JOB is a fresh folder for the guest's job files
# (cmd, cwd, env, modules, out, rc, console; JOB/stop asks the command to stop).
#
# SIGTERM or SIGINT: JOB/stop is written, so the command inside stops its processes (and they
# write their statistics); the guest gets 4 s to power off, then SIGTERM (user-mode Linux then
# ends at once, with its processes), then SIGKILL. Exit status: the command's; 125 when the
# guest could not run it; 143 when it had to be ended.
set -uo pipefail

die() { echo "uml-guest: $*" >&2; exit 125; }
[[ $# -ge 4 ]] || die "usage: uml-guest.sh JOB TAP MAC COMMAND [ARGS...]"
job="$1" tap="$2" mac="$3"
shift 3
readonly REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
readonly STOP_GRACE_DS=40  # 4 s, in 0.1 s steps

# The safety of the rig: the guest's network is its TAP device, which only a rig namespace has.
[[ "$(readlink /proc/self/ns/net)" != "$(readlink /proc/1/ns/net)" ]] ||
  die "refusing to boot a guest in the root network namespace (start it with ip netns exec)"
ip link show "$tap" >/dev/null 2>&1 || die "no TAP device '$tap' in this namespace"
command -v linux.uml >/dev/null ||
  die "no user-mode Linux: apt-get install user-mode-linux (deploy/install-deps.sh)"
modules_dir="$(find /usr/lib/uml/modules -mindepth 1 -maxdepth 1 -type d | sort | tail -n 1)"
[[ -n "$modules_dir" && -f "$modules_dir/kernel/drivers/net/can/vcan.ko" ]] ||
  die "user-mode Linux has no vcan module under /usr/lib/uml/modules"

mkdir -p "$job" || die "cannot create '$job'"
rm -f "$job/stop" "$job/rc" "$job/rc.tmp"
# What uml-init.sh reads: the command (shell-quoted), cwd, exported environment, modules.
printf '%q ' "$@" >"$job/cmd"
pwd >"$job/cwd"
export -p | grep -v -E '^declare -x (BASHOPTS|SHELLOPTS|BASH_VERSINFO|EUID|PPID|UID)=' >"$job/env"
echo "$modules_dir" >"$job/modules"
: >"$job/out"

uml_pid=""
stop() {
  : >"$job/stop"
  local i asked=$EPOCHREALTIME
  for ((i = 0; i < STOP_GRACE_DS; i++)); do
    if ! kill -0 "$uml_pid" 2>/dev/null; then
      echo "uml-guest: the guest powered off $(awk -v a="$asked" -v b="$EPOCHREALTIME" 'BEGIN{printf "%.1f", b - a}') s after the stop request"
      return
    fi
    sleep 0.1
  done
  echo "uml-guest: the guest did not power off within $((STOP_GRACE_DS / 10)) s: ending it" >&2
  kill -TERM "$uml_pid" 2>/dev/null
  sleep 1
  kill -KILL "$uml_pid" 2>/dev/null
}
trap 'stop_requested=1' INT TERM
stop_requested=""

echo "uml-guest: booting user-mode Linux in namespace $(ip netns identify $$ 2>/dev/null), eth0 = $tap ($mac)"
linux.uml mem="${ADCS_UML_MEM:-1G}" root=/dev/root rootfstype=hostfs rootflags=/ rw quiet \
  init="$REPO/deploy/vcan/uml-init.sh" ADCS_VCAN_JOB="$job" \
  umid="adcs-guest-$$" uml_dir="$job" con=null con0=null,fd:1 "eth0=tuntap,$tap,$mac" \
  </dev/null >"$job/console" 2>&1 &
uml_pid=$!
while kill -0 "$uml_pid" 2>/dev/null; do
  if [[ -n "$stop_requested" ]]; then stop; break; fi
  wait "$uml_pid" 2>/dev/null  # returns early on a trapped signal
done
wait "$uml_pid" 2>/dev/null
cat "$job/out"
if [[ ! -s "$job/rc" ]]; then
  echo "uml-guest: the guest stopped without an exit status; its console:" >&2
  tail -n 40 "$job/console" >&2
  [[ -s "$job/setup-log" ]] && { echo "uml-guest: guest setup log:" >&2; cat "$job/setup-log" >&2; }
  [[ -n "$stop_requested" ]] && exit 143
  exit 125
fi
exit "$(cat "$job/rc")"
