//! What every controller shares: the gains of Tables 3 and 4 and the parameters of the
//! frame (model, limits, allocation, sample time, guidance), with the two force laws
//! every back-stepping controller ends in (Eq. 17 and 19).

use crate::allocation::FinPropeller;
use crate::error::{finite, positive, sampled_gain, ParamError, Violation};
use crate::guidance::{Guidance, GuidanceParams, Los, VirtualTarget};
use crate::key::{checks, key, keyed};
use crate::model::{Dynamics, VehicleParams};
use crate::saturation::Limits;
use crate::state::BodyState;

/// The guidance and back-stepping gains every controller shares (Tables 3 and 4): the
/// `controller.u_d`, `controller.delta`, `controller.k1` … `controller.k4` keys.
///
/// `Gains<bool>` says which of them a control law reads ([`Law::GAINS`](super::Law::GAINS)): the same
/// fields, so a gain added here must be declared by every law before anything compiles,
/// and its key is the field's name in both.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Gains<T = f64> {
    /// Desired surge speed u_d, m/s.
    pub u_d: T,
    /// LOS look-ahead Δ, m (> 0).
    pub delta: T,
    /// Course gain k1, 1/s (stability needs k1 > 1/2).
    pub k1: T,
    /// Virtual-target gain k2, 1/s.
    pub k2: T,
    /// Surge gain k3, 1/s.
    pub k3: T,
    /// Pitch-rate gain k4, 1/s (stability needs k4 > 1/2).
    pub k4: T,
}

crate::param::keyed_group!(Gains {
    tunable u_d: "m/s",
    tunable delta: "m",
    tunable k1: "1/s",
    tunable k2: "1/s",
    tunable k3: "1/s",
    tunable k4: "1/s",
});

impl Gains<bool> {
    /// Every gain read: the back-stepping laws (Controllers 1–3).
    pub const ALL: Self = Self {
        u_d: true,
        delta: true,
        k1: true,
        k2: true,
        k3: true,
        k4: true,
    };
}

impl Gains {
    /// Table 3 (§5.1, nominal working condition).
    pub const fn table3() -> Self {
        Self {
            k1: 1.0,
            k2: 10.0,
            ..Self::table4()
        }
    }

    /// Table 4 (§5.2–5.3, multiple uncertainties).
    pub const fn table4() -> Self {
        Self {
            u_d: 2.0,
            delta: Los::DEFAULT_DELTA,
            k1: 5.0,
            k2: 5.0,
            k3: 1.0,
            k4: 1.0,
        }
    }

    /// Gains that violate the paper's sufficient stability conditions (k1, k4 > 1/2,
    /// Eq. 24; k2, k3 > 0): legal, since the law still runs, but worth a warning.
    pub fn stability_warnings(&self) -> impl Iterator<Item = StabilityWarning> {
        let positive = "the paper requires a positive constant";
        [
            (
                key!("controller", self.k1),
                self.k1,
                0.5,
                "violates the paper's stability condition k1 > 1/2 (Eq. 24)",
            ),
            (key!("controller", self.k2), self.k2, 0.0, positive),
            (key!("controller", self.k3), self.k3, 0.0, positive),
            (
                key!("controller", self.k4),
                self.k4,
                0.5,
                "violates the paper's stability condition k4 > 1/2 (Eq. 24)",
            ),
        ]
        .into_iter()
        .filter(|&(_, v, bound, _)| v <= bound)
        .map(|(key, value, _, condition)| StabilityWarning {
            key,
            value,
            condition,
        })
    }
}

impl Default for Gains {
    fn default() -> Self {
        Self::table4()
    }
}

impl Default for Gains<bool> {
    fn default() -> Self {
        Self::ALL
    }
}

/// A legal gain outside the paper's sufficient stability conditions.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("`{key}` = {value}: {condition}; running anyway")]
pub struct StabilityWarning {
    /// Dotted key of the gain.
    pub key: &'static str,
    /// Its value, 1/s.
    pub value: f64,
    /// The condition it violates, in words.
    pub condition: &'static str,
}

/// Parameters every controller shares: its nominal model, the limits, the sample time
/// and the [`Gains`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommonParams {
    /// The controller's nominal model (Table 2).
    pub vehicle: VehicleParams,
    /// Force and torque limits, applied to every command.
    pub limits: Limits,
    /// On a vehicle with a propeller and stern planes, the allocation that turns the
    /// (limited) commands into actuator commands; `None` on a force-actuated vehicle.
    pub allocation: Option<FinPropeller>,
    /// Sample period T, s.
    pub sample_time: f64,
    /// Guidance and back-stepping gains.
    pub gains: Gains,
    /// The guidance law (LOS by default).
    pub guidance: GuidanceParams,
}

impl CommonParams {
    /// Table 3 (nominal working condition).
    pub const fn table3() -> Self {
        Self {
            gains: Gains::table3(),
            ..Self::table4()
        }
    }

    /// Table 4 (multiple uncertainties, §5.2–5.3).
    pub const fn table4() -> Self {
        Self {
            vehicle: VehicleParams::table2(),
            limits: Limits::DEFAULT,
            allocation: None,
            sample_time: 0.001,
            gains: Gains::table4(),
            guidance: GuidanceParams::DEFAULT,
        }
    }

    /// Everything the guidance does not check itself (see [`CommonParams::guidance`]):
    /// the model, the limits, T > 0, u_d finite, and every gain k1 … k4 within the
    /// sampled-loop bound |k|·T < 2 (issue 20, item 4: k = 1e300 passed and gave a
    /// non-finite command at t = 0). k1, k4 ≤ 1/2 are allowed (see
    /// [`Gains::stability_warnings`]). The surge command at rest, m11·k3·u_d, must be
    /// finite.
    pub(super) fn validate(&self) -> Result<(), ParamError> {
        self.vehicle.validate()?;
        self.limits.validate()?;
        positive(key!(self.sample_time), self.sample_time)?;
        let (g, t) = (&self.gains, self.sample_time);
        checks!("controller", g => {
            finite(u_d),
            sampled_gain(k1, t),
            sampled_gain(k2, t),
            sampled_gain(k3, t),
            sampled_gain(k4, t),
        });
        if !(self.vehicle.m11 * g.k3 * g.u_d).is_finite() {
            return Err(ParamError::new(
                key!("controller", g.u_d),
                g.u_d,
                Violation::Other("makes the surge command at rest, m11·k3·u_d, non-finite"),
            ));
        }
        Ok(())
    }

    /// The guidance law (validates Δ and `controller.guidance.*`) and the virtual target
    /// at ω = `omega0` (validates k2, ω0).
    pub(super) fn guidance(&self, omega0: f64) -> Result<Guidance, ParamError> {
        let target = VirtualTarget::new(keyed!("controller", self.gains.k2), omega0)?;
        Guidance::new(
            keyed!("controller", self.gains.delta),
            &self.guidance,
            target,
        )
    }

    /// Eq. (19) with a disturbance estimate: F_u = m11[−k3(u − u_d) − d̂_u − F11], N.
    /// `model` is `self.vehicle.dynamics()`, made once by the frame.
    #[inline]
    pub(crate) fn surge_force(&self, model: &Dynamics, body: &BodyState, d_u_hat: f64) -> f64 {
        let g = &self.gains;
        self.vehicle.m11 * (-g.k3 * (body.u - g.u_d) - d_u_hat - model.f11(body))
    }

    /// Eq. (17) shape: F_q = m33[a_q − F13] + B L sinθ, N·m, for a desired pitch
    /// acceleration `a_q` (rad/s²) that the caller builds from its own law; `model` as
    /// for [`CommonParams::surge_force`].
    #[inline]
    pub(crate) fn pitch_torque(&self, model: &Dynamics, body: &BodyState, a_q: f64) -> f64 {
        self.pitch_torque_with_sin(model, body, crate::elementary::sin(body.theta), a_q)
    }

    /// [`CommonParams::pitch_torque`] for a caller that already has `sin_theta` = sin θ
    /// (the same bits: B L sinθ is [`Dynamics::restoring_moment`]'s product).
    #[inline]
    pub(crate) fn pitch_torque_with_sin(
        &self,
        model: &Dynamics,
        body: &BodyState,
        sin_theta: f64,
        a_q: f64,
    ) -> f64 {
        self.vehicle.m33 * (a_q - model.f13(body)) + model.restoring_moment_with_sin(sin_theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_name_each_gain_outside_the_conditions() {
        let mut g = Gains::table4();
        assert_eq!(g.stability_warnings().count(), 0);
        (g.k1, g.k3, g.k4) = (0.5, -1.0, 0.6);
        let keys: std::vec::Vec<_> = g.stability_warnings().map(|w| w.key).collect();
        assert_eq!(keys, ["controller.k1", "controller.k3"]);
        use std::string::ToString;
        let text = g.stability_warnings().next().unwrap().to_string();
        assert!(
            text.contains("controller.k1") && text.contains("1/2"),
            "{text}"
        );
    }
}
