//! Per-sample cost of the Part II sea and sensor models (SPEC §11) at T = 1 ms, with the
//! paper vehicle moving at 2 m/s through the sea:
//!
//! - `current_sample`: [`Current::sample`] with a Gauss–Markov speed (one normal draw);
//! - `waves_20_loads`: [`WaveField::loads`], JONSWAP, 20 components, recurrence path;
//! - `waves_100_loads`: the same with 100 components;
//! - `waves_20_exact`: [`WaveField::loads_exact`], the per-component trigonometric sum;
//! - `sensors_typical`: [`Sensors::measure`] with the `typical` preset (six channels);
//! - `sea_per_sample`: all of a sample's work: current (and its body components),
//!   20-component wave loads rotated to body axes, six typical sensor channels.
//! - `waves_20_sample`: [`WaveField::sample`], loads and 3-D kinematics (SPEC §14), 20
//!   components; `waves_20_sample_spread`: the same in a short-crested sea;
//!   `waves_20_sample_plane`: [`WaveField::sample_vertical_plane`], the plants' call;
//! - `sea_per_sample_kinematics`: `sea_per_sample` with the kinematics, the diffraction
//!   force and the pressure cell.
//!
//! `cargo bench -p auvpf-sim --bench sea`

use auvpf_core::state::State;
use auvpf_sim::ocean::kinematics::diffraction;
use auvpf_sim::ocean::{
    earth_to_body, Current, CurrentParams, HullGeometry, WaveField, WaveParams,
};
use auvpf_sim::sensors::{SensorPreset, Sensors, SensorsConfig};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

const T: f64 = 0.001;

fn current() -> Current {
    let p = CurrentParams {
        speed: 0.5,
        gm_sd: 0.05,
        ..Default::default()
    };
    Current::new(&p, T).unwrap()
}

fn waves(n: u32) -> WaveField {
    let p = WaveParams {
        hs: 2.0,
        tp: 8.0,
        components: n,
        ..Default::default()
    };
    WaveField::new(&p, &HullGeometry::paper(), T).unwrap()
}

/// The vehicle's state at sample k: surging at 2 m/s, slowly heaving and pitching.
#[inline]
fn state(k: u64) -> State {
    let t = k as f64 * T;
    let phase = (k % 4096) as f64 / 4096.0;
    State {
        x: 2.0 * t,
        z: 10.0 + 0.5 * phase,
        theta: 0.02 * phase,
        u: 2.0,
        w: 0.01,
        q: 0.001,
    }
}

fn sea(c: &mut Criterion) {
    let mut cur = current();
    c.bench_function("current_sample", |b| b.iter(|| black_box(cur.sample())));

    for n in [20, 100] {
        let mut w = waves(n);
        let mut k = 0u64;
        c.bench_function(&format!("waves_{n}_loads"), |b| {
            b.iter(|| {
                let s = state(k);
                let l = w.loads(k, s.x, s.z);
                k += 1;
                black_box(l)
            })
        });
    }

    let w = waves(20);
    let mut k = 0u64;
    c.bench_function("waves_20_exact", |b| {
        b.iter(|| {
            let s = state(k);
            k += 1;
            black_box(w.loads_exact(k as f64 * T, s.x, s.z))
        })
    });

    let mut sensors = Sensors::new(&SensorsConfig::preset(SensorPreset::Typical), T).unwrap();
    let mut k = 0u64;
    c.bench_function("sensors_typical", |b| {
        b.iter(|| {
            let s = state(k);
            let m = sensors.measure(k, &s);
            k += 1;
            black_box(m)
        })
    });

    for spreading in [0.0, 2.0] {
        let p = WaveParams {
            hs: 2.0,
            tp: 8.0,
            components: 20,
            spreading,
            ..Default::default()
        };
        let mut w = WaveField::new(&p, &HullGeometry::paper(), T).unwrap();
        let mut k = 0u64;
        let name = if spreading > 0.0 {
            "waves_20_sample_spread"
        } else {
            "waves_20_sample"
        };
        c.bench_function(name, |b| {
            b.iter(|| {
                let s = state(k);
                let l = w.sample(k, [s.x, 0.0, s.z]);
                k += 1;
                black_box(l)
            })
        });
    }

    let mut w = waves(20);
    let mut k = 0u64;
    c.bench_function("waves_20_sample_plane", |b| {
        b.iter(|| {
            let s = state(k);
            let l = w.sample_vertical_plane(k, s.x, s.z);
            k += 1;
            black_box(l)
        })
    });

    let (mut cur, mut w) = (current(), waves(20));
    let mut sensors = Sensors::new(&SensorsConfig::preset(SensorPreset::Typical), T)
        .unwrap()
        .in_waves(true);
    let added_mass = [[25.6, 0.0, 0.0], [0.0, 1039.6, 0.0], [0.0, 0.0, 1478.7]];
    let mut k = 0u64;
    c.bench_function("sea_per_sample_kinematics", |b| {
        b.iter(|| {
            let s = state(k);
            let trig = s.theta.sin_cos();
            let flow = cur.sample_at(s.z);
            let sample = w.sample_vertical_plane(k, s.x, s.z);
            let (vx, vz) = sample.kinematics.velocity_xz();
            let nu_f = earth_to_body(trig, (flow.vx + vx, flow.vz + vz));
            let loads = sample.loads.to_body(trig);
            let d = diffraction(&added_mass, &sample.kinematics, trig);
            let m = sensors.measure_with_head(k, &s, sample.kinematics.pressure_head);
            k += 1;
            black_box((nu_f, loads, d, m))
        })
    });

    let (mut cur, mut w) = (current(), waves(20));
    let mut sensors = Sensors::new(&SensorsConfig::preset(SensorPreset::Typical), T).unwrap();
    let mut k = 0u64;
    c.bench_function("sea_per_sample", |b| {
        b.iter(|| {
            let s = state(k);
            let trig = s.theta.sin_cos();
            let flow = cur.sample();
            let nu_c = flow.body(trig);
            let loads = w.loads(k, s.x, s.z).to_body(trig);
            let m = sensors.measure(k, &s);
            k += 1;
            black_box((nu_c, loads, m))
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = sea
}
criterion_main!(benches);
