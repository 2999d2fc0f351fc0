#!/usr/bin/env bash
# SHA-256 of every built-in scenario's outputs and of the comparison.md of `auvpf compare uncertain` and
# `compare case1`: the bytes a change that claims "same results" must keep (issue 31).
#   scripts/scenario-hashes.sh [BIN]           prints the table (BIN: default the release
#                                              build, target/release/auvpf)
#   scripts/scenario-hashes.sh --check [BIN]   compares it with docs/scenario-hashes.txt
#                                              and exits 1 naming every line that differs
# A line per file: scenario, exit status of `auvpf run`, file, hash. trajectory.csv,
# summary.json and scenario.toml of each run (manifest.json is left out: it names the
# build). Regenerate the committed table only for a change of results made on purpose:
#   scripts/scenario-hashes.sh > docs/scenario-hashes.txt
set -euo pipefail
cd "$(dirname "$0")/.."
CHECK=
if [ "${1:-}" = --check ]; then CHECK=1; shift; fi
BIN=${1:-target/release/auvpf}
[ -x "$BIN" ] || { echo "no binary at $BIN (cargo build --release -p auvpf-cli)" >&2; exit 2; }
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
table() {
  for s in $("$BIN" scenarios | awk '{print $1}'); do
    status=0
    "$BIN" run "$s" --out "$WORK/$s" >/dev/null 2>&1 || status=$?
    for f in trajectory.csv summary.json scenario.toml; do
      if [ -f "$WORK/$s/$f" ]; then
        echo "$s exit=$status $f $(sha256sum < "$WORK/$s/$f" | cut -d' ' -f1)"
      else
        echo "$s exit=$status $f missing"
      fi
    done
    rm -rf "${WORK:?}/$s"
  done
  for c in uncertain case1; do
    "$BIN" compare "$c" --out "$WORK/compare-$c" >/dev/null 2>&1
    echo "compare-$c exit=0 comparison.md $(sha256sum < "$WORK/compare-$c/comparison.md" | cut -d' ' -f1)"
  done
}
if [ -z "$CHECK" ]; then
  table
  exit 0
fi
table > "$WORK/now.txt"
if diff -u docs/scenario-hashes.txt "$WORK/now.txt" > "$WORK/diff.txt"; then
  echo "every built-in scenario and both compare outputs: the same bytes as docs/scenario-hashes.txt"
else
  echo "differs from docs/scenario-hashes.txt (- committed, + now):" >&2
  grep '^[-+][^-+]' "$WORK/diff.txt" >&2
  exit 1
fi
