"""The auvpf ROS 2 node checked by an independent DDS implementation (issue 27, item 1):
Eclipse Cyclone DDS (ROS 2's default RMW), through its Python binding.

The peer speaks ROS 2's wire names only: topics rt/<ns>/state, rt/<ns>/odom and
rt/<ns>/command, types <pkg>::msg::dds_::<T>_, XCDR1 little endian. Its IDL dataclasses
are written here: the standard messages from their ROS 2 definitions (nav_msgs/Odometry and
what it is made of), auvpf_msgs's parsed from the shipped ros2/auvpf_msgs/msg/*.msg, so the
check also holds the definition a ROS 2 graph would build against the node's wire.

    ros2_check.py AUVPF_BIN SCENARIO DURATION INPUT WORKDIR

runs `auvpf run SCENARIO --every 1` (the in-process controller's commands, every sample,
written at full precision), starts `auvpf ros2 SCENARIO --input INPUT` and replays the
recorded closed loop's measurements to it, one sample at a time (resending a state until
it is answered, as sim-serve does). Every answer is compared with the recorded row:
thrust, pitch torque (and propeller speed, stern plane), the 12 telemetry values and the
controller's signals.
  INPUT = state:    VehicleState, auvpf's exact doubles: every value must be equal bit for
                    bit (exit 1 otherwise, naming the first sample and field that differ).
  INPUT = odometry: nav_msgs/Odometry in ENU/FLU (the pitch as a quaternion): reports how
                    many commands differ and by how much; fails above 1e-6 relative.
A 3-D scenario (remus100-6dof, SPEC section 17: the trajectory has y and psi) sends the
twelve states (VehicleState's all twelve fields; on Odometry the REP 103 NED -> ENU
mapping, computed here from its definition: position (y, x, -z), orientation
q_z(pi/2 - psi) q_y(-theta) q_x(phi), twist (u, -v, -w), (p, -q, -r)) and also compares
the yaw torque (-F_r), the rudder and the frame's 17 telemetry values.
"""

import csv
import dataclasses
import math
import os
import struct
import subprocess
import sys
import time
import types

from cyclonedds.core import ReadCondition, SampleState, ViewState, InstanceState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int32, sequence, uint8, uint32, uint64
from cyclonedds.pub import DataWriter
from cyclonedds.qos import Policy, Qos
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def struct_type(name, typename, fields):
    """An IDL struct dataclass with `fields` [(name, type)] in wire order."""
    cls = types.new_class(
        name, (IdlStruct,), {"typename": typename},
        lambda ns: ns.update({"__annotations__": dict(fields)}))
    return dataclasses.dataclass(cls)


# builtin_interfaces/msg/Time, std_msgs/msg/Header, geometry_msgs, nav_msgs/msg/Odometry
# (https://github.com/ros2/common_interfaces, rcl_interfaces; jazzy).
Time = struct_type("Time", "builtin_interfaces::msg::dds_::Time_",
                   [("sec", int32), ("nanosec", uint32)])
Header = struct_type("Header", "std_msgs::msg::dds_::Header_",
                     [("stamp", Time), ("frame_id", str)])
Point = struct_type("Point", "geometry_msgs::msg::dds_::Point_",
                    [("x", float64), ("y", float64), ("z", float64)])
Quaternion = struct_type("Quaternion", "geometry_msgs::msg::dds_::Quaternion_",
                         [("x", float64), ("y", float64), ("z", float64), ("w", float64)])
Vector3 = struct_type("Vector3", "geometry_msgs::msg::dds_::Vector3_",
                      [("x", float64), ("y", float64), ("z", float64)])
Pose = struct_type("Pose", "geometry_msgs::msg::dds_::Pose_",
                   [("position", Point), ("orientation", Quaternion)])
Twist = struct_type("Twist", "geometry_msgs::msg::dds_::Twist_",
                    [("linear", Vector3), ("angular", Vector3)])
PoseWithCovariance = struct_type(
    "PoseWithCovariance", "geometry_msgs::msg::dds_::PoseWithCovariance_",
    [("pose", Pose), ("covariance", array[float64, 36])])
TwistWithCovariance = struct_type(
    "TwistWithCovariance", "geometry_msgs::msg::dds_::TwistWithCovariance_",
    [("twist", Twist), ("covariance", array[float64, 36])])
Odometry = struct_type("Odometry", "nav_msgs::msg::dds_::Odometry_",
                       [("header", Header), ("child_frame_id", str),
                        ("pose", PoseWithCovariance), ("twist", TwistWithCovariance)])

MSG_TYPES = {"float64": float64, "uint64": uint64, "uint8": uint8, "bool": bool,
             "string": str, "float64[]": sequence[float64], "std_msgs/Header": Header}


def msg_type(name):
    """The dataclass of ros2/auvpf_msgs/msg/NAME.msg: its fields, constants skipped."""
    fields, constants = [], {}
    with open(os.path.join(ROOT, "ros2", "auvpf_msgs", "msg", name + ".msg")) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            ty, rest = line.split(None, 1)
            if "=" in rest:
                k, v = rest.split("=", 1)
                constants[k.strip()] = int(v)
                continue
            fields.append((rest.strip(), MSG_TYPES[ty]))
    return struct_type(name, f"auvpf_msgs::msg::dds_::{name}_", fields), constants


VehicleState, _ = msg_type("VehicleState")
Command, COMMAND = msg_type("Command")


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def same(a, b):
    return bits(a) == bits(b)


def main():
    auvpf, scenario, dur, input_, work = sys.argv[1:6]
    exact = input_ == "state"
    run = os.path.join(work, f"{scenario}-run")
    subprocess.run([auvpf, "run", scenario, "--set", f"duration={dur}", "--every", "1",
                    "--quiet", "--out", run], check=True)
    with open(os.path.join(run, "trajectory.csv")) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], [[float(v) for v in r] for r in rows[1:]]
    col = {n: i for i, n in enumerate(header)}
    spatial = "psi" in col
    if spatial:
        t_cols = ["x_F", "y_F", "z_F", "x_e", "y_e", "z_e", "v_e", "v_los", "chi_e", "chi_los",
                  "F_u_cmd", "F_q_cmd", "F_r_cmd", "F_u", "F_q", "F_r", "omega"]
        states = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    else:
        t_cols = ["x_F", "z_F", "x_e", "z_e", "v_e", "v_los", "F_u_cmd", "F_q_cmd", "F_u",
                  "F_q", "q_d", "omega"]
        states = ["x", "z", "theta", "u", "w", "q"]
    measured = [n + "_meas" if n + "_meas" in col else n for n in states]
    first_signal = col["omega"] + 1
    actuators = "n_cmd" in col
    period_ns = round(float(rows[1][col["t"]]) * 1e9)

    ns = f"/cyclone_{os.getpid()}_{scenario.replace('-', '_')}_{input_}"
    node = subprocess.Popen([auvpf, "ros2", scenario, "--set", f"duration={dur}",
                             "--input", input_, "--namespace", ns, "--idle-timeout", "30"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepAll,
              Policy.Durability.Volatile,
              Policy.DataRepresentation(use_cdrv0_representation=True))
    dp = DomainParticipant(0)
    topic_state = Topic(dp, f"rt{ns}/state", VehicleState, qos=qos)
    topic_odom = Topic(dp, f"rt{ns}/odom", Odometry, qos=qos)
    topic_command = Topic(dp, f"rt{ns}/command", Command, qos=qos)
    w_state = DataWriter(dp, topic_state, qos=qos)
    w_odom = DataWriter(dp, topic_odom, qos=qos)
    reader = DataReader(dp, topic_command, qos=qos)
    cond = ReadCondition(reader, ViewState.Any | InstanceState.Any | SampleState.Any)
    ws = WaitSet(dp)
    ws.attach(cond)

    def send(k, m):
        stamp = Time(sec=(k * period_ns) // 10**9, nanosec=(k * period_ns) % 10**9)
        if spatial:
            x, y, z, phi, theta, psi, u, v, w, p, q, r = m
        else:
            # The vertical plane: the 6-DOF fields y phi psi v p r are 0.
            (x, z, theta, u, w, q), y, phi, psi, v, p, r = m, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if exact:
            w_state.write(VehicleState(
                header=Header(stamp=stamp, frame_id="odom_ned"), sample=k,
                x=x, y=y, z=z, phi=phi, theta=theta, psi=psi, u=u, v=v, w=w, p=p, q=q, r=r,
                hold_depth=math.nan, hold_heading=math.nan))
            return stamp
        if spatial:
            # REP 103 as crates/auvpf-ros2/src/frames.rs documents it: NED -> ENU swaps x
            # and y and negates z, FRD -> FLU negates y and z; the attitude's zyx Euler
            # angles in ENU are (phi, -theta, pi/2 - psi).
            sr, cr = math.sin(0.5 * phi), math.cos(0.5 * phi)
            sp, cp = math.sin(-0.5 * theta), math.cos(-0.5 * theta)
            yaw = 0.5 * (math.pi / 2 - psi)
            sy, cy = math.sin(yaw), math.cos(yaw)
            orientation = Quaternion(x=sr * cp * cy - cr * sp * sy, y=cr * sp * cy + sr * cp * sy,
                                     z=cr * cp * sy - sr * sp * cy, w=cr * cp * cy + sr * sp * sy)
            position = Point(x=y, y=x, z=-z)
            linear, angular = Vector3(x=u, y=-v, z=-w), Vector3(x=p, y=-q, z=-r)
        else:
            # ENU/FLU as crates/auvpf-ros2/src/frames.rs documents: negations, and the
            # pitch as a rotation of -theta about ENU y.
            s_, c_ = math.sin(0.5 * theta), math.cos(0.5 * theta)
            orientation = Quaternion(x=0.0, y=-s_, z=0.0, w=c_)
            position = Point(x=x, y=0.0, z=-z)
            linear, angular = Vector3(x=u, y=0.0, z=-w), Vector3(x=0.0, y=-q, z=0.0)
        w_odom.write(Odometry(
            header=Header(stamp=stamp, frame_id="odom"), child_frame_id="base_link",
            pose=PoseWithCovariance(pose=Pose(position=position, orientation=orientation),
                                    covariance=[0.0] * 36),
            twist=TwistWithCovariance(twist=Twist(linear=linear, angular=angular),
                                      covariance=[0.0] * 36)))
        return stamp

    def answer(k, m):
        stamp = send(k, m)
        give_up = time.monotonic() + 30
        while time.monotonic() < give_up:
            if ws.wait(duration(milliseconds=200)) == 0:
                send(k, m)  # volatile topic: resend until the node was discovered
                continue
            for c in reader.take(N=16):
                if c.header.stamp.sec == stamp.sec and c.header.stamp.nanosec == stamp.nanosec:
                    return c
        raise SystemExit(f"error: no command for sample {k} within 30 s")

    start = time.monotonic()
    differing, worst, checked = 0, 0.0, 0
    for k, r in enumerate(rows):
        m = [r[col[n]] for n in measured]
        c = answer(k, m)
        if c.status != COMMAND["STATUS_OK"]:
            raise SystemExit(f"error: sample {k}: the node refused {c.refused} = {c.refused_value}")
        got = [("thrust", c.thrust, r[col["F_u"]]),
               ("pitch_torque", -c.pitch_torque, r[col["F_q"]])]
        if spatial:
            got += [("yaw_torque", -c.yaw_torque, r[col["F_r"]]),
                    ("rudder", c.rudder, r[col["delta_r_cmd"]])]
        if actuators:
            if not c.has_actuators:
                raise SystemExit(f"error: sample {k}: no actuator commands")
            got += [("propeller_speed", c.propeller_speed, r[col["n_cmd"]]),
                    ("stern_plane", c.stern_plane, r[col["delta_cmd"]])]
        got += [(f"telemetry.{n}", v, r[col[n]]) for n, v in zip(t_cols, c.telemetry)]
        got += [(f"signals.{header[first_signal + i]}", v, r[first_signal + i])
                for i, v in enumerate(c.signals)]
        if len(c.telemetry) != len(t_cols):
            raise SystemExit(f"error: sample {k}: {len(c.telemetry)} telemetry values")
        for name, a, b in got:
            checked += 1
            if same(a, b) or (math.isnan(a) and math.isnan(b)):
                continue
            if exact:
                raise SystemExit(f"error: sample {k} (t = {r[0]} s): {name} = {a!r} over "
                                 f"Cyclone DDS, {b!r} in auvpf run")
            differing += 1
            worst = max(worst, abs(a - b) / max(abs(b), 1.0))
    elapsed = time.monotonic() - start
    out, err = node.communicate(timeout=30)
    if node.returncode != 0:
        raise SystemExit(f"error: auvpf ros2 exited {node.returncode}: {err}")
    what = "VehicleState (exact)" if exact else "nav_msgs/Odometry (ENU/FLU)"
    print(f"{scenario}, {len(rows)} samples on {what} from Cyclone DDS in {elapsed:.1f} s: "
          f"{checked} values compared with auvpf run's, {differing} differ"
          + ("" if exact else f" (worst relative {worst:.2e})"))
    print(f"  node: {out.strip()}")
    if not exact and worst > 1e-6:
        raise SystemExit(f"error: on Odometry a command differs by {worst:.2e} relative")


if __name__ == "__main__":
    main()
