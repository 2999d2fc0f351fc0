//! Turns a [`Scenario`] into the objects that run: path, plant, controller. Building is
//! validating: every constructor checks its parameters ([`auvpf_core::ParamError`]
//! names the key), and `check` (behind [`Scenario::validate`]) adds only what the
//! simulation itself defines.

use crate::actuators::Actuators as ForceLags;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::navigation::InTheLoop;
use crate::ocean::{Current, WaveField};
use crate::plant::{ActuatorState, Actuators, Forces, Plant, PlantState, Sea, State};
use crate::rng::Rng;
use crate::scenario::{
    ControllerConfig, ControllerKind, DisturbanceKind, PathConfig, Scenario, VehicleConfig,
    WaypointsConfig,
};
use crate::sensors::Sensors;
use auvpf_core::allocation::FinPropeller;
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Command, CommonParams, Controller, EsoNtdBackstepping,
    EsoNtdParams, FuzzySmc, FuzzySmcParams, Measurement, OpenLoop, OpenLoopParams, PidDepth,
    PidDepthParams, Schedule, ScheduleRow, Telemetry,
};
use auvpf_core::model::VehicleParams;
use auvpf_core::path::{
    fit_waypoints, CubicSegment, LinePath, Path, PathPoint, SinePath, SplinePath, StepPath,
    TanhPath,
};
use auvpf_core::remus100::Remus100;
use auvpf_core::ParamError;

/// The most RK4 steps (samples × `rk4_substeps`) one run may take: about five minutes
/// of one core. More is refused before anything runs.
pub const MAX_RK4_STEPS: f64 = 1e9;

/// The most waypoints a path may have.
pub const MAX_WAYPOINTS: usize = 100_000;

impl From<ParamError> for ScenarioError {
    fn from(e: ParamError) -> Self {
        ScenarioError::invalid(e.key, format!("{} (got {})", e.violation, e.value))
    }
}

/// Any built-in path (enum dispatch: no allocation or virtual call per step).
#[derive(Debug, Clone)]
pub enum AnyPath {
    /// Eq. (33).
    Step(StepPath),
    /// Eq. (36).
    Tanh(TanhPath),
    /// §5.3.
    Sine(SinePath),
    /// Straight line.
    Line(LinePath),
    /// Waypoints.
    Spline(SplinePath<Vec<CubicSegment>>),
}

impl Path for AnyPath {
    #[inline(always)]
    fn point(&self, omega: f64) -> PathPoint {
        match self {
            AnyPath::Step(p) => p.point(omega),
            AnyPath::Tanh(p) => p.point(omega),
            AnyPath::Sine(p) => p.point(omega),
            AnyPath::Line(p) => p.point(omega),
            AnyPath::Spline(p) => p.point(omega),
        }
    }
}

/// Fits the waypoint path, naming `path.points` on error.
pub fn spline_from(w: &WaypointsConfig) -> Result<SplinePath<Vec<CubicSegment>>, ScenarioError> {
    if w.points.len() > MAX_WAYPOINTS {
        return Err(ScenarioError::invalid(
            "path.points",
            format!(
                "{} waypoints; at most {MAX_WAYPOINTS} are accepted",
                w.points.len()
            ),
        ));
    }
    let pts: Vec<(f64, f64)> = w.points.iter().map(|p| (p[0], p[1])).collect();
    let mut segs = vec![CubicSegment::default(); pts.len().saturating_sub(1).max(1)];
    let mut work = vec![0.0; 3 * pts.len()];
    let n = fit_waypoints(&pts, w.smooth, &mut segs, &mut work)
        .map_err(|e| ScenarioError::invalid("path.points", e.to_string()))?;
    segs.truncate(n);
    SplinePath::new(segs).map_err(|e| ScenarioError::invalid("path.points", e.to_string()))
}

/// The path of a scenario.
pub fn path(s: &Scenario) -> Result<AnyPath, ScenarioError> {
    Ok(match &s.path {
        PathConfig::Step(p) => AnyPath::Step(*p),
        PathConfig::Tanh(p) => {
            p.validate()?;
            AnyPath::Tanh(*p)
        }
        PathConfig::Sine(p) => AnyPath::Sine(*p),
        PathConfig::Line(p) => AnyPath::Line(*p),
        PathConfig::Waypoints(w) => AnyPath::Spline(spline_from(w)?),
    })
}

/// A core error about a coefficient of the true plant, reported under its
/// `plant.scale.*` multiplier.
fn scale_error(e: ParamError) -> ScenarioError {
    let name = e
        .key
        .strip_prefix("vehicle.")
        .or_else(|| e.key.strip_prefix("remus100."))
        .unwrap_or(e.key);
    ScenarioError::invalid(
        format!("plant.scale.{name}"),
        format!(
            "makes the true plant's {name} = {}, which {}",
            e.value, e.violation
        ),
    )
}

/// `model` × `plant.scale`.
fn scaled<T: serde::Serialize + serde::de::DeserializeOwned>(
    s: &Scenario,
    model: &T,
) -> Result<T, ScenarioError> {
    s.plant.scale.apply(model).map_err(|key| {
        ScenarioError::invalid(
            format!("plant.scale.{key}"),
            "not a coefficient of this vehicle",
        )
    })
}

/// The paper vehicle's true parameters: the nominal model × `plant.scale`. A multiplier
/// that makes a parameter impossible is refused under its `plant.scale.*` key.
pub fn true_params(s: &Scenario) -> Result<VehicleParams, ScenarioError> {
    let truth = scaled(s, s.vehicle.model())?;
    truth.validate().map_err(scale_error)?;
    Ok(truth)
}

/// The true plant with its disturbance, at sea if the scenario says so.
pub fn plant(s: &Scenario) -> Result<Plant, ScenarioError> {
    Ok(calm_plant(s)?.at_sea(sea(s)?, force_lags(s)?))
}

/// The current and waves of `[ocean]` on this vehicle's hull.
pub fn sea(s: &Scenario) -> Result<Sea, ScenarioError> {
    let o = &s.ocean;
    s.vehicle.geometry().validate()?;
    Ok(Sea {
        current: Some(Current::new(&o.current, s.sample_time)?),
        waves: Some(WaveField::new(
            &o.waves,
            s.vehicle.geometry(),
            s.sample_time,
        )?),
    })
}

/// The force-level actuators of `[actuators]` (a force-actuated vehicle only).
pub fn force_lags(s: &Scenario) -> Result<Option<ForceLags>, ScenarioError> {
    let h = s.sample_time / f64::from(s.rk4_substeps.max(1));
    s.actuators
        .as_ref()
        .map(|a| ForceLags::new(a, h))
        .transpose()
}

/// What the controller measures: `[sensors]`.
pub fn sensors(s: &Scenario) -> Result<Sensors, ScenarioError> {
    Sensors::new(&s.sensors, s.sample_time)
}

/// The estimator between `sensors` and the controller: `[navigation]`.
pub fn navigation(s: &Scenario, sensors: &Sensors) -> Result<InTheLoop, ScenarioError> {
    InTheLoop::new(&s.navigation, s.sample_time, s.vehicle.model(), sensors)
}

/// The true plant with its disturbance, in a calm sea.
fn calm_plant(s: &Scenario) -> Result<Plant, ScenarioError> {
    let nominal = *s.vehicle.model();
    let disturbance = |plant: VehicleParams| match s.disturbance.kind {
        DisturbanceKind::None => Disturbance::None,
        DisturbanceKind::Eq35 => Disturbance::Eq35 { nominal, plant },
        DisturbanceKind::Case1 => Disturbance::Case1,
        DisturbanceKind::Case2 => Disturbance::Case2 {
            rng: Rng::seed(s.disturbance.seed),
        },
    };
    let (t_s, substeps) = (s.sample_time, s.rk4_substeps);
    Ok(match &s.vehicle {
        VehicleConfig::Paper(_) => {
            let params = true_params(s)?;
            Plant::new(params, disturbance(params), t_s, substeps)
        }
        VehicleConfig::Remus100(v) => {
            if s.disturbance.kind == DisturbanceKind::Eq35 {
                return Err(ScenarioError::invalid(
                    "disturbance.kind",
                    "eq35 is defined by the paper vehicle's masses; on remus100 use none, case1 or case2",
                ));
            }
            let coefficients: Remus100 = scaled(s, &Remus100::PRESTERO)?;
            let dynamics = coefficients.dynamics().map_err(scale_error)?;
            Plant::remus100(dynamics, v.actuators, disturbance(nominal), t_s, substeps)
        }
    })
}

/// Initial plant state: `initial.*`, and on a vehicle with actuators `initial.n` and
/// `initial.delta`.
pub fn initial_state(s: &Scenario) -> PlantState {
    let i = &s.initial;
    PlantState {
        vehicle: State {
            x: i.x,
            z: i.z,
            theta: i.theta,
            u: i.u,
            w: i.w,
            q: i.q,
        },
        actuators: if s.vehicle.actuators().is_some() {
            ActuatorState::FinPropeller(Actuators {
                n: i.n.unwrap_or(0.0),
                delta: i.delta.unwrap_or(0.0),
            })
        } else if s.actuators.as_ref().is_some_and(|a| !a.is_off()) {
            // Force-level actuators start at rest.
            ActuatorState::ForceLags(Forces::default())
        } else {
            ActuatorState::None
        },
    }
}

/// The controller's allocation on a vehicle with actuators: the nominal (Prestero)
/// thrust and fin coefficients and the actuator limits.
fn allocation(s: &Scenario) -> Result<Option<FinPropeller>, ScenarioError> {
    s.vehicle
        .actuators()
        .map(|a| FinPropeller::new(&Remus100::PRESTERO, a).map_err(ScenarioError::from))
        .transpose()
}

/// Parameters shared by all controllers.
pub fn common_params(s: &Scenario) -> Result<CommonParams, ScenarioError> {
    Ok(CommonParams {
        vehicle: *s.vehicle.model(),
        limits: *s.vehicle.limits(),
        allocation: allocation(s)?,
        sample_time: s.sample_time,
        gains: s.controller.gains,
        guidance: s.controller.guidance,
    })
}

/// Any controller over [`AnyPath`] (enum dispatch: no virtual call per step).
#[derive(Debug, Clone)]
pub enum AnyController {
    /// Controller 1, the paper's.
    EsoNtd(EsoNtdBackstepping<AnyPath>),
    /// Controller 2 (reconstruction).
    Backstepping(Backstepping<AnyPath>),
    /// Controller 3 (reconstruction).
    FuzzySmc(FuzzySmc<AnyPath>),
    /// MSS's successive-loop depth autopilot.
    PidDepth(PidDepth<AnyPath>),
    /// A schedule of forces or actuator commands.
    OpenLoop(OpenLoop<Vec<ScheduleRow>, AnyPath>),
}

macro_rules! each {
    ($self:expr, $c:ident => $e:expr) => {
        match $self {
            AnyController::EsoNtd($c) => $e,
            AnyController::Backstepping($c) => $e,
            AnyController::FuzzySmc($c) => $e,
            AnyController::PidDepth($c) => $e,
            AnyController::OpenLoop($c) => $e,
        }
    };
}

impl Controller for AnyController {
    #[inline]
    fn step(&mut self, m: &Measurement) -> Command {
        each!(self, c => c.step(m))
    }

    fn telemetry(&self) -> &Telemetry {
        each!(self, c => c.telemetry())
    }

    fn reset(&mut self, omega0: f64) {
        each!(self, c => c.reset(omega0))
    }

    fn name(&self) -> &'static str {
        each!(self, c => c.name())
    }

    fn has_observer(&self) -> bool {
        each!(self, c => c.has_observer())
    }

    fn guidance_state_name(&self) -> Option<&'static str> {
        each!(self, c => c.guidance_state_name())
    }
}

/// The scenario's controller.
pub fn controller(s: &Scenario) -> Result<AnyController, ScenarioError> {
    controller_of_kind(s, s.controller.kind)
}

/// The controller of `kind` with the scenario's parameters.
fn controller_of_kind(s: &Scenario, kind: ControllerKind) -> Result<AnyController, ScenarioError> {
    let path = path(s)?;
    let omega0 = s.initial.omega;
    let common = common_params(s)?;
    let c = &s.controller;
    Ok(match kind {
        ControllerKind::EsoNtdBackstepping => {
            let p = EsoNtdParams {
                common,
                eso: c.eso,
                ntd: c.ntd,
            };
            AnyController::EsoNtd(EsoNtdBackstepping::new(p, path, omega0)?)
        }
        ControllerKind::Backstepping => AnyController::Backstepping(Backstepping::new(
            BacksteppingParams { common },
            path,
            omega0,
        )?),
        ControllerKind::FuzzySmc => {
            let p = FuzzySmcParams { common, smc: c.smc };
            AnyController::FuzzySmc(FuzzySmc::new(p, path, omega0)?)
        }
        ControllerKind::PidDepth => {
            let p = PidDepthParams { common, pid: c.pid };
            AnyController::PidDepth(PidDepth::new(p, path, omega0)?)
        }
        ControllerKind::OpenLoop => {
            let (schedule, rows) = open_loop_schedule(c)?;
            let p = OpenLoopParams {
                common,
                schedule,
                rows: ControllerConfig::rows(rows),
            };
            AnyController::OpenLoop(OpenLoop::new(p, path, omega0)?)
        }
    })
}

/// Which schedule the open-loop driver follows: `controller.forces`, or on a vehicle
/// with actuators `controller.actuators`; exactly one may have rows.
fn open_loop_schedule(c: &ControllerConfig) -> Result<(Schedule, &[[f64; 3]]), ScenarioError> {
    let actuators = c.actuators.as_deref().unwrap_or_default();
    match (c.forces.is_empty(), actuators.is_empty()) {
        (false, true) => Ok((Schedule::Forces, &c.forces)),
        (true, false) => Ok((Schedule::Actuators, actuators)),
        (false, false) => Err(ScenarioError::invalid(
            "controller.forces",
            "give either controller.forces or controller.actuators, not both",
        )),
        (true, true) => Err(ScenarioError::invalid(
            "controller.forces",
            if c.actuators.is_some() {
                "open-loop needs a schedule: controller.forces = [[t, F_u, F_q], ...] or controller.actuators = [[t, n, delta], ...]"
            } else {
                "open-loop needs a schedule: controller.forces = [[t, F_u, F_q], ...]"
            },
        )),
    }
}

/// Validates `s` by building it, every controller included (so `compare` and sweeps
/// over controllers are refused before anything runs); returns warnings for legal but
/// doubtful values.
pub(crate) fn check(s: &Scenario) -> Result<Vec<String>, ScenarioError> {
    all_finite(
        "",
        &toml::Value::try_from(s).map_err(|e| ScenarioError::invalid("", e.to_string()))?,
    )?;
    check_name(&s.name)?;
    check_run_length(s)?;
    for &kind in ControllerKind::CLOSED_LOOP {
        controller_of_kind(s, kind)?;
    }
    let c = &s.controller;
    if c.kind == ControllerKind::OpenLoop
        || !c.forces.is_empty()
        || c.actuators.as_ref().is_some_and(|a| !a.is_empty())
    {
        controller_of_kind(s, ControllerKind::OpenLoop)?;
    }
    plant(s)?;
    navigation(s, &sensors(s)?)?;
    let mut warnings: Vec<String> = s
        .controller
        .gains
        .stability_warnings()
        .map(|w| w.to_string())
        .collect();
    if s.steady_after >= s.duration {
        warnings.push(format!(
            "steady_after = {} >= duration = {}: steady-state metrics will be empty",
            s.steady_after, s.duration
        ));
    }
    Ok(warnings)
}

/// Every float anywhere in the scenario must be finite (TOML allows `nan` and `inf`).
fn all_finite(prefix: &str, v: &toml::Value) -> Result<(), ScenarioError> {
    match v {
        toml::Value::Float(f) if !f.is_finite() => Err(ScenarioError::invalid(
            prefix,
            format!("must be a finite number, got {f}"),
        )),
        toml::Value::Table(t) => t
            .iter()
            .try_for_each(|(k, v)| all_finite(&crate::keys::join(prefix, k), v)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| all_finite(&format!("{prefix}[{i}]"), v)),
        _ => Ok(()),
    }
}

/// The name becomes the default output directory `runs/<name>`: it must stay one plain
/// directory name (no `/`, `..`, hidden or empty names, no control characters).
fn check_name(name: &str) -> Result<(), ScenarioError> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || "_-.".contains(c);
    let starts_well = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphanumeric());
    if starts_well && name.len() <= 100 && name.chars().all(allowed) {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            "name",
            format!(
                "{name:?} is not a usable name: use 1 to 100 of the characters A-Z a-z 0-9 _ - . \
                 starting with a letter or digit (it names the output directory runs/<name>)"
            ),
        ))
    }
}

/// Duration, steps, sub-steps and the metrics window; the total work is bounded.
fn check_run_length(s: &Scenario) -> Result<(), ScenarioError> {
    let positive = |key: &str, v: f64| {
        if v > 0.0 {
            Ok(())
        } else {
            Err(ScenarioError::invalid(
                key,
                format!("must be > 0 (got {v})"),
            ))
        }
    };
    positive("duration", s.duration)?;
    positive("sample_time", s.sample_time)?;
    if s.rk4_substeps == 0 {
        return Err(ScenarioError::invalid(
            "rk4_substeps",
            "must be >= 1 (got 0)",
        ));
    }
    if s.steady_after < 0.0 {
        return Err(ScenarioError::invalid(
            "steady_after",
            format!("must be >= 0 (got {})", s.steady_after),
        ));
    }
    let samples = (s.duration / s.sample_time).round() + 1.0;
    if samples > MAX_RK4_STEPS {
        return Err(ScenarioError::invalid(
            "duration",
            format!(
                "{samples:e} samples exceed the limit of {MAX_RK4_STEPS:e}; raise sample_time or shorten duration"
            ),
        ));
    }
    let work = samples * f64::from(s.rk4_substeps);
    if work > MAX_RK4_STEPS {
        let largest = (MAX_RK4_STEPS / samples).floor();
        return Err(ScenarioError::invalid(
            "rk4_substeps",
            format!(
                "{} sub-steps x {samples:e} samples = {work:e} RK4 steps exceed the limit of \
                 {MAX_RK4_STEPS:e}; the largest accepted value for this run is {largest}",
                s.rk4_substeps
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(f: impl FnOnce(&mut Scenario)) -> Result<Vec<String>, ScenarioError> {
        let mut s = Scenario::default();
        f(&mut s);
        check(&s)
    }

    fn key_of(r: Result<Vec<String>, ScenarioError>) -> String {
        match r {
            Err(ScenarioError::Invalid { key, .. }) => key,
            other => panic!("expected an invalid key, got {other:?}"),
        }
    }

    /// Issue 8, item 8: a name that would make the output directory escape `runs/`.
    #[test]
    fn names_that_escape_the_output_directory_are_refused() {
        for bad in [
            "/abs/path",
            "..",
            "../escape",
            ".",
            "",
            "a\0b",
            ".hidden",
            "a/b",
            "a\\b",
        ] {
            let r = with(|s| s.name = bad.into());
            assert_eq!(key_of(r), "name", "{bad:?} was accepted");
        }
        for good in ["uncertain", "my-dive_2.v1", "Case2"] {
            assert!(
                with(|s| s.name = good.into()).is_ok(),
                "{good:?} was refused"
            );
        }
        let msg = with(|s| s.name = "..".into()).unwrap_err().to_string();
        assert!(msg.contains("A-Z a-z 0-9 _ - ."), "{msg}");
    }

    /// Issue 8, item 12: `rk4_substeps = 1e9` ran "forever".
    #[test]
    fn total_work_is_bounded_naming_the_largest_value() {
        let e = with(|s| s.rk4_substeps = 1_000_000_000)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("`rk4_substeps`"), "{e}");
        // 150 001 samples: the largest accepted value is ⌊1e9 / 150001⌋ = 6666.
        assert!(
            e.contains("largest accepted value for this run is 6666"),
            "{e}"
        );
        assert!(with(|s| s.rk4_substeps = 6666).is_ok());
        assert!(with(|s| s.rk4_substeps = 6667).is_err());
        assert_eq!(key_of(with(|s| s.duration = 1e7)), "duration");
    }

    #[test]
    fn core_errors_keep_their_keys() {
        assert_eq!(
            key_of(with(|s| s.controller.eso.omega2 = 0.0)),
            "controller.eso.omega2"
        );
        assert_eq!(
            key_of(with(|s| s.vehicle.model_mut().m33 = -1.0)),
            "vehicle.m33"
        );
        assert_eq!(
            key_of(with(|s| s.vehicle.limits_mut().f_q = 0.0)),
            "vehicle.limits.F_q"
        );
        // Controller 3's parameters are checked whichever controller runs.
        assert_eq!(
            key_of(with(|s| s.controller.smc.phi_q = 0.0)),
            "controller.smc.phi_q"
        );
        let e = with(|s| s.controller.eso.omega1 = 2000.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("controller.eso.omega1") && e.contains("diverge"),
            "{e}"
        );
    }

    #[test]
    fn impossible_scale_names_the_multiplier() {
        let mut s = Scenario::default();
        for (k, v) in s.plant.scale.0.iter_mut() {
            if k == "m22" {
                *v = 0.0;
            }
        }
        let e = check(&s).unwrap_err().to_string();
        assert!(
            e.starts_with("`plant.scale.m22`") && e.contains("must be > 0"),
            "{e}"
        );
    }

    #[test]
    fn waypoint_count_is_bounded() {
        let points: Vec<[f64; 2]> = (0..=MAX_WAYPOINTS).map(|i| [i as f64, 10.0]).collect();
        let e = spline_from(&WaypointsConfig {
            points,
            smooth: false,
        })
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("`path.points`") && e.contains("at most 100000"),
            "{e}"
        );
    }
}
