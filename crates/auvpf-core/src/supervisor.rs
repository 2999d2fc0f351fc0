//! The supervisor (SPEC §16): a watchdog between the navigation (raw sensors or an
//! estimator) and the vehicle's actuators, around any controller.
//!
//! Every sample T it reads the state the controller saw (the measurement, or an
//! estimate when one is given), the age of each sensor channel's newest sample and the
//! controller's command, and returns a [`Decision`]: the mode, the reason, and the
//! command to apply. Its checks:
//!
//! - **Envelope** (abort): depth z outside [`depth_min`, `depth_max`] m, |θ| > `pitch_max`
//!   rad, |ż| > `depth_rate_max` m/s with ż = −u sin θ + w cos θ (Eq. 1; on a 3-D vehicle
//!   ż = −u sθ + v cθ sφ + w cθ cφ, SPEC §17's zyx kinematics, [`Lateral`]). A limit is
//!   only checked on fresh channels (a stale reading proves nothing).
//! - **Stale channels**: a channel whose newest sample is older than `stale_timeout` s
//!   degrades, older than `stale_abort` s aborts. The ages come from the raw sensor
//!   timestamps, or from an estimator's staleness (SPEC §15) when there is one.
//! - **Command sanity**: a non-finite command (or a non-finite fresh reading) aborts at
//!   once; a command at an actuator limit for `saturation_timeout` s without a break
//!   degrades.
//! - **Frozen readings** (abort): a fresh depth or pitch reading that has not changed
//!   while its rate, from the other channels, says it should have moved: |∫ż dt| above
//!   `freeze_depth` m (ż from θ, u, w as above) or |∫θ̇ dt| above `freeze_pitch` rad
//!   since the reading last changed (θ̇ = q; on a 3-D vehicle q cos φ − r sin φ). A stuck sensor keeps its timestamps fresh, so only its
//!   disagreement with the kinematics betrays it.
//! - A degraded mode that lasts `degraded_timeout` s aborts with its reason.
//!
//! Modes go nominal → degraded → abort; degraded returns to nominal when its cause
//! clears, abort is final (latched). **Degraded** applies the controller's command with
//! the surge reduced (`degraded_thrust` × F_u, or × n on a vehicle with a propeller), and
//! asks the controller to hold the depth it was at when degraded began
//! ([`Decision::depth_hold`]: the controller then follows a level line instead of the
//! path, until the supervisor is nominal again).
//! **Abort** is the emergency ascent of `abort.propeller` (`off`: F_u = 0 / n = 0;
//! `reverse`: −`abort.reverse` × the limit) and `abort.fin` (a fraction of the pitch
//! actuator's range, positive nose-up: F_q = `abort.fin` × F_q,max, or
//! δ = −`abort.fin` × δ_max since a positive stern-plane angle pitches the nose down);
//! every abort command lies within the limits.
//!
//! **In 3-D** (SPEC §17) [`Supervisor::step_3d`] judges the vertical-plane part
//! of the state and command as above, adds the rudder to the command sanity check (a
//! non-finite δ_r or F_r aborts, δ_r at its limit is saturated) and the 3-D channels y,
//! φ, ψ, v, p, r to the stale-channel watchdog (reasons `stale_y` … `stale_r`, codes
//! 30–35); the degraded hold then keeps the heading too, and the abort centres the
//! rudder. The envelope's ż stays the vertical plane's −u sin θ + w cos θ (it leaves out
//! v cos θ sin φ and the cos φ on w, a few per cent at the ≈ 5° steady roll).
//!
//! The decision is a pure function of the inputs so far: no clock, no randomness, no
//! allocation; [`Supervisor::telemetry`] reports the last decision's signals.

use crate::error::{finite, non_negative, positive, ParamError, Violation};
use crate::key::{checks, key};
use crate::state::{ActuatorCommand, Command, Measurement, State};

/// Supervisor mode, in order of severity (its `mode` column code in parentheses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
#[repr(u8)]
pub enum Mode {
    /// Everything within limits (0).
    #[default]
    Nominal = 0,
    /// A stale channel or a sustained saturation: surge reduced (1).
    Degraded = 1,
    /// Emergency ascent, final (2).
    Abort = 2,
}

impl Mode {
    /// `nominal`, `degraded`, `abort`.
    pub const fn name(self) -> &'static str {
        match self {
            Mode::Nominal => "nominal",
            Mode::Degraded => "degraded",
            Mode::Abort => "abort",
        }
    }
}

/// Why the supervisor left nominal (its `mode_reason` column code in parentheses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reason {
    /// Nominal (0).
    #[default]
    None,
    /// Shallower than `depth_min` (1).
    DepthMin,
    /// Deeper than `depth_max` (2).
    DepthMax,
    /// |θ| above `pitch_max` (3).
    Pitch,
    /// |ż| above `depth_rate_max` (4).
    DepthRate,
    /// A non-finite command or reading (5).
    NonFinite,
    /// A command at a limit for `saturation_timeout` s (6).
    Saturation,
    /// Channel i (0 x, 1 z, 2 θ, 3 u, 4 w, 5 q) older than its timeout (10 + i); on a 3-D
    /// vehicle also 6 y, 7 φ, 8 ψ, 9 v, 10 p, 11 r (24 + i: 30–35).
    Stale(u8),
    /// Channel i (1 z, 2 θ) stuck while the kinematics say it moved (20 + i).
    Frozen(u8),
}

impl Reason {
    /// The numeric code (the `mode_reason` column, the C status).
    pub const fn code(self) -> u8 {
        match self {
            Reason::None => 0,
            Reason::DepthMin => 1,
            Reason::DepthMax => 2,
            Reason::Pitch => 3,
            Reason::DepthRate => 4,
            Reason::NonFinite => 5,
            Reason::Saturation => 6,
            Reason::Stale(i) if i < 6 => 10 + i,
            Reason::Stale(i) => 24 + i,
            Reason::Frozen(i) => 20 + i,
        }
    }

    /// The reason of a code, if it is one.
    pub const fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => Reason::None,
            1 => Reason::DepthMin,
            2 => Reason::DepthMax,
            3 => Reason::Pitch,
            4 => Reason::DepthRate,
            5 => Reason::NonFinite,
            6 => Reason::Saturation,
            10..=15 => Reason::Stale(code - 10),
            30..=35 => Reason::Stale(code - 24),
            21 | 22 => Reason::Frozen(code - 20),
            _ => return None,
        })
    }

    /// Machine name: `none`, `depth_min`, …, `stale_z`.
    pub const fn name(self) -> &'static str {
        match self {
            Reason::None => "none",
            Reason::DepthMin => "depth_min",
            Reason::DepthMax => "depth_max",
            Reason::Pitch => "pitch_max",
            Reason::DepthRate => "depth_rate_max",
            Reason::NonFinite => "non_finite",
            Reason::Saturation => "saturation",
            Reason::Stale(0) => "stale_x",
            Reason::Stale(1) => "stale_z",
            Reason::Stale(2) => "stale_theta",
            Reason::Stale(3) => "stale_u",
            Reason::Stale(4) => "stale_w",
            Reason::Stale(5) => "stale_q",
            Reason::Stale(6) => "stale_y",
            Reason::Stale(7) => "stale_phi",
            Reason::Stale(8) => "stale_psi",
            Reason::Stale(9) => "stale_v",
            Reason::Stale(10) => "stale_p",
            Reason::Stale(_) => "stale_r",
            Reason::Frozen(1) => "frozen_z",
            Reason::Frozen(_) => "frozen_theta",
        }
    }
}

/// What the propeller does in an abort (`supervisor.abort.propeller`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum AbortPropeller {
    /// Stopped: a positively buoyant hull floats up.
    #[default]
    Off,
    /// Astern at `abort.reverse` × the limit.
    Reverse,
}

/// `[supervisor.abort]`: the emergency ascent.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct AbortParams {
    /// `off` or `reverse`.
    pub propeller: AbortPropeller,
    /// Astern command with `reverse`, fraction of the surge limit in [0, 1], 1.
    pub reverse: f64,
    /// Pitch actuator in the abort, fraction of its range in [−1, 1], positive nose-up, 1.
    pub fin: f64,
}

impl Default for AbortParams {
    fn default() -> Self {
        Self {
            propeller: AbortPropeller::Off,
            reverse: 0.2,
            fin: 0.5,
        }
    }
}

/// `[supervisor]`: the limits and timeouts (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SupervisorParams {
    /// Shallowest allowed depth, m (≥ 0).
    pub depth_min: f64,
    /// Deepest allowed depth, m (> `depth_min`).
    pub depth_max: f64,
    /// Largest allowed |θ|, rad (in (0, π]).
    pub pitch_max: f64,
    /// Largest allowed |ż|, m/s (> 0).
    pub depth_rate_max: f64,
    /// Age of a channel's newest sample that degrades, s (> 0).
    pub stale_timeout: f64,
    /// Age that aborts, s (≥ `stale_timeout`).
    pub stale_abort: f64,
    /// Depth a stuck depth reading may miss before it aborts, m (> 0).
    pub freeze_depth: f64,
    /// Pitch a stuck pitch reading may miss before it aborts, rad (> 0).
    pub freeze_pitch: f64,
    /// Time at a limit without a break that degrades, s (> 0).
    pub saturation_timeout: f64,
    /// Time in degraded that aborts, s (> 0).
    pub degraded_timeout: f64,
    /// Surge multiplier in degraded, in (0, 1], 1.
    pub degraded_thrust: f64,
    /// The emergency ascent.
    pub abort: AbortParams,
}

impl Default for SupervisorParams {
    fn default() -> Self {
        Self {
            depth_min: 0.5,
            depth_max: 60.0,
            pitch_max: 0.8,
            depth_rate_max: 1.5,
            stale_timeout: 1.0,
            stale_abort: 5.0,
            freeze_depth: 1.0,
            freeze_pitch: 0.2,
            saturation_timeout: 20.0,
            degraded_timeout: 30.0,
            degraded_thrust: 0.7,
            abort: AbortParams::default(),
        }
    }
}

impl SupervisorParams {
    /// Checks every key, naming the first that is wrong (`supervisor.depth_max`).
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("supervisor", self => {
            non_negative(depth_min),
            finite(depth_max),
        });
        if self.depth_max <= self.depth_min {
            return Err(ParamError::new(
                key!("supervisor", self.depth_max),
                self.depth_max,
                Violation::Other(key!(text "must be > ", "supervisor", self => depth_min)),
            ));
        }
        checks!("supervisor", self => {
            positive(pitch_max),
        });
        if self.pitch_max > core::f64::consts::PI {
            return Err(ParamError::new(
                key!("supervisor", self.pitch_max),
                self.pitch_max,
                Violation::Other("must be <= pi rad"),
            ));
        }
        checks!("supervisor", self => {
            positive(depth_rate_max),
            positive(stale_timeout),
            finite(stale_abort),
        });
        if self.stale_abort < self.stale_timeout {
            return Err(ParamError::new(
                key!("supervisor", self.stale_abort),
                self.stale_abort,
                Violation::Other(key!(text "must be >= ", "supervisor", self => stale_timeout)),
            ));
        }
        checks!("supervisor", self => {
            positive(freeze_depth),
            positive(freeze_pitch),
            positive(saturation_timeout),
            positive(degraded_timeout),
            positive(degraded_thrust),
        });
        if self.degraded_thrust > 1.0 {
            return Err(ParamError::new(
                key!("supervisor", self.degraded_thrust),
                self.degraded_thrust,
                Violation::Other("must be <= 1"),
            ));
        }
        checks!("supervisor.abort", self.abort => {
            non_negative(reverse),
        });
        if self.abort.reverse > 1.0 {
            return Err(ParamError::new(
                key!("supervisor.abort", self.abort.reverse),
                self.abort.reverse,
                Violation::Other("must be <= 1"),
            ));
        }
        checks!("supervisor.abort", self.abort => {
            finite(fin),
        });
        if self.abort.fin.abs() > 1.0 {
            return Err(ParamError::new(
                key!("supervisor.abort", self.abort.fin),
                self.abort.fin,
                Violation::Other("must lie in [-1, 1]"),
            ));
        }
        Ok(())
    }
}

/// The actuator limits the commands are checked against and the abort scaled to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandLimits {
    /// |F_u| bound, N.
    pub f_u: f64,
    /// |F_q| bound, N·m.
    pub f_q: f64,
    /// On a vehicle with a propeller and a stern plane: (n_max rad/s, δ_max rad).
    pub actuators: Option<(f64, f64)>,
}

/// What a 3-D vehicle adds to a sample's [`Inputs`] ([`Supervisor::step_3d`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs3d<'a> {
    /// The rudder command.
    pub rudder: Rudder,
    /// Age of the newest sample of the 3-D channels (y, φ, ψ, v, p, r), s: 0 when fresh.
    pub ages: &'a [f64; 6],
    /// The lateral part of the same state, for ż and θ̇ in 3-D.
    pub lateral: Lateral,
}

/// What the depth rate and the pitch rate of a 3-D vehicle take beyond the vertical
/// plane's state (SPEC §17's zyx Euler kinematics): ż = −u sθ + v cθ sφ + w cθ cφ and
/// θ̇ = q cφ − r sφ. Restricted to the vertical plane (all three 0) they are Eq. (1)'s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lateral {
    /// Roll φ, rad.
    pub phi: f64,
    /// Sway v, m/s.
    pub v: f64,
    /// Yaw rate r, rad/s.
    pub r: f64,
}

/// ż (m/s) and θ̇ (rad/s) of `s`: Eq. (1) in the vertical plane, with `lateral` the 3-D
/// kinematics η̇ = J(η)ν of [`crate::euler`] (ż the rotation's third row, θ̇ of
/// T(Θ)); neither depends on the heading, so ψ = 0 stands in for it.
fn rates(s: &State, lateral: Option<&Lateral>) -> (f64, f64) {
    match lateral {
        None => (crate::model::kinematics(s.theta, s.u, s.w).1, s.q),
        Some(l) => {
            let (s_phi, c_phi) = crate::elementary::sin_cos(l.phi);
            let (s_theta, c_theta) = crate::elementary::sin_cos(s.theta);
            let trig = crate::euler::EulerTrig {
                s_phi,
                c_phi,
                s_theta,
                c_theta,
                s_psi: 0.0,
                c_psi: 1.0,
            };
            let [_, _, z_dot] = trig.to_earth([s.u, l.v, s.w]);
            let [_, theta_dot, _] = trig.angle_rates(0.0, s.q, l.r);
            (z_dot, theta_dot)
        }
    }
}

/// The rudder command of a 3-D vehicle, checked with the rest of the command
/// ([`Supervisor::step_3d`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rudder {
    /// Commanded rudder angle δ_r, rad.
    pub delta_r: f64,
    /// Commanded yaw torque F_r, N·m.
    pub f_r: f64,
    /// The rudder's limit |δ_r| ≤ `delta_max`, rad.
    pub delta_max: f64,
}

impl Rudder {
    fn is_finite(&self) -> bool {
        self.delta_r.is_finite() && self.f_r.is_finite()
    }

    fn at_limit(&self) -> bool {
        self.delta_r.abs() >= self.delta_max
    }
}

/// One sample's inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs<'a> {
    /// t_k, s.
    pub t: f64,
    /// What the controller measured.
    pub measurement: &'a Measurement,
    /// The navigation filter's estimate, used instead of the measurement when present.
    pub estimate: Option<&'a State>,
    /// Age of each channel's newest sample (x, z, θ, u, w, q), s: 0 when fresh.
    pub ages: &'a [f64; 6],
    /// The controller's command.
    pub command: &'a Command,
    /// The actuator limits.
    pub limits: &'a CommandLimits,
}

/// The supervisor's answer for one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Decision {
    /// The mode after this sample.
    pub mode: Mode,
    /// Why (`None` when nominal).
    pub reason: Reason,
    /// When the current mode began, s.
    pub since: f64,
    /// The command to apply.
    pub command: Command,
}

impl Decision {
    /// The depth hold this decision asks of the controller
    /// ([`Controller::hold_depth`](crate::controller::Controller::hold_depth)): in
    /// degraded mode the depth `seen` (m, what the supervisor judged this sample), else
    /// none. Asked every sample, a hold keeps the line it began on, so the depth held is
    /// the one seen when degraded began: the last safe depth.
    pub fn depth_hold(&self, seen: f64) -> Option<f64> {
        (self.mode == Mode::Degraded).then_some(seen)
    }
}

crate::signals! {
    /// The supervisor's telemetry of the last sample.
    pub struct SupervisorSignals {
        /// Mode code: 0 nominal, 1 degraded, 2 abort.
        mode: "1",
        /// Reason code ([`Reason::code`]).
        mode_reason: "1",
        /// Time the mode began, s.
        mode_t: "s",
        /// Age of the stalest channel, s.
        stale_age: "s",
        /// Time the command has been at a limit without a break, s.
        saturated_for: "s",
    }
}

/// The supervisor: call [`Supervisor::step`] once per sample, in order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supervisor {
    p: SupervisorParams,
    mode: Mode,
    reason: Reason,
    since: f64,
    /// When the command last reached a limit without leaving it since, s.
    saturated_since: Option<f64>,
    /// The freeze watch: the last sample's time, and per watched reading (z, θ) its last
    /// value and what its rate integrated to since that value appeared.
    last_t: Option<f64>,
    held: [f64; 2],
    missed: [f64; 2],
    signals: SupervisorSignals,
}

impl Supervisor {
    /// A supervisor with validated `params`, nominal.
    pub fn new(params: SupervisorParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self::fresh(params))
    }

    /// Nominal at t = 0 with `p`.
    fn fresh(p: SupervisorParams) -> Self {
        Self {
            p,
            mode: Mode::Nominal,
            reason: Reason::None,
            since: 0.0,
            saturated_since: None,
            last_t: None,
            held: [0.0; 2],
            missed: [0.0; 2],
            signals: SupervisorSignals::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &SupervisorParams {
        &self.p
    }

    /// Back to nominal at t = 0, as constructed.
    pub fn reset(&mut self) {
        *self = Self::fresh(self.p);
    }

    /// The mode after the last step.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The reason after the last step.
    pub fn reason(&self) -> Reason {
        self.reason
    }

    /// The last step's signals.
    pub fn telemetry(&self) -> &SupervisorSignals {
        &self.signals
    }

    /// The emergency-ascent command under `limits` (within them).
    pub fn abort_command(&self, limits: &CommandLimits) -> Command {
        let a = self.p.abort;
        let astern = match a.propeller {
            AbortPropeller::Off => 0.0,
            AbortPropeller::Reverse => -a.reverse,
        };
        Command {
            f_u: astern * limits.f_u,
            f_q: a.fin * limits.f_q,
            actuators: limits.actuators.map(|(n_max, delta_max)| ActuatorCommand {
                n: astern * n_max,
                delta: -a.fin * delta_max,
            }),
        }
    }

    /// One sample: check, change mode, return the command to apply.
    pub fn step(&mut self, i: &Inputs<'_>) -> Decision {
        self.decide(i, None)
    }

    /// One sample of a 3-D vehicle (SPEC §17): as [`Supervisor::step`] on the
    /// vertical-plane part of its state and command, with the rudder in the command
    /// sanity check (a non-finite δ_r or F_r aborts, δ_r at its limit counts as
    /// saturated) and the 3-D channels in the stale-channel watchdog. Returns the
    /// decision and the rudder angle to apply, rad: the commanded one in nominal and
    /// degraded, centred (0) in the abort.
    pub fn step_3d(&mut self, i: &Inputs<'_>, extra: &Inputs3d<'_>) -> (Decision, f64) {
        let d = self.decide(i, Some(extra));
        let delta_r = match d.mode {
            Mode::Abort => 0.0,
            Mode::Nominal | Mode::Degraded => extra.rudder.delta_r,
        };
        (d, delta_r)
    }

    fn decide(&mut self, i: &Inputs<'_>, extra: Option<&Inputs3d<'_>>) -> Decision {
        let p = self.p;
        let s = i.estimate.unwrap_or(i.measurement);
        let ages_3d = extra.map_or(&[0.0; 6], |e| e.ages);
        let stale_age = i.ages.iter().chain(ages_3d).fold(0.0_f64, |a, &b| a.max(b));
        let rudder = extra.map(|e| &e.rudder);
        let at_limit = at_limit(i.command, i.limits) || rudder.is_some_and(Rudder::at_limit);
        self.saturated_since = match (at_limit, self.saturated_since) {
            (true, Some(t0)) => Some(t0),
            (true, None) => Some(i.t),
            (false, _) => None,
        };
        let saturated_for = self.saturated_since.map_or(0.0, |t0| i.t - t0);
        let lateral = extra.map(|e| &e.lateral);
        let (z_dot, theta_dot) = rates(s, lateral);
        self.watch_freeze(i, s, z_dot, theta_dot);
        if self.mode != Mode::Abort {
            let rudder_finite = rudder.is_none_or(Rudder::is_finite);
            let (mode, reason) = match self.assess(i, ages_3d, z_dot, s, saturated_for) {
                _ if !rudder_finite => (Mode::Abort, Reason::NonFinite),
                assessed => assessed,
            };
            let (mode, reason) = match (mode, self.mode) {
                // A degraded mode that lasts too long aborts with its reason.
                (Mode::Degraded, Mode::Degraded) if i.t - self.since >= p.degraded_timeout => {
                    (Mode::Abort, reason)
                }
                _ => (mode, reason),
            };
            if mode != self.mode {
                self.since = i.t;
            }
            self.mode = mode;
            self.reason = reason;
        }
        let command = match self.mode {
            Mode::Nominal => *i.command,
            Mode::Degraded => {
                let k = self.p.degraded_thrust;
                Command {
                    f_u: k * i.command.f_u,
                    f_q: i.command.f_q,
                    actuators: i.command.actuators.map(|a| ActuatorCommand {
                        n: k * a.n,
                        delta: a.delta,
                    }),
                }
            }
            Mode::Abort => self.abort_command(i.limits),
        };
        self.signals = SupervisorSignals {
            mode: self.mode as u8 as f64,
            mode_reason: self.reason.code() as f64,
            mode_t: self.since,
            stale_age,
            saturated_for,
        };
        Decision {
            mode: self.mode,
            reason: self.reason,
            since: self.since,
            command,
        }
    }

    /// Integrates ż and θ̇ (m/s, rad/s: [`rates`]) over the time each of the z and θ
    /// readings has stood still.
    fn watch_freeze(&mut self, i: &Inputs<'_>, s: &State, z_dot: f64, theta_dot: f64) {
        let dt = self.last_t.map_or(0.0, |t0| i.t - t0);
        self.last_t = Some(i.t);
        for (j, (value, rate)) in [(s.z, z_dot), (s.theta, theta_dot)].into_iter().enumerate() {
            if value == self.held[j] && dt > 0.0 {
                self.missed[j] += rate * dt;
            } else {
                self.held[j] = value;
                self.missed[j] = 0.0;
            }
        }
    }

    /// The mode and reason this sample's inputs call for (worst first).
    fn assess(
        &self,
        i: &Inputs<'_>,
        ages_3d: &[f64; 6],
        z_dot: f64,
        s: &State,
        saturated_for: f64,
    ) -> (Mode, Reason) {
        let p = &self.p;
        let c = i.command;
        let command_finite = c.f_u.is_finite()
            && c.f_q.is_finite()
            && c.actuators
                .is_none_or(|a| a.n.is_finite() && a.delta.is_finite());
        let fresh = |ch: usize| i.ages[ch] <= p.stale_timeout;
        // The 3-D channels a rate takes (φ 1, v 3, r 5 of y φ ψ v p r): always fresh in
        // the vertical plane, where the rates do not read them.
        let fresh_3d = |chs: &[usize]| chs.iter().all(|&ch| ages_3d[ch] <= p.stale_timeout);
        let values = s.values();
        let reading_finite = (0..6).all(|ch| !fresh(ch) || values[ch].is_finite());
        if !command_finite || !reading_finite || i.ages.iter().chain(ages_3d).any(|a| a.is_nan()) {
            return (Mode::Abort, Reason::NonFinite);
        }
        if fresh(1) && s.z > p.depth_max {
            return (Mode::Abort, Reason::DepthMax);
        }
        if fresh(1) && s.z < p.depth_min {
            return (Mode::Abort, Reason::DepthMin);
        }
        if fresh(2) && s.theta.abs() > p.pitch_max {
            return (Mode::Abort, Reason::Pitch);
        }
        let z_dot_fresh = fresh(2) && fresh(3) && fresh(4) && fresh_3d(&[1, 3]);
        if z_dot_fresh && z_dot.abs() > p.depth_rate_max {
            return (Mode::Abort, Reason::DepthRate);
        }
        // Rates from fresh channels only: θ, u, w (φ, v) for ż; q (φ, r) for θ̇.
        if fresh(1) && z_dot_fresh && self.missed[0].abs() > p.freeze_depth {
            return (Mode::Abort, Reason::Frozen(1));
        }
        if fresh(2) && fresh(5) && fresh_3d(&[1, 5]) && self.missed[1].abs() > p.freeze_pitch {
            return (Mode::Abort, Reason::Frozen(2));
        }
        // The stalest channel decides (the first of equal ages; the 3-D channels 6–11
        // after the vertical plane's).
        let (oldest, age) =
            i.ages
                .iter()
                .chain(ages_3d)
                .enumerate()
                .fold(
                    (0, 0.0_f64),
                    |(j, a), (ch, &b)| if b > a { (ch, b) } else { (j, a) },
                );
        if age > p.stale_abort {
            return (Mode::Abort, Reason::Stale(oldest as u8));
        }
        if age > p.stale_timeout {
            return (Mode::Degraded, Reason::Stale(oldest as u8));
        }
        if saturated_for >= p.saturation_timeout {
            return (Mode::Degraded, Reason::Saturation);
        }
        (Mode::Nominal, Reason::None)
    }
}

/// Whether any command is at (or beyond) its limit.
fn at_limit(c: &Command, l: &CommandLimits) -> bool {
    match (c.actuators, l.actuators) {
        (Some(a), Some((n_max, delta_max))) => a.n.abs() >= n_max || a.delta.abs() >= delta_max,
        _ => c.f_u.abs() >= l.f_u || c.f_q.abs() >= l.f_q,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const LIMITS: CommandLimits = CommandLimits {
        f_u: 2000.0,
        f_q: 2000.0,
        actuators: None,
    };
    const FINS: CommandLimits = CommandLimits {
        f_u: 2000.0,
        f_q: 2000.0,
        actuators: Some((157.0, 0.2618)),
    };
    const LEVEL: State = State {
        x: 0.0,
        z: 10.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };

    fn sup() -> Supervisor {
        Supervisor::new(SupervisorParams::default()).unwrap()
    }

    fn step(s: &mut Supervisor, t: f64, m: &State, ages: [f64; 6], cmd: Command) -> Decision {
        s.step(&Inputs {
            t,
            measurement: m,
            estimate: None,
            ages: &ages,
            command: &cmd,
            limits: &LIMITS,
        })
    }

    const FRESH: [f64; 6] = [0.0; 6];
    const CMD: Command = Command::forces(100.0, -50.0);

    #[test]
    fn nominal_passes_the_command_through() {
        let mut s = sup();
        let d = step(&mut s, 0.0, &LEVEL, FRESH, CMD);
        assert_eq!(
            (d.mode, d.reason, d.command),
            (Mode::Nominal, Reason::None, CMD)
        );
        assert_eq!(s.telemetry().mode, 0.0);
    }

    #[test]
    fn each_envelope_limit_aborts_with_its_reason_and_time() {
        let p = SupervisorParams::default();
        for (m, reason) in [
            (
                State {
                    z: p.depth_max + 0.01,
                    ..LEVEL
                },
                Reason::DepthMax,
            ),
            (
                State {
                    z: p.depth_min - 0.01,
                    ..LEVEL
                },
                Reason::DepthMin,
            ),
            (
                State {
                    theta: -p.pitch_max - 0.01,
                    ..LEVEL
                },
                Reason::Pitch,
            ),
            // Level, sinking at w > depth_rate_max: ż = w.
            (
                State {
                    w: p.depth_rate_max + 0.1,
                    ..LEVEL
                },
                Reason::DepthRate,
            ),
        ] {
            let mut s = sup();
            step(&mut s, 0.0, &LEVEL, FRESH, CMD);
            let d = step(&mut s, 0.5, &m, FRESH, CMD);
            assert_eq!((d.mode, d.reason, d.since), (Mode::Abort, reason, 0.5));
            assert_eq!(d.command, s.abort_command(&LIMITS));
            // Abort is latched: back inside the envelope, still aborting.
            let d = step(&mut s, 1.0, &LEVEL, FRESH, CMD);
            assert_eq!((d.mode, d.reason, d.since), (Mode::Abort, reason, 0.5));
            assert_eq!(s.telemetry().mode_reason, reason.code() as f64);
        }
    }

    #[test]
    fn a_stale_channel_degrades_then_aborts_and_a_fresh_one_recovers() {
        let mut s = sup();
        let mut ages = FRESH;
        ages[3] = 1.5; // u older than stale_timeout = 1 s
        let d = step(&mut s, 2.0, &LEVEL, ages, CMD);
        assert_eq!(
            (d.mode, d.reason, d.since),
            (Mode::Degraded, Reason::Stale(3), 2.0)
        );
        assert_eq!(d.command.f_u, 0.7 * CMD.f_u);
        assert_eq!(d.command.f_q, CMD.f_q);
        let d = step(&mut s, 2.1, &LEVEL, FRESH, CMD);
        assert_eq!(
            (d.mode, d.reason, d.since),
            (Mode::Nominal, Reason::None, 2.1)
        );
        ages[3] = 5.01;
        let d = step(&mut s, 7.0, &LEVEL, ages, CMD);
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::Stale(3)));
        assert_eq!(Reason::Stale(3).name(), "stale_u");
    }

    #[test]
    fn a_stale_depth_is_not_checked_against_the_envelope() {
        let mut s = sup();
        let mut ages = FRESH;
        ages[1] = 2.0;
        let deep = State { z: 100.0, ..LEVEL };
        let d = step(&mut s, 0.0, &deep, ages, CMD);
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Stale(1)));
    }

    #[test]
    fn non_finite_command_or_reading_aborts_at_once() {
        for (m, c) in [
            (LEVEL, Command::forces(f64::NAN, 0.0)),
            (
                State {
                    q: f64::INFINITY,
                    ..LEVEL
                },
                CMD,
            ),
        ] {
            let mut s = sup();
            let d = step(&mut s, 3.0, &m, FRESH, c);
            assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::NonFinite));
            assert!(d.command.f_u.is_finite() && d.command.f_q.is_finite());
        }
        // A non-finite reading of a stale channel is only staleness.
        let mut s = sup();
        let mut ages = FRESH;
        ages[5] = 1.2;
        let d = step(
            &mut s,
            3.0,
            &State {
                q: f64::NAN,
                ..LEVEL
            },
            ages,
            CMD,
        );
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Stale(5)));
    }

    #[test]
    fn sustained_saturation_degrades_a_break_resets_it_and_a_long_degraded_aborts() {
        let p = SupervisorParams::default();
        let sat = Command::forces(2000.0, 0.0);
        let mut s = sup();
        let t = 0.5;
        let mut d = step(&mut s, t, &LEVEL, FRESH, sat);
        assert_eq!(d.mode, Mode::Nominal);
        d = step(&mut s, t + p.saturation_timeout - 0.01, &LEVEL, FRESH, sat);
        assert_eq!(d.mode, Mode::Nominal);
        // One unsaturated sample restarts the clock.
        step(&mut s, t + p.saturation_timeout - 0.005, &LEVEL, FRESH, CMD);
        d = step(&mut s, t + p.saturation_timeout, &LEVEL, FRESH, sat);
        assert_eq!(d.mode, Mode::Nominal);
        let t1 = t + 2.0 * p.saturation_timeout;
        d = step(&mut s, t1, &LEVEL, FRESH, sat);
        assert_eq!(
            (d.mode, d.reason, d.since),
            (Mode::Degraded, Reason::Saturation, t1)
        );
        d = step(&mut s, t1 + p.degraded_timeout - 0.01, &LEVEL, FRESH, sat);
        assert_eq!(d.mode, Mode::Degraded);
        d = step(&mut s, t1 + p.degraded_timeout, &LEVEL, FRESH, sat);
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::Saturation));
    }

    #[test]
    fn fin_saturation_counts_on_a_vehicle_with_actuators() {
        let mut s = sup();
        let c = Command {
            f_u: 0.0,
            f_q: 0.0,
            actuators: Some(ActuatorCommand {
                n: 50.0,
                delta: -0.2618,
            }),
        };
        let run = |s: &mut Supervisor, t: f64| {
            s.step(&Inputs {
                t,
                measurement: &LEVEL,
                estimate: None,
                ages: &FRESH,
                command: &c,
                limits: &FINS,
            })
        };
        run(&mut s, 0.0);
        let d = run(&mut s, 20.0);
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Saturation));
        assert_eq!(d.command.actuators.unwrap().n, 35.0);
    }

    const RUDDER: Rudder = Rudder {
        delta_r: 0.05,
        f_r: 3.0,
        delta_max: 0.2618,
    };

    fn step_3d(s: &mut Supervisor, t: f64, rudder: Rudder) -> (Decision, f64) {
        stale_3d(s, t, rudder, [0.0; 6])
    }

    fn stale_3d(s: &mut Supervisor, t: f64, rudder: Rudder, ages: [f64; 6]) -> (Decision, f64) {
        s.step_3d(
            &Inputs {
                t,
                measurement: &LEVEL,
                estimate: None,
                ages: &FRESH,
                command: &Command {
                    f_u: 10.0,
                    f_q: 1.0,
                    actuators: Some(ActuatorCommand {
                        n: 100.0,
                        delta: 0.01,
                    }),
                },
                limits: &FINS,
            },
            &Inputs3d {
                rudder,
                ages: &ages,
                lateral: Lateral::default(),
            },
        )
    }

    /// One 3-D sample of the state `m` with the lateral part `lateral` and 3-D channel
    /// ages `ages_3d`, a mild command.
    fn rolled(
        s: &mut Supervisor,
        t: f64,
        m: &State,
        lateral: Lateral,
        ages_3d: [f64; 6],
    ) -> Decision {
        let command = Command {
            f_u: 10.0,
            f_q: 1.0,
            actuators: Some(ActuatorCommand {
                n: 100.0,
                delta: 0.01,
            }),
        };
        let i = Inputs {
            t,
            measurement: m,
            estimate: None,
            ages: &FRESH,
            command: &command,
            limits: &FINS,
        };
        let x = Inputs3d {
            rudder: RUDDER,
            ages: &ages_3d,
            lateral,
        };
        s.step_3d(&i, &x).0
    }

    const KNIFE_EDGE: Lateral = Lateral {
        phi: core::f64::consts::FRAC_PI_2,
        v: 0.0,
        r: 0.0,
    };

    #[test]
    fn in_3d_the_depth_rate_is_the_earth_frame_one_rolled_as_the_vehicle_is() {
        let p = SupervisorParams::default();
        // Rolled 90°, heave w points sideways: ż = w cθ cφ = 0, though Eq. (1) says w.
        let sideways = State {
            w: p.depth_rate_max + 0.5,
            ..LEVEL
        };
        let d = rolled(&mut sup(), 0.0, &sideways, KNIFE_EDGE, [0.0; 6]);
        assert_eq!((d.mode, d.reason), (Mode::Nominal, Reason::None));
        let d = step(&mut sup(), 0.0, &sideways, FRESH, CMD);
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::DepthRate));
        // And sway points down: ż = v cθ sφ = v.
        let sway = Lateral {
            v: p.depth_rate_max + 0.5,
            ..KNIFE_EDGE
        };
        let d = rolled(&mut sup(), 0.0, &LEVEL, sway, [0.0; 6]);
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::DepthRate));
        // Level (φ = 0, v = r = 0) the 3-D rate is Eq. (1)'s.
        let level = rolled(&mut sup(), 0.0, &sideways, Lateral::default(), [0.0; 6]);
        assert_eq!((level.mode, level.reason), (Mode::Abort, Reason::DepthRate));
        // A stale roll channel proves nothing: the rate is not judged on it (the
        // staleness itself degrades, by its own name).
        let stale_roll = [0.0, p.stale_timeout + 0.1, 0.0, 0.0, 0.0, 0.0];
        let d = rolled(&mut sup(), 0.0, &LEVEL, sway, stale_roll);
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Stale(7)));
    }

    #[test]
    fn in_3d_a_held_pitch_reading_is_judged_by_the_pitch_rate_not_q() {
        let p = SupervisorParams::default();
        // Rolled 90° and pitching in body axes (q) the vehicle's θ does not move
        // (θ̇ = q cφ − r sφ = 0): a pitch reading that stands still is right, for
        // longer than |∫q dt| = freeze_pitch would allow.
        let pitching = State { q: 0.1, ..LEVEL };
        let span = 3.0 * p.freeze_pitch / pitching.q;
        let (mut three_d, mut vertical) = (sup(), sup());
        let (mut d3, mut dv) = (None, None);
        for k in 0..=30 {
            let t = span * k as f64 / 30.0;
            d3 = Some(rolled(&mut three_d, t, &pitching, KNIFE_EDGE, [0.0; 6]));
            dv = Some(step(&mut vertical, t, &pitching, FRESH, CMD));
        }
        assert_eq!(d3.unwrap().mode, Mode::Nominal);
        assert_eq!(
            (dv.unwrap().mode, dv.unwrap().reason),
            (Mode::Abort, Reason::Frozen(2))
        );
        // The yaw rate does move θ when rolled: θ̇ = −r sφ.
        let turning = Lateral {
            r: -0.1,
            ..KNIFE_EDGE
        };
        let mut s = sup();
        let mut d = None;
        for k in 0..=30 {
            d = Some(rolled(
                &mut s,
                span * k as f64 / 30.0,
                &LEVEL,
                turning,
                [0.0; 6],
            ));
        }
        assert_eq!(
            (d.unwrap().mode, d.unwrap().reason),
            (Mode::Abort, Reason::Frozen(2))
        );
    }

    #[test]
    fn a_stale_3d_channel_degrades_then_aborts_with_its_name() {
        let p = SupervisorParams::default();
        let mut s = sup();
        // ψ (3-D channel 2, reason Stale(8)) silent; y fresh.
        let (d, _) = stale_3d(
            &mut s,
            0.0,
            RUDDER,
            [0.0, 0.0, p.stale_timeout + 0.1, 0.0, 0.0, 0.0],
        );
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Stale(8)));
        assert_eq!((d.reason.name(), d.reason.code()), ("stale_psi", 32));
        assert_eq!(Reason::from_code(32), Some(Reason::Stale(8)));
        assert_eq!(s.telemetry().stale_age, p.stale_timeout + 0.1);
        let (d, delta_r) = stale_3d(&mut s, 1.0, RUDDER, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            (d.mode, delta_r),
            (Mode::Nominal, RUDDER.delta_r),
            "fresh again"
        );
        let (d, delta_r) = stale_3d(
            &mut s,
            2.0,
            RUDDER,
            [0.0, 0.0, 0.0, p.stale_abort + 0.1, 0.0, 0.0],
        );
        assert_eq!(
            (d.mode, d.reason, delta_r),
            (Mode::Abort, Reason::Stale(9), 0.0)
        );
        assert_eq!(d.reason.name(), "stale_v");
        for code in 30..=35 {
            assert_eq!(Reason::from_code(code).unwrap().code(), code);
        }
        // A stale vertical channel still names itself, the stalest first.
        let mut s = sup();
        let (d, _) = stale_3d(&mut s, 0.0, RUDDER, [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]);
        assert_eq!(d.reason, Reason::Stale(8));
    }

    #[test]
    fn the_rudder_passes_through_until_the_abort_centres_it() {
        let mut s = sup();
        let (d, delta_r) = step_3d(&mut s, 0.0, RUDDER);
        assert_eq!((d.mode, delta_r), (Mode::Nominal, 0.05));
        // A non-finite yaw torque or rudder angle aborts at once, the rudder centred.
        for bad in [
            Rudder {
                f_r: f64::NAN,
                ..RUDDER
            },
            Rudder {
                delta_r: f64::INFINITY,
                ..RUDDER
            },
        ] {
            let mut s = sup();
            step_3d(&mut s, 0.0, RUDDER);
            let (d, delta_r) = step_3d(&mut s, 0.1, bad);
            assert_eq!(
                (d.mode, d.reason, delta_r),
                (Mode::Abort, Reason::NonFinite, 0.0)
            );
            assert_eq!(d.command, s.abort_command(&FINS));
            // Latched: a good rudder command later stays centred.
            let (d, delta_r) = step_3d(&mut s, 0.2, RUDDER);
            assert_eq!((d.mode, delta_r), (Mode::Abort, 0.0));
        }
    }

    #[test]
    fn a_rudder_at_its_limit_counts_as_saturated_and_degraded_keeps_it() {
        let p = SupervisorParams::default();
        let mut s = sup();
        let hard = Rudder {
            delta_r: -0.2618,
            ..RUDDER
        };
        let (d, _) = step_3d(&mut s, 0.0, hard);
        assert_eq!(d.mode, Mode::Nominal);
        let (d, delta_r) = step_3d(&mut s, p.saturation_timeout - 0.1, hard);
        assert_eq!((d.mode, delta_r), (Mode::Nominal, -0.2618));
        assert!((s.telemetry().saturated_for - (p.saturation_timeout - 0.1)).abs() < 1e-12);
        let (d, delta_r) = step_3d(&mut s, p.saturation_timeout, hard);
        assert_eq!((d.mode, d.reason), (Mode::Degraded, Reason::Saturation));
        assert_eq!(delta_r, -0.2618, "degraded steers as the controller asks");
        assert_eq!(
            d.command.actuators.unwrap().n,
            70.0,
            "thrust x degraded_thrust"
        );
        // Off the limit: nominal again; the plain step never sees the rudder.
        let (d, _) = step_3d(&mut s, p.saturation_timeout + 0.1, RUDDER);
        assert_eq!(d.mode, Mode::Nominal);
    }

    #[test]
    fn the_estimate_replaces_the_measurement() {
        let mut s = sup();
        let deep = State { z: 70.0, ..LEVEL };
        let d = s.step(&Inputs {
            t: 0.0,
            measurement: &deep,
            estimate: Some(&LEVEL),
            ages: &FRESH,
            command: &CMD,
            limits: &LIMITS,
        });
        assert_eq!(d.mode, Mode::Nominal);
    }

    #[test]
    fn a_stuck_pitch_reading_under_a_pitch_rate_aborts() {
        let p = SupervisorParams::default();
        let mut s = sup();
        // θ reads 0.1 rad throughout while q says 0.05 rad/s: after 0.2 / 0.05 = 4 s.
        let m = State {
            theta: 0.1,
            q: 0.05,
            ..LEVEL
        };
        let mut t = 0.0;
        while t < 3.9 {
            assert_eq!(step(&mut s, t, &m, FRESH, CMD).mode, Mode::Nominal, "{t}");
            t += 0.01;
        }
        let mut d = step(&mut s, t, &m, FRESH, CMD);
        while d.mode == Mode::Nominal {
            t += 0.01;
            d = step(&mut s, t, &m, FRESH, CMD);
        }
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::Frozen(2)));
        assert!((t - p.freeze_pitch / 0.05).abs() < 0.02, "{t}");
        // A reading that moves as q says never trips it (to 0.75 rad, inside pitch_max).
        let mut s = sup();
        for k in 0..1500 {
            let t = k as f64 * 0.01;
            let m = State {
                theta: 0.05 * t,
                q: 0.05,
                u: 0.0, // hovering: the constant depth reading is right (ż = 0)
                ..LEVEL
            };
            assert_eq!(step(&mut s, t, &m, FRESH, CMD).mode, Mode::Nominal);
        }
    }

    #[test]
    fn a_stuck_depth_reading_of_a_sinking_vehicle_aborts() {
        let mut s = sup();
        // Level, sinking at w = 0.5 m/s, depth stuck at 10 m: 1 m missed after 2 s.
        let m = State { w: 0.5, ..LEVEL };
        let mut t = 0.0;
        let mut d = step(&mut s, t, &m, FRESH, CMD);
        while d.mode == Mode::Nominal && t < 10.0 {
            t += 0.1;
            d = step(&mut s, t, &m, FRESH, CMD);
        }
        assert_eq!((d.mode, d.reason), (Mode::Abort, Reason::Frozen(1)));
        assert!((t - 2.0).abs() < 0.15, "{t}");
    }

    #[test]
    fn reason_codes_round_trip() {
        for code in 0..=20u8 {
            if let Some(r) = Reason::from_code(code) {
                assert_eq!(r.code(), code);
            }
        }
        assert_eq!(Reason::from_code(7), None);
        assert_eq!(Reason::from_code(15), Some(Reason::Stale(5)));
    }

    #[test]
    fn params_name_the_offending_key() {
        let bad = |f: fn(&mut SupervisorParams)| {
            let mut p = SupervisorParams::default();
            f(&mut p);
            Supervisor::new(p).unwrap_err().key
        };
        assert_eq!(bad(|p| p.depth_max = 0.2), "supervisor.depth_max");
        assert_eq!(bad(|p| p.depth_min = -1.0), "supervisor.depth_min");
        assert_eq!(bad(|p| p.pitch_max = 4.0), "supervisor.pitch_max");
        assert_eq!(bad(|p| p.depth_rate_max = 0.0), "supervisor.depth_rate_max");
        assert_eq!(bad(|p| p.stale_abort = 0.5), "supervisor.stale_abort");
        assert_eq!(
            bad(|p| p.stale_timeout = f64::NAN),
            "supervisor.stale_timeout"
        );
        assert_eq!(
            bad(|p| p.saturation_timeout = -1.0),
            "supervisor.saturation_timeout"
        );
        assert_eq!(bad(|p| p.freeze_depth = 0.0), "supervisor.freeze_depth");
        assert_eq!(bad(|p| p.freeze_pitch = -0.1), "supervisor.freeze_pitch");
        assert_eq!(
            bad(|p| p.degraded_timeout = 0.0),
            "supervisor.degraded_timeout"
        );
        assert_eq!(
            bad(|p| p.degraded_thrust = 1.5),
            "supervisor.degraded_thrust"
        );
        assert_eq!(bad(|p| p.abort.reverse = 2.0), "supervisor.abort.reverse");
        assert_eq!(bad(|p| p.abort.fin = -1.5), "supervisor.abort.fin");
    }

    fn state() -> impl Strategy<Value = State> {
        (
            -10.0f64..10.0,
            -5.0f64..80.0,
            -1.5f64..1.5,
            -3.0f64..3.0,
            -2.0f64..2.0,
            -1.0f64..1.0,
        )
            .prop_map(|(x, z, theta, u, w, q)| State {
                x,
                z,
                theta,
                u,
                w,
                q,
            })
    }

    fn command() -> impl Strategy<Value = Command> {
        prop_oneof![
            (-2500.0f64..2500.0, -2500.0f64..2500.0).prop_map(|(a, b)| Command::forces(a, b)),
            Just(Command::forces(f64::NAN, 0.0)),
        ]
    }

    fn sample() -> impl Strategy<Value = (State, [f64; 6], Command)> {
        (state(), proptest::array::uniform6(0.0f64..8.0), command())
    }

    proptest! {
        /// Decisions are a pure function of the inputs so far: two supervisors fed the
        /// same samples agree bit for bit, a reset one repeats itself, and every abort
        /// command is within the limits.
        #[test]
        fn decisions_are_a_pure_function_of_the_inputs(
            samples in proptest::collection::vec(sample(), 1..60),
            fins in any::<bool>(),
        ) {
            let limits = if fins { FINS } else { LIMITS };
            let mut a = sup();
            let mut b = sup();
            let mut first = [Decision::default(); 60];
            for pass in 0..2 {
                for (k, (m, ages, c)) in samples.iter().enumerate() {
                    let i = Inputs {
                        t: k as f64 * 0.5,
                        measurement: m,
                        estimate: None,
                        ages,
                        command: c,
                        limits: &limits,
                    };
                    let d = a.step(&i);
                    // Bitwise equality (NaN-safe) against the twin and the first pass.
                    let bits = |d: &Decision| (d.mode, d.reason, d.since.to_bits(),
                        d.command.f_u.to_bits(), d.command.f_q.to_bits(),
                        d.command.actuators.map(|a| (a.n.to_bits(), a.delta.to_bits())));
                    if pass == 0 {
                        let e = b.step(&i);
                        prop_assert_eq!(bits(&d), bits(&e));
                        first[k] = d;
                    } else {
                        prop_assert_eq!(bits(&d), bits(&first[k]));
                    }
                    if d.mode == Mode::Abort {
                        prop_assert!(d.command.f_u.abs() <= limits.f_u);
                        prop_assert!(d.command.f_q.abs() <= limits.f_q);
                        if let (Some(a), Some((n, delta))) = (d.command.actuators, limits.actuators) {
                            prop_assert!(a.n.abs() <= n && a.delta.abs() <= delta);
                        }
                    }
                }
                a.reset();
            }
        }

        /// In 3-D too (SPEC §17): with the rudder in the inputs, two supervisors agree
        /// bit for bit, a reset one repeats itself, and an abort centres the rudder
        /// within the limits.
        #[test]
        fn decisions_with_a_rudder_are_a_pure_function_of_the_inputs(
            samples in proptest::collection::vec(
                (sample(), prop_oneof![-0.3f64..0.3, Just(f64::NAN)], -30.0f64..30.0,
                 proptest::array::uniform6(0.0f64..8.0)),
                1..60,
            ),
        ) {
            let mut a = sup();
            let mut b = sup();
            let mut first = [(Decision::default(), 0.0); 60];
            for pass in 0..2 {
                for (k, ((m, ages, c), delta_r, f_r, ages_3d)) in samples.iter().enumerate() {
                    let c = Command {
                        actuators: Some(ActuatorCommand { n: c.f_u / 16.0, delta: c.f_q / 1e4 }),
                        ..*c
                    };
                    let i = Inputs {
                        t: k as f64 * 0.5,
                        measurement: m,
                        estimate: None,
                        ages,
                        command: &c,
                        limits: &FINS,
                    };
                    let r = Rudder { delta_r: *delta_r, f_r: *f_r, delta_max: 0.2618 };
                    let x = Inputs3d { rudder: r, ages: ages_3d, lateral: Lateral::default() };
                    let d = a.step_3d(&i, &x);
                    let bits = |(d, r): &(Decision, f64)| (d.mode, d.reason, d.since.to_bits(),
                        d.command.f_u.to_bits(), d.command.f_q.to_bits(),
                        d.command.actuators.map(|a| (a.n.to_bits(), a.delta.to_bits())),
                        r.to_bits());
                    if pass == 0 {
                        let e = b.step_3d(&i, &x);
                        prop_assert_eq!(bits(&d), bits(&e));
                        first[k] = d;
                    } else {
                        prop_assert_eq!(bits(&d), bits(&first[k]));
                    }
                    if d.0.mode == Mode::Abort {
                        prop_assert_eq!(d.1, 0.0);
                        let act = d.0.command.actuators.unwrap();
                        prop_assert!(act.n.abs() <= 157.0 && act.delta.abs() <= 0.2618);
                    } else {
                        prop_assert_eq!(d.1.to_bits(), delta_r.to_bits());
                    }
                }
                a.reset();
            }
        }
    }
}
