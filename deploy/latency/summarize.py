#!/usr/bin/env python3
"""Summarises a latency campaign folder (deploy/latency/campaign.sh): per row the subject's
wake-up latency percentiles next to cyclictest's, the ratios, report.md, and the data files the
gnuplot scripts plot (plotdata/). Percentiles are nearest-rank over every cycle. Times in µs in
the report, ns in the raw files."""
import argparse
import csv
import json
import math
import os
import platform
import re
import subprocess

TARGET_P99_RATIO = 1.2  # issue 4: the loop's p99 no worse than 1.2x cyclictest's
CT_LINE = re.compile(r"^\s*0:\s*(\d+):\s*(\d+)\s*$")


def nearest_rank(sorted_values, q):
    if not sorted_values:
        return None
    rank = max(1, math.ceil(q * len(sorted_values)))
    return sorted_values[rank - 1]


def cyclictest_values(path):
    """Per-cycle latencies [ns] of cyclictest -N -v output (thread 0)."""
    values = []
    try:
        with open(path) as f:
            for line in f:
                m = CT_LINE.match(line)
                if m:
                    values.append(int(m.group(2)))
    except OSError:
        pass
    return values


def subject_numbers(path):
    """(wake-latency percentiles dict [ns], sched obtained, overruns, cycles) of subject.json."""
    try:
        with open(path) as f:
            j = json.load(f)
    except (OSError, ValueError):
        return None, None, None, None
    timing = j.get("timing", j)  # controller_stats.json nests it, probe_summary.json does not
    return (timing.get("wake_latency_ns"), timing.get("sched", j.get("sched")),
            timing.get("overruns"), timing.get("cycles"))


def us(ns):
    return "–" if ns is None else f"{ns / 1e3:.1f}"


def ratio(a, b):
    return None if a is None or not b else a / b


def write_cdf(path, sorted_ns):
    """Rows `x_us F G`: F = fraction of cycles <= x, G = fraction of cycles >= x (never 0, so
    the tail can be drawn on a log scale)."""
    n = len(sorted_ns)
    with open(path, "w") as f:
        step = max(1, n // 4000)  # at most ~4000 points per curve, the tail kept exactly
        for i, v in enumerate(sorted_ns):
            if i % step == 0 or i >= n - 50:
                f.write(f"{v / 1e3:.3f} {(i + 1) / n:.6g} {(n - i) / n:.6g}\n")


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    rev = subprocess.run(["git", "-C", os.path.dirname(__file__), "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip() or "unknown"
    return f"{platform.node()}, {cpu}, {os.cpu_count()} CPUs, Linux {platform.release()}, git {rev}"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--campaign", required=True)
    ap.add_argument("--subject", required=True, choices=["controller", "probe"])
    ap.add_argument("--priority", type=int, required=True)
    ap.add_argument("--seconds", type=int, required=True)
    a = ap.parse_args()
    root = a.campaign
    data = os.path.join(root, "plotdata")
    os.makedirs(data, exist_ok=True)
    rows = []
    with open(os.path.join(root, "rows.tsv")) as f:
        for rate, transport, load, sched, d in csv.reader(f, delimiter="\t"):
            name = os.path.basename(d)
            ct = sorted(cyclictest_values(os.path.join(d, "cyclictest.txt")))
            ours, got, overruns, cycles = subject_numbers(os.path.join(d, "subject.json"))
            ct_p = {k: nearest_rank(ct, q) for k, q in
                    (("p50", .5), ("p99", .99), ("p999", .999), ("max", 1.0))}
            rows.append(dict(rate=int(rate), transport=transport, load=load, sched=sched, name=name,
                             ours=ours or {}, got=got, overruns=overruns, cycles=cycles, ct=ct_p,
                             ct_n=len(ct)))
            period_s = 1.0 / int(rate)
            if ct:
                write_cdf(os.path.join(data, f"{name}.ct.cdf"), ct)
            with open(os.path.join(data, f"{name}.ct.time"), "w") as out:
                for i, v in enumerate(cyclictest_values(os.path.join(d, "cyclictest.txt"))):
                    out.write(f"{i * period_s:.4f} {v / 1e3:.3f}\n")
            probe_csv = os.path.join(d, "probe_wake.csv")
            if a.subject == "probe" and os.path.exists(probe_csv):
                with open(probe_csv) as pf:
                    r = list(csv.DictReader(pf))
                write_cdf(os.path.join(data, f"{name}.ours.cdf"),
                          sorted(int(x["wake_latency_ns"]) for x in r))
                with open(os.path.join(data, f"{name}.ours.time"), "w") as out:
                    for x in r:
                        v = float(x["wake_latency_ns"]) / 1e3
                        out.write(f"{x['t_s']} {v:.3f} {v:.3f} {v:.3f}\n")
            else:
                # The controller's per-cycle values stay in the process: plot its percentiles
                # as points on the CDF, and its 1 s windows (monitor's loop-timing log) in time.
                with open(os.path.join(data, f"{name}.ours.cdf"), "w") as out:
                    for k, q in (("p50", .5), ("p99", .99), ("p999", .999), ("max", 1.0)):
                        if ours and ours.get(k) is not None:
                            tail = 1.0 / cycles if k == "max" and cycles else 1.0 - q
                            out.write(f"{ours[k] / 1e3:.3f} {q} {tail:.6g}\n")
                lt = os.path.join(d, "monitor", "monitor_loop_timing.csv")
                with open(os.path.join(data, f"{name}.ours.time"), "w") as out:
                    if os.path.exists(lt):
                        with open(lt) as lf:
                            wins = [x for x in csv.DictReader(lf) if x["process"] == "controller"]
                        for x in wins:  # t_s: since the monitor started, with cyclictest
                            out.write(f"{float(x['t_s']):.3f} {int(x['wake_p50_ns']) / 1e3:.3f} "
                                      f"{int(x['wake_p99_ns']) / 1e3:.3f} {int(x['wake_max_ns']) / 1e3:.3f}\n")

    def cfg_list(key):
        return " ".join(dict.fromkeys(str(r[key]) for r in rows))
    with open(os.path.join(data, "campaign.gp"), "w") as f:
        f.write(f'rates = "{cfg_list("rate")}"\ntransports = "{cfg_list("transport")}"\n'
                f'loads = "{cfg_list("load")}"\nscheds = "{cfg_list("sched")}"\n'
                f'ours_kind = "{"cycles" if a.subject == "probe" else "windows"}"\n'
                f'ours_label = "{"latency_probe (common/rt loop)" if a.subject == "probe" else "controller"}"\n')
    with open(os.path.join(data, "table.dat"), "w") as f:
        f.write("# label ours_p99_us cyclictest_p99_us\n")
        for r in rows:
            o, c = r["ours"].get("p99"), r["ct"]["p99"]
            f.write(f'"{r["rate"]}/{r["transport"].replace("adcs_", "")}/{r["load"]}/{r["sched"]}" '
                    f'{(o or 0) / 1e3:.3f} {(c or 0) / 1e3:.3f}\n')

    measured = ("the real controller process (deploy/hil: plant_sim + controller, realtime "
                "clock); its loop's wake-up latency over every cycle, from controller_stats.json"
                if a.subject == "controller" else
                "latency_probe: common/rt's CyclicLoop (the controller's loop code) reading "
                "attitude and publishing a command over DDS each cycle, fed by pattern_publisher")
    lines = [
        "# Latency campaign", "",
        f"Machine: {machine()}.  ",
        f"Measured (\"ours\"): {measured}.  ",
        f"Floor: cyclictest (rt-tests), one thread, same period, SCHED_FIFO {a.priority} "
        "(or SCHED_OTHER), run at the same time on the same machine.  ",
        f"Each row: {a.seconds} s. Wake-up latency = time woken − intended wake-up "
        "(CLOCK_MONOTONIC, absolute sleeps); nearest-rank percentiles over every cycle [µs]. "
        f"Target (issue 4): ours p99 ≤ {TARGET_P99_RATIO}× cyclictest's p99. "
        "Load: idle = nothing else started by the campaign (the shared VM may be busy); "
        "stress = stress-ng --cpu 2 --io 1 --vm 1.", "",
        "| rate | transport | load | sched (obtained) | ours p50 | ours p99 | ours p99.9 | ours max "
        "| ct p50 | ct p99 | ct p99.9 | ct max | p99 ratio | max ratio | p99 ≤ 1.2× | overruns |",
        "|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|---:|"]
    for r in rows:
        o, c = r["ours"], r["ct"]
        p99r, maxr = ratio(o.get("p99"), c["p99"]), ratio(o.get("max"), c["max"])
        ok = "–" if p99r is None else ("yes" if p99r <= TARGET_P99_RATIO else "**no**")
        lines.append(
            f"| {r['rate']} Hz | {r['transport'].replace('adcs_', '')} | {r['load']} | "
            f"{r['sched']} ({r['got'] or 'n/a'}) | {us(o.get('p50'))} | {us(o.get('p99'))} | "
            f"{us(o.get('p999'))} | {us(o.get('max'))} | {us(c['p50'])} | {us(c['p99'])} | "
            f"{us(c['p999'])} | {us(c['max'])} | {'–' if p99r is None else f'{p99r:.2f}'} | "
            f"{'–' if maxr is None else f'{maxr:.2f}'} | {ok} | "
            f"{'–' if r['overruns'] is None else r['overruns']} |")
    lines += ["", "Plots: `cdf_<rate>hz.png` (P(wake-up latency >= x), log-log, one panel per load and "
              "scheduling; cyclictest as lines, "
              + ("ours as lines" if a.subject == "probe" else
                 "the controller's p50/p99/p99.9/max as points at their quantiles")
              + "), `over_time_<rate>hz.png` (wake-up latency over the run, SCHED_FIFO rows; "
              + ("every cycle" if a.subject == "probe" else
                 "the controller's 1 s windows p50/p99/max from the monitor's loop-timing log")
              + " next to every cyclictest cycle), `p99_bars.png` (p99 of every row).", ""]
    pngs = [f"cdf_{r}hz.png" for r in cfg_list("rate").split()] + \
        [f"over_time_{r}hz.png" for r in cfg_list("rate").split()] + ["p99_bars.png"]
    lines += [f"![{png}]({png})" for png in pngs]
    with open(os.path.join(root, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(root, "summary.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print("\n".join(lines[:len(rows) + 12]))


if __name__ == "__main__":
    main()
