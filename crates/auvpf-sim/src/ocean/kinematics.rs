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
