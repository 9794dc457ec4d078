#!/usr/bin/env bash
# The RT loop threads of plant_sim and controller make no blocking I/O: strace follows both
# processes through a 6 s realtime run (100 Hz, DDS domain 124). From the loop's 10th cycle
# to its last, every system call of the thread named adcs_rt_loop must be one of
#   clock_nanosleep  the loop's own wait;
#   sendto, sendmsg  Fast DDS's UDPv4 send of a sample, on a socket set non-blocking
#   (+ setsockopt    (checked); 2.9 sets SO_SNDTIMEO before each send of a best-effort writer;
#    SO_SNDTIMEO)    loopback, a datagram socket: no file, pipe or terminal behind it);
#   futex            a Fast DDS writer's mutex when its event thread holds it.
# Anything else (write/openat/fsync: a log line or a file; read/poll: waiting on input;
# mmap/brk: memory) fails the test, with the calls listed.
# Usage: loop_syscalls_test.sh <bin dir> <source dir>
set -uo pipefail
bin="$1" src="$2"
work="$(mktemp -d /tmp/loop_syscalls.XXXXXX)"
trap 'kill $controller_pid 2>/dev/null; wait 2>/dev/null; [[ -n "${KEEP:-}" ]] || rm -rf "$work"' EXIT
common=(--domain 124 --priority 0 --rate-hz 100 --discovery-timeout 30
        --scenario "$src/deploy/scenarios/nominal.yaml")
strace -f -qq -o "$work/controller.strace" "$bin/controller" "${common[@]}" \
  --controller "$src/deploy/controllers/pd_smc.yaml" --duration 20 >"$work/controller.log" 2>&1 &
controller_pid=$!
strace -f -qq -o "$work/plant.strace" "$bin/plant_sim" "${common[@]}" --duration 6 \
  --csv-every 0.1 --out "$work/out" >"$work/plant.log" 2>&1
plant_rc=$?
kill -TERM "$(pgrep -P $controller_pid | head -1)" 2>/dev/null
wait $controller_pid
if [[ $plant_rc -ne 0 ]]; then
  echo "FAIL: plant_sim exited $plant_rc"; cat "$work/plant.log"; exit 1
fi
python3 - "$work/plant.strace" "$work/controller.strace" <<'EOF'
import re, sys
# Fast DDS's UDP send: sendto (or sendmsg), and before it setsockopt(SO_SNDTIMEO), which 2.9
# sets on every send of a best-effort writer (with an out-of-range value: EDOM); the socket
# must be non-blocking (ioctl FIONBIO, the QoS file's non_blocking_send) for that not to matter.
allowed = {"clock_nanosleep", "sendto", "sendmsg", "futex", "setsockopt", "restart_syscall"}
warmup = 10  # cycles: the first maps the thread's malloc arena (one first allocation)
fail = False
for path in sys.argv[1:]:
    lines = open(path).read().splitlines()
    loop = {m.group(1) for l in lines
            if (m := re.match(r'(\d+) +prctl\(PR_SET_NAME, "adcs_rt_loop"', l))}
    if len(loop) != 1:
        print(f"FAIL: {path}: {len(loop)} loop threads named adcs_rt_loop"); fail = True; continue
    tid = loop.pop()
    nonblocking = {m.group(1) for l in lines if (m := re.match(r'\d+ +ioctl\((\d+), FIONBIO, \[1\]\)', l))}
    calls = []  # (name, line) of each call the loop thread starts; "<... resumed>" skipped
    for l in lines:
        m = re.match(r'(\d+) +([a-z_0-9]+)\(', l)
        if m and m.group(1) == tid:
            calls.append((m.group(2), l))
    sleeps = [i for i, (n, l) in enumerate(calls) if n == "clock_nanosleep" and "TIMER_ABSTIME" in l]
    if len(sleeps) < 100:  # 6 s at 100 Hz is 600 periods: the trace saw the loop run
        print(f"FAIL: {path}: only {len(sleeps)} loop periods traced"); fail = True; continue
    # From the warm-up's end to the last sleep (after it the thread exits).
    window = calls[sleeps[warmup]:sleeps[-1]]
    counts = {}
    for n, _ in window:
        counts[n] = counts.get(n, 0) + 1
    print(f"{path.rsplit('/', 1)[-1]}: loop thread {tid}: {len(sleeps)} absolute sleeps; "
          f"cycles {warmup}..{len(sleeps) - 1}: {counts}; first cycles: "
          f"{sorted({n for n, _ in calls[sleeps[0]:sleeps[warmup]]})}")
    bad = [l for n, l in window if n not in allowed or
           (n == "setsockopt" and "SO_SNDTIMEO" not in l)]
    sent_on = {m.group(1) for n, l in window if n in ("sendto", "sendmsg")
               if (m := re.match(r'\d+ +send(?:to|msg)\((\d+),', l))}
    if bad:
        print(f"FAIL: the loop thread made {len(bad)} other calls:"); fail = True
        for l in bad[:20]:
            print("  " + l[:200])
    if sent_on - nonblocking:
        print(f"FAIL: the loop sends on blocking sockets {sorted(sent_on - nonblocking)}"); fail = True
sys.exit(1 if fail else 0)
EOF
rc=$?
[[ $rc -eq 0 ]] && echo "PASS: the loop threads make no system call but sleep, send and futex"
exit $rc
