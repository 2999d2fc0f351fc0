#!/usr/bin/env bash
# Runs/s of `auvpf sweep --lanes N` (issue 31 item 3, runs stepped together in SIMD lanes)
# against the scalar sweep (--lanes 1), whole processes in alternating pairs (A B A B …,
# one warm-up pair), PAIRS pairs (default 7): CPU time (user + sys, from wait4) and wall
# time, the medians of each and the median and quartiles of the per-pair ratios.
#   scripts/sweep-lanes.sh [BIN]     (BIN: default target/release/auvpf; build it with
#                                     cargo build --release -p auvpf-cli)
# Rows: 32-run `uncertain` and `case2` sweeps (plant.scale.m33 uniform 0.7–1.3; case2 also
# a new noise seed per run), 4 and 8 lanes, on 1 and 2 threads. Checks that every lane
# count writes the scalar sweep's runs.csv byte for byte. States the CPU and the load
# average: the machine is shared, so only the ratios within one call mean anything.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-target/release/auvpf}
[ -x "$BIN" ] || { echo "no binary at $BIN (cargo build --release -p auvpf-cli)" >&2; exit 2; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
BIN="$BIN" WORK="$WORK" PAIRS="${PAIRS:-7}" python3 - <<'EOF'
import filecmp, os, shutil, statistics, subprocess, sys, time

bin_, work, pairs = os.environ["BIN"], os.environ["WORK"], int(os.environ["PAIRS"])

def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"

def timed(cmd):
    """(CPU seconds, wall seconds) of one whole process, which must succeed."""
    shutil.rmtree(cmd[-1], ignore_errors=True)
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"failed (status {status}): {' '.join(cmd)}")
    return usage.ru_utime + usage.ru_stime, wall

RUNS = 32
VARY = {
    "uncertain": ["--vary", "plant.scale.m33=uniform:0.7:1.3"],
    "case2": ["--vary", "plant.scale.m33=uniform:0.7:1.3", "--vary", "disturbance.seed=seq:1:1"],
}

def sweep(scenario, lanes, threads, tag):
    return [bin_, "sweep", scenario, "--runs", str(RUNS), *VARY[scenario], "--seed", "2",
            "--lanes", str(lanes), "-j", str(threads), "-q", "--out", f"{work}/{tag}"]

print(f"CPU: {cpu_model()}, {os.cpu_count()} logical CPUs; load average "
      f"{os.getloadavg()[0]:.2f} at the start; {pairs} alternating pairs per row; "
      f"{RUNS} runs per sweep; ratios are medians of the per-pair ratios (quartiles)")
print()
print("| scenario | threads | lanes | runs per CPU-second, scalar → lanes | speed-up (CPU) | "
      "runs/s (wall), scalar → lanes | speed-up (wall) |")
print("|---|---:|---:|---:|---:|---:|---:|")
for scenario in ("uncertain", "case2"):
    for threads in (1, 2):
        for lanes in (4, 8):
            a = sweep(scenario, 1, threads, "scalar")
            b = sweep(scenario, lanes, threads, "lanes")
            timed(a), timed(b)
            if not filecmp.cmp(f"{work}/scalar/runs.csv", f"{work}/lanes/runs.csv", shallow=False):
                sys.exit(f"{scenario}: runs.csv with --lanes {lanes} differs from --lanes 1")
            ta, tb = [], []
            for _ in range(pairs):
                ta.append(timed(a))
                tb.append(timed(b))
            cells = []
            for i in (0, 1):
                r = [x[i] / y[i] for x, y in zip(ta, tb)]
                q = statistics.quantiles(r, n=4) if len(r) > 1 else [r[0]] * 3
                sa = RUNS / statistics.median(x[i] for x in ta)
                sb = RUNS / statistics.median(y[i] for y in tb)
                cells += [f"{sa:.1f} → {sb:.1f}", f"**{statistics.median(r):.2f}×** "
                          f"({q[0]:.2f}–{q[2]:.2f})"]
            print(f"| `{scenario}` | {threads} | {lanes} | " + " | ".join(cells) + " |")
print()
print(f"load average {os.getloadavg()[0]:.2f} at the end")
EOF
