#!/usr/bin/env bash
# The cost of the measurement contract (issue 20, item 3; target: at most 2 % of a
# closed-loop step, issue 31), at two revisions (default: `main`, against the work tree):
# 1. instructions per controller step, counted by valgrind (callgrind): K steps of each
#    controller on a recorded closed loop (crates/auvpf-core/examples/step_cost.rs), minus
#    0 steps, over K;
# 2. instructions per closed-loop sample of `auvpf run uncertain` and `remus-tanh`
#    (--every 1000): the whole run over its samples (150 001 and 100 001);
# 3. CPU time, PAIRS alternating pairs (base, tree) of whole processes, the median of the
#    per-pair ratios tree/base: Controller 1's step_cost (3·10⁶ steps) and
#    `auvpf run uncertain --set duration=1500` (1.5·10⁶ samples).
# Counts do not depend on the machine's load, unlike times.
#   scripts/step-cost.sh [BASE_REV]
# BASE_TARGET_DIR (default: a temporary directory) is where the base revision is built;
# PAIRS (default 11) the number of timed pairs.
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-main}
K=20000
PAIRS=${PAIRS:-11}
command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
git archive "$BASE" | tar -x -C "$WORK"
mkdir -p "$WORK/crates/auvpf-core/examples"
# The example at the base revision, where step returned a Command rather than a Result.
sed 's/ctrl.step(&m).unwrap()/ctrl.step(\&m)/' crates/auvpf-core/examples/step_cost.rs \
  > "$WORK/crates/auvpf-core/examples/step_cost.rs"
BASE_TARGET=${BASE_TARGET_DIR:-$WORK/target}
for what in "-p auvpf-core --example step_cost" "-p auvpf-cli"; do
  # shellcheck disable=SC2086
  (cd "$WORK" && CARGO_TARGET_DIR="$BASE_TARGET" cargo build --release --quiet $what)
  # shellcheck disable=SC2086
  cargo build --release --quiet $what
done
A_STEP="$BASE_TARGET/release/examples/step_cost" B_STEP=target/release/examples/step_cost
A_CLI="$BASE_TARGET/release/auvpf" B_CLI=target/release/auvpf
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
per_step() { echo $(( ($(count "$1" $K "$2") - $(count "$1" 0 "$2")) / K )); }
names=("" "Controller 1 (eso-ntd-backstepping)" "Controller 2 (backstepping)" "Controller 3 (fuzzy-smc)")
for c in 1 2 3; do
  a=$(per_step "$A_STEP" $c)
  b=$(per_step "$B_STEP" $c)
  python3 -c "print(f'${names[$c]}: {$a} -> {$b} instructions per step ({($b / $a - 1) * 100:+.1f} %)')"
done
for s in uncertain remus-tanh; do
  a=$(count "$A_CLI" run $s --every 1000 -q --out "$WORK/a-$s")
  b=$(count "$B_CLI" run $s --every 1000 -q --out "$WORK/b-$s")
  # The run's own sample count (remus-tanh has 100 001, not uncertain's 150 001).
  n=$(python3 -c "import tomllib; s = tomllib.load(open('$WORK/b-$s/scenario.toml', 'rb')); print(round(s['duration'] / s['sample_time']) + 1)")
  python3 -c "print(f'auvpf run $s: {$a / $n:.0f} -> {$b / $n:.0f} instructions per closed-loop sample ({($b / $a - 1) * 100:+.2f} %)')"
done
python3 - "$PAIRS" "$WORK" "$A_STEP" "$B_STEP" "$A_CLI" "$B_CLI" <<'PY'
import os, statistics, subprocess, sys
pairs, work, a_step, b_step, a_cli, b_cli = int(sys.argv[1]), *sys.argv[2:]
def cpu(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    assert status == 0, cmd
    return usage.ru_utime + usage.ru_stime
run = ["run", "uncertain", "--set", "duration=1500", "--every", "100000", "-q", "--out"]
for name, a, b in [
    ("Controller 1's step (step_cost 3e6 1)", [a_step, "3000000", "1"], [b_step, "3000000", "1"]),
    ("auvpf run uncertain --set duration=1500", [a_cli, *run, f"{work}/ta"], [b_cli, *run, f"{work}/tb"]),
]:
    cpu(a), cpu(b)  # warm-up
    ratios = []
    for _ in range(pairs):
        ratios.append(cpu(b) / cpu(a))
    q = statistics.quantiles(ratios, n=4)
    print(f"{name}: CPU time tree/base, median of {pairs} alternating pairs {statistics.median(ratios):.3f} "
          f"(quartiles {q[0]:.3f}-{q[2]:.3f}, load average {os.getloadavg()[0]:.1f})")
PY
