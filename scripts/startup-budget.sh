#!/usr/bin/env bash
# The fixed cost of one `auvpf run` by phase (issue 31, item 1: "one 150-s run ≤ 1.35× the
# floor"): whole processes of a run that simulates almost nothing (`--set duration=0.01`,
# 2 samples), timed in alternating rounds, CPU time (user + sys from wait4), wall time and
# minor page faults, medians and quartiles of ROUNDS rounds (default 21):
#   scripts/startup-budget.sh [OLD_BIN]
#   1. `auvpf --version`: process start, dynamic linking and relocation, clap, exit;
#   2. `floor simulate 1 duration=0.01` (crates/auvpf-sim/examples/floor.rs): start of a
#      3 MB binary, loading and checking `uncertain`, one run::simulate, no files;
#   3. `auvpf run uncertain … --out` a directory on tmpfs (/dev/shm, where fsync is
#      free): the CLI's own work (arguments, the run directory's files, hashes);
#   4. the same into a directory beside this script's temporary one on the work tree's
#      file system (ext4 here): its file creation, fsyncs and renames;
#   5. with OLD_BIN (another build's `auvpf`), 4. for that binary, alternating with the tree's.
# Every output directory is removed before each run (a fresh directory, as perf-vs.sh does).
# The machine is shared: only differences within one call mean anything.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${ROUNDS:-21}
OLD_BIN=${1:-}
cargo build --release --quiet -p auvpf-cli
cargo build --release --quiet -p auvpf-sim --example floor
DISK=$(mktemp -d -p "$PWD/target")
SHM=$(mktemp -d -p /dev/shm 2>/dev/null || mktemp -d)
trap 'rm -rf "$DISK" "$SHM"' EXIT
python3 - "$ROUNDS" "$DISK" "$SHM" "$OLD_BIN" <<'PY'
import os, shutil, statistics, subprocess, sys, time
rounds, disk, shm, old = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
new, floor = "target/release/auvpf", "target/release/examples/floor"
run = ["run", "uncertain", "--set", "duration=0.01", "--every", "100000", "-q", "--out"]
rows = [
    ("`auvpf --version`", [new, "--version"], None),
    ("`floor simulate 1 duration=0.01`", [floor, "simulate", "1", "duration=0.01"], None),
    ("`auvpf run …` into tmpfs", [new, *run, f"{shm}/o"], f"{shm}/o"),
    ("`auvpf run …` into the work tree's file system", [new, *run, f"{disk}/o"], f"{disk}/o"),
]
if old:
    rows.append((f"`{old} run …` into the work tree's file system",
                 [old, *run, f"{disk}/old"], f"{disk}/old"))
def once(cmd, out):
    if out:
        shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"failed (status {status}): {' '.join(cmd)}")
    return ru.ru_utime + ru.ru_stime, wall, ru.ru_minflt
for _, cmd, out in rows:  # warm-up
    once(cmd, out)
res = [[] for _ in rows]
for _ in range(rounds):
    for i, (_, cmd, out) in enumerate(rows):
        res[i].append(once(cmd, out))
print(f"load average {os.getloadavg()[0]:.2f}; {rounds} alternating rounds; medians (quartiles)")
print()
print("| process | CPU ms | wall ms | minor faults |")
print("|---|---:|---:|---:|")
for (name, _, _), r in zip(rows, res):
    cpu = [x[0] * 1e3 for x in r]
    q = statistics.quantiles(cpu, n=4)
    print(f"| {name} | {statistics.median(cpu):.2f} ({q[0]:.2f}–{q[2]:.2f}) | "
          f"{statistics.median(x[1] * 1e3 for x in r):.1f} | "
          f"{statistics.median(x[2] for x in r):.0f} |")
print()
print(f"load average {os.getloadavg()[0]:.2f} at the end")
PY
