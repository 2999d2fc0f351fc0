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
        let c = ctrl.step(m);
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

fn measurement3d() -> impl Strategy<Value = auvpf_core::controller3d::Measurement3d> {
    (
        proptest::array::uniform3(-1e3f64..1e3),
        proptest::array::uniform3(-1.5f64..1.5),
        proptest::array::uniform3(-20.0f64..20.0),
        proptest::array::uniform3(-5.0f64..5.0),
    )
        .prop_map(|(p, a, v, w)| auvpf_core::controller3d::Measurement3d {
            x: p[0],
            y: p[1],
            z: p[2],
            phi: a[0],
            theta: a[1],
            psi: 4.0 * a[2],
            u: v[0],
            v: v[1],
            w: v[2],
            p: w[0],
            q: w[1],
            r: w[2],
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// The 3-D controllers: finite commands within the actuators' limits, finite signals.
    #[test]
    fn three_d_finite_input_finite_bounded_output(
        ms in proptest::collection::vec(measurement3d(), 1..20),
    ) {
        use auvpf_core::controller3d::{
            Controller3d, EsoNtd3d, EsoNtd3dParams, PidDepthHeading, PidDepthHeadingParams,
        };
        use auvpf_core::path3::Helix;
        let a = auvpf_core::allocation3d::SixDofActuatorParams::REMUS100;
        let mut c1 = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
        let mut c2 = PidDepthHeading::new(PidDepthHeadingParams::remus100(), Helix::remus(), 0.0).unwrap();
        let controllers: [&mut dyn Controller3d; 2] = [&mut c1, &mut c2];
        for c in controllers {
            for m in &ms {
                let cmd = c.step(m);
                let f = cmd.fins;
                prop_assert!([cmd.f_u, cmd.f_q, cmd.f_r, f.n, f.delta_s, f.delta_r].iter().all(|v| v.is_finite()), "{:?} -> {:?}", m, cmd);
                prop_assert!(f.n.abs() <= a.n_max && f.delta_s.abs() <= a.delta_max && f.delta_r.abs() <= a.delta_max);
                let mut finite = true;
                c.visit_signals(&mut |_, v| finite &= v.is_finite());
                prop_assert!(finite, "a signal is not finite for {:?}", m);
            }
        }
    }
}
