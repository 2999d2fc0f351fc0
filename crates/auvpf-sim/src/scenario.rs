//! Scenario files (SPEC §9): TOML with the paper's defaults for every field, dotted
//! `--set KEY=VALUE` overrides, and validation that names the offending key.

use crate::error::ScenarioError;
use serde::{Deserialize, Serialize};

/// A complete scenario. Every field has a default; unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name (used for the default output directory).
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
}

impl Default for Scenario {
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
        }
    }
}

/// `[vehicle]`: the nominal model of Table 2 (SI units, names as in the paper).
#[allow(non_snake_case, missing_docs)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    pub m11: f64,
    pub m22: f64,
    pub m33: f64,
    pub d11: f64,
    pub d22: f64,
    pub d33: f64,
    pub du2: f64,
    pub du3: f64,
    pub dw2: f64,
    pub dw3: f64,
    pub dq2: f64,
    pub dq3: f64,
    pub B: f64,
    pub L: f64,
    /// Actuator limits.
    pub limits: LimitsConfig,
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self::from_params(&auvpf_core::model::VehicleParams::table2())
    }
}

impl VehicleConfig {
    fn from_params(p: &auvpf_core::model::VehicleParams) -> Self {
        Self {
            m11: p.m11,
            m22: p.m22,
            m33: p.m33,
            d11: p.d11,
            d22: p.d22,
            d33: p.d33,
            du2: p.du2,
            du3: p.du3,
            dw2: p.dw2,
            dw3: p.dw3,
            dq2: p.dq2,
            dq3: p.dq3,
            B: p.b,
            L: p.l,
            limits: LimitsConfig::default(),
        }
    }

    /// The core model.
    pub fn params(&self) -> auvpf_core::model::VehicleParams {
        auvpf_core::model::VehicleParams {
            m11: self.m11,
            m22: self.m22,
            m33: self.m33,
            d11: self.d11,
            d22: self.d22,
            d33: self.d33,
            du2: self.du2,
            du3: self.du3,
            dw2: self.dw2,
            dw3: self.dw3,
            dq2: self.dq2,
            dq3: self.dq3,
            b: self.B,
            l: self.L,
        }
    }
}

/// `[vehicle.limits]`: |F_u| ≤ F_u N, |F_q| ≤ F_q N·m.
#[allow(non_snake_case, missing_docs)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitsConfig {
    pub F_u: f64,
    pub F_q: f64,
}

impl Default for LimitsConfig {
    fn default() -> Self {
        Self {
            F_u: 2000.0,
            F_q: 2000.0,
        }
    }
}

/// `[plant]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Multipliers from the nominal model to the true plant.
    pub scale: ScaleConfig,
}

/// `[plant.scale]`: true = nominal × scale, per parameter (default 1).
#[allow(non_snake_case, missing_docs)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScaleConfig {
    pub m11: f64,
    pub m22: f64,
    pub m33: f64,
    pub d11: f64,
    pub d22: f64,
    pub d33: f64,
    pub du2: f64,
    pub du3: f64,
    pub dw2: f64,
    pub dw3: f64,
    pub dq2: f64,
    pub dq3: f64,
    pub B: f64,
    pub L: f64,
}

impl Default for ScaleConfig {
    fn default() -> Self {
        Self {
            m11: 1.0,
            m22: 1.0,
            m33: 1.0,
            d11: 1.0,
            d22: 1.0,
            d33: 1.0,
            du2: 1.0,
            du3: 1.0,
            dw2: 1.0,
            dw3: 1.0,
            dq2: 1.0,
            dq3: 1.0,
            B: 1.0,
            L: 1.0,
        }
    }
}

impl ScaleConfig {
    /// Applies the multipliers to a nominal model.
    pub fn apply(&self, p: &auvpf_core::model::VehicleParams) -> auvpf_core::model::VehicleParams {
        auvpf_core::model::VehicleParams {
            m11: p.m11 * self.m11,
            m22: p.m22 * self.m22,
            m33: p.m33 * self.m33,
            d11: p.d11 * self.d11,
            d22: p.d22 * self.d22,
            d33: p.d33 * self.d33,
            du2: p.du2 * self.du2,
            du3: p.du3 * self.du3,
            dw2: p.dw2 * self.dw2,
            dw3: p.dw3 * self.dw3,
            dq2: p.dq2 * self.dq2,
            dq3: p.dq3 * self.dq3,
            b: p.b * self.B,
            l: p.l * self.L,
        }
    }
}

/// `[initial]`: state at t = 0 (m, rad, m/s, rad/s) and the path parameter ω(0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct InitialConfig {
    pub x: f64,
    pub z: f64,
    pub theta: f64,
    pub u: f64,
    pub w: f64,
    pub q: f64,
    pub omega: f64,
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
        }
    }
}

/// `[path]`, tagged by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum PathConfig {
    /// Eq. (33).
    Step(StepConfig),
    /// Eq. (36).
    Tanh(TanhConfig),
    /// §5.3.
    Sine(SineConfig),
    /// A straight line.
    Line(LineConfig),
    /// Through waypoints.
    Waypoints(WaypointsConfig),
}

impl Default for PathConfig {
    fn default() -> Self {
        PathConfig::Tanh(TanhConfig::default())
    }
}

/// `kind = "step"`: z = `z_before` for ω ≤ `omega_step`, else `z_after` (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct StepConfig {
    pub z_before: f64,
    pub z_after: f64,
    pub omega_step: f64,
}

impl Default for StepConfig {
    fn default() -> Self {
        let p = auvpf_core::path::StepPath::paper();
        Self {
            z_before: p.z_before,
            z_after: p.z_after,
            omega_step: p.omega_step,
        }
    }
}

/// `kind = "tanh"`: z = z0[1 + amplitude·tanh((ω − center)/width)].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct TanhConfig {
    pub z0: f64,
    pub amplitude: f64,
    pub center: f64,
    pub width: f64,
}

impl Default for TanhConfig {
    fn default() -> Self {
        let p = auvpf_core::path::TanhPath::paper();
        Self {
            z0: p.z0,
            amplitude: p.amplitude,
            center: p.center,
            width: p.width,
        }
    }
}

/// `kind = "sine"`: z = z0 + amplitude·sin(wavenumber·ω).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct SineConfig {
    pub z0: f64,
    pub amplitude: f64,
    pub wavenumber: f64,
}

impl Default for SineConfig {
    fn default() -> Self {
        let p = auvpf_core::path::SinePath::paper();
        Self {
            z0: p.z0,
            amplitude: p.amplitude,
            wavenumber: p.wavenumber,
        }
    }
}

/// `kind = "line"`: through (x0, z0) m with elevation `gamma` rad (positive climbs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct LineConfig {
    pub x0: f64,
    pub z0: f64,
    pub gamma: f64,
}

impl Default for LineConfig {
    fn default() -> Self {
        Self {
            x0: 0.0,
            z0: 10.0,
            gamma: 0.0,
        }
    }
}

/// `kind = "waypoints"`: `points = [[x, z], …]` m; `smooth = true` fits a natural
/// cubic spline (curvature-continuous), `false` joins straight legs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Controller 1: the paper's ESO + NTD + back-stepping.
    #[default]
    EsoNtdBackstepping,
    /// Controller 2 (reconstruction): plain back-stepping.
    Backstepping,
    /// Controller 3 (reconstruction): fuzzy sliding mode.
    FuzzySmc,
}

impl ControllerKind {
    /// All kinds, in the paper's numbering.
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::EsoNtdBackstepping,
        ControllerKind::Backstepping,
        ControllerKind::FuzzySmc,
    ];

    /// Machine name as used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::EsoNtdBackstepping => "eso-ntd-backstepping",
            ControllerKind::Backstepping => "backstepping",
            ControllerKind::FuzzySmc => "fuzzy-smc",
        }
    }

    /// Parses a list of machine names (as given to `--controllers`), refusing unknown
    /// and repeated ones; the error is the reason, for the caller to attribute.
    pub fn parse_list(names: &[String]) -> Result<Vec<Self>, String> {
        let mut kinds = Vec::with_capacity(names.len());
        for name in names {
            let k = Self::parse(name.trim()).map_err(|e| e.to_string())?;
            if kinds.contains(&k) {
                return Err(format!("`{}` is listed twice", k.name()));
            }
            kinds.push(k);
        }
        Ok(kinds)
    }

    /// Parses a machine name.
    pub fn parse(s: &str) -> Result<Self, ScenarioError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| ScenarioError::Invalid {
                key: "controller.kind".into(),
                reason: format!(
                    "unknown controller `{s}`; expected one of: {}",
                    Self::ALL.map(|k| k.name()).join(", ")
                ),
            })
    }
}

/// `[controller]`: every controller's parameters; each uses the ones it needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// Controller kind.
    pub kind: ControllerKind,
    /// Desired surge speed u_d, m/s.
    pub u_d: f64,
    /// LOS look-ahead Δ, m.
    pub delta: f64,
    /// k1, 1/s.
    pub k1: f64,
    /// k2, 1/s.
    pub k2: f64,
    /// k3, 1/s.
    pub k3: f64,
    /// k4, 1/s.
    pub k4: f64,
    /// ESO bandwidths.
    pub eso: EsoConfig,
    /// NTD parameters.
    pub ntd: NtdConfig,
    /// Fuzzy sliding-mode parameters (Controller 3).
    pub smc: SmcConfig,
}

impl Default for ControllerConfig {
    /// Table 4.
    fn default() -> Self {
        let c = auvpf_core::controller::CommonParams::table4();
        Self {
            kind: ControllerKind::default(),
            u_d: c.u_d,
            delta: c.delta,
            k1: c.k1,
            k2: c.k2,
            k3: c.k3,
            k4: c.k4,
            eso: EsoConfig::default(),
            ntd: NtdConfig::default(),
            smc: SmcConfig::default(),
        }
    }
}

/// `[controller.eso]`: ω1…ω4, rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct EsoConfig {
    pub omega1: f64,
    pub omega2: f64,
    pub omega3: f64,
    pub omega4: f64,
}

impl Default for EsoConfig {
    /// Table 4.
    fn default() -> Self {
        let e = auvpf_core::controller::EsoNtdParams::table4().eso;
        Self {
            omega1: e.omega1,
            omega2: e.omega2,
            omega3: e.omega3,
            omega4: e.omega4,
        }
    }
}

/// `[controller.ntd]`: acceleration bound r and filter factor h (s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(missing_docs)]
pub struct NtdConfig {
    pub r: f64,
    pub h: f64,
}

impl Default for NtdConfig {
    /// Table 4.
    fn default() -> Self {
        let n = auvpf_core::controller::EsoNtdParams::table4().ntd;
        Self { r: n.r, h: n.h }
    }
}

/// `[controller.smc]`: fuzzy sliding-mode parameters (SPEC §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SmcConfig {
    /// Switching gain η_u, m/s².
    pub eta_u: f64,
    /// Switching gain η_q, rad/s².
    pub eta_q: f64,
    /// Normalisation φ_u of σ_u, m/s.
    pub phi_u: f64,
    /// Normalisation φ_q of σ_q, rad/s.
    pub phi_q: f64,
    /// Normalisation φ̇_u of σ̇_u, m/s².
    pub phi_dot_u: f64,
    /// Normalisation φ̇_q of σ̇_q, rad/s².
    pub phi_dot_q: f64,
    /// Surface slope λ, 1/s.
    pub lambda: f64,
}

impl Default for SmcConfig {
    /// SPEC §6.
    fn default() -> Self {
        let m = auvpf_core::controller::SmcParams::DEFAULT;
        Self {
            eta_u: m.eta_u,
            eta_q: m.eta_q,
            phi_u: m.phi_u,
            phi_q: m.phi_q,
            phi_dot_u: m.phi_dot_u,
            phi_dot_q: m.phi_dot_q,
            lambda: m.lambda,
        }
    }
}

/// Disturbance kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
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

/// `[disturbance]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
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

/// A scenario source: its text and where it came from (for messages).
#[derive(Debug, Clone)]
pub struct Source {
    /// File name or `builtin:NAME`.
    pub origin: String,
    /// TOML text.
    pub text: String,
}

impl Scenario {
    /// Parses TOML text, applies `KEY=VALUE` overrides, deserializes and validates.
    /// Returns the scenario and its warnings.
    pub fn load(
        source: &Source,
        overrides: &[String],
    ) -> Result<(Scenario, Vec<String>), ScenarioError> {
        let mut table: toml::Table =
            source
                .text
                .parse()
                .map_err(|e: toml::de::Error| ScenarioError::Syntax {
                    origin: source.origin.clone(),
                    message: e.to_string(),
                })?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        let scenario = Self::from_table(table)?;
        let warnings = scenario.validate()?;
        Ok((scenario, warnings))
    }

    /// Deserializes a TOML table, naming the dotted key of any error.
    pub fn from_table(table: toml::Table) -> Result<Scenario, ScenarioError> {
        let value = toml::Value::Table(table);
        serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let key = if path == "." { String::new() } else { path };
            ScenarioError::Invalid {
                key,
                reason: first_line(&e.into_inner().to_string()),
            }
        })
    }

    /// The fully resolved scenario as TOML (every default written out).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a validated scenario always serializes")
    }

    /// Number of controller samples after t = 0 (the run has `steps() + 1` samples).
    pub fn steps(&self) -> u64 {
        (self.duration / self.sample_time).round() as u64
    }

    /// Checks every physical and numerical constraint; returns warnings.
    pub fn validate(&self) -> Result<Vec<String>, ScenarioError> {
        crate::validate::validate(self)
    }
}

/// Sets `key = value` (dotted key; the value is parsed as TOML, or taken as a string).
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), ScenarioError> {
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| ScenarioError::Override {
            assignment: assignment.into(),
            reason: "expected KEY=VALUE".into(),
        })?;
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(ScenarioError::Override {
            assignment: assignment.into(),
            reason: "empty key segment".into(),
        });
    }
    let value = parse_value(raw.trim());
    if parts == ["path", "kind"] {
        forget_other_kind(table, &value);
    }
    let mut t = table;
    for (i, part) in parts[..parts.len() - 1].iter().enumerate() {
        let entry = t
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry.as_table_mut().ok_or_else(|| ScenarioError::Invalid {
            key: parts[..=i].join("."),
            reason: "is a value, not a table".into(),
        })?;
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// The message without toml's trailing "in `key`" lines (the key is named already).
pub(crate) fn first_line(message: &str) -> String {
    message
        .lines()
        .next()
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// `--set path.kind=…` to another kind drops the old kind's parameters: they belong to
/// a different path and would otherwise be refused as unknown keys of the new one.
fn forget_other_kind(table: &mut toml::Table, new_kind: &toml::Value) {
    if let Some(toml::Value::Table(path)) = table.get_mut("path") {
        if path.get("kind") != Some(new_kind) {
            path.clear();
        }
    }
}

/// TOML literal if it parses as one (`1.5`, `true`, `[1, 2]`, `"x"`), else a bare string.
fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str, overrides: &[&str]) -> Result<Scenario, ScenarioError> {
        let src = Source {
            origin: "test".into(),
            text: text.into(),
        };
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Scenario::load(&src, &o).map(|(s, _)| s)
    }

    #[test]
    fn controller_lists_refuse_unknown_and_repeated_names() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            ControllerKind::parse_list(&names(&["fuzzy-smc", " backstepping"])),
            Ok(vec![ControllerKind::FuzzySmc, ControllerKind::Backstepping])
        );
        let e = ControllerKind::parse_list(&names(&["backstepping", "backstepping"])).unwrap_err();
        assert_eq!(e, "`backstepping` is listed twice");
        let e = ControllerKind::parse_list(&names(&["pid"])).unwrap_err();
        assert!(e.contains("pid") && e.contains("fuzzy-smc"), "{e}");
    }

    #[test]
    fn empty_file_is_the_papers_defaults() {
        let s = load("", &[]).unwrap();
        assert_eq!(s, Scenario::default());
        assert_eq!(
            (s.controller.k1, s.controller.eso.omega4, s.vehicle.m33),
            (5.0, 0.5, 4061.0)
        );
        assert_eq!(s.path, PathConfig::Tanh(TanhConfig::default()));
    }

    #[test]
    fn overrides_parse_toml_values_and_bare_strings() {
        let s = load(
            "",
            &[
                "controller.k1=2",
                "controller.kind=fuzzy-smc",
                "path.kind=\"sine\"",
                "path.amplitude=3",
            ],
        )
        .unwrap();
        assert_eq!(s.controller.k1, 2.0);
        assert_eq!(s.controller.kind, ControllerKind::FuzzySmc);
        assert_eq!(
            s.path,
            PathConfig::Sine(SineConfig {
                amplitude: 3.0,
                ..SineConfig::default()
            })
        );
    }

    #[test]
    fn switching_path_kind_drops_the_old_parameters() {
        let text = "[path]\nkind = \"tanh\"\ncenter = 60.0\n";
        let s = load(text, &["path.kind=line", "path.gamma=0.1"]).unwrap();
        assert_eq!(
            s.path,
            PathConfig::Line(LineConfig {
                gamma: 0.1,
                ..LineConfig::default()
            })
        );
        // Same kind: the parameters stay.
        let s = load(text, &["path.kind=tanh"]).unwrap();
        assert_eq!(
            s.path,
            PathConfig::Tanh(TanhConfig {
                center: 60.0,
                ..TanhConfig::default()
            })
        );
    }

    #[test]
    fn errors_name_the_dotted_key() {
        let e = load("[controller.eso]\nomega5 = 1.0\n", &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("controller.eso") && e.contains("omega5"), "{e}");
        let e = load("", &["vehicle.limits.F_q=\"big\""])
            .unwrap_err()
            .to_string();
        assert!(e.contains("vehicle.limits.F_q"), "{e}");
        let e = load("", &["duration.x=1"]).unwrap_err().to_string();
        assert_eq!(e, "`duration`: invalid type: map, expected f64");
        let e = load("duration = 3.0\n", &["duration.x=1"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`duration`") && e.contains("not a table"), "{e}");
    }

    #[test]
    fn resolved_toml_round_trips() {
        let s = load(
            "[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0], [10.0, 6.0], [30.0, 4.0]]\n",
            &[],
        )
        .unwrap();
        let back = load(&s.to_toml(), &[]).unwrap();
        assert_eq!(s, back);
    }

    #[test]
    fn bad_waypoints_are_refused_with_the_key() {
        let e = load(
            "[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0], [0.0, 5.0]]\n",
            &[],
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("path.points") && e.to_string().contains("coincide"),
            "{e}"
        );
        let e = load("[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0]]\n", &[]).unwrap_err();
        assert!(e.to_string().contains("at least 2"), "{e}");
    }
}
