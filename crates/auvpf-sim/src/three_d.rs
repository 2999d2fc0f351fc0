//! 3-D scenarios (SPEC §17): a scenario on `vehicle.preset = "remus100-6dof"` is built
//! and run here, through the same registries as a vertical-plane one (the controller
//! kind's 3-D law from `controllers!`, the path from `paths!`, the vehicle from
//! `vehicles!`), on the 6-DOF plant ([`SixDofPlant`]).
//!
//! What a 3-D run has: the 12-state measurement (ideal, or `[sensors]` below), the current of `[ocean.current]`
//! in its horizontal `direction` (SPEC §14) and a `ocean.current_schedule` of (t, speed,
//! direction) rows, the waves of `[ocean.waves]` on the 6-DOF plant (SPEC §14: their
//! loads, orbital motion and pressure head, [`SixDofOcean`]), the free surface (SPEC §14)
//! and the |θ| > 80° refusal (SPEC §17). The paper's `[disturbance]` (SPEC §7: `case1`,
//! `case2`; [`disturbance`]) acts on the surge, heave and pitch of the 6-DOF plant as on
//! §10's REMUS (it has no sway, roll or yaw component; `eq35` is refused as on REMUS,
//! naming the key), and `ocean.surface = "float"` floats the 6-DOF hull ([`plant`],
//! [`SixDofPlant::floating`]: the emerged spheroid's lost buoyancy).
//!
//! Navigation (SPEC §15 in 3-D, [`InTheLoop3d`]): with `[navigation] kind = "ekf"` the
//! controller and the supervisor get the 3-D navigator's estimate instead of the
//! readings, the supervisor's channel ages include the navigator's staleness, and the
//! trajectory ends with the navigator's columns (`x_nav` … `r_nav`, `P_*`, `nis_*`,
//! `rejected_*`); `summary.json` gets the `navigation` section (the lateral channels in
//! its `lateral`).
//!
//! Sensors (SPEC §11 on twelve channels, [`Sensors3d`]): `[sensors]` models x y z φ θ ψ u
//! v w p q r (DVL: u v w; AHRS: φ θ ψ p q r; depth cell: z, in waves a pressure cell
//! reading z plus the waves' head by default; position fix: x y); the controller reads
//! the held, delayed, noisy measurement, the `*_meas` columns record it, and the error
//! columns and metrics are then the truth's against the controller's virtual target.
//!
//! Supervision and faults (SPEC §16 in 3-D, [`Supervision3d`]): `[supervisor]` judges the
//! vertical-plane part of the measurement and command as in the vertical plane, with the
//! rudder in its command sanity check; degraded holds the last safe depth and heading
//! ([`Controller3d::hold`]), abort is the emergency ascent of `[supervisor.abort]` with
//! the rudder centred. `[[faults]]`'s actuator kinds act on the commanded propeller and
//! fins after the supervisor (`fin_jam`/`fin_loss` on `actuator = "stern_plane"` or
//! `"rudder"`, `thrust_loss`), `current_step` adds its step along its `direction`.
//!
//! `trajectory.csv` columns: `t`, the 12 states (x y z phi theta psi u v w p q r: m, rad,
//! m/s, rad/s), the frame's signals (x_F y_F z_F x_e y_e z_e v_e v_los chi_e chi_los
//! F_u_cmd F_q_cmd F_r_cmd F_u F_q F_r omega), the law's, the actuators `n delta delta_r`
//! (rad/s, rad) and their commands `n_cmd delta_cmd delta_r_cmd`, with a current
//! `V_cx V_cy V_cz` (m/s, earth frame), and with waves their Froude–Krylov loads
//! `X_wave Y_wave Z_wave K_wave M_wave N_wave` (N, N·m, earth axes), with
//! `ocean.waves.kinematics` the orbital velocity `V_wx V_wy V_wz` (m/s, earth frame), and
//! the pressure head `eta_p` (m, what a pressure depth cell adds to z); then with sensors
//! the `*_meas` columns, with faults `fault_sensors fault_actuators` and with a supervisor
//! `mode mode_reason mode_t stale_age saturated_for` (as the vertical plane's).

use crate::build::MAX_RK4_STEPS;
use crate::controllers::AnyController3d;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::faults::Faults;
use crate::metrics::{ActuatorSample, MetricSample, Metrics3dAccumulator, MetricsAccumulator};
use crate::navigation3d::InTheLoop3d;
use crate::ocean::{Current, CurrentParams, WaveField, WaveLoads3d};
use crate::paths::AnyPath3;
use crate::plant::SixDofFailure;
use crate::plant::{SixDofOcean, SixDofPlant, SixDofPlantState, SixDofSea};
use crate::recorder::Sink;
use crate::rng::Rng;
use crate::run::{Failure, FailureKind, FreeSurface, RunError, RunOutcome, Watch};
use crate::scenario::{DisturbanceKind, Scenario};
use crate::sensors::Sensors3d;
use crate::vehicles::remus100_6dof::Remus100SixDofVehicle;
use auvpf_core::controller::{ActuatorCommand, Command};
use auvpf_core::controller3d::{
    Command3d, CommonParams3d, Controller3d, Fins, FrameSignals, Measurement3d,
};
use auvpf_core::frenet3::PathFrame;
use auvpf_core::math::wrap_angle;
use auvpf_core::path3::Path3;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_core::signal::Signals;
use auvpf_core::state3d::State3d;
use auvpf_core::supervisor::{
    CommandLimits, Decision, Inputs, Inputs3d, Lateral, Mode, Rudder, Supervisor, SupervisorSignals,
};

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

/// The true 6-DOF plant; with `ocean.surface = "float"` its hull (`vehicle.geometry`'s
/// spheroid) floats ([`SixDofPlant::floating`]).
pub fn plant(s: &Scenario) -> Result<SixDofPlant, ScenarioError> {
    let plant = vehicle(s)?.six_dof_plant(&s.plant.scale, s.sample_time, s.rk4_substeps)?;
    Ok(floating(s, plant))
}

/// `plant` with the floating hull of `ocean.surface = "float"` (SPEC §14): the semi-axes
/// of the scenario's hull spheroid (`vehicle.geometry`, L/2 and D/2).
fn floating(s: &Scenario, plant: SixDofPlant) -> SixDofPlant {
    if s.ocean.surface == crate::ocean::SurfaceMode::Float {
        plant.floating(s.vehicle.geometry().semi_axes())
    } else {
        plant
    }
}

/// The paper's disturbance of a 3-D scenario (SPEC §7 as on §10's REMUS: `case1`, and
/// `case2` seeded by `disturbance.seed`), acting on the surge, heave and pitch of the
/// 6-DOF plant ([`SixDofPlant::step_disturbed`]); `eq35` is refused by key (its forces
/// are the paper vehicle's masses).
pub fn disturbance(s: &Scenario) -> Result<Disturbance, ScenarioError> {
    Ok(match s.disturbance.kind {
        DisturbanceKind::None => Disturbance::None,
        DisturbanceKind::Eq35 => {
            return Err(ScenarioError::invalid(
                "disturbance.kind",
                format!(
                    "eq35 is defined by the paper vehicle's masses; on {} use none, case1 or case2",
                    s.vehicle.preset()
                ),
            ))
        }
        DisturbanceKind::Case1 => Disturbance::Case1,
        DisturbanceKind::Case2 => Disturbance::Case2 {
            rng: Rng::seed(s.disturbance.seed),
        },
    })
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

/// The sensors of a 3-D scenario (SPEC §11 on SPEC §17's twelve channels): `None` when
/// every channel is ideal (the controller then reads the true state itself).
pub fn sensors(s: &Scenario) -> Result<Option<Sensors3d>, ScenarioError> {
    let sensors = Sensors3d::new(&s.sensors, s.sample_time)?.in_waves(!s.ocean.waves.is_calm());
    Ok((!sensors.is_ideal()).then_some(sensors))
}

/// What the controller saw, trajectory columns (`x_meas` … `r_meas`, [`crate::sensors::CHANNELS_6DOF`]
/// order).
pub const MEASURED_COLUMNS_3D: [&str; 12] = [
    "x_meas",
    "y_meas",
    "z_meas",
    "phi_meas",
    "theta_meas",
    "psi_meas",
    "u_meas",
    "v_meas",
    "w_meas",
    "p_meas",
    "q_meas",
    "r_meas",
];

/// Where the frame's x_e, y_e, z_e sit among the recorded controller signals.
fn error_positions() -> [usize; 3] {
    ["x_e", "y_e", "z_e"].map(|n| {
        FrameSignals::SIGNALS
            .iter()
            .position(|s| s.name == n)
            .expect("the frame reports x_e, y_e, z_e")
    })
}

/// The true errors (x_e, y_e, z_e) of the vehicle at `state` against `path`'s virtual
/// target at `omega` (what metrics and columns record when the controller reads sensors):
/// in `frame`, the controller's frame of that target when it reports one (the path
/// evaluated once per sample, issue 31), else in the frame of `path` evaluated here.
#[inline(always)]
fn true_errors(
    path: &AnyPath3,
    omega: f64,
    state: &State3d,
    frame: Option<&PathFrame>,
) -> [f64; 3] {
    let p = [state.x, state.y, state.z];
    let e = match frame {
        Some(f) => {
            // The controller must follow the scenario's path: its frame is then this one
            // bit for bit (a debug build checks it; a release build skips the evaluation).
            debug_assert!(
                same_target(f, &PathFrame::new(&path.geometry(omega))),
                "the controller's path is not the scenario's"
            );
            f.errors(p)
        }
        None => PathFrame::new(&path.geometry(omega)).errors(p),
    };
    [e.x_e, e.y_e, e.z_e]
}

/// Whether two frames are the same bits (NaN included): their geometries are, and a
/// frame's sines and cosines are made from its angles alone.
fn same_target(a: &PathFrame, b: &PathFrame) -> bool {
    let bits = |f: &PathFrame| {
        let g = &f.geometry;
        [g.p_f[0], g.p_f[1], g.p_f[2], g.pi_h, g.pi_v].map(f64::to_bits)
    };
    bits(a) == bits(b)
}

/// The 3-D navigator of `s` between `sensors` (`None`: ideal) and the controller:
/// `[navigation]` (off with `kind = "none"`).
pub fn navigation(s: &Scenario, sensors: Option<&Sensors3d>) -> Result<InTheLoop3d, ScenarioError> {
    InTheLoop3d::new(
        &s.navigation,
        s.sample_time,
        &Remus100SixDof::PRESTERO,
        &crate::navigation3d::channels(sensors),
    )
}

/// The readings new at sample `k` for the navigator: each channel's arrival
/// ([`Sensors3d::arrivals`]; every channel every sample without sensors), but none where
/// a sensor fault made the channel's age (`ages`) exceed the sensor's own (`raw_ages`):
/// a silenced channel delivers nothing new.
fn new_readings(
    sensors: Option<&Sensors3d>,
    k: u64,
    raw_ages: &[f64; 12],
    ages: &[f64; 12],
) -> [Option<u64>; 12] {
    let arrivals = sensors.map_or([Some(k); 12], |se| se.arrivals(k));
    core::array::from_fn(|i| arrivals[i].filter(|_| ages[i] <= raw_ages[i]))
}

/// The armed `[[faults]]` of a 3-D scenario (SPEC §16): every kind, the sensor kinds on
/// any of the twelve channels.
pub fn faults(s: &Scenario) -> Result<Option<Faults>, ScenarioError> {
    Faults::new(&s.faults, s.sample_time)
}

/// `[supervisor]` in 3-D (SPEC §16, §17): the core [`Supervisor`] on the vertical-plane
/// part of the measurement and command, the rudder in its command sanity check, and what
/// it did for `summary.json` (as the vertical loop's).
pub struct Supervision3d {
    sup: Supervisor,
    limits: CommandLimits,
    /// |δ_r| bound, rad.
    rudder_max: f64,
    watch: Watch,
}

/// The limits a 3-D supervisor checks commands against (`[vehicle.limits]`, the
/// propeller's n_max rad/s and the stern plane's δ_max rad) and the rudder's |δ_r| bound,
/// rad: what [`Supervision3d`] and the front ends' 3-D supervisors judge with.
pub fn supervisor_limits(s: &Scenario) -> Result<(CommandLimits, f64), ScenarioError> {
    let a = vehicle(s)?.actuators;
    let l = s.vehicle.limits();
    let limits = CommandLimits {
        f_u: l.f_u,
        f_q: l.f_q,
        actuators: Some((a.n_max, a.delta_max)),
    };
    Ok((limits, a.rudder().delta_max))
}

/// One 3-D supervisor sample (SPEC §16 in 3-D) at t s: [`Supervisor::step_3d`] on the
/// measurement `m` (channel ages `ages`, s, in [`State3d`] order) and the controller's
/// command `cmd`, which it replaces by the decision's (degraded: thrust reduced; abort:
/// the emergency ascent, F_r 0 and the rudder centred). Returns the decision and the
/// hold the controller is to keep from the next sample ([`Controller3d::hold`]:
/// degraded, the depth m and heading rad measured now; a hold in force keeps its line).
/// `limits` and `rudder_max` (rad) as [`supervisor_limits`] gives them.
pub fn supervise(
    sup: &mut Supervisor,
    limits: &CommandLimits,
    rudder_max: f64,
    t: f64,
    m: &Measurement3d,
    ages: &[f64; 12],
    cmd: &mut Command3d,
) -> (Decision, Option<(f64, f64)>) {
    let vertical = m.vertical();
    let command = Command {
        f_u: cmd.f_u,
        f_q: cmd.f_q,
        actuators: Some(ActuatorCommand {
            n: cmd.fins.n,
            delta: cmd.fins.delta_s,
        }),
    };
    let rudder = Rudder {
        delta_r: cmd.fins.delta_r,
        f_r: cmd.f_r,
        delta_max: rudder_max,
    };
    let (d, delta_r) = sup.step_3d(
        &Inputs {
            t,
            measurement: &vertical,
            estimate: None,
            ages: &[ages[0], ages[2], ages[4], ages[6], ages[8], ages[10]],
            command: &command,
            limits,
        },
        &Inputs3d {
            rudder,
            ages: &[ages[1], ages[3], ages[5], ages[7], ages[9], ages[11]],
            lateral: Lateral {
                phi: m.phi,
                v: m.v,
                r: m.r,
            },
        },
    );
    let a = d.command.actuators.unwrap_or_default();
    *cmd = Command3d {
        f_u: d.command.f_u,
        f_q: d.command.f_q,
        f_r: if d.mode == Mode::Abort { 0.0 } else { cmd.f_r },
        fins: Fins {
            n: a.n,
            delta_s: a.delta,
            delta_r,
        },
    };
    let hold = d.depth_hold(m.z).map(|z| (z, m.psi));
    (d, hold)
}

impl Supervision3d {
    /// The supervision of `s`, if it has `[supervisor]`.
    pub fn of(s: &Scenario) -> Result<Option<Self>, ScenarioError> {
        let Some(sup) = crate::build::supervisor(s)? else {
            return Ok(None);
        };
        let (limits, rudder_max) = supervisor_limits(s)?;
        Ok(Some(Self {
            watch: Watch::new(*sup.params()),
            sup,
            limits,
            rudder_max,
        }))
    }

    /// One sample at t s: [`supervise`] on the measurement `m` (channel ages `ages`, s)
    /// and the controller's command `cmd` (replaced by the decision's), the decision
    /// recorded against the true state `truth`; returns the hold the controller is to
    /// keep from the next sample.
    pub fn step(
        &mut self,
        t: f64,
        m: &Measurement3d,
        ages: &[f64; 12],
        cmd: &mut Command3d,
        truth: &State3d,
    ) -> Option<(f64, f64)> {
        let (d, hold) = supervise(
            &mut self.sup,
            &self.limits,
            self.rudder_max,
            t,
            m,
            ages,
            cmd,
        );
        self.watch.record(t, &d, &truth.vertical());
        hold
    }

    /// The last decision's signals (the `mode` … columns).
    pub fn telemetry(&self) -> &SupervisorSignals {
        self.sup.telemetry()
    }

    /// The mode after the last sample.
    pub fn mode(&self) -> Mode {
        self.sup.mode()
    }

    /// The `supervisor` section of `summary.json`.
    pub fn finish(self) -> crate::run::SupervisorOutcome {
        self.watch.finish()
    }
}

/// Validates a 3-D scenario by building it; returns its warnings.
pub(crate) fn check(s: &Scenario) -> Result<Vec<String>, ScenarioError> {
    crate::build::all_finite(
        "",
        &toml::Value::try_from(s).map_err(|e| ScenarioError::invalid("", e.to_string()))?,
    )?;
    crate::build::check_name(&s.name)?;
    navigation(s, sensors(s)?.as_ref())?;
    faults(s)?;
    Supervision3d::of(s)?;
    disturbance(s)?;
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

/// Everything of a 3-D run but its controller and its record: the true plant with its
/// sea and the paper's disturbance, the sensors, the faults, the supervisor, the free
/// surface and the true state. [`simulate`] and [`crate::external3d`] both step a run
/// through it (sense, govern, advance), so a recorded run and its sample-at-a-time twin
/// are one loop and cannot drift apart.
pub(crate) struct World3d {
    plant: SixDofPlant,
    pub(crate) ocean: SixDofOcean,
    disturbance: Disturbance,
    pub(crate) faults: Option<Faults>,
    pub(crate) supervision: Option<Supervision3d>,
    sensors: Option<Sensors3d>,
    faulted_sensors: bool,
    /// The navigator between the readings and the controller (`[navigation]`).
    pub(crate) navigation: InTheLoop3d,
    /// The path the true errors are taken on when the controller reads sensors or the
    /// navigator's estimate (at its virtual target).
    pub(crate) truth_path: Option<AnyPath3>,
    surface: FreeSurface,
    /// The true state at the coming sample (the last finite one after a failure).
    pub(crate) state: SixDofPlantState,
}

/// What sample k of a [`World3d`] shows the controller: the sea at the vehicle, the
/// readings (`*_meas`) and each channel's age, s, and what the controller reads: the
/// readings, or the navigator's estimate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sensed3d {
    pub(crate) sea: SixDofSea,
    pub(crate) m: Measurement3d,
    pub(crate) ages: [f64; 12],
    pub(crate) seen: Measurement3d,
}

impl World3d {
    /// The world of the validated 3-D scenario `s` at sample 0.
    pub(crate) fn of(s: &Scenario) -> Result<Self, ScenarioError> {
        let mut ocean = ocean(s)?;
        let faults = faults(s)?;
        let sensors = sensors(s)?;
        let navigation = navigation(s, sensors.as_ref())?;
        let faulted_sensors = faults.as_ref().is_some_and(Faults::touches_sensors);
        let truth_path = (sensors.is_some() || faulted_sensors || navigation.is_on())
            .then(|| path(s))
            .transpose()?;
        if faults.as_ref().is_some_and(Faults::steps_current) {
            // A current step needs the current's columns even where `[ocean.current]` is off.
            ocean.record_current();
        }
        Ok(Self {
            plant: plant(s)?,
            ocean,
            disturbance: disturbance(s)?,
            faults,
            supervision: Supervision3d::of(s)?,
            sensors,
            faulted_sensors,
            navigation,
            truth_path,
            surface: FreeSurface::of(s),
            state: initial_state(s),
        })
    }

    /// Whether there are readings other than the truth (sensors, or faulted readings):
    /// the `*_meas` columns.
    pub(crate) fn measured(&self) -> bool {
        self.sensors.is_some() || self.faulted_sensors
    }

    /// The failure of a run that starts above the surface.
    pub(crate) fn broken_at_start(&self) -> Option<Failure> {
        self.surface
            .broken(0.0, None, &self.state.vehicle.vertical())
    }

    /// The sea at the vehicle at sample `k` (t = `t` s) with any current step, what the
    /// sensors and sensor faults make of the state, and the navigator's estimate from the
    /// readings new at `k`.
    #[inline]
    pub(crate) fn sense(&mut self, k: u64, t: f64) -> Sensed3d {
        let v = &self.state.vehicle;
        let mut sea = self.ocean.sample(k, t, v);
        // Only an active step adds (adding 0 would turn a −0 into +0).
        if let (Some(c), Some(d)) = (
            sea.current.as_mut(),
            self.faults.as_ref().and_then(|f| f.current_step_3d(t)),
        ) {
            for (c, d) in c.iter_mut().zip(d) {
                *c += d;
            }
        }
        let (mut m, mut ages) = match self.sensors.as_mut() {
            Some(se) => (se.measure_with_head(k, v, sea.pressure_head), se.ages(k)),
            None => (*v, [0.0; 12]),
        };
        let raw_ages = ages;
        if self.faulted_sensors {
            if let Some(f) = self.faults.as_mut() {
                f.sense_3d(t, &mut m, &mut ages);
            }
        }
        let seen = if self.navigation.is_on() {
            let new = new_readings(self.sensors.as_ref(), k, &raw_ages, &ages);
            self.navigation.see(k, v, &m, &new)
        } else {
            m
        };
        Sensed3d { sea, m, ages, seen }
    }

    /// The controller's command for `sensed` at t s, after the supervisor (which may
    /// tell `ctrl` to hold depth and heading; it judges the navigator's staleness too)
    /// and the actuator faults; the navigator then predicts with the actuators as they
    /// stand.
    #[inline]
    pub(crate) fn govern<C: Controller3d + ?Sized>(
        &mut self,
        t: f64,
        sensed: &Sensed3d,
        ctrl: &mut C,
    ) -> Command3d {
        let mut cmd = ctrl.step(&sensed.seen);
        if let Some(sv) = self.supervision.as_mut() {
            let judged_ages = self.navigation.ages(&sensed.ages);
            let hold = sv.step(t, &sensed.seen, &judged_ages, &mut cmd, &self.state.vehicle);
            ctrl.hold(hold);
        }
        if let Some(f) = self.faults.as_mut() {
            f.actuate_3d(t, &mut cmd.fins, &self.state.fins);
        }
        if self.navigation.is_on() {
            // The propeller and fins as they stand (their feedback), not the commands:
            // the actuators lag and rate-limit what the controller asks.
            self.navigation.applied(&self.state.fins, &sensed.m);
        }
        cmd
    }

    /// `frame` with the true errors when the controller reads sensors (what the columns
    /// and metrics record), as it is otherwise; `path_frame` is the controller's
    /// ([`Controller3d::path_frame`]), if it reports one.
    #[inline]
    pub(crate) fn recorded(
        &self,
        mut frame: FrameSignals,
        path_frame: Option<&PathFrame>,
    ) -> FrameSignals {
        if let Some(p) = self.truth_path.as_ref() {
            [frame.x_e, frame.y_e, frame.z_e] =
                true_errors(p, frame.omega, &self.state.vehicle, path_frame);
        }
        frame
    }

    /// Asks `ctrl` to keep its path frame when the true errors are measured apart (the
    /// controller reads sensors or an estimate); one that reports it follows the
    /// scenario's path.
    pub(crate) fn prepare<C: Controller3d + ?Sized>(&self, ctrl: &mut C) {
        if self.truth_path.is_some() {
            ctrl.keep_path_frame(true);
        }
    }

    /// Integrates sample `k` (t s, step `dt` s) under `cmd` and the sensed sea to the
    /// next sample; returns the run's failure if it ends here (surfaced, |θ| > 80°,
    /// non-finite), which leaves the state the last finite one.
    #[inline]
    pub(crate) fn advance(
        &mut self,
        k: u64,
        t: f64,
        dt: f64,
        cmd: &Command3d,
        sea: &SixDofSea,
    ) -> Option<Failure> {
        // The disturbance's noise is drawn once per plant step, as the vertical plant does.
        let noise = self.disturbance.draw_noise();
        let step = match self.plant.step_disturbed(
            k,
            &self.state,
            &cmd.fins,
            sea,
            &self.disturbance,
            &noise,
        ) {
            Ok(step) => step,
            Err(SixDofFailure::PitchLimit { t, .. }) => {
                return Some(Failure {
                    t,
                    variable: "theta".into(),
                    kind: FailureKind::PitchLimit,
                    state: None,
                    refusal: None,
                })
            }
            Err(SixDofFailure::NonFinite { t, variables }) => {
                return Some(Failure {
                    t,
                    variable: variables,
                    kind: FailureKind::Diverged,
                    state: None,
                    refusal: None,
                })
            }
        };
        let before = self.state.vehicle.vertical();
        let broken = self
            .surface
            .broken(t + dt, Some(&before), &step.next.vehicle.vertical());
        if broken.is_none() {
            self.state = step.next;
        }
        broken
    }
}

/// Runs a validated 3-D scenario, recording every `every`-th sample.
pub fn simulate<S: Sink>(s: &Scenario, every: u64, sink: &mut S) -> Result<RunOutcome, RunError> {
    simulate_with(s, &mut controller(s)?, every, sink)
}

/// [`simulate`] with `ctrl` stepping in place of the scenario's own controller (a
/// controller on the other side of a bus, `auvpf sim-serve`): the same loop, columns
/// from `ctrl`'s signal lists. When the true errors are measured apart (sensors or an
/// estimate), `ctrl` is asked to keep its path frame ([`Controller3d::keep_path_frame`]);
/// one that reports it must follow the scenario's path, as that frame is taken for the
/// scenario path's (a debug build checks it).
pub fn simulate_with<C: Controller3d + ?Sized, S: Sink>(
    s: &Scenario,
    ctrl: &mut C,
    every: u64,
    sink: &mut S,
) -> Result<RunOutcome, RunError> {
    let mut world = World3d::of(s)?;
    world.prepare(ctrl);
    let measured = world.measured();
    let nav_on = world.navigation.is_on();
    let truth_errors = world.truth_path.is_some();
    let at_errors = error_positions();
    let dt = s.sample_time;
    let every = every.max(1);
    let mut names: Vec<&'static str> = vec!["t"];
    names.extend(State3d::NAMES);
    for list in ctrl.signal_list() {
        names.extend(list.iter().map(|sig| sig.name));
    }
    names.extend(Fins::NAMES);
    names.extend(Fins::COMMAND_NAMES);
    names.extend(sea_columns(&world.ocean));
    if measured {
        names.extend(MEASURED_COLUMNS_3D);
    }
    if world.faults.is_some() {
        names.extend(crate::faults::COLUMNS);
    }
    if world.supervision.is_some() {
        names.extend(SupervisorSignals::SIGNALS.iter().map(|sig| sig.name));
    }
    if nav_on {
        names.extend(crate::navigation3d::columns());
    }
    sink.begin(&names)?;
    let limits = (s.vehicle.limits().f_u, s.vehicle.limits().f_q);
    let mut metrics = MetricsAccumulator::new(dt, s.steady_after, limits, false);
    let mut three = Metrics3dAccumulator::new(dt, s.steady_after);
    let a = vehicle(s)?.actuators;
    let (n_max, delta_max, rudder_max) = (a.n_max, a.delta_max, a.rudder().delta_max);
    let n = s.steps();
    let mut failure = world.broken_at_start();
    let mut samples = 0;
    let mut row: Vec<f64> = Vec::with_capacity(names.len());
    for k in 0..=n {
        if failure.is_some() {
            break;
        }
        let t = k as f64 * dt;
        let sensed = world.sense(k, t);
        let cmd = world.govern(t, &sensed, ctrl);
        let f = world.recorded(*ctrl.frame_signals(), ctrl.path_frame());
        let state = &world.state;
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
            if truth_errors {
                for (at, e) in at_errors.into_iter().zip([f.x_e, f.y_e, f.z_e]) {
                    values[at] = e;
                }
            }
            row.extend_from_slice(&values[..i.min(ROW)]);
            row.extend(state.fins.values());
            row.extend(cmd.fins.values());
            sea_values(&world.ocean, &sensed.sea, &mut row);
            if measured {
                row.extend(sensed.m.values());
            }
            if let Some(f) = world.faults.as_ref() {
                row.extend(f.state());
            }
            if let Some(sv) = world.supervision.as_ref() {
                let mut v = [0.0; 8];
                let n = sv.telemetry().write(&mut v);
                row.extend_from_slice(&v[..n]);
            }
            if let Some(nav) = world.navigation.row() {
                let mut v = [0.0; 48];
                let n = nav.write(&mut v);
                row.extend_from_slice(&v[..n]);
            }
            sink.row(&row)?;
        }
        if k == n {
            break;
        }
        failure = world.advance(k, t, dt, &cmd, &sensed.sea);
    }
    sink.finish()?;
    let mut m = metrics.finish();
    m.three_d = Some(three.finish());
    m.navigation = world.navigation.finish();
    Ok(RunOutcome {
        scenario: s.name.clone(),
        controller: ctrl.name(),
        metrics: m,
        samples,
        failure,
        supervisor: world.supervision.map(Supervision3d::finish),
        faults: s.faults.clone(),
    })
}
