//! The sampling frame every controller shares (SPEC §5) and the [`Law`] each supplies.
//!
//! At sample k the frame
//! 1. refuses a non-finite measurement ([`Rejected::NonFinite`], state untouched);
//! 2. evaluates the path at ω_k and the guidance: Serret–Frenet errors (Eq. 3), ṡ (Eq. 9),
//!    v_LOS and its analytic rate (Eq. 8);
//! 3. asks the law for its commands ([`Law::command`], which also initialises the law's
//!    state on the first sample);
//! 4. saturates them (and, on a vehicle with actuators, allocates them);
//! 5. lets the law advance its state with the applied inputs ([`Law::advance`]), then
//!    advances the virtual target ω by forward Euler with ṡ_k, and records the telemetry;
//! 6. unless a command, a guidance output or a state it made is non-finite: then the law
//!    and the guidance are put back as they were and the sample is refused
//!    ([`Rejected::Unusable`], see [`super::rejected`]).
//!
//! A new controller is one file: its parameters and a [`Law`].

use super::{Command, CommonParams, Controller, ObserverTelemetry, Rejected, Telemetry};
use crate::error::ParamError;
use crate::guidance::{Guidance, GuidanceState};
use crate::model::Dynamics;
use crate::path::Path;
use crate::state::ActuatorCommand;
use crate::state::{BodyState, Measurement};

/// Everything a law sees at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The measurement at t_k.
    pub m: Measurement,
    /// Its body part (θ, u, w, q).
    pub body: BodyState,
    /// Errors, ṡ, v_LOS, v̇_LOS and ṽ_e = v_e − v_LOS at ω_k.
    pub g: GuidanceState,
}

/// What a law commands at one sample, before saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    /// Commanded surge force F_u, N.
    pub f_u: f64,
    /// Commanded pitch torque F_q, N·m.
    pub f_q: f64,
    /// Desired pitch rate q_d, rad/s (telemetry; NaN for laws without one).
    pub q_d: f64,
    /// Observer and differentiator signals, for laws that have them.
    pub observer: Option<ObserverTelemetry>,
    /// Actuator commands given directly instead of forces (an open-loop schedule on a
    /// vehicle with actuators); the forces are then what they produce.
    pub actuators: Option<ActuatorCommand>,
}

impl Demand {
    /// A force and torque demand with a desired pitch rate and nothing else.
    #[inline]
    pub const fn forces(f_u: f64, f_q: f64, q_d: f64) -> Self {
        Self {
            f_u,
            f_q,
            q_d,
            observer: None,
            actuators: None,
        }
    }
}

/// A control law: the only part of a controller that is not the shared frame.
///
/// The frame calls [`Law::command`] then, with the saturated inputs, [`Law::advance`],
/// exactly once each per finite sample. A law is `Copy`: the frame keeps its state from
/// before the sample to put back if the sample is refused.
pub trait Law: Sized + Copy {
    /// The controller's parameters (containing the [`CommonParams`]).
    type Params;
    /// Machine name (`eso-ntd-backstepping`, …), used in files and on the command line.
    const NAME: &'static str;
    /// Whether [`Demand::observer`] is filled.
    const HAS_OBSERVER: bool;

    /// The shared parameters inside `params`.
    fn common(params: &Self::Params) -> &CommonParams;

    /// Validates the law's own parameters (the frame validates the common ones) and
    /// makes its initial state.
    fn new(params: &Self::Params) -> Result<Self, ParamError>;

    /// SPEC §5 steps 2–4: the commands for sample `s` from the current state;
    /// initialises the state on the first sample. `model` is the nominal model prepared
    /// for evaluation, `path` the path being followed.
    fn command<P: Path>(
        &mut self,
        params: &Self::Params,
        model: &Dynamics,
        s: &Sample,
        path: &P,
    ) -> Demand;

    /// SPEC §5 step 5: advances the state with `demand` and the `applied` inputs.
    fn advance(
        &mut self,
        params: &Self::Params,
        model: &Dynamics,
        s: &Sample,
        demand: &Demand,
        applied: &Command,
    );

    /// The first of the law's state variables (after [`Law::advance`]) that is not
    /// finite, named by the signal it carries (`d_u_hat`, `q_c`, `i_z`, …), as
    /// [`Rejected::Unusable`]; `None` when all are ([`Rejected::first_unusable`]).
    fn unusable_state(&self) -> Option<Rejected>;

    /// Forgets all state.
    fn reset(&mut self);
}

/// A path-following controller: the shared sampling frame around the law `L`, over any
/// [`Path`] `P`.
#[derive(Debug, Clone)]
pub struct PathFollower<L: Law, P> {
    params: L::Params,
    /// The nominal model, `common.vehicle.dynamics()`.
    model: Dynamics,
    path: P,
    guidance: Guidance,
    law: L,
    telemetry: Telemetry,
}

impl<L: Law, P: Path> PathFollower<L, P> {
    /// Validates `params` (every error names its configuration key) and starts the
    /// virtual target at ω = `omega0`.
    pub fn new(params: L::Params, path: P, omega0: f64) -> Result<Self, ParamError> {
        let common = L::common(&params);
        common.validate()?;
        Ok(Self {
            model: common.vehicle.dynamics(),
            guidance: common.guidance(omega0)?,
            law: L::new(&params)?,
            params,
            path,
            telemetry: Telemetry::default(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &L::Params {
        &self.params
    }

    /// The path being followed.
    pub fn path(&self) -> &P {
        &self.path
    }
}

/// The signals of one sample the frame checks, in the order of [`unusable`]'s values.
const SIGNALS: [&str; 16] = [
    "x_e",
    "z_e",
    "v_e",
    "v_los",
    "F_u_cmd",
    "F_q_cmd",
    "F_u",
    "F_q",
    "n_cmd",
    "delta_cmd",
    "d_u_hat",
    "d_w_hat",
    "d_q_hat",
    "d_v_hat",
    "omega",
    GUIDANCE_STATE,
];

/// [`SIGNALS`]' name of the guidance state, replaced by the law's own (`z_int`,
/// `alpha_hat`) in a rejection.
const GUIDANCE_STATE: &str = "guidance state";

/// The first signal of this sample that is not finite: the errors and the LOS angle,
/// the commands before and after saturation (and the actuator commands), the observer
/// outputs, and the guidance state after its advance (ω_{k+1}, the ILOS/ALOS state).
/// Each other signal of the telemetry is either made from these (x_F, z_F are the path
/// at ω_k, checked finite a sample before, and a non-finite one makes x_e, z_e so) or is
/// a law's state, which [`Law::unusable_state`] checks (q_c, q̇_c, and q_d, which every
/// law that has one keeps).
#[inline(always)]
fn unusable(
    s: &Sample,
    d: &Demand,
    applied: &Command,
    next: &Guidance,
    state_name: Option<&'static str>,
) -> Option<Rejected> {
    let e = &s.g.errors;
    let a = applied.actuators.unwrap_or_default();
    let o = d.observer.unwrap_or_default();
    let values = [
        e.x_e,
        e.z_e,
        e.v_e,
        s.g.v_los,
        d.f_u,
        d.f_q,
        applied.f_u,
        applied.f_q,
        a.n,
        a.delta,
        o.d_u_hat,
        o.d_w_hat,
        o.d_q_hat,
        o.d_v_hat,
        next.target.omega,
        next.state(),
    ];
    Rejected::first_unusable(&SIGNALS, &values).map(|r| match (r, state_name) {
        (
            Rejected::Unusable {
                signal: GUIDANCE_STATE,
                value,
            },
            Some(name),
        ) => Rejected::Unusable {
            signal: name,
            value,
        },
        _ => r,
    })
}

impl<L: Law, P: Path> Controller for PathFollower<L, P> {
    #[inline]
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected> {
        if let Some(r) = Rejected::non_finite(m) {
            return Err(r);
        }
        let c = L::common(&self.params);
        // What a refusal puts back: the law's state, ω and the guidance law's state
        // (the rest of the guidance is its parameters).
        let law_before = self.law;
        let guidance_before = self.guidance.snapshot();
        let s = Sample {
            m: *m,
            body: m.body(),
            g: self.guidance.evaluate(&self.path, m),
        };
        let demand = self.law.command(&self.params, &self.model, &s, &self.path);
        let applied = c.actuate(&demand, m.u);
        self.law
            .advance(&self.params, &self.model, &s, &demand, &applied);
        let omega = self.guidance.target.omega;
        let guidance_state = c.guidance.state_name().map(|_| self.guidance.state());
        self.guidance.advance(&s.g, c.sample_time);
        if let Some(r) = unusable(
            &s,
            &demand,
            &applied,
            &self.guidance,
            c.guidance.state_name(),
        )
        .or_else(|| self.law.unusable_state())
        {
            self.law = law_before;
            self.guidance.restore(guidance_before);
            return Err(r);
        }
        let e = s.g.errors;
        self.telemetry = Telemetry {
            x_f: s.g.geometry.x_f,
            z_f: s.g.geometry.z_f,
            x_e: e.x_e,
            z_e: e.z_e,
            v_e: e.v_e,
            v_los: s.g.v_los,
            // Actuator commands given directly have no force command but what they produce.
            f_u_cmd: if demand.actuators.is_some() {
                applied.f_u
            } else {
                demand.f_u
            },
            f_q_cmd: if demand.actuators.is_some() {
                applied.f_q
            } else {
                demand.f_q
            },
            f_u: applied.f_u,
            f_q: applied.f_q,
            q_d: demand.q_d,
            omega,
            observer: demand.observer,
            guidance_state,
        };
        Ok(applied)
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn reset(&mut self, omega0: f64) {
        self.guidance.reset(omega0);
        self.law.reset();
        self.telemetry = Telemetry::default();
    }

    fn name(&self) -> &'static str {
        L::NAME
    }

    fn has_observer(&self) -> bool {
        L::HAS_OBSERVER
    }

    fn guidance_state_name(&self) -> Option<&'static str> {
        L::common(&self.params).guidance.state_name()
    }
}
