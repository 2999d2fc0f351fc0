//! Batched runs (`auvpf_sim::batch`, issue 31 item 3) give every run the scalar run's
//! outcome bit for bit: every metric (compared as the bytes of its JSON, which prints
//! each f64 exactly), the sample count and the failure, on the in-scope `uncertain`
//! family with perturbed plants, gains, paths and initial states, and on out-of-scope
//! scenarios, which fall back to the scalar loop.

use auvpf_sim::batch::{check_lanes, lock_step, lock_step_baseline, scope, simulate_batch};
use auvpf_sim::recorder::NullSink;
use auvpf_sim::rng::Rng;
use auvpf_sim::{builtin, three_d, Scenario};

fn load(name: &str, set: &[String]) -> Scenario {
    let (s, _) = Scenario::load(&builtin::resolve(name).unwrap(), set).unwrap();
    s.validate().unwrap();
    s
}

/// What a sweep keeps of an outcome, as exact text.
fn fingerprint(o: &Result<auvpf_sim::run::RunOutcome, auvpf_sim::run::RunError>) -> String {
    match o {
        Ok(o) => format!(
            "{} {} {} {:?} {}",
            o.scenario,
            o.controller,
            o.samples,
            o.failure.as_ref().map(|f| f.to_string()),
            serde_json::to_string(&o.metrics).unwrap()
        ),
        Err(e) => format!("error {e}"),
    }
}

fn scalar(s: &Scenario) -> String {
    fingerprint(&three_d::simulate_scenario(s, u64::MAX, &mut NullSink))
}

/// `uncertain` with random plant scales, gains, ESO/NTD parameters, path, initial state.
fn perturbed(rng: &mut Rng, duration: f64) -> Scenario {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
    let set: Vec<String> = vec![
        format!("duration={duration}"),
        format!("plant.scale.m11={}", u(0.7, 1.3)),
        format!("plant.scale.m22={}", u(0.7, 1.3)),
        format!("plant.scale.m33={}", u(0.7, 1.3)),
        format!("plant.scale.d11={}", u(0.7, 1.3)),
        format!("plant.scale.d33={}", u(0.5, 1.5)),
        format!("plant.scale.L={}", u(0.5, 1.5)),
        format!("initial.z={}", u(9.0, 13.0)),
        format!("initial.theta={}", u(-0.2, 0.2)),
        format!("initial.u={}", u(0.5, 2.0)),
        format!("controller.k1={}", u(2.0, 8.0)),
        format!("controller.k2={}", u(2.0, 8.0)),
        format!("controller.k4={}", u(0.5, 2.0)),
        format!("controller.eso.omega1={}", u(10.0, 30.0)),
        format!("controller.eso.omega4={}", u(0.2, 1.0)),
        format!("controller.ntd.r={}", u(50.0, 150.0)),
        format!("path.amplitude={}", u(0.1, 0.4)),
        format!("path.center={}", u(50.0, 100.0)),
    ];
    load("uncertain", &set)
}

#[test]
fn paper_vehicle_controller1_family_is_in_scope_and_the_rest_is_not() {
    assert_eq!(scope(&load("uncertain", &[])), Ok(()));
    let none = load("uncertain", &["disturbance.kind=\"none\"".into()]);
    assert_eq!(scope(&none), Ok(()));
    for name in ["case1", "case2", "high-bandwidth"] {
        assert_eq!(scope(&load(name, &[])), Ok(()), "{name}");
    }
    for name in [
        "nominal",
        "ocean",
        "ocean-sensors",
        "remus-tanh",
        "fault-paper-fin-jam",
        "fault-paper-sensor-dropout",
    ] {
        assert!(scope(&load(name, &[])).is_err(), "{name} is not in scope");
    }
    let sub = load("uncertain", &["rk4_substeps=2".into()]);
    assert!(scope(&sub).is_err());
    let ilos = load("uncertain", &["controller.guidance.kind=\"ilos\"".into()]);
    assert!(scope(&ilos).is_err(), "another guidance law");
}

#[test]
fn lane_counts_are_checked() {
    assert_eq!(check_lanes("--lanes", 4), Ok(4));
    let e = check_lanes("--lanes", 3).unwrap_err();
    assert!(e.contains("--lanes") && e.contains("1, 2, 4, 8"), "{e}");
    assert!(check_lanes("--lanes", 0).is_err());
}

/// §5.3's cases on the sine path with random plants, gains and (Case 2) noise seeds,
/// across the 75-s switch of the disturbance: in lanes, every outcome is the scalar one.
#[test]
fn case1_and_case2_in_lanes_equal_scalar_runs_bit_for_bit() {
    let mut rng = Rng::seed(52);
    for case in ["case1", "case2"] {
        let runs: Vec<Scenario> = (0..6)
            .map(|i| {
                let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
                let set = vec![
                    "duration=90".to_string(),
                    format!("disturbance.seed={}", 3 + i),
                    format!("plant.scale.m33={}", u(0.7, 1.3)),
                    format!("plant.scale.d11={}", u(0.7, 1.3)),
                    format!("controller.k1={}", u(3.0, 7.0)),
                    format!("path.amplitude={}", u(0.5, 1.5)),
                    format!("path.wavenumber={}", u(0.05, 0.15)),
                    format!("initial.z={}", u(9.0, 12.0)),
                ];
                load(case, &set)
            })
            .collect();
        let refs: Vec<&Scenario> = runs.iter().collect();
        let expected: Vec<String> = runs.iter().map(scalar).collect();
        for lanes in [2, 4, 8] {
            let taken = lock_step(&refs[..lanes.min(6)], lanes);
            assert!(taken.iter().all(Option::is_some), "{case}, {lanes} lanes");
            let got: Vec<String> = simulate_batch(&refs, lanes)
                .iter()
                .map(fingerprint)
                .collect();
            assert_eq!(got, expected, "{case}, {lanes} lanes");
        }
    }
}

/// The baseline compilation (SSE2 on x86-64, what a CPU without AVX2 runs; the AVX2 one
/// is what the other tests exercise on this machine): 8 perturbed `uncertain` runs and 4
/// Case 2 runs across the 75-s switch, on 2, 4 and 8 lanes, every outcome the scalar one.
#[test]
fn the_baseline_instruction_set_equals_scalar_runs_bit_for_bit() {
    let mut rng = Rng::seed(77);
    let uncertain: Vec<Scenario> = (0..8).map(|_| perturbed(&mut rng, 30.0)).collect();
    let case2: Vec<Scenario> = (0..4)
        .map(|i| {
            let set = vec![
                "duration=80".to_string(),
                format!("disturbance.seed={}", 11 + i),
                format!("plant.scale.m33={}", 0.8 + 0.1 * i as f64),
            ];
            load("case2", &set)
        })
        .collect();
    for runs in [&uncertain, &case2] {
        let expected: Vec<String> = runs.iter().map(scalar).collect();
        for lanes in [2, 4, 8] {
            for (chunk, want) in runs.chunks(lanes).zip(expected.chunks(lanes)) {
                let refs: Vec<&Scenario> = chunk.iter().collect();
                let got: Vec<String> = lock_step_baseline(&refs, lanes)
                    .into_iter()
                    .map(|o| fingerprint(&Ok(o.expect("in scope, all in lanes"))))
                    .collect();
                assert_eq!(got, want, "{} lanes", lanes);
            }
        }
    }
}

/// 24 perturbed `uncertain` runs of 40 s (and the `none` disturbance), in batches of 2,
/// 4 and 8 lanes (a partial last batch included): every outcome is the scalar one.
#[test]
fn batched_runs_equal_scalar_runs_bit_for_bit() {
    let mut rng = Rng::seed(31);
    let mut runs: Vec<Scenario> = (0..21).map(|_| perturbed(&mut rng, 40.0)).collect();
    runs.push(load("uncertain", &["duration=40".into()]));
    let mut none = perturbed(&mut rng, 40.0);
    none.disturbance.kind = auvpf_sim::scenario::DisturbanceKind::None;
    runs.push(none);
    runs.push(load(
        "uncertain",
        &[
            "duration=40".into(),
            "sample_time=0.02".into(),
            "controller.ntd.h=0.02".into(),
        ],
    ));
    let expected: Vec<String> = runs.iter().map(scalar).collect();
    let refs: Vec<&Scenario> = runs.iter().collect();
    // The lanes themselves (no scalar fallback) ran every run that does not fail (one
    // perturbed plant surfaces: the scalar loop re-runs it).
    let ok: Vec<bool> = expected.iter().map(|e| e.contains(" None {")).collect();
    assert!(ok.iter().filter(|o| **o).count() >= 18, "{ok:?}");
    for lanes in [2, 4, 8] {
        for (c, chunk) in refs[..22].chunks(lanes).enumerate() {
            let taken: Vec<bool> = lock_step(chunk, lanes)
                .iter()
                .map(Option::is_some)
                .collect();
            assert_eq!(
                taken,
                ok[c * lanes..c * lanes + chunk.len()],
                "{lanes} lanes"
            );
        }
    }
    for lanes in [1, 2, 4, 8] {
        let got: Vec<String> = simulate_batch(&refs, lanes)
            .iter()
            .map(fingerprint)
            .collect();
        for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert_eq!(g, e, "run {i}, {lanes} lanes");
        }
    }
}

/// The whole 150-s `uncertain` run of the paper and a mix with out-of-scope scenarios
/// (which fall back to the scalar loop, in place) give the scalar outcomes.
#[test]
fn full_length_and_mixed_batches_equal_scalar_runs() {
    let mut rng = Rng::seed(7);
    let runs = vec![
        load("uncertain", &[]),
        load("case2", &["duration=20".into()]),
        perturbed(&mut rng, 150.0),
        load("nominal", &["duration=20".into()]),
        perturbed(&mut rng, 150.0),
    ];
    let refs: Vec<&Scenario> = runs.iter().collect();
    let got: Vec<String> = simulate_batch(&refs, 4).iter().map(fingerprint).collect();
    let taken = lock_step(&[&runs[0], &runs[2], &runs[4]], 4);
    assert!(taken.iter().all(Option::is_some));
    assert!(
        lock_step(&refs, 4).iter().all(Option::is_none),
        "a mix of paths and scopes is not one batch"
    );
    for (i, (g, s)) in got.iter().zip(&runs).enumerate() {
        assert_eq!(*g, scalar(s), "run {i}");
    }
}

/// A lane whose run fails (a surge speed whose cube overflows, so the command is not
/// finite, or a hull that surfaces) is re-run by the scalar loop: the same failure, at the same time, and its
/// neighbours in the batch are unaffected.
#[test]
fn failing_and_surfacing_lanes_report_the_scalar_failure() {
    let mut rng = Rng::seed(5);
    let runs = [
        perturbed(&mut rng, 30.0),
        load(
            "uncertain",
            &["duration=30".into(), "initial.u=1e120".into()],
        ),
        load("uncertain", &["duration=30".into(), "initial.z=0.4".into()]),
        perturbed(&mut rng, 30.0),
    ];
    let refs: Vec<&Scenario> = runs.iter().collect();
    let got: Vec<String> = simulate_batch(&refs, 4).iter().map(fingerprint).collect();
    let expected: Vec<String> = runs.iter().map(scalar).collect();
    assert_eq!(got, expected);
    let lanes: Vec<bool> = lock_step(&refs, 4).iter().map(Option::is_some).collect();
    assert_eq!(
        lanes,
        [true, false, false, true],
        "the failing lanes fall back"
    );
    assert!(expected[1].contains("diverged"), "{}", expected[1]);
    assert!(expected[2].contains("surfaced"), "{}", expected[2]);
}
