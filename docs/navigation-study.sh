#!/usr/bin/env bash
# The README's navigation study (SPEC §15): Controller 1 with the EKF between the typical
# sensors and the controller, against the same sea with ideal sensors and with the raw
# readings, over 40 realisations of every random source, on two seas: `ocean` as it is
# (SPEC §14: orbital velocities, pressure depth cell, free surface) and the SPEC §11 sea
# it replaced (`ocean.waves.kinematics = false`, a geometric depth cell, no surface);
# then the other controllers and the REMUS 100 at sea. Writes docs/study-navigation.md.
# Usage: docs/navigation-study.sh (from the repository root; about 3 minutes on 2 cores).
# NAV_STUDY_RUNS=8 cuts the seeds for a quick look; the README's numbers are the
# default's (40); NAV_STUDY_NEES=N the seeds of the consistency table (8). Re-run it after
# the sea model or the filter changes.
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
# On the sea as it is: the filter without its wave states (the 15-state filter of
# before), and the two remedies tried on that one (the pressure head as white depth
# noise, the current states); the output stage off.
off=(--set navigation.waves.mode=off)
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${off[@]}" --out "$out/now-off"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${off[@]}" --set navigation.noise.z=0.25 \
  --out "$out/now-noise-z"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${off[@]}" --set navigation.estimate_current=true \
  --out "$out/now-current"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" --set navigation.output_tau.theta=0 \
  --set navigation.output_tau.u=0 --set navigation.output_tau.w=0 \
  --set navigation.output_tau.q=0 --out "$out/now-no-lag"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" --set navigation.waves.low_frequency=false \
  --out "$out/now-total"
sweep ocean-nav --controllers pid-depth "${seeds[@]}" --out "$out/now-pid"
sweep ocean --controllers pid-depth "${seeds[@]}" --set sensors.preset=ideal --out "$out/now-pid-ideal"
# The filter's consistency on the sea as it is, seed by seed (the sweeps' seeds): the
# NEES of Controller 1's and pid-depth's runs, with and without the wave states.
nees_seeds=${NAV_STUDY_NEES:-8}
for c in eso-ntd-backstepping pid-depth; do
  for mode in auto off; do
    for i in $(seq 1 "$nees_seeds"); do
      "$auvpf" run ocean-nav --controller "$c" --set navigation.waves.mode=$mode \
        --set ocean.current.seed=$((100 + i)) --set ocean.waves.seed=$((200 + i)) \
        --set sensors.seed=$((300 + i)) --set disturbance.seed=$((400 + i)) \
        --out "$out/nees-$c-$mode-$i" >/dev/null 2>&1 || true
    done
  done
done
all=eso-ntd-backstepping,backstepping,fuzzy-smc,pid-depth
"$auvpf" compare ocean-nav --controllers "$all" --out "$out/controllers" >/dev/null 2>&1 || true
"$auvpf" compare ocean-nav --controllers "$all" --set navigation.waves.low_frequency=false \
  --out "$out/controllers-total" >/dev/null 2>&1 || true
"$auvpf" compare ocean-nav --controllers "$all" "${legacy[@]}" --out "$out/controllers-legacy" \
  >/dev/null 2>&1 || true
sea=(--set ocean.current.speed=0.2 --set ocean.current.elevation=3.141592653589793
     --set ocean.current.gm_sd=0.03 --set ocean.current.gm_tau=30
     --set ocean.waves.hs=1.0 --set ocean.waves.tp=6.0 --set sensors.preset=typical)
"$auvpf" compare remus-tanh "${sea[@]}" --set navigation.kind=ekf --out "$out/remus" >/dev/null 2>&1 || true
"$auvpf" compare remus-tanh "${sea[@]}" --out "$out/remus-raw" >/dev/null 2>&1 || true
"$auvpf" run ocean-nav --out "$out/one" >/dev/null 2>&1
python3 - "$out" "$runs" "$nees_seeds" > docs/study-navigation.md <<'PY'
import csv, json, math, statistics, sys
out, runs, nees_seeds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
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
print("**Variants on the sea as it is (typical sensors + EKF; pid-depth rows: that controller)**\n")
print("| setting | median (m) | p95 (m) | within 0.2 m | surfaced |")
print("|---|---:|---:|---:|---:|")
for run, name in [("now-ekf", "defaults (`ocean-nav`: the wave states on)"),
                  ("now-off", "without the wave states (`navigation.waves.mode = \"off\"`)"),
                  ("now-noise-z", "without them, `noise.z = 0.25` (the pressure head as white noise)"),
                  ("now-current", "without them, `estimate_current = true`"),
                  ("now-no-lag", "the wave states, no output stage (`output_tau.<θ, u, w, q> = 0`)"),
                  ("now-total", "the wave states, the total motion to the controller (`waves.low_frequency = false`)"),
                  ("now-pid", "pid-depth, typical sensors + EKF"),
                  ("now-pid-ideal", "pid-depth, ideal sensors (its floor)")]:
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
table(f"{out}/controllers-total/comparison.csv", "`ocean-nav`, every controller (seed 1), the total motion to the controller (`navigation.waves.low_frequency = false`)")
table(f"{out}/controllers-legacy/comparison.csv", "`ocean-nav` on the SPEC §11 sea, every controller (seed 1)")
table(f"{out}/remus/comparison.csv", "`remus-tanh` at sea (README's settings) with the EKF")
table(f"{out}/remus-raw/comparison.csv", "`remus-tanh` at sea, raw sensors")
n = json.load(open(f"{out}/one/summary.json"))["metrics"]["navigation"]
print("**`ocean-nav` (seed 1): RMS error per state**\n")
print("| | x (m) | z (m) | θ (rad) | u (m/s) | w (m/s) | q (rad/s) |")
print("|---|---:|---:|---:|---:|---:|---:|")
for k, name in [("raw_rms", "raw reading (held, delayed)"), ("filter_rms", "EKF"), ("rms", "what the controller gets (output stage; with the wave states the low-frequency motion, z + h and the velocities relative to the orbital flow, so not an estimate of the truth)")]:
    print(f"| {name} | " + " | ".join(f"{n[k][c]:.3g}" for c in ["x", "z", "theta", "u", "w", "q"]) + " |")
print(f"\nNEES of the six vehicle states in its χ²₆ 95 % band for {n['nees_in_band']:.1%} of the samples after 10 s (mean {n['nees_mean']:.2f}, χ²₆'s is 6); "
      f"readings rejected: " + ", ".join(f"{c} {n['rejected'][c]}" for c in ["x", "z", "theta", "u", "w", "q"]) + ".")
def nav(c, mode, i):
    try:
        d = json.load(open(f"{out}/nees-{c}-{mode}-{i}/summary.json"))
    except FileNotFoundError:
        return None
    return d["status"], (d["metrics"] or {}).get("navigation")
print(f"\n**The filter's consistency on the sea as it is, seeds 1–{nees_seeds}** (NEES of the six vehicle states in its χ²₆ 95 % band, share of the samples after 10 s, and its mean; "
      "channels on which the filter's RMS error is below the raw reading's)\n")
print("| controller | wave states | in band (min–max) | in band (median) | mean NEES (median) | channels better than raw (min of the seeds) | surfaced |")
print("|---|---|---:|---:|---:|---:|---:|")
for c in ["eso-ntd-backstepping", "pid-depth"]:
    for mode, name in [("auto", "on"), ("off", "off")]:
        got = [nav(c, mode, i) for i in range(1, nees_seeds + 1)]
        ok = [n for s, n in filter(None, got) if n and s == "ok"]
        lost = sum(1 for x in got if x and x[0] != "ok")
        if not ok:
            print(f"| {c} | {name} | – | – | – | – | {lost} of {nees_seeds} |")
            continue
        band = sorted(n["nees_in_band"] for n in ok)
        mean = statistics.median(n["nees_mean"] for n in ok)
        better = min(sum(n["filter_rms"][k] < n["raw_rms"][k] for k in n["raw_rms"]) for n in ok)
        print(f"| {c} | {name} | {band[0]:.1%}–{band[-1]:.1%} | {statistics.median(band):.1%} | {mean:.3g} | {better} of 6 | {lost} of {nees_seeds} |")
PY
