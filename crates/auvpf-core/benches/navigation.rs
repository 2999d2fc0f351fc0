//! The navigator's cost per sample (SPEC §15's budget: 1.5 µs on the development
//! machine), on the `typical` sensors' schedule: position, pitch and gyro at 50 Hz,
//! depth at 10 Hz, the DVL at 7 Hz fused 100 samples (0.1 s) late, so every 143rd sample
//! re-propagates 100 samples. One iteration is 1001 samples (seven DVL pings); the
//! time per sample is the iteration's divided by 1001.
//! `cargo bench -p auvpf-core --bench navigation` (15 states), `… --features waves` (17,
//! and the wave states on).

use auvpf_core::navigation::{Channel, Entry, Navigator, NavigatorParams, Reading};
use auvpf_core::state::State;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

/// Samples per iteration: seven DVL periods at T = 1 ms.
const SAMPLES: u64 = 1001;

fn start(params: NavigatorParams) -> Navigator<Vec<Entry>> {
    let mut nav = Navigator::new(params, vec![Entry::EMPTY; 128]).unwrap();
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

/// One iteration: every sample's readings (a vehicle diving at 1.5 m/s), the estimate
/// and the step.
fn samples(nav: &mut Navigator<Vec<Entry>>, k0: u64) {
    for k in k0..k0 + SAMPLES {
        let t = k as f64 * 1e-3;
        let read = |channel, value, age| Reading {
            channel,
            value,
            age,
        };
        if k % 20 == 0 {
            let _ = nav.update(read(Channel::X, 2.0 + 1.5 * t, 0));
            let _ = nav.update(read(Channel::Theta, -0.05, 0));
            let _ = nav.update(read(Channel::Q, 0.001, 0));
        }
        if k % 100 == 0 {
            let _ = nav.update(read(Channel::Z, 11.0 + 0.075 * t, 0));
        }
        if k % 143 == 0 && k >= 100 {
            let _ = nav.update(read(Channel::U, 1.5, 100));
            let _ = nav.update(read(Channel::W, 0.0, 100));
        }
        black_box(nav.estimate());
        let _ = nav.step(black_box(300.0), black_box(-150.0));
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("navigator");
    g.throughput(Throughput::Elements(SAMPLES));
    g.measurement_time(Duration::from_secs(5));
    let waves = auvpf_core::navigation::WaveModel {
        mode: auvpf_core::navigation::WaveMode::On,
        omega: 0.9358,
        head_sd: 0.2369,
        along: -0.7903,
        heave: 0.8545,
        ..auvpf_core::navigation::WaveModel::OFF
    };
    let cases = [
        ("typical sensors", false, false),
        ("typical, with the current", true, false),
        // `ocean`'s sea at 10 m (feature `waves`: 17 states).
        ("typical, with the wave states", false, true),
    ];
    for (name, current, with_waves) in cases {
        if with_waves && !cfg!(feature = "waves") {
            continue;
        }
        let mut params = NavigatorParams::typical();
        params.filter.estimate_current = current;
        if with_waves {
            params.filter.waves = waves;
        }
        let mut nav = start(params);
        let mut k = 0;
        g.bench_function(format!("{SAMPLES} samples, {name}"), |b| {
            b.iter(|| {
                samples(&mut nav, k);
                k += SAMPLES;
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
