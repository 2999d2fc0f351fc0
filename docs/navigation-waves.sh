#!/usr/bin/env bash
# What the SPEC §14 sea does to the navigation filter's channels (issue 23, item 3: the
# analysis before a wave-aware filter): on `ocean-nav` (Hs 2 m, Tp 8 s JONSWAP head seas,
# the path 10–12.5 m deep), the wave-frequency part of the true motion and of the
# readings, per channel, against the channel's noise σ the filter assumes, and the
# filter's mean NIS (1 when consistent). Wave-frequency part: the signal minus its
# centred moving average over one peak period Tp. Writes docs/navigation-waves.md.
# Usage: docs/navigation-waves.sh (from the repository root; under a minute after the
# build). NAV_WAVES_RUNS=N sets the seeds of the Controller 1 table (8).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
out=target/navigation-waves
rm -rf "$out" "$out"-tau-*
# The filter as it is; a run that surfaces still writes its trajectory (exit 1).
# The filter without its wave states (`navigation.waves.mode = "off"`): this is the
# analysis that motivated them, kept reproducible now that `ocean-nav` has them.
off=(--set navigation.waves.mode=off)
target/release/auvpf run ocean-nav "${off[@]}" --every 10 --set ocean.surface=float --out "$out" \
  >/dev/null 2>&1 || true
# Controller 1 over a few seeds (as docs/navigation-study.sh), the output stage on (the
# defaults) and off (the controller gets the filter's own state).
runs=${NAV_WAVES_RUNS:-8}
seeds=(--runs "$runs" --vary ocean.current.seed=seq:101 --vary ocean.waves.seed=seq:201
       --vary sensors.seed=seq:301 --vary disturbance.seed=seq:401 --seed 9 -q)
for tau in default 0; do
  set_tau=()
  [ "$tau" = 0 ] && for ch in theta u w q; do set_tau+=(--set "navigation.output_tau.$ch=0"); done
  target/release/auvpf sweep ocean-nav "${off[@]}" --controllers eso-ntd-backstepping "${seeds[@]}" \
    ${set_tau[@]+"${set_tau[@]}"} --out "$out-tau-$tau" >/dev/null 2>&1 || true
done
python3 - "$out" > docs/navigation-waves.md <<'PY'
import csv, json, math, statistics, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/trajectory.csv")))
summary = json.load(open(f"{out}/summary.json"))
scenario = open(f"{out}/scenario.toml").read()
dt = float(rows[1]["t"]) - float(rows[0]["t"])
tp = 8.0
half = int(round(tp / dt / 2))
col = lambda n: [float(r[n]) for r in rows]
def split(x):
    """(low-frequency, wave-frequency) parts: centred moving average over Tp, rest."""
    n, lf = len(x), []
    pre = [0.0]
    for v in x:
        pre.append(pre[-1] + v)
    for i in range(n):
        a, b = max(0, i - half), min(n, i + half + 1)
        lf.append((pre[b] - pre[a]) / (b - a))
    return lf, [v - l for v, l in zip(x, lf)]
def sd(x):
    m = sum(x) / len(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / len(x))
t = col("t")
start = next(i for i, v in enumerate(t) if v >= 10.0 + tp / 2)
end = len(t) - half
cut = lambda x: x[start:end]
nav = summary["metrics"]["navigation"]
# navigation.noise.<ch> as ocean-nav resolves them from the `typical` sensors (the
# README's datasheet table: sqrt(sd^2 + quantum^2/12)).
noise = {
    "z": 0.010004, "theta": 0.003491, "u": 0.007555, "w": 0.007555, "q": 8.727e-4,
}
units = {"z": "m", "theta": "rad", "u": "m/s", "w": "m/s", "q": "rad/s"}
print("# The SPEC §14 sea seen by the navigation filter (`docs/navigation-waves.sh`)\n")
print("The filter here is the one without its wave states (`navigation.waves.mode = \"off\"`, "
      "the 15-state filter): the analysis that led to them.\n")
print(f"`ocean-nav` (waves Hs 2 m, Tp 8 s, head seas; `ocean.surface = \"float\"` so the run "
      f"is not cut short), {t[start]:.0f}–{t[end - 1]:.0f} s, every {dt * 1000:.0f} ms. "
      "Wave-frequency (WF) part: the signal minus its centred moving average over Tp. "
      "σ_filter: the measurement noise the filter assumes (`navigation.noise.<ch>`).\n")
print("| channel | WF sd of the truth | WF sd of the reading | reading − truth sd | σ_filter | "
      "(reading − truth) / σ_filter | RMS error, to the controller | RMS error, filter state | raw RMS error | mean NIS |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for ch in ["z", "theta", "u", "w", "q"]:
    truth, meas = col(ch), col(f"{ch}_meas")
    _, wf_t = split(truth)
    _, wf_m = split(meas)
    err = [m - v for m, v in zip(meas, truth)]
    nis = nav["nis_mean"][ch]
    print(f"| {ch} ({units[ch]}) | {sd(cut(wf_t)):.4g} | {sd(cut(wf_m)):.4g} | "
          f"{sd(cut(err)):.4g} | {noise[ch]:.4g} | {sd(cut(err)) / noise[ch]:.3g} | "
          f"{nav['rms'][ch]:.4g} | {nav['filter_rms'][ch]:.4g} | {nav['raw_rms'][ch]:.4g} | "
          f"{'n/a' if nis is None else f'{nis:.3g}'} |")
vx, vz = col("V_wx"), col("V_wz")
print(f"\nOrbital velocity at the hull centre (earth axes): sd V_wx {sd(cut(vx)):.3g} m/s, "
      f"V_wz {sd(cut(vz)):.3g} m/s. NEES of the six states in its χ²₆ 95 % band: "
      f"{100 * (nav['nees_in_band'] or 0):.1f} % of the samples after 10 s "
      f"(mean {nav['nees_mean'] or float('nan'):.3g}; 6 when consistent).")
def lost(r):
    return r["status"] != "ok" or r["z_e.steady_max_abs"] in ("", "nan")
print("\nController 1 on `ocean-nav` over the seeds of `docs/navigation-study.sh` (the first "
      "ones), steady max |z_e|, a surfaced run counted as lost:\n")
print("| output stage | runs | median (m) | within 0.2 m | surfaced |")
print("|---|---:|---:|---:|---:|")
for tau, name in [("default", "on (`output_tau` 2 s on θ, u, w, q: the defaults)"),
                  ("0", "off (`output_tau.* = 0`: the filter's own state)")]:
    rs = list(csv.DictReader(open(f"{out}-tau-{tau}/runs.csv")))
    v = sorted(math.inf if lost(r) else float(r["z_e.steady_max_abs"]) for r in rs)
    med = statistics.median(v)
    print(f"| {name} | {len(v)} | {'lost' if math.isinf(med) else f'{med:.3g}'} | "
          f"{sum(x <= 0.2 for x in v)} | {sum(r['status'] != 'ok' for r in rs)} |")
PY
cat docs/navigation-waves.md
