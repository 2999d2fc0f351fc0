//! Issue 21, item 1: the core spells each parameter's key from its field
//! (`auvpf_core::key`); this test checks those spellings against the scenario file's own
//! keys. Every float key of a resolved built-in scenario (the list is the scenario's
//! TOML, flattened: no key is typed here) is set, one at a time, through
//! `Scenario::load(… --set KEY=VALUE)`, to values the core's checks refuse (negative,
//! zero, huge, subnormal; NaN is refused by the simulator before the core sees it). Every
//! refusal must name a key of that resolved scenario, so a key spelled wrongly in a check
//! fails here; most must name exactly the key that was set (the rest are checks that
//! relate two keys and name the other, e.g. `supervisor.depth_max` against
//! `depth_min`), and the core's tables must each be refused under their own keys.

use auvpf_sim::controllers::ControllerKind;
use auvpf_sim::{builtin, Scenario, ScenarioError};
use std::collections::BTreeSet;

/// The dotted keys of `v` (tables flattened; an array is one key), and which are floats.
fn keys(prefix: &str, v: &toml::Value, out: &mut Vec<(String, bool)>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                keys(&key, v, out);
            }
        }
        v => out.push((prefix.to_string(), v.is_float())),
    }
}

/// Values at least one check of each kind refuses: `positive`, `non_negative`, the
/// overflow and sampled-loop conditions.
const VALUES: [&str; 5] = ["-1.0", "0.0", "1e300", "-1e300", "5e-324"];

#[test]
fn every_refusal_names_a_key_of_the_scenario() {
    let mut failures = Vec::new();
    // Keys refused under exactly themselves, over all scenarios.
    let mut exact = BTreeSet::new();
    let (mut exact_count, mut other) = (0, BTreeSet::new());
    // Checks run only for the controller and guidance law selected: every kind of each.
    let mut cases: Vec<(&str, Vec<String>)> = Vec::new();
    for name in [
        "uncertain",
        "remus-tanh",
        "ocean-nav",
        "fault-remus-fin-loss",
    ] {
        for kind in ControllerKind::ALL {
            cases.push((name, vec![format!("controller.kind=\"{}\"", kind.name())]));
        }
        for law in ["ilos", "alos"] {
            cases.push((name, vec![format!("controller.guidance.kind=\"{law}\"")]));
        }
    }
    for (name, base) in &cases {
        let source = builtin::resolve(name).unwrap();
        // A kind the scenario cannot run as it is (open-loop needs a schedule) is skipped.
        let Ok((s, _)) = Scenario::load(&source, base) else {
            continue;
        };
        let value: toml::Value = toml::from_str(&s.to_toml()).unwrap();
        let mut list = Vec::new();
        keys("", &value, &mut list);
        // Every key and every table above one (a check may name a whole table, `initial`).
        let mut all: BTreeSet<String> = BTreeSet::new();
        for (k, _) in &list {
            let mut prefix = String::new();
            for part in k.split('.') {
                if !prefix.is_empty() {
                    prefix.push('.');
                }
                prefix.push_str(part);
                all.insert(prefix.clone());
            }
        }
        assert!(list.len() > 40, "{name}: only {} keys", list.len());
        for (key, _) in list.iter().filter(|(_, float)| *float) {
            for v in VALUES {
                let mut sets = base.clone();
                sets.push(format!("{key}={v}"));
                match Scenario::load(&source, &sets) {
                    Err(ScenarioError::Invalid { key: named, reason }) => {
                        if named == *key {
                            exact_count += 1;
                            exact.insert(named);
                        } else if all.contains(&named) {
                            other.insert((key.clone(), named));
                        } else {
                            failures.push(format!(
                                "{name} {base:?}: {key}={v} refused as `{named}`, not a key of the \
                                 scenario: {reason}"
                            ));
                        }
                    }
                    Err(e) => {
                        failures.push(format!("{name} {base:?}: {key}={v}: unexpected error {e}"))
                    }
                    Ok(_) => {}
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Each core group reports under its own keys: as many as its checks can refuse with
    // these values (a finite-only key such as `controller.smc.lambda` takes them all).
    for (table, least) in [
        ("controller.eso.", 4),
        ("controller.ntd.", 2),
        ("controller.smc.", 6),
        ("controller.pid.", 3),
        ("controller.guidance.", 5),
        ("controller.", 25),
        ("vehicle.actuators.", 5),
        ("vehicle.", 21),
        ("supervisor.", 13),
        ("navigation.", 44),
    ] {
        let n = exact.iter().filter(|k| k.starts_with(table)).count();
        assert!(
            n >= least,
            "only {n} keys of {table} refused under their own key"
        );
    }
    // The refusals that name another key are checks relating two keys (`depth_min`
    // against `depth_max`, a sensor's noise against the filter's `navigation.noise.*`).
    assert!(
        exact_count > 5000,
        "only {exact_count} refusals under the key set"
    );
    assert!(
        other.len() < 40,
        "{} pairs name another key: {other:?}",
        other.len()
    );
}
