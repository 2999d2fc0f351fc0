//! Frames: auvpf's vertical-plane state (SPEC §2, marine NED/FRD) ↔ ROS's REP 103/105
//! `odom` (ENU) and `base_link` (FLU) of `nav_msgs/Odometry`.
//!
//! auvpf's 2-D state is in a vertical plane: x horizontal along the path, z down, θ the
//! pitch (positive nose up), body axes forward–right–down with u surge, w heave (down),
//! q pitch rate (positive nose up). On the bus that plane is the ENU x–z plane (the path
//! runs east, heading ψ = 0): ENU y and FLU y are the same horizontal axis (north = the
//! vehicle's left), and every conversion is a negation, exact in floating point:
//!
//! | auvpf (NED/FRD) | Odometry (ENU/FLU) |
//! |---|---|
//! | x, m | `pose.pose.position.x` = x |
//! | z (down), m | `pose.pose.position.z` = −z |
//! | u, m/s | `twist.twist.linear.x` = u |
//! | w (body down), m/s | `twist.twist.linear.z` = −w |
//! | q (nose up), rad/s | `twist.twist.angular.y` = −q |
//! | θ (nose up), rad | `pose.pose.orientation` = (x 0, y −sin(θ/2), z 0, w cos(θ/2)) |
//!
//! The orientation is a rotation of −θ about ENU y (a positive rotation about y pitches
//! the nose down). Back, θ = 2·atan2(−y, w), which for a quaternion from θ is θ to within
//! one ulp (measured in this module's tests: 1 ulp off for about a sixth of the pitch
//! angles of a run, never more); that ulp is why the bit-exact path is
//! [`crate::msg::VehicleState`], the same six doubles in auvpf's own frame (REP 156's
//! `_ned`/`_frd` naming: frames `odom_ned`, `base_link_frd`). An orientation with roll or
//! yaw (a 3-D vehicle's Odometry) gives its ZYX-Euler pitch; lateral position, lateral
//! velocity, roll and yaw rates are not used by the 2-D controller.
//! Trigonometry is the standard library's (the platform's libm, as the simulator's
//! default `elementary` functions): glibc's atan2 keeps the round trip within one ulp,
//! where the `libm` crate's costs two for some angles (measured).

use crate::msg::{Odometry, Pose, Quaternion, Twist, VehicleState};
use auvpf_core::state::State;

/// The frame of `Odometry.header` (ENU, REP 105).
pub const ODOM_FRAME: &str = "odom";
/// The body frame of `Odometry.child_frame_id` and of commands (FLU, REP 103).
pub const BASE_FRAME: &str = "base_link";
/// The frame of [`VehicleState`] (REP 156-style NED).
pub const ODOM_NED_FRAME: &str = "odom_ned";

/// The ENU/FLU pose and twist of an auvpf state.
pub fn to_enu(s: &State) -> (Pose, Twist) {
    let (sin, cos) = (0.5 * s.theta).sin_cos();
    let mut pose = Pose::default();
    pose.position.x = s.x;
    pose.position.z = -s.z;
    pose.orientation = Quaternion {
        x: 0.0,
        y: -sin,
        z: 0.0,
        w: cos,
    };
    let mut twist = Twist::default();
    twist.linear.x = s.u;
    twist.linear.z = -s.w;
    twist.angular.y = -s.q;
    (pose, twist)
}

/// The nose-up pitch of an ENU orientation: 2·atan2(−y, w) for a rotation about y only,
/// else the ZYX-Euler pitch.
pub fn pitch(q: &Quaternion) -> f64 {
    if q.x == 0.0 && q.z == 0.0 {
        2.0 * (-q.y).atan2(q.w)
    } else {
        // ZYX Euler: pitch about y = asin(2(wy − zx)); nose up is its negative.
        let n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
        -(2.0 * (q.w * q.y - q.z * q.x) / n).clamp(-1.0, 1.0).asin()
    }
}

/// The auvpf state of an ENU/FLU pose and twist.
pub fn from_enu(pose: &Pose, twist: &Twist) -> State {
    State {
        x: pose.position.x,
        z: -pose.position.z,
        theta: pitch(&pose.orientation),
        u: twist.linear.x,
        w: -twist.linear.z,
        q: -twist.angular.y,
    }
}

/// The state an Odometry message carries.
pub fn from_odometry(o: &Odometry) -> State {
    from_enu(&o.pose.pose, &o.twist.twist)
}

/// The state a [`VehicleState`] carries (no conversion).
pub fn from_vehicle_state(v: &VehicleState) -> State {
    State {
        x: v.x,
        z: v.z,
        theta: v.theta,
        u: v.u,
        w: v.w,
        q: v.q,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn negations_are_exact_and_a_pitch_round_trip_costs_at_most_one_ulp() {
        let mut off = 0usize;
        let n = 20_001;
        for i in 0..n {
            // Pitch from −0.6 to 0.6 rad, the other fields arbitrary.
            let theta = -0.6 + 1.2 * i as f64 / (n - 1) as f64;
            let s = State {
                x: 3.25 * i as f64 + 0.1,
                z: -7.0 + 1e-3 * i as f64,
                theta,
                u: 1.5 + 1e-7 * i as f64,
                w: -0.01 * theta,
                q: 0.3 * theta,
            };
            let (pose, twist) = to_enu(&s);
            let back = from_enu(&pose, &twist);
            assert_eq!(back.x.to_bits(), s.x.to_bits());
            assert_eq!(back.z.to_bits(), s.z.to_bits());
            assert_eq!(back.u.to_bits(), s.u.to_bits());
            assert_eq!(back.w.to_bits(), s.w.to_bits());
            assert_eq!(back.q.to_bits(), s.q.to_bits());
            let d = ulps(back.theta, s.theta);
            assert!(d <= 1, "theta {theta}: {d} ulps");
            off += (d > 0) as usize;
        }
        // Some do cost the ulp (else VehicleState would not be needed): between 1 % and
        // 40 % of the angles.
        eprintln!("pitch round trip: {off} of {n} angles 1 ulp off, none more");
        assert!(off * 100 > n && off * 100 < 40 * n, "{off} of {n} off");
    }

    #[test]
    fn the_orientation_is_a_nose_up_rotation_in_enu() {
        // θ = +0.5 rad nose up: the body x axis (forward) must point up (ENU z > 0).
        let s = State {
            theta: 0.5,
            ..State::default()
        };
        let (pose, _) = to_enu(&s);
        let q = pose.orientation;
        // Rotate (1, 0, 0): z component of R·x = 2(xz − wy).
        let fwd_z = 2.0 * (q.x * q.z - q.w * q.y);
        assert!((fwd_z - 0.5f64.sin()).abs() < 1e-15, "{fwd_z}");
        // A unit quaternion.
        let n = q.w * q.w + q.y * q.y;
        assert!((n - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_yawed_orientation_gives_its_euler_pitch() {
        // Yaw 0.3 about z, then pitch nose up 0.2 (−0.2 about y): q = qz(0.3)·qy(−0.2).
        let (sz, cz) = (0.15f64.sin(), 0.15f64.cos());
        let (sy, cy) = ((-0.1f64).sin(), (-0.1f64).cos());
        let q = Quaternion {
            w: cz * cy,
            x: -sz * sy,
            y: cz * sy,
            z: sz * cy,
        };
        assert!((pitch(&q) - 0.2).abs() < 1e-15, "{}", pitch(&q));
    }
}
