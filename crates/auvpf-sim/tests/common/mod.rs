//! Helpers shared by the scenario tests.
#![allow(dead_code)]

use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::{simulate, RunOutcome};
use auvpf_sim::{builtin, Scenario, ScenarioError};

/// Loads a built-in scenario with overrides.
pub fn scenario(name: &str, overrides: &[&str]) -> Scenario {
    let source = builtin::resolve(name).unwrap();
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::load(&source, &overrides).unwrap().0
}

/// Loading `name` with `overrides` fails: the error's key and text.
pub fn refused(name: &str, overrides: &[&str]) -> (String, String) {
    let source = builtin::resolve(name).unwrap();
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match Scenario::load(&source, &o) {
        Err(e @ ScenarioError::Invalid { .. }) => {
            let ScenarioError::Invalid { ref key, .. } = e else {
                unreachable!()
            };
            (key.clone(), e.to_string())
        }
        other => panic!("{name} {overrides:?}: expected a refusal, got {other:?}"),
    }
}

/// Runs and keeps every `every`-th sample in memory.
pub fn run(s: &Scenario, every: u64) -> (RunOutcome, MemorySink) {
    let mut sink = MemorySink::default();
    let out = simulate(s, every, &mut sink).unwrap();
    assert!(out.failure.is_none(), "{}: {:?}", s.name, out.failure);
    (out, sink)
}

/// Issue 20, item 9: "applied ≤ 2000" is the saturation's own output and cannot fail.
/// This checks what saturation must do, sample by sample: a command within the limit is
/// applied exactly, one beyond it is applied at the limit with its sign, and never
/// anything else; and the share of clipped samples is the summary's `saturation_*`
/// metric. Returns the number of clipped samples of (F_u, F_q). `sink` holds every
/// sample.
pub fn check_saturation(out: &RunOutcome, sink: &MemorySink, limit: f64) -> (usize, usize) {
    let mut clipped = [0usize; 2];
    for (i, (cmd, applied)) in [("F_u_cmd", "F_u"), ("F_q_cmd", "F_q")]
        .into_iter()
        .enumerate()
    {
        let c = sink.column(cmd).unwrap();
        let a = sink.column(applied).unwrap();
        for (k, (&c, &a)) in c.iter().zip(&a).enumerate() {
            if c.abs() <= limit {
                assert_eq!(
                    a, c,
                    "{applied} at sample {k}: a command within the limit is changed"
                );
            } else {
                assert_eq!(
                    a,
                    limit.copysign(c),
                    "{applied} at sample {k}: {c} not clipped to the limit"
                );
                clipped[i] += 1;
            }
        }
    }
    let n = sink.len() as f64;
    let m = &out.metrics;
    assert!(
        (m.saturation_f_u - clipped[0] as f64 / n).abs() < 1e-12,
        "saturation_F_u"
    );
    assert!(
        (m.saturation_f_q - clipped[1] as f64 / n).abs() < 1e-12,
        "saturation_F_q"
    );
    (clipped[0], clipped[1])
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
