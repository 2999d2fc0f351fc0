#!/usr/bin/env bash
# The README's "3-D at sea" table and figures (issue 25): `auvpf compare` of Controller 1
# (eso-ntd-backstepping) and pid-depth-heading (as published, and without its reference
# models) on remus-lawnmower-sea (the lawnmower under a 1 m short-crested sea) and, for
# reference, on the calm remus-lawnmower; plus what the sea gave at the vehicle (rms
# orbital velocity per earth axis, rms pressure head, rms wave loads). Writes
# docs/study-3d-sea.md and docs/remus-lawnmower-sea-{horizontal,depth}.png.
# Usage: docs/three-d-sea.sh (from the repository root; about two minutes on 2 cores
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
for s in ["remus-lawnmower", "remus-lawnmower-sea"]:
    for label, d in [("Controller 1 (eso-ntd-backstepping)", f"{s}/eso-ntd-backstepping"),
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
