//! The accelerometer channels (`[sensors.acc_u]`, `[sensors.acc_w]`) and the inertial
//! prediction (`navigation.prediction = "inertial"`) in the closed loop: the specific
//! force of known motions, the channels' Δv averaging, consistency on seeded stochastic
//! runs, the estimate against the raw readings, latency compensation, the keys' errors,
//! and runs without the keys unchanged.

use auvpf_core::state::State;
use auvpf_sim::load::Source;
use auvpf_sim::navigation::NavigationMetrics;
use auvpf_sim::recorder::MemorySink;
use auvpf_sim::run::simulate;
use auvpf_sim::scenario::Scenario;
use auvpf_sim::sensors::{specific_force, Accelerometers, ChannelParams, SensorsConfig};

const G: f64 = 9.81;

fn scenario(name: &str, sets: &[String]) -> Scenario {
    let text = auvpf_sim::builtin::builtin(name).unwrap();
    let source = Source {
        origin: name.into(),
        text: text.into(),
    };
    Scenario::load(&source, sets).unwrap().0
}

/// The specific force of known motions against hand-computed values (x forward, z
/// down, θ nose up): at rest and level (0, −g); a constant surge acceleration a level
/// (a, −g); nose up θ = 0.1 rad with q = 0.2 rad/s, u = 1.5, w = 0.1 m/s, u̇ = 0.3,
/// ẇ = −0.05 m/s²: f_u = 0.3 + 0.2·0.1 + 9.81 sin 0.1 = 1.299366, f_w = −0.05 −
/// 0.2·1.5 − 9.81 cos 0.1 = −10.110991.
#[test]
fn specific_force_of_known_motions() {
    let rest = State {
        x: 0.0,
        z: 10.0,
        theta: 0.0,
        u: 0.0,
        w: 0.0,
        q: 0.0,
    };
    assert_eq!(specific_force(&rest, 0.0, 0.0, G), (0.0, -G));
    let cruising = State { u: 1.5, ..rest };
    assert_eq!(specific_force(&cruising, 0.5, 0.0, G), (0.5, -G));
    let pitching = State {
        theta: 0.1,
        u: 1.5,
        w: 0.1,
        q: 0.2,
        ..rest
    };
    let (f_u, f_w) = specific_force(&pitching, 0.3, -0.05, G);
    assert!((f_u - 1.299_365_817_305_384).abs() < 1e-12, "{f_u}");
    assert!((f_w + 10.110_990_861_377_433).abs() < 1e-12, "{f_w}");
}

/// A 50 Hz channel reads at each update the mean of the samples since its last (a
/// strapdown Δv over its period): a ramp f = k·1e-3 read at samples 0, 20, 40, … gives
/// 0, then the mean of 1…20 = 10.5e-3, of 21…40 = 30.5e-3; between updates it holds.
/// Its constant bias is added; the other axis is independent.
#[test]
fn accelerometers_average_over_their_period() {
    let ch = ChannelParams {
        rate: 50.0,
        bias: 0.5,
        ..ChannelParams::IDEAL
    };
    let config = SensorsConfig {
        acc_u: Some(ch),
        acc_w: Some(ChannelParams::IDEAL),
        ..SensorsConfig::default()
    };
    let mut acc = Accelerometers::new(&config, 0.001).unwrap().unwrap();
    let mut got = Vec::new();
    for k in 0..=40u64 {
        let ((u, w), new) = acc.measure(k, (k as f64 * 1e-3, -G));
        assert_eq!(w, -G);
        assert!(new, "the ideal heave channel is new every sample");
        got.push(u - 0.5);
    }
    assert!(got[0].abs() < 1e-15);
    assert!(got[1..20].iter().all(|v| v.abs() < 1e-15), "held");
    assert!((got[20] - 10.5e-3).abs() < 1e-15, "{}", got[20]);
    assert!((got[39] - 10.5e-3).abs() < 1e-15);
    assert!((got[40] - 30.5e-3).abs() < 1e-15, "{}", got[40]);
}

/// `case2` (the nominal plant, Case 2's accelerations with white noise redrawn every
/// sample) with the `typical` sensors, the accelerometers read every sample and the
/// inertial prediction: the model's process noise on q, d_q tuned as in
/// `navigation.rs`; u, w take the accelerometers' own walk.
fn stochastic(seed: u64, extra: &[&str]) -> NavigationMetrics {
    let mut sets: Vec<String> = [
        "duration=70",
        "steady_after=30",
        "sensors.preset=typical",
        "sensors.acc_u.rate=1000",
        "sensors.acc_w.rate=1000",
        "sensors.acc_u.noise_sd=0.0132",
        "sensors.acc_w.noise_sd=0.0132",
        "navigation.kind=ekf",
        "navigation.prediction=inertial",
        "navigation.process.q=3.2e-4",
        "navigation.process.d_q=0.01",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.push(format!("sensors.seed={seed}"));
    sets.push(format!("disturbance.seed={}", seed + 100));
    sets.extend(extra.iter().map(|s| s.to_string()));
    let s = scenario("case2", &sets);
    let mut sink = MemorySink::default();
    let o = simulate(&s, 10, &mut sink).unwrap();
    assert!(o.failure.is_none());
    o.metrics.navigation.expect("navigation is on")
}

/// SPEC §15 with the inertial prediction: the NEES in its χ²₆ 95 % band for ≥ 90 % of
/// the samples after 10 s on each of three seeds, its mean between 3 and 9, and the
/// filter beats the raw readings on every channel.
#[test]
fn consistent_and_better_than_the_raw_readings() {
    for seed in 1..=3 {
        let n = stochastic(seed, &[]);
        eprintln!(
            "seed {seed}: NEES in band {:?} mean {:?}; NIS {:?}\n  filter {:?}\n  raw {:?}",
            n.nees_in_band, n.nees_mean, n.nis_mean, n.filter_rms, n.raw_rms
        );
        let band = n.nees_in_band.unwrap();
        assert!(band >= 0.9, "seed {seed}: {band}");
        let mean = n.nees_mean.unwrap();
        assert!((3.0..9.0).contains(&mean), "seed {seed}: mean NEES {mean}");
        for ((name, f), r) in ["x", "z", "theta", "u", "w", "q"]
            .iter()
            .zip(n.filter_rms.values())
            .zip(n.raw_rms.values())
        {
            assert!(f < r, "seed {seed}: {name}: filter {f} raw {r}");
        }
    }
}

/// Fusing the DVL at the sample it was taken still beats fusing it as if current with
/// the inertial prediction: u's error is smaller, and the NEES in its band more often.
#[test]
fn latency_compensation_still_pays() {
    for seed in 1..=3 {
        let good = stochastic(seed, &[]);
        let late = stochastic(seed, &["navigation.compensate_latency=false"]);
        eprintln!(
            "seed {seed}: u {} vs {}, w {} vs {}, band {:?} vs {:?}",
            good.filter_rms.u,
            late.filter_rms.u,
            good.filter_rms.w,
            late.filter_rms.w,
            good.nees_in_band,
            late.nees_in_band
        );
        assert!(good.filter_rms.u < late.filter_rms.u);
        assert!(good.nees_in_band.unwrap() > late.nees_in_band.unwrap());
    }
}

#[test]
fn bad_keys_are_named() {
    let source = Source {
        origin: "t".into(),
        text: auvpf_sim::builtin::builtin("ocean").unwrap().into(),
    };
    // Refused at load, or else by the run (the navigator and the sensors are made then).
    let err = |sets: &[&str]| -> String {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        match Scenario::load(&source, &sets) {
            Err(e) => e.to_string(),
            Ok((s, _)) => {
                let mut sink = MemorySink::default();
                simulate(&s, 10, &mut sink)
                    .map(|_| ())
                    .unwrap_err()
                    .to_string()
            }
        }
    };
    let e = err(&["navigation.kind=ekf", "navigation.prediction=inertial"]);
    assert!(e.starts_with("`navigation.prediction`"), "{e}");
    assert!(e.contains("acc_u"), "{e}");
    let e = err(&["sensors.acc_u.rate=50"]);
    assert!(e.starts_with("`sensors.acc_w`"), "{e}");
    let e = err(&["sensors.acc_u.rate=0", "sensors.acc_w.rate=50"]);
    assert!(e.starts_with("`sensors.acc_u.rate`"), "{e}");
    let e = err(&["navigation.prediction=imu"]);
    assert!(e.contains("inertial"), "{e}");
    let e = err(&["navigation.inertial.gravity=-1", "navigation.kind=ekf"]);
    assert!(e.starts_with("`navigation.inertial.gravity`"), "{e}");
}

/// Accelerometers stated but the model's prediction: the run is the run without them,
/// bit for bit (they are not read).
#[test]
fn accelerometers_unread_change_nothing() {
    let run = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let s = scenario("ocean-nav", &sets);
        let mut sink = MemorySink::default();
        simulate(&s, 1, &mut sink).unwrap();
        sink.data
    };
    let a = run(&["duration=3", "navigation.prediction=model"]);
    let b = run(&[
        "duration=3",
        "navigation.prediction=model",
        "sensors.acc_u.bias=0.3",
        "sensors.acc_w.rate=50",
    ]);
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(p, q)| p.to_bits() == q.to_bits()));
}
