//! `auvpf.Command`: the commands of one sample, as a :class:`auvpf.Controller` and a
//! :class:`auvpf.Supervisor` return them (the core's `Command`).

use auvpf_core::state::Command;
use pyo3::prelude::*;

/// The commands of one sample.
#[pyclass(module = "auvpf", name = "Command", frozen, get_all)]
#[derive(Debug, Clone, Copy)]
pub struct PyCommand {
    /// Surge force F_u, N (saturated; on a vehicle with actuators, the force the
    /// actuator commands produce).
    pub f_u: f64,
    /// Pitch torque F_q, N·m (likewise).
    pub f_q: f64,
    /// Propeller speed command n_cmd, rad/s (None on a vehicle without actuators).
    pub n: Option<f64>,
    /// Stern-plane angle command δ_cmd, rad (None on a vehicle without actuators).
    pub delta: Option<f64>,
}

#[pymethods]
impl PyCommand {
    fn __repr__(&self) -> String {
        let opt = |v: Option<f64>| v.map_or("None".to_string(), |x| format!("{x:?}"));
        format!(
            "Command(f_u={:?}, f_q={:?}, n={}, delta={})",
            self.f_u,
            self.f_q,
            opt(self.n),
            opt(self.delta)
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyCommand>().is_ok_and(|o| {
            let o = o.get();
            (o.f_u, o.f_q, o.n, o.delta) == (self.f_u, self.f_q, self.n, self.delta)
        })
    }
}

impl From<&Command> for PyCommand {
    fn from(c: &Command) -> Self {
        Self {
            f_u: c.f_u,
            f_q: c.f_q,
            n: c.actuators.map(|a| a.n),
            delta: c.actuators.map(|a| a.delta),
        }
    }
}
