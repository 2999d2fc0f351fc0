#!/usr/bin/env bash
# Builds the C examples with the system C compiler against libauvpf_c, static and
# shared, and runs them:
#   replay.c  runs Controller 1 over a fresh `auvpf run uncertain --every 1` trace and
#             checks its commands equal the recorded F_u_cmd, F_q_cmd (and the applied
#             F_u, F_q) bit for bit; then the same on the REMUS 100 over
#             `auvpf run remus-tanh --every 1` (100 s), with the propeller and
#             stern-plane commands n_cmd, delta_cmd through the allocation;
#             Both again with the controller made from the run's scenario.toml through
#             the keys interface (auvpf_scenario_from_toml, auvpf_controller_from_scenario);
#   errors.c  checks the statuses and messages a C caller gets for bad input;
#   crates/auvpf-c/examples/fly3d.c  flies the 3-D controllers (SPEC §17) over
#             `auvpf run remus-helix --every 1` (Controller 1 in 3-D) and
#             `remus-lawnmower` with pid-depth-heading (60 s each), made from each run's
#             scenario.toml, and checks every command and signal bit for bit.
# From a fresh clone: `examples/c/run.sh` (it builds what is missing itself). CC selects the compiler (default cc).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
cc="${CC:-cc}"
command -v "$cc" >/dev/null 2>&1 || {
  echo "examples/c/run.sh: no C compiler \`$cc\` (install gcc, or set CC)" >&2
  exit 1
}
# AUVPF_BUILD_DIR: a directory that already holds `auvpf` and libauvpf_c.{a,so} (e.g.
# target/debug after `cargo test --workspace`, as scripts/test-all.sh does); otherwise
# the release build, made here if needed.
if [ -n "${AUVPF_BUILD_DIR:-}" ]; then
  lib="$AUVPF_BUILD_DIR"
else
  lib="${CARGO_TARGET_DIR:-$root/target}/release"
  cargo build --release --quiet -p auvpf-c -p auvpf-cli
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$lib/auvpf" run uncertain --every 1 --set duration=10 --set steady_after=5 --quiet \
  --out "$work/trace"
"$lib/auvpf" run remus-tanh --every 1 --quiet --out "$work/remus" 2>"$work/remus.err" || {
  cat "$work/remus.err" >&2
  exit 1
}

flags=(-std=c99 -O2 -Wall -Wextra -Werror -pedantic -Iinclude)
# The static library needs the system libraries Rust's std uses
# (`cargo rustc -p auvpf-c --release --crate-type staticlib -- --print native-static-libs`).
static_libs=(-lgcc_s -lutil -lrt -lpthread -lm -ldl)
for prog in replay errors; do
  "$cc" "${flags[@]}" "examples/c/$prog.c" "$lib/libauvpf_c.a" "${static_libs[@]}" \
    -o "$work/$prog-static"
  "$cc" "${flags[@]}" "examples/c/$prog.c" -L"$lib" -lauvpf_c -Wl,-rpath,"$lib" -lm \
    -o "$work/$prog-shared"
done

for prog in fly3d; do
  "$cc" "${flags[@]}" "crates/auvpf-c/examples/$prog.c" "$lib/libauvpf_c.a" \
    "${static_libs[@]}" -o "$work/$prog-static"
  "$cc" "${flags[@]}" "crates/auvpf-c/examples/$prog.c" -L"$lib" -lauvpf_c \
    -Wl,-rpath,"$lib" -lm -o "$work/$prog-shared"
done

for variant in static shared; do
  echo "== replay ($variant library)"
  "$work/replay-$variant" uncertain "$work/trace/trajectory.csv"
  "$work/replay-$variant" remus-tanh "$work/remus/trajectory.csv"
done
# The same controllers made from each run's scenario.toml through the keys interface.
echo "== replay, the controller made from the run's scenario.toml"
"$work/replay-static" uncertain "$work/trace/trajectory.csv" "$work/trace/scenario.toml"
"$work/replay-shared" remus-tanh "$work/remus/trajectory.csv" "$work/remus/scenario.toml"
# The comparisons have teeth: a trace whose controller had k1 = 4.999 instead of 5, or
# on the REMUS a stern plane limited to 14.9° instead of 15°, fails.
"$lib/auvpf" run uncertain --every 1 --set duration=0.5 --set steady_after=0 \
  --set controller.k1=4.999 --quiet --out "$work/other"
if "$work/replay-static" uncertain "$work/other/trajectory.csv" 2>"$work/other.err"; then
  echo "examples/c/run.sh: replay accepted a trace of another controller" >&2
  exit 1
fi
echo "== replay refuses a trace made with k1 = 4.999: $(head -c 120 "$work/other.err")…"
"$lib/auvpf" run remus-tanh --every 1 --set duration=5 --set steady_after=0 \
  --set vehicle.actuators.delta_max=0.26005 --quiet --out "$work/other-remus" 2>/dev/null
if "$work/replay-static" remus-tanh "$work/other-remus/trajectory.csv" \
  2>"$work/other-remus.err"; then
  echo "examples/c/run.sh: replay accepted a REMUS trace with another fin limit" >&2
  exit 1
fi
echo "== replay refuses a REMUS trace with a 14.9° fin limit: $(head -c 120 "$work/other-remus.err")…"
# The 3-D controllers (SPEC §17): Controller 1 on the helix, pid-depth-heading on the
# lawnmower in its cross current, 60 s each.
"$lib/auvpf" run remus-helix --every 1 --set duration=60 --set steady_after=30 --quiet \
  --out "$work/helix"
"$lib/auvpf" run remus-lawnmower --every 1 --set duration=60 --set steady_after=30 \
  --set controller.kind=pid-depth-heading --quiet --out "$work/mower"
echo "== fly3d (static, then shared library)"
"$work/fly3d-static" "$work/helix/trajectory.csv" "$work/helix/scenario.toml"
"$work/fly3d-shared" "$work/mower/trajectory.csv" "$work/mower/scenario.toml"
# With teeth: a helix trace of a controller whose yaw gain k6 is 0.777 is refused.
"$lib/auvpf" run remus-helix --every 1 --set duration=5 --set steady_after=0 \
  --set controller.horizontal.k6=0.777 --quiet --out "$work/helix-k6"
if "$work/fly3d-static" "$work/helix-k6/trajectory.csv" "$work/helix/scenario.toml" \
  2>"$work/helix-k6.err"; then
  echo "examples/c/run.sh: fly3d accepted a helix trace of another yaw gain" >&2
  exit 1
fi
echo "== fly3d refuses a helix trace made with k6 = 0.777: $(head -c 120 "$work/helix-k6.err")…"
echo "== errors (static library)"
"$work/errors-static"
echo "== errors (shared library)"
"$work/errors-shared" >/dev/null && echo "errors-shared: same checks passed"
