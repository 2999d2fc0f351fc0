//! `auvpf._native._Env` and `_VecEnv`: the simulator stepped with an external action,
//! for the Gymnasium environment of `auvpf.gym` (python/auvpf/gym.py documents the
//! environment itself).
//!
//! One environment is one [`ExternalRun`] (`auvpf_sim::external`): the simulator's own
//! run loop with the command, or an offset on Controller 1's, supplied at each sample.
//! On a 3-D scenario (`vehicle.preset = "remus100-6dof"`, SPEC §17) it is one
//! [`ExternalRun3d`] (`auvpf_sim::external3d`), the 3-D loop's likewise.
//! This module adds only what a learning environment needs around it:
//! - the action, two numbers in [−1, 1] (three in 3-D; clipped), scaled to newtons:
//!   (F_u, F_q) = a · (F̄_u, F̄_q), what the vehicle can apply at u_d (its limits, or less
//!   where the propeller and stern plane give less: `reach`), (F_u, F_q, F_r) = a · (F̄_u,
//!   F̄_q, F̄_r) in 3-D with F̄_r the rudder's torque at its angle limit and u_d
//!   ([`ExternalRun3d::rudder_limit`]), or a · `residual_scale` · F̄ on top of Controller
//!   1's demand;
//! - the observation [`OBSERVATION`] ([`OBSERVATION_3D`]): the measurement the controller
//!   reads and the guidance's errors on it;
//! - the reward of a step of `action_repeat` samples, k = k0 … k0 + r − 1:
//!   −Σ_k T (w_z |z_e(k+1)| + w_u (F_u,k/F̄_u)² + w_q (F_q,k/F̄_q)²), minus w_fail on a failure,
//!   with z_e the true cross-track error (m), F the applied (saturated) inputs and T the
//!   sample time (s): the return of an episode is minus the time integral of the cost; in
//!   3-D the cross-track distance √(y_e² + z_e²) (true, m) replaces |z_e| and
//!   w_r (F_r,k/F̄_r)² is added;
//! - seeding: `reset(seed)` gives every random source the seed (`external::reseed`).
//!
//! `_VecEnv` steps N environments in Rust with the GIL released (rayon), resetting the
//! lanes it is told to (the Gymnasium vector API's autoreset is decided in Python).

use crate::errors::from_scenario;
use crate::scenario::PyScenario;
use auvpf_core::state3d::State3d;
use auvpf_sim::external::{self, ExternalRun, Mode, Status};
use auvpf_sim::external3d::ExternalRun3d;
use auvpf_sim::Scenario;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

/// The observation's entries, in order, with their units: the measurement (x, z m;
/// θ rad; u, w m/s; q rad/s), then the Serret–Frenet errors of the measurement against
/// the virtual target (x_e, z_e m; v_e rad, Eq. 3) and ṽ_e = v_e − v_LOS (rad, Eq. 8).
pub const OBSERVATION: [&str; 10] = [
    "x",
    "z",
    "theta",
    "u",
    "w",
    "q",
    "x_e",
    "z_e",
    "v_e",
    "v_e_tilde",
];

/// The observation's entries on a 3-D scenario, in order, with their units: the 12-state
/// measurement (x, y, z m; φ, θ, ψ rad; u, v, w m/s; p, q, r rad/s), then the 3-D errors
/// of the measurement against the virtual target (x_e, y_e, z_e m, SPEC §17's ALOS3D
/// frame), the vertical course error v_e and ṽ_e = v_e − v_LOS, the horizontal course
/// error χ_e and χ̃_e = χ_e − χ_LOS (rad, wrapped).
pub const OBSERVATION_3D: [&str; 19] = {
    const ERRORS: [&str; 7] = [
        "x_e",
        "y_e",
        "z_e",
        "v_e",
        "v_e_tilde",
        "chi_e",
        "chi_e_tilde",
    ];
    let mut names = [""; 19];
    let mut i = 0;
    while i < State3d::NAMES.len() {
        names[i] = State3d::NAMES[i];
        i += 1;
    }
    while i < names.len() {
        names[i] = ERRORS[i - State3d::NAMES.len()];
        i += 1;
    }
    names
};

/// The longer observation.
const OBS: usize = OBSERVATION_3D.len();

/// The reward's weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// w_z, per m·s.
    pub z_e: f64,
    /// w_u, per s (on (F_u/F̄_u)²).
    pub f_u: f64,
    /// w_q, per s (on (F_q/F̄_q)²).
    pub f_q: f64,
    /// w_r, per s (on (F_r/F̄_r)², 3-D only).
    pub f_r: f64,
    /// w_fail: subtracted once when the run diverges or surfaces.
    pub failure: f64,
}

/// What every lane shares.
#[derive(Debug, Clone)]
struct Config {
    scenario: Scenario,
    mode: Mode,
    /// Whether the scenario is 3-D ([`ExternalRun3d`]).
    three_d: bool,
    /// N, N·m and N·m per unit action.
    scale: [f64; 3],
    /// (F̄_u N, F̄_q N·m, F̄_r N·m): what the vehicle can apply at u_d (`reach`); F̄_r
    /// NaN in the vertical plane.
    reach: [f64; 3],
    repeat: u32,
    weights: Weights,
}

/// The run of one environment. Both held inline, as the vertical run was before 3-D
/// came: a lane is one allocation of the `Vec` of lanes, no pointer to follow per step.
#[allow(clippy::large_enum_variant)]
enum Run {
    Vertical(ExternalRun),
    ThreeD(ExternalRun3d),
}

/// One environment.
struct Lane {
    run: Run,
    /// The observation (its first [`Config::observation_len`] entries).
    obs: [f64; OBS],
}

/// What a step returns.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    obs: [f64; OBS],
    reward: f64,
    terminated: bool,
    truncated: bool,
    status: Status,
    t: f64,
}

impl Config {
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
        residual: bool,
        residual_scale: f64,
        action_repeat: u32,
        weights: Weights,
    ) -> PyResult<Self> {
        let s = PyScenario::from_arg(py, scenario, set, 2)?.inner;
        if !(residual_scale.is_finite() && residual_scale > 0.0) {
            return Err(PyValueError::new_err(format!(
                "residual_scale must be a finite number > 0 (got {residual_scale})"
            )));
        }
        if action_repeat == 0 {
            return Err(PyValueError::new_err("action_repeat must be >= 1 (got 0)"));
        }
        for (name, w) in [
            ("z_e", weights.z_e),
            ("F_u", weights.f_u),
            ("F_q", weights.f_q),
            ("F_r", weights.f_r),
            ("failure", weights.failure),
        ] {
            if !w.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "reward weight {name} must be finite (got {w})"
                )));
            }
        }
        let (mode, fraction) = if residual {
            (Mode::Residual, residual_scale)
        } else {
            (Mode::Direct, 1.0)
        };
        let three_d = auvpf_sim::three_d::is_3d(&s);
        // Builds once here, so that a bad scenario fails at construction.
        let rudder_limit = if three_d {
            ExternalRun3d::new(&s, mode)
                .map_err(|e| from_scenario(py, &e))?
                .rudder_limit()
        } else {
            ExternalRun::new(&s, mode).map_err(|e| from_scenario(py, &e))?;
            f64::NAN
        };
        let reach = reach(&s, rudder_limit);
        Ok(Self {
            scale: reach.map(|f| fraction * f),
            reach,
            scenario: s,
            mode,
            three_d,
            repeat: action_repeat,
            weights,
        })
    }

    /// The observation's names.
    fn observation_names(&self) -> &'static [&'static str] {
        if self.three_d {
            &OBSERVATION_3D
        } else {
            &OBSERVATION
        }
    }

    /// The observation's length: 10, or 19 in 3-D.
    fn observation_len(&self) -> usize {
        self.observation_names().len()
    }

    /// The action's length: 2, or 3 in 3-D.
    fn action_len(&self) -> usize {
        if self.three_d {
            3
        } else {
            2
        }
    }

    /// A fresh run of the scenario with every random source seeded by `seed`.
    fn reset(&self, seed: u64) -> Result<Lane, auvpf_sim::ScenarioError> {
        let mut s = self.scenario.clone();
        external::reseed(&mut s, seed);
        let mut run = if self.three_d {
            Run::ThreeD(ExternalRun3d::new(&s, self.mode)?)
        } else {
            Run::Vertical(ExternalRun::new(&s, self.mode)?)
        };
        let obs = observation(&mut run).unwrap_or([0.0; OBS]);
        Ok(Lane { run, obs })
    }

    /// `action_repeat` samples with the action held (fewer when the run ends); a vertical
    /// run reads the action's first two entries.
    fn step(&self, lane: &mut Lane, action: [f64; 3]) -> Outcome {
        let input = [0, 1, 2].map(|i| action[i].clamp(-1.0, 1.0) * self.scale[i]);
        let w = self.weights;
        let mut cost = 0.0;
        let (mut status, dt) = match &lane.run {
            Run::Vertical(r) => (r.status(), r.sample_time()),
            Run::ThreeD(r) => (r.status(), r.sample_time()),
        };
        for _ in 0..self.repeat {
            if status.ended() {
                break;
            }
            let (error, effort);
            match &mut lane.run {
                Run::Vertical(run) => {
                    status = run.step((input[0], input[1]));
                    let tel = run.telemetry();
                    let (a, b) = (tel.f_u / self.reach[0], tel.f_q / self.reach[1]);
                    effort = w.f_u * a * a + w.f_q * b * b;
                    error = w.z_e * run.true_errors().z_e.abs();
                }
                Run::ThreeD(run) => {
                    status = run.step(input);
                    let tel = run.telemetry();
                    let (a, b) = (tel.f_u / self.reach[0], tel.f_q / self.reach[1]);
                    let c = tel.f_r / self.reach[2];
                    effort = w.f_u * a * a + w.f_q * b * b + w.f_r * c * c;
                    let e = run.true_errors();
                    error = w.z_e * (e.y_e * e.y_e + e.z_e * e.z_e).sqrt();
                }
            }
            // A failed sample's values may be non-finite: its cost is the penalty.
            if !status.terminated() && effort.is_finite() && error.is_finite() {
                cost += dt * (error + effort);
            }
        }
        let terminated = status.terminated();
        if terminated {
            cost += w.failure;
        } else if let Some(o) = observation(&mut lane.run) {
            lane.obs = o;
        }
        let sample = match &lane.run {
            Run::Vertical(r) => r.sample(),
            Run::ThreeD(r) => r.sample(),
        };
        Outcome {
            obs: lane.obs,
            reward: -cost,
            terminated,
            truncated: status == Status::Truncated,
            status,
            t: sample as f64 * dt,
        }
    }
}

/// The observation of the coming sample ([`OBSERVATION`], or [`OBSERVATION_3D`] in
/// 3-D; the vertical one padded with zeros).
fn observation(run: &mut Run) -> Option<[f64; OBS]> {
    let mut out = [0.0; OBS];
    match run {
        Run::Vertical(run) => {
            let o = run.observe()?;
            let (m, g) = (o.measured, o.guidance);
            out[..OBSERVATION.len()].copy_from_slice(&[
                m.x,
                m.z,
                m.theta,
                m.u,
                m.w,
                m.q,
                g.errors.x_e,
                g.errors.z_e,
                g.errors.v_e,
                g.v_e_tilde,
            ]);
        }
        Run::ThreeD(run) => {
            let o = run.observe()?;
            let (m, g) = (o.measured, o.guidance);
            out[..12].copy_from_slice(&m.values());
            out[12..].copy_from_slice(&[
                g.errors.x_e,
                g.errors.y_e,
                g.errors.z_e,
                g.v_e,
                g.v_e_tilde,
                g.chi_e,
                g.chi_e_tilde,
            ]);
        }
    }
    Some(out)
}

fn status_name(s: Status) -> &'static str {
    match s {
        Status::Running => "running",
        Status::Truncated => "truncated",
        Status::Diverged => "diverged",
        Status::Surfaced => "surfaced",
        Status::Aborted => "aborted",
    }
}

/// A seed as the scenario keys take it (a TOML integer).
fn check_seed(seed: u64) -> PyResult<u64> {
    if seed > i64::MAX as u64 {
        return Err(PyValueError::new_err(format!(
            "seed must be <= 2**63 - 1 (a scenario file's integer), got {seed}"
        )));
    }
    Ok(seed)
}

/// The action `a` (its length checked by the caller) padded to three entries.
fn finite_action(a: &[f64], lane: Option<usize>) -> PyResult<[f64; 3]> {
    if a.iter().all(|v| v.is_finite()) {
        let mut out = [0.0; 3];
        out[..a.len()].copy_from_slice(a);
        return Ok(out);
    }
    let which = lane.map_or(String::new(), |i| format!(" of environment {i}"));
    let shown: Vec<String> = a.iter().map(f64::to_string).collect();
    Err(PyValueError::new_err(format!(
        "the action{which} must be finite, got [{}]",
        shown.join(", ")
    )))
}

/// (F̄_u, F̄_q, F̄_r): the most the vehicle can apply at the desired speed u_d, what a
/// unit action stands for. F̄_u and F̄_q are `vehicle.limits`, or less where the
/// propeller and stern plane give less (`VehicleSpec::surge_authority`, K_T n_max², and
/// `pitch_authority`, |M_uuδ| max(u_d, 0.5)² δ_max: 10.8 N and 3.62 N·m on the REMUS
/// 100 against its 2000 N, 2000 N·m limits, which only clip the commands before the
/// allocation); F̄_r the rudder's (`rudder_limit`, NaN in the vertical plane).
fn reach(s: &Scenario, rudder_limit: f64) -> [f64; 3] {
    [
        s.vehicle.surge_authority(),
        s.vehicle.pitch_authority(s.controller.gains.u_d),
        rudder_limit,
    ]
}

/// The description shared by both classes.
fn describe(c: &Config) -> (f64, f64, f64, f64, u64) {
    (
        c.reach[0],
        c.reach[1],
        c.scenario.sample_time,
        c.scenario.duration,
        c.scenario.steps(),
    )
}

/// The observation's names and F̄_r (N·m; None on a vertical-plane scenario, whose
/// action has two entries).
fn layout(c: &Config) -> (Vec<&'static str>, Option<f64>) {
    (
        c.observation_names().to_vec(),
        c.three_d.then_some(c.reach[2]),
    )
}

/// One environment (see `auvpf.gym.PathFollowingEnv`).
#[pyclass(module = "auvpf._native", name = "_Env")]
pub struct PyEnv {
    config: Config,
    lane: Option<Lane>,
}

#[pymethods]
impl PyEnv {
    #[new]
    #[pyo3(signature = (scenario, *, set=None, residual=false, residual_scale=1.0,
                        action_repeat=1, w_z=1.0, w_u=0.0, w_q=0.0, w_r=0.0, w_fail=100.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
        residual: bool,
        residual_scale: f64,
        action_repeat: u32,
        w_z: f64,
        w_u: f64,
        w_q: f64,
        w_r: f64,
        w_fail: f64,
    ) -> PyResult<Self> {
        let weights = Weights {
            z_e: w_z,
            f_u: w_u,
            f_q: w_q,
            f_r: w_r,
            failure: w_fail,
        };
        let config = Config::new(
            py,
            scenario,
            set,
            residual,
            residual_scale,
            action_repeat,
            weights,
        )?;
        Ok(Self { config, lane: None })
    }

    /// Starts a run with every random source seeded by `seed`; returns the observation.
    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let lane = self
            .config
            .reset(check_seed(seed)?)
            .map_err(|e| from_scenario(py, &e))?;
        let obs = PyArray1::from_slice(py, &lane.obs[..self.config.observation_len()]);
        self.lane = Some(lane);
        Ok(obs)
    }

    /// One step: (observation, reward, terminated, truncated, status, t).
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        f64,
        bool,
        bool,
        &'static str,
        f64,
    )> {
        let a = action.as_slice()?;
        let (n, what) = if self.config.three_d {
            (3, "(F_u, F_q, F_r)")
        } else {
            (2, "(F_u, F_q)")
        };
        if a.len() != n {
            return Err(PyValueError::new_err(format!(
                "the action has {n} entries {what}, got {}",
                a.len()
            )));
        }
        let a = finite_action(a, None)?;
        let Some(lane) = self.lane.as_mut() else {
            return Err(PyValueError::new_err("call reset() before step()"));
        };
        let o = self.config.step(lane, a);
        Ok((
            PyArray1::from_slice(py, &o.obs[..self.config.observation_len()]),
            o.reward,
            o.terminated,
            o.truncated,
            status_name(o.status),
            o.t,
        ))
    }

    /// The applied (saturated) inputs of the last sample, (F_u N, F_q N·m), and the
    /// demand before saturation, (F_u_cmd, F_q_cmd); in 3-D with F_r and F_r_cmd (N·m).
    #[allow(clippy::type_complexity)]
    fn inputs(&self) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let Some(lane) = self.lane.as_ref() else {
            return Err(PyValueError::new_err("call reset() first"));
        };
        Ok(match &lane.run {
            Run::Vertical(r) => {
                let t = r.telemetry();
                (vec![t.f_u, t.f_q], vec![t.f_u_cmd, t.f_q_cmd])
            }
            Run::ThreeD(r) => {
                let t = r.telemetry();
                (
                    vec![t.f_u, t.f_q, t.f_r],
                    vec![t.f_u_cmd, t.f_q_cmd, t.f_r_cmd],
                )
            }
        })
    }

    /// The true state at the coming sample (x, z, θ, u, w, q) and its true errors (x_e,
    /// z_e, v_e); in 3-D the 12 states (x y z φ θ ψ u v w p q r) and (x_e, y_e, z_e).
    #[allow(clippy::type_complexity)]
    fn truth(&self) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let Some(lane) = self.lane.as_ref() else {
            return Err(PyValueError::new_err("call reset() first"));
        };
        Ok(match &lane.run {
            Run::Vertical(r) => {
                let e = r.true_errors();
                (
                    r.state().vehicle.values().to_vec(),
                    vec![e.x_e, e.z_e, e.v_e],
                )
            }
            Run::ThreeD(r) => {
                let e = r.true_errors();
                (
                    r.state().vehicle.values().to_vec(),
                    vec![e.x_e, e.y_e, e.z_e],
                )
            }
        })
    }

    /// (the observation's names, F̄_r N·m or None on a vertical-plane scenario).
    fn layout(&self) -> (Vec<&'static str>, Option<f64>) {
        layout(&self.config)
    }

    /// (F̄_u N, F̄_q N·m, T s, duration s, round(duration/T)).
    fn describe(&self) -> (f64, f64, f64, f64, u64) {
        describe(&self.config)
    }
}

/// N environments stepped together in Rust (see `auvpf.gym.PathFollowingVecEnv`).
#[pyclass(module = "auvpf._native", name = "_VecEnv")]
pub struct PyVecEnv {
    config: Config,
    lanes: Vec<Option<Lane>>,
    pool: Option<rayon::ThreadPool>,
}

#[pymethods]
impl PyVecEnv {
    #[new]
    #[pyo3(signature = (scenario, num_envs, *, set=None, residual=false, residual_scale=1.0,
                        action_repeat=1, w_z=1.0, w_u=0.0, w_q=0.0, w_r=0.0, w_fail=100.0,
                        threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        num_envs: usize,
        set: Option<&Bound<'_, PyAny>>,
        residual: bool,
        residual_scale: f64,
        action_repeat: u32,
        w_z: f64,
        w_u: f64,
        w_q: f64,
        w_r: f64,
        w_fail: f64,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be >= 1 (got 0)"));
        }
        let weights = Weights {
            z_e: w_z,
            f_u: w_u,
            f_q: w_q,
            f_r: w_r,
            failure: w_fail,
        };
        let config = Config::new(
            py,
            scenario,
            set,
            residual,
            residual_scale,
            action_repeat,
            weights,
        )?;
        // threads = 1: a plain loop on the calling thread; else a pool of `threads`
        // (default: one per CPU, or RAYON_NUM_THREADS).
        let pool = match threads {
            Some(0) => return Err(PyValueError::new_err("threads must be >= 1 (got 0)")),
            Some(1) => None,
            n => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n.unwrap_or(0))
                    .build()
                    .map_err(|e| PyValueError::new_err(e.to_string()))?,
            ),
        };
        let mut lanes = Vec::with_capacity(num_envs);
        lanes.resize_with(num_envs, || None);
        Ok(Self {
            config,
            lanes,
            pool,
        })
    }

    /// Resets the lanes where `mask` is true with their `seeds`, and steps the others
    /// with their `actions` (N × 2, N × 3 in 3-D); returns (observations N × 10, N × 19
    /// in 3-D, rewards, terminated, truncated, t). A lane that was reset has reward 0 and
    /// both flags false.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        mask: PyReadonlyArray1<'py, bool>,
        seeds: PyReadonlyArray1<'py, u64>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<f64>>,
    )> {
        let (n, dim) = (self.lanes.len(), self.config.action_len());
        let a = actions.as_array();
        if a.shape() != [n, dim] {
            return Err(PyValueError::new_err(format!(
                "actions must have shape ({n}, {dim}), got {:?}",
                a.shape()
            )));
        }
        let (mask, seeds) = (mask.as_slice()?, seeds.as_slice()?);
        if mask.len() != n || seeds.len() != n {
            return Err(PyValueError::new_err(format!(
                "mask and seeds must have {n} entries, got {} and {}",
                mask.len(),
                seeds.len()
            )));
        }
        let mut work = Vec::with_capacity(n);
        for i in 0..n {
            if mask[i] {
                work.push(Work::Reset(check_seed(seeds[i])?));
            } else {
                if self.lanes[i].is_none() {
                    return Err(PyValueError::new_err(format!(
                        "environment {i} was never reset: call reset() before step()"
                    )));
                }
                let row: Vec<f64> = (0..dim).map(|j| a[[i, j]]).collect();
                work.push(Work::Step(finite_action(&row, Some(i))?));
            }
        }
        let (config, lanes, pool) = (&self.config, &mut self.lanes, &self.pool);
        let results = py.detach(|| -> Result<Vec<Outcome>, auvpf_sim::ScenarioError> {
            let one = |(lane, w): (&mut Option<Lane>, &Work)| match *w {
                Work::Reset(seed) => {
                    let l = config.reset(seed)?;
                    let obs = l.obs;
                    *lane = Some(l);
                    Ok(Outcome {
                        obs,
                        reward: 0.0,
                        terminated: false,
                        truncated: false,
                        status: Status::Running,
                        t: 0.0,
                    })
                }
                Work::Step(action) => Ok(config.step(lane.as_mut().expect("checked"), action)),
            };
            match pool {
                Some(p) => {
                    p.install(|| lanes.par_iter_mut().zip(work.par_iter()).map(one).collect())
                }
                None => lanes.iter_mut().zip(work.iter()).map(one).collect(),
            }
        });
        let results = results.map_err(|e| from_scenario(py, &e))?;
        let len = self.config.observation_len();
        let flat: Vec<f64> = results.iter().flat_map(|o| o.obs[..len].to_vec()).collect();
        let obs = PyArray1::from_vec(py, flat).reshape([n, len])?;
        let rewards: Vec<f64> = results.iter().map(|o| o.reward).collect();
        let term: Vec<bool> = results.iter().map(|o| o.terminated).collect();
        let trunc: Vec<bool> = results.iter().map(|o| o.truncated).collect();
        let t: Vec<f64> = results.iter().map(|o| o.t).collect();
        Ok((
            obs,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, term),
            PyArray1::from_vec(py, trunc),
            PyArray1::from_vec(py, t),
        ))
    }

    /// (F̄_u N, F̄_q N·m, T s, duration s, round(duration/T)).
    fn describe(&self) -> (f64, f64, f64, f64, u64) {
        describe(&self.config)
    }

    /// (the observation's names, F̄_r N·m or None on a vertical-plane scenario).
    fn layout(&self) -> (Vec<&'static str>, Option<f64>) {
        layout(&self.config)
    }

    /// How many environments.
    fn __len__(&self) -> usize {
        self.lanes.len()
    }
}

/// What one lane does in a vector step.
enum Work {
    Reset(u64),
    Step([f64; 3]),
}
