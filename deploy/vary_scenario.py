#!/usr/bin/env python3
"""Satellite K's copy of a scenario, varied (deploy/hil run --satellites N --vary WHAT).

  vary_scenario.py SRC DST K WHAT     WHAT: seed, attitude or seed,attitude

  seed      disturbance.seed = the file's seed (1 when absent) + K - 1
  attitude  initial.q_IB: satellite 1 keeps the file's; satellite K >= 2 gets a uniformly
            distributed attitude (Shoemake's method) drawn from Python's random.Random(K),
            so the same K always gets the same attitude

Only the varied lines of SRC change (comments stay); the copy is read back and checked.
Prints the applied values as JSON: {"seed": S, "q_IB": [x, y, z, w]} (null when not varied).
Exit 1 with a message on a scenario it cannot vary (no disturbance, disturbance off).
"""
import json
import math
import random
import re
import sys

import yaml


def fail(message):
    print(f"vary_scenario: {message}", file=sys.stderr)
    sys.exit(1)


def uniform_attitude(k):
    """A uniformly distributed unit quaternion, scalar last and non-negative (Shoemake 1992)."""
    rng = random.Random(k)
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    q = [a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2),
         b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3)]
    return [-c for c in q] if q[3] < 0 else q


def block(lines, name):
    """[first, end) line indices of the indented block under the top-level key `name:`."""
    start = next((i for i, l in enumerate(lines) if re.match(rf"{name}:\s*(#.*)?$", l)), None)
    if start is None:
        return None
    end = start + 1
    while end < len(lines) and (lines[end].startswith((" ", "\t")) or not lines[end].strip()):
        end += 1
    while end > start + 1 and not lines[end - 1].strip():  # trailing blank lines are not its
        end -= 1
    return start + 1, end


def set_key(lines, section, key, value, comment):
    span = block(lines, section)
    if span is None:
        fail(f"no '{section}:' section")
    first, end = span
    indent = next((re.match(r"\s+", l).group(0) for l in lines[first:end] if l.strip()), "  ")
    for i in range(first, end):
        if m := re.match(rf"(\s+){key}:", lines[i]):
            lines[i] = f"{m.group(1)}{key}: {value}  # {comment}"
            return
    lines.insert(end, f"{indent}{key}: {value}  # {comment}")


def main():
    if len(sys.argv) != 5:
        fail("usage: vary_scenario.py SRC DST K seed|attitude|seed,attitude")
    src, dst, k, what = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4].split(",")
    unknown = [w for w in what if w not in ("seed", "attitude")]
    if unknown or not what:
        fail(f"--vary '{sys.argv[4]}': a comma-separated list of seed and attitude")
    text = open(src).read()
    scenario = yaml.safe_load(text) or {}
    lines = text.splitlines()
    applied = {"seed": None, "q_IB": None}
    if "seed" in what:
        d = scenario.get("disturbance") or {}
        if not d.get("enabled", False):
            fail(f"--vary seed: scenario '{src}' has no disturbance switched on (the seed would change nothing)")
        applied["seed"] = int(d.get("seed", 1)) + k - 1
        set_key(lines, "disturbance", "seed", applied["seed"], f"--vary seed: satellite {k}")
    if "attitude" in what:
        if k == 1:
            applied["q_IB"] = [float(c) for c in scenario["initial"]["q_IB"]]
        else:
            applied["q_IB"] = uniform_attitude(k)
            set_key(lines, "initial", "q_IB", "[" + ", ".join(repr(c) for c in applied["q_IB"]) + "]",
                    f"--vary attitude: satellite {k}, uniform, random.Random({k})")
    out = "\n".join(lines) + "\n"
    check = yaml.safe_load(out)
    if applied["seed"] is not None and check["disturbance"]["seed"] != applied["seed"]:
        fail(f"could not set disturbance.seed in '{src}'")
    if applied["q_IB"] is not None and [float(c) for c in check["initial"]["q_IB"]] != applied["q_IB"]:
        fail(f"could not set initial.q_IB in '{src}'")
    with open(dst, "w") as f:
        f.write(out)
    print(json.dumps(applied))


if __name__ == "__main__":
    main()
