#!/usr/bin/env bash
# Speed of the tuning protocol: wall and CPU time of adcs_tune per law, on 2 threads, in quick
# (32 starts) and/or full (500 starts) mode, on deploy/tuning/tuning_nominal_20ms.yaml.
#   deploy/tuning/bench.sh [build dir] [modes...]      e.g. deploy/tuning/bench.sh build/default quick full
# Prints a Markdown table. Targets: quick < 1 min per law; all four full protocols < 10 min.
# Writes only to a temporary folder (the committed presets are not touched).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
shift || true
modes=("${@:-quick}")
tune="$build/bin/adcs_tune"
[[ -x "$tune" ]] || { echo "no $tune: build the adcs_tune target first" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "| law | mode | starts | wall [s] | CPU [s] | evaluations | best cost eq. (30) |"
echo "|---|---|---|---|---|---|---|"
for mode in "${modes[@]}"; do
  total=0
  for law in pd_smc pd_smc_modified pd_beta_smc pd_beta_smc_modified; do
    base="deploy/controllers/$law.yaml"
    /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$tune" -c "$base" --mode "$mode" --threads 2 \
      -s deploy/tuning/tuning_nominal_20ms.yaml -o "$tmp/$law.yaml" --log "$tmp/$law.csv" \
      2>/dev/null >/dev/null
    read -r wall user sys < "$tmp/time"
    starts=$(($(wc -l < "$tmp/$law.csv") - 1))
    stats=$(awk -F, -v col=evaluations 'NR==1{for(i=1;i<=NF;i++){if($i==col)e=i; if($i=="cost_eq30")c=i}; next}
              {n+=$e; if(best==""||$c<best)best=$c} END{printf "%d %.4f", n, best}' "$tmp/$law.csv")
    read -r evals best <<<"$stats"
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN{printf "%.1f", u+s}')
    echo "| $law | $mode | $starts | $wall | $cpu | $evals | $best |"
    total=$(awk -v t="$total" -v w="$wall" 'BEGIN{print t+w}')
  done
  echo "| all four | $mode | | $total | | | |"
done
echo
echo "Machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end."
