#!/usr/bin/env bash
# Regenerates the paper's results on this machine: every law x {sgn, sat} x every Appendix B
# case, with Table 3's gains and with the tuned gains (deploy/controllers/tuned/), as a
# Markdown table beside the paper's numbers, plus the figures (gnuplot PNGs) and an index.
#   deploy/report/paper.sh [build dir] [--publish DIR] [extra adcs_paper_report options]
# Output: reports/paper/{table.md,index.md,figures/*.png,csv/*.csv}. Default build: build/default.
# --publish DIR (the committed copy: deploy/report/results): also writes DIR/table.md, headed by
# the command, the commit and the host, and copies there the figures the docs link.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
shift || true
publish=""
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --publish) publish="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
set -- "${args[@]+"${args[@]}"}"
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
if [[ -n "$publish" ]]; then
  mkdir -p "$publish"
  source deploy/bench/results_header.sh
  { results_header "The paper's results on this rig (controller/README.md)" \
      "deploy/report/paper.sh $build --publish $publish${*:+ $*}"
    results_build_line "$build"
    echo
    sed '1{/^# /d}' "$out/table.md"; } > "$out/table.published.md"
  mv "$out/table.published.md" "$publish/table.md"
  # The figures controller/README.md shows.
  for stem in table3_pd_smc_nominal_rates table3_pd_smc_nominal_torque \
              table3_pd_smc_disturbance_rates table3_pd_smc_disturbance_hold100ms_rates \
              tuned_pd_smc_modified_nominal_rates tuned_pd_beta_smc_modified_nominal_torque; do
    cp "$out/figures/$stem.png" "$publish/"
  done
  echo "published: $publish/table.md and its figures"
fi
echo "table: $out/table.md, figures: $out/index.md ($(ls "$out"/figures/*.png | wc -l) PNGs)"
