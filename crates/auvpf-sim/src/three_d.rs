//! 3-D scenarios (SPEC §17): a scenario on `vehicle.preset = "remus100-6dof"` is built
//! and run here, through the same registries as a vertical-plane one (the controller
//! kind's 3-D law from `controllers!`, the path from `paths!`, the vehicle from
//! `vehicles!`), on the 6-DOF plant ([`SixDofPlant`]).
//!
//! What a 3-D run has: the 12-state ideal measurement, the current of `[ocean.current]`
//! in its horizontal `direction` (SPEC §14) and a `ocean.current_schedule` of (t, speed,
//! direction) rows, the waves of `[ocean.waves]` on the 6-DOF plant (SPEC §14: their
//! loads, orbital motion and pressure head, [`SixDofOcean`]), the free surface (SPEC §14)
//! and the |θ| > 80° refusal (SPEC §17). What it refuses, naming the key: sensors other
//! than ideal, the pressure depth cell in waves, `ocean.surface = "float"`,
//! `[navigation]`, `[supervisor]`, `[[faults]]` and `[disturbance]` (the vertical-plane
//! models of those are not extended to 3-D yet).
//!
//! `trajectory.csv` columns: `t`, the 12 states (x y z phi theta psi u v w p q r: m, rad,
//! m/s, rad/s), the frame's signals (x_F y_F z_F x_e y_e z_e v_e v_los chi_e chi_los
//! F_u_cmd F_q_cmd F_r_cmd F_u F_q F_r omega), the law's, the actuators `n delta delta_r`
//! (rad/s, rad) and their commands `n_cmd delta_cmd delta_r_cmd`, with a current
//! `V_cx V_cy V_cz` (m/s, earth frame), and with waves their Froude–Krylov loads
//! `X_wave Y_wave Z_wave K_wave M_wave N_wave` (N, N·m, earth axes), with
//! `ocean.waves.kinematics` the orbital velocity `V_wx V_wy V_wz` (m/s, earth frame), and
//! the pressure head `eta_p` (m, what a pressure depth cell adds to z).

use crate::build::MAX_RK4_STEPS;
use crate::controllers::AnyController3d;
use crate::error::ScenarioError;
use crate::metrics::{ActuatorSample, MetricSample, Metrics3dAccumulator, MetricsAccumulator};
use crate::ocean::{Current, CurrentParams, WaveField, WaveLoads3d};
use crate::paths::AnyPath3;
use crate::plant::SixDofFailure;
use crate::plant::{SixDofOcean, SixDofPlant, SixDofPlantState, SixDofSea};
use crate::recorder::Sink;
use crate::run::{Failure, FailureKind, FreeSurface, RunError, RunOutcome};
use crate::scenario::{DisturbanceKind, Scenario};
use crate::vehicles::remus100_6dof::Remus100SixDofVehicle;
use auvpf_core::controller3d::{CommonParams3d, Controller3d, Fins};
use auvpf_core::math::wrap_angle;
use auvpf_core::state3d::State3d;

/// Whether `s` is a 3-D scenario (its vehicle is the 6-DOF one).
pub fn is_3d(s: &Scenario) -> bool {
    s.vehicle.six_dof().is_some()
}

fn vehicle(s: &Scenario) -> Result<&Remus100SixDofVehicle, ScenarioError> {
    s.vehicle
        .six_dof()
        .ok_or_else(|| ScenarioError::invalid("vehicle.preset", "not a 3-D vehicle"))
}

/// The path in 3-D (a vertical-plane kind lies in y = 0, heading +x).
pub fn path(s: &Scenario) -> Result<AnyPath3, ScenarioError> {
    s.path.build3d()
}

/// The parameters every 3-D controller shares.
pub fn common_params(s: &Scenario) -> Result<CommonParams3d, ScenarioError> {
    let v = vehicle(s)?;
    let c = &s.controller;
    Ok(CommonParams3d {
        vehicle: *s.vehicle.model(),
        horizontal_model: v.horizontal_model(c.gains.u_d),
        limits: *s.vehicle.limits(),
        allocation: v.allocation()?,
        sample_time: s.sample_time,
        gains: c.gains,
        horizontal: c.horizontal.unwrap_or_default(),
        guidance: c.guidance,
    })
}

/// The 3-D controller of `s`'s kind over [`AnyPath3`].
pub fn controller(s: &Scenario) -> Result<AnyController3d<AnyPath3>, ScenarioError> {
    let c = &s.controller;
    if !c.kind.in_3d() {
        return Err(ScenarioError::invalid(
            "controller.kind",
            c.kind.missing_law(),
        ));
    }
    Ok(c.kind
        .build3d(common_params(s)?, c, path(s)?, s.initial.omega)?)
}

/// Gives `controller` (built by [`controller`] from a scenario of the same kind, path
/// and sample time) the controller parameters of `s` from its next sample on, its state
/// carried over (an FMU's tunable parameters; `crate::build::retune` in the vertical
/// plane). A refused value changes nothing.
pub fn retune(
    controller: &mut AnyController3d<AnyPath3>,
    s: &Scenario,
) -> Result<(), ScenarioError> {
    Ok(controller.retune(common_params(s)?, &s.controller)?)
}

/// The true 6-DOF plant.
pub fn plant(s: &Scenario) -> Result<SixDofPlant, ScenarioError> {
    vehicle(s)?.six_dof_plant(&s.plant.scale, s.sample_time, s.rk4_substeps)
}

/// The initial state: `initial.*` (the 3-D keys y, phi, psi, v, p, r, delta_r default 0).
pub fn initial_state(s: &Scenario) -> SixDofPlantState {
    let i = &s.initial;
    let o = |v: Option<f64>| v.unwrap_or(0.0);
    SixDofPlantState {
        vehicle: State3d {
            x: i.x,
            y: o(i.y),
            z: i.z,
            phi: o(i.phi),
            theta: i.theta,
            psi: o(i.psi),
            u: i.u,
            v: o(i.v),
            w: i.w,
            p: o(i.p),
            q: i.q,
            r: o(i.r),
        },
        fins: Fins {
            n: o(i.n),
            delta_s: o(i.delta),
            delta_r: o(i.delta_r),
        },
    }
}

/// The current's phases: `[ocean.current]` from t = 0, then each row of
/// `ocean.current_schedule` (t s, speed m/s, direction rad) from its time on.
pub fn currents(s: &Scenario) -> Result<Vec<(f64, Current)>, ScenarioError> {
    let base = s.ocean.current;
    let mut out = vec![(0.0, Current::new(&base, s.sample_time)?)];
    let mut last = 0.0;
    for (i, row) in s.ocean.current_schedule.iter().enumerate() {
        let key = format!("ocean.current_schedule[{i}]");
        let [t, speed, direction] = *row;
        if t <= last {
            return Err(ScenarioError::invalid(
                key,
                format!("times must increase and be > 0 (got t = {t} s after {last} s)"),
            ));
        }
        if speed < 0.0 {
            return Err(ScenarioError::invalid(
                key,
                format!("the speed must be >= 0 (got {speed} m/s)"),
            ));
        }
        let p = CurrentParams {
            speed,
            direction,
            max: base.max.max(speed),
            ..base
        };
        out.push((t, Current::new(&p, s.sample_time)?));
        last = t;
    }
    Ok(out)
}

/// The sea of a 3-D run: the current's phases and the waves of `[ocean.waves]` on the
/// vehicle's hull (SPEC §14; the same seeded components as a vertical-plane run's).
pub fn ocean(s: &Scenario) -> Result<SixDofOcean, ScenarioError> {
    s.vehicle.geometry().validate()?;
    let waves = WaveField::new(&s.ocean.waves, s.vehicle.geometry(), s.sample_time)?;
    Ok(SixDofOcean::new(currents(s)?, waves))
}

/// The trajectory columns of the sea of a 3-D run, in order: the current, the wave
/// loads, the orbital velocity and the pressure head, each group when it is on.
fn sea_columns(o: &SixDofOcean) -> Vec<&'static str> {
    let mut names = Vec::new();
    if o.current_on() {
        names.extend(["V_cx", "V_cy", "V_cz"]);
    }
    if o.waves_on() {
        names.extend(WaveLoads3d::COLUMNS);
        if o.orbital_on() {
            names.extend(["V_wx", "V_wy", "V_wz"]);
        }
        names.push("eta_p");
    }
    names
}

/// The values of [`sea_columns`] for one sample's sea.
fn sea_values(o: &SixDofOcean, sea: &SixDofSea, row: &mut Vec<f64>) {
    if let Some(c) = sea.current {
        row.extend(c);
    }
    if o.waves_on() {
        row.extend(sea.loads.unwrap_or_default().values());
        if let Some(k) = &sea.orbital {
            row.extend(k.velocity);
        }
        row.push(sea.pressure_head);
    }
}

/// Whether every sensor channel of `s` is ideal, not counting the pressure depth cell
/// that waves add (checked on its own by [`check`]).
fn ideal_channels(s: &Scenario) -> Result<bool, ScenarioError> {
    Ok(crate::sensors::Sensors::new(&s.sensors, s.sample_time)?.is_ideal())
}

/// Validates a 3-D scenario by building it; returns its warnings.
pub(crate) fn check(s: &Scenario) -> Result<Vec<String>, ScenarioError> {
    crate::build::all_finite(
        "",
        &toml::Value::try_from(s).map_err(|e| ScenarioError::invalid("", e.to_string()))?,
    )?;
    crate::build::check_name(&s.name)?;
    let refuse = |key: &str, what: &str| {
        Err(ScenarioError::invalid(
            key,
            format!("{what} is not extended to 3-D yet (SPEC §17); remove it for remus100-6dof"),
        ))
    };
    if !ideal_channels(s)? {
        return refuse("sensors", "a sensor model other than ideal");
    }
    if crate::build::sensors(s)?.reads_pressure() {
        // The cell would read z + η_p/(ρg) (SPEC §14's default in waves); the 3-D loop
        // gives its controller the true state and scores the controller's own errors,
        // so it cannot tell the measured depth from the true one yet. The head at the
        // vehicle is there for the 3-D sensors: SixDofOcean::pressure_head, column eta_p.
        return Err(ScenarioError::invalid(
            "sensors.z.kind",
            "the pressure depth cell in waves is not extended to 3-D yet (SPEC §17): set \
             sensors.z.kind = \"ideal\" for remus100-6dof at sea (the head is recorded \
             as eta_p)",
        ));
    }
    if s.navigation.kind != crate::navigation::NavigationKind::None {
        return refuse("navigation", "the navigation estimator");
    }
    if s.supervisor.is_some() {
        return refuse("supervisor", "the supervisor");
    }
    if !s.faults.is_empty() {
        return refuse("faults", "fault injection");
    }
    if s.ocean.surface == crate::ocean::SurfaceMode::Float {
        return refuse(
            "ocean.surface",
            "a floating hull (the emerged volume's lost buoyancy)",
        );
    }
    if s.disturbance.kind != DisturbanceKind::None {
        return refuse("disturbance.kind", "a vertical-plane disturbance");
    }
    let samples = (s.duration / s.sample_time).round() + 1.0;
    if samples * f64::from(s.rk4_substeps.max(1)) > MAX_RK4_STEPS {
        return Err(ScenarioError::invalid(
            "duration",
            format!("{samples:e} samples exceed the limit of {MAX_RK4_STEPS:e}"),
        ));
    }
    controller(s)?;
    plant(s)?;
    ocean(s)?;
    let mut warnings = Vec::new();
    if s.steady_after >= s.duration {
        warnings.push(format!(
            "steady_after = {} >= duration = {}: steady-state metrics will be empty",
            s.steady_after, s.duration
        ));
    }
    Ok(warnings)
}

/// The most signals a 3-D controller reports (frame and law together).
const ROW: usize = 64;

/// Runs any validated scenario with its own controller: a 3-D one here, a
/// vertical-plane one with [`crate::run::simulate`].
pub fn simulate_scenario<S: Sink>(
    s: &Scenario,
    every: u64,
    sink: &mut S,
) -> Result<RunOutcome, RunError> {
    if is_3d(s) {
        simulate(s, every, sink)
    } else {
        crate::run::simulate(s, every, sink)
    }
}

/// Runs a validated 3-D scenario, recording every `every`-th sample.
pub fn simulate<S: Sink>(s: &Scenario, every: u64, sink: &mut S) -> Result<RunOutcome, RunError> {
    let mut ctrl = controller(s)?;
    let plant = plant(s)?;
    let mut ocean = ocean(s)?;
    let surface = FreeSurface::of(s);
    let dt = s.sample_time;
    let every = every.max(1);
    let mut names: Vec<&'static str> = vec!["t"];
    names.extend(State3d::NAMES);
    for list in ctrl.signal_list() {
        names.extend(list.iter().map(|sig| sig.name));
    }
    names.extend(Fins::NAMES);
    names.extend(Fins::COMMAND_NAMES);
    names.extend(sea_columns(&ocean));
    sink.begin(&names)?;
    let limits = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let mut metrics = MetricsAccumulator::new(dt, s.steady_after, limits, false);
    let mut three = Metrics3dAccumulator::new(dt, s.steady_after);
    let a = vehicle(s)?.actuators;
    let (n_max, delta_max, rudder_max) = (a.n_max, a.delta_max, a.rudder().delta_max);
    let mut state = initial_state(s);
    let n = s.steps();
    let mut failure = None;
    let mut samples = 0;
    let mut row: Vec<f64> = Vec::with_capacity(names.len());
    for k in 0..=n {
        let t = k as f64 * dt;
        if k == 0 {
            if let Some(f) = surface.broken(t, None, &state.vehicle.vertical()) {
                failure = Some(f);
                break;
            }
        }
        let sea = ocean.sample(k, t, &state.vehicle);
        let cmd = ctrl.step(&state.vehicle);
        let f = *ctrl.frame_signals();
        samples += 1;
        metrics.push(&MetricSample {
            t,
            z_e: f.z_e,
            x_e: f.x_e,
            v_e_los: wrap_angle(f.v_e - f.v_los),
            u_err: state.vehicle.u - s.controller.gains.u_d,
            cmd: (f.f_u_cmd, f.f_q_cmd),
            applied: (f.f_u, f.f_q),
            eso_error: None,
            past_step: None,
            actuators: Some(ActuatorSample {
                n_clipped: cmd.fins.n.abs() >= n_max,
                delta_clipped: cmd.fins.delta_s.abs() >= delta_max,
                delta: state.fins.delta_s,
            }),
        });
        three.push(
            t,
            f.y_e,
            f.z_e,
            wrap_angle(f.chi_e - f.chi_los),
            state.vehicle.phi,
            cmd.fins.delta_r.abs() >= rudder_max,
        );
        if k % every == 0 {
            row.clear();
            row.push(t);
            row.extend(state.vehicle.values());
            let mut values = [0.0; ROW];
            let mut i = 0;
            ctrl.visit_signals(&mut |_, v| {
                if i < ROW {
                    values[i] = v;
                }
                i += 1;
            });
            row.extend_from_slice(&values[..i.min(ROW)]);
            row.extend(state.fins.values());
            row.extend(cmd.fins.values());
            sea_values(&ocean, &sea, &mut row);
            sink.row(&row)?;
        }
        if k == n {
            break;
        }
        match plant.step_at_sea(k, &state, &cmd.fins, &sea) {
            Ok(step) => {
                let before = state.vehicle.vertical();
                let next = step.next;
                if let Some(f) = surface.broken(t + dt, Some(&before), &next.vehicle.vertical()) {
                    failure = Some(f);
                    break;
                }
                state = next;
            }
            Err(e) => {
                failure = Some(match e {
                    SixDofFailure::PitchLimit { t, .. } => Failure {
                        t,
                        variable: "theta".into(),
                        kind: FailureKind::PitchLimit,
                        state: None,
                        refusal: None,
                    },
                    SixDofFailure::NonFinite { t, ref variables } => Failure {
                        t,
                        variable: variables.clone(),
                        kind: FailureKind::Diverged,
                        state: None,
                        refusal: None,
                    },
                });
                break;
            }
        }
    }
    sink.finish()?;
    let mut m = metrics.finish();
    m.three_d = Some(three.finish());
    Ok(RunOutcome {
        scenario: s.name.clone(),
        controller: ctrl.name(),
        metrics: m,
        samples,
        failure,
        supervisor: None,
        faults: Vec::new(),
    })
}
