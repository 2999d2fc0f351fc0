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
//! A new controller is one file: its parameters, its signals and a [`Law`].

use super::common::{CommonParams, Gains};
use super::hold::{DepthHold, Followed};
use super::interface::{Controller, Signals as DeclaredSignals};
use super::rejected::Rejected;
use super::telemetry::Telemetry;
use crate::error::{ParamError, Violation};
use crate::guidance::{Guidance, GuidanceState};
use crate::key::key;
use crate::model::Dynamics;
use crate::path::Path;
use crate::signal::{NoSignals, Signals};
use crate::state::{ActuatorCommand, Command};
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

/// What a law commands at one sample, before saturation, with its own signals `S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand<S = NoSignals> {
    /// Commanded surge force F_u, N.
    pub f_u: f64,
    /// Commanded pitch torque F_q, N·m.
    pub f_q: f64,
    /// Desired pitch rate q_d, rad/s (telemetry; NaN for laws without one).
    pub q_d: f64,
    /// The law's own signals at this sample ([`Law::Signals`]).
    pub signals: S,
    /// Actuator commands given directly instead of forces (an open-loop schedule on a
    /// vehicle with actuators); the forces are then what they produce.
    pub actuators: Option<ActuatorCommand>,
}

impl<S: Default> Demand<S> {
    /// A force and torque demand with a desired pitch rate and default signals.
    #[inline]
    pub fn forces(f_u: f64, f_q: f64, q_d: f64) -> Self {
        Self {
            f_u,
            f_q,
            q_d,
            signals: S::default(),
            actuators: None,
        }
    }
}

/// The inputs `d` produces at surge speed `u` under `c`: the limited forces, and on a
/// vehicle with actuators the allocation (or `d`'s own actuator commands) mapped back.
#[inline(always)]
fn actuate<S>(c: &CommonParams, d: &Demand<S>, u: f64) -> Command {
    match (&c.allocation, d.actuators) {
        (Some(a), Some(direct)) => a.direct(direct, u),
        (Some(a), None) => {
            let (f_u, f_q) = c.limits.apply(d.f_u, d.f_q);
            a.allocate(f_u, f_q, u)
        }
        (None, _) => {
            let (f_u, f_q) = c.limits.apply(d.f_u, d.f_q);
            Command::forces(f_u, f_q)
        }
    }
}

/// A control law: the only part of a controller that is not the shared frame.
///
/// The frame calls [`Law::command`] then, with the saturated inputs, [`Law::advance`],
/// exactly once each per usable sample. A law is `Copy`, and keeps what a sample changes
/// ([`Law::save`]) for the frame to put back if it refuses the sample.
pub trait Law: Sized + Copy {
    /// The controller's parameters (containing the [`CommonParams`]).
    type Params;
    /// The parameter groups the law reads besides the [`CommonParams`], as a tuple of
    /// their types (`(EsoParams, NtdParams)` for Controller 1, `()` for none): what a
    /// scenario file must hold for this law, and so which of its keys the law reads.
    type Groups;
    /// The signals the law reports each sample beyond the frame's [`Telemetry`].
    type Signals: Signals;
    /// The law's state variables ([`Law::state`]), declared with [`crate::signals!`].
    type State: Signals;
    /// Machine name (`eso-ntd-backstepping`, …), used in files and on the command line.
    const NAME: &'static str;
    /// Which of the shared [`Gains`] the law's commands depend on.
    const GAINS: Gains<bool>;
    /// Whether the law's commands depend on the guidance law (v_LOS and its rate); a law
    /// that tracks the path another way (`pid-depth`) does not read `controller.guidance`.
    const GUIDED: bool = true;
    /// Whether the law follows the path (false for an open-loop schedule).
    const CLOSED_LOOP: bool = true;
    /// The law's number in the paper (Controller 1, 2 or 3), if it is one of its three.
    const PAPER_NUMBER: Option<u8> = None;

    /// The law's parameters from the shared ones and its groups.
    fn params(common: CommonParams, groups: Self::Groups) -> Self::Params;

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
    ) -> Demand<Self::Signals>;

    /// SPEC §5 step 5: advances the state with `demand` and the `applied` inputs.
    fn advance(
        &mut self,
        params: &Self::Params,
        model: &Dynamics,
        s: &Sample,
        demand: &Demand<Self::Signals>,
        applied: &Command,
    );

    /// What a sample changes of the law (the initialisation in [`Law::command`], the
    /// advance), which the frame keeps to put back when it refuses the sample: the law
    /// itself (`Self`) for a small one, only its changing variables for a large one
    /// (Controller 1), so that keeping it costs a few moves, not a copy of the law.
    type Saved: Copy;

    /// What [`Law::restore`] needs to undo one sample.
    fn save(&self) -> Self::Saved;

    /// Puts the law back as it was when [`Law::save`] made `saved`.
    fn restore(&mut self, saved: Self::Saved);

    /// The law's state variables as they are (after [`Law::advance`]: what the next
    /// sample starts from), named by the signal each carries (`d_u_hat`, `q_c`, `i_z`,
    /// …): the frame refuses a sample that makes one non-finite.
    fn state(&self) -> Self::State;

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
    /// The law's signals at the last step.
    signals: L::Signals,
    /// The guidance law's state at the last step (ILOS z_i m, ALOS α̂ rad; 0 for LOS).
    guidance_state: f64,
    /// The depth hold in force, if any ([`PathFollower::hold_depth`]).
    hold: Option<DepthHold>,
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
            signals: L::Signals::default(),
            guidance_state: 0.0,
            hold: None,
        })
    }

    /// Changes the parameters of the running controller (issue 26: an FMU's tunable
    /// parameters); the new values act from the next [`Controller::step`] on.
    ///
    /// `params` is validated exactly as [`PathFollower::new`] validates it; a refused
    /// value (the error names its key) changes nothing. The law and the guidance are
    /// rebuilt from `params` (so coefficients made from a gain, such as an ESO's ω·T,
    /// follow it) and then given back every state variable they carry: the law's
    /// [`Law::save`] (Controller 1's ESO states p_i and NTD q_c, q̇_c; the baselines'
    /// previous q_d, F_u and σ's; pid-depth's z_d and integrators), the virtual
    /// target's ω and the ILOS/ALOS state, the telemetry and signals of the last
    /// sample. Nothing is re-initialised: a law that has started does not start again.
    /// So a reduced-order ESO keeps its p, and its next estimate d̂ = p + ω y uses the
    /// new ω; an integrator keeps its integral and the new gain multiplies it.
    ///
    /// Structural parameters are refused, as they would change what the state means:
    /// the sample time (`sample_time`) and the guidance law's kind
    /// (`controller.guidance.kind`). Which other keys a front end lets change is its
    /// choice ([`crate::param::Key::tunable`]). Allocates nothing.
    pub fn retune(&mut self, params: L::Params) -> Result<(), ParamError> {
        let (old, new) = (L::common(&self.params), L::common(&params));
        if new.sample_time.to_bits() != old.sample_time.to_bits() {
            return Err(ParamError::new(
                key!(new.sample_time),
                new.sample_time,
                Violation::Other("cannot change in a running controller"),
            ));
        }
        if new.guidance.kind != old.guidance.kind {
            return Err(ParamError::new(
                key!("controller.guidance", new.guidance.kind),
                f64::NAN,
                Violation::Structure("cannot change in a running controller"),
            ));
        }
        new.validate()?;
        let mut guidance = new.guidance(self.guidance.target.omega)?;
        let mut law = L::new(&params)?;
        guidance.restore(self.guidance.snapshot());
        law.restore(self.law.save());
        self.model = new.vehicle.dynamics();
        self.guidance = guidance;
        self.law = law;
        self.params = params;
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &L::Params {
        &self.params
    }

    /// The path being followed.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// From the next sample, holds depth `depth` m on the level line through the
    /// virtual target's x_F instead of following the path (SPEC §16's degraded mode, see
    /// [`super::hold`]); `None` follows the path again from the virtual target's ω. A hold
    /// already in force keeps its line (asking again does not move it).
    pub fn hold_depth(&mut self, depth: Option<f64>) {
        self.hold = match (depth, self.hold) {
            (None, _) => None,
            (Some(_), Some(held)) => Some(held),
            (Some(depth), None) => {
                let omega0 = self.guidance.target.omega;
                Some(DepthHold {
                    depth,
                    x0: self.path.point(omega0).x,
                    omega0,
                })
            }
        };
    }

    /// The depth hold in force, if any.
    pub fn held(&self) -> Option<DepthHold> {
        self.hold
    }

    /// The guidance and virtual target as the next [`Controller::step`] will find them
    /// (its ω is ω_{k+1} after step k): [`Guidance::evaluate`] on a measurement gives the
    /// errors that step will compute, for a caller that must see them first.
    pub fn guidance(&self) -> &Guidance {
        &self.guidance
    }

    /// The law, to change the inputs of a law driven from outside between samples (the
    /// simulator's `external` laws hold the command they are given).
    pub fn law_mut(&mut self) -> &mut L {
        &mut self.law
    }
}

/// The sum of every signal of this sample the frame checks: finite only if each is
/// (see [`crate::signal::all_finite`]), at one add per value. They are the errors and
/// the LOS angle, the commands before saturation (and, on a vehicle with actuators, the
/// allocation's outputs; without, the applied forces are the finite limits applied to
/// finite commands),
/// the law's declared signals ([`Law::Signals`]: Controller 1's estimates), the guidance
/// state after its advance (ω_{k+1}, the ILOS/ALOS state) and the law's state after its
/// advance ([`Law::state`]). Each other signal of the telemetry is made from these (x_F,
/// z_F are the path at ω_k, checked finite a sample before, and a non-finite one makes
/// x_e, z_e so) or is q_d, which every law that has one keeps in its state.
#[inline(always)]
fn checked_sum<L: Law>(
    s: &Sample,
    d: &Demand<L::Signals>,
    applied: &Command,
    next: &Guidance,
    state: &L::State,
) -> f64 {
    let e = &s.g.errors;
    // Without actuators the applied forces are the limits applied to the (checked)
    // commands, finite when those are; with them the allocation's outputs are checked.
    let actuated = match applied.actuators {
        None => 0.0,
        Some(a) => applied.f_u + applied.f_q + a.n + a.delta,
    };
    // One chain, left to right: paired terms would be vectorised into shuffles that
    // cost more than the adds.
    e.x_e
        + e.z_e
        + e.v_e
        + s.g.v_los
        + d.f_u
        + d.f_q
        + actuated
        + next.target.omega
        + next.state()
        + d.signals.sum()
        + state.sum()
}

/// The frame's checked values of [`checked_sum`], named for a refusal.
const SIGNALS: [&str; 12] = [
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
    "omega",
    GUIDANCE_STATE,
];

/// [`SIGNALS`]' name of the guidance state, replaced by the law's own (`z_int`,
/// `alpha_hat`) in a rejection.
const GUIDANCE_STATE: &str = "guidance state";

/// The cold path of a non-finite [`checked_sum`]: the first of its values that is not
/// finite (the frame's, then the law's signals, then the law's state), or `None` when
/// all are (finite values whose sum overflowed).
#[cold]
#[inline(never)]
fn unusable<L: Law>(
    values: [f64; 12],
    signals: L::Signals,
    state: L::State,
    next: &Guidance,
) -> Option<Rejected> {
    let state_name = next.signals().first().map(|s| s.name);
    let frame = Rejected::first_unusable(&SIGNALS, &values).map(|r| match (r, state_name) {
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
    });
    let named = |(signal, value): (&'static crate::signal::Signal, f64)| Rejected::Unusable {
        signal: signal.name,
        value,
    };
    frame
        .or_else(|| signals.first_non_finite().map(named))
        .or_else(|| state.first_non_finite().map(named))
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
        let law_before = self.law.save();
        let guidance_before = self.guidance.snapshot();
        let path = Followed {
            path: &self.path,
            hold: self.hold,
        };
        let s = Sample {
            m: *m,
            body: m.body(),
            g: self.guidance.evaluate(&path, m),
        };
        let demand = self.law.command(&self.params, &self.model, &s, &path);
        let applied = actuate(c, &demand, m.u);
        self.law
            .advance(&self.params, &self.model, &s, &demand, &applied);
        let omega = self.guidance.target.omega;
        let guidance_state = self.guidance.state();
        self.guidance.advance(&s.g, c.sample_time);
        let state = self.law.state();
        if !checked_sum::<L>(&s, &demand, &applied, &self.guidance, &state).is_finite() {
            // By value: passing the sample's structs by address would make the hot path
            // keep them in memory for this call.
            let (e, a) = (&s.g.errors, applied.actuators.unwrap_or_default());
            let values = [
                e.x_e,
                e.z_e,
                e.v_e,
                s.g.v_los,
                demand.f_u,
                demand.f_q,
                applied.f_u,
                applied.f_q,
                a.n,
                a.delta,
                self.guidance.target.omega,
                self.guidance.state(),
            ];
            if let Some(r) = unusable::<L>(values, demand.signals, state, &self.guidance) {
                self.law.restore(law_before);
                self.guidance.restore(guidance_before);
                return Err(r);
            }
        }
        self.guidance_state = guidance_state;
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
        };
        self.signals = demand.signals;
        Ok(applied)
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn signals(&self) -> DeclaredSignals {
        DeclaredSignals {
            guidance: self.guidance.signals(),
            law: L::Signals::SIGNALS,
        }
    }

    #[inline]
    fn write_signals(&self, out: &mut [f64]) -> usize {
        let n = self.guidance.write_state(self.guidance_state, out);
        n + self.signals.write(&mut out[n..])
    }

    fn reset(&mut self, omega0: f64) {
        self.guidance.reset(omega0);
        self.law.reset();
        self.hold = None;
        self.telemetry = Telemetry::default();
        self.signals = L::Signals::default();
        self.guidance_state = 0.0;
    }

    fn hold_depth(&mut self, depth: Option<f64>) {
        PathFollower::hold_depth(self, depth);
    }

    fn name(&self) -> &'static str {
        L::NAME
    }
}
