//! The navigator's wave states (feature `waves`, `WaveModel`): the statistics of the
//! second-order model and what the depth cell's reading of z + h lets the filter know.

use auvpf_core::navigation::{
    Channel, Entry, Navigator, NavigatorParams, Reading, StateIndex, WaveMode, WaveModel,
};
use auvpf_core::state::State;

/// `ocean`'s sea at 10 m, as the simulator's `SeaFigures` gives it (head seas, 2 m/s).
fn waves() -> WaveModel {
    WaveModel {
        mode: WaveMode::On,
        omega: 0.9358,
        head_sd: 0.2369,
        along: -0.7903,
        heave: 0.8545,
        ..WaveModel::OFF
    }
}

fn navigator(model: WaveModel, history: &mut [Entry]) -> Navigator<&mut [Entry]> {
    let mut p = NavigatorParams::typical();
    p.filter.waves = model;
    Navigator::new(p, history).unwrap()
}

/// The predicted head's statistics are the sea's: with no readings, the covariance of
/// (h, ḣ) stays at its stationary value diag(σ_h², ω₀²σ_h²) (the closed form of
/// ḧ + 2ζω₀ḣ + ω₀²h = σ_w w with σ_w² = 4ζω₀³σ_h²) over 300 s, 45 correlation times
/// 1/(ζω₀), within 0.5 % (forward Euler at T = 1 ms is off by O(ω₀T) = 0.1 %), and h
/// and ḣ stay uncorrelated; so does a model of another frequency and damping.
#[test]
fn predicted_head_has_the_seas_variance() {
    for model in [
        waves(),
        WaveModel {
            omega: 2.0,
            damping: 0.3,
            head_sd: 0.1,
            ..waves()
        },
    ] {
        let mut history = vec![Entry::EMPTY; 4];
        let mut nav = navigator(model, &mut history);
        nav.reset(&State {
            z: 10.0,
            u: 1.5,
            ..State::default()
        })
        .unwrap();
        let (h, d) = (StateIndex::H as usize, StateIndex::HDot as usize);
        let var_h = model.head_sd * model.head_sd;
        let var_d = model.omega * model.omega * var_h;
        for k in 0..300_000 {
            nav.step(0.0, 0.0).unwrap();
            if k % 10_000 == 0 {
                let p = nav.covariance();
                assert!((p[h][h] / var_h - 1.0).abs() < 5e-3, "{k}: {}", p[h][h]);
                assert!((p[d][d] / var_d - 1.0).abs() < 5e-3, "{k}: {}", p[d][d]);
                assert!(p[h][d].abs() < 5e-3 * (var_h * var_d).sqrt(), "{k}");
            }
        }
    }
}

/// A deterministic draw of N(0, 1) (xorshift, Box–Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn draw(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// A vehicle held at rest 10 m deep (the truth: the nominal model, which then stays at
/// rest) under a head of the model's own statistics (an exact simulation of the
/// oscillator, the same Euler map), read by the depth cell at 10 Hz as z + h + noise
/// and by the DVL, AHRS and gyro at their rates:
/// the filter splits the reading, its depth error over the last 200 s of 300 is under
/// a fifth of the raw reading's (which is σ_h; measured: a twentieth), and the head's
/// estimate is not grossly overconfident: its error is within 1.96 of its predicted sd
/// for at least 85 % of the samples (95 % for a consistent filter; the split of the
/// reading into z and h errs slowly, so 200 s hold only some ten independent values of
/// it and one seed's share varies by several points: measured 91–99.9 %), on three
/// seeds.
#[test]
fn depth_reading_is_split_into_depth_and_head() {
    let model = WaveModel {
        along: 0.0,
        heave: 0.0,
        ..waves()
    };
    for seed in 1..=3u64 {
        let mut history = vec![Entry::EMPTY; 4];
        let mut nav = navigator(model, &mut history);
        let mut rng = Normal(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let t = 0.001;
        let (w0, z) = (model.omega, 2.0 * model.damping * model.omega);
        let sigma_w = model.forcing_sd();
        let (mut h, mut hd) = (model.head_sd * rng.draw(), w0 * model.head_sd * rng.draw());
        let noise = NavigatorParams::typical().filter.noise.z;
        let depth = 10.0;
        nav.reset(&State {
            z: depth + h,
            ..State::default()
        })
        .unwrap();
        let (mut se, mut raw, mut n, mut within, mut counted) = (0.0, 0.0, 0u64, 0u64, 0u64);
        for k in 1..=300_000u64 {
            nav.step(0.0, 0.0).unwrap();
            let (h0, hd0) = (h, hd);
            h += t * hd0;
            hd += t * (-w0 * w0 * h0 - z * hd0) + sigma_w * t.sqrt() * rng.draw();
            if k % 100 == 0 {
                let y = depth + h + noise * rng.draw();
                nav.update(Reading {
                    channel: Channel::Z,
                    value: y,
                    age: 0,
                })
                .unwrap();
            }
            // The DVL (7 Hz), the AHRS and the gyro (50 Hz) read the vehicle at rest.
            let sd = NavigatorParams::typical().filter.noise;
            if k % 143 == 0 {
                for (c, sd) in [(Channel::U, sd.u), (Channel::W, sd.w)] {
                    let value = sd * rng.draw();
                    nav.update(Reading {
                        channel: c,
                        value,
                        age: 0,
                    })
                    .unwrap();
                }
            }
            if k % 20 == 0 {
                for (c, sd) in [(Channel::Theta, sd.theta), (Channel::Q, sd.q)] {
                    let value = sd * rng.draw();
                    nav.update(Reading {
                        channel: c,
                        value,
                        age: 0,
                    })
                    .unwrap();
                }
            }
            nav.estimate();
            if k > 100_000 {
                let est = nav.filter_estimate();
                se += (est.z - depth).powi(2);
                raw += h * h;
                n += 1;
                let tel = nav.telemetry();
                let (hi, e) = (
                    StateIndex::H as usize,
                    tel.state[StateIndex::H as usize] - h,
                );
                counted += 1;
                if e.abs() <= 1.96 * tel.variance[hi].sqrt() {
                    within += 1;
                }
            }
        }
        let (rms, raw_rms) = ((se / n as f64).sqrt(), (raw / n as f64).sqrt());
        let share = within as f64 / counted as f64;
        eprintln!("seed {seed}: depth rms {rms}, raw {raw_rms}, head within 2σ {share}");
        assert!(rms < 0.2 * raw_rms, "seed {seed}: {rms} against {raw_rms}");
        assert!(share >= 0.85, "seed {seed}: {share}");
    }
}

/// With the low-frequency output the controller sees z + h (the reading's depth): the
/// estimate's depth is the filter's z plus its h; with `low_frequency = false` the
/// filter's z.
#[test]
fn low_frequency_output_adds_the_head() {
    for low_frequency in [true, false] {
        let model = WaveModel {
            low_frequency,
            ..waves()
        };
        let mut history = vec![Entry::EMPTY; 4];
        let mut nav = navigator(model, &mut history);
        nav.reset(&State {
            z: 10.3,
            u: 1.5,
            ..State::default()
        })
        .unwrap();
        for k in 0..3_000 {
            if k % 100 == 0 {
                nav.update(Reading {
                    channel: Channel::Z,
                    value: 10.0 + 0.3 * (0.9 * k as f64 * 1e-3).cos(),
                    age: 0,
                })
                .unwrap();
            }
            nav.estimate();
            nav.step(0.0, 0.0).unwrap();
        }
        let out = nav.estimate();
        let tel = nav.telemetry();
        let (z, h) = (
            tel.state[StateIndex::Z as usize],
            tel.state[StateIndex::H as usize],
        );
        let want = if low_frequency { z + h } else { z };
        assert!(
            (out.z - want).abs() < 1e-9,
            "{low_frequency}: {} {want}",
            out.z
        );
        assert!(h.abs() > 0.01, "the head is estimated: {h}");
    }
}
