#!/usr/bin/env bash
# Whole-process speed of the work tree against an older commit and against the
# hand-fused floor (issue 31), independent of CI and of any benchmark harness:
#   scripts/perf-vs.sh [OLD_COMMIT]            (default 4e58f1b, the last commit before
#                                               the serde refactor and Part II)
# 1. builds OLD_COMMIT's `auvpf` in release (a git worktree and its own target directory
#    in a temporary directory, both deleted afterwards; OLD_BIN=path skips the build and
#    uses that binary, KEEP_OLD_BIN=dir keeps the built binary there for the next call),
#    and the work tree's `auvpf` and `floor` example (crates/auvpf-sim/examples/floor.rs);
# 2. times whole processes in alternating pairs (A B A B …, one warm-up pair), PAIRS
#    pairs (default 9): CPU time (user + sys) from wait4, and wall time for the sweep;
#    prints the median of each and the median and quartiles of the per-pair ratios:
#    - `auvpf run uncertain --set duration=1500` (1.5·10⁶ samples, Part II off), tree
#      against OLD, against the floor's `fused 10` (10 × 150 001 samples, one process) and
#      against the floor's `fused 1 duration=1500` (the same 1.5·10⁶ samples: like for
#      like), and the floor's `simulate 1 duration=1500` against that;
#    - a single 150-s `auvpf run uncertain`, tree against OLD, and against the floor's
#      `fused 1`; the floor's `simulate 1` (the same run through `run::simulate`, no CLI,
#      no files) against `fused 1`, and amortised, `simulate 10` against `fused 10`;
#    - a 32-run `uncertain` sweep on 2 threads, tree against OLD (CPU and wall time);
#    - per scenario kind, ns of CPU time per closed-loop sample of a whole process and
#      runs/s of a sweep of 16 runs of the scenario as it is on 1 and 2 threads (`uncertain` paper, `remus-tanh`
#      REMUS 100, `ocean` at sea, `remus-helix` 3-D when the tree has it), and for each
#      kind the amortised ratio to its floor (the paper vehicle, REMUS 100 and the sea
#      hand-fused; 3-D a flat loop around the core's controller step).
# States the CPU model and the load average before and after. The machine is shared:
# only ratios measured within one call mean anything, never compare two calls' times.
set -euo pipefail
cd "$(dirname "$0")/.."
OLD=${1:-4e58f1b}
PAIRS=${PAIRS:-9}
WORK=$(mktemp -d)
cleanup() {
  if [ -d "$WORK/src" ]; then git worktree remove --force "$WORK/src" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
if [ -z "${OLD_BIN:-}" ]; then
  git worktree add --detach --quiet "$WORK/src" "$OLD"
  (cd "$WORK/src" && CARGO_TARGET_DIR="$WORK/target" cargo build --release --quiet -p auvpf-cli)
  OLD_BIN="$WORK/target/release/auvpf"
  if [ -n "${KEEP_OLD_BIN:-}" ]; then
    mkdir -p "$KEEP_OLD_BIN" && cp "$OLD_BIN" "$KEEP_OLD_BIN/auvpf" && OLD_BIN="$KEEP_OLD_BIN/auvpf"
  fi
  git worktree remove --force "$WORK/src"
  cp "$OLD_BIN" "$WORK/old-auvpf" && rm -rf "$WORK/target" && OLD_BIN="$WORK/old-auvpf"
fi
cargo build --release --quiet -p auvpf-cli
cargo build --release --quiet -p auvpf-sim --example floor
NEW_BIN=target/release/auvpf FLOOR=target/release/examples/floor
python3 - "$PAIRS" "$WORK" "$OLD" "$OLD_BIN" "$NEW_BIN" "$FLOOR" <<'PY'
import os, platform, shutil, statistics, subprocess, sys, time
pairs, work, old, old_bin, new_bin, floor = int(sys.argv[1]), *sys.argv[2:]

def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"

def timed(cmd):
    """(CPU seconds, wall seconds) of one whole process, which must succeed."""
    for a in cmd:
        if a.startswith(work + "/out"):
            shutil.rmtree(a, ignore_errors=True)
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"failed (status {status}): {' '.join(cmd)}")
    return usage.ru_utime + usage.ru_stime, wall

def alternate(a, b):
    """(CPU, wall) times of `pairs` alternating runs of a and b, after one warm-up pair."""
    timed(a), timed(b)
    ta, tb = [], []
    for _ in range(pairs):
        ta.append(timed(a))
        tb.append(timed(b))
    return ta, tb

def pair(name, a, b, wall=False):
    """Alternating pairs of a and b (one warm-up pair): medians and per-pair ratios a/b."""
    ta, tb = alternate(a, b)
    for i, what in ((0, "CPU"), (1, "wall")) if wall else ((0, "CPU"),):
        r = [x[i] / y[i] for x, y in zip(ta, tb)]
        q = statistics.quantiles(r, n=4) if len(r) > 1 else [r[0], r[0], r[0]]
        print(f"| {name} ({what}) | {statistics.median(x[i] for x in ta) * 1e3:.1f} ms | "
              f"{statistics.median(x[i] for x in tb) * 1e3:.1f} ms | "
              f"**{statistics.median(r):.3f}** ({q[0]:.3f}–{q[2]:.3f}) |")
    return ta, tb

def out(tag):
    return f"{work}/out-{tag}"

def run(bin_, scenario, tag, *extra):
    return [bin_, "run", scenario, *extra, "--every", "100000", "-q", "--out", out(tag)]

M11 = ["--vary", "plant.scale.m11=uniform:0.7:1.3"]
def sweep(bin_, scenario, runs, threads, tag, vary=M11):
    return [bin_, "sweep", scenario, "--runs", str(runs), *vary, "--seed", "2",
            "-j", str(threads), "-q", "--out", out(tag)]

print(f"CPU: {cpu_model()}, {os.cpu_count()} logical CPUs; load average "
      f"{os.getloadavg()[0]:.2f} at the start; {pairs} alternating pairs per row; "
      f"A/B is the median of the per-pair ratios (quartiles)")
print()
print(f"| A against B | A | B | A/B |")
print(f"|---|---:|---:|---:|")
long = ["--set", "duration=1500"]
pair(f"`run uncertain --set duration=1500`: tree / {old}",
     run(new_bin, "uncertain", "n", *long), run(old_bin, "uncertain", "o", *long))
pair("`run uncertain --set duration=1500`: tree / floor (`fused 10`)",
     run(new_bin, "uncertain", "n", *long), [floor, "fused", "10"])
# The same samples on both sides: a 1500-s run spends most of its time on the converged
# straight path, where the floor's transcendentals are cheaper per sample (tanh of a large
# argument skips expm1) than over `fused 10`'s ten 150-s transients, so the row above
# understates the frame's share; these two compare like with like.
pair("`run uncertain --set duration=1500`: tree / floor (`fused 1 duration=1500`)",
     run(new_bin, "uncertain", "n", *long), [floor, "fused", "1", "duration=1500"])
pair("amortised, like for like: `simulate 1 duration=1500` / `fused 1 duration=1500`",
     [floor, "simulate", "1", "duration=1500"], [floor, "fused", "1", "duration=1500"])
pair(f"`run uncertain` (150 s): tree / {old}",
     run(new_bin, "uncertain", "n"), run(old_bin, "uncertain", "o"))
pair("`run uncertain` (150 s): tree / floor (`fused 1`)",
     run(new_bin, "uncertain", "n"), [floor, "fused", "1"])
pair("one `run::simulate` / floor (`simulate 1` / `fused 1`)",
     [floor, "simulate", "1"], [floor, "fused", "1"])
pair("amortised: `simulate 10` / `fused 10`",
     [floor, "simulate", "10"], [floor, "fused", "10"])
pair(f"32-run `uncertain` sweep, 2 threads: tree / {old}",
     sweep(new_bin, "uncertain", 32, 2, "n"), sweep(old_bin, "uncertain", 32, 2, "o"), wall=True)
print()

# Per scenario kind: the tree alone (medians of PAIRS runs each, alternating kinds).
kinds = [("paper", "uncertain"), ("REMUS 100", "remus-tanh"), ("at sea", "ocean"),
         ("3-D", "remus-helix")]
have = subprocess.run([new_bin, "scenarios"], capture_output=True, text=True).stdout.split()
kinds = [(k, s) for k, s in kinds if s in have]
def samples(scenario):
    shutil.rmtree(out("probe"), ignore_errors=True)
    subprocess.run(run(new_bin, scenario, "probe"), check=False,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    import tomllib
    sc = tomllib.load(open(f"{out('probe')}/scenario.toml", "rb"))
    return round(sc["duration"] / sc["sample_time"]) + 1, sc["duration"]
# The kinds with a hand-fused floor (examples/floor.rs): the frame's cost amortised,
# `simulate 10` against `fused 10` of the same scenario in one binary, paired.
# The 3-D floor steps the core's controller itself (fused_3d.rs): its ratio is the
# simulator's frame only. The sea's (fused_ocean.rs) is Controller 1 by hand, as the
# paper vehicle's, with the current, waves, sensors and force lags of `ocean`.
floors = {"uncertain": ("simulate", "fused"), "remus-tanh": ("simulate-remus", "fused-remus"),
          "remus-helix": ("simulate-helix", "fused-helix"),
          "ocean": ("simulate-ocean", "fused-ocean")}
def floor_ratio(scenario):
    if scenario not in floors:
        return "no floor"
    sim, fused = floors[scenario]
    ta, tb = alternate([floor, sim, "10"], [floor, fused, "10"])
    r = [x[0] / y[0] for x, y in zip(ta, tb)]
    q = statistics.quantiles(r, n=4)
    return f"{statistics.median(r):.3f} ({q[0]:.3f}–{q[2]:.3f})"
print("| scenario kind | scenario | samples | ns per sample (whole process, CPU) | "
      "runs/s, 16-run sweep, 1 thread | runs/s, 2 threads | 2 threads / 1 | "
      "to the floor, amortised (`simulate 10` / `fused 10`) |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for kind, s in kinds:
    n, duration = samples(s)
    same = ["--vary", f"duration=list:{duration}"]  # 16 runs of the scenario as it is
    one = [timed(run(new_bin, s, "k"))[0] for _ in range(pairs)]
    j1, j2 = [], []
    for _ in range(max(3, pairs // 3)):
        j1.append(timed(sweep(new_bin, s, 16, 1, "s1", same))[1])
        j2.append(timed(sweep(new_bin, s, 16, 2, "s2", same))[1])
    r1, r2 = 16 / statistics.median(j1), 16 / statistics.median(j2)
    print(f"| {kind} | `{s}` | {n} | {statistics.median(one) / n * 1e9:.0f} | "
          f"{r1:.1f} | {r2:.1f} | {r2 / r1:.2f} | {floor_ratio(s)} |")
print()
print(f"load average {os.getloadavg()[0]:.2f} at the end")
PY
