#!/usr/bin/env bash
# The README's "3-D scenarios" table (issue 25 phase B): `auvpf compare` of Controller 1
# (eso-ntd-backstepping) and pid-depth-heading on remus-helix, remus-lawnmower and
# remus-mss-waypoints, plus pid-depth-heading without its reference models (the heading
# and depth filters off). Writes docs/study-3d-scenarios.md. Usage: docs/three-d-compare.sh
# (from the repository root; about a minute on 2 cores after the build).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
bin=target/release/auvpf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=docs/study-3d-scenarios.md
for s in remus-helix remus-lawnmower remus-mss-waypoints; do
  "$bin" compare "$s" --controllers eso-ntd-backstepping,pid-depth-heading \
    --out "$tmp/$s" --every 10 >"$tmp/$s.md"
  "$bin" compare "$s" --controllers pid-depth-heading \
    --set controller.heading.reference_filter=false --set controller.pid.reference_filter=false \
    --out "$tmp/$s-direct" --every 10 >/dev/null
done
# Why the lawnmower misses in its turns: the same run with a 25° stern-plane limit.
"$bin" run remus-lawnmower --set vehicle.actuators.delta_max=0.4363323129985824 \
  --out "$tmp/lawnmower-25deg" --every 10 -q
python3 - "$tmp" >"$out" <<'PY'
import csv, json, math, os, sys, tomllib
tmp = sys.argv[1]


def on_the_legs(d):
    """Lawnmower only: max √(y_e²+z_e²) for t >= steady_after on the legs, from 20 m
    after each turn to the leg's end (every 10th sample of trajectory.csv)."""
    sc = tomllib.load(open(os.path.join(tmp, d, "scenario.toml"), "rb"))
    p = sc["path"]
    if p["kind"] != "lawnmower":
        return None
    period = p["leg_length"] + math.pi * p["spacing"] / 2
    worst = 0.0
    for row in csv.DictReader(open(os.path.join(tmp, d, "trajectory.csv"))):
        t, w = float(row["t"]), float(row["omega"])
        tau = w % period
        if t >= sc["steady_after"] and w > 20 and 20 < tau < p["leg_length"]:
            worst = max(worst, math.hypot(float(row["y_e"]), float(row["z_e"])))
    return worst


print("# 3-D scenarios: Controller 1 vs pid-depth-heading (`docs/three-d-compare.sh`)")
print()
print("Steady window: t >= `steady_after` = 60 s of each scenario. Distances in m, roll in")
print("degrees; `pid-depth-heading (direct)` is the same controller with")
print("`controller.heading.reference_filter = false` and `controller.pid.reference_filter = false`;")
print("\"on the legs\" (lawnmower only): from 20 m after each turn to the leg's end, t >= 60 s,")
print("from every 10th sample.")
print()
print("| scenario | controller | status | steady max √(y_e²+z_e²) | on the legs | steady RMS √(y_e²+z_e²) | steady max \\|y_e\\| | steady max \\|z_e\\| | max √(y_e²+z_e²) | steady max \\|φ\\| (°) |")
print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|")
for s in ["remus-helix", "remus-lawnmower", "remus-mss-waypoints"]:
    for label, d in [("Controller 1 (eso-ntd-backstepping)", f"{s}/eso-ntd-backstepping"),
                     ("pid-depth-heading (as published)", f"{s}/pid-depth-heading"),
                     ("pid-depth-heading (direct)", f"{s}-direct/pid-depth-heading")]:
        j = json.load(open(os.path.join(tmp, d, "summary.json")))
        m = j["metrics"]; t = m["three_d"]
        ct = t["cross_track"]
        legs = on_the_legs(d)
        legs = "–" if legs is None else f"{legs:.3g}"
        print(f"| `{s}` | {label} | {j['status']} | {ct['steady_max_abs']:.3g} | {legs} | {ct['steady_rms']:.3g} "
              f"| {t['y_e']['steady_max_abs']:.3g} | {m['z_e']['steady_max_abs']:.3g} | {ct['max_abs']:.3g} "
              f"| {abs(t['roll']['steady_max_abs']) * 57.29577951308232:.2f} |")


def stern_plane(d):
    """Lawnmower: the share of the samples (t >= steady_after, every 10th) with the stern
    plane at its angle limit, inside the turns and on the legs."""
    sc = tomllib.load(open(os.path.join(tmp, d, "scenario.toml"), "rb"))
    p, limit = sc["path"], sc["vehicle"]["actuators"]["delta_max"]
    period = p["leg_length"] + math.pi * p["spacing"] / 2
    turn, leg = [0, 0], [0, 0]
    for row in csv.DictReader(open(os.path.join(tmp, d, "trajectory.csv"))):
        t, w = float(row["t"]), float(row["omega"])
        if t < sc["steady_after"]:
            continue
        inside = w % period > p["leg_length"] and w < (p["legs"] - 1) * period
        acc = turn if inside else leg
        acc[0] += abs(float(row["delta"])) >= limit * (1 - 1e-9)
        acc[1] += 1
    return turn[0] / max(turn[1], 1), leg[0] / max(leg[1], 1)


print()
print("**Why Controller 1 misses on the lawnmower's turns.** The stern plane runs into its")
print("angle limit inside the 10 m-radius turns (the roll and the sway of the turn couple into")
print("pitch and heave), and a saturated fin cannot hold the depth; the same run with a 25°")
print("limit shows what is left: the curvature steps where the legs meet the turns.")
print()
print("| `remus-lawnmower`, Controller 1 | stern plane at its limit: turns | on the legs | steady max √(y_e²+z_e²) | steady max \\|y_e\\| | steady max \\|z_e\\| |")
print("|---|---:|---:|---:|---:|---:|")
for label, d in [("stern-plane limit 15° (the REMUS's)", "remus-lawnmower/eso-ntd-backstepping"),
                 ("stern-plane limit 25°", "lawnmower-25deg")]:
    m = json.load(open(os.path.join(tmp, d, "summary.json")))["metrics"]
    turn, leg = stern_plane(d)
    print(f"| {label} | {turn:.0%} | {leg:.0%} | {m['three_d']['cross_track']['steady_max_abs']:.3g} "
          f"| {m['three_d']['y_e']['steady_max_abs']:.3g} | {m['z_e']['steady_max_abs']:.3g} |")
PY
echo "wrote $out"
