//! The messages on the bus, field for field as their ROS 2 definitions, in the order the
//! CDR encoding (XCDR1, little endian, as every ROS 2 RMW writes) puts them on the wire.
//!
//! - `nav_msgs/msg/Odometry` (DDS type `nav_msgs::msg::dds_::Odometry_`) and the standard
//!   messages it is made of: `std_msgs/msg/Header`, `builtin_interfaces/msg/Time`,
//!   `geometry_msgs/msg/{PoseWithCovariance, Pose, Point, Quaternion,
//!   TwistWithCovariance, Twist, Vector3}`: what the vehicle's navigation publishes.
//! - `auvpf_msgs/msg/Command` and `auvpf_msgs/msg/VehicleState`, defined in
//!   `ros2/auvpf_msgs/msg/*.msg` (a package a ROS 2 workspace builds with colcon): the
//!   command of one sample, and the exact state (the controller's measurement in auvpf's
//!   own NED/FRD frame, no quaternion) that lets a lock-stepped loop be bit-exact.
//!
//! Units and frames of every field are in [`crate::frames`] and the `.msg` files.

use serde::de::{self, SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds, s.
    pub sec: i32,
    /// Nanoseconds past `sec`, 0 ≤ nanosec < 10⁹, ns.
    pub nanosec: u32,
}

impl Time {
    /// The time of `ns` nanoseconds (≥ 0, below 2³¹ s).
    pub fn from_ns(ns: u64) -> Self {
        Self {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    /// In nanoseconds (negative seconds count as 0).
    pub fn ns(&self) -> u64 {
        self.sec.max(0) as u64 * 1_000_000_000 + self.nanosec as u64
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken: here the sample's simulated time t_k = k·T.
    pub stamp: Time,
    /// The frame of the data.
    pub frame_id: String,
}

/// `geometry_msgs/msg/Point`, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// m.
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion` (x, y, z, w order on the wire, w the scalar part).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Quaternion {
    /// Vector part, x.
    pub x: f64,
    /// Vector part, y.
    pub y: f64,
    /// Vector part, z.
    pub z: f64,
    /// Scalar part.
    pub w: f64,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position of the child frame's origin in the parent frame, m.
    pub position: Point,
    /// Orientation of the child frame in the parent frame (unit quaternion).
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/Twist`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity, m/s.
    pub linear: Vector3,
    /// Angular velocity, rad/s.
    pub angular: Vector3,
}

/// A ROS `float64[36]` (a 6×6 row-major covariance): a fixed-size array, so on the wire
/// 36 doubles with no length (serde's derives stop at 32 elements).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Self([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 doubles")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Covariance, A::Error> {
                let mut c = [0.0; 36];
                for (i, slot) in c.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(c))
            }
        }
        d.deserialize_tuple(36, V)
    }
}

/// `geometry_msgs/msg/PoseWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its covariance (x, y, z, roll, pitch, yaw), m² and rad².
    pub covariance: Covariance,
}

/// `geometry_msgs/msg/TwistWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Its covariance, (m/s)² and (rad/s)².
    pub covariance: Covariance,
}

/// `nav_msgs/msg/Odometry`: the pose in `header.frame_id`, the twist in `child_frame_id`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Stamp and the pose's frame (`odom`, ENU).
    pub header: Header,
    /// The twist's frame (`base_link`, FLU).
    pub child_frame_id: String,
    /// The vehicle's pose.
    pub pose: PoseWithCovariance,
    /// The vehicle's velocity in its body frame.
    pub twist: TwistWithCovariance,
}

/// `auvpf_msgs/msg/VehicleState` (`ros2/auvpf_msgs/msg/VehicleState.msg`): the state the
/// controller measures, in auvpf's own frames (SPEC §2 and §17: NED earth frame, zyx Euler
/// angles, body FRD), each field the exact double the plant process holds. A 6-DOF
/// vehicle (SPEC §17) fills all twelve; a vertical-plane one (SPEC §2) fills x, z, θ, u,
/// w, q and leaves y, φ, ψ, v, p, r at 0 (the vertical plane is the 6-DOF state with
/// those 0, [`auvpf_core::state3d::State3d::from_vertical`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VehicleState {
    /// Stamp (t_k) and frame `odom_ned`.
    pub header: Header,
    /// The sample index k.
    pub sample: u64,
    /// Position x (north; the vertical plane's horizontal axis along the path), m.
    pub x: f64,
    /// Position y (east, starboard of a path heading north), m; 0 in the vertical plane.
    pub y: f64,
    /// Depth z, m (down).
    pub z: f64,
    /// Roll φ, rad (starboard down); 0 in the vertical plane.
    pub phi: f64,
    /// Pitch θ, rad (nose up).
    pub theta: f64,
    /// Heading ψ, rad (0 north, positive to starboard; not wrapped: a turn adds 2π); 0 in
    /// the vertical plane.
    pub psi: f64,
    /// Surge velocity u, m/s (body x, forward).
    pub u: f64,
    /// Sway velocity v, m/s (body y, starboard); 0 in the vertical plane.
    pub v: f64,
    /// Heave velocity w, m/s (body z, down).
    pub w: f64,
    /// Roll rate p, rad/s (body x); 0 in the vertical plane.
    pub p: f64,
    /// Pitch rate q, rad/s (body y, nose up).
    pub q: f64,
    /// Yaw rate r, rad/s (body z, nose to starboard); 0 in the vertical plane.
    pub r: f64,
    /// NaN: follow the path; else the depth to hold from this sample, m (the supervisor
    /// of the plant process degraded: SPEC §16, [`auvpf_core::controller::hold`]).
    pub hold_depth: f64,
    /// 6-DOF: NaN when following the path, else the heading to hold with `hold_depth`,
    /// rad ([`auvpf_core::controller3d::Controller3d::hold`]); NaN in the vertical plane.
    pub hold_heading: f64,
}

/// `auvpf_msgs/msg/Command` (`ros2/auvpf_msgs/msg/Command.msg`): the controller's
/// answer to one measurement, held by the vehicle until the next.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    /// The stamp of the measurement answered (copied), frame `base_link` (FLU).
    pub header: Header,
    /// The index of that measurement among the states the node stepped, from 0 (sim-serve's
    /// sample k).
    pub sample: u64,
    /// Surge thrust, N (F_u, saturated; body x forward).
    pub thrust: f64,
    /// Pitch torque about the body y axis of FLU (left), N·m: −F_q (F_q > 0 nose up).
    pub pitch_torque: f64,
    /// Yaw torque about the body z axis of FLU (up), N·m: −F_r (F_r > 0 turns the nose
    /// to starboard); 0 in the vertical plane.
    pub yaw_torque: f64,
    /// Whether the three actuator fields below are commands (a vehicle with a propeller
    /// and fins, always for a 6-DOF one; false: force-actuated, the fields are 0).
    pub has_actuators: bool,
    /// Propeller speed n_cmd, rad/s.
    pub propeller_speed: f64,
    /// Stern-plane angle δ_cmd, rad, auvpf's sign (positive pitches the nose down: a
    /// vehicle convention, not a rotation of a frame, so not converted).
    pub stern_plane: f64,
    /// Rudder angle δ_r,cmd, rad, auvpf's sign (SPEC §17: positive turns the nose to
    /// port; not converted, as the stern plane); 0 for a vertical-plane vehicle (none).
    pub rudder: f64,
    /// Supervisor mode ([`MODE_NONE`]: the node runs no supervisor).
    pub mode: u8,
    /// [`STATUS_OK`] or [`STATUS_REFUSED`] (the controller refused the measurement; the
    /// commands are 0 and `refused` names the field or signal).
    pub status: u8,
    /// The refused key (`measurement.z`, `F_q_cmd`, …), empty when ok.
    pub refused: String,
    /// The value it had (NaN when ok).
    pub refused_value: f64,
    /// The frame's telemetry, auvpf's units and NED/FRD frame, for logging and for the
    /// plant process's trajectory.csv: vertical plane, the 12 of SPEC §8
    /// (`Telemetry::SIGNALS` order); 6-DOF, the 17 of SPEC §17
    /// ([`auvpf_core::controller3d::FrameSignals`] order: x_F y_F z_F x_e y_e z_e v_e
    /// v_los chi_e chi_los F_u_cmd F_q_cmd F_r_cmd F_u F_q F_r omega).
    pub telemetry: Vec<f64>,
    /// The controller's declared signals, likewise: vertical plane, its guidance law's
    /// then its law's; 6-DOF, its law's (those after the frame's).
    pub signals: Vec<f64>,
}

/// [`Command::mode`]: no supervisor in the node (the scenario's `[supervisor]` runs with
/// the plant, see the crate's doc).
pub const MODE_NONE: u8 = 255;
/// [`Command::status`]: a command.
pub const STATUS_OK: u8 = 0;
/// [`Command::status`]: the measurement was refused.
pub const STATUS_REFUSED: u8 = 1;

/// The ROS 2 package and type names of the messages (DDS type `<pkg>::msg::dds_::<T>_`).
pub mod types {
    /// `nav_msgs/msg/Odometry`.
    pub const ODOMETRY: (&str, &str) = ("nav_msgs", "Odometry");
    /// `auvpf_msgs/msg/VehicleState`.
    pub const VEHICLE_STATE: (&str, &str) = ("auvpf_msgs", "VehicleState");
    /// `auvpf_msgs/msg/Command`.
    pub const COMMAND: (&str, &str) = ("auvpf_msgs", "Command");
}
