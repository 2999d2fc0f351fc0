//! A closed loop whose commands come from outside, a sample at a time: the run of
//! [`Stepper`] (SPEC §5) with step 3's law replaced, for a learning agent or any policy
//! that is not a registered controller (the Python package's Gymnasium environment).
//!
//! The sampling frame stays the simulator's own: at sample k the controller reads the
//! measurement, the guidance evaluates the Serret–Frenet errors (Eq. 3) at the virtual
//! target ω_k, the frame saturates the demand to the vehicle's limits (on a vehicle with
//! actuators, allocates it), the virtual target advances with ṡ_k (Eq. 9) and the plant
//! integrates to t_{k+1}. Only the demand differs, by [`Mode`]:
//! - [`Mode::Direct`]: the demand is the given (F_u, F_q), N and N·m ([`Direct`]);
//! - [`Mode::Residual`]: Controller 1's demand (Eq. 20) plus the given offset, before the
//!   saturation; its observers see the inputs actually applied ([`Residual`]).
//!
//! With a zero offset the residual run is `auvpf run` with
//! `controller.kind = "eso-ntd-backstepping"`, bit for bit.
//!
//! The caller sees sample k before it commands it: [`ExternalRun::observe`] gives the
//! measurement the controller will read (the sensors draw it once, see
//! [`Stepper::measurement`]) and the errors the guidance will compute from it.
//!
//! A 3-D scenario (`remus100-6dof`, SPEC §17) runs in [`crate::external3d`] instead, with
//! this module's [`Mode`], [`Status`] and seeding.

use crate::build::{self, AnyPath};
use crate::error::ScenarioError;
use crate::recorder::NullSink;
use crate::run::{FailureKind, Stepper};
use crate::scenario::Scenario;
use auvpf_core::controller::{
    CommonParams, Controller, Demand, EsoNtdLaw, Gains, Law, Measurement, PathFollower, Rejected,
    Sample, Signals as Declared, Telemetry,
};
use auvpf_core::frenet::FrenetErrors;
use auvpf_core::guidance::{Guidance, GuidanceState};
use auvpf_core::model::Dynamics;
use auvpf_core::path::Path;
use auvpf_core::saturation::Limits;
use auvpf_core::signal::NoSignals;
use auvpf_core::state::Command;
use auvpf_core::supervisor::Mode as SupervisorMode;
use auvpf_core::ParamError;

/// What the external command is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The command itself: (F_u, F_q) in N and N·m, saturated by the frame.
    Direct,
    /// An offset on Controller 1's demand, N and N·m, before the saturation.
    Residual,
}

/// The law of [`Mode::Direct`]: it demands the held command (F_u, F_q), N and N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Direct {
    /// The held command (F_u N, F_q N·m).
    pub command: (f64, f64),
}

impl Law for Direct {
    type Params = CommonParams;
    type Groups = ();
    type Signals = NoSignals;
    type State = NoSignals;
    type Saved = Self;
    const NAME: &'static str = "external";
    /// None: the commands are the caller's.
    const GAINS: Gains<bool> = Gains {
        u_d: false,
        delta: false,
        k1: false,
        k2: false,
        k3: false,
        k4: false,
    };

    fn params(common: CommonParams, _: ()) -> CommonParams {
        common
    }

    fn common(params: &CommonParams) -> &CommonParams {
        params
    }

    fn new(_: &CommonParams) -> Result<Self, ParamError> {
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        _: &CommonParams,
        _: &Dynamics,
        _: &Sample,
        _: &P,
    ) -> Demand<NoSignals> {
        Demand::forces(self.command.0, self.command.1, f64::NAN)
    }

    fn advance(
        &mut self,
        _: &CommonParams,
        _: &Dynamics,
        _: &Sample,
        _: &Demand<NoSignals>,
        _: &Command,
    ) {
    }

    #[inline(always)]
    fn save(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn restore(&mut self, saved: Self) {
        *self = saved;
    }

    #[inline(always)]
    fn state(&self) -> NoSignals {
        NoSignals
    }

    /// Forgets the held command.
    fn reset(&mut self) {
        self.command = (0.0, 0.0);
    }
}

/// The law of [`Mode::Residual`]: law `L`'s demand plus the held offset (N, N·m), before
/// the frame saturates it; `L` then advances with the inputs applied, offset included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual<L> {
    /// The law whose demand is offset.
    pub law: L,
    /// The held offset (F_u N, F_q N·m). A zero component leaves the demand's bits as
    /// they are (−0.0 stays −0.0).
    pub offset: (f64, f64),
}

impl<L: Law> Law for Residual<L> {
    type Params = L::Params;
    type Groups = L::Groups;
    type Signals = L::Signals;
    type State = L::State;
    /// The held offset is the caller's, not a sample's: only the law is kept.
    type Saved = L::Saved;
    const NAME: &'static str = L::NAME;
    const GAINS: Gains<bool> = L::GAINS;
    const GUIDED: bool = L::GUIDED;
    const CLOSED_LOOP: bool = L::CLOSED_LOOP;
    const PAPER_NUMBER: Option<u8> = L::PAPER_NUMBER;

    fn params(common: CommonParams, groups: L::Groups) -> L::Params {
        L::params(common, groups)
    }

    fn common(params: &L::Params) -> &CommonParams {
        L::common(params)
    }

    fn new(params: &L::Params) -> Result<Self, ParamError> {
        Ok(Self {
            law: L::new(params)?,
            offset: (0.0, 0.0),
        })
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &L::Params,
        model: &Dynamics,
        s: &Sample,
        path: &P,
    ) -> Demand<L::Signals> {
        let mut d = self.law.command(params, model, s, path);
        if self.offset.0 != 0.0 {
            d.f_u += self.offset.0;
        }
        if self.offset.1 != 0.0 {
            d.f_q += self.offset.1;
        }
        d
    }

    #[inline]
    fn advance(
        &mut self,
        params: &L::Params,
        model: &Dynamics,
        s: &Sample,
        demand: &Demand<L::Signals>,
        applied: &Command,
    ) {
        self.law.advance(params, model, s, demand, applied);
    }

    #[inline(always)]
    fn save(&self) -> L::Saved {
        self.law.save()
    }

    #[inline(always)]
    fn restore(&mut self, saved: L::Saved) {
        self.law.restore(saved);
    }

    #[inline(always)]
    fn state(&self) -> L::State {
        self.law.state()
    }

    /// Forgets the law's state and the held offset.
    fn reset(&mut self) {
        self.law.reset();
        self.offset = (0.0, 0.0);
    }
}

/// The controller of an external run: the shared frame around [`Direct`] or around
/// Controller 1 with a [`Residual`].
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum Follower {
    /// [`Mode::Direct`].
    Direct(PathFollower<Direct, AnyPath>),
    /// [`Mode::Residual`] on Controller 1.
    Residual(PathFollower<Residual<EsoNtdLaw>, AnyPath>),
}

macro_rules! each {
    ($self_:expr, $c:ident => $e:expr) => {
        match $self_ {
            Follower::Direct($c) => $e,
            Follower::Residual($c) => $e,
        }
    };
}

impl Follower {
    /// The follower of `mode` with the scenario's parameters (Controller 1's groups for
    /// [`Mode::Residual`]), path and initial ω.
    pub fn new(s: &Scenario, mode: Mode) -> Result<Self, ScenarioError> {
        let common = build::common_params(s)?;
        let (path, omega0) = (build::path(s)?, s.initial.omega);
        Ok(match mode {
            Mode::Direct => Self::Direct(PathFollower::new(common, path, omega0)?),
            Mode::Residual => {
                let groups = (s.controller.eso, s.controller.ntd);
                let params = <Residual<EsoNtdLaw> as Law>::params(common, groups);
                Self::Residual(PathFollower::new(params, path, omega0)?)
            }
        })
    }

    /// Holds `input` (N, N·m) from the next sample on: the command ([`Mode::Direct`]) or
    /// the offset on Controller 1's demand ([`Mode::Residual`]).
    pub fn hold(&mut self, input: (f64, f64)) {
        match self {
            Self::Direct(c) => c.law_mut().command = input,
            Self::Residual(c) => c.law_mut().offset = input,
        }
    }

    /// The guidance as the next step will find it (ω_{k+1} after step k).
    pub fn guidance(&self) -> &Guidance {
        each!(self, c => c.guidance())
    }

    /// The path followed.
    pub fn path(&self) -> &AnyPath {
        each!(self, c => c.path())
    }
}

impl Controller for Follower {
    #[inline]
    fn step(&mut self, m: &Measurement) -> Result<Command, Rejected> {
        each!(self, c => c.step(m))
    }

    fn telemetry(&self) -> &Telemetry {
        each!(self, c => c.telemetry())
    }

    fn signals(&self) -> Declared {
        each!(self, c => c.signals())
    }

    #[inline]
    fn write_signals(&self, out: &mut [f64]) -> usize {
        each!(self, c => c.write_signals(out))
    }

    fn reset(&mut self, omega0: f64) {
        each!(self, c => c.reset(omega0))
    }

    fn name(&self) -> &'static str {
        each!(self, c => c.name())
    }

    fn hold_depth(&mut self, depth: Option<f64>) {
        each!(self, c => c.hold_depth(depth))
    }
}

/// What the caller sees of sample k before commanding it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The measurement the controller reads (x, z m; θ rad; u, w m/s; q rad/s): the true
    /// state when the sensors are ideal.
    pub measured: Measurement,
    /// The guidance evaluated on it at ω_k: the errors x_e, z_e (m), v_e (rad), and
    /// ṽ_e = v_e − v_LOS (rad) — what the frame's step will compute.
    pub guidance: GuidanceState,
}

/// Where an external run stands after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Another sample follows.
    Running,
    /// The last sample of the scenario's duration is reached: `round(duration/T)`
    /// transitions were taken (the state at t = duration is the last one).
    Truncated,
    /// The state or the command became non-finite (the run's `failed`).
    Diverged,
    /// The hull broke the surface (`ocean.surface = "stop"`; the run's `surfaced`).
    Surfaced,
    /// The supervisor (`[supervisor]`, SPEC §16) entered abort: the vehicle is on its
    /// emergency ascent and no longer follows the path.
    Aborted,
}

impl Status {
    /// Whether the run ended by a failure.
    pub fn terminated(self) -> bool {
        matches!(self, Status::Diverged | Status::Surfaced | Status::Aborted)
    }

    /// Whether no further step is possible.
    pub fn ended(self) -> bool {
        self != Status::Running
    }
}

/// One scenario run with external commands, a sample at a time.
pub struct ExternalRun {
    stepper: Stepper<Box<Follower>>,
    /// round(duration/T): the transitions of a whole run.
    transitions: u64,
    limits: Limits,
    sample_time: f64,
    status: Status,
}

impl ExternalRun {
    /// The plant, sensors, sea and path of the validated scenario `s` around the follower
    /// of `mode`, at sample 0.
    pub fn new(s: &Scenario, mode: Mode) -> Result<Self, ScenarioError> {
        let follower = Box::new(Follower::new(s, mode)?);
        let transitions = s.steps();
        Ok(Self {
            // Records nothing but sample 0 (and a non-finite command): a `NullSink`.
            stepper: Stepper::new(s, follower, u64::MAX)?,
            transitions,
            limits: *s.vehicle.limits(),
            sample_time: s.sample_time,
            status: if transitions == 0 {
                Status::Truncated
            } else {
                Status::Running
            },
        })
    }

    /// The vehicle's saturation bounds |F_u| ≤ f_u N, |F_q| ≤ f_q N·m.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// T, s.
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The index k of the coming sample (t = k T).
    pub fn sample(&self) -> u64 {
        self.stepper.samples()
    }

    /// round(duration/T): the steps of a whole run.
    pub fn transitions(&self) -> u64 {
        self.transitions
    }

    /// Where the run stands.
    pub fn status(&self) -> Status {
        self.status
    }

    /// The measurement of the coming sample and the guidance on it (also of the last
    /// sample, t = duration, once truncated); None after a failure.
    pub fn observe(&mut self) -> Option<Observation> {
        if self.status.terminated() {
            return None;
        }
        let measured = self.stepper.measurement()?;
        let c = self.stepper.controller();
        Some(Observation {
            measured,
            guidance: c.guidance().evaluate(c.path(), &measured),
        })
    }

    /// The true errors at the coming sample (the true state against the virtual target
    /// ω_k), as the run's metrics and `trajectory.csv` have them.
    pub fn true_errors(&self) -> FrenetErrors {
        let c = self.stepper.controller();
        c.guidance()
            .evaluate(c.path(), &self.stepper.state().vehicle)
            .errors
    }

    /// The true plant state at the coming sample (the last finite one after a failure).
    pub fn state(&self) -> &crate::plant::PlantState {
        self.stepper.state()
    }

    /// The frame's telemetry of the last sample: the demand (`f_u_cmd`, `f_q_cmd`) and
    /// the applied, saturated inputs (`f_u`, `f_q`).
    pub fn telemetry(&self) -> &Telemetry {
        self.stepper.controller().telemetry()
    }

    /// Simulates the coming sample with `input` (N, N·m; the command or the offset, by
    /// [`Mode`]) held, integrating to the next one; returns the new status. Once the run
    /// has ended it does nothing.
    pub fn step(&mut self, input: (f64, f64)) -> Status {
        if self.status.ended() {
            return self.status;
        }
        self.stepper.controller_mut().hold(input);
        // A NullSink never fails.
        let _ = self.stepper.step(&mut NullSink);
        self.status = match self.stepper.failure() {
            Some(f) if f.kind == FailureKind::Surfaced => Status::Surfaced,
            Some(_) => Status::Diverged,
            None if self.stepper.supervisor_mode() == Some(SupervisorMode::Abort) => {
                Status::Aborted
            }
            None if self.stepper.samples() >= self.transitions => Status::Truncated,
            None => Status::Running,
        };
        self.status
    }
}

/// The keys of every random source of a scenario: Case 2's acceleration noise, the
/// sensors' noise and biases, the current's gusts, the waves' frequencies, phases and
/// directions. Each source draws from its own stream of its seed ([`crate::rng::streams`]),
/// so one seed for all of them leaves them independent.
pub const SEED_KEYS: [&str; 4] = [
    "disturbance.seed",
    "sensors.seed",
    "ocean.current.seed",
    "ocean.waves.seed",
];

/// Gives every random source of `s` ([`SEED_KEYS`]) the seed `seed`: the run is then
/// `auvpf run` with `--set KEY=seed` for each key (a TOML integer: `seed` ≤ 2^63 − 1).
pub fn reseed(s: &mut Scenario, seed: u64) {
    s.disturbance.seed = seed;
    s.sensors.seed = seed;
    s.ocean.current.seed = seed;
    s.ocean.waves.seed = seed;
}
