//! Issue 20, item 4: finite parameters that gave a non-finite command at t = 0 passed
//! validation (`vehicle.m11 = 5e-324`, gains of 1e300, `controller.ntd.r = 1e300`,
//! `controller.ntd.h = 1e-300`). Each is now refused by its constructor, naming the key
//! and the reason derived from the discretisation or the arithmetic; each domain's edge
//! is accepted, so the bounds are the stated ones and no tighter.

use auvpf_core::controller::{
    Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc, FuzzySmcParams, Measurement,
};
use auvpf_core::path::TanhPath;
use auvpf_core::{ParamError, Violation};

fn build(f: impl FnOnce(&mut EsoNtdParams)) -> Result<EsoNtdBackstepping<TanhPath>, ParamError> {
    let mut p = EsoNtdParams::table4();
    f(&mut p);
    EsoNtdBackstepping::new(p, TanhPath::paper(), 0.0)
}

fn refused(f: impl FnOnce(&mut EsoNtdParams)) -> ParamError {
    match build(f) {
        Err(e) => e,
        Ok(_) => panic!("accepted"),
    }
}

/// The §5.2 start, stepped: every accepted parameter set gives a finite command.
fn first_command_is_finite(mut c: EsoNtdBackstepping<TanhPath>) {
    let m = Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    for _ in 0..3 {
        let cmd = c.step(&m).expect("a usable measurement");
        assert!(cmd.f_u.is_finite() && cmd.f_q.is_finite());
    }
}

#[test]
fn the_issues_parameters_are_refused_naming_the_key() {
    type Set = fn(&mut EsoNtdParams);
    let cases: [(&str, Set); 8] = [
        ("vehicle.m11", |p| p.common.vehicle.m11 = 5e-324),
        ("vehicle.m33", |p| p.common.vehicle.m33 = 1e-310),
        ("controller.k1", |p| p.common.gains.k1 = 1e300),
        ("controller.k2", |p| p.common.gains.k2 = 1e300),
        ("controller.k3", |p| p.common.gains.k3 = -1e300),
        ("controller.k4", |p| p.common.gains.k4 = 1e300),
        ("controller.ntd.r", |p| p.ntd.r = 1e300),
        ("controller.ntd.h", |p| p.ntd.h = 1e-300),
    ];
    for (key, set) in cases {
        let e = refused(set);
        assert_eq!(e.key, key, "{e}");
        assert!(e.to_string().starts_with(&format!("`{key}`")), "{e}");
    }
    assert_eq!(
        refused(|p| p.common.gains.u_d = 1e306).key,
        "controller.u_d"
    );
    assert_eq!(
        refused(|p| p.common.gains.delta = 1e-200).key,
        "controller.delta"
    );
    assert_eq!(
        refused(|p| p.common.gains.delta = 1e200).key,
        "controller.delta"
    );
}

#[test]
fn gains_are_bounded_by_the_sampled_loop_and_its_edge_is_accepted() {
    // T = 1 ms: |k| T < 2 ⇔ |k| < 2000 1/s.
    let e = refused(|p| p.common.gains.k4 = 2000.0);
    assert!(
        matches!(e.violation, Violation::SampledLoopDiverges { limit, .. } if limit == 2000.0),
        "{e}"
    );
    assert!(e.to_string().contains("below 2000 1/s"), "{e}");
    build(|p| p.common.gains.k4 = 1999.0).unwrap();
    build(|p| p.common.gains.k1 = -1999.0).unwrap();
    assert!(build(|p| {
        p.common.sample_time = 0.01;
        p.common.gains.k1 = 200.0;
        p.eso.omega1 = 10.0;
        p.eso.omega2 = 10.0;
        p.eso.omega3 = 10.0;
        p.ntd.h = 0.02;
    })
    .is_err());
}

#[test]
fn the_ntd_domain_is_its_linear_zone_and_fhans_arithmetic() {
    // h ≤ T/2 refused, just above accepted.
    assert_eq!(refused(|p| p.ntd.h = 0.0005).key, "controller.ntd.h");
    first_command_is_finite(build(|p| p.ntd.h = 0.000_500_1).unwrap());
    // r·h² ≤ √MAX accepted at the edge (r = 1.3e158 at h = 0.01), refused beyond.
    first_command_is_finite(build(|p| p.ntd.r = 1.3e158).unwrap());
    assert_eq!(refused(|p| p.ntd.r = 1.4e158).key, "controller.ntd.r");
    // r·h² below the least normal number: r = 1e-305 at h = 0.01 gives 1e-309.
    assert_eq!(refused(|p| p.ntd.r = 1e-305).key, "controller.ntd.r");
    first_command_is_finite(build(|p| p.ntd.r = 1e-300).unwrap());
}

#[test]
fn masses_are_refused_only_where_the_model_overflows() {
    // m22/m11 = 2133/m11 overflows below 2133/MAX ≈ 1.19e-305.
    assert_eq!(
        refused(|p| p.common.vehicle.m11 = 1e-306).key,
        "vehicle.m11"
    );
    first_command_is_finite(build(|p| p.common.vehicle.m11 = 1e-300).unwrap());
    first_command_is_finite(build(|p| p.common.vehicle.m11 = 1e300).unwrap());
}

#[test]
fn every_controller_shares_the_common_domains() {
    let mut p = FuzzySmcParams::table4();
    p.common.gains.k2 = 1e300;
    let e = FuzzySmc::new(p, TanhPath::paper(), 0.0).unwrap_err();
    assert_eq!(e.key, "controller.k2");
}
