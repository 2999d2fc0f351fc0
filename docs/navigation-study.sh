#!/usr/bin/env bash
# The README's navigation study (SPEC §15): Controller 1 on `ocean` with the EKF between
# the typical sensors and the controller, against the same sea with ideal sensors, over
# 40 realisations of every random source; the other controllers; the REMUS 100 at sea.
# Writes docs/study-navigation.md. Usage: docs/navigation-study.sh (from the repository
# root; about ten minutes on 2 cores). Re-run it after the sea model changes (SPEC §14).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/navigation-study
rm -rf "$out"
mkdir -p "$out"
seeds=(--runs 40 --vary ocean.current.seed=seq:101 --vary ocean.waves.seed=seq:201
       --vary sensors.seed=seq:301 --vary disturbance.seed=seq:401 --seed 9 -q)
c1=(--controllers eso-ntd-backstepping)
"$auvpf" sweep ocean-nav "${c1[@]}" "${seeds[@]}" --out "$out/ekf"
"$auvpf" sweep ocean-nav "${c1[@]}" "${seeds[@]}" --set navigation.compensate_latency=false --out "$out/late"
"$auvpf" sweep ocean "${c1[@]}" "${seeds[@]}" --set sensors.preset=ideal --out "$out/ideal"
"$auvpf" sweep ocean "${c1[@]}" "${seeds[@]}" --out "$out/raw"
"$auvpf" compare ocean-nav --controllers eso-ntd-backstepping,backstepping,fuzzy-smc,pid-depth \
  --out "$out/controllers" >/dev/null 2>&1
sea=(--set ocean.current.speed=0.2 --set ocean.current.elevation=3.141592653589793
     --set ocean.current.gm_sd=0.03 --set ocean.current.gm_tau=30
     --set ocean.waves.hs=1.0 --set ocean.waves.tp=6.0 --set sensors.preset=typical)
"$auvpf" compare remus-tanh "${sea[@]}" --set navigation.kind=ekf --out "$out/remus" >/dev/null 2>&1
"$auvpf" compare remus-tanh "${sea[@]}" --out "$out/remus-raw" >/dev/null 2>&1
"$auvpf" run ocean-nav --out "$out/one" >/dev/null 2>&1
python3 - "$out" > docs/study-navigation.md <<'PY'
import csv, json, statistics, sys
out = sys.argv[1]
def col(run, name="z_e.steady_max_abs"):
    rows = list(csv.DictReader(open(f"{out}/{run}/runs.csv")))
    return sorted(float(r[name]) if r[name] not in ("", "nan") else float("inf") for r in rows)
def p95(v):
    return v[min(len(v) - 1, int(round(0.95 * (len(v) - 1))))]
print("| Controller 1 on the `ocean` sea, 40 seeds: steady max \\|z_e\\| | median (m) | p95 (m) | max (m) | runs within 0.2 m |")
print("|---|---:|---:|---:|---:|")
label = {"ideal": "ideal sensors (the floor)", "ekf": "typical sensors + EKF (`ocean-nav`)",
         "late": "typical sensors + EKF, DVL fused as if current", "raw": "typical sensors, raw (`ocean`)"}
for run in ["ideal", "ekf", "late", "raw"]:
    v = col(run)
    print(f"| {label[run]} | {statistics.median(v):.3g} | {p95(v):.3g} | {v[-1]:.3g} | {sum(x <= 0.2 for x in v)} of {len(v)} |")
ideal, ekf = statistics.median(col("ideal")), statistics.median(col("ekf"))
print(f"\nMedian ratio EKF / ideal: {ekf / ideal:.2f}; p95 ratio {p95(col('ekf')) / p95(col('ideal')):.2f}.\n")
def table(path, title):
    rows = list(csv.DictReader(open(path)))
    print(f"**{title}**\n")
    print("| controller | steady max \\|z_e\\| (m) | steady max \\|u − u_d\\| (m/s) | F_q saturated |")
    print("|---|---:|---:|---:|")
    for r in rows:
        print(f"| {r['controller']} | {float(r['z_e.steady_max_abs']):.3g} | {float(r['u_err.steady_max_abs']):.3g} | {float(r['saturation_F_q']):.1%} |")
    print()
table(f"{out}/controllers/comparison.csv", "`ocean-nav`, every controller (seed 1)")
table(f"{out}/remus/comparison.csv", "`remus-tanh` at sea (README's settings) with the EKF")
table(f"{out}/remus-raw/comparison.csv", "`remus-tanh` at sea, raw sensors (as before)")
n = json.load(open(f"{out}/one/summary.json"))["metrics"]["navigation"]
print("**`ocean-nav` (seed 1): RMS error per state**\n")
print("| | x (m) | z (m) | θ (rad) | u (m/s) | w (m/s) | q (rad/s) |")
print("|---|---:|---:|---:|---:|---:|---:|")
for k, name in [("raw_rms", "raw reading (held, delayed)"), ("filter_rms", "EKF"), ("rms", "EKF after the output stage (what the controller gets)")]:
    print(f"| {name} | " + " | ".join(f"{n[k][c]:.3g}" for c in ["x", "z", "theta", "u", "w", "q"]) + " |")
print(f"\nNEES of the six vehicle states in its χ²₆ 95 % band for {n['nees_in_band']:.1%} of the samples after 10 s (mean {n['nees_mean']:.2f}, χ²₆'s is 6); "
      f"readings rejected: " + ", ".join(f"{c} {n['rejected'][c]}" for c in ["x", "z", "theta", "u", "w", "q"]) + ".")
PY
cat docs/study-navigation.md
