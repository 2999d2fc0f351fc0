#!/usr/bin/env bash
# Kill harness (issue 8 item 3, issue 16 item 1): hundreds of kill -9 at random moments.
#  - 300 kills of `auvpf run` re-running into an existing directory: each leaves the old
#    complete set, the new complete set, or an incomplete directory that is refused;
#  - kills of `auvpf sweep --resume` until it finishes: every resumed sweep's files are
#    byte-identical to an uninterrupted sweep's.
# Bounded: each part stops by itself after KILL_SECONDS (default 25 s) even if it has not
# reached its kill count (and fails below 100 run kills / 30 sweep kills); `timeout 60`
# is only a safety net. About 10-40 s in all on 2 cores, depending on the load.
# Usage: scripts/kill-stress.sh [RUN_KILLS [SWEEP_KILLS]]
set -euo pipefail
cd "$(dirname "$0")/.."
run_kills=${1:-300}
sweep_kills=${2:-100}
# The test binaries of `cargo test --workspace` (what scripts/test-all.sh has just built,
# with its features: AUVPF_TEST_FEATURES, e.g. `--features auvpf-cli/ros2`; other
# features would rebuild the workspace and its `auvpf` binary without them):
# `cargo test -p auvpf-cli` would resolve features for that one package and recompile.
test_bin() {
  # shellcheck disable=SC2086 # a word list on purpose
  cargo test --workspace ${AUVPF_TEST_FEATURES:-} --no-run --quiet --message-format=json 2>/dev/null | python3 -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == sys.argv[1] \
            and "auvpf-cli" in m["package_id"] and m.get("executable"):
        print(m["executable"])
' "$1"
}
# The CLI's integration tests are one binary (crates/auvpf-cli/tests/integration.rs).
tests=$(test_bin integration)
[ -x "$tests" ] || { echo "kill-stress: the CLI's test binary was not found" >&2; exit 1; }
start=$SECONDS
# As cargo test runs them: from the package's directory.
cd crates/auvpf-cli
KILLS=$run_kills timeout 60 "$tests" --quiet --exact \
    outputs_trust::random_kills_never_leave_a_mixed_directory --ignored --nocapture
KILLS=$sweep_kills timeout 60 "$tests" --quiet --exact \
    sweep_cli::resume_after_random_kills_gives_identical_files --ignored --nocapture
echo "kill-stress: passed in $((SECONDS - start)) s"
