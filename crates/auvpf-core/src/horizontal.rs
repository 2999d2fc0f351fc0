//! The nominal horizontal-plane model of a controller in 3-D (SPEC §17): the paper's
//! form of Eq. (2) mirrored into sway and yaw,
//!
//! - m22 v̇ + m11 u r + d22 v + dv2 v|v| = 0                      (sway, unactuated)
//! - m33 ṙ + (m22 − m11) u v + d33 r + dr2 r|r| = F_r             (yaw)
//!
//! and the surge equation's coupling to both planes, m11 u̇ = m22 v r − m22 w q − …
//! (m11 from the vertical-plane model, [`crate::model::VehicleParams`]).

use crate::error::{non_negative, positive, ParamError};
use crate::key::checks;

/// The horizontal-plane nominal model: the `vehicle.horizontal.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HorizontalModel {
    /// Sway mass incl. added mass m22 = m − Y_v̇, kg.
    pub m22: f64,
    /// Yaw inertia incl. added inertia m33^h = I_zz − N_ṙ, kg·m².
    pub m33: f64,
    /// Linear sway damping d22^h, kg/s.
    pub d22: f64,
    /// Linear yaw damping d33^h, kg·m²/s.
    pub d33: f64,
    /// Quadratic sway damping dv2, kg/m.
    pub dv2: f64,
    /// Quadratic yaw damping dr2, kg·m².
    pub dr2: f64,
}

impl HorizontalModel {
    /// The paper-form horizontal-plane model a controller derives from the 6-DOF
    /// coefficients `c` at surge speed `u0` (SPEC §17): m22 = m − Y_v̇, m33^h = I_zz − N_ṙ,
    /// d22^h = −Y_uv u0, d33^h = −N_ur u0, dv2 = −Y_vv, dr2 = −N_rr. The coupling of M, the
    /// roll, the propeller torque and the fins' sway force are left out: uncertainty for
    /// the ESOs.
    pub fn of(c: &crate::remus100_6dof::Remus100SixDof, u0: f64) -> Self {
        Self {
            m22: c.mass() - c.Y_vdot,
            m33: c.I_zz - c.N_rdot,
            d22: -c.Y_uv * u0,
            d33: -c.N_ur * u0,
            dv2: -c.Y_vv,
            dr2: -c.N_rr,
        }
    }

    /// The REMUS 100 at 1.5 m/s (SPEC §17): m22 = 65.98, m33 = 8.33, d22 = 42.9, d33 = 3.0,
    /// dv2 = 1310, dr2 = 94.
    pub fn remus100() -> Self {
        Self::of(
            &crate::remus100_6dof::Remus100SixDof::PRESTERO,
            crate::remus100::Remus100::NOMINAL_SPEED,
        )
    }

    /// Checks masses > 0 and damping ≥ 0; errors name the `vehicle.horizontal.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("vehicle.horizontal", self => {
            positive(m22),
            positive(m33),
            non_negative(d22),
            non_negative(d33),
            non_negative(dv2),
            non_negative(dr2),
        });
        Ok(())
    }

    /// The model with surge mass `m11` (kg), prepared for many evaluations.
    pub fn dynamics(&self, m11: f64) -> HorizontalDynamics {
        HorizontalDynamics {
            f22: [m11 / self.m22, self.d22 / self.m22, self.dv2 / self.m22],
            f33: [
                (self.m22 - m11) / self.m33,
                self.d33 / self.m33,
                self.dr2 / self.m33,
            ],
            surge: self.m22 / m11,
            m33: self.m33,
        }
    }
}

impl Default for HorizontalModel {
    fn default() -> Self {
        Self::remus100()
    }
}

/// [`HorizontalModel`] with every coefficient divided by its mass once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HorizontalDynamics {
    /// m11/m22, d22/m22, dv2/m22.
    f22: [f64; 3],
    /// (m22 − m11)/m33, d33/m33, dr2/m33.
    f33: [f64; 3],
    /// m22/m11 (the sway-yaw term of the surge equation).
    surge: f64,
    /// m33^h, kg·m².
    m33: f64,
}

impl HorizontalDynamics {
    /// F22 = −(m11/m22) u r − (d22/m22) v − (dv2/m22) v|v|, m/s²: the nominal v̇.
    #[inline]
    pub fn f22(&self, u: f64, v: f64, r: f64) -> f64 {
        let [m11, d22, dv2] = self.f22;
        -m11 * u * r - d22 * v - dv2 * v * v.abs()
    }

    /// F33 = −((m22 − m11)/m33) u v − (d33/m33) r − (dr2/m33) r|r|, rad/s²: the nominal ṙ
    /// without the rudder.
    #[inline]
    pub fn f33(&self, u: f64, v: f64, r: f64) -> f64 {
        let [munk, d33, dr2] = self.f33;
        -munk * u * v - d33 * r - dr2 * r * r.abs()
    }

    /// (m22/m11) v r, m/s²: what sway and yaw add to the surge equation's F11.
    #[inline]
    pub fn surge_coupling(&self, v: f64, r: f64) -> f64 {
        self.surge * v * r
    }

    /// m33^h, kg·m².
    #[inline]
    pub fn m33(&self) -> f64 {
        self.m33
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remus_values_are_spec_17s() {
        let h = HorizontalModel::remus100();
        assert!((h.m22 - 65.979).abs() < 1e-3 && (h.m33 - 8.33).abs() < 1e-12);
        assert!((h.d22 - 42.9).abs() < 1e-12 && (h.d33 - 3.0).abs() < 1e-12);
        assert_eq!((h.dv2, h.dr2), (1310.0, 94.0));
        assert!(h.validate().is_ok());
    }

    #[test]
    fn terms_by_hand() {
        let h = HorizontalModel {
            m22: 60.0,
            m33: 8.0,
            d22: 40.0,
            d33: 3.0,
            dv2: 1000.0,
            dr2: 90.0,
        };
        let d = h.dynamics(30.0);
        let (u, v, r) = (1.5, 0.1, -0.2);
        let f22 = (-30.0 * u * r - 40.0 * v - 1000.0 * v * v) / 60.0;
        assert!((d.f22(u, v, r) - f22).abs() < 1e-14);
        let f33 = (-(60.0 - 30.0) * u * v - 3.0 * r + 90.0 * r * r) / 8.0;
        assert!((d.f33(u, v, r) - f33).abs() < 1e-14);
        assert!((d.surge_coupling(v, r) - 2.0 * v * r).abs() < 1e-15);
        let mut bad = h;
        bad.dr2 = -1.0;
        assert_eq!(bad.validate().unwrap_err().key, "vehicle.horizontal.dr2");
    }
}
