#!/usr/bin/env python3
"""deploy/report/run_summary.py — one run's result for a person: what ran, and this run's
settling, reaching, effort and eq. (30) cost next to the paper's (deploy/report/paper_values.yaml,
case 1 with Table 3's gains) when the paper has that case. Read from the run folder that
`deploy/hil run` wrote (manifest.json, metrics.json).

    deploy/report/run_summary.py RUN_FOLDER

Exit 1 when the folder has no metrics.json or manifest.json (named in the message).
"""
import json
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(REPO, "deploy", "report", "paper_values.yaml")

# (metrics key, label, decimals, paper_values key)
ROWS = [
    ("settling_time_2pct_s", "settling 2 % [s]", 2, "settling_s"),
    ("settling_time_5pct_s", "settling 5 % [s]", 2, None),
    ("reaching_time_s", "reaching |S| < 1e-3 [s]", 3, "reaching_time_s"),
    ("reaching_time_band_s", "reaching, 1 % band [s]", 3, None),
    ("control_effort_n2m2s", "control effort [N² m² s]", 2, "control_effort"),
    ("cost_eq30", "cost eq. (30)", 2, None),
    ("final_attitude_error_deg", "final attitude error [deg]", 4, None),
    ("final_rate_error_radps", "final rate error [rad/s]", 6, None),
]


def paper_values(preset, scenario):
    """The paper's numbers for `preset` in `scenario`, from the one-line flow maps of the file."""
    try:
        text = open(PAPER, encoding="utf-8").read()
    except OSError:
        return {}
    m = re.search(r"^scenario:\s*(\S+)", text, re.M)
    if not m or m.group(1) != scenario:
        return {}
    m = re.search(r"^\s+" + re.escape(preset) + r":\s*\{([^}]*)\}", text, re.M)
    if not m:
        return {}
    return {k.strip(): float(v) for k, v in (kv.split(":") for kv in m.group(1).split(",") if ":" in kv)}


def cell(value, decimals):
    return "–" if value is None else f"{value:.{decimals}f}"


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 1
    run = sys.argv[1]
    try:
        manifest = json.load(open(os.path.join(run, "manifest.json"), encoding="utf-8"))
        metrics = json.load(open(os.path.join(run, "metrics.json"), encoding="utf-8"))
    except (OSError, ValueError) as e:
        print(f"run_summary: {run}: {e}", file=sys.stderr)
        return 1
    values = metrics.get("values", {})
    not_happened = metrics.get("not_happened", {})
    preset = os.path.splitext(os.path.basename((manifest.get("controller") or {}).get("file", "")))[0]
    scenario = (metrics.get("scenario") or {}).get("name", "?")
    paper = paper_values(preset, scenario)
    print(f"== summary: {preset} on scenario '{scenario}', {manifest.get('clock', '?')} clock at "
          f"{manifest.get('rate_hz', '?')} Hz, {values.get('simulated_s', 0):.0f} s simulated, "
          f"result: {manifest.get('result', '?')}")
    width = max(len(label) for _, label, _, _ in ROWS)
    print(f"  {'':{width}}  {'this run':>12}  {'paper':>8}")
    for key, label, decimals, paper_key in ROWS:
        v = values.get(key)
        if v is None:  # an event that did not happen (its reason is printed below)
            ours = "not settled" if key.startswith("settling") else "never"
        else:
            ours = cell(v, decimals)
        theirs = cell(paper.get(paper_key), decimals) if paper_key and paper_key in paper else "–"
        print(f"  {label:{width}}  {ours:>12}  {theirs:>8}")
    for key, why in not_happened.items():
        print(f"  ({key}: {why})")
    if paper:
        print("  paper: case 1 with Table 3's gains (deploy/report/paper_values.yaml); why ours "
              "differ: controller/README.md")
    else:
        print(f"  paper: no published numbers for '{preset}' in '{scenario}'")
    return 0


if __name__ == "__main__":
    sys.exit(main())
