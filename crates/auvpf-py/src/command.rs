//! `auvpf.Command`: the commands of one sample, as a :class:`auvpf.Controller` and a
//! :class:`auvpf.Supervisor` return them (the core's `Command`); `auvpf.Command3d`: those
//! of a 3-D controller (the core's `Command3d`, SPEC §17).

use auvpf_core::state::Command;
use auvpf_core::state3d::Command3d;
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

/// The commands of one sample of a 3-D controller (SPEC §17), as the 3-D run loop
/// applies them: the forces the actuator commands produce and those commands.
#[pyclass(module = "auvpf", name = "Command3d", frozen, get_all)]
#[derive(Debug, Clone, Copy)]
pub struct PyCommand3d {
    /// Surge force F_u, N (column ``F_u``: what ``n`` produces).
    pub f_u: f64,
    /// Pitch torque F_q, N·m (column ``F_q``: what ``delta`` produces).
    pub f_q: f64,
    /// Yaw torque F_r, N·m (column ``F_r``: what ``delta_r`` produces).
    pub f_r: f64,
    /// Propeller speed command n_cmd, rad/s (column ``n_cmd``).
    pub n: f64,
    /// Stern-plane angle command δ_s, rad (column ``delta_cmd``; positive pitches the
    /// nose down).
    pub delta: f64,
    /// Rudder angle command δ_r, rad (column ``delta_r_cmd``; positive turns the nose to
    /// port).
    pub delta_r: f64,
}

#[pymethods]
impl PyCommand3d {
    fn __repr__(&self) -> String {
        format!(
            "Command3d(f_u={:?}, f_q={:?}, f_r={:?}, n={:?}, delta={:?}, delta_r={:?})",
            self.f_u, self.f_q, self.f_r, self.n, self.delta, self.delta_r
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyCommand3d>().is_ok_and(|o| {
            let o = o.get();
            [o.f_u, o.f_q, o.f_r, o.n, o.delta, o.delta_r]
                == [
                    self.f_u,
                    self.f_q,
                    self.f_r,
                    self.n,
                    self.delta,
                    self.delta_r,
                ]
        })
    }
}

impl From<&Command3d> for PyCommand3d {
    fn from(c: &Command3d) -> Self {
        Self {
            f_u: c.f_u,
            f_q: c.f_q,
            f_r: c.f_r,
            n: c.fins.n,
            delta: c.fins.delta_s,
            delta_r: c.fins.delta_r,
        }
    }
}
