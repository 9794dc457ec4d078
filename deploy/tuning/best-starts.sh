#!/usr/bin/env bash
# The family of optima in controller/README.md: for PD-SMC and PD-SMC modified, adcs_tune's
# multi-start Nelder–Mead on eq. (30) (deploy/tuning/tuning_nominal_20ms.yaml, seed 1), then
# from its per-start log: how many starts end within 0.1 % of the best cost, the five best
# starts with their raw and normalised gains, how far K_D and the normalised gains spread over
# those five; and one run with K_D fixed at 10 (8 starts).
#   deploy/tuning/best-starts.sh [full|quick] [build dir] > deploy/tuning/results-<date>-best-starts.md
# full = 500 starts per law (about 7 min of CPU on the 2-core VM), quick = 32. 2 threads; the
# result does not depend on the thread count. Writes only to a temporary folder. Prints
# Markdown; the results file is exactly its output.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode="${1:-full}"
build="${2:-build/default}"
tune="$build/bin/adcs_tune"
[[ -x "$tune" ]] || { echo "no $tune: build the adcs_tune target first" >&2; exit 1; }
scenario=deploy/tuning/tuning_nominal_20ms.yaml
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
source deploy/bench/results_header.sh
results_header "The five best starts of the tuning (controller/README.md)" \
  "deploy/tuning/best-starts.sh $mode $build"
echo
echo "\`$tune -c deploy/controllers/<law>.yaml -s $scenario --mode $mode --seed 1 --threads 2"
echo "-o <tmp> --log <tmp>/<law>.csv\` for each law; the tables come from the CSV log. Start ="
echo "the log's start index. Effective reaching gain: K for PD-SMC, K_m·K_D^(α−1) for PD-SMC modified."
for law in pd_smc pd_smc_modified; do
  /usr/bin/time -f "%e %U %S" -o "$tmp/$law.time" "$tune" -c "deploy/controllers/$law.yaml" \
    -s "$scenario" --mode "$mode" --seed 1 --threads 2 -o "$tmp/$law.yaml" \
    --log "$tmp/$law.csv" > /dev/null 2>&1
done
"$tune" -c deploy/controllers/pd_smc_modified.yaml -s "$scenario" --starts 8 --fix-kd 10 --seed 1 \
  --threads 2 -o "$tmp/fixkd.yaml" --log "$tmp/fixkd.csv" > /dev/null 2>&1
python3 - "$tmp" <<'PY'
import csv, os, sys
tmp = sys.argv[1]
names = {"pd_smc": "PD-SMC", "pd_smc_modified": "PD-SMC modified"}
def load(path):
    with open(path) as f:
        return list(csv.DictReader(f))
print()
print("| Law | starts | within 0.1 % of the best cost | best cost | wall [s] | CPU [s] |")
print("|---|---:|---:|---:|---:|---:|")
best5 = {}
for law, name in names.items():
    rows = load(os.path.join(tmp, law + ".csv"))
    rows.sort(key=lambda r: float(r["cost_eq30"]))
    best = float(rows[0]["cost_eq30"])
    near = sum(1 for r in rows if float(r["cost_eq30"]) <= best * 1.001)
    wall, user, sys_ = (float(x) for x in open(os.path.join(tmp, law + ".time")).read().split())
    print(f"| {name} | {len(rows)} | {near} | {best:.4f} | {wall:.1f} | {user + sys_:.1f} |")
    best5[law] = rows[:5]
print()
print("The five best starts of each law:")
print()
print("| Law | Start | K_P | K_D | K or K_m | α | K_P/K_D | effective reaching gain | cost |")
print("|---|---|---|---|---|---|---|---|---|")
for law, name in names.items():
    for r in best5[law]:
        alpha = f"{float(r['opt_alpha']):.4f}" if "opt_alpha" in r else "–"
        print(f"| {name} | {r['start']} | {float(r['opt_kp']):.3f} | {float(r['opt_kd']):.3f} | "
              f"{float(r['opt_k']):.4f} | {alpha} | {float(r['kp_over_kd']):.4f} | "
              f"{float(r['effective_reaching_gain']):.4f} | {float(r['cost_eq30']):.4f} |")
print()
print("Spread over those five (largest / smallest):")
print()
print("| Law | K_D | K_P/K_D | effective reaching gain |")
print("|---|---:|---:|---:|")
for law, name in names.items():
    def ratio(col):
        v = [float(r[col]) for r in best5[law]]
        return max(v) / min(v)
    print(f"| {name} | {ratio('opt_kd'):.2f} | {ratio('kp_over_kd'):.3f} | "
          f"{ratio('effective_reaching_gain'):.3f} |")
rows = sorted(load(os.path.join(tmp, "fixkd.csv")), key=lambda r: float(r["cost_eq30"]))
b = rows[0]
print()
print("`adcs_tune -c deploy/controllers/pd_smc_modified.yaml --starts 8 --fix-kd 10 --seed 1`: best start "
      f"{b['start']}, K_P {float(b['opt_kp']):.4f}, K_m {float(b['opt_k']):.4f}, "
      f"α {float(b['opt_alpha']):.4f}, K_P/K_D {float(b['kp_over_kd']):.4f}, "
      f"cost {float(b['cost_eq30']):.4f}.")
PY
