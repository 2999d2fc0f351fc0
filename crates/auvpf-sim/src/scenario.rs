//! Scenario files (SPEC §9): the types a scenario TOML file deserializes into.
//!
//! Every parameter set is the core's own type (`auvpf_core`'s `serde` feature): this
//! module only arranges them into the file's tables. Reading a file, the defaults it
//! does not state, `--set` overrides and key checking are in [`crate::load`];
//! validation is building the simulation ([`crate::build`]).

use crate::actuators::ActuatorsConfig;
pub(crate) use crate::error::first_line;
use crate::named::{self, Named};
use crate::ocean::{HullGeometry, OceanConfig};
use crate::sensors::SensorsConfig;
use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::controller::{
    BacksteppingLaw, EsoNtdLaw, EsoParams, FuzzySmcLaw, Gains, Law, NtdParams, OpenLoopLaw,
    PidDepthLaw, PidGains, ScheduleRow, SmcParams,
};
use auvpf_core::guidance::GuidanceParams;
use auvpf_core::model::VehicleParams;
use auvpf_core::path::{LinePath, SinePath, StepPath, TanhPath};
use auvpf_core::remus100::Remus100;
use auvpf_core::saturation::Limits;
use serde::{Deserialize, Serialize};

/// A complete scenario. Loading fills every field the file does not state with its
/// default ([`crate::load`]); unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name: the default output directory is `runs/<name>`, so only
    /// `A–Z a–z 0–9 _ - .`, starting with a letter or digit.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Controller sample period T, s.
    pub sample_time: f64,
    /// RK4 steps per sample period.
    pub rk4_substeps: u32,
    /// Start of the steady-state metrics window, s.
    pub steady_after: f64,
    /// The controller's nominal model and actuator limits.
    pub vehicle: VehicleConfig,
    /// How the true plant differs from the nominal model.
    pub plant: PlantConfig,
    /// Initial state.
    pub initial: InitialConfig,
    /// The path to follow.
    pub path: PathConfig,
    /// Controller choice and gains.
    pub controller: ControllerConfig,
    /// External disturbance.
    pub disturbance: DisturbanceConfig,
    /// Current and waves (SPEC §11; off by default).
    pub ocean: OceanConfig,
    /// What the controller measures (ideal by default).
    pub sensors: SensorsConfig,
    /// The estimator between the sensors and the controller (SPEC §15; none by default).
    pub navigation: crate::navigation::NavigationConfig,
    /// Force-level actuators of a force-actuated vehicle (pass-through by default);
    /// absent on a vehicle with its own actuator model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<ActuatorsConfig>,
}

impl Default for Scenario {
    /// The paper's defaults: Table 2 vehicle, Table 4 gains, tanh path, no disturbance.
    fn default() -> Self {
        Self {
            name: "custom".into(),
            description: String::new(),
            duration: 150.0,
            sample_time: 0.001,
            rk4_substeps: 1,
            steady_after: 50.0,
            vehicle: VehicleConfig::default(),
            plant: PlantConfig::default(),
            initial: InitialConfig::default(),
            path: PathConfig::default(),
            controller: ControllerConfig::default(),
            disturbance: DisturbanceConfig::default(),
            ocean: OceanConfig::default(),
            sensors: SensorsConfig::default(),
            navigation: Default::default(),
            actuators: Some(ActuatorsConfig::default()),
        }
    }
}

impl Scenario {
    /// The defaults of a scenario on `vehicle`: the paper's, with, on a vehicle with
    /// actuators, the coefficients to scale, the actuators' initial state, u_d = 1.5 m/s,
    /// Δ = 2 hull lengths, the published `pid-depth` gains and an actuator schedule.
    pub fn on_vehicle(vehicle: VehicleConfig) -> Self {
        let mut s = Scenario {
            plant: PlantConfig::for_vehicle(&vehicle),
            ..Scenario::default()
        };
        if let VehicleConfig::Remus100(_) = vehicle {
            s.initial.n = Some(0.0);
            s.initial.delta = Some(0.0);
            let c = &mut s.controller;
            c.gains.u_d = Remus100::NOMINAL_SPEED;
            c.gains.delta = 2.0 * Remus100::LENGTH;
            c.guidance.delta_min = Remus100::LENGTH;
            c.guidance.delta_max = 4.0 * Remus100::LENGTH;
            c.pid = PidGains::MSS_REMUS100;
            c.actuators = Some(Vec::new());
            s.actuators = None;
        }
        s.vehicle = vehicle;
        s
    }
}

/// `[vehicle]`, tagged by `preset`: the controller's nominal model (`vehicle.m11` …
/// `vehicle.L`, the paper's form of Eq. 2), the force limits (`[vehicle.limits]`) and,
/// on a vehicle with a propeller and stern planes, their dynamics and limits
/// (`[vehicle.actuators]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "preset", rename_all = "lowercase")]
pub enum VehicleConfig {
    /// The paper's vehicle (Table 2): forces act directly, within the limits.
    Paper(PaperVehicle),
    /// The REMUS 100 (Prestero 2001, SPEC §10): propeller and stern planes with lag, rate
    /// and angle limits, a force→actuator allocation in the controller.
    Remus100(Remus100Vehicle),
}

impl VehicleConfig {
    /// Every preset with its defaults; the first is the scenario default.
    pub fn presets() -> [VehicleConfig; 2] {
        [
            VehicleConfig::Paper(PaperVehicle::default()),
            VehicleConfig::Remus100(Remus100Vehicle::default()),
        ]
    }

    /// The `preset` key's value.
    pub fn preset(&self) -> &'static str {
        match self {
            VehicleConfig::Paper(_) => "paper",
            VehicleConfig::Remus100(_) => "remus100",
        }
    }

    /// The controller's nominal model.
    pub fn model(&self) -> &VehicleParams {
        match self {
            VehicleConfig::Paper(v) => &v.model,
            VehicleConfig::Remus100(v) => &v.model,
        }
    }

    /// The controller's nominal model, to change it.
    pub fn model_mut(&mut self) -> &mut VehicleParams {
        match self {
            VehicleConfig::Paper(v) => &mut v.model,
            VehicleConfig::Remus100(v) => &mut v.model,
        }
    }

    /// The force limits, to change them.
    pub fn limits_mut(&mut self) -> &mut Limits {
        match self {
            VehicleConfig::Paper(v) => &mut v.limits,
            VehicleConfig::Remus100(v) => &mut v.limits,
        }
    }

    /// The force limits.
    pub fn limits(&self) -> &Limits {
        match self {
            VehicleConfig::Paper(v) => &v.limits,
            VehicleConfig::Remus100(v) => &v.limits,
        }
    }

    /// The hull's length and diameter (for the wave loads).
    pub fn geometry(&self) -> &HullGeometry {
        match self {
            VehicleConfig::Paper(v) => &v.geometry,
            VehicleConfig::Remus100(v) => &v.geometry,
        }
    }

    /// The propeller and stern planes, on a vehicle that has them.
    pub fn actuators(&self) -> Option<&FinPropellerParams> {
        match self {
            VehicleConfig::Paper(_) => None,
            VehicleConfig::Remus100(v) => Some(&v.actuators),
        }
    }
}

impl Default for VehicleConfig {
    fn default() -> Self {
        VehicleConfig::Paper(PaperVehicle::default())
    }
}

/// `preset = "paper"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PaperVehicle {
    /// The nominal model, flattened into `[vehicle]` (Table 2).
    #[serde(flatten)]
    pub model: VehicleParams,
    /// Force limits.
    pub limits: Limits,
    /// Hull length and diameter (`[vehicle.geometry]`; 5.56 m × 0.604 m).
    pub geometry: HullGeometry,
}

/// `preset = "remus100"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Remus100Vehicle {
    /// The controller's nominal model, flattened into `[vehicle]`; by default the paper
    /// form derived from Prestero's coefficients at 1.5 m/s (SPEC §10).
    #[serde(flatten)]
    pub model: VehicleParams,
    /// A clip on the force commands before the allocation (2000 N and 2000 N·m by
    /// default, so it never binds: the propeller and fin limits do).
    pub limits: Limits,
    /// Propeller and stern-plane dynamics and limits.
    pub actuators: FinPropellerParams,
    /// Hull length and diameter (`[vehicle.geometry]`; 1.6 m × 0.19 m).
    pub geometry: HullGeometry,
}

impl Default for Remus100Vehicle {
    fn default() -> Self {
        Self {
            model: Remus100::PRESTERO.nominal_model(Remus100::NOMINAL_SPEED),
            limits: Limits::DEFAULT,
            actuators: FinPropellerParams::REMUS100,
            geometry: HullGeometry::remus100(),
        }
    }
}

/// `[plant]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PlantConfig {
    /// Multipliers turning the true plant's coefficients away from their defaults:
    /// `plant.scale.<key>` for every coefficient of the vehicle's true model (default 1):
    /// the paper vehicle's nominal model (`m11`, …, `L`), or REMUS's Prestero
    /// coefficients (`W`, `B`, `I_yy`, `z_g`, `X_udot`, …, `K_T`).
    pub scale: Scale,
}

impl PlantConfig {
    /// Multiplier 1 for every coefficient of the true model of `vehicle`.
    pub fn for_vehicle(vehicle: &VehicleConfig) -> Self {
        Self {
            scale: match vehicle {
                VehicleConfig::Paper(v) => Scale::ones(&v.model),
                VehicleConfig::Remus100(_) => Scale::ones(&Remus100::PRESTERO),
            },
        }
    }
}

/// Multipliers of named model coefficients, in the model's own key order: the true
/// plant's coefficient = nominal × multiplier. The keys are those of the model
/// ([`Scale::ones`]), so a coefficient added to the model is scalable with no second
/// declaration.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale(pub Vec<(String, f64)>);

impl Scale {
    /// Multiplier 1 for every key of `model`'s serialization.
    pub fn ones<T: Serialize>(model: &T) -> Self {
        let table = match toml::Value::try_from(model) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        Self(table.keys().map(|k| (k.clone(), 1.0)).collect())
    }

    /// `model` with each named coefficient multiplied; the error is the first key that
    /// is not a numeric field of `model`.
    pub fn apply<T: Serialize + serde::de::DeserializeOwned>(
        &self,
        model: &T,
    ) -> Result<T, String> {
        let Ok(toml::Value::Table(mut table)) = toml::Value::try_from(model) else {
            return Err("the model does not serialize to a table".into());
        };
        for (key, factor) in &self.0 {
            match table.get_mut(key) {
                Some(toml::Value::Float(x)) => *x *= factor,
                _ => return Err(key.clone()),
            }
        }
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| e.to_string())
    }
}

impl Default for Scale {
    fn default() -> Self {
        Self::ones(&VehicleParams::table2())
    }
}

impl Serialize for Scale {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Scale {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Scale;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of multipliers")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut a: A) -> Result<Scale, A::Error> {
                let mut entries = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, f64>()? {
                    entries.push((k, v));
                }
                Ok(Scale(entries))
            }
        }
        d.deserialize_map(Visitor)
    }
}

/// `[initial]`: state at t = 0 (m, rad, m/s, rad/s), the path parameter ω(0) and, on a
/// vehicle with actuators, the propeller speed `n` (rad/s) and stern-plane angle
/// `delta` (rad).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct InitialConfig {
    pub x: f64,
    pub z: f64,
    pub theta: f64,
    pub u: f64,
    pub w: f64,
    pub q: f64,
    pub omega: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
}

impl Default for InitialConfig {
    /// Table 4's initial state.
    fn default() -> Self {
        Self {
            x: 2.0,
            z: 11.0,
            theta: 0.0,
            u: 1.5,
            w: 0.0,
            q: 0.0,
            omega: 0.0,
            n: None,
            delta: None,
        }
    }
}

/// `[path]`, tagged by `kind`; each kind's keys are its core type's fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum PathConfig {
    /// Eq. (33): `z_before`, `z_after`, `omega_step`.
    Step(StepPath),
    /// Eq. (36): `z0`, `amplitude`, `center`, `width`.
    Tanh(TanhPath),
    /// §5.3: `z0`, `amplitude`, `wavenumber`.
    Sine(SinePath),
    /// A straight line: `x0`, `z0`, `gamma`.
    Line(LinePath),
    /// Through waypoints: `points`, `smooth`.
    Waypoints(WaypointsConfig),
}

impl PathConfig {
    /// Every kind with its default parameters; the first is the scenario default.
    pub fn kinds() -> [PathConfig; 5] {
        [
            PathConfig::Tanh(TanhPath::default()),
            PathConfig::Step(StepPath::default()),
            PathConfig::Sine(SinePath::default()),
            PathConfig::Line(LinePath::default()),
            PathConfig::Waypoints(WaypointsConfig::default()),
        ]
    }

    /// The `kind` key's value.
    pub fn kind(&self) -> &'static str {
        match self {
            PathConfig::Step(_) => "step",
            PathConfig::Tanh(_) => "tanh",
            PathConfig::Sine(_) => "sine",
            PathConfig::Line(_) => "line",
            PathConfig::Waypoints(_) => "waypoints",
        }
    }
}

impl Default for PathConfig {
    fn default() -> Self {
        PathConfig::Tanh(TanhPath::default())
    }
}

/// `kind = "waypoints"`: `points = [[x, z], …]` m; `smooth = true` fits a natural
/// cubic spline (curvature-continuous), `false` joins straight legs. Kept here, not in
/// the core, because it owns a growable list (the core never allocates).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct WaypointsConfig {
    pub points: Vec<[f64; 2]>,
    pub smooth: bool,
}

impl Default for WaypointsConfig {
    fn default() -> Self {
        Self {
            points: vec![[0.0, 10.0], [50.0, 12.0], [100.0, 9.0], [150.0, 10.0]],
            smooth: true,
        }
    }
}

/// Which controller runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ControllerKind {
    /// Controller 1: the paper's ESO + NTD + back-stepping.
    #[default]
    EsoNtdBackstepping,
    /// Controller 2 (reconstruction): plain back-stepping.
    Backstepping,
    /// Controller 3 (reconstruction): fuzzy sliding mode.
    FuzzySmc,
    /// The successive-loop depth autopilot of MSS's REMUS 100 example (SPEC §13).
    PidDepth,
    /// A schedule of forces or actuator commands (SPEC §10).
    OpenLoop,
}

impl Named for ControllerKind {
    const WHAT: &'static str = "controller";
    const ALL: &'static [Self] = &[
        ControllerKind::EsoNtdBackstepping,
        ControllerKind::Backstepping,
        ControllerKind::FuzzySmc,
        ControllerKind::PidDepth,
        ControllerKind::OpenLoop,
    ];

    /// The law's own name (`auvpf_core::controller::Law::NAME`): one source for files,
    /// the command line and telemetry.
    fn name(&self) -> &'static str {
        match self {
            ControllerKind::EsoNtdBackstepping => EsoNtdLaw::NAME,
            ControllerKind::Backstepping => BacksteppingLaw::NAME,
            ControllerKind::FuzzySmc => FuzzySmcLaw::NAME,
            ControllerKind::PidDepth => PidDepthLaw::NAME,
            ControllerKind::OpenLoop => OpenLoopLaw::<[ScheduleRow; 0]>::NAME,
        }
    }
}

named::serde_by_name!(ControllerKind);

impl ControllerKind {
    /// All kinds: the paper's three in its numbering, then pid-depth and open-loop.
    pub const ALL: &'static [ControllerKind] = <Self as Named>::ALL;

    /// The paper's three controllers.
    pub const PAPER: &'static [ControllerKind] = &[
        ControllerKind::EsoNtdBackstepping,
        ControllerKind::Backstepping,
        ControllerKind::FuzzySmc,
    ];

    /// Every path-following controller (not the open-loop driver).
    pub const CLOSED_LOOP: &'static [ControllerKind] = &[
        ControllerKind::EsoNtdBackstepping,
        ControllerKind::Backstepping,
        ControllerKind::FuzzySmc,
        ControllerKind::PidDepth,
    ];

    /// The controllers `compare` runs when none are named: on the paper's vehicle the
    /// paper's three (so the paper's tables stay as they are), elsewhere all four.
    pub fn compared_on(vehicle: &VehicleConfig) -> &'static [ControllerKind] {
        match vehicle {
            VehicleConfig::Paper(_) => Self::PAPER,
            _ => Self::CLOSED_LOOP,
        }
    }

    /// Machine name as used in files and on the command line.
    pub fn name(self) -> &'static str {
        Named::name(&self)
    }

    /// Parses a list of machine names (as given to `--controllers`), refusing unknown
    /// and repeated ones; the error is the reason, for the caller to attribute.
    pub fn parse_list(names: &[String]) -> Result<Vec<Self>, String> {
        let mut kinds = Vec::with_capacity(names.len());
        for name in names {
            let k = named::parse::<Self>(name.trim())?;
            if kinds.contains(&k) {
                return Err(format!("`{}` is listed twice", k.name()));
            }
            kinds.push(k);
        }
        Ok(kinds)
    }

    /// Parses a machine name; the error names `controller.kind`.
    pub fn parse(s: &str) -> Result<Self, crate::ScenarioError> {
        named::parse::<Self>(s).map_err(|reason| crate::ScenarioError::Invalid {
            key: "controller.kind".into(),
            reason,
        })
    }
}

/// `[controller]`: every controller's parameters; each uses the ones it needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerConfig {
    /// Controller kind.
    pub kind: ControllerKind,
    /// u_d, Δ and k1 … k4, flattened into `[controller]`.
    #[serde(flatten)]
    pub gains: Gains,
    /// ESO bandwidths.
    pub eso: EsoParams,
    /// NTD parameters.
    pub ntd: NtdParams,
    /// Fuzzy sliding-mode parameters (Controller 3).
    pub smc: SmcParams,
    /// The guidance law every path-following controller uses (LOS by default).
    pub guidance: GuidanceParams,
    /// `pid-depth` gains.
    pub pid: PidGains,
    /// The open-loop driver's force schedule `[[t, F_u, F_q], …]` (s, N, N·m).
    pub forces: Vec<[f64; 3]>,
    /// On a vehicle with actuators, the open-loop driver's actuator schedule
    /// `[[t, n, delta], …]` (s, rad/s, rad); used when `forces` is empty.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<Vec<[f64; 3]>>,
}

impl Default for ControllerConfig {
    /// Table 4 and the SPEC §6 SMC defaults; `pid-depth` scaled to the paper vehicle.
    fn default() -> Self {
        Self {
            kind: ControllerKind::default(),
            gains: Gains::default(),
            eso: EsoParams::default(),
            ntd: NtdParams::default(),
            smc: SmcParams::default(),
            guidance: GuidanceParams::default(),
            pid: PidGains::paper_vehicle(),
            forces: Vec::new(),
            actuators: None,
        }
    }
}

impl ControllerConfig {
    /// The rows of an open-loop schedule.
    pub fn rows(schedule: &[[f64; 3]]) -> Vec<ScheduleRow> {
        schedule
            .iter()
            .map(|r| ScheduleRow {
                t: r[0],
                a: r[1],
                b: r[2],
            })
            .collect()
    }
}

/// Disturbance kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DisturbanceKind {
    /// None.
    #[default]
    None,
    /// Eq. (35) forces (combine with `[plant.scale]` for the parameter perturbation).
    Eq35,
    /// §5.3 Case 1.
    Case1,
    /// §5.3 Case 2 (seeded noise).
    Case2,
}

impl Named for DisturbanceKind {
    const WHAT: &'static str = "disturbance kind";
    const ALL: &'static [Self] = &[
        DisturbanceKind::None,
        DisturbanceKind::Eq35,
        DisturbanceKind::Case1,
        DisturbanceKind::Case2,
    ];

    fn name(&self) -> &'static str {
        match self {
            DisturbanceKind::None => "none",
            DisturbanceKind::Eq35 => "eq35",
            DisturbanceKind::Case1 => "case1",
            DisturbanceKind::Case2 => "case2",
        }
    }
}

named::serde_by_name!(DisturbanceKind);

/// `[disturbance]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceConfig {
    /// Kind.
    pub kind: DisturbanceKind,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl Default for DisturbanceConfig {
    fn default() -> Self {
        Self {
            kind: DisturbanceKind::None,
            seed: 1,
        }
    }
}
