//! The closed loop: sample, control, record, integrate (SPEC §5).

use crate::build::{self, AnyPath};
use crate::elementary;
use crate::error::ScenarioError;
use crate::faults::{self, FaultEvent, Faults};
use crate::metrics::{ActuatorSample, MetricSample, Metrics, MetricsAccumulator};
use crate::navigation::InTheLoop;
use crate::ocean::surface::{breaks_surface, SurfaceMode};
use crate::plant::{Actuators, Forces, Plant, PlantState, SeaSample, State, TrueUncertainty};
use crate::recorder::Sink;
use crate::scenario::{PathConfig, Scenario};
use crate::sensors::Sensors;
use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::controller::{Command, Measurement};
use auvpf_core::controller::{Controller, Rejected, Signals as Declared, Telemetry};
use auvpf_core::frenet::FrenetErrors;
use auvpf_core::math::wrap_angle;
use auvpf_core::model::{attack_angle, Dynamics};
use auvpf_core::navigation::NavSignals;
use auvpf_core::path::Path;
use auvpf_core::signal::Signals;
use auvpf_core::supervisor::{
    CommandLimits, Decision, Inputs, Mode, Supervisor, SupervisorParams, SupervisorSignals,
};
use serde::{Deserialize, Serialize};
use std::ops::DerefMut;

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// Time at which the bad value appeared, or the hull broke the surface, s.
    pub t: f64,
    /// Which variables (`w`, `F_q_cmd`, …), comma-separated; `z` when surfaced; for a
    /// refused measurement the field (`measurement.z`) or the signal it would have broken.
    pub variable: String,
    /// What happened.
    pub kind: FailureKind,
    /// The vehicle's state then (surfaced runs; in the message).
    #[serde(skip)]
    pub state: Option<State>,
    /// The controller's refusal (refused runs; in the message).
    #[serde(skip)]
    pub refusal: Option<Refusal>,
}

/// What stopped a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FailureKind {
    /// A variable became non-finite.
    Diverged,
    /// The hull broke the mean sea surface (SPEC §14, `ocean.surface = "stop"`).
    Surfaced,
    /// The controller refused its measurement (issue 20, item 3): the run cannot go on
    /// as the scenario describes it.
    Refused,
    /// A 6-DOF run reached |θ| > 80°, where its Euler angles become singular (SPEC §17).
    #[serde(rename = "pitch_limit")]
    PitchLimit,
}

/// Why the controller refused a sample, and where the measurement came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refusal {
    /// The controller's reason.
    pub rejected: Rejected,
    /// The measurement came from the `[sensors]` models, not the true state (then a
    /// non-finite field is the sensor model's output).
    pub sensors: bool,
}

impl Failure {
    /// A divergence: `variable` became non-finite at `t` s.
    fn diverged(t: f64, variable: impl Into<String>) -> Self {
        Self {
            t,
            variable: variable.into(),
            kind: FailureKind::Diverged,
            state: None,
            refusal: None,
        }
    }

    /// The controller refused its measurement at `t` s.
    fn refused(t: f64, refusal: Refusal) -> Self {
        Self {
            t,
            variable: refusal.rejected.key().to_string(),
            kind: FailureKind::Refused,
            state: None,
            refusal: Some(refusal),
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.kind, &self.state) {
            (FailureKind::Surfaced, Some(s)) => write!(
                f,
                "surfaced: the hull broke the surface at t = {} s (x = {} m, z = {} m, \
                 theta = {} rad, u = {} m/s, w = {} m/s, q = {} rad/s)",
                self.t, s.x, s.z, s.theta, s.u, s.w, s.q
            ),
            (FailureKind::Surfaced, None) => {
                write!(
                    f,
                    "surfaced: the hull broke the surface at t = {} s",
                    self.t
                )
            }
            (FailureKind::Refused, _) => match self.refusal {
                Some(Refusal {
                    rejected: r @ Rejected::NonFinite { key, .. },
                    sensors: true,
                }) => write!(
                    f,
                    "the sensors gave a measurement the controller refused at t = {} s: {r} \
                     (check sensors.{}.*)",
                    self.t,
                    key.trim_start_matches("measurement.")
                ),
                Some(Refusal { rejected, .. }) => write!(
                    f,
                    "the controller refused its measurement at t = {} s: {rejected}",
                    self.t
                ),
                None => write!(
                    f,
                    "the controller refused its measurement at t = {} s: `{}`",
                    self.t, self.variable
                ),
            },
            (FailureKind::PitchLimit, _) => write!(
                f,
                "pitch limit: |theta| > 80° at t = {} s, where the zyx Euler angles of the \
                 6-DOF model become singular (SPEC §17)",
                self.t
            ),
            (FailureKind::Diverged, _) => write!(
                f,
                "simulation diverged: {} became non-finite at t = {} s",
                self.variable, self.t
            ),
        }
    }
}

/// Result of one run.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Scenario name.
    pub scenario: String,
    /// Controller machine name.
    pub controller: &'static str,
    /// Metrics over all samples simulated.
    pub metrics: Metrics,
    /// Samples simulated.
    pub samples: u64,
    /// Set when the state became non-finite.
    pub failure: Option<Failure>,
    /// What the supervisor did, on a scenario with `[supervisor]` (SPEC §16).
    pub supervisor: Option<SupervisorOutcome>,
    /// The injected `[[faults]]` events.
    pub faults: Vec<FaultEvent>,
}

/// The `supervisor` section of `summary.json` (SPEC §16): the final mode and reason, when
/// the supervisor first degraded and aborted, and the true state's excursions against
/// its envelope (what a campaign needs to tell a safe abort from a lost vehicle).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SupervisorOutcome {
    /// Final mode: `nominal`, `degraded`, `abort`.
    pub mode: String,
    /// Final reason (`none`, `depth_max`, `stale_z`, …).
    pub mode_reason: String,
    /// When the final mode began, s.
    pub mode_t: f64,
    /// First time in degraded, s.
    pub degraded_t: Option<f64>,
    /// Time of the abort, s.
    pub abort_t: Option<f64>,
    /// Reason of the abort.
    pub abort_reason: Option<String>,
    /// The true depth's maximum before the abort (the whole run without one), m.
    pub max_depth: f64,
    /// The true depth's minimum before the abort, m.
    pub min_depth: f64,
    /// The true |θ|'s maximum before the abort, rad.
    pub max_abs_pitch: f64,
    /// The true depth's maximum from the abort on, m.
    pub max_depth_after_abort: Option<f64>,
    /// The supervisor's envelope: depth_min, depth_max (m), pitch_max (rad).
    pub envelope: [f64; 3],
}

/// Watches the supervisor's decisions and the true state for [`SupervisorOutcome`].
#[derive(Debug, Clone)]
pub(crate) struct Watch {
    last: Decision,
    out: SupervisorOutcome,
}

impl Watch {
    pub(crate) fn new(p: SupervisorParams) -> Self {
        Self {
            last: Decision::default(),
            out: SupervisorOutcome {
                mode: Mode::Nominal.name().into(),
                mode_reason: "none".into(),
                mode_t: 0.0,
                degraded_t: None,
                abort_t: None,
                abort_reason: None,
                max_depth: f64::NEG_INFINITY,
                min_depth: f64::INFINITY,
                max_abs_pitch: 0.0,
                max_depth_after_abort: None,
                envelope: [p.depth_min, p.depth_max, p.pitch_max],
            },
        }
    }

    #[inline]
    pub(crate) fn record(&mut self, t: f64, d: &Decision, truth: &State) {
        let o = &mut self.out;
        if d.mode == Mode::Degraded && o.degraded_t.is_none() {
            o.degraded_t = Some(t);
        }
        if d.mode == Mode::Abort && o.abort_t.is_none() {
            o.abort_t = Some(t);
            o.abort_reason = Some(d.reason.name().into());
        }
        match o.abort_t {
            None => {
                o.max_depth = o.max_depth.max(truth.z);
                o.min_depth = o.min_depth.min(truth.z);
                o.max_abs_pitch = o.max_abs_pitch.max(truth.theta.abs());
            }
            Some(_) => {
                let m = o.max_depth_after_abort.get_or_insert(truth.z);
                *m = m.max(truth.z);
            }
        }
        self.last = *d;
    }

    pub(crate) fn finish(mut self) -> SupervisorOutcome {
        self.out.mode = self.last.mode.name().into();
        self.out.mode_reason = self.last.reason.name().into();
        self.out.mode_t = self.last.since;
        self.out
    }
}

impl RunOutcome {
    /// `"ok"`, `"surfaced"` (the hull broke the sea surface) or `"failed"` (diverged).
    /// Only `"ok"` is a finished run: metrics and comparisons treat the others as failed.
    pub fn status(&self) -> &'static str {
        match &self.failure {
            None => "ok",
            Some(f) if f.kind == FailureKind::Surfaced => "surfaced",
            Some(_) => "failed",
        }
    }
}

/// Errors while running: a scenario that cannot be built or a sink that failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The recorder failed.
    #[error("writing samples: {0}")]
    Io(#[from] std::io::Error),
}

/// Which column groups a run's `trajectory.csv` has beyond SPEC §8's own (each only when
/// it applies, so the paper's scenarios keep exactly SPEC §8's columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// `n`, `delta`, `n_cmd`, `delta_cmd` (a vehicle with actuators).
    pub actuators: bool,
    /// `F_u_act`, `F_q_act` (force-level actuators on).
    pub force_lags: bool,
    /// `V_cx`, `V_cz` (a current).
    pub current: bool,
    /// `X_wave`, `Z_wave`, `M_wave` (waves).
    pub waves: bool,
    /// `V_wx`, `V_wz` (the waves' orbital velocity reaches the hydrodynamics).
    pub orbital: bool,
    /// `x_meas` … `q_meas` (sensors other than ideal, or faulted).
    pub sensors: bool,
    /// `fault_sensors`, `fault_actuators` (`[[faults]]`).
    pub faults: bool,
    /// `mode`, `mode_reason`, … (`[supervisor]`).
    pub supervisor: bool,
    /// The estimator's signals `x_nav` … `rejected_q` (`[navigation]` on, SPEC §15).
    pub navigation: bool,
}

/// What the controller saw: the measured state, trajectory column names.
pub const MEASURED_COLUMNS: [&str; 6] = [
    "x_meas",
    "z_meas",
    "theta_meas",
    "u_meas",
    "w_meas",
    "q_meas",
];

/// Runs a validated scenario with its own controller, recording every `every`-th sample.
pub fn simulate<S: Sink>(s: &Scenario, every: u64, sink: &mut S) -> Result<RunOutcome, RunError> {
    let mut ctrl = build::controller(s)?;
    simulate_with(s, &mut ctrl, every, sink)
}

/// Runs a validated scenario with a given controller (any [`Controller`], e.g. your own).
pub fn simulate_with<C: Controller, S: Sink>(
    s: &Scenario,
    ctrl: &mut C,
    every: u64,
    sink: &mut S,
) -> Result<RunOutcome, RunError> {
    let mut run = Stepper::new(s, ctrl, every)?;
    sink.begin(&run.columns())?;
    while run.step(sink)? {}
    sink.finish()?;
    Ok(run.finish())
}

/// One closed-loop run advanced a sample at a time: what [`simulate_with`] loops over,
/// for a front end that must return between samples (the browser playground steps a
/// chunk of samples per animation frame). `C` is the controller (`Box<AnyController>`)
/// or a `&mut` to one. Stepping to the end gives exactly [`simulate_with`]'s rows and
/// outcome.
pub struct Stepper<C> {
    ctrl: C,
    plant: Plant,
    sensors: Sensors,
    /// The estimator between the sensors and the controller (`[navigation]`).
    navigation: InTheLoop,
    path: AnyPath,
    nominal: Dynamics,
    state: PlantState,
    layout: Layout,
    /// The paper's loop: ideal sensors, no faults, supervisor or estimator (the layout
    /// has none of their columns), taken once from `layout`, which never changes.
    plain: bool,
    metrics: MetricsAccumulator,
    /// ω of a step path's step.
    step_at: Option<f64>,
    fins: Option<FinPropellerParams>,
    /// u_d, m/s (the metric `u_err`).
    u_d: f64,
    /// T, s.
    dt: f64,
    /// The last sample's index.
    n: u64,
    /// The next sample's index.
    k: u64,
    every: u64,
    /// Samples until the next recorded one (0: sample k is recorded): a countdown
    /// instead of `k % every`, whose division cost more than the rest of the check.
    until_row: u64,
    samples: u64,
    failure: Option<Failure>,
    done: bool,
    scenario: String,
    /// The controller's declared signals, and where its estimates of the true
    /// uncertainties are among them.
    signals: Declared,
    estimates: Option<Estimates>,
    /// This sample's signal values, and the row being recorded (reused).
    signal_values: [f64; ROW],
    row: Values,
    surface: FreeSurface,
    /// The measurement of sample k when taken ahead of its step ([`Stepper::measurement`]).
    pending: Option<Measurement>,
    /// What the controller sees at sample k, taken ahead with `pending` (the
    /// navigator's estimate, which fuses the readings once).
    pending_seen: Option<Measurement>,
    /// `[supervisor]`, its limits and what it did; `[[faults]]` (SPEC §16).
    supervisor: Option<(Supervisor, CommandLimits, Watch)>,
    faults: Option<Faults>,
    fault_events: Vec<FaultEvent>,
    /// The age of each channel's reading at the last measurement, s (faults may age them).
    ages: [f64; 6],
}

impl<C> Stepper<C>
where
    C: DerefMut,
    C::Target: Controller,
{
    /// Builds the plant, sensors and path of a validated scenario around `ctrl`; the
    /// run records every `every`-th sample (the first always).
    pub fn new(s: &Scenario, ctrl: C, every: u64) -> Result<Self, ScenarioError> {
        let plant = build::plant(s)?;
        let sensors = build::sensors(s)?;
        let navigation = build::navigation(s, &sensors)?;
        let path = build::path(s)?;
        let faults = build::faults(s)?;
        let supervisor = build::supervisor(s)?.map(|sup| {
            let watch = Watch::new(*sup.params());
            (sup, build::command_limits(s), watch)
        });
        let (current, waves) = plant.sea_parts();
        let layout = Layout {
            actuators: plant.has_actuators(),
            force_lags: plant.has_force_lags(),
            current,
            waves,
            orbital: plant.has_orbital_motion(),
            sensors: !sensors.is_ideal() || faults.as_ref().is_some_and(Faults::touches_sensors),
            faults: faults.is_some(),
            supervisor: supervisor.is_some(),
            navigation: navigation.is_on(),
        };
        let signals = ctrl.signals();
        let estimates = Estimates::of(&signals);
        let limits = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
        Ok(Self {
            metrics: MetricsAccumulator::new(
                s.sample_time,
                s.steady_after,
                limits,
                estimates.is_some(),
            ),
            ctrl,
            plant,
            sensors,
            navigation,
            path,
            nominal: s.vehicle.model().dynamics(),
            state: build::initial_state(s),
            plain: !(layout.sensors || layout.faults || layout.supervisor || layout.navigation),
            layout,
            step_at: match &s.path {
                PathConfig::Step(c) => Some(c.omega_step),
                _ => None,
            },
            fins: s.vehicle.actuators().copied(),
            u_d: s.controller.gains.u_d,
            dt: s.sample_time,
            n: s.steps(),
            k: 0,
            every: every.max(1),
            until_row: 0,
            samples: 0,
            failure: None,
            done: false,
            scenario: s.name.clone(),
            signals,
            estimates,
            signal_values: [0.0; ROW],
            row: Values::default(),
            surface: FreeSurface::of(s),
            pending: None,
            pending_seen: None,
            supervisor,
            faults,
            fault_events: s.faults.clone(),
            ages: [0.0; 6],
        })
    }

    /// The recorded columns, in order (give them to [`Sink::begin`] before stepping):
    /// the names of `Row::columns`'s groups, which do not depend on the values.
    pub fn columns(&self) -> Vec<&'static str> {
        let v = &self.state.vehicle;
        let row = Row {
            t: 0.0,
            state: &self.state,
            telemetry: &Telemetry::default(),
            errors: &FrenetErrors::default(),
            signals: &self.signals,
            signal_values: &self.signal_values[..self.signals.len()],
            uncertainty: &TrueUncertainty::default(),
            command: &Command::default(),
            sea: self.plant.sea_sample(),
            measured: v,
            faults: &[0.0; 2],
            supervisor: &SupervisorSignals::default(),
            navigation: None,
        };
        let mut header = Header::default();
        row.columns(&self.layout, &mut header);
        header.0
    }

    /// Which column groups the rows have.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Samples simulated so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Samples the whole run has (round(duration/T) + 1).
    pub fn total_samples(&self) -> u64 {
        self.n + 1
    }

    /// Whether the run has ended (after its last sample, or a failure).
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The controller (its telemetry of the last sample, say).
    pub fn controller(&self) -> &C::Target {
        &self.ctrl
    }

    /// The controller, to change its inputs between samples (an external command, see
    /// `external`).
    pub fn controller_mut(&mut self) -> &mut C::Target {
        &mut self.ctrl
    }

    /// The plant's state at the coming sample (the last one's when the run has ended).
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// The supervisor's mode after the last sample, when the scenario has `[supervisor]`.
    pub fn supervisor_mode(&self) -> Option<Mode> {
        self.supervisor.as_ref().map(|(s, ..)| s.mode())
    }

    /// Why the run stopped early, once it has.
    pub fn failure(&self) -> Option<&Failure> {
        self.failure.as_ref()
    }

    /// What the controller will read at the coming sample k, for a caller that must see
    /// it before the controller steps (None once the run has ended): the sensors'
    /// reading, or with `[navigation]` the navigator's estimate. The sensors take it once
    /// and the navigator fuses it once: [`Stepper::step`] then uses these very values,
    /// so looking ahead changes no draw and no number.
    pub fn measurement(&mut self) -> Option<Measurement> {
        if self.done {
            return None;
        }
        if self.pending.is_none() {
            let reading = self.measure();
            self.pending = Some(reading);
            self.pending_seen =
                Some(
                    self.navigation
                        .see(self.k, &self.state.vehicle, &reading, &self.sensors),
                );
        }
        self.pending_seen
    }

    /// The sensors' reading of sample k (the true state when they are ideal). Inlined
    /// always: as a call it returned the reading through memory every sample.
    #[inline(always)]
    fn measure(&mut self) -> Measurement {
        let (k, v) = (self.k, &self.state.vehicle);
        let mut m = if !self.layout.sensors {
            *v
        } else if self.sensors.reads_pressure() {
            let head = self.plant.pressure_head(k, v);
            self.sensors.measure_with_head(k, v, head)
        } else {
            self.sensors.measure(k, v)
        };
        if self.supervisor.is_some() || self.faults.is_some() {
            self.ages = self.sensors.ages(k);
        }
        if let Some(f) = self.faults.as_mut() {
            if f.touches_sensors() {
                f.sense(k as f64 * self.dt, &mut m, &mut self.ages);
            }
        }
        m
    }

    /// Simulates sample k (measure, control, metrics, record when due, integrate to
    /// t_{k+1}); returns whether another sample follows. Once the run has ended it does
    /// nothing and returns false.
    pub fn step<S: Sink>(&mut self, sink: &mut S) -> std::io::Result<bool> {
        if self.done {
            return Ok(false);
        }
        // The layout is read in place: a copy of it was stored to the stack every sample.
        let (k, dt) = (self.k, self.dt);
        let t = k as f64 * dt;
        // The paper's loop (`plain`, nothing taken ahead): the reading is the true
        // state, read in place rather than copied twice (what `measure` and `see` would
        // return).
        let plain = self.plain && self.pending.is_none();
        let (reading, seen_own);
        let (measured, seen): (&Measurement, &Measurement) = if plain {
            (&self.state.vehicle, &self.state.vehicle)
        } else {
            reading = match self.pending.take() {
                Some(m) => m,
                None => self.measure(),
            };
            seen_own = match self.pending_seen.take() {
                Some(e) => e,
                // Without an estimator the controller sees the reading (`see` would
                // return it): no call on the step's path.
                None if !self.layout.navigation => reading,
                None => self
                    .navigation
                    .see(k, &self.state.vehicle, &reading, &self.sensors),
            };
            (&reading, &seen_own)
        };
        let mut cmd = match self.ctrl.step(seen) {
            Ok(cmd) => cmd,
            Err(rejected) => {
                // Nothing of this sample is recorded: the controller produced no command.
                self.failure = Some(Failure::refused(
                    t,
                    Refusal {
                        rejected,
                        sensors: self.layout.sensors,
                    },
                ));
                self.done = true;
                return Ok(false);
            }
        };
        if let Some((sup, limits, watch)) = self.supervisor.as_mut() {
            let d = sup.step(&Inputs {
                t,
                measurement: measured,
                estimate: self.layout.navigation.then_some(seen),
                ages: &self.ages,
                command: &cmd,
                limits,
            });
            watch.record(t, &d, &self.state.vehicle);
            cmd = d.command;
            // Degraded holds the depth it began at, from the next sample (SPEC §16).
            let judged = if self.layout.navigation {
                seen
            } else {
                measured
            };
            self.ctrl.hold_depth(d.depth_hold(judged.z));
        }
        if let Some(f) = self.faults.as_mut() {
            f.actuate(t, &mut cmd, self.state.fins());
            if f.steps_current() {
                self.plant.step_current(f.current_step(t));
            }
        }
        let tel = self.ctrl.telemetry();
        // Metrics and the error columns are the truth: with real sensors (or an
        // estimate) the controller's own errors are not; measure the true state against
        // the controller's virtual target.
        let truth = if self.layout.sensors || self.layout.navigation {
            true_errors(&self.state.vehicle, &self.path, tel.omega)
        } else {
            FrenetErrors {
                x_e: tel.x_e,
                z_e: tel.z_e,
                v_e: tel.v_e,
            }
        };
        let step = self.plant.step(k, &self.state, &cmd, &self.nominal);
        let d = step.uncertainty;
        // Without an estimator `applied` does nothing: no call on the step's path. After
        // the plant's step: the accelerometers read its derivative at t_k.
        if self.layout.navigation {
            let v = &self.state.vehicle;
            self.navigation
                .applied(k, &cmd, measured, v, (&d, &self.nominal));
        }
        self.samples += 1;
        let n_signals = self.ctrl.write_signals(&mut self.signal_values);
        let signal_values = &self.signal_values[..n_signals];
        let state = &self.state;
        self.metrics.push(&MetricSample {
            t,
            z_e: truth.z_e,
            x_e: truth.x_e,
            v_e_los: wrap_angle(truth.v_e - tel.v_los),
            u_err: state.vehicle.u - self.u_d,
            cmd: (tel.f_u_cmd, tel.f_q_cmd),
            applied: (cmd.f_u, cmd.f_q),
            eso_error: self.estimates.map(|e| e.errors(&d, signal_values)),
            past_step: self.step_at.map(|w| tel.omega > w),
            actuators: self.fins.and_then(|limits| {
                let (c, a) = (cmd.actuators?, state.fins()?);
                Some(ActuatorSample {
                    n_clipped: c.n.abs() >= limits.n_max,
                    delta_clipped: c.delta.abs() >= limits.delta_max,
                    delta: a.delta,
                })
            }),
        });
        // A supervisor replaces a non-finite command by its abort: the run goes on.
        // (Two tests, not a search of a list: that list of names was built every sample.)
        let bad_command = match self.supervisor {
            Some(_) => None,
            None if !tel.f_u_cmd.is_finite() => Some("F_u_cmd"),
            None if !tel.f_q_cmd.is_finite() => Some("F_q_cmd"),
            None => None,
        };
        let due = self.until_row == 0;
        self.until_row = if due {
            self.every - 1
        } else {
            self.until_row - 1
        };
        if due || bad_command.is_some() {
            let r = Row {
                t,
                state,
                telemetry: tel,
                errors: &truth,
                signals: &self.signals,
                signal_values,
                uncertainty: &d,
                command: &cmd,
                sea: self.plant.sea_sample(),
                measured,
                faults: self.faults.as_ref().map_or(&[0.0; 2], Faults::state),
                supervisor: self
                    .supervisor
                    .as_ref()
                    .map_or(&NO_SUPERVISOR, |(s, ..)| s.telemetry()),
                navigation: self.navigation.row(),
            };
            self.row.0.clear();
            r.columns(&self.layout, &mut self.row);
            sink.row(&self.row.0)?;
        }
        let surfaced_at_start = if k == 0 {
            self.surface.broken(t, None, &self.state.vehicle)
        } else {
            None
        };
        if let Some(variable) = bad_command {
            self.failure = Some(Failure::diverged(t, variable));
        } else if let Some(f) = surfaced_at_start {
            self.failure = Some(f);
        } else if k < self.n {
            match step.next.non_finite() {
                Some(variable) => self.failure = Some(Failure::diverged(t + dt, variable)),
                // Like a divergence: the state that broke the surface is in the failure,
                // the trajectory ends with the last sample before it.
                None => {
                    match self
                        .surface
                        .broken(t + dt, Some(&self.state.vehicle), &step.next.vehicle)
                    {
                        Some(f) => self.failure = Some(f),
                        None => {
                            self.state = step.next;
                            self.k += 1;
                            return Ok(true);
                        }
                    }
                }
            }
        }
        self.done = true;
        Ok(false)
    }

    /// The outcome: metrics over every sample simulated, and the failure if there was one.
    pub fn finish(self) -> RunOutcome {
        let mut metrics = self.metrics.finish();
        metrics.navigation = self.navigation.finish();
        RunOutcome {
            scenario: self.scenario,
            controller: self.ctrl.name(),
            metrics,
            samples: self.samples,
            failure: self.failure,
            supervisor: self.supervisor.map(|(.., w)| w.finish()),
            faults: self.fault_events,
        }
    }
}

/// The free surface of a run (SPEC §14): with `ocean.surface = "stop"` a hull that breaks
/// the mean surface z = 0 ends the run with status `surfaced`.
pub(crate) struct FreeSurface {
    /// The hull's semi-axes (m) when the surface stops runs, and the larger of them
    /// (taken once: `f64::max` cost a dozen instructions a sample).
    semi_axes: Option<((f64, f64), f64)>,
}

impl FreeSurface {
    pub(crate) fn of(s: &Scenario) -> Self {
        Self {
            semi_axes: (s.ocean.surface == SurfaceMode::Stop).then(|| {
                let axes = s.vehicle.geometry().semi_axes();
                (axes, axes.0.max(axes.1))
            }),
        }
    }

    /// The failure of a hull at state `v` at time `t` s that breaks the surface (its top,
    /// R = √(a² sin²θ + b² cos²θ) above its centre, above z = 0: z < D/2 when level),
    /// coming from the state `before` one sample earlier. A move of more than a hull length
    /// in one sample is no surfacing but a numerical blow-up, left to the divergence check
    /// (it becomes non-finite a sample or two later).
    #[inline]
    pub(crate) fn broken(&self, t: f64, before: Option<&State>, v: &State) -> Option<Failure> {
        let (axes, larger) = self.semi_axes?;
        // Deeper than the half-length, no attitude lifts the hull out: no trigonometry.
        if v.z >= larger {
            return None;
        }
        if before.is_some_and(|b| elementary::hypot(v.x - b.x, v.z - b.z) > 2.0 * larger) {
            return None;
        }
        breaks_surface(axes, v.z, elementary::sin_cos(v.theta)).then(|| Failure {
            t,
            variable: "z".into(),
            kind: FailureKind::Surfaced,
            state: Some(*v),
            refusal: None,
        })
    }
}

/// The supervisor columns' values without a supervisor (never recorded).
const NO_SUPERVISOR: SupervisorSignals = SupervisorSignals {
    mode: 0.0,
    mode_reason: 0.0,
    mode_t: 0.0,
    stale_age: 0.0,
    saturated_for: 0.0,
};

/// The most signals a controller can report beyond the frame's telemetry.
const ROW: usize = 64;

/// Whether `ctrl` estimates every true uncertainty (`d_u_hat` … `d_v_hat`), so that its
/// runs have the `eso_rms` metrics.
pub fn estimates_uncertainties<C: Controller + ?Sized>(ctrl: &C) -> bool {
    Estimates::of(&ctrl.signals()).is_some()
}

/// Where a controller's estimates of the true uncertainties sit among its signals: the
/// `d_u_hat` … `d_v_hat` of Controller 1, found by name (`<column>_hat` for each column
/// of [`TrueUncertainty`]), so any law that declares them gets the `eso_rms` metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Estimates([usize; 4]);

impl Estimates {
    /// The positions, if the controller estimates every channel.
    fn of(signals: &auvpf_core::controller::Signals) -> Option<Self> {
        let mut at = [0; 4];
        for (slot, column) in at.iter_mut().zip(TrueUncertainty::COLUMNS) {
            let hat = format!("{column}_hat");
            *slot = signals.position(&hat)?;
        }
        Some(Self(at))
    }

    /// True − estimate per channel, from this sample's signal `values`.
    #[inline]
    fn errors(self, d: &TrueUncertainty, values: &[f64]) -> [f64; 4] {
        let truth = d.values();
        core::array::from_fn(|i| truth[i] - values[self.0[i]])
    }
}

/// Where the column groups of one row go: [`Row::columns`] is the one list of groups,
/// written once for the header (names) and once per recorded row (values).
trait Columns {
    /// One group: its names and its values, in one order.
    fn group<'a>(&mut self, names: impl IntoIterator<Item = &'a &'static str>, values: &[f64]);
}

/// The header: names only.
#[derive(Default)]
struct Header(Vec<&'static str>);

impl Columns for Header {
    fn group<'a>(&mut self, names: impl IntoIterator<Item = &'a &'static str>, _: &[f64]) {
        self.0.extend(names.into_iter().copied());
    }
}

/// A row: values only (the buffer is reused from row to row).
#[derive(Default)]
struct Values(Vec<f64>);

impl Columns for Values {
    fn group<'a>(&mut self, _: impl IntoIterator<Item = &'a &'static str>, values: &[f64]) {
        self.0.extend_from_slice(values);
    }
}

/// The Serret–Frenet errors of the true state `v` against the virtual target at `omega`.
fn true_errors<P: Path>(v: &State, path: &P, omega: f64) -> FrenetErrors {
    let g = path.geometry(omega);
    FrenetErrors::new(v.x, v.z, v.theta - attack_angle(v.u, v.w), &g)
}

/// Everything one recorded row is made of.
struct Row<'a> {
    t: f64,
    state: &'a PlantState,
    telemetry: &'a Telemetry,
    /// The true errors (the telemetry's own when the sensors are ideal).
    errors: &'a FrenetErrors,
    /// The controller's declared signals and their values at this sample.
    signals: &'a auvpf_core::controller::Signals,
    signal_values: &'a [f64],
    uncertainty: &'a TrueUncertainty,
    command: &'a Command,
    sea: &'a SeaSample,
    measured: &'a Measurement,
    /// The fault state ([`faults::COLUMNS`]) and the supervisor's signals.
    faults: &'a [f64; 2],
    supervisor: &'a SupervisorSignals,
    /// The estimator's signals at this sample (navigation on; the header has none).
    navigation: Option<&'a NavSignals>,
}

impl Row<'_> {
    /// Every column group of a trajectory row, in order (SPEC §8 first), each with its
    /// names and values side by side.
    fn columns(&self, layout: &Layout, out: &mut impl Columns) {
        out.group(&["t"], &[self.t]);
        out.group(&State::NAMES, &self.state.vehicle.values());
        // The recorded errors are the truth's, whatever the controller measured.
        let telemetry = Telemetry {
            x_e: self.errors.x_e,
            z_e: self.errors.z_e,
            v_e: self.errors.v_e,
            ..*self.telemetry
        };
        let mut frame = [0.0; 16];
        let n = telemetry.write(&mut frame);
        out.group(Telemetry::SIGNALS.iter().map(|s| &s.name), &frame[..n]);
        out.group(self.signals.iter().map(|s| &s.name), self.signal_values);
        out.group(&TrueUncertainty::COLUMNS, &self.uncertainty.values());
        if layout.actuators {
            let a = self.state.fins().unwrap_or_default();
            out.group(&Actuators::COLUMNS, &a.values());
            let c = self.command.actuators.unwrap_or_default();
            out.group(&Actuators::COMMAND_COLUMNS, &[c.n, c.delta]);
        }
        if layout.force_lags {
            let f = self.state.forces().unwrap_or_default();
            out.group(&Forces::COLUMNS, &f.values());
        }
        if layout.current {
            let c = self.sea.current.unwrap_or_default();
            out.group(&SeaSample::CURRENT_COLUMNS, &[c.vx, c.vz]);
        }
        if layout.waves {
            let w = self.sea.waves.unwrap_or_default();
            out.group(&SeaSample::WAVE_COLUMNS, &[w.x, w.z, w.m]);
        }
        if layout.orbital {
            let (vx, vz) = self.sea.orbital.unwrap_or_default().velocity_xz();
            out.group(&SeaSample::ORBITAL_COLUMNS, &[vx, vz]);
        }
        if layout.sensors {
            out.group(&MEASURED_COLUMNS, &self.measured.values());
        }
        if layout.faults {
            out.group(&faults::COLUMNS, self.faults);
        }
        if layout.supervisor {
            let mut v = [0.0; 8];
            let n = self.supervisor.write(&mut v);
            out.group(SupervisorSignals::SIGNALS.iter().map(|s| &s.name), &v[..n]);
        }
        if layout.navigation {
            let mut v = [0.0; 24];
            let n = self.navigation.copied().unwrap_or_default().write(&mut v);
            out.group(crate::navigation::columns(), &v[..n]);
        }
    }
}
