//! Frames: auvpf's states (SPEC §2 and §17, marine NED/FRD) ↔ ROS's REP 103/105 `odom`
//! (ENU) and `base_link` (FLU) of `nav_msgs/Odometry`.
//!
//! **Vertical plane** (a 2-D scenario, [`to_enu`], [`from_enu`]): auvpf's 2-D state is in
//! a vertical plane: x horizontal along the path, z down, θ the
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
//! [`crate::msg::VehicleState`], the same doubles in auvpf's own frame (REP 156's
//! `_ned`/`_frd` naming: frames `odom_ned`, `base_link_frd`). An orientation with roll or
//! yaw gives its ZYX-Euler pitch; lateral position, lateral
//! velocity, roll and yaw rates are not used by the 2-D controller.
//!
//! **6-DOF** (a 3-D scenario, SPEC §17, [`to_enu_3d`], [`from_enu_3d`]): auvpf's
//! [`State3d`] is NED (x north, y east, z down; zyx Euler angles φ θ ψ, ψ = 0 north,
//! positive to starboard) with body FRD velocities. REP 103's conversion: earth
//! NED → ENU swaps x and y and negates z; body FRD → FLU negates y and z. As rotations,
//! R_ENU←FLU = R_z(π/2)·R_x(π)·R_NED←FRD·R_x(π), whose zyx Euler angles are
//! (roll φ, pitch −θ, yaw π/2 − ψ): a heading of +90° (east) in NED is a yaw of 0 in ENU,
//! nose up is a negative ENU pitch, starboard down a positive ENU roll.
//!
//! | auvpf 3-D (NED/FRD) | Odometry (ENU/FLU) |
//! |---|---|
//! | x (north), y (east), z (down), m | `pose.pose.position` = (y, x, −z) |
//! | φ, θ, ψ, rad | `pose.pose.orientation` = q_z(π/2 − ψ)·q_y(−θ)·q_x(φ) |
//! | u, v, w (FRD), m/s | `twist.twist.linear` = (u, −v, −w) |
//! | p, q, r (FRD), rad/s | `twist.twist.angular` = (p, −q, −r) |
//!
//! Back, the Euler angles of the (normalised) quaternion: roll = atan2(2(wx + yz),
//! w² − x² − y² + z²), pitch = asin(2(wy − zx)/|q|²), yaw = atan2(2(wz + xy),
//! w² + x² − y² − z²); ψ = π/2 − yaw, unwrapped to the turn nearest a given heading (a
//! helix's ψ runs over several turns; the quaternion knows none). Positions and
//! velocities cross exactly, the angles to within a few ulps (measured in the tests
//! below), so the bit-exact 3-D path is [`crate::msg::VehicleState`] too. The vertical
//! plane's mapping is not this one restricted to y = φ = ψ = 0: it lays the plane
//! east–west (its x is ENU x), which this mapping does for ψ = π/2; a 2-D peer and a 3-D
//! one each use their own, as the scenario says.
//!
//! Trigonometry is the standard library's (the platform's libm, as the simulator's
//! default `elementary` functions): glibc's atan2 keeps the round trip within one ulp,
//! where the `libm` crate's costs two for some angles (measured).

use crate::msg::{Odometry, Pose, Quaternion, Twist, Vector3, VehicleState};
use auvpf_core::math::wrap_angle;
use auvpf_core::state::State;
use auvpf_core::state3d::State3d;
use std::f64::consts::{FRAC_PI_2, PI};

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

/// The vertical-plane state a [`VehicleState`] carries (no conversion).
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

/// The 6-DOF state a [`VehicleState`] carries (no conversion; a vertical-plane vehicle's
/// has y = φ = ψ = v = p = r = 0).
pub fn from_vehicle_state_3d(v: &VehicleState) -> State3d {
    State3d {
        x: v.x,
        y: v.y,
        z: v.z,
        phi: v.phi,
        theta: v.theta,
        psi: v.psi,
        u: v.u,
        v: v.v,
        w: v.w,
        p: v.p,
        q: v.q,
        r: v.r,
    }
}

/// The unit quaternion q_z(yaw)·q_y(pitch)·q_x(roll) (zyx Euler angles, rad).
pub fn quaternion_zyx(roll: f64, pitch: f64, yaw: f64) -> Quaternion {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sy, cy) = (0.5 * yaw).sin_cos();
    Quaternion {
        w: cr * cp * cy + sr * sp * sy,
        x: sr * cp * cy - cr * sp * sy,
        y: cr * sp * cy + sr * cp * sy,
        z: cr * cp * sy - sr * sp * cy,
    }
}

/// The zyx Euler angles (roll, pitch, yaw), rad, of a quaternion (any non-zero norm).
pub fn euler_zyx(q: &Quaternion) -> (f64, f64, f64) {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let n = w * w + x * x + y * y + z * z;
    let roll = (2.0 * (w * x + y * z)).atan2(w * w - x * x - y * y + z * z);
    let pitch = (2.0 * (w * y - z * x) / n).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(w * w + x * x - y * y - z * z);
    (roll, pitch, yaw)
}

/// The ENU/FLU pose and twist of a 6-DOF auvpf state (REP 103, table above).
pub fn to_enu_3d(s: &State3d) -> (Pose, Twist) {
    let mut pose = Pose::default();
    pose.position.x = s.y;
    pose.position.y = s.x;
    pose.position.z = -s.z;
    pose.orientation = quaternion_zyx(s.phi, -s.theta, FRAC_PI_2 - s.psi);
    let twist = Twist {
        linear: Vector3 {
            x: s.u,
            y: -s.v,
            z: -s.w,
        },
        angular: Vector3 {
            x: s.p,
            y: -s.q,
            z: -s.r,
        },
    };
    (pose, twist)
}

/// The 6-DOF auvpf state of an ENU/FLU pose and twist, its heading ψ on the turn nearest
/// `psi_near` (rad: |ψ − psi_near| ≤ π).
pub fn from_enu_3d(pose: &Pose, twist: &Twist, psi_near: f64) -> State3d {
    let (roll, pitch, yaw) = euler_zyx(&pose.orientation);
    let psi = FRAC_PI_2 - yaw;
    State3d {
        x: pose.position.y,
        y: pose.position.x,
        z: -pose.position.z,
        phi: roll,
        theta: -pitch,
        psi: nearest_turn(psi, psi_near),
        u: twist.linear.x,
        v: -twist.linear.y,
        w: -twist.linear.z,
        p: twist.angular.x,
        q: -twist.angular.y,
        r: -twist.angular.z,
    }
}

/// `psi` plus the whole turns that bring it within π of `near`, rad (`psi` itself, exactly,
/// when it already is).
pub fn nearest_turn(psi: f64, near: f64) -> f64 {
    if wrap_angle(psi - near) == psi - near {
        return psi;
    }
    psi + (2.0 * PI) * ((near - psi) / (2.0 * PI)).round()
}

/// The 6-DOF state an Odometry message carries (ψ nearest `psi_near`, see [`from_enu_3d`]).
pub fn from_odometry_3d(o: &Odometry, psi_near: f64) -> State3d {
    from_enu_3d(&o.pose.pose, &o.twist.twist, psi_near)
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

    /// R_ENU←FLU of a quaternion, row-major.
    fn rotation(q: &Quaternion) -> [[f64; 3]; 3] {
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ]
    }

    fn apply(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
        core::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    }

    fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
        a.iter().zip(b).all(|(a, b)| (a - b).abs() <= tol)
    }

    fn attitude(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
        rotation(
            &to_enu_3d(&State3d {
                phi,
                theta,
                psi,
                ..State3d::default()
            })
            .0
            .orientation,
        )
    }

    #[test]
    fn a_heading_of_ninety_degrees_east_in_ned_is_a_yaw_of_zero_in_enu() {
        let (pose, _) = to_enu_3d(&State3d {
            psi: FRAC_PI_2,
            ..State3d::default()
        });
        let q = pose.orientation;
        assert_eq!((q.w, q.x, q.y, q.z), (1.0, 0.0, 0.0, 0.0), "{q:?}");
        // North (ψ = 0) is an ENU yaw of +90°: forward points along ENU y.
        let fwd = apply(&attitude(0.0, 0.0, 0.0), [1.0, 0.0, 0.0]);
        assert!(close(fwd, [0.0, 1.0, 0.0], 1e-15), "{fwd:?}");
        let (_, _, yaw) = euler_zyx(&to_enu_3d(&State3d::default()).0.orientation);
        assert!((yaw - FRAC_PI_2).abs() < 1e-15, "{yaw}");
        // West (ψ = −90°) is an ENU yaw of 180°.
        let fwd = apply(&attitude(0.0, 0.0, -FRAC_PI_2), [1.0, 0.0, 0.0]);
        assert!(close(fwd, [-1.0, 0.0, 0.0], 1e-15), "{fwd:?}");
    }

    #[test]
    fn nose_up_points_forward_up_and_starboard_down_lifts_the_left_side() {
        // Heading east, nose up 0.3 rad: forward = (cos 0.3 east, 0, sin 0.3 up).
        let fwd = apply(&attitude(0.0, 0.3, FRAC_PI_2), [1.0, 0.0, 0.0]);
        assert!(
            close(fwd, [0.3f64.cos(), 0.0, 0.3f64.sin()], 1e-15),
            "{fwd:?}"
        );
        let (_, pitch, _) = euler_zyx(
            &to_enu_3d(&State3d {
                theta: 0.3,
                ..State3d::default()
            })
            .0
            .orientation,
        );
        assert!((pitch + 0.3).abs() < 1e-15, "ENU pitch {pitch}");
        // Heading east, roll 0.2 rad starboard down: the body's left (FLU y) points north
        // and up, its right side (FRD y) down.
        let left = apply(&attitude(0.2, 0.0, FRAC_PI_2), [0.0, 1.0, 0.0]);
        assert!(
            close(left, [0.0, 0.2f64.cos(), 0.2f64.sin()], 1e-15),
            "{left:?}"
        );
        let (roll, _, _) = euler_zyx(
            &to_enu_3d(&State3d {
                phi: 0.2,
                ..State3d::default()
            })
            .0
            .orientation,
        );
        assert!((roll - 0.2).abs() < 1e-15, "ENU roll {roll}");
    }

    #[test]
    fn the_attitude_is_the_plants_rotation_seen_in_enu_and_flu() {
        // R_ENU←FLU = T·R_NED←FRD·B with T the NED → ENU vector map and B = FLU → FRD, the
        // NED rotation from the plant's own kinematics (auvpf_core::euler).
        let t = |v: [f64; 3]| [v[1], v[0], -v[2]];
        let b = |v: [f64; 3]| [v[0], -v[1], -v[2]];
        let mut worst = 0.0f64;
        for i in 0..9 {
            for j in 0..9 {
                for k in 0..9 {
                    let (phi, theta, psi) = (
                        -3.0 + 0.75 * i as f64,
                        -1.35 + 0.3375 * j as f64,
                        -9.0 + 2.25 * k as f64,
                    );
                    let ned = auvpf_core::euler::EulerTrig::new(phi, theta, psi).rotation();
                    let enu = attitude(phi, theta, psi);
                    for v in [
                        [1.0, 0.0, 0.0],
                        [0.0, 1.0, 0.0],
                        [0.0, 0.0, 1.0],
                        [0.3, -0.5, 0.7],
                    ] {
                        let a = apply(&enu, v);
                        let e = t(apply(&ned, b(v)));
                        worst = a
                            .iter()
                            .zip(e)
                            .map(|(a, e)| (a - e).abs())
                            .fold(worst, f64::max);
                    }
                }
            }
        }
        assert!(worst < 1e-14, "worst component difference {worst:e}");
    }

    #[test]
    fn a_6dof_round_trip_is_exact_but_for_the_angles_last_bits() {
        let (mut worst, mut exact, mut n) = (0.0f64, 0usize, 0usize);
        for i in 0..40 {
            for j in 0..40 {
                for k in 0..25 {
                    let s = State3d {
                        x: 3.25 * i as f64 - 7.1,
                        y: -0.7 * j as f64 + 1e-3,
                        z: 10.0 + 0.01 * k as f64,
                        phi: -1.5 + 3.0 * i as f64 / 39.0,
                        theta: -1.39 + 2.78 * j as f64 / 39.0,
                        psi: -20.0 + 40.0 * k as f64 / 24.0,
                        u: 1.5 + 1e-7 * i as f64,
                        v: -0.01 * j as f64,
                        w: 0.02 * k as f64,
                        p: 0.1 * i as f64,
                        q: -0.03 * j as f64,
                        r: 0.2 - 0.01 * k as f64,
                    };
                    let (pose, twist) = to_enu_3d(&s);
                    // The heading's turn from a neighbour 1 rad off.
                    let back = from_enu_3d(&pose, &twist, s.psi + 1.0);
                    for (a, b) in [
                        (back.x, s.x),
                        (back.y, s.y),
                        (back.z, s.z),
                        (back.u, s.u),
                        (back.v, s.v),
                        (back.w, s.w),
                        (back.p, s.p),
                        (back.q, s.q),
                        (back.r, s.r),
                    ] {
                        assert_eq!(a.to_bits(), b.to_bits(), "{s:?}");
                    }
                    for (a, b) in [(back.phi, s.phi), (back.theta, s.theta), (back.psi, s.psi)] {
                        worst = worst.max((a - b).abs());
                        exact += (a == b) as usize;
                        n += 1;
                    }
                }
            }
        }
        // Some angles cost bits (else the exact VehicleState would not be needed), none
        // more than a few 1e-15 rad at |θ| ≤ 1.39 rad (80°), over six turns of ψ.
        eprintln!("6-DOF round trip: {exact} of {n} angles exact, worst {worst:e} rad");
        assert!(exact < n && worst > 0.0);
        assert!(worst < 1e-13, "worst angle difference {worst:e} rad");
    }

    #[test]
    fn the_heading_keeps_its_turn() {
        assert_eq!(nearest_turn(0.5, 0.0), 0.5);
        assert_eq!(nearest_turn(-3.0, 0.0), -3.0);
        let psi = nearest_turn(0.5, 2.0 * PI + 0.4);
        assert!((psi - (2.0 * PI + 0.5)).abs() < 1e-15, "{psi}");
        let psi = nearest_turn(3.1, -3.1 - 4.0 * PI);
        assert!((psi - (3.1 - 6.0 * PI)).abs() < 1e-14, "{psi}");
    }
}
