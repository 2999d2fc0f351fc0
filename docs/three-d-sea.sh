#!/usr/bin/env bash
# The README's "3-D at sea" table and figures (issue 25): `auvpf compare` of Controller 1
# (eso-ntd-backstepping) and pid-depth-heading (as published, and without its reference
# models) on remus-lawnmower-sea (the lawnmower under a 1 m short-crested sea) and, for
# reference, on the calm remus-lawnmower; plus what the sea gave at the vehicle (rms
# orbital velocity per earth axis, rms pressure head, rms wave loads); Controller 1 with
# the 6-DOF REMUS's default vertical loop (k1 = 1 1/s, omega4 = 0.5 rad/s) against the
# scenario's (k1 = 0.3, omega4 = 0.1: the diagnosis of issue 25 in the scenario file), at
# sea and calm, with the diagnosis's columns, and over six realisations of the sea
# (ocean.waves.seed = 1..6). Writes docs/study-3d-sea.md and
# docs/remus-lawnmower-sea-{horizontal,depth}.png.
# Usage: docs/three-d-sea.sh (from the repository root; about three minutes on 2 cores
# after the build).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
bin=target/release/auvpf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=docs/study-3d-sea.md
for s in remus-lawnmower remus-lawnmower-sea; do
  "$bin" compare "$s" --controllers eso-ntd-backstepping,pid-depth-heading \
    --out "$tmp/$s" --every 10 >/dev/null
  "$bin" compare "$s" --controllers pid-depth-heading \
    --set controller.heading.reference_filter=false --set controller.pid.reference_filter=false \
    --out "$tmp/$s-direct" --every 10 >/dev/null
done
default_loop=(--set controller.k1=1 --set controller.eso.omega4=0.5)
sea_loop=(--set controller.k1=0.3 --set controller.eso.omega4=0.1)
"$bin" compare remus-lawnmower-sea --controllers eso-ntd-backstepping "${default_loop[@]}" \
  --out "$tmp/remus-lawnmower-sea-default" --every 10 >/dev/null
"$bin" compare remus-lawnmower --controllers eso-ntd-backstepping "${sea_loop[@]}" \
  --out "$tmp/remus-lawnmower-sealoop" --every 10 >/dev/null
for seed in 1 2 3 4 5 6; do
  "$bin" compare remus-lawnmower-sea --controllers eso-ntd-backstepping,pid-depth-heading \
    --set ocean.waves.seed=$seed --set controller.heading.reference_filter=false \
    --set controller.pid.reference_filter=false --out "$tmp/seed$seed" --every 10 >/dev/null
  "$bin" compare remus-lawnmower-sea --controllers eso-ntd-backstepping "${default_loop[@]}" \
    --set ocean.waves.seed=$seed --out "$tmp/seed$seed-default" --every 10 >/dev/null
done
"$bin" plot "$tmp/remus-lawnmower-sea" --out "$tmp/plots" >/dev/null
cp "$tmp/plots/horizontal.png" docs/remus-lawnmower-sea-horizontal.png
cp "$tmp/plots/depth.png" docs/remus-lawnmower-sea-depth.png
python3 - "$tmp" >"$out" <<'PY'
import csv, json, math, os, sys, tomllib
tmp = sys.argv[1]


def rows(d):
    return list(csv.DictReader(open(os.path.join(tmp, d, "trajectory.csv"))))


def on_the_legs(d, sc, rs):
    """max √(y_e²+z_e²) for t >= steady_after on the legs, from 20 m after each turn to
    the leg's end (every 10th sample of trajectory.csv)."""
    p = sc["path"]
    period = p["leg_length"] + math.pi * p["spacing"] / 2
    worst = 0.0
    for row in rs:
        t, w = float(row["t"]), float(row["omega"])
        tau = w % period
        if t >= sc["steady_after"] and w > 20 and 20 < tau < p["leg_length"]:
            worst = max(worst, math.hypot(float(row["y_e"]), float(row["z_e"])))
    return worst


def rms(rs, col, t0):
    v = [float(r[col]) for r in rs if float(r["t"]) >= t0]
    return math.sqrt(sum(x * x for x in v) / len(v))


print("# 3-D at sea: Controller 1 vs pid-depth-heading on the lawnmower (`docs/three-d-sea.sh`)")
print()
print("`remus-lawnmower-sea` is `remus-lawnmower` (10 m deep, 6 legs of 150 m, 20 m apart,")
print("0.3 m/s current across the legs) under a JONSWAP sea of H_s = 1 m, T_p = 7 s toward 45°,")
print("spread by cos^4 (s = 2), 40 components, orbital kinematics on (SPEC §14 on the 6-DOF")
print("plant), depth cell ideal. Steady window t >= 60 s; distances in m, roll in degrees;")
print("\"on the legs\": from 20 m after each turn to the leg's end, t >= 60 s, from every 10th")
print("sample; `pid-depth-heading (direct)` has both reference filters off; \"at its stop\": the")
print("share of samples with the fin command at its limit (the whole run).")
print()
print("| scenario | controller | status | steady max √(y_e²+z_e²) | on the legs | steady RMS √(y_e²+z_e²) | steady max \\|y_e\\| | steady max \\|z_e\\| | steady RMS z_e | steady max \\|φ\\| (°) | steady RMS φ (°) | δ_s at its stop | δ_r at its stop |")
print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
C1 = "Controller 1 (eso-ntd-backstepping)"
for s, extra in [("remus-lawnmower", (f"{C1}, the sea scenario's loop", "remus-lawnmower-sealoop")),
                 ("remus-lawnmower-sea", (f"{C1}, default loop", "remus-lawnmower-sea-default"))]:
    for label, d in [(C1, f"{s}/eso-ntd-backstepping"),
                     (extra[0], f"{extra[1]}/eso-ntd-backstepping"),
                     ("pid-depth-heading (as published)", f"{s}/pid-depth-heading"),
                     ("pid-depth-heading (direct)", f"{s}-direct/pid-depth-heading")]:
        j = json.load(open(os.path.join(tmp, d, "summary.json")))
        sc = tomllib.load(open(os.path.join(tmp, d, "scenario.toml"), "rb"))
        rs = rows(d)
        m = j["metrics"]; t = m["three_d"]
        ct = t["cross_track"]
        legs = on_the_legs(d, sc, rs)
        print(f"| `{s}` | {label} | {j['status']} | {ct['steady_max_abs']:.3g} | {legs:.3g} | {ct['steady_rms']:.3g} "
              f"| {t['y_e']['steady_max_abs']:.3g} | {m['z_e']['steady_max_abs']:.3g} | {m['z_e']['steady_rms']:.3g} "
              f"| {abs(t['roll']['steady_max_abs']) * 57.29577951308232:.2f} "
              f"| {t['roll']['steady_rms'] * 57.29577951308232:.2f} "
              f"| {m['saturation_delta']:.3g} | {t['saturation_delta_r']:.3g} |")
print()
print("On `remus-lawnmower` Controller 1 runs its calm loop (k1 = 1 1/s, ω4 = 0.5 rad/s, the")
print("6-DOF REMUS's default); on `remus-lawnmower-sea` the scenario's (k1 = 0.3, ω4 = 0.1);")
print("\"default loop\" and \"the sea scenario's loop\" swap them.")
print()
print("The diagnosis (steady window t >= 60 s, every 10th sample; V_wz's share of power at")
print("0.5-1.5 rad/s, the encounter band; the stern plane's stop is ±0.26 rad, its level trim")
print("-0.20 rad):")
print()


def band_share(x, dt, lo, hi):
    # The share of the variance of x (evenly sampled every dt s) between lo and hi rad/s,
    # by a direct DFT over the band's bins (numpy-free).
    n = len(x)
    m = sum(x) / n
    x = [v - m for v in x]
    total = sum(v * v for v in x) * n / 2
    acc = 0.0
    for k in range(1, n // 2):
        w = 2 * math.pi * k / (n * dt)
        if lo <= w < hi:
            c = sum(v * math.cos(2 * math.pi * k * i / n) for i, v in enumerate(x))
            s_ = sum(v * math.sin(2 * math.pi * k * i / n) for i, v in enumerate(x))
            acc += c * c + s_ * s_
    return acc / total


print("| loop | steady mean z_e (m) | steady RMS q_d (rad/s) | steady RMS q (rad/s) | δ_s at −stop | δ_s at +stop |")
print("|---|---:|---:|---:|---:|---:|")
for label, d in [("scenario (k1 = 0.3, ω4 = 0.1)", "remus-lawnmower-sea/eso-ntd-backstepping"),
                 ("default (k1 = 1, ω4 = 0.5)", "remus-lawnmower-sea-default/eso-ntd-backstepping")]:
    rs = [r for r in rows(d) if float(r["t"]) >= 60.0]
    n = len(rs)
    mean_z = sum(float(r["z_e"]) for r in rs) / n
    dc = [float(r["delta_cmd"]) for r in rs]
    lo = sum(v <= -0.2617 for v in dc) / n
    hi = sum(v >= 0.2617 for v in dc) / n
    print(f"| {label} | {mean_z:.3g} | {rms(rs, 'q_d', 60.0):.3g} | {rms(rs, 'q', 60.0):.3g} | {lo:.3g} | {hi:.3g} |")
rs = [r for r in rows("remus-lawnmower-sea/eso-ntd-backstepping") if float(r["t"]) >= 60.0][::10]
share = band_share([float(r["V_wz"]) for r in rs], 0.1, 0.5, 1.5)
print()
print(f"V_wz's power at 0.5-1.5 rad/s: {share:.3g} of its variance (every 100th sample).")
print()
print("Six realisations of the sea (`ocean.waves.seed`, steady max |z_e| / steady RMS z_e, m;")
print("pid-depth-heading direct):")
print()
print("| seed | Controller 1 (scenario loop) | Controller 1 (default loop) | pid-depth-heading (direct) |")
print("|---|---:|---:|---:|")
cols = {"a": [], "b": [], "c": []}
for seed in range(1, 7):
    cells = []
    for key, d in [("a", f"seed{seed}/eso-ntd-backstepping"), ("b", f"seed{seed}-default/eso-ntd-backstepping"),
                   ("c", f"seed{seed}/pid-depth-heading")]:
        m = json.load(open(os.path.join(tmp, d, "summary.json")))["metrics"]
        v = (m["z_e"]["steady_max_abs"], m["z_e"]["steady_rms"])
        cols[key].append(v)
        cells.append(f"{v[0]:.3g} / {v[1]:.3g}")
    print(f"| {seed} | " + " | ".join(cells) + " |")


def median(v):
    v = sorted(v)
    return (v[len(v) // 2 - 1] + v[len(v) // 2]) / 2


print("| median | " + " | ".join(f"{median([a for a, _ in cols[k]]):.3g} / {median([b for _, b in cols[k]]):.3g}"
                            for k in "abc") + " |")
print()
print("What the sea gave at the vehicle (Controller 1's run, t >= 60 s, every 10th sample):")
print()
rs = rows("remus-lawnmower-sea/eso-ntd-backstepping")
print("| quantity | RMS |")
print("|---|---:|")
for col, what in [("V_wx", "orbital velocity V_wx (m/s, earth x)"),
                  ("V_wy", "orbital velocity V_wy (m/s, earth y)"),
                  ("V_wz", "orbital velocity V_wz (m/s, down)"),
                  ("eta_p", "pressure head η_p/(ρg) (m)"),
                  ("X_wave", "Froude–Krylov X (N, earth)"),
                  ("Y_wave", "Froude–Krylov Y (N, earth)"),
                  ("Z_wave", "Froude–Krylov Z (N, down)"),
                  ("M_wave", "Froude–Krylov M_y (N·m, earth)"),
                  ("N_wave", "Froude–Krylov M_z (N·m, earth)")]:
    print(f"| {what} | {rms(rs, col, 60.0):.3g} |")
PY
echo "wrote $out"
