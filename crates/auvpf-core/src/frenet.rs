//! Serret–Frenet path-following errors, Eq. (3), and the rate ż_e of Eq. (4).

use crate::math::wrap_angle;
use crate::path::PathGeometry;

/// Errors of the vehicle relative to the virtual target P (Eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrenetErrors {
    /// Along-track error x_e, m.
    pub x_e: f64,
    /// Cross-track (vertical) error z_e, m; positive when the vehicle is below a path
    /// heading +x (the frame turns over for a path heading −x: see the crate's conventions).
    pub z_e: f64,
    /// Course error v_e = v − v_F wrapped into (−π, π], rad.
    pub v_e: f64,
}

impl FrenetErrors {
    /// Eq. (3) for a vehicle at (x, z) m with course angle `course` = θ − α, rad.
    #[inline]
    pub fn new(x: f64, z: f64, course: f64, g: &PathGeometry) -> Self {
        let (s, c) = crate::elementary::sin_cos(g.v_f);
        let (dx, dz) = (x - g.x_f, z - g.z_f);
        Self {
            x_e: dx * c - dz * s,
            z_e: dx * s + dz * c,
            v_e: wrap_angle(course - g.v_f),
        }
    }

    /// Eq. (4), second row: ż_e = c_c ṡ x_e − U sin v_e, m/s.
    #[inline]
    pub fn z_e_rate(&self, c_c: f64, s_dot: f64, speed: f64) -> f64 {
        self.z_e_rate_with_sin(c_c, s_dot, speed, crate::elementary::sin(self.v_e))
    }

    /// [`FrenetErrors::z_e_rate`] for a caller that already has `sin_v_e` = sin v_e.
    #[inline]
    pub fn z_e_rate_with_sin(&self, c_c: f64, s_dot: f64, speed: f64, sin_v_e: f64) -> f64 {
        c_c * s_dot * self.x_e - speed * sin_v_e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_errors() {
        // Horizontal path at depth 10: x_e, z_e are plain differences.
        let g = PathGeometry {
            x_f: 5.0,
            z_f: 10.0,
            v_f: 0.0,
            domega_ds: 1.0,
            c_c: 0.0,
        };
        let e = FrenetErrors::new(7.0, 11.0, 0.1, &g);
        assert_eq!((e.x_e, e.z_e, e.v_e), (2.0, 1.0, 0.1));
        // Path climbing at 30°: a vehicle 1 m straight below P.
        let g = PathGeometry {
            v_f: core::f64::consts::FRAC_PI_6,
            ..g
        };
        let e = FrenetErrors::new(5.0, 11.0, 0.0, &g);
        assert!((e.x_e - (-0.5)).abs() < 1e-15);
        assert!((e.z_e - 3f64.sqrt() / 2.0).abs() < 1e-15);
        assert!((e.v_e + core::f64::consts::FRAC_PI_6).abs() < 1e-15);
        // The error vector keeps the Euclidean distance.
        assert!((libm::hypot(e.x_e, e.z_e) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn paths_heading_minus_x_turn_the_frame_over() {
        // A level path heading −x: v_F = −atan2(0, −1) = −π. The frame is the earth frame
        // turned by π, so a vehicle 1 m below P has z_e = −1 (MSS crosstrackWpt3D: +1).
        let g = PathGeometry::from_point(&crate::path::PathPoint {
            x: 5.0,
            z: 10.0,
            dx: -1.0,
            ..Default::default()
        });
        assert!((g.v_f.abs() - core::f64::consts::PI).abs() < 1e-15);
        let e = FrenetErrors::new(5.0, 11.0, core::f64::consts::PI, &g);
        assert!((e.z_e + 1.0).abs() < 1e-15, "{}", e.z_e);
        assert!(e.x_e.abs() < 1e-15);
    }

    #[test]
    fn course_error_is_wrapped() {
        let g = PathGeometry {
            v_f: 3.0,
            ..PathGeometry::default()
        };
        let e = FrenetErrors::new(0.0, 0.0, -3.0, &g);
        assert!((e.v_e - (2.0 * core::f64::consts::PI - 6.0)).abs() < 1e-12);
    }
}
