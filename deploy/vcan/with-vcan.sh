#!/usr/bin/env bash
# Runs one command where a SocketCAN interface vcan0 is up.
#
# Usage: deploy/vcan/with-vcan.sh <command> [args...]
#
# 1. If we are root and the host already has vcan0, or can create it (kernel with the vcan
#    module), the command runs directly on the host. (Root is required because the vcan tests
#    take vcan0 down and up and add a qdisc to it.)
# 2. Otherwise (a kernel built without CAN, e.g. many CI runners and containers) it boots
#    Debian's user-mode Linux kernel (package user-mode-linux) with the host filesystem as its
#    root, loads can, can-raw and vcan there, creates vcan0 and runs the command inside it with
#    the same environment and working directory. Output is shown as it is produced and the
#    command's exit status is this script's exit status. Timing inside user-mode Linux is not
#    meaningful; functional results are.
#
# Environment:
#   ADCS_VCAN_FORCE_UML=1   always use user-mode Linux (to test this path on a host with vcan)
#   ADCS_VCAN_UML_MEM       guest memory (default 1G)
#   ADCS_VCAN_TIMEOUT_S     kill the guest after this many seconds (default 900)
#   ADCS_HIL_STOP_GRACE_S   passed on to deploy/hil in the guest (default there 60, not 5)
# Exit status: the command's; 125 when no vcan0 could be provided at all.
set -euo pipefail

readonly IFACE=vcan0
readonly HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

die() { echo "with-vcan: $*" >&2; exit 125; }

[[ $# -ge 1 ]] || die "usage: with-vcan.sh <command> [args...]"

host_has_vcan() {
  [[ "$(id -u)" -eq 0 ]] || return 1
  if ! ip link show "$IFACE" >/dev/null 2>&1; then
    modprobe vcan >/dev/null 2>&1 || true
    ip link add dev "$IFACE" type vcan >/dev/null 2>&1 || return 1
  fi
  ip link set up "$IFACE" >/dev/null 2>&1 || return 1
}

if [[ "${ADCS_VCAN_FORCE_UML:-0}" != 1 ]] && host_has_vcan; then
  exec "$@"
fi

# ---- user-mode Linux path ----
command -v linux.uml >/dev/null || die "no $IFACE on this host and no user-mode Linux; install it: apt-get install user-mode-linux (see deploy/install-deps.sh)"
modules_dir="$(find /usr/lib/uml/modules -mindepth 1 -maxdepth 1 -type d | sort | tail -n 1)"
[[ -n "$modules_dir" && -f "$modules_dir/kernel/drivers/net/can/vcan.ko" ]] \
  || die "user-mode Linux has no vcan module under /usr/lib/uml/modules"

job="$(mktemp -d /tmp/adcs-vcan.XXXXXX)"
uml_pid=""
cleanup() {
  [[ -n "$uml_pid" ]] && kill "$uml_pid" 2>/dev/null || true
  rm -rf "$job"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# What the guest needs: the command (shell-quoted), cwd, exported environment, modules.
# deploy/hil gives its processes 60 s to stop instead of 5: in the guest, on a loaded machine,
# a process's exit can take longer than 5 s (unless the caller set it).
export ADCS_HIL_STOP_GRACE_S="${ADCS_HIL_STOP_GRACE_S:-60}"
printf '%q ' "$@" > "$job/cmd"
pwd > "$job/cwd"
export -p | grep -v -E '^declare -x (BASHOPTS|SHELLOPTS|BASH_VERSINFO|EUID|PPID|UID)=' > "$job/env"
echo "$modules_dir" > "$job/modules"
: > "$job/out"

timeout "${ADCS_VCAN_TIMEOUT_S:-900}" linux.uml mem="${ADCS_VCAN_UML_MEM:-1G}" \
  root=/dev/root rootfstype=hostfs rootflags=/ rw quiet \
  init="$HERE/uml-init.sh" ADCS_VCAN_JOB="$job" \
  umid="adcs-vcan-$$" uml_dir="$job" con=null con0=null,fd:1 \
  </dev/null >"$job/console" 2>&1 &
uml_pid=$!

# Show the command's output live, until the guest is gone.
tail -n +1 -f --pid="$uml_pid" "$job/out" &
tail_pid=$!
wait "$uml_pid" || true
uml_pid=""
wait "$tail_pid" 2>/dev/null || true

if [[ ! -s "$job/rc" ]]; then
  echo "with-vcan: the user-mode Linux guest stopped without an exit status; its console:" >&2
  tail -n 40 "$job/console" >&2
  [[ -s "$job/setup-log" ]] && { echo "with-vcan: guest setup log:" >&2; cat "$job/setup-log" >&2; }
  exit 125
fi
exit "$(cat "$job/rc")"
