//! The guidance laws of SPEC §12 (ILOS, ALOS, an error-dependent look-ahead) on recorded
//! closed-loop trajectories: the analytic v̇_LOS each controller uses is the derivative
//! of the v_LOS it uses, the law's state appears in telemetry and trajectory.csv, and
//! plain LOS stays the paper's Eq. (8) bit for bit.

use auvpf_core::controller::Measurement;
use auvpf_core::guidance::{Guidance, VirtualTarget};
use auvpf_core::path::Path;
use auvpf_core::KeyedValue;
use auvpf_sim::build;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, run, Scenario};

fn scenario(sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::load(&builtin::resolve("uncertain").unwrap(), &sets)
        .unwrap()
        .0
}

fn record(s: &Scenario) -> MemorySink {
    let mut sink = MemorySink::default();
    run::simulate(s, 1, &mut sink).unwrap();
    sink
}

/// Replays the recorded measurements through a fresh `Guidance` (advanced as the
/// controller advances it) and compares v̇_LOS with the central difference of v_LOS.
/// The difference is the sampling error of the difference quotient and of the
/// measurement held over a sample, O(T) of the signal's second derivative: measured
/// ≤ 3.2e-5 rad/s here (ALOS; ILOS and LOS ≤ 8e-7) against v̇_LOS up to 0.02–0.17 rad/s.
fn rate_matches_difference(sets: &[&str]) -> f64 {
    let s = scenario(&[&["duration=30"], sets].concat());
    let sink = record(&s);
    let col = |c: &str| sink.column(c).unwrap();
    let (x, z, th, u, w, q) = (
        col("x"),
        col("z"),
        col("theta"),
        col("u"),
        col("w"),
        col("q"),
    );
    let path = build::path(&s).unwrap();
    let g = &s.controller.gains;
    let target =
        VirtualTarget::new(KeyedValue::new("controller.k2", g.k2), s.initial.omega).unwrap();
    let mut guidance = Guidance::new(
        KeyedValue::new("controller.delta", g.delta),
        &s.controller.guidance,
        target,
    )
    .unwrap();
    let (mut angle, mut rate) = (Vec::new(), Vec::new());
    for k in 0..sink.len() {
        let m = Measurement {
            x: x[k],
            z: z[k],
            theta: th[k],
            u: u[k],
            w: w[k],
            q: q[k],
        };
        let state = guidance.evaluate(&path, &m);
        angle.push(state.v_los);
        rate.push(state.v_los_dot);
        guidance.advance(&state, s.sample_time);
    }
    // The replay is the controller's own guidance: same v_LOS as recorded.
    let recorded = col("v_los");
    for k in 0..sink.len() {
        assert_eq!(
            angle[k].to_bits(),
            recorded[k].to_bits(),
            "v_los differs at row {k}"
        );
    }
    let t = s.sample_time;
    let mut worst = 0.0f64;
    let mut largest = 0.0f64;
    for k in 1..sink.len() - 1 {
        let fd = (angle[k + 1] - angle[k - 1]) / (2.0 * t);
        worst = worst.max((fd - rate[k]).abs());
        largest = largest.max(rate[k].abs());
    }
    assert!(
        largest > 0.01,
        "the trajectory barely moves the LOS angle: {largest}"
    );
    println!("{sets:?}: worst {worst:e}, largest {largest:e}");
    worst
}

#[test]
fn analytic_rate_is_the_derivative_along_recorded_trajectories() {
    for sets in [
        &["controller.guidance.kind=ilos"][..],
        // A bound the estimate does not reach: where the projection switches on, the
        // true derivative jumps and a central difference straddling it cannot match.
        &[
            "controller.guidance.kind=alos",
            "controller.guidance.gamma=0.05",
            "controller.guidance.bound=1.0",
        ],
        &["controller.guidance.gamma_delta=0.05"],
        &[
            "controller.guidance.kind=ilos",
            "controller.guidance.gamma_delta=0.05",
        ],
        &[
            "controller.guidance.kind=alos",
            "controller.guidance.gamma_delta=0.05",
            "controller.kind=backstepping",
        ],
    ] {
        let worst = rate_matches_difference(sets);
        assert!(
            worst < 2e-4,
            "{sets:?}: |difference − v̇_LOS| up to {worst:e} rad/s"
        );
    }
}

#[test]
fn the_law_state_is_recorded_when_active() {
    let ilos = record(&scenario(&["duration=5", "controller.guidance.kind=ilos"]));
    let z_int = ilos.column("z_int").expect("no z_int column");
    // z_i(0) = 0, then ż_i = Δ z_e/(Δ² + e²) integrated: it moves with the sign of z_e.
    assert_eq!(z_int[0], 0.0);
    let z_e = ilos.column("z_e").unwrap();
    assert!(z_int[1].signum() == z_e[0].signum() && z_int[1] != 0.0);
    let alos = record(&scenario(&["duration=5", "controller.guidance.kind=alos"]));
    assert!(alos.column("alpha_hat").is_some() && alos.column("z_int").is_none());
    let los = record(&scenario(&["duration=5"]));
    assert!(los.column("z_int").is_none() && los.column("alpha_hat").is_none());
}

#[test]
fn the_projection_keeps_the_estimate_within_its_bound() {
    let s = scenario(&[
        "duration=30",
        "controller.guidance.kind=alos",
        "controller.guidance.gamma=1.0",
        "controller.guidance.bound=0.05",
    ]);
    let alpha_hat = record(&s).column("alpha_hat").unwrap();
    let worst = alpha_hat.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(worst <= 0.05, "|α̂| reached {worst}");
    assert_eq!(
        worst, 0.05,
        "the estimate never reached the bound: the test has no teeth"
    );
}

#[test]
fn guidance_keys_are_refused_by_name() {
    let source = builtin::resolve("uncertain").unwrap();
    for (set, key) in [
        ("controller.guidance.kind=ilox", "controller.guidance.kind"),
        ("controller.guidance.kappa=-1", "controller.guidance.kappa"),
        ("controller.guidance.bound=0", "controller.guidance.bound"),
        (
            "controller.guidance.gamma_delta=-0.1",
            "controller.guidance.gamma_delta",
        ),
    ] {
        let mut sets = vec![set.to_string()];
        if set.contains("kappa") {
            sets.push("controller.guidance.kind=ilos".into());
        }
        if set.contains("bound") {
            sets.push("controller.guidance.kind=alos".into());
        }
        let e = Scenario::load(&source, &sets).unwrap_err().to_string();
        assert!(e.contains(&format!("`{key}`")), "{set}: {e}");
    }
    // The path trait is in scope for the replay above.
    let _ = build::path(&Scenario::default()).unwrap().point(0.0);
}

/// Issue 13: under a constant vertical current the baselines' plain LOS leaves a steady
/// cross-track offset; ILOS and ALOS integrate it away (below 1 cm). The plant is the
/// nominal one without disturbance, so the current is the only cause of the offset.
#[test]
fn integral_and_adaptive_los_remove_the_offset_a_current_leaves() {
    for controller in ["backstepping", "fuzzy-smc"] {
        let steady = |law: &str| {
            let sets = [
                format!("controller.kind={controller}"),
                format!("controller.guidance.kind={law}"),
                "disturbance.kind=none".into(),
                "plant.scale.m11=1".into(),
                "plant.scale.m22=1".into(),
                "plant.scale.m33=1".into(),
                "plant.scale.d11=1".into(),
                "plant.scale.d33=1".into(),
                "plant.scale.L=1".into(),
                "ocean.current.speed=0.2".into(),
                "ocean.current.elevation=1.5707963267948966".into(),
                "duration=300".into(),
                "steady_after=200".into(),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let s = scenario(&sets);
            let o = run::simulate(&s, u64::MAX, &mut auvpf_sim::recorder::NullSink).unwrap();
            assert!(o.failure.is_none());
            o.metrics.z_e.steady_max_abs.unwrap()
        };
        let (los, ilos, alos) = (steady("los"), steady("ilos"), steady("alos"));
        println!(
            "{controller}: steady max |z_e| LOS {los:.4e}, ILOS {ilos:.4e}, ALOS {alos:.4e} m"
        );
        assert!(
            los > 0.03,
            "{controller}: LOS left no offset to remove ({los} m)"
        );
        assert!(ilos < 0.01, "{controller}: ILOS left {ilos} m");
        assert!(alos < 0.01, "{controller}: ALOS left {alos} m");
    }
}
