//! `auvpf.Controller`: any of the controllers, built from a scenario exactly as the
//! simulator builds it (`auvpf_sim::build::controller`), stepped from Python.
//!
//! One call of `Controller.step` is one sample of SPEC §5: the measurement at t_k
//! in, the saturated (F_u, F_q) out, to be held until t_{k+1}; the sample period is the
//! scenario's `sample_time`. On a vehicle with a propeller and stern planes
//! (`vehicle.preset = "remus100"`) the controller also commands them:
//! `Controller.step_full` returns those commands too.
//!
//! A 3-D scenario (`vehicle.preset = "remus100-6dof"`, SPEC §17) makes the 3-D
//! controller (`auvpf_sim::three_d::controller`, as `auvpf run` makes it): `step` then
//! takes the 12-state measurement x y z φ θ ψ u v w p q r (m, rad, m/s, rad/s), given
//! positionally as the vertical plane's six are, and returns ``(F_u, F_q, F_r)``;
//! `step_full` returns a `Command3d` with the propeller, stern-plane and rudder
//! commands. The wrong number of values (six to a 3-D controller, twelve to a
//! vertical-plane one) raises `MeasurementError` with key `"measurement"`.

pub use crate::command::{PyCommand, PyCommand3d};
use crate::errors::from_scenario;
use crate::navigator::PyNavigator;
use crate::scenario::PyScenario;
use crate::supervisor::PySupervisor;
use auvpf_core::controller::{Command, Controller, Measurement, Telemetry};
use auvpf_core::controller3d::Controller3d;
use auvpf_core::signal::{Signal, Signals};
use auvpf_core::state3d::{Command3d, Measurement3d, State3d};
use auvpf_sim::build::{self, AnyController};
use auvpf_sim::controllers::AnyController3d;
use auvpf_sim::navigation::NavigationKind;
use auvpf_sim::paths::AnyPath3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The law a controller runs: in the vertical plane or in 3-D.
// The vertical-plane controller stays inline, as it was before 3-D came: its step (the
// README's per-call cost) chases no pointer; the larger 3-D one is boxed.
#[allow(clippy::large_enum_variant)]
enum Law {
    /// Any vertical-plane controller (SPEC §4–§13), 6-state measurement.
    Vertical(AnyController),
    /// A 3-D controller (SPEC §17), 12-state measurement.
    ThreeD(Box<ThreeD>),
}

/// A 3-D controller and whether it made a non-finite command.
struct ThreeD {
    inner: AnyController3d<AnyPath3>,
    /// Set when a step made a non-finite command or signal: the law's state may hold it,
    /// so the controller refuses to step until reset.
    spoiled: bool,
}

/// A path-following controller (or the open-loop driver) of a scenario.
#[pyclass(module = "auvpf", name = "Controller")]
pub struct PyController {
    law: Law,
    scenario: Py<PyScenario>,
    omega0: f64,
    sample_time: f64,
    has_actuators: bool,
    /// The scenario's navigator (`navigation.kind = "ekf"`), shared with Python.
    navigator: Option<Py<PyNavigator>>,
    /// The scenario's supervisor (`[supervisor]`), shared with Python.
    supervisor: Option<Py<PySupervisor>>,
}

impl PyController {
    /// The vertical-plane controller, or the error of a method a 3-D one does not have.
    fn vertical(&mut self, py: Python<'_>, what: &str) -> PyResult<&mut AnyController> {
        match &mut self.law {
            Law::Vertical(c) => Ok(c),
            Law::ThreeD(_) => Err(crate::errors::keyed_error(
                py,
                "vehicle.preset",
                format!(
                    "remus100-6dof is 3-D (SPEC §17): {what} is a vertical-plane method; \
                     step the 3-D controller with step() or step_full()"
                ),
            )),
        }
    }

    /// The core's step, a refusal as a `MeasurementError` (the interpreter is attached
    /// only then: a method called from Python holds it already).
    fn step_core(&mut self, m: Measurement) -> PyResult<Command> {
        match &mut self.law {
            Law::Vertical(c) => c
                .step(&m)
                .map_err(|r| Python::attach(|py| crate::errors::measurement_error(py, &r))),
            Law::ThreeD(_) => Err(Python::attach(|py| wrong_count(py, true, 6))),
        }
    }

    /// The twelve values of a 3-D measurement: the first six given and `rest`; any other
    /// count is the `MeasurementError` of a measurement of the wrong size.
    fn twelve(
        &self,
        py: Python<'_>,
        first: [f64; 6],
        rest: &Bound<'_, PyTuple>,
    ) -> PyResult<[f64; 12]> {
        if rest.len() != 6 {
            let three_d = matches!(self.law, Law::ThreeD(_));
            return Err(wrong_count(py, three_d, 6 + rest.len()));
        }
        let more: [f64; 6] = rest.extract()?;
        let mut v = [0.0; 12];
        v[..6].copy_from_slice(&first);
        v[6..].copy_from_slice(&more);
        Ok(v)
    }

    /// The 3-D step: each field checked (a NaN or ±∞ one is refused by its key and
    /// changes nothing), then the law; a non-finite command or signal is refused by its
    /// name and spoils the controller until reset.
    fn step_3d(&mut self, py: Python<'_>, values: [f64; 12]) -> PyResult<Command3d> {
        let Law::ThreeD(c) = &mut self.law else {
            return Err(wrong_count(py, false, 12));
        };
        if c.spoiled {
            return Err(crate::errors::keyed_error(
                py,
                "controller",
                "made a non-finite command at an earlier step; call reset() first".into(),
            ));
        }
        if let Some((key, value)) = State3d::MEASUREMENT_KEYS
            .iter()
            .zip(values)
            .find(|(_, v)| !v.is_finite())
        {
            let r = auvpf_core::controller::Rejected::NonFinite { key, value };
            return Err(crate::errors::measurement_error(py, &r));
        }
        let cmd = c.inner.step(&Measurement3d::from_values(values));
        let mut bad = None;
        c.inner.visit_signals(&mut |s, v| {
            if bad.is_none() && !v.is_finite() {
                bad = Some((s.name, v));
            }
        });
        if let Some((signal, value)) = bad {
            c.spoiled = true;
            let r = auvpf_core::controller::Rejected::Unusable { signal, value };
            return Err(crate::errors::measurement_error(py, &r));
        }
        Ok(cmd)
    }
}

/// The `MeasurementError` of a measurement with `got` values for a controller that is
/// (`three_d`) or is not 3-D.
fn wrong_count(py: Python<'_>, three_d: bool, got: usize) -> PyErr {
    let want = if three_d {
        "this controller is 3-D (vehicle.preset = \"remus100-6dof\"): step takes the \
         12-state measurement x y z phi theta psi u v w p q r (m, rad, m/s, rad/s)"
    } else {
        "this controller is in the vertical plane: step takes the 6-state measurement \
         x z theta u w q (m, rad, m/s, rad/s); a 12-state one needs a 3-D scenario \
         (vehicle.preset = \"remus100-6dof\")"
    };
    let err = crate::errors::MeasurementError::new_err(format!("{want}, got {got} values"));
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("key", "measurement");
    let _ = value.setattr("value", got);
    err
}

#[pymethods]
impl PyController {
    /// The controller of ``scenario`` (a name, a path or an :class:`auvpf.Scenario`,
    /// with ``set`` applied as the CLI's ``--set``): its ``controller.kind`` with the
    /// scenario's gains, observers, vehicle model, limits, path, sample time and initial
    /// path parameter ``initial.omega``.
    #[new]
    #[pyo3(signature = (scenario, *, set=None))]
    fn new(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let s = PyScenario::from_arg(py, scenario, set, 1)?;
        let law = if auvpf_sim::three_d::is_3d(&s.inner) {
            let inner =
                auvpf_sim::three_d::controller(&s.inner).map_err(|e| from_scenario(py, &e))?;
            Law::ThreeD(Box::new(ThreeD {
                inner,
                spoiled: false,
            }))
        } else {
            Law::Vertical(build::controller(&s.inner).map_err(|e| from_scenario(py, &e))?)
        };
        let navigator = match s.inner.navigation.kind {
            // `truth` is the simulator's floor: no navigator to own.
            NavigationKind::None | NavigationKind::Truth => None,
            NavigationKind::Ekf => {
                let nav = PyNavigator::of_scenario(&s.inner).map_err(|e| from_scenario(py, &e))?;
                Some(Py::new(py, nav)?)
            }
        };
        let supervisor = match s.inner.supervisor {
            None => None,
            Some(_) => {
                let sup = PySupervisor::of_scenario(&s.inner).map_err(|e| from_scenario(py, &e))?;
                Some(Py::new(py, sup)?)
            }
        };
        Ok(Self {
            law,
            navigator,
            supervisor,
            omega0: s.inner.initial.omega,
            sample_time: s.inner.sample_time,
            has_actuators: s.inner.vehicle.actuators().is_some()
                || auvpf_sim::three_d::is_3d(&s.inner),
            scenario: Py::new(py, s)?,
        })
    }

    /// A controller from explicit parameters, named and checked as the keys of a
    /// scenario file's tables: ``kind`` (``controller.kind``), ``path`` (``[path]``, e.g.
    /// ``{"kind": "waypoints", "points": [[0, 10], [50, 12], [100, 12]]}``),
    /// ``controller`` (``[controller]``: ``u_d``, ``delta``, ``k1`` … ``k4``, ``eso``,
    /// ``ntd``, ``smc``, ``guidance``, ``pid``), ``vehicle`` (``[vehicle]``: the nominal
    /// model and ``limits``, or ``preset``), ``sample_time`` (s) and ``omega0`` (the initial
    /// path parameter, ``initial.omega``). Everything not given has the paper's default.
    #[staticmethod]
    #[pyo3(signature = (*, kind=None, path=None, controller=None, vehicle=None,
                        sample_time=None, omega0=None))]
    fn from_parameters(
        py: Python<'_>,
        kind: Option<&str>,
        path: Option<&Bound<'_, PyAny>>,
        controller: Option<&Bound<'_, PyAny>>,
        vehicle: Option<&Bound<'_, PyAny>>,
        sample_time: Option<f64>,
        omega0: Option<f64>,
    ) -> PyResult<Self> {
        let table = PyDict::new(py);
        let c = PyDict::new(py);
        if let Some(given) = controller.filter(|v| !v.is_none()) {
            c.update(given.cast()?)?;
        }
        if let Some(kind) = kind {
            c.set_item("kind", kind)?;
        }
        table.set_item("controller", c)?;
        if let Some(p) = path.filter(|v| !v.is_none()) {
            table.set_item("path", p)?;
        }
        if let Some(v) = vehicle.filter(|v| !v.is_none()) {
            table.set_item("vehicle", v)?;
        }
        if let Some(t) = sample_time {
            table.set_item("sample_time", t)?;
        }
        if let Some(w) = omega0 {
            let initial = PyDict::new(py);
            initial.set_item("omega", w)?;
            table.set_item("initial", initial)?;
        }
        let s = PyScenario::from_tables(py, &table)?;
        Self::new(py, &Bound::new(py, s)?.into_any(), None)
    }

    /// One sample: the measurement at t_k (x, z in m, θ in rad, u, w in m/s, q in rad/s)
    /// in, the saturated ``(F_u, F_q)`` in N and N·m out, to hold until the next sample.
    /// A 3-D controller (a ``remus100-6dof`` scenario) takes the 12 values x, y, z, φ,
    /// θ, ψ, u, v, w, p, q, r (m, rad, m/s, rad/s) positionally and returns
    /// ``(F_u, F_q, F_r)`` (N, N·m, N·m); six values given to it, or twelve to a
    /// vertical-plane controller, raise :class:`MeasurementError` (``e.key`` =
    /// ``"measurement"``, ``e.value`` the number of values given).
    ///
    /// A measurement the controller cannot use raises :class:`MeasurementError`: a field
    /// that is NaN or infinite (``e.key`` = ``"measurement.u"``), or a finite one that
    /// would make a command or an internal state non-finite (``e.key`` names the signal,
    /// ``"F_u_cmd"``). The controller is then exactly as before the call, so the next
    /// good measurement continues as if the refused one never came (a 3-D controller
    /// refuses a non-finite field so; after a non-finite command it refuses every step
    /// until :meth:`reset`).
    #[pyo3(signature = (x, z, theta, u, w, q, *rest))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        x: f64,
        z: f64,
        theta: f64,
        u: f64,
        w: f64,
        q: f64,
        rest: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        if rest.is_empty() {
            let c = self.step_core(Measurement {
                x,
                z,
                theta,
                u,
                w,
                q,
            })?;
            return (c.f_u, c.f_q).into_pyobject(py);
        }
        let c = self.step_3d(py, self.twelve(py, [x, z, theta, u, w, q], rest)?)?;
        (c.f_u, c.f_q, c.f_r).into_pyobject(py)
    }

    /// One sample through the controller's own :attr:`navigator`: its estimate (every
    /// reading given to ``navigator.update`` so far fused) into the controller, the
    /// saturated ``(F_u, F_q)`` into ``navigator.step``, and out, to hold until the next
    /// sample. The same as calling those three by hand. Raises ``ScenarioError`` (key
    /// ``"navigation.kind"``) without a navigator, and :class:`MeasurementError` when the
    /// controller refuses the estimate (the navigator is then not stepped).
    ///
    /// ``specific_force``: the accelerometers' reading ``(f_u, f_w)`` of this sample,
    /// m/s² in body axes (``(0, -g)`` at rest and level), given to
    /// ``navigator.specific_force`` before anything else: what the inertial prediction
    /// (``navigation.prediction = "inertial"``) runs on. ``None`` (the default) gives
    /// none: the navigator keeps the last one it had, and an inertial navigator with none
    /// since its reset raises ``ScenarioError`` (key ``"specific_force"``) before the
    /// controller is stepped, as does one not reset (key ``"navigator"``) and a NaN or
    /// infinite reading (key ``"f_u"`` or ``"f_w"``). With the model's prediction a
    /// reading is accepted and changes nothing.
    #[pyo3(signature = (*, specific_force=None))]
    fn step_navigated(
        &mut self,
        py: Python<'_>,
        specific_force: Option<(f64, f64)>,
    ) -> PyResult<(f64, f64)> {
        let Some(nav) = &self.navigator else {
            let reason =
                "the scenario has no navigator: set `navigation.kind = \"ekf\"`".to_string();
            return Err(crate::errors::scenario_error(
                py,
                format!("navigation.kind: {reason}"),
                Some("navigation.kind".into()),
                reason,
            ));
        };
        let nav = nav.clone_ref(py);
        let mut nav = nav.borrow_mut(py);
        // A 3-D controller has no navigated step: refused before the navigator is fed.
        self.vertical(py, "step_navigated")?;
        if let Some((f_u, f_w)) = specific_force {
            nav.give_specific_force(py, f_u, f_w)?;
        }
        // What the navigator's step would refuse, before the controller steps.
        nav.check_step(py)?;
        let estimate = nav.inner.estimate();
        let c = self
            .vertical(py, "step_navigated")?
            .step(&estimate)
            .map_err(|r| crate::errors::measurement_error(py, &r))?;
        nav.inner
            .step(c.f_u, c.f_q)
            .map_err(|e| crate::navigator::refused(py, e))?;
        Ok((c.f_u, c.f_q))
    }

    /// One sample of the run loop's order (SPEC §16): the measurement at ``t`` (s)
    /// into the controller, its command into the controller's own :attr:`supervisor`
    /// with ``ages`` (6 numbers, s; default all 0), and out the :class:`Command` to
    /// apply. Raises ``ScenarioError`` (key ``"supervisor"``) when the scenario has no
    /// ``[supervisor]``, :class:`MeasurementError` when the controller refuses the
    /// measurement (the supervisor is then not stepped).
    ///
    /// A 3-D controller (a ``remus100-6dof`` scenario) takes the 12 values x y z φ θ ψ
    /// u v w p q r positionally and ``ages`` as 12 numbers (s, state order), judges with
    /// :meth:`Supervisor.step_3d` and returns its :class:`Command3d`; degraded holds the
    /// depth and heading measured when it began (:meth:`hold`) from the next sample,
    /// exactly as ``auvpf run`` flies it.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (t, x, z, theta, u, w, q, *rest, ages=None))]
    fn step_supervised<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: f64,
        z: f64,
        theta: f64,
        u: f64,
        w: f64,
        q: f64,
        rest: &Bound<'py, PyTuple>,
        ages: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let Some(sup) = &self.supervisor else {
            return Err(crate::errors::keyed_error(
                py,
                "supervisor",
                "the scenario has no supervisor: add a `[supervisor]` table".into(),
            ));
        };
        let sup = sup.clone_ref(py);
        if !rest.is_empty() || matches!(self.law, Law::ThreeD(_)) {
            let values = self.twelve(py, [x, z, theta, u, w, q], rest)?;
            let ages = crate::supervisor::ages_3d_of(py, ages)?;
            crate::supervisor::check_time(py, t)?;
            let rudder = sup.borrow(py).rudder_bound(py, None)?;
            let mut c = self.step_3d(py, values)?;
            let m = Measurement3d::from_values(values);
            let (_, hold) = sup.borrow_mut(py).decide_3d(t, &m, &ages, &mut c, rudder);
            if let Law::ThreeD(l) = &mut self.law {
                l.inner.hold(hold);
            }
            return Ok(Bound::new(py, PyCommand3d::from(&c))?.into_any());
        }
        self.vertical(py, "step_supervised")?;
        let m = Measurement {
            x,
            z,
            theta,
            u,
            w,
            q,
        };
        let ages = crate::supervisor::ages_of(py, ages)?;
        crate::supervisor::check_time(py, t)?;
        let c = self.step_core(m)?;
        let d = sup.borrow_mut(py).decide(t, &m, None, &ages, &c);
        // Degraded holds the depth it began at, from the next sample (SPEC §16), as
        // `auvpf run` does.
        self.vertical(py, "step_supervised")?
            .hold_depth(d.depth_hold(m.z));
        Ok(Bound::new(py, PyCommand::from(&d.command))?.into_any())
    }

    /// Holds ``depth`` (m) from the next step on a level line from the virtual target
    /// instead of following the path, or follows the path again with ``None``: what the
    /// supervisor's degraded mode asks (:meth:`step_supervised` does it itself).
    /// A 3-D controller raises ``ScenarioError`` (key ``"vehicle.preset"``): its hold is
    /// :meth:`hold`.
    #[pyo3(signature = (depth=None))]
    fn hold_depth(&mut self, py: Python<'_>, depth: Option<f64>) -> PyResult<()> {
        self.vertical(py, "hold_depth")?.hold_depth(depth);
        Ok(())
    }

    /// A 3-D controller's depth and heading hold (``Controller3d::hold``, what the
    /// supervisor's degraded mode asks in 3-D): from the next step it holds ``depth``
    /// (m) and ``heading`` (rad) on a level straight line from the virtual target instead
    /// of following the path; with neither it follows the path again. Asked again while a
    /// hold is in force, it keeps the line it began on (as ``auvpf run``, which asks it
    /// every degraded sample). Give both or neither; finite values; a vertical-plane
    /// controller raises ``ScenarioError`` (key ``"vehicle.preset"``; its hold is
    /// :meth:`hold_depth`).
    #[pyo3(signature = (depth=None, heading=None))]
    fn hold(&mut self, py: Python<'_>, depth: Option<f64>, heading: Option<f64>) -> PyResult<()> {
        let Law::ThreeD(l) = &mut self.law else {
            return Err(crate::errors::keyed_error(
                py,
                "vehicle.preset",
                "hold (depth and heading) is a 3-D method (vehicle.preset = \
                 \"remus100-6dof\"); a vertical-plane controller holds a depth with \
                 hold_depth()"
                    .into(),
            ));
        };
        let hold = match (depth, heading) {
            (None, None) => None,
            (Some(d), Some(h)) => {
                for (key, v) in [("depth", d), ("heading", h)] {
                    if !v.is_finite() {
                        return Err(crate::errors::keyed_error(
                            py,
                            key,
                            format!("must be finite (got {v})"),
                        ));
                    }
                }
                Some((d, h))
            }
            (Some(_), None) | (None, Some(_)) => {
                let key = if depth.is_none() { "depth" } else { "heading" };
                return Err(crate::errors::keyed_error(
                    py,
                    key,
                    "a 3-D hold needs both depth (m) and heading (rad), or neither".into(),
                ));
            }
        };
        l.inner.hold(hold);
        Ok(())
    }

    /// The scenario's :class:`Supervisor` when it has ``[supervisor]``, else None: the
    /// one :meth:`step_supervised` steps.
    #[getter]
    fn supervisor(&self, py: Python<'_>) -> Option<Py<PySupervisor>> {
        self.supervisor.as_ref().map(|s| s.clone_ref(py))
    }

    /// The scenario's :class:`Navigator` when it has ``navigation.kind = "ekf"`` (give
    /// it the readings, reset it with the first), else None.
    #[getter]
    fn navigator(&self, py: Python<'_>) -> Option<Py<PyNavigator>> {
        self.navigator.as_ref().map(|n| n.clone_ref(py))
    }

    /// Like :meth:`step`, returning a :class:`Command` that also holds the propeller and
    /// stern-plane commands on a vehicle with actuators; for a 3-D controller (the 12
    /// values) a :class:`Command3d` with ``f_u``, ``f_q``, ``f_r`` and the propeller,
    /// stern-plane and rudder commands ``n``, ``delta``, ``delta_r``.
    #[pyo3(signature = (x, z, theta, u, w, q, *rest))]
    #[allow(clippy::too_many_arguments)]
    fn step_full<'py>(
        &mut self,
        py: Python<'py>,
        x: f64,
        z: f64,
        theta: f64,
        u: f64,
        w: f64,
        q: f64,
        rest: &Bound<'py, PyTuple>,
    ) -> PyResult<Bound<'py, PyAny>> {
        if rest.is_empty() {
            let c = self.step_core(Measurement {
                x,
                z,
                theta,
                u,
                w,
                q,
            })?;
            return Ok(Bound::new(py, PyCommand::from(&c))?.into_any());
        }
        let c = self.step_3d(py, self.twelve(py, [x, z, theta, u, w, q], rest)?)?;
        Ok(Bound::new(py, PyCommand3d::from(&c))?.into_any())
    }

    /// Telemetry of the last step as a dict, named as the trajectory columns: the
    /// frame's ``x_F``, ``z_F``, ``x_e``, ``z_e``, ``v_e``, ``v_los``, ``F_u_cmd``,
    /// ``F_q_cmd``, ``F_u``, ``F_q``, ``q_d``, ``omega``, then the signals the guidance law
    /// and the control law declare (``z_int`` or ``alpha_hat`` for ILOS/ALOS; for
    /// Controller 1 ``d_u_hat``, ``d_w_hat``, ``d_q_hat``, ``d_v_hat``, ``q_c``,
    /// ``q_c_dot``). Every value is 0 before the first step.
    #[getter]
    fn telemetry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let (names, values) = self.signal_values();
        for (k, v) in names.iter().zip(values) {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The keys of :attr:`telemetry`, in order.
    #[getter]
    fn telemetry_names(&self) -> Vec<&'static str> {
        self.signal_values().0
    }

    /// The units of :attr:`telemetry`'s values, by key (SI: ``m``, ``rad/s``, ``N·m``).
    #[getter]
    fn telemetry_units(&self) -> Vec<(&'static str, &'static str)> {
        self.signal_list()
            .into_iter()
            .map(|s| (s.name, s.unit))
            .collect()
    }

    /// Forgets all internal state (observers, differentiator, virtual target); the next
    /// step initialises again at path parameter ``omega0`` (default: the scenario's
    /// ``initial.omega``; a non-finite one raises ``ScenarioError``, key ``"omega0"``).
    #[pyo3(signature = (omega0=None))]
    fn reset(&mut self, py: Python<'_>, omega0: Option<f64>) -> PyResult<()> {
        let omega0 = omega0.unwrap_or(self.omega0);
        if !omega0.is_finite() {
            let reason = format!("must be a finite path parameter (got {omega0})");
            return Err(crate::errors::scenario_error(
                py,
                format!("omega0: {reason}"),
                Some("omega0".into()),
                reason,
            ));
        }
        match &mut self.law {
            Law::Vertical(c) => c.reset(omega0),
            Law::ThreeD(c) => {
                c.inner.reset(omega0);
                c.spoiled = false;
            }
        }
        Ok(())
    }

    /// Machine name: ``eso-ntd-backstepping``, ``backstepping``, ``fuzzy-smc``,
    /// ``pid-depth`` or ``open-loop``.
    #[getter]
    fn name(&self) -> &'static str {
        self.law_name()
    }

    /// Sample period T, s: call :meth:`step` once every T seconds of simulated time.
    #[getter]
    fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Whether the telemetry has the ESO estimates of the true uncertainties
    /// (``d_u_hat`` … ``d_v_hat``: Controller 1).
    #[getter]
    fn has_observer(&self) -> bool {
        match &self.law {
            Law::Vertical(c) => auvpf_sim::run::estimates_uncertainties(c),
            Law::ThreeD(c) => c.inner.signal_list()[1].iter().any(|s| s.name == "d_u_hat"),
        }
    }

    /// Whether the vehicle has a propeller and stern planes (:meth:`step_full` fills
    /// ``n`` and ``delta``).
    #[getter]
    fn has_actuators(&self) -> bool {
        self.has_actuators
    }

    /// Whether the controller is 3-D (a ``remus100-6dof`` scenario): :meth:`step` takes
    /// the 12-state measurement.
    #[getter]
    fn three_d(&self) -> bool {
        matches!(self.law, Law::ThreeD(_))
    }

    /// The scenario the controller was built from.
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<PyScenario> {
        self.scenario.clone_ref(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Controller('{}', scenario='{}', sample_time={:?})",
            self.law_name(),
            self.scenario.get().inner.name,
            self.sample_time
        )
    }
}

impl PyController {
    /// The law's machine name.
    fn law_name(&self) -> &'static str {
        match &self.law {
            Law::Vertical(c) => c.name(),
            Law::ThreeD(c) => c.inner.name(),
        }
    }

    /// Every signal the controller reports, in order: the frame's, then the
    /// controller's declared ones.
    fn signal_list(&self) -> Vec<&'static Signal> {
        match &self.law {
            Law::Vertical(c) => Telemetry::SIGNALS
                .iter()
                .chain(c.signals().iter())
                .collect(),
            Law::ThreeD(c) => c.inner.signal_list().into_iter().flatten().collect(),
        }
    }

    /// Every telemetry name with its value at the last step: the frame's, then the
    /// controller's declared signals.
    fn signal_values(&self) -> (Vec<&'static str>, Vec<f64>) {
        let c = match &self.law {
            Law::Vertical(c) => c,
            Law::ThreeD(c) => {
                let (mut names, mut values) = (Vec::new(), Vec::new());
                c.inner.visit_signals(&mut |s, v| {
                    names.push(s.name);
                    values.push(v);
                });
                return (names, values);
            }
        };
        let mut values = vec![0.0; Telemetry::SIGNALS.len()];
        c.telemetry().write(&mut values);
        let signals = c.signals();
        let start = values.len();
        values.resize(start + signals.len(), 0.0);
        let n = c.write_signals(&mut values[start..]);
        values.truncate(start + n);
        let names = Telemetry::SIGNALS
            .iter()
            .chain(signals.iter())
            .map(|s| s.name)
            .collect();
        (names, values)
    }
}
