#!/usr/bin/env bash
# The README's navigation study (SPEC §15): Controller 1 with the EKF between the typical
# sensors and the controller, against the floor (`navigation.kind = "truth"`: the exact
# low-frequency motion), the same sea with ideal sensors and with the raw readings, over
# 40 realisations of every random source, on two seas: `ocean` as it is
# (SPEC §14: orbital velocities, pressure depth cell, free surface) and the SPEC §11 sea
# it replaced (`ocean.waves.kinematics = false`, a geometric depth cell, no surface);
# then the other controllers and the REMUS 100 at sea. Writes docs/study-navigation.md.
# Usage: docs/navigation-study.sh (from the repository root; 11–16 minutes on 2 cores, measured 2026-12-25).
# NAV_STUDY_RUNS=8 cuts the seeds for a quick look; the README's numbers are the
# default's (40); NAV_STUDY_NEES=N the seeds of the consistency table (40). Re-run it after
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
acc=(--set navigation.prediction=inertial --set sensors.acc_u.rate=1000 --set sensors.acc_w.rate=1000
     --set sensors.acc_u.noise_sd=0.0132 --set sensors.acc_w.noise_sd=0.0132)
for sea in now legacy; do
  extra=()
  [ "$sea" = legacy ] && extra=("${legacy[@]}")
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --out "$out/$sea-ekf"
  # The inertial prediction: accelerometers read every sample (MTi-300 density over 500 Hz).
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} "${acc[@]}" \
    --out "$out/$sea-inertial"
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} \
    --set navigation.compensate_latency=false --out "$out/$sea-late"
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --set navigation.kind=truth --set navigation.prediction=model \
    --out "$out/$sea-truth"
  sweep ocean "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --set sensors.preset=ideal \
    --out "$out/$sea-ideal"
  sweep ocean "${c1[@]}" "${seeds[@]}" ${extra[@]+"${extra[@]}"} --out "$out/$sea-raw"
done
# What costs the EKF against the floor on the SPEC §11 sea: ideal sensors with the EKF,
# then one typical sensor limitation at a time (the typical preset's figures); and the
# force-level actuators' pitch-torque lag, with ideal sensors and with the EKF.
ideal=(--set sensors.preset=ideal)
dvl=()
for c in u w; do
  dvl+=(--set sensors.$c.rate=7 --set sensors.$c.latency=0.1 --set sensors.$c.noise_sd=0.0075
        --set sensors.$c.quantum=0.001)
done
diag() { name=$1; shift; sweep "$@" "${c1[@]}" "${seeds[@]}" "${legacy[@]}" --out "$out/diag-$name"; }
diag ekf-ideal ocean-nav "${ideal[@]}"
diag dvl ocean-nav "${ideal[@]}" "${dvl[@]}"
diag dvl-rate ocean-nav "${ideal[@]}" --set sensors.u.rate=7 --set sensors.w.rate=7
diag dvl-latency ocean-nav "${ideal[@]}" --set sensors.u.latency=0.1 --set sensors.w.latency=0.1
diag dvl-noise ocean-nav "${ideal[@]}" --set sensors.u.noise_sd=0.0075 --set sensors.w.noise_sd=0.0075 \
  --set sensors.u.quantum=0.001 --set sensors.w.quantum=0.001
diag depth ocean-nav "${ideal[@]}" --set sensors.z.rate=10 --set sensors.z.noise_sd=0.01 \
  --set sensors.z.quantum=0.001
diag ahrs ocean-nav "${ideal[@]}" --set sensors.theta.rate=50 --set sensors.theta.noise_sd=0.003490658503988659 \
  --set sensors.q.rate=50 --set sensors.q.noise_sd=0.0008726646259971648 \
  --set sensors.q.bias_sd=0.000048481368110953604
diag x ocean-nav "${ideal[@]}" --set sensors.x.rate=50 --set sensors.x.bias_sd=1
diag typical-no-dvl-limits ocean-nav --set sensors.u.rate=1000 --set sensors.w.rate=1000 \
  --set sensors.u.latency=0 --set sensors.w.latency=0
nolag=(--set actuators.F_q.tau=0 --set actuators.F_q.rate_limit=0)
diag nolag-ideal ocean "${ideal[@]}" "${nolag[@]}"
diag nolag-ekf ocean-nav "${nolag[@]}"
# The inertial prediction with the accelerometers at the AHRS's 50 Hz (the preset's
# figures: 2.9e-3 m/s² per reading), each reading the mean over its 20 ms, held.
diag acc50 ocean-nav --set navigation.prediction=inertial --set sensors.acc_u.rate=50 --set sensors.acc_w.rate=50 \
  --set sensors.acc_u.noise_sd=0.0029430000000000003 --set sensors.acc_w.noise_sd=0.0029430000000000003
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
# The lumped disturbances' initial uncertainty (`initial.d_u`, `d_w`, `d_q`; defaults 0.05
# each, 0.5, 0.5, 0.2 before 2026-12-25: the wide prior): at the start both inputs
# saturate and the force lag is unknown to the model, and a wide prior lets the first
# readings throw that error into d_* as a force step. On the study's seeds, then on 40
# others (held out: not used while choosing the value).
dinit() { echo --set navigation.initial.d_u="$1" --set navigation.initial.d_w="$1" --set navigation.initial.d_q="$2"; }
wide=($(dinit 0.5 0.2))
for d in 0.1 0.02; do
  sweep ocean-nav "${c1[@]}" "${seeds[@]}" $(dinit $d $d) --out "$out/now-dinit-$d"
done
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${wide[@]}" --out "$out/now-wide"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${legacy[@]}" "${wide[@]}" --out "$out/legacy-wide"
held=(--runs "$runs" --vary ocean.current.seed=seq:1101 --vary ocean.waves.seed=seq:1201
      --vary sensors.seed=seq:1301 --vary disturbance.seed=seq:1401 --seed 19 -q)
sweep ocean-nav "${c1[@]}" "${held[@]}" --set navigation.kind=truth --set navigation.prediction=model \
  --out "$out/held-truth"
sweep ocean-nav "${c1[@]}" "${held[@]}" --out "$out/held-ekf"
sweep ocean-nav "${c1[@]}" "${held[@]}" "${wide[@]}" --out "$out/held-wide"
# What the wide prior's surfaced seas were made of. The start: ocean-nav begins 3.5 m
# below the path's point (z_e = 3.5 m) while the filter's wave states have yet to
# converge; the same runs begun on the path. The disturbance random walks halved (tuned
# when they had to absorb the orbital flow): fewer seas surface, more are lost below.
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${wide[@]}" --set initial.z=7.5 --out "$out/now-wide-on-path"
walks=(--set navigation.process.d_u=0.1 --set navigation.process.d_w=0.1 --set navigation.process.d_q=0.05)
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${wide[@]}" "${walks[@]}" --out "$out/now-wide-walks"
sweep ocean-nav "${c1[@]}" "${seeds[@]}" "${wide[@]}" "${walks[@]}" --set initial.z=7.5 \
  --out "$out/now-wide-walks-on-path"
sweep ocean-nav --controllers pid-depth "${seeds[@]}" --out "$out/now-pid"
sweep ocean --controllers pid-depth "${seeds[@]}" --set sensors.preset=ideal --out "$out/now-pid-ideal"
sweep ocean-nav --controllers pid-depth "${seeds[@]}" --set navigation.kind=truth --set navigation.prediction=model --out "$out/now-pid-truth"
# The filter's consistency on the sea as it is, seed by seed (the sweeps' seeds): the
# NEES of Controller 1's and pid-depth's runs, with and without the wave states.
# Two runs at a time (the sweeps use both cores too).
nees_seeds=${NAV_STUDY_NEES:-40}
for c in eso-ntd-backstepping pid-depth; do
  for mode in auto off; do
    for i in $(seq 1 "$nees_seeds"); do
      "$auvpf" run ocean-nav --controller "$c" --set navigation.waves.mode=$mode \
        --set ocean.current.seed=$((100 + i)) --set ocean.waves.seed=$((200 + i)) \
        --set sensors.seed=$((300 + i)) --set disturbance.seed=$((400 + i)) \
        --out "$out/nees-$c-$mode-$i" >/dev/null 2>&1 &
      if (( i % 2 == 0 )); then wait; fi
    done
    wait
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
label = {"truth": "the exact low-frequency motion (`navigation.kind = \"truth\"`: the floor)",
         "ideal": "ideal sensors (the true total motion)",
         "ekf": "typical sensors + EKF (`ocean-nav`: the model's prediction)",
         "inertial": "typical sensors + accelerometers at 1 kHz + EKF, `navigation.prediction = \"inertial\"`",
         "late": "typical sensors + EKF, DVL fused as if current", "raw": "typical sensors, raw (`ocean`)"}
title = {"now": "the `ocean` sea as it is (SPEC §14)",
         "legacy": "the SPEC §11 sea (`ocean.waves.kinematics = false`, `sensors.z.kind = \"ideal\"`, `ocean.surface = \"none\"`)"}
print(f"Controller 1 (Table 4 gains), {runs} seeds of every random source; cells: steady max \\|z_e\\| (m), a surfaced run counted as lost (∞).\n")
for sea in ["now", "legacy"]:
    print(f"**{title[sea]}**\n")
    print("| sensors | median (m) | p95 (m) | max (m) | within 0.2 m | surfaced |")
    print("|---|---:|---:|---:|---:|---:|")
    for run in ["truth", "ideal", "ekf", "inertial", "late", "raw"]:
        v = col(f"{sea}-{run}")
        print(f"| {label[run]} | {g(statistics.median(v))} | {g(p95(v))} | {g(v[-1])} | {sum(x <= 0.2 for x in v)} of {len(v)} | {surfaced(f'{sea}-{run}')} of {len(v)} |")
    print()
    for stat, f in [("Median", statistics.median), ("p95", p95)]:
        for which, who in [("ekf", "EKF"), ("inertial", "EKF with the inertial prediction")]:
            ekf = f(col(f"{sea}-{which}"))
            parts = []
            for ref, name in [("truth", "the floor"), ("ideal", "ideal sensors")]:
                r = f(col(f"{sea}-{ref}"))
                parts.append(f"{who} / {name} {ekf / r:.2f}" if math.isfinite(r) and math.isfinite(ekf)
                             else f"{who} / {name} undefined (a run at that rank surfaced)")
            print(f"{stat} ratio (target ≤ 1.5): " + "; ".join(parts) + ".\n")
    # Seed by seed (both sweeps draw the same seeds in the same order).
    def by_seed(run):
        return [float(r["z_e.steady_max_abs"]) if r["status"] == "ok" and r["z_e.steady_max_abs"] not in ("", "nan")
                else math.inf for r in rows(run)]
    pairs = list(zip(by_seed(f"{sea}-inertial"), by_seed(f"{sea}-truth")))
    within = sum(e <= 1.5 * f for e, f in pairs)
    print(f"Seeds on which the inertial EKF's run is within 1.5× the floor's run on the same seed: {within} of {len(pairs)}.\n")
    # The inertial prediction was chosen on seeds 1–8: the others are a fresh check.
    fresh = pairs[8:]
    if fresh:
        e = sorted(x for x, _ in fresh)
        t = sorted(y for _, y in fresh)
        m = statistics.median(e) / statistics.median(t)
        print(f"Inertial, on seeds 9–{len(pairs)} only (not used while choosing the accelerometers' settings): median {g(statistics.median(e))} m against the floor's {g(statistics.median(t))} m, ratio {m:.2f}.\n")
print("**What costs the EKF on the SPEC §11 sea** (Controller 1, the same seeds; a run off by more than 1 m has lost the path: Controller 1 under the pitch torque's lag tumbles on some seas whatever it is fed)\n")
print("| sensors (EKF unless said) | median (m) | p95 (m) | off by > 1 m | median of the others (m) |")
print("|---|---:|---:|---:|---:|")
for run, name in [("legacy-truth", "the floor (`kind = \"truth\"`)"),
                  ("diag-ekf-ideal", "ideal sensors, EKF"),
                  ("diag-dvl", "ideal but the DVL (7 Hz, 0.1 s late, 7.5 mm/s, 1 mm quantum)"),
                  ("diag-dvl-rate", "ideal but the DVL's rate (7 Hz)"),
                  ("diag-dvl-latency", "ideal but the DVL's latency (0.1 s)"),
                  ("diag-dvl-noise", "ideal but the DVL's noise and quantum"),
                  ("diag-depth", "ideal but the depth cell (10 Hz, 1 cm, 1 mm quantum)"),
                  ("diag-ahrs", "ideal but the AHRS (θ and q at 50 Hz, their noise, the gyro drift)"),
                  ("diag-x", "ideal but x (50 Hz, dead-reckoned drift)"),
                  ("legacy-ekf", "typical (`ocean-nav`)"),
                  ("legacy-inertial", "typical + accelerometers at 1 kHz, inertial prediction"),
                  ("diag-acc50", "typical + accelerometers at 50 Hz (each reading its 20 ms mean, held), inertial"),
                  ("diag-typical-no-dvl-limits", "typical but the DVL at 1 kHz without latency"),
                  ("diag-nolag-ideal", "no pitch-torque lag (`actuators.F_q.tau = 0`), ideal sensors, no EKF"),
                  ("diag-nolag-ekf", "no pitch-torque lag, typical")]:
    v = col(run)
    held = [x for x in v if x <= 1.0]
    print(f"| {name} | {g(statistics.median(v))} | {g(p95(v))} | {len(v) - len(held)} of {len(v)} | {g(statistics.median(held)) if held else '–'} |")
print()
print("**Variants on the sea as it is (typical sensors + EKF; pid-depth rows: that controller)**\n")
print("| setting | median (m) | p95 (m) | within 0.2 m | surfaced |")
print("|---|---:|---:|---:|---:|")
for run, name in [("now-ekf", "defaults (`ocean-nav`: the wave states on)"),
                  ("now-off", "without the wave states (`navigation.waves.mode = \"off\"`)"),
                  ("now-noise-z", "without them, `noise.z = 0.25` (the pressure head as white noise)"),
                  ("now-current", "without them, `estimate_current = true`"),
                  ("now-no-lag", "the wave states, no output stage (`output_tau.<θ, u, w, q> = 0`)"),
                  ("now-total", "the wave states, the total motion to the controller (`waves.low_frequency = false`)"),
                  ("now-wide", "the wide prior of before (`initial.d_u, d_w, d_q = 0.5, 0.5, 0.2`)"),
                  ("now-wide-on-path", "the wide prior, the run begun on the path (`initial.z = 7.5`: z_e = 0 at t = 0, not 3.5 m)"),
                  ("now-wide-walks", "the wide prior, the disturbance walks halved (`process.d_u = d_w = 0.1`, `d_q = 0.05`)"),
                  ("now-wide-walks-on-path", "the wide prior, the walks halved, begun on the path"),
                  ("now-pid", "pid-depth, typical sensors + EKF"),
                  ("now-pid-ideal", "pid-depth, ideal sensors"),
                  ("now-pid-truth", "pid-depth, the exact low-frequency motion (its floor, `kind = \"truth\"`)")]:
    v = col(run)
    print(f"| {name} | {g(statistics.median(v))} | {g(p95(v))} | {sum(x <= 0.2 for x in v)} of {len(v)} | {surfaced(run)} of {len(v)} |")
print()
print("**The disturbance states' initial uncertainty** (Controller 1, typical sensors + EKF; "
      "`navigation.initial.d_u = d_w = d_q` set to one value, each in its state's unit; "
      "the defaults 0.05, chosen on the study's seeds; before, 0.5, 0.5, 0.2; a run off by more than 1 m or surfaced counts as lost)\n")
print("| seeds | setting | median (m) | p95 (m) | max (m) | lost | surfaced | median / floor | p95 / floor |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
def ratio(a, b):
    return g(a / b) if math.isfinite(a) else "–"
for seeds, floor, cases in [
        ("the study's, sea as it is", "now-truth",
         [("now-truth", "the floor (`kind = \"truth\"`)"), ("now-wide", "0.5, 0.5, 0.2 (before)"),
          ("now-dinit-0.1", "0.1"), ("now-ekf", "0.05 (the defaults)"), ("now-dinit-0.02", "0.02")]),
        ("40 others (held out), sea as it is", "held-truth",
         [("held-truth", "the floor (`kind = \"truth\"`)"), ("held-wide", "0.5, 0.5, 0.2 (before)"),
          ("held-ekf", "0.05 (the defaults)")]),
        ("the study's, SPEC §11 sea", "legacy-truth",
         [("legacy-truth", "the floor (`kind = \"truth\"`)"), ("legacy-wide", "0.5, 0.5, 0.2 (before)"),
          ("legacy-ekf", "0.05 (the defaults)")])]:
    f = col(floor)
    for run, name in cases:
        v = col(run)
        print(f"| {seeds} | {name} | {g(statistics.median(v))} | {g(p95(v))} | {g(v[-1])} | "
              f"{sum(x > 1 for x in v)} of {len(v)} | {surfaced(run)} of {len(v)} | "
              f"{ratio(statistics.median(v), statistics.median(f))} | {ratio(p95(v), p95(f))} |")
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
      "channels on which the filter's RMS error is below the raw reading's; the runs that hold, counted)\n")
print("| controller | wave states | in band (min–max) | in band (median) | in band ≥ 90 % (SPEC §15) | mean NEES (median) | mean NEES > 6 (overconfident) | channels better than raw (min of the seeds) | surfaced |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
for c in ["eso-ntd-backstepping", "pid-depth"]:
    for mode, name in [("auto", "on"), ("off", "off")]:
        got = [nav(c, mode, i) for i in range(1, nees_seeds + 1)]
        ok = [n for s, n in filter(None, got) if n and s == "ok"]
        lost = sum(1 for x in got if x and x[0] != "ok")
        if not ok:
            print(f"| {c} | {name} | – | – | – | – | – | – | {lost} of {nees_seeds} |")
            continue
        band = sorted(n["nees_in_band"] for n in ok)
        mean = statistics.median(n["nees_mean"] for n in ok)
        better = min(sum(n["filter_rms"][k] < n["raw_rms"][k] for k in n["raw_rms"]) for n in ok)
        held = f"of {len(ok)}"
        over = sum(n["nees_mean"] > 6 for n in ok)
        print(f"| {c} | {name} | {band[0]:.1%}–{band[-1]:.1%} | {statistics.median(band):.1%} | "
              f"{sum(b >= 0.9 for b in band)} {held} | {mean:.3g} | {over} {held} | {better} of 6 | {lost} of {nees_seeds} |")
PY
