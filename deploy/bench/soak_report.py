#!/usr/bin/env python3
"""The soak's sampler and its report (deploy/bench/soak.sh runs both).

    soak_report.py sample --launcher PID --build-dir DIR --every S --until S --out DIR
        Every S seconds until S seconds after its start (and while the launcher lives): the
        VmRSS/RssAnon, open fds (ls /proc/PID/fd), Threads (/proc/PID/status) and CPU time of
        every rig process, i.e. every child of the launcher whose executable lies in DIR
        (plant_sim, controller, monitor, wheel_bridge, wheel_emulator), into samples.csv; the
        machine's load (load average, CPU busy share, the other processes' CPU by name) into
        load.csv. Times on CLOCK_MONOTONIC.

    soak_report.py report --work DIR [--out FILE] [--check]
        Per process: least-squares slopes of RSS [MB/h], fds [/h] and threads [/h] over the
        samples after the warm-up, first/last values, CPU share, overruns and deadline misses;
        each deadline miss joined with the host stalls that the SCHED_FIFO 99 cyclictest
        (--spike) measured at the same time (stalls.txt), with the waits of the SCHED_OTHER one
        (stalls_other.txt) and with the end of the run (after plant_sim's loop ended); a
        per-minute table of load, stalls and misses. Markdown on stdout and in --out. --check
        (the CI soak, tests/soak): also asserts the load-independent properties (ci_checks
        below) and exits 1 when one fails.

MB = 10^6 bytes throughout. Deadline misses are located in time by the monitor's loop-timing
records (monitor_loop_timing.csv: each process's cumulative count, ~1 per second) and its
per-second topic rows (monitor_topics.csv: the monitor's own readers); the processes keep no
per-miss timestamps, so a miss is known to within its ~1 s record window.
"""
import argparse
import csv
import datetime
import json
import os
import re
import sys
import time

RIG_NAMES = ("plant_sim", "controller", "wheel_bridge", "wheel_emulator", "monitor")
MB = 1e6
# A miss window is joined with stalls that overlap it widened by this much on each side:
# the miss callback fires one requested deadline (50 ms) after the last sample, the monitor
# receives the LoopTiming record that counts it a little after it is written, and the monitor's
# start is placed on CLOCK_MONOTONIC from its log line's millisecond timestamp.
JOIN_MARGIN_S = 0.25
MONITOR_ROWS = 20  # the monitor's readers' miss windows listed one by one; the rest summed


# ----------------------------------------------------------------------------- sampling
def read_status(pid):
    out = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            k, _, v = line.partition(":")
            if k in ("VmRSS", "RssAnon", "Threads", "PPid", "State"):
                out[k] = v.split()[0] if v.split() else ""
    return out


def cpu_seconds(pid, tick):
    with open(f"/proc/{pid}/stat") as f:
        rest = f.read().rsplit(")", 1)[1].split()
    return (int(rest[11]) + int(rest[12])) / tick  # utime + stime


def comm_and_ppid(pid):
    with open(f"/proc/{pid}/stat") as f:
        s = f.read()
    comm = s[s.index("(") + 1:s.rindex(")")]
    rest = s.rsplit(")", 1)[1].split()
    return comm, int(rest[1]), (int(rest[11]) + int(rest[12]))


def all_pids():
    return [int(p) for p in os.listdir("/proc") if p.isdigit()]


def launcher_alive(pid):
    try:
        return read_status(pid).get("State", "Z") not in ("Z", "X")
    except OSError:
        return False


def rig_processes(launcher, build_dir):
    """{pid: name} of the launcher's children that run an executable from build_dir."""
    found = {}
    for pid in all_pids():
        try:
            _, ppid, _ = comm_and_ppid(pid)
            if ppid != launcher:
                continue
            exe = os.readlink(f"/proc/{pid}/exe")
            exe = os.path.realpath(exe[:-len(" (deleted)")] if exe.endswith(" (deleted)") else exe)
        except OSError:
            continue
        if os.path.dirname(exe) == build_dir and os.path.basename(exe) in RIG_NAMES:
            found[pid] = os.path.basename(exe)
    return found


def cpu_totals():
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    idle = fields[3] + fields[4]  # idle + iowait
    return sum(fields[:8]), idle


def cmd_sample(a):
    tick = os.sysconf("SC_CLK_TCK")
    build_dir = os.path.realpath(a.build_dir)
    exclude = {int(p) for p in (a.exclude or "").split(",") if p.strip().isdigit()}  # the probes
    t_start = time.clock_gettime(time.CLOCK_MONOTONIC)
    os.makedirs(a.out, exist_ok=True)
    samples = open(os.path.join(a.out, "samples.csv"), "w", newline="")
    load = open(os.path.join(a.out, "load.csv"), "w", newline="")
    sw, lw = csv.writer(samples), csv.writer(load)
    sw.writerow(["t_mono_s", "process", "pid", "rss_kb", "rss_anon_kb", "fds", "threads", "cpu_s"])
    lw.writerow(["t_mono_s", "load1", "load5", "cpu_busy_frac", "rig_cpu_frac", "top_other"])
    prev_cpu = cpu_totals()
    prev_proc = {}  # pid -> (comm, ticks): the other processes' CPU since the last sample
    prev_rig_cpu = {}
    ncpu = os.cpu_count() or 1
    times = [k * a.every for k in range(int(a.until // a.every) + 1) if k * a.every < a.until]
    times.append(a.until)  # one sample just before the end, before shutdown's allocations
    last_t = t_start
    for offset in times:
        target = t_start + offset
        while time.clock_gettime(time.CLOCK_MONOTONIC) < target:
            if not launcher_alive(a.launcher):
                return 0
            time.sleep(min(0.5, max(0.0, target - time.clock_gettime(time.CLOCK_MONOTONIC))))
        if not launcher_alive(a.launcher):
            return 0
        now = time.clock_gettime(time.CLOCK_MONOTONIC)
        rig = rig_processes(a.launcher, build_dir)
        rig_cpu = {}
        for pid, name in sorted(rig.items(), key=lambda kv: kv[1]):
            try:
                st = read_status(pid)
                fds = len(os.listdir(f"/proc/{pid}/fd"))
                cs = cpu_seconds(pid, tick)
            except OSError:
                continue  # ended between the scan and the read
            rig_cpu[pid] = cs
            sw.writerow([f"{now:.3f}", name, pid, st.get("VmRSS", ""), st.get("RssAnon", ""), fds,
                         st.get("Threads", ""), f"{cs:.2f}"])
        samples.flush()
        # The machine: load, CPU busy share since the last sample, and who else used the CPU.
        with open("/proc/loadavg") as f:
            l1, l5 = f.read().split()[:2]
        cpu = cpu_totals()
        dt_total, dt_idle = cpu[0] - prev_cpu[0], cpu[1] - prev_cpu[1]
        busy = 1.0 - dt_idle / dt_total if dt_total > 0 else 0.0
        prev_cpu = cpu
        wall = max(now - last_t, 1e-3)
        rig_frac = sum(c - prev_rig_cpu.get(p, c) for p, c in rig_cpu.items()) / wall / ncpu
        prev_rig_cpu, last_t = rig_cpu, now
        by_comm, procs = {}, {}
        for pid in all_pids():
            try:
                comm, _, ticks = comm_and_ppid(pid)
            except (OSError, IndexError, ValueError):
                continue
            procs[pid] = (comm, ticks)
            if pid in rig or pid == os.getpid() or pid in exclude:
                continue
            old = prev_proc.get(pid)
            d = ticks - (old[1] if old and old[0] == comm else 0) if prev_proc else 0
            if d > 0:
                by_comm[comm] = by_comm.get(comm, 0) + d
        prev_proc = procs
        top = sorted(by_comm.items(), key=lambda kv: -kv[1])[:3]
        top_s = " ".join(f"{c}:{100.0 * t / tick / wall / ncpu:.0f}%" for c, t in top)
        lw.writerow([f"{now:.3f}", l1, l5, f"{busy:.3f}", f"{rig_frac:.3f}", top_s])
        load.flush()
    return 0


# ----------------------------------------------------------------------------- report
def lsq_slope(xs, ys):
    n = len(xs)
    if n < 2:
        return 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def log_lines_mono(log_path, pattern, real_minus_mono):
    """[(CLOCK_MONOTONIC [s], match)] of the spdlog lines (local-time ms stamps) matching pattern."""
    stamp = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3})\]")
    pat, out = re.compile(pattern), []
    try:
        with open(log_path, errors="replace") as f:
            for line in f:
                m, ms = pat.search(line), stamp.match(line)
                if m and ms:
                    t = datetime.datetime.strptime(ms.group(1), "%Y-%m-%d %H:%M:%S.%f")
                    out.append((time.mktime(t.timetuple()) + t.microsecond / 1e6 - real_minus_mono, m))
    except OSError:
        pass
    return out


def log_start_mono(log_path, real_minus_mono):
    """CLOCK_MONOTONIC of the monitor's 'monitor: domain' line, the start of its t_s axis."""
    lines = log_lines_mono(log_path, r"monitor: domain", real_minus_mono)
    return lines[0][0] if lines else None


def read_stalls(path, threshold_us):
    """cyclictest --spike lines 'T: 0 Spike: 5227: TS: 705202477' -> [(start_s, end_s, lat_ms)]
    on CLOCK_MONOTONIC, and the per-thread summary lines (cycles, max)."""
    spikes, threads = [], []
    spike = re.compile(r"T:\s*(\d+)\s+Spike:\s*(\d+):\s*TS:\s*(\d+)")
    summ = re.compile(r"T:\s*(\d+)\s+\(\s*\d+\)\s+P:\s*(\d+).*C:\s*(\d+).*Max:\s*(\d+)")
    try:
        with open(path, errors="replace") as f:
            for line in f:
                m = spike.search(line)
                if m:
                    lat = int(m.group(2))
                    if lat > threshold_us:
                        end = int(m.group(3)) / 1e6
                        spikes.append((end - lat / 1e6, end, lat / 1e3))
                    continue
                m = summ.search(line)
                if m:
                    threads.append({"thread": int(m.group(1)), "prio": int(m.group(2)),
                                    "cycles": int(m.group(3)), "max_us": int(m.group(4))})
    except OSError:
        return None, []
    spikes.sort()
    # One stall seen by both CPUs' threads (or overlapping late wake-ups) is one event.
    events = []
    for s, e, lat in spikes:
        if events and s <= events[-1][1]:
            ps, pe, pl = events[-1]
            events[-1] = (ps, max(pe, e), max(pl, lat))
        else:
            events.append((s, e, lat))
    return events, threads


def read_loop_timing(path):
    """{process: [(t_s, cycles, overruns, deadline_misses, wake_max_ns, exec_max_ns)]} from
    monitor_loop_timing.csv (the maxima over the record's ~1 s window)."""
    rows = {}
    try:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                rows.setdefault(r["process"], []).append(
                    (float(r["t_s"]), int(r["cycles"]), int(r["overruns"]), int(r["deadline_misses"]),
                     int(r["wake_max_ns"]), int(r["exec_max_ns"])))
    except OSError:
        pass
    for v in rows.values():
        v.sort()
    return rows


def read_topic_misses(path):
    """{topic: [(t_s, cumulative matched deadline misses)]} from monitor_topics.csv."""
    rows = {}
    try:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                rows.setdefault(r["topic"], []).append((float(r["t_s"]), int(r["deadline_misses"])))
    except OSError:
        pass
    return rows


def increments(series, col, first_window_s=1.0):
    """(t_from, t_to, n) for each record window in which the cumulative column rose."""
    out, prev_t, prev_v = [], None, 0
    for row in series:
        t, v = row[0], row[col]
        if v > prev_v:
            out.append((prev_t if prev_t is not None else t - first_window_s, t, v - prev_v))
        prev_t, prev_v = t, v
    return out


def fmt(x, nd=2):
    return f"{x:.{nd}f}"


def cmd_report(a):
    work = a.work
    meta = load_json(os.path.join(work, "meta.json")) or {}
    run = meta.get("run_dir") or ""
    warmup, every = float(meta.get("warmup_s", 60)), float(meta.get("every_s", 60))
    duration = float(meta.get("duration_s", 0))
    stall_us = int(meta.get("stall_us", 5000))
    manifest = load_json(os.path.join(run, "manifest.json")) or {}
    plant = load_json(os.path.join(run, "plant_stats.json")) or {}
    ctrl = load_json(os.path.join(run, "controller_stats.json")) or {}
    mon = load_json(os.path.join(run, "monitor", "monitor_summary.json")) or {}
    t0 = log_start_mono(os.path.join(run, "monitor.log"), float(meta.get("real_minus_mono_s", 0)))
    t0_known = t0 is not None

    samples = {}
    with open(os.path.join(work, "samples.csv"), newline="") as f:
        for r in csv.DictReader(f):
            samples.setdefault(r["process"], []).append(r)
    if t0 is None:  # no monitor log line: the first sample stands in for the start
        t0 = min(float(r["t_mono_s"]) for rs in samples.values() for r in rs) if samples else 0.0
    loads = []
    try:
        with open(os.path.join(work, "load.csv"), newline="") as f:
            loads = list(csv.DictReader(f))
    except OSError:
        pass

    # -- per process: slopes after the warm-up, first/last values
    end_s = duration - 2.0 if duration > 0 else float("inf")  # leave out the shutdown
    rows, checks, per = [], [], {}
    for name in RIG_NAMES:
        rs = samples.get(name)
        if not rs:
            continue
        use = [r for r in rs if warmup <= float(r["t_mono_s"]) - t0 <= end_s]
        if len(use) < 2:
            use = rs[-2:] if len(rs) >= 2 else rs
        th = [(float(r["t_mono_s"]) - t0) / 3600.0 for r in use]
        rss = [int(r["rss_kb"]) * 1024 / MB for r in use]
        fds = [int(r["fds"]) for r in use]
        thr = [int(r["threads"]) for r in use]
        cpu = [float(r["cpu_s"]) for r in use]
        span_s = (th[-1] - th[0]) * 3600.0
        p = {"n": len(use), "span_s": span_s, "pids": sorted({r["pid"] for r in use}),
             "rss": rss, "fds": fds, "thr": thr, "t_s": [x * 3600.0 for x in th],
             "rss_slope": lsq_slope(th, rss), "fds_slope": lsq_slope(th, fds),
             "thr_slope": lsq_slope(th, thr),
             "cpu_pct": 100.0 * (cpu[-1] - cpu[0]) / span_s if span_s > 0 else 0.0,
             "rss_start": int(rs[0]["rss_kb"]) * 1024 / MB}
        per[name] = p

    overruns = {"plant_sim": plant.get("timing", {}).get("overruns"),
                "controller": ctrl.get("timing", {}).get("overruns")}
    misses_total = {
        "plant_sim": (plant.get("command_deadline_misses") or 0)
                     + (plant.get("sensor_offered_deadline_misses") or 0)
                     + ((plant.get("measured_wheels") or {}).get("deadline_misses") or 0),
        "controller": ctrl.get("deadline_misses") or 0,
        "monitor": sum((t.get("deadline_misses") or 0) for t in (mon.get("topics") or {}).values())
                   + ((mon.get("loop_timing_topic") or {}).get("deadline_misses") or 0),
    }
    miss_detail = {
        "plant_sim": f"command {plant.get('command_deadline_misses', '?')}, offered "
                     f"{plant.get('sensor_offered_deadline_misses', '?')}",
        "controller": "sensor inputs",
        "monitor": ", ".join(f"{k} {v.get('deadline_misses', 0)}"
                             for k, v in (mon.get("topics") or {}).items() if v.get("deadline_misses")) or "its readers",
    }

    # -- deadline misses located in time, joined with the stalls
    stalls, ct_threads = read_stalls(os.path.join(work, "stalls.txt"), stall_us)
    lt = read_loop_timing(os.path.join(run, "monitor", "monitor_loop_timing.csv"))
    tm = read_topic_misses(os.path.join(run, "monitor", "monitor_topics.csv"))
    located = []  # (t_from_s, t_to_s, who, n)
    for proc, series in lt.items():
        for f_, t_, n in increments(series, 3):
            located.append((f_, t_, proc, n))
    by_window = {}  # the monitor's readers: one row per tick window, the topics named in it
    for topic, series in tm.items():
        for f_, t_, n in increments(series, 1):
            by_window.setdefault((f_, t_), []).append((topic, n))
    for (f_, t_), items in by_window.items():
        located.append((f_, t_, "monitor readers (" + ", ".join(f"{k} {v}" for k, v in sorted(items)) + ")",
                        sum(v for _, v in items)))
    # Misses after a process's last loop-timing record: their window runs to the process's own
    # last log line.
    rmm = float(meta.get("real_minus_mono_s", 0))
    for proc, total in (("plant_sim", plant.get("command_deadline_misses")), ("controller", ctrl.get("deadline_misses"))):
        series = lt.get(proc)
        if not series or total is None or total <= series[-1][3]:
            continue
        last_line = log_lines_mono(os.path.join(run, f"{proc}.log"), r"\S", rmm)
        t_stop = (last_line[-1][0] - t0) if last_line else series[-1][0] + 1.0
        located.append((series[-1][0], max(t_stop, series[-1][0]), proc + " (after its last record)",
                        total - series[-1][3]))
    located.sort()
    # The end of the run: plant_sim's loop ends within a second of its last loop-timing record
    # and it publishes nothing more, but it writes its outputs before it exits (its 'finished'
    # line), and the controller and the monitor, still matched to it, count misses meanwhile.
    finished = log_lines_mono(os.path.join(run, "plant_sim.log"), r"plant_sim: finished at", rmm)
    plant_exit = finished[-1][0] - t0 if finished else None
    plant_loop_end = lt["plant_sim"][-1][0] if lt.get("plant_sim") else None
    delays, _ = read_stalls(os.path.join(work, "stalls_other.txt"), stall_us)
    joined, other_only, end_only = [], 0, 0
    for f_, t_, who, n in located:
        lo, hi = t0 + f_ - JOIN_MARGIN_S, t0 + t_ + JOIN_MARGIN_S
        hits = [s for s in (stalls or []) if s[1] >= lo and s[0] <= hi]
        ohits = [s for s in (delays or []) if s[1] >= lo and s[0] <= hi]
        at_end = plant_loop_end is not None and f_ >= plant_loop_end - 0.05
        if not hits and at_end:
            end_only += n
        elif not hits and ohits:
            other_only += n
        joined.append((f_, t_, who, n, len(hits), max((h[2] for h in hits), default=0.0),
                       max((h[2] for h in ohits), default=0.0), at_end))
    located_by = {}
    for _, _, who, n, *_ in joined:
        key = "monitor" if who.startswith("monitor readers") else who.split()[0]
        located_by[key] = located_by.get(key, 0) + n
    unexplained = sum(j[3] for j in joined if j[4] == 0)
    rig_joined = [j for j in joined if not j[2].startswith("monitor readers")]
    rig_unexplained = sum(j[3] for j in rig_joined if j[4] == 0)
    rig_end = sum(j[3] for j in rig_joined if j[4] == 0 and j[7])
    rig_total = misses_total["plant_sim"] + misses_total["controller"]
    unlocated = {k: v - located_by.get(k, 0) for k, v in misses_total.items() if v - located_by.get(k, 0) > 0}

    # -- per minute
    minutes = {}
    def minute(m):
        return minutes.setdefault(m, {"stalls": 0, "longest": 0.0, "other": 0, "olongest": 0.0,
                                      "misses": 0, "ovr": {}})
    for s in stalls or []:
        d = minute(int((s[1] - t0) // 60))
        d["stalls"] += 1
        d["longest"] = max(d["longest"], s[2])
    for s in delays or []:
        d = minute(int((s[1] - t0) // 60))
        d["other"] += 1
        d["olongest"] = max(d["olongest"], s[2])
    for j in joined:
        minute(int(j[1] // 60))["misses"] += j[3]
    for proc, series in lt.items():
        for f_, t_, n in increments(series, 2):
            d = minute(int(t_ // 60))
            d["ovr"][proc] = d["ovr"].get(proc, 0) + n
    load_by_min = {}
    for r in loads:
        load_by_min[int((float(r["t_mono_s"]) - t0) // 60)] = r

    # ---------------------------------------------------------------- Markdown
    L = []
    commit = meta.get("commit", "?") + (" (working tree with uncommitted changes)" if meta.get("dirty") else "")
    dur_real = (float(loads[-1]["t_mono_s"]) - t0) if loads else 0.0
    L.append(f"# Soak, {meta.get('date', '?')}: {duration / 60:g} min realtime run with the monitor\n")
    L.append(f"- Commit `{commit}`. Command: `{meta.get('command', '?')}`. "
             f"Executables (copied from the build dir at the start; mtime): {meta.get('binaries_built', '?')}.")
    if manifest:
        run_s = f"{manifest.get('result', '?')} ({manifest.get('scheduling_obtained', {})})"
    else:
        try:
            last = [l.strip() for l in open(os.path.join(work, "hil.out")) if l.strip()][-1]
        except (OSError, IndexError):
            last = "?"
        run_s = (f"launcher exit {meta.get('hil_rc', '?')} without a manifest (its last line: `{last}`); "
                 f"plant_sim completed: {plant.get('completed', '?')} after {plant.get('wall_time_s', 0):.1f} s, "
                 f"scheduling {plant.get('sched', '?')} / controller {ctrl.get('sched', '?')}")
    L.append(f"- Machine: {meta.get('machine', '?')}. Run: {run_s}, scenario `{meta.get('scenario', '?')}` "
             f"with the plant's --duration {duration:g} s at {meta.get('rate_hz', '?')} Hz, "
             f"domain {meta.get('domain', '?')}, run folder `{run}`.")
    if loads:
        l1 = [float(r["load1"]) for r in loads]
        busy = [float(r["cpu_busy_frac"]) for r in loads[1:]] or [0.0]
        rigc = [float(r["rig_cpu_frac"]) for r in loads[1:]] or [0.0]
        others = {}
        for r in loads[1:]:
            for item in r["top_other"].split():
                c, _, pct = item.rpartition(":")
                others[c] = others.get(c, 0.0) + float(pct.rstrip("%"))
        top = sorted(others.items(), key=lambda kv: -kv[1])[:4]
        L.append(f"- Load over the run (sampled every {every:g} s): load average (1 min) mean "
                 f"{sum(l1) / len(l1):.2f}, max {max(l1):.2f}; both CPUs busy "
                 f"{100 * sum(busy) / len(busy):.0f} % on average (max {100 * max(busy):.0f} %), "
                 f"the rig's own share {100 * sum(rigc) / len(rigc):.1f} %; others, by average "
                 f"share of the machine: " + (", ".join(f"{c} {v / max(len(loads) - 1, 1):.0f} %" for c, v in top) or "none") + ".")
    if stalls is None:
        L.append("- Stall probe: none ran (cyclictest missing or refused); misses cannot be joined.")
    else:
        ct = ", ".join(f"thread {t['thread']} P{t['prio']} {t['cycles']} cycles, max {t['max_us'] / 1000:.1f} ms"
                       for t in ct_threads) or "no summary"
        L.append(f"- Host-stall probe: cyclictest, one SCHED_FIFO 99 thread per CPU at 1 ms "
                 f"(`{meta.get('probe_command', '?')}`), every wake-up later than "
                 f"{stall_us / 1000:g} ms kept with its CLOCK_MONOTONIC time: {len(stalls)} stalls "
                 f"(overlapping late wake-ups of both threads counted once), longest "
                 f"{max((s[2] for s in stalls), default=0):.1f} ms ({ct}). A SCHED_FIFO 99 thread "
                 f"waits only when the whole CPU does (the host stops the VM, or the kernel does not preempt).")
        if delays is not None:
            L.append(f"- SCHED_OTHER probe, beside it (`{meta.get('other_probe_command', '?')}`): "
                     f"{len(delays)} wake-ups later than {stall_us / 1000:g} ms, longest "
                     f"{max((s[2] for s in delays), default=0):.1f} ms: what an ordinary thread "
                     f"(the monitor's) waited for a CPU under the same load.")
    if not t0_known:
        L.append("- (The monitor's start was not found in monitor.log: times are relative to the first sample.)")
    L.append("")
    L.append(f"Slopes: least squares over the samples from {warmup:g} s (after the warm-up) to the end, "
             "first → last of those samples; 1 MB = 10^6 B.\n")
    L.append("| process | samples | RSS first → last [MB] | RSS slope [MB/h] | fds first → last | fds slope [/h] "
             "| threads first → last | threads slope [/h] | CPU [% of one] | overruns | deadline misses |")
    L.append("|---|---:|---|---:|---|---:|---|---:|---:|---:|---|")
    for name, p in per.items():
        o = overruns.get(name)
        L.append(f"| {name} | {p['n']} | {p['rss'][0]:.2f} → {p['rss'][-1]:.2f} | {p['rss_slope']:+.3f} "
                 f"| {p['fds'][0]} → {p['fds'][-1]} | {p['fds_slope']:+.2f} | {p['thr'][0]} → {p['thr'][-1]} "
                 f"| {p['thr_slope']:+.2f} | {p['cpu_pct']:.1f} | {'—' if o is None else o} "
                 f"| {misses_total.get(name, '—')} ({miss_detail.get(name, '')}) |")
    L.append("")
    rss_ok = all(abs(p["rss_slope"]) < 1.0 for p in per.values())
    flat_ok = all(p["fds"][0] == p["fds"][-1] and p["thr"][0] == p["thr"][-1] for p in per.values())
    n_miss = sum(misses_total.values())
    L.append("- Targets: RSS growth below 1 MB/h per process: " + ("met" if rss_ok else "NOT met: " + ", ".join(
        f"{k} {p['rss_slope']:+.2f} MB/h" for k, p in per.items() if abs(p['rss_slope']) >= 1.0)) +
        "; fds and threads flat: " + ("met" if flat_ok else "NOT met") +
        f"; deadline misses not explained by a host stall: {unexplained} of {n_miss} "
        + ("(none located)" if not joined else f"({sum(j[3] for j in joined)} located in {len(joined)} windows"
           + (f"; {end_only} of the unexplained at the end of the run, after plant_sim's loop had ended" if end_only else "")
           + (f"; {other_only} of the unexplained fall where the SCHED_OTHER probe waited > {stall_us / 1000:g} ms" if other_only else "")
           + ")") + ".")
    L.append(f"- Of them, plant_sim's and controller's own: {rig_unexplained} of {rig_total} not explained by a host "
             f"stall ({rig_end} of these at the end of the run, {rig_unexplained - rig_end} during it); "
             f"the monitor's readers: {unexplained - rig_unexplained} of {misses_total['monitor']}.")
    if stalls is not None:
        long_stalls = sum(1 for s_ in stalls if s_[2] >= 40.0)
        L.append(f"- Host stalls of 40 ms or more (the writers' offered deadline, so each can cost every "
                 f"sensor writer one offered miss): {long_stalls}; plant_sim's offered misses, which "
                 f"only its stats JSON counts: {plant.get('sensor_offered_deadline_misses', '?')} "
                 f"(3 sensor writers).")
    L.append(f"- Fail-safe episodes: plant_sim zero-torque {plant.get('zero_torque_episodes', '?')} "
             f"({plant.get('zero_torque_steps', '?')} steps), controller safe mode "
             f"{ctrl.get('safe_mode_episodes', '?')} ({ctrl.get('safe_mode_commands', '?')} commands); "
             f"plant caught-up steps {plant.get('caught_up_steps', '?')}; memory locked: plant "
             f"{plant.get('memory_locked', '?')}, controller {ctrl.get('memory_locked', '?')}.")
    if unlocated:
        L.append("- Not located in time (only totals in the stats JSON, after the monitor's last record, "
                 "or on a topic the monitor keeps no rows for): " + ", ".join(f"{k} {v}" for k, v in unlocated.items()) + ".")
    L.append("")
    if joined:
        L.append("Every deadline miss, by the ~1 s record window that counted it (t from the monitor's start), "
                 f"and the stalls > {stall_us / 1000:g} ms overlapping it (±{JOIN_MARGIN_S} s):\n")
        L.append("| window t [s] | who | misses | host stalls in window | longest [ms] | longest SCHED_OTHER wait [ms] "
                 "| its loop's max wake-up latency / execution time in the window [ms] | explained by a host stall |")
        L.append("|---|---|---:|---:|---:|---:|---|---|")
        def loop_max(who, t_):
            series = lt.get(who.split()[0])
            if not series:
                return "—"
            r = min(series, key=lambda x: abs(x[0] - t_))
            return f"{r[4] / 1e6:.1f} / {r[5] / 1e6:.1f}"
        # Every window of plant_sim's and controller's misses; the monitor's readers' up to a cap.
        mon_rows = [j for j in joined if j[2].startswith("monitor readers")]
        shown_mon = set(id(j) for j in mon_rows[:MONITOR_ROWS])
        for j in joined:
            f_, t_, who, n, k, lmax, omax, at_end = j
            if who.startswith("monitor readers") and id(j) not in shown_mon:
                continue
            if k:
                why = "yes"
            elif at_end:
                why = (f"**no**: the end of the run (plant_sim's loop had ended after {plant_loop_end:.1f} s"
                       + (f"; it exited at {plant_exit:.1f} s)" if plant_exit is not None else ")"))
            else:
                why = "**no** (SCHED_OTHER waits only)" if omax else "**no**"
            L.append(f"| {f_:.1f} – {t_:.1f} | {who} | {n} | {k} | {lmax:.1f} | {omax:.1f} | {loop_max(who, t_)} | {why} |")
        if len(mon_rows) > MONITOR_ROWS:
            rest = mon_rows[MONITOR_ROWS:]
            L.append(f"| … | monitor readers, {len(rest)} more windows | {sum(j[3] for j in rest)} "
                     f"| {sum(1 for j in rest if j[4])} with a stall | | | | |")
        L.append("")
    if minutes or load_by_min:
        L.append(f"Per minute (from the monitor's start): load, stalls > {stall_us / 1000:g} ms, deadline misses, loop overruns.\n")
        procs = sorted({p for d in minutes.values() for p in d["ovr"]} | {"plant_sim", "controller"})
        L.append("| minute | load (1 min) | CPUs busy | host stalls | longest [ms] | SCHED_OTHER waits | longest [ms] | deadline misses | "
                 + " | ".join(f"{p} overruns" for p in procs) + " |")
        L.append("|---:|---:|---:|---:|---:|---:|---:|---:|" + "---:|" * len(procs))
        for m in sorted(set(minutes) | set(load_by_min)):
            if m < 0:
                continue
            d = minute(m)
            lr = load_by_min.get(m)
            busy_s = f"{100 * float(lr['cpu_busy_frac']):.0f} %" if lr else "—"
            L.append(f"| {m} | {lr['load1'] if lr else '—'} | {busy_s} "
                     f"| {d['stalls']} | {d['longest']:.1f} | {d['other']} | {d['olongest']:.1f} | {d['misses']} | "
                     + " | ".join(str(d["ovr"].get(p, 0)) for p in procs) + " |")
        L.append("")
    text = "\n".join(L) + "\n"

    # ---------------------------------------------------------------- CI checks
    ok = True
    if a.check:
        locked = {"plant_sim": plant.get("memory_locked"), "controller": ctrl.get("memory_locked"),
                  "monitor": True}
        checks = ci_checks(meta, manifest, per, lt, warmup, locked)
        text += "\nCI checks (tests/soak):\n\n" + "\n".join(
            f"- {'PASS' if c_ok else 'FAIL'}: {msg}" for c_ok, msg in checks) + "\n"
        ok = all(c_ok for c_ok, _ in checks)
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    return 0 if ok else 1


# The CI soak (2 min on a shared, possibly busy 2-core machine) asserts what load does not
# change: the run completes, no rig process restarts or dies, fds and threads do not change
# after the warm-up, RSS after the warm-up grows by less than a generous bound, and the
# monitor's loop-timing records, which locate the deadline misses, keep coming from both rig
# processes. No latency, miss count or stall figure is asserted: those follow the load.
RSS_BOUND_MB = 2.0  # over the measured span after the warm-up (90 s in CI); see ci_checks


def ci_checks(meta, manifest, per, lt, warmup, locked):
    out = []
    out.append((manifest.get("result") == "completed" and meta.get("hil_rc") == 0,
                f"the run completed (launcher exit {meta.get('hil_rc')}, result {manifest.get('result')})"))
    for name in ("plant_sim", "controller", "monitor"):
        p = per.get(name)
        if p is None:
            out.append((False, f"{name} was sampled"))
            continue
        out.append((p["n"] >= 3 and len(p["pids"]) == 1,
                    f"{name}: one process (pid {','.join(p['pids'])}) in all {p['n']} samples after the warm-up"))
        out.append((max(p["fds"]) == min(p["fds"]),
                    f"{name}: open fds constant after the warm-up ({min(p['fds'])}..{max(p['fds'])})"))
        out.append((max(p["thr"]) == min(p["thr"]),
                    f"{name}: threads constant after the warm-up ({min(p['thr'])}..{max(p['thr'])})"))
        # Start-up allocates (Fast DDS pools, the run-long records reserved for the whole run,
        # mlockall faulting them in), so RSS is measured only after the warm-up. A leak of a
        # few hundred bytes per sample at 100 Hz grows ~1 MB in 90 s; growth from page-granular
        # malloc arenas and lazily touched pages stays far below RSS_BOUND_MB on this rig.
        # Without mlockall (no root, no CAP_IPC_LOCK) the records that plant_sim and controller
        # reserve for the whole run at start are faulted in as they fill (the plant's ~24 B
        # per 1 ms step, ~2 MB per 90 s): growth by design, so the bound is then not asserted.
        # The monitor locks nothing and reserves nothing run-long: always asserted.
        growth = p["rss"][-1] - p["rss"][0]
        fitted = p["rss_slope"] * p["span_s"] / 3600.0
        msg = (f"{name}: RSS growth over the last {p['span_s']:.0f} s {growth:+.3f} MB "
               f"(fitted {fitted:+.3f} MB) < {RSS_BOUND_MB} MB")
        if locked.get(name) is False:
            out.append((True, msg + " — not asserted: mlockall was refused"))
        else:
            out.append((growth < RSS_BOUND_MB and fitted < RSS_BOUND_MB, msg))
    for proc in ("plant_sim", "controller"):
        late = [r for r in lt.get(proc, []) if r[0] >= warmup]
        out.append((len(late) >= 3, f"monitor's loop-timing records from {proc} after the warm-up: {len(late)}"))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("sample")
    s.add_argument("--launcher", type=int, required=True)
    s.add_argument("--build-dir", required=True)
    s.add_argument("--every", type=float, default=60.0)
    s.add_argument("--until", type=float, required=True)
    s.add_argument("--exclude", default="", help="pids left out of the other processes' CPU (the probes)")
    s.add_argument("--out", required=True)
    r = sub.add_parser("report")
    r.add_argument("--work", required=True)
    r.add_argument("--out")
    r.add_argument("--check", action="store_true")
    a = ap.parse_args()
    return cmd_sample(a) if a.cmd == "sample" else cmd_report(a)


if __name__ == "__main__":
    sys.exit(main())
