#!/usr/bin/env bash
# Builds an FMI 2.0 Co-Simulation FMU of a scenario's controller (or, with --plant, of
# its true plant) — issue 26:
#   scripts/build-fmu.sh SCENARIO [--plant] [--set KEY=VALUE]... [--out FILE.fmu]
# SCENARIO is a built-in name (`uncertain`, `remus-tanh`) or a .toml file; --set as for
# `auvpf run`. Default output: auvpf-controller.fmu or auvpf-plant.fmu.
# The FMU holds modelDescription.xml and resources/ (the resolved scenario), written by
# the `auvpf-fmu` binary from the controller's declared signals and the scenario's keys,
# and binaries/linux64/<modelIdentifier>.so, the crate auvpf-fmi's cdylib (release).
# AUVPF_FMI_PROFILE=dev|test|release (default release) picks the build profile.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
usage="usage: scripts/build-fmu.sh SCENARIO [--plant] [--set KEY=VALUE]... [--out FILE.fmu]"
scenario="" out="" role=controller
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --plant) role=plant; args+=(--plant) ;;
    --set) [ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }; args+=(--set "$2"); shift ;;
    --out) [ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }; out=$2; shift ;;
    -h|--help) echo "$usage"; exit 0 ;;
    -*) echo "unknown option $1"$'\n'"$usage" >&2; exit 2 ;;
    *) [ -z "$scenario" ] || { echo "$usage" >&2; exit 2; }; scenario=$1 ;;
  esac
  shift
done
[ -n "$scenario" ] || { echo "$usage" >&2; exit 2; }
[ -n "$out" ] || out="auvpf-$role.fmu"
case "$(uname -s)-$(uname -m)" in
  Linux-x86_64|Linux-aarch64) platform=linux64 ;;
  *) echo "error: only 64-bit Linux binaries are packaged (binaries/linux64)" >&2; exit 1 ;;
esac
profile=${AUVPF_FMI_PROFILE:-release}
# A scenario file is read relative to the caller's directory.
if [ -f "$scenario" ]; then scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario"); fi
case "$out" in /*) ;; *) out=$PWD/$out ;; esac
cd "$ROOT"
# AUVPF_BUILD_DIR: a directory that already holds auvpf-fmu and libauvpf_fmi.so (as
# scripts/test-all.sh passes: its workspace build made them); otherwise built here.
if [ -n "${AUVPF_BUILD_DIR:-}" ]; then
  build=$AUVPF_BUILD_DIR
else
  cargo build --quiet --profile "$profile" -p auvpf-fmi
  TARGET_DIR=$(cargo metadata --format-version 1 --no-deps --offline \
    | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
  case "$profile" in dev|test) dir=debug ;; *) dir=$profile ;; esac
  build="$TARGET_DIR/$dir"
fi
for f in auvpf-fmu libauvpf_fmi.so; do
  [ -e "$build/$f" ] || { echo "error: $build/$f was not built" >&2; exit 1; }
done
stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
id=$("$build/auvpf-fmu" "$scenario" "${args[@]}" --dir "$stage")
mkdir -p "$stage/binaries/$platform"
cp "$build/libauvpf_fmi.so" "$stage/binaries/$platform/$id.so"
rm -f "$out"
(cd "$stage" && zip -q -X -r "$out" modelDescription.xml resources binaries)
echo "$out ($id, $(du -k "$out" | cut -f1) kB)"
