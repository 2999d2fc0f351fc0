#!/usr/bin/env bash
# The diagnosis behind remus-lawnmower-sea's vertical loop (issue 25, README "3-D at
# sea"): Controller 1's steady max |z_e| and its stern plane's share at the stop with the
# 6-DOF REMUS's default vertical loop (k1 = 1 1/s, omega4 = 0.5 rad/s), each suspect
# switched off or changed one at a time, over the seas of ocean.waves.seed = 1..3; and
# the scenario's loop (k1 = 0.3, omega4 = 0.1). Writes docs/study-3d-sea-diagnosis.md.
# Usage: docs/three-d-sea-diagnosis.sh (from the repository root; about two minutes on
# 2 cores after the build).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p auvpf-cli
bin=target/release/auvpf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=docs/study-3d-sea-diagnosis.md
default="controller.k1=1 controller.eso.omega4=0.5"
cases=(
  "default loop|$default"
  "no propeller torque (K_Q = 0)|$default plant.scale.K_Q=0"
  "slow surge loop (omega1 = 0.5, k3 = 0.1)|$default controller.eso.omega1=0.5 controller.k3=0.1"
  "stern plane to 0.4 rad|$default vehicle.actuators.delta_max=0.4"
  "no orbital kinematics (loads only)|$default ocean.waves.kinematics=false"
  "pitch observer omega3 = 2|$default controller.eso.omega3=2"
  "pitch observer omega3 = 0.5|$default controller.eso.omega3=0.5"
  "the scenario's loop (k1 = 0.3, omega4 = 0.1)|"
)
{
  echo "# Why Controller 1 lost depth on remus-lawnmower-sea (\`docs/three-d-sea-diagnosis.sh\`)"
  echo
  echo "Controller 1, steady max |z_e| (m) / share of samples with δ_s at its stop, seeds 1–3."
  echo
  echo "| case | seed 1 | seed 2 | seed 3 |"
  echo "|---|---:|---:|---:|"
  i=0
  for c in "${cases[@]}"; do
    label=${c%%|*}
    sets=${c#*|}
    row="| $label |"
    for seed in 1 2 3; do
      args=(--set "ocean.waves.seed=$seed")
      for kv in $sets; do args+=(--set "$kv"); done
      d="$tmp/$i-$seed"
      "$bin" run remus-lawnmower-sea --every 100 --out "$d" "${args[@]}" >/dev/null
      row="$row $(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); m=j['metrics']
print(f\"{m['z_e']['steady_max_abs']:.3g} / {m['saturation_delta']:.3g}\" if j['status']=='ok' else j['status'])" "$d/summary.json") |"
    done
    echo "$row"
    i=$((i + 1))
  done
} >"$out"
echo "wrote $out"
