#!/usr/bin/env bash
# Instructions per controller step at two revisions (default: `main`, which has no
# measurement contract, against the work tree), counted by valgrind (callgrind):
# K steps of each controller on a recorded closed loop, minus 0 steps, over K. Counts do
# not depend on the machine's load, unlike times; `cargo bench -p auvpf-core --bench
# controller` gives the times.
#   scripts/step-cost.sh [BASE_REV]
# BASE_TARGET_DIR (default: a temporary directory) is where the base revision is built.
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-main}
K=20000
command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 1; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
git archive "$BASE" | tar -x -C "$WORK"
mkdir -p "$WORK/crates/auvpf-core/examples"
# The example at the base revision, where step returned a Command rather than a Result.
sed 's/ctrl.step(&m).unwrap()/ctrl.step(\&m)/' crates/auvpf-core/examples/step_cost.rs \
  > "$WORK/crates/auvpf-core/examples/step_cost.rs"
BASE_TARGET=${BASE_TARGET_DIR:-$WORK/target}
(cd "$WORK" && CARGO_TARGET_DIR="$BASE_TARGET" cargo build --release --quiet -p auvpf-core --example step_cost)
cargo build --release --quiet -p auvpf-core --example step_cost
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
per_step() { echo $(( ($(count "$1" $K "$2") - $(count "$1" 0 "$2")) / K )); }
names=("" "Controller 1 (eso-ntd-backstepping)" "Controller 2 (backstepping)" "Controller 3 (fuzzy-smc)")
for c in 1 2 3; do
  a=$(per_step "$BASE_TARGET/release/examples/step_cost" $c)
  b=$(per_step target/release/examples/step_cost $c)
  python3 -c "print(f'${names[$c]}: {$a} -> {$b} instructions per step ({($b / $a - 1) * 100:+.1f} %)')"
done
