//! The REMUS 100 in the vertical plane (SPEC §10): Prestero's coefficients, the coupled
//! rigid-body + added-mass model with body lift, Munk moment, fins and propeller, and the
//! paper-form nominal model a controller derives from the same coefficients.
//!
//! Source: T. Prestero, *Verification of a six-degree of freedom simulation model for
//! the REMUS autonomous underwater vehicle*, MIT/WHOI 2001, coefficient tables, with the
//! 6-DOF model restricted to v = p = r = φ = ψ = 0 (SNAME axes: x forward, z down, θ
//! nose-up; origin at the centre of buoyancy, x_g = x_b = z_b = 0).
//!
//! M ν̇ = τ, ν = (u, w, q), with
//! M = [[m − X_u̇, 0, m z_g], [0, m − Z_ẇ, −Z_q̇], [m z_g, −M_ẇ, I_yy − M_q̇]] and
//! - τ_X = −(W − B) sinθ + X_uu u|u| + (X_wq − m) w q + X_qq q² + K_T n|n|
//! - τ_Z = (W − B) cosθ + Z_ww w|w| + Z_qq q|q| + Z_uw u w + (Z_uq + m) u q + m z_g q²
//!   + Z_uuδ u² δ
//! - τ_M = −z_g W sinθ + M_ww w|w| + M_qq q|q| + M_uq u q + M_uw u w − m z_g w q + M_uuδ u² δ
//!
//! The vehicle is 9 N buoyant and open-loop unstable in pitch (M_uw > 0, the Munk
//! moment); level flight at 1.5 m/s needs θ = −3.27° and δ = −11.5°.

use crate::error::{finite, non_negative, positive, ParamError};
use crate::key::key;
use crate::model::{Accel, VehicleParams};
use crate::state::BodyState;

/// Gravitational acceleration g, m/s² (SPEC §10).
pub const G: f64 = 9.81;

/// Prestero's coefficients (SI; added masses in kg, kg·m, kg·m²; drag and lift
/// coefficients in the units that make each τ term a force in N or a moment in N·m).
/// Their names are the `plant.scale.*` keys of a REMUS scenario.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Remus100 {
    /// Weight W, N (the mass is m = W/g).
    pub W: f64,
    /// Buoyancy B, N.
    pub B: f64,
    /// Pitch inertia I_yy, kg·m².
    pub I_yy: f64,
    /// Centre of gravity below the centre of buoyancy z_g, m.
    pub z_g: f64,
    /// Surge added mass X_u̇, kg.
    pub X_udot: f64,
    /// Heave added mass Z_ẇ, kg.
    pub Z_wdot: f64,
    /// Heave added mass from pitch Z_q̇, kg·m.
    pub Z_qdot: f64,
    /// Pitch added inertia from heave M_ẇ, kg·m.
    pub M_wdot: f64,
    /// Pitch added inertia M_q̇, kg·m².
    pub M_qdot: f64,
    /// Surge drag X_uu, kg/m.
    pub X_uu: f64,
    /// Added-mass cross term X_wq, kg/rad.
    pub X_wq: f64,
    /// Added-mass cross term X_qq, kg·m/rad².
    pub X_qq: f64,
    /// Heave cross-flow drag Z_ww, kg/m.
    pub Z_ww: f64,
    /// Heave cross-flow drag from pitch Z_qq, kg·m/rad².
    pub Z_qq: f64,
    /// Body lift and fin lift Z_uw, kg/m.
    pub Z_uw: f64,
    /// Added-mass cross term and fin lift Z_uq, kg/rad.
    pub Z_uq: f64,
    /// Pitch cross-flow drag M_ww, kg.
    pub M_ww: f64,
    /// Pitch cross-flow drag M_qq, kg·m²/rad².
    pub M_qq: f64,
    /// Body and fin lift moment plus Munk moment M_uw, kg.
    pub M_uw: f64,
    /// Added-mass cross term and fin lift moment M_uq, kg·m/rad.
    pub M_uq: f64,
    /// Stern-plane lift Z_uuδ, kg/(m·rad).
    pub Z_uudelta: f64,
    /// Stern-plane moment M_uuδ, kg/rad.
    pub M_uudelta: f64,
    /// Propeller thrust coefficient K_T, N/(rad/s)²: X_prop = K_T n|n|.
    pub K_T: f64,
}

impl Remus100 {
    /// Prestero 2001 as printed in SPEC §10.
    pub const PRESTERO: Self = Self {
        W: 299.0,
        B: 308.0,
        I_yy: 3.45,
        z_g: 0.0196,
        X_udot: -0.93,
        Z_wdot: -35.5,
        Z_qdot: -1.93,
        M_wdot: -1.93,
        M_qdot: -4.88,
        X_uu: -1.62,
        X_wq: -35.5,
        X_qq: -1.93,
        Z_ww: -131.0,
        Z_qq: -0.632,
        Z_uw: -28.6,
        Z_uq: -5.22,
        M_ww: 3.18,
        M_qq: -188.0,
        M_uw: 24.0,
        M_uq: -2.0,
        Z_uudelta: -9.64,
        M_uudelta: -6.15,
        K_T: 1.5698e-4,
    };

    /// The speed u0 at which [`Remus100::nominal_model`] linearises, m/s.
    pub const NOMINAL_SPEED: f64 = 1.5;

    /// Hull length, m (the LOS look-ahead is usually 1.5–2.5 lengths).
    pub const LENGTH: f64 = 1.6;

    /// Mass m = W/g, kg (30.479… kg, not rounded).
    #[inline]
    pub fn mass(&self) -> f64 {
        self.W / G
    }

    /// The mass matrix M (constant).
    pub fn mass_matrix(&self) -> [[f64; 3]; 3] {
        let m = self.mass();
        [
            [m - self.X_udot, 0.0, m * self.z_g],
            [0.0, m - self.Z_wdot, -self.Z_qdot],
            [m * self.z_g, -self.M_wdot, self.I_yy - self.M_qdot],
        ]
    }

    /// The paper-form 3-DOF model of Eq. (2) from the same coefficients, linearised at
    /// surge speed `u0` (SPEC §10): m11 = m − X_u̇, m22 = m − Z_ẇ, m33 = I_yy − M_q̇,
    /// du2 = −X_uu, d22 = −Z_uw u0, dw2 = −Z_ww, d33 = −M_uq u0, dq2 = −M_qq, B = W,
    /// L = z_g, every other damping 0. Everything it leaves out (the coupling of M, the
    /// buoyancy, the Munk moment, the fins' heave force, the actuators) is uncertainty
    /// for the ESOs.
    pub fn nominal_model(&self, u0: f64) -> VehicleParams {
        let m = self.mass();
        VehicleParams {
            m11: m - self.X_udot,
            m22: m - self.Z_wdot,
            m33: self.I_yy - self.M_qdot,
            d11: 0.0,
            d22: -self.Z_uw * u0,
            d33: -self.M_uq * u0,
            du2: -self.X_uu,
            du3: 0.0,
            dw2: -self.Z_ww,
            dw3: 0.0,
            dq2: -self.M_qq,
            dq3: 0.0,
            b: self.W,
            l: self.z_g,
        }
    }

    /// The model prepared for evaluation, after checking W, B, I_yy > 0, every
    /// coefficient finite and M invertible with a positive diagonal; errors name the
    /// coefficient as `remus100.<name>`.
    pub fn dynamics(&self) -> Result<Remus100Dynamics, ParamError> {
        positive("remus100.W", self.W)?;
        positive("remus100.B", self.B)?;
        positive("remus100.I_yy", self.I_yy)?;
        for (key, v) in self.named() {
            finite(key, v)?;
        }
        // No thrust (K_T = 0) is a failed propeller; negative thrust per n|n| is nothing.
        non_negative("remus100.K_T", self.K_T)?;
        let m = self.mass_matrix();
        for (i, key) in ["remus100.X_udot", "remus100.Z_wdot", "remus100.M_qdot"]
            .into_iter()
            .enumerate()
        {
            if m[i][i] <= 0.0 {
                return Err(ParamError::new(
                    key,
                    m[i][i],
                    crate::Violation::Other("makes a diagonal entry of the mass matrix <= 0"),
                ));
            }
        }
        let inverse = invert3(&m).ok_or(ParamError::new(
            "remus100.M_wdot",
            self.M_wdot,
            crate::Violation::Other("makes the mass matrix singular"),
        ))?;
        Ok(Remus100Dynamics {
            c: *self,
            m: self.mass(),
            inverse,
        })
    }

    /// Every coefficient with its key (`remus100.<name>`), in declaration order.
    fn named(&self) -> [(&'static str, f64); 23] {
        macro_rules! named {
            ($($name:ident),*) => { [$((key!("remus100", self.$name), self.$name)),*] };
        }
        named!(
            W, B, I_yy, z_g, X_udot, Z_wdot, Z_qdot, M_wdot, M_qdot, X_uu, X_wq, X_qq, Z_ww, Z_qq,
            Z_uw, Z_uq, M_ww, M_qq, M_uw, M_uq, Z_uudelta, M_uudelta, K_T
        )
    }
}

impl Default for Remus100 {
    fn default() -> Self {
        Self::PRESTERO
    }
}

/// The forces and moment τ = (τ_X, τ_Z, τ_M) at one instant, N, N, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Surge force τ_X, N.
    pub x: f64,
    /// Heave force τ_Z, N.
    pub z: f64,
    /// Pitch moment τ_M, N·m.
    pub m: f64,
}

/// [`Remus100`] ready to be evaluated many times: M inverted once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Remus100Dynamics {
    c: Remus100,
    /// m = W/g, kg.
    m: f64,
    /// M⁻¹.
    inverse: [[f64; 3]; 3],
}

impl Remus100Dynamics {
    /// The coefficients.
    pub fn coefficients(&self) -> &Remus100 {
        &self.c
    }

    /// M⁻¹.
    pub fn inverse_mass_matrix(&self) -> &[[f64; 3]; 3] {
        &self.inverse
    }

    /// τ at body state `s` (with (sin θ, cos θ)), propeller speed `n` (rad/s) and
    /// stern-plane angle `delta` (rad).
    #[inline]
    pub fn loads(&self, s: &BodyState, (sin, cos): (f64, f64), n: f64, delta: f64) -> Loads {
        let c = &self.c;
        let BodyState { u, w, q, .. } = *s;
        let (m, wb) = (self.m, c.W - c.B);
        let uu_delta = u * u * delta;
        Loads {
            x: -wb * sin
                + c.X_uu * u * u.abs()
                + (c.X_wq - m) * w * q
                + c.X_qq * q * q
                + c.K_T * n * n.abs(),
            z: wb * cos
                + c.Z_ww * w * w.abs()
                + c.Z_qq * q * q.abs()
                + c.Z_uw * u * w
                + (c.Z_uq + m) * u * q
                + m * c.z_g * q * q
                + c.Z_uudelta * uu_delta,
            m: -c.z_g * c.W * sin
                + c.M_ww * w * w.abs()
                + c.M_qq * q * q.abs()
                + c.M_uq * u * q
                + c.M_uw * u * w
                - m * c.z_g * w * q
                + c.M_uudelta * uu_delta,
        }
    }

    /// ν̇ = M⁻¹ τ, m/s², m/s², rad/s².
    #[inline]
    pub fn accel(&self, s: &BodyState, sin_cos: (f64, f64), n: f64, delta: f64) -> Accel {
        self.solve(&self.loads(s, sin_cos, n, delta))
    }

    /// ν̇ = M⁻¹ (τ + `extra`), for external loads in body axes (waves), m/s², m/s², rad/s².
    #[inline]
    pub fn accel_with(
        &self,
        s: &BodyState,
        sin_cos: (f64, f64),
        n: f64,
        delta: f64,
        extra: &Loads,
    ) -> Accel {
        let t = self.loads(s, sin_cos, n, delta);
        self.solve(&Loads {
            x: t.x + extra.x,
            z: t.z + extra.z,
            m: t.m + extra.m,
        })
    }

    /// M⁻¹ t.
    #[inline]
    fn solve(&self, t: &Loads) -> Accel {
        let a = &self.inverse;
        Accel {
            u: a[0][0] * t.x + a[0][1] * t.z + a[0][2] * t.m,
            w: a[1][0] * t.x + a[1][1] * t.z + a[1][2] * t.m,
            q: a[2][0] * t.x + a[2][1] * t.z + a[2][2] * t.m,
        }
    }
}

/// The inverse of a 3×3 matrix by cofactors, or None if it is singular.
pub(crate) fn invert3(a: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    let c = [
        [cof(1, 2, 1, 2), -cof(1, 2, 0, 2), cof(1, 2, 0, 1)],
        [-cof(0, 2, 1, 2), cof(0, 2, 0, 2), -cof(0, 2, 0, 1)],
        [cof(0, 1, 1, 2), -cof(0, 1, 0, 2), cof(0, 1, 0, 1)],
    ];
    let det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    // inverse = adjugate / det, adjugate = cofactor matrixᵀ.
    Some(core::array::from_fn(|i| {
        core::array::from_fn(|j| c[j][i] / det)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    const U: f64 = 1.5;

    #[test]
    fn mass_and_nominal_model_are_the_printed_ones() {
        let r = Remus100::PRESTERO;
        let m = 299.0 / 9.81;
        assert_eq!(r.mass(), m);
        let n = r.nominal_model(U);
        // SPEC §10: 31.41, 65.98, 8.33, du2 1.62, d22 42.9, dw2 131, d33 3.0, dq2 188.
        assert!((n.m11 - 31.409).abs() < 1e-3 && (n.m22 - 65.979).abs() < 1e-3);
        assert!((n.m33 - 8.33).abs() < 1e-12 && (n.du2 - 1.62).abs() < 1e-12);
        assert!((n.d22 - 42.9).abs() < 1e-12 && (n.d33 - 3.0).abs() < 1e-12);
        assert_eq!((n.dw2, n.dq2, n.b, n.l), (131.0, 188.0, 299.0, 0.0196));
        assert_eq!((n.d11, n.du3, n.dw3, n.dq3), (0.0, 0.0, 0.0, 0.0));
        assert!(n.validate().is_ok());
    }

    #[test]
    fn inverse_mass_matrix_is_the_inverse() {
        let d = Remus100::PRESTERO.dynamics().unwrap();
        let m = Remus100::PRESTERO.mass_matrix();
        // Hand-worked: M = [[31.409, 0, 0.5974], [0, 65.979, 1.93], [0.5974, 1.93, 8.33]].
        assert!((m[0][2] - 299.0 / 9.81 * 0.0196).abs() < 1e-15);
        assert_eq!((m[1][2], m[2][1], m[2][2]), (1.93, 1.93, 8.33));
        let inv = d.inverse_mass_matrix();
        for (i, row) in m.iter().enumerate() {
            for j in 0..3 {
                let p: f64 = row.iter().zip(inv).map(|(a, col)| a * col[j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-15, "(M M⁻¹)[{i}][{j}] = {p}");
            }
        }
        assert!(invert3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]).is_none());
    }

    #[test]
    fn each_load_term_by_hand() {
        let d = Remus100::PRESTERO.dynamics().unwrap();
        let m = 299.0 / 9.81;
        let (theta, u, w, q, n, delta) = (0.1f64, 1.5, -0.2, 0.05, 150.0, 0.1);
        let s = BodyState { theta, u, w, q };
        let t = d.loads(&s, (theta.sin(), theta.cos()), n, delta);
        // τ_X = 9 sin θ − 1.62·2.25 + (−35.5 − m)(−0.01) − 1.93·0.0025 + K_T·22500.
        let x = 9.0 * theta.sin() - 1.62 * 2.25 + (-35.5 - m) * (-0.01) - 1.93 * 0.0025
            + 1.5698e-4 * 22500.0;
        assert!((t.x - x).abs() < 1e-12, "{} vs {x}", t.x);
        // τ_Z = −9 cos θ − 131·(−0.04) − 0.632·0.0025 − 28.6·(−0.3) + (−5.22 + m)·0.075
        //       + m·0.0196·0.0025 − 9.64·2.25·0.1.
        let z = -9.0 * theta.cos() + 131.0 * 0.04 - 0.632 * 0.0025
            + 28.6 * 0.3
            + (-5.22 + m) * 0.075
            + m * 0.0196 * 0.0025
            - 9.64 * 0.225;
        assert!((t.z - z).abs() < 1e-12, "{} vs {z}", t.z);
        // τ_M = −0.0196·299 sin θ + 3.18·(−0.04) − 188·0.0025 − 2·0.075 + 24·(−0.3)
        //       − m·0.0196·(−0.01) − 6.15·0.225.
        let mm = -0.0196 * 299.0 * theta.sin() - 3.18 * 0.04 - 188.0 * 0.0025 - 0.15 - 7.2
            + m * 0.0196 * 0.01
            - 6.15 * 0.225;
        assert!((t.m - mm).abs() < 1e-12, "{} vs {mm}", t.m);
        // A positive fin angle pushes up (τ_Z < 0) and pitches the nose down (τ_M < 0).
        let fin = |delta| {
            d.loads(
                &BodyState {
                    theta: 0.0,
                    u,
                    w: 0.0,
                    q: 0.0,
                },
                (0.0, 1.0),
                0.0,
                delta,
            )
        };
        assert!(fin(0.1).z < fin(0.0).z && fin(0.1).m < fin(0.0).m);
    }

    #[test]
    fn refuses_impossible_coefficients() {
        let mut r = Remus100::PRESTERO;
        r.I_yy = 0.0;
        assert_eq!(r.dynamics().unwrap_err().key, "remus100.I_yy");
        let mut r = Remus100::PRESTERO;
        r.X_udot = 100.0;
        assert_eq!(r.dynamics().unwrap_err().key, "remus100.X_udot");
        let mut r = Remus100::PRESTERO;
        r.Z_uw = f64::NAN;
        assert_eq!(r.dynamics().unwrap_err().key, "remus100.Z_uw");
    }
}
