#!/usr/bin/env python3
"""DBC interop checker (run by dbc_interop_vcan_test.sh): deploy/can/adcs_wheels.dbc as an
outside parser, canmatrix, reads it, against the bridge's signal table and the bridge's values.

--only table   the DBC loads; its frames and signals (id, name, length, nodes, cycle time, start
               bit, size, byte order, signedness, factor, offset, range, unit) equal the table
               that `dbc_gen --json` prints from signal_table.h.
--only frames  every frame of a `candump -L` capture of wheel_bridge and wheel_emulator in
               lockstep is decoded with canmatrix (frame.decode, nothing of our own codec) and
               compared with what the bridge was sent and what it published:
  TorqueCommand  TorqueCmd = the torque the driver sent for one command n (within one TorqueCmd
                 step; the driver's torques are 3 steps apart, so a frame names its command),
                 and Counter - n is one constant for every frame of every wheel (one frame per
                 wheel per command in lockstep); Failsafe 0;
  WheelMotion    a frame echoing command n (CmdValid 1, CmdCounter = the low 7 bits of that
                 command frame's Counter) carries the Speed and Torque the bridge published in
                 its telemetry sample answering n (within one step of each), and that sample
                 says the wheel answered n; CmdValid 0 frames (before any command) are at rest;
                 the last frame after the last command equals the bridge's final values
                 (--stats);
  WheelHealth    Temperature = the published temperature, Enabled = the published ENABLED bit,
                 SpeedMode = the profile's mode, Current = the published torque / k_t of the
                 command it follows (within one Current step);
  BridgeHeartbeat BridgeState running (or failsafe after a watchdog trip), WatchdogTrips <= the
                 bridge's trips, Uptime not decreasing;
  every frame    Crc = CRC-8 SAE J1850 of its id and bytes 0..6; per id, the frames seen plus
                 the Counter gaps between them are no more than the bridge (tx_sent) or the
                 emulator (telemetry_sent) sent.
               Frames the capture lost are not compared; at least a fifth of each wheel's
               command and motion frames must have been.
Exit status 0 when every check passed, 1 otherwise. Tolerances are the table's steps, never
the DBC's (the DBC is what is under test).
"""
import argparse
import bisect
import json
import logging
import math
import re
import sys

logging.disable(logging.CRITICAL)  # canmatrix logs each optional format it cannot load
import canmatrix  # noqa: E402  (Debian: python3-canmatrix)
import canmatrix.formats  # noqa: E402

START_MARKER, END_MARKER = 0x7FF, 0x7FE
ENABLED = 1  # idl/wheel_telemetry.idl WHEEL_STATUS_ENABLED
MIN_SEEN_FRACTION = 0.2


class Failures:
    def __init__(self, section):
        self.section, self.count = section, {}

    def add(self, kind, message):
        self.count[kind] = self.count.get(kind, 0) + 1
        if self.count[kind] <= 5:
            print(f"FAIL [{self.section}] {kind}: {message}")

    def total(self):
        for kind, n in self.count.items():
            if n > 5:
                print(f"FAIL [{self.section}] {kind}: ... {n} in all")
        return sum(self.count.values())


def load_dbc(path):
    db = canmatrix.formats.loadp_flat(path)
    if db is None or not db.frames:
        raise SystemExit(f"FAIL [table] canmatrix read no frames from {path}")
    return db


def frame_of(db, can_id):
    return db.frame_by_id(canmatrix.ArbitrationId(can_id))


def close(a, b):
    return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-15)


def check_table(db, table):
    fail = Failures("table")
    want = {m["id"]: m for m in table["messages"]}
    have = {f.arbitration_id.id: f for f in db.frames}
    for i in sorted(set(want) - set(have)):
        fail.add("missing frame", f"0x{i:03X} {want[i]['name']} is in the table, not in the DBC")
    for i in sorted(set(have) - set(want)):
        fail.add("extra frame", f"0x{i:03X} {have[i].name} is in the DBC, not in the table")
    signals = 0
    for i in sorted(set(want) & set(have)):
        m, f = want[i], have[i]
        where = f"0x{i:03X} {m['name']}"
        if f.arbitration_id.extended: fail.add("frame", f"{where}: extended id in the DBC")
        if f.name != m["name"]: fail.add("frame", f"{where}: DBC name {f.name}")
        if f.size != m["dlc"]: fail.add("frame", f"{where}: DBC length {f.size}, table {m['dlc']}")
        if list(f.transmitters) != [m["sender"]]:
            fail.add("frame", f"{where}: DBC sender {f.transmitters}, table {m['sender']}")
        if int(f.cycle_time or 0) != m["cycle_time_ms"]:
            fail.add("frame", f"{where}: DBC cycle time {f.cycle_time}, table {m['cycle_time_ms']}")
        dbc_signals = {s.name: s for s in f.signals}
        for name in sorted(set(dbc_signals) - {s["name"] for s in m["signals"]}):
            fail.add("extra signal", f"{where}.{name} is in the DBC, not in the table")
        for t in m["signals"]:
            s = dbc_signals.get(t["name"])
            if s is None:
                fail.add("missing signal", f"{where}.{t['name']}")
                continue
            signals += 1
            got = {"start_bit": s.start_bit, "length_bits": s.size,
                   "little_endian": s.is_little_endian, "is_signed": s.is_signed,
                   "unit": s.unit, "receivers": list(s.receivers)}
            exp = {"start_bit": t["start_bit"], "length_bits": t["length_bits"],
                   "little_endian": t["little_endian"], "is_signed": t["is_signed"],
                   "unit": t["unit"], "receivers": m["receivers"]}
            for key in got:
                if got[key] != exp[key]:
                    fail.add(f"signal {key}", f"{where}.{t['name']} {key}: DBC {got[key]!r}, table {exp[key]!r}")
            for key, dbc_value in (("scale", s.factor), ("offset", s.offset), ("min", s.min),
                                   ("max", s.max)):
                if not close(dbc_value, t[key]):
                    fail.add(f"signal {key}", f"{where}.{t['name']} {key}: DBC {dbc_value}, table {t[key]}")
    n = fail.total()
    if n == 0:
        print(f"table: canmatrix read {len(have)} frames and {signals} signals, all equal to the "
              f"signal table")
    return n


def crc8_j1850(can_id, data):
    crc = 0xFF
    for byte in [can_id & 0xFF, (can_id >> 8) & 0xFF] + list(data[:7]):
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def read_capture(path):
    """(timestamp, id, bytes) of every candump -L line, and whether both markers were seen."""
    line_re = re.compile(r"^\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]*)$")
    frames, starts, ends, bad = [], 0, 0, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            m = line_re.match(line)
            if not m:
                bad.append(line)
                continue
            can_id, data = int(m.group(2), 16), bytes.fromhex(m.group(3))
            if can_id == START_MARKER:
                starts += 1
                if ends == 0: frames.clear()  # only what came after the first logged start marker
                continue
            if can_id == END_MARKER:
                ends += 1
                continue
            if starts and not ends:
                frames.append((float(m.group(1)), can_id, data))
    return frames, starts > 0, ends > 0, bad


def table_step(table, message, signal):
    for m in table["messages"]:
        if m["message"] == message:
            for s in m["signals"]:
                if s["name"] == signal:
                    return s["scale"]
    raise KeyError(f"{message}.{signal} not in the table")


def table_ids(table, message):
    return {m["id"]: m["instance"] for m in table["messages"] if m["message"] == message}


def emulator_telemetry_sent(path):
    with open(path) as f:
        found = re.findall(r"telemetry_sent=(\d+)", f.read())
    return int(found[-1]) if found else None


def torque_constant(path):
    with open(path) as f:
        m = re.search(r"^\s*torque_constant_nm_per_a:\s*([-+0-9.eE]+)", f.read(), re.M)
    return float(m.group(1))


def check_frames(db, table, args):
    fail = Failures("frames")
    frames, start_seen, end_seen, bad = read_capture(args.capture)
    if not start_seen or not end_seen:
        fail.add("capture", f"start marker seen {start_seen}, end marker seen {end_seen}")
    for line in bad[:3]:
        fail.add("capture", f"unparsed candump line: {line}")
    with open(args.driver) as f:
        driver = json.load(f)
    with open(args.stats) as f:
        stats = json.load(f)
    wheels = table["wheels"]
    step = {"TorqueCmd": table_step(table, "TorqueCommand", "TorqueCmd"),
            "Speed": table_step(table, "WheelMotion", "Speed"),
            "Torque": table_step(table, "WheelMotion", "Torque"),
            "Current": table_step(table, "WheelHealth", "Current"),
            "Temperature": table_step(table, "WheelHealth", "Temperature")}
    cmd_ids, motion_ids = table_ids(table, "TorqueCommand"), table_ids(table, "WheelMotion")
    health_ids, hb_ids = table_ids(table, "WheelHealth"), table_ids(table, "BridgeHeartbeat")
    k_t = torque_constant(args.emulator_config)
    speed_mode = stats.get("mode") == "speed"

    sent = {c["seq"]: c["torque_nm"] for c in driver["commands"]}
    n_commands = len(sent)
    answer = {}
    for s in driver["telemetry"]:
        answer.setdefault(s["answers_seq"], s)
    # The bridge's own counters: every command accepted, every answer published, no frame
    # rejected (lockstep: the emulator answers each frame in order).
    if stats.get("commands_accepted") != n_commands:
        fail.add("bridge", f"accepted {stats.get('commands_accepted')} commands, the driver sent {n_commands}")
    if any(n not in answer for n in sent):
        fail.add("bridge", f"published answers to {sum(n in answer for n in sent)} of {n_commands} commands")
    if sum(stats.get("rejected_frames", {}).values()) != 0:
        fail.add("bridge", f"rejected frames: {stats.get('rejected_frames')}")
    # Each wheel's sent torques, sorted, to find the one command a decoded TorqueCmd carries.
    by_value = []
    for k in range(wheels):
        pairs = sorted((t[k], n) for n, t in sent.items())
        by_value.append(([p[0] for p in pairs], [p[1] for p in pairs]))

    def command_of(k, value):
        values, seqs = by_value[k]
        i = bisect.bisect_left(values, value)
        best = [j for j in (i - 1, i) if 0 <= j < len(values) and abs(values[j] - value) <= step["TorqueCmd"]]
        return seqs[best[0]] if len(best) == 1 else None

    decoded = []
    for ts, can_id, data in frames:
        f = frame_of(db, can_id)
        if f is None:
            fail.add("unknown id", f"0x{can_id:03X} on the bus is not in the DBC")
            continue
        if len(data) != f.size:
            fail.add("length", f"0x{can_id:03X} has {len(data)} bytes, the DBC says {f.size}")
            continue
        sig = {name: v.phys_value for name, v in f.decode(data).items()}
        sig = {name: float(v) if not isinstance(v, str) else v for name, v in sig.items()}
        if "Crc" in sig and int(sig["Crc"]) != crc8_j1850(can_id, data):
            fail.add("crc", f"0x{can_id:03X} {data.hex()}: Crc {sig['Crc']:.0f}, CRC-8 of id and bytes 0..6 "
                            f"is {crc8_j1850(can_id, data)}")
        decoded.append((can_id, sig))

    # Pass 1: command frames name their command; Counter - n must be one constant.
    offsets = set()
    for can_id, sig in decoded:
        if can_id in cmd_ids and sig.get("Failsafe") == 0:
            n = command_of(cmd_ids[can_id], sig["TorqueCmd"])
            if n is not None:
                offsets.add((int(sig["Counter"]) - n) % 256)
    offset = min(offsets) if len(offsets) == 1 else None
    if len(offsets) > 1:
        fail.add("command counter", f"Counter - command seq takes {len(offsets)} values: {sorted(offsets)[:8]}")

    seen_cmd, seen_motion = [set() for _ in range(wheels)], [0] * wheels
    last_n = [0] * wheels
    health_checked, hb_checked, at_rest = 0, 0, 0
    last_motion = [None] * wheels
    span = {}  # id -> [frames seen, gaps, last counter]
    last_uptime = None
    trips = stats.get("watchdog", {}).get("trips", 0)

    def resolve(k, counter, modulus):
        # The command n with (n + offset) % modulus == counter nearest the last command seen.
        delta = ((counter - (last_n[k] + offset)) + modulus // 2) % modulus - modulus // 2
        return last_n[k] + delta

    for can_id, sig in decoded:
        if "Counter" in sig:
            c = int(sig["Counter"])
            s = span.setdefault(can_id, [0, 0, None])
            if s[2] is not None:
                s[1] += (c - s[2] - 1) % 256
            s[0] += 1
            s[2] = c
        if can_id in cmd_ids:
            k = cmd_ids[can_id]
            if sig["Failsafe"] != 0:
                if sig["TorqueCmd"] != 0:
                    fail.add("command", f"wheel {k}: fail-safe frame with TorqueCmd {sig['TorqueCmd']}")
                continue
            n = command_of(k, sig["TorqueCmd"])
            if n is None:
                fail.add("command", f"wheel {k}: TorqueCmd {sig['TorqueCmd']:.6g} N m is within "
                                    f"{step['TorqueCmd']} of no torque the bridge was sent")
                continue
            if n in seen_cmd[k]:
                fail.add("command", f"wheel {k}: command {n} seen in two frames")
            seen_cmd[k].add(n)
            if n < last_n[k]:
                fail.add("command", f"wheel {k}: command {n} after command {last_n[k]}")
            last_n[k] = max(last_n[k], n)
        elif can_id in motion_ids:
            k = motion_ids[can_id]
            if sig["CmdValid"] == 0:
                # Lockstep: only before the wheel's first command, the wheel at rest.
                if sig["Speed"] != 0 or sig["Torque"] != 0:
                    fail.add("motion", f"wheel {k}: holding (CmdValid 0) with Speed {sig['Speed']} "
                                       f"Torque {sig['Torque']}, not at rest")
                at_rest += 1
                continue
            if offset is None:
                continue
            n = resolve(k, int(sig["CmdCounter"]), 128)
            sample = answer.get(n)
            if sample is None:
                fail.add("motion", f"wheel {k}: echoes command {n} (CmdCounter {sig['CmdCounter']:.0f}), "
                                   f"which the bridge never answered")
                continue
            w = sample["wheels"][k]
            if w["answers_seq"] != n:
                fail.add("motion", f"wheel {k}: the frame echoes command {n}, the bridge's sample says "
                                   f"the wheel answered {w['answers_seq']}")
            for name, published in (("Speed", w["speed_radps"]), ("Torque", w["applied_torque_nm"])):
                if abs(sig[name] - published) > step[name]:
                    fail.add("motion", f"wheel {k} answering command {n}: {name} {sig[name]:.6g} decoded by "
                                       f"canmatrix, {published:.6g} published by the bridge")
            seen_motion[k] += 1
            last_motion[k] = (n, sig)
        elif can_id in health_ids:
            k = health_ids[can_id]
            if sig["SpeedMode"] != int(speed_mode):
                fail.add("health", f"wheel {k}: SpeedMode {sig['SpeedMode']}, the bridge runs {stats.get('mode')} mode")
            if sig["WatchdogTripped"] == 1:  # not commanded yet: at rest
                if sig["Current"] != 0:
                    fail.add("health", f"wheel {k}: uncommanded, Current {sig['Current']} A")
                continue
            if offset is None:
                continue
            n = resolve(k, int(sig["LastCmdCounter"]), 256)
            sample = answer.get(n)
            if sample is None:
                fail.add("health", f"wheel {k}: LastCmdCounter {sig['LastCmdCounter']:.0f} names command "
                                   f"{n}, which the bridge never answered")
                continue
            w = sample["wheels"][k]
            if abs(sig["Current"] - w["applied_torque_nm"] / k_t) > step["Current"] + 1e-9:
                fail.add("health", f"wheel {k} after command {n}: Current {sig['Current']:.6g} A decoded, "
                                   f"published torque {w['applied_torque_nm']:.6g} N m / k_t {k_t} = "
                                   f"{w['applied_torque_nm'] / k_t:.6g} A")
            temperature = w["temperature_c"]
            if temperature is not None and not (isinstance(temperature, float) and math.isnan(temperature)):
                if abs(sig["Temperature"] - temperature) > step["Temperature"]:
                    fail.add("health", f"wheel {k}: Temperature {sig['Temperature']} decoded, "
                                       f"{temperature} published")
                if sig["Enabled"] != (1 if w["status"] & ENABLED else 0):
                    fail.add("health", f"wheel {k}: Enabled {sig['Enabled']}, published status {w['status']}")
            health_checked += 1
        elif can_id in hb_ids:
            if sig["BridgeState"] not in ((1,) if trips == 0 else (1, 2)):
                fail.add("heartbeat", f"BridgeState {sig['BridgeState']} ({trips} watchdog trips)")
            if sig["WatchdogTrips"] > min(trips, 255):
                fail.add("heartbeat", f"WatchdogTrips {sig['WatchdogTrips']}, the bridge counted {trips}")
            if last_uptime is not None and sig["Uptime"] < last_uptime:
                fail.add("heartbeat", f"Uptime went back from {last_uptime} to {sig['Uptime']} s")
            last_uptime = sig["Uptime"]
            hb_checked += 1

    # The bridge's final values (--stats) = the last frame after the last command.
    final_checked = 0
    for k in range(wheels):
        if last_motion[k] and last_motion[k][0] == n_commands:
            sig, w = last_motion[k][1], stats["wheels"][k]
            for name, value in (("Speed", w["speed_radps"]), ("Torque", w["torque_nm"])):
                if abs(sig[name] - value) > step[name]:
                    fail.add("final", f"wheel {k}: last {name} {sig[name]:.6g} decoded, {value:.6g} in the "
                                      f"bridge's stats")
            final_checked += 1
    # Totals: frames seen + Counter gaps <= frames sent, by the bridge's and the emulator's counters.
    bridge_ids = set(cmd_ids) | set(hb_ids) | set(table_ids(table, "SpeedCommand"))
    bridge_span = sum(s[0] + s[1] for i, s in span.items() if i in bridge_ids)
    wheel_span = sum(s[0] + s[1] for i, s in span.items() if i not in bridge_ids)
    if bridge_span > stats["bus"]["tx_sent"]:
        fail.add("totals", f"bridge ids: {bridge_span} frames seen or skipped by Counter, the bridge sent "
                           f"{stats['bus']['tx_sent']}")
    emulator_sent = emulator_telemetry_sent(args.emulator_log)
    if emulator_sent is None:
        fail.add("totals", f"no telemetry_sent in {args.emulator_log}")
    elif wheel_span > emulator_sent:
        fail.add("totals", f"wheel ids: {wheel_span} frames seen or skipped by Counter, the emulator sent "
                           f"{emulator_sent}")
    for k in range(wheels):
        for what, n in (("command", len(seen_cmd[k])), ("motion", seen_motion[k])):
            if n < MIN_SEEN_FRACTION * n_commands:
                fail.add("coverage", f"wheel {k}: only {n} {what} frames compared of {n_commands} commands")
    n = fail.total()
    print(f"frames: {len(frames)} captured; compared per wheel: command {[len(s) for s in seen_cmd]}, "
          f"motion {seen_motion} of {n_commands} commands; {health_checked} health, {hb_checked} heartbeat, "
          f"{at_rest} at-rest frames; final values of {final_checked} wheels; Counter - seq = {offset}; "
          f"bridge ids {bridge_span} frames seen+skipped / {stats['bus']['tx_sent']} sent, wheel ids "
          f"{wheel_span} / {emulator_sent} sent")
    return n


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dbc", required=True)
    p.add_argument("--table", required=True, help="dbc_gen --json output")
    p.add_argument("--only", choices=("table", "frames"))
    p.add_argument("--capture", help="candump -L log")
    p.add_argument("--driver", help="dbc_interop_driver --out JSON")
    p.add_argument("--stats", help="wheel_bridge --stats JSON")
    p.add_argument("--emulator-log", help="wheel_emulator output (its summary line)")
    p.add_argument("--emulator-config", help="the emulator YAML (torque_constant_nm_per_a)")
    args = p.parse_args()
    with open(args.table) as f:
        table = json.load(f)
    db = load_dbc(args.dbc)
    failures = 0
    if args.only in (None, "table"):
        failures += check_table(db, table)
    if args.only in (None, "frames"):
        failures += check_frames(db, table, args)
    print("PASS" if failures == 0 else f"FAIL: {failures} check(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
