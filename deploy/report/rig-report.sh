#!/usr/bin/env bash
# deploy/report/rig-report.sh — one index page for one rig run: the paper's trajectory plots
# (deploy/report/plot_response.gp over the run's trajectory.csv) and the timing plots and
# tables (the processes' stats files, and the monitor's files when given).
#
#   deploy/report/rig-report.sh <run-folder> [--monitor <monitor-out-dir>] [--out <dir>]
#
# Default monitor folder: <run-folder>/monitor when it exists. Default output:
# <run-folder>/report/ (index.md + PNGs). Exit 1 on a usage error or a missing run folder.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

usage() { sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
[[ $# -ge 1 ]] || { usage >&2; exit 1; }
[[ "$1" == -h || "$1" == --help ]] && { usage; exit 0; }
run="$1"; shift
monitor="" out=""
while [[ $# -gt 0 ]]; do
  [[ $# -ge 2 ]] || { echo "rig-report: option $1 needs a value" >&2; exit 1; }
  case "$1" in
    --monitor) monitor="$2" ;;
    --out) out="$2" ;;
    *) echo "rig-report: unknown option '$1'" >&2; usage >&2; exit 1 ;;
  esac
  shift 2
done
[[ -d "$run" ]] || { echo "rig-report: run folder '$run' does not exist" >&2; exit 1; }
run="$(cd "$run" && pwd)"
[[ -z "$monitor" && -d "$run/monitor" ]] && monitor="$run/monitor"
[[ -n "$monitor" && ! -f "$monitor/monitor_summary.json" ]] && {
  echo "rig-report: '$monitor' has no monitor_summary.json" >&2; exit 1; }
[[ -z "$out" ]] && out="$run/report"
mkdir -p "$out" || exit 1
out="$(cd "$out" && pwd)"
command -v gnuplot >/dev/null || { echo "rig-report: gnuplot not found (apt install gnuplot-nox)" >&2; exit 1; }

# Trajectory: the paper-report helper's script; disturbance window and inertia step from the
# run's scenario copy (-1 = none).
if [[ -f "$run/trajectory.csv" ]]; then
  read -r d0 d1 ti < <(python3 - "$run/config/scenario.yaml" <<'PY'
import sys, re
d0 = d1 = ti = -1
try:
    text = open(sys.argv[1]).read()
    dist = re.search(r"^disturbance:\n((?:[ \t]+.*\n?)*)", text, re.M)
    if dist and re.search(r"enabled:\s*true", dist.group(1)):
        d0 = float(re.search(r"start_s:\s*([-\d.eE+]+)", dist.group(1)).group(1))
        d1 = float(re.search(r"end_s:\s*([-\d.eE+]+)", dist.group(1)).group(1))
    step = re.search(r"^inertia_step:\n((?:[ \t]+.*\n?)*)", text, re.M)
    if step and not re.search(r"enabled:\s*false", step.group(1)):
        delta = re.search(r"delta:\s*([-\d.eE+]+)", step.group(1))
        if delta is None or float(delta.group(1)) != 0.0:
            ti = float(re.search(r"time_s:\s*([-\d.eE+]+)", step.group(1)).group(1))
except (OSError, AttributeError):
    pass
print(d0, d1, ti)
PY
)
  title="$(basename "$run")"
  gnuplot -e "csv='$run/trajectory.csv'; stem='$out/trajectory'; title='$title'; d0=$d0; d1=$d1; ti=$ti" \
    "$REPO/deploy/report/plot_response.gp" || echo "rig-report: trajectory plots failed" >&2
else
  echo "rig-report: no trajectory.csv in $run (trajectory plots left out)" >&2
fi

python3 "$REPO/deploy/latency/rig_timing.py" --run "$run" --monitor "$monitor" --report "$out" || exit 2
if [[ -n "$monitor" ]]; then
  (cd "$out" && gnuplot -e "datadir='$out/data'" "$REPO/deploy/latency/rig_timing.gp") ||
    echo "rig-report: timing plots failed" >&2
fi
echo "rig-report: $out/index.md"
