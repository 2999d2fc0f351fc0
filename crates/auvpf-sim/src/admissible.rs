//! The start of a run must be one the controller can use (issue 20, item 4:
//! `initial.z = 1e300` passed validation and the run "diverged" at t = 0).
//!
//! Every parameter has its own domain in its constructor; what remains is the
//! combination of the initial state with the path and the gains, which only the
//! controller's own first step can judge. [`check_start`] takes that step on a copy of
//! the scenario's controller at the initial state (the truth at t = 0) and refuses the
//! scenario when the controller would refuse its first measurement, naming the
//! `initial.*` key that makes it unusable.

use crate::build;
use crate::error::ScenarioError;
use crate::scenario::Scenario;
use auvpf_core::controller::{Controller, Measurement};

/// The keys of the initial state, in [`Measurement::values`] order.
const KEYS: [&str; 6] = [
    "initial.x",
    "initial.z",
    "initial.theta",
    "initial.u",
    "initial.w",
    "initial.q",
];

/// Refuses a scenario whose controller would refuse the initial state at t = 0, naming
/// the `initial.*` key: the first one whose replacement by the start of the path (x, z)
/// or by 0 (θ, u, w, q) makes the first step usable; `initial` if none alone does.
pub fn check_start(s: &Scenario) -> Result<(), ScenarioError> {
    let ctrl = build::controller(s)?;
    let m = build::initial_state(s).vehicle;
    let first = |m: &Measurement| ctrl.clone().step(m);
    let Err(rejected) = first(&m) else {
        return Ok(());
    };
    let path = build::path(s)?;
    let start = auvpf_core::path::Path::point(&path, s.initial.omega);
    let key = (0..6)
        .find(|&i| {
            let mut v = m.values();
            v[i] = match i {
                0 => start.x,
                1 => start.z,
                _ => 0.0,
            };
            v[i] != m.values()[i] && first(&Measurement::from_values(v)).is_ok()
        })
        .map_or("initial", |i| KEYS[i]);
    let value = KEYS
        .iter()
        .position(|k| *k == key)
        .map_or(String::new(), |i| {
            format!(" = {}", auvpf_core::Shown(m.values()[i]))
        });
    Err(ScenarioError::invalid(
        key,
        format!(
            "the controller cannot use the initial state{value} at t = 0: {rejected}; \
             start nearer the path"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(s: &Scenario) -> String {
        match check_start(s) {
            Err(ScenarioError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_start_the_controller_cannot_use_is_refused_by_its_key() {
        let mut s = Scenario::default();
        check_start(&s).unwrap();
        s.initial.z = 1e300;
        assert_eq!(key_of(&s), "initial.z");
        let e = check_start(&s).unwrap_err().to_string();
        assert!(e.contains("t = 0") && e.contains("would make"), "{e}");
        // The value in exponent form, not 301 digits (issue 20, item 8).
        assert!(e.contains("the initial state = 1e300 at t = 0"), "{e}");
        let mut s = Scenario::default();
        s.initial.u = 1e300;
        assert_eq!(key_of(&s), "initial.u");
        // Far but usable: 1 km below the path is a start, not an error.
        let mut s = Scenario::default();
        s.initial.z = 1000.0;
        check_start(&s).unwrap();
    }
}
