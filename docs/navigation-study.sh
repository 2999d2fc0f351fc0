#!/usr/bin/env bash
# The README's navigation study (SPEC §15): Controller 1 with the EKF between the typical
# sensors and the controller, against the same sea with ideal sensors and with the raw
# readings, over 40 realisations of every random source, on two seas: `ocean` as it is
# (SPEC §14: orbital velocities, pressure depth cell, free surface) and the SPEC §11 sea
# it replaced (`ocean.waves.kinematics = false`, a geometric depth cell, no surface);
# then the other controllers and the REMUS 100 at sea. Writes docs/study-navigation.md.
# Usage: docs/navigation-study.sh (from the repository root; about 2 minutes on 2 cores).
# NAV_STUDY_RUNS=8 cuts the seeds for a quick look; the README's numbers are the
# default's (40). Re-run it after the sea model changes.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/navigation-study
runs=${NAV_STUDY_RUNS:-40}
rm -rf "$out"
mkdir -p "$out"
seeds=(--runs "$runs" --vary ocean.current.seed=seq:101 --vary ocean.waves.seed=seq:201
       --vary sensors.seed=seq:301 --vary disturbance.seed=seq:401 --seed 9 -q)
c1=(--controllers eso-ntd-backstepping)
legacy=(--set ocean.waves.kinematics=false --set sensors.z.kind=ideal --set ocean.surface=none)
# Failed (surfaced) runs are results here: a sweep or compare with failures exits non-zero.
sweep() { "$auvpf" sweep "$@" || true; }
for sea in now legacy; do
  extra=()
  [ "$sea" = legacy ] && extra=("${legacy[@]}")
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --out "$out/$sea-ekf"
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} \
    --set navigation.compensate_latency=false --out "$out/$sea-late"
  sweep ocean "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --set sensors.preset=ideal \
    --out "$out/$sea-ideal"
  sweep ocean "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --out "$out/$sea-raw"
done
# Two remedies tried on the sea as it is: the pressure head as white depth noise, the
# current states (which could follow the orbital velocity).
sweep ocean-nav "${c1[@]}" "${seeds[@]}" --set navigation.noise.z=0.25 --out "$out/now-noise-z"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" --set navigation.estimate_current=true \
  --out "$out/now-current"
all=eso-ntd-backstepping,backstepping,fuzzy-smc,pid-depth
"$auvpf" compare ocean-nav --controllers "$all" --out "$out/controllers" >/dev/null 2>&1 || true
"$auvpf" compare ocean-nav --controllers "$all" "${legacy[@]}" --out "$out/controllers-legacy" \
  >/dev/null 2>&1 || true
sea=(--set ocean.current.speed=0.2 --set ocean.current.elevation=3.141592653589793
     --set ocean.current.gm_sd=0.03 --set ocean.current.gm_tau=30
     --set ocean.waves.hs=1.0 --set ocean.waves.tp=6.0 --set sensors.preset=typical)
"$auvpf" compare remus-tanh "${sea[@]}" --set navigation.kind=ekf --out "$out/remus" >/dev/null 2>&1 || true
"$auvpf" compare remus-tanh "${sea[@]}" --out "$out/remus-raw" >/dev/null 2>&1 || true
"$auvpf" run ocean-nav --out "$out/one" >/dev/null 2>&1
python3 - "$out" "$runs" > docs/study-navigation.md <<'PY'
import csv, json, math, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
def rows(run):
    return list(csv.DictReader(open(f"{out}/{run}/runs.csv")))
def col(run, name="z_e.steady_max_abs"):
    # A run that surfaced (or failed) has no steady error: it counts as lost (inf).
    return sorted(float(r[name]) if r["status"] == "ok" and r[name] not in ("", "nan")
                  else math.inf for r in rows(run))
def surfaced(run):
    return sum(r["status"] != "ok" and r["error"].startswith("surfaced") for r in rows(run))
def p95(v):
    return v[min(len(v) - 1, int(round(0.95 * (len(v) - 1))))]
def g(x):
    return "surfaced" if math.isinf(x) else f"{x:.3g}"
label = {"ideal": "ideal sensors (the floor)", "ekf": "typical sensors + EKF (`ocean-nav`)",
         "late": "typical sensors + EKF, DVL fused as if current", "raw": "typical sensors, raw (`ocean`)"}
title = {"now": "the `ocean` sea as it is (SPEC §14)",
         "legacy": "the SPEC §11 sea (`ocean.waves.kinematics = false`, `sensors.z.kind = \"ideal\"`, `ocean.surface = \"none\"`)"}
print(f"Controller 1 (Table 4 gains), {runs} seeds of every random source; cells: steady max \\|z_e\\| (m), a surfaced run counted as lost (∞).\n")
for sea in ["now", "legacy"]:
    print(f"**{title[sea]}**\n")
    print("| sensors | median (m) | p95 (m) | max (m) | within 0.2 m | surfaced |")
    print("|---|---:|---:|---:|---:|---:|")
    for run in ["ideal", "ekf", "late", "raw"]:
        v = col(f"{sea}-{run}")
        print(f"| {label[run]} | {g(statistics.median(v))} | {g(p95(v))} | {g(v[-1])} | {sum(x <= 0.2 for x in v)} of {len(v)} | {surfaced(f'{sea}-{run}')} of {len(v)} |")
    ideal, ekf = statistics.median(col(f"{sea}-ideal")), statistics.median(col(f"{sea}-ekf"))
    if math.isfinite(ideal) and math.isfinite(ekf):
        print(f"\nMedian ratio EKF / ideal: {ekf / ideal:.2f}.\n")
    else:
        print("\nMedian ratio EKF / ideal: undefined (a median run surfaced).\n")
print("**Remedies tried on the sea as it is (typical sensors + EKF)**\n")
print("| setting | median (m) | p95 (m) | within 0.2 m | surfaced |")
print("|---|---:|---:|---:|---:|")
for run, name in [("now-ekf", "defaults (`ocean-nav`)"), ("now-noise-z", "`noise.z = 0.25` (the pressure head as white noise)"),
                  ("now-current", "`estimate_current = true`")]:
    v = col(run)
    print(f"| {name} | {g(statistics.median(v))} | {g(p95(v))} | {sum(x <= 0.2 for x in v)} of {len(v)} | {surfaced(run)} of {len(v)} |")
print()
def table(path, title):
    rows = list(csv.DictReader(open(path)))
    print(f"**{title}**\n")
    print("| controller | steady max \\|z_e\\| (m) | steady max \\|u − u_d\\| (m/s) | F_q saturated |")
    print("|---|---:|---:|---:|")
    for r in rows:
        if r["status"] != "ok":
            print(f"| {r['controller']} | {r['status']} | – | – |")
            continue
        print(f"| {r['controller']} | {float(r['z_e.steady_max_abs']):.3g} | {float(r['u_err.steady_max_abs']):.3g} | {float(r['saturation_F_q']):.1%} |")
    print()
table(f"{out}/controllers/comparison.csv", "`ocean-nav`, every controller (seed 1)")
table(f"{out}/controllers-legacy/comparison.csv", "`ocean-nav` on the SPEC §11 sea, every controller (seed 1)")
table(f"{out}/remus/comparison.csv", "`remus-tanh` at sea (README's settings) with the EKF")
table(f"{out}/remus-raw/comparison.csv", "`remus-tanh` at sea, raw sensors")
n = json.load(open(f"{out}/one/summary.json"))["metrics"]["navigation"]
print("**`ocean-nav` (seed 1): RMS error per state**\n")
print("| | x (m) | z (m) | θ (rad) | u (m/s) | w (m/s) | q (rad/s) |")
print("|---|---:|---:|---:|---:|---:|---:|")
for k, name in [("raw_rms", "raw reading (held, delayed)"), ("filter_rms", "EKF"), ("rms", "EKF after the output stage (what the controller gets)")]:
    print(f"| {name} | " + " | ".join(f"{n[k][c]:.3g}" for c in ["x", "z", "theta", "u", "w", "q"]) + " |")
print(f"\nNEES of the six vehicle states in its χ²₆ 95 % band for {n['nees_in_band']:.1%} of the samples after 10 s (mean {n['nees_mean']:.2f}, χ²₆'s is 6); "
      f"readings rejected: " + ", ".join(f"{c} {n['rejected'][c]}" for c in ["x", "z", "theta", "u", "w", "q"]) + ".")
PY
