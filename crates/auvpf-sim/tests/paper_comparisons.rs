//! The paper's comparative claims (§5.1, §5.2), tested on our *reconstructions* of its
//! baselines (SPEC §6). A claim that does not hold for the reconstructions is kept as an
//! ignored test with the measured numbers, and reported in the README; the baselines are
//! not tuned to make a claim hold.

use crate::common;
use auvpf_sim::metrics::Metrics;
use common::{run, scenario};

fn metrics(name: &str, kind: &str) -> Metrics {
    let set = format!("controller.kind=\"{kind}\"");
    run(&scenario(name, &[&set]), 1000).0.metrics
}

#[test]
#[ignore = "does not hold for the reconstruction: on `nominal` Controller 2 settles slightly sooner \
            (27.48 s vs 28.32 s from the start, 26.95 s vs 27.95 s after the step); see README"]
fn nominal_controller1_settles_sooner_than_controller2() {
    // §5.1: "Controller 1 has a shorter convergent time in position tracking than Controller 2".
    let (c1, c2) = (
        metrics("nominal", "eso-ntd-backstepping"),
        metrics("nominal", "backstepping"),
    );
    let pre = |m: &Metrics| m.settling_time_z_e_pre_step.unwrap();
    let post = |m: &Metrics| m.settling_time_z_e_post_step.unwrap();
    assert!(
        pre(&c1) < pre(&c2),
        "from the start: {} vs {}",
        pre(&c1),
        pre(&c2)
    );
    assert!(
        post(&c1) < post(&c2),
        "after the step: {} vs {}",
        post(&c1),
        post(&c2)
    );
}

#[test]
fn nominal_baselines_converge() {
    // Sanity of the reconstructions: both settle into the 0.05 m band before and after the step.
    for kind in ["backstepping", "fuzzy-smc"] {
        let m = metrics("nominal", kind);
        let pre = m
            .settling_time_z_e_pre_step
            .unwrap_or_else(|| panic!("{kind} never settled before the step"));
        let post = m
            .settling_time_z_e_post_step
            .unwrap_or_else(|| panic!("{kind} never settled after the step"));
        assert!(pre < 60.0 && post < 60.0, "{kind}: {pre} / {post}");
        assert!(
            m.u_err.steady_max_abs.unwrap() < 0.01,
            "{kind}: surge speed did not converge"
        );
    }
}

#[test]
fn uncertain_controller1_beats_controller3_in_steady_state() {
    // §5.2: "Controller 1 has superior path-following accuracy and smaller steady-state error
    // than Controller 3".
    let c1 = metrics("uncertain", "eso-ntd-backstepping");
    let c3 = metrics("uncertain", "fuzzy-smc");
    let (max1, max3) = (
        c1.z_e.steady_max_abs.unwrap(),
        c3.z_e.steady_max_abs.unwrap(),
    );
    let (rms1, rms3) = (c1.z_e.steady_rms.unwrap(), c3.z_e.steady_rms.unwrap());
    assert!(max1 < max3, "steady max |z_e|: {max1} vs {max3}");
    assert!(rms1 < rms3, "steady rms z_e: {rms1} vs {rms3}");
}

#[test]
fn uncertain_all_three_stable_and_within_limits() {
    for kind in ["eso-ntd-backstepping", "backstepping", "fuzzy-smc"] {
        let set = format!("controller.kind=\"{kind}\"");
        let (out, sink) = run(&scenario("uncertain", &[&set]), 1);
        assert!(out.failure.is_none());
        // Bounded errors: the path stays within a few metres and the speed near u_d.
        assert!(out.metrics.z_e.steady_max_abs.unwrap() < 1.0, "{kind}");
        assert!(out.metrics.u_err.steady_max_abs.unwrap() < 0.5, "{kind}");
        let (_, q) = common::check_saturation(&out, &sink, 2000.0);
        assert!(q > 0, "{kind}: the 3.5 m start never saturated F_q");
    }
}
