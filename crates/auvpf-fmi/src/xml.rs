//! `modelDescription.xml` of a [`Model`] (FMI 2.0, Co-Simulation), written from its one
//! variable list.
//!
//! Outputs are `variability="discrete"` on the controller (they change at its samples)
//! and `continuous` on the plant, both `initial="exact"` with their start values (the
//! controller's commands are 0 until its first sample, the plant's state is the
//! scenario's `[initial]`), so no `InitialUnknowns` are needed. Parameters are
//! `variability="tunable"` when their key's group declares them so (gains, bandwidths:
//! a `fmi2Set…` between steps acts from the next controller sample, the law's state
//! carried over, see [`crate::instance`]) and `fixed` otherwise (structural keys and
//! initial values, read when the controller is built in `fmi2ExitInitializationMode`).

use crate::model::{Model, Role, Slot, Start, Type};
use std::collections::BTreeSet;
use std::fmt::Write;

/// Escapes text for an XML attribute.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' | '\r' | '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A real as XML text: the shortest that reads back to the same `f64`.
fn real(v: f64) -> String {
    format!("{v:?}")
}

/// The `modelDescription.xml` text of `m`.
pub fn model_description(m: &Model) -> String {
    let s = &m.scenario;
    let mut x = String::new();
    let (name, what) = match m.role {
        Role::Controller => (
            format!("auvpf controller {} ({})", s.controller.kind.name(), s.name),
            "the scenario's path-following controller, sampled every sample_time s",
        ),
        Role::Plant => (
            format!("auvpf plant {} ({})", s.vehicle.preset(), s.name),
            "the scenario's true plant (RK4 under a zero-order hold of the inputs)",
        ),
    };
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}: {}" generationTool="auvpf-fmi {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        esc(&name),
        m.guid(),
        esc(&s.description),
        what,
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#,
        m.role.model_identifier()
    );
    let units: BTreeSet<&str> = m.variables.iter().filter_map(|v| v.unit).collect();
    if !units.is_empty() {
        x.push_str("  <UnitDefinitions>\n");
        for u in units {
            let _ = writeln!(x, r#"    <Unit name="{}"/>"#, esc(u));
        }
        x.push_str("  </UnitDefinitions>\n");
    }
    x.push_str("  <LogCategories>\n");
    for (c, d) in crate::instance::LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{c}" description="{d}"/>"#);
    }
    x.push_str("  </LogCategories>\n");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0.0" stopTime="{}" stepSize="{}"/>"#,
        real(s.duration),
        real(s.sample_time)
    );
    x.push_str("  <ModelVariables>\n");
    let mut outputs = Vec::new();
    for (i, v) in m.variables.iter().enumerate() {
        let (causality, variability) = match (&v.slot, m.role) {
            (Slot::Input(_), _) => ("input", "continuous"),
            (Slot::Output(_), Role::Controller) => ("output", "discrete"),
            (Slot::Output(_), Role::Plant) => ("output", "continuous"),
            (Slot::Parameter(_), _) if v.tunable => ("parameter", "tunable"),
            (Slot::Parameter(_), _) => ("parameter", "fixed"),
        };
        if matches!(v.slot, Slot::Output(_)) {
            outputs.push(i + 1);
        }
        let initial = if matches!(v.slot, Slot::Input(_)) {
            String::new()
        } else {
            r#" initial="exact""#.into()
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            esc(&v.name),
            v.vr,
            esc(&v.description)
        );
        let unit = v
            .unit
            .map(|u| format!(r#" unit="{}""#, esc(u)))
            .unwrap_or_default();
        let _ = match (v.ty, v.start) {
            (Type::Real, Start::Real(r)) => {
                writeln!(x, r#"      <Real start="{}"{unit}/>"#, real(r))
            }
            (Type::Integer, Start::Integer(n)) => writeln!(x, r#"      <Integer start="{n}"/>"#),
            (Type::Boolean, Start::Boolean(b)) => writeln!(x, r#"      <Boolean start="{b}"/>"#),
            _ => unreachable!("a variable's start has its type"),
        };
        x.push_str("    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for i in outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    x.push_str("    </Outputs>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_indexed_in_model_variables_order() {
        let source = auvpf_sim::builtin::resolve("uncertain").unwrap();
        let text = auvpf_sim::Scenario::load(&source, &[]).unwrap().0.to_toml();
        let m = Model::new(Role::Controller, &text).unwrap();
        let xml = model_description(&m);
        // F_u is the 7th variable (after the 6 inputs) and the first output.
        assert!(xml.contains(r#"<Unknown index="7"/>"#));
        assert!(!xml.contains(r#"<Unknown index="6"/>"#));
        assert_eq!(xml.matches("<Unknown ").count(), m.outputs);
        assert!(xml.contains(r#"name="controller.eso.omega4" valueReference="#));
        assert!(xml.contains(r#"<Unit name="N·m"/>"#));
        assert!(xml.contains(&m.guid()));
    }

    /// The `unit` and `variability` the XML gives each parameter, read back from it.
    fn parameters_of(xml: &str) -> Vec<(String, Option<String>, String)> {
        let attr = |line: &str, name: &str| {
            let start = line.find(&format!(r#" {name}=""#))? + name.len() + 3;
            Some(line[start..start + line[start..].find('"')?].to_string())
        };
        let lines: Vec<&str> = xml.lines().collect();
        lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.contains(r#"causality="parameter""#))
            .map(|(i, l)| {
                (
                    attr(l, "name").unwrap(),
                    attr(lines[i + 1], "unit"),
                    attr(l, "variability").unwrap(),
                )
            })
            .collect()
    }

    #[test]
    fn every_parameter_has_its_declared_unit_and_variability() {
        use auvpf_sim::controllers::{ControllerConfig, ControllerKind};
        for preset in ["paper", "remus100"] {
            for kind in ControllerKind::all_closed_loop() {
                let source = auvpf_sim::load::Source {
                    origin: "test".into(),
                    text: format!(
                        "[vehicle]\npreset = \"{preset}\"\n[controller]\nkind = \"{}\"\n",
                        kind.name()
                    ),
                };
                let (s, _) = auvpf_sim::Scenario::load(&source, &[]).unwrap();
                let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
                let params = parameters_of(&model_description(&m));
                let n = m
                    .variables
                    .iter()
                    .filter(|v| matches!(v.slot, Slot::Parameter(_)))
                    .count();
                assert!(
                    params.len() >= 3 && params.len() == n,
                    "{preset} {}",
                    kind.name()
                );
                for (name, unit, variability) in params {
                    let key = name.strip_prefix("controller.").unwrap();
                    let declared = ControllerConfig::key(key)
                        .unwrap_or_else(|| panic!("{key} ({preset}, {}) undeclared", kind.name()));
                    assert!(!declared.unit.is_empty(), "{key} has no unit");
                    // `1` (dimensionless) is written as no unit, as FMI's default.
                    let expected = (declared.unit != "1").then(|| declared.unit.to_string());
                    assert_eq!(unit, expected, "{key}");
                    let tunable = if declared.tunable { "tunable" } else { "fixed" };
                    assert_eq!(variability, tunable, "{key}");
                }
            }
        }
    }
}
