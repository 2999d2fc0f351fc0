#!/usr/bin/env bash
# The ROS 2 node against an independent DDS implementation (issue 27, item 1): Eclipse
# Cyclone DDS's Python binding (PyPI `cyclonedds`, ROS 2's default RMW) replays recorded
# closed loops to `auvpf ros2` over ROS 2's wire names (scripts/ros2_check.py):
#   1. `uncertain` and `remus-tanh`, 10 s each (10 001 samples), on auvpf_msgs/VehicleState:
#      every command, telemetry value and signal equals `auvpf run`'s bit for bit;
#   2. `uncertain`, 5 s, on nav_msgs/Odometry (ENU/FLU): the differences the pitch
#      quaternion's last bit makes, reported and bounded (1e-6 relative);
#   3. 3-D (SPEC §17): `remus-helix`, 5 s, on VehicleState's twelve states, bit for bit
#      (thrust, pitch and yaw torques, propeller, stern plane, rudder, the frame's 17
#      telemetry values, the law's signals), and 3 s on Odometry's full 6-DOF pose and
#      twist (REP 103's NED -> ENU mapping written in the script from its definition):
#      reported and bounded as 2.
# AUVPF_BIN: an `auvpf` built with the `ros2` feature (scripts/test-all.sh passes the one
# cargo test built); else it is built here. cyclonedds is installed into a venv this
# script creates (ROS2_CHECK_VENV: reuse one that has it). If it cannot be installed the
# script says so and exits 1 under CI=true (exit 0 with a loud notice otherwise: nothing
# was checked).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
if [ -z "${AUVPF_BIN:-}" ]; then
  cargo build --release --quiet -p auvpf-cli --features ros2
  AUVPF_BIN=$ROOT/target/release/auvpf
fi
if ! "$AUVPF_BIN" ros2 --help >/dev/null 2>&1; then
  echo "error: $AUVPF_BIN has no \`ros2\` command (build it with --features ros2)" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
venv=${ROS2_CHECK_VENV:-$work/venv}
if ! { [ -x "$venv/bin/python" ] || python3 -m venv "$venv" >/dev/null 2>&1; } \
   || ! "$venv/bin/pip" install --quiet --disable-pip-version-check cyclonedds; then
  echo "!!!!! ros2-check: cannot set up a venv with cyclonedds: NOTHING CHECKED !!!!!"
  [ "${CI:-}" = true ] && exit 1
  exit 0
fi
py="$venv/bin/python"
"$py" -c 'import cyclonedds, importlib.metadata as m; print("Cyclone DDS (Python)", m.version("cyclonedds"))'
"$py" scripts/ros2_check.py "$AUVPF_BIN" uncertain 10 state "$work" 2>/dev/null
"$py" scripts/ros2_check.py "$AUVPF_BIN" remus-tanh 10 state "$work" 2>/dev/null
"$py" scripts/ros2_check.py "$AUVPF_BIN" uncertain 5 odometry "$work" 2>/dev/null
"$py" scripts/ros2_check.py "$AUVPF_BIN" remus-helix 5 state "$work" 2>/dev/null
"$py" scripts/ros2_check.py "$AUVPF_BIN" remus-helix 3 odometry "$work" 2>/dev/null
echo "ros2-check: ok"
