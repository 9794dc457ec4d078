#!/usr/bin/env python3
"""Wake-up latency percentiles of one run, as the bench tables print them.

    latency_stats.py hist FILE          cyclictest --histfile output (1 us buckets)
    latency_stats.py csv FILE COLUMN    a CSV column in ns (latency_probe's probe_wake.csv)

Prints one line: p50 p99 p99.9 max [us, nearest rank] and the share of wake-ups later than
1 ms [%]. cyclictest's histogram overflows count as later than its last bucket.
"""
import csv
import sys


def from_histogram(path):
    """(latency_us, count) buckets, overflow count and max [us] of a cyclictest histogram."""
    buckets, overflow, max_us = [], 0, 0
    with open(path) as f:
        for line in f:
            if line.startswith("# Histogram Overflows"):
                overflow = int(line.split(":")[1].split()[0])
            elif line.startswith("# Max Latencies"):
                max_us = int(line.split(":")[1].split()[0])
            elif line[:1].isdigit():
                us, n = line.split()[:2]
                if int(n):
                    buckets.append((int(us), int(n)))
    if overflow:
        buckets.append((max_us, overflow))
    return buckets, max_us


def from_csv(path, column):
    with open(path) as f:
        values = sorted(int(row[column]) / 1000 for row in csv.DictReader(f))
    return [(v, 1) for v in values], values[-1] if values else 0


def summary(buckets, max_us):
    total = sum(n for _, n in buckets)
    if total == 0:
        return "0 0 0 0 0.00"

    def rank(q):
        need, acc = q * total, 0
        for us, n in buckets:
            acc += n
            if acc >= need:
                return us
        return max_us

    late = sum(n for us, n in buckets if us > 1000)
    return (f"{rank(0.5):.0f} {rank(0.99):.0f} {rank(0.999):.0f} {max_us:.0f} "
            f"{100 * late / total:.2f}")


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "hist":
        print(summary(*from_histogram(sys.argv[2])))
    elif len(sys.argv) == 4 and sys.argv[1] == "csv":
        print(summary(*from_csv(sys.argv[2], sys.argv[3])))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
