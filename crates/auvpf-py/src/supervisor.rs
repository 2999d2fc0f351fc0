//! `auvpf.Supervisor`: the core's supervisor (SPEC §16), built from a scenario's
//! `[supervisor]` keys (their defaults when it has none) and its vehicle's actuator
//! limits exactly as the simulator and the C API (`auvpf_supervisor_from_scenario`)
//! build it, stepped once per sample after the controller. A :class:`auvpf.Controller`
//! of a scenario with `[supervisor]` owns one (``Controller.supervisor``) and
//! ``Controller.step_supervised`` runs the two in the run loop's order.
//!
//! One call of ``Supervisor.step`` is `Supervisor::step` of the core: the time t_k (s),
//! the state the controller saw (the measurement, or a navigation estimate given as
//! ``estimate``), the age of each channel's newest sample (x, z, θ, u, w, q; s, 0 when
//! fresh), the controller's command; out the command to apply. The decision is a pure
//! function of the inputs so far (no clock, no randomness).

use crate::command::{PyCommand, PyCommand3d};
use crate::errors::{from_scenario, keyed_error};
use crate::scenario::PyScenario;
use auvpf_core::controller3d::Fins;
use auvpf_core::signal::Signals;
use auvpf_core::state::{ActuatorCommand, Command, Measurement, State};
use auvpf_core::state3d::{Command3d, Measurement3d};
use auvpf_core::supervisor::SupervisorSignals;
use auvpf_core::supervisor::{CommandLimits, Decision, Inputs, Mode, Reason, Supervisor};
use auvpf_sim::{Scenario, ScenarioError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The supervisor of a scenario.
#[pyclass(module = "auvpf", name = "Supervisor")]
pub struct PySupervisor {
    pub(crate) inner: Supervisor,
    limits: CommandLimits,
    /// The rudder's |δ_r| bound, rad, of a 3-D scenario's vehicle (None in the vertical
    /// plane: `step_3d` then needs it given).
    rudder_max: Option<f64>,
    /// Every change of mode or reason: (t s, mode, reason), in order.
    events: Vec<(f64, &'static str, &'static str)>,
}

impl PySupervisor {
    /// The supervisor of a validated scenario: its `[supervisor]` (defaults without one)
    /// and the vehicle's limits, as `auvpf_supervisor_from_scenario` builds it.
    pub(crate) fn of_scenario(s: &Scenario) -> Result<Self, ScenarioError> {
        let inner = Supervisor::new(s.supervisor.unwrap_or_default())?;
        let (limits, rudder_max) = if auvpf_sim::three_d::is_3d(s) {
            let (limits, rudder) = auvpf_sim::three_d::supervisor_limits(s)?;
            (limits, Some(rudder))
        } else {
            (auvpf_sim::build::command_limits(s), None)
        };
        Ok(Self {
            inner,
            limits,
            rudder_max,
            events: Vec::new(),
        })
    }

    /// The core's 3-D step as `auvpf run` takes it (`auvpf_sim::three_d::supervise`):
    /// `cmd` replaced by the decision's command, the hold the controller is to keep
    /// from the next sample returned; a change of mode or reason recorded as an event.
    pub(crate) fn decide_3d(
        &mut self,
        t: f64,
        m: &Measurement3d,
        ages: &[f64; 12],
        cmd: &mut Command3d,
        rudder_max: f64,
    ) -> (Decision, Option<(f64, f64)>) {
        let before = (self.inner.mode(), self.inner.reason());
        let (d, hold) = auvpf_sim::three_d::supervise(
            &mut self.inner,
            &self.limits,
            rudder_max,
            t,
            m,
            ages,
            cmd,
        );
        if (d.mode, d.reason) != before {
            self.events.push((t, d.mode.name(), d.reason.name()));
        }
        (d, hold)
    }

    /// The rudder bound of a 3-D step, rad: `given` (checked: finite, > 0), else the 3-D
    /// vehicle's, else a `ScenarioError` naming `rudder_max`.
    pub(crate) fn rudder_bound(&self, py: Python<'_>, given: Option<f64>) -> PyResult<f64> {
        match given.or(self.rudder_max) {
            Some(r) if r.is_finite() && r > 0.0 => Ok(r),
            Some(r) => Err(keyed_error(
                py,
                "rudder_max",
                format!("must be a finite rudder angle bound > 0 in rad (got {r})"),
            )),
            None => Err(keyed_error(
                py,
                "rudder_max",
                "this supervisor's vehicle has no rudder: give rudder_max (rad), or build \
                 the supervisor of a 3-D scenario (vehicle.preset = \"remus100-6dof\")"
                    .into(),
            )),
        }
    }

    /// The core's step, recording a change of mode or reason as an event.
    pub(crate) fn decide(
        &mut self,
        t: f64,
        measurement: &Measurement,
        estimate: Option<&State>,
        ages: &[f64; 6],
        command: &Command,
    ) -> Decision {
        let before = (self.inner.mode(), self.inner.reason());
        let d = self.inner.step(&Inputs {
            t,
            measurement,
            estimate,
            ages,
            command,
            limits: &self.limits,
        });
        if (d.mode, d.reason) != before {
            self.events.push((t, d.mode.name(), d.reason.name()));
        }
        d
    }

    /// Whether the vehicle has a propeller and stern plane.
    pub(crate) fn has_actuators(&self) -> bool {
        self.limits.actuators.is_some()
    }
}

/// Six numbers from `value` (a sequence), or a `ScenarioError` naming `key`.
fn six(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<[f64; 6]> {
    let v: Vec<f64> = value.extract().map_err(|_| {
        keyed_error(
            py,
            key,
            "must be a sequence of 6 numbers (x, z, theta, u, w, q)".into(),
        )
    })?;
    v.try_into().map_err(|v: Vec<f64>| {
        let reason = format!(
            "must hold 6 numbers (x, z, theta, u, w, q), got {}",
            v.len()
        );
        keyed_error(py, key, reason)
    })
}

/// Twelve numbers from `value` (a sequence, 3-D state order), or a `ScenarioError`
/// naming `key`.
pub(crate) fn twelve(py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<[f64; 12]> {
    const ORDER: &str = "x, y, z, phi, theta, psi, u, v, w, p, q, r";
    let v: Vec<f64> = value.extract().map_err(|_| {
        keyed_error(
            py,
            key,
            format!("must be a sequence of 12 numbers ({ORDER})"),
        )
    })?;
    v.try_into().map_err(|v: Vec<f64>| {
        let reason = format!("must hold 12 numbers ({ORDER}), got {}", v.len());
        keyed_error(py, key, reason)
    })
}

/// The channel ages of a 3-D step (12 numbers, s, in state order), all 0 when not
/// given.
pub(crate) fn ages_3d_of(py: Python<'_>, ages: Option<&Bound<'_, PyAny>>) -> PyResult<[f64; 12]> {
    match ages.filter(|a| !a.is_none()) {
        Some(a) => twelve(py, "ages", a),
        None => Ok([0.0; 12]),
    }
}

/// The 3-D controller's command: a :class:`Command3d`, or ``(F_u, F_q, F_r, n, delta,
/// delta_r)``.
fn command_3d_of(py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<Command3d> {
    if let Ok(c) = value.cast::<PyCommand3d>() {
        let c = c.get();
        return Ok(Command3d {
            f_u: c.f_u,
            f_q: c.f_q,
            f_r: c.f_r,
            fins: Fins {
                n: c.n,
                delta_s: c.delta,
                delta_r: c.delta_r,
            },
        });
    }
    let v: Option<[f64; 6]> = value.extract().ok();
    match v {
        Some([f_u, f_q, f_r, n, delta_s, delta_r]) => Ok(Command3d {
            f_u,
            f_q,
            f_r,
            fins: Fins {
                n,
                delta_s,
                delta_r,
            },
        }),
        None => Err(keyed_error(
            py,
            "command",
            "must be a Command3d or (F_u, F_q, F_r, n, delta, delta_r)".into(),
        )),
    }
}

/// A step's time t, s: finite, or a `ScenarioError` naming `t`.
pub(crate) fn check_time(py: Python<'_>, t: f64) -> PyResult<()> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(keyed_error(
            py,
            "t",
            format!("must be a finite time in s (got {t})"),
        ))
    }
}

/// The channel ages of a step (6 numbers, s), all 0 when not given.
pub(crate) fn ages_of(py: Python<'_>, ages: Option<&Bound<'_, PyAny>>) -> PyResult<[f64; 6]> {
    match ages.filter(|a| !a.is_none()) {
        Some(a) => six(py, "ages", a),
        None => Ok([0.0; 6]),
    }
}

/// The controller's command: a :class:`Command`, or ``(F_u, F_q)``, or ``(F_u, F_q, n,
/// delta)`` on a vehicle with actuators.
fn command_of(py: Python<'_>, value: &Bound<'_, PyAny>, actuated: bool) -> PyResult<Command> {
    if let Ok(c) = value.cast::<PyCommand>() {
        let c = c.get();
        let actuators = match (c.n, c.delta) {
            (Some(n), Some(delta)) => Some(ActuatorCommand { n, delta }),
            _ => None,
        };
        return Ok(Command {
            f_u: c.f_u,
            f_q: c.f_q,
            actuators,
        });
    }
    let want = if actuated { 4 } else { 2 };
    let shape = if actuated {
        "(F_u, F_q, n, delta) on a vehicle with actuators"
    } else {
        "(F_u, F_q)"
    };
    let v: Option<Vec<f64>> = value.extract().ok();
    match v {
        Some(v) if v.len() == want => Ok(Command {
            f_u: v[0],
            f_q: v[1],
            actuators: actuated.then(|| ActuatorCommand {
                n: v[2],
                delta: v[3],
            }),
        }),
        _ => Err(keyed_error(
            py,
            "command",
            format!("must be a Command or {shape}"),
        )),
    }
}

#[pymethods]
impl PySupervisor {
    /// The supervisor of ``scenario`` (a name, a path or an :class:`auvpf.Scenario`,
    /// with ``set`` applied as the CLI's ``--set``): its ``[supervisor]`` keys (their
    /// defaults when it has none) and its vehicle's actuator limits, which it checks
    /// commands against and scales its abort to. Nominal at t = 0.
    #[new]
    #[pyo3(signature = (scenario, *, set=None))]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let s = PyScenario::from_arg(py, scenario, set, 1)?;
        Self::of_scenario(&s.inner).map_err(|e| from_scenario(py, &e))
    }

    /// A supervisor from explicit keys, named and checked as a scenario file's:
    /// ``supervisor`` (``[supervisor]``: ``depth_min``, ``depth_max``, ``pitch_max``, …,
    /// ``abort``) and ``vehicle`` (``[vehicle]``: ``preset``, ``limits``). Everything not
    /// given has its default.
    #[staticmethod]
    #[pyo3(signature = (*, supervisor=None, vehicle=None))]
    fn from_parameters(
        py: Python<'_>,
        supervisor: Option<&Bound<'_, PyAny>>,
        vehicle: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let table = PyDict::new(py);
        let sup = PyDict::new(py);
        if let Some(given) = supervisor.filter(|v| !v.is_none()) {
            sup.update(given.cast()?)?;
        }
        table.set_item("supervisor", sup)?;
        if let Some(v) = vehicle.filter(|v| !v.is_none()) {
            table.set_item("vehicle", v)?;
        }
        let s = PyScenario::from_tables(py, &table)?;
        Self::of_scenario(&s.inner).map_err(|e| from_scenario(py, &e))
    }

    /// One sample at ``t`` (s): ``measurement`` the state the controller saw (x, z in m,
    /// θ in rad, u, w in m/s, q in rad/s), ``command`` the controller's command (a
    /// :class:`Command`, or ``(F_u, F_q)``; ``(F_u, F_q, n, delta)`` on a vehicle with
    /// actuators), ``ages`` the age of each channel's newest sample (6 numbers in s;
    /// default all 0, fresh), ``estimate`` a navigation filter's estimate to judge
    /// instead of the measurement. Returns the :class:`Command` to apply: the
    /// controller's (nominal), its surge reduced (degraded) or the emergency ascent
    /// (abort). Call once per sample, in order. Never raises on numbers: a NaN is a
    /// decision (abort, ``non_finite``).
    #[pyo3(signature = (t, measurement, command, ages=None, estimate=None))]
    fn step(
        &mut self,
        py: Python<'_>,
        t: f64,
        measurement: &Bound<'_, PyAny>,
        command: &Bound<'_, PyAny>,
        ages: Option<&Bound<'_, PyAny>>,
        estimate: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyCommand> {
        check_time(py, t)?;
        let m = State::from_values(six(py, "measurement", measurement)?);
        let ages = ages_of(py, ages)?;
        let estimate = match estimate.filter(|e| !e.is_none()) {
            Some(e) => Some(State::from_values(six(py, "estimate", e)?)),
            None => None,
        };
        let c = command_of(py, command, self.has_actuators())?;
        let applied = self.decide(t, &m, estimate.as_ref(), &ages, &c).command;
        Ok(PyCommand::from(&applied))
    }

    /// One sample of a 3-D vehicle (SPEC §16 in 3-D, as ``auvpf run`` judges a
    /// ``remus100-6dof`` scenario) at ``t`` (s): ``measurement`` the 12-state measurement
    /// the controller saw (x y z φ θ ψ u v w p q r: m, rad, m/s, rad/s), ``command`` the
    /// 3-D controller's (a :class:`Command3d`, e.g. ``Controller.step_full``'s, or
    /// ``(F_u, F_q, F_r, n, delta, delta_r)``), ``ages`` the age of each of the 12
    /// channels' newest sample (s, state order; default all 0), ``rudder_max`` the
    /// rudder's limit |δ_r| (rad; default the scenario vehicle's, required for a
    /// supervisor without a 3-D vehicle). It judges the vertical-plane part as
    /// :meth:`step` does, the rudder in its command check (a non-finite δ_r or F_r
    /// aborts, δ_r at its limit counts as saturated) and all 12 channels in its
    /// watchdog. Returns the :class:`Command3d` to apply: the controller's (nominal), its
    /// surge reduced (degraded; fly :meth:`Controller.hold` at the measured depth and
    /// heading from the next sample, as :meth:`Controller.step_supervised` does), the
    /// emergency ascent with F_r 0 and the rudder centred (abort).
    #[pyo3(signature = (t, measurement, command, ages=None, rudder_max=None))]
    fn step_3d(
        &mut self,
        py: Python<'_>,
        t: f64,
        measurement: &Bound<'_, PyAny>,
        command: &Bound<'_, PyAny>,
        ages: Option<&Bound<'_, PyAny>>,
        rudder_max: Option<f64>,
    ) -> PyResult<PyCommand3d> {
        check_time(py, t)?;
        let m = Measurement3d::from_values(twelve(py, "measurement", measurement)?);
        let ages = ages_3d_of(py, ages)?;
        let mut c = command_3d_of(py, command)?;
        let rudder = self.rudder_bound(py, rudder_max)?;
        if self.limits.actuators.is_none() {
            return Err(keyed_error(
                py,
                "vehicle.preset",
                "a 3-D step needs a vehicle with a propeller and stern plane (their limits \
                 n_max, delta_max): build the supervisor of a 3-D scenario"
                    .into(),
            ));
        }
        self.decide_3d(t, &m, &ages, &mut c, rudder);
        Ok(PyCommand3d::from(&c))
    }

    /// The mode after the last step: ``"nominal"``, ``"degraded"`` or ``"abort"``
    /// (final once reached).
    #[getter]
    fn mode(&self) -> &'static str {
        self.inner.mode().name()
    }

    /// Why: ``"none"`` when nominal, else ``"depth_max"``, ``"stale_z"``,
    /// ``"frozen_theta"``, ``"saturation"``, … (a run's ``mode_reason``, by name).
    #[getter]
    fn mode_reason(&self) -> &'static str {
        self.inner.reason().name()
    }

    /// When the current mode began, s.
    #[getter]
    fn since(&self) -> f64 {
        self.inner.telemetry().mode_t
    }

    /// Every change of mode or reason so far, as ``(t, mode, reason)`` (s, names), in
    /// order: the run's ``degraded_t`` is the first ``"degraded"`` one, its
    /// ``abort_t``/``abort_reason`` the ``"abort"`` one.
    #[getter]
    fn events(&self) -> Vec<(f64, &'static str, &'static str)> {
        self.events.clone()
    }

    /// The last step's signals, named as a run's trajectory columns: ``mode``,
    /// ``mode_reason`` (codes), ``mode_t``, ``stale_age``, ``saturated_for`` (s).
    #[getter]
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let mut values = [0.0; 8];
        let n = self.inner.telemetry().write(&mut values);
        for (s, v) in SupervisorSignals::SIGNALS.iter().zip(&values[..n]) {
            d.set_item(s.name, v)?;
        }
        Ok(d)
    }

    /// The emergency-ascent command (within the limits), whatever the mode.
    #[getter]
    fn abort_command(&self) -> PyCommand {
        PyCommand::from(&self.inner.abort_command(&self.limits))
    }

    /// The limits commands are checked against: ``{"F_u": N, "F_q": N·m}``, on a
    /// vehicle with actuators ``"n": rad/s``, ``"delta": rad``, and on a 3-D one the
    /// rudder's ``"delta_r": rad``.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("F_u", self.limits.f_u)?;
        d.set_item("F_q", self.limits.f_q)?;
        if let Some((n, delta)) = self.limits.actuators {
            d.set_item("n", n)?;
            d.set_item("delta", delta)?;
        }
        if let Some(r) = self.rudder_max {
            d.set_item("delta_r", r)?;
        }
        Ok(d)
    }

    /// The name of a mode code (a run's ``mode`` column: 0 ``"nominal"``, 1
    /// ``"degraded"``, 2 ``"abort"``), or None for a code that is none.
    #[staticmethod]
    fn mode_name(code: i64) -> Option<&'static str> {
        [Mode::Nominal, Mode::Degraded, Mode::Abort]
            .into_iter()
            .find(|m| *m as i64 == code)
            .map(Mode::name)
    }

    /// The name of a reason code (a run's ``mode_reason`` column: 0 ``"none"``, 2
    /// ``"depth_max"``, 11 ``"stale_z"``, …), or None for a code that is none.
    #[staticmethod]
    fn reason_name(code: i64) -> Option<&'static str> {
        u8::try_from(code)
            .ok()
            .and_then(Reason::from_code)
            .map(Reason::name)
    }

    /// Back to nominal at t = 0, its events forgotten.
    fn reset(&mut self) {
        self.inner.reset();
        self.events.clear();
    }

    fn __repr__(&self) -> String {
        format!(
            "Supervisor(mode='{}', mode_reason='{}', since={:?})",
            self.mode(),
            self.mode_reason(),
            self.since()
        )
    }
}
