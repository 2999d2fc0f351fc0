#!/usr/bin/env bash
# Where the frame's time goes (issue 31): builds the `floor` example
# (crates/auvpf-sim/examples/floor.rs) of the work tree's HEAD with parts of the frame cut
# out, and times each build's `simulate 10` against its own `fused 10` (the hand-fused
# floor, which no cut touches) in alternating pairs, as scripts/perf-vs.sh's amortised
# row does:
#   scripts/frame-ablation.sh            (PAIRS pairs per row, default 11)
# The cuts change results (a run without its metrics reports none), so they are
# measurements only, never a build to use:
#   metrics   the run loop's `MetricsAccumulator::push` (and what only feeds it);
#   contract  the controller's measurement contract (the finite check of the
#             measurement and the checked sum of every signal and state it made);
#   checks    the run loop's checks of the next state (non-finite, the free surface);
#   and all three together. With valgrind, each build's instructions per sample too.
# Each build is a git worktree of HEAD in a temporary directory with its own target
# directory (deleted afterwards; a few minutes per build). States the CPU and the load
# average: only the ratios within one call mean anything.
set -euo pipefail
cd "$(dirname "$0")/.."
PAIRS=${PAIRS:-11}
WORK=$(mktemp -d)
cleanup() {
  git worktree remove --force "$WORK/src" 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT
git worktree add --detach --quiet "$WORK/src" HEAD
build() {
  local tag=$1
  shift
  (cd "$WORK/src" && git checkout --quiet -- . && python3 - "$@" <<'PY'
import sys
cuts = {
    "metrics": [("crates/auvpf-sim/src/run.rs",
                 "        self.metrics.push(&MetricSample {",
                 "        #[cfg(any())]\n        self.metrics.push(&MetricSample {")],
    "contract": [("crates/auvpf-core/src/controller/frame.rs",
                  "if let Some(r) = Rejected::non_finite(m) {",
                  "if let Some(r) = None::<Rejected> {"),
                 ("crates/auvpf-core/src/controller/frame.rs",
                  "if !checked_sum::<L>(&s, &demand, &applied, &self.guidance, &state).is_finite() {",
                  "if false && !checked_sum::<L>(&s, &demand, &applied, &self.guidance, &state).is_finite() {")],
    "checks": [("crates/auvpf-sim/src/run.rs",
                "match step.next.non_finite() {",
                "match None::<&'static str> {"),
               ("crates/auvpf-sim/src/run.rs",
                """                    match self
                        .surface
                        .broken(t + dt, Some(&self.state.vehicle), &step.next.vehicle)
                    {""",
                "                    match None::<Failure> {")],
}
for name in sys.argv[1:]:
    for path, old, new in cuts[name]:
        text = open(path).read()
        if text.count(old) != 1:
            sys.exit(f"frame-ablation: the cut `{name}` no longer matches {path}; update this script")
        open(path, "w").write(text.replace(old, new))
PY
  # (The cuts leave imports and fields unused: their warnings are not this script's news.)
  RUSTFLAGS="-A warnings" CARGO_TARGET_DIR="$WORK/target" cargo build --release --quiet -p auvpf-sim --example floor)
  cp "$WORK/target/release/examples/floor" "$WORK/floor-$tag"
}
build none
build metrics metrics
build contract contract
build checks checks
build all metrics contract checks
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'); each build's" \
  "\`simulate 10\` against its own \`fused 10\`, scripts/cpu-pairs.sh -n $PAIRS"
echo
echo "| cut from the frame | instructions per sample of \`simulate 1\` | simulate 10 | fused 10 | simulate / fused (quartiles) |"
echo "|---|---:|---:|---:|---:|"
for row in "none:nothing (the tree)" "metrics:the metrics" "contract:the measurement contract" \
  "checks:the next state's checks" "all:all three"; do
  f="$WORK/floor-${row%%:*}"
  # callgrind's count of the 150 001 samples of one run (start-up included: ≈ 1 per sample).
  instr=n/a
  if command -v valgrind >/dev/null; then
    instr=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$f" simulate 1 2>&1 \
      | awk '/Collected/ { printf "%.0f", $4 / 150001 }')
  fi
  scripts/cpu-pairs.sh -n "$PAIRS" "$f simulate 10" "$f fused 10" \
    | awk -v name="${row#*:}" -v instr="$instr" '
    /^load average/ { load = load (load ? " → " : "") $3 }
    /^A: / { a = $2 " ms" }
    /^B: / { b = $2 " ms" }
    /^A\/B: / { r = "**" $2 "** " $3 " " $4 }
    END { printf "| %s | %s | %s | %s | %s |  (load average %s)\n", name, instr, a, b, r, load }'
done
