#!/usr/bin/env bash
# The browser playground's numbers for the README ("In the browser"): the time of a
# clean build of the module (what CI pays), its size (raw and gzip -9), the time to
# simulate `uncertain` (150 001 samples, every 10th
# recorded, as the page does) in headless Chromium against the same code as a native
# release binary, on this machine, medians of REPEAT runs each, taken in alternation
# (page, native, page, native, ...) so a drift of the machine's speed hits both; three
# 3-D runs in one go, page and native; the page's load and 3-D times from the browser
# test (its "page timing" line).
#   scripts/web-numbers.sh [REPEAT]      (default 11)
# Needs what the browser test needs: the wasm32 target, chromium and chromium-driver,
# and an `auvpf` binary ($AUVPF_BIN or target/{debug,release}/auvpf) for serve-web.
# Also writes docs/web-playground.png and docs/web-playground-3d.png, the README's
# screenshots.
set -euo pipefail
cd "$(dirname "$0")/.."
REPEAT=${1:-11}
TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
export CARGO_TARGET_DIR=$TARGET_DIR
MANIFEST=crates/auvpf-web/Cargo.toml

echo "== machine"
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "$(rustc --version); $(chromium --version 2>/dev/null | head -1)"

echo "== build"
CLEAN=$(mktemp -d)
trap 'rm -rf "$CLEAN"' EXIT
T0=$SECONDS
CARGO_TARGET_DIR="$CLEAN" cargo build --quiet --locked --release \
  --manifest-path "$MANIFEST" --target wasm32-unknown-unknown --lib
echo "clean build of the module (empty target directory): $((SECONDS - T0)) s"
rm -rf "$CLEAN"
scripts/build-web.sh
WASM=web/dist/auvpf_web.wasm
raw=$(wc -c <"$WASM")
gz=$(gzip -9 -c "$WASM" | wc -c)
echo "auvpf_web.wasm: $raw bytes ($((raw / 1024)) KiB), gzip -9: $gz bytes ($((gz / 1024)) KiB)"

# Each sample is the median of 3 runs in one process (one page): the first run of a fresh
# page also pays the engine's tier-up from baseline to optimised code.
echo "== time to simulate uncertain (median of $REPEAT samples each, alternating)"
cargo build --quiet --locked --release --manifest-path "$MANIFEST" --example native_run
cargo test --quiet --locked --release --manifest-path "$MANIFEST" --test browser --no-run
NATIVE="$TARGET_DIR/release/examples/native_run"
page=()
native=()
for _ in $(seq "$REPEAT"); do
  line=$(AUVPF_WEB_REPEAT=3 cargo test --quiet --locked --release --manifest-path "$MANIFEST" \
    --test browser -- --ignored --exact page_speed --nocapture 2>/dev/null | grep '"median_ms"')
  page+=("$(echo "$line" | python3 -c 'import json,sys; print(json.load(sys.stdin)["median_ms"])')")
  line=$("$NATIVE" uncertain --repeat 3)
  native+=("$(echo "$line" | python3 -c 'import json,sys; print(json.load(sys.stdin)["median_ms"])')")
done
python3 - "${page[*]}" "${native[*]}" <<'EOF'
import statistics, sys
page = [float(x) for x in sys.argv[1].split()]
native = [float(x) for x in sys.argv[2].split()]
ratios = [p / n for p, n in zip(page, native)]
mp, mn = statistics.median(page), statistics.median(native)
print(f"page (Chromium, wasm32): median {mp:.1f} ms  (min {min(page):.1f}, max {max(page):.1f})")
print(f"native release binary:   median {mn:.1f} ms  (min {min(native):.1f}, max {max(native):.1f})")
print(f"page / native, pair by pair: median {statistics.median(ratios):.2f} "
      f"(min {min(ratios):.2f}, max {max(ratios):.2f})")
print(f"150 s simulated: {150e3 / mp:.0f}x real time in the page, {150e3 / mn:.0f}x natively")
EOF

# A 3-D run (SPEC §17) is computed whole by the page's first step (crates/auvpf-web/src/
# lane.rs): the time the page does not respond. Median of 3 in one page, then natively.
echo "== 3-D runs in one go (median of 3): the page, then natively"
for sc in remus-helix remus-lawnmower-sea remus-mss-waypoints; do
  AUVPF_WEB_SCENARIO=$sc AUVPF_WEB_REPEAT=3 cargo test --quiet --locked --release \
    --manifest-path "$MANIFEST" --test browser -- --ignored --exact page_speed --nocapture \
    2>/dev/null | grep '"median_ms"'
  "$NATIVE" "$sc" --repeat 3
done

echo "== screenshots: docs/web-playground.png and docs/web-playground-3d.png (the browser test's, after its compare step and its remus-helix run)"
out=$(AUVPF_WEB_SCREENSHOT="$PWD/docs/web-playground.png" \
  AUVPF_WEB_SCREENSHOT_3D="$PWD/docs/web-playground-3d.png" cargo test --quiet --locked --release \
  --manifest-path "$MANIFEST" --test browser -- --exact \
  the_playground_runs_the_real_simulator_in_chromium 2>&1) || { echo "$out"; exit 1; }
echo "$out" | grep -E 'page timing|CLI'
