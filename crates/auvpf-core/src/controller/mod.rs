//! Discrete-time path-following controllers with one interface.
//!
//! Every controller is one sampling frame, [`PathFollower`], around a control [`Law`]:
//! the frame does what all of them share (SPEC §5: finiteness check, guidance and
//! Serret–Frenet errors, saturation, the virtual-target advance, telemetry) and the law
//! only its own equations. Each is sampled every T seconds:
//! `step(&Measurement) -> Result<Command, Rejected>`, then read-only [`Telemetry`]
//! describing that sample. A refused sample ([`Rejected`]) leaves the controller exactly
//! as it was (see [`rejected`]).
//!
//! - [`EsoNtdBackstepping`]: Controller 1, the paper's controller (Eq. 20).
//! - [`Backstepping`]: Controller 2, a reconstruction of the paper's back-stepping baseline (SPEC §6).
//! - [`FuzzySmc`]: Controller 3, a reconstruction of the paper's fuzzy sliding-mode baseline (SPEC §6).
//! - [`PidDepth`]: the successive-loop depth autopilot of Fossen's MSS REMUS 100 example (SPEC §13).
//! - [`OpenLoop`]: a schedule of forces or actuator commands, for step responses and manoeuvres.
//! - [`fuzzy_switch`]: the fuzzy switching function Φ(a, b) used by [`FuzzySmc`].

mod backstepping;
mod eso_ntd;
mod frame;
mod fuzzy;
mod fuzzy_smc;
mod nominal_rate;
mod open_loop;
mod pid_depth;
pub mod rejected;

pub use crate::state::{ActuatorCommand, Command, Measurement};
pub use backstepping::{Backstepping, BacksteppingLaw, BacksteppingParams};
pub use eso_ntd::{EsoNtdBackstepping, EsoNtdLaw, EsoNtdParams, EsoParams, NtdParams};
pub use frame::{Demand, Law, PathFollower, Sample};
pub use fuzzy::fuzzy_switch;
pub use fuzzy_smc::{FuzzySmc, FuzzySmcLaw, FuzzySmcParams, SmcParams};
pub use open_loop::{OpenLoop, OpenLoopLaw, OpenLoopParams, Schedule, ScheduleRow};
pub use pid_depth::{PidDepth, PidDepthLaw, PidDepthParams, PidGains};
pub use rejected::Rejected;

use crate::allocation::FinPropeller;
use crate::error::{finite, positive, sampled_gain, ParamError, Violation};
use crate::guidance::{Guidance, GuidanceParams, Los, VirtualTarget};
use crate::model::{Dynamics, VehicleParams};
use crate::saturation::Limits;
use crate::state::BodyState;

/// Observer and differentiator signals (Controller 1 only).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObserverTelemetry {
    /// d̂_u, m/s².
    pub d_u_hat: f64,
    /// d̂_w, m/s².
    pub d_w_hat: f64,
    /// d̂_q, rad/s².
    pub d_q_hat: f64,
    /// d̂_v, rad/s.
    pub d_v_hat: f64,
    /// NTD output q_c, rad/s.
    pub q_c: f64,
    /// NTD output q̇_c, rad/s².
    pub q_c_dot: f64,
}

impl ObserverTelemetry {
    /// Column names (SPEC §8), in the order of [`ObserverTelemetry::values`].
    pub const COLUMNS: [&'static str; 6] =
        ["d_u_hat", "d_w_hat", "d_q_hat", "d_v_hat", "q_c", "q_c_dot"];

    /// Values in the order of [`ObserverTelemetry::COLUMNS`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.d_u_hat,
            self.d_w_hat,
            self.d_q_hat,
            self.d_v_hat,
            self.q_c,
            self.q_c_dot,
        ]
    }
}

/// What a controller reports about its last sample; every field is at t_k.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Telemetry {
    /// Virtual target x_F, m.
    pub x_f: f64,
    /// Virtual target z_F, m.
    pub z_f: f64,
    /// Along-track error x_e, m.
    pub x_e: f64,
    /// Cross-track error z_e, m.
    pub z_e: f64,
    /// Course error v_e, rad.
    pub v_e: f64,
    /// LOS angle v_LOS, rad.
    pub v_los: f64,
    /// Commanded F_u before saturation, N.
    pub f_u_cmd: f64,
    /// Commanded F_q before saturation, N·m.
    pub f_q_cmd: f64,
    /// Applied F_u, N.
    pub f_u: f64,
    /// Applied F_q, N·m.
    pub f_q: f64,
    /// Desired pitch rate q_d, rad/s.
    pub q_d: f64,
    /// Path parameter ω_k.
    pub omega: f64,
    /// ESO estimates and NTD outputs, for controllers that have them.
    pub observer: Option<ObserverTelemetry>,
    /// The guidance law's state used at t_k (ILOS z_i m, ALOS α̂ rad), when it has one.
    pub guidance_state: Option<f64>,
}

impl Telemetry {
    /// Column names (SPEC §8), in the order of [`Telemetry::values`].
    pub const COLUMNS: [&'static str; 12] = [
        "x_F", "z_F", "x_e", "z_e", "v_e", "v_los", "F_u_cmd", "F_q_cmd", "F_u", "F_q", "q_d",
        "omega",
    ];

    /// Values in the order of [`Telemetry::COLUMNS`].
    pub fn values(&self) -> [f64; 12] {
        [
            self.x_f,
            self.z_f,
            self.x_e,
            self.z_e,
            self.v_e,
            self.v_los,
            self.f_u_cmd,
            self.f_q_cmd,
            self.f_u,
            self.f_q,
            self.q_d,
            self.omega,
        ]
    }
}

/// A discrete-time path-following controller.
pub trait Controller {
    /// One sample: read `m` at t_k, return the saturated inputs held until t_{k+1}.
    ///
    /// A measurement the controller cannot use is refused: a field that is NaN or ±∞
    /// ([`Rejected::NonFinite`], naming `measurement.u` …), or a finite one that would
    /// make a command or an internal state non-finite ([`Rejected::Unusable`], naming
    /// the signal). Then the controller's whole state (law, guidance, virtual target,
    /// telemetry) is exactly as before the call, so the next usable measurement
    /// continues as if the refused one never came; what to apply meanwhile is the
    /// caller's decision (holding the last command, or zero).
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected>;

    /// Telemetry of the last [`Controller::step`].
    fn telemetry(&self) -> &Telemetry;

    /// Forgets all internal state; the next step initialises again at ω = `omega0`.
    fn reset(&mut self, omega0: f64);

    /// Short machine name (`eso-ntd-backstepping`, …).
    fn name(&self) -> &'static str;

    /// Whether [`Telemetry::observer`] is filled.
    fn has_observer(&self) -> bool;

    /// The column name of [`Telemetry::guidance_state`] (`z_int`, `alpha_hat`) when the
    /// guidance law has a state, else None.
    fn guidance_state_name(&self) -> Option<&'static str>;
}

/// The guidance and back-stepping gains every controller shares (Tables 3 and 4): the
/// `controller.u_d`, `controller.delta`, `controller.k1` … `controller.k4` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Gains {
    /// Desired surge speed u_d, m/s.
    pub u_d: f64,
    /// LOS look-ahead Δ, m (> 0).
    pub delta: f64,
    /// Course gain k1, 1/s (stability needs k1 > 1/2).
    pub k1: f64,
    /// Virtual-target gain k2, 1/s.
    pub k2: f64,
    /// Surge gain k3, 1/s.
    pub k3: f64,
    /// Pitch-rate gain k4, 1/s (stability needs k4 > 1/2).
    pub k4: f64,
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
                "controller.k1",
                self.k1,
                0.5,
                "violates the paper's stability condition k1 > 1/2 (Eq. 24)",
            ),
            ("controller.k2", self.k2, 0.0, positive),
            ("controller.k3", self.k3, 0.0, positive),
            (
                "controller.k4",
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
    fn validate(&self) -> Result<(), ParamError> {
        self.vehicle.validate()?;
        self.limits.validate()?;
        positive("sample_time", self.sample_time)?;
        let (g, t) = (&self.gains, self.sample_time);
        finite("controller.u_d", g.u_d)?;
        sampled_gain("controller.k1", g.k1, t)?;
        sampled_gain("controller.k2", g.k2, t)?;
        sampled_gain("controller.k3", g.k3, t)?;
        sampled_gain("controller.k4", g.k4, t)?;
        if !(self.vehicle.m11 * g.k3 * g.u_d).is_finite() {
            return Err(ParamError::new(
                "controller.u_d",
                g.u_d,
                Violation::Other("makes the surge command at rest, m11·k3·u_d, non-finite"),
            ));
        }
        Ok(())
    }

    /// The inputs `d` produces at surge speed `u`: the limited forces, and on a vehicle
    /// with actuators the allocation (or `d`'s own actuator commands) mapped back.
    #[inline(always)]
    fn actuate(&self, d: &Demand, u: f64) -> Command {
        match (&self.allocation, d.actuators) {
            (Some(a), Some(direct)) => a.direct(direct, u),
            (Some(a), None) => {
                let (f_u, f_q) = self.limits.apply(d.f_u, d.f_q);
                a.allocate(f_u, f_q, u)
            }
            (None, _) => {
                let (f_u, f_q) = self.limits.apply(d.f_u, d.f_q);
                Command::forces(f_u, f_q)
            }
        }
    }

    /// The guidance law (validates Δ and `controller.guidance.*`) and the virtual target
    /// at ω = `omega0` (validates k2, ω0).
    fn guidance(&self, omega0: f64) -> Result<Guidance, ParamError> {
        let target = VirtualTarget::new(self.gains.k2, omega0)?;
        Guidance::new(self.gains.delta, &self.guidance, target)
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
        self.vehicle.m33 * (a_q - model.f13(body)) + model.restoring_moment(body.theta)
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
