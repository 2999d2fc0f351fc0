#!/usr/bin/env bash
# What Han's NTD buys: Controller 1 (eso-ntd-backstepping) against the same law without
# the NTD (eso-backstepping: q̇_d by backward difference), same gains, same seeds.
# Writes docs/study-ntd-ablation.md, whose tables the README quotes.
# Usage: docs/ntd-ablation.sh (from the repository root; about a minute on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release -p auvpf-cli
bin=target/release/auvpf
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=docs/study-ntd-ablation.md
seeds=${SEEDS:-20}
pair=eso-ntd-backstepping,eso-backstepping

# One scenario, one seed: "status z_e.steady_max_abs saturation_F_q" per controller.
row() {
  local scenario=$1 dir=$2
  shift 2
  "$bin" compare "$scenario" --controllers "$pair" --out "$dir" "$@" >/dev/null 2>&1 || true
  python3 - "$dir" <<'PY'
import json, sys, pathlib
d = pathlib.Path(sys.argv[1])
for c in ["eso-ntd-backstepping", "eso-backstepping"]:
    s = json.loads(next(d.glob(f"*{c}/summary.json")).read_text())
    m = s.get("metrics") or {}
    steady = (m.get("z_e") or {}).get("steady_max_abs")
    print(s["status"], steady if s["status"] == "ok" else "inf", m.get("saturation_F_q", "nan"))
PY
}

{
  echo "# What the NTD buys (\`docs/ntd-ablation.sh\`)"
  echo
  echo "Controller 1 (\`eso-ntd-backstepping\`) against \`eso-backstepping\`: the same ESOs, gains"
  echo "and Eq. (12), with q̇_d taken by backward difference instead of from Han's NTD (Eq. 15)."
  echo "$(date -u +%F), $($bin --version)."
  echo
  echo "## One run per scenario (seed 1)"
  echo
  echo "| scenario | steady max \|z_e\| with NTD (m) | without (m) | F_q saturated with / without |"
  echo "|---|---:|---:|---:|"
  for s in nominal uncertain case1 case2 high-bandwidth remus-tanh ocean-current ocean-sensors ocean-nav; do
    mapfile -t r < <(row "$s" "$work/$s")
    read -r st1 z1 sat1 <<<"${r[0]}"
    read -r st2 z2 sat2 <<<"${r[1]}"
    python3 -c "
import sys
def f(st, z): return st if st != 'ok' else f'{float(z):.4g}'
def p(v): return f'{100*float(v):.1f} %'
print(f'| \`$s\` | {f(\"$st1\", \"$z1\")} | {f(\"$st2\", \"$z2\")} | {p(\"$sat1\")} / {p(\"$sat2\")} |')"
  done
  echo
  echo "## \`ocean-sensors\` over $seeds sensor seeds"
  echo
  for k in $(seq 1 "$seeds"); do
    row ocean-sensors "$work/seed-$k" --set "sensors.seed=$k" | paste -sd' '
  done >"$work/seeds.txt"
  python3 - "$work/seeds.txt" <<'PY'
import sys, statistics
rows = [l.split() for l in open(sys.argv[1])]
def col(i):
    return sorted(float(r[i]) for r in rows)
def q(v, p):
    return v[min(len(v) - 1, int(p * len(v)))]
print("| controller | median steady max \\|z_e\\| (m) | p90 (m) | worst (m) | within 0.5 m |")
print("|---|---:|---:|---:|---:|")
for name, i in [("eso-ntd-backstepping", 1), ("eso-backstepping", 4)]:
    v = col(i)
    held = sum(x <= 0.5 for x in v)
    print(f"| {name} | {statistics.median(v):.4g} | {q(v, 0.9):.4g} | {v[-1]:.4g} | {held} of {len(v)} |")
PY
} >"$out"
echo "wrote $out"
