#!/usr/bin/env python3
"""deploy/faults/campaign.py — the rig's fault campaign (issue #11 §3; deploy/faults/README.md).

    deploy/hil campaign deploy/faults/standard.yaml [--out DIR] [--only NAME,...] [--list]
                        [--build-dir DIR] [--keep-csv]

Runs the rig (deploy/hil run, realtime) once per fault of the campaign file, injects the fault
at a known plant time, checks the fault's expected behaviour and writes campaign.md (a Markdown
table), campaign.xml (JUnit) and campaign.json into the campaign folder
(<out>/<UTC>-<campaign>/, one sub-folder per fault with the run folder, the launcher's output and
injection.json). Exit status: 0 when every fault met its bounds, 1 when one did not, 2 on a
usage or set-up error.

Entries with `where: rig` run across the namespaced hosts of the campaign's rig file (`rig:
rig_file`, deploy/rigs/README.md): their faults are a host's link down for a while (`link`) or
impaired for the whole run (`impair`, deploy/hil --impair).

Entries with `where: guest` (the CAN wheel chain, the clock steps) run inside user-mode Linux
through deploy/vcan/with-vcan.sh: this script re-invokes itself there (--guest-entry DIR) and
injects from inside the guest, so the kill, the interface down/up and the clock step all happen
where the rig runs. The clock entries always boot the guest (ADCS_VCAN_FORCE_UML=1), refuse to
step a clock outside it, and the host's clock is read before and after each of them.
"""

import argparse
import csv
import datetime
import gzip
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    import yaml
except ImportError:  # pragma: no cover
    sys.exit("campaign: needs PyYAML (apt-get install python3-yaml)")

REPO = Path(__file__).resolve().parents[2]
HIL = REPO / "deploy" / "hil"
WITH_VCAN = REPO / "deploy" / "vcan" / "with-vcan.sh"
RIG_PY = REPO / "deploy" / "rigs" / "rig.py"
RESTARTABLE = ("controller", "wheel_bridge", "wheel_emulator")  # deploy/hil --restart
PROCESSES = ("controller", "plant_sim", "wheel_bridge", "wheel_emulator", "monitor")
SIGNALS = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP}
# trajectory.csv columns (0-based): t_s, h_w (wheel momentum), hdot_w (the wheel torque on the
# body: with --wheels emulator the torque measured on the bus, 0 when it is stale), tw_cmd (the
# command in force at the plant: 0 in its fail-safe and in the controller's safe mode).
COL_T, COL_H, COL_HDOT, COL_CMD = 0, (8, 9, 10), (11, 12, 13), (14, 15, 16)
DEFAULT_COMPARE = ("zero_torque_episodes", "command_deadline_misses", "controller_deadline_misses",
                   "safe_mode_episodes", "longest_zero_torque_s")


class EntryError(Exception):
    """The entry could not be run as planned (reported as a failed row, the campaign goes on)."""


def mono():
    return time.clock_gettime(time.CLOCK_MONOTONIC)


def real_minus_mono():
    """CLOCK_REALTIME − CLOCK_MONOTONIC [s], read as a tight pair."""
    best = None
    for _ in range(5):
        a = time.clock_gettime(time.CLOCK_MONOTONIC)
        r = time.clock_gettime(time.CLOCK_REALTIME)
        b = time.clock_gettime(time.CLOCK_MONOTONIC)
        if best is None or b - a < best[0]:
            best = (b - a, r - (a + b) / 2)
    return best[1]


def in_uml():
    """True inside the user-mode Linux guest that deploy/vcan/with-vcan.sh boots."""
    try:
        cmdline = Path("/proc/cmdline").read_text()
    except OSError:
        return False
    return "uml-init.sh" in cmdline and "rootfstype=hostfs" in cmdline


def log(msg):
    print(f"campaign: {msg}", flush=True)


# ---------------------------------------------------------------------------------------------
# The campaign file

def deep_merge(base, over):
    out = dict(base)
    for k, v in (over or {}).items():
        out[k] = deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def load_campaign(path):
    with open(path) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or "faults" not in doc:
        raise SystemExit(f"campaign: {path}: expected a mapping with 'faults'")
    settings = {"host": doc.get("host", {}), "guest": doc.get("guest", {}), "rig": doc.get("rig", {})}
    lo, hi = doc.get("domains", [180, 199])
    entries, seen = [], set()
    for i, raw in enumerate(doc["faults"]):
        name = raw.get("name")
        if not name or not re.fullmatch(r"[a-z0-9][a-z0-9_.-]*", name) or name in seen:
            raise SystemExit(f"campaign: {path}: faults[{i}]: missing, malformed or repeated name {name!r}")
        seen.add(name)
        where = raw.get("where", "host")
        if where not in ("host", "guest", "rig"):
            raise SystemExit(f"campaign: {path}: {name}: where must be host, guest or rig")
        e = deep_merge(settings[where], {k: v for k, v in raw.items() if k not in ("expect",)})
        e["expect"] = raw.get("expect", {})
        e["where"] = where
        e.setdefault("group", "other")
        e.setdefault("wheels", "model")
        e.setdefault("fault", {"kind": "none"})
        e.setdefault("why", "")
        e["domain"] = lo + i % (hi - lo + 1)
        kind = e["fault"].get("kind")
        if (kind in ("link", "impair")) != (where == "rig" and kind != "none"):
            raise SystemExit(f"campaign: {path}: {name}: the faults link and impair need where: rig, "
                             "and a rig entry has one of them or none")
        if where == "rig" and not e.get("rig_file"):
            raise SystemExit(f"campaign: {path}: {name}: where: rig needs rig: {{rig_file: FILE}}")
        entries.append(e)
    names = {e["name"] for e in entries}
    for e in entries:
        ref = e.get("reference")
        if ref and ref not in names:
            raise SystemExit(f"campaign: {path}: {e['name']}: reference '{ref}' is not in the campaign")
    return doc.get("name", Path(path).stem), doc.get("description", ""), entries


# ---------------------------------------------------------------------------------------------
# Running one entry (on the host, or inside the guest with --guest-entry)

def write_yaml(path, data):
    with open(path, "w") as f:
        yaml.safe_dump(data, f, sort_keys=False)


def prepare_inputs(e, d):
    """The scenario (and emulator config) this entry runs, written into its folder."""
    scenario = yaml.safe_load(open(REPO / e["scenario"]))
    rate = float(e["rate_hz"])
    scenario["duration_s"] = float(e["duration_s"])
    if "plant_step_s" in e:
        scenario["plant_step_s"] = float(e["plant_step_s"])
    scenario["control_period_s"] = 1.0 / rate
    fault = e["fault"]
    if fault["kind"] == "sensor":
        item = {"kind": fault["sensor"], "channel": fault["channel"], "start_s": float(e["inject_at_s"]),
                "duration_s": float(fault["duration_s"])}
        if "value" in fault:
            item["value"] = [float(v) for v in fault["value"]]
        scenario["sensor_faults"] = [item]
    sc_path = d / "scenario.yaml"
    write_yaml(sc_path, scenario)
    emu_path = None
    if e["wheels"] == "emulator":
        base = yaml.safe_load(open(REPO / "deploy/wheels/emulator.yaml"))
        emu = dict(base["wheel_emulator"])
        emu["profile"] = str(REPO / "deploy/wheels" / emu["profile"])
        emu.update(e.get("emulator", {}))
        faults = {}
        if fault["kind"] == "bus":
            for kind, spec in fault["emulator_faults"].items():
                spec = dict(spec)
                if not fault.get("whole_run"):
                    spec["start_s"] = round(float(e["_emulator_start_s"]), 3)
                faults[kind] = spec
        emu_path = d / "emulator.yaml"
        write_yaml(emu_path, {"wheel_emulator": emu, "faults": faults})
    return sc_path, emu_path


def hil_command(e, d, sc_path, emu_path, build_dir):
    fault = e["fault"]
    cmd = [str(HIL), "run", "--scenario", str(sc_path), "--controller", str(REPO / e["controller"]),
           "--clock", "realtime", "--rate-hz", str(e["rate_hz"]), "--duration", str(e["duration_s"]),
           "--out", str(d / "run"), "--domain", str(e["domain"]), "--csv-every", "0",
           "--discovery-timeout", str(e.get("discovery_timeout_s", 10))]
    if "priority" in e:
        cmd += ["--priority", str(e["priority"]), "--plant-priority", str(e["plant_priority"])]
    if e["wheels"] == "emulator":
        cmd += ["--wheels", "emulator", "--emulator-config", str(emu_path)]
    if e.get("monitor"):
        cmd += ["--monitor"]
    if e["where"] == "rig":
        cmd += ["--rig", str(REPO / e["rig_file"])]
        if fault["kind"] == "impair":
            cmd += ["--impair", f"{fault['host']}:{fault['spec']}"]
    restart = fault.get("restart") and fault.get("process") in RESTARTABLE
    if restart or fault["kind"] == "restart_refused":
        cmd += ["--restart", fault["process"]]
    if build_dir:
        cmd += ["--build-dir", str(build_dir)]
    return cmd


def read_pids(run_dir):
    pids = {}
    try:
        for line in (run_dir / "pids").read_text().splitlines():
            name, pid = line.split()
            pids[name] = int(pid)
    except (OSError, ValueError):
        pass
    return pids


SPDLOG_STAMP = r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3})\] \[\w+\] "


def spdlog_real(stamp):
    """spdlog's default stamp (local time, ms) → CLOCK_REALTIME [s]."""
    return datetime.datetime.strptime(stamp, "%Y-%m-%d %H:%M:%S.%f").timestamp()


def find_log_line(path, pattern):
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return None
    m = re.search(SPDLOG_STAMP + pattern, text, re.M)
    return m


def csv_last_t(path, state):
    """Plant time of the last complete row of the growing trajectory.csv (None if none yet)."""
    try:
        size = os.stat(path).st_size
    except OSError:
        return None
    if size == state.get("size"):
        return None
    state["size"] = size
    with open(path, "rb") as f:
        f.seek(max(0, size - 4096))
        tail = f.read()
    lines = tail.split(b"\n")
    if len(lines) < 2:
        return None
    last = lines[-2]  # the last complete line (the file ends in a partial one or "\n")
    try:
        return float(last.split(b",", 1)[0])
    except ValueError:
        return None


class PlantClock:
    """Plant time ↔ CLOCK_MONOTONIC. plant_sim puts its step 0 on a multiple of the control period
    on CLOCK_MONOTONIC (rt::LoopPhase) and keeps simulated time equal to the time since step 0
    (late steps are integrated at once). Every row of trajectory.csv seen at monotonic time M with
    plant time t bounds step 0 from above: step0 ≤ M − t (the row cannot be computed before its
    instant). The tightest bound, snapped down to the period grid, is step 0 when the smallest
    writer lag seen (rows reach the file in 64 KiB flushes of 20 ms drains) is under one period."""

    def __init__(self, run_dir, period_s):
        self.csv = run_dir / "trajectory.csv"
        self.period_s = period_s
        self.ub = math.inf
        self.samples = 0
        self.state = {}

    def poll(self):
        m = mono()
        t = csv_last_t(self.csv, self.state)
        if t is not None:
            self.samples += 1
            self.ub = min(self.ub, m - t)
        return t, m

    def watch(self, seconds):
        end = mono() + seconds
        while mono() < end:
            self.poll()
            time.sleep(0.002)

    @property
    def step0(self):
        return math.floor(self.ub / self.period_s + 1e-9) * self.period_s

    @property
    def min_lag_s(self):
        return self.ub - self.step0

    def plant_time(self, m):
        return m - self.step0

    def plant_time_guess(self):
        """Plant time now, from the bound so far (0 before the first row)."""
        return 0.0 if math.isinf(self.ub) else mono() - self.ub


def wait_for_run_dir(d, proc, timeout_s):
    end = mono() + timeout_s
    while mono() < end:
        dirs = [p for p in (d / "run").glob("*") if p.is_dir()] if (d / "run").is_dir() else []
        if dirs:
            return dirs[0]
        if proc.poll() is not None:
            raise EntryError(f"deploy/hil ended (exit {proc.returncode}) before it made a run folder")
        time.sleep(0.02)
    raise EntryError("no run folder after %.0f s" % timeout_s)


def wait_for_plant_loop(run_dir, proc, timeout_s):
    end = mono() + timeout_s
    while mono() < end:
        m = find_log_line(run_dir / "plant_sim.log", r"plant_sim: loop thread")
        if m:
            return spdlog_real(m.group(1))
        if proc.poll() is not None:
            raise EntryError(f"deploy/hil ended (exit {proc.returncode}) before plant_sim's loop started")
        time.sleep(0.005)
    raise EntryError("plant_sim's loop did not start within %.0f s" % timeout_s)


def sleep_until(m):
    while True:
        left = m - mono()
        if left <= 0:
            return
        time.sleep(min(left, 0.05) if left > 0.002 else left)


def start_extra_monitor(e, out_dir, build_dir, age_clock):
    """A monitor of our own next to the rig (same domain), e.g. with real-time ages."""
    bin_dir = Path(build_dir) if build_dir else REPO / "build/default/bin"
    cmd = [str(bin_dir / "monitor"), "--qos", str(REPO / "deploy/qos/adcs_qos.xml"),
           "--monitor-qos", str(REPO / "monitor/qos/monitor_qos.xml"), "--transport", "adcs_udp_loopback",
           "--domain", str(e["domain"]), "--clock", "realtime", "--rate-hz", str(e["rate_hz"]),
           "--out", str(out_dir), "--quiet", "--age-clock", age_clock]
    logf = open(str(out_dir) + ".log", "w")
    return subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=logf, stderr=subprocess.STDOUT)


def stop_process(p, sig=signal.SIGINT, timeout_s=30):
    if p is None or p.poll() is not None:
        return
    try:
        p.send_signal(sig)
        p.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()


def stop_group(proc):
    """Stops deploy/hil and everything it started: SIGTERM to its process group, SIGKILL after 15 s."""
    os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def run_entry(e, d, build_dir):
    """Runs the rig for entry e in folder d and injects its fault; writes d/injection.json."""
    fault = e["fault"]
    kind = fault["kind"]
    info = {"entry": e["name"], "kind": kind, "where": "guest" if in_uml() else "host",
            "actions": [], "error": None}
    sc_path, emu_path = prepare_inputs(e, d)
    cmd = hil_command(e, d, sc_path, emu_path, build_dir)
    info["command"] = cmd
    hil_log = open(d / "hil.log", "w")
    t_start = mono()
    if kind == "restart_refused":
        r = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=hil_log, stderr=subprocess.STDOUT,
                           timeout=60)
        info.update(hil_rc=r.returncode, hil_wall_s=mono() - t_start)
        (d / "injection.json").write_text(json.dumps(info, indent=2) + "\n")
        return info
    if kind == "clock" and not in_uml():
        raise EntryError("refusing to step CLOCK_REALTIME outside the user-mode Linux guest")
    extra_monitor = None
    if e.get("extra_monitor") == "realtime":
        # A monitor of the campaign's own with ages on CLOCK_REALTIME (the clock rows and their
        # reference, so both carry the same load). In the clock rows it is paused across the step:
        # samples stamped before the step are then received after it, deterministically (as by
        # a monitor that is busy, or on another host).
        extra_monitor = start_extra_monitor(e, d / "monitor-realtime-ages", build_dir, "realtime")
    offset0 = real_minus_mono()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=hil_log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    restarted_monitor = None
    budget_s = float(e.get("timeout_s", 3 * float(e["duration_s"]) + 120))
    try:
        run_dir = wait_for_run_dir(d, proc, 60)
        info["run_dir"] = str(run_dir)
        loop_real = wait_for_plant_loop(run_dir, proc, float(e.get("discovery_timeout_s", 10)) * 3 + 60)
        info["plant_loop_log_mono"] = loop_real - offset0
        period = 1.0 / float(e["rate_hz"])
        clock = PlantClock(run_dir, period)
        inject_at = float(e["inject_at_s"])
        runtime = kind in ("signal", "ifdown", "clock", "link")
        # Locate step 0 from the CSV: polled up to shortly before the injection (3 s otherwise).
        clock.watch(max(0.5, inject_at - 0.8 - clock.plant_time_guess()) if runtime else 3.0)
        if clock.samples == 0:
            clock.watch(5.0)
        if clock.samples == 0:
            raise EntryError("trajectory.csv did not grow after plant_sim's loop started")
        info.update(step0_mono=clock.step0, step0_bound_mono=clock.ub, step0_min_lag_s=clock.min_lag_s,
                    step0_csv_samples=clock.samples, period_s=period, offset_real_minus_mono=offset0)
        if runtime:
            target = clock.step0 + inject_at
            pre = 0.3 if kind == "clock" else 0.0
            sleep_until(target - pre - 0.05)
            t_csv, m_csv = clock.poll()
            if t_csv is None:
                t_csv, m_csv = None, None
            info["csv_t_before_injection"] = csv_last_t(run_dir / "trajectory.csv", {}) if t_csv is None else t_csv
            info["csv_t_before_injection_mono"] = m_csv if m_csv is not None else mono()
            if kind == "signal":
                inject_signal(e, fault, run_dir, target, info, d)
                if fault["process"] == "monitor" and fault.get("restart"):
                    restarted_monitor = info.pop("_monitor_proc")
            elif kind == "ifdown":
                iface = e.get("can", "vcan0")
                sleep_until(target)
                m0 = mono()
                subprocess.run(["ip", "link", "set", iface, "down"], check=True)
                info["actions"].append({"what": f"ip link set {iface} down", "mono": m0})
                time.sleep(float(fault["down_s"]))
                m1 = mono()
                subprocess.run(["ip", "link", "set", iface, "up"], check=True)
                info["actions"].append({"what": f"ip link set {iface} up", "mono": m1})
                info["inject_mono"] = m0
            elif kind == "link":
                # The host's link down (a partition: nothing in or out), then up again: what
                # `rig.py link` does, with ip itself, so that the instants are the link's.
                h = rig_host(e, fault["host"])
                link = ["ip", "-n", h["namespace"], "link", "set", h["interface"]]
                sleep_until(target)
                m0 = mono()
                subprocess.run(link + ["down"], check=True)
                info["actions"].append({"what": f"{' '.join(link)} down", "mono": m0})
                sleep_until(m0 + float(fault["down_s"]))
                m1 = mono()
                subprocess.run(link + ["up"], check=True)
                info["actions"].append({"what": f"{' '.join(link)} up", "mono": m1})
                info["inject_mono"] = m0
            elif kind == "clock":
                if extra_monitor is None:
                    raise EntryError("a clock row needs extra_monitor: realtime")
                sleep_until(target - pre)
                extra_monitor.send_signal(signal.SIGSTOP)
                info["actions"].append({"what": "SIGSTOP the real-time-age monitor", "mono": mono()})
                sleep_until(target)
                before = real_minus_mono()
                m0 = mono()
                time.clock_settime(time.CLOCK_REALTIME, time.clock_gettime(time.CLOCK_REALTIME) + float(fault["step_s"]))
                after = real_minus_mono()
                info["actions"].append({"what": f"clock_settime(CLOCK_REALTIME, now {float(fault['step_s']):+g} s)",
                                        "mono": m0})
                info["inject_mono"] = m0
                info["guest_clock_step_s"] = after - before
                sleep_until(target + pre)
                extra_monitor.send_signal(signal.SIGCONT)
                info["actions"].append({"what": "SIGCONT the real-time-age monitor", "mono": mono()})
            info["t_inj"] = info["inject_mono"] - clock.step0
        try:
            proc.wait(timeout=max(10.0, budget_s - (mono() - t_start)))
        except subprocess.TimeoutExpired:
            info["error"] = "deploy/hil did not end within %.0f s; stopped" % budget_s
            stop_group(proc)
        info["hil_end_mono"] = mono()
        info["hil_rc"] = proc.returncode
    except BaseException as err:  # the rig is stopped whatever went wrong, Ctrl-C included
        info["error"] = str(err) if isinstance(err, EntryError) else f"{type(err).__name__}: {err}"
        if proc.poll() is None:
            stop_group(proc)
        info["hil_rc"] = proc.returncode
        if not isinstance(err, Exception):
            raise
    finally:
        # Our own monitors end with the run: SIGINT writes their summary.
        stop_process(restarted_monitor)
        if extra_monitor is not None:
            try:
                extra_monitor.send_signal(signal.SIGCONT)
            except ProcessLookupError:
                pass
            stop_process(extra_monitor)
        info["hil_wall_s"] = mono() - t_start
        info["offset_real_minus_mono_end"] = real_minus_mono()
        (d / "injection.json").write_text(json.dumps(info, indent=2) + "\n")
    return info


def rig_host(e, name):
    """Host `name` of the entry's rig file, as deploy/rigs/rig.py validates it."""
    sys.path.insert(0, str(RIG_PY.parent))
    import rig  # deploy/rigs/rig.py
    try:
        return rig.host(rig.load(str(REPO / e["rig_file"])), name)
    except rig.RigError as err:
        raise EntryError(str(err))


def inject_signal(e, fault, run_dir, target, info, d):
    name = fault["process"]
    sig = SIGNALS[fault["action"]]
    pid = read_pids(run_dir).get(name)
    if pid is None:
        raise EntryError(f"no pid of {name} in {run_dir}/pids")
    argv = None
    if name == "monitor" and fault.get("restart"):
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[:-1]
        argv = [a.decode() for a in argv]
        i = argv.index("--out")
        argv[i + 1] = str(run_dir / "monitor-restarted")
    sleep_until(target)
    m0 = mono()
    os.kill(pid, sig)
    info["inject_mono"] = m0
    info["pid"] = pid
    info["actions"].append({"what": f"{sig.name} {name} (pid {pid})", "mono": m0})
    if fault["action"] == "stop":
        sleep_until(m0 + float(fault["stop_s"]))
        m1 = mono()
        os.kill(pid, signal.SIGCONT)
        info["actions"].append({"what": f"SIGCONT {name} (pid {pid})", "mono": m1})
    if argv is not None:
        # deploy/hil restarts only controller, wheel_bridge, wheel_emulator: the monitor is
        # started again here with its own command line, into <run>/monitor-restarted.
        logf = open(run_dir / "monitor-restarted.log", "w")
        info["_monitor_proc"] = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=logf,
                                                 stderr=subprocess.STDOUT)
        info["actions"].append({"what": f"monitor started again by the campaign (pid {info['_monitor_proc'].pid})",
                                "mono": mono()})
        info["restarted_monitor_argv"] = argv


# ---------------------------------------------------------------------------------------------
# Evaluation (always on the host, from the files)

def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_trajectory(run_dir):
    """(t, cmd_zero, bus_zero, h) per row: whether the command in force is zero, whether the
    wheel torque on the body (hdot_w) is zero, and the wheel momentum."""
    path = run_dir / "trajectory.csv"
    gz = run_dir / "trajectory.csv.gz"
    if path.exists():
        f = open(path, newline="")
    elif gz.exists():
        f = gzip.open(gz, "rt", newline="")
    else:
        return None
    rows = []
    with f:
        reader = csv.reader(f)
        next(reader, None)
        for r in reader:
            if len(r) < 17:
                break  # a partial last line (plant_sim killed)
            try:
                rows.append((float(r[COL_T]), all(float(r[i]) == 0.0 for i in COL_CMD),
                             all(float(r[i]) == 0.0 for i in COL_HDOT),
                             tuple(float(r[i]) for i in COL_H),
                             tuple(r[i] for i in COL_HDOT), tuple(r[i] for i in COL_CMD)))
            except ValueError:
                break
    return rows


def torque_events(rows, t_from, bus):
    """First zero-torque row at or after t_from, the first row with torque after it, and the
    zero-torque stretches (from the first row with torque on)."""
    idx = 2 if bus else 1
    first_torque = next((r[0] for r in rows if not r[idx]), None)
    t_zero = t_rec = None
    for r in rows:
        if r[0] < t_from:
            continue
        if t_zero is None:
            if r[idx]:
                t_zero = r[0]
        elif not r[idx]:
            t_rec = r[0]
            break
    longest, start, zero_after = 0.0, None, 0
    step = (rows[1][0] - rows[0][0]) if len(rows) > 1 else 0.001
    for r in rows:
        if first_torque is None or r[0] < first_torque:
            continue
        if r[idx]:
            if start is None:
                start = r[0]
            if r[0] >= t_from:
                zero_after += 1
        elif start is not None:
            longest = max(longest, r[0] - start)
            start = None
    if start is not None:
        longest = max(longest, rows[-1][0] + step - start)
    # The command in force just before the first zero stretch after t_from (u_pre), the first
    # one after it (u1) and the next different one (u2). A command computed from fresh samples
    # belongs to the state after the outage: u1 lies near u2 (10 ms later), far from u_pre (taken
    # before the outage). u1 nearer u_pre than u2 means the law ran on pre-outage samples.
    before = after = second = None
    if t_zero is not None:
        col = 4 if bus else 5
        for r in rows:
            if r[0] < t_zero and not r[idx]:
                before = r[col]
            if t_rec is not None and r[0] >= t_rec and not r[idx]:
                if after is None:
                    after = r[col]
                elif r[col] != after:
                    second = r[col]
                    break
    return {"t_zero": t_zero, "t_recover": t_rec, "first_torque": first_torque,
            "torque_before_zero": before, "torque_after_zero": after, "torque_after_zero_next": second,
            "longest_zero_s": longest, "zero_s_after_injection": zero_after * step,
            "t_end": rows[-1][0] if rows else None}


def collect(e, d):
    """Everything the checks need, from the entry's folder."""
    inj = load_json(d / "injection.json") or {}
    data = {"inj": inj, "hil_rc": inj.get("hil_rc"), "hil_log": ""}
    try:
        data["hil_log"] = (d / "hil.log").read_text(errors="replace")
    except OSError:
        pass
    run_dir = Path(inj["run_dir"]) if inj.get("run_dir") else None
    data["run_dir"] = run_dir
    if run_dir is None:
        return data
    for key, name in (("manifest", "manifest.json"), ("plant", "plant_stats.json"),
                      ("controller", "controller_stats.json"), ("bridge", "bridge_stats.json"),
                      ("metrics", "metrics.json")):
        data[key] = load_json(run_dir / name)
    data["monitor"] = load_json(run_dir / "monitor" / "monitor_summary.json")
    data["monitor_restarted"] = load_json(run_dir / "monitor-restarted" / "monitor_summary.json")
    data["monitor_realtime"] = load_json(d / "monitor-realtime-ages" / "monitor_summary.json")
    try:
        data["events"] = (run_dir / "events.log").read_text()
    except OSError:
        data["events"] = ""
    data["pids"] = read_pids(run_dir)
    data["rows"] = read_trajectory(run_dir)
    for name in ("wheel_emulator", "plant_sim", "controller", "wheel_bridge"):
        try:
            data[name + "_log"] = (run_dir / f"{name}.log").read_text(errors="replace")
        except OSError:
            data[name + "_log"] = ""
    return data


def emulator_timing(data):
    """Emulator time (its cycles × step_s) against CLOCK_MONOTONIC: its loop start (log stamp)
    and its average pace (cycles × step over the wall time it ran; < 1 when it skipped cycles)."""
    text = data.get("wheel_emulator_log", "")
    start = re.search(SPDLOG_STAMP + r"wheel_emulator: loop running", text, re.M)
    end = re.search(SPDLOG_STAMP + r"wheel_emulator: cycles=(\d+)", text, re.M)
    inj = data["inj"]
    if not start or "offset_real_minus_mono" not in inj:
        return None
    off = inj["offset_real_minus_mono"]
    start_mono = spdlog_real(start.group(1)) - off
    out = {"start_mono": start_mono, "pace": None}
    if end:
        wall = spdlog_real(end.group(1)) - off - start_mono
        step = float((data.get("emulator_cfg") or {}).get("step_s", 0.001))
        if wall > 0:
            out["pace"] = min(1.0, int(end.group(2)) * step / wall)
    return out


def counters(data):
    """The loop's health figures, for comparisons with a reference run."""
    p, c = data.get("plant") or {}, data.get("controller") or {}
    ev = data.get("torque") or {}
    out = {"zero_torque_episodes": p.get("zero_torque_episodes"),
           "command_deadline_misses": p.get("command_deadline_misses"),
           "controller_deadline_misses": c.get("deadline_misses"),
           "safe_mode_episodes": c.get("safe_mode_episodes"),
           "longest_zero_torque_s": ev.get("longest_zero_s"),
           "wheel_stale_episodes": (p.get("measured_wheels") or {}).get("stale_episodes"),
           "max_round_trip_s": ((p.get("loop_round_trip_ns") or {}).get("max") or 0) / 1e9 if p else None,
           "final_attitude_error_deg": ((data.get("metrics") or {}).get("values") or {}).get("final_attitude_error_deg")}
    return out


class Checks:
    def __init__(self):
        self.items = []  # (name, ok: True/False/None, detail)

    def add(self, name, ok, detail=""):
        self.items.append((name, None if ok is None else bool(ok), detail))

    @property
    def failed(self):
        return [i for i in self.items if i[1] is False]


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, float):
        if math.isinf(v):
            return "∞"
        return f"{v:.{digits}f}"
    return str(v)


def interval_check(measured_lo, measured_hi, bound):
    """True when some value of [measured_lo, measured_hi] lies in [bound[0], bound[1]]."""
    lo, hi = bound
    return measured_hi >= lo and measured_lo <= hi


def evaluate(e, d, refs):
    data = collect(e, d)
    data["emulator_cfg"] = (yaml.safe_load(open(d / "emulator.yaml"))["wheel_emulator"]
                            if (d / "emulator.yaml").exists() else None)
    inj, fault, expect = data["inj"], e["fault"], e["expect"]
    kind = fault["kind"]
    ck = Checks()
    row = {"name": e["name"], "group": e["group"], "where": e["where"], "why": e.get("why", ""),
           "expectation": e.get("expectation", ""), "fault": fault, "expect": expect}
    if inj.get("error"):
        ck.add("run", False, inj["error"])
    bus = e["wheels"] == "emulator"
    row["torque_source"] = "wheel torque measured on the bus (hdot_w)" if bus else "command in force (tw_cmd)"

    # The injection's plant time and its uncertainty interval [lo, hi].
    t_inj = t_lo = t_hi = None
    note = ""
    if kind == "sensor":
        t_inj = t_lo = t_hi = float(e["inject_at_s"])
        note = "exact (scenario sensor_faults start_s)"
    elif kind in ("signal", "ifdown", "clock", "link") and inj.get("t_inj") is not None:
        t_inj = t_hi = inj["t_inj"]
        if inj.get("where") == "guest":
            # The guest cannot keep the plant on the wall clock's pace: it may lag. The plant had
            # reached at least the last CSV row seen just before the injection.
            lag = inj["inject_mono"] - inj.get("csv_t_before_injection_mono", inj["inject_mono"])
            seen = inj.get("csv_t_before_injection")
            t_lo = min(t_hi, seen + lag) if seen is not None else t_hi - 1.0
            t_lo = min(t_lo, t_hi)
            note = f"guest: plant time in [{t_lo:.3f}, {t_hi:.3f}] (the plant lags the wall clock)"
        else:
            t_lo = t_hi
            lag_ms = inj.get("step0_min_lag_s", 0) * 1e3
            note = (f"wall clock → plant time, step 0 on the {inj.get('period_s', 0.01) * 1e3:.0f} ms grid "
                    f"(tightest CSV bound {lag_ms:.1f} ms after it, {inj.get('step0_csv_samples')} samples)")
    elif kind == "bus" and fault.get("whole_run"):
        note = "the whole run (emulator faults from its start, no end)"
    elif kind == "bus":
        timing = emulator_timing(data)
        start_s = float(e["_emulator_start_s"])
        if timing and inj.get("step0_mono") is not None:
            t_lo = timing["start_mono"] + start_s - inj["step0_mono"]
            pace = timing["pace"] or 1.0
            t_inj = timing["start_mono"] + start_s / pace - inj["step0_mono"]
            t_hi = None
            note = (f"emulator time {start_s:.2f} s (its cycles × step); its average pace {pace:.2f} "
                    f"puts it at plant time ≈ {t_inj:.2f} s, not before {t_lo:.2f} s")
            data["emulator_timing"] = timing
    row["t_inj"], row["t_inj_lo"], row["t_inj_hi"], row["t_inj_note"] = t_inj, t_lo, t_hi, note

    rows = data.get("rows")
    ev = None
    if rows and t_lo is not None:
        ev = torque_events(rows, t_lo, bus)
    elif rows:
        ev = torque_events(rows, float(e.get("inject_at_s", 0)), bus)
    data["torque"] = ev
    row["counters"] = counters(data)

    # Time to zero torque, time to recover (from the injection, plant time).
    ttz = ttr = None
    ttz_iv = ttr_iv = None
    if ev and t_inj is not None:
        hi_ref = t_hi if t_hi is not None else t_inj
        if ev["t_zero"] is not None:
            ttz = ev["t_zero"] - t_inj
            ttz_iv = (ev["t_zero"] - hi_ref, ev["t_zero"] - t_lo)
        if ev["t_recover"] is not None:
            ttr = ev["t_recover"] - t_inj
            ttr_iv = (ev["t_recover"] - hi_ref, ev["t_recover"] - t_lo)
    row["time_to_zero_s"], row["time_to_recover_s"] = ttz, ttr
    row["t_zero"] = ev["t_zero"] if ev else None
    row["t_recover"] = ev["t_recover"] if ev else None
    zb, rb = expect.get("zero_torque_s"), expect.get("recover_s")
    if zb is not None:
        if ev is None:
            ck.add("time to zero torque", False, "no trajectory")
        elif zb == "none":
            # Ridden through: no zero torque from the injection to the end of the fault's window
            # (window_s; the whole rest of the run without it).
            win = expect.get("window_s")
            t_end = (t_inj + float(win)) if (win is not None and t_inj is not None) else math.inf
            hit = ev["t_zero"] is not None and ev["t_zero"] <= t_end
            span = f"in the {win} s after the injection" if win is not None else "after the injection"
            ck.add("time to zero torque", not hit,
                   f"no zero-torque row {span}" if not hit
                   else f"zero torque at t = {ev['t_zero']:.3f} s, {ev['t_zero'] - (t_inj or 0):.3f} s after the injection (expected none {span})")
        else:
            ok = ttz_iv is not None and interval_check(ttz_iv[0], ttz_iv[1], zb)
            ck.add("time to zero torque", ok, f"{fmt(ttz)} s, bound [{zb[0]}, {zb[1]}] s")
    if rb is not None and zb != "none":
        if ev is None:
            ck.add("time to recover", False, "no trajectory")
        elif rb == "never":
            # No torque from 0.5 s after the injection (its latest possible plant time) to the end.
            t_after = (t_hi if t_hi is not None else (t_inj or 0.0)) + 0.5
            idx = 2 if bus else 1
            late = next((r[0] for r in rows if r[0] >= t_after and not r[idx]), None) if rows else None
            ok = ev["t_zero"] is not None and late is None
            if ok:
                row["never_from"] = t_after
            ck.add("time to recover", ok, f"no torque from t = {t_after:.2f} s to the end ({ev['t_end']:.2f} s)"
                   if ok else f"torque again at t = {fmt(late)} s (expected never)")
        elif rb == "any":
            ok = ev["t_zero"] is not None and ev["t_recover"] is not None
            ck.add("time to recover", ok, f"zero at t = {fmt(ev['t_zero'])} s, torque again at t = {fmt(ev['t_recover'])} s"
                   if ok else "no zero and torque again after the injection")
        else:
            ok = ttr_iv is not None and interval_check(ttr_iv[0], ttr_iv[1], rb)
            ck.add("time to recover", ok, f"{fmt(ttr)} s, bound [{rb[0]}, {rb[1]}] s")

    # After an outage the first torque must come from fresh samples (torque_events).
    if ev and not bus and isinstance(zb, list) and ev.get("torque_after_zero") and ev.get("torque_before_zero") \
            and ev.get("torque_after_zero_next"):
        u_pre, u1, u2 = ([float(x) for x in v] for v in
                         (ev["torque_before_zero"], ev["torque_after_zero"], ev["torque_after_zero_next"]))
        d_pre, d_post = math.dist(u1, u_pre), math.dist(u1, u2)
        stale = d_pre < d_post
        row["stale_torque"] = {"u_pre": u_pre, "u1": u1, "u2": u2, "d_pre": d_pre, "d_post": d_post}
        ck.add("first torque after the outage from fresh samples", not stale,
               (f"the command applied at t = {ev['t_recover']:.3f} s, ({', '.join(ev['torque_after_zero'])}) N m, "
                f"continues the pre-outage commands (|Δ| {d_pre:.4f} N m to the last one) and not the "
                f"next one ({d_post:.4f} N m): computed from samples taken before the outage")
               if stale else f"|Δ| {d_post:.4f} N m to the next command, {d_pre:.4f} N m to the last pre-outage one")

    # Final attitude error.
    fe = row["counters"]["final_attitude_error_deg"]
    row["final_error_deg"] = fe
    fb = expect.get("final_error_deg_max")
    if fb is not None:
        ck.add("final attitude error", fe is not None and fe <= fb, f"{fmt(fe, 4)} deg, bound ≤ {fb} deg")

    # Torque commanded from bad data: must be 0 wherever plant_sim wrote its stats.
    plant = data.get("plant")
    bad = ((plant or {}).get("sensor_faults") or {}).get("torque_from_bad_data")
    row["torque_from_bad_data"] = bad
    if plant is not None:
        ck.add("torque from bad data = 0", bad == 0, f"{bad}")
    elif kind != "restart_refused":
        row["torque_from_bad_data_note"] = "no plant_stats.json (plant_sim killed)"

    # The launcher's exit status.
    want_rc = expect.get("hil_exit", 0)
    if want_rc is not None:
        ck.add("deploy/hil exit status", data["hil_rc"] == want_rc, f"{data['hil_rc']} (expected {want_rc})")

    # No worse than the reference run (the loop's health counters).
    ref_name = e.get("reference")
    cmp_spec = expect.get("no_worse_than_reference")
    if cmp_spec:
        ref = refs.get(ref_name)
        names = DEFAULT_COMPARE if cmp_spec is True else cmp_spec
        tol = expect.get("reference_tolerance", {})
        if ref is None:
            ck.add(f"no worse than {ref_name}", False, "the reference run is missing")
        else:
            bad_items, parts = [], []
            for n in names:
                mine, theirs = row["counters"].get(n), ref["counters"].get(n)
                if mine is None or theirs is None:
                    bad_items.append(f"{n}: {mine} vs {theirs}")
                    continue
                t = tol.get(n, tol.get("default", {"factor": 1.0, "extra": 0}))
                limit = theirs * float(t.get("factor", 1.0)) + float(t.get("extra", 0))
                parts.append(f"{n} {fmt(mine)} ≤ {fmt(limit)}")
                if mine > limit + 1e-9:
                    bad_items.append(f"{n} {fmt(mine)} > {fmt(limit)} (reference {fmt(theirs)})")
            ck.add(f"no worse than {ref_name}", not bad_items, "; ".join(bad_items) if bad_items else "; ".join(parts))

    kind_checks(e, data, ck, row, refs)
    row["checks"] = ck.items
    row["passed"] = not ck.failed
    row["wall_s"] = inj.get("hil_wall_s")
    row["data_summary"] = {k: data.get(k) for k in ("hil_rc",)}
    return row


def kind_checks(e, data, ck, row, refs):
    """The checks that follow from the fault's kind (deploy/faults/README.md)."""
    fault, inj = e["fault"], data["inj"]
    kind = fault["kind"]
    plant, ctrl, bridge = data.get("plant") or {}, data.get("controller") or {}, data.get("bridge") or {}
    events, hil_log = data.get("events", ""), data.get("hil_log", "")
    manifest = data.get("manifest") or {}
    if kind == "none":
        ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
    if kind == "restart_refused":
        ok = data["hil_rc"] == 1 and "cannot be restarted" in hil_log and fault["process"] in hil_log
        line = next((l for l in hil_log.splitlines() if "restart" in l), "")
        ck.add("launcher refuses --restart " + fault["process"], ok, line.strip())
    if kind == "signal":
        name, action, restart = fault["process"], fault["action"], bool(fault.get("restart"))
        if name == "plant_sim":
            if action == "kill":
                ck.add("launcher names plant_sim", "plant_sim exited with code 137" in hil_log,
                       next((l for l in hil_log.splitlines() if "FAILED" in l), "no FAILED line"))
                others = {k: v for k, v in (manifest.get("exit_codes") or {}).items() if k != "plant_sim"}
                ck.add("the others stopped cleanly", bool(others) and all(v == 0 for v in others.values()),
                       f"exit codes {manifest.get('exit_codes')}")
                ck.add("controller stats written", data.get("controller") is not None, "controller_stats.json")
                if bridge or e["wheels"] == "emulator":
                    ck.add("bridge stats written", data.get("bridge") is not None, "bridge_stats.json")
                if inj.get("inject_mono") and inj.get("hil_end_mono"):
                    dt = inj["hil_end_mono"] - inj["inject_mono"]
                    row["launcher_end_after_kill_s"] = dt
                    ck.add("run ended after the kill", dt <= float(e["expect"].get("ended_within_s", 10)),
                           f"{dt:.2f} s after the kill (bound {e['expect'].get('ended_within_s', 10)} s: "
                           "SIGTERM, 5 s, then SIGKILL)")
            else:
                cu = plant.get("caught_up_steps", 0)
                need = 0.9 * float(fault["stop_s"]) / float(plant_step(e))
                ck.add("plant caught up the stopped steps", cu >= need,
                       f"caught_up_steps {cu} (≥ {need:.0f})")
                ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
                ck.add("controller safe mode entered", (ctrl.get("safe_mode_episodes") or 0) >= 2,
                       f"safe_mode_episodes {ctrl.get('safe_mode_episodes')} (1 at the end of every run)")
        elif name == "monitor":
            if action == "kill":
                # deploy/hil fails a monitored run whose monitor did not end cleanly (its output
                # is missing), after the scenario ran to its end.
                ck.add("launcher names the monitor", "the monitor ended with code 137" in hil_log,
                       next((l for l in hil_log.splitlines() if "FAILED" in l), "no FAILED line"))
            if restart:
                m = data.get("monitor_restarted") or {}
                got = ((m.get("topics") or {}).get("attitude") or {}).get("received", 0)
                ck.add("restarted monitor received samples", got > 0, f"attitude samples {got}")
            ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
        else:
            if action == "kill":
                ended = f"{name} ended by signal 9" in events
                ck.add(f"events.log: {name} ended by signal 9", ended,
                       next((l for l in events.splitlines() if name in l), "no event"))
                if restart:
                    ck.add(f"events.log: {name} restarted", f"{name} restarted (restart 1" in events,
                           next((l for l in events.splitlines() if "restarted" in l), "no restart event"))
                    ck.add("new pid in <run>/pids", data["pids"].get(name) not in (None, inj.get("pid")),
                           f"{inj.get('pid')} → {data['pids'].get(name)}")
                else:
                    ck.add("launcher names it", f"{name} ended by signal 9" in hil_log and "FAILED" in hil_log,
                           next((l for l in hil_log.splitlines() if "FAILED" in l), "no FAILED line"))
                ck.add("plant ran to its end", plant.get("completed") is True, f"{plant.get('completed')}")
            else:
                ck.add("no process event (a stopped process is not ended)", events.strip() == "",
                       events.strip().replace("\n", "; ") or "none")
                ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
            if name == "controller":
                # The fault's own episode; one more on a loaded machine is a load episode (the
                # time-to-zero and recover checks are on the fault's own).
                eps = plant.get("zero_torque_episodes")
                ck.add("plant zero-torque episode(s)", (eps or 0) >= 1, f"{eps}")
    if kind == "sensor":
        sf = plant.get("sensor_faults") or {}
        rate, dur = float(e["rate_hz"]), float(fault["duration_s"])
        samples = 1 if fault["sensor"] == "spike" else round(rate * dur)
        ck.add("samples corrupted as configured", sf.get("corrupted_samples") == samples,
               f"{sf.get('corrupted_samples')} (expected {samples})")
        inval = samples if fault["sensor"] == "nan" else 0
        ck.add("samples invalid", sf.get("invalid_samples") == inval, f"{sf.get('invalid_samples')} (expected {inval})")
        rej = ((ctrl.get("rejected") or {}).get(fault["channel"]) or {}).get("NaN/Inf value")
        if fault["sensor"] == "nan":
            ck.add("controller rejected them (NaN/Inf)", rej == samples, f"{rej} (expected {samples})")
        else:
            total = sum(sum(v.values()) for v in (ctrl.get("rejected") or {}).values())
            ck.add("controller rejected nothing (valid-looking samples)", total == 0, f"{total}")
        if fault["sensor"] == "dropout":
            ck.add("controller saw the gap (deadline misses ≥ 1)", (ctrl.get("deadline_misses") or 0) >= 1,
                   f"{ctrl.get('deadline_misses')}")
    if kind == "bus":
        emu_log = data.get("wheel_emulator_log", "")
        m = re.search(r"wheel_emulator: cycles=.*", emu_log)
        stats = dict(re.findall(r"(\w+)=(\d+)", m.group(0))) if m else {}
        for fk, spec in fault["emulator_faults"].items():
            n = int(stats.get(f"fault_{fk}", 0))
            ck.add(f"emulator injected {fk}", n > 0, f"fault_{fk}={n}")
            w = spec.get("wheel", -1)
            wheels = bridge.get("wheels") or []
            rej = bridge.get("rejected_frames") or {}
            if fk == "drop":
                lost = wheels[w]["lost_frames"] if wheels and w >= 0 else None
                ck.add("bridge counted lost frames", (lost or 0) > 0, f"wheel {w} lost_frames {lost}")
            elif fk == "bad_crc":
                ck.add("bridge rejected bad CRCs", rej.get("bad_crc", 0) > 0, f"bad_crc {rej.get('bad_crc')}")
            elif fk == "repeat":
                ck.add("bridge rejected repeated counters", rej.get("repeated_counter", 0) > 0,
                       f"repeated_counter {rej.get('repeated_counter')}")
            elif fk == "delay":
                ck.add("bridge rejected stale counters", rej.get("stale_counter", 0) > 0,
                       f"stale_counter {rej.get('stale_counter')}")
            elif fk == "silence":
                to = [x.get("timeouts") for x in wheels]
                ck.add("bridge timed the wheels out", bool(to) and all((x or 0) > 0 for x in to), f"timeouts {to}")
                # Where it landed in plant time: the emulator counts its own (guest-slowed)
                # cycles, so the plant's CSV tells: the longest stretch of zero measured torque.
                stretch = longest_stretch(data.get("rows") or [], 2)
                # Longer than the silence (less 10 %) and than 1.5 x the longest stretch the chain
                # reference had without any fault (the guest's own stale episodes).
                ref = refs.get(e.get("reference")) or {}
                natural = (ref.get("counters") or {}).get("longest_zero_torque_s") or 0.0
                need = max(0.9 * float(spec["duration_s"]), 1.5 * natural)
                landed = stretch is not None and stretch[1] >= need
                if landed:
                    row["landed_at"], row["t_zero"], row["t_recover"] = stretch[0], stretch[0], stretch[0] + stretch[1]
                ck.add("landed in the run: zero body torque for the silence", landed,
                       f"longest zero measured-torque stretch {fmt(stretch[1] if stretch else None, 2)} s "
                       f"from t = {fmt(stretch[0] if stretch else None, 2)} s (≥ {need:.2f} s needed)")
            elif fk == "stuck":
                rows = data.get("rows") or []
                first = next((r[0] for r in rows if not r[2]), math.inf)
                locked = [r[0] for r in rows if r[0] >= first and r[3][w] == 0.0]
                if locked:
                    row["landed_at"] = locked[0]
                ck.add(f"landed in the run: the plant sees wheel {w} locked (h_w = 0)", bool(locked),
                       f"{len(locked)} rows with h_w[{w}] = 0, from t = {fmt(locked[0] if locked else None)} s")
    if kind == "ifdown":
        b = bridge.get("bus") or {}
        ck.add("bridge saw the interface down", (b.get("down", 0) or 0) >= 1, f"bus.down {b.get('down')}")
        ck.add("bridge recovered", (b.get("recoveries", 0) or 0) >= 1, f"bus.recoveries {b.get('recoveries')}")
        ck.add("writes dropped, not blocked", (b.get("tx_down", 0) or 0) + (b.get("dropped_on_write", 0) or 0) > 0,
               f"tx_down {b.get('tx_down')}, dropped_on_write {b.get('dropped_on_write')}")
        ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
    if kind == "link":
        # A partition longer than the 50 ms deadlines: both ends fail safe, each counting it.
        ck.add("plant counted command deadline misses", (plant.get("command_deadline_misses") or 0) >= 1,
               f"command_deadline_misses {plant.get('command_deadline_misses')}")
        ck.add("controller counted deadline misses", (ctrl.get("deadline_misses") or 0) >= 1,
               f"deadline_misses {ctrl.get('deadline_misses')}")
        ck.add("controller safe mode during the partition (and at the end)",
               (ctrl.get("safe_mode_episodes") or 0) >= 2, f"safe_mode_episodes {ctrl.get('safe_mode_episodes')}")
        ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
    if kind == "impair":
        net = load_json(data["run_dir"] / "network.json") if data.get("run_dir") else None
        link = (net or {}).get(fault["host"]) or {}
        items = dict(i.partition("=")[::2] for i in fault["spec"].split(",") if i)
        if "loss" in items:
            dropped = link.get("impairment_dropped")
            ck.add(f"packets dropped on {fault['host']}'s link (nftables' counter)", (dropped or 0) > 0,
                   f"impairment_dropped {dropped}")
            mon = data.get("monitor") or {}
            torque = (mon.get("topics") or {}).get("torque_cmd") or {}
            if mon:
                ck.add("the monitor counted lost commands", (torque.get("lost") or 0) > 0,
                       f"received {torque.get('received')}, lost {torque.get('lost')}")
        emulator = link.get("emulator") or {}
        for item, counter in (("delay", "delayed"), ("dup", "duplicated"), ("reorder", "reordered")):
            if item in items:
                n = [(emulator.get(way) or {}).get(counter) or 0 for way in ("from_host", "to_host")]
                ck.add(f"the link emulator {counter} frames both ways", min(n) > 0,
                       f"{counter} from/to {fault['host']}: {n[0]} / {n[1]}")
        if "delay" in items:
            # the sample and the command each cross the delayed link once: ≥ delay − jitter each
            d_s = float(items["delay"].rstrip("ms")) / 1e3
            j_s = float(items.get("jitter", "0ms").rstrip("ms")) / 1e3
            rtt = ((plant.get("loop_round_trip_ns") or {}).get("p50") or 0) / 1e9
            ck.add("the loop's round trip shows the delay (p50 ≥ 2 (delay − jitter))",
                   rtt >= 2 * (d_s - j_s), f"round trip p50 {rtt * 1e3:.2f} ms")
        ck.add("plant completed", plant.get("completed") is True, f"{plant.get('completed')}")
    if kind == "clock":
        step = float(fault["step_s"])
        got = inj.get("guest_clock_step_s")
        ck.add("guest CLOCK_REALTIME stepped", got is not None and abs(got - step) < 0.1,
               f"real − mono changed by {fmt(got, 3)} s (asked {step:+g} s)")
        host = load_json(Path(inj.get("_entry_dir", "")) / "host_clock.json") if inj.get("_entry_dir") else None
        host = host or data.get("host_clock")
        if host is not None:
            ck.add("host clock untouched", abs(host["change_s"]) < 0.01,
                   f"host real − mono changed by {host['change_s'] * 1e3:+.3f} ms over the guest run")
        else:
            ck.add("host clock untouched", False, "not measured")
        mr = data.get("monitor_realtime") or {}
        ages = (mr.get("topics") or {}).get("attitude", {}).get("age", {})
        p50 = (ages.get("p50") or 0) / 1e9
        if step < 0:
            ok = (ages.get("negative") or 0) > 0
            detail = f"{ages.get('negative')} negative age(s), min {fmt((ages.get('min') or 0) / 1e9)} s"
        else:
            ok = (ages.get("max") or 0) / 1e9 >= 0.9 * step
            detail = f"max age {fmt((ages.get('max') or 0) / 1e9)} s"
        detail += f", median {p50:.3f} s, {(mr.get('topics') or {}).get('attitude', {}).get('received')} samples"
        if not mr:
            ok, detail = False, "no summary from the real-time-age monitor"
        elif p50 > 0.2:
            # A monitor that is behind by more than the pause sees every age shifted by its lag:
            # the step cannot be told from it (the guest was too slow for the monitor).
            ok, detail = None, detail + ": the monitor lagged, the check does not apply"
        ck.add("real-time ages show the step (monitor --age-clock realtime)", ok, "attitude: " + detail)
        row["realtime_ages"] = detail
        # deploy/hil's events.log and since_start use bash's EPOCHREALTIME: a stamp on real time.
        row["events_log_clock"] = "CLOCK_REALTIME (EPOCHREALTIME)"


def longest_stretch(rows, idx):
    """(start, length) of the longest run of rows whose column idx flags zero torque, after the
    first row with torque."""
    best, start = None, None
    first = next((r[0] for r in rows if not r[idx]), None)
    if first is None:
        return None
    step = rows[1][0] - rows[0][0] if len(rows) > 1 else 0.001
    for r in rows:
        if r[0] < first:
            continue
        if r[idx]:
            start = r[0] if start is None else start
        elif start is not None:
            if best is None or r[0] - start > best[1]:
                best = (start, r[0] - start)
            start = None
    if start is not None and (best is None or rows[-1][0] + step - start > best[1]):
        best = (start, rows[-1][0] + step - start)
    return best


def plant_step(e):
    if "plant_step_s" in e:
        return float(e["plant_step_s"])
    return float(yaml.safe_load(open(REPO / e["scenario"]))["plant_step_s"])


# ---------------------------------------------------------------------------------------------
# Reports

def bound_text(b, unit="s"):
    if b is None:
        return "not checked"
    if b == "none":
        return "none"
    if b == "never":
        return "never"
    if b == "any":
        return "some"
    return f"{b[0]}–{b[1]} {unit}"


def measured_text(v, iv_note=""):
    return "none" if v is None else f"{v:.3f}"


def expectation_text(e):
    return e.get("expectation", "").strip().replace("\n", " ")


def group_summary(rows):
    """Markdown table: per group of faults, how many met their bounds, the torque commanded
    from bad data over the group (the column that must be 0), and the failed faults."""
    out = ["| Group | Faults | Met their bounds | Torque commanded from bad data | Failed |",
           "|---|---:|---:|---:|---|"]
    groups = []
    for r in rows:
        if r["group"] not in groups:
            groups.append(r["group"])
    for g in groups + ["all"]:
        rs = [r for r in rows if g == "all" or r["group"] == g]
        bad = [r["torque_from_bad_data"] for r in rs if r["torque_from_bad_data"] is not None]
        failed = ", ".join(f"`{r['name']}`" for r in rs if not r["passed"]) or "–"
        label = f"**{g}**" if g == "all" else g
        out.append(f"| {label} | {len(rs)} | {sum(1 for r in rs if r['passed'])} | "
                   f"{sum(bad)} (judged in {len(bad)}) | {failed} |")
    return "\n".join(out) + "\n"


def markdown(campaign_name, description, meta, rows):
    passed = sum(1 for r in rows if r["passed"])
    out = [f"# Fault campaign `{campaign_name}` — {meta['date']}, commit `{meta['commit']}`{' (dirty tree)' if meta['dirty'] else ''}",
           "",
           f"{description.strip()}" if description else "",
           "",
           f"Host: {meta['host']}. Campaign file `{meta['file']}`; {len(rows)} faults, "
           f"{passed} met their bounds; wall time {meta['wall_s'] / 60:.1f} min"
           f"{' (the run was interrupted once and resumed with --resume: the faults done before were evaluated, not run again)' if meta.get('resumed') else ''}. "
           "Times are plant time from the injection: to the first row of trajectory.csv with zero "
           "torque, and to the first row with torque again after it. Torque: the command in force "
           "at the plant (model wheels), or the wheel torque measured on the bus (CAN chain). "
           "`–` = not measured or not applicable. Guest rows ran inside user-mode Linux, "
           "where timing is not meaningful: their times are shown, and checked only where the "
           "outcome does not depend on the guest's speed (deploy/faults/README.md).",
           "",
           group_summary(rows),
           "| Fault | Where | Expectation | Injected at [s] | Time to zero torque [s] (bound) "
           "| Time to recover [s] (bound) | Final attitude error [deg] (bound) "
           "| Torque commanded from bad data | Other checks | Result |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ex = r["expect"]
        inj = "–" if r["t_inj"] is None else f"{r['t_inj']:.3f}"
        if r["t_inj"] is not None and r["where"] == "guest":
            inj = f"{r['t_inj_lo']:.2f}–{r['t_inj']:.2f}" if r["t_inj_lo"] is not None else f"≈ {r['t_inj']:.2f}"
        if r.get("landed_at") is not None:
            inj = f"{r['landed_at']:.2f} (seen)"
        if r["fault"].get("whole_run"):
            inj = "whole run"
        zb = ex.get("zero_torque_s")
        rb = ex.get("recover_s") if zb != "none" else None
        ttz = "none" if r["time_to_zero_s"] is None else f"{r['time_to_zero_s']:.3f}"
        ttr = "none" if r["time_to_recover_s"] is None else f"{r['time_to_recover_s']:.3f}"
        if r["where"] == "guest":
            # The guest's plant lags the wall clock: the events' plant times are exact, the
            # injection's is an interval, so the guest rows show when (plant time), not how long.
            ttz = "none" if r.get("t_zero") is None else f"at t = {r['t_zero']:.2f}"
            ttr = "none" if r.get("t_recover") is None else f"at t = {r['t_recover']:.2f}"
        if r.get("never_from") is not None:
            ttr = f"none from t = {r['never_from']:.2f}" if r["where"] == "guest" else "none"
        if (r["t_inj"] is None and r.get("t_zero") is None) or r["fault"]["kind"] == "none":
            ttz = ttr = "–"
        fe = "–" if r["final_error_deg"] is None else f"{r['final_error_deg']:.4g}"
        fb = ex.get("final_error_deg_max")
        bad = "–" if r["torque_from_bad_data"] is None else str(r["torque_from_bad_data"])
        other = [f"{'✓' if ok else ('✗' if ok is False else '·')} {n}: {det}" for n, ok, det in r["checks"]
                 if n not in ("time to zero torque", "time to recover", "final attitude error",
                              "torque from bad data = 0")]
        out.append("| " + " | ".join([
            f"`{r['name']}`", r["where"], expectation_text(r),
            inj,
            f"{ttz} ({bound_text(zb)})",
            f"{ttr} ({bound_text(rb) if zb != 'none' else '–'})",
            f"{fe} ({'≤ ' + str(fb) if fb is not None else 'not checked'})",
            bad,
            "<br>".join(x.replace("|", "\\|") for x in other),
            "**pass**" if r["passed"] else "**FAIL**"]) + " |")
    out.append("")
    failed = [r for r in rows if not r["passed"]]
    if failed:
        out.append("## Failed")
        out.append("")
        for r in failed:
            out.append(f"- `{r['name']}`: " + "; ".join(f"{n}: {d}" for n, ok, d in r["checks"] if ok is False))
        out.append("")
    out.append("Injection timing per fault (how its plant time was found):")
    out.append("")
    for r in rows:
        if r["t_inj_note"]:
            out.append(f"- `{r['name']}`: {r['t_inj_note']}")
    out.append("")
    return "\n".join(out)


def junit(campaign_name, rows, wall_s):
    suite = ET.Element("testsuite", name=f"faults.{campaign_name}", tests=str(len(rows)),
                       failures=str(sum(1 for r in rows if not r["passed"])), errors="0",
                       time=f"{wall_s:.1f}")
    for r in rows:
        tc = ET.SubElement(suite, "testcase", classname=f"faults.{r['group']}", name=r["name"],
                           time=f"{(r.get('wall_s') or 0):.1f}")
        if not r["passed"]:
            f = ET.SubElement(tc, "failure", message="; ".join(n for n, ok, d in r["checks"] if ok is False))
            f.text = "\n".join(f"{n}: {d}" for n, ok, d in r["checks"] if ok is False)
        so = ET.SubElement(tc, "system-out")
        so.text = "\n".join(f"[{'pass' if ok else ('FAIL' if ok is False else 'info')}] {n}: {d}"
                            for n, ok, d in r["checks"])
    ET.indent(suite)
    return ET.tostring(suite, encoding="unicode", xml_declaration=True) + "\n"


# ---------------------------------------------------------------------------------------------
# The campaign

def git(*args):
    try:
        return subprocess.run(["git", "-C", str(REPO)] + list(args), capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def guest_budget_s(e):
    return int(float(e.get("timeout_s", 6 * float(e["duration_s"]) + 300)))


def run_in_guest(e, d, build_dir):
    env = dict(os.environ)
    env["ADCS_VCAN_TIMEOUT_S"] = str(guest_budget_s(e) + 60)
    if e["fault"]["kind"] == "clock":
        env["ADCS_VCAN_FORCE_UML"] = "1"  # never on the host, even where it has vcan
    cmd = [str(WITH_VCAN), "python3", str(Path(__file__).resolve()), "--guest-entry", str(d)]
    if build_dir:
        cmd += ["--build-dir", str(build_dir)]
    before = real_minus_mono()
    with open(d / "guest.log", "w") as logf:
        r = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=logf, stderr=subprocess.STDOUT, env=env)
    after = real_minus_mono()
    (d / "host_clock.json").write_text(json.dumps({"before_s": before, "after_s": after,
                                                   "change_s": after - before}) + "\n")
    if not (d / "injection.json").exists():
        (d / "injection.json").write_text(json.dumps(
            {"entry": e["name"], "error": f"the guest run wrote no injection.json (with-vcan exit {r.returncode}; see guest.log)",
             "hil_rc": None}) + "\n")


def clock_preflight(camp_dir, step_s):
    """Before any clock entry: step the guest's CLOCK_REALTIME and read the host's before/after."""
    d = camp_dir / "clock-preflight"
    d.mkdir(exist_ok=True)
    env = dict(os.environ, ADCS_VCAN_FORCE_UML="1", ADCS_VCAN_TIMEOUT_S="300")
    before = real_minus_mono()
    with open(d / "guest.log", "w") as logf:
        subprocess.run([str(WITH_VCAN), "python3", str(Path(__file__).resolve()), "--clock-probe", str(step_s),
                        str(d / "probe.json")], stdin=subprocess.DEVNULL, stdout=logf, stderr=subprocess.STDOUT,
                       env=env)
    after = real_minus_mono()
    probe = load_json(d / "probe.json") or {}
    result = {"host_change_s": after - before, "guest": probe}
    (d / "preflight.json").write_text(json.dumps(result, indent=2) + "\n")
    ok = probe.get("in_uml") is True and abs(probe.get("guest_change_s", 0) - step_s) < 0.1 \
        and abs(after - before) < 0.01
    return ok, result


def clock_probe(step_s, out):
    res = {"in_uml": in_uml()}
    if res["in_uml"]:
        a = real_minus_mono()
        time.clock_settime(time.CLOCK_REALTIME, time.clock_gettime(time.CLOCK_REALTIME) + step_s)
        res["guest_change_s"] = real_minus_mono() - a
    Path(out).write_text(json.dumps(res) + "\n")


def plan_emulator_start(e, refs):
    """Emulator time at which a bus fault starts, so that it falls at about plant time
    inject_at_s: the emulator counts its own cycles from its start, before discovery, and in the
    guest it runs slower than the wall clock. Taken from the chain's reference run."""
    ref = refs.get(e.get("reference"))
    offset, pace = 20.0, 0.5
    if ref and ref.get("emulator_plan"):
        offset, pace = ref["emulator_plan"]["offset_s"], ref["emulator_plan"]["pace"]
    return pace * (offset + float(e["inject_at_s"]))


def write_reports(camp_dir, name, description, meta, rows):
    (camp_dir / "campaign.md").write_text(markdown(name, description, meta, rows))
    (camp_dir / "campaign.xml").write_text(junit(name, rows, meta["wall_s"]))
    (camp_dir / "campaign.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2, default=str) + "\n")
    failed = [r["name"] for r in rows if not r["passed"]]
    log(f"{len(rows) - len(failed)}/{len(rows)} faults met their bounds in {meta['wall_s'] / 60:.1f} min; "
        f"table: {camp_dir / 'campaign.md'}")
    if failed:
        log("FAILED: " + ", ".join(failed))
    return 1 if failed else 0


def evaluate_entry(e, d, refs):
    """Evaluates one entry's folder; a reference also keeps what the others need from it."""
    row = evaluate(e, d, refs)
    if e["fault"]["kind"] == "none":
        row["emulator_plan"] = run_timing_plan(e, d) if e["wheels"] == "emulator" else None
        refs[e["name"]] = row
    return row


def run_timing_plan(e, d):
    """Emulator start → plant step 0 [s] and the emulator's pace, measured in entry folder d."""
    data = collect(e, d)
    data["emulator_cfg"] = (yaml.safe_load(open(d / "emulator.yaml"))["wheel_emulator"]
                            if (d / "emulator.yaml").exists() else None)
    timing = emulator_timing(data)
    inj = data["inj"]
    if timing and timing["pace"] and inj.get("step0_mono"):
        return {"offset_s": inj["step0_mono"] - timing["start_mono"], "pace": timing["pace"]}
    return None


def report_only(camp_dir, file, name, description, entries):
    old = load_json(camp_dir / "campaign.json") or {}
    meta = old.get("meta") or {"date": "?", "commit": "?", "dirty": False, "file": file, "host": "?", "wall_s": 0}
    refs, rows = {}, []
    for e in sorted(entries, key=lambda x: 0 if x["fault"]["kind"] == "none" else 1):
        d = camp_dir / e["name"]
        if not (d / "entry.json").exists():
            continue
        saved = json.loads((d / "entry.json").read_text())
        e["domain"] = saved.get("domain", e["domain"])
        if "_emulator_start_s" in saved:
            e["_emulator_start_s"] = saved["_emulator_start_s"]
        rows.append(evaluate_entry(e, d, refs))
    order = {e["name"]: i for i, e in enumerate(entries)}
    rows.sort(key=lambda r: order[r["name"]])
    return write_reports(camp_dir, name, description, meta, rows)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="deploy/hil campaign",
                                 description="The rig's fault campaign (deploy/faults/README.md).")
    ap.add_argument("file", nargs="?", help="campaign YAML, e.g. deploy/faults/standard.yaml")
    ap.add_argument("--out", default=str(REPO / "runs" / "campaigns"), help="parent of the campaign folder [runs/campaigns]")
    ap.add_argument("--only", default="", help="comma-separated fault names (their references are added)")
    ap.add_argument("--list", action="store_true", help="list the faults and exit")
    ap.add_argument("--build-dir", default="", help="deploy/hil --build-dir [build/default/bin]")
    ap.add_argument("--keep-csv", action="store_true", help="keep trajectory.csv uncompressed")
    ap.add_argument("--resume", metavar="DIR",
                    help="continue an interrupted campaign in DIR: faults with a complete folder are evaluated, not run again")
    ap.add_argument("--report-only", metavar="DIR",
                    help="evaluate an existing campaign folder again (after editing the bounds) and rewrite its reports")
    ap.add_argument("--summary", metavar="DIR",
                    help="print the per-group summary table of an existing campaign folder (its campaign.json)")
    ap.add_argument("--guest-entry", help=argparse.SUPPRESS)
    ap.add_argument("--clock-probe", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if args.clock_probe:
        clock_probe(float(args.clock_probe[0]), args.clock_probe[1])
        return 0
    if args.guest_entry:
        d = Path(args.guest_entry)
        e = json.loads((d / "entry.json").read_text())
        try:
            run_entry(e, d, args.build_dir or None)
        except EntryError as err:
            (d / "injection.json").write_text(json.dumps({"entry": e["name"], "error": str(err), "hil_rc": None}) + "\n")
        return 0
    if args.summary:
        data = load_json(Path(args.summary) / "campaign.json")
        if not data:
            print(f"campaign: no campaign.json in {args.summary}", file=sys.stderr)
            return 1
        meta = data["meta"]
        print(f"Fault campaign `{Path(meta['file']).stem}`, {meta['date']}, commit `{meta['commit']}`"
              f"{' (dirty tree)' if meta['dirty'] else ''}:\n")
        print(group_summary(data["rows"]), end="")
        return 0
    if not args.file:
        ap.error("the campaign file is missing")
    name, description, entries = load_campaign(args.file)
    if args.list:
        for e in entries:
            print(f"{e['name']:28} {e['where']:5} {e['group']:9} {expectation_text(e)[:90]}")
        return 0
    if args.report_only:
        return report_only(Path(args.report_only), args.file, name, description, entries)
    if args.only:
        want = set(args.only.split(","))
        unknown = want - {e["name"] for e in entries}
        if unknown:
            ap.error("unknown fault(s): " + ", ".join(sorted(unknown)))
        need = set(want)
        for e in entries:
            if e["name"] in want and e.get("reference"):
                need.add(e["reference"])
        entries = [e for e in entries if e["name"] in need]
    if not HIL.exists():
        print(f"campaign: {HIL} is missing", file=sys.stderr)
        return 2
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    camp_dir = Path(args.resume).resolve() if args.resume else Path(args.out).resolve() / f"{stamp}-{name}"
    camp_dir.mkdir(parents=True, exist_ok=bool(args.resume))
    resumed_wall = 0.0
    if args.resume:
        progress = load_json(camp_dir / "progress.json") or {}
        resumed_wall = float(progress.get("wall_s", 0))
    log(f"campaign folder {camp_dir}; {len(entries)} fault(s)")
    t0 = mono()
    meta = {"date": datetime.date.today().isoformat(), "commit": git("rev-parse", "--short", "HEAD"),
            "dirty": bool(git("status", "--porcelain")), "file": os.path.relpath(args.file, REPO),
            "host": f"{os.uname().sysname} {os.uname().release}, {os.cpu_count()} CPUs"}
    # References first: the others compare with them and the bus faults are timed from them.
    entries.sort(key=lambda e: 0 if e["fault"]["kind"] == "none" else 1)
    refs, rows = {}, []
    preflight = None
    for e in entries:
        d = camp_dir / e["name"]
        inj_done = load_json(d / "injection.json") if args.resume else None
        if inj_done and "_entry_dir" in inj_done:
            saved = json.loads((d / "entry.json").read_text())
            e["domain"] = saved.get("domain", e["domain"])
            if "_emulator_start_s" in saved:
                e["_emulator_start_s"] = saved["_emulator_start_s"]
            row = evaluate_entry(e, d, refs)
            rows.append(row)
            log(f"{e['name']}: done before ({'pass' if row['passed'] else 'FAIL'})")
            continue
        if d.exists():  # an interrupted fault: run again
            shutil.rmtree(d)
        d.mkdir()
        if e["fault"]["kind"] == "bus":
            e["_emulator_start_s"] = plan_emulator_start(e, refs)
        (d / "entry.json").write_text(json.dumps(e, indent=2) + "\n")
        log(f"{e['name']}: {e['where']}, {e['fault']['kind']} ...")
        if e["fault"]["kind"] == "clock" and preflight is None:
            ok, res = clock_preflight(camp_dir, float(e["fault"]["step_s"]))
            preflight = (ok, res)
            log(f"clock preflight: guest stepped by {res['guest'].get('guest_change_s')} s, host changed by "
                f"{res['host_change_s'] * 1e3:+.3f} ms: {'ok' if ok else 'FAILED'}")
        if e["fault"]["kind"] == "clock" and not preflight[0]:
            (d / "injection.json").write_text(json.dumps(
                {"entry": e["name"], "error": "clock preflight failed (see clock-preflight/): not stepping any clock",
                 "hil_rc": None}) + "\n")
        elif e["where"] == "guest":
            run_in_guest(e, d, args.build_dir or None)
        else:
            try:
                run_entry(e, d, args.build_dir or None)
            except EntryError as err:
                (d / "injection.json").write_text(json.dumps({"entry": e["name"], "error": str(err), "hil_rc": None}) + "\n")
        inj = load_json(d / "injection.json") or {}
        inj["_entry_dir"] = str(d)
        (d / "injection.json").write_text(json.dumps(inj, indent=2) + "\n")
        row = evaluate_entry(e, d, refs)
        if e["fault"]["kind"] == "bus" and not e.get("_retried") and any(
                ok is False and n.startswith("landed in the run") for n, ok, _ in row["checks"]):
            # The fault fell outside the plant's run (the guest's discovery time and emulator
            # pace vary from run to run): once more, planned from this run's own timing.
            plan = run_timing_plan(e, d)
            d.rename(camp_dir / f"{e['name']}.attempt-1")
            d.mkdir()
            e["_retried"] = True
            if plan:
                e["_emulator_start_s"] = plan["pace"] * (plan["offset_s"] + float(e["inject_at_s"]))
            (d / "entry.json").write_text(json.dumps(e, indent=2) + "\n")
            log(f"{e['name']}: the fault did not land in the run; again with emulator start {e['_emulator_start_s']:.2f} s")
            run_in_guest(e, d, args.build_dir or None)
            inj = load_json(d / "injection.json") or {}
            inj["_entry_dir"] = str(d)
            (d / "injection.json").write_text(json.dumps(inj, indent=2) + "\n")
            row = evaluate_entry(e, d, refs)
            row["retried"] = True
        rows.append(row)
        # The per-step CSV is big (≈ 12 MB per 45 s at 1 kHz): compressed once evaluated.
        run_dir = Path(inj["run_dir"]) if inj.get("run_dir") else None
        if run_dir and (run_dir / "trajectory.csv").exists() and not args.keep_csv:
            with open(run_dir / "trajectory.csv", "rb") as src, gzip.open(run_dir / "trajectory.csv.gz", "wb", 6) as dst:
                shutil.copyfileobj(src, dst)
            (run_dir / "trajectory.csv").unlink()
        (camp_dir / "progress.json").write_text(json.dumps({"wall_s": resumed_wall + mono() - t0}) + "\n")
        verdict = "pass" if row["passed"] else "FAIL: " + "; ".join(f"{n}: {dd}" for n, ok, dd in row["checks"] if ok is False)
        log(f"{e['name']}: {verdict} (zero {fmt(row['time_to_zero_s'])} s, recover {fmt(row['time_to_recover_s'])} s, "
            f"final {fmt(row['final_error_deg'], 4)} deg, {fmt(row.get('wall_s'), 0)} s wall)")
    meta["wall_s"] = resumed_wall + mono() - t0
    if args.resume:
        meta["resumed"] = True
    order = {e["name"]: i for i, e in enumerate(load_campaign(args.file)[2])}
    rows.sort(key=lambda r: order[r["name"]])
    return write_reports(camp_dir, name, description, meta, rows)


if __name__ == "__main__":
    sys.exit(main())
