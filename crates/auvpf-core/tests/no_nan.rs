//! Property tests: finite input never produces NaN commands, and commands respect limits.

use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc,
    FuzzySmcParams, Measurement,
};
use auvpf_core::path::TanhPath;
use proptest::prelude::*;

fn measurement() -> impl Strategy<Value = Measurement> {
    (
        -1e3f64..1e3,
        -1e3f64..1e3,
        -10.0f64..10.0,
        -20.0f64..20.0,
        -20.0f64..20.0,
        -5.0f64..5.0,
    )
        .prop_map(|(x, z, theta, u, w, q)| Measurement {
            x,
            z,
            theta,
            u,
            w,
            q,
        })
}

fn check(ctrl: &mut impl Controller, ms: &[Measurement]) -> Result<(), TestCaseError> {
    for m in ms {
        // Moderate finite input is always usable: never refused.
        let c = ctrl.step(m);
        prop_assert!(c.is_ok(), "{:?} -> {:?}", m, c);
        let c = c.unwrap();
        prop_assert!(c.f_u.is_finite() && c.f_q.is_finite(), "{:?} -> {:?}", m, c);
        prop_assert!(c.f_u.abs() <= 2000.0 && c.f_q.abs() <= 2000.0);
        let t = ctrl.telemetry();
        prop_assert!(t.q_d.is_finite() && t.omega.is_finite() && t.v_los.is_finite());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn finite_input_finite_bounded_output(ms in proptest::collection::vec(measurement(), 1..20)) {
        let path = TanhPath::paper();
        check(&mut EsoNtdBackstepping::new(EsoNtdParams::table4(), path, 0.0).unwrap(), &ms)?;
        check(&mut Backstepping::new(BacksteppingParams::table4(), path, 0.0).unwrap(), &ms)?;
        check(&mut FuzzySmc::new(FuzzySmcParams::table4(), path, 0.0).unwrap(), &ms)?;
    }
}
