#!/usr/bin/env bash
# Speed of the tuning protocol (controller/README.md): wall and CPU time of adcs_tune per law, on
# 2 threads, in quick (32 starts) and/or full (500 starts) mode, on
# deploy/tuning/tuning_nominal_20ms.yaml.
#   deploy/tuning/bench.sh [build dir] [modes...] > deploy/tuning/results-<date>-bench.md
#   e.g. deploy/tuning/bench.sh build/default quick full      (about 10 min on 2 cores)
# Prints Markdown; the results file is exactly its output. Targets: quick < 1 min per law; all
# four full protocols < 10 min. CPU per run = the law's CPU time / its closed-loop runs
# (evaluations). Writes only to a temporary folder (the committed presets are not touched).
# Beside other work, give it the machine as an idle one would: setsid sh -c 'echo -10 > /proc/self/autogroup; exec nice -n -10 deploy/tuning/bench.sh ...' (the file records both).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/default}"
shift || true
modes=("${@:-quick}")
tune="$build/bin/adcs_tune"
[[ -x "$tune" ]] || { echo "no $tune: build the adcs_tune target first" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
source deploy/bench/results_header.sh
results_header "Speed of the tuning protocol (controller/README.md)" \
  "deploy/tuning/bench.sh $build ${modes[*]}"
results_build_line "$build"
echo "- adcs_tune --threads 2 -s deploy/tuning/tuning_nominal_20ms.yaml, seed 1, each law's preset in deploy/controllers/; niceness $(nice), $(sed 's/^\/autogroup-[0-9]* /autogroup /' /proc/self/autogroup 2>/dev/null)"
echo
echo "| law | mode | starts | wall [s] | CPU [s] | evaluations | CPU per run [ms] | best cost eq. (30) |"
echo "|---|---|---|---|---|---|---|---|"
verdicts=()
for mode in "${modes[@]}"; do
  wall_total=0 cpu_total=0 worst_wall=0
  for law in pd_smc pd_smc_modified pd_beta_smc pd_beta_smc_modified; do
    /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$tune" -c "deploy/controllers/$law.yaml" \
      --mode "$mode" --threads 2 -s deploy/tuning/tuning_nominal_20ms.yaml -o "$tmp/$law.yaml" \
      --log "$tmp/$law.csv" 2>/dev/null >/dev/null
    read -r wall user sys < "$tmp/time"
    starts=$(($(wc -l < "$tmp/$law.csv") - 1))
    read -r evals best <<<"$(awk -F, 'NR==1{for(i=1;i<=NF;i++){if($i=="evaluations")e=i; if($i=="cost_eq30")c=i}; next}
              {n+=$e; if(best==""||$c<best)best=$c} END{printf "%d %.4f", n, best}' "$tmp/$law.csv")"
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN{printf "%.1f", u+s}')
    per_run=$(awk -v c="$cpu" -v n="$evals" 'BEGIN{printf "%.2f", 1000*c/n}')
    echo "| $law | $mode | $starts | $wall | $cpu | $evals | $per_run | $best |"
    wall_total=$(awk -v t="$wall_total" -v w="$wall" 'BEGIN{print t+w}')
    cpu_total=$(awk -v t="$cpu_total" -v c="$cpu" 'BEGIN{print t+c}')
    worst_wall=$(awk -v t="$worst_wall" -v w="$wall" 'BEGIN{print (w>t?w:t)}')
  done
  echo "| **all four** | $mode | | **$wall_total ($(awk -v w="$wall_total" 'BEGIN{printf "%.1f", w/60}') min)** | $cpu_total | | | |"
  case "$mode" in
    quick) verdicts+=("quick: slowest law $worst_wall s (target < 60 s): $(awk -v w="$worst_wall" 'BEGIN{print (w<60?"met":"NOT met")}')") ;;
    full) verdicts+=("full: all four $wall_total s (target < 600 s): $(awk -v w="$wall_total" 'BEGIN{print (w<600?"met":"NOT met")}')") ;;
  esac
done
echo
for v in "${verdicts[@]}"; do echo "- $v"; done
echo "- Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
