#!/usr/bin/env bash
# Instructions per closed-loop sample of `auvpf run SCENARIO` (valgrind's callgrind, which
# does not depend on the machine's load), for each binary given, the whole process over
# the run's round(duration/T) + 1 samples:
#   scripts/instructions-per-sample.sh SCENARIO BIN [BIN ...]
# e.g. a build of an older commit against target/release/auvpf (scripts/perf-vs.sh times
# the same pairs; scripts/step-cost.sh counts per controller step).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 SCENARIO BIN [BIN ...]" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 1; }
S=$1; shift
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for bin in "$@"; do
  rm -rf "$WORK/out"
  n=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" run "$S" --every 100000 -q \
        --out "$WORK/out" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
  samples=$(python3 -c "import tomllib; s = tomllib.load(open('$WORK/out/scenario.toml', 'rb')); print(round(s['duration'] / s['sample_time']) + 1)")
  python3 -c "print(f'$S: {$n / $samples:.0f} instructions per sample ({$samples} samples) $bin')"
done
