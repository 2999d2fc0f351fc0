//! The 3-D navigator on seeded closed-loop runs whose truth is the filter's own model
//! driven by the process noise it assumes, read by sensors at the `typical` rates with
//! the noise it assumes: consistency (NEES), accuracy against the raw readings,
//! latency compensation, gating, staleness and refusals.

use super::*;
use crate::remus100_6dof::Remus100SixDof;
use std::{vec, vec::Vec};

/// Sample time of the test runs, s (the DVL's 0.1 s latency is 10 samples).
const T: f64 = 0.01;
/// Samples between readings per channel (x y z φ θ ψ u v w p q r): 50 Hz, 10 Hz depth,
/// the DVL's 7 Hz as every 14th sample (7.1 Hz).
const EVERY: [u64; 12] = [2, 2, 10, 2, 2, 2, 14, 14, 14, 2, 2, 2];
/// The DVL's latency, samples.
const DVL_LATENCY: u64 = 10;

/// splitmix64 and Box–Muller: the tests' own seeded normal draws.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn draw(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        libm::sqrt(-2.0 * libm::log(a)) * libm::cos(2.0 * core::f64::consts::PI * b)
    }
}

/// What a run is to do besides the nominal.
#[derive(Clone, Copy, Default)]
struct Options {
    /// Fuse the DVL's late readings as if taken now (age 0).
    ignore_latency: bool,
    /// A depth reading this far off (m) at 20 s.
    spike: Option<f64>,
    /// No depth reading at 20 s.
    skip_z_at_20: bool,
    /// The DVL falls silent from this time on, s.
    dvl_silent_from: Option<f64>,
}

/// What a run measured.
struct Outcome {
    /// Fraction of samples after 10 s whose NEES lies in χ²₁₂'s 95 % band.
    nees_in_band: f64,
    /// RMS error of the estimate per channel, after 10 s.
    rms_filter: [f64; 12],
    /// RMS error of the raw reading (held, delayed) per channel, after 10 s.
    rms_raw: [f64; 12],
    /// The largest |depth error| of the estimate after the spike.
    max_z_error_after_spike: f64,
    /// Per sample after the DVL fell silent: (time since, u stale).
    silent: Vec<(f64, bool)>,
    telemetry: Nav3dTelemetry,
}

/// The sample of the depth spike (20 s).
const SPIKE_SAMPLE: u64 = 2000;

/// χ²₁₂'s 2.5 % and 97.5 % points.
const NEES_BAND: (f64, f64) = (4.403_788_5, 23.336_664);

fn run(seed: u64, seconds: f64, o: Options) -> Outcome {
    let params = Navigator3dParams::typical(T, Remus100SixDof::PRESTERO)
        .with_current(0.013, 0.0)
        .with_disturbance([0.02; 6], [0.0; 6]);
    let model = Model::new(&params.vehicle).unwrap();
    let trim = params.vehicle.dynamics().unwrap().level_trim(1.5).unwrap();
    let mut history = vec![Entry3d::EMPTY; 32];
    let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
    let mut rng = Normal(seed);
    let start = State3d {
        z: 10.0,
        phi: trim.phi,
        theta: trim.theta,
        u: trim.u,
        v: trim.v,
        w: trim.w,
        ..State3d::default()
    };
    let mut truth = [0.0; N3];
    truth[..NV].copy_from_slice(&start.values());
    nav.reset(&start).unwrap();
    let noise_sd = params.noise;
    let mut raw = start.values();
    let mut past: Vec<[f64; N3]> = Vec::new();
    let steps = (seconds / T) as u64;
    let (mut in_band, mut counted) = (0u64, 0u64);
    let (mut se_filter, mut se_raw) = ([0.0; 12], [0.0; 12]);
    let mut max_z_error_after_spike: f64 = 0.0;
    let mut silent = Vec::new();
    for k in 0..steps {
        let time = k as f64 * T;
        past.push(truth);
        // Readings of the truth `age` samples ago, with its biases and white noise.
        for c in Channel3d::ALL {
            let ch = c as usize;
            let dvl = (6..9).contains(&ch);
            let latency = if dvl { DVL_LATENCY } else { 0 };
            if k < latency || (k - latency) % EVERY[ch] != 0 {
                continue;
            }
            if dvl && o.dvl_silent_from.is_some_and(|t| time >= t) {
                continue;
            }
            let then = &past[(k - latency) as usize];
            let mut value =
                then[c.state()] + c.bias().map_or(0.0, |b| then[b]) + noise_sd[ch] * rng.draw();
            if c == Channel3d::Z && k == SPIKE_SAMPLE {
                if o.skip_z_at_20 {
                    continue;
                }
                value += o.spike.unwrap_or(0.0);
            }
            raw[ch] = value;
            let age = if o.ignore_latency { 0 } else { latency as u32 };
            nav.update(Reading3d {
                channel: c,
                value,
                age,
            })
            .unwrap();
        }
        let est = nav.estimate();
        let e = est.values();
        if time >= 10.0 {
            let reference = State3d::from_values(core::array::from_fn(|i| truth[i]));
            let nees = nav.nees(&reference).unwrap();
            counted += 1;
            if (NEES_BAND.0..=NEES_BAND.1).contains(&nees) {
                in_band += 1;
            }
            for i in 0..12 {
                let mut ef = e[i] - truth[i];
                let mut er = raw[i] - truth[i];
                if (3..6).contains(&i) {
                    ef = wrap_angle(ef);
                    er = wrap_angle(er);
                }
                se_filter[i] += ef * ef;
                se_raw[i] += er * er;
            }
        }
        if o.spike.is_some() && time >= 20.0 {
            max_z_error_after_spike = max_z_error_after_spike.max((e[2] - truth[2]).abs());
        }
        if let Some(t0) = o.dvl_silent_from {
            if time >= t0 {
                silent.push((time - t0, nav.telemetry().channels[6].stale));
            }
        }
        // A PD autopilot on the estimate: heading and pitch following slow sines.
        let psi_ref = 0.5 * libm::sin(0.3 * time);
        let theta_ref = trim.theta + 0.08 * libm::sin(0.2 * time);
        let clamp = |v: f64| v.clamp(-0.3, 0.3);
        let fins = Fins {
            n: trim.fins.n,
            delta_s: clamp(trim.fins.delta_s + 2.0 * (est.theta - theta_ref) + 2.0 * est.q),
            delta_r: clamp(trim.fins.delta_r + 2.0 * (est.psi - psi_ref) + 2.0 * est.r),
        };
        nav.step(&fins).unwrap();
        // The truth: the same Euler step, plus the process noise the filter assumes.
        let mut v = [0.0; NV];
        v.copy_from_slice(&truth[..NV]);
        let current = [truth[21], truth[22], truth[23]];
        let mut d = [0.0; 6];
        d.copy_from_slice(&truth[24..]);
        let rate = model.rate(&v, &current, &d, &fins, None);
        for i in 0..N3 {
            let drift = if i < NV { T * rate[i] } else { 0.0 };
            truth[i] += drift + libm::sqrt(T) * params.process[i] * rng.draw();
        }
        assert!(
            truth[4].abs() < 0.6 && truth[3].abs() < 0.6,
            "the autopilot holds"
        );
    }
    let n = counted as f64;
    Outcome {
        nees_in_band: in_band as f64 / n,
        rms_filter: se_filter.map(|s| libm::sqrt(s / n)),
        rms_raw: se_raw.map(|s| libm::sqrt(s / n)),
        max_z_error_after_spike,
        silent,
        telemetry: *nav.telemetry(),
    }
}

#[test]
fn nees_lies_in_its_band_and_every_channel_beats_the_raw_reading() {
    for seed in [1, 2, 3, 4] {
        let o = run(seed, 40.0, Options::default());
        // A consistent filter's NEES lies in the band 95 % of the time; its samples are
        // correlated, so one run's fraction spreads: ≥ 90 % is SPEC §15's criterion.
        assert!(
            o.nees_in_band >= 0.90,
            "seed {seed}: NEES in band {:.3}",
            o.nees_in_band
        );
        for (i, name) in State3d::NAMES.iter().enumerate() {
            assert!(
                o.rms_filter[i] < o.rms_raw[i],
                "seed {seed}: {name} RMS {:.3e} (filter) vs {:.3e} (raw)",
                o.rms_filter[i],
                o.rms_raw[i]
            );
        }
        for c in Channel3d::ALL {
            let t = &o.telemetry.channels[c as usize];
            assert!(t.accepted > 0 && !t.stale, "seed {seed}: {}", c.name());
        }
    }
}

#[test]
fn latency_compensation_beats_fusing_late_readings_as_current() {
    for seed in [5, 6, 7] {
        let compensated = run(seed, 30.0, Options::default());
        let late = run(
            seed,
            30.0,
            Options {
                ignore_latency: true,
                ..Options::default()
            },
        );
        let sum = |o: &Outcome| (6..9).map(|i| o.rms_filter[i]).sum::<f64>();
        assert!(
            sum(&compensated) < sum(&late),
            "seed {seed}: u+v+w RMS {:.4e} compensated vs {:.4e} late",
            sum(&compensated),
            sum(&late)
        );
        assert!(compensated.nees_in_band > late.nees_in_band);
    }
}

#[test]
fn a_depth_spike_is_gated() {
    // The same run without that reading.
    let clean = run(
        8,
        25.0,
        Options {
            skip_z_at_20: true,
            ..Options::default()
        },
    );
    let spiked = run(
        8,
        25.0,
        Options {
            spike: Some(2.0),
            ..Options::default()
        },
    );
    let z = Channel3d::Z as usize;
    // Rejected, so the estimate is that run's bit for bit (the same draws).
    assert_eq!(
        spiked.telemetry.channels[z].rejected,
        clean.telemetry.channels[z].rejected + 1
    );
    assert_eq!(spiked.telemetry.state, clean.telemetry.state);
    assert_eq!(spiked.telemetry.variance, clean.telemetry.variance);
    assert!(
        spiked.max_z_error_after_spike < 0.05,
        "{}",
        spiked.max_z_error_after_spike
    );
}

#[test]
fn a_silent_dvl_is_stale_within_the_timeout() {
    let o = run(
        9,
        20.0,
        Options {
            dvl_silent_from: Some(15.0),
            ..Options::default()
        },
    );
    let timeout = Navigator3dParams::typical(T, Remus100SixDof::PRESTERO).timeout;
    // The last reading taken before 15 s arrives ≤ 0.1 s after and was taken ≤ 0.14 s
    // before: stale once silent for the timeout after that arrival.
    for &(since, stale) in &o.silent {
        if since <= timeout - 0.15 {
            assert!(!stale, "stale {since} s after the DVL fell silent");
        }
        if since > timeout + 0.1 + 1e-9 {
            assert!(stale, "not stale {since} s after the DVL fell silent");
        }
    }
    assert!(o.silent.last().unwrap().1);
}

#[test]
fn in_the_vertical_plane_the_lateral_states_stay_zero() {
    // K_Q = 0 (no roll torque), v = p = r = φ = ψ = 0, rudder 0: the lateral rates and
    // their Jacobian's couplings to the vertical states vanish, so lateral readings of 0
    // leave the lateral estimate exactly 0 and the vertical block uncorrelated with it.
    let vehicle = Remus100SixDof {
        K_Q: 0.0,
        ..Remus100SixDof::PRESTERO
    };
    let params = Navigator3dParams::typical(T, vehicle);
    let mut history = vec![Entry3d::EMPTY; 16];
    let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
    nav.reset(&State3d {
        z: 5.0,
        u: 1.5,
        ..State3d::default()
    })
    .unwrap();
    let lateral = [1, 3, 5, 7, 9, 11];
    let vertical = [0, 2, 4, 6, 8, 10];
    for k in 0..500u32 {
        for c in Channel3d::ALL {
            let dvl = (6..9).contains(&(c as usize));
            if dvl && k < 10 {
                continue;
            }
            let value = match c {
                Channel3d::X => 1.5 * f64::from(k) * T,
                Channel3d::Z => 5.0 + 0.01 * libm::sin(f64::from(k) * 0.05),
                Channel3d::U => 1.5,
                Channel3d::Theta => 0.01,
                _ => 0.0,
            };
            nav.update(Reading3d {
                channel: c,
                value,
                age: if dvl { 10 } else { 0 },
            })
            .unwrap();
        }
        let e = nav.estimate().values();
        let p = nav.covariance();
        for i in lateral {
            assert_eq!(e[i], 0.0, "{} at sample {k}", State3d::NAMES[i]);
            for j in vertical {
                assert_eq!(p[i][j], 0.0, "P[{i}][{j}] at sample {k}");
            }
        }
        nav.step(&Fins {
            n: 120.0,
            delta_s: 0.01,
            delta_r: 0.0,
        })
        .unwrap();
    }
}

#[test]
fn refusals_leave_the_filter_as_it_was() {
    let params = Navigator3dParams::typical(T, Remus100SixDof::PRESTERO);
    let mut history = vec![Entry3d::EMPTY; 8];
    let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
    let fins = Fins {
        n: 120.0,
        ..Fins::default()
    };
    assert_eq!(nav.step(&fins), Err(NavError::NotStarted));
    nav.reset(&State3d {
        u: 1.5,
        ..State3d::default()
    })
    .unwrap();
    nav.step(&fins).unwrap();
    let (before, p_before) = (nav.filter_estimate(), *nav.covariance());
    let bad = Fins {
        delta_r: f64::NAN,
        ..fins
    };
    assert_eq!(nav.step(&bad), Err(NavError::NonFinite("delta_r")));
    let nan = Reading3d {
        channel: Channel3d::Psi,
        value: f64::INFINITY,
        age: 0,
    };
    assert_eq!(nav.update(nan), Err(NavError::NonFinite("psi")));
    let old = Reading3d {
        channel: Channel3d::U,
        value: 1.5,
        age: 5,
    };
    assert!(matches!(
        nav.update(old),
        Err(NavError::TooOld { age: 5, .. })
    ));
    assert_eq!(nav.telemetry().channels[6].dropped, 1);
    assert_eq!(
        (nav.filter_estimate(), *nav.covariance()),
        (before, p_before)
    );
    let once = Reading3d {
        channel: Channel3d::Z,
        value: 0.0,
        age: 0,
    };
    nav.update(once).unwrap();
    assert_eq!(nav.update(once), Err(NavError::Duplicate("z")));
    // A state no vehicle reaches: the prediction overflows and is refused.
    nav.reset(&State3d {
        u: 1e200,
        ..State3d::default()
    })
    .unwrap();
    let (before, p_before) = (nav.filter_estimate(), *nav.covariance());
    assert_eq!(nav.step(&fins), Err(NavError::Diverged));
    assert_eq!(
        (nav.filter_estimate(), *nav.covariance()),
        (before, p_before)
    );
    // Keys are named.
    let mut p = params;
    p.noise[5] = 0.0;
    assert_eq!(
        Navigator3d::new(p, &mut history[..]).unwrap_err().key,
        "navigation.noise.psi"
    );
    let mut p = params;
    p.process[19] = -1.0;
    assert_eq!(
        Navigator3d::new(p, &mut history[..]).unwrap_err().key,
        "navigation.process.b_q"
    );
    assert_eq!(
        Navigator3d::new(params, &mut [][..]).unwrap_err().key,
        "navigation.history"
    );
}

#[test]
fn a_heading_reading_across_pi_is_a_small_innovation() {
    let params = Navigator3dParams::typical(T, Remus100SixDof::PRESTERO);
    let mut history = vec![Entry3d::EMPTY; 4];
    let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
    let pi = core::f64::consts::PI;
    nav.reset(&State3d {
        psi: pi - 0.001,
        ..State3d::default()
    })
    .unwrap();
    nav.update(Reading3d {
        channel: Channel3d::Psi,
        value: -pi + 0.001,
        age: 0,
    })
    .unwrap();
    let psi = nav.estimate().psi;
    let t = nav.telemetry().channels[Channel3d::Psi as usize];
    assert_eq!((t.accepted, t.rejected), (1, 0));
    // Moved towards π (the reading, 0.002 rad ahead), not back across the circle.
    assert!(psi > pi - 0.001 && psi < pi + 0.001, "{psi}");
}

#[test]
fn a_lasting_offset_is_reacquired_after_the_set_rejections() {
    let params = Navigator3dParams::typical(T, Remus100SixDof::PRESTERO);
    assert_eq!(params.reacquire, 5);
    let mut history = vec![Entry3d::EMPTY; 4];
    let mut nav = Navigator3d::new(params, &mut history[..]).unwrap();
    nav.reset(&State3d {
        z: 10.0,
        ..State3d::default()
    })
    .unwrap();
    let z = Channel3d::Z as usize;
    let fins = Fins::default();
    // The depth reads 0.5 m deeper from now on (the filter's z sd is ~1 cm).
    for reading in 1..=8u32 {
        nav.update(Reading3d {
            channel: Channel3d::Z,
            value: 10.5,
            age: 0,
        })
        .unwrap();
        let e = nav.estimate();
        let t = nav.telemetry().channels[z];
        if reading <= 5 {
            assert_eq!((t.rejected, t.reacquired), (u64::from(reading), 0));
            // Rejected: only the prediction moves it (the buoyant hull rises slowly).
            assert!((e.z - 10.0).abs() < 0.05, "{}", e.z);
        } else {
            assert_eq!((t.rejected, t.reacquired), (5, 1), "reading {reading}");
            // Re-acquired: the estimate moved most of the way to the readings.
            assert!(e.z > 10.4, "reading {reading}: {}", e.z);
        }
        for _ in 0..10 {
            nav.step(&fins).unwrap();
        }
    }
}
