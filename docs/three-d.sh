#!/usr/bin/env bash
# The README's "3-D: a 6-DOF REMUS 100" numbers, from the tests that measure them and the
# benchmark: writes docs/study-3d.md. Usage: docs/three-d.sh (from the repository root;
# about 3 minutes on 2 cores, most of it the Python reference and the benchmark).
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/study-3d.md
tests=$(mktemp)
trap 'rm -f "$tests"' EXIT
cargo test --release -q -p auvpf-core --lib level_trim_at_1_5 -- --nocapture >"$tests" 2>&1
cargo test --release -q -p auvpf-sim --test integration -- --nocapture --test-threads 1 \
  six_dof_plant:: remus6dof_reference:: three_d_closed_loop:: >>"$tests" 2>&1
bench=$(cargo bench -q -p auvpf-sim --bench six_dof 2>&1 | grep -E 'time:|alternating')
{
  echo "# 3-D: the measured numbers (\`docs/three-d.sh\`)"
  echo
  echo "Machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "load average $(cut -d' ' -f1-3 /proc/loadavg) when the benchmark ran; $(rustc --version)."
  echo
  echo '```'
  # cargo prints a test's own lines right after its `test name ... `: take them from there.
  grep -oE '(level trim|\[[a-z-]+( [a-z-]+)*\] worst|unstable|turning circle|Controller 1 on|ω1 =|pid-depth-heading|remus-tanh, 3-D|lawnmower, cross|MSS waypoints).*' "$tests" \
    | sed -E 's/, end: State3d \{[^}]*\}//'
  echo "$bench"
  echo '```'
} >"$out"
echo "wrote $out"
