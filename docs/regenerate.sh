#!/usr/bin/env bash
# Regenerates the figures and tables shown in README.md from the built-in scenarios.
# Usage: docs/regenerate.sh   (from the repository root; about two minutes on 2 cores once
# built, most of it the 1000-run sweep of the README's worked example)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
auvpf=target/release/auvpf
out=target/docs-runs
rm -rf "$out"

# The paper's comparisons (README "Reproducing the paper").
for s in nominal uncertain case1 case2; do
  "$auvpf" compare "$s" --out "$out/$s-compare" >/dev/null
  cp "$out/$s-compare/comparison.md" "docs/comparison-$s.md"
done

# Figures of the uncertain comparison (Figs. 8, 9, 11, 12 of the paper), drawn by --plot from
# every simulated sample (full-rate envelopes), not from the 100 Hz trajectory.csv.
"$auvpf" compare uncertain --out "$out/uncertain-plot" --plot >/dev/null 2>&1
for f in path errors inputs estimation_errors; do
  cp "$out/uncertain-plot/plots/$f.png" "docs/uncertain-${f//_/-}.png"
done

# Fig. 22: observer bandwidth 20 vs 500 rad/s under Case 2 noise, around the switch at 75 s,
# recorded at every sample (--every 1) so that the per-sample noise is drawn, not aliased.
"$auvpf" compare case2 high-bandwidth --every 1 --out "$out/fig22" >/dev/null
"$auvpf" plot "$out/fig22" --window 70:85 --out "$out/fig22-plots" >/dev/null 2>&1
cp "$out/fig22-plots/uncertainties.png" docs/fig22-bandwidth.png
cp "$out/fig22-plots/estimation_errors.png" docs/fig22-estimation-errors.png
cp "$out/fig22/comparison.md" docs/comparison-bandwidth.md

# The README's worked sweep: 1000 perturbed plants, one of which never settles.
vary=()
for k in m11 m22 m33 d11 d22 d33 dw2 dw3; do vary+=(--vary "plant.scale.$k=uniform:0.7:1.3"); done
"$auvpf" sweep uncertain --runs 1000 --seed 2022 "${vary[@]}" --out "$out/sweep" -q
"$auvpf" plot "$out/sweep" --out "$out/sweep-plots" >/dev/null 2>&1
cp "$out/sweep-plots/hist_z_e_steady_max_abs.png" docs/sweep-hist-z_e-steady-max-abs.png
cp "$out/sweep-plots/scatter_z_e_steady_max_abs_vs_plant_scale_m11.png" \
  docs/sweep-z_e-steady-max-abs-vs-m11.png
echo "regenerated docs/*.png and docs/comparison-*.md"

# The Part II studies (README: REMUS 100, At sea, Guidance laws).
docs/studies.sh

# SPEC §16 (README: Supervision and faults).
docs/faults-study.sh
