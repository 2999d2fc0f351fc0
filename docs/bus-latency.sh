#!/usr/bin/env bash
# Measures the ROS 2 bus's round trip on the loopback (README "On the bus: ROS 2"): the
# plant process (`auvpf sim-serve uncertain`) publishes the state, the controller node
# (`auvpf ros2 uncertain`, another process) answers with the command; the plant times
# publish -> command received. Rows: free-running on the wall clock at 100 Hz and 1 kHz
# (`--real-time --rate HZ`, every tick one sample of T = 1 ms) for SECONDS s of wall time
# each (default 10: 1000 and 10 000 samples), under the normal scheduler and with both
# processes under SCHED_FIFO 80 (`--fifo 80`: as root or with CAP_SYS_NICE; refused, the
# row says "normal"), and lock-stepped (as fast as the loop goes) over the 1 kHz row's
# samples, for `uncertain` and for the 3-D `remus-helix` (SPEC §17: the twelve states and
# the 3-D command on the bus). Free-running, a command later than half a tick is not
# applied at its sample (the newest one is held): the row counts those and how far the
# trajectory then is from `auvpf run`'s. Writes docs/bus-latency.md. The jitter of the
# loop's own timer is docs/realtime-jitter.md's (not measured again here).
# Usage: docs/bus-latency.sh [SECONDS]   (from the repository root; ~6 × SECONDS s)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
cargo build --release -q -p auvpf-cli --features ros2
auvpf=target/release/auvpf
out=target/docs-runs/bus-latency
rm -rf "$out"
mkdir -p "$out"
ns=/bus_latency_$$

# The simulated durations: SECONDS s of ticks at 100 Hz and at 1 kHz, T = 1 ms.
d100=$(python3 -c "print(round(($seconds * 100 - 1) * 0.001, 6))")
d1000=$(python3 -c "print(round(($seconds * 1000 - 1) * 0.001, 6))")
for d in "$d100" "$d1000"; do
  "$auvpf" run uncertain --set duration="$d" --quiet --out "$out/run-uncertain-$d" 2>/dev/null
done
"$auvpf" run remus-helix --set duration="$d1000" --quiet --out "$out/run-remus-helix-$d1000" \
  2>/dev/null
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
# name:scenario:duration:scheduler options (both processes):sim-serve options; the node
# runs alongside each (it exits after the last sample).
for row in "real-time-100:uncertain:$d100::--real-time --rate 100" \
  "real-time-100-fifo:uncertain:$d100:--fifo 80:--real-time --rate 100" \
  "real-time-1000:uncertain:$d1000::--real-time --rate 1000" \
  "real-time-1000-fifo:uncertain:$d1000:--fifo 80:--real-time --rate 1000" \
  "lock-step:uncertain:$d1000::" \
  "lock-step-3d:remus-helix:$d1000::"; do
  IFS=: read -r name scenario d sched opts <<<"$row"
  # shellcheck disable=SC2086
  "$auvpf" ros2 "$scenario" --set duration="$d" --namespace "$ns" $sched >/dev/null 2>&1 &
  node=$!
  # shellcheck disable=SC2086
  "$auvpf" sim-serve "$scenario" --set duration="$d" --namespace "$ns" $sched $opts \
    --out "$out/$name" >/dev/null 2>"$out/$name.stderr"
  wait "$node"
  echo "run-$scenario-$d" >"$out/$name/reference"
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

{
  echo "<!-- written by docs/bus-latency.sh $seconds; do not edit -->"
  echo "\`auvpf ros2 SCENARIO & auvpf sim-serve SCENARIO [--real-time --rate HZ]\` (\`uncertain\`; the 3-D row \`remus-helix\`), ${seconds} s of ticks, release build, $(date -u +%Y-%m-%d)."
  echo "Machine: $(nproc) logical CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), Linux $(uname -r);"
  echo "load average (1, 5, 15 min) $load_before before, $load_after after."
  echo
  python3 - "$out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
us = lambda ns: f"{ns / 1e3:,.1f}"

def rows(d):
    with open(os.path.join(out, d, "trajectory.csv")) as f:
        r = list(csv.reader(f))
    col = {n: i for i, n in enumerate(r[0])}
    return col, [[float(v) for v in x] for x in r[1:]]

print("| loop | scheduler | samples | round trip p50 / p99 / max, µs | late commands (held) "
      "| deadline misses | trajectory vs `auvpf run`: max abs Δz, m / Δθ, rad |")
print("|---|---|---|---|---|---|---|")
for name, label in (("real-time-100", "real time, 100 Hz"),
                    ("real-time-100-fifo", "real time, 100 Hz"),
                    ("real-time-1000", "real time, 1 kHz"),
                    ("real-time-1000-fifo", "real time, 1 kHz"), ("lock-step", "lock-stepped"),
                    ("lock-step-3d", "lock-stepped, 3-D")):
    j = json.load(open(os.path.join(out, name, "bus.json")))
    b, sched = j["bus"], j["scheduler"]
    run = open(os.path.join(out, name, "reference")).read().strip()
    col, ref = rows(run)
    rt = b["round_trip"]
    c2, got = rows(name)
    same = open(os.path.join(out, name, "trajectory.csv"), "rb").read() == \
        open(os.path.join(out, run, "trajectory.csv"), "rb").read()
    dz = max(abs(a[col["z"]] - r[col["z"]]) for a, r in zip(got, ref))
    dth = max(abs(a[col["theta"]] - r[col["theta"]]) for a, r in zip(got, ref))
    dev = "identical (byte for byte)" if same else f"{dz:.2e} / {dth:.2e}"
    n = b["samples"]
    print(f"| {label} | {sched} | {n} | {us(rt['p50_ns'])} / {us(rt['p99_ns'])} / {us(rt['max_ns'])} "
          f"| {b['stale']} ({100 * b['stale'] / n:.2f} %) "
          f"| {b['misses']} ({b['skipped_periods']} periods skipped) | {dev} |")
PY
} >docs/bus-latency.md
cat docs/bus-latency.md
