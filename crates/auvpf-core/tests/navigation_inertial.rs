//! The inertial prediction (`navigation.prediction = "inertial"`, SPEC §15, Fossen 2021
//! §14.1) against a truth whose surge and heave accelerations the nominal model does
//! not know (wave-band loads of 0.3 m/s² and white forcing): accelerometers read the
//! true specific force every sample with a constant bias and white noise, the other
//! sensors are the `typical` preset's (DVL 7 Hz, 0.1 s late). Consistency (NEES in its
//! χ²₆ 95 % band), the bias estimate, the estimate against the raw readings, and latency
//! compensation against fusing late readings as if current.

use auvpf_core::model::{kinematics, VehicleParams};
use auvpf_core::navigation::{
    Channel, ChannelSd, Entry, FilterParams, InertialParams, NavError, Navigator, NavigatorParams,
    Prediction, Reading, StateIndex, StateSd, N,
};
use auvpf_core::state::State;

/// χ²₆ 2.5 % and 97.5 % points.
const CHI2_6_BAND: (f64, f64) = (1.237_344_245_791_203, 14.449_375_335_447_92);

const T: f64 = 0.001;
const G: f64 = 9.81;

/// The accelerometers' white noise per sample (1 kHz), m/s², and so the velocity
/// random walk σ √T the filter is told.
const ACC_SD: f64 = 0.01;

/// xorshift64* and Box–Muller: the test's own seeded normal draws.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn draw(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// The filter's tuning: the preset's, the inertial prediction with the accelerometers'
/// figures, no output stage.
fn tuning(bias_initial: f64) -> FilterParams {
    let mut f = FilterParams::typical();
    f.prediction = Prediction::Inertial;
    f.inertial = InertialParams {
        walk_u: ACC_SD * T.sqrt(),
        walk_w: ACC_SD * T.sqrt(),
        bias_walk: 1e-5,
        bias_initial,
        gravity: G,
    };
    f.process = StateSd {
        q: 0.001,
        d_q: 0.002,
        ..f.process
    };
    f.initial.d_q = 0.02;
    f.output_tau = ChannelSd {
        x: 0.0,
        z: 0.0,
        theta: 0.0,
        u: 0.0,
        w: 0.0,
        q: 0.0,
    };
    f
}

struct Run {
    in_band: f64,
    mean_nees: f64,
    /// RMS estimation error of x, z, θ, u, w, q over the run.
    rms: [f64; 6],
    /// RMS error of the latest reading held (what a controller reading raw sensors sees).
    raw_rms: [f64; 6],
    /// The accelerometer biases' estimates and sd at the end, and the truth.
    bias: [(f64, f64, f64); 2],
}

/// 60 s of the truth and the filter; the accelerometers carry the constant biases
/// `bias` (m/s²); `compensate`: fuse each reading with its age (or as if current).
fn run(seed: u64, bias: [f64; 2], bias_initial: f64, compensate: bool) -> Run {
    let f = tuning(bias_initial);
    let params = NavigatorParams {
        filter: f,
        ..NavigatorParams::typical()
    };
    let mut history = vec![Entry::EMPTY; 128];
    let mut nav = Navigator::new(params, &mut history[..]).unwrap();
    let model = VehicleParams::table2().dynamics();
    let mut rng = Normal(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let q_sd = f.process.values();
    let mut x = [0.0; N];
    x[..6].copy_from_slice(&[2.0, 11.0, 0.0, 1.5, 0.0, 0.0]);
    x[StateIndex::DQ as usize] = f.initial.d_q * rng.draw();
    let as_state = |x: &[f64; N]| State::from_values([x[0], x[1], x[2], x[3], x[4], x[5]]);
    nav.reset(&as_state(&x)).unwrap();
    let typical = FilterParams::typical().noise;
    // (channel, samples per reading, latency in samples, σ)
    let sensors = [
        (Channel::X, 20.0, 0u32, typical.x),
        (Channel::Z, 100.0, 0, typical.z),
        (Channel::Theta, 20.0, 0, typical.theta),
        (Channel::U, 1000.0 / 7.0, 100, typical.u),
        (Channel::W, 1000.0 / 7.0, 100, typical.w),
        (Channel::Q, 20.0, 0, typical.q),
    ];
    let mut flight: Vec<(u64, Channel, f64, u32)> = Vec::new();
    let mut held = as_state(&x).values();
    let (mut band, mut counted, mut nees_sum) = (0u64, 0u64, 0.0);
    let (mut se, mut raw_se) = ([0.0; 6], [0.0; 6]);
    let phase = 6.0 * rng.uniform();
    let steps = 60_000u64;
    for k in 0..=steps {
        let t = k as f64 * T;
        for &(channel, period, latency, sd) in &sensors {
            let tick = (k as f64 / period).floor();
            if k > 0 && (tick * period).ceil() as u64 == k {
                let i = channel as usize;
                let b = channel.bias().map_or(0.0, |b| x[b as usize]);
                flight.push((
                    k + u64::from(latency),
                    channel,
                    x[i] + b + sd * rng.draw(),
                    latency,
                ));
            }
        }
        let (now, later): (Vec<_>, Vec<_>) = flight.iter().partition(|r| r.0 == k);
        flight = later;
        for &(_, channel, value, age) in &now {
            let age = if compensate { age } else { 0 };
            nav.update(Reading {
                channel,
                value,
                age,
            })
            .unwrap();
            held[channel as usize] = value;
        }
        let est = nav.estimate();
        let e = est.values();
        for i in 0..6 {
            se[i] += (e[i] - x[i]).powi(2);
            raw_se[i] += (held[i] - x[i]).powi(2);
        }
        if t >= 10.0 {
            counted += 1;
            let nees = nav.nees(&as_state(&x)).expect("P is positive definite");
            nees_sum += nees;
            if (CHI2_6_BAND.0..=CHI2_6_BAND.1).contains(&nees) {
                band += 1;
            }
        }
        if k == steps {
            break;
        }
        let theta_d = 0.2 * (0.8 * t).sin();
        let u_d = 1.5 + 0.3 * (0.4 * t).sin();
        let f_u = 1116.0 * (u_d - x[3]) + 25.5 * x[3];
        let f_q = (-4061.0 * (2.0 * (x[2] - theta_d) + 2.0 * x[5])).clamp(-2000.0, 2000.0);
        // The truth: the nominal model plus wave-band loads and white forcing the
        // filter's model does not know, in u and w; q the model's with its d_q.
        let a = model.accel(&as_state(&x).body(), f_u, f_q);
        let u_dot = a.u + 0.3 * (0.9 * t + phase).sin() + 0.05 * rng.draw() / T.sqrt();
        let w_dot = a.w + 0.3 * (0.7 * t + phase).cos() + 0.05 * rng.draw() / T.sqrt();
        // What the accelerometers read of this sample's acceleration (held over it).
        let (s, c) = x[2].sin_cos();
        let f_acc_u = u_dot + x[5] * x[4] + G * s + bias[0] + ACC_SD * rng.draw();
        let f_acc_w = w_dot - x[5] * x[3] - G * c + bias[1] + ACC_SD * rng.draw();
        nav.specific_force(f_acc_u, f_acc_w).unwrap();
        nav.step(f_u, f_q).unwrap();
        let (xd, zd) = kinematics(x[2], x[3], x[4]);
        let q_dot = a.q + x[StateIndex::DQ as usize];
        let rate = [xd, zd, x[5], u_dot, w_dot, q_dot];
        for i in 0..6 {
            let noise = if matches!(i, 3 | 4) {
                0.0 // the forcing is in u̇, ẇ (and the accelerometers see it)
            } else {
                q_sd[i] * T.sqrt() * rng.draw()
            };
            x[i] += T * rate[i] + noise;
        }
        for i in [StateIndex::DQ, StateIndex::BX, StateIndex::BQ] {
            x[i as usize] += q_sd[i as usize] * T.sqrt() * rng.draw();
        }
    }
    let n = (steps + 1) as f64;
    let tel = nav.telemetry();
    let b = |s: StateIndex, truth: f64| {
        (
            tel.state[s as usize],
            tel.variance[s as usize].sqrt(),
            truth,
        )
    };
    Run {
        in_band: band as f64 / counted as f64,
        mean_nees: nees_sum / counted as f64,
        rms: se.map(|s| (s / n).sqrt()),
        raw_rms: raw_se.map(|s| (s / n).sqrt()),
        bias: [b(StateIndex::DU, bias[0]), b(StateIndex::DW, bias[1])],
    }
}

/// SPEC §15's consistency with the inertial prediction: the NEES in its χ²₆ 95 % band
/// for ≥ 90 % of the samples after 10 s on each of five seeds, the mean over them
/// within 6 ± 2 (as `navigation.rs` asks of the model's prediction).
#[test]
fn nees_is_in_its_band_with_the_inertial_prediction() {
    let mut mean = 0.0;
    for seed in 1..=5 {
        let r = run(seed, [0.0; 2], 1e-3, true);
        eprintln!(
            "seed {seed}: in band {:.3}, mean {:.2}",
            r.in_band, r.mean_nees
        );
        assert!(r.in_band >= 0.90, "seed {seed}: {:.3}", r.in_band);
        mean += r.mean_nees / 5.0;
    }
    assert!((mean - 6.0).abs() < 2.0, "mean NEES {mean}");
}

/// Injected constant accelerometer biases (0.05 and −0.03 m/s², 5 and 3 mg) are found:
/// after 60 s each estimate lies within 3 of its own σ of the truth and within
/// 5e-3 m/s² (a tenth of the larger bias), on each of three seeds.
#[test]
fn the_accelerometer_biases_converge() {
    for seed in 21..=23 {
        let r = run(seed, [0.05, -0.03], 0.1, true);
        for (name, (est, sd, truth)) in ["b_fu", "b_fw"].iter().zip(r.bias) {
            eprintln!("seed {seed}: {name} {est:.5} ± {sd:.5} (truth {truth})");
            assert!(
                (est - truth).abs() < 3.0 * sd,
                "{name}: {est} ± {sd} vs {truth}"
            );
            assert!((est - truth).abs() < 5e-3, "{name}: {est} vs {truth}");
        }
    }
}

/// The estimate beats the raw reading on every channel, and fusing the DVL at its own
/// sample beats fusing it as if it were current in u, w and z, on every seed; fusing
/// late is inconsistent (its NEES leaves the band more often).
#[test]
fn raw_readings_and_latency_with_the_inertial_prediction() {
    for seed in 11..=13 {
        let (good, late) = (
            run(seed, [0.0; 2], 1e-3, true),
            run(seed, [0.0; 2], 1e-3, false),
        );
        eprintln!(
            "seed {seed}: rms {:?}\n  late {:?}\n  raw {:?}\n  in band {} late {}",
            good.rms, late.rms, good.raw_rms, good.in_band, late.in_band
        );
        for i in 0..6 {
            assert!(
                good.rms[i] < good.raw_rms[i],
                "{}: {} vs raw {}",
                State::NAMES[i],
                good.rms[i],
                good.raw_rms[i]
            );
        }
        for i in [1, 3, 4] {
            assert!(
                good.rms[i] < late.rms[i],
                "{}: compensated {} late {}",
                State::NAMES[i],
                good.rms[i],
                late.rms[i]
            );
        }
        assert!(
            late.in_band < good.in_band - 0.1,
            "{} {}",
            late.in_band,
            good.in_band
        );
    }
}

/// A step of the inertial prediction before any accelerometer sample is refused and
/// leaves the navigator as it was; a non-finite sample is refused naming it; a walk of
/// 0 is refused naming its key.
#[test]
fn the_inertial_error_contract() {
    let params = NavigatorParams {
        filter: tuning(1e-3),
        ..NavigatorParams::typical()
    };
    let mut history = vec![Entry::EMPTY; 8];
    let mut nav = Navigator::new(params, &mut history[..]).unwrap();
    assert_eq!(nav.specific_force(0.0, -G), Err(NavError::NotStarted));
    nav.reset(&State {
        x: 0.0,
        z: 10.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    })
    .unwrap();
    let before = *nav.telemetry();
    assert_eq!(
        nav.step(0.0, 0.0),
        Err(NavError::NonFinite("specific force"))
    );
    // (The telemetry's NIS is NaN before any reading: compare what a step changes.)
    let after = nav.telemetry();
    assert_eq!(
        (after.sample, after.state, after.variance),
        (before.sample, before.state, before.variance)
    );
    assert_eq!(
        nav.specific_force(f64::NAN, -G),
        Err(NavError::NonFinite("f_u"))
    );
    assert_eq!(
        nav.specific_force(0.0, f64::INFINITY),
        Err(NavError::NonFinite("f_w"))
    );
    nav.specific_force(0.0, -G).unwrap();
    nav.step(0.0, 0.0).unwrap();
    // Level, at 1.5 m/s, reading (0, −g): u and w do not change in the prediction.
    let e = nav.filter_estimate();
    assert!((e.u - 1.5).abs() < 1e-12 && e.w.abs() < 1e-12, "{e:?}");
    let mut p = params;
    p.filter.inertial.walk_w = 0.0;
    let err = Navigator::new(p, vec![Entry::EMPTY; 8]).unwrap_err();
    assert_eq!(err.key, "navigation.inertial.walk_w");
    p = params;
    p.filter.inertial.gravity = 0.0;
    let err = Navigator::new(p, vec![Entry::EMPTY; 8]).unwrap_err();
    assert_eq!(err.key, "navigation.inertial.gravity");
    // With the model's prediction the walks are not read.
    p.filter.prediction = Prediction::Model;
    p.filter.inertial = InertialParams::UNSET;
    assert!(Navigator::new(p, vec![Entry::EMPTY; 8]).is_ok());
}
