#!/usr/bin/env python3
"""The figures of deploy/bench/constellation.sh: process samples during a run, one run's row.

    constellation_stats.py sample RUN_DIR INTERVAL_S OUT_JSON WATCH_PID
        every INTERVAL_S while WATCH_PID (the launcher) lives: utime + stime and VmRSS of every
        plant_sim_K / controller_K pid in RUN_DIR/pids (re-read each time)
    constellation_stats.py realtime RUN_DIR N RATE_HZ SECONDS LAUNCH_EPOCH_S SAMPLES_JSON
        one JSON object of the run's figures; missing files give nulls
    constellation_stats.py tables WORK_DIR
        the Markdown tables of WORK_DIR/rt-N.json (realtime's object, with n, result, reason,
        rate_hz, seconds, cyclic_p99, cyclic_max) and WORK_DIR/ls-N.json (n, result, reason,
        rate_hz, duration_s, wall_s)

CPU % of a process: its utime + stime over the wall time between two consecutive samples
(100 % = one CPU). Per process the median of its intervals and of its RSS samples.
Launch to loop closed, satellite K: the wall time of plant_sim's "loop thread" log line (its
realtime loop starts there, step 0 on the next control instant) plus the simulated time of the
first trajectory row with a nonzero commanded wheel torque, minus LAUNCH_EPOCH_S (taken by the
benchmark just before it starts the launcher). Resolution: the CSV's row spacing.
"""
import csv
import datetime
import json
import os
import re
import statistics
import sys
import time

TICK_S = 1.0 / os.sysconf("SC_CLK_TCK")


def read_pids(run_dir):
    pids = {}
    try:
        with open(os.path.join(run_dir, "pids")) as f:
            for line in f:
                name, pid = line.split()
                if name in ("plant_sim", "controller"):  # one pair: no satellite suffix
                    name += "_1"
                if name.startswith(("plant_sim_", "controller_", "discovery_")):
                    pids[name] = int(pid)
    except (OSError, ValueError):
        pass
    return pids


def tree(pid):
    """pid and its descendants (a discovery server is `fastdds discovery`, a Python wrapper
    whose child is the server binary)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            for task in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{task}/children") as f:
                    todo.extend(int(c) for c in f.read().split())
        except (OSError, ValueError):
            pass
    return out


def proc_sample(pid):
    """(cpu seconds, rss bytes) of pid and its descendants, or None when pid is gone."""
    total_cpu_s, total_rss = 0.0, 0
    for i, p in enumerate(tree(pid)):
        try:
            with open(f"/proc/{p}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            cpu_s = (int(fields[11]) + int(fields[12])) * TICK_S  # utime, stime
            rss = 0
            with open(f"/proc/{p}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        rss = int(line.split()[1]) * 1024
        except (OSError, IndexError, ValueError):
            if i == 0:
                return None
            continue  # a child that just ended
        total_cpu_s += cpu_s
        total_rss += rss
    return total_cpu_s, total_rss


def sample(run_dir, interval_s, out, watch_pid):
    last, series = {}, {}  # name -> (t, cpu_s); name -> {"cpu_pct": [...], "rss": [...]}

    def alive(pid):
        try:
            os.kill(pid, 0)
            return True
        except OSError:
            return False

    while alive(watch_pid):
        now = time.monotonic()
        for name, pid in read_pids(run_dir).items():
            got = proc_sample(pid)
            if got is None:
                continue
            cpu_s, rss = got
            s = series.setdefault(name, {"cpu_pct": [], "rss": []})
            s["rss"].append(rss)
            if name in last and last[name][2] == pid and now > last[name][0]:
                s["cpu_pct"].append(100.0 * (cpu_s - last[name][1]) / (now - last[name][0]))
            last[name] = (now, cpu_s, pid)
        time.sleep(interval_s)
    with open(out, "w") as f:
        json.dump(series, f)


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def get(d, path):
    for k in path.split("."):
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def log_lines(log_path, text):
    """(wall time [s since the epoch], line) of each spdlog line (local time) that contains text."""
    found = []
    try:
        with open(log_path) as f:
            for line in f:
                if text in line:
                    stamp = line[1:24]  # [YYYY-mm-dd HH:MM:SS.mmm]
                    found.append((datetime.datetime.strptime(stamp, "%Y-%m-%d %H:%M:%S.%f").timestamp(), line))
    except (OSError, ValueError):
        pass
    return found


def loop_start_epoch(log_path):
    """Wall time of plant_sim's "loop thread" line: its realtime loop starts there."""
    found = log_lines(log_path, "plant_sim: loop thread")
    return found[0][0] if found else None


def in_loop_safe_mode(log_path, end_epoch):
    """(episodes, deadline misses) of the controller's SAFE MODE lines stamped before end_epoch.

    Each line gives the deadline misses so far; a miss outside an episode starts one, so the last
    line's count is every miss before end_epoch but those inside an open episode (a lower bound).
    """
    lines = [(t, l) for t, l in log_lines(log_path, "controller: SAFE MODE") if t < end_epoch]
    misses = max((int(re.search(r"deadline misses (\d+)", l).group(1)) for _, l in lines), default=0)
    return len(lines), misses


def first_command_t(csv_path):
    """Simulated time [s] of the first trajectory row with a nonzero commanded torque."""
    try:
        with open(csv_path) as f:
            for row in csv.DictReader(f):
                if any(float(row[c]) != 0.0 for c in ("tw_cmd_x_nm", "tw_cmd_y_nm", "tw_cmd_z_nm")):
                    return float(row["t_s"])
    except (OSError, ValueError, KeyError, TypeError):  # TypeError: a row cut short by a kill
        pass
    return None


def scaled(x, factor):
    return None if x is None else x * factor


def total_max(values):
    v = [x for x in values if x is not None]
    return (sum(v), max(v), len(v)) if v else (None, None, 0)


def med_max(values):
    v = [x for x in values if x is not None]
    return (statistics.median(v), max(v)) if v else (None, None)


def satellite_dir(run_dir, k):
    """Satellite k's files: <run>/satellite-k/, or the run folder's root for one pair."""
    d = os.path.join(run_dir, f"satellite-{k}")
    return d if os.path.isdir(d) or k != 1 else run_dir


def realtime(run_dir, n, rate_hz, seconds, launch_epoch_s, samples_path):
    dirs = [satellite_dir(run_dir, k) for k in range(1, n + 1)]
    ctrl = [load(os.path.join(d, "controller_stats.json")) for d in dirs]
    plant = [load(os.path.join(d, "plant_stats.json")) for d in dirs]
    r = {"stats_files": sum(1 for c in ctrl if c) + sum(1 for p in plant if p)}
    for key, src, path in (
            ("ctrl_deadline", ctrl, "deadline_misses"),
            ("ctrl_foreign_deadline", ctrl, "foreign_deadline_misses"),
            ("plant_deadline", plant, "command_deadline_misses"),
            ("ctrl_overruns", ctrl, "timing.overruns"),
            ("plant_overruns", plant, "timing.overruns"),
            ("safe_mode", ctrl, "safe_mode_episodes"),
            ("zero_torque_episodes", plant, "zero_torque_episodes")):
        r[key] = total_max([get(s, path) for s in src])
    # zero_torque_steps counts plant steps: control steps / rate_hz / plant_steps seconds each
    r["zero_torque_s"] = total_max([
        p["zero_torque_steps"] * p["control_steps"] / rate_hz / p["plant_steps"]
        if get(p, "zero_torque_steps") is not None and get(p, "plant_steps") else None for p in plant])
    r["wake_p99_us"] = med_max([scaled(get(c, "timing.wake_latency_ns.p99"), 1e-3) for c in ctrl])
    r["wake_max_us"] = med_max([scaled(get(c, "timing.wake_latency_ns.max"), 1e-3) for c in ctrl])
    r["sample_age_p99_ms"] = med_max([scaled(get(c, "sample_age_ns.p99"), 1e-6) for c in ctrl])
    closed, in_loop = [], []
    for d, p in zip(dirs, plant):
        start, t = loop_start_epoch(os.path.join(d, "plant_sim.log")), first_command_t(os.path.join(d, "trajectory.csv"))
        closed.append(start + t - launch_epoch_s if start is not None and t is not None else None)
        # The plant's loop ends its simulated time (stats; else the asked seconds: a stopped run)
        # after it started; the controller's inputs then stop and its deadlines fire 50 ms
        # later: not the loop's misses.
        sim_s = get(p, "control_steps") / rate_hz if get(p, "control_steps") else seconds
        end = start + sim_s + 0.04 if start is not None else None
        in_loop.append(in_loop_safe_mode(os.path.join(d, "controller.log"), end) if end is not None else (None, None))
    r["ctrl_deadline_in_loop"] = total_max([m for _, m in in_loop])
    r["safe_mode_in_loop"] = total_max([e for e, _ in in_loop])
    r["closed_count"] = sum(1 for c in closed if c is not None)
    r["closed_first_s"] = min((c for c in closed if c is not None), default=None)
    r["closed_last_s"] = max((c for c in closed if c is not None), default=None)
    series = load(samples_path) or {}
    for kind in ("controller", "plant_sim"):
        cpu = [statistics.median(s["cpu_pct"]) for name, s in series.items() if name.startswith(kind + "_") and s["cpu_pct"]]
        rss = [statistics.median(s["rss"]) / 2**20 for name, s in series.items() if name.startswith(kind + "_") and s["rss"]]
        r[kind + "_cpu_pct"] = (statistics.median(cpu), sum(cpu), len(cpu)) if cpu else (None, None, 0)
        r[kind + "_rss_mib"] = (statistics.median(rss), sum(rss), len(rss)) if rss else (None, None, 0)
    # The discovery servers (--discovery server): CPU % of each sampling interval, summed over
    # the servers; median and max over the run (the launch, when every participant announces
    # itself, is in the first intervals).
    servers = [s["cpu_pct"] for name, s in series.items() if name.startswith("discovery_") and s["cpu_pct"]]
    if servers:
        per_interval = [sum(v) for v in zip(*servers)]
        r["discovery_cpu_pct"] = (statistics.median(per_interval), max(per_interval), len(per_interval))
    r["samples"] = max((len(s["rss"]) for s in series.values()), default=0)
    return r


def fmt(x, spec="{:.0f}"):
    return "–" if x is None else spec.format(x)


def pair(t, spec="{:.0f}"):
    """"a / b" of a (total or median, max, ...) triple."""
    return f"{fmt(t[0], spec)} / {fmt(t[1], spec)}"


def total_cpu(r):
    a, b = r["controller_cpu_pct"][1], r["plant_sim_cpu_pct"][1]
    return None if a is None else a + (b or 0)


def missed(r):
    """Whether run r missed a deadline, failed or left a loop open."""
    c, p = r["ctrl_deadline_in_loop"][0], r["plant_deadline"][0]
    return r["result"] != "completed" or c is None or p is None or c + p > 0 or r["closed_count"] < r["n"]


def explain(rt):
    """One sentence: the figures of the first N past the knee, and which resource they point at."""
    r = next((r for r in rt if missed(r)), None)
    if r is None:
        return f"No N measured missed a deadline (up to N = {rt[-1]['n']})."
    if r["stats_files"] == 0:
        return f"At N = {r['n']} the run gave no figures: {r['result']}: {r['reason']}."
    one, ncpu = rt[0], os.cpu_count()
    what = []
    if total_cpu(r) is not None and total_cpu(r) >= 0.85 * 100 * ncpu:
        what.append("CPU (total ≥ 85 % of the machine)")
    if r["closed_last_s"] is not None and one["closed_last_s"] and r["closed_last_s"] > max(3 * one["closed_last_s"], 2.0):
        what.append("discovery (launch ≥ 3× N = 1's)")
    if r["sample_age_p99_ms"][1] is not None and r["sample_age_p99_ms"][1] > 20:
        what.append("the receive threads (sample age p99 > 20 ms)")
    if r.get("discovery_cpu_pct") and r["discovery_cpu_pct"][1] >= 85:
        what.append("the discovery server (≥ 85 % of one CPU in a sampling interval)")
    return (f"At N = {r['n']}, the first N past the knee ({r['result']}): total CPU {fmt(total_cpu(r))} % of "
            f"{100 * ncpu} %, last loop closed {fmt(r['closed_last_s'], '{:.2f}')} s after launch (N = {one['n']}: "
            f"{fmt(one['closed_last_s'], '{:.2f}')} s), controllers' sample age p99 up to "
            f"{fmt(r['sample_age_p99_ms'][1], '{:.1f}')} ms (N = {one['n']}: {fmt(one['sample_age_p99_ms'][1], '{:.1f}')} ms). "
            f"Saturated by these figures: {'; '.join(what) if what else 'none of CPU (≥ 85 %), discovery (≥ 3× launch), receive threads (sample age p99 > 20 ms)'}.")


FIGURES = ("ctrl_deadline", "ctrl_foreign_deadline", "plant_deadline", "ctrl_overruns", "plant_overruns",
           "safe_mode", "zero_torque_episodes", "zero_torque_s", "wake_p99_us", "wake_max_us",
           "sample_age_p99_ms", "ctrl_deadline_in_loop", "safe_mode_in_loop", "controller_cpu_pct",
           "controller_rss_mib", "plant_sim_cpu_pct", "plant_sim_rss_mib")


def with_defaults(r):
    """A row whose figures are missing (its realtime step failed) as a row of dashes."""
    for k in FIGURES:
        r.setdefault(k, (None, None, 0))
    for k in ("closed_first_s", "closed_last_s", "cyclic_p99", "cyclic_max"):
        r.setdefault(k, None)
    r.setdefault("closed_count", 0)
    r.setdefault("stats_files", 0)
    return r


def tables(work):
    rt = sorted((with_defaults(load(os.path.join(work, f))) for f in os.listdir(work)
                 if f.startswith("rt-") and f.endswith(".json")), key=lambda r: r["n"])
    ls = sorted((load(os.path.join(work, f)) for f in os.listdir(work) if f.startswith("ls-") and f.endswith(".json")),
                key=lambda r: r["n"])
    out = []
    if rt:
        ok = [r["n"] for r in rt if not missed(r)]
        knee = max(ok, default=None)
        out.append(f"### Realtime, {rt[0]['rate_hz']:.0f} Hz, {rt[0]['seconds']} s per N: deadlines and fail-safes")
        out.append("")
        out.append("| N | run | deadline misses, controllers, in the loop: total / max per satellite (all) | "
                   "plants (commands): total / max | loop overruns, controllers / plants: total | "
                   "controllers' safe-mode episodes, in the loop: total / max (all) | "
                   "plant zero-torque episodes: total / max | zero-torque time [s]: total / max | "
                   "sample age p99 [ms]: median / max |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for r in rt:
            mark = " **knee**" if r["n"] == knee else ""
            out.append(f"| {r['n']}{mark} | {r['result']}{': ' + r['reason'] if r['reason'] else ''} | "
                       f"{pair(r['ctrl_deadline_in_loop'])} ({fmt(r['ctrl_deadline'][0])}) | {pair(r['plant_deadline'])} | "
                       f"{fmt(r['ctrl_overruns'][0])} / {fmt(r['plant_overruns'][0])} | "
                       f"{pair(r['safe_mode_in_loop'])} ({fmt(r['safe_mode'][0])}) | "
                       f"{pair(r['zero_torque_episodes'])} | {pair(r['zero_torque_s'], '{:.2f}')} | "
                       f"{pair(r['sample_age_p99_ms'], '{:.1f}')} |")
        out.append("")
        out.append(f"### Realtime: latency, CPU, memory, launch")
        out.append("")
        out.append("| N | controllers' wake-up p99 [µs]: median / max | controllers' wake-up max [µs]: median / max | "
                   "cyclictest p99 / max [µs] | CPU % per process, median: controller / plant_sim | "
                   "total CPU % (all 2N) | RSS per process [MiB], median: controller / plant_sim | total RSS [MiB] | "
                   "launch to loop closed [s]: first / last satellite (closed / N) |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for r in rt:
            cpu_total = total_cpu(r)
            rss_total = None if r["controller_rss_mib"][1] is None else r["controller_rss_mib"][1] + (r["plant_sim_rss_mib"][1] or 0)
            out.append(f"| {r['n']} | {pair(r['wake_p99_us'])} | {pair(r['wake_max_us'])} | "
                       f"{fmt(r['cyclic_p99'])} / {fmt(r['cyclic_max'])} | "
                       f"{fmt(r['controller_cpu_pct'][0], '{:.1f}')} / {fmt(r['plant_sim_cpu_pct'][0], '{:.1f}')} | "
                       f"{fmt(cpu_total)} | {fmt(r['controller_rss_mib'][0], '{:.1f}')} / {fmt(r['plant_sim_rss_mib'][0], '{:.1f}')} | "
                       f"{fmt(rss_total)} | {fmt(r['closed_first_s'], '{:.2f}')} / {fmt(r['closed_last_s'], '{:.2f}')} "
                       f"({r['closed_count']} / {r['n']}) |")
        out.append("")
        if any(r.get("discovery_cpu_pct") for r in rt):
            out.append("Discovery server CPU % (the server process and its children, summed over the servers; "
                       "per sampling interval, 100 % = one CPU): " + "; ".join(
                           f"N = {r['n']}: median {fmt(r['discovery_cpu_pct'][0], '{:.1f}')}, max "
                           f"{fmt(r['discovery_cpu_pct'][1], '{:.1f}')} ({r['discovery_cpu_pct'][2]} intervals)"
                           if r.get("discovery_cpu_pct") else f"N = {r['n']}: –" for r in rt) + ".")
            out.append("")
        out.append(f"Knee (the largest N with zero deadline misses, controllers' and plants', every loop closed): "
                   f"**{'none' if knee is None else 'N = ' + str(knee)}**. {explain(rt)}")
        out.append("")
    if ls:
        base = next((r for r in ls if r["n"] == 1 and r["result"] == "completed"), None)
        out.append(f"### Lockstep, {ls[0]['rate_hz']:.0f} Hz, {ls[0]['duration_s']:g} s scenario per satellite")
        out.append("")
        out.append("| N | run | wall time [s] | aggregate simulated s per wall s | N one after another: N × (N = 1 wall) [s] | "
                   "their simulated s per wall s | speed-up |")
        out.append("|---|---|---|---|---|---|---|")
        best = None
        for r in ls:
            rate = r["n"] * r["duration_s"] / r["wall_s"] if r["result"] == "completed" else None
            seq = r["n"] * base["wall_s"] if base else None
            speedup = seq / r["wall_s"] if rate and seq else None
            if rate and (best is None or rate > best[1]):
                best = (r["n"], rate, speedup)
            out.append(f"| {r['n']} | {r['result']}{': ' + r['reason'] if r['reason'] else ''} | {r['wall_s']:.1f} | "
                       f"{fmt(rate, '{:.1f}')} | {fmt(seq, '{:.1f}')} | "
                       f"{fmt(r['n'] * r['duration_s'] / seq if seq else None, '{:.1f}')} | {fmt(speedup, '{:.2f}')} |")
        out.append("")
        if best:
            out.append(f"Best N: **{best[0]}**, {best[1]:.1f} simulated s per wall s, "
                       f"{fmt(best[2], '{:.2f}')} × the same cases one after another.")
            out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    if sys.argv[1] == "sample":
        sample(sys.argv[2], float(sys.argv[3]), sys.argv[4], int(sys.argv[5]))
    elif sys.argv[1] == "realtime":
        print(json.dumps(realtime(sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]),
                                  float(sys.argv[6]), sys.argv[7])))
    elif sys.argv[1] == "tables":
        tables(sys.argv[2])
    else:
        sys.exit(f"constellation_stats.py: unknown command '{sys.argv[1]}'")
