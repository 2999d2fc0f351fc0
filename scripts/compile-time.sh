#!/usr/bin/env bash
# Release compile time of one crate at two or more commits, side by side: each commit is
# checked out into a temporary worktree and built from a fresh target directory with
# `cargo build --release -j1 -p CRATE --timings`, all builds at once (one core each, so
# pass at most as many commits as the machine has cores for comparable figures), and
# cargo's own per-unit durations are printed for every auvpf crate that was built.
#   scripts/compile-time.sh [-p CRATE] REV REV [REV ...]     (CRATE: default auvpf-sim)
# The builds compile the third-party dependencies too (fresh target directories: that is
# what a clean clone pays); only the auvpf rows compare the commits. Takes as long as the
# slowest build (about 4-7 minutes for auvpf-sim on a 2-core guest).
set -euo pipefail
cd "$(dirname "$0")/.."
crate=auvpf-sim
if [ "${1:-}" = -p ]; then crate=$2; shift 2; fi
[ $# -ge 2 ] || { echo "usage: scripts/compile-time.sh [-p CRATE] REV REV [REV ...]" >&2; exit 2; }
for rev in "$@"; do
  git rev-parse --verify --quiet "$rev^{commit}" >/dev/null \
    || { echo "error: $rev is not a commit" >&2; exit 2; }
done
work=$(mktemp -d)
trees=()
cleanup() {
  for t in "${trees[@]}"; do git worktree remove --force "$t" >/dev/null 2>&1 || true; done
  rm -rf "$work"
}
trap cleanup EXIT
pids=()
i=0
for rev in "$@"; do
  tree=$work/tree$i
  git worktree add --quiet --detach "$tree" "$rev"
  trees+=("$tree")
  (cd "$tree" && CARGO_TARGET_DIR="$work/target$i" cargo build --quiet --release -j1 \
      -p "$crate" --timings >"$work/log$i" 2>&1) &
  pids+=($!)
  i=$((i + 1))
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
if [ $status -ne 0 ]; then
  for ((j = 0; j < i; j++)); do cat "$work/log$j" >&2; done
  echo "error: a build failed (its log is above)" >&2
  exit 1
fi
echo "cargo build --release -j1 -p $crate, fresh target directories, all $# builds at once;"
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
echo
WORK="$work" python3 - "$@" <<'EOF'
import glob, json, os, re, sys

revs = sys.argv[1:]
work = os.environ["WORK"]
print("| commit | auvpf crates built, seconds in each (cargo --timings) |")
print("|---|---|")
for i, rev in enumerate(revs):
    [html] = glob.glob(f"{work}/target{i}/cargo-timings/cargo-timing-*.html")
    text = open(html, encoding="utf-8").read()
    units = json.loads(re.search(r"const UNIT_DATA = (\[.*?\]);", text, re.S).group(1))
    ours = [f"{u['name']} {u['duration']:.1f}" for u in units if u["name"].startswith("auvpf")]
    print(f"| {rev} | {', '.join(ours)} |")
EOF
