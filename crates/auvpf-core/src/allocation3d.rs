//! Actuators of the 6-DOF REMUS 100 (SPEC §17) and the force → actuator allocation of a
//! 3-D controller: §10's propeller and stern plane plus a rudder with the stern plane's
//! lag, rate limit and angle limit unless given its own.
//!
//! n_cmd = sign(F_u)√(|F_u|/K_T) and δ_s,cmd = F_q/(M_uuδs max(u, 0.5)²) as §10;
//! δ_r,cmd = F_r/(N_uuδr max(u, 0.5)²), each clipped to its limit, and the forces mapped
//! back, F_r = N_uuδr max(u, 0.5)² δ_r,cmd, are what the observers see as applied.

use crate::allocation::{FinPropeller, FinPropellerParams};
use crate::error::{positive, ParamError, Violation};
use crate::key::key;
use crate::remus100_6dof::Remus100SixDof;
use crate::saturation::clip;
use crate::state3d::{Command3d, Fins};

/// Propeller, stern-plane and rudder dynamics and limits: the `vehicle.actuators.*` keys
/// of a 6-DOF vehicle (SI: rad, rad/s). The `rudder_*` keys default to the stern plane's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SixDofActuatorParams {
    /// Propeller time constant T_n, s.
    #[cfg_attr(feature = "serde", serde(rename = "T_n"))]
    pub t_n: f64,
    /// Stern-plane time constant T_δ, s.
    #[cfg_attr(feature = "serde", serde(rename = "T_delta"))]
    pub t_delta: f64,
    /// Stern-plane angle limit δ_max, rad.
    pub delta_max: f64,
    /// Stern-plane rate limit δ̇_max, rad/s.
    pub delta_rate_max: f64,
    /// Propeller speed limit n_max, rad/s.
    pub n_max: f64,
    /// Rudder time constant, s (default: the stern plane's T_δ).
    #[cfg_attr(feature = "serde", serde(rename = "rudder_T_delta"))]
    pub rudder_t_delta: Option<f64>,
    /// Rudder angle limit, rad (default: the stern plane's δ_max).
    pub rudder_delta_max: Option<f64>,
    /// Rudder rate limit, rad/s (default: the stern plane's δ̇_max).
    pub rudder_delta_rate_max: Option<f64>,
}

impl SixDofActuatorParams {
    /// §10's defaults; the rudder as the stern plane.
    pub const REMUS100: Self = Self {
        t_n: FinPropellerParams::REMUS100.t_n,
        t_delta: FinPropellerParams::REMUS100.t_delta,
        delta_max: FinPropellerParams::REMUS100.delta_max,
        delta_rate_max: FinPropellerParams::REMUS100.delta_rate_max,
        n_max: FinPropellerParams::REMUS100.n_max,
        rudder_t_delta: None,
        rudder_delta_max: None,
        rudder_delta_rate_max: None,
    };

    /// The propeller and stern plane, as §10's actuators.
    pub fn stern(&self) -> FinPropellerParams {
        FinPropellerParams {
            t_n: self.t_n,
            t_delta: self.t_delta,
            delta_max: self.delta_max,
            delta_rate_max: self.delta_rate_max,
            n_max: self.n_max,
        }
    }

    /// The rudder's lag and limits, the stern plane's where not given.
    pub fn rudder(&self) -> FinLag {
        FinLag {
            t_delta: self.rudder_t_delta.unwrap_or(self.t_delta),
            delta_max: self.rudder_delta_max.unwrap_or(self.delta_max),
            delta_rate_max: self.rudder_delta_rate_max.unwrap_or(self.delta_rate_max),
        }
    }

    /// Checks every value as §10 does, the rudder's under its own keys.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.stern().validate()?;
        let r = self.rudder();
        positive(
            key!("vehicle.actuators", self.rudder_t_delta as rudder_T_delta),
            r.t_delta,
        )?;
        positive(
            key!("vehicle.actuators", self.rudder_delta_max),
            r.delta_max,
        )?;
        let rate_key = key!("vehicle.actuators", self.rudder_delta_rate_max);
        positive(rate_key, r.delta_rate_max)?;
        if r.delta_max >= core::f64::consts::FRAC_PI_2 {
            return Err(ParamError::new(
                key!("vehicle.actuators", self.rudder_delta_max),
                r.delta_max,
                Violation::Other("must be < π/2 rad: a rudder beyond 90° has no meaning"),
            ));
        }
        Ok(())
    }

    /// (ṅ, δ̇_s, δ̇_r) for the actuators at `a` commanded to `cmd`.
    #[inline]
    pub fn rates(&self, a: &Fins, cmd: &Fins) -> [f64; 3] {
        let stern = self.stern();
        [
            stern.n_rate(a.n, cmd.n),
            stern.delta_rate(a.delta_s, cmd.delta_s),
            self.rudder().rate(a.delta_r, cmd.delta_r),
        ]
    }
}

impl Default for SixDofActuatorParams {
    fn default() -> Self {
        Self::REMUS100
    }
}

/// A fin behind a first-order lag with a rate limit: δ̇ = clip((δ_cmd − δ)/T_δ, ±δ̇_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinLag {
    /// Time constant T_δ, s.
    pub t_delta: f64,
    /// Angle limit δ_max, rad.
    pub delta_max: f64,
    /// Rate limit δ̇_max, rad/s.
    pub delta_rate_max: f64,
}

impl FinLag {
    /// δ̇, rad/s, for the fin at `delta` commanded to `delta_cmd` (rad).
    #[inline]
    pub fn rate(&self, delta: f64, delta_cmd: f64) -> f64 {
        let r = self.delta_rate_max;
        ((delta_cmd - delta) / self.t_delta).clamp(-r, r)
    }
}

/// The allocation of a 3-D controller: §10's propeller and stern plane, plus the rudder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinsAllocation {
    /// Propeller and stern plane (§10).
    pub stern: FinPropeller,
    /// Rudder moment coefficient N_uuδr, kg/rad (negative: δ_r > 0 turns the nose to port).
    pub n_uudelta_r: f64,
    /// Rudder angle limit, rad.
    pub rudder_delta_max: f64,
}

impl FinsAllocation {
    /// The allocation of a vehicle with nominal `coefficients` and `actuators`.
    pub fn new(
        coefficients: &Remus100SixDof,
        actuators: &SixDofActuatorParams,
    ) -> Result<Self, ParamError> {
        actuators.validate()?;
        if !(coefficients.N_uudelta_r.is_finite() && coefficients.N_uudelta_r != 0.0) {
            return Err(ParamError::new(
                "remus100_6dof.N_uudelta_r",
                coefficients.N_uudelta_r,
                Violation::Other(
                    "must be finite and non-zero: the rudder could not yaw the vehicle",
                ),
            ));
        }
        Ok(Self {
            stern: FinPropeller::new(&coefficients.vertical_plane(), &actuators.stern())?,
            n_uudelta_r: coefficients.N_uudelta_r,
            rudder_delta_max: actuators.rudder().delta_max,
        })
    }

    /// Yaw torque per radian of rudder at surge speed `u`, N_uuδr max(u, u_min)², N·m/rad.
    #[inline]
    pub fn rudder_effectiveness(&self, u: f64) -> f64 {
        let v = u.max(FinPropeller::U_MIN);
        self.n_uudelta_r * v * v
    }

    /// Commands (F_u N, F_q N·m, F_r N·m) at surge speed `u` → actuator commands, and the
    /// forces they produce.
    #[inline]
    pub fn allocate(&self, f_u: f64, f_q: f64, f_r: f64, u: f64) -> Command3d {
        let vertical = self.stern.allocate(f_u, f_q, u);
        let b = self.rudder_effectiveness(u);
        let delta_r = clip(f_r / b, self.rudder_delta_max);
        Self::with_rudder(vertical, delta_r, b)
    }

    /// Actuator commands given directly, clipped to the limits, with the forces they
    /// produce at surge speed `u`.
    #[inline]
    pub fn direct(&self, a: &Fins, u: f64) -> Command3d {
        let vertical = self.stern.direct(
            crate::state::ActuatorCommand {
                n: a.n,
                delta: a.delta_s,
            },
            u,
        );
        let delta_r = clip(a.delta_r, self.rudder_delta_max);
        Self::with_rudder(vertical, delta_r, self.rudder_effectiveness(u))
    }

    fn with_rudder(vertical: crate::state::Command, delta_r: f64, b: f64) -> Command3d {
        let a = vertical.actuators.unwrap_or_default();
        Command3d {
            f_u: vertical.f_u,
            f_q: vertical.f_q,
            f_r: b * delta_r,
            fins: Fins {
                n: a.n,
                delta_s: a.delta,
                delta_r,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn remus() -> FinsAllocation {
        FinsAllocation::new(&Remus100SixDof::PRESTERO, &SixDofActuatorParams::REMUS100).unwrap()
    }

    #[test]
    fn rudder_defaults_to_the_stern_plane_and_round_trips() {
        let p = SixDofActuatorParams::REMUS100;
        let r = p.rudder();
        assert_eq!(
            (r.t_delta, r.delta_max, r.delta_rate_max),
            (0.1, p.delta_max, p.delta_rate_max)
        );
        let a = remus();
        let c = a.allocate(3.0, -1.0, 0.8, 1.5);
        assert!((c.f_r - 0.8).abs() < 1e-12 && (c.f_q + 1.0).abs() < 1e-12);
        // F_r = N_uuδr u² δ_r: a positive yaw torque needs a negative rudder (nose to port
        // is δ_r > 0).
        assert!(c.fins.delta_r < 0.0);
        assert!((c.fins.delta_r - 0.8 / (-6.15 * 2.25)).abs() < 1e-15);
        // The limit binds and falls with u².
        let c = a.allocate(0.0, 0.0, 100.0, 1.5);
        assert_eq!(c.fins.delta_r, -p.delta_max);
        assert!((c.f_r - 6.15 * 2.25 * p.delta_max).abs() < 1e-12);
        let d = a.direct(
            &Fins {
                n: 1e4,
                delta_s: 1.0,
                delta_r: -1.0,
            },
            1.5,
        );
        assert_eq!(
            d.fins,
            Fins {
                n: p.n_max,
                delta_s: p.delta_max,
                delta_r: -p.delta_max
            }
        );
    }

    #[test]
    fn rudder_keys_are_refused_by_name() {
        let mut p = SixDofActuatorParams::REMUS100;
        p.rudder_delta_max = Some(2.0);
        assert_eq!(
            p.validate().unwrap_err().key,
            "vehicle.actuators.rudder_delta_max"
        );
        p.rudder_delta_max = None;
        p.rudder_t_delta = Some(0.0);
        assert_eq!(
            p.validate().unwrap_err().key,
            "vehicle.actuators.rudder_T_delta"
        );
        p.rudder_t_delta = Some(0.2);
        assert_eq!(p.rudder().t_delta, 0.2);
        let rate = p.rates(
            &Fins::default(),
            &Fins {
                delta_r: 0.01,
                ..Fins::default()
            },
        )[2];
        assert!((rate - 0.05).abs() < 1e-15, "{rate}");
    }
}
