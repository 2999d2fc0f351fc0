#!/usr/bin/env bash
# Regenerates the figures and tables shown in README.md from the built-in scenarios.
# Usage: docs/regenerate.sh   (from the repository root; takes about ten seconds)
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

# Figures of the uncertain comparison (Figs. 8, 9, 11 of the paper).
"$auvpf" plot "$out/uncertain-compare" --out "$out/uncertain-plots" >/dev/null
for f in path errors inputs; do cp "$out/uncertain-plots/$f.png" "docs/uncertain-$f.png"; done

# Fig. 22: observer bandwidth 20 vs 500 rad/s under Case 2 noise, around the switch at 75 s.
"$auvpf" compare case2 high-bandwidth --out "$out/fig22" >/dev/null
"$auvpf" plot "$out/fig22" --window 70:85 --out "$out/fig22-plots" >/dev/null
cp "$out/fig22-plots/uncertainties.png" docs/fig22-bandwidth.png
cp "$out/fig22/comparison.md" docs/comparison-bandwidth.md
echo "regenerated docs/*.png and docs/comparison-*.md"
