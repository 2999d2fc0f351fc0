//! One `Controller::step` of each controller on a realistic, moving measurement.
//!
//! The measurements are recorded once from a closed loop of Controller 1 with the
//! nominal model (Table 2, Table 4 gains, tanh path of §5.2, forward Euler), so every
//! controller is timed on the states it would see while converging onto the path.
//! `cargo bench -p auvpf-core --bench controller`

use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc,
    FuzzySmcParams, Measurement,
};
use auvpf_core::model::{kinematics, VehicleParams};
use auvpf_core::path::TanhPath;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// Samples recorded (20 s at T = 1 ms: the approach and the start of tracking).
const SAMPLES: usize = 20_000;

/// The §5.2 initial state (x = 2 m, z = 11 m, u = 1.5 m/s).
fn initial() -> Measurement {
    Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    }
}

/// Measurements of Controller 1 driving the nominal model along the tanh path.
fn trajectory() -> Vec<Measurement> {
    let params = EsoNtdParams::table4();
    let v = VehicleParams::table2().dynamics();
    let t_s = params.common.sample_time;
    let mut ctrl = EsoNtdBackstepping::new(params, TanhPath::paper(), 0.0).unwrap();
    let mut m = initial();
    let mut out = Vec::with_capacity(SAMPLES);
    for _ in 0..SAMPLES {
        out.push(m);
        let cmd = ctrl.step(&m).expect("a usable measurement");
        let a = v.accel(&m.body(), cmd.f_u, cmd.f_q);
        let (xd, zd) = kinematics(m.theta, m.u, m.w);
        m = Measurement {
            x: m.x + t_s * xd,
            z: m.z + t_s * zd,
            theta: m.theta + t_s * m.q,
            u: m.u + t_s * a.u,
            w: m.w + t_s * a.w,
            q: m.q + t_s * a.q,
        };
    }
    assert!(out.iter().all(|m| m.x.is_finite() && m.z.is_finite()));
    out
}

/// Times one `step` of `fresh` on the recorded measurements in order; the controller
/// starts over (a clone of `fresh`) whenever the recording wraps around.
fn bench_steps<C: Controller + Clone>(c: &mut Criterion, name: &str, fresh: C, ms: &[Measurement]) {
    c.bench_function(name, |b| {
        let mut ctrl = fresh.clone();
        let mut k = 0;
        b.iter(|| {
            let cmd = ctrl.step(black_box(&ms[k]));
            k += 1;
            if k == ms.len() {
                k = 0;
                ctrl = fresh.clone();
            }
            cmd
        });
    });
}

fn controllers(c: &mut Criterion) {
    let ms = trajectory();
    let path = TanhPath::paper();
    bench_steps(
        c,
        "controller1_eso_ntd_step",
        EsoNtdBackstepping::new(EsoNtdParams::table4(), path, 0.0).unwrap(),
        &ms,
    );
    bench_steps(
        c,
        "controller2_backstepping_step",
        Backstepping::new(BacksteppingParams::table4(), path, 0.0).unwrap(),
        &ms,
    );
    bench_steps(
        c,
        "controller3_fuzzy_smc_step",
        FuzzySmc::new(FuzzySmcParams::table4(), path, 0.0).unwrap(),
        &ms,
    );
}

/// One supervisor step on the recorded measurements with Controller 1's commands (the
/// cost the supervisor adds per sample; SPEC §16's target is ≤ 100 ns).
fn supervisor(c: &mut Criterion) {
    use auvpf_core::supervisor::{CommandLimits, Inputs, Supervisor, SupervisorParams};
    let ms = trajectory();
    let mut ctrl = EsoNtdBackstepping::new(EsoNtdParams::table4(), TanhPath::paper(), 0.0).unwrap();
    let cmds: Vec<_> = ms.iter().map(|m| ctrl.step(m).unwrap()).collect();
    let limits = CommandLimits {
        f_u: 2000.0,
        f_q: 2000.0,
        actuators: None,
    };
    let ages = [0.0; 6];
    let fresh = Supervisor::new(SupervisorParams::default()).unwrap();
    c.bench_function("supervisor_step", |b| {
        let mut sup = fresh;
        let mut k = 0;
        b.iter(|| {
            let d = sup.step(black_box(&Inputs {
                t: k as f64 * 0.001,
                measurement: &ms[k],
                estimate: None,
                ages: &ages,
                command: &cmds[k],
                limits: &limits,
            }));
            k += 1;
            if k == ms.len() {
                k = 0;
                sup = fresh;
            }
            d
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = controllers, supervisor
}
criterion_main!(benches);
