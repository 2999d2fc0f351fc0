//! Turns a validated [`Scenario`] into the objects that run: path, plant, controller.

use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::plant::{Plant, State};
use crate::rng::Rng;
use crate::scenario::{ControllerKind, DisturbanceKind, PathConfig, Scenario, WaypointsConfig};
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, Command, CommonParams, Controller, EsoNtdBackstepping,
    EsoNtdParams, EsoParams, FuzzySmc, FuzzySmcParams, Measurement, NtdParams, SmcParams,
    Telemetry,
};
use auvpf_core::path::{
    fit_waypoints, CubicSegment, LinePath, Path, PathPoint, SinePath, SplinePath, StepPath,
    TanhPath,
};
use auvpf_core::saturation::Limits;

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
    #[inline]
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
        PathConfig::Step(c) => AnyPath::Step(StepPath {
            z_before: c.z_before,
            z_after: c.z_after,
            omega_step: c.omega_step,
        }),
        PathConfig::Tanh(c) => AnyPath::Tanh(TanhPath {
            z0: c.z0,
            amplitude: c.amplitude,
            center: c.center,
            width: c.width,
        }),
        PathConfig::Sine(c) => AnyPath::Sine(SinePath {
            z0: c.z0,
            amplitude: c.amplitude,
            wavenumber: c.wavenumber,
        }),
        PathConfig::Line(c) => AnyPath::Line(LinePath {
            x0: c.x0,
            z0: c.z0,
            gamma: c.gamma,
        }),
        PathConfig::Waypoints(w) => AnyPath::Spline(spline_from(w)?),
    })
}

/// The true plant with its disturbance.
pub fn plant(s: &Scenario) -> Plant {
    let nominal = s.vehicle.params();
    let params = s.plant.scale.apply(&nominal);
    let disturbance = match s.disturbance.kind {
        DisturbanceKind::None => Disturbance::None,
        DisturbanceKind::Eq35 => Disturbance::Eq35 {
            nominal,
            plant: params,
        },
        DisturbanceKind::Case1 => Disturbance::Case1,
        DisturbanceKind::Case2 => Disturbance::Case2 {
            rng: Rng::seed(s.disturbance.seed),
        },
    };
    Plant::new(params, disturbance)
}

/// Initial plant state.
pub fn initial_state(s: &Scenario) -> State {
    let i = &s.initial;
    State {
        x: i.x,
        z: i.z,
        theta: i.theta,
        u: i.u,
        w: i.w,
        q: i.q,
    }
}

/// Parameters shared by all controllers.
pub fn common_params(s: &Scenario) -> CommonParams {
    let c = &s.controller;
    CommonParams {
        vehicle: s.vehicle.params(),
        limits: Limits {
            f_u: s.vehicle.limits.F_u,
            f_q: s.vehicle.limits.F_q,
        },
        sample_time: s.sample_time,
        u_d: c.u_d,
        delta: c.delta,
        k1: c.k1,
        k2: c.k2,
        k3: c.k3,
        k4: c.k4,
    }
}

/// Controller 1's parameters.
pub fn eso_ntd_params(s: &Scenario) -> EsoNtdParams {
    let e = &s.controller.eso;
    EsoNtdParams {
        common: common_params(s),
        eso: EsoParams {
            omega1: e.omega1,
            omega2: e.omega2,
            omega3: e.omega3,
            omega4: e.omega4,
        },
        ntd: NtdParams {
            r: s.controller.ntd.r,
            h: s.controller.ntd.h,
        },
    }
}

/// Controller 3's parameters.
pub fn fuzzy_smc_params(s: &Scenario) -> FuzzySmcParams {
    let m = &s.controller.smc;
    FuzzySmcParams {
        common: common_params(s),
        smc: SmcParams {
            eta_u: m.eta_u,
            eta_q: m.eta_q,
            phi_u: m.phi_u,
            phi_q: m.phi_q,
            phi_dot_u: m.phi_dot_u,
            phi_dot_q: m.phi_dot_q,
            lambda: m.lambda,
        },
    }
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
}

macro_rules! each {
    ($self:expr, $c:ident => $e:expr) => {
        match $self {
            AnyController::EsoNtd($c) => $e,
            AnyController::Backstepping($c) => $e,
            AnyController::FuzzySmc($c) => $e,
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
}

/// The scenario's controller.
pub fn controller(s: &Scenario) -> Result<AnyController, ScenarioError> {
    let path = path(s)?;
    let omega0 = s.initial.omega;
    let core_err = |e: auvpf_core::ParamError| {
        ScenarioError::invalid(format!("controller ({})", e.name), e.to_string())
    };
    match s.controller.kind {
        ControllerKind::EsoNtdBackstepping => {
            EsoNtdBackstepping::new(eso_ntd_params(s), path, omega0).map(AnyController::EsoNtd)
        }
        ControllerKind::Backstepping => Backstepping::new(
            BacksteppingParams {
                common: common_params(s),
            },
            path,
            omega0,
        )
        .map(AnyController::Backstepping),
        ControllerKind::FuzzySmc => {
            FuzzySmc::new(fuzzy_smc_params(s), path, omega0).map(AnyController::FuzzySmc)
        }
    }
    .map_err(core_err)
}
