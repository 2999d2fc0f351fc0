//! The hand-fused floors (`benches/support/fused.rs`, `fused_remus.rs`, `fused_3d.rs`,
//! `fused_ocean.rs`) do the same arithmetic as `simulate` (`run::simulate`,
//! `three_d::simulate`): the same final state and every metric of `summary.json`, bit for
//! bit (the floors are the yardstick of issue 31's ratios, so a floor that skipped a
//! metric, or computed one differently, would flatter the frame).

#[path = "../benches/support/fused.rs"]
mod fused;
#[path = "../benches/support/fused_3d.rs"]
mod fused_3d;
#[path = "../benches/support/fused_ocean.rs"]
mod fused_ocean;
#[path = "../benches/support/fused_remus.rs"]
mod fused_remus;

use auvpf_sim::metrics::Metrics;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::{builtin, three_d, Scenario};

/// `floor` on the built-in `scenario` with `sets` against `simulate`: final state and
/// every scalar metric, bit for bit, and the same list of metrics. Returns `simulate`'s
/// metrics and its record (the first and the last sample).
fn floor_is_simulate_bit_for_bit(
    scenario: &str,
    sets: &[&str],
    floor: impl Fn(&Scenario) -> fused::FusedOutcome,
) -> (Metrics, MemorySink) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let (s, _) = Scenario::load(&builtin::resolve(scenario).unwrap(), &sets).unwrap();
    let n = s.steps();
    let mut sink = MemorySink::default();
    let out = three_d::simulate_scenario(&s, n, &mut sink).unwrap();
    // The floors check neither divergence nor the surface: the runs they stand for have
    // neither.
    assert!(
        out.failure.is_none(),
        "{scenario} {sets:?}: {:?}",
        out.failure
    );
    let f = floor(&s);
    assert_eq!(out.samples, f.samples);
    assert_eq!(sink.len(), 2, "rows at t = 0 and t = duration");
    for (c, b) in ["x", "z", "theta", "u", "w", "q"].iter().zip(f.state) {
        let a = sink.column(c).unwrap()[1];
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{scenario} {sets:?}: final {c}: {a} vs {b}"
        );
    }
    let (want, got) = (out.metrics.scalars(), f.metrics.scalars());
    let names = |m: &[(String, f64)]| m.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>();
    assert_eq!(names(&want), names(&got), "{scenario}: the same metrics");
    for ((name, a), (_, b)) in want.iter().zip(&got) {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{scenario} {sets:?}: {name}: {a} vs {b}"
        );
    }
    (out.metrics, sink)
}

#[test]
fn paper_floor_is_simulate_bit_for_bit() {
    // Not vacuous: each run reaches the branches of the metrics it is here for.
    let (m, _) = floor_is_simulate_bit_for_bit("uncertain", &[], fused::run);
    assert!(m.settling_time_z_e.is_some() && m.z_e.steady_rms.is_some());
    assert!(m.saturation_f_q > 0.0 && m.tv_f_u > 0.0);
    // Both inputs saturated, a steady window that is empty (steady_after = 50 s).
    let (m, _) = floor_is_simulate_bit_for_bit(
        "uncertain",
        &["controller.k3=40", "duration=30"],
        fused::run,
    );
    assert!(m.saturation_f_u > 0.0 && m.saturation_f_q > 0.0);
    assert_eq!(m.z_e.steady_rms, None);
    // Not settled at the end: no settling time.
    let (m, _) = floor_is_simulate_bit_for_bit("uncertain", &["duration=3"], fused::run);
    assert_eq!(m.settling_time_z_e, None);
}

/// The REMUS 100's floor (`remus-tanh`): its controller lines are the paper floor's,
/// its physics the core's functions.
#[test]
fn remus_floor_is_simulate_bit_for_bit() {
    let (m, _) = floor_is_simulate_bit_for_bit("remus-tanh", &[], fused_remus::run);
    assert!(m.saturation_delta.is_some_and(|s| s > 0.0) && m.tv_delta.is_some_and(|v| v > 0.0));
}

/// The 3-D floor (`remus-helix`): the core's `PathFollower3d` on the concrete helix and
/// the 6-DOF plant's rates in a flat RK4 loop; here also every one of the 15 states.
#[test]
fn helix_floor_is_simulate_bit_for_bit() {
    let last = std::cell::Cell::new([0.0; 15]);
    let (m, sink) = floor_is_simulate_bit_for_bit("remus-helix", &[], |s| {
        let (out, y) = fused_3d::run(s);
        last.set(y);
        out
    });
    let d = m.three_d.expect("3-D metrics");
    assert!(d.cross_track.steady_rms.is_some() && m.tv_delta.is_some_and(|v| v > 0.0));
    let names = [
        "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "n", "delta", "delta_r",
    ];
    for (c, b) in names.iter().zip(last.get()) {
        let a = sink.column(c).unwrap()[1];
        assert_eq!(a.to_bits(), b.to_bits(), "final {c}: {a} vs {b}");
    }
}

/// The at-sea floor (`ocean`): current, waves with their kinematics, typical sensors and
/// force lags, the metrics on the true errors.
#[test]
fn ocean_floor_is_simulate_bit_for_bit() {
    // As built in (150 s): Controller 1 with the paper's gains loses the path at sea
    // (README, "At sea"), both inputs saturated most of the time, never settled.
    let (m, sink) = floor_is_simulate_bit_for_bit("ocean", &[], fused_ocean::run);
    assert!(m.saturation_f_u > 0.5 && m.saturation_f_q > 0.5 && m.z_e.max_abs > 5.0);
    assert!(m.settling_time_z_e.is_none() && m.z_e.steady_rms.is_some());
    assert!(m.eso_rms.is_some_and(|e| e.d_u > 0.0));
    // The controller saw the sensors, not the truth, and the pressure cell's wave head
    // reached the run: with a geometric depth cell the same run differs.
    let (z, z_meas) = (sink.column("z").unwrap(), sink.column("z_meas").unwrap());
    assert!(z_meas[0] != z[0] && z_meas[1] != z[1]);
    let (s, _) = Scenario::load(
        &builtin::resolve("ocean").unwrap(),
        &["sensors.z.kind=ideal".to_string()],
    )
    .unwrap();
    let geometric = auvpf_sim::run::simulate(&s, u64::MAX, &mut auvpf_sim::recorder::NullSink);
    assert_ne!(geometric.unwrap().metrics.z_e.iae, m.z_e.iae);
    // Other draws (every stream reseeded), a rougher sea with a number of components
    // that is no multiple of four, a DVL at another rate with another latency, the depth
    // cell every sample, a current that gusts harder, a rate limit that binds less; 40 s,
    // so the steady window is empty.
    let other = [
        "sensors.seed=7",
        "ocean.current.seed=3",
        "ocean.current.gm_sd=0.2",
        "ocean.waves.seed=5",
        "ocean.waves.hs=3.5",
        "ocean.waves.components=23",
        "sensors.u.rate=5",
        "sensors.u.latency=0.25",
        "sensors.z.rate=1000",
        "actuators.F_u.rate_limit=5000",
        "duration=40",
    ];
    let (m, _) = floor_is_simulate_bit_for_bit("ocean", &other, fused_ocean::run);
    assert!(m.saturation_f_q > 0.0 && m.z_e.steady_rms.is_none());
    // The gains tuned for this sea (docs/study-ocean-tune.md): the path held within a
    // metre, the inputs mostly inside their limits (the other side of the clip).
    let tuned = [
        "controller.eso.omega1=23.3",
        "controller.eso.omega2=1.59",
        "controller.eso.omega3=0.744",
        "controller.eso.omega4=0.183",
        "controller.k1=0.237",
        "controller.k4=0.617",
        "controller.ntd.r=577",
        "controller.delta=28.3",
    ];
    let (m, _) = floor_is_simulate_bit_for_bit("ocean", &tuned, fused_ocean::run);
    assert!(m.z_e.steady_max_abs.is_some_and(|e| e < 1.0));
    assert!(m.saturation_f_q > 0.0 && m.saturation_f_q < 0.1);
}
