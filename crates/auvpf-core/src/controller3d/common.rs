//! What every 3-D controller shares: the horizontal plane's gains and the parameters of
//! the 3-D frame.

use crate::allocation3d::{FinsAllocation, SixDofActuatorParams};
use crate::controller::Gains;
use crate::error::{finite, positive, sampled_gain, ParamError};
use crate::guidance::GuidanceParams;
use crate::horizontal::HorizontalModel;
use crate::key::{checks, key};
use crate::model::VehicleParams;
use crate::remus100_6dof::Remus100SixDof;
use crate::saturation::Limits;

/// The horizontal plane's gains: the `controller.horizontal.*` keys, each defaulting to
/// its vertical-plane counterpart (k5 ← k1, k6 ← k4, Δ_h ← Δ, ω_r ← ω3, ω_β ← ω4,
/// ω_v ← ω2, the NTD's r and h ← the vertical NTD's).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HorizontalParams {
    /// Course gain k5, 1/s (the vertical k1's counterpart).
    pub k5: Option<f64>,
    /// Yaw-rate gain k6, 1/s (k4's counterpart).
    pub k6: Option<f64>,
    /// Horizontal LOS look-ahead Δ_h, m.
    pub delta: Option<f64>,
    /// ESO bandwidths.
    pub eso: HorizontalEsoParams,
    /// NTD on r_d.
    pub ntd: HorizontalNtdParams,
}

// Gains and bandwidths as the vertical plane's: tunable.
crate::param::keyed_group!(HorizontalParams {
    tunable k5: "1/s",
    tunable k6: "1/s",
    tunable delta: "m",
    tunable eso.omega_r: "rad/s",
    tunable eso.omega_beta: "rad/s",
    tunable eso.omega_v: "rad/s",
    tunable ntd.r: "rad/s³",
    tunable ntd.h: "s",
});

/// Bandwidths of the horizontal ESOs, rad/s: `controller.horizontal.eso.*`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HorizontalEsoParams {
    /// ω_r (yaw channel, d_r), rad/s (default ω3).
    pub omega_r: Option<f64>,
    /// ω_β (sideslip rate, d_β), rad/s (default ω4).
    pub omega_beta: Option<f64>,
    /// ω_v (sway, d_v^h), rad/s (default ω2).
    pub omega_v: Option<f64>,
}

/// The NTD on r_d: `controller.horizontal.ntd.*`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct HorizontalNtdParams {
    /// Acceleration bound r, rad/s³ (default the vertical NTD's).
    pub r: Option<f64>,
    /// Filter factor h, s (default the vertical NTD's).
    pub h: Option<f64>,
}

impl HorizontalParams {
    /// Δ_h, m.
    pub fn delta(&self, vertical: &Gains) -> f64 {
        self.delta.unwrap_or(vertical.delta)
    }

    /// k5, 1/s.
    pub fn k5(&self, vertical: &Gains) -> f64 {
        self.k5.unwrap_or(vertical.k1)
    }

    /// k6, 1/s.
    pub fn k6(&self, vertical: &Gains) -> f64 {
        self.k6.unwrap_or(vertical.k4)
    }
}

/// Parameters every 3-D controller shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommonParams3d {
    /// The vertical-plane nominal model (§2's form; §10's numbers for the REMUS).
    pub vehicle: VehicleParams,
    /// The horizontal-plane nominal model (SPEC §17).
    pub horizontal_model: HorizontalModel,
    /// F_u and F_q limits (F_r is limited by the rudder's angle limit alone).
    pub limits: Limits,
    /// Propeller, stern-plane and rudder allocation.
    pub allocation: FinsAllocation,
    /// Sample period T, s.
    pub sample_time: f64,
    /// Vertical-plane guidance and back-stepping gains (u_d, Δ, k1 … k4).
    pub gains: Gains,
    /// Horizontal-plane gains.
    pub horizontal: HorizontalParams,
    /// The guidance law, in both planes.
    pub guidance: GuidanceParams,
}

impl CommonParams3d {
    /// The 6-DOF REMUS 100 at u_d = 1.5 m/s with the gains of `remus-tanh` (Table 4 with
    /// k1 = 1, k4 = 0.5, Δ = 3.2 m = 2 hull lengths of §10), the horizontal plane's equal.
    pub fn remus100() -> Self {
        let c = Remus100SixDof::PRESTERO;
        let u0 = crate::remus100::Remus100::NOMINAL_SPEED;
        Self {
            vehicle: c.nominal_vertical(u0),
            horizontal_model: HorizontalModel::of(&c, u0),
            limits: Limits::DEFAULT,
            allocation: Self::remus100_allocation(),
            sample_time: 0.001,
            gains: Gains {
                u_d: u0,
                delta: 3.2,
                k1: 1.0,
                k4: 0.5,
                ..Gains::table4()
            },
            horizontal: HorizontalParams::default(),
            guidance: GuidanceParams::DEFAULT,
        }
    }

    /// The allocation of [`CommonParams3d::remus100`]: Prestero's K_T, M_uuδs, N_uuδr and
    /// §10's limits (the same as `FinsAllocation::new` makes from them, without the
    /// checks constants do not need).
    fn remus100_allocation() -> FinsAllocation {
        let (c, a) = (Remus100SixDof::PRESTERO, SixDofActuatorParams::REMUS100);
        FinsAllocation {
            stern: crate::allocation::FinPropeller {
                k_t: c.K_T,
                m_uudelta: c.M_uudelta_s,
                n_max: a.n_max,
                delta_max: a.delta_max,
            },
            n_uudelta_r: c.N_uudelta_r,
            rudder_delta_max: a.delta_max,
        }
    }

    /// Everything the guidance does not check itself; errors name the key. Every gain
    /// k1, k3, k4, k5, k6 within the sampled-loop bound |k|·T < 2, as in the vertical
    /// plane ([`crate::controller::CommonParams`]).
    pub(super) fn validate(&self) -> Result<(), ParamError> {
        self.vehicle.validate()?;
        self.horizontal_model.validate()?;
        self.limits.validate()?;
        positive(key!(self.sample_time), self.sample_time)?;
        let (g, t) = (&self.gains, self.sample_time);
        checks!("controller", g => {
            finite(u_d),
            sampled_gain(k1, t),
            sampled_gain(k3, t),
            sampled_gain(k4, t),
        });
        let h = &self.horizontal;
        sampled_gain(key!("controller.horizontal", h.k5), h.k5(g), t)?;
        sampled_gain(key!("controller.horizontal", h.k6), h.k6(g), t)
    }
}

#[cfg(all(test, feature = "serde"))]
mod serde_tests {
    use super::*;
    use crate::controller3d::HeadingSmcGains;

    #[test]
    fn the_3d_parameter_types_read_their_keys() {
        let c: Remus100SixDof = serde_json::from_str(r#"{"K_Q": 0.0, "Y_vv": -131.0}"#).unwrap();
        assert_eq!((c.K_Q, c.Y_vv, c.N_rr), (0.0, -131.0, -94.0));
        assert!(serde_json::from_str::<Remus100SixDof>(r#"{"Z_uudelta": 1.0}"#).is_err());
        let a: SixDofActuatorParams =
            serde_json::from_str(r#"{"rudder_T_delta": 0.2, "T_n": 2.0}"#).unwrap();
        assert_eq!(
            (a.rudder().t_delta, a.t_n, a.rudder().delta_max),
            (0.2, 2.0, a.delta_max)
        );
        let h: HorizontalParams =
            serde_json::from_str(r#"{"k5": 2.0, "eso": {"omega_beta": 0.3}, "ntd": {"r": 50.0}}"#)
                .unwrap();
        assert_eq!(
            (h.k5, h.k6, h.eso.omega_beta, h.ntd.r),
            (Some(2.0), None, Some(0.3), Some(50.0))
        );
        assert!(serde_json::from_str::<HorizontalParams>(r#"{"k1": 2.0}"#).is_err());
        let helix: crate::path3::Helix =
            serde_json::from_str(r#"{"turn": "port", "radius": 12.0}"#).unwrap();
        assert_eq!(
            (helix.turn, helix.radius, helix.climb_per_turn),
            (crate::path3::Turn::Port, 12.0, -5.0)
        );
        let shape: crate::path3::WaypointShape3 =
            serde_json::from_str(r#"{"legs": {"turn_radius": 20.0}}"#).unwrap();
        assert_eq!(
            shape,
            crate::path3::WaypointShape3::Legs { turn_radius: 20.0 }
        );
        let g: HeadingSmcGains = serde_json::from_str(r#"{"reference_filter": false}"#).unwrap();
        assert_eq!((g.reference_filter, g.k_nomoto), (false, 0.25));
        let m: crate::path3::Lawnmower = serde_json::from_str(r#"{"legs": 4}"#).unwrap();
        assert_eq!((m.legs, m.spacing), (4, 20.0));
    }
}
