//! The in-process reference of a co-simulation whose controller is retuned (issue 26):
//! the loop the two FMUs make under a master that steps the controller, then the plant,
//! with h = T (see [`crate::instance`]), run here without FMI on the simulator's own
//! controller and plant, a tunable key given a new value before sample k through
//! `auvpf_sim::build::retune` (the API the FMU's `fmi2SetReal` uses while stepping).
//! Without a tune it is the run loop (`tests/loop.rs` checks it bit for bit against
//! `auvpf_sim::run::simulate`), so an importer's retuned trajectory can be held to it bit
//! for bit (`auvpf-fmu --reference`, `scripts/fmu-check.sh`).

use auvpf_core::controller::Controller;
use auvpf_core::controller3d::Controller3d;
use auvpf_sim::controllers::ControllerConfig;
use auvpf_sim::load::Source;
use auvpf_sim::Scenario;
use auvpf_sim::{build, three_d};

/// A new value of a controller key before a sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Tune {
    /// The sample k (t_k = k·T) whose command is the first to use the value.
    pub sample: u64,
    /// The dotted key (`controller.k4`), which must be declared tunable.
    pub key: String,
    /// The value, in the key's unit.
    pub value: f64,
}

/// One row per sample k = 0 … N: the state x, z, θ, u, w, q at t_k (m, rad, m/s,
/// rad/s) and the applied command F_u (N), F_q (N·m) computed from it.
pub type Row = [f64; 8];

/// The columns of a [`Row`], as the CSV header and the FMUs name them.
pub const COLUMNS: [&str; 8] = ["x", "z", "theta", "u", "w", "q", "F_u", "F_q"];

/// One row of a 3-D run per sample k = 0 … N: the 12 states at t_k (x y z m, φ θ ψ rad,
/// u v w m/s, p q r rad/s), the fin commands n_cmd (rad/s), δ_s, δ_r (rad) computed from
/// them and the applied F_u (N), F_q, F_r (N·m).
pub type Row3d = [f64; 18];

/// The columns of a [`Row3d`], as the CSV header and the FMUs name them.
pub const COLUMNS_3D: [&str; 18] = [
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "n_cmd",
    "delta_cmd",
    "delta_r_cmd",
    "F_u",
    "F_q",
    "F_r",
];

/// The scenario retuned by `tune` (checked to be a tunable controller key), if any.
fn tuned(s: &Scenario, tune: Option<&Tune>) -> Result<Option<Scenario>, String> {
    let Some(t) = tune else { return Ok(None) };
    let relative = t.key.strip_prefix("controller.").unwrap_or("");
    if !ControllerConfig::key(relative).is_some_and(|k| k.tunable) {
        return Err(format!("{} is not a tunable controller key", t.key));
    }
    let source = Source {
        origin: "retuned".into(),
        text: s.to_toml(),
    };
    let set = format!("{}={:?}", t.key, t.value);
    Ok(Some(
        Scenario::load(&source, &[set])
            .map_err(|e| e.to_string())?
            .0,
    ))
}

/// Runs `s` for its duration with `tune` applied, if any. Errors name the key (an
/// unknown, fixed or refused one) or the sample the controller refused.
pub fn co_simulation(s: &Scenario, tune: Option<&Tune>) -> Result<Vec<Row>, String> {
    let text = |e: &dyn std::fmt::Display| e.to_string();
    let mut ctrl = build::controller(s).map_err(|e| text(&e))?;
    let mut plant = build::plant(s).map_err(|e| text(&e))?;
    let mut state = build::initial_state(s);
    let nominal = s.vehicle.model().dynamics();
    let tuned = tuned(s, tune)?;
    let n = s.steps();
    let mut rows = Vec::with_capacity(n as usize + 1);
    for k in 0..=n {
        if let (Some(t), Some(tuned)) = (tune, &tuned) {
            if k == t.sample {
                build::retune(&mut ctrl, tuned).map_err(|e| text(&e))?;
            }
        }
        let m = state.vehicle;
        let cmd = ctrl
            .step(&m)
            .map_err(|r| format!("the controller refused sample {k}: {r}"))?;
        let v = m.values();
        rows.push([v[0], v[1], v[2], v[3], v[4], v[5], cmd.f_u, cmd.f_q]);
        if k < n {
            state = plant.step(k, &state, &cmd, &nominal).next;
        }
    }
    Ok(rows)
}

/// [`co_simulation`] for a 3-D scenario (SPEC §17): the 6-DOF controller and plant in
/// the scenario's sea (the current of `[ocean.current]` and `ocean.current_schedule`,
/// waves, the floating hull) and under its `[disturbance]`, sampled as
/// `three_d::simulate` samples them. Without a tune it is `auvpf run` (`tests/loop.rs`).
/// Errors name the key, or the sample where the plant failed.
pub fn co_simulation_3d(s: &Scenario, tune: Option<&Tune>) -> Result<Vec<Row3d>, String> {
    let text = |e: &dyn std::fmt::Display| e.to_string();
    let mut ctrl = three_d::controller(s).map_err(|e| text(&e))?;
    let plant = three_d::plant(s).map_err(|e| text(&e))?;
    let mut ocean = three_d::ocean(s).map_err(|e| text(&e))?;
    let mut disturbance = three_d::disturbance(s).map_err(|e| text(&e))?;
    let mut state = three_d::initial_state(s);
    let tuned = tuned(s, tune)?;
    let (n, dt) = (s.steps(), s.sample_time);
    let mut rows = Vec::with_capacity(n as usize + 1);
    for k in 0..=n {
        if let (Some(t), Some(tuned)) = (tune, &tuned) {
            if k == t.sample {
                three_d::retune(&mut ctrl, tuned).map_err(|e| text(&e))?;
            }
        }
        let sea = ocean.sample(k, k as f64 * dt, &state.vehicle);
        let cmd = ctrl.step(&state.vehicle);
        let mut row = [0.0; 18];
        row[..12].copy_from_slice(&state.vehicle.values());
        row[12..15].copy_from_slice(&cmd.fins.values());
        row[15..].copy_from_slice(&[cmd.f_u, cmd.f_q, cmd.f_r]);
        rows.push(row);
        if k < n {
            let noise = disturbance.draw_noise();
            state = plant
                .step_disturbed(k, &state, &cmd.fins, &sea, &disturbance, &noise)
                .map_err(|e| format!("the plant failed after sample {k}: {e}"))?
                .next;
        }
    }
    Ok(rows)
}
