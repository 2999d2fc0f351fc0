//! `auvpf.Navigator`: the core's navigation filter (SPEC §15), built from a scenario's
//! `[navigation]` (``kind = "ekf"``) and `[sensors]` keys exactly as the simulator
//! builds it, fed one reading at a time at each sensor's own rate. A
//! :class:`auvpf.Controller` of such a scenario owns one (``Controller.navigator``) and
//! ``Controller.step_navigated`` closes the loop through it. With
//! ``navigation.prediction = "inertial"`` it also takes the accelerometers' specific
//! force (``Navigator.specific_force``, or ``step_navigated(specific_force=...)``).

use crate::errors::{from_scenario, scenario_error};
use crate::scenario::PyScenario;
use auvpf_core::navigation::{
    Channel, Entry, NavError, NavSignals, Navigator, Prediction, Reading,
};
use auvpf_core::signal::Signals;
use auvpf_core::state::State;
use auvpf_sim::navigation::NavigationKind;
use auvpf_sim::{Scenario, ScenarioError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The navigation filter of a scenario.
#[pyclass(module = "auvpf", name = "Navigator")]
pub struct PyNavigator {
    pub(crate) inner: Navigator<Vec<Entry>>,
    /// `navigation.prediction = "inertial"`, for the `prediction` getter (the core refuses
    /// a step without a specific force: `Navigator::ready`).
    inertial: bool,
}

impl PyNavigator {
    /// The navigator of a validated scenario with `navigation.kind = "ekf"`.
    pub(crate) fn of_scenario(s: &Scenario) -> Result<Self, ScenarioError> {
        Ok(Self {
            inner: of_scenario(s)?,
            inertial: s.navigation.filter.prediction == Prediction::Inertial,
        })
    }

    /// Gives the core the accelerometers' sample (f_u, f_w), m/s².
    pub(crate) fn give_specific_force(
        &mut self,
        py: Python<'_>,
        f_u: f64,
        f_w: f64,
    ) -> PyResult<()> {
        self.inner
            .specific_force(f_u, f_w)
            .map_err(|e| refused(py, e))
    }

    /// The core's refusal of the next step that is known before stepping anything: not
    /// reset yet, or inertial with no specific force since the reset.
    pub(crate) fn check_step(&self, py: Python<'_>) -> PyResult<()> {
        self.inner.ready().map_err(|e| refused(py, e))
    }
}

/// The core's name of the missing accelerometer sample in its step's refusal.
const NO_SPECIFIC_FORCE: &str = "specific force";

/// The navigator of a validated scenario with `navigation.kind = "ekf"`.
fn of_scenario(s: &Scenario) -> Result<Navigator<Vec<Entry>>, ScenarioError> {
    if s.navigation.kind != NavigationKind::Ekf {
        return Err(ScenarioError::invalid(
            "navigation.kind",
            "is \"none\": a navigator needs `navigation.kind = \"ekf\"`",
        ));
    }
    let sensors = auvpf_sim::build::sensors(s)?;
    let (params, history) = s.navigation.resolve(
        s.sample_time,
        s.vehicle.model(),
        &sensors,
        &auvpf_sim::build::navigation_sea(s, &sensors),
    )?;
    Ok(Navigator::new(params, vec![Entry::EMPTY; history])?)
}

/// A refusal of the core as a `ScenarioError` naming what was refused.
pub(crate) fn refused(py: Python<'_>, e: NavError) -> PyErr {
    let key = match e {
        NavError::NonFinite(NO_SPECIFIC_FORCE) => {
            let reason = "the inertial prediction (navigation.prediction = \"inertial\") has \
                          had no specific force since the reset: call \
                          Navigator.specific_force(f_u, f_w) before step (or pass \
                          Controller.step_navigated(specific_force=(f_u, f_w)))";
            let key = "specific_force";
            return scenario_error(
                py,
                format!("{key}: {reason}"),
                Some(key.into()),
                reason.into(),
            );
        }
        NavError::NonFinite(name) => name,
        NavError::TooOld { .. } => "age",
        NavError::Duplicate(_) => "channel",
        NavError::NotStarted | NavError::Diverged => "navigator",
    };
    let reason = e.to_string();
    scenario_error(py, format!("{key}: {reason}"), Some(key.into()), reason)
}

#[pymethods]
impl PyNavigator {
    /// The navigator of ``scenario`` (a name, a path or an :class:`auvpf.Scenario`, with
    /// ``set`` applied as the CLI's ``--set``), which must have ``navigation.kind =
    /// "ekf"``: its noise keys resolved from ``[sensors]``, its history sized to the
    /// largest latency, the scenario's sample time and nominal vehicle model. Call
    /// :meth:`reset` before anything else.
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

    /// Starts (again) from the state (x, z in m, θ in rad, u, w in m/s, q in rad/s),
    /// the first readings: the biases, disturbances and current at 0, the initial
    /// covariance, an empty history.
    // The six states as six arguments, as `Controller.step` takes them, plus `py`.
    #[allow(clippy::too_many_arguments)]
    fn reset(
        &mut self,
        py: Python<'_>,
        x: f64,
        z: f64,
        theta: f64,
        u: f64,
        w: f64,
        q: f64,
    ) -> PyResult<()> {
        self.inner
            .reset(&State::from_values([x, z, theta, u, w, q]))
            .map_err(|e| refused(py, e))
    }

    /// A reading of ``channel`` (``"x"``, ``"z"``, ``"theta"``, ``"u"``, ``"w"``,
    /// ``"q"``) that arrived now, describing the sample ``age`` samples ago (the
    /// sensor's latency over the sample time). Fused by the next :meth:`estimate` or
    /// :meth:`step`.
    #[pyo3(signature = (channel, value, age=0))]
    fn update(&mut self, py: Python<'_>, channel: &str, value: f64, age: u32) -> PyResult<()> {
        let Some(c) = Channel::ALL.into_iter().find(|c| c.name() == channel) else {
            let reason = format!(
                "`{channel}` is not a channel: one of \"x\", \"z\", \"theta\", \"u\", \"w\", \"q\""
            );
            return Err(scenario_error(
                py,
                format!("channel: {reason}"),
                Some("channel".into()),
                reason,
            ));
        };
        self.inner
            .update(Reading {
                channel: c,
                value,
                age,
            })
            .map_err(|e| refused(py, e))
    }

    /// The estimate ``(x, z, theta, u, w, q)`` at the current sample, every reading so
    /// far fused, through the output stage: what the controller should get now.
    fn estimate(&mut self) -> (f64, f64, f64, f64, f64, f64) {
        let v = self.inner.estimate().values();
        (v[0], v[1], v[2], v[3], v[4], v[5])
    }

    /// The accelerometers' latest sample, the specific force ``(f_u, f_w)`` in body
    /// axes, m/s² (x forward, z down: ``(0, -g)`` ≈ ``(0, -9.81)`` at rest and level;
    /// the acceleration relative to inertial space minus gravity), for the inertial
    /// prediction (``navigation.prediction = "inertial"``, SPEC §15). Call it each
    /// sample a new accelerometer reading arrived, before :meth:`step`: the prediction
    /// holds the latest sample until the next, and an inertial :meth:`step` with none
    /// since the :meth:`reset` raises ``ScenarioError`` (key ``"specific_force"``).
    /// With the model's prediction (the default) it is accepted and changes nothing.
    /// Raises ``ScenarioError`` before :meth:`reset` (key ``"navigator"``) and for a NaN
    /// or infinite value (key ``"f_u"`` or ``"f_w"``); a refusal changes nothing.
    fn specific_force(&mut self, py: Python<'_>, f_u: f64, f_w: f64) -> PyResult<()> {
        self.give_specific_force(py, f_u, f_w)
    }

    /// Advances to the next sample with the inputs (F_u in N, F_q in N·m) applied until
    /// then. A refused step leaves the navigator as it was; with the inertial prediction
    /// a step with no :meth:`specific_force` since the reset is refused (key
    /// ``"specific_force"``).
    fn step(&mut self, py: Python<'_>, f_u: f64, f_q: f64) -> PyResult<()> {
        self.inner.step(f_u, f_q).map_err(|e| refused(py, e))
    }

    /// What drives the prediction of u and w (``navigation.prediction``): ``"model"``
    /// (the nominal model with the applied inputs) or ``"inertial"`` (the
    /// accelerometers: give :meth:`specific_force` each sample).
    #[getter]
    fn prediction(&self) -> &'static str {
        if self.inertial {
            "inertial"
        } else {
            "model"
        }
    }

    /// The signals as of the last call, named as a run's trajectory columns: ``x_nav``
    /// … ``q_nav`` (the estimate ``estimate()`` gives), ``P_x`` … ``P_q`` (the variances
    /// of the filter's own estimate),
    /// ``nis_<ch>`` (the latest NIS) and ``rejected_<ch>`` (the gate's rejections).
    #[getter]
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let mut values = [0.0; 24];
        let n = self.inner.telemetry().signals().write(&mut values);
        for (s, v) in NavSignals::SIGNALS.iter().zip(&values[..n]) {
            d.set_item(s.name, v)?;
        }
        Ok(d)
    }

    /// The units of :attr:`telemetry`'s values, by key.
    #[getter]
    fn telemetry_units(&self) -> Vec<(&'static str, &'static str)> {
        NavSignals::SIGNALS
            .iter()
            .map(|s| (s.name, s.unit))
            .collect()
    }

    /// Per channel, whether it has had no accepted reading for longer than
    /// ``navigation.timeout``.
    #[getter]
    fn stale<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (c, t) in Channel::ALL.iter().zip(&self.inner.telemetry().channels) {
            d.set_item(c.name(), t.stale)?;
        }
        Ok(d)
    }

    /// The oldest reading it can fuse, samples.
    #[getter]
    fn max_age(&self) -> u32 {
        self.inner.max_age()
    }

    /// Sample period T, s: call :meth:`step` once every T seconds.
    #[getter]
    fn sample_time(&self) -> f64 {
        self.inner.sample_time()
    }

    fn __repr__(&self) -> String {
        format!(
            "Navigator(sample_time={:?}, max_age={}, prediction='{}')",
            self.inner.sample_time(),
            self.inner.max_age(),
            self.prediction()
        )
    }
}
