//! Loading a scenario: TOML text, `--set KEY=VALUE` overrides, the defaults of every key
//! the file does not state, and validation (by building the simulation).
//!
//! The defaults are a complete table (the default [`Scenario`] serialized, with the
//! path kind the file asks for), and the file is written over it
//! ([`keys::overlay`]): a key that is not in it is unknown, a value of another type is
//! refused, both naming the exact dotted key.

use crate::error::{first_line, ScenarioError};
use crate::keys;
use crate::scenario::{PathConfig, Scenario, VehicleConfig};
use crate::sensors::{SensorPreset, SensorsConfig};

/// A scenario source: its text and where it came from (for messages).
#[derive(Debug, Clone)]
pub struct Source {
    /// File name or `builtin:NAME`.
    pub origin: String,
    /// TOML text.
    pub text: String,
}

/// Keys whose value decides which other keys exist (and their defaults). `--set`s of
/// these are applied before all others, so the order of `--set`s never matters.
const SELECTORS: [&str; 3] = ["vehicle.preset", "path.kind", "sensors.preset"];

impl Scenario {
    /// Parses TOML text, applies `KEY=VALUE` overrides, fills in the defaults and
    /// validates. Returns the scenario and its warnings.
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
        apply_overrides(&mut table, overrides)?;
        let scenario = Self::from_table(table)?;
        let warnings = scenario.validate()?;
        Ok((scenario, warnings))
    }

    /// The scenario a (partial) table describes: the defaults with the table written
    /// over them. Unknown keys and wrong types are refused naming the dotted key;
    /// values are not validated (see [`Scenario::validate`]).
    pub fn from_table(table: toml::Table) -> Result<Scenario, ScenarioError> {
        let mut merged = defaults_for(&table)?;
        keys::overlay(&mut merged, table, "")?;
        serde_path_to_error::deserialize(toml::Value::Table(merged)).map_err(|e| {
            let path = e.path().to_string();
            ScenarioError::Invalid {
                key: if path == "." { String::new() } else { path },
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

    /// Checks every physical and numerical constraint by building the simulation;
    /// returns warnings for legal but doubtful values.
    pub fn validate(&self) -> Result<Vec<String>, ScenarioError> {
        // A 3-D scenario is built by its own layer (SPEC §17); its controller refuses
        // no finite start, so there is no start to name.
        if crate::three_d::is_3d(self) {
            return crate::three_d::check(self);
        }
        let warnings = crate::build::check(self)?;
        crate::admissible::check_start(self)?;
        Ok(warnings)
    }
}

/// Every key with its default, for the vehicle and path kind `table` selects.
fn defaults_for(table: &toml::Table) -> Result<toml::Table, ScenarioError> {
    let selected = |key: &str| -> Result<Option<&str>, ScenarioError> {
        keys::get(table, key)
            .map(|v| {
                v.as_str().ok_or_else(|| {
                    ScenarioError::invalid(key, format!("expected a string, got {v}"))
                })
            })
            .transpose()
    };
    let mut defaults = match selected("vehicle.preset")? {
        Some(name) => Scenario::on_vehicle(one_of(
            "vehicle.preset",
            "vehicle preset",
            name,
            VehicleConfig::presets(),
            VehicleConfig::preset,
        )?),
        None => Scenario::default(),
    };
    if let Some(name) = selected("path.kind")? {
        defaults.path = one_of(
            "path.kind",
            "path kind",
            name,
            PathConfig::kinds(),
            PathConfig::kind,
        )?;
    }
    if let Some(name) = selected("sensors.preset")? {
        let preset = crate::named::parse::<SensorPreset>(name)
            .map_err(|reason| ScenarioError::invalid("sensors.preset", reason))?;
        defaults.sensors = SensorsConfig::preset(preset);
    }
    let mut t = match toml::Value::try_from(&defaults) {
        Ok(toml::Value::Table(t)) => t,
        _ => unreachable!("the default scenario serializes to a table"),
    };
    // The optional tables of SPEC §16: keys exist (with their defaults) only in a file
    // that states them, so a file without them resolves exactly as before.
    if table.contains_key("supervisor") {
        let defaults = auvpf_core::supervisor::SupervisorParams::default();
        if let Ok(v) = toml::Value::try_from(defaults) {
            t.insert("supervisor".into(), v);
        }
    }
    // `[navigation.lateral]` likewise (the 3-D navigator's keys).
    if keys::get(table, "navigation.lateral").is_some() {
        if let (Some(toml::Value::Table(nav)), Ok(v)) = (
            t.get_mut("navigation"),
            toml::Value::try_from(crate::navigation::Lateral::default()),
        ) {
            nav.insert("lateral".into(), v);
        }
    }
    // The accelerometers and the inertial prediction likewise: absent unless stated, so
    // every scenario without them serializes and resolves as before.
    for name in crate::sensors::CHANNELS_ACC {
        if keys::get(table, &format!("sensors.{name}")).is_some() {
            let acc = SensorsConfig::preset_accelerometer(defaults.sensors.preset);
            if let (Some(toml::Value::Table(sensors)), Ok(v)) =
                (t.get_mut("sensors"), toml::Value::try_from(acc))
            {
                sensors.insert(name.into(), v);
            }
        }
    }
    if let Some(toml::Value::Table(nav)) = t.get_mut("navigation") {
        let f = auvpf_core::navigation::FilterParams::default();
        if keys::get(table, "navigation.prediction").is_some() {
            if let Ok(v) = toml::Value::try_from(f.prediction) {
                nav.insert("prediction".into(), v);
            }
        }
        if keys::get(table, "navigation.inertial").is_some() {
            if let Ok(v) = toml::Value::try_from(f.inertial) {
                nav.insert("inertial".into(), v);
            }
        }
    }
    t.insert("faults".into(), toml::Value::Array(Vec::new()));
    if let Some(toml::Value::Table(ocean)) = t.get_mut("ocean") {
        ocean.insert("current_schedule".into(), toml::Value::Array(Vec::new()));
    }
    Ok(t)
}

/// The option called `name` among `options` (named by `name_of`), or an error under
/// `key` suggesting the closest name and listing the valid ones.
fn one_of<T: Clone>(
    key: &str,
    what: &str,
    name: &str,
    options: impl IntoIterator<Item = T>,
    name_of: fn(&T) -> &'static str,
) -> Result<T, ScenarioError> {
    let options: Vec<T> = options.into_iter().collect();
    let names: Vec<&str> = options.iter().map(name_of).collect();
    options
        .iter()
        .find(|o| name_of(o) == name)
        .cloned()
        .ok_or_else(|| {
            ScenarioError::invalid(
                key,
                format!(
                    "unknown {what} `{name}`{}; expected one of: {}",
                    crate::named::did_you_mean(name, names.iter().copied()),
                    names.join(", ")
                ),
            )
        })
}

/// Applies `KEY=VALUE` assignments: first those that select a kind (`path.kind`), then the others in
/// order. Setting `path.kind` to another kind than the table's drops the old kind's
/// parameters: they belong to a different path and would be unknown keys of the new one.
pub fn apply_overrides(
    table: &mut toml::Table,
    assignments: &[String],
) -> Result<(), ScenarioError> {
    let mut parsed = Vec::with_capacity(assignments.len());
    for a in assignments {
        let (key, raw) = a.split_once('=').ok_or_else(|| ScenarioError::Override {
            assignment: a.clone(),
            reason: "expected KEY=VALUE".into(),
        })?;
        keys::split(key).map_err(|reason| ScenarioError::Override {
            assignment: a.clone(),
            reason,
        })?;
        parsed.push((key.trim(), keys::parse_value(raw.trim())));
    }
    let (selectors, others): (Vec<_>, Vec<_>) =
        parsed.into_iter().partition(|(k, _)| SELECTORS.contains(k));
    for (key, value) in selectors {
        if key == "path.kind" {
            forget_other_kind(table, &value);
        }
        keys::set(table, key, value)?;
    }
    for (key, value) in others {
        keys::set(table, key, value)?;
    }
    Ok(())
}

/// Clears `[path]` when `new_kind` differs from its kind (stated, or the default).
fn forget_other_kind(table: &mut toml::Table, new_kind: &toml::Value) {
    let default_kind = PathConfig::default().kind();
    if let Some(toml::Value::Table(path)) = table.get_mut("path") {
        let current = path
            .get("kind")
            .and_then(toml::Value::as_str)
            .unwrap_or(default_kind);
        if new_kind.as_str() != Some(current) {
            path.clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{ControllerKind, WaypointsConfig};
    use auvpf_core::path::{LinePath, SinePath, TanhPath};

    fn load(text: &str, overrides: &[&str]) -> Result<Scenario, ScenarioError> {
        let src = Source {
            origin: "test".into(),
            text: text.into(),
        };
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Scenario::load(&src, &o).map(|(s, _)| s)
    }

    #[test]
    fn empty_file_is_the_papers_defaults() {
        let s = load("", &[]).unwrap();
        assert_eq!(s, Scenario::default());
        assert_eq!(
            (
                s.controller.gains.k1,
                s.controller.eso.omega4,
                s.vehicle.model().m33
            ),
            (5.0, 0.5, 4061.0)
        );
        assert_eq!(s.path, PathConfig::Tanh(TanhPath::paper()));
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
        assert_eq!(s.controller.gains.k1, 2.0);
        assert_eq!(s.controller.kind, ControllerKind::FuzzySmc);
        assert_eq!(
            s.path,
            PathConfig::Sine(SinePath {
                amplitude: 3.0,
                ..SinePath::paper()
            })
        );
    }

    #[test]
    fn switching_path_kind_drops_the_old_parameters() {
        let text = "[path]\nkind = \"tanh\"\ncenter = 60.0\n";
        let s = load(text, &["path.kind=line", "path.gamma=0.1"]).unwrap();
        assert_eq!(
            s.path,
            PathConfig::Line(LinePath {
                gamma: 0.1,
                ..LinePath::default()
            })
        );
        // Same kind, stated or implied: the parameters stay.
        let tanh_60 = PathConfig::Tanh(TanhPath {
            center: 60.0,
            ..TanhPath::paper()
        });
        assert_eq!(load(text, &["path.kind=tanh"]).unwrap().path, tanh_60);
        assert_eq!(
            load("[path]\ncenter = 60.0\n", &["path.kind=tanh"])
                .unwrap()
                .path,
            tanh_60
        );
    }

    /// Issue 8, item 10: `--set path.wavenumber=0.3 --set path.kind=sine` kept the
    /// default wavenumber while the other order kept 0.3.
    #[test]
    fn the_order_of_sets_does_not_matter() {
        let a = load("", &["path.wavenumber=0.3", "path.kind=sine"]).unwrap();
        let b = load("", &["path.kind=sine", "path.wavenumber=0.3"]).unwrap();
        assert_eq!(a, b);
        assert_eq!(
            a.path,
            PathConfig::Sine(SinePath {
                wavenumber: 0.3,
                ..SinePath::paper()
            })
        );
    }

    #[test]
    fn errors_name_the_dotted_key() {
        let e = load("[controller.eso]\nomega5 = 1.0\n", &[])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("controller.eso.omega5") && e.contains("omega1"),
            "{e}"
        );
        let e = load("", &["vehicle.limits.F_q=\"big\""])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("`vehicle.limits.F_q`: expected a number"),
            "{e}"
        );
        let e = load("", &["duration.x=1"]).unwrap_err().to_string();
        assert_eq!(e, "`duration`: expected a number, got a table");
        let e = load("duration = 3.0\n", &["duration.x=1"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("`duration`") && e.contains("not a table"), "{e}");
        let e = load("", &["path.kind=spiral"]).unwrap_err().to_string();
        assert!(
            e.starts_with("`path.kind`: unknown path kind `spiral`"),
            "{e}"
        );
        let e = load("", &["disturbance.kind=eq53"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("disturbance.kind") && e.contains("did you mean `eq35`"),
            "{e}"
        );
        let e = load("", &["k1=3"]).unwrap_err().to_string();
        assert!(e.starts_with("`k1`: unknown key"), "{e}");
    }

    #[test]
    fn resolved_toml_round_trips() {
        let s = load(
            "[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0], [10.0, 6.0], [30.0, 4.0]]\n",
            &[],
        )
        .unwrap();
        assert_eq!(
            s.path,
            PathConfig::Waypoints(WaypointsConfig {
                points: vec![[0.0, 5.0], [10.0, 6.0], [30.0, 4.0]],
                smooth: true
            })
        );
        let back = load(&s.to_toml(), &[]).unwrap();
        assert_eq!(s, back);
    }

    /// Issue 8, item 13: a malformed waypoint named `path`, not the exact key.
    #[test]
    fn malformed_waypoints_name_the_exact_key() {
        let text = "[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0], [1.0]]\n";
        let e = load(text, &[]).unwrap_err().to_string();
        assert_eq!(e, "`path.points[1]`: expected 2 numbers, got 1");
        let text = "[path]\nkind = \"waypoints\"\npoints = [[0.0, 5.0], [1.0, true]]\n";
        let e = load(text, &[]).unwrap_err().to_string();
        assert!(
            e.starts_with("`path.points[1][1]`: expected a number"),
            "{e}"
        );
    }
}
