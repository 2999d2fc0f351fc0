#!/usr/bin/env bash
# Builds the browser playground into web/dist (or DIR): the WebAssembly module
# (crates/auvpf-web, release, wasm32-unknown-unknown) and the page's static files from
# web/. Serve the directory with `auvpf serve-web` or any static file server.
#   scripts/build-web.sh [DIR]
# Needs the wasm32 target: `rustup target add wasm32-unknown-unknown`.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-web/dist}
if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  echo "error: the wasm32-unknown-unknown target is not installed; run" \
    "\`rustup target add wasm32-unknown-unknown\`" >&2
  exit 1
fi
# The repository's target directory unless told otherwise, so the dependencies the
# native build compiled are not compiled again for the build scripts.
TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
CARGO_TARGET_DIR="$TARGET_DIR" cargo build --quiet --locked --release \
  --manifest-path crates/auvpf-web/Cargo.toml --target wasm32-unknown-unknown --lib
WASM="$TARGET_DIR/wasm32-unknown-unknown/release/auvpf_web.wasm"
# A fresh directory, filled under a temporary name and renamed: never half a page.
TMP="$OUT.tmp.$$"
rm -rf "$TMP"
mkdir -p "$TMP"
cp web/index.html web/style.css web/app.js web/auvpf.js web/plot.js web/worker.js "$TMP"/
cp "$WASM" "$TMP"/auvpf_web.wasm
rm -rf "$OUT"
mv "$TMP" "$OUT"
echo "wrote $OUT (auvpf_web.wasm: $(wc -c <"$OUT/auvpf_web.wasm") bytes)"
