#!/usr/bin/env python3
"""deploy/replay.py — a controller re-driven from a recording (issue #16).

    deploy/hil replay RUN_FOLDER [--controller PRESET] [--satellite K] [--domain D]
                      [--out DIR] [--build-dir DIR] [--answer-timeout S]

RUN_FOLDER is a run of `deploy/hil run --record`. A controller process of PRESET (the run's own
controller.yaml by default) starts with the run's clock, scenario, rate and QoS file, and
adcs_replay plays the plant: in lockstep it sends satellite K's recorded sensor sets in their
recorded order, one per answered step; in realtime the recorded attitude, body rate and wheel
telemetry samples in their recorded order and spacing (the controller then locks its phase to
their arrival). It compares each command with the recorded one answering the same seq. Into
<RUN_FOLDER>/replay-<UTC>-<preset>/ (or --out): replay_report.json (identical, or the first
divergence: seq, plant time, axis; the largest difference), replay.csv (recorded and replayed
torque per step), replay.svg (their plot), and both processes' logs.

Exit status: 0 when the commands are identical, 4 when they diverged (the report says where),
1 on a usage error or a recording that cannot be replayed (the message names the file and the
record or byte offset), 2 when a process failed.
"""

import argparse
import datetime
import json
import os
import shlex
import signal
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
EXIT_DIVERGED = 4


def fail_usage(message):
    print(f"hil replay: {message}", file=sys.stderr)
    sys.exit(1)


def plot_svg(csv_path, svg_path, title):
    """Recorded (solid) and replayed (dashed) torque per axis against plant time."""
    rows = []
    with open(csv_path) as f:
        header = f.readline().strip().split(",")
        for line in f:
            rows.append(dict(zip(header, line.rstrip("\n").split(","))))
    width, height, pad = 900, 420, 50
    series = []
    for source, dash in (("recorded", ""), ("replayed", "6,4")):
        for axis, colour in zip("xyz", ("#d62728", "#2ca02c", "#1f77b4")):
            pts = [(float(r["sim_time_s"]), float(r[f"{source}_{axis}_nm"]))
                   for r in rows if r.get(f"{source}_{axis}_nm")]
            series.append((f"{source} {axis}", colour, dash, pts))
    xs = [p[0] for s in series for p in s[3]] or [0.0, 1.0]
    ys = [p[1] for s in series for p in s[3]] or [-1.0, 1.0]
    x0, x1 = min(xs), max(xs) if max(xs) > min(xs) else min(xs) + 1
    y0, y1 = min(ys), max(ys) if max(ys) > min(ys) else min(ys) + 1

    def sx(x):
        return pad + (x - x0) / (x1 - x0) * (width - 2 * pad)

    def sy(y):
        return height - pad - (y - y0) / (y1 - y0) * (height - 2 * pad)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}">',
           f'<text x="{pad}" y="20" font-size="14">{title}</text>',
           f'<rect x="{pad}" y="{pad}" width="{width - 2 * pad}" height="{height - 2 * pad}" '
           'fill="none" stroke="#888"/>',
           f'<text x="{pad}" y="{height - 15}" font-size="12">plant time {x0:g} .. {x1:g} s; '
           f'wheel torque command {y0:.3g} .. {y1:.3g} N m; solid recorded, dashed replayed</text>']
    step = max(1, len(rows) // 2000)  # at most ~2000 points a line
    for name, colour, dash, pts in series:
        if not pts:
            continue
        d = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in pts[::step])
        out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.2" '
                   f'stroke-dasharray="{dash}" points="{d}"><title>{name}</title></polyline>')
    out.append("</svg>")
    Path(svg_path).write_text("\n".join(out) + "\n")


def recorded_phase_us(manifest, default=500):
    """The recorded controller's --phase-us (its command in the manifest), else the default."""
    words = shlex.split(manifest.get("commands", {}).get("controller") or "")
    for i, w in enumerate(words[:-1]):
        if w == "--phase-us":
            return int(words[i + 1])
    return default


class Parser(argparse.ArgumentParser):
    def error(self, message):  # a usage error exits 1, as in every rig program
        self.print_usage(sys.stderr)
        fail_usage(message)


def main():
    p = Parser(prog="deploy/hil replay", description=__doc__.split("\n\n")[1])
    p.add_argument("run_folder")
    p.add_argument("--controller", help="controller preset YAML [the run's config/controller.yaml]")
    p.add_argument("--satellite", type=int, default=1, help="satellite id to replay [1]")
    p.add_argument("--domain", type=int, help="DDS domain 0..232 [the run's]")
    p.add_argument("--out", help="report folder [RUN_FOLDER/replay-<UTC>-<preset>]")
    p.add_argument("--build-dir", default=str(REPO / "build/default/bin"))
    p.add_argument("--answer-timeout", type=float, default=5.0)
    p.add_argument("--discovery-timeout", type=float, default=10.0)
    a = p.parse_args()

    run = Path(a.run_folder)
    manifest_path = run / "manifest.json"
    if not manifest_path.is_file():
        fail_usage(f"'{run}' is not a run folder (no manifest.json)")
    manifest = json.loads(manifest_path.read_text())
    recording = run / "recording.mcap"
    if not recording.is_file():
        fail_usage(f"'{run}' has no recording.mcap (run it with deploy/hil run --record)")
    clock = manifest.get("clock")
    if clock not in ("lockstep", "realtime"):
        fail_usage(f"'{run}': manifest.json has clock {clock!r}, not lockstep or realtime")
    if clock == "realtime" and "standby" in manifest:
        fail_usage(f"'{run}': a realtime run with --standby: the recording's command channel holds "
                   "both controllers' commands, which cannot be told apart (replay a run without a standby)")
    preset = Path(a.controller) if a.controller else run / "config/controller.yaml"
    if not preset.is_file():
        fail_usage(f"--controller '{preset}': no such file")
    # The preset's name: its file's, or for the run's own copy the file it was copied from.
    preset_name = preset.stem if a.controller else Path(
        manifest.get("controller", {}).get("file", "controller")).stem
    satellite_dir = run / f"satellite-{a.satellite}"
    scenario = satellite_dir / "scenario.yaml"
    if not scenario.is_file():
        scenario = run / "config/scenario.yaml"
    domain = a.domain if a.domain is not None else int(manifest.get("domain", 0))
    if not 0 <= domain <= 232:
        fail_usage(f"--domain must be 0..232, not {domain}")
    build = Path(a.build_dir)
    for exe in ("controller", "adcs_replay"):
        if not os.access(build / exe, os.X_OK):
            fail_usage(f"no {exe} executable in '{build}' (--build-dir)")
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    out = Path(a.out) if a.out else run / f"replay-{stamp}-{preset_name}"
    out.mkdir(parents=True, exist_ok=True)

    common = ["--qos", str(run / "config/qos.xml"), "--transport", manifest.get("transport", "adcs_udp_loopback"),
              "--domain", str(domain), "--clock", clock, "--rate-hz", str(manifest["rate_hz"]),
              "--satellite", str(a.satellite), "--discovery-timeout", str(a.discovery_timeout),
              "--priority", "0"]
    controller_cmd = [str(build / "controller"), *common, "--controller", str(preset),
                      "--scenario", str(scenario), "--stats", str(out / "controller_stats.json")]
    if clock == "realtime":
        # adcs_replay's send instants are its own start plus the recorded spacing, not the
        # plant's multiples of the period: the controller follows their arrival (as a controller
        # on another host than its plant does), phase_us after each, with the run's phase_us.
        controller_cmd += ["--phase-lock", "arrival", "--phase-us", str(recorded_phase_us(manifest))]
    replay_cmd = [str(build / "adcs_replay"), *common, "--recording", str(recording),
                  "--out", str(out), "--answer-timeout", str(a.answer_timeout)]
    (out / "commands.json").write_text(json.dumps(
        {"controller": " ".join(controller_cmd), "adcs_replay": " ".join(replay_cmd)}, indent=1) + "\n")
    with open(out / "controller.log", "w") as clog, open(out / "adcs_replay.log", "w") as rlog:
        controller = subprocess.Popen(controller_cmd, stdin=subprocess.DEVNULL, stdout=clog,
                                      stderr=subprocess.STDOUT)
        replay = subprocess.run(replay_cmd, stdin=subprocess.DEVNULL, stdout=rlog,
                                stderr=subprocess.STDOUT)
        controller.send_signal(signal.SIGTERM)
        try:
            controller.wait(timeout=10)
        except subprocess.TimeoutExpired:
            controller.kill()
            controller.wait()
    log = (out / "adcs_replay.log").read_text()
    sys.stdout.write(log)
    report_path = out / "replay_report.json"
    if replay.returncode not in (0, EXIT_DIVERGED) or not report_path.is_file():
        # 1: the recording cannot be used (the log names it); else a process failed.
        print(f"hil replay: FAILED: adcs_replay exited {replay.returncode} (log: {out}/adcs_replay.log)",
              file=sys.stderr)
        sys.exit(1 if replay.returncode == 1 else 2)
    report = json.loads(report_path.read_text())
    plot_svg(out / "replay.csv", out / "replay.svg",
             f"{run.name}: satellite {a.satellite}, recorded vs {preset_name} replayed")
    realtime = report.get("clock") == "realtime"
    if realtime:
        d = report["answered_sequence_first_difference"]
        print(f"hil replay: realtime: {report['samples_sent']} samples sent "
              f"({report['samples_late']} late by more than {report['late_threshold_us']:g} us); "
              f"{report['steps_compared']} seqs answered in both runs, "
              f"{report['steps_without_replayed_command']} in the recording only, "
              f"{report['steps_without_recorded_command']} in the replay only; answered sequence "
              + ("identical" if report["answered_sequence_identical"] else
                 f"differs from index {d['index']} (recorded {d['recorded']}, replayed {d['replayed']})"))
    if report["identical"]:
        print(f"hil replay: identical: {report['steps_compared']} commands of {preset_name} equal the "
              f"recorded ones ({out})")
    elif report["first_divergence"] is None:
        print(f"hil replay: diverged: no seq answered in both runs, nothing compared ({out})")
    else:
        d = report["first_divergence"]
        print(f"hil replay: diverged at seq {d['seq']} (t = {d['sim_time_s']} s, axis {d['axis']}): "
              f"recorded {d['recorded']}, replayed {d['replayed']}; largest difference "
              f"{report['max_abs_difference_nm']:.3g} N m ({out})")
    if not report["recording_complete"]:
        print(f"hil replay: the recording is damaged ({report['recording_damage']}): replayed up to "
              "the damage")
    sys.exit(0 if report["identical"] else EXIT_DIVERGED)


if __name__ == "__main__":
    main()
