#!/usr/bin/env python3
"""Timing data and the index page of one rig run (deploy/report/rig-report.sh): reads the run
folder (manifest.json, metrics.json, controller_stats.json, plant_stats.json, and
bridge_stats.json with the CAN wheels) and, when given, the monitor's folder
(monitor_summary.json, monitor_histograms.csv, monitor_loop_timing.csv); writes gnuplot data
under <report>/data and <report>/index.md. Times in µs on the page."""
import argparse
import csv
import json
import os
from collections import defaultdict


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


# The monitor's end-to-end hops (monitor_summary.json "end_to_end"), in chain order.
HOPS = (("sensor_to_command_made", "sensor → command made"),
        ("sensor_to_command_seen", "sensor → command seen"),
        ("command_to_frame", "command → CAN frame"),
        ("frame_to_telemetry", "CAN frame → telemetry"),
        ("command_to_telemetry", "command → telemetry"),
        ("sensor_to_telemetry", "sensor → telemetry"))

# The processes' own stats files in the run folder.
STATS_FILES = (("controller", "controller_stats.json"), ("plant_sim", "plant_stats.json"),
               ("wheel_bridge", "bridge_stats.json"))


def us(ns):
    return "–" if ns is None else f"{ns / 1e3:.1f}"


def wheel_bus_lines(bus):
    """The wheel bus as the monitor saw it in the wheel telemetry (summary "wheel_bus")."""
    lines = ["## Wheel bus (from the wheel telemetry)", ""]
    if not bus.get("seen"):
        return lines + ["No bus state in the wheel telemetry: model wheels (plant_sim's "
                        "`adcs/wheel_telemetry`), or no bridge ran.", ""]
    in_state = ", ".join(f"{k} {v}" for k, v in bus.get("samples_in_state", {}).items() if v)
    return lines + [
        "| last state | error frames | bus-off episodes | dropped on write | rejected frames | "
        "state changes | invalid state samples |", "|---|---:|---:|---:|---:|---:|---:|",
        f"| {bus.get('state')} | {bus.get('error_frames')} | {bus.get('bus_off_episodes')} | "
        f"{bus.get('frames_dropped_on_write')} | {bus.get('frames_rejected')} | "
        f"{bus.get('state_changes')} | {bus.get('invalid_state_samples')} |", "",
        f"Telemetry samples in each state: {in_state or 'none'}. Frame counts are the bridge's "
        "totals since it started.", ""]


def ccdf_files(hist_csv, data_dir):
    """One file per histogram metric: `upper_us P(X >= lower)` per non-empty bucket."""
    by_metric = defaultdict(list)
    with open(hist_csv) as f:
        for r in csv.DictReader(f):
            by_metric[r["metric"]].append((int(r["lower_ns"]), int(r["upper_ns"]), int(r["count"])))
    written = []
    for metric, buckets in by_metric.items():
        total = sum(c for _, _, c in buckets)
        remaining = total
        name = metric.replace("/", "_")
        with open(os.path.join(data_dir, f"{name}.ccdf"), "w") as out:
            for lower, upper, count in buckets:
                x = upper if upper >= 0 else lower  # overflow bucket: its lower bound
                out.write(f"{max(x, 1) / 1e3:.3f} {remaining / total:.6g}\n")
                remaining -= count
        written.append(name)
    return written


def cells(h, keys):
    """A distribution's table cells in µs; "not comparable" where the monitor withheld it (its
    two stamps come from hosts whose clocks it cannot relate: monitor/README.md)."""
    if h.get("comparable") is False:
        return ["not comparable"] + [""] * (len(keys) - 1)
    q = h if h.get("count") else {}  # no samples: no percentiles
    return [us(q.get(k)) for k in keys]


def clock_lines(c):
    """The loop's clocks (monitor_summary.json "clocks"): round trip, dwell, offset."""
    if not c or not c.get("receipts"):
        return []
    off = c["controller_offset"]
    rows = [("round trip (plant's clock)", c["round_trip"]),
            ("controller dwell (its clock)", c["controller_dwell"]),
            ("network, both legs", c["network"]),
            ("plant → controller", c["one_way"]["plant_to_controller"]),
            ("controller → plant", c["one_way"]["controller_to_plant"])]
    out = ["## The loop's clocks (the plant's command receipts)", "",
           f"Hosts: {', '.join(f'{p} on {h}' for p, h in c['hosts'].items())}; synchronised: "
           f"{'yes' if c['synchronised'] else 'no'}. Controller clock offset "
           f"{off['offset_ns'] / 1e3:.1f} ± {off['uncertainty_ns'] / 1e3:.1f} µs "
           f"({c['receipts']} receipts, {off['restarts']} restarts).", "",
           "| figure | count | p50 | p99 | max |", "|---|---:|---:|---:|---:|"]
    for label, h in rows:
        out.append(f"| {label} | {h.get('count', 0)} | {' | '.join(cells(h, ('p50', 'p99', 'max')))} |")
    return out + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--run", required=True)
    ap.add_argument("--monitor", default="")
    ap.add_argument("--report", required=True)
    a = ap.parse_args()
    data = os.path.join(a.report, "data")
    os.makedirs(data, exist_ok=True)
    manifest = load(os.path.join(a.run, "manifest.json")) or {}
    metrics = load(os.path.join(a.run, "metrics.json")) or {}
    lines = [f"# Rig run {os.path.basename(os.path.normpath(a.run))}", ""]
    scen = (manifest.get("scenario") or {}).get("file", "?")
    ctrl = (manifest.get("controller") or {}).get("file", "?")
    lines += [
        "| | |", "|---|---|",
        f"| result | {manifest.get('result', '?')} {manifest.get('failure') or ''} |",
        f"| scenario / controller | `{os.path.basename(scen)}` / `{os.path.basename(ctrl)}` |",
        f"| clock, rate, transport | {manifest.get('clock', '?')}, {manifest.get('rate_hz', '?')} Hz, "
        f"{manifest.get('transport', '?')} |",
        f"| scheduling obtained | {json.dumps(manifest.get('scheduling_obtained', {}))} |",
        f"| machine | {manifest.get('host', '?')}, {manifest.get('cpu', '?')}, {manifest.get('cpus', '?')} CPUs, "
        f"{manifest.get('kernel', '?')} |",
        f"| git | {(manifest.get('git') or {}).get('revision', '?')} "
        f"{'(dirty)' if (manifest.get('git') or {}).get('dirty') else ''} |", ""]
    values = metrics.get("values", {})
    if values:
        lines += ["## Metrics (metrics.json)", "", "| metric | value |", "|---|---:|"]
        not_happened = metrics.get("not_happened", {})
        for k, v in values.items():
            if isinstance(v, (int, float)):
                lines.append(f"| {k} | {v:.6g} |")
            elif v is None:
                lines.append(f"| {k} | did not happen: {not_happened.get(k, '?')} |")
        lines.append("")
    lines += ["## Trajectory", "", "![rates](trajectory_rates.png)", "", "![torque](trajectory_torque.png)", ""]

    lines += ["## Loop timing of the processes (their own stats files, every cycle)", "",
              "| process | sched | cycles | overruns | wake p50 | wake p99 | wake p99.9 | wake max | exec p50 | exec p99 | exec max |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for proc, fname in STATS_FILES:
        s = load(os.path.join(a.run, fname))
        if not s:
            continue
        t = s.get("timing", s)
        w, e = t.get("wake_latency_ns", {}), t.get("exec_ns", {})
        lines.append(f"| {proc} | {t.get('sched', s.get('sched', '?'))} | {t.get('cycles', '–')} | "
                     f"{t.get('overruns', '–')} | {us(w.get('p50'))} | {us(w.get('p99'))} | "
                     f"{us(w.get('p999'))} | {us(w.get('max'))} | {us(e.get('p50'))} | "
                     f"{us(e.get('p99'))} | {us(e.get('max'))} |")
    lines += ["", "Times in µs. Wake-up latency = woken − intended wake-up; exec = end of the "
              "cycle's work − woken; overruns = whole periods skipped.", ""]

    summary = load(os.path.join(a.monitor, "monitor_summary.json")) if a.monitor else None
    plots = []
    if summary:
        hist = os.path.join(a.monitor, "monitor_histograms.csv")
        if os.path.exists(hist):
            plots = ccdf_files(hist, data)
        lt = os.path.join(a.monitor, "monitor_loop_timing.csv")
        procs = []
        if os.path.exists(lt):
            per = defaultdict(list)
            with open(lt) as f:
                for r in csv.DictReader(f):
                    per[r["process"]].append(r)
            for p, rows in per.items():
                procs.append(p)
                with open(os.path.join(data, f"loop_{p}.dat"), "w") as out:
                    for r in rows:
                        out.write(f"{r['t_s']} {int(r['wake_p50_ns']) / 1e3:.3f} {int(r['wake_p99_ns']) / 1e3:.3f} "
                                  f"{int(r['wake_max_ns']) / 1e3:.3f} {int(r['exec_p99_ns']) / 1e3:.3f} "
                                  f"{int(r['exec_max_ns']) / 1e3:.3f}\n")
        with open(os.path.join(data, "lists.gp"), "w") as f:
            f.write(f'processes = "{" ".join(procs)}"\n')
        lines += ["## Topics as the monitor saw them", "",
                  f"Age clock: {summary.get('age_clock')}. Percentiles from fixed-memory log-linear "
                  f"histograms (≤ {100 * summary['histogram']['percentile_error_bound_fraction']:.2f} % above the exact value).", "",
                  "| topic | received | lost | lost % | deadline misses | rate [Hz] | age p50 | age p99 | age max | jitter p50 | jitter p99 | jitter max |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for name, t in summary.get("topics", {}).items():
            age = " | ".join(cells(t["age"], ("p50", "p99", "max")))
            lines.append(f"| {name} | {t['received']} | {t['lost']} | {100 * t['lost_fraction']:.2f} | "
                         f"{t['deadline_misses']} | {t['rate_hz']:.1f} | {age} | {us(t['jitter']['p50'])} | "
                         f"{us(t['jitter']['p99'])} | {us(t['jitter']['max'])} |")
        e2e = summary.get("end_to_end", {})
        lines += ["", "## End to end (from the stamps the samples carry)", "",
                  "| hop | count | p50 | p99 | p99.9 | max |", "|---|---:|---:|---:|---:|---:|"]
        for hop, label in HOPS:
            h = e2e.get(hop, {})
            lines.append(f"| {label} | {h.get('count', 0)} | "
                         f"{' | '.join(cells(h, ('p50', 'p99', 'p999', 'max')))} |")
        lag = e2e.get("answer_lag_samples", {})
        lines += ["", "Telemetry hops come from the first telemetry that answers each command "
                  "(`answers`); the CAN hops need the bridge's `adcs/wheel_telemetry_bus`.", "",
                  f"Commands answering nothing: {e2e.get('unanswered_commands', 0)}, answering the "
                  f"same attitude twice: {e2e.get('repeated_answers', 0)}, in safe mode: "
                  f"{e2e.get('safe_mode_commands', 0)}, overtaken (a newer one answered first): "
                  f"{e2e.get('commands_overtaken', 0)}. Telemetry answering nothing: "
                  f"{e2e.get('telemetry_answering_nothing', 0)}, an older command: "
                  f"{e2e.get('telemetry_answering_older', 0)}, a command the monitor did not see: "
                  f"{e2e.get('telemetry_unjoined', 0)}. Answer lag (attitude samples newer than the one "
                  f"answered): p50 "
                  f"{lag.get('p50', '–')}, max {lag.get('max', '–')}.", ""]
        lines += clock_lines(summary.get("clocks", {}))
        lines += wheel_bus_lines(summary.get("wheel_bus", {}))
        lines += ["![age](timing_age.png)", "", "![jitter](timing_jitter.png)", "",
                  "![end to end](timing_e2e.png)", "", "![loops](timing_loops.png)", ""]
    else:
        lines += ["No monitor data for this run (start `monitor --out <dir>` alongside and pass "
                  "`--monitor <dir>`, or keep it in `<run>/monitor`).", ""]
    with open(os.path.join(a.report, "index.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"rig-report: {os.path.join(a.report, 'index.md')} ({len(plots)} timing distributions)")


if __name__ == "__main__":
    main()
