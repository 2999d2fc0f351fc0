#!/usr/bin/env bash
# The embedded build of issue 15, for the Cortex-M4F (thumbv7em-none-eabihf):
#  1. installs the Rust target if it is missing (fails loudly if it cannot);
#  2. builds and lints auvpf-core for the target (with and without `serde`);
#  3. builds crates/auvpf-probe (no_std, no_main, LTO, panic = "abort"), which runs
#     Controller 1 on the tanh path alone and fed by the navigator (SPEC §15), and
#     checks its text against the 48 KiB budget (32 KiB until the measurement contract
#     of issue 20 added 4.5 KiB, 40 KiB until issue 23 linked the navigator) and its
#     RAM (data + bss + the measured stack) against 64 KiB, a small M4F part's SRAM;
#  4. with --run: runs the probe under QEMU (mps2-an386, a Cortex-M4 with FPU) with
#     semihosting, requires the target's commands (and the navigated run's commands
#     and estimates) to hash to the host's bit for bit, and prints the per-step cost of
#     the controller and of the navigator (instructions, from QEMU's -icount) and the
#     stack depth;
#  5. with --m7 (also): the same on a Cortex-M7 (mps2-an500), whose FPU is double
#     precision: same target triple, built with -C target-cpu=cortex-m7.
#  6. the 3-D probe (feature `three-d`, issue 25 item 6): Controller 1 in 3-D on
#     remus-helix's helix, closed with the core's 6-DOF REMUS 100, its own ELF sized
#     against 64 KiB of text (the vertical build above keeps its 48 KiB); with --run,
#     under QEMU mps2-an386 its commands must hash to the host's and it prints its
#     instructions per step.
# Never skips: a missing target, tool or emulator is an error, named as such.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
target=thumbv7em-none-eabihf
budget=49152
budget_3d=65536
ram_budget=65536
run=false
m7=false
for arg in "$@"; do
  case "$arg" in
    --run) run=true ;;
    --m7) run=true; m7=true ;;
    *) echo "usage: $0 [--run] [--m7]" >&2; exit 2 ;;
  esac
done
die() { echo "embedded-build: FAILED: $*" >&2; exit 1; }
step() { echo "== embedded-build: $*"; }

command -v rustup >/dev/null 2>&1 || die "rustup is not installed: cannot add the $target target, so NO embedded build ran"
if ! rustup target list --installed | grep -qx "$target"; then
  step "installing the Rust target $target"
  rustup target add "$target" || die "\`rustup target add $target\` failed, so NO embedded build ran"
fi
command -v python3 >/dev/null 2>&1 || die "python3 is needed to read the ELF section sizes"

step "auvpf-core for $target"
cargo build --quiet --release -p auvpf-core --target "$target"
cargo build --quiet --release -p auvpf-core --features serde --target "$target"
cargo clippy --quiet -p auvpf-core --features serde --target "$target" -- -D warnings

probe=crates/auvpf-probe
# The probe has its own Cargo.lock; it must pin the libm the workspace's simulator uses,
# or the probe would not run the simulator's math.
lock_version() { awk -v n="\"$2\"" '$1 == "name" && $3 == n { getline; print $3 }' "$1"; }
[ "$(lock_version Cargo.lock libm)" = "$(lock_version "$probe/Cargo.lock" libm)" ] \
  || die "libm differs between Cargo.lock ($(lock_version Cargo.lock libm)) and $probe/Cargo.lock ($(lock_version "$probe/Cargo.lock" libm)); run \`cargo update -p libm --precise VERSION --manifest-path $probe/Cargo.toml\`"
out="${CARGO_TARGET_DIR:-$root/target}/probe"
elf="$out/$target/release/auvpf-probe"
mkdir -p "$out"
step "auvpf-probe: fmt, clippy (target and host)"
cargo fmt --manifest-path "$probe/Cargo.toml" -- --check
cargo clippy --quiet --locked --manifest-path "$probe/Cargo.toml" --target-dir "$out" \
  --target "$target" --features semihosting -- -D warnings
cargo clippy --quiet --locked --manifest-path "$probe/Cargo.toml" --target-dir "$out" \
  --target "$target" -- -D warnings
cargo clippy --quiet --locked --manifest-path "$probe/Cargo.toml" --target-dir "$out" \
  -- -D warnings
for features in three-d three-d,semihosting; do
  cargo clippy --quiet --locked --manifest-path "$probe/Cargo.toml" --target-dir "$out" \
    --target "$target" --features "$features" -- -D warnings
done
cargo clippy --quiet --locked --manifest-path "$probe/Cargo.toml" --target-dir "$out" \
  --features three-d -- -D warnings

step "auvpf-probe for $target (LTO, panic = abort, opt-level z): size"
cargo build --quiet --locked --release --manifest-path "$probe/Cargo.toml" \
  --target-dir "$out" --target "$target"
cp "$elf" "$out/auvpf-probe.elf"
python3 "$probe/elf_size.py" "$out/auvpf-probe.elf" --budget-text "$budget" \
  || die "the probe's text exceeds the $budget-byte budget"

step "auvpf-probe --features three-d for $target (Controller 1 in 3-D): size"
cargo build --quiet --locked --release --manifest-path "$probe/Cargo.toml" \
  --target-dir "$out" --target "$target" --features three-d
cp "$elf" "$out/auvpf-probe-3d.elf"
python3 "$probe/elf_size.py" "$out/auvpf-probe-3d.elf" --budget-text "$budget_3d" \
  || die "the 3-D probe's text exceeds the $budget_3d-byte budget"

if ! $run; then
  echo "embedded-build: built and sized; run with --run to execute the probe under QEMU"
  exit 0
fi

command -v qemu-system-arm >/dev/null 2>&1 \
  || die "qemu-system-arm is not installed (Debian: apt-get install qemu-system-arm), so the probe did NOT run"
step "the probe's workload on the host"
host_line="$(cargo run --quiet --locked --release --manifest-path "$probe/Cargo.toml" --target-dir "$out")"
echo "$host_line"
step "auvpf-probe with semihosting under QEMU mps2-an386 (Cortex-M4F)"
cargo build --quiet --locked --release --manifest-path "$probe/Cargo.toml" \
  --target-dir "$out" --target "$target" --features semihosting
cp "$elf" "$out/auvpf-probe-semihosting.elf"
# Runs ELF on QEMU machine $2 and requires the host's hash line. -icount shift=0: every
# instruction advances virtual time by 1 ns, so the SysTick timings the probe takes
# count instructions (it calibrates them against a loop of known length).
run_qemu() {
  local elf="$1" machine="$2" what="$3" host_line="${4:-$host_line}" qemu_out target_line
  qemu_out="$(timeout 300 qemu-system-arm -machine "$machine" -nographic -monitor none \
    -serial none -semihosting-config enable=on,target=native \
    -icount shift=0,align=off,sleep=off -kernel "$elf")" \
    || die "the probe failed under QEMU $machine (exit $?): $qemu_out"
  echo "$qemu_out"
  target_line="$(grep 'hash' <<<"$qemu_out" || true)"
  [ "$target_line" = "$host_line" ] \
    || die "the $what's commands differ from the host's:
  host:   $host_line
  target: $target_line"
  echo "embedded-build: the $what computes the host's commands bit for bit"
  # RAM: static data and bss of the ELF, plus the stack the run used.
  local stack ram
  stack="$(sed -n 's/^auvpf-probe: stack used \([0-9]*\) B.*/\1/p' <<<"$qemu_out")"
  [ -n "$stack" ] || die "the $what did not report its stack depth"
  ram=$(( $(python3 "$probe/elf_size.py" "$elf" | awk '{print $7 + $10}') + stack ))
  [ "$ram" -le "$ram_budget" ] \
    || die "the $what needs $ram B of RAM (data + bss + stack), above the $ram_budget-byte budget"
  echo "embedded-build: the $what needs $ram B of RAM (data + bss + $stack B of stack), within $ram_budget B"
}
run_qemu "$out/auvpf-probe-semihosting.elf" mps2-an386 "Cortex-M4F (soft-float f64)"

step "the 3-D probe's workload on the host"
host_line_3d="$(cargo run --quiet --locked --release --manifest-path "$probe/Cargo.toml" \
  --target-dir "$out" --features three-d)"
echo "$host_line_3d"
step "auvpf-probe --features three-d with semihosting under QEMU mps2-an386 (Cortex-M4F)"
cargo build --quiet --locked --release --manifest-path "$probe/Cargo.toml" \
  --target-dir "$out" --target "$target" --features three-d,semihosting
cp "$elf" "$out/auvpf-probe-3d-semihosting.elf"
run_qemu "$out/auvpf-probe-3d-semihosting.elf" mps2-an386 "Cortex-M4F 3-D probe" "$host_line_3d"

if $m7; then
  step "auvpf-probe with semihosting under QEMU mps2-an500 (Cortex-M7, double-precision FPU)"
  RUSTFLAGS="-C target-cpu=cortex-m7" cargo build --quiet --locked --release \
    --manifest-path "$probe/Cargo.toml" --target-dir "$out/m7" --target "$target" \
    --features semihosting
  cp "$out/m7/$target/release/auvpf-probe" "$out/auvpf-probe-m7-semihosting.elf"
  RUSTFLAGS="-C target-cpu=cortex-m7" cargo build --quiet --locked --release \
    --manifest-path "$probe/Cargo.toml" --target-dir "$out/m7" --target "$target"
  python3 "$probe/elf_size.py" "$out/m7/$target/release/auvpf-probe"
  run_qemu "$out/auvpf-probe-m7-semihosting.elf" mps2-an500 "Cortex-M7 (hardware f64)"
fi
