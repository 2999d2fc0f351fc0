//! Path-following errors in 3-D (SPEC §17, the frame of MSS `ALOS3D.m`) and their
//! dynamics.
//!
//! The path frame at the virtual target is the earth frame turned by the path's azimuth
//! and then its elevation, F = R_z(π_h) R_y(π_v): its x axis is the path's tangent, its y
//! axis horizontal to the right of the path, its z axis below it. The errors are the
//! vehicle's position in it,
//!
//!   (x_e, y_e, z_e) = R_y(π_v)ᵀ R_z(π_h)ᵀ (p − p_F),
//!
//! so y_e > 0 is to starboard of the path and z_e > 0 below it, whichever way the path
//! heads. On a vertical-plane path heading +x (π_h = 0) x_e and z_e are §3's, bit for bit.
//! (MSS `crosstrackWpt3D.m` writes its R_z with the (2,1) entry's sign flipped, which
//! turns y_e the wrong way for any π_h ≠ 0; `ALOS3D.m` has it right.)
//!
//! **Dynamics.** The frame turns at ω_F = (−π̇_h sin π_v, π̇_v, π̇_h cos π_v) in its own
//! axes (π̇ = (dπ/ds) ṡ as the target moves at ṡ), so with v_p = Fᵀṗ the vehicle's ground
//! velocity in path axes,
//!
//!   ė = −ω_F × e + v_p − (ṡ, 0, 0),
//!
//! i.e. ẋ_e = v_px − ṡ − π̇_v z_e + π̇_h cos π_v y_e,
//!      ẏ_e = v_py − π̇_h (cos π_v x_e + sin π_v z_e),
//!      ż_e = v_pz + π̇_v x_e + π̇_h sin π_v y_e.
//! On a vertical-plane path this is Eq. (4): ż_e = c_c ṡ x_e − U sin v_e.

use crate::elementary::sin_cos;
use crate::path3::PathGeometry3;

/// The vehicle's position in the path frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Errors3 {
    /// Along-track error x_e, m.
    pub x_e: f64,
    /// Cross-track error to starboard of the path y_e, m.
    pub y_e: f64,
    /// Cross-track error below the path z_e, m.
    pub z_e: f64,
}

impl Errors3 {
    /// The 3-D cross-track distance √(y_e² + z_e²), m.
    #[inline]
    pub fn cross_track(&self) -> f64 {
        crate::elementary::hypot(self.y_e, self.z_e)
    }
}

/// The path frame F = R_z(π_h) R_y(π_v) at one virtual-target position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFrame {
    /// The geometry it was made from.
    pub geometry: PathGeometry3,
    sh: f64,
    ch: f64,
    sv: f64,
    cv: f64,
}

impl Default for PathFrame {
    /// The frame of [`PathGeometry3::default`]: the earth frame at the origin.
    fn default() -> Self {
        Self::new(&PathGeometry3::default())
    }
}

impl PathFrame {
    /// The frame of `g`.
    #[inline]
    pub fn new(g: &PathGeometry3) -> Self {
        let (sh, ch) = sin_cos(g.pi_h);
        let (sv, cv) = sin_cos(g.pi_v);
        Self {
            geometry: *g,
            sh,
            ch,
            sv,
            cv,
        }
    }

    /// Fᵀ a = R_y(π_v)ᵀ R_z(π_h)ᵀ a: an earth-frame vector in path axes.
    #[inline]
    pub fn to_path(&self, a: [f64; 3]) -> [f64; 3] {
        let (x, y) = (
            self.ch * a[0] + self.sh * a[1],
            -self.sh * a[0] + self.ch * a[1],
        );
        [
            self.cv * x - self.sv * a[2],
            y,
            self.sv * x + self.cv * a[2],
        ]
    }

    /// The errors of a vehicle at earth position `p`, m.
    #[inline]
    pub fn errors(&self, p: [f64; 3]) -> Errors3 {
        let f = &self.geometry.p_f;
        let [x_e, y_e, z_e] = self.to_path([p[0] - f[0], p[1] - f[1], p[2] - f[2]]);
        Errors3 { x_e, y_e, z_e }
    }

    /// (π̇_h, π̇_v), rad/s, for a target moving at `s_dot` m/s.
    #[inline]
    pub fn angle_rates(&self, s_dot: f64) -> (f64, f64) {
        (
            self.geometry.dpi_h_ds * s_dot,
            self.geometry.dpi_v_ds * s_dot,
        )
    }

    /// ė = −ω_F × e + v_p − (ṡ, 0, 0) for errors `e`, ground velocity in path axes `v_p`
    /// (m/s) and target speed `s_dot` (m/s): (ẋ_e, ẏ_e, ż_e), m/s.
    #[inline]
    pub fn error_rates(&self, e: &Errors3, v_p: &[f64; 3], s_dot: f64) -> [f64; 3] {
        let (pi_h_dot, pi_v_dot) = self.angle_rates(s_dot);
        let (h_cos, h_sin) = (pi_h_dot * self.cv, pi_h_dot * self.sv);
        [
            v_p[0] - s_dot - pi_v_dot * e.z_e + h_cos * e.y_e,
            v_p[1] - (h_cos * e.x_e + h_sin * e.z_e),
            v_p[2] + pi_v_dot * e.x_e + h_sin * e.y_e,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frenet::FrenetErrors;
    use crate::path::{Path, SinePath, TanhPath};
    use crate::path3::{
        fit_waypoints3, Helix, InVerticalPlane, Lawnmower, Path3, Segment3, WaypointPath3,
        WaypointShape3,
    };

    #[test]
    fn hand_computed_errors() {
        // A level path heading +y (π_h = 90°; its starboard side is −x): a vehicle at
        // p − p_F = (−2, 1, 0.5) is 1 m ahead, 2 m to starboard and 0.5 m below.
        let g = PathGeometry3 {
            p_f: [10.0, 20.0, 5.0],
            pi_h: core::f64::consts::FRAC_PI_2,
            ..Default::default()
        };
        let e = PathFrame::new(&g).errors([8.0, 21.0, 5.5]);
        assert!(
            (e.x_e - 1.0).abs() < 1e-15
                && (e.y_e - 2.0).abs() < 1e-15
                && (e.z_e - 0.5).abs() < 1e-15
        );
        assert!((e.cross_track() - 4.25f64.sqrt()).abs() < 1e-15);
        // A path climbing at 30° heading +x: 1 m straight below P is ahead by −sin 30° and
        // below by cos 30° (as §3).
        let g = PathGeometry3 {
            pi_v: core::f64::consts::FRAC_PI_6,
            ..g
        };
        let e = PathFrame::new(&g).errors([10.0, 20.0, 6.0]);
        assert!((e.x_e + 0.5).abs() < 1e-15 && (e.z_e - 3f64.sqrt() / 2.0).abs() < 1e-15);
    }

    #[test]
    fn on_vertical_plane_paths_heading_plus_x_they_are_section_3s_bit_for_bit() {
        let check = |path: &dyn Path, omega: f64, p: [f64; 3]| {
            let g2 = path.geometry(omega);
            let e2 = FrenetErrors::new(p[0], p[2], 0.0, &g2);
            let g3 = crate::path3::PathGeometry3::from_point(&{
                let q = path.point(omega);
                crate::path3::PathPoint3 {
                    p: [q.x, 0.0, q.z],
                    d: [q.dx, 0.0, q.dz],
                    dd: [q.ddx, 0.0, q.ddz],
                }
            });
            let e3 = PathFrame::new(&g3).errors(p);
            assert_eq!(e3.x_e.to_bits(), e2.x_e.to_bits(), "x_e at ω = {omega}");
            assert_eq!(e3.z_e.to_bits(), e2.z_e.to_bits(), "z_e at ω = {omega}");
            assert_eq!(e3.y_e, p[1], "y_e is the offset from the plane");
        };
        for (i, omega) in [0.0, 13.7, 40.0, 75.0, 101.3].into_iter().enumerate() {
            let p = [
                omega + 0.3 * i as f64 - 0.5,
                0.0,
                10.0 + 0.7 * i as f64 - 1.1,
            ];
            check(&TanhPath::paper(), omega, p);
            check(&SinePath::paper(), omega, p);
            check(&TanhPath::paper(), omega, [p[0], 0.8, p[2]]);
        }
        // The InVerticalPlane adapter gives the same geometry.
        let a = InVerticalPlane(TanhPath::paper()).geometry(60.0);
        assert_eq!(
            a.pi_v.to_bits(),
            TanhPath::paper().geometry(60.0).v_f.to_bits()
        );
    }

    #[test]
    fn a_path_heading_minus_x_keeps_z_e_positive_below() {
        // §3's frame turns over on such a path (z_e = −1 for a vehicle 1 m below); here
        // the azimuth takes the turn and z_e stays +1.
        let g = PathGeometry3::from_point(&crate::path3::PathPoint3 {
            p: [5.0, 0.0, 10.0],
            d: [-1.0, 0.0, 0.0],
            dd: [0.0; 3],
        });
        let e = PathFrame::new(&g).errors([5.0, 0.0, 11.0]);
        assert!((e.z_e - 1.0).abs() < 1e-15 && e.x_e.abs() < 1e-15, "{e:?}");
    }

    /// The analytic ė against a central difference of e(t) along a trajectory p(t) with
    /// the target moving as ω(t), ṡ = ω̇/(dω/ds).
    /// Samples whose target lies within 0.01 of a `joint` of the path (where its
    /// curvature jumps, so ė jumps) are skipped.
    fn check_dynamics<P: Path3>(path: &P, joints: &[f64]) {
        // A vehicle circling and bobbing near each path while the target runs ahead of
        // and behind it (ω(t) = 1.4 t + 3 sin 0.2 t).
        let p = |t: f64| {
            [
                1.5 * t + 2.0 * (0.3 * t).sin(),
                31.0 * (0.05 * t).sin() - 2.0,
                10.0 + 0.1 * t + (0.4 * t).cos(),
            ]
        };
        let v = |t: f64| {
            [
                1.5 + 0.6 * (0.3 * t).cos(),
                1.55 * (0.05 * t).cos(),
                0.1 - 0.4 * (0.4 * t).sin(),
            ]
        };
        let omega = |t: f64| 1.4 * t + 3.0 * (0.2 * t).sin();
        let omega_dot = |t: f64| 1.4 + 0.6 * (0.2 * t).cos();
        let h = 1e-5;
        let e_at = |t: f64| PathFrame::new(&path.geometry(omega(t))).errors(p(t));
        let mut checked = 0;
        for k in 0..80 {
            let t = 0.37 + 1.9 * k as f64;
            if joints.iter().any(|j| (omega(t) - j).abs() < 0.01) {
                continue;
            }
            checked += 1;
            let frame = PathFrame::new(&path.geometry(omega(t)));
            let s_dot = omega_dot(t) / frame.geometry.domega_ds;
            let analytic = frame.error_rates(&e_at(t), &frame.to_path(v(t)), s_dot);
            let (a, b) = (e_at(t - h), e_at(t + h));
            let fd = [
                (b.x_e - a.x_e) / (2.0 * h),
                (b.y_e - a.y_e) / (2.0 * h),
                (b.z_e - a.z_e) / (2.0 * h),
            ];
            for i in 0..3 {
                assert!(
                    (analytic[i] - fd[i]).abs() < 1e-6,
                    "ė[{i}] at t = {t}: {} vs {}",
                    analytic[i],
                    fd[i]
                );
            }
        }
        assert!(checked > 60, "only {checked} samples away from joints");
    }

    #[test]
    fn error_dynamics_are_the_derivative_along_trajectories() {
        check_dynamics(&Helix::remus(), &[]);
        check_dynamics(&InVerticalPlane(SinePath::paper()), &[]);
        let mower = Lawnmower::remus();
        let period = mower.leg_length + core::f64::consts::PI * mower.spacing / 2.0;
        let joints: std::vec::Vec<f64> = (0..6)
            .flat_map(|i| {
                [
                    f64::from(i) * period,
                    f64::from(i) * period + mower.leg_length,
                ]
            })
            .collect();
        check_dynamics(&mower, &joints);
        let pts = [
            [0.0, 0.0, 5.0],
            [40.0, 10.0, 12.0],
            [60.0, 50.0, 8.0],
            [100.0, 40.0, 20.0],
            [140.0, 90.0, 20.0],
        ];
        let mut segs = [Segment3::default(); 7];
        let mut work = [0.0; 15];
        let n = fit_waypoints3(&pts, WaypointShape3::Spline, &mut segs, &mut work).unwrap();
        check_dynamics(&WaypointPath3::new(&segs[..n]).unwrap(), &[]);
        let shape = WaypointShape3::Legs { turn_radius: 8.0 };
        let n = fit_waypoints3(&pts, shape, &mut segs, &mut work).unwrap();
        let joints: std::vec::Vec<f64> = segs[..n].iter().map(|s| s.omega0).collect();
        check_dynamics(&WaypointPath3::new(&segs[..n]).unwrap(), &joints);
    }
}
