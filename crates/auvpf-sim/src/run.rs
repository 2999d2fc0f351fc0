//! The closed loop: sample, control, record, integrate (SPEC §5).

use crate::build;
use crate::error::ScenarioError;
use crate::metrics::{ActuatorSample, MetricSample, Metrics, MetricsAccumulator};
use crate::plant::{Actuators, Forces, PlantState, SeaSample, State, TrueUncertainty};
use crate::recorder::Sink;
use crate::scenario::{PathConfig, Scenario};
use auvpf_core::controller::{Command, Measurement};
use auvpf_core::controller::{Controller, ObserverTelemetry, Telemetry};
use auvpf_core::frenet::FrenetErrors;
use auvpf_core::math::wrap_angle;
use auvpf_core::model::attack_angle;
use auvpf_core::path::Path;
use serde::Serialize;

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// Time at which the bad value appeared, s.
    pub t: f64,
    /// Which variables (`w`, `F_q_cmd`, …), comma-separated.
    pub variable: String,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "simulation diverged: {} became non-finite at t = {} s",
            self.variable, self.t
        )
    }
}

/// Result of one run.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Scenario name.
    pub scenario: String,
    /// Controller machine name.
    pub controller: &'static str,
    /// Metrics over all samples simulated.
    pub metrics: Metrics,
    /// Samples simulated.
    pub samples: u64,
    /// Set when the state became non-finite.
    pub failure: Option<Failure>,
}

impl RunOutcome {
    /// `"ok"` or `"failed"`.
    pub fn status(&self) -> &'static str {
        if self.failure.is_some() {
            "failed"
        } else {
            "ok"
        }
    }
}

/// Errors while running: a scenario that cannot be built or a sink that failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Bad scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The recorder failed.
    #[error("writing samples: {0}")]
    Io(#[from] std::io::Error),
}

/// Which column groups a run's `trajectory.csv` has beyond SPEC §8's own (each only when
/// it applies, so the paper's scenarios keep exactly SPEC §8's columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// The ESO and NTD columns (Controller 1).
    pub observer: bool,
    /// The guidance law's state column (`z_int`, `alpha_hat`).
    pub guidance_state: Option<&'static str>,
    /// `n`, `delta`, `n_cmd`, `delta_cmd` (a vehicle with actuators).
    pub actuators: bool,
    /// `F_u_act`, `F_q_act` (force-level actuators on).
    pub force_lags: bool,
    /// `V_cx`, `V_cz` (a current).
    pub current: bool,
    /// `X_wave`, `Z_wave`, `M_wave` (waves).
    pub waves: bool,
    /// `x_meas` … `q_meas` (sensors other than ideal).
    pub sensors: bool,
    /// The estimator's columns (`x_nav` …, navigation on).
    pub navigation: bool,
}

/// What the controller saw: the measured state, trajectory column names.
pub const MEASURED_COLUMNS: [&str; 6] = [
    "x_meas",
    "z_meas",
    "theta_meas",
    "u_meas",
    "w_meas",
    "q_meas",
];

impl Layout {
    /// Column names in order (SPEC §8 first).
    pub fn columns(&self) -> Vec<&'static str> {
        let mut c = vec!["t"];
        c.extend(State::NAMES);
        c.extend(Telemetry::COLUMNS);
        c.extend(self.guidance_state);
        if self.observer {
            c.extend(ObserverTelemetry::COLUMNS);
        }
        c.extend(TrueUncertainty::COLUMNS);
        if self.actuators {
            c.extend(Actuators::COLUMNS);
            c.extend(Actuators::COMMAND_COLUMNS);
        }
        if self.force_lags {
            c.extend(Forces::COLUMNS);
        }
        if self.current {
            c.extend(SeaSample::CURRENT_COLUMNS);
        }
        if self.waves {
            c.extend(SeaSample::WAVE_COLUMNS);
        }
        if self.sensors {
            c.extend(MEASURED_COLUMNS);
        }
        if self.navigation {
            c.extend(crate::navigation::COLUMNS);
        }
        c
    }
}

/// Runs a validated scenario with its own controller, recording every `every`-th sample.
pub fn simulate<S: Sink>(s: &Scenario, every: u64, sink: &mut S) -> Result<RunOutcome, RunError> {
    let mut ctrl = build::controller(s)?;
    simulate_with(s, &mut ctrl, every, sink)
}

/// Runs a validated scenario with a given controller (any [`Controller`], e.g. your own).
pub fn simulate_with<C: Controller, S: Sink>(
    s: &Scenario,
    ctrl: &mut C,
    every: u64,
    sink: &mut S,
) -> Result<RunOutcome, RunError> {
    let every = every.max(1);
    let mut plant = build::plant(s)?;
    let mut sensors = build::sensors(s)?;
    let mut navigation = build::navigation(s, &sensors)?;
    let path = build::path(s)?;
    let nominal = s.vehicle.model().dynamics();
    let mut state = build::initial_state(s);
    let (dt, n) = (s.sample_time, s.steps());
    let (current, waves) = plant.sea_parts();
    let layout = Layout {
        observer: ctrl.has_observer(),
        guidance_state: ctrl.guidance_state_name(),
        actuators: plant.has_actuators(),
        force_lags: plant.has_force_lags(),
        current,
        waves,
        sensors: !sensors.is_ideal(),
        navigation: navigation.is_on(),
    };
    sink.begin(&layout.columns())?;
    let limits = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let mut metrics = MetricsAccumulator::new(dt, s.steady_after, limits, layout.observer);
    let step_at = match &s.path {
        PathConfig::Step(c) => Some(c.omega_step),
        _ => None,
    };
    let fins = s.vehicle.actuators().copied();
    let mut row = [0.0; ROW];
    let mut failure = None;
    let mut samples = 0;
    for k in 0..=n {
        let t = k as f64 * dt;
        let reading;
        let measured = if layout.sensors {
            reading = sensors.measure(k, &state.vehicle);
            &reading
        } else {
            &state.vehicle
        };
        let seen = navigation.see(k, &state.vehicle, measured, &sensors);
        let cmd = ctrl.step(&seen);
        navigation.applied(&cmd, measured);
        let tel = ctrl.telemetry();
        // Metrics and the error columns are the truth: with real sensors the controller's
        // own errors (from its measurements) are not; measure the true state against the
        // controller's virtual target.
        let truth = if layout.sensors || layout.navigation {
            true_errors(&state.vehicle, &path, tel.omega)
        } else {
            FrenetErrors {
                x_e: tel.x_e,
                z_e: tel.z_e,
                v_e: tel.v_e,
            }
        };
        let step = plant.step(k, &state, &cmd, &nominal);
        let d = step.uncertainty;
        samples += 1;
        metrics.push(&MetricSample {
            t,
            z_e: truth.z_e,
            x_e: truth.x_e,
            v_e_los: wrap_angle(truth.v_e - tel.v_los),
            u_err: state.vehicle.u - s.controller.gains.u_d,
            cmd: (tel.f_u_cmd, tel.f_q_cmd),
            applied: (cmd.f_u, cmd.f_q),
            eso_error: tel.observer.map(|o| {
                [
                    d.d_u - o.d_u_hat,
                    d.d_w - o.d_w_hat,
                    d.d_q - o.d_q_hat,
                    d.d_v - o.d_v_hat,
                ]
            }),
            past_step: step_at.map(|w| tel.omega > w),
            actuators: fins.and_then(|limits| {
                let (c, a) = (cmd.actuators?, state.fins()?);
                Some(ActuatorSample {
                    n_clipped: c.n.abs() >= limits.n_max,
                    delta_clipped: c.delta.abs() >= limits.delta_max,
                    delta: a.delta,
                })
            }),
        });
        let bad_command = [("F_u_cmd", tel.f_u_cmd), ("F_q_cmd", tel.f_q_cmd)]
            .into_iter()
            .find(|(_, v)| !v.is_finite());
        if k % every == 0 || bad_command.is_some() {
            let r = Row {
                t,
                state: &state,
                telemetry: tel,
                errors: &truth,
                uncertainty: &d,
                command: &cmd,
                sea: plant.sea_sample(),
                measured,
                navigation: navigation.row(),
            };
            let len = r.fill(&layout, &mut row);
            sink.row(&row[..len])?;
        }
        if let Some((variable, _)) = bad_command {
            failure = Some(Failure {
                t,
                variable: variable.to_string(),
            });
            break;
        }
        if k == n {
            break;
        }
        if let Some(variable) = step.next.non_finite() {
            failure = Some(Failure {
                t: t + dt,
                variable,
            });
            break;
        }
        state = step.next;
    }
    sink.finish()?;
    let mut metrics = metrics.finish();
    metrics.navigation = navigation.finish();
    Ok(RunOutcome {
        scenario: s.name.clone(),
        controller: ctrl.name(),
        metrics,
        samples,
        failure,
    })
}

/// The most values a row can hold (every column group on).
const ROW: usize = 96;

/// The Serret–Frenet errors of the true state `v` against the virtual target at `omega`.
fn true_errors<P: Path>(v: &State, path: &P, omega: f64) -> FrenetErrors {
    let g = path.geometry(omega);
    FrenetErrors::new(v.x, v.z, v.theta - attack_angle(v.u, v.w), &g)
}

/// Everything one recorded row is made of.
struct Row<'a> {
    t: f64,
    state: &'a PlantState,
    telemetry: &'a Telemetry,
    /// The true errors (the telemetry's own when the sensors are ideal).
    errors: &'a FrenetErrors,
    uncertainty: &'a TrueUncertainty,
    command: &'a Command,
    sea: &'a SeaSample,
    measured: &'a Measurement,
    navigation: Option<[f64; 24]>,
}

impl Row<'_> {
    /// Writes the row in the order of [`Layout::columns`]; returns its length.
    fn fill(&self, layout: &Layout, row: &mut [f64; ROW]) -> usize {
        let mut len = 0;
        let mut put = |vals: &[f64]| {
            row[len..len + vals.len()].copy_from_slice(vals);
            len += vals.len();
        };
        let tel = self.telemetry;
        put(&[self.t]);
        put(&self.state.vehicle.values());
        let mut telemetry = tel.values();
        // x_e, z_e, v_e (Telemetry::COLUMNS[2..5]) are the true errors.
        telemetry[2..5].copy_from_slice(&[self.errors.x_e, self.errors.z_e, self.errors.v_e]);
        put(&telemetry);
        if layout.guidance_state.is_some() {
            put(&[tel.guidance_state.unwrap_or(f64::NAN)]);
        }
        if let Some(o) = &tel.observer {
            put(&o.values());
        }
        put(&self.uncertainty.values());
        if let Some(a) = &self.state.fins() {
            put(&a.values());
            let c = self.command.actuators.unwrap_or_default();
            put(&[c.n, c.delta]);
        }
        if layout.force_lags {
            put(&self.state.forces().unwrap_or_default().values());
        }
        if layout.current {
            let c = self.sea.current.unwrap_or_default();
            put(&[c.vx, c.vz]);
        }
        if layout.waves {
            let w = self.sea.waves.unwrap_or_default();
            put(&[w.x, w.z, w.m]);
        }
        if layout.sensors {
            put(&self.measured.values());
        }
        if let Some(v) = &self.navigation {
            put(v);
        }
        len
    }
}
