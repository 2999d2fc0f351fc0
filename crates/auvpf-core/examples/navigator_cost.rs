//! A fixed amount of navigator work for whole-process timing (A/B comparisons of the
//! estimator's cost; `benches/navigation.rs` is the per-sample figure): the `typical`
//! sensors' schedule of that bench (x, θ, q at 50 Hz, z at 10 Hz, the DVL at 7 Hz fused
//! 100 samples late) for `SAMPLES` samples (argument 1, default 2 000 000), then the
//! wall time per sample.
//! `cargo run --release -p auvpf-core --example navigator_cost -- 2000000` (with
//! `--features waves` and a second argument `waves`: the wave states on).

use auvpf_core::navigation::{Channel, Entry, Navigator, NavigatorParams, Reading};
use auvpf_core::state::State;
use std::hint::black_box;

fn main() {
    let samples: u64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("a sample count"))
        .unwrap_or(2_000_000);
    #[allow(unused_mut)]
    let mut params = NavigatorParams::typical();
    // Argument 2 `waves` (feature `waves`): `ocean`'s sea at 10 m in the wave states.
    #[cfg(feature = "waves")]
    if std::env::args().nth(2).as_deref() == Some("waves") {
        use auvpf_core::navigation::{WaveMode, WaveModel};
        params.filter.waves = WaveModel {
            mode: WaveMode::On,
            omega: 0.9358,
            head_sd: 0.2369,
            along: -0.7903,
            heave: 0.8545,
            ..WaveModel::OFF
        };
    }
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
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for k in 0..samples {
        let t = k as f64 * 1e-3;
        let read = |channel, value, age| Reading {
            channel,
            value,
            age,
        };
        if k.is_multiple_of(20) {
            let _ = nav.update(read(Channel::X, 2.0 + 1.5 * t, 0));
            let _ = nav.update(read(Channel::Theta, -0.05, 0));
            let _ = nav.update(read(Channel::Q, 0.001, 0));
        }
        if k.is_multiple_of(100) {
            let _ = nav.update(read(Channel::Z, 11.0 + 0.075 * t, 0));
        }
        if k.is_multiple_of(143) && k >= 100 {
            let _ = nav.update(read(Channel::U, 1.5, 100));
            let _ = nav.update(read(Channel::W, 0.0, 100));
        }
        sum += black_box(nav.estimate()).z;
        let _ = nav.step(black_box(300.0), black_box(-150.0));
    }
    let ns = start.elapsed().as_nanos() as f64 / samples as f64;
    println!("{ns:.1} ns per sample (checksum {sum:.6e})");
}
