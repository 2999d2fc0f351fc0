//! The probe's workload, compiled alike for the Cortex-M4F and for the host: Controller
//! 1 (Table 4) on the paper's tanh path (Eq. 36), in closed loop with its own nominal
//! model (Table 2, forward Euler, T = 1 ms), from the `uncertain` scenario's initial
//! state. Every command and pre-saturation command goes into an FNV-1a hash of its bits,
//! so the target's result can be compared with the host's bit for bit.
//!
//! The second workload ([`navigated_loop`]) closes the same loop through the navigator
//! (SPEC §15): Controller 1 gets the estimate, not the state, from sensors at their own
//! rates with the DVL's latency, and the commands and estimates are hashed alike.

use crate::fnv::{fnv1a, OFFSET};
use auvpf_core::controller::{Command, Controller, EsoNtdBackstepping, EsoNtdParams, Measurement};
use auvpf_core::model::{kinematics, Dynamics, VehicleParams};
use auvpf_core::navigation::{
    Channel, Checkpoint, Navigator, NavigatorParams, Reading, Sample, Strided,
};
use auvpf_core::path::TanhPath;
use core::hint::black_box;

/// The controller the probe runs.
pub type Controller1 = EsoNtdBackstepping<TanhPath>;

/// Samples run: 2 s of control at T = 1 ms.
pub const STEPS: u32 = 2000;

/// What a run gives.
// The size build (no semihosting) runs only the navigated loop.
#[cfg_attr(
    all(target_os = "none", not(feature = "semihosting")),
    allow(dead_code)
)]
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

/// One sample of the nominal plant (forward Euler, `t_s` s) under `cmd`.
#[inline(never)]
fn plant(model: &Dynamics, t_s: f64, s: &Measurement, cmd: &Command) -> Measurement {
    let a = model.accel(&s.body(), cmd.f_u, cmd.f_q);
    let (x_dot, z_dot) = kinematics(s.theta, s.u, s.w);
    Measurement {
        x: s.x + t_s * x_dot,
        z: s.z + t_s * z_dot,
        theta: s.theta + t_s * s.q,
        u: s.u + t_s * a.u,
        w: s.w + t_s * a.w,
        q: s.q + t_s * a.q,
    }
}

/// Runs [`STEPS`] samples. `stamp` reads a free-running timer that counts up modulo
/// `mask + 1` (the target's SysTick, 24 bits); each controller step is timed with it,
/// the plant is not. `None` if the core refuses the parameters (it does not).
// The size build (no semihosting) runs only the navigated loop.
#[cfg_attr(
    all(target_os = "none", not(feature = "semihosting")),
    allow(dead_code)
)]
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
        hash: OFFSET,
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
        s = plant(&model, t_s, &s, &cmd);
    }
    Some(out)
}

/// The navigator's history on the probe: a checkpoint every 10 samples, 110 samples, so
/// the DVL's 100-sample latency (0.1 s at T = 1 ms) is always within reach
/// (`max_age` = 110 − 10 = 100): 110 × 160 B + 11 × 1 080 B = 29 480 B, against the
/// plain history's 101 × 1 240 B = 125 240 B.
pub const NAV_SAMPLES: usize = 110;
/// Checkpoints of the probe's history (a stride of 10).
pub const NAV_CHECKPOINTS: usize = 11;
/// The DVL's latency, samples.
pub const DVL_LATENCY: u32 = 100;

/// The navigator the probe runs.
pub type Nav<'a> = Navigator<Strided<&'a mut [Sample], &'a mut [Checkpoint]>>;

/// What the navigated run gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavOutcome {
    /// FNV-1a over the bits of F_u, F_q and the six estimates of every sample.
    pub hash: u64,
    /// Sum over the samples of the ticks the navigator took (updates, estimate, step).
    pub ticks: u64,
    /// The most ticks one sample's navigation took (a DVL reading's re-propagation).
    pub max_ticks: u32,
    /// Sum over the samples of the ticks the controller's step took.
    pub ctrl_ticks: u64,
    /// Readings the navigator accepted, all channels.
    pub accepted: u64,
    /// The last estimate of z, m.
    pub last_z: f64,
}

/// xorshift64*: a uniform draw in [−1, 1), the same bits on every target.
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    let u = (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
    2.0 * u - 1.0
}

/// [`STEPS`] samples of Controller 1 fed by the navigator's estimate (SPEC §15): the
/// truth is the nominal plant of [`closed_loop`]; the sensors read it at the `typical`
/// preset's rates with uniform noise of its σ (position and pitch and gyro 50 Hz, depth
/// 10 Hz, DVL u and w 7 Hz, [`DVL_LATENCY`] samples late). Each sample: the readings
/// that arrived, `estimate()` to the controller, `step` with its command. `stamp` and
/// `mask` as in [`closed_loop`]. `None` if the core refuses something (it does not).
pub fn navigated_loop(
    samples: &mut [Sample],
    checkpoints: &mut [Checkpoint],
    mut stamp: impl FnMut() -> u32,
    mask: u32,
) -> Option<NavOutcome> {
    let params = black_box(EsoNtdParams::table4());
    let mut ctrl = Controller1::new(params, black_box(TanhPath::paper()), 0.0).ok()?;
    let nav_params = black_box(NavigatorParams::typical());
    let sd = nav_params.filter.noise;
    let history = Strided::new(samples, checkpoints).ok()?;
    let mut nav: Nav = Navigator::new(nav_params, history).ok()?;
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
    nav.reset(&s).ok()?;
    // √3: a uniform draw on [−a, a) has σ = a/√3.
    let noise = |rng: &mut u64, sd: f64| 1.732_050_807_568_877_2 * sd * uniform(rng);
    let mut rng = 0x9e37_79b9_7f4a_7c15_u64;
    // The DVL ping in flight: (arrival sample, u, w).
    let mut dvl: Option<(u32, f64, f64)> = None;
    let mut out = NavOutcome {
        hash: OFFSET,
        ticks: 0,
        max_ticks: 0,
        ctrl_ticks: 0,
        accepted: 0,
        last_z: 0.0,
    };
    let reading = |channel, value, age| Reading {
        channel,
        value,
        age,
    };
    for k in 0..STEPS {
        // What the sensors give at this sample (drawn before the timer starts).
        let mut batch = [None; 6];
        if k > 0 && k % 20 == 0 {
            batch[0] = Some(reading(Channel::X, s.x + noise(&mut rng, sd.x), 0));
            batch[1] = Some(reading(
                Channel::Theta,
                s.theta + noise(&mut rng, sd.theta),
                0,
            ));
            batch[2] = Some(reading(Channel::Q, s.q + noise(&mut rng, sd.q), 0));
        }
        if k > 0 && k % 100 == 0 {
            batch[3] = Some(reading(Channel::Z, s.z + noise(&mut rng, sd.z), 0));
        }
        if k % 143 == 0 {
            dvl = Some((
                k + DVL_LATENCY,
                s.u + noise(&mut rng, sd.u),
                s.w + noise(&mut rng, sd.w),
            ));
        }
        if let Some((at, u, w)) = dvl {
            if at == k {
                batch[4] = Some(reading(Channel::U, u, DVL_LATENCY));
                batch[5] = Some(reading(Channel::W, w, DVL_LATENCY));
                dvl = None;
            }
        }
        let t0 = stamp();
        for r in batch.into_iter().flatten() {
            nav.update(r).ok()?;
        }
        let estimate = nav.estimate();
        let t1 = stamp();
        let cmd = ctrl.step(&estimate).unwrap_or_default();
        let t2 = stamp();
        nav.step(cmd.f_u, cmd.f_q).ok()?;
        let t3 = stamp();
        let dt = (t1.wrapping_sub(t0) & mask) + (t3.wrapping_sub(t2) & mask);
        out.ticks += u64::from(dt);
        out.max_ticks = out.max_ticks.max(dt);
        out.ctrl_ticks += u64::from(t2.wrapping_sub(t1) & mask);
        out.hash = [cmd.f_u, cmd.f_q]
            .into_iter()
            .chain(estimate.values())
            .fold(out.hash, fnv1a);
        out.last_z = estimate.z;
        // The truth: the nominal plant, forward Euler.
        s = plant(&model, t_s, &s, &cmd);
    }
    out.accepted = nav.telemetry().channels.iter().map(|c| c.accepted).sum();
    Some(out)
}
