#!/bin/bash
# PID 1 of the user-mode Linux guest started by with-vcan.sh (not meant to be run by hand).
# The kernel passes ADCS_VCAN_JOB=<dir> in the environment: the job directory on the host
# filesystem (mounted as the guest's root) with cmd, cwd, env and modules. Writes the command's
# output to out and its exit status to rc, then powers the guest off.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
job="$ADCS_VCAN_JOB"
log="$job/setup-log"

setup() {
  mount -t proc proc /proc
  mount -t sysfs sysfs /sys
  mountpoint -q /dev || mount -t devtmpfs devtmpfs /dev
  mkdir -p /dev/shm /dev/pts
  mount -t tmpfs -o mode=1777 tmpfs /dev/shm       # Fast DDS shared-memory transport
  mount -t devpts devpts /dev/pts
  # What udev/systemd would make: bash process substitution needs /dev/fd.
  [[ -e /dev/fd ]] || ln -s /proc/self/fd /dev/fd
  [[ -e /dev/stdin ]] || ln -s /proc/self/fd/0 /dev/stdin
  [[ -e /dev/stdout ]] || ln -s /proc/self/fd/1 /dev/stdout
  [[ -e /dev/stderr ]] || ln -s /proc/self/fd/2 /dev/stderr
  mount -t tmpfs tmpfs /run
  local m
  m="$(cat "$job/modules")/kernel"
  for ko in drivers/net/can/dev/can-dev.ko net/can/can.ko net/can/can-raw.ko \
            drivers/net/can/vcan.ko net/sched/sch_tbf.ko; do
    insmod "$m/$ko" || return 1
  done
  ip link set up lo || return 1
  ip link add dev vcan0 type vcan || return 1
  ip link set up vcan0 || return 1
}

if setup >"$log" 2>&1; then
  (
    set -a
    # shellcheck disable=SC1091
    source "$job/env"
    set +a
    cd "$(cat "$job/cwd")" || exit 126
    eval "exec $(cat "$job/cmd")"
  ) >"$job/out" 2>&1 </dev/null
  echo $? > "$job/rc.tmp"
else
  echo "with-vcan (guest): setup failed, see below" >"$job/out"
  cat "$log" >>"$job/out"
  echo 125 > "$job/rc.tmp"
fi
sync
mv "$job/rc.tmp" "$job/rc"
sync
echo o > /proc/sysrq-trigger
sleep 30
