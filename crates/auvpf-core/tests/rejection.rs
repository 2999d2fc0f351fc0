//! Issue 20, item 3: a measurement the controller cannot use is refused and does not
//! poison the state. Before the fix, five good steps, one with u = 1e308 and 10 000 good
//! ones gave (0, 0) commands and NaN telemetry for good (z = 1e308 stuck at (2000, 0)).
//!
//! The property, over arbitrary f64 bit patterns (NaN payloads, ±∞, subnormals, huge
//! and tiny finite values) in one field or in all six, for every controller and
//! guidance law: a step either returns finite commands within the limits with finite
//! telemetry, or refuses the sample naming a measurement field or an internal signal
//! and leaves the controller exactly as a twin that never saw the sample: the next good
//! measurements give bit-identical commands and telemetry on both.

use auvpf_core::allocation::{FinPropeller, FinPropellerParams};
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, CommonParams, Controller, EsoNtdBackstepping, EsoNtdParams,
    FuzzySmc, FuzzySmcParams, Measurement, PidDepth, PidDepthParams, PidGains, Rejected,
};
use auvpf_core::guidance::{GuidanceKind, GuidanceParams};
use auvpf_core::path::TanhPath;
use auvpf_core::remus100::Remus100;
use proptest::prelude::*;

fn good(k: usize) -> Measurement {
    let t = k as f64 * 1e-3;
    Measurement {
        x: 2.0 + 2.0 * t,
        z: 11.0 + 0.1 * (t * 3.0).sin(),
        theta: 0.02 * t.cos(),
        u: 1.5 + 0.01 * t,
        w: 0.01 * (2.0 * t).sin(),
        q: 0.001 * t.cos(),
    }
}

fn with_guidance(kind: GuidanceKind) -> CommonParams {
    let mut c = CommonParams::table4();
    c.guidance = GuidanceParams {
        kind,
        ..GuidanceParams::DEFAULT
    };
    c
}

fn remus_common() -> CommonParams {
    let mut c = CommonParams::table4();
    c.vehicle = Remus100::PRESTERO.nominal_model(1.5);
    c.gains.u_d = 1.5;
    c.allocation =
        Some(FinPropeller::new(&Remus100::PRESTERO, &FinPropellerParams::REMUS100).unwrap());
    c
}

/// Every controller kind once, Controller 1 also with ILOS and ALOS, and one on a
/// vehicle with actuators.
fn controllers() -> Vec<Box<dyn Controller>> {
    let path = TanhPath::paper();
    let c1 = |common| EsoNtdParams {
        common,
        ..EsoNtdParams::table4()
    };
    vec![
        Box::new(EsoNtdBackstepping::new(EsoNtdParams::table4(), path, 0.0).unwrap()),
        Box::new(
            EsoNtdBackstepping::new(c1(with_guidance(GuidanceKind::Ilos)), path, 0.0).unwrap(),
        ),
        Box::new(
            EsoNtdBackstepping::new(c1(with_guidance(GuidanceKind::Alos)), path, 0.0).unwrap(),
        ),
        Box::new(EsoNtdBackstepping::new(c1(remus_common()), path, 0.0).unwrap()),
        Box::new(Backstepping::new(BacksteppingParams::table4(), path, 0.0).unwrap()),
        Box::new(FuzzySmc::new(FuzzySmcParams::table4(), path, 0.0).unwrap()),
        Box::new(
            PidDepth::new(
                PidDepthParams {
                    common: remus_common(),
                    pid: PidGains::MSS_REMUS100,
                },
                path,
                0.0,
            )
            .unwrap(),
        ),
    ]
}

/// A twin of `ctrl` for comparison (the boxed controllers are rebuilt and replayed).
fn replay(index: usize, steps: &[Measurement]) -> Box<dyn Controller> {
    let mut c = controllers().swap_remove(index);
    for m in steps {
        c.step(m).unwrap();
    }
    c
}

/// The controller's declared signals (guidance state, law signals) at its last step.
fn signals(c: &dyn Controller) -> ([f64; 16], usize) {
    let mut out = [0.0; 16];
    let n = c.write_signals(&mut out);
    (out, n)
}

/// Debug text compares bit patterns (NaN q_d of laws without one, −0.0 vs 0.0) exactly:
/// the frame's telemetry and the declared signals.
fn snapshot(c: &dyn Controller) -> String {
    let (s, n) = signals(c);
    format!("{:?} {:?}", c.telemetry(), &s[..n])
}

fn check_sample(bad: Measurement) -> Result<(), TestCaseError> {
    let warmup: Vec<_> = (0..5).map(good).collect();
    for (i, name) in (0..controllers().len()).zip(controllers().iter().map(|c| c.name())) {
        let mut ctrl = replay(i, &warmup);
        let before = snapshot(ctrl.as_ref());
        match ctrl.step(&bad) {
            Ok(cmd) => {
                prop_assert!(
                    cmd.f_u.is_finite() && cmd.f_q.is_finite(),
                    "{name}: {bad:?} accepted with {cmd:?}"
                );
                match cmd.actuators {
                    // Forces are limited; on a vehicle with actuators the actuator
                    // commands are (their forces grow with u² and are not limited).
                    None => prop_assert!(cmd.f_u.abs() <= 2000.0 && cmd.f_q.abs() <= 2000.0),
                    Some(a) => {
                        let p = FinPropellerParams::REMUS100;
                        prop_assert!(a.n.abs() <= p.n_max && a.delta.abs() <= p.delta_max);
                    }
                }
                let t = ctrl.telemetry();
                let finite = [t.x_e, t.z_e, t.v_e, t.v_los, t.f_u_cmd, t.f_q_cmd, t.omega]
                    .iter()
                    .all(|v| v.is_finite());
                prop_assert!(finite, "{name}: {bad:?} accepted with telemetry {t:?}");
                let (mut o, n) = signals(ctrl.as_ref());
                let o = &mut o[..n];
                prop_assert!(o.iter().all(|v| v.is_finite()), "{name}: {o:?}");
                // Whatever an accepted outlier did to the state, later good samples are
                // either used with finite commands or refused: never a NaN "ok".
                for k in 5..50 {
                    if let Ok(c) = ctrl.step(&good(k)) {
                        prop_assert!(c.f_u.is_finite() && c.f_q.is_finite(), "{name}: {c:?}");
                    }
                }
            }
            Err(r) => {
                prop_assert_eq!(snapshot(ctrl.as_ref()), before.clone(), "{}: {}", name, r);
                if bad.is_finite() {
                    prop_assert!(matches!(r, Rejected::Unusable { .. }), "{name}: {r}");
                    prop_assert!(!r.value().is_finite(), "{name}: {r}");
                } else {
                    let Rejected::NonFinite { key, value } = r else {
                        return Err(TestCaseError::fail(format!("{name}: {r}")));
                    };
                    let field = key.strip_prefix("measurement.").unwrap();
                    let i = ["x", "z", "theta", "u", "w", "q"]
                        .iter()
                        .position(|f| *f == field)
                        .unwrap();
                    prop_assert_eq!(value.to_bits(), bad.values()[i].to_bits());
                    // The first non-finite field is named.
                    prop_assert!(bad.values()[..i].iter().all(|v| v.is_finite()));
                }
                // The twin never saw the refused sample: the same good samples give the
                // same bits on both.
                let mut twin = replay(i, &warmup);
                for k in 5..200 {
                    let (a, b) = (ctrl.step(&good(k)), twin.step(&good(k)));
                    prop_assert_eq!(format!("{a:?}"), format!("{b:?}"), "{} at {}", name, k);
                    prop_assert!(a.is_ok(), "{name}: good sample {k} refused: {a:?}");
                    prop_assert_eq!(snapshot(ctrl.as_ref()), snapshot(twin.as_ref()));
                }
            }
        }
    }
    Ok(())
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e308),
        Just(1e154),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn one_arbitrary_field_is_used_or_refused_without_a_trace(
        field in 0usize..6,
        value in any_f64(),
    ) {
        let mut v = good(5).values();
        v[field] = value;
        check_sample(Measurement::from_values(v))?;
    }

    #[test]
    fn six_arbitrary_fields_are_used_or_refused_without_a_trace(
        v in proptest::array::uniform6(any_f64()),
    ) {
        check_sample(Measurement::from_values(v))?;
    }
}

/// The issue's own sequence: 5 good steps, u = 1e308 (then z = 1e308), 10 000 good
/// steps: refused by Controller 1 (and by every controller that refuses it), and the
/// 10 000 commands are bit for bit those of a controller that never saw it.
#[test]
fn a_huge_measurement_is_refused_and_the_next_good_ones_continue() {
    for field in [3, 1] {
        let mut v = good(5).values();
        v[field] = 1e308;
        let bad = Measurement::from_values(v);
        let warmup: Vec<_> = (0..5).map(good).collect();
        for i in 0..controllers().len() {
            let mut ctrl = replay(i, &warmup);
            let mut twin = replay(i, &warmup);
            let r = ctrl.step(&bad);
            if i == 0 {
                assert!(matches!(r, Err(Rejected::Unusable { .. })), "{r:?}");
            }
            if r.is_ok() {
                continue; // used, with finite commands: the property tests cover it
            }
            for k in 5..10_005 {
                let (a, b) = (ctrl.step(&good(k)).unwrap(), twin.step(&good(k)).unwrap());
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{} at {k}", ctrl.name());
            }
            assert!(ctrl.telemetry().f_q.is_finite());
        }
    }
}

#[test]
fn messages_name_the_field_or_the_signal() {
    let mut c = EsoNtdBackstepping::new(EsoNtdParams::table4(), TanhPath::paper(), 0.0).unwrap();
    let r = c
        .step(&Measurement {
            w: f64::NAN,
            ..good(0)
        })
        .unwrap_err();
    assert_eq!(r.key(), "measurement.w");
    assert_eq!(
        r.to_string(),
        "`measurement.w` = NaN is not a finite number"
    );
    let r = c
        .step(&Measurement {
            u: 1e308,
            ..good(0)
        })
        .unwrap_err();
    assert_eq!(r.to_string(), "the measurement would make `F_u_cmd` = NaN");
}

/// A refused first sample leaves every controller un-started: the first usable one then
/// initialises it (Controller 1's observers and NTD at that measurement), bit for bit as
/// on a controller that never saw the refused one.
#[test]
fn a_refused_first_sample_leaves_the_controller_unstarted() {
    for (i, bad) in [(3, 1e308), (1, 1e308), (0, f64::NAN)] {
        let mut v = good(0).values();
        v[i] = bad;
        for index in 0..controllers().len() {
            let mut ctrl = controllers().swap_remove(index);
            let mut twin = controllers().swap_remove(index);
            if ctrl.step(&Measurement::from_values(v)).is_ok() {
                continue;
            }
            for k in 0..100 {
                let (a, b) = (ctrl.step(&good(k)), twin.step(&good(k)));
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "{} at {k}", ctrl.name());
                assert_eq!(snapshot(ctrl.as_ref()), snapshot(twin.as_ref()));
            }
        }
    }
}
