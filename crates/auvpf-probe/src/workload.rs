//! The probe's workload, compiled alike for the Cortex-M4F and for the host: Controller
//! 1 (Table 4) on the paper's tanh path (Eq. 36), in closed loop with its own nominal
//! model (Table 2, forward Euler, T = 1 ms), from the `uncertain` scenario's initial
//! state. Every command and pre-saturation command goes into an FNV-1a hash of its bits,
//! so the target's result can be compared with the host's bit for bit.

use auvpf_core::controller::{Command, Controller, EsoNtdBackstepping, EsoNtdParams, Measurement};
use auvpf_core::model::{kinematics, VehicleParams};
use auvpf_core::path::TanhPath;
use core::hint::black_box;

/// The controller the probe runs.
pub type Controller1 = EsoNtdBackstepping<TanhPath>;

/// Samples run: 2 s of control at T = 1 ms.
pub const STEPS: u32 = 2000;

/// What a run gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// FNV-1a over the bits of F_u, F_q, F_u_cmd, F_q_cmd of every sample.
    pub hash: u64,
    /// Sum over the steps of the timer ticks one `step` took.
    pub ticks: u64,
    /// The most ticks one `step` took.
    pub max_ticks: u32,
    /// The last applied command.
    pub last: Command,
}

fn fnv1a(hash: u64, value: f64) -> u64 {
    value.to_bits().to_le_bytes().iter().fold(hash, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Runs [`STEPS`] samples. `stamp` reads a free-running timer that counts up modulo
/// `mask + 1` (the target's SysTick, 24 bits); each controller step is timed with it,
/// the plant is not. `None` if the core refuses the parameters (it does not).
pub fn closed_loop(mut stamp: impl FnMut() -> u32, mask: u32) -> Option<Outcome> {
    // black_box: the compiler must not evaluate the run at compile time.
    let params = black_box(EsoNtdParams::table4());
    let path = black_box(TanhPath::paper());
    let mut ctrl = Controller1::new(params, path, 0.0).ok()?;
    let model = VehicleParams::table2().dynamics();
    let t_s = params.common.sample_time;
    let mut s = black_box(Measurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    });
    let mut out = Outcome {
        hash: 0xcbf2_9ce4_8422_2325,
        ticks: 0,
        max_ticks: 0,
        last: Command::default(),
    };
    for _ in 0..STEPS {
        let t0 = stamp();
        // A refused sample (none on this trajectory) would count as a zero command.
        let cmd = ctrl.step(&s).unwrap_or_default();
        let t1 = stamp();
        let dt = t1.wrapping_sub(t0) & mask;
        out.ticks += u64::from(dt);
        out.max_ticks = out.max_ticks.max(dt);
        let t = ctrl.telemetry();
        out.hash = [cmd.f_u, cmd.f_q, t.f_u_cmd, t.f_q_cmd]
            .into_iter()
            .fold(out.hash, fnv1a);
        out.last = cmd;
        // The nominal plant, forward Euler: enough to close the loop.
        let a = model.accel(&s.body(), cmd.f_u, cmd.f_q);
        let (x_dot, z_dot) = kinematics(s.theta, s.u, s.w);
        s = Measurement {
            x: s.x + t_s * x_dot,
            z: s.z + t_s * z_dot,
            theta: s.theta + t_s * s.q,
            u: s.u + t_s * a.u,
            w: s.w + t_s * a.w,
            q: s.q + t_s * a.q,
        };
    }
    Some(out)
}
