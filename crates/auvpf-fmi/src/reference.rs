//! The in-process reference of a co-simulation whose controller is retuned (issue 26):
//! the loop the two FMUs make under a master that steps the controller, then the plant,
//! with h = T (see [`crate::instance`]), run here without FMI on the simulator's own
//! controller and plant, a tunable key given a new value before sample k through
//! `auvpf_sim::build::retune` (the API the FMU's `fmi2SetReal` uses while stepping).
//! Without a tune it is the run loop (`tests/loop.rs` checks it bit for bit against
//! `auvpf_sim::run::simulate`), so an importer's retuned trajectory can be held to it bit
//! for bit (`auvpf-fmu --reference`, `scripts/fmu-check.sh`).

use auvpf_core::controller::Controller;
use auvpf_sim::build;
use auvpf_sim::controllers::ControllerConfig;
use auvpf_sim::load::Source;
use auvpf_sim::Scenario;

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

/// Runs `s` for its duration with `tune` applied, if any. Errors name the key (an
/// unknown, fixed or refused one) or the sample the controller refused.
pub fn co_simulation(s: &Scenario, tune: Option<&Tune>) -> Result<Vec<Row>, String> {
    let text = |e: &dyn std::fmt::Display| e.to_string();
    let mut ctrl = build::controller(s).map_err(|e| text(&e))?;
    let mut plant = build::plant(s).map_err(|e| text(&e))?;
    let mut state = build::initial_state(s);
    let nominal = s.vehicle.model().dynamics();
    let tuned = match tune {
        Some(t) => {
            let relative = t.key.strip_prefix("controller.").unwrap_or("");
            if !ControllerConfig::key(relative).is_some_and(|k| k.tunable) {
                return Err(format!("{} is not a tunable controller key", t.key));
            }
            let source = Source {
                origin: "retuned".into(),
                text: s.to_toml(),
            };
            let set = format!("{}={:?}", t.key, t.value);
            Some(Scenario::load(&source, &[set]).map_err(|e| text(&e))?.0)
        }
        None => None,
    };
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
