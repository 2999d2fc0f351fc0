//! The 3-DOF vertical-plane AUV model, Eq. (1) and (2), with the parameters of Table 2.
//!
//! Also the attack-angle kinematics α = atan2(w, u) and α̇ (Remark 2), which every
//! law and the simulator's true uncertainty d_v = α̇ share.
//!
//! NOTE: the paper prints `d_w3/m_23` in F12; `m_23` is a typo for `m_22` (SPEC §2).

use crate::error::{finite, non_negative, positive, ParamError, Violation};
use crate::key::{checks, key};
pub use crate::state::BodyState;

/// Rigid-body and hydrodynamic parameters (Table 2); the `[vehicle]` keys of a scenario
/// (`vehicle.m11`, …, `vehicle.B`, `vehicle.L`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct VehicleParams {
    /// Surge mass incl. added mass m11, kg.
    pub m11: f64,
    /// Heave mass incl. added mass m22, kg.
    pub m22: f64,
    /// Pitch inertia incl. added inertia m33, kg·m².
    pub m33: f64,
    /// Linear surge damping d11, kg/s.
    pub d11: f64,
    /// Linear heave damping d22, kg/s.
    pub d22: f64,
    /// Linear pitch damping d33, kg·m²/s.
    pub d33: f64,
    /// Quadratic surge damping du2, kg/m.
    pub du2: f64,
    /// Cubic surge damping du3, kg·s/m².
    pub du3: f64,
    /// Quadratic heave damping dw2, kg/m.
    pub dw2: f64,
    /// Cubic heave damping dw3, kg·s/m².
    pub dw3: f64,
    /// Quadratic pitch damping dq2, kg·m².
    pub dq2: f64,
    /// Cubic pitch damping dq3, kg·m²·s.
    pub dq3: f64,
    /// Buoyancy B, N.
    #[cfg_attr(feature = "serde", serde(rename = "B"))]
    pub b: f64,
    /// Metacentric height L, m.
    #[cfg_attr(feature = "serde", serde(rename = "L"))]
    pub l: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        Self::table2()
    }
}

/// Body accelerations (u̇, ẇ, q̇) in m/s², m/s², rad/s².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Accel {
    /// u̇, m/s².
    pub u: f64,
    /// ẇ, m/s².
    pub w: f64,
    /// q̇, rad/s².
    pub q: f64,
}

impl VehicleParams {
    /// Table 2 of the paper (length 5.56 m, mass 1089.8 kg).
    pub const fn table2() -> Self {
        Self {
            m11: 1116.0,
            m22: 2133.0,
            m33: 4061.0,
            d11: 25.5,
            d22: 138.0,
            d33: 490.0,
            du2: 0.0,
            du3: 0.0,
            dw2: 920.1,
            dw3: 750.0,
            dq2: 0.0,
            dq3: 0.0,
            b: 10690.9,
            l: 0.0065,
        }
    }

    /// Checks masses/inertias > 0, damping ≥ 0, B and L finite; errors name the
    /// `vehicle.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("vehicle", self => {
            positive(m11),
            positive(m22),
            positive(m33),
        });
        checks!("vehicle", self => {
            non_negative(d11),
            non_negative(d22),
            non_negative(d33),
            non_negative(du2),
            non_negative(du3),
            non_negative(dw2),
            non_negative(dw3),
            non_negative(dq2),
            non_negative(dq3),
            finite(b as B),
            finite(l as L),
        });
        self.coefficients_are_finite()
    }

    /// Every coefficient of [`Dynamics`] (a mass ratio, a damping over its mass, B·L)
    /// must be finite (issue 20, item 4: m11 = 5e-324 passed and made m22/m11 = ∞, so
    /// the command at t = 0 was not finite). A ratio overflows only when its divisor is
    /// below 1, so the divisor is named.
    fn coefficients_are_finite(&self) -> Result<(), ParamError> {
        let d = self.dynamics();
        let masses = [
            (key!("vehicle", self.m11), self.m11, d.f11),
            (key!("vehicle", self.m22), self.m22, d.f12),
            (key!("vehicle", self.m33), self.m33, d.f13),
        ];
        for (key, mass, ratios) in masses {
            if !ratios.iter().all(|r| r.is_finite()) {
                return Err(ParamError::new(
                    key,
                    mass,
                    Violation::Other(
                        "is too small: the nominal model's mass ratios and damping \
                         coefficients divided by it are not finite",
                    ),
                ));
            }
        }
        if !d.bl.is_finite() {
            return Err(ParamError::new(
                "vehicle.B",
                self.b,
                Violation::Other("B·L, the restoring moment's coefficient, is not finite"),
            ));
        }
        Ok(())
    }

    /// Eq. (2) prepared for many evaluations (see [`Dynamics`]).
    #[inline]
    pub fn dynamics(&self) -> Dynamics {
        Dynamics {
            f11: [
                self.m22 / self.m11,
                self.d11 / self.m11,
                self.du2 / self.m11,
                self.du3 / self.m11,
            ],
            f12: [
                self.m11 / self.m22,
                self.d22 / self.m22,
                self.dw2 / self.m22,
                self.dw3 / self.m22,
            ],
            f13: [
                (self.m22 - self.m11) / self.m33,
                self.d33 / self.m33,
                self.dq2 / self.m33,
                self.dq3 / self.m33,
            ],
            m11: self.m11,
            m33: self.m33,
            bl: self.b * self.l,
        }
    }
}

/// Eq. (2) ready to be evaluated many times: every coefficient of F11, F12 and F13
/// divided by its mass once, and B·L. [`VehicleParams::dynamics`] makes it; a property
/// test proves its methods give bit for bit the printed equations, only without
/// repeating twelve divisions per evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// m22/m11, d11/m11, du2/m11, du3/m11.
    f11: [f64; 4],
    /// m11/m22, d22/m22, dw2/m22, dw3/m22.
    f12: [f64; 4],
    /// (m22 − m11)/m33, d33/m33, dq2/m33, dq3/m33.
    f13: [f64; 4],
    /// m11, kg.
    m11: f64,
    /// m33, kg·m².
    m33: f64,
    /// B·L, N·m.
    bl: f64,
}

impl Dynamics {
    /// F11 = −(m22/m11) w q − (d11/m11) u − (du2/m11) u|u| − (du3/m11) u³, m/s².
    #[inline]
    pub fn f11(&self, s: &BodyState) -> f64 {
        let BodyState { u, w, q, .. } = *s;
        let [m22, d11, du2, du3] = self.f11; // each over m11
        -m22 * w * q - d11 * u - du2 * u * u.abs() - du3 * u * u * u
    }

    /// F12 = (m11/m22) u q − (d22/m22) w − (dw2/m22) w|w| − (dw3/m22) w³, m/s².
    #[inline]
    pub fn f12(&self, s: &BodyState) -> f64 {
        let BodyState { u, w, q, .. } = *s;
        let [m11, d22, dw2, dw3] = self.f12; // each over m22
        m11 * u * q - d22 * w - dw2 * w * w.abs() - dw3 * w * w * w
    }

    /// F13 = ((m22 − m11)/m33) u w − (d33/m33) q − (dq2/m33) q|q| − (dq3/m33) q³, rad/s².
    #[inline]
    pub fn f13(&self, s: &BodyState) -> f64 {
        let BodyState { u, w, q, .. } = *s;
        let [m22_m11, d33, dq2, dq3] = self.f13; // each over m33
        m22_m11 * u * w - d33 * q - dq2 * q * q.abs() - dq3 * q * q * q
    }

    /// Restoring moment B·L·sin θ, N·m.
    #[inline]
    pub fn restoring_moment(&self, theta: f64) -> f64 {
        self.restoring_moment_with_sin(crate::elementary::sin(theta))
    }

    /// [`Dynamics::restoring_moment`] for a caller that already has `sin_theta` = sin θ.
    #[inline]
    pub fn restoring_moment_with_sin(&self, sin_theta: f64) -> f64 {
        self.bl * sin_theta
    }

    /// Eq. (2) with d_i = 0: the accelerations this model predicts for inputs (F_u N, F_q N·m).
    #[inline]
    pub fn accel(&self, s: &BodyState, f_u: f64, f_q: f64) -> Accel {
        self.accel_with_sin(s, crate::elementary::sin(s.theta), f_u, f_q)
    }

    /// [`Dynamics::accel`] for a caller that already has `sin_theta` = sin θ
    /// (θ enters Eq. 2 only through the restoring moment B·L·sin θ).
    #[inline]
    pub fn accel_with_sin(&self, s: &BodyState, sin_theta: f64, f_u: f64, f_q: f64) -> Accel {
        Accel {
            u: self.f11(s) + f_u / self.m11,
            w: self.f12(s),
            q: self.f13(s) + (f_q - self.bl * sin_theta) / self.m33,
        }
    }
}

/// Eq. (1): earth-frame rates (ẋ, ż) in m/s for pitch θ and body velocities (u, w).
#[inline]
pub fn kinematics(theta: f64, u: f64, w: f64) -> (f64, f64) {
    let (s, c) = crate::elementary::sin_cos(theta);
    kinematics_with(s, c, u, w)
}

/// [`kinematics`] for a caller that already has sin θ and cos θ.
#[inline]
pub fn kinematics_with(sin_theta: f64, cos_theta: f64, u: f64, w: f64) -> (f64, f64) {
    let (s, c) = (sin_theta, cos_theta);
    (u * c + w * s, -u * s + w * c)
}

/// Lower bound applied wherever U² divides (SPEC §5), m²/s².
pub const MIN_SPEED_SQ: f64 = 1e-9;

/// Attack angle α = atan2(w, u), rad; 0 at rest.
#[inline]
pub fn attack_angle(u: f64, w: f64) -> f64 {
    if u == 0.0 && w == 0.0 {
        0.0
    } else {
        crate::elementary::atan2(w, u)
    }
}

/// Attack-angle rate α̇ = (u ẇ − w u̇)/max(U², 1e-9), rad/s (Remark 2).
#[inline]
pub fn attack_rate(u: f64, w: f64, u_dot: f64, w_dot: f64) -> f64 {
    (u * w_dot - w * u_dot) / (u * u + w * w).max(MIN_SPEED_SQ)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_dynamics() {
        let p = VehicleParams::table2().dynamics();
        let s = BodyState {
            theta: 0.1,
            u: 2.0,
            w: 0.1,
            q: 0.05,
        };
        // F11 = -(2133/1116)(0.1)(0.05) - (25.5/1116)(2)
        let f11 = -(2133.0 / 1116.0) * 0.005 - 51.0 / 1116.0;
        assert!((p.f11(&s) - f11).abs() < 1e-15);
        // F12 = (1116/2133)(2)(0.05) - 138/2133·0.1 - 920.1/2133·0.01 - 750/2133·0.001
        let f12 = (1116.0 / 2133.0) * 0.1 - 13.8 / 2133.0 - 9.201 / 2133.0 - 0.75 / 2133.0;
        assert!((p.f12(&s) - f12).abs() < 1e-15);
        let f13 = (1017.0 / 4061.0) * 0.2 - 490.0 / 4061.0 * 0.05;
        assert!((p.f13(&s) - f13).abs() < 1e-15);
        let a = p.accel(&s, 100.0, 50.0);
        assert!((a.q - (f13 + (50.0 - 10690.9 * 0.0065 * libm::sin(0.1)) / 4061.0)).abs() < 1e-15);
    }

    proptest::proptest! {
        /// The prepared model gives bit for bit the printed equations (divisions inline).
        #[test]
        fn dynamics_is_the_printed_equations(
            theta in -3.0f64..3.0, u in -3.0f64..3.0, w in -1.0f64..1.0, q in -1.0f64..1.0,
            f_u in -2e3f64..2e3, f_q in -2e3f64..2e3, scale in 0.5f64..1.5,
        ) {
            let mut p = VehicleParams::table2();
            (p.m11, p.d33, p.du2, p.dw3, p.dq3) = (p.m11 * scale, 400.0, 3.0, 700.0, 9.0);
            let s = BodyState { theta, u, w, q };
            let f11 = -(p.m22 / p.m11) * w * q
                - (p.d11 / p.m11) * u
                - (p.du2 / p.m11) * u * u.abs()
                - (p.du3 / p.m11) * u * u * u;
            let f12 = (p.m11 / p.m22) * u * q
                - (p.d22 / p.m22) * w
                - (p.dw2 / p.m22) * w * w.abs()
                - (p.dw3 / p.m22) * w * w * w;
            let f13 = ((p.m22 - p.m11) / p.m33) * u * w
                - (p.d33 / p.m33) * q
                - (p.dq2 / p.m33) * q * q.abs()
                - (p.dq3 / p.m33) * q * q * q;
            let restoring = p.b * p.l * crate::elementary::sin(theta);
            let d = p.dynamics();
            let a = d.accel(&s, f_u, f_q);
            proptest::prop_assert_eq!(d.f11(&s).to_bits(), f11.to_bits());
            proptest::prop_assert_eq!(d.f12(&s).to_bits(), f12.to_bits());
            proptest::prop_assert_eq!(d.f13(&s).to_bits(), f13.to_bits());
            proptest::prop_assert_eq!(d.restoring_moment(theta).to_bits(), restoring.to_bits());
            proptest::prop_assert_eq!(a.u.to_bits(), (f11 + f_u / p.m11).to_bits());
            proptest::prop_assert_eq!(a.w.to_bits(), f12.to_bits());
            proptest::prop_assert_eq!(a.q.to_bits(), (f13 + (f_q - restoring) / p.m33).to_bits());
        }
    }

    #[test]
    fn kinematics_z_down_nose_up_climbs() {
        let (xd, zd) = kinematics(0.1, 2.0, 0.0);
        assert!(xd > 0.0 && zd < 0.0, "nose-up surge must reduce depth");
    }

    #[test]
    fn validation_names_parameter() {
        let mut p = VehicleParams::table2();
        p.m33 = 0.0;
        assert_eq!(p.validate().unwrap_err().key, "vehicle.m33");
        p = VehicleParams::table2();
        p.dw2 = -1.0;
        assert_eq!(p.validate().unwrap_err().key, "vehicle.dw2");
    }

    #[test]
    fn attack_angle_at_rest_is_zero() {
        assert_eq!(attack_angle(0.0, 0.0), 0.0);
        assert!((attack_angle(1.0, 1.0) - core::f64::consts::PI / 4.0).abs() < 1e-15);
        // Pure heave down at rest: α̇ is finite thanks to the U² floor.
        assert!(attack_rate(0.0, 0.0, 1.0, 1.0).is_finite());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_keys_are_the_scenario_keys() {
        let v = serde_json::to_value(VehicleParams::table2()).unwrap();
        assert_eq!(v["B"], 10690.9);
        assert_eq!(v["L"], 0.0065);
        assert_eq!(v["m33"], 4061.0);
        let back: VehicleParams = serde_json::from_str(r#"{"m11": 1000.0}"#).unwrap();
        assert_eq!(back.m11, 1000.0);
        assert_eq!(back.m22, 2133.0, "missing keys take Table 2's values");
        assert!(serde_json::from_str::<VehicleParams>(r#"{"b": 1.0}"#).is_err());
    }
}
