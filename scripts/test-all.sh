#!/usr/bin/env bash
# Every test and check, Rust, Python, C and embedded, in one command: the README's test
# command, and what .ci/run calls after installing the tools.
#   1. style: cargo fmt --check, clippy -D warnings, rustdoc -D warnings (workspace and
#      the Python extension's own workspace);
#   2. `cargo build --workspace --profile test --lib --bins --tests --examples` (with the
#      CLI's `ros2` feature: `auvpf ros2` and `auvpf sim-serve`), then cargo test
#      --workspace, which finds everything built: the build also links what cargo test
#      alone does not (libauvpf_c.{a,so}), so the `auvpf` binary and the C library that
#      steps 3-6 use are the tests' own, at the test profile's opt-level 2, and nothing
#      is compiled twice (the targets cargo test builds, so the same features; the
#      benchmarks, which it does not run, are only type-checked, by clippy);
#   3. the C examples against libauvpf_c (examples/c/run.sh);
#   4. the embedded build for the Cortex-M4F and its run under QEMU
#      (scripts/embedded-build.sh --run);
#   5. the output-integrity stress test, the bounded-memory sweep (10^3-10^5 runs), the Parquet check with
#      pandas and polars, the FMI co-simulation check with FMPy and a C importer, the
#      ROS 2 node against Cyclone DDS, and a real single-node Slurm (scripts/{kill-stress,
#      sweep-memory,parquet-python-check,fmu-check,ros2-check,slurm-local-test}.sh);
#   6. the Python package: a fresh venv, `pip install ./python`, pytest python/tests;
#   7. the browser playground: scripts/build-web.sh (wasm32), then crates/auvpf-web's
#      clippy, rustdoc and tests: natively, and the page in headless Chromium.
# Any failing step stops the script with a non-zero exit. A step whose tool is missing
# (a C compiler, QEMU, root for Slurm) fails under CI=true; elsewhere it is skipped with
# a SKIPPED line and counted in the last line, so a skip is never silent. The tests of
# step 2 follow the same policy (auvpf_testkit::require_tool!): their `SKIPPED: ...`
# lines are counted in the last line too.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
T0=$SECONDS
SKIPPED=()
step() { printf '\n==> %s  [%d s]\n' "$*" "$((SECONDS - T0))"; }
# have WHAT HINT COMMAND...: true when COMMAND succeeds; otherwise fails under CI=true,
# or records a skip.
have() {
  local what=$1 hint=$2
  shift 2
  if "$@" >/dev/null 2>&1; then return 0; fi
  if [ "${CI:-}" = true ]; then
    echo "error: $what needs $hint (CI=true: a missing tool is a failure)" >&2
    exit 1
  fi
  echo "SKIPPED: $what (needs $hint)" >&2
  SKIPPED+=("$what")
  return 1
}

step "style: cargo fmt, clippy, rustdoc"
cargo fmt --all -- --check
cargo fmt --manifest-path crates/auvpf-py/Cargo.toml -- --check
cargo fmt --manifest-path crates/auvpf-web/Cargo.toml -- --check
# The CLI's `ros2` feature (auvpf ros2, auvpf sim-serve) is on for every step below.
FEATURES=(--features auvpf-cli/ros2)
# The scripts that find cargo test's binaries ask for the same features (kill-stress.sh).
export AUVPF_TEST_FEATURES="${FEATURES[*]}"
cargo clippy --workspace --all-targets "${FEATURES[@]}" --quiet -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace "${FEATURES[@]}" --no-deps --quiet

step "cargo test --workspace: the build"
cargo build --workspace --profile test --lib --bins --tests --examples "${FEATURES[@]}" --quiet
step "cargo test --workspace: the tests"
TEST_LOG=$(mktemp)
trap 'rm -f "$TEST_LOG"' EXIT
cargo test --workspace "${FEATURES[@]}" 2>&1 | tee "$TEST_LOG"
# A test whose tool is missing passes with a `SKIPPED: <what> (needs <tool>)` line on
# its stderr (auvpf_testkit::tool): count each here, so the last line says so.
while IFS= read -r line; do
  SKIPPED+=("test ${line#SKIPPED: }")
done < <(grep -a '^SKIPPED: ' "$TEST_LOG" || true)
# The core alone has no feature on (`inertial` came from auvpf-sim above): it refuses `navigation.prediction = "inertial"` by name.
AUVPF_EXPECT_INERTIAL=0 cargo test -p auvpf-core --test inertial_feature

TARGET_DIR=$(cargo metadata --format-version 1 --no-deps --offline \
  | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
# The CLI binary and the C library that cargo test just built: the reference of the
# bit-for-bit tests and the tool of the scripts below.
export AUVPF_BUILD_DIR="$TARGET_DIR/debug"
export AUVPF_BIN="$AUVPF_BUILD_DIR/auvpf"
for built in "$AUVPF_BIN" "$AUVPF_BUILD_DIR/libauvpf_c.a" "$AUVPF_BUILD_DIR/libauvpf_c.so" \
  "$AUVPF_BUILD_DIR/libauvpf_fmi.so" "$AUVPF_BUILD_DIR/auvpf-fmu"; do
  if [ ! -e "$built" ]; then
    echo "error: $built was not built by cargo build --workspace --profile test" >&2
    exit 1
  fi
done

step "C examples (examples/c/run.sh)"
if have "the C examples" "a C compiler (apt-get install gcc)" command -v "${CC:-cc}"; then
  examples/c/run.sh
fi

step "embedded build (scripts/embedded-build.sh --run)"
if have "the embedded build" "rustup and qemu-system-arm (apt-get install qemu-system-arm)" \
  command -v qemu-system-arm; then
  scripts/embedded-build.sh --run
fi

step "outputs under kill -9 (scripts/kill-stress.sh)"
scripts/kill-stress.sh

# 10^3 to 10^5 runs here (a linear growth would show 100x); the benchmark's 10^6 runs take
# two more minutes on 2 cores (`scripts/sweep-memory.sh`, numbers in the README).
step "sweep memory against the run count (scripts/sweep-memory.sh 1000 10000 100000)"
scripts/sweep-memory.sh 1000 10000 100000

step "runs.parquet read by pandas and polars (scripts/parquet-python-check.sh)"
scripts/parquet-python-check.sh

# The FMUs of the library and generator the workspace build made (AUVPF_BUILD_DIR).
step "FMI co-simulation: fmpy validate, an FMPy and a C master (scripts/fmu-check.sh)"
if have "the FMI check" "python3-venv, a C compiler and zip (apt-get install python3-venv gcc zip)" \
  sh -c 'python3 -c "import ensurepip, venv" && command -v "${CC:-cc}" && command -v zip'; then
  scripts/fmu-check.sh
fi

# The node against Cyclone DDS (its Python binding, pip-installed into a venv of its own).
step "ROS 2 node against Cyclone DDS (scripts/ros2-check.sh)"
if have "the ROS 2 check" "python3-venv (apt-get install python3-venv)" \
  python3 -c "import ensurepip, venv"; then
  scripts/ros2-check.sh
fi

step "a real single-node Slurm (scripts/slurm-local-test.sh)"
# The script installs slurm-wlm and munge itself when they are missing (as the README
# says): it needs root, and apt-get unless they are installed already.
if have "the Slurm test" "root, and apt-get or Debian's slurm-wlm and munge" \
  sh -c '[ "$(id -u)" = 0 ] && { command -v apt-get || { command -v slurmctld && command -v munged; }; }'; then
  scripts/slurm-local-test.sh
fi

# The extension's own workspace (pyo3 must not be linked by cargo test --workspace).
step "Python extension: clippy, rustdoc"
CARGO_TARGET_DIR="$TARGET_DIR" cargo clippy --manifest-path crates/auvpf-py/Cargo.toml \
  --all-targets --quiet -- -D warnings
CARGO_TARGET_DIR="$TARGET_DIR" RUSTDOCFLAGS="-D warnings" \
  cargo doc --manifest-path crates/auvpf-py/Cargo.toml --no-deps --quiet

VENV="$TARGET_DIR/py-venv"
step "fresh virtual environment in $VENV"
rm -rf "$VENV"
python3 -m venv "$VENV"
# shellcheck disable=SC1091
. "$VENV/bin/activate"
python -m pip install --quiet --disable-pip-version-check maturin pytest numpy pandas mypy gymnasium

step "pip install ./python"
# Shares the workspace's target directory, so dependencies already compiled are reused.
CARGO_TARGET_DIR="$TARGET_DIR" python -m pip install --quiet --disable-pip-version-check ./python

step "pytest python/tests"
cd "$ROOT"
python -m pytest python/tests

# Its own workspace too (auvpf-sim's `portable-math` must not reach the CLI's build).
step "browser playground: scripts/build-web.sh, clippy, rustdoc, tests (native and Chromium)"
cd "$ROOT"
WEB=(--manifest-path crates/auvpf-web/Cargo.toml)
if have "the browser playground's build" \
  "the wasm32 target (rustup target add wasm32-unknown-unknown)" \
  sh -c 'rustup target list --installed | grep -qx wasm32-unknown-unknown'; then
  T_WASM=$SECONDS
  CARGO_TARGET_DIR="$TARGET_DIR" scripts/build-web.sh
  echo "built the page in $((SECONDS - T_WASM)) s"
else
  # Never test a page left over from an older build.
  export AUVPF_WEB_DIST="$TARGET_DIR/no-web-dist"
fi
have "the playground in a browser" "chromium and chromium-driver (apt-get install chromium chromium-driver)" \
  sh -c 'command -v chromium && command -v chromedriver' || true
CARGO_TARGET_DIR="$TARGET_DIR" cargo clippy "${WEB[@]}" --all-targets --quiet -- -D warnings
CARGO_TARGET_DIR="$TARGET_DIR" RUSTDOCFLAGS="-D warnings" cargo doc "${WEB[@]}" --no-deps --quiet
CARGO_TARGET_DIR="$TARGET_DIR" cargo test "${WEB[@]}"

if [ ${#SKIPPED[@]} -gt 0 ]; then
  step "all tests passed, but ${#SKIPPED[@]} step(s) SKIPPED: ${SKIPPED[*]}"
else
  step "all tests passed"
fi
