#!/usr/bin/env bash
# CPU time of one whole command against another, in alternating pairs (A B A B …, one
# warm-up pair), for an A/B speed claim of a single change (issue 31):
#   scripts/cpu-pairs.sh [-n PAIRS] 'COMMAND A' 'COMMAND B'
# Each command is split as a shell splits words (no shell runs it), must succeed, and its
# output is discarded. Prints the median CPU time (user + sys, from wait4) of each and
# the median and quartiles of the per-pair ratios A/B, with the load average before and
# after: on a shared machine only the paired ratio means anything. scripts/perf-vs.sh
# times its fixed rows the same way.
set -euo pipefail
PAIRS=11
if [ "${1:-}" = -n ]; then PAIRS=$2; shift 2; fi
[ $# -eq 2 ] || { echo "usage: $0 [-n PAIRS] 'COMMAND A' 'COMMAND B'" >&2; exit 2; }
python3 - "$PAIRS" "$1" "$2" <<'PY'
import os, shlex, statistics, subprocess, sys
pairs, a, b = int(sys.argv[1]), shlex.split(sys.argv[2]), shlex.split(sys.argv[3])
if pairs < 2:
    sys.exit("PAIRS must be at least 2")

def cpu(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit(f"failed (status {status}): {' '.join(cmd)}")
    return usage.ru_utime + usage.ru_stime

print(f"load average {os.getloadavg()[0]:.2f} at the start; {pairs} alternating pairs")
cpu(a), cpu(b)
ta, tb = [], []
for _ in range(pairs):
    ta.append(cpu(a))
    tb.append(cpu(b))
r = [x / y for x, y in zip(ta, tb)]
q = statistics.quantiles(r, n=4)
print(f"A: {statistics.median(ta) * 1e3:.1f} ms CPU (median)  {' '.join(a)}")
print(f"B: {statistics.median(tb) * 1e3:.1f} ms CPU (median)  {' '.join(b)}")
print(f"A/B: {statistics.median(r):.3f} (quartiles {q[0]:.3f}–{q[2]:.3f})")
print(f"load average {os.getloadavg()[0]:.2f} at the end")
PY
