//! The opaque controller handle and how it is built from the C structs.

use crate::error::{Failure, Field};
use crate::types::{
    AuvpfConfig, AuvpfControllerKind, AuvpfGuidanceKind, AuvpfPath, AuvpfPathKind,
    AuvpfVehicleKind, AuvpfWaypoint,
};
use auvpf_core::allocation::FinPropeller;
use auvpf_core::controller::{
    ActuatorCommand, Backstepping, BacksteppingParams, CommonParams, Controller,
    EsoNtdBackstepping, EsoNtdParams, FuzzySmc, FuzzySmcParams, PidDepth, PidDepthParams,
};
use auvpf_core::path::{
    fit_waypoints, CubicSegment, LinePath, Path, PathPoint, SinePath, SplinePath, StepPath,
    TanhPath,
};
use auvpf_core::remus100::Remus100;
use auvpf_core::{ParamError, Violation};
use std::ffi::CStr;

/// The most waypoints a path may have (as in the simulator).
pub const AUVPF_MAX_WAYPOINTS: usize = 100_000;

/// Any path the C API describes (enum dispatch: no virtual call per step).
#[derive(Debug, Clone)]
pub(crate) enum AnyPath {
    Step(StepPath),
    Tanh(TanhPath),
    Sine(SinePath),
    Line(LinePath),
    /// The fitted segments live on the heap: the one allocation besides the handle.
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

/// Refuses a non-finite path member, naming its key and C member.
fn finite(key: &'static str, member: &'static str, value: f64) -> Result<(), Failure<'static>> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Failure::Param(
            ParamError::new(key, value, Violation::NotFinite),
            Field::Named(member),
        ))
    }
}

/// The path described by `p`; every member the kind reads is checked.
///
/// # Safety
/// For `AUVPF_PATH_KIND_WAYPOINTS`, `p.waypoints.points` must point to
/// `p.waypoints.count` readable waypoints (or be NULL with a count of 0).
pub(crate) unsafe fn path(p: &AuvpfPath) -> Result<AnyPath, Failure<'static>> {
    let Some(kind) = AuvpfPathKind::from_u32(p.kind) else {
        return Err(Failure::Unknown {
            key: "path.kind",
            field: "AuvpfPath.kind",
            value: p.kind.into(),
            expected: "not an AuvpfPathKind (0 step, 1 tanh, 2 sine, 3 line, 4 waypoints)",
        });
    };
    Ok(match kind {
        AuvpfPathKind::Step => {
            let s = &p.step;
            finite("path.z_before", "AuvpfPath.step.z_before", s.z_before)?;
            finite("path.z_after", "AuvpfPath.step.z_after", s.z_after)?;
            finite("path.omega_step", "AuvpfPath.step.omega_step", s.omega_step)?;
            AnyPath::Step(StepPath {
                z_before: s.z_before,
                z_after: s.z_after,
                omega_step: s.omega_step,
            })
        }
        AuvpfPathKind::Tanh => {
            let t = &p.tanh;
            finite("path.z0", "AuvpfPath.tanh.z0", t.z0)?;
            finite("path.amplitude", "AuvpfPath.tanh.amplitude", t.amplitude)?;
            finite("path.center", "AuvpfPath.tanh.center", t.center)?;
            let path = TanhPath {
                z0: t.z0,
                amplitude: t.amplitude,
                center: t.center,
                width: t.width,
            };
            path.validate()
                .map_err(|e| Failure::Param(e, Field::Named("AuvpfPath.tanh.width")))?;
            AnyPath::Tanh(path)
        }
        AuvpfPathKind::Sine => {
            let s = &p.sine;
            finite("path.z0", "AuvpfPath.sine.z0", s.z0)?;
            finite("path.amplitude", "AuvpfPath.sine.amplitude", s.amplitude)?;
            finite("path.wavenumber", "AuvpfPath.sine.wavenumber", s.wavenumber)?;
            AnyPath::Sine(SinePath {
                z0: s.z0,
                amplitude: s.amplitude,
                wavenumber: s.wavenumber,
            })
        }
        AuvpfPathKind::Line => {
            let l = &p.line;
            finite("path.x0", "AuvpfPath.line.x0", l.x0)?;
            finite("path.z0", "AuvpfPath.line.z0", l.z0)?;
            finite("path.gamma", "AuvpfPath.line.gamma", l.gamma)?;
            AnyPath::Line(LinePath {
                x0: l.x0,
                z0: l.z0,
                gamma: l.gamma,
            })
        }
        AuvpfPathKind::Waypoints => {
            let w = &p.waypoints;
            if w.reserved != 0 {
                return Err(Failure::Unknown {
                    key: "path.points",
                    field: "AuvpfPath.waypoints.reserved",
                    value: w.reserved.into(),
                    expected: "reserved, must be 0",
                });
            }
            if w.count > AUVPF_MAX_WAYPOINTS {
                return Err(Failure::TooManyWaypoints(w.count));
            }
            let points: &[AuvpfWaypoint] = if w.count == 0 {
                &[]
            } else if w.points.is_null() {
                return Err(Failure::Null("path->waypoints.points"));
            } else {
                // SAFETY: the caller guarantees `count` readable waypoints at `points`;
                // count ≤ AUVPF_MAX_WAYPOINTS keeps the byte length far from isize::MAX.
                unsafe { core::slice::from_raw_parts(w.points, w.count) }
            };
            AnyPath::Spline(spline(points, w.smooth != 0)?)
        }
    })
}

/// Fits the waypoints (copied first: the caller may free its array afterwards).
fn spline(
    points: &[AuvpfWaypoint],
    smooth: bool,
) -> Result<SplinePath<Vec<CubicSegment>>, Failure<'static>> {
    let pts: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.z)).collect();
    let mut segs = vec![CubicSegment::default(); pts.len().saturating_sub(1).max(1)];
    let mut work = vec![0.0; 3 * pts.len()];
    let n = fit_waypoints(&pts, smooth, &mut segs, &mut work).map_err(Failure::Waypoints)?;
    segs.truncate(n);
    SplinePath::new(segs).map_err(Failure::Waypoints)
}

/// Refuses a reserved `u32` that is not 0.
fn reserved(key: &'static str, field: &'static str, value: u32) -> Result<(), Failure<'static>> {
    if value == 0 {
        Ok(())
    } else {
        Err(Failure::Unknown {
            key,
            field,
            value: value.into(),
            expected: "reserved, must be 0",
        })
    }
}

/// The vehicle kind of `cfg`; a number this version does not know is `UNSUPPORTED`.
pub(crate) fn vehicle_kind(number: u32) -> Result<AuvpfVehicleKind, Failure<'static>> {
    AuvpfVehicleKind::from_u32(number).ok_or(Failure::Unsupported {
        key: "vehicle.preset",
        field: "AuvpfConfig.vehicle_kind",
        value: number.into(),
        why: "this library knows AUVPF_VEHICLE_KIND_PAPER (0), the paper's force-actuated \
              vehicle, and AUVPF_VEHICLE_KIND_REMUS100 (1)",
    })
}

/// The controller kind with number `number`; `field` names where it came from.
pub(crate) fn controller_kind(
    number: u32,
    field: &'static str,
) -> Result<AuvpfControllerKind, Failure<'static>> {
    AuvpfControllerKind::from_u32(number).ok_or(Failure::Unknown {
        key: "controller.kind",
        field,
        value: number.into(),
        expected: "not an AuvpfControllerKind (0 eso-ntd-backstepping, 1 backstepping, \
                   2 fuzzy-smc, 3 pid-depth)",
    })
}

/// The parameters every controller shares, from `cfg`: on a vehicle with actuators the
/// allocation from Prestero's nominal K_T and M_uuδ and `cfg.actuators` (checked by the
/// core, naming `vehicle.actuators.*`); the guidance law of `cfg.guidance` (its kind
/// checked here, its numbers by the core when the controller is made).
pub(crate) fn common(cfg: &AuvpfConfig) -> Result<CommonParams, Failure<'static>> {
    let allocation = match vehicle_kind(cfg.vehicle_kind)? {
        AuvpfVehicleKind::Paper => None,
        AuvpfVehicleKind::Remus100 => Some(
            FinPropeller::new(&Remus100::PRESTERO, &cfg.actuators.into())
                .map_err(|e| Failure::Param(e, Field::Config))?,
        ),
    };
    let g = &cfg.guidance;
    let Some(kind) = AuvpfGuidanceKind::from_u32(g.kind) else {
        return Err(Failure::Unknown {
            key: "controller.guidance.kind",
            field: "AuvpfConfig.guidance.kind",
            value: g.kind.into(),
            expected: "not an AuvpfGuidanceKind (0 los, 1 ilos, 2 alos)",
        });
    };
    reserved(
        "controller.guidance.reserved",
        "AuvpfConfig.guidance.reserved",
        g.reserved,
    )?;
    Ok(CommonParams {
        vehicle: cfg.vehicle.into(),
        limits: cfg.limits.into(),
        allocation,
        sample_time: cfg.sample_time,
        gains: cfg.gains.into(),
        guidance: g.params(kind),
    })
}

/// One controller over [`AnyPath`].
#[derive(Debug, Clone)]
pub(crate) enum AnyController {
    EsoNtd(EsoNtdBackstepping<AnyPath>),
    Backstepping(Backstepping<AnyPath>),
    FuzzySmc(FuzzySmc<AnyPath>),
    PidDepth(PidDepth<AnyPath>),
}

impl AnyController {
    /// Builds the controller `cfg.controller` over `path`; the core validates every
    /// parameter and names its key.
    pub(crate) fn new(cfg: &AuvpfConfig, path: AnyPath) -> Result<Self, Failure<'static>> {
        let kind = controller_kind(cfg.controller, "AuvpfConfig.controller")?;
        vehicle_kind(cfg.vehicle_kind)?;
        reserved("config.reserved", "AuvpfConfig.reserved", cfg.reserved)?;
        let common = common(cfg)?;
        let param = |e| Failure::Param(e, Field::Config);
        let omega0 = cfg.omega0;
        Ok(match kind {
            AuvpfControllerKind::EsoNtdBackstepping => {
                let p = EsoNtdParams {
                    common,
                    eso: cfg.eso.into(),
                    ntd: cfg.ntd.into(),
                };
                Self::EsoNtd(EsoNtdBackstepping::new(p, path, omega0).map_err(param)?)
            }
            AuvpfControllerKind::Backstepping => {
                let p = BacksteppingParams { common };
                Self::Backstepping(Backstepping::new(p, path, omega0).map_err(param)?)
            }
            AuvpfControllerKind::FuzzySmc => {
                let p = FuzzySmcParams {
                    common,
                    smc: cfg.smc.into(),
                };
                Self::FuzzySmc(FuzzySmc::new(p, path, omega0).map_err(param)?)
            }
            AuvpfControllerKind::PidDepth => {
                reserved(
                    "controller.pid.reserved",
                    "AuvpfConfig.pid.reserved",
                    cfg.pid.reserved,
                )?;
                let p = PidDepthParams {
                    common,
                    pid: cfg.pid.into(),
                };
                Self::PidDepth(PidDepth::new(p, path, omega0).map_err(param)?)
            }
        })
    }

    /// The controller behind the dispatch (one indirect call per step, ~1 ns).
    pub(crate) fn get(&self) -> &dyn Controller {
        match self {
            Self::EsoNtd(c) => c,
            Self::Backstepping(c) => c,
            Self::FuzzySmc(c) => c,
            Self::PidDepth(c) => c,
        }
    }

    /// As [`AnyController::get`], mutably.
    pub(crate) fn get_mut(&mut self) -> &mut dyn Controller {
        match self {
            Self::EsoNtd(c) => c,
            Self::Backstepping(c) => c,
            Self::FuzzySmc(c) => c,
            Self::PidDepth(c) => c,
        }
    }

    /// The law's machine name as a C string.
    pub(crate) fn name(&self) -> &'static CStr {
        match self {
            Self::EsoNtd(_) => c"eso-ntd-backstepping",
            Self::Backstepping(_) => c"backstepping",
            Self::FuzzySmc(_) => c"fuzzy-smc",
            Self::PidDepth(_) => c"pid-depth",
        }
    }
}

/// An opaque controller: create it with `auvpf_controller_new`, call
/// `auvpf_controller_step` every sample period, free it with `auvpf_controller_free`.
/// One handle must not be used from two threads at once; separate handles are
/// independent.
pub struct AuvpfController {
    pub(crate) inner: AnyController,
    /// Set while the core steps; still set afterwards only if it panicked.
    pub(crate) poisoned: bool,
    /// The actuator commands of the last step (a vehicle with actuators), for the
    /// telemetry; None before the first step and after a reset.
    pub(crate) actuators: Option<ActuatorCommand>,
    /// Whether the controller has stepped since it was made or reset (the telemetry's
    /// `has_*` flags are 0 before).
    pub(crate) stepped: bool,
}
