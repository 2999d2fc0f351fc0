#!/usr/bin/env bash
# The README's "3-D navigation" table (issue 25 item 5, issue 23): on remus-lawnmower-nav
# (the lawnmower at sea with the `typical` sensors on twelve channels), Controller 1
# (eso-ntd-backstepping) and pid-depth-heading fed the raw held readings
# (navigation.kind = "none") or the 3-D navigator's estimate ("ekf"), over sensor seeds
# 1-3; and the navigator's own figures (NEES in band, RMS against the raw readings).
# Writes docs/study-navigation3d.md. Usage: docs/navigation3d.sh (from the repository
# root; about two minutes on 2 cores after the build).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
bin=target/release/auvpf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=docs/study-navigation3d.md
for seed in 1 2 3; do
  for nav in none ekf; do
    "$bin" compare remus-lawnmower-nav --controllers eso-ntd-backstepping,pid-depth-heading \
      --set sensors.seed=$seed --set navigation.kind=$nav \
      --out "$tmp/$nav-$seed" --every 1000 >/dev/null
  done
done
python3 - "$tmp" >"$out" <<'PY'
import json, os, sys
tmp = sys.argv[1]
seeds = [1, 2, 3]
ctrls = [("Controller 1 (eso-ntd-backstepping)", "eso-ntd-backstepping"),
         ("pid-depth-heading", "pid-depth-heading")]
def summary(nav, seed, c):
    return json.load(open(os.path.join(tmp, f"{nav}-{seed}", c, "summary.json")))
print("# 3-D navigation: raw sensors vs the 3-D navigator on `remus-lawnmower-nav` (`docs/navigation3d.sh`)")
print()
print("`remus-lawnmower-nav` is `remus-lawnmower-sea` (10 m deep, 6 legs of 150 m, 0.3 m/s cross")
print("current, H_s = 1 m short-crested sea, depth cell ideal) with `sensors.preset = \"typical\"`")
print("on the twelve channels (INS x, y 50 Hz drifting; depth 10 Hz; AHRS φ θ ψ 50 Hz; DVL u v w")
print("7 Hz, 0.1 s late; gyros p q r 50 Hz drifting) and `[navigation] kind = \"ekf\"`,")
print("`estimate_current = true`. \"raw\": the same run with `navigation.kind = \"none\"` (the")
print("controller reads the held, delayed readings). Steady window t >= 60 s; m; each cell is")
print("seeds 1 / 2 / 3 of `sensors.seed`.")
print()
print("| controller | controller reads | status | steady max √(y_e²+z_e²) | steady max \\|y_e\\| | steady max \\|z_e\\| |")
print("|---|---|---|---:|---:|---:|")
for label, c in ctrls:
    for nav, what in [("none", "raw readings"), ("ekf", "3-D navigator")]:
        cells = {"status": [], "ct": [], "ye": [], "ze": []}
        for s in seeds:
            j = summary(nav, s, c)
            m = j["metrics"]; t = m["three_d"]
            cells["status"].append(j["status"])
            cells["ct"].append(t["cross_track"]["steady_max_abs"])
            cells["ye"].append(t["y_e"]["steady_max_abs"])
            cells["ze"].append(m["z_e"]["steady_max_abs"])
        f = lambda v: " / ".join("n/a" if x is None else f"{x:.3g}" for x in v)
        print(f"| {label} | {what} | {' / '.join(cells['status'])} | {f(cells['ct'])} | {f(cells['ye'])} | {f(cells['ze'])} |")
print()
print("The navigator's own figures (Controller 1's runs; NEES of the twelve vehicle states in")
print("its χ²₁₂ 95 % band from 10 s on; RMS of estimate − truth and of reading − truth over the")
print("whole run), seeds 1 / 2 / 3:")
print()
names = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
print("| | NEES in band | " + " | ".join(names) + " |")
print("|---|---:|" + "---:|" * len(names))
rows = {"filter": [], "raw": []}
band = []
for s in seeds:
    n = summary("ekf", s, "eso-ntd-backstepping")["metrics"]["navigation"]
    band.append(n["nees_in_band"])
    l = n["lateral"]
    get = lambda key, lat: [ (l[lat] if k in l[lat] else n[key])[k] for k in names]
    rows["filter"].append(get("rms", "rms"))
    rows["raw"].append(get("raw_rms", "raw_rms"))
for what in ["filter", "raw"]:
    cells = [" / ".join(f"{rows[what][i][j]:.2g}" for i in range(len(seeds))) for j in range(len(names))]
    b = " / ".join(f"{x:.2f}" for x in band) if what == "filter" else ""
    print(f"| RMS {what} | {b} | " + " | ".join(cells) + " |")
PY
echo "wrote $out"
