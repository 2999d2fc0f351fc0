//! The paper's scenarios (SPEC §7) with Controller 1: the closed-loop properties the
//! paper reports, checked on every sample.

use crate::common;
use common::{max_abs_after, run, scenario};

#[test]
fn uncertain_holds_depth_and_speed_after_50s() {
    // §5.2: under Eq. (35) and a perturbed plant the errors converge to a narrow band.
    let (out, sink) = run(&scenario("uncertain", &[]), 1);
    let z = max_abs_after(&sink, "z_e", 50.0);
    assert!(z < 0.01, "max |z_e| for t >= 50 s = {z}");
    let u = sink.column("u").unwrap();
    let t = sink.column("t").unwrap();
    let du = t
        .iter()
        .zip(&u)
        .filter(|(t, _)| **t >= 50.0)
        .map(|(_, u)| (u - 2.0).abs())
        .fold(0.0, f64::max);
    assert!(du < 0.01, "max |u - u_d| for t >= 50 s = {du}");
    // The streaming metrics agree with the recorded samples (every sample recorded here).
    assert_eq!(out.metrics.z_e.steady_max_abs, Some(z));
    assert_eq!(out.metrics.u_err.steady_max_abs, Some(du));
}

#[test]
fn case1_holds_depth_after_50s() {
    let (out, _) = run(&scenario("case1", &[]), 1000);
    let z = out.metrics.z_e.steady_max_abs.unwrap();
    assert!(z < 0.05, "max |z_e| for t >= 50 s = {z}");
}

#[test]
fn case2_with_noise_stays_in_band_and_is_reproducible() {
    let s = scenario("case2", &[]);
    let (a, _) = run(&s, 1000);
    let (b, _) = run(&s, 1000);
    assert_eq!(a.metrics, b.metrics, "same seed, same result");
    assert!(a.metrics.z_e.steady_max_abs.unwrap() < 0.05);
    let (c, _) = run(&scenario("case2", &["disturbance.seed=2"]), 1000);
    assert_ne!(a.metrics, c.metrics, "another seed must change the noise");
}

#[test]
fn nominal_settles_before_and_after_the_depth_step() {
    // §5.1: the AUV reaches the 0.05 m band around z = 50 m before the virtual target
    // reaches x = 150 m, and again around 45 m after it.
    let (out, sink) = run(&scenario("nominal", &[]), 1);
    let omega = sink.column("omega").unwrap();
    let t = sink.column("t").unwrap();
    let z_e = sink.column("z_e").unwrap();
    let k_step = omega
        .iter()
        .position(|w| *w > 150.0)
        .expect("target never reached the step");
    let t_step = t[k_step];
    let settled = |range: std::ops::Range<usize>| {
        let last_out = range.clone().rev().find(|&k| z_e[k].abs() > 0.05)?;
        (last_out + 1 < range.end).then(|| t[last_out + 1])
    };
    let before = settled(0..k_step).expect("never settled before the step");
    let after = settled(k_step..t.len()).expect("never settled after the step");
    assert!(before < t_step, "{before} vs step at {t_step}");
    assert!(after > t_step && after < 150.0);
    // Just after the step the error is the 5 m jump.
    assert!((z_e[k_step].abs() - 5.0).abs() < 0.05);
    assert!((out.metrics.settling_time_z_e_pre_step.unwrap() - before).abs() < 1e-9);
    assert!((out.metrics.settling_time_z_e_post_step.unwrap() - (after - t_step)).abs() < 1e-9);
}

/// Saturation binds exactly where the command exceeds the limit, and only there, in
/// every paper scenario; and it does bind somewhere (the 3.5 m initial offset of
/// `uncertain` asks for more than 2000 N·m), so the check is not vacuous.
#[test]
fn saturation_binds_where_the_command_exceeds_the_limit_and_only_there() {
    let mut clipped_anywhere = 0;
    for name in ["nominal", "uncertain", "case1", "case2", "high-bandwidth"] {
        for kind in ["eso-ntd-backstepping", "backstepping", "fuzzy-smc"] {
            let kind_set = format!("controller.kind=\"{kind}\"");
            let (out, sink) = run(&scenario(name, &[&kind_set]), 1);
            let (u, q) = common::check_saturation(&out, &sink, 2000.0);
            clipped_anywhere += u + q;
        }
    }
    assert!(
        clipped_anywhere > 0,
        "no command ever exceeded the limit: the test would be vacuous"
    );
}

#[test]
fn estimates_track_true_uncertainties_in_uncertain() {
    // Fig. 12: after the transient the ESOs track d_u, d_w, d_q, d_v closely.
    let (out, _) = run(&scenario("uncertain", &[]), 1000);
    let e = out
        .metrics
        .eso_rms
        .expect("Controller 1 reports estimation errors");
    assert!(e.d_u < 0.01 && e.d_w < 0.01 && e.d_q < 0.01, "{e:?}");
    assert!(e.d_v < 0.02, "{e:?}");
}

#[test]
fn higher_observer_bandwidth_is_more_accurate_but_passes_more_noise() {
    // Remark 10 / Fig. 22. Accuracy: without noise (Case 1) ω1..ω3 = 500 tracks the
    // disturbances more closely than 20 (error ~ |ḋ|/ω, Eq. 7).
    let fast = [
        "controller.eso.omega1=500",
        "controller.eso.omega2=500",
        "controller.eso.omega3=500",
    ];
    let (low, _) = run(&scenario("case1", &[]), 1000);
    let (high, _) = run(&scenario("case1", &fast), 1000);
    let (l, h) = (low.metrics.eso_rms.unwrap(), high.metrics.eso_rms.unwrap());
    assert!(
        h.d_u < l.d_u && h.d_w < l.d_w && h.d_q < l.d_q,
        "low {l:?} high {h:?}"
    );
    // Noise: with Case 2's sample-rate noise the wide observer passes more of it into
    // the commands, visible as a larger total variation of F_u.
    let (low, _) = run(&scenario("case2", &[]), 1000);
    let (high, _) = run(&scenario("high-bandwidth", &[]), 1000);
    assert!(
        high.metrics.tv_f_u > 1.5 * low.metrics.tv_f_u,
        "{} vs {}",
        high.metrics.tv_f_u,
        low.metrics.tv_f_u
    );
}
