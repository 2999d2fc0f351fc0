//! Scenario files (SPEC §9): the types a scenario TOML file deserializes into.
//!
//! Every parameter set is the core's own type (`auvpf_core`'s `serde` feature): this
//! module only arranges them into the file's tables. Reading a file, the defaults it
//! does not state, `--set` overrides and key checking are in [`crate::load`];
//! validation is building the simulation ([`crate::build`]).

use crate::actuators::ActuatorsConfig;
pub use crate::controllers::{ControllerConfig, ControllerKind};
pub use crate::error::first_line;
use crate::faults::FaultEvent;
use crate::named::{self, Named};
use crate::ocean::OceanConfig;
pub use crate::paths::{PathConfig, WaypointsConfig};
pub use crate::scale::Scale;
use crate::sensors::SensorsConfig;
pub use crate::vehicles::registry::VehicleConfig;
pub use crate::vehicles::{paper::PaperVehicle, remus100::Remus100Vehicle};
use auvpf_core::supervisor::SupervisorParams;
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
    /// `[supervisor]` (SPEC §16): the envelope, stale-channel and command watchdog
    /// around the controller; absent: no supervisor (today's runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supervisor: Option<SupervisorParams>,
    /// `[[faults]]` (SPEC §16): injected sensor and actuator faults; none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultEvent>,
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
            supervisor: None,
            faults: Vec::new(),
        }
    }
}

impl Scenario {
    /// The defaults of a scenario on `vehicle`: the paper's, with the vehicle's
    /// coefficients to scale and its `[controller]` defaults, and, on a vehicle with
    /// actuators, the actuators' initial state and an actuator schedule (and no
    /// force-level lags, which its own actuators replace).
    pub fn on_vehicle(vehicle: VehicleConfig) -> Self {
        let mut s = Scenario {
            plant: PlantConfig::for_vehicle(&vehicle),
            ..Scenario::default()
        };
        vehicle.controller_defaults(&mut s.controller);
        if vehicle.actuators().is_some() {
            s.initial.n = Some(0.0);
            s.initial.delta = Some(0.0);
            s.controller.schedules.actuators = Some(Vec::new());
            s.actuators = None;
        }
        if vehicle.six_dof().is_some() {
            // The 3-D start: every state stated (SPEC §17's level trim is one choice,
            // `initial.*` in the scenario files), no force-level actuators.
            let i = &mut s.initial;
            (i.n, i.delta, i.delta_r) = (Some(0.0), Some(0.0), Some(0.0));
            (i.y, i.phi, i.psi, i.v, i.p, i.r) = (
                Some(0.0),
                Some(0.0),
                Some(0.0),
                Some(0.0),
                Some(0.0),
                Some(0.0),
            );
            s.actuators = None;
        }
        s.vehicle = vehicle;
        s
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
            scale: vehicle.scale(),
        }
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
    /// The 3-D states (SPEC §17; a 3-D vehicle only): y (m), roll φ, yaw ψ (rad), sway v
    /// (m/s), roll and yaw rates p, r (rad/s), rudder angle δ_r (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psi: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta_r: Option<f64>,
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
            y: None,
            phi: None,
            psi: None,
            v: None,
            p: None,
            r: None,
            delta_r: None,
        }
    }
}

impl Scenario {
    /// The first 3-D-only key a vertical-plane scenario states, if any.
    pub fn three_d_keys(&self) -> Option<&'static str> {
        let i = &self.initial;
        if [i.y, i.phi, i.psi, i.v, i.p, i.r, i.delta_r]
            .iter()
            .any(Option::is_some)
        {
            return Some("initial");
        }
        if !self.ocean.current_schedule.is_empty() {
            return Some("ocean.current_schedule");
        }
        None
    }
}

impl ControllerKind {
    /// The controllers `compare` runs when none are named: on the paper's vehicle the
    /// paper's three (so the paper's tables stay as they are), elsewhere every
    /// path-following controller.
    pub fn compared_on(vehicle: &VehicleConfig) -> Vec<ControllerKind> {
        match vehicle {
            VehicleConfig::Paper(_) => Self::paper(),
            v if v.six_dof().is_some() => Self::all_3d(),
            _ => Self::all_closed_loop(),
        }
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
