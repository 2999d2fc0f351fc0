//! One FMU instance, in safe Rust: the FMI 2.0 co-simulation state machine over the
//! simulator's own controller and plant (the `extern "C"` layer in `abi` only converts
//! arguments and catches panics).
//!
//! Timing (SPEC §5, the run loop's `Stepper::step`). The controller samples at
//! t_j = t_0 + j·T (T = `sample_time`, s): `fmi2DoStep(t, h)` takes every sample t_j in
//! [t, t + h) with the inputs set at t, so its outputs after the step are the command
//! computed from the measurement at t — to be held by the plant over [t, t + T). The
//! plant's `fmi2DoStep(t, h)` integrates m = h/T samples (m a positive integer) with the
//! inputs held. A master that steps the controller first and then the plant, with
//! h = T (Gauss–Seidel order: set the plant's state into the controller, step it, set
//! its commands into the plant, step it) computes exactly the run loop's arithmetic.
//!
//! Tunable parameters (issue 26). A parameter whose key is declared tunable
//! (`auvpf_core::param::Key::tunable`: gains, bandwidths, bounds) may be set between
//! `fmi2DoStep`s: the running controller takes it at once through
//! `auvpf_sim::build::retune` (the core's `PathFollower::retune`), so the next sample
//! (the first of the next `fmi2DoStep`) uses it, and every state variable (ESO states,
//! NTD outputs, integrators, ω, the ILOS/ALOS state) is carried over, not reset. A
//! fixed parameter (a kind's switch, an initial value) set while stepping, or a value
//! the controller refuses, returns `fmi2Error` naming the key and changes nothing.

use crate::model::{Model, Role, Slot, Start, Type, Variable};
use auvpf_core::controller::{Command, Controller, Telemetry};
use auvpf_core::controller3d::{Command3d, Controller3d, Fins};
use auvpf_core::model::Dynamics;
use auvpf_core::signal::Signals;
use auvpf_core::state::{ActuatorCommand, State};
use auvpf_core::state3d::State3d;
use auvpf_sim::build::{self, AnyController};
use auvpf_sim::controllers::AnyController3d;
use auvpf_sim::disturbance::Disturbance;
use auvpf_sim::paths::AnyPath3;
use auvpf_sim::plant::{Plant, PlantState};
use auvpf_sim::plant::{SixDofOcean, SixDofPlant, SixDofPlantState};
use auvpf_sim::three_d;
use auvpf_sim::Scenario;

/// The log categories of `modelDescription.xml`, with their meaning.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Calls that return fmi2Error or fmi2Fatal, with the reason",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logAll", "Every call (with fmi2SetDebugLogging on)"),
];

/// Where the instance is in FMI's state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2Enter…` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping.
    Step,
    /// After `fmi2Terminate`.
    Terminated,
}

/// Why a call failed: the message names the variable or key.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `fmi2Fatal` rather than `fmi2Error` (the instance is unusable).
    pub fatal: bool,
    /// What went wrong.
    pub message: String,
}

impl Failure {
    fn error(message: impl Into<String>) -> Self {
        Self {
            fatal: false,
            message: message.into(),
        }
    }
}

type Result<T> = std::result::Result<T, Failure>;

/// The controller while stepping.
struct ControllerRun {
    ctrl: AnyController,
    /// Index of the next sample.
    next: u64,
    /// The telemetry positions given as outputs (all but the commands), in order.
    telemetry: Vec<usize>,
    actuators: bool,
}

/// The plant while stepping.
struct PlantRun {
    plant: Plant,
    state: PlantState,
    nominal: Dynamics,
    /// Index of the sample the state is at.
    k: u64,
    actuators: bool,
}

/// A 3-D controller while stepping (SPEC §17).
struct Controller3dRun {
    ctrl: AnyController3d<AnyPath3>,
    /// Index of the next sample.
    next: u64,
}

/// The 6-DOF plant while stepping, in its sea (current phases, waves, the floating
/// hull) and under the paper's disturbance, as `three_d::simulate` steps it: the sea
/// sampled once per sample at the state, held over the sample.
struct Plant3dRun {
    plant: SixDofPlant,
    state: SixDofPlantState,
    ocean: SixDofOcean,
    disturbance: Disturbance,
    /// Index of the sample the state is at.
    k: u64,
}

enum Engine {
    Controller(Box<ControllerRun>),
    Plant(Box<PlantRun>),
    Controller3d(Box<Controller3dRun>),
    Plant3d(Box<Plant3dRun>),
}

/// One instance of a controller or plant FMU.
pub struct Instance {
    model: Model,
    /// The scenario's keys with the parameters set so far.
    table: toml::Table,
    phase: Phase,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    /// t_0 from `fmi2SetupExperiment`, s.
    start_time: f64,
    /// The next communication point, s.
    time: f64,
    engine: Option<Engine>,
    /// Set when a step failed: further steps are refused until `fmi2Reset`.
    failed: bool,
}

/// T·1e-6: how far a communication point may be from where the instance expects it.
const TIME_TOLERANCE: f64 = 1e-6;

impl Instance {
    /// A new instance of `model` (state `Instantiated`).
    pub fn new(model: Model) -> Self {
        let table = crate::model::table_of(&model.scenario);
        let mut i = Self {
            model,
            table,
            phase: Phase::Instantiated,
            inputs: Vec::new(),
            outputs: Vec::new(),
            start_time: 0.0,
            time: 0.0,
            engine: None,
            failed: false,
        };
        i.reset();
        i
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// `fmi2Reset`: back to `Instantiated`, every variable at its start value.
    pub fn reset(&mut self) {
        self.table = crate::model::table_of(&self.model.scenario);
        self.inputs = vec![0.0; self.model.inputs];
        self.outputs = vec![0.0; self.model.outputs];
        for v in &self.model.variables {
            if let Start::Real(r) = v.start {
                match v.slot {
                    Slot::Input(i) => self.inputs[i] = r,
                    Slot::Output(i) => self.outputs[i] = r,
                    Slot::Parameter(_) => {}
                }
            }
        }
        self.phase = Phase::Instantiated;
        self.engine = None;
        self.failed = false;
        self.start_time = 0.0;
        self.time = 0.0;
    }

    /// `fmi2SetupExperiment`: the start time (t_0 of sample 0), s.
    pub fn setup_experiment(&mut self, start_time: f64) -> Result<()> {
        if self.phase != Phase::Instantiated {
            return Err(Failure::error(
                "fmi2SetupExperiment is allowed only after fmi2Instantiate or fmi2Reset",
            ));
        }
        if !start_time.is_finite() {
            return Err(Failure::error(format!(
                "startTime must be finite, got {start_time}"
            )));
        }
        self.start_time = start_time;
        self.time = start_time;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Result<()> {
        if self.phase != Phase::Instantiated {
            return Err(Failure::error(
                "fmi2EnterInitializationMode is allowed only once after fmi2Instantiate",
            ));
        }
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: builds the controller or plant from the scenario with
    /// the parameters set (refusing a bad value, naming its key).
    pub fn exit_initialization(&mut self) -> Result<()> {
        if self.phase != Phase::Initialization {
            return Err(Failure::error(
                "fmi2ExitInitializationMode is allowed only in initialization mode",
            ));
        }
        let s = scenario(&self.table)?;
        let actuators = s.vehicle.actuators().is_some();
        let fail = |e: auvpf_sim::ScenarioError| Failure::error(e.to_string());
        self.engine = Some(match (self.model.role, three_d::is_3d(&s)) {
            (Role::Controller, true) => Engine::Controller3d(Box::new(Controller3dRun {
                ctrl: three_d::controller(&s).map_err(fail)?,
                next: 0,
            })),
            (Role::Plant, true) => Engine::Plant3d(Box::new(Plant3dRun {
                plant: three_d::plant(&s).map_err(fail)?,
                state: three_d::initial_state(&s),
                ocean: three_d::ocean(&s).map_err(fail)?,
                disturbance: three_d::disturbance(&s).map_err(fail)?,
                k: 0,
            })),
            (role, false) => match role {
                Role::Controller => {
                    let ctrl = build::controller(&s).map_err(|e| Failure::error(e.to_string()))?;
                    let telemetry = Telemetry::SIGNALS
                        .iter()
                        .enumerate()
                        .filter(|(_, sig)| !matches!(sig.name, "F_u" | "F_q"))
                        .map(|(i, _)| i)
                        .collect();
                    Engine::Controller(Box::new(ControllerRun {
                        ctrl,
                        next: 0,
                        telemetry,
                        actuators,
                    }))
                }
                Role::Plant => {
                    let plant = build::plant(&s).map_err(|e| Failure::error(e.to_string()))?;
                    Engine::Plant(Box::new(PlantRun {
                        plant,
                        state: build::initial_state(&s),
                        nominal: s.vehicle.model().dynamics(),
                        k: 0,
                        actuators,
                    }))
                }
            },
        });
        self.time = self.start_time;
        self.phase = Phase::Step;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        if !matches!(self.phase, Phase::Step | Phase::Initialization) {
            return Err(Failure::error(
                "fmi2Terminate is allowed only after initialization",
            ));
        }
        self.phase = Phase::Terminated;
        Ok(())
    }

    fn find(&self, ty: Type, vr: u32) -> Result<&Variable> {
        self.model.variable(ty, vr).ok_or_else(|| {
            Failure::error(format!(
                "no {ty:?} variable has value reference {vr} (see modelDescription.xml)"
            ))
        })
    }

    /// The value of a real variable.
    pub fn get_real(&self, vr: u32) -> Result<f64> {
        let v = self.find(Type::Real, vr)?;
        Ok(match &v.slot {
            Slot::Input(i) => self.inputs[*i],
            Slot::Output(i) => self.outputs[*i],
            Slot::Parameter(key) => match auvpf_sim::keys::get(&self.table, key) {
                Some(toml::Value::Float(f)) => *f,
                Some(toml::Value::Integer(i)) => *i as f64,
                _ => return Err(Failure::error(format!("{key} is not a number"))),
            },
        })
    }

    /// The value of an integer parameter.
    pub fn get_integer(&self, vr: u32) -> Result<i64> {
        let v = self.find(Type::Integer, vr)?;
        match &v.slot {
            Slot::Parameter(key) => match auvpf_sim::keys::get(&self.table, key) {
                Some(toml::Value::Integer(i)) => Ok(*i),
                _ => Err(Failure::error(format!("{key} is not an integer"))),
            },
            _ => Err(Failure::error("only parameters are integers")),
        }
    }

    /// The value of a boolean parameter.
    pub fn get_boolean(&self, vr: u32) -> Result<bool> {
        let v = self.find(Type::Boolean, vr)?;
        match &v.slot {
            Slot::Parameter(key) => match auvpf_sim::keys::get(&self.table, key) {
                Some(toml::Value::Boolean(b)) => Ok(*b),
                _ => Err(Failure::error(format!("{key} is not a boolean"))),
            },
            _ => Err(Failure::error("only parameters are booleans")),
        }
    }

    /// Sets a real input or parameter. A non-finite value, an output, or a fixed
    /// parameter after initialization is refused, naming the variable (a tunable one
    /// acts from the next controller sample: see `set_parameter`); a parameter value the
    /// scenario refuses (out of range) is refused with the scenario's message, which
    /// names the key. A refused value changes nothing.
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<()> {
        let v = self.find(Type::Real, vr)?;
        if !value.is_finite() {
            return Err(Failure::error(format!(
                "{} must be finite, got {value}",
                describe(v)
            )));
        }
        match v.slot.clone() {
            Slot::Input(i) => {
                if self.phase == Phase::Terminated {
                    return Err(Failure::error("the instance is terminated"));
                }
                self.inputs[i] = value;
                Ok(())
            }
            Slot::Output(_) => Err(Failure::error(format!(
                "{} is an output: it cannot be set",
                describe(v)
            ))),
            Slot::Parameter(key) => {
                let integer = matches!(
                    auvpf_sim::keys::get(&self.table, &key),
                    Some(toml::Value::Integer(_))
                );
                let value = if integer {
                    toml::Value::Integer(value as i64)
                } else {
                    toml::Value::Float(value)
                };
                self.set_parameter(&key, value)
            }
        }
    }

    /// Sets an integer parameter (see [`Instance::set_real`]).
    pub fn set_integer(&mut self, vr: u32, value: i64) -> Result<()> {
        let v = self.find(Type::Integer, vr)?;
        match v.slot.clone() {
            Slot::Parameter(key) => self.set_parameter(&key, toml::Value::Integer(value)),
            _ => Err(Failure::error(format!("{} cannot be set", describe(v)))),
        }
    }

    /// Sets a boolean parameter (see [`Instance::set_real`]).
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<()> {
        let v = self.find(Type::Boolean, vr)?;
        match v.slot.clone() {
            Slot::Parameter(key) => self.set_parameter(&key, toml::Value::Boolean(value)),
            _ => Err(Failure::error(format!("{} cannot be set", describe(v)))),
        }
    }

    /// Sets parameter `key` (dotted from the scenario's root). Before
    /// `fmi2ExitInitializationMode` any parameter; while stepping only a tunable one,
    /// which the running controller takes from its next sample on with its state carried
    /// over (`auvpf_sim::build::retune`, `PathFollower::retune` in the core); a fixed
    /// one, or any after `fmi2Terminate`, is refused naming the key. A value the
    /// scenario or the controller refuses changes nothing.
    fn set_parameter(&mut self, key: &str, value: toml::Value) -> Result<()> {
        let running = match self.phase {
            Phase::Instantiated | Phase::Initialization => false,
            Phase::Step if self.is_tunable(key) => true,
            Phase::Step => {
                return Err(Failure::error(format!(
                    "parameter {key} is fixed: set it before fmi2ExitInitializationMode                      (only variability=\"tunable\" parameters change while stepping)"
                )))
            }
            Phase::Terminated => {
                return Err(Failure::error(format!(
                    "parameter {key}: the instance is terminated"
                )))
            }
        };
        let mut table = self.table.clone();
        auvpf_sim::keys::set(&mut table, key, value).map_err(|e| Failure::error(e.to_string()))?;
        let s = scenario(&table)?;
        if running {
            let fail = |e: auvpf_sim::ScenarioError| Failure::error(e.to_string());
            match self.engine.as_mut() {
                Some(Engine::Controller(c)) => build::retune(&mut c.ctrl, &s).map_err(fail)?,
                Some(Engine::Controller3d(c)) => three_d::retune(&mut c.ctrl, &s).map_err(fail)?,
                _ => {}
            }
        }
        self.table = table;
        Ok(())
    }

    /// Whether parameter `key` is declared tunable.
    fn is_tunable(&self, key: &str) -> bool {
        self.model
            .variables
            .iter()
            .any(|v| v.tunable && matches!(&v.slot, Slot::Parameter(k) if k == key))
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        if self.phase != Phase::Step {
            return Err(Failure::error(
                "fmi2DoStep is allowed only after fmi2ExitInitializationMode",
            ));
        }
        if self.failed {
            return Err(Failure::error(
                "an earlier step failed: call fmi2Reset to start again",
            ));
        }
        let dt = self.model.scenario.sample_time;
        if !(h.is_finite() && h > 0.0 && t.is_finite()) {
            return Err(Failure::error(format!(
                "communicationStepSize must be positive and finite, got {h} (at t = {t})"
            )));
        }
        if (t - self.time).abs() > TIME_TOLERANCE * dt {
            return Err(Failure::error(format!(
                "currentCommunicationPoint {t} s is not where the last step ended ({} s)",
                self.time
            )));
        }
        let t0 = self.start_time;
        let result = match self.engine.as_mut() {
            Some(Engine::Controller(c)) => {
                let end = samples_before(t + h, t0, dt);
                let i = &self.inputs;
                let m = State {
                    x: i[0],
                    z: i[1],
                    theta: i[2],
                    u: i[3],
                    w: i[4],
                    q: i[5],
                };
                let mut result = Ok(());
                while c.next < end {
                    let cmd = match c.ctrl.step(&m) {
                        Ok(cmd) => cmd,
                        Err(r) => {
                            // Refused (issue 20, item 3): the controller is as it was and
                            // the outputs keep the last usable sample's values.
                            result = Err(Failure::error(format!(
                                "the controller refused its measurement at t = {} s: {r}",
                                t0 + c.next as f64 * dt
                            )));
                            break;
                        }
                    };
                    let tel = *c.ctrl.telemetry();
                    write_controller_outputs(c, &cmd, &tel, &mut self.outputs);
                    c.next += 1;
                    let t_j = t0 + (c.next - 1) as f64 * dt;
                    if let Some(e) =
                        diverged(&[("F_u_cmd", tel.f_u_cmd), ("F_q_cmd", tel.f_q_cmd)], t_j)
                    {
                        result = Err(e);
                        break;
                    }
                }
                result
            }
            Some(Engine::Plant(p)) => {
                let samples = plant_samples(h, dt)?;
                let cmd = Command {
                    f_u: self.inputs[0],
                    f_q: self.inputs[1],
                    actuators: p.actuators.then(|| ActuatorCommand {
                        n: self.inputs[2],
                        delta: self.inputs[3],
                    }),
                };
                let mut result = Ok(());
                for _ in 0..samples {
                    let step = p.plant.step(p.k, &p.state, &cmd, &p.nominal);
                    if let Some(variable) = step.next.non_finite() {
                        result = Err(Failure::error(format!(
                            "the plant diverged: {variable} became non-finite at t = {} s",
                            t0 + (p.k + 1) as f64 * dt
                        )));
                        break;
                    }
                    p.state = step.next;
                    p.k += 1;
                }
                write_plant_outputs(&p.state, &mut self.outputs);
                result
            }
            Some(Engine::Controller3d(c)) => {
                let end = samples_before(t + h, t0, dt);
                let mut v = [0.0; 12];
                v.copy_from_slice(&self.inputs[..12]);
                let m = State3d::from_values(v);
                let mut result = Ok(());
                while c.next < end {
                    // The inputs are finite (set_real refuses others): the frame's refusal
                    // of a non-finite measurement cannot happen here.
                    let cmd = c.ctrl.step(&m);
                    write_controller3d_outputs(&c.ctrl, &cmd, &mut self.outputs);
                    c.next += 1;
                    let f = c.ctrl.frame_signals();
                    let forces = [
                        ("F_u_cmd", f.f_u_cmd),
                        ("F_q_cmd", f.f_q_cmd),
                        ("F_r_cmd", f.f_r_cmd),
                    ];
                    if let Some(e) = diverged(&forces, t0 + (c.next - 1) as f64 * dt) {
                        result = Err(e);
                        break;
                    }
                }
                result
            }
            Some(Engine::Plant3d(p)) => {
                let samples = plant_samples(h, dt)?;
                let fins = Fins {
                    n: self.inputs[0],
                    delta_s: self.inputs[1],
                    delta_r: self.inputs[2],
                };
                let mut result = Ok(());
                for _ in 0..samples {
                    // The sea as the run loop samples it (sample time k·T from 0).
                    let sea = p.ocean.sample(p.k, p.k as f64 * dt, &p.state.vehicle);
                    let noise = p.disturbance.draw_noise();
                    match p
                        .plant
                        .step_disturbed(p.k, &p.state, &fins, &sea, &p.disturbance, &noise)
                    {
                        Ok(step) => {
                            p.state = step.next;
                            p.k += 1;
                        }
                        Err(e) => {
                            result = Err(Failure::error(format!("the plant failed: {e}")));
                            break;
                        }
                    }
                }
                self.outputs[..12].copy_from_slice(&p.state.vehicle.values());
                self.outputs[12..15].copy_from_slice(&p.state.fins.values());
                result
            }
            None => Err(Failure {
                fatal: true,
                message: "stepping without a built model".into(),
            }),
        };
        if result.is_err() {
            self.failed = true;
        } else {
            self.time = t + h;
        }
        result
    }
}

/// How many controller samples t_j = t0 + j·T lie before `t_end` (s): the index the
/// next sample after a step ending at `t_end` has.
fn samples_before(t_end: f64, t0: f64, dt: f64) -> u64 {
    ((t_end - t0) / dt - TIME_TOLERANCE).ceil().max(0.0) as u64
}

/// The samples a plant step of `h` s holds its inputs over: a whole number of `dt`, or
/// `fmi2Error`.
fn plant_samples(h: f64, dt: f64) -> Result<u64> {
    let samples = (h / dt).round();
    if samples < 1.0 || (h - samples * dt).abs() > TIME_TOLERANCE * dt * samples {
        return Err(Failure::error(format!(
            "communicationStepSize {h} s must be a whole number of the plant's \
             sample_time {dt} s (its inputs are held over each sample)"
        )));
    }
    Ok(samples as u64)
}

/// The failure of a controller whose commanded force or torque (named) is not finite at
/// the sample at `t` s.
fn diverged(forces: &[(&str, f64)], t: f64) -> Option<Failure> {
    forces
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, v)| {
            Failure::error(format!(
                "the controller diverged: {name} = {v} at t = {t} s"
            ))
        })
}

/// The scenario of a table, validated (the message names the key).
fn scenario(table: &toml::Table) -> Result<Scenario> {
    let s = Scenario::from_table(table.clone()).map_err(|e| Failure::error(e.to_string()))?;
    s.validate().map_err(|e| Failure::error(e.to_string()))?;
    Ok(s)
}

/// `input x`, `parameter controller.k1`: for messages.
fn describe(v: &Variable) -> String {
    match v.slot {
        Slot::Input(_) => format!("input {}", v.name),
        Slot::Output(_) => format!("output {}", v.name),
        Slot::Parameter(_) => format!("parameter {}", v.name),
    }
}

/// The outputs in `Model`'s order: commands, actuator commands, telemetry, signals.
fn write_controller_outputs(c: &ControllerRun, cmd: &Command, tel: &Telemetry, out: &mut [f64]) {
    out[0] = cmd.f_u;
    out[1] = cmd.f_q;
    let mut i = 2;
    if c.actuators {
        let a = cmd.actuators.unwrap_or_default();
        out[2] = a.n;
        out[3] = a.delta;
        i = 4;
    }
    let mut frame = [0.0; 16];
    tel.write(&mut frame);
    for &j in &c.telemetry {
        out[i] = frame[j];
        i += 1;
    }
    c.ctrl.write_signals(&mut out[i..]);
}

/// The 3-D controller's outputs in `Model`'s order: the fin commands, then every
/// signal (the frame's, the law's).
fn write_controller3d_outputs(c: &AnyController3d<AnyPath3>, cmd: &Command3d, out: &mut [f64]) {
    out[..3].copy_from_slice(&cmd.fins.values());
    let mut i = 3;
    c.visit_signals(&mut |_, v| {
        if let Some(o) = out.get_mut(i) {
            *o = v;
        }
        i += 1;
    });
}

/// The plant's outputs: the state, then the fins' or the lagged forces' states.
fn write_plant_outputs(s: &PlantState, out: &mut [f64]) {
    out[..6].copy_from_slice(&s.vehicle.values());
    if let Some(a) = s.fins() {
        out[6..8].copy_from_slice(&a.values());
    } else if let Some(f) = s.forces() {
        out[6..8].copy_from_slice(&f.values());
    }
}
