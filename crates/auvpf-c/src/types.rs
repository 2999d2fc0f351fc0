//! The C structs and enums of the API, and their conversions to and from the core's
//! parameter types.
//!
//! Every conversion is a full struct literal (no `..`), so a field added to a core type
//! does not compile here until the C struct has it too.
//!
//! Kinds that C passes *in* (`AuvpfConfig.controller`, `AuvpfPath.kind`, …) are plain
//! `uint32_t` fields: a C enum may hold any integer, and a Rust enum that receives an
//! undeclared value is undefined behaviour, so the library checks the number and refuses
//! an unknown one. The enums below give the numbers their names.

use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::controller::{
    CommonParams, Controller, EsoParams, Gains, NtdParams, PidGains, SmcParams,
};
use auvpf_core::guidance::{GuidanceKind, GuidanceParams};
use auvpf_core::model::VehicleParams;
use auvpf_core::path::{LinePath, SinePath, StepPath, TanhPath};
use auvpf_core::remus100::Remus100;
use auvpf_core::saturation::Limits;
use auvpf_core::state::{ActuatorCommand, Command, Measurement};

/// What every function returns. On anything but `AUVPF_STATUS_OK`,
/// `auvpf_last_error()` holds a message naming the offending parameter and
/// `auvpf_last_error_key()` its key.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfStatus {
    /// Success.
    Ok = 0,
    /// A required pointer argument is NULL; the key is the argument's name.
    NullPointer = 1,
    /// A parameter is out of range, not finite, or an unknown kind; the key is its
    /// configuration key (`controller.eso.omega1`, `path.points`, …).
    InvalidArgument = 2,
    /// A valid-looking request this library version cannot serve: a vehicle kind it does
    /// not know yet, or a struct from a newer `auvpf.h` (`struct_size` too large).
    Unsupported = 3,
    /// A measurement field is NaN or infinite (the key names it, `measurement.w`): the
    /// command is zero and the controller's state is unchanged.
    NonFiniteMeasurement = 4,
    /// The library panicked; the panic was caught at the boundary. A controller that
    /// panicked refuses every further step (same status) until it is reset or freed.
    Panic = 5,
}

/// `AuvpfConfig.controller`: which control law runs (SPEC §4, §6).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfControllerKind {
    /// Controller 1, the paper's ESO + NTD + back-stepping controller (Eq. 20).
    EsoNtdBackstepping = 0,
    /// Controller 2, plain back-stepping (a reconstruction, SPEC §6).
    Backstepping = 1,
    /// Controller 3, fuzzy sliding-mode control (a reconstruction, SPEC §6).
    FuzzySmc = 2,
    /// `pid-depth`: the successive-loop depth autopilot of Fossen's MSS REMUS 100
    /// example (SPEC §13), tracking the path's depth below the vehicle; gains in
    /// `AuvpfConfig.pid`.
    PidDepth = 3,
}

impl AuvpfControllerKind {
    /// Every kind, in number order (a function: cbindgen would turn an associated
    /// constant into a C macro).
    pub fn all() -> [Self; 4] {
        [
            Self::EsoNtdBackstepping,
            Self::Backstepping,
            Self::FuzzySmc,
            Self::PidDepth,
        ]
    }

    /// The kind with number `n`, if there is one.
    pub fn from_u32(n: u32) -> Option<Self> {
        Self::all().into_iter().find(|k| *k as u32 == n)
    }
}

/// `AuvpfConfig.vehicle_kind`: which vehicle the controller commands.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfVehicleKind {
    /// The paper's force-actuated vehicle (Table 2): the commands are F_u (N) and F_q
    /// (N·m), applied directly.
    Paper = 0,
    /// The REMUS 100 (SPEC §10): a propeller and stern planes. The controller's force
    /// commands go through the allocation (Prestero's nominal K_T and M_uuδ, the limits
    /// of `AuvpfConfig.actuators`) to a propeller speed n_cmd (rad/s) and a stern-plane
    /// angle δ_cmd (rad), which `auvpf_controller_step2` returns; the forces the step
    /// functions return are the allocation mapped back. Later kinds take the next
    /// numbers and are refused with `AUVPF_STATUS_UNSUPPORTED` until then.
    Remus100 = 1,
}

impl AuvpfVehicleKind {
    /// Every kind, in number order.
    pub fn all() -> [Self; 2] {
        [Self::Paper, Self::Remus100]
    }

    /// The kind with number `n`, if there is one.
    pub fn from_u32(n: u32) -> Option<Self> {
        Self::all().into_iter().find(|k| *k as u32 == n)
    }
}

/// `AuvpfConfig.guidance.kind`: which line-of-sight law (SPEC §12).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfGuidanceKind {
    /// Eq. (8): v_LOS = atan(z_e/Δ), the paper's.
    Los = 0,
    /// Integral LOS: v_LOS = atan((z_e + κ z_i)/Δ); removes the steady offset a current
    /// leaves (state z_i, m).
    Ilos = 1,
    /// Adaptive LOS: v_LOS = atan(z_e/Δ) + α̂, α̂ adapted within ±bound (state α̂, rad).
    Alos = 2,
}

impl AuvpfGuidanceKind {
    /// Every kind, in number order.
    pub fn all() -> [Self; 3] {
        [Self::Los, Self::Ilos, Self::Alos]
    }

    /// The kind with number `n`, if there is one.
    pub fn from_u32(n: u32) -> Option<Self> {
        Self::all().into_iter().find(|k| *k as u32 == n)
    }

    /// The core's kind.
    pub fn core(self) -> GuidanceKind {
        match self {
            Self::Los => GuidanceKind::Los,
            Self::Ilos => GuidanceKind::Ilos,
            Self::Alos => GuidanceKind::Alos,
        }
    }

    /// The C kind of the core's `kind`.
    pub fn of(kind: GuidanceKind) -> Self {
        match kind {
            GuidanceKind::Los => Self::Los,
            GuidanceKind::Ilos => Self::Ilos,
            GuidanceKind::Alos => Self::Alos,
        }
    }
}

/// `AuvpfPath.kind`: which path description is read (SPEC §3).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfPathKind {
    /// Eq. (33): a depth step (`AuvpfPath.step`).
    Step = 0,
    /// Eq. (36): a tanh dive (`AuvpfPath.tanh`).
    Tanh = 1,
    /// §5.3: a sine (`AuvpfPath.sine`).
    Sine = 2,
    /// A straight line (`AuvpfPath.line`).
    Line = 3,
    /// Through waypoints (`AuvpfPath.waypoints`).
    Waypoints = 4,
}

impl AuvpfPathKind {
    /// The kind with number `n`, if there is one.
    pub fn from_u32(n: u32) -> Option<Self> {
        [
            Self::Step,
            Self::Tanh,
            Self::Sine,
            Self::Line,
            Self::Waypoints,
        ]
        .into_iter()
        .find(|k| *k as u32 == n)
    }
}

/// The controller's nominal vehicle model (Table 2, SPEC §2); keys `vehicle.*`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfVehicle {
    /// Surge mass incl. added mass m11, kg.
    pub m11: f64,
    /// Heave mass incl. added mass m22, kg.
    pub m22: f64,
    /// Pitch inertia incl. added inertia m33, kg·m².
    pub m33: f64,
    /// Linear surge damping d11, kg/s.
    pub d11: f64,
    /// Linear heave damping d22, kg/s.
    pub d22: f64,
    /// Linear pitch damping d33, kg·m²/s.
    pub d33: f64,
    /// Quadratic surge damping du2, kg/m.
    pub du2: f64,
    /// Cubic surge damping du3, kg·s/m².
    pub du3: f64,
    /// Quadratic heave damping dw2, kg/m.
    pub dw2: f64,
    /// Cubic heave damping dw3, kg·s/m².
    pub dw3: f64,
    /// Quadratic pitch damping dq2, kg·m².
    pub dq2: f64,
    /// Cubic pitch damping dq3, kg·m²·s.
    pub dq3: f64,
    /// Buoyancy B, N (key `vehicle.B`).
    pub b: f64,
    /// Metacentric height L, m (key `vehicle.L`).
    pub l: f64,
}

impl From<VehicleParams> for AuvpfVehicle {
    fn from(v: VehicleParams) -> Self {
        let VehicleParams {
            m11,
            m22,
            m33,
            d11,
            d22,
            d33,
            du2,
            du3,
            dw2,
            dw3,
            dq2,
            dq3,
            b,
            l,
        } = v;
        Self {
            m11,
            m22,
            m33,
            d11,
            d22,
            d33,
            du2,
            du3,
            dw2,
            dw3,
            dq2,
            dq3,
            b,
            l,
        }
    }
}

impl From<AuvpfVehicle> for VehicleParams {
    fn from(v: AuvpfVehicle) -> Self {
        let AuvpfVehicle {
            m11,
            m22,
            m33,
            d11,
            d22,
            d33,
            du2,
            du3,
            dw2,
            dw3,
            dq2,
            dq3,
            b,
            l,
        } = v;
        Self {
            m11,
            m22,
            m33,
            d11,
            d22,
            d33,
            du2,
            du3,
            dw2,
            dw3,
            dq2,
            dq3,
            b,
            l,
        }
    }
}

/// Symmetric actuator limits (SPEC §2); keys `vehicle.limits.F_u`, `vehicle.limits.F_q`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfLimits {
    /// |F_u| ≤ f_u, N (> 0).
    pub f_u: f64,
    /// |F_q| ≤ f_q, N·m (> 0).
    pub f_q: f64,
}

impl From<Limits> for AuvpfLimits {
    fn from(l: Limits) -> Self {
        Self {
            f_u: l.f_u,
            f_q: l.f_q,
        }
    }
}

impl From<AuvpfLimits> for Limits {
    fn from(l: AuvpfLimits) -> Self {
        Self {
            f_u: l.f_u,
            f_q: l.f_q,
        }
    }
}

/// Guidance and back-stepping gains (Tables 3, 4); keys `controller.u_d`,
/// `controller.delta`, `controller.k1` … `controller.k4`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfGains {
    /// Desired surge speed u_d, m/s.
    pub u_d: f64,
    /// LOS look-ahead Δ, m (> 0).
    pub delta: f64,
    /// Course gain k1, 1/s (the paper's stability condition: > 1/2).
    pub k1: f64,
    /// Virtual-target gain k2, 1/s.
    pub k2: f64,
    /// Surge gain k3, 1/s.
    pub k3: f64,
    /// Pitch-rate gain k4, 1/s (the paper's stability condition: > 1/2).
    pub k4: f64,
}

impl From<Gains> for AuvpfGains {
    fn from(g: Gains) -> Self {
        let Gains {
            u_d,
            delta,
            k1,
            k2,
            k3,
            k4,
        } = g;
        Self {
            u_d,
            delta,
            k1,
            k2,
            k3,
            k4,
        }
    }
}

impl From<AuvpfGains> for Gains {
    fn from(g: AuvpfGains) -> Self {
        let AuvpfGains {
            u_d,
            delta,
            k1,
            k2,
            k3,
            k4,
        } = g;
        Self {
            u_d,
            delta,
            k1,
            k2,
            k3,
            k4,
        }
    }
}

/// ESO bandwidths (Eq. 6a–d), Controller 1 only; keys `controller.eso.omega1` … `omega4`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfEso {
    /// ω1 (surge), rad/s; ω·T < 2.
    pub omega1: f64,
    /// ω2 (heave), rad/s; ω·T < 2.
    pub omega2: f64,
    /// ω3 (pitch), rad/s; ω·T < 2.
    pub omega3: f64,
    /// ω4 (attack-angle rate), rad/s; ω·T < 2.
    pub omega4: f64,
}

impl From<EsoParams> for AuvpfEso {
    fn from(e: EsoParams) -> Self {
        Self {
            omega1: e.omega1,
            omega2: e.omega2,
            omega3: e.omega3,
            omega4: e.omega4,
        }
    }
}

impl From<AuvpfEso> for EsoParams {
    fn from(e: AuvpfEso) -> Self {
        Self {
            omega1: e.omega1,
            omega2: e.omega2,
            omega3: e.omega3,
            omega4: e.omega4,
        }
    }
}

/// Han's tracking differentiator (Eq. 15), Controller 1 only; keys `controller.ntd.r`,
/// `controller.ntd.h`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfNtd {
    /// Acceleration bound r, rad/s³ (> 0).
    pub r: f64,
    /// Filter factor h, s (> 0).
    pub h: f64,
}

impl From<NtdParams> for AuvpfNtd {
    fn from(n: NtdParams) -> Self {
        Self { r: n.r, h: n.h }
    }
}

impl From<AuvpfNtd> for NtdParams {
    fn from(n: AuvpfNtd) -> Self {
        Self { r: n.r, h: n.h }
    }
}

/// Sliding-mode parameters (SPEC §6), Controller 3 only; keys `controller.smc.*`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfSmc {
    /// Surge switching gain η_u, m/s² (≥ 0).
    pub eta_u: f64,
    /// Pitch switching gain η_q, rad/s² (≥ 0).
    pub eta_q: f64,
    /// Surge boundary layer φ_u, m/s (> 0).
    pub phi_u: f64,
    /// Pitch boundary layer φ_q, rad/s (> 0).
    pub phi_q: f64,
    /// Surge rate scale φ̇_u, m/s² (> 0).
    pub phi_dot_u: f64,
    /// Pitch rate scale φ̇_q, rad/s² (> 0).
    pub phi_dot_q: f64,
    /// Weight λ of ṽ_e in σ_q, 1/s.
    pub lambda: f64,
}

impl From<SmcParams> for AuvpfSmc {
    fn from(s: SmcParams) -> Self {
        let SmcParams {
            eta_u,
            eta_q,
            phi_u,
            phi_q,
            phi_dot_u,
            phi_dot_q,
            lambda,
        } = s;
        Self {
            eta_u,
            eta_q,
            phi_u,
            phi_q,
            phi_dot_u,
            phi_dot_q,
            lambda,
        }
    }
}

impl From<AuvpfSmc> for SmcParams {
    fn from(s: AuvpfSmc) -> Self {
        let AuvpfSmc {
            eta_u,
            eta_q,
            phi_u,
            phi_q,
            phi_dot_u,
            phi_dot_q,
            lambda,
        } = s;
        Self {
            eta_u,
            eta_q,
            phi_u,
            phi_q,
            phi_dot_u,
            phi_dot_q,
            lambda,
        }
    }
}

/// The propeller's and stern planes' dynamics and limits (SPEC §10), read on a vehicle
/// with actuators (`AUVPF_VEHICLE_KIND_REMUS100`) only; keys `vehicle.actuators.*`. The
/// controller uses the limits in its allocation (n_cmd within ±`n_max`, δ_cmd within
/// ±`delta_max`); the time constants and the rate limit are the vehicle's, checked here
/// so a C program describes its vehicle as a scenario file does.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfActuators {
    /// Propeller time constant T_n, s (> 0; key `vehicle.actuators.T_n`).
    pub t_n: f64,
    /// Stern-plane time constant T_δ, s (> 0; key `vehicle.actuators.T_delta`).
    pub t_delta: f64,
    /// Stern-plane angle limit δ_max, rad (0 < δ_max < π/2).
    pub delta_max: f64,
    /// Stern-plane rate limit δ̇_max, rad/s (> 0).
    pub delta_rate_max: f64,
    /// Propeller speed limit n_max, rad/s (> 0).
    pub n_max: f64,
}

impl From<FinPropellerParams> for AuvpfActuators {
    fn from(a: FinPropellerParams) -> Self {
        let FinPropellerParams {
            t_n,
            t_delta,
            delta_max,
            delta_rate_max,
            n_max,
        } = a;
        Self {
            t_n,
            t_delta,
            delta_max,
            delta_rate_max,
            n_max,
        }
    }
}

impl From<AuvpfActuators> for FinPropellerParams {
    fn from(a: AuvpfActuators) -> Self {
        let AuvpfActuators {
            t_n,
            t_delta,
            delta_max,
            delta_rate_max,
            n_max,
        } = a;
        Self {
            t_n,
            t_delta,
            delta_max,
            delta_rate_max,
            n_max,
        }
    }
}

/// The guidance law (SPEC §12), used by every controller; keys `controller.guidance.*`
/// (the fixed look-ahead Δ is `gains.delta`). Only the members the chosen law uses are
/// read and checked: `kappa`, `z_int0` for ILOS; `gamma`, `bound`, `alpha_hat0` for
/// ALOS; `delta_min`, `delta_max` when `gamma_delta` > 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfGuidance {
    /// An `AuvpfGuidanceKind` (key `controller.guidance.kind`); 0 is plain LOS.
    pub kind: u32,
    /// Reserved; must be 0.
    pub reserved: u32,
    /// ILOS integral gain κ (≥ 0).
    pub kappa: f64,
    /// ILOS initial integral z_i(0), m.
    pub z_int0: f64,
    /// ALOS adaptation gain γ, rad/(m·s) (≥ 0).
    pub gamma: f64,
    /// ALOS projection bound M, rad (> 0).
    pub bound: f64,
    /// ALOS initial estimate α̂(0), rad (|α̂(0)| ≤ M).
    pub alpha_hat0: f64,
    /// Rate γ_Δ of the error-dependent look-ahead Δ(z_e) = (Δ_max − Δ_min) e^{−γ_Δ z_e²}
    /// + Δ_min, 1/m² (≥ 0); 0 keeps the fixed Δ = `gains.delta`.
    pub gamma_delta: f64,
    /// Δ_min of the error-dependent look-ahead, m (> 0).
    pub delta_min: f64,
    /// Δ_max of the error-dependent look-ahead, m (≥ Δ_min).
    pub delta_max: f64,
}

impl From<GuidanceParams> for AuvpfGuidance {
    fn from(g: GuidanceParams) -> Self {
        let GuidanceParams {
            kind,
            kappa,
            z_int0,
            gamma,
            bound,
            alpha_hat0,
            gamma_delta,
            delta_min,
            delta_max,
        } = g;
        Self {
            kind: AuvpfGuidanceKind::of(kind) as u32,
            reserved: 0,
            kappa,
            z_int0,
            gamma,
            bound,
            alpha_hat0,
            gamma_delta,
            delta_min,
            delta_max,
        }
    }
}

impl AuvpfGuidance {
    /// The core's parameters, with the law `kind` (the caller has checked `self.kind`).
    pub(crate) fn params(&self, kind: AuvpfGuidanceKind) -> GuidanceParams {
        let AuvpfGuidance {
            kind: _,
            reserved: _,
            kappa,
            z_int0,
            gamma,
            bound,
            alpha_hat0,
            gamma_delta,
            delta_min,
            delta_max,
        } = *self;
        GuidanceParams {
            kind: kind.core(),
            kappa,
            z_int0,
            gamma,
            bound,
            alpha_hat0,
            gamma_delta,
            delta_min,
            delta_max,
        }
    }
}

/// `pid-depth` gains (SPEC §13, MSS `SIMremus100.m`), read by that controller only;
/// keys `controller.pid.*`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfPid {
    /// Non-zero: the depth reference goes through MSS's first-order filter (as
    /// published; meant for depth steps, it lags a path by about 1/ω_ref); 0: the
    /// reference is the path's depth below the vehicle itself.
    pub reference_filter: u32,
    /// Reserved; must be 0.
    pub reserved: u32,
    /// Depth reference filter bandwidth ω_ref, rad/s (≥ 0; halved below 1 m/s).
    pub omega_ref: f64,
    /// Depth PI proportional gain K_pz, rad/m.
    pub k_pz: f64,
    /// Depth PI integral time T_z, s (> 0).
    pub t_z: f64,
    /// Pitch PID proportional gain K_pθ, rad of fin per rad.
    pub k_ptheta: f64,
    /// Pitch PID derivative gain K_dθ (on the measured q), s.
    pub k_dtheta: f64,
    /// Pitch PID integral gain K_iθ, 1/s.
    pub k_itheta: f64,
    /// The autopilot's fin command clip, rad (> 0; the actuator has its own).
    pub delta_max: f64,
    /// Surge PI proportional gain K_pu, 1/s (mass-normalised).
    pub k_pu: f64,
    /// Surge PI integral gain K_iu, 1/s² (mass-normalised).
    pub k_iu: f64,
    /// Pitch torque per radian of the virtual fin on the force-actuated paper vehicle,
    /// N·m/rad (negative: a positive fin angle pitches the nose down); on a vehicle with
    /// stern planes the allocation's M_uuδ u² is used instead (still checked finite).
    pub fin_effectiveness: f64,
}

impl From<PidGains> for AuvpfPid {
    fn from(g: PidGains) -> Self {
        let PidGains {
            reference_filter,
            omega_ref,
            k_pz,
            t_z,
            k_ptheta,
            k_dtheta,
            k_itheta,
            delta_max,
            k_pu,
            k_iu,
            fin_effectiveness,
        } = g;
        Self {
            reference_filter: u32::from(reference_filter),
            reserved: 0,
            omega_ref,
            k_pz,
            t_z,
            k_ptheta,
            k_dtheta,
            k_itheta,
            delta_max,
            k_pu,
            k_iu,
            fin_effectiveness,
        }
    }
}

impl From<AuvpfPid> for PidGains {
    fn from(g: AuvpfPid) -> Self {
        let AuvpfPid {
            reference_filter,
            reserved: _,
            omega_ref,
            k_pz,
            t_z,
            k_ptheta,
            k_dtheta,
            k_itheta,
            delta_max,
            k_pu,
            k_iu,
            fin_effectiveness,
        } = g;
        Self {
            reference_filter: reference_filter != 0,
            omega_ref,
            k_pz,
            t_z,
            k_ptheta,
            k_dtheta,
            k_itheta,
            delta_max,
            k_pu,
            k_iu,
            fin_effectiveness,
        }
    }
}

/// Everything a controller is made of except its path. Fill it with
/// `auvpf_config_default()` (the paper's vehicle) or
/// `auvpf_config_default_for_vehicle()`, then change what differs.
///
/// `struct_size` makes the struct extensible: fields are only ever appended, the
/// library reads `struct_size` bytes and takes the defaults for the rest, so a program
/// compiled against an older `auvpf.h` keeps working with a newer library. The first
/// header's struct ended with `smc` (312 bytes); `actuators`, `guidance` and `pid` were
/// appended in the second (512 bytes): an older program gets those of
/// `auvpf_config_default`, so plain LOS guidance on the paper's vehicle.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfConfig {
    /// `sizeof(AuvpfConfig)` as the caller compiled it (`auvpf_config_default` sets it).
    pub struct_size: u32,
    /// An `AuvpfControllerKind` (key `controller.kind`).
    pub controller: u32,
    /// An `AuvpfVehicleKind` (key `vehicle.preset`); 0 is the paper's vehicle.
    pub vehicle_kind: u32,
    /// Reserved for flags; must be 0.
    pub reserved: u32,
    /// Sample period T, s (> 0): call `auvpf_controller_step` every T.
    pub sample_time: f64,
    /// Path parameter ω at the first sample (key `initial.omega`); 0 starts at the
    /// path's beginning.
    pub omega0: f64,
    /// The controller's nominal model (on the REMUS 100 by default the paper-form model
    /// derived from Prestero's coefficients at 1.5 m/s).
    pub vehicle: AuvpfVehicle,
    /// Force and torque limits; commands are saturated to them (on a vehicle with
    /// actuators, before the allocation, whose own limits are `actuators`).
    pub limits: AuvpfLimits,
    /// Gains shared by every controller.
    pub gains: AuvpfGains,
    /// Controller 1 only (ignored by the others).
    pub eso: AuvpfEso,
    /// Controller 1 only (ignored by the others).
    pub ntd: AuvpfNtd,
    /// Controller 3 only (ignored by the others).
    pub smc: AuvpfSmc,
    /// Second header version. A vehicle with actuators only (ignored on the paper's).
    pub actuators: AuvpfActuators,
    /// Second header version. The guidance law, for every controller.
    pub guidance: AuvpfGuidance,
    /// Second header version. `pid-depth` only (ignored by the others).
    pub pid: AuvpfPid,
}

/// `sizeof(AuvpfConfig)` of the first version of the header: the least `struct_size`
/// any version of the library accepts. It ends with `smc`.
pub(crate) const AUVPF_CONFIG_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfConfig, smc) + core::mem::size_of::<AuvpfSmc>()) as u32;

/// `sizeof(AuvpfConfig)` of the second version (this one), which ends with `pid`. A new
/// field goes after it and leaves both numbers as they are.
pub(crate) const AUVPF_CONFIG_SIZE_V2: u32 =
    (core::mem::offset_of!(AuvpfConfig, pid) + core::mem::size_of::<AuvpfPid>()) as u32;

impl AuvpfConfig {
    /// Table 4 (the scenarios' default gains), the Table 2 vehicle, T = 1 ms, the SPEC
    /// §6 sliding-mode defaults, for `controller`.
    pub fn default_for(controller: AuvpfControllerKind) -> Self {
        Self::default_for_vehicle(controller, AuvpfVehicleKind::Paper)
    }

    /// The defaults of a scenario on `vehicle` (the simulator's `Scenario::on_vehicle`)
    /// for `controller`. The paper's vehicle: as [`AuvpfConfig::default_for`], plain
    /// LOS, `pid-depth` gains scaled to the paper vehicle. The REMUS 100: its nominal
    /// model at 1.5 m/s (SPEC §10), the same ±2000 N / N·m clip before the allocation
    /// (the actuators' limits bind first), SPEC §10's actuators, u_d = 1.5 m/s,
    /// Δ = 2 hull lengths = 3.2 m (an error-dependent look-ahead, if enabled, between 1
    /// and 4 lengths), MSS's published `pid-depth` gains; the rest as on the paper's.
    pub fn default_for_vehicle(controller: AuvpfControllerKind, vehicle: AuvpfVehicleKind) -> Self {
        let mut common = CommonParams::table4();
        let mut guidance = GuidanceParams::DEFAULT;
        let mut pid = PidGains::paper_vehicle();
        if vehicle == AuvpfVehicleKind::Remus100 {
            common.vehicle = Remus100::PRESTERO.nominal_model(Remus100::NOMINAL_SPEED);
            common.gains.u_d = Remus100::NOMINAL_SPEED;
            common.gains.delta = 2.0 * Remus100::LENGTH;
            guidance.delta_min = Remus100::LENGTH;
            guidance.delta_max = 4.0 * Remus100::LENGTH;
            pid = PidGains::MSS_REMUS100;
        }
        Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            controller: controller as u32,
            vehicle_kind: vehicle as u32,
            reserved: 0,
            sample_time: common.sample_time,
            omega0: 0.0,
            vehicle: common.vehicle.into(),
            limits: common.limits.into(),
            gains: common.gains.into(),
            eso: EsoParams::TABLE4.into(),
            ntd: NtdParams::TABLE4.into(),
            smc: SmcParams::DEFAULT.into(),
            actuators: FinPropellerParams::REMUS100.into(),
            guidance: guidance.into(),
            pid: pid.into(),
        }
    }
}

impl Default for AuvpfConfig {
    fn default() -> Self {
        Self::default_for(AuvpfControllerKind::EsoNtdBackstepping)
    }
}

/// Eq. (33): x_F = ω, z_F = `z_before` for ω ≤ `omega_step`, else `z_after`; keys
/// `path.z_before`, `path.z_after`, `path.omega_step`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfStepPath {
    /// Depth before the step, m.
    pub z_before: f64,
    /// Depth after the step, m.
    pub z_after: f64,
    /// Path parameter (= x) of the step, m.
    pub omega_step: f64,
}

/// Eq. (36): x_F = ω, z_F = z0[1 + amplitude·tanh((ω − center)/width)]; keys
/// `path.z0`, `path.amplitude`, `path.center`, `path.width`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfTanhPath {
    /// Base depth z0, m.
    pub z0: f64,
    /// Relative amplitude (dimensionless).
    pub amplitude: f64,
    /// Centre, m.
    pub center: f64,
    /// Width, m (> 0).
    pub width: f64,
}

/// §5.3: x_F = ω, z_F = z0 + amplitude·sin(wavenumber·ω); keys `path.z0`,
/// `path.amplitude`, `path.wavenumber`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfSinePath {
    /// Mean depth z0, m.
    pub z0: f64,
    /// Amplitude, m.
    pub amplitude: f64,
    /// Wavenumber, rad/m.
    pub wavenumber: f64,
}

/// A straight line through (x0, z0) with elevation γ (positive climbing), ω = arc
/// length; keys `path.x0`, `path.z0`, `path.gamma`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfLinePath {
    /// Start x, m.
    pub x0: f64,
    /// Start depth, m.
    pub z0: f64,
    /// Elevation γ, rad.
    pub gamma: f64,
}

/// One waypoint (earth frame, z down), m.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfWaypoint {
    /// x, m.
    pub x: f64,
    /// Depth z, m.
    pub z: f64,
}

/// A path through waypoints, parameterised by chord length (key `path.points`). The
/// library copies and fits the points when the controller is created; the array may be
/// freed afterwards.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfWaypoints {
    /// `count` waypoints (at least 2, consecutive ones distinct).
    pub points: *const AuvpfWaypoint,
    /// Number of waypoints (at most `AUVPF_MAX_WAYPOINTS`).
    pub count: usize,
    /// Non-zero: a natural cubic spline (curvature-continuous); 0: straight legs
    /// (key `path.smooth`).
    pub smooth: u32,
    /// Reserved; must be 0.
    pub reserved: u32,
}

/// A path description: `kind` says which member is read; the others are ignored.
/// Fill it with `auvpf_path_default()` (the paper's parameters), then change what
/// differs. `struct_size` works as in `AuvpfConfig`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfPath {
    /// `sizeof(AuvpfPath)` as the caller compiled it (`auvpf_path_default` sets it).
    pub struct_size: u32,
    /// An `AuvpfPathKind` (key `path.kind`).
    pub kind: u32,
    /// Read when `kind` is `AUVPF_PATH_KIND_STEP`.
    pub step: AuvpfStepPath,
    /// Read when `kind` is `AUVPF_PATH_KIND_TANH`.
    pub tanh: AuvpfTanhPath,
    /// Read when `kind` is `AUVPF_PATH_KIND_SINE`.
    pub sine: AuvpfSinePath,
    /// Read when `kind` is `AUVPF_PATH_KIND_LINE`.
    pub line: AuvpfLinePath,
    /// Read when `kind` is `AUVPF_PATH_KIND_WAYPOINTS`.
    pub waypoints: AuvpfWaypoints,
}

/// `sizeof(AuvpfPath)` of the first version of the header, which ends with
/// `waypoints` (its size depends on the pointer width); the least `struct_size`
/// accepted.
pub(crate) const AUVPF_PATH_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfPath, waypoints) + core::mem::size_of::<AuvpfWaypoints>()) as u32;

impl AuvpfPath {
    /// The paper's parameters for every kind, `kind` selected; no waypoints.
    pub fn default_for(kind: AuvpfPathKind) -> Self {
        let StepPath {
            z_before,
            z_after,
            omega_step,
        } = StepPath::paper();
        let TanhPath {
            z0,
            amplitude,
            center,
            width,
        } = TanhPath::paper();
        let sine = SinePath::paper();
        let line = LinePath::default();
        Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            kind: kind as u32,
            step: AuvpfStepPath {
                z_before,
                z_after,
                omega_step,
            },
            tanh: AuvpfTanhPath {
                z0,
                amplitude,
                center,
                width,
            },
            sine: AuvpfSinePath {
                z0: sine.z0,
                amplitude: sine.amplitude,
                wavenumber: sine.wavenumber,
            },
            line: AuvpfLinePath {
                x0: line.x0,
                z0: line.z0,
                gamma: line.gamma,
            },
            waypoints: AuvpfWaypoints {
                points: core::ptr::null(),
                count: 0,
                smooth: 1,
                reserved: 0,
            },
        }
    }
}

impl Default for AuvpfPath {
    fn default() -> Self {
        Self::default_for(AuvpfPathKind::Tanh)
    }
}

/// What the vehicle measures at one sample (SPEC §1 conventions: z down, θ nose-up).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfMeasurement {
    /// x, m (earth frame, forward).
    pub x: f64,
    /// Depth z, m, positive down.
    pub z: f64,
    /// Pitch θ, rad, nose-up positive.
    pub theta: f64,
    /// Surge velocity u, m/s.
    pub u: f64,
    /// Heave velocity w, m/s.
    pub w: f64,
    /// Pitch rate q, rad/s.
    pub q: f64,
}

impl From<AuvpfMeasurement> for Measurement {
    fn from(m: AuvpfMeasurement) -> Self {
        let AuvpfMeasurement {
            x,
            z,
            theta,
            u,
            w,
            q,
        } = m;
        Self {
            x,
            z,
            theta,
            u,
            w,
            q,
        }
    }
}

/// The saturated inputs to apply now and hold until the next sample.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfCommand {
    /// Surge force F_u, N.
    pub f_u: f64,
    /// Pitch torque F_q, N·m.
    pub f_q: f64,
}

impl From<Command> for AuvpfCommand {
    fn from(c: Command) -> Self {
        Self {
            f_u: c.f_u,
            f_q: c.f_q,
        }
    }
}

/// What `auvpf_controller_step2` writes: the inputs to apply now and hold until the
/// next sample, with the actuator commands on a vehicle that has actuators.
/// `struct_size` works as in `AuvpfTelemetry`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfCommand2 {
    /// The number of bytes the library filled: the caller's `sizeof(AuvpfCommand2)`, or
    /// the library's if that is smaller (a library older than the caller's header).
    pub struct_size: u32,
    /// 1 on a vehicle with actuators (`n_cmd` and `delta_cmd` are filled), else 0 and
    /// they are 0.
    pub has_actuators: u32,
    /// Surge force F_u, N: what `auvpf_controller_step` returns (on a vehicle with
    /// actuators the force n_cmd produces, K_T n_cmd|n_cmd|, which the observers see).
    pub f_u: f64,
    /// Pitch torque F_q, N·m (likewise: M_uuδ max(u, 0.5)² δ_cmd).
    pub f_q: f64,
    /// Propeller speed command n_cmd, rad/s (column `n_cmd`), within ±n_max.
    pub n_cmd: f64,
    /// Stern-plane angle command δ_cmd, rad (column `delta_cmd`; positive pitches the
    /// nose down), within ±δ_max.
    pub delta_cmd: f64,
}

/// `sizeof(AuvpfCommand2)` of its first version (this one), ending with `delta_cmd`.
pub(crate) const AUVPF_COMMAND2_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfCommand2, delta_cmd) + core::mem::size_of::<f64>()) as u32;

impl From<Command> for AuvpfCommand2 {
    fn from(c: Command) -> Self {
        let a = c.actuators.unwrap_or_default();
        Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            has_actuators: u32::from(c.actuators.is_some()),
            f_u: c.f_u,
            f_q: c.f_q,
            n_cmd: a.n,
            delta_cmd: a.delta,
        }
    }
}

/// What the controller computed at its last step, every field at t_k (the trajectory
/// columns of SPEC §8), written by `auvpf_controller_telemetry`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfTelemetry {
    /// The number of bytes the library filled: the caller's `sizeof(AuvpfTelemetry)`,
    /// or the library's if that is smaller (a library older than the caller's header).
    pub struct_size: u32,
    /// 1 if the observer fields (`d_u_hat` … `q_c_dot`) are filled (Controller 1),
    /// else 0 and they are 0.
    pub has_observer: u32,
    /// Virtual target x_F, m.
    pub x_f: f64,
    /// Virtual target z_F, m.
    pub z_f: f64,
    /// Along-track error x_e, m.
    pub x_e: f64,
    /// Cross-track error z_e, m.
    pub z_e: f64,
    /// Course error v_e, rad.
    pub v_e: f64,
    /// LOS angle v_LOS, rad.
    pub v_los: f64,
    /// F_u before saturation, N (column `F_u_cmd`).
    pub f_u_cmd: f64,
    /// F_q before saturation, N·m (column `F_q_cmd`).
    pub f_q_cmd: f64,
    /// Applied F_u, N.
    pub f_u: f64,
    /// Applied F_q, N·m.
    pub f_q: f64,
    /// Desired pitch rate q_d, rad/s (NaN for `pid-depth`, which has none).
    pub q_d: f64,
    /// Path parameter ω_k.
    pub omega: f64,
    /// ESO estimate d̂_u, m/s².
    pub d_u_hat: f64,
    /// ESO estimate d̂_w, m/s².
    pub d_w_hat: f64,
    /// ESO estimate d̂_q, rad/s².
    pub d_q_hat: f64,
    /// ESO estimate d̂_v, rad/s.
    pub d_v_hat: f64,
    /// NTD output q_c, rad/s.
    pub q_c: f64,
    /// NTD output q̇_c, rad/s².
    pub q_c_dot: f64,
    /// Second header version. 1 if `guidance_state` is filled (ILOS, ALOS), else 0 and
    /// it is 0.
    pub has_guidance_state: u32,
    /// Second header version. 1 if `n_cmd` and `delta_cmd` are filled (a vehicle with
    /// actuators), else 0 and they are 0.
    pub has_actuators: u32,
    /// The guidance law's state used at t_k: ILOS z_i, m (column `z_int`), ALOS α̂, rad
    /// (column `alpha_hat`).
    pub guidance_state: f64,
    /// Propeller speed command n_cmd, rad/s (column `n_cmd`).
    pub n_cmd: f64,
    /// Stern-plane angle command δ_cmd, rad (column `delta_cmd`).
    pub delta_cmd: f64,
}

/// `sizeof(AuvpfTelemetry)` of the first version of the header, which ends with
/// `q_c_dot`; the least `struct_size` accepted.
pub(crate) const AUVPF_TELEMETRY_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfTelemetry, q_c_dot) + core::mem::size_of::<f64>()) as u32;

/// `sizeof(AuvpfTelemetry)` of the second version (this one), ending with `delta_cmd`.
pub(crate) const AUVPF_TELEMETRY_SIZE_V2: u32 =
    (core::mem::offset_of!(AuvpfTelemetry, delta_cmd) + core::mem::size_of::<f64>()) as u32;

impl AuvpfTelemetry {
    /// The frozen struct filled from `ctrl`'s last step, which commanded `actuators`:
    /// the frame's telemetry, and the declared signals it has members for, by name
    /// (`d_u_hat` … `q_c_dot`, the guidance state `z_int` / `alpha_hat`). Signals without
    /// a member here are read with `auvpf_controller_signal*`.
    pub(crate) fn new(
        ctrl: &dyn Controller,
        actuators: Option<ActuatorCommand>,
        stepped: bool,
    ) -> Self {
        let t = ctrl.telemetry();
        let signals = ctrl.signals();
        let mut values = [0.0; 64];
        let n = ctrl.write_signals(&mut values);
        let value = |name: &str| signals.position(name).filter(|&i| i < n).map(|i| values[i]);
        let observer = stepped && value("d_u_hat").is_some();
        let guidance_state = signals
            .guidance
            .first()
            .and_then(|s| value(s.name))
            .filter(|_| stepped);
        let a = actuators.unwrap_or_default();
        Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            has_observer: u32::from(observer),
            x_f: t.x_f,
            z_f: t.z_f,
            x_e: t.x_e,
            z_e: t.z_e,
            v_e: t.v_e,
            v_los: t.v_los,
            f_u_cmd: t.f_u_cmd,
            f_q_cmd: t.f_q_cmd,
            f_u: t.f_u,
            f_q: t.f_q,
            q_d: t.q_d,
            omega: t.omega,
            d_u_hat: value("d_u_hat").unwrap_or(0.0),
            d_w_hat: value("d_w_hat").unwrap_or(0.0),
            d_q_hat: value("d_q_hat").unwrap_or(0.0),
            d_v_hat: value("d_v_hat").unwrap_or(0.0),
            q_c: value("q_c").unwrap_or(0.0),
            q_c_dot: value("q_c_dot").unwrap_or(0.0),
            has_guidance_state: u32::from(guidance_state.is_some()),
            has_actuators: u32::from(actuators.is_some()),
            guidance_state: guidance_state.unwrap_or(0.0),
            n_cmd: a.n,
            delta_cmd: a.delta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auvpf_core::allocation::FinPropeller;
    use auvpf_core::controller::{BacksteppingParams, EsoNtdParams, FuzzySmcParams};

    #[test]
    fn defaults_are_the_cores_table4_sets() {
        let c = AuvpfConfig::default_for(AuvpfControllerKind::EsoNtdBackstepping);
        let common = crate::handle::common(&c).unwrap();
        let p = EsoNtdParams::table4();
        assert_eq!(common, p.common);
        assert_eq!(EsoParams::from(c.eso), p.eso);
        assert_eq!(NtdParams::from(c.ntd), p.ntd);
        assert_eq!(common, BacksteppingParams::table4().common);
        assert_eq!(SmcParams::from(c.smc), FuzzySmcParams::table4().smc);
        assert_eq!(PidGains::from(c.pid), PidGains::paper_vehicle());
        assert_eq!(common.guidance, GuidanceParams::DEFAULT);
        assert_eq!(common.allocation, None);
        assert_eq!(c.struct_size as usize, core::mem::size_of::<AuvpfConfig>());
    }

    #[test]
    fn remus_defaults_are_prestero_and_spec_section_10() {
        let c = AuvpfConfig::default_for_vehicle(
            AuvpfControllerKind::PidDepth,
            AuvpfVehicleKind::Remus100,
        );
        let common = crate::handle::common(&c).unwrap();
        assert_eq!(common.vehicle, Remus100::PRESTERO.nominal_model(1.5));
        assert_eq!(
            common.allocation,
            Some(FinPropeller::new(&Remus100::PRESTERO, &FinPropellerParams::REMUS100).unwrap())
        );
        assert_eq!((common.gains.u_d, common.gains.delta), (1.5, 3.2));
        assert_eq!(PidGains::from(c.pid), PidGains::MSS_REMUS100);
        // Only the vehicle-dependent members differ from the paper's defaults.
        let paper = AuvpfConfig::default_for(AuvpfControllerKind::PidDepth);
        assert_eq!((c.eso, c.ntd, c.smc), (paper.eso, paper.ntd, paper.smc));
        assert_eq!((c.limits, c.sample_time), (paper.limits, paper.sample_time));
        assert_eq!(c.actuators, paper.actuators);
        assert_eq!(
            (c.guidance.kind, c.guidance.delta_min, c.guidance.delta_max),
            (0, 1.6, 6.4)
        );
    }

    #[test]
    fn conversions_round_trip() {
        let pid = PidGains {
            reference_filter: false,
            ..PidGains::MSS_REMUS100
        };
        assert_eq!(PidGains::from(AuvpfPid::from(pid)), pid);
        assert_eq!(AuvpfPid::from(pid).reference_filter, 0);
        let a = FinPropellerParams {
            n_max: 123.0,
            ..FinPropellerParams::REMUS100
        };
        assert_eq!(FinPropellerParams::from(AuvpfActuators::from(a)), a);
        for kind in AuvpfGuidanceKind::all() {
            let g = GuidanceParams {
                kind: kind.core(),
                kappa: 0.7,
                alpha_hat0: 0.01,
                ..GuidanceParams::DEFAULT
            };
            let c = AuvpfGuidance::from(g);
            assert_eq!(c.kind, kind as u32);
            assert_eq!(c.params(kind), g);
        }
    }

    #[test]
    fn header_version_sizes() {
        // What a program compiled against the first header passes as struct_size:
        // 4 u32 + 37 f64; 2 u32 + 18 f64; 2 u32 + 13 f64 + the waypoints member.
        // Appending a field grows sizeof but must leave these numbers alone.
        assert_eq!(AUVPF_CONFIG_SIZE_V1, 312);
        assert_eq!(AUVPF_TELEMETRY_SIZE_V1, 152);
        let ptr = core::mem::size_of::<usize>() as u32;
        assert_eq!(AUVPF_PATH_SIZE_V1, 8 + 13 * 8 + 2 * ptr + 8);
        // The second: + actuators (5 f64), guidance (2 u32 + 8 f64), pid (2 u32 + 10 f64);
        // telemetry + 2 u32 + 3 f64. AuvpfPath is unchanged.
        assert_eq!(AUVPF_CONFIG_SIZE_V2, 312 + 40 + 72 + 88);
        assert_eq!(AUVPF_TELEMETRY_SIZE_V2, 152 + 8 + 24);
        assert_eq!(AUVPF_COMMAND2_SIZE_V1, 8 + 4 * 8);
        // This version is the second one.
        assert_eq!(core::mem::size_of::<AuvpfConfig>(), 512);
        assert_eq!(core::mem::size_of::<AuvpfTelemetry>(), 184);
        assert_eq!(core::mem::size_of::<AuvpfCommand2>(), 40);
        assert_eq!(core::mem::size_of::<AuvpfPath>() as u32, AUVPF_PATH_SIZE_V1);
        // The first version's members kept their offsets.
        assert_eq!(core::mem::offset_of!(AuvpfConfig, smc), 312 - 56);
        assert_eq!(core::mem::offset_of!(AuvpfTelemetry, q_c_dot), 144);
    }

    #[test]
    fn kinds_round_trip_and_unknown_numbers_are_none() {
        for n in 0..4 {
            assert_eq!(AuvpfControllerKind::from_u32(n).unwrap() as u32, n);
        }
        for n in 0..5 {
            assert_eq!(AuvpfPathKind::from_u32(n).unwrap() as u32, n);
        }
        for n in 0..2 {
            assert_eq!(AuvpfVehicleKind::from_u32(n).unwrap() as u32, n);
        }
        for n in 0..3 {
            let k = AuvpfGuidanceKind::from_u32(n).unwrap();
            assert_eq!(k as u32, n);
            assert_eq!(AuvpfGuidanceKind::of(k.core()), k);
        }
        assert_eq!(AuvpfControllerKind::from_u32(4), None);
        assert_eq!(AuvpfPathKind::from_u32(u32::MAX), None);
        assert_eq!(AuvpfVehicleKind::from_u32(2), None);
        assert_eq!(AuvpfGuidanceKind::from_u32(3), None);
    }
}
