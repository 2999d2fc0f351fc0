#!/usr/bin/env bash
# What in the EKF's estimate costs Controller 1 against the floor (issue 23 item 4,
# the README's "Navigation" section; brief nav5): on the SPEC §11 sea, the error of
# what the controller gets (`*_nav`, the output stage) against the truth, split in
# frequency bands, beside the filter's own predicted sd; how the held median moves
# when each channel's output stage is changed; and on the sea as it is (SPEC §14),
# the start, and how the runs that the disturbance states' wide prior of before surfaced
# lost the path. The navigation study's seeds (docs/navigation-study.sh). Writes
# docs/navigation-diagnosis.md.
# Usage: docs/navigation-diagnosis.sh (from the repository root; about two minutes once
# built). NAV_DIAG_RUNS=N the seeds (16).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/navigation-diagnosis
runs=${NAV_DIAG_RUNS:-16}
rm -rf "$out"
mkdir -p "$out"
legacy=(--set ocean.waves.kinematics=false --set sensors.z.kind=ideal --set ocean.surface=none)
seeds() { echo --set ocean.current.seed=$((100 + $1)) --set ocean.waves.seed=$((200 + $1)) \
  --set sensors.seed=$((300 + $1)) --set disturbance.seed=$((400 + $1)); }
for i in $(seq 1 "$runs"); do
  # shellcheck disable=SC2046
  "$auvpf" run ocean-nav "${legacy[@]}" $(seeds "$i") --out "$out/legacy-ekf-$i" >/dev/null 2>&1 || true
  # shellcheck disable=SC2046
  "$auvpf" run ocean-nav "${legacy[@]}" $(seeds "$i") --set navigation.kind=truth \
    --out "$out/legacy-truth-$i" >/dev/null 2>&1 || true
  # shellcheck disable=SC2046
  "$auvpf" run ocean-nav $(seeds "$i") --out "$out/now-ekf-$i" >/dev/null 2>&1 || true
  # The disturbance states' wide prior of before 2026-12-25 (README, "The disturbance
  # states' initial uncertainty"), whose runs surfaced on some of these seeds.
  # shellcheck disable=SC2046
  "$auvpf" run ocean-nav $(seeds "$i") --set navigation.initial.d_u=0.5 \
    --set navigation.initial.d_w=0.5 --set navigation.initial.d_q=0.2 \
    --out "$out/now-wide-$i" >/dev/null 2>&1 || true
  # shellcheck disable=SC2046
  "$auvpf" run ocean-nav $(seeds "$i") --set navigation.kind=truth \
    --out "$out/now-truth-$i" >/dev/null 2>&1 || true
done
sweep() { name=$1; shift; "$auvpf" sweep ocean-nav --controllers eso-ntd-backstepping --runs "$runs" \
  --vary ocean.current.seed=seq:101 --vary ocean.waves.seed=seq:201 --vary sensors.seed=seq:301 \
  --vary disturbance.seed=seq:401 --seed 9 -q "${legacy[@]}" "$@" --out "$out/sweep-$name" \
  >/dev/null 2>&1 || true; }
sweep defaults
sweep truth --set navigation.kind=truth
for c in theta u w q; do sweep "tau0-$c" --set navigation.output_tau.$c=0; done
for t in 0.3 1 3; do sweep "tau-u-$t" --set navigation.output_tau.u=$t; done
sweep tau-all-1 --set navigation.output_tau.theta=1 --set navigation.output_tau.u=1 \
  --set navigation.output_tau.w=1 --set navigation.output_tau.q=1
sweep tau-all-4 --set navigation.output_tau.theta=4 --set navigation.output_tau.u=4 \
  --set navigation.output_tau.w=4 --set navigation.output_tau.q=4
python3 - "$out" "$runs" > docs/navigation-diagnosis.md <<'PY'
import csv, json, math, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
def load(run):
    try:
        return list(csv.DictReader(open(f"{out}/{run}/trajectory.csv")))
    except FileNotFoundError:
        return []
def status(run):
    return json.load(open(f"{out}/{run}/summary.json"))["status"]
def steady(run):
    d = json.load(open(f"{out}/{run}/summary.json"))
    if d["status"] != "ok":
        return math.inf
    return d["metrics"]["z_e"]["steady_max_abs"]
def lowpass(x, dt, fc):
    # First order forward then backward (zero phase), cut-off fc Hz.
    a = dt / (dt + 1 / (2 * math.pi * fc))
    y = [x[0]]
    for v in x[1:]:
        y.append(y[-1] + a * (v - y[-1]))
    z = [y[-1]]
    for v in reversed(y[:-1]):
        z.append(z[-1] + a * (v - z[-1]))
    return z[::-1]
def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else math.nan
states = ["z", "theta", "u", "w", "q"]
unit = {"z": "m", "theta": "rad", "u": "m/s", "w": "m/s", "q": "rad/s"}
held = [i for i in range(1, runs + 1) if steady(f"legacy-ekf-{i}") <= 1.0]
print(f"Controller 1 (Table 4 gains), the navigation study's seeds 1–{runs}. Written by "
      "docs/navigation-diagnosis.sh.\n")
print(f"**The SPEC §11 sea: what the controller gets minus the truth, t ≥ 50 s**, over the "
      f"{len(held)} of {runs} EKF runs that hold the path (steady max |z_e| ≤ 1 m; the "
      "others tumble). Median over those runs of each RMS; bands by zero-phase first-order "
      "filters; the filter's own sd is √P of its state (no output stage); the truth's own "
      "sd is that of the true state's 0.05–1 Hz band (the waves' motion).\n")
print("| state | mean | RMS | < 0.05 Hz | 0.05–1 Hz | > 1 Hz | step per 10 ms | filter's √P | truth's 0.05–1 Hz sd |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
table = {s: [] for s in states}
for i in held:
    r = [x for x in load(f"legacy-ekf-{i}") if float(x["t"]) >= 50]
    dt = float(r[1]["t"]) - float(r[0]["t"])
    for s in states:
        e = [float(x[s + "_nav"]) - float(x[s]) for x in r]
        lo, mid = lowpass(e, dt, 0.05), lowpass(e, dt, 1.0)
        truth = [float(x[s]) for x in r]
        tl, tm = lowpass(truth, dt, 0.05), lowpass(truth, dt, 1.0)
        table[s].append((statistics.fmean(e), rms(e), rms(lo), rms([a - b for a, b in zip(mid, lo)]),
                         rms([a - b for a, b in zip(e, mid)]), rms([e[k + 1] - e[k] for k in range(len(e) - 1)]),
                         math.sqrt(statistics.fmean(float(x["P_" + s]) for x in r)),
                         rms([a - b for a, b in zip(tm, tl)])))
for s in states:
    if not table[s]:
        continue
    cols = [statistics.median(c[k] for c in table[s]) for k in range(8)]
    print(f"| {s} ({unit[s]}) | " + " | ".join(f"{v:.2g}" for v in cols) + " |")
print()
def sweep(name):
    rows = list(csv.DictReader(open(f"{out}/sweep-{name}/runs.csv")))
    v = [float(r["z_e.steady_max_abs"]) if r["status"] == "ok" and r["z_e.steady_max_abs"] not in ("", "nan")
         else math.inf for r in rows]
    h = [x for x in v if x <= 1.0]
    return statistics.median(v), len(v) - len(h), (statistics.median(h) if h else math.inf), len(v)
def g(x):
    return "lost" if math.isinf(x) else f"{x:.3g}"
print(f"**The SPEC §11 sea: the output stage per channel** (`navigation.output_tau.<ch>`, s; "
      f"the defaults θ, u, w, q 2 s), {runs} seeds: steady max |z_e| (m)\n")
print("| setting | median | off by > 1 m | median of the others |")
print("|---|---:|---:|---:|")
for name, label in [("truth", "the floor (`kind = \"truth\"`)"), ("defaults", "EKF, defaults"),
                    ("tau0-theta", "θ 0"), ("tau0-u", "u 0"), ("tau0-w", "w 0"), ("tau0-q", "q 0"),
                    ("tau-u-0.3", "u 0.3"), ("tau-u-1", "u 1"), ("tau-u-3", "u 3"),
                    ("tau-all-1", "θ, u, w, q 1"), ("tau-all-4", "θ, u, w, q 4")]:
    m, lost, mh, n = sweep(name)
    print(f"| {label} | {g(m)} | {lost} of {n} | {g(mh)} |")
print()
print(f"**The sea as it is (SPEC §14): the start**, seeds 1–{runs}: the pitch "
      "torque's share of 0–10 s at its limit and the largest |θ| in 0–3 s, the EKF (the "
      "defaults), the EKF with the wide disturbance prior of before (`initial.d_u, d_w, "
      "d_q = 0.5, 0.5, 0.2`) and the floor on the same seed\n")
print("| seed | EKF | EKF, wide prior | floor | F_q at its limit 0–10 s (EKF / wide / floor) | max \\|θ\\| 0–3 s, rad (EKF / wide / floor) |")
print("|---:|---|---|---|---:|---:|")
def early(run):
    r = load(run)
    first = [x for x in r if float(x["t"]) < 10]
    sat = sum(abs(float(x["F_q"])) >= 0.999 * max(abs(float(y["F_q"])) for y in first) for x in first) / len(first)
    th = max(abs(float(x["theta"])) for x in r if float(x["t"]) < 3)
    return sat, th
for i in range(1, runs + 1):
    e, w, t = status(f"now-ekf-{i}"), status(f"now-wide-{i}"), status(f"now-truth-{i}")
    (se, te), (sw, tw), (sf, tf) = early(f"now-ekf-{i}"), early(f"now-wide-{i}"), early(f"now-truth-{i}")
    print(f"| {i} | {e} | {w} | {t} | {se:.0%} / {sw:.0%} / {sf:.0%} | {te:.2f} / {tw:.2f} / {tf:.2f} |")
PY
