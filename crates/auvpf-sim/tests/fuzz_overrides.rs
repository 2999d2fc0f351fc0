//! Issue 20, "Done when": a property test over scenario keys and `--set` values. Every
//! key of a resolved scenario (the list is the scenario's own TOML, flattened: no key is
//! typed here) gets arbitrary values — f64 bit patterns (huge, tiny, subnormal, NaN, ±∞),
//! integers, booleans, strings — one to three at a time. Loading never panics; a
//! scenario it accepts runs (briefly) without panicking, and a run whose status is "ok"
//! has a finite state and finite applied inputs in every recorded row, whole rows, and
//! metrics that are numbers or null, never ±∞.

use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};
use proptest::prelude::*;
use std::sync::OnceLock;

/// The dotted keys of `v` (tables flattened; arrays are one key).
fn keys(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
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
        _ => out.push(prefix.to_string()),
    }
}

/// (scenario name, its keys) for three scenarios that between them have every table.
fn key_lists() -> &'static Vec<(&'static str, Vec<String>)> {
    static LISTS: OnceLock<Vec<(&'static str, Vec<String>)>> = OnceLock::new();
    LISTS.get_or_init(|| {
        ["uncertain", "remus-tanh", "ocean"]
            .into_iter()
            .map(|name| {
                let source = builtin::resolve(name).unwrap();
                let (s, _) = Scenario::load(&source, &[]).unwrap();
                let value: toml::Value = toml::from_str(&s.to_toml()).unwrap();
                let mut list = Vec::new();
                keys("", &value, &mut list);
                assert!(list.len() > 40, "{name}: only {} keys", list.len());
                (name, list)
            })
            .collect()
    })
}

/// A `--set` value as TOML text.
fn value() -> impl Strategy<Value = String> {
    let float = prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        Just(1e308),
        Just(-1e308),
        Just(5e-324),
        Just(1e-300),
        Just(0.0),
        Just(-1.0),
        (-1e3f64..1e3),
    ]
    .prop_map(|x| {
        if x.is_nan() {
            "nan".to_string()
        } else if x.is_infinite() {
            if x > 0.0 { "inf" } else { "-inf" }.to_string()
        } else {
            format!("{x:e}")
        }
    });
    prop_oneof![
        4 => float,
        1 => any::<i64>().prop_map(|i| i.to_string()),
        1 => any::<bool>().prop_map(|b| b.to_string()),
        1 => "[a-z]{0,8}".prop_map(|s| format!("\"{s}\"")),
    ]
}

fn check(scenario: usize, picks: &[(usize, String)]) -> Result<(), TestCaseError> {
    let (name, list) = &key_lists()[scenario % key_lists().len()];
    let sets: Vec<String> = picks
        .iter()
        .map(|(k, v)| format!("{}={v}", list[k % list.len()]))
        .collect();
    let source = builtin::resolve(name).unwrap();
    let Ok((mut s, _)) = Scenario::load(&source, &sets) else {
        return Ok(()); // refused: the CLI's exit 2
    };
    // Keep each case short: at most 40 samples and 4 sub-steps.
    s.duration = s.duration.min(40.0 * s.sample_time);
    s.rk4_substeps = s.rk4_substeps.min(4);
    if s.validate().is_err() {
        return Ok(());
    }
    let mut sink = MemorySink::default();
    let Ok(outcome) = run::simulate(&s, 1, &mut sink) else {
        return Ok(());
    };
    if outcome.status() != "ok" {
        return Ok(());
    }
    let width = sink.columns.len();
    prop_assert_eq!(sink.data.len() % width, 0, "{:?}: a short row", sets);
    for col in [
        "x", "z", "theta", "u", "w", "q", "F_u", "F_q", "F_u_cmd", "F_q_cmd", "z_e",
    ] {
        let v = sink.column(col).unwrap();
        prop_assert!(
            v.iter().all(|x| x.is_finite()),
            "{:?}: status ok with a non-finite {}",
            sets,
            col
        );
    }
    // A metric is a number or null (NaN here: an empty window), never ±∞.
    for (metric, v) in outcome.metrics.scalars() {
        prop_assert!(
            !v.is_infinite(),
            "{:?}: status ok with {} = {}",
            sets,
            metric,
            v
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn arbitrary_overrides_never_panic_nor_give_non_finite_ok_runs(
        scenario in 0usize..3,
        picks in proptest::collection::vec((any::<usize>(), value()), 1..4),
    ) {
        check(scenario, &picks)?;
    }
}

/// Every key of the list, one at a time, with each of the worst values.
#[test]
fn every_key_with_each_extreme_value() {
    for (i, (_, list)) in key_lists().iter().enumerate() {
        for k in 0..list.len() {
            for v in [
                "1e308", "-1e308", "5e-324", "0", "nan", "-inf", "1e18", "\"x\"",
            ] {
                check(i, &[(k, v.to_string())]).unwrap();
            }
        }
    }
}
