#!/usr/bin/env python3
"""Gives a baseline process's threads (cyclictest's) what the rig's loop threads ask for.

    deploy/bench/match_loop_thread.py PID fifo|other [--fair-slice-ns N]

common/rt/rt_setup.h sets every loop thread's timer slack to 1 ns and, under SCHED_OTHER, asks
the fair scheduler for a 100 us slice. Linux gives a SCHED_OTHER thread 50 us of slack, which
would otherwise be 50 us of each of cyclictest's wake-ups and none of the loop's; the slice
keeps the comparison about the loop, not about its settings (--fair-slice-ns 0: leave the
kernel's slice, as deploy/bench/fair-slice.sh does to measure the slice itself). Waits (at most 2 s) for PID to
start a second thread (cyclictest's measurement thread), then sets every thread of PID. Needs
root or CAP_SYS_NICE for another process's timer slack.
"""
import argparse
import ctypes
import os
import sys
import time

TIMER_SLACK_NS = 1
SYS_SCHED_SETATTR, SYS_SCHED_GETATTR = 314, 315  # x86_64


class SchedAttr(ctypes.Structure):
    """The kernel's struct sched_attr (linux/sched/types.h)."""
    _fields_ = [("size", ctypes.c_uint32), ("policy", ctypes.c_uint32),
                ("flags", ctypes.c_uint64), ("nice", ctypes.c_int32),
                ("priority", ctypes.c_uint32), ("runtime", ctypes.c_uint64),
                ("deadline", ctypes.c_uint64), ("period", ctypes.c_uint64),
                ("util_min", ctypes.c_uint32), ("util_max", ctypes.c_uint32)]


def set_fair_slice(libc, tid, slice_ns):
    attr = SchedAttr()
    if libc.syscall(SYS_SCHED_GETATTR, tid, ctypes.byref(attr), ctypes.sizeof(attr), 0) != 0:
        return f"sched_getattr errno {ctypes.get_errno()}"
    attr.size, attr.flags, attr.runtime = ctypes.sizeof(attr), 0, slice_ns
    if libc.syscall(SYS_SCHED_SETATTR, tid, ctypes.byref(attr), 0) != 0:
        return f"sched_setattr errno {ctypes.get_errno()}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pid", type=int)
    parser.add_argument("policy", choices=("fifo", "other"))
    parser.add_argument("--fair-slice-ns", type=int, default=100_000)
    args = parser.parse_args()
    pid = args.pid
    libc = ctypes.CDLL(None, use_errno=True)
    tasks = f"/proc/{pid}/task"
    end = time.monotonic() + 2.0
    while os.path.isdir(tasks) and len(os.listdir(tasks)) < 2 and time.monotonic() < end:
        time.sleep(0.01)
    for tid in map(int, os.listdir(tasks)):
        with open(f"/proc/{tid}/timerslack_ns", "w") as f:
            f.write(str(TIMER_SLACK_NS))
        if args.policy == "other" and args.fair_slice_ns > 0 and (
                err := set_fair_slice(libc, tid, args.fair_slice_ns)):
            print(f"match_loop_thread: thread {tid}: {err}", file=sys.stderr)


if __name__ == "__main__":
    main()
