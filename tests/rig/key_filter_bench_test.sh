#!/usr/bin/env bash
# deploy/bench/key-filter.sh end to end (issue #15's key check against a ContentFilteredTopic;
# benchmark builds only), 1 run of 1 s per row: every row ran (its reader matched its writers:
# the writers' publisher and the filtered reader's subscriber are in the plain reader's
# partition, satellite-1), no process crashed, and each row measured what it names: a filter
# row delivers its own satellite's samples only (delivered = admitted), a plain row with other
# satellites on the topic delivers theirs too and rejects them (delivered > admitted). Rates
# are compared within a row, never against a bound. Each trial runs in its own network
# namespace (the script's unshare), so it shares no DDS domain with other tests. Root.
set -u -o pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$1"
out="$(mktemp /tmp/adcs-key-filter.XXXXXX.md)"
trap 'rm -f "$out"' EXIT
"$repo/deploy/bench/key-filter.sh" --satellites 4 --seconds 1 --repeats 1 --build-dir "$bin" \
  --out "$out" >/dev/null 2>&1; rc=$?
[[ $rc -eq 0 ]] || { echo "FAIL: key-filter.sh exited $rc:"; cat "$out"; exit 1; }
python3 - "$out" <<'PY'
import sys
text = open(sys.argv[1]).read()
rows = [[c.strip() for c in l.strip().strip("|").split("|")] for l in text.splitlines()
        if l.startswith("| ") and not l.startswith("| reader") and not l.startswith("|---")]
fail = []
if len(rows) < 8: fail.append(f"{len(rows)} rows, expected the 10 of --satellites 4")
for r in rows:
    label, n = r[0], int(r[1])
    if r[-1] != "1/1":
        fail.append(f"{label} N={n} {r[2]}: {r[3]} ({r[-1]} runs)")
        continue
    delivered, admitted = float(r[4]), float(r[5])
    if admitted <= 0: fail.append(f"{label} N={n}: nothing admitted")
    if "filter" in label and delivered != admitted: fail.append(f"{label} N={n}: delivered {delivered} != admitted {admitted}")
    if "plain" in label and n > 1 and not delivered > admitted: fail.append(f"{label} N={n}: delivered {delivered} not above admitted {admitted}")
if "Segmentation" in text or "core dumped" in text: fail.append("a process crashed:\n" + text[text.find("First lines"):])
for f in fail: print("FAIL:", f)
print(f"{len(rows)} rows" + ("" if fail else ": every row ran, filters deliver their own satellite only, plain readers reject the others"))
sys.exit(1 if fail else 0)
PY
