//! The variables of an FMU, derived from a scenario: one list that both the
//! `modelDescription.xml` generator ([`crate::xml`]) and the running instance
//! ([`crate::instance`]) read, so the value references an importer sees are the ones the
//! library serves.
//!
//! - Controller (`auvpf_controller`): inputs the measured state `x`, `z`, `theta`, `u`,
//!   `w`, `q` (m, rad, m/s, rad/s; SPEC §1); outputs the applied commands `F_u` (N),
//!   `F_q` (N·m), on a vehicle with actuators `n_cmd` (rad/s) and `delta_cmd` (rad), then
//!   the frame's telemetry (`Telemetry::SIGNALS`) and the law's own declared signals
//!   (`Controller::signals()`), each with its declared unit; parameters every number or
//!   boolean key of `[controller]` that the scenario's kind reads
//!   (`ControllerKind::reads`), start value the scenario's, unit and tunability as the
//!   key's group declares them (`auvpf_core::param::Keyed`, found by
//!   `ControllerConfig::key`: no list here).
//! - Plant (`auvpf_plant`): inputs the held commands `F_u`, `F_q` (and `n_cmd`,
//!   `delta_cmd`); outputs the true state `x` … `q`, the propeller and stern-plane states
//!   `n`, `delta` on a vehicle with them, and the lagged forces `F_u_act`, `F_q_act` when
//!   force-level actuators are on.
//! - A 3-D scenario (`vehicle.preset = "remus100-6dof"`, SPEC §17): the controller's
//!   inputs are the 12-state measurement `x y z phi theta psi u v w p q r` (m, rad, m/s,
//!   rad/s), its outputs the fin commands `n_cmd` (rad/s), `delta_cmd`, `delta_r_cmd`
//!   (rad), then the 3-D frame's signals (`FrameSignals`: x_F … z_e, the course errors,
//!   F_u, F_q, F_r and their commands, ω) and the law's, its parameters as above (the
//!   `controller.horizontal.*` keys among them, which the loader resolves from their
//!   vertical counterparts: parameters of their own); the plant's inputs are the three fin commands, its
//!   outputs the 12 states and the actuators' states `n`, `delta`, `delta_r`. Its
//!   current (`[ocean.current]`, `ocean.current_schedule`) lives in the plant FMU.

use auvpf_core::controller::{Controller, Telemetry};
use auvpf_core::controller3d::Controller3d;
use auvpf_core::signal::Signals;
use auvpf_core::state3d::{Fins, State3d};
use auvpf_sim::controllers::ControllerConfig;
use auvpf_sim::load::Source;
use auvpf_sim::plant::{Actuators, Forces, State};
use auvpf_sim::{build, three_d};
use auvpf_sim::{Scenario, ScenarioError};
use sha2::{Digest, Sha256};

/// Which model an FMU is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The scenario's controller.
    Controller,
    /// The scenario's true plant.
    Plant,
}

impl Role {
    /// The FMI model identifier: the name of the shared library in `binaries/linux64/`.
    pub fn model_identifier(self) -> &'static str {
        match self {
            Role::Controller => "auvpf_controller",
            Role::Plant => "auvpf_plant",
        }
    }

    /// The role named in `resources/auvpf-fmu.toml` (`controller` or `plant`).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "controller" => Some(Role::Controller),
            "plant" => Some(Role::Plant),
            _ => None,
        }
    }

    /// The name [`Role::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Role::Controller => "controller",
            Role::Plant => "plant",
        }
    }
}

/// An FMI 2.0 base type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    /// `fmi2Real` (double).
    Real,
    /// `fmi2Integer` (int).
    Integer,
    /// `fmi2Boolean` (int, 0 or 1).
    Boolean,
}

/// What a variable is to the importer, and where its value lives in the instance.
#[derive(Debug, Clone, PartialEq)]
pub enum Slot {
    /// Input number `i` (the instance's input array).
    Input(usize),
    /// Output number `i` (the instance's output array).
    Output(usize),
    /// A scenario key (`controller.eso.omega1`): a parameter, fixed after initialization
    /// unless [`Variable::tunable`].
    Parameter(String),
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// A real.
    Real(f64),
    /// An integer.
    Integer(i64),
    /// A boolean.
    Boolean(bool),
}

/// One `ScalarVariable`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The name (flat naming convention: the trajectory column or the dotted key).
    pub name: String,
    /// The value reference, numbered per type from 0.
    pub vr: u32,
    /// The base type.
    pub ty: Type,
    /// Input, output or parameter, and where the value is.
    pub slot: Slot,
    /// SI unit, if the value has one (`None` for dimensionless).
    pub unit: Option<&'static str>,
    /// A parameter a running controller can take a new value of between steps
    /// (`variability="tunable"`); false for every other variable.
    pub tunable: bool,
    /// One line on what it is.
    pub description: String,
    /// The start value (inputs, parameters, and outputs, which are `initial="exact"`).
    pub start: Start,
}

/// The variables of one FMU of one scenario.
#[derive(Debug, Clone)]
pub struct Model {
    /// Controller or plant.
    pub role: Role,
    /// The resolved scenario (every default written out) that is `resources/scenario.toml`.
    pub scenario_text: String,
    /// The scenario.
    pub scenario: Scenario,
    /// Every variable, in `ModelVariables` order.
    pub variables: Vec<Variable>,
    /// How many inputs and outputs there are.
    pub inputs: usize,
    /// See [`Model::inputs`].
    pub outputs: usize,
}

/// The unit as FMI states it: none for the dimensionless `1`.
fn unit_of(unit: &'static str) -> Option<&'static str> {
    (unit != "1" && !unit.is_empty()).then_some(unit)
}

/// The names of the outputs F_u, F_q of the telemetry, which the controller FMU gives as
/// its commands (the applied command is the telemetry's `F_u`, `F_q`).
const COMMANDS: [(&str, &str, &str); 2] = [
    (
        "F_u",
        "N",
        "Applied surge force F_u, held until the next sample",
    ),
    (
        "F_q",
        "N·m",
        "Applied pitch torque F_q, held until the next sample",
    ),
];

/// Actuator command outputs (controller) and inputs (plant).
const ACTUATOR_COMMANDS: [(&str, &str, &str); 2] = [
    ("n_cmd", "rad/s", "Propeller speed command n_cmd"),
    ("delta_cmd", "rad", "Stern-plane angle command delta_cmd"),
];

/// The state's units and meanings, in [`State::NAMES`] order.
const STATE: [(&str, &str); 6] = [
    ("m", "Position x (earth frame, forward)"),
    ("m", "Depth z (positive down)"),
    ("rad", "Pitch theta (nose-up positive)"),
    ("m/s", "Surge velocity u"),
    ("m/s", "Heave velocity w"),
    ("rad/s", "Pitch rate q"),
];

/// The 6-DOF state's units and meanings, in [`State3d::NAMES`] order (SPEC §17).
const STATE_3D: [(&str, &str); 12] = [
    ("m", "Position x (earth frame)"),
    ("m", "Position y (earth frame)"),
    ("m", "Depth z (positive down)"),
    ("rad", "Roll phi"),
    ("rad", "Pitch theta (nose-up positive)"),
    ("rad", "Yaw psi"),
    ("m/s", "Surge velocity u"),
    ("m/s", "Sway velocity v"),
    ("m/s", "Heave velocity w"),
    ("rad/s", "Roll rate p"),
    ("rad/s", "Pitch rate q"),
    ("rad/s", "Yaw rate r"),
];

/// The 6-DOF vehicle's actuators, in [`Fins::NAMES`] order.
const FINS_3D: [(&str, &str); 3] = [
    ("rad/s", "Propeller speed n"),
    ("rad", "Stern-plane angle delta"),
    ("rad", "Rudder angle delta_r"),
];

impl Model {
    /// The model of `role` for the resolved scenario TOML `text` (a run's `scenario.toml`:
    /// what `resources/scenario.toml` holds). The scenario is validated by building it.
    pub fn new(role: Role, text: &str) -> Result<Self, ScenarioError> {
        let source = Source {
            origin: "resources/scenario.toml".into(),
            text: text.into(),
        };
        let (scenario, _warnings) = Scenario::load(&source, &[])?;
        let mut b = Builder::default();
        if three_d::is_3d(&scenario) {
            b.three_d(role, &scenario)?;
            return Ok(Self {
                role,
                scenario_text: text.into(),
                scenario,
                inputs: b.inputs,
                outputs: b.outputs,
                variables: b.variables,
            });
        }
        let initial = build::initial_state(&scenario).vehicle.values();
        let actuators = scenario.vehicle.actuators().is_some();
        match role {
            Role::Controller => {
                for (i, name) in State::NAMES.iter().enumerate() {
                    let (unit, what) = STATE[i];
                    b.input(name, unit, &format!("Measured {}", lower(what)), initial[i]);
                }
                let ctrl = build::controller(&scenario)?;
                for (name, unit, what) in COMMANDS {
                    b.output(name, unit, what, 0.0);
                }
                if actuators {
                    for (name, unit, what) in ACTUATOR_COMMANDS {
                        b.output(name, unit, what, 0.0);
                    }
                }
                for s in Telemetry::SIGNALS.iter().filter(|s| !is_command(s.name)) {
                    b.output(s.name, s.unit, s.description, 0.0);
                }
                for s in ctrl.signals().iter() {
                    b.output(s.name, s.unit, s.description, 0.0);
                }
                b.parameters(&scenario);
            }
            Role::Plant => {
                for (name, unit, what) in COMMANDS {
                    b.input(name, unit, what, 0.0);
                }
                if actuators {
                    for (name, unit, what) in ACTUATOR_COMMANDS {
                        b.input(name, unit, what, 0.0);
                    }
                }
                for (i, name) in State::NAMES.iter().enumerate() {
                    let (unit, what) = STATE[i];
                    b.output(name, unit, &format!("True {}", lower(what)), initial[i]);
                }
                let state = build::initial_state(&scenario);
                if let Some(a) = state.fins() {
                    let what = ["Propeller speed n", "Stern-plane angle delta"];
                    let units = ["rad/s", "rad"];
                    for (i, (name, v)) in Actuators::COLUMNS.iter().zip(a.values()).enumerate() {
                        b.output(name, units[i], what[i], v);
                    }
                }
                if let Some(f) = state.forces() {
                    let what = [
                        "Surge force the plant feels",
                        "Pitch torque the plant feels",
                    ];
                    let units = ["N", "N·m"];
                    for (i, (name, v)) in Forces::COLUMNS.iter().zip(f.values()).enumerate() {
                        b.output(name, units[i], what[i], v);
                    }
                }
            }
        }
        Ok(Self {
            role,
            scenario_text: text.into(),
            scenario,
            inputs: b.inputs,
            outputs: b.outputs,
            variables: b.variables,
        })
    }

    /// The model's GUID: a digest of the role, the scenario text and this crate's
    /// version, as 8-4-4-4-12 hex digits in braces. `fmi2Instantiate` recomputes it from
    /// `resources/` and refuses an FMU whose description does not match.
    pub fn guid(&self) -> String {
        guid(self.role, &self.scenario_text)
    }

    /// The variable of type `ty` with value reference `vr`.
    pub fn variable(&self, ty: Type, vr: u32) -> Option<&Variable> {
        // Value references are numbered per type in order: a short scan.
        self.variables.iter().find(|v| v.ty == ty && v.vr == vr)
    }
}

/// See [`Model::guid`].
pub fn guid(role: Role, text: &str) -> String {
    let mut h = Sha256::new();
    h.update(role.name().as_bytes());
    h.update([0]);
    h.update(env!("CARGO_PKG_VERSION").as_bytes());
    h.update([0]);
    h.update(text.as_bytes());
    let d = h.finalize();
    let hex: String = d[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

fn lower(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// Whether telemetry signal `name` is one of the command outputs.
fn is_command(name: &str) -> bool {
    COMMANDS.iter().any(|(n, _, _)| *n == name)
}

/// The scenario as its TOML table.
pub(crate) fn table_of(s: &Scenario) -> toml::Table {
    match toml::Value::try_from(s) {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    }
}

/// Every non-table value below `t`, with its dotted key relative to `t`.
fn leaves(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let full = auvpf_sim::keys::join(prefix, k);
        match v {
            toml::Value::Table(sub) => leaves(sub, &full, out),
            v => out.push((full, v.clone())),
        }
    }
}

/// Numbers the variables as they are added.
#[derive(Default)]
struct Builder {
    variables: Vec<Variable>,
    inputs: usize,
    outputs: usize,
    reals: u32,
    integers: u32,
    booleans: u32,
}

impl Builder {
    /// Every number or boolean key of `[controller]` that the scenario's kind reads.
    fn parameters(&mut self, scenario: &Scenario) {
        let table = table_of(scenario);
        let reads = scenario.controller.kind.reads();
        if let Some(toml::Value::Table(c)) = table.get("controller") {
            let mut keys = Vec::new();
            leaves(c, "", &mut keys);
            for (key, value) in keys {
                if key == "kind" || !reads.contains(&key) {
                    continue;
                }
                self.parameter(&format!("controller.{key}"), &key, value);
            }
        }
    }

    /// The variables of a 3-D scenario's FMU (SPEC §17; see the module doc).
    fn three_d(&mut self, role: Role, scenario: &Scenario) -> Result<(), ScenarioError> {
        let initial = three_d::initial_state(scenario);
        match role {
            Role::Controller => {
                let state = initial.vehicle.values();
                self.list(true, &State3d::NAMES, &STATE_3D, &state, |w| {
                    format!("Measured {}", lower(w))
                });
                self.list(false, &Fins::COMMAND_NAMES, &FINS_3D, &[0.0; 3], |w| {
                    format!("{w} command, held until the next sample")
                });
                let ctrl = three_d::controller(scenario)?;
                for list in ctrl.signal_list() {
                    for s in list {
                        self.output(s.name, s.unit, s.description, 0.0);
                    }
                }
                self.parameters(scenario);
            }
            Role::Plant => {
                self.list(true, &Fins::COMMAND_NAMES, &FINS_3D, &[0.0; 3], |w| {
                    format!("{w} command, held over each sample")
                });
                let state = initial.vehicle.values();
                self.list(false, &State3d::NAMES, &STATE_3D, &state, |w| {
                    format!("True {}", lower(w))
                });
                let fins = initial.fins.values();
                self.list(false, &Fins::NAMES, &FINS_3D, &fins, str::to_string);
            }
        }
        Ok(())
    }

    /// Inputs (or outputs) `names` with their (unit, meaning) and start values, each
    /// described by `what` of its meaning.
    fn list(
        &mut self,
        input: bool,
        names: &[&str],
        meta: &[(&'static str, &str)],
        start: &[f64],
        what: impl Fn(&str) -> String,
    ) {
        for ((name, (unit, meaning)), v) in names.iter().zip(meta).zip(start) {
            if input {
                self.input(name, unit, &what(meaning), *v);
            } else {
                self.output(name, unit, &what(meaning), *v);
            }
        }
    }

    fn next(&mut self, ty: Type) -> u32 {
        let n = match ty {
            Type::Real => &mut self.reals,
            Type::Integer => &mut self.integers,
            Type::Boolean => &mut self.booleans,
        };
        *n += 1;
        *n - 1
    }

    fn input(&mut self, name: &str, unit: &'static str, what: &str, start: f64) {
        let slot = Slot::Input(self.inputs);
        self.inputs += 1;
        self.real(name, unit, what, start, slot);
    }

    fn output(&mut self, name: &str, unit: &'static str, what: &str, start: f64) {
        let slot = Slot::Output(self.outputs);
        self.outputs += 1;
        self.real(name, unit, what, start, slot);
    }

    fn real(&mut self, name: &str, unit: &'static str, what: &str, start: f64, slot: Slot) {
        let vr = self.next(Type::Real);
        self.variables.push(Variable {
            name: name.into(),
            vr,
            ty: Type::Real,
            slot,
            unit: unit_of(unit),
            tunable: false,
            description: what.into(),
            start: Start::Real(start),
        });
    }

    /// A scenario key as a parameter (numbers and booleans; text keys select a kind,
    /// which changes the variables, and arrays are not FMI scalars: both are skipped).
    fn parameter(&mut self, key: &str, relative: &str, value: toml::Value) {
        let (ty, start) = match value {
            toml::Value::Float(f) => (Type::Real, Start::Real(f)),
            toml::Value::Integer(i) => (Type::Integer, Start::Integer(i)),
            toml::Value::Boolean(b) => (Type::Boolean, Start::Boolean(b)),
            _ => return,
        };
        let declared = ControllerConfig::key(relative);
        let vr = self.next(ty);
        self.variables.push(Variable {
            name: key.into(),
            vr,
            ty,
            slot: Slot::Parameter(key.into()),
            unit: declared.and_then(|k| unit_of(k.unit)),
            tunable: declared.is_some_and(|k| k.tunable),
            description: format!("Scenario key {key}"),
            start,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolved(name: &str) -> String {
        let source = auvpf_sim::builtin::resolve(name).unwrap();
        Scenario::load(&source, &[]).unwrap().0.to_toml()
    }

    #[test]
    fn controller_variables_come_from_the_declarations() {
        let m = Model::new(Role::Controller, &resolved("uncertain")).unwrap();
        let names: Vec<&str> = m.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            &names[..8],
            ["x", "z", "theta", "u", "w", "q", "F_u", "F_q"]
        );
        let ctrl = build::controller(&m.scenario).unwrap();
        for s in Telemetry::SIGNALS.iter().chain(ctrl.signals().iter()) {
            assert_eq!(
                names.iter().filter(|n| **n == s.name).count(),
                1,
                "{} once",
                s.name
            );
        }
        // Controller 1 reads the ESO, not the SMC or the PID keys.
        assert!(names.contains(&"controller.eso.omega4"));
        assert!(!names.iter().any(|n| n.starts_with("controller.smc.")));
        assert!(!names.iter().any(|n| n.starts_with("controller.pid.")));
        let omega4 = m
            .variables
            .iter()
            .find(|v| v.name == "controller.eso.omega4")
            .unwrap();
        assert_eq!(omega4.start, Start::Real(0.5));
        assert_eq!(omega4.unit, Some("rad/s"));
        // Value references are unique per type.
        for ty in [Type::Real, Type::Integer, Type::Boolean] {
            let mut vrs: Vec<u32> = m
                .variables
                .iter()
                .filter(|v| v.ty == ty)
                .map(|v| v.vr)
                .collect();
            let n = vrs.len();
            vrs.sort();
            vrs.dedup();
            assert_eq!(vrs.len(), n);
            assert!(vrs.iter().enumerate().all(|(i, v)| *v == i as u32));
        }
    }

    #[test]
    fn a_vehicle_with_actuators_has_their_commands_and_states() {
        let c = Model::new(Role::Controller, &resolved("remus-tanh")).unwrap();
        let p = Model::new(Role::Plant, &resolved("remus-tanh")).unwrap();
        let has = |m: &Model, n: &str| m.variables.iter().any(|v| v.name == n);
        assert!(has(&c, "n_cmd") && has(&c, "delta_cmd"));
        assert!(has(&p, "n_cmd") && has(&p, "n") && has(&p, "delta"));
        let plain = Model::new(Role::Plant, &resolved("uncertain")).unwrap();
        assert!(!has(&plain, "n_cmd") && !has(&plain, "n"));
        assert_eq!((plain.inputs, plain.outputs), (2, 6));
    }

    #[test]
    fn the_guid_follows_the_scenario_and_the_role() {
        let text = resolved("uncertain");
        let a = guid(Role::Controller, &text);
        assert_eq!(a, guid(Role::Controller, &text));
        assert_ne!(a, guid(Role::Plant, &text));
        assert_ne!(
            a,
            guid(
                Role::Controller,
                &text.replace("omega4 = 0.5", "omega4 = 0.6")
            )
        );
        assert_eq!(a.len(), 38);
    }
}
