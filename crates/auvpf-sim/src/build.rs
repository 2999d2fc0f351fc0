//! Turns a [`Scenario`] into the objects that run: path, plant, controller. Building is
//! validating: every constructor checks its parameters ([`auvpf_core::ParamError`]
//! names the key), and `check` (behind [`Scenario::validate`]) adds only what the
//! simulation itself defines.

use crate::actuators::Actuators as ForceLags;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::faults::Faults;
use crate::navigation::InTheLoop;
use crate::ocean::{Current, WaveField};
use crate::plant::{ActuatorState, Actuators, Forces, Plant, PlantState, Sea, State};
use crate::rng::Rng;
use crate::scenario::{ControllerKind, DisturbanceKind, Scenario};
use crate::sensors::Sensors;
use auvpf_core::controller::CommonParams;
use auvpf_core::model::VehicleParams;
use auvpf_core::supervisor::{CommandLimits, Supervisor};
use auvpf_core::ParamError;

/// The most RK4 steps (samples × `rk4_substeps`) one run may take: about five minutes
/// of one core. More is refused before anything runs.
pub const MAX_RK4_STEPS: f64 = 1e9;

pub use crate::paths::{AnyPath, MAX_WAYPOINTS};

impl From<ParamError> for ScenarioError {
    fn from(e: ParamError) -> Self {
        ScenarioError::invalid(
            e.key,
            format!("{} (got {})", e.violation, auvpf_core::Shown(e.value)),
        )
    }
}

/// The path of a scenario.
pub fn path(s: &Scenario) -> Result<AnyPath, ScenarioError> {
    s.path.build()
}

/// The paper vehicle's true parameters: the nominal model × `plant.scale`. A multiplier
/// that makes a parameter impossible is refused under its `plant.scale.*` key.
pub fn true_params(s: &Scenario) -> Result<VehicleParams, ScenarioError> {
    s.vehicle.true_model(&s.plant.scale)?.ok_or_else(|| {
        ScenarioError::invalid(
            "plant.scale",
            "this vehicle's true plant is not in the paper's form",
        )
    })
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
        surface: o.surface,
        hull: *s.vehicle.geometry(),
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

/// What the controller measures: `[sensors]` (a pressure depth cell feels the waves).
pub fn sensors(s: &Scenario) -> Result<Sensors, ScenarioError> {
    s.sensors.refuse_3d_channels()?;
    Ok(Sensors::new(&s.sensors, s.sample_time)?.in_waves(!s.ocean.waves.is_calm()))
}

/// The supervisor of `[supervisor]`, if the scenario has one (SPEC §16).
pub fn supervisor(s: &Scenario) -> Result<Option<Supervisor>, ScenarioError> {
    Ok(s.supervisor.map(Supervisor::new).transpose()?)
}

/// The actuator limits the supervisor checks commands against and scales its abort to:
/// `[vehicle.limits]` and, on a vehicle with a propeller and stern plane, n_max, δ_max.
pub fn command_limits(s: &Scenario) -> CommandLimits {
    let l = s.vehicle.limits();
    CommandLimits {
        f_u: l.f_u,
        f_q: l.f_q,
        actuators: s.vehicle.actuators().map(|a| (a.n_max, a.delta_max)),
    }
}

/// The armed `[[faults]]` events, if the scenario has any (SPEC §16).
pub fn faults(s: &Scenario) -> Result<Option<Faults>, ScenarioError> {
    let faults = Faults::new(&s.faults, s.sample_time)?;
    crate::faults::refuse_3d_only(&s.faults)?;
    if let Some(i) = s
        .faults
        .iter()
        .position(|e| e.kind == crate::faults::FaultKind::CurrentStep)
    {
        if s.ocean.current.is_off() {
            return Err(ScenarioError::invalid(
                format!("faults[{i}].kind"),
                "current_step steps the current: the scenario needs one (ocean.current.speed > 0)",
            ));
        }
    }
    Ok(faults)
}

/// The estimator between `sensors` and the controller: `[navigation]`.
pub fn navigation(s: &Scenario, sensors: &Sensors) -> Result<InTheLoop, ScenarioError> {
    InTheLoop::new(
        &s.navigation,
        s.sample_time,
        s.vehicle.model(),
        sensors,
        &navigation_sea(s, sensors),
    )
}

/// What the navigator is told of the sea of `s` (its wave model's defaults).
pub fn navigation_sea<'a>(s: &'a Scenario, sensors: &Sensors) -> crate::navigation::Sea<'a> {
    crate::navigation::Sea {
        waves: &s.ocean.waves,
        pressure_depth: sensors.reads_pressure(),
        depth: s.initial.z,
        speed: s.initial.u,
        hull: s.vehicle.geometry(),
    }
}

/// The true plant with its disturbance, in a calm sea.
fn calm_plant(s: &Scenario) -> Result<Plant, ScenarioError> {
    let disturbance = match s.disturbance.kind {
        DisturbanceKind::None => Disturbance::None,
        DisturbanceKind::Eq35 => Disturbance::Eq35 {
            nominal: *s.vehicle.model(),
            plant: s.vehicle.true_model(&s.plant.scale)?.ok_or_else(|| {
                ScenarioError::invalid(
                    "disturbance.kind",
                    format!(
                        "eq35 is defined by the paper vehicle's masses; on {} use none, case1 or case2",
                        s.vehicle.preset()
                    ),
                )
            })?,
        },
        DisturbanceKind::Case1 => Disturbance::Case1,
        DisturbanceKind::Case2 => Disturbance::Case2 {
            rng: Rng::seed(s.disturbance.seed),
        },
    };
    s.vehicle
        .plant(&s.plant.scale, disturbance, s.sample_time, s.rk4_substeps)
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

/// Parameters shared by all controllers.
pub fn common_params(s: &Scenario) -> Result<CommonParams, ScenarioError> {
    Ok(CommonParams {
        vehicle: *s.vehicle.model(),
        limits: *s.vehicle.limits(),
        allocation: s.vehicle.allocation()?,
        sample_time: s.sample_time,
        gains: s.controller.gains,
        guidance: s.controller.guidance,
    })
}

/// Any registered controller over [`AnyPath`] (enum dispatch: no virtual call per step).
pub type AnyController = crate::controllers::AnyController<AnyPath>;

/// The scenario's controller.
pub fn controller(s: &Scenario) -> Result<AnyController, ScenarioError> {
    controller_of_kind(s, s.controller.kind)
}

/// The controller of `kind` with the scenario's parameters (only `kind`'s own groups are
/// read, and so validated).
pub fn controller_of_kind(
    s: &Scenario,
    kind: ControllerKind,
) -> Result<AnyController, ScenarioError> {
    if s.vehicle.six_dof().is_some() {
        // A front end that steps vertical-plane controllers only (the playground, the
        // gym) meets a 3-D scenario here; C, Python, the FMU and the ROS 2 node make the
        // 3-D one with `three_d::controller`.
        return Err(ScenarioError::invalid(
            "vehicle.preset",
            "remus100-6dof is 3-D (SPEC §17): its controller takes the 12-state measurement \
             (auvpf run, compare and sweep, C's AuvpfController3d, Python's Controller, \
             the FMU and the ROS 2 node run it; this front end steps vertical-plane \
             controllers only)",
        ));
    }
    if !kind.in_vertical_plane() {
        return Err(ScenarioError::invalid(
            "controller.kind",
            kind.missing_law(),
        ));
    }
    let path = path(s)?;
    Ok(kind.build(common_params(s)?, &s.controller, path, s.initial.omega)?)
}

/// Gives `controller` (built by [`controller`] from a scenario of the same kind,
/// path and sample time) the controller parameters of `s` from its next sample on, its
/// state carried over (`AnyController::retune`; issue 26, an FMU's tunable parameters).
/// Which keys may change is [`crate::controllers::ControllerConfig::key`]'s `tunable`;
/// the caller checks it. A refused value changes nothing.
pub fn retune(controller: &mut AnyController, s: &Scenario) -> Result<(), ScenarioError> {
    Ok(controller.retune(common_params(s)?, &s.controller)?)
}

/// Validates `s` by building it (its own controller kind; `compare` and sweeps build each
/// kind they will run before anything runs); returns warnings for legal but doubtful
/// values.
pub(crate) fn check(s: &Scenario) -> Result<Vec<String>, ScenarioError> {
    all_finite(
        "",
        &toml::Value::try_from(s).map_err(|e| ScenarioError::invalid("", e.to_string()))?,
    )?;
    check_name(&s.name)?;
    if let Some(key) = s.three_d_keys() {
        return Err(ScenarioError::invalid(
            key,
            "a 3-D key (SPEC §17): it needs vehicle.preset = \"remus100-6dof\"",
        ));
    }
    check_run_length(s)?;
    controller(s)?;
    plant(s)?;
    navigation(s, &sensors(s)?)?;
    supervisor(s)?;
    faults(s)?;
    let mut warnings: Vec<String> = s
        .controller
        .gains
        .stability_warnings()
        .map(|w| w.to_string())
        .collect();
    let (c, schedules) = (&s.controller, &s.controller.schedules);
    if c.kind.closed_loop()
        && (!schedules.forces.is_empty()
            || schedules.actuators.as_ref().is_some_and(|a| !a.is_empty()))
    {
        // Issue 20, item 8: silently ignored before.
        warnings.push(format!(
            "controller.forces / controller.actuators: a schedule for the open-loop driver; \
             {} ignores it",
            c.kind.name()
        ));
    }
    warnings.extend(s.ocean.vertical_plane_warnings());
    if s.steady_after >= s.duration {
        warnings.push(format!(
            "steady_after = {} >= duration = {}: steady-state metrics will be empty",
            s.steady_after, s.duration
        ));
    }
    Ok(warnings)
}

/// Every float anywhere in the scenario must be finite (TOML allows `nan` and `inf`).
pub(crate) fn all_finite(prefix: &str, v: &toml::Value) -> Result<(), ScenarioError> {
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
pub(crate) fn check_name(name: &str) -> Result<(), ScenarioError> {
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
        // Controller 3's parameters are checked when Controller 3 runs, and only then.
        assert!(with(|s| s.controller.smc.phi_q = 0.0).is_ok());
        assert_eq!(
            key_of(with(|s| {
                s.controller.kind = ControllerKind::FuzzySmc;
                s.controller.smc.phi_q = 0.0
            })),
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
}
