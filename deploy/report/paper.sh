#!/usr/bin/env bash
# Regenerates the paper's results on this machine: every law x {sgn, sat} x every Appendix B
# case, with Table 3's gains and with the tuned gains (deploy/controllers/tuned/), as a
# Markdown table beside the paper's numbers, plus the figures (gnuplot PNGs) and an index.
#   deploy/report/paper.sh [build dir] [extra adcs_paper_report options]
# Output: reports/paper/{table.md,index.md,figures/*.png,csv/*.csv}. Default build: build/default.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
shift || true
report="$build/bin/adcs_paper_report"
[[ -x "$report" ]] || { echo "no $report: build the adcs_paper_report target first" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "gnuplot not found (apt install gnuplot-nox)" >&2; exit 1; }
out=reports/paper
"$report" -o "$out" "$@"
# One gnuplot per run, two at a time: <stem>_rates.png and <stem>_torque.png.
plot_one() {
  IFS=$'\t' read -r csv stem title d0 d1 ti <<<"$1"
  gnuplot -e "csv='$csv'; stem='$stem'; title='$title'; d0=$d0; d1=$d1; ti=$ti" \
    deploy/report/plot_response.gp
}
export -f plot_one
tr '\n' '\0' < "$out/figures.tsv" | xargs -0 -P 2 -I{} bash -c 'plot_one "$1"' _ {}
echo "table: $out/table.md, figures: $out/index.md ($(ls "$out"/figures/*.png | wc -l) PNGs)"
