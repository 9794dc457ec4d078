#!/usr/bin/env bash
# deploy/security/bench.sh — what DDS Security costs the rig (issue #14), plain and secure runs
# interleaved in one run so that the machine's noise hits both alike.
#
#   deploy/security/bench.sh [--quick] [--rounds N] [--build-dir DIR] > deploy/security/results-<date>-bench.md
#
# Each run is the paper case on the real rig: `deploy/hil run --clock lockstep` (plant_sim and
# controller over Fast DDS, their own topics, roles and permissions), nominal scenario,
# pd_beta_smc_modified (Table 3), 100 Hz, 200 s (--quick: 20 s). One round runs, for each secure
# configuration below, a plain run and then that configuration (the order of the configurations
# rotates from round to round). From each run: the plant's loop round trip p50/p99 and control
# steps/s (plant_stats.json), the time from launching deploy/hil to the closed loop (plant_sim
# logs "controller matched"; its first step follows, one round trip later), and the wall times.
# Configurations:
#   secure        deploy/hil run --secure: the committed governance, a new PKI made by the run
#   committed     the committed governance, one PKI made before (--secure --security-dir)
#   rtps_none     committed, but rtps_protection_kind NONE
#   rtps_encrypt  committed, but rtps_protection_kind ENCRYPT
#   cmd_sign      committed, but adcs/wheel_torque_command SIGN (metadata and data)
#   disc_sign     committed, but discovery and liveliness protection SIGN
#   auth_only     authentication and access control only: every protection kind NONE
#   rtps_encrypt_only  rtps_protection_kind ENCRYPT, every topic's metadata and data NONE
#   data_only     committed, but rtps_protection_kind and every metadata_protection_kind NONE
#                 (only the payloads: the command encrypted, the rest signed)
#   meta_only     committed, but every data_protection_kind NONE (the submessage protection,
#                 which covers the payload too: the command encrypted, the rest signed)
# Variants are copies of one PKI folder with governance.xml edited and signed again by that
# folder's CA (make-pki.sh's openssl smime command). Default: 5 rounds (about 14 min on the
# 2-core VM); --quick: 2 rounds of the 20 s case (about 3 min). Prints Markdown (progress on
# stderr). Beside other work: setsid sh -c 'echo -10 > /proc/self/autogroup; exec nice -n -10 deploy/security/bench.sh'.
# Uses DDS domains 47, 48, 49 (loopback) and a temporary folder only.
set -u -o pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$REPO"

usage() { sed -n '2,31p' "$0"; }
quick="" rounds="" build_dir="build/default/bin"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --rounds) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || { usage >&2; exit 1; }; rounds="$2"; shift 2 ;;
    --build-dir) [[ $# -ge 2 ]] || { usage >&2; exit 1; }; build_dir="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "secbench: unknown option '$1'" >&2; usage >&2; exit 1 ;;
  esac
done
[[ -n "$rounds" ]] || rounds=$([[ -n "$quick" ]] && echo 2 || echo 5)
duration=$([[ -n "$quick" ]] && echo 20 || echo 200)
for exe in plant_sim controller; do
  [[ -x "$build_dir/$exe" ]] || { echo "secbench: no $build_dir/$exe (deploy/build.sh default)" >&2; exit 1; }
done
command -v openssl >/dev/null || { echo "secbench: openssl missing" >&2; exit 1; }

scenario=deploy/scenarios/nominal.yaml
preset=deploy/controllers/pd_beta_smc_modified.yaml
variants=(secure committed rtps_none rtps_encrypt cmd_sign disc_sign auth_only rtps_encrypt_only data_only meta_only)
domains=(47 48 49)
work="$(mktemp -d /tmp/secbench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
trap 'exit 130' INT TERM

# ---- The PKI folders: one made by make-pki.sh, timed, and one copy per governance variant.
pki_times=()
for i in 1 2 3; do
  t0=$(date +%s%N)
  deploy/security/make-pki.sh "$work/pki/committed" 2>/dev/null || { echo "secbench: make-pki.sh failed" >&2; exit 1; }
  pki_times+=("$(( ($(date +%s%N) - t0) / 1000000 ))")
done
# edit_governance FILE VARIANT: the committed governance changed as the variant says.
edit_governance() {
  python3 - "$1" "$2" <<'PY'
import re, sys
path, variant = sys.argv[1], sys.argv[2]
g = open(path).read()
def kind(tag, value, text):
    return re.sub(rf"<{tag}>\w+</{tag}>", f"<{tag}>{value}</{tag}>", text)
if variant == "rtps_none":
    g = kind("rtps_protection_kind", "NONE", g)
elif variant == "rtps_encrypt":
    g = kind("rtps_protection_kind", "ENCRYPT", g)
elif variant == "cmd_sign":
    g = kind("metadata_protection_kind", "SIGN", kind("data_protection_kind", "SIGN", g))
elif variant == "disc_sign":
    g = kind("liveliness_protection_kind", "SIGN", kind("discovery_protection_kind", "SIGN", g))
elif variant == "auth_only":
    for tag in ("rtps_protection_kind", "discovery_protection_kind", "liveliness_protection_kind",
                "metadata_protection_kind", "data_protection_kind"):
        g = kind(tag, "NONE", g)
    for tag in ("enable_discovery_protection", "enable_liveliness_protection"):
        g = re.sub(rf"<{tag}>\w+</{tag}>", f"<{tag}>false</{tag}>", g)
elif variant == "rtps_encrypt_only":
    g = kind("rtps_protection_kind", "ENCRYPT", g)
    g = kind("metadata_protection_kind", "NONE", kind("data_protection_kind", "NONE", g))
elif variant == "meta_only":
    g = kind("data_protection_kind", "NONE", g)
elif variant == "data_only":
    g = kind("rtps_protection_kind", "NONE", kind("metadata_protection_kind", "NONE", g))
else:
    sys.exit(f"unknown variant {variant}")
open(path, "w").write(g)
PY
}
for v in "${variants[@]:2}"; do
  cp -a "$work/pki/committed" "$work/pki/$v"
  edit_governance "$work/pki/$v/governance.xml" "$v" || exit 1
  # As make-pki.sh signs it: S/MIME clear-signed in text mode by the folder's CA.
  openssl smime -sign -text -in "$work/pki/$v/governance.xml" -out "$work/pki/$v/governance.p7s" \
    -signer "$work/pki/$v/ca/cert.pem" -inkey "$work/pki/$v/ca/key.pem" || exit 1
done

# ---- One run: appends a row to runs.tsv.
runs="$work/runs.tsv"
echo -e "round\tconfig\tresult\thil_wall_s\tlaunch_to_loop_ms\tready_to_loop_ms\tplant_wall_s\trtt_p50_us\trtt_p99_us\tsteps_per_s" >"$runs"
n=0
one_run() {
  local round="$1" config="$2" domain="${domains[$((n % 3))]}" sec=() t0 t1 rc dir
  n=$((n + 1))
  case "$config" in
    plain) ;;
    secure) sec=(--secure) ;;
    *) sec=(--secure --security-dir "$work/pki/$config") ;;
  esac
  t0=$(date +%s.%N)
  deploy/hil run --build-dir "$build_dir" --out "$work/runs" --domain "$domain" --clock lockstep \
    --rate-hz 100 --duration "$duration" --scenario "$scenario" --controller "$preset" \
    --csv-every 1 "${sec[@]}" >"$work/hil.out" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  dir="$(sed -n 's/^hil: run folder: //p' "$work/hil.out" | tail -1)"
  python3 - "$round" "$config" "$rc" "$t0" "$t1" "$dir" >>"$runs" <<'PY'
import datetime, json, re, sys
round_, config, rc, t0, t1, d = sys.argv[1:]
t0, t1 = float(t0), float(t1)
def stamp(pattern):  # spdlog's local-time stamp of the first line matching pattern [s]
    try:
        for line in open(f"{d}/plant_sim.log"):
            m = re.match(r"\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3})\] \[\w+\] (.*)", line)
            if m and re.search(pattern, m.group(2)):
                return datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp()
    except OSError:
        pass
    return None
ready, matched = stamp(r"plant_sim: scenario "), stamp(r"plant_sim: controller matched")
try:
    s = json.load(open(f"{d}/plant_stats.json"))
    ok = rc == "0" and s["completed"]
except (OSError, ValueError, KeyError):
    s, ok = None, False
na = "nan"
def why():  # a failed run: plant_sim's first Fast DDS error and its own last line
    try:
        lines = [re.sub(r"\x1b\[[0-9;]*m", "", l).strip() for l in open(f"{d}/plant_sim.log")]
    except OSError:
        return "no plant_sim.log"
    dds = next((l for l in lines if "Error]" in l), "")
    dds = re.sub(r"^.*?Error\] ", "Fast DDS: ", dds)
    last = re.sub(r"^\[[^]]*\] \[\w+\] ", "", lines[-1]) if lines else ""
    return "; ".join(x for x in (dds, last) if x).replace("|", "/")[:220]
row = [round_, config, "ok" if ok else f"failed (exit {rc}): {why()}", f"{t1 - t0:.3f}",
       f"{(matched - t0) * 1e3:.0f}" if matched else na,
       f"{(matched - ready) * 1e3:.0f}" if matched and ready else na]
if ok:
    row += [f"{s['wall_time_s']:.3f}", f"{s['loop_round_trip_ns']['p50'] / 1e3:.1f}",
            f"{s['loop_round_trip_ns']['p99'] / 1e3:.1f}", f"{s['control_steps_per_s']:.0f}"]
else:
    row += [na] * 4
print("\t".join(row))
PY
  echo "secbench: round $round $config: $(tail -1 "$runs" | cut -f3-)" >&2
  [[ $rc -eq 0 ]] && rm -rf "$dir"
  return 0
}

echo "secbench: $rounds round(s), ${duration} s case, work dir $work" >&2
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 1; r <= rounds; r++)); do
  for ((i = 0; i < ${#variants[@]}; i++)); do
    v="${variants[$(( (i + r - 1) % ${#variants[@]} ))]}"
    one_run "$r" plain
    one_run "$r" "$v"
  done
done

# ---- The report.
source deploy/bench/results_header.sh
mode_args="$([[ -n "$quick" ]] && echo " --quick")$([[ "$rounds" != "$([[ -n "$quick" ]] && echo 2 || echo 5)" ]] && echo " --rounds $rounds")"
results_header "What DDS Security costs the rig: plain against secure, interleaved (issue #14)" \
  "deploy/security/bench.sh${mode_args}"
results_build_line "$(dirname "$build_dir")"
echo "- Runs: \`deploy/hil run --clock lockstep --rate-hz 100 --duration $duration --scenario $scenario --controller $preset\` (transport adcs_udp_loopback, the launcher's defaults: controller SCHED_FIFO 80, plant 70), plain or with security; $rounds round(s), each a plain run before every secure configuration (order rotated per round); domains ${domains[*]}"
echo "- Niceness $(nice), $(sed 's/^\/autogroup-[0-9]* /autogroup /' /proc/self/autogroup 2>/dev/null); the machine was shared (other sessions' builds and tests may have run beside it); load average $load_start at the start, $(cut -d' ' -f1-3 /proc/loadavg) at the end"
echo "- deploy/security/make-pki.sh (the PKI \`--secure\` makes per run): $(printf '%s\n' "${pki_times[@]}" | sort -n | sed -n 2p) ms (median of 3: ${pki_times[*]} ms)"
echo
python3 - "$runs" "$duration" <<'PY'
import csv, math, statistics as st, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
duration = sys.argv[2]
def f(x):
    try:
        v = float(x)
        return None if math.isnan(v) else v
    except ValueError:
        return None
ok = [r for r in rows if r["result"] == "ok"]
def vals(config, key):
    return [v for v in (f(r[key]) for r in ok if r["config"] == config) if v is not None]
def med(xs): return st.median(xs) if xs else float("nan")
def p90(xs):
    if not xs: return float("nan")
    s = sorted(xs); return s[min(len(s) - 1, math.ceil(0.9 * len(s)) - 1)]
# Paired ratio: each secure run against the plain run just before it (same moment, same noise).
def paired(config, key):
    out = []
    for i, r in enumerate(rows):
        if r["config"] == config and i > 0 and rows[i - 1]["config"] == "plain" and \
           r["result"] == "ok" and rows[i - 1]["result"] == "ok":
            a, b = f(r[key]), f(rows[i - 1][key])
            if a is not None and b:
                out.append(a / b)
    return out
def fmt(x, d=0): return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}"
def spread(xs, d=0): return f"{fmt(min(xs), d)}–{fmt(max(xs), d)}" if xs else "—"
def n_of(config):
    return f"{sum(1 for r in rows if r['config'] == config and r['result'] == 'ok')}/{sum(1 for r in rows if r['config'] == config)}"
labels = {
    "plain": "plain (no DDS Security)",
    "secure": "`--secure` (committed governance, PKI made by the run)",
    "committed": "committed governance (PKI made before)",
    "rtps_none": "rtps_protection NONE",
    "rtps_encrypt": "rtps_protection ENCRYPT",
    "cmd_sign": "command topic SIGN (not ENCRYPT)",
    "disc_sign": "discovery, liveliness SIGN (not ENCRYPT)",
    "auth_only": "authentication + access control only (every protection NONE)",
    "rtps_encrypt_only": "rtps_protection ENCRYPT, topics' metadata and data NONE",
    "data_only": "payloads only: rtps and metadata NONE, command data ENCRYPT, others SIGN",
    "meta_only": "submessages only: data NONE, command metadata ENCRYPT, others SIGN, rtps SIGN",
}
configs = [c for c in labels if any(r["config"] == c for r in rows)]

print("### 1. Lockstep round trip and throughput, plain against the committed governance\n")
print("Medians over the runs (min–max in brackets); the ratio is the median of each secure run's "
      "figure over that of the plain run just before it.\n")
print("| | runs ok | round trip p50 [µs] | round trip p99 [µs] | steps/s |")
print("|---|---|---|---|---|")
for c in ("plain", "committed", "secure"):
    if c not in configs: continue
    p50, p99, sps = vals(c, "rtt_p50_us"), vals(c, "rtt_p99_us"), vals(c, "steps_per_s")
    print(f"| {labels[c]} | {n_of(c)} | {fmt(med(p50), 1)} ({spread(p50, 1)}) | {fmt(med(p99), 1)} ({spread(p99, 1)}) | {fmt(med(sps))} ({spread(sps)}) |")
print()
verdicts = []
for c in ("committed", "secure"):
    if c not in configs: continue
    rr, rs = paired(c, "rtt_p50_us"), paired(c, "steps_per_s")
    if rr:
        r50 = med(rr)
        verdicts.append(f"- {labels[c]}: round trip p50 ×{r50:.2f} plain (pairs {spread(rr, 2)}), "
                        f"throughput ×{med(rs):.2f} plain ({spread(rs, 2)}); target ≤ 1.5× plain: "
                        f"**{'met' if r50 <= 1.5 and 1 / med(rs) <= 1.5 else 'NOT met'}**")
print("\n".join(verdicts) + "\n")

print("### 2. Governance variants: each against the plain run just before it\n")
print("| configuration | runs ok | round trip p50 [µs] | ×plain (pairs min–max) | steps/s | ×plain | launch → closed loop [ms] | ×plain |")
print("|---|---|---|---|---|---|---|---|")
for c in configs:
    p50, sps, launch = vals(c, "rtt_p50_us"), vals(c, "steps_per_s"), vals(c, "launch_to_loop_ms")
    if c == "plain":
        print(f"| {labels[c]} | {n_of(c)} | {fmt(med(p50), 1)} | 1 | {fmt(med(sps))} | 1 | {fmt(med(launch))} | 1 |")
        continue
    rr, rs, rl = paired(c, "rtt_p50_us"), paired(c, "steps_per_s"), paired(c, "launch_to_loop_ms")
    print(f"| {labels[c]} | {n_of(c)} | {fmt(med(p50), 1)} | {fmt(med(rr), 2)} ({spread(rr, 2)}) | {fmt(med(sps))} | {fmt(med(rs), 2)} | {fmt(med(launch))} | {fmt(med(rl), 2)} |")
print()

print("### 3. Time from launch to a closed loop\n")
print("From starting `deploy/hil run` to plant_sim's \"controller matched\" (its first step, "
      "one round trip later, closes the loop); the later column is the part after plant_sim's "
      "participant and endpoints exist (its first log line): the wait for the controller to "
      "match [ms].\n")
print("| | runs | launch → closed loop median | p90 | min–max | of which after plant_sim's endpoints exist, median | min–max |")
print("|---|---|---|---|---|---|---|")
for c in ("plain", "committed", "secure"):
    if c not in configs: continue
    l, d = vals(c, "launch_to_loop_ms"), vals(c, "ready_to_loop_ms")
    print(f"| {labels[c]} | {len(l)} | {fmt(med(l))} | {fmt(p90(l))} | {spread(l)} | {fmt(med(d))} | {spread(d)} |")
print()

print(f"### 4. The {duration} s lockstep paper case (nominal, pd_beta_smc_modified, 100 Hz)\n")
print("\"loop\" is plant_sim's own wall time of the closed loop (plant_stats.json `wall_time_s`); "
      "\"deploy/hil run\" is the launcher's whole run, launch to exit [s].\n")
print("| | runs | loop wall, median | min–max | ×plain (pairs) | `deploy/hil run` wall, median | min–max | ×plain (pairs) |")
print("|---|---|---|---|---|---|---|---|")
for c in ("plain", "committed", "secure"):
    if c not in configs: continue
    w, h = vals(c, "plant_wall_s"), vals(c, "hil_wall_s")
    rw = "1" if c == "plain" else fmt(med(paired(c, "plant_wall_s")), 2)
    rh = "1" if c == "plain" else fmt(med(paired(c, "hil_wall_s")), 2)
    print(f"| {labels[c]} | {len(w)} | {fmt(med(w), 2)} | {spread(w, 2)} | {rw} | {fmt(med(h), 2)} | {spread(h, 2)} | {rh} |")
print()

print("### Every run, in order\n")
cols = list(rows[0].keys())
print("| " + " | ".join(cols) + " |")
print("|" + "---|" * len(cols))
for r in rows:
    print("| " + " | ".join(r[k] for k in cols) + " |")
PY
