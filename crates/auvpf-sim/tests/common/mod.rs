//! Helpers shared by the scenario tests.
#![allow(dead_code)]

use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::{simulate, RunOutcome};
use auvpf_sim::{builtin, Scenario};

/// Loads a built-in scenario with overrides.
pub fn scenario(name: &str, overrides: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::load(&source, &overrides).unwrap().0
}

/// Runs and keeps every `every`-th sample in memory.
pub fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = simulate(s, every, &mut sink).unwrap();
    assert!(out.failure.is_none(), "{}: {:?}", s.name, out.failure);
    (out, sink)
}

/// Largest |value| of a column for t ≥ `from`.
pub fn max_abs_after(sink: &MemorySink, column: &str, from: f64) -> f64 {
    let t = sink.column("t").unwrap();
    let v = sink.column(column).unwrap();
    t.iter()
        .zip(v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max)
}
