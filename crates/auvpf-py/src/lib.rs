//! # auvpf-py
//!
//! The native module `auvpf._native` of the Python package `auvpf`: the simulator
//! (`auvpf-sim`) and the controllers (`auvpf-core`) for Python, built with pyo3 and
//! maturin against the stable ABI (abi3, CPython ≥ 3.9). The pure-Python part of the
//! package (`python/auvpf/__init__.py`) wraps these functions into result objects with
//! numpy arrays and `to_pandas()`.
//!
//! This crate adds no scenario, validation or simulation logic of its own: scenarios
//! load through `Scenario::load` (the CLI's `--set` semantics, keys and messages), runs
//! are `run::simulate`, comparisons tabulate with `compare::Comparison`, sweeps are
//! `sweep::run_sweep` and controllers come from `build::controller`. What it does is
//! convert: Python values to the CLI's `KEY=VALUE` overrides ([`convert`]), recorded
//! samples to one numpy array per column (moved, not copied), `summary.json` and
//! `stats.json` to dicts, errors to Python exceptions ([`errors`]). Every long call
//! releases the GIL, so other Python threads run meanwhile.
//!
//! ## Conventions (as in `auvpf-core`)
//! - Earth frame: `x` forward, `z` **down** (depth), in m. Pitch `θ` positive nose-up, rad.
//! - Body velocities `u` (surge), `w` (heave) in m/s, `q` (pitch rate) in rad/s.
//! - Inputs: surge force `F_u` (N) and pitch torque `F_q` (N·m), saturated; on the
//!   REMUS 100 also the propeller speed `n` (rad/s) and stern-plane angle `delta` (rad).
//! - Column names of trajectories and telemetry are SPEC §8's (`x_F`, `z_e`, `d_u_hat`, …);
//!   metric names are those of `runs.csv` (`z_e.steady_max_abs`, …).
//! - Errors never cross into Python as a crash: bad input is an `auvpf.ScenarioError`
//!   (a `ValueError` whose `key` names the dotted key), a failed write an `OSError`, and a
//!   diverging run is a result with `status == "failed"`, as in the CLI.
//!
//! ## Layout
//! | module | Python | wraps |
//! |---|---|---|
//! | [`scenario`] | `auvpf.Scenario` | `load::Source`, `Scenario::load`, `Scenario::to_toml` |
//! | [`run`] | `auvpf.run`, `auvpf.compare`, `auvpf.format_value` | `run::simulate`, `compare::Comparison` |
//! | [`sweep`] | `auvpf.sweep` | `sweep::SweepSpec`, `sweep::run_sweep`, `sweep::csv::Layout` |
//! | [`controller`] | `auvpf.Controller` | `build::controller`, `auvpf_core::controller::Controller` |
//! | [`command`] | `auvpf.Command` | `auvpf_core::state::Command` |
//! | [`navigator`] | `auvpf.Navigator` | `auvpf_core::navigation::Navigator` |
//! | [`supervisor`] | `auvpf.Supervisor` | `auvpf_core::supervisor::Supervisor`, `build::command_limits` |
//! | [`gym`] | `auvpf.gym` (`_Env`, `_VecEnv`) | `external::ExternalRun`, `external::reseed` |
//! | [`errors`] | `auvpf.ScenarioError`, `auvpf.ScenarioWarning` | `ScenarioError`, `SweepError` |
//! | [`convert`] | `set=`, `vary=` arguments | `keys::parse_value` (through `Scenario::load`) |
//! | [`args`] | `every=`, `runs=`, `seed=`, `threads=` | (range checks, as the CLI's options) |
//!
//! ## Example (Python)
//! ```python
//! import auvpf
//!
//! r = auvpf.run("uncertain", set={"duration": 20.0})
//! r.trajectory["z_e"]                 # numpy float64 array, one value per recorded sample
//! r.summary["metrics"]["z_e"]["rms"]  # summary.json as a dict
//!
//! ctrl = auvpf.Controller("uncertain")
//! f_u, f_q = ctrl.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)   # x, z, θ, u, w, q at t = 0
//! assert abs(f_u - 596.25) < 1e-9   # m11·k3·(u_d − u) + d11·u, as in auvpf-core's example
//! ```

pub mod args;
pub mod command;
pub mod controller;
pub mod convert;
pub mod errors;
pub mod gym;
pub mod navigator;
pub mod run;
pub mod scenario;
pub mod supervisor;
pub mod sweep;

use pyo3::prelude::*;

/// The built-in scenarios: name → description, in the order `auvpf scenarios` lists them.
#[pyfunction]
fn scenarios(py: Python<'_>) -> PyResult<Vec<(&'static str, String)>> {
    auvpf_sim::builtin::BUILTIN
        .iter()
        .map(|(name, text)| {
            let source = auvpf_sim::load::Source {
                origin: format!("builtin:{name}"),
                text: text.to_string(),
            };
            auvpf_sim::Scenario::load(&source, &[])
                .map(|(s, _)| (*name, s.description))
                .map_err(|e| errors::from_scenario(py, &e))
        })
        .collect()
}

/// The native module.
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<controller::PyController>()?;
    m.add_class::<command::PyCommand>()?;
    m.add_class::<command::PyCommand3d>()?;
    m.add_class::<navigator::PyNavigator>()?;
    m.add_class::<supervisor::PySupervisor>()?;
    m.add_class::<gym::PyEnv>()?;
    m.add_class::<gym::PyVecEnv>()?;
    m.add("_OBSERVATION", gym::OBSERVATION.to_vec())?;
    m.add("_OBSERVATION_3D", gym::OBSERVATION_3D.to_vec())?;
    m.add("_SEED_KEYS", auvpf_sim::external::SEED_KEYS.to_vec())?;
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("ScenarioWarning", py.get_type::<errors::ScenarioWarning>())?;
    m.add(
        "MeasurementError",
        py.get_type::<errors::MeasurementError>(),
    )?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::compare, m)?)?;
    m.add_function(wrap_pyfunction!(run::format_value, m)?)?;
    m.add_function(wrap_pyfunction!(run::_rust_reference_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
