//! Force → actuator allocation for a vehicle with a propeller and stern planes
//! (SPEC §10), part of the controller on such a vehicle, used by every controller.
//!
//! n_cmd = sign(F_u)·√(|F_u|/K_T), clipped to ±n_max;
//! δ_cmd = F_q/(M_uuδ·max(u, u_min)²), clipped to ±δ_max.
//!
//! The inputs the ESOs see as "applied" are the allocation mapped back:
//! F_u = K_T n_cmd|n_cmd|, F_q = M_uuδ·max(u, u_min)²·δ_cmd — so the torque limit falls
//! with u². The propeller and fin lags, the fin rate limit and the fins' heave force are
//! unknown to the controller: they are uncertainty for its ESOs.

use crate::elementary::sqrt;
use crate::error::{positive, ParamError, Violation};
use crate::key::{checks, key};
use crate::remus100::Remus100;
use crate::saturation::clip;
use crate::state::{ActuatorCommand, Command};

/// The actuators' dynamics and limits: the `vehicle.actuators.*` keys (SI: rad, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct FinPropellerParams {
    /// Propeller time constant T_n, s: ṅ = (n_cmd − n)/T_n.
    #[cfg_attr(feature = "serde", serde(rename = "T_n"))]
    pub t_n: f64,
    /// Stern-plane time constant T_δ, s: δ̇ = clip((δ_cmd − δ)/T_δ, ±δ̇_max).
    #[cfg_attr(feature = "serde", serde(rename = "T_delta"))]
    pub t_delta: f64,
    /// Stern-plane angle limit δ_max, rad.
    pub delta_max: f64,
    /// Stern-plane rate limit δ̇_max, rad/s.
    pub delta_rate_max: f64,
    /// Propeller speed limit n_max, rad/s.
    pub n_max: f64,
}

impl FinPropellerParams {
    /// SPEC §10: T_n = 1 s and T_δ = 0.1 s (PythonVehicleSimulator remus100), δ_max = 15°,
    /// δ̇_max = 30°/s, n_max = 2500 rpm.
    pub const REMUS100: Self = Self {
        t_n: 1.0,
        t_delta: 0.1,
        delta_max: 15.0 * core::f64::consts::PI / 180.0,
        delta_rate_max: 30.0 * core::f64::consts::PI / 180.0,
        n_max: 2500.0 * 2.0 * core::f64::consts::PI / 60.0,
    };

    /// Checks every value is finite and positive; errors name the `vehicle.actuators.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("vehicle.actuators", self => {
            positive(t_n as T_n),
            positive(t_delta as T_delta),
            positive(delta_max),
            positive(delta_rate_max),
            positive(n_max),
        });
        if self.delta_max >= core::f64::consts::FRAC_PI_2 {
            return Err(ParamError::new(
                key!("vehicle.actuators", self.delta_max),
                self.delta_max,
                Violation::Other("must be < π/2 rad: a stern plane beyond 90° has no meaning"),
            ));
        }
        Ok(())
    }

    /// ṅ, rad/s², for the propeller at `n` commanded to `n_cmd` (rad/s).
    #[inline]
    pub fn n_rate(&self, n: f64, n_cmd: f64) -> f64 {
        (n_cmd - n) / self.t_n
    }

    /// δ̇, rad/s, for the stern plane at `delta` commanded to `delta_cmd` (rad).
    #[inline]
    pub fn delta_rate(&self, delta: f64, delta_cmd: f64) -> f64 {
        let r = self.delta_rate_max;
        ((delta_cmd - delta) / self.t_delta).clamp(-r, r)
    }
}

impl Default for FinPropellerParams {
    fn default() -> Self {
        Self::REMUS100
    }
}

/// The allocation: the nominal thrust and fin coefficients and the actuator limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinPropeller {
    /// Thrust coefficient K_T, N/(rad/s)².
    pub k_t: f64,
    /// Stern-plane moment coefficient M_uuδ, kg/rad (negative: a positive δ pitches the
    /// nose down).
    pub m_uudelta: f64,
    /// Propeller speed limit n_max, rad/s.
    pub n_max: f64,
    /// Stern-plane angle limit δ_max, rad.
    pub delta_max: f64,
}

impl FinPropeller {
    /// Below this surge speed the fin is taken as at u_min (SPEC §10), m/s.
    pub const U_MIN: f64 = 0.5;

    /// The allocation of a vehicle with `coefficients` (nominal) and `actuators`.
    pub fn new(
        coefficients: &Remus100,
        actuators: &FinPropellerParams,
    ) -> Result<Self, ParamError> {
        actuators.validate()?;
        positive("remus100.K_T", coefficients.K_T)?;
        if !(coefficients.M_uudelta.is_finite() && coefficients.M_uudelta != 0.0) {
            return Err(ParamError::new(
                "remus100.M_uudelta",
                coefficients.M_uudelta,
                Violation::Other(
                    "must be finite and non-zero: the fin could not pitch the vehicle",
                ),
            ));
        }
        Ok(Self {
            k_t: coefficients.K_T,
            m_uudelta: coefficients.M_uudelta,
            n_max: actuators.n_max,
            delta_max: actuators.delta_max,
        })
    }

    /// Pitch torque per radian of stern plane at surge speed `u`, M_uuδ·max(u, u_min)²,
    /// N·m/rad.
    #[inline]
    pub fn fin_effectiveness(&self, u: f64) -> f64 {
        let v = u.max(Self::U_MIN);
        self.m_uudelta * v * v
    }

    /// Commands (F_u N, F_q N·m) at surge speed `u` → actuator commands, and the applied
    /// forces they produce (the allocation mapped back).
    #[inline]
    pub fn allocate(&self, f_u: f64, f_q: f64, u: f64) -> Command {
        let n = clip(sign_sqrt(f_u / self.k_t), self.n_max);
        let b = self.fin_effectiveness(u);
        let delta = clip(f_q / b, self.delta_max);
        self.applied(ActuatorCommand { n, delta }, b)
    }

    /// Actuator commands given directly (an open-loop schedule), clipped to the limits,
    /// with the forces they produce at surge speed `u`.
    #[inline]
    pub fn direct(&self, a: ActuatorCommand, u: f64) -> Command {
        let a = ActuatorCommand {
            n: clip(a.n, self.n_max),
            delta: clip(a.delta, self.delta_max),
        };
        self.applied(a, self.fin_effectiveness(u))
    }

    fn applied(&self, a: ActuatorCommand, fin_effectiveness: f64) -> Command {
        Command {
            f_u: self.k_t * a.n * a.n.abs(),
            f_q: fin_effectiveness * a.delta,
            actuators: Some(a),
        }
    }
}

/// sign(x)·√|x|.
#[inline]
fn sign_sqrt(x: f64) -> f64 {
    let r = sqrt(x.abs());
    if x < 0.0 {
        -r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn remus() -> FinPropeller {
        FinPropeller::new(&Remus100::PRESTERO, &FinPropellerParams::REMUS100).unwrap()
    }

    #[test]
    fn round_trip_inside_the_limits() {
        let a = remus();
        for (f_u, f_q, u) in [
            (3.87, -1.2, 1.5),
            (-2.0, 0.5, 1.0),
            (0.0, 0.0, 2.0),
            (10.0, 3.0, 1.8),
        ] {
            let c = a.allocate(f_u, f_q, u);
            assert!(
                (c.f_u - f_u).abs() < 1e-12 * f_u.abs().max(1.0),
                "{f_u} → {}",
                c.f_u
            );
            assert!(
                (c.f_q - f_q).abs() < 1e-12 * f_q.abs().max(1.0),
                "{f_q} → {}",
                c.f_q
            );
        }
        // 3.87 N is 1500 rpm (SPEC §10): n = √(3.87/K_T) = 157.01 rad/s.
        let n = a.allocate(3.87, 0.0, 1.5).actuators.unwrap().n;
        assert!((n - (3.87f64 / 1.5698e-4).sqrt()).abs() < 1e-12);
        assert!((n * 60.0 / (2.0 * core::f64::consts::PI) - 1499.3).abs() < 0.1);
    }

    #[test]
    fn limits_bind_and_the_torque_limit_falls_with_u_squared() {
        let a = remus();
        let c = a.allocate(1e3, -1e3, 1.5);
        let act = c.actuators.unwrap();
        assert_eq!((act.n, act.delta), (a.n_max, a.delta_max));
        // K_T n_max² = 10.76 N.
        assert!((c.f_u - 1.5698e-4 * a.n_max * a.n_max).abs() < 1e-12);
        let limit = |u: f64| a.allocate(0.0, 1e3, u).f_q;
        // |M_uuδ| u² δ_max at 1.5 m/s = 6.15·2.25·0.2618 = 3.6226 N·m.
        assert!((limit(1.5) - 6.15 * 2.25 * a.delta_max).abs() < 1e-12);
        assert!((limit(2.0) / limit(1.0) - 4.0).abs() < 1e-12);
        // Below u_min the fin is taken as at 0.5 m/s, reversing included.
        assert_eq!(limit(0.2), limit(0.5));
        assert_eq!(limit(-1.0), limit(0.5));
        assert!(limit(0.0).is_finite() && limit(0.0) > 0.0);
    }

    #[test]
    fn direct_commands_are_clipped_and_mapped_back() {
        let a = remus();
        let c = a.direct(
            ActuatorCommand {
                n: 1e6,
                delta: -1.0,
            },
            1.5,
        );
        assert_eq!(
            c.actuators.unwrap(),
            ActuatorCommand {
                n: a.n_max,
                delta: -a.delta_max
            }
        );
        assert!((c.f_q - 6.15 * 2.25 * a.delta_max).abs() < 1e-12);
    }

    #[test]
    fn actuator_rates() {
        let p = FinPropellerParams::REMUS100;
        assert_eq!(p.n_rate(100.0, 150.0), 50.0);
        // Far from the command the rate limit binds; close to it the lag does.
        assert_eq!(p.delta_rate(0.0, 0.2), p.delta_rate_max);
        assert!((p.delta_rate(0.0, 0.01) - 0.1).abs() < 1e-15);
        assert_eq!(p.delta_rate(0.0, -0.2), -p.delta_rate_max);
    }

    #[test]
    fn bad_actuator_keys_are_refused_by_name() {
        let with = |f: fn(&mut FinPropellerParams)| {
            let mut p = FinPropellerParams::REMUS100;
            f(&mut p);
            FinPropeller::new(&Remus100::PRESTERO, &p).unwrap_err().key
        };
        assert_eq!(with(|p| p.t_n = 0.0), "vehicle.actuators.T_n");
        assert_eq!(with(|p| p.t_delta = -0.1), "vehicle.actuators.T_delta");
        assert_eq!(with(|p| p.delta_max = 2.0), "vehicle.actuators.delta_max");
        assert_eq!(
            with(|p| p.delta_rate_max = f64::NAN),
            "vehicle.actuators.delta_rate_max"
        );
        assert_eq!(with(|p| p.n_max = 0.0), "vehicle.actuators.n_max");
    }
}
