//! The 3-D workload (feature `three-d`, issue 25 item 6), compiled alike for the
//! Cortex-M4F and for the host: Controller 1 in 3-D (SPEC §17,
//! `EsoNtd3dParams::remus100()`, the parameters `remus-helix` runs) on `remus-helix`'s
//! helix (`Helix::remus()`: radius 30 m, 5 m descent per turn, to starboard), from that
//! scenario's initial state (the level trim at 1.5 m/s), in closed loop with the core's
//! 6-DOF REMUS 100 (Prestero's coefficients, `Remus100SixDof::PRESTERO`) by forward
//! Euler at T = 1 ms, the fin commands acting at once (the simulator's plant adds the
//! actuators' lags and integrates by RK4: this loop only has to be the same on both
//! machines). Every sample's commands n (rad/s), δ_s, δ_r (rad) and forces F_u (N), F_q,
//! F_r (N·m) and the commanded F_u, F_q, F_r before the limits go into an FNV-1a hash
//! of their bits.

use crate::fnv::{fnv1a, OFFSET};
use auvpf_core::controller3d::{Command3d, Controller3d, EsoNtd3d, EsoNtd3dParams, Fins};
use auvpf_core::euler::{kinematics, EulerTrig};
use auvpf_core::path3::Helix;
use auvpf_core::remus100_6dof::{Remus100SixDof, Remus100SixDofDynamics};
use auvpf_core::state3d::State3d;
use core::hint::black_box;

/// The 3-D controller the probe runs.
pub type Controller1In3d = EsoNtd3d<Helix>;

/// Samples run: 2 s of control at T = 1 ms.
pub const STEPS: u32 = 2000;

/// What a run gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// FNV-1a over the bits of n, δ_s, δ_r, F_u, F_q, F_r, F_u_cmd, F_q_cmd, F_r_cmd of
    /// every sample.
    pub hash: u64,
    /// Sum over the steps of the timer ticks one `step` took.
    pub ticks: u64,
    /// The most ticks one `step` took.
    pub max_ticks: u32,
    /// The last command.
    pub last: Command3d,
    /// The cross-track error y_e of the last sample, m (the loop follows the path).
    pub last_y_e: f64,
}

/// One sample of the 6-DOF model (forward Euler, `t_s` s) under the fin angles `fins`:
/// η ← η + T J(η)ν, ν ← ν + T M⁻¹τ(ν, η, fins).
#[inline(never)]
fn plant(model: &Remus100SixDofDynamics, t_s: f64, s: &State3d, fins: &Fins) -> State3d {
    let trig = EulerTrig::new(s.phi, s.theta, s.psi);
    let nu = [s.u, s.v, s.w, s.p, s.q, s.r];
    let a = model.accel(&nu, &trig, fins);
    let eta_dot = kinematics(&trig, &nu);
    let x = s.values();
    let mut y = [0.0; 12];
    for i in 0..6 {
        y[i] = x[i] + t_s * eta_dot[i];
        y[6 + i] = x[6 + i] + t_s * a[i];
    }
    State3d::from_values(y)
}

/// `remus-helix`'s `[initial]` (scenarios/remus-helix.toml): at the helix's start, the
/// level trim at 1.5 m/s.
pub const INITIAL: State3d = State3d {
    x: 0.0,
    y: 0.0,
    z: 10.0,
    phi: -0.09980,
    theta: -0.05707,
    psi: 0.0,
    u: 1.5,
    v: 0.0,
    w: 0.0,
    p: 0.0,
    q: 0.0,
    r: 0.0,
};

/// Runs [`STEPS`] samples; `stamp` reads a free-running timer counting up modulo
/// `mask + 1` (the vertical workload's): each controller step is timed, the plant is not. `None` if the core refuses the parameters (it does
/// not).
pub fn closed_loop(mut stamp: impl FnMut() -> u32, mask: u32) -> Option<Outcome> {
    // black_box: the compiler must not evaluate the run at compile time.
    let params = black_box(EsoNtd3dParams::remus100());
    let mut ctrl = Controller1In3d::new(params, black_box(Helix::remus()), 0.0).ok()?;
    let model = black_box(Remus100SixDof::PRESTERO).dynamics().ok()?;
    let t_s = params.common.sample_time;
    let mut s = black_box(INITIAL);
    let mut out = Outcome {
        hash: OFFSET,
        ticks: 0,
        max_ticks: 0,
        last: Command3d::default(),
        last_y_e: 0.0,
    };
    for _ in 0..STEPS {
        let t0 = stamp();
        let cmd = ctrl.step(&s);
        let t1 = stamp();
        let dt = t1.wrapping_sub(t0) & mask;
        out.ticks += u64::from(dt);
        out.max_ticks = out.max_ticks.max(dt);
        let f = ctrl.frame_signals();
        let [n, delta_s, delta_r] = cmd.fins.values();
        out.hash = [
            n, delta_s, delta_r, cmd.f_u, cmd.f_q, cmd.f_r, f.f_u_cmd, f.f_q_cmd, f.f_r_cmd,
        ]
        .into_iter()
        .fold(out.hash, fnv1a);
        out.last = cmd;
        out.last_y_e = f.y_e;
        s = plant(&model, t_s, &s, &cmd.fins);
    }
    Some(out)
}
