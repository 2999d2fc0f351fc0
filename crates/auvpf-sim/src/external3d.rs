//! The 3-D closed loop (SPEC §17) with its commands from outside, a sample at a time: the
//! run of [`crate::three_d::simulate`] with the law of its 3-D frame
//! ([`PathFollower3d`]) replaced, for a learning agent (the Python package's Gymnasium
//! environment on a `remus100-6dof` scenario). [`crate::external`] is the same for the
//! vertical plane; the two share its [`Mode`], [`Status`],
//! [`SEED_KEYS`](crate::external::SEED_KEYS) and [`reseed`](crate::external::reseed).
//!
//! At sample k, as `three_d::simulate` does it: the sea is sampled at the true state (the
//! current's phase, a `current_step` fault added), the sensors measure (twelve channels,
//! the pressure cell with the waves' head) and sensor faults act, the 3-D frame reads the
//! measurement, evaluates the ALOS3D errors and both planes' guidance at ω_k, asks the law
//! for (F_u, F_q, F_r), limits F_u and F_q and allocates all three to propeller, stern
//! plane and rudder (the rudder's angle limit bounds F_r); the supervisor judges the
//! command (and may hold depth and heading, or abort), actuator faults act, and the 6-DOF
//! plant integrates to t_{k+1} at sea. Only the demand differs, by [`Mode`]:
//! - [`Mode::Direct`]: the demand is the given (F_u N, F_q N·m, F_r N·m) ([`Direct3d`]);
//! - [`Mode::Residual`]: Controller 1's 3-D demand (SPEC §17) plus the given offset,
//!   before the limits and the allocation; its observers see what is applied
//!   ([`Residual3d`]).
//!
//! With a zero offset the residual run is `auvpf run` with `controller.kind =
//! "eso-ntd-backstepping"`, bit for bit (`tests/external3d.rs`).
//!
//! The caller sees sample k before it commands it: [`ExternalRun3d::observe`] gives the
//! measurement the controller will read (the sea and the sensors are drawn once per
//! sample, when first needed) and the guidance the frame will compute from it.
//!
//! What a 3-D scenario may hold is what `three_d` runs (sensors, current, waves,
//! `[supervisor]`, `[[faults]]`); `three_d` refuses the rest when the scenario is loaded.

use crate::controllers::{AnyController3d, ControllerKind};
use crate::error::ScenarioError;
use crate::external::{Mode, Status};
use crate::paths::AnyPath3;
use crate::plant::SixDofPlantState;
use crate::run::FailureKind;
use crate::scenario::Scenario;
use crate::three_d::{self, Sensed3d, Supervision3d, World3d};
use auvpf_core::controller3d::{
    Command3d, CommonParams3d, Controller3d, Demand3d, EsoNtd3dLaw, FrameSignals, Law3d,
    Measurement3d, Nominal3d, PathFollower3d, Sample3d,
};
use auvpf_core::frenet3::{Errors3, PathFrame};
use auvpf_core::guidance3d::Guidance3dState;
use auvpf_core::path3::Path3;
use auvpf_core::saturation::Limits;
use auvpf_core::signal::{NoSignals, Signal};
use auvpf_core::supervisor::Mode as SupervisorMode;
use auvpf_core::ParamError;

/// The law of [`Mode::Direct`] in 3-D: it demands the held (F_u N, F_q N·m, F_r N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Direct3d {
    /// The held command (F_u N, F_q N·m, F_r N·m).
    pub command: [f64; 3],
}

impl Law3d for Direct3d {
    type Params = CommonParams3d;
    type Signals = NoSignals;
    const NAME: &'static str = "external";

    fn common(params: &CommonParams3d) -> &CommonParams3d {
        params
    }

    fn new(_: &CommonParams3d) -> Result<Self, ParamError> {
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path3>(
        &mut self,
        _: &CommonParams3d,
        _: &Nominal3d,
        _: &Sample3d,
        _: &P,
    ) -> Demand3d<NoSignals> {
        let [f_u, f_q, f_r] = self.command;
        Demand3d {
            f_u,
            f_q,
            f_r,
            fins: None,
            signals: NoSignals,
        }
    }

    fn advance(
        &mut self,
        _: &CommonParams3d,
        _: &Nominal3d,
        _: &Sample3d,
        _: &Demand3d<NoSignals>,
        _: &Command3d,
    ) {
    }

    fn carry_state(&mut self, running: &Self) {
        *self = *running;
    }

    /// Forgets the held command.
    fn reset(&mut self) {
        self.command = [0.0; 3];
    }
}

/// The law of [`Mode::Residual`] in 3-D: law `L`'s demand plus the held offset (N, N·m,
/// N·m), before the frame limits and allocates it; `L` then advances with the forces
/// applied, offset included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual3d<L> {
    /// The law whose demand is offset.
    pub law: L,
    /// The held offset (F_u N, F_q N·m, F_r N·m). A zero component leaves the demand's
    /// bits as they are (−0.0 stays −0.0).
    pub offset: [f64; 3],
}

impl<L: Law3d> Law3d for Residual3d<L> {
    type Params = L::Params;
    type Signals = L::Signals;
    const NAME: &'static str = L::NAME;

    fn common(params: &L::Params) -> &CommonParams3d {
        L::common(params)
    }

    fn new(params: &L::Params) -> Result<Self, ParamError> {
        Ok(Self {
            law: L::new(params)?,
            offset: [0.0; 3],
        })
    }

    #[inline]
    fn command<P: Path3>(
        &mut self,
        params: &L::Params,
        model: &Nominal3d,
        s: &Sample3d,
        path: &P,
    ) -> Demand3d<L::Signals> {
        let mut d = self.law.command(params, model, s, path);
        for (f, o) in [&mut d.f_u, &mut d.f_q, &mut d.f_r]
            .into_iter()
            .zip(self.offset)
        {
            if o != 0.0 {
                *f += o;
            }
        }
        d
    }

    #[inline]
    fn advance(
        &mut self,
        params: &L::Params,
        model: &Nominal3d,
        s: &Sample3d,
        demand: &Demand3d<L::Signals>,
        applied: &Command3d,
    ) {
        self.law.advance(params, model, s, demand, applied);
    }

    fn carry_state(&mut self, running: &Self) {
        self.law.carry_state(&running.law);
        self.offset = running.offset;
    }

    /// Forgets the law's state and the held offset.
    fn reset(&mut self) {
        self.law.reset();
        self.offset = [0.0; 3];
    }
}

/// The controller of a 3-D external run: the 3-D frame around [`Direct3d`] or around
/// Controller 1 in 3-D with a [`Residual3d`].
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum Follower3d {
    /// [`Mode::Direct`].
    Direct(PathFollower3d<Direct3d, AnyPath3>),
    /// [`Mode::Residual`] on Controller 1.
    Residual(PathFollower3d<Residual3d<EsoNtd3dLaw>, AnyPath3>),
}

macro_rules! each {
    ($self_:expr, $c:ident => $e:expr) => {
        match $self_ {
            Follower3d::Direct($c) => $e,
            Follower3d::Residual($c) => $e,
        }
    };
}

impl Follower3d {
    /// The follower of `mode` on the 3-D scenario `s`, its path and initial ω: the
    /// scenario's common 3-D parameters, and for [`Mode::Residual`] Controller 1's
    /// parameters exactly as the registry builds them for `controller.kind =
    /// "eso-ntd-backstepping"` (the scenario's own kind is not used).
    pub fn new(s: &Scenario, mode: Mode) -> Result<Self, ScenarioError> {
        let (path, omega0) = (three_d::path(s)?, s.initial.omega);
        Ok(match mode {
            Mode::Direct => Self::Direct(PathFollower3d::new(
                three_d::common_params(s)?,
                path,
                omega0,
            )?),
            Mode::Residual => {
                let mut c1 = s.clone();
                c1.controller.kind = ControllerKind::EsoNtdBackstepping;
                let AnyController3d::EsoNtdBackstepping(reference) = three_d::controller(&c1)?
                else {
                    unreachable!("the eso-ntd-backstepping kind builds its own 3-D law")
                };
                Self::Residual(PathFollower3d::new(*reference.params(), path, omega0)?)
            }
        })
    }

    /// Holds `input` (N, N·m, N·m) from the next sample on: the command
    /// ([`Mode::Direct`]) or the offset on Controller 1's demand ([`Mode::Residual`]).
    pub fn hold_input(&mut self, input: [f64; 3]) {
        match self {
            Self::Direct(c) => c.law_mut().command = input,
            Self::Residual(c) => c.law_mut().offset = input,
        }
    }

    /// The guidance the next step will compute for a measurement `m` (at ω_{k+1} after
    /// step k, on the path or the hold in force).
    pub fn guidance_at(&self, m: &Measurement3d) -> Guidance3dState {
        each!(self, c => c.guidance_at(m))
    }

    /// The virtual target's ω the next step will use.
    pub fn omega(&self) -> f64 {
        each!(self, c => c.omega())
    }

    /// The path followed.
    pub fn path(&self) -> &AnyPath3 {
        each!(self, c => c.path())
    }
}

impl Controller3d for Follower3d {
    #[inline]
    fn step(&mut self, m: &Measurement3d) -> Command3d {
        each!(self, c => c.step(m))
    }

    fn frame_signals(&self) -> &FrameSignals {
        each!(self, c => c.frame_signals())
    }

    #[inline]
    fn path_frame(&self) -> Option<&PathFrame> {
        each!(self, c => c.path_frame())
    }

    fn keep_path_frame(&mut self, keep: bool) {
        each!(self, c => c.keep_path_frame(keep))
    }

    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        each!(self, c => c.visit_signals(f))
    }

    fn signal_list(&self) -> [&'static [Signal]; 2] {
        each!(self, c => c.signal_list())
    }

    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]> {
        each!(self, c => c.guidance_states())
    }

    fn hold(&mut self, hold: Option<(f64, f64)>) {
        each!(self, c => c.hold(hold))
    }

    fn reset(&mut self, omega0: f64) {
        each!(self, c => c.reset(omega0))
    }

    fn name(&self) -> &'static str {
        each!(self, c => c.name())
    }
}

/// What the caller sees of sample k before commanding it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation3d {
    /// The measurement the controller reads (x y z m; φ θ ψ rad; u v w m/s; p q r rad/s):
    /// the true state when the sensors are ideal, the navigator's estimate under
    /// `[navigation]`.
    pub measured: Measurement3d,
    /// The 3-D guidance evaluated on it at ω_k: the errors x_e, y_e, z_e (m), the course
    /// errors v_e, χ_e and their LOS-relative ṽ_e = v_e − v_LOS, χ̃_e = χ_e − χ_LOS (rad)
    /// — what the frame's step will compute.
    pub guidance: Guidance3dState,
}

/// One 3-D scenario run with external commands, a sample at a time: the run's
/// world (plant, sea, disturbance, sensors, navigator, faults, supervisor, surface) stepped as
/// `auvpf run` steps it, around the follower of the [`Mode`].
pub struct ExternalRun3d {
    ctrl: Follower3d,
    world: World3d,
    /// The index k of the coming sample.
    k: u64,
    /// round(duration/T).
    transitions: u64,
    sample_time: f64,
    limits: Limits,
    /// |F_r| at full rudder and u_d, N·m ([`ExternalRun3d::rudder_limit`]).
    rudder_limit: f64,
    /// The coming sample's sea and measurement, once drawn.
    drawn: Option<Sensed3d>,
    /// The frame's signals of the last sample (errors the truth's, as recorded).
    frame: FrameSignals,
    /// The last sample's command after the supervisor and the faults.
    command: Command3d,
    status: Status,
}

impl ExternalRun3d {
    /// The 6-DOF plant, sea, sensors, faults, supervisor and path of the validated 3-D
    /// scenario `s` around the follower of `mode`, at sample 0.
    pub fn new(s: &Scenario, mode: Mode) -> Result<Self, ScenarioError> {
        if !three_d::is_3d(s) {
            return Err(ScenarioError::invalid(
                "vehicle.preset",
                "not a 3-D vehicle: the vertical-plane run is auvpf_sim::external",
            ));
        }
        let mut ctrl = Follower3d::new(s, mode)?;
        let world = World3d::of(s)?;
        world.prepare(&mut ctrl);
        let transitions = s.steps();
        let common = three_d::common_params(s)?;
        let u = common.gains.u_d;
        let rudder_limit =
            (common.allocation.rudder_effectiveness(u) * common.allocation.rudder_delta_max).abs();
        let status = if world.broken_at_start().is_some() {
            Status::Surfaced
        } else if transitions == 0 {
            Status::Truncated
        } else {
            Status::Running
        };
        Ok(Self {
            ctrl,
            world,
            k: 0,
            transitions,
            sample_time: s.sample_time,
            limits: *s.vehicle.limits(),
            rudder_limit,
            drawn: None,
            frame: FrameSignals::default(),
            command: Command3d::default(),
            status,
        })
    }

    /// The vehicle's bounds |F_u| ≤ f_u N, |F_q| ≤ f_q N·m.
    pub fn limits(&self) -> Limits {
        self.limits
    }

    /// F̄_r = |N_uuδr| max(u_d, 0.5 m/s)² δ_r,max, N·m: the yaw torque of the rudder at
    /// its angle limit at the desired speed u_d (the allocation bounds F_r by the angle
    /// alone; at another speed the bound scales with u²).
    pub fn rudder_limit(&self) -> f64 {
        self.rudder_limit
    }

    /// T, s.
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The index k of the coming sample (t = k T).
    pub fn sample(&self) -> u64 {
        self.k
    }

    /// round(duration/T): the steps of a whole run.
    pub fn transitions(&self) -> u64 {
        self.transitions
    }

    /// Where the run stands.
    pub fn status(&self) -> Status {
        self.status
    }

    /// Draws the coming sample's sea and measurement, once.
    fn draw(&mut self) -> Sensed3d {
        if let Some(d) = self.drawn {
            return d;
        }
        let d = self.world.sense(self.k, self.k as f64 * self.sample_time);
        self.drawn = Some(d);
        d
    }

    /// The measurement of the coming sample and the guidance on it (also of the last
    /// sample, t = duration, once truncated); None after a failure.
    pub fn observe(&mut self) -> Option<Observation3d> {
        if self.status.terminated() {
            return None;
        }
        let m = self.draw().seen;
        Some(Observation3d {
            measured: m,
            guidance: self.ctrl.guidance_at(&m),
        })
    }

    /// The true errors (x_e, y_e, z_e, m) at the coming sample, as `trajectory.csv` and
    /// the metrics will have them: the frame's on the true state when the controller
    /// reads it, else the true state's against the path at the virtual target ω_k.
    pub fn true_errors(&self) -> Errors3 {
        let v = &self.world.state.vehicle;
        match &self.world.truth_path {
            Some(p) => PathFrame::new(&p.geometry(self.ctrl.omega())).errors([v.x, v.y, v.z]),
            None => self.ctrl.guidance_at(v).errors,
        }
    }

    /// The true plant state at the coming sample (the last finite one after a failure).
    pub fn state(&self) -> &SixDofPlantState {
        &self.world.state
    }

    /// The frame's telemetry of the last sample as `trajectory.csv` records it: the
    /// demand (`f_u_cmd`, `f_q_cmd`, `f_r_cmd`), the applied inputs (`f_u`, `f_q`, `f_r`),
    /// with sensors the true errors.
    pub fn telemetry(&self) -> &FrameSignals {
        &self.frame
    }

    /// The actuator commands of the last sample, after the supervisor and the faults
    /// (the `n_cmd`, `delta_cmd`, `delta_r_cmd` columns).
    pub fn command(&self) -> &Command3d {
        &self.command
    }

    /// The controller (its signals of the last sample).
    pub fn controller(&self) -> &Follower3d {
        &self.ctrl
    }

    /// Simulates the coming sample with `input` (N, N·m, N·m; the command or the offset,
    /// by [`Mode`]) held, integrating to the next one; returns the new status. Once the
    /// run has ended it does nothing.
    pub fn step(&mut self, input: [f64; 3]) -> Status {
        if self.status.ended() {
            return self.status;
        }
        let sensed = self.draw();
        self.drawn = None;
        let (k, dt) = (self.k, self.sample_time);
        let t = k as f64 * dt;
        self.ctrl.hold_input(input);
        let cmd = self.world.govern(t, &sensed, &mut self.ctrl);
        self.frame = self
            .world
            .recorded(*self.ctrl.frame_signals(), self.ctrl.path_frame());
        self.command = cmd;
        self.status = match self.world.advance(k, t, dt, &cmd, &sensed.sea) {
            None => {
                self.k += 1;
                if self.world.supervision.as_ref().map(Supervision3d::mode)
                    == Some(SupervisorMode::Abort)
                {
                    Status::Aborted
                } else if self.k >= self.transitions {
                    Status::Truncated
                } else {
                    Status::Running
                }
            }
            Some(f) if f.kind == FailureKind::Surfaced => Status::Surfaced,
            // |θ| > 80° (SPEC §17) or a non-finite state: the run's `failed`.
            Some(_) => Status::Diverged,
        };
        self.status
    }
}
