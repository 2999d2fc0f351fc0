#!/usr/bin/env bash
# The FMUs checked by tools nobody here wrote (issue 26, item 3): for `uncertain` and
# `remus-tanh`, builds the controller and plant FMUs (scripts/build-fmu.sh), then
#   1. `fmpy validate` must report no problems for each;
#   2. a Python master over FMPy's API (scripts/fmu_check.py) closes the loop controller
#      FMU <-> plant FMU, and FMPy sees fmi2Error for a bad parameter and a NaN input;
#   3. a C importer (examples/fmi/importer.c), compiled against the fmi2 headers inside
#      the installed fmpy package (found now, not copied), dlopens the two libraries and
#      runs the same loop, checking the same errors and their logged messages;
#   4. both trajectories must equal `auvpf run`'s trajectory.csv (every 10th sample,
#      every shared column) within 1e-9; the numbers printed are the README's;
#   5. a tunable parameter (issue 26): the FMPy master sets controller.k4 = 3 (uncertain)
#      or controller.pid.k_pz = 0.3 (remus-tanh under pid-depth) between the steps at
#      t = 5 s, and its trajectory must equal, bit for bit, the in-process run retuned
#      at that sample through the same API (`auvpf-fmu --reference --tune`); the same
#      for the 3-D controller (controller.k4 on remus-helix, controller.pid.k_pz under
#      pid-depth-heading on remus-lawnmower);
#   6. the 3-D FMUs (SPEC §17, issue 25 item 6): remus-helix (Controller 1) and
#      remus-lawnmower under pid-depth-heading (in its cross current), 30 s each: both
#      FMUs validated, and FMPy's co-simulation equal to `auvpf run --every 1`'s
#      trajectory.csv bit for bit in every shared column at every communication point
#      (the C importer is the vertical plane's: it is not run on them).
# FMPy is installed into a venv this script creates (FMU_CHECK_VENV: reuse one that has
# it). If it cannot be installed the script says so and exits 1 under CI=true (exit 0
# with a loud notice otherwise: nothing was checked).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
# AUVPF_BIN: an already-built `auvpf` (scripts/test-all.sh passes the one cargo test built).
if [ -z "${AUVPF_BIN:-}" ]; then
  cargo build --release --quiet -p auvpf-cli
  AUVPF_BIN=$ROOT/target/release/auvpf
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The FMU's library and the auvpf-fmu binary, built once (scripts/build-fmu.sh reuses them).
if [ -z "${AUVPF_BUILD_DIR:-}" ]; then
  cargo build --release --quiet -p auvpf-fmi
  AUVPF_BUILD_DIR=$(cargo metadata --format-version 1 --no-deps --offline \
    | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/release
  export AUVPF_BUILD_DIR
fi
venv=${FMU_CHECK_VENV:-$work/venv}
if ! { [ -x "$venv/bin/python" ] || python3 -m venv "$venv" >/dev/null 2>&1; } \
   || ! "$venv/bin/pip" install --quiet --disable-pip-version-check fmpy; then
  echo "!!!!! fmu-check: cannot set up a venv with fmpy: NOTHING CHECKED !!!!!"
  [ "${CI:-}" = true ] && exit 1
  exit 0
fi
py="$venv/bin/python"
cc="${CC:-cc}"
headers=$("$py" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')
[ -f "$headers/fmi2FunctionTypes.h" ] || { echo "error: no fmi2 headers in $headers" >&2; exit 1; }
"$cc" -std=c99 -O2 -Wall -Wextra -Werror -pedantic -I"$headers" examples/fmi/importer.c \
  -ldl -lm -o "$work/importer"
echo "C importer built against $headers"

for scenario in uncertain remus-tanh; do
  d="$work/$scenario"
  mkdir -p "$d"
  scripts/build-fmu.sh "$scenario" --out "$d/controller.fmu" >/dev/null
  scripts/build-fmu.sh "$scenario" --plant --out "$d/plant.fmu" >/dev/null
  for fmu in controller plant; do
    report=$("$venv/bin/fmpy" validate "$d/$fmu.fmu")
    if [ "$report" != "No problems found." ]; then
      echo "error: fmpy validate $scenario $fmu.fmu:" >&2
      echo "$report" >&2
      exit 1
    fi
    echo "fmpy validate $scenario/$fmu.fmu: $report"
    mkdir -p "$d/$fmu"
    (cd "$d/$fmu" && "$py" -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall()' "$d/$fmu.fmu")
  done
  "$AUVPF_BIN" run "$scenario" --quiet --out "$d/run"
  "$py" scripts/fmu_check.py errors "$d/controller.fmu"
  "$py" scripts/fmu_check.py master "$d/controller.fmu" "$d/plant.fmu" "$d/fmpy.csv" 10
  "$work/importer" "$d/controller" "$d/plant" "$d/c.csv" 10 2>/dev/null
  echo "== $scenario: the co-simulations against auvpf run's trajectory.csv"
  (cd "$d" && "$py" "$ROOT/scripts/fmu_check.py" compare run/trajectory.csv fmpy.csv c.csv)
done

# 5. A tunable gain changed at t = 5 s by FMPy = the in-process run retuned there.
for case in "uncertain controller.k4=3.0@5.0" \
            "remus-tanh controller.pid.k_pz=0.3@5.0 controller.kind=pid-depth" \
            "remus-helix controller.k4=1.0@5.0" \
            "remus-lawnmower controller.pid.k_pz=0.3@5.0 controller.kind=pid-depth-heading"; do
  read -r scenario tune kind <<<"$case"
  d="$work/tuned-$scenario"
  mkdir -p "$d"
  sets=(--set duration=20)
  [ -n "$kind" ] && sets+=(--set "$kind")
  scripts/build-fmu.sh "$scenario" "${sets[@]}" --out "$d/controller.fmu" >/dev/null
  scripts/build-fmu.sh "$scenario" "${sets[@]}" --plant --out "$d/plant.fmu" >/dev/null
  report=$("$venv/bin/fmpy" validate "$d/controller.fmu")
  [ "$report" = "No problems found." ] || { echo "error: fmpy validate $d/controller.fmu: $report" >&2; exit 1; }
  "$AUVPF_BUILD_DIR/auvpf-fmu" "$scenario" "${sets[@]}" --reference "$d/reference.csv" \
    --tune "$tune" --every 10
  "$AUVPF_BUILD_DIR/auvpf-fmu" "$scenario" "${sets[@]}" --reference "$d/untuned.csv" --every 10 \
    >/dev/null
  "$py" scripts/fmu_check.py master "$d/controller.fmu" "$d/plant.fmu" "$d/fmpy.csv" 10 "$tune"
  echo "== $scenario: $tune by FMPy against the in-process run retuned at that sample"
  "$py" scripts/fmu_check.py exact "$d/reference.csv" "$d/fmpy.csv"
  # The change did something: the untuned run differs after t = 5 s.
  if "$py" scripts/fmu_check.py exact "$d/untuned.csv" "$d/fmpy.csv" >/dev/null 2>&1; then
    echo "error: $tune changed nothing" >&2
    exit 1
  fi
done
# 6. The 3-D FMUs against auvpf run, bit for bit at every communication point.
for case in "remus-helix" "remus-lawnmower controller.kind=pid-depth-heading"; do
  read -r scenario kind <<<"$case"
  d="$work/3d-$scenario"
  mkdir -p "$d"
  sets=(--set duration=30)
  [ -n "$kind" ] && sets+=(--set "$kind")
  scripts/build-fmu.sh "$scenario" "${sets[@]}" --out "$d/controller.fmu" >/dev/null
  scripts/build-fmu.sh "$scenario" "${sets[@]}" --plant --out "$d/plant.fmu" >/dev/null
  for fmu in controller plant; do
    report=$("$venv/bin/fmpy" validate "$d/$fmu.fmu")
    [ "$report" = "No problems found." ] \
      || { echo "error: fmpy validate 3-D $scenario $fmu.fmu: $report" >&2; exit 1; }
    echo "fmpy validate 3-D $scenario/$fmu.fmu: $report"
  done
  [ -z "$kind" ] && "$py" scripts/fmu_check.py errors "$d/controller.fmu"
  "$AUVPF_BIN" run "$scenario" "${sets[@]}" --every 1 --quiet --out "$d/run"
  "$py" scripts/fmu_check.py master "$d/controller.fmu" "$d/plant.fmu" "$d/fmpy.csv" 1
  echo "== 3-D $scenario${kind:+ ($kind)}: FMPy's co-simulation against auvpf run --every 1"
  "$py" scripts/fmu_check.py exact "$d/run/trajectory.csv" "$d/fmpy.csv"
  rm -rf "$d"
done
echo "fmu-check: both FMU pairs validated and co-simulated by FMPy and by C as auvpf run;"
echo "           a tunable gain set by FMPy mid-run acts as the in-process retune, bit for bit;"
echo "           the 3-D FMUs co-simulated by FMPy equal auvpf run at every communication point"
