//! Instructions per controller step (run under `valgrind --tool=callgrind`): K steps of
//! each controller on a recorded closed-loop trajectory; K from the first argument.
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Controller, EsoNtdBackstepping, EsoNtdParams, FuzzySmc,
    FuzzySmcParams, Measurement,
};
use auvpf_core::model::{kinematics, VehicleParams};
use auvpf_core::path::TanhPath;
use std::hint::black_box;

fn trajectory(n: usize) -> Vec<Measurement> {
    let params = EsoNtdParams::table4();
    let v = VehicleParams::table2().dynamics();
    let t_s = params.common.sample_time;
    let mut ctrl = EsoNtdBackstepping::new(params, TanhPath::paper(), 0.0).unwrap();
    let mut m = Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(m);
        let cmd = ctrl.step(&m).unwrap();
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
    out
}

fn run<C: Controller + Clone>(fresh: C, ms: &[Measurement], k: usize) {
    let mut c = fresh.clone();
    for i in 0..k {
        let j = i % ms.len();
        if j == 0 {
            c = fresh.clone();
        }
        let _ = black_box(c.step(black_box(&ms[j])));
    }
}

fn main() {
    let k: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let which: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let ms = trajectory(20_000);
    let path = TanhPath::paper();
    match which {
        1 => run(
            EsoNtdBackstepping::new(EsoNtdParams::table4(), path, 0.0).unwrap(),
            &ms,
            k,
        ),
        2 => run(
            Backstepping::new(BacksteppingParams::table4(), path, 0.0).unwrap(),
            &ms,
            k,
        ),
        _ => run(
            FuzzySmc::new(FuzzySmcParams::table4(), path, 0.0).unwrap(),
            &ms,
            k,
        ),
    }
}
