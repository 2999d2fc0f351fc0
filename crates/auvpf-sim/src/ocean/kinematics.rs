//! The sea's flow at a point (SPEC §14): the orbital velocity, acceleration and dynamic
//! pressure head of the waves, earth axes x forward, y starboard, z **down**, plus the
//! inertia (diffraction) force they exert on a hull through its added mass.
//!
//! **The 3-D interface.** [`super::WaveField::sample`] (once per controller sample, fast,
//! held over the sample) and [`super::WaveField::sample_exact`] (any time, the direct
//! sum) take a point (x, y, z) and give a [`WaveKinematics`] of 3-vectors; the current's
//! [`super::Current::sample_at`] gives its earth 3-vector at the vehicle's depth. A 6-DOF
//! plant calls them as they are; the vertical-plane plants evaluate them at y = 0 and use
//! the x and z components (a cross-track flow would push the vehicle sideways, which they
//! do not represent).
//!
//! **Airy, deep water.** Component j (amplitude a, frequency ω, k = ω²/g, direction β it
//! travels toward, from +x toward +y) with φ = k(x cos β + y sin β) − ωt + ε has the
//! surface elevation ζ = a cos φ (positive up) and at depth z
//!
//!   u_h = aω e^{−kz} cos φ (along β),  w = −aω e^{−kz} sin φ (down),
//!   a_h = ∂u_h/∂t = aω² e^{−kz} sin φ,  a_z = ∂w/∂t = aω² e^{−kz} cos φ,
//!   η_p/(ρg) = a e^{−kz} cos φ,
//!
//! so water under a crest moves with the wave and accelerates downward. The accelerations
//! are the time derivatives at a fixed point (SPEC §14; the convective part is second
//! order). The gradient of the acceleration, ∂a_i/∂x_j, is symmetric (the flow is
//! irrotational) and traceless (incompressible); it is what the added mass of a long hull
//! feels as a pitching acceleration of the water.

use auvpf_core::euler::EulerTrig;

/// The waves' flow at one point and instant. Earth axes x forward, y starboard, z down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaveKinematics {
    /// Orbital velocity (v_x, v_y, v_z), m/s.
    pub velocity: [f64; 3],
    /// Orbital acceleration ∂v/∂t at the fixed point, m/s².
    pub acceleration: [f64; 3],
    /// Gradient of the acceleration, `acceleration_gradient[i][j]` = ∂a_i/∂x_j, 1/s²
    /// (symmetric, traceless).
    pub acceleration_gradient: [[f64; 3]; 3],
    /// Dynamic pressure head η_p/(ρg) = Σ a e^{−kz} cos φ, m (what a pressure depth cell
    /// adds to the depth it reads).
    pub pressure_head: f64,
}

impl WaveKinematics {
    /// The (x, z) components of the velocity, for the vertical-plane plants.
    #[inline]
    pub fn velocity_xz(&self) -> (f64, f64) {
        (self.velocity[0], self.velocity[2])
    }

    /// The fluid's acceleration felt by a hull pitched by θ (given (sin θ, cos θ)) in
    /// the vertical plane, as the body-axis accelerations (a_u m/s², a_w m/s², q̇ rad/s²)
    /// of a body that would move with it: (a_u, a_w) = Rᵀ(θ)(a_x, a_z), and q̇ = −∂a_w/∂ξ,
    /// the rate at which the water's normal acceleration a_w = a·n grows along the hull
    /// axis e_ξ = (cos θ, −sin θ), turned into a pitch acceleration (a body point at ξ
    /// moving down at −ξq̇ follows a_w(ξ) = a_w + ξ ∂a_w/∂ξ).
    #[inline]
    pub fn body_acceleration(&self, (sin, cos): (f64, f64)) -> (f64, f64, f64) {
        let [ax, _, az] = self.acceleration;
        let (au, aw) = super::axes::earth_to_body((sin, cos), (ax, az));
        let g = &self.acceleration_gradient;
        // n = (sin θ, cos θ), e_ξ = (cos θ, −sin θ) in (x, z): ∂a_w/∂ξ = nᵀ G e_ξ.
        let (gx, gz) = (g[0][0] * cos - g[0][2] * sin, g[2][0] * cos - g[2][2] * sin);
        (au, aw, -(sin * gx + cos * gz))
    }
}

impl WaveKinematics {
    /// The fluid's acceleration felt by a hull at attitude `trig` in six degrees of
    /// freedom, as the body-axis accelerations (a_u, a_v, a_w m/s²; ṗ, q̇, ṙ rad/s²) of a
    /// body that would move with it: (a_u, a_v, a_w) = Rᵀ(Θ)a; q̇ = −∂a_w/∂ξ and
    /// ṙ = +∂a_v/∂ξ, the rates at which the water's normal and lateral accelerations grow
    /// along the hull axis e_ξ = R(Θ)e_x (a body point at ξ moves at w − ξq and v + ξr);
    /// ṗ = 0 (irrotational water has no rotation of its own about the axis, and a body
    /// of revolution none from its shape). In the vertical plane (φ = ψ = 0) this is
    /// [`WaveKinematics::body_acceleration`] with a_v = ṗ = ṙ = 0.
    #[inline]
    pub fn body_acceleration_3d(&self, trig: &EulerTrig) -> [f64; 6] {
        let r = trig.rotation();
        let a = trig.to_body(self.acceleration);
        let axis = [r[0][0], r[1][0], r[2][0]];
        let g = &self.acceleration_gradient;
        let along: [f64; 3] =
            core::array::from_fn(|i| g[i][0] * axis[0] + g[i][1] * axis[1] + g[i][2] * axis[2]);
        let d = trig.to_body(along);
        [a[0], a[1], a[2], 0.0, -d[2], d[1]]
    }
}

/// The diffraction (added-mass) force of the waves on a 6-DOF hull at attitude `trig`,
/// body axes (X, Y, Z N; K, M, N N·m): M_A·[`WaveKinematics::body_acceleration_3d`] with
/// the hull's 6×6 added-mass matrix `added_mass` (rows and columns u v w p q r; for
/// REMUS 100 M_A = −[X_u̇; Y_v̇, Y_ṙ; Z_ẇ, Z_q̇; K_ṗ; M_ẇ, M_q̇; N_v̇, N_ṙ]). Sway and
/// yaw are heave and pitch turned about the axis: Y = −Y_v̇ a_v − Y_ṙ ṙ, N = −N_v̇ a_v
/// − N_ṙ ṙ; roll is zero with ṗ = 0 and no roll coupling in M_A. In the vertical plane
/// it is [`diffraction`].
#[inline]
pub fn diffraction_3d(
    added_mass: &[[f64; 6]; 6],
    kinematics: &WaveKinematics,
    trig: &EulerTrig,
) -> [f64; 6] {
    let a = kinematics.body_acceleration_3d(trig);
    core::array::from_fn(|i| {
        let m = &added_mass[i];
        m[0] * a[0] + m[1] * a[1] + m[2] * a[2] + m[3] * a[3] + m[4] * a[4] + m[5] * a[5]
    })
}

/// The diffraction (added-mass) part of the inertia force of the waves on a hull in the
/// vertical plane, body axes (X N, Z N, M N·m nose-up): M_A·(a_u, a_w, q̇) with the
/// water's acceleration of [`WaveKinematics::body_acceleration`] and the hull's added
/// mass matrix `added_mass` (rows and columns u, w, q; M_A = −[[X_u̇, 0, 0], [0, Z_ẇ,
/// Z_q̇], [0, M_ẇ, M_q̇]]).
///
/// It is the M_A ν̇_r = M_A(ν̇ − a_w) of the relative-velocity equations moved to the
/// right-hand side (SPEC §14); the Froude–Krylov loads are the ρV·a part of the inertia
/// force (ρV + M_A)·a. The pitch moment is −M_ẇ a_w + M_q̇ ∂a_w/∂ξ: the first term alone
/// is zero for a fore–aft symmetric hull, and the second, the strip-theory moment
/// −∫ξ a₃₃(ξ) a_w(ξ) dξ of the acceleration's gradient along the hull, is then all of it
/// (a test checks its sign on a slender body that must pitch with the water).
#[inline]
pub fn diffraction(
    added_mass: &[[f64; 3]; 3],
    kinematics: &WaveKinematics,
    sin_cos_theta: (f64, f64),
) -> (f64, f64, f64) {
    let (au, aw, qd) = kinematics.body_acceleration(sin_cos_theta);
    let m = added_mass;
    (
        m[0][0] * au + m[0][1] * aw + m[0][2] * qd,
        m[1][0] * au + m[1][1] * aw + m[1][2] * qd,
        m[2][0] * au + m[2][1] * aw + m[2][2] * qd,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(a: [f64; 3], g: [[f64; 3]; 3]) -> WaveKinematics {
        WaveKinematics {
            acceleration: a,
            acceleration_gradient: g,
            ..Default::default()
        }
    }

    /// Level hull: the body acceleration is the earth one and q̇ = −∂a_z/∂x; pitched, it
    /// is the derivative of a·n along e_ξ, checked against a finite difference of a
    /// linear acceleration field a(r) = a₀ + G r.
    #[test]
    fn body_acceleration_is_the_rotated_field_and_its_gradient() {
        let g = [[0.3, 0.0, -0.2], [0.0, 0.1, 0.0], [-0.2, 0.0, -0.4]];
        let k = with([1.0, 0.0, 2.0], g);
        let (au, aw, qd) = k.body_acceleration((0.0, 1.0));
        assert_eq!((au, aw, qd), (1.0, 2.0, 0.2));
        let theta = 0.4f64;
        let (s, c) = theta.sin_cos();
        let field = |x: f64, z: f64| {
            (
                1.0 + g[0][0] * x + g[0][2] * z,
                2.0 + g[2][0] * x + g[2][2] * z,
            )
        };
        let normal = |xi: f64| {
            let (x, z) = (xi * c, -xi * s);
            let (ax, az) = field(x, z);
            ax * s + az * c
        };
        let h = 1e-4;
        let slope = (normal(h) - normal(-h)) / (2.0 * h);
        let (_, aw, qd) = k.body_acceleration((s, c));
        assert!((qd + slope).abs() < 1e-10, "{qd} vs {}", -slope);
        assert!((aw - normal(0.0)).abs() < 1e-15);
    }

    /// The 6-DOF body acceleration: in the vertical plane (φ = ψ = 0) it is the
    /// vertical plane's to round-off with a_v = ṗ = ṙ = 0 for a field without y terms;
    /// at any attitude (a_u, a_v, a_w) is Rᵀa and (q̇, ṙ) = (−∂a_w/∂ξ, ∂a_v/∂ξ) against a
    /// finite difference of the linear field along the body axis; rolled by 90° the
    /// body's sway axis is the earth's down, so a_v is a_z and ṙ is −q̇ of the level hull.
    #[test]
    fn body_acceleration_3d_is_the_rotated_field_and_its_gradient() {
        let g = [[0.3, 0.15, -0.2], [0.15, 0.1, 0.05], [-0.2, 0.05, -0.4]];
        let k = with([1.0, -0.7, 2.0], g);
        let plane = with(
            [1.0, 0.0, 2.0],
            [[0.3, 0.0, -0.2], [0.0, 0.1, 0.0], [-0.2, 0.0, -0.4]],
        );
        let theta = 0.4f64;
        let (au, aw, qd) = plane.body_acceleration(theta.sin_cos());
        let six = plane.body_acceleration_3d(&EulerTrig::new(0.0, theta, 0.0));
        for (a, b) in [(au, six[0]), (aw, six[2]), (qd, six[4])] {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
        assert_eq!((six[1], six[3], six[5]), (0.0, 0.0, 0.0));
        let trig = EulerTrig::new(0.3, -0.2, 1.1);
        let six = k.body_acceleration_3d(&trig);
        let body = trig.to_body(k.acceleration);
        assert_eq!(&six[..3], &body[..]);
        let axis = trig.to_earth([1.0, 0.0, 0.0]);
        let field = |xi: f64| -> [f64; 3] {
            let r = axis.map(|e| e * xi);
            let a: [f64; 3] = core::array::from_fn(|i| {
                k.acceleration[i] + (0..3).map(|j| g[i][j] * r[j]).sum::<f64>()
            });
            trig.to_body(a)
        };
        let h = 1e-4;
        let (fp, fm) = (field(h), field(-h));
        let (dv, dw) = ((fp[1] - fm[1]) / (2.0 * h), (fp[2] - fm[2]) / (2.0 * h));
        assert!(
            (six[4] + dw).abs() < 1e-10 && (six[5] - dv).abs() < 1e-10,
            "{six:?}"
        );
        assert_eq!(six[3], 0.0);
        let level = k.body_acceleration_3d(&EulerTrig::new(0.0, 0.0, 0.0));
        let rolled = k.body_acceleration_3d(&EulerTrig::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
        assert!((rolled[1] - level[2]).abs() < 1e-12 && (rolled[5] + level[4]).abs() < 1e-12);
    }

    /// The 6-DOF diffraction is M_A times that acceleration, and in the vertical plane
    /// it is [`diffraction`] with REMUS's (u, w, q) block; REMUS's matrix is axially
    /// symmetric (Y_v̇ = Z_ẇ, Y_ṙ = −Z_q̇, N_v̇ = −M_ẇ, N_ṙ = M_q̇), so a hull rolled by
    /// 90° feels in sway and yaw what the level hull feels in heave and pitch.
    #[test]
    fn diffraction_3d_turns_heave_and_pitch_into_sway_and_yaw() {
        let ma = [
            [0.93, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 35.5, 0.0, 0.0, 0.0, -1.93],
            [0.0, 0.0, 35.5, 0.0, 1.93, 0.0],
            [0.0, 0.0, 0.0, 0.0704, 0.0, 0.0],
            [0.0, 0.0, 1.93, 0.0, 4.88, 0.0],
            [0.0, -1.93, 0.0, 0.0, 0.0, 4.88],
        ];
        let ma3 = [[0.93, 0.0, 0.0], [0.0, 35.5, 1.93], [0.0, 1.93, 4.88]];
        let k = with(
            [0.5, 0.0, -1.5],
            [[0.0, 0.0, 0.1], [0.0; 3], [0.1, 0.0, 0.0]],
        );
        let theta = -0.3f64;
        let (x, z, m) = diffraction(&ma3, &k, theta.sin_cos());
        let six = diffraction_3d(&ma, &k, &EulerTrig::new(0.0, theta, 0.0));
        for (a, b) in [(x, six[0]), (z, six[2]), (m, six[4])] {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
        assert_eq!((six[1], six[3], six[5]), (0.0, 0.0, 0.0));
        let level = diffraction_3d(&ma, &k, &EulerTrig::new(0.0, 0.0, 0.0));
        let rolled = diffraction_3d(
            &ma,
            &k,
            &EulerTrig::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        );
        assert!((rolled[1] - level[2]).abs() < 1e-12, "{rolled:?} {level:?}");
        assert!((rolled[5] + level[4]).abs() < 1e-12, "{rolled:?} {level:?}");
        assert!(rolled[3].abs() < 1e-15);
    }

    /// M_A·(a_u, a_w, q̇) row by row, REMUS's matrix: X = 0.93 a_u, Z = 35.5 a_w + 1.93 q̇,
    /// M = 1.93 a_w + 4.88 q̇.
    #[test]
    fn diffraction_is_the_added_mass_times_the_water_acceleration() {
        let ma = [[0.93, 0.0, 0.0], [0.0, 35.5, 1.93], [0.0, 1.93, 4.88]];
        let k = with(
            [0.5, 0.0, -1.5],
            [[0.0, 0.0, 0.1], [0.0; 3], [0.1, 0.0, 0.0]],
        );
        let (x, z, m) = diffraction(&ma, &k, (0.0, 1.0));
        assert!((x - 0.465).abs() < 1e-15);
        assert!((z - (35.5 * -1.5 + 1.93 * -0.1)).abs() < 1e-12);
        assert!((m - (1.93 * -1.5 + 4.88 * -0.1)).abs() < 1e-12);
    }
}
