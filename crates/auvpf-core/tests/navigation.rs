//! The navigator (SPEC §15) against a truth that follows its own model: the nominal
//! Eq. (1)–(2) with white process noise of the stated intensities, random-walk
//! disturbances and biases, and sensors at the `typical` preset's rates, noise and DVL
//! latency. Consistency (NEES in its χ² band), latency compensation against fusing late
//! readings as if current, gating, staleness, the error contract and no NaN.

use auvpf_core::model::{kinematics, VehicleParams};
use auvpf_core::navigation::{
    Channel, Entry, FilterParams, NavError, Navigator, NavigatorParams, Reading, StateIndex,
    StateSd, N,
};
use auvpf_core::state::State;
use proptest::prelude::*;

/// χ²₆ 2.5 % and 97.5 % points.
const CHI2_6_BAND: (f64, f64) = (1.237_344_245_791_203, 14.449_375_335_447_92);

const T: f64 = 0.001;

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

/// A sensor channel of the truth: rate (samples per reading), latency (samples), σ.
#[derive(Clone, Copy)]
struct Sensor {
    channel: Channel,
    period: f64,
    latency: u32,
    sd: f64,
}

/// The `typical` preset's rates, σ and DVL latency (auvpf-sim sensors.rs).
fn sensors(dvl_latency: u32) -> [Sensor; 6] {
    let f = FilterParams::typical().noise;
    let s = |channel, hz: f64, latency, sd| Sensor {
        channel,
        period: 1.0 / (hz * T),
        latency,
        sd,
    };
    [
        s(Channel::X, 50.0, 0, f.x),
        s(Channel::Z, 10.0, 0, f.z),
        s(Channel::Theta, 50.0, 0, f.theta),
        s(Channel::U, 7.0, dvl_latency, f.u),
        s(Channel::W, 7.0, dvl_latency, f.w),
        s(Channel::Q, 50.0, 0, f.q),
    ]
}

/// The filter's tuning for a truth it models exactly: small random walks so that the
/// vehicle stays a vehicle for a minute.
fn tuning() -> FilterParams {
    let mut f = FilterParams::typical();
    f.process = StateSd {
        u: 0.005,
        w: 0.005,
        q: 0.001,
        d_u: 0.005,
        d_w: 0.005,
        d_q: 0.002,
        ..f.process
    };
    f.initial.d_u = 0.05;
    f.initial.d_w = 0.05;
    f.initial.d_q = 0.02;
    f.output_tau = auvpf_core::navigation::ChannelSd {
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
    /// Share of samples after 10 s with the NEES in its 95 % band.
    in_band: f64,
    /// Mean NEES over those samples.
    mean_nees: f64,
    /// RMS estimation error of x, z, θ, u, w, q.
    rms: [f64; 6],
    /// RMS error of the reading the controller would hold (latest arrived, ZOH).
    raw_rms: [f64; 6],
}

/// 60 s of the truth and the filter. `compensate`: fuse each reading with its age (or
/// as if it were current).
fn run(seed: u64, dvl_latency: u32, compensate: bool) -> Run {
    let f = tuning();
    let params = NavigatorParams {
        filter: f,
        ..NavigatorParams::typical()
    };
    let mut history = vec![Entry::EMPTY; 128];
    let mut nav = Navigator::new(params, &mut history[..]).unwrap();
    let model = VehicleParams::table2().dynamics();
    let mut rng = Normal(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let q = f.process.values();
    // The truth: the vehicle, disturbances drawn from the initial spread, biases 0.
    let mut x = [0.0; N];
    x[..6].copy_from_slice(&[2.0, 11.0, 0.0, 1.5, 0.0, 0.0]);
    for i in [StateIndex::DU, StateIndex::DW, StateIndex::DQ] {
        x[i as usize] = f.initial.values()[i as usize] * rng.draw();
    }
    let as_state = |x: &[f64; N]| State::from_values([x[0], x[1], x[2], x[3], x[4], x[5]]);
    nav.reset(&as_state(&x)).unwrap();
    let sensors = sensors(dvl_latency);
    // Readings in flight: (arrival sample, channel, value, age).
    let mut flight: Vec<(u64, Channel, f64, u32)> = Vec::new();
    let mut held = as_state(&x).values();
    let (mut band, mut counted, mut nees_sum) = (0u64, 0u64, 0.0);
    let (mut se, mut raw_se) = ([0.0; 6], [0.0; 6]);
    let steps = 60_000u64;
    for k in 0..=steps {
        let t = k as f64 * T;
        // Sensors read the truth at their ticks; readings arrive `latency` later.
        for s in &sensors {
            let tick = (k as f64 / s.period).floor();
            if k > 0 && (tick * s.period).ceil() as u64 == k {
                let i = s.channel as usize;
                let bias = s.channel.bias().map_or(0.0, |b| x[b as usize]);
                let y = x[i] + bias + s.sd * rng.draw();
                flight.push((k + u64::from(s.latency), s.channel, y, s.latency));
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
        let truth = as_state(&x);
        let e = est.values();
        for i in 0..6 {
            se[i] += (e[i] - x[i]).powi(2);
            // What a controller reading raw sensors sees: the latest reading held, its
            // bias included (it cannot take it out).
            raw_se[i] += (held[i] - x[i]).powi(2);
        }
        if t >= 10.0 {
            counted += 1;
            let nees = nav.nees(&truth).expect("P is positive definite");
            nees_sum += nees;
            if nees >= CHI2_6_BAND.0 && nees <= CHI2_6_BAND.1 {
                band += 1;
            }
        }
        if k == steps {
            break;
        }
        // Pitch and surge manoeuvres (from the truth): u and w change by 1–2 cm/s in
        // the DVL's 0.1 s latency, more than its noise.
        let theta_d = 0.2 * (0.8 * t).sin();
        let u_d = 1.5 + 0.3 * (0.4 * t).sin();
        let f_u = 1116.0 * (u_d - x[3]) + 25.5 * x[3];
        let f_q = (-4061.0 * (2.0 * (x[2] - theta_d) + 2.0 * x[5])).clamp(-2000.0, 2000.0);
        nav.step(f_u, f_q).unwrap();
        // The truth's own model: nominal dynamics, the disturbances, white noise.
        let b = truth.body();
        let a = model.accel(&b, f_u, f_q);
        let (xd, zd) = kinematics(x[2], x[3], x[4]);
        let rate = [xd, zd, x[5], a.u + x[6], a.w + x[7], a.q + x[8]];
        for i in 0..q.len() {
            let r = if i < 6 { rate[i] } else { 0.0 };
            x[i] += T * r + q[i] * T.sqrt() * rng.draw();
        }
        // The current is not estimated: the truth has none.
        x[StateIndex::VX as usize] = 0.0;
        x[StateIndex::VZ as usize] = 0.0;
    }
    let n = (steps + 1) as f64;
    Run {
        in_band: band as f64 / counted as f64,
        mean_nees: nees_sum / counted as f64,
        rms: se.map(|s| (s / n).sqrt()),
        raw_rms: raw_se.map(|s| (s / n).sqrt()),
    }
}

/// SPEC §15: the NEES of the true state lies in its χ²₆ 95 % band for at least 90 % of
/// the samples after 10 s, on each of five seeds, and its mean is χ²₆'s, 6, on both
/// sides: an overconfident filter lands above, an overcautious one (R or Q too large)
/// below. A consistent filter gives 95 % in the band on average, but one run's share
/// varies: the position error x − x̂ is a slow random walk (x is only seen with its
/// drifting bias), so a run holds few independent values of it. Over seeds 1–30 the
/// share was 0.93–0.985 but once 0.84 (seed 13: x̂ about 2σ off for most of the run);
/// the per-run mean NEES had a spread of about 0.9, so the mean over five seeds lies
/// within 6 ± 2 (5 standard errors).
#[test]
fn nees_is_in_its_band() {
    let mut mean = 0.0;
    for seed in 1..=5 {
        let r = run(seed, 100, true);
        eprintln!(
            "seed {seed}: NEES in band {:.3}, mean {:.2}",
            r.in_band, r.mean_nees
        );
        assert!(r.in_band >= 0.90, "seed {seed}: {:.3}", r.in_band);
        mean += r.mean_nees / 5.0;
    }
    assert!((mean - 6.0).abs() < 2.0, "mean NEES {mean}");
}

/// The estimate beats the raw reading on every channel, and fusing the DVL at its own
/// sample beats fusing it as if it were current (in u, w and the depth they integrate
/// to), on every seed.
#[test]
fn latency_compensation_and_raw_readings() {
    for seed in 11..=13 {
        let (good, late) = (run(seed, 100, true), run(seed, 100, false));
        eprintln!(
            "seed {seed}: rms compensated {:?}\n  late {:?}\n  raw {:?}\n  in band {} late {}",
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
                good.rms[i] < 0.8 * late.rms[i],
                "{}: compensated {} late {}",
                State::NAMES[i],
                good.rms[i],
                late.rms[i]
            );
        }
        // Fusing late readings as if current is inconsistent: its NEES leaves the band.
        assert!(
            late.in_band < good.in_band - 0.1,
            "{} {}",
            late.in_band,
            good.in_band
        );
    }
}

fn started(capacity: usize) -> Navigator<Vec<Entry>> {
    let mut nav = Navigator::new(NavigatorParams::typical(), vec![Entry::EMPTY; capacity]).unwrap();
    nav.reset(&State {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    })
    .unwrap();
    nav
}

fn reading(channel: Channel, value: f64, age: u32) -> Reading {
    Reading {
        channel,
        value,
        age,
    }
}

/// A 1 m depth spike (100 σ) is rejected and counted; the estimate does not move; a
/// plausible reading right after is accepted.
#[test]
fn a_spike_is_gated() {
    let mut nav = started(8);
    for k in 0..2000 {
        if k % 100 == 0 {
            nav.update(reading(Channel::Z, 11.0, 0)).unwrap();
        }
        nav.estimate();
        nav.step(38.25, 0.0).unwrap();
    }
    let before = nav.estimate();
    let z = nav.telemetry().channels[Channel::Z as usize];
    assert_eq!((z.accepted, z.rejected), (20, 0));
    nav.update(reading(Channel::Z, before.z + 1.0, 0)).unwrap();
    let after = nav.estimate();
    let z = nav.telemetry().channels[Channel::Z as usize];
    assert_eq!(z.rejected, 1);
    assert!(z.gated_now && z.nis > 1e3, "{}", z.nis);
    assert_eq!(after, before, "a rejected reading changes nothing");
    nav.step(38.25, 0.0).unwrap();
    nav.update(reading(Channel::Z, before.z + 0.01, 0)).unwrap();
    nav.estimate();
    let z = nav.telemetry().channels[Channel::Z as usize];
    assert_eq!((z.accepted, z.rejected), (21, 1));
    assert!(z.nis < 10.0);
}

/// A DVL that falls silent is stale once `timeout` has passed without a reading, and not
/// a sample before; a reading clears it.
#[test]
fn a_silent_dvl_is_stale_after_the_timeout() {
    let mut nav = started(128);
    let timeout = FilterParams::typical().timeout;
    let last_ping = 2000u64;
    let mut stale_at = None;
    for k in 0..6000u64 {
        if k <= last_ping && k % 143 == 0 && k >= 100 {
            nav.update(reading(Channel::U, 1.5, 100)).unwrap();
            nav.update(reading(Channel::W, 0.0, 100)).unwrap();
        }
        if k % 20 == 0 {
            nav.update(reading(Channel::Q, 0.0, 0)).unwrap();
        }
        nav.estimate();
        let u = nav.telemetry().channels[Channel::U as usize];
        if u.stale && stale_at.is_none() {
            stale_at = Some(k);
        }
        assert!(
            !nav.telemetry().channels[Channel::Q as usize].stale,
            "k {k}"
        );
        nav.step(38.25, 0.0).unwrap();
    }
    let last = (0..=last_ping).rev().find(|k| k % 143 == 0).unwrap();
    let expected = last + (timeout / T).round() as u64 + 1;
    assert_eq!(
        stale_at,
        Some(expected),
        "stale one sample after {timeout} s of silence"
    );
    nav.update(reading(Channel::U, 1.5, 0)).unwrap();
    nav.estimate();
    assert!(!nav.telemetry().channels[Channel::U as usize].stale);
}

#[test]
fn the_error_contract() {
    let mut fresh = Navigator::new(NavigatorParams::typical(), vec![Entry::EMPTY; 4]).unwrap();
    assert_eq!(
        fresh.update(reading(Channel::U, 1.0, 0)),
        Err(NavError::NotStarted)
    );
    assert_eq!(fresh.step(0.0, 0.0), Err(NavError::NotStarted));
    let e = Navigator::new(NavigatorParams::typical(), Vec::new()).unwrap_err();
    assert_eq!(e.key, "navigation.history");
    let mut nav = started(4);
    assert_eq!(
        nav.update(reading(Channel::W, f64::NAN, 0)),
        Err(NavError::NonFinite("w"))
    );
    assert_eq!(
        nav.update(reading(Channel::U, 1.5, 1)),
        Err(NavError::TooOld {
            age: 1,
            available: 0
        })
    );
    for _ in 0..10 {
        nav.step(0.0, 0.0).unwrap();
    }
    assert_eq!(
        nav.update(reading(Channel::U, 1.5, 4)),
        Err(NavError::TooOld {
            age: 4,
            available: 3
        })
    );
    assert_eq!(nav.telemetry().channels[Channel::U as usize].dropped, 2);
    nav.update(reading(Channel::U, 1.5, 3)).unwrap();
    assert_eq!(
        nav.update(reading(Channel::U, 1.5, 3)),
        Err(NavError::Duplicate("u"))
    );
    let before = nav.estimate();
    assert_eq!(
        nav.step(f64::INFINITY, 0.0),
        Err(NavError::NonFinite("F_u"))
    );
    assert_eq!(nav.step(0.0, f64::NAN), Err(NavError::NonFinite("F_q")));
    assert_eq!(nav.estimate(), before, "a refused step changes nothing");
    assert!(nav
        .reset(&State {
            q: f64::NAN,
            ..State::default()
        })
        .is_err());
}

/// The order readings of one sample arrive in does not matter, nor does fusing them in
/// one call or several: the channels are fused in a fixed order at their own samples.
#[test]
fn arrival_order_does_not_matter() {
    let feed = |order: &[(Channel, f64, u32)], split: bool| {
        let mut nav = started(128);
        for k in 0..500u64 {
            if k == 300 {
                for (i, &(c, v, a)) in order.iter().enumerate() {
                    nav.update(reading(c, v, a)).unwrap();
                    if split && i == 1 {
                        nav.estimate();
                    }
                }
            }
            nav.estimate();
            nav.step(200.0, 50.0).unwrap();
        }
        nav.telemetry().state
    };
    let a = [
        (Channel::U, 1.52, 100),
        (Channel::W, 0.01, 100),
        (Channel::Z, 11.02, 0),
        (Channel::Q, 0.001, 0),
    ];
    let mut b = a;
    b.reverse();
    assert_eq!(feed(&a, false), feed(&b, false));
    let (x, y) = (feed(&a, false), feed(&a, true));
    for i in 0..N {
        assert!((x[i] - y[i]).abs() <= 1e-12 * (1.0 + x[i].abs()), "{i}");
    }
}

fn any_channel() -> impl Strategy<Value = Channel> {
    (0usize..6).prop_map(|i| Channel::from_index(i).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// Finite readings (within any vehicle's range, outliers included), ages within the
    /// history and inputs within ±2000 never give a non-finite estimate or variance.
    #[test]
    fn finite_input_gives_finite_estimates(
        steps in proptest::collection::vec(
            (proptest::collection::vec((any_channel(), -1e3f64..1e3, 0u32..40), 0..4),
             -2000.0f64..2000.0, -2000.0f64..2000.0),
            1..200),
        current in any::<bool>(),
        disturbance in any::<bool>(),
    ) {
        let mut params = NavigatorParams::typical();
        params.filter.estimate_current = current;
        params.filter.estimate_disturbance = disturbance;
        let mut nav = Navigator::new(params, vec![Entry::EMPTY; 40]).unwrap();
        nav.reset(&State { x: 0.0, z: 10.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 }).unwrap();
        for (readings, f_u, f_q) in steps {
            for (channel, value, age) in readings {
                let _ = nav.update(Reading { channel, value, age });
            }
            let e = nav.estimate();
            prop_assert!(e.is_finite(), "{:?}", e);
            let t = nav.telemetry();
            prop_assert!(t.state.iter().all(|v| v.is_finite()));
            prop_assert!(t.variance.iter().all(|v| v.is_finite() && *v >= 0.0), "{:?}", t.variance);
            let _ = nav.step(f_u, f_q);
        }
    }
}
