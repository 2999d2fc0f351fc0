#!/usr/bin/env bash
# Measures the real-time loop's jitter (README "Real time"): `auvpf serve uncertain` at
# 100 Hz and 1 kHz, under the normal scheduler and under SCHED_FIFO 80 with mlockall, for
# SECONDS s each (default 10), and writes docs/realtime-jitter.md. SCHED_FIFO and mlockall
# need root or CAP_SYS_NICE / CAP_IPC_LOCK; refused, the run says so (its row reads
# "normal" and the warning is printed) instead of failing.
# Usage: docs/realtime-jitter.sh [SECONDS]   (from the repository root; ~4 × SECONDS s)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/docs-runs/realtime
rm -rf "$out"
mkdir -p "$out"

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
for rate in 100 1000; do
  "$auvpf" serve uncertain --rate "$rate" --duration "$seconds" --out "$out/normal-$rate" >/dev/null
  "$auvpf" serve uncertain --rate "$rate" --duration "$seconds" --fifo 80 --mlock \
    --out "$out/fifo-$rate" >/dev/null
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

{
  echo "<!-- written by docs/realtime-jitter.sh $seconds; do not edit -->"
  echo "\`auvpf serve uncertain --rate HZ --duration $seconds [--fifo 80 --mlock]\`, $(date -u +%Y-%m-%d)."
  echo "Machine: $(nproc) logical CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), Linux $(uname -r);"
  echo "load average (1, 5, 15 min) $load_before before, $load_after after."
  echo
  python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
us = lambda ns: f"{ns / 1e3:,.1f}"
print("| rate | scheduler, memory | ticks | wake latency p50 / p99 / max, µs "
      "| compute p50 / p99 / max, µs | deadline misses | periods skipped |")
print("|---|---|---|---|---|---|---|")
for rate in (100, 1000):
    for mode in ("normal", "fifo"):
        t = json.load(open(os.path.join(out, f"{mode}-{rate}", "timing.json")))["timing"]
        sched = f"SCHED_FIFO {t['fifo']}" if t["fifo"] is not None else "normal"
        mem = "mlockall" if t["mlock"] else "not locked"
        lat, cpu = t["latency"], t["compute"]
        print(f"| {rate} Hz | {sched}, {mem} | {t['ticks']} "
              f"| {us(lat['p50_ns'])} / {us(lat['p99_ns'])} / {us(lat['max_ns'])} "
              f"| {us(cpu['p50_ns'])} / {us(cpu['p99_ns'])} / {us(cpu['max_ns'])} "
              f"| {t['misses']} ({100 * t['misses'] / t['ticks']:.2f} %) | {t['skipped_periods']} |")
PY
} >docs/realtime-jitter.md
cat docs/realtime-jitter.md
