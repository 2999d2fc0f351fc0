//! The C structs and enums of the first and second versions of `auvpf.h`, frozen: their
//! layout never changes (members are only ever appended, under a new `struct_size`),
//! and they are a shim over the scenario keys. `config_members` and `path_members`
//! pair each number of a struct with its key, once: a struct becomes a scenario (the
//! registry's defaults for its vehicle with its members written over them) and a
//! scenario becomes a struct by that one table, so neither defaults nor paths nor
//! parameter checks are written here. A parameter that joins the simulator after these
//! structs froze is reached by key (`auvpf_config_set`), never by a new member.
//!
//! Kinds that C passes *in* (`AuvpfConfig.controller`, `AuvpfPath.kind`, …) are plain
//! `uint32_t` fields: a C enum may hold any integer, and a Rust enum that receives an
//! undeclared value is undefined behaviour, so the library checks the number and refuses
//! an unknown one. The enums below give the numbers their names.

use auvpf_core::controller::Controller;
use auvpf_core::guidance::GuidanceKind;
use auvpf_core::state::{ActuatorCommand, Command, Measurement};
use auvpf_sim::scenario::{
    ControllerKind, PaperVehicle, PathConfig, Remus100Vehicle, Scenario, VehicleConfig,
};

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
    /// A finite measurement the controller cannot use: it would make a command or an
    /// internal state non-finite (the key names the signal, `F_u_cmd`, `d_u_hat`). The
    /// command is zero and the controller's state is unchanged.
    UnusableMeasurement = 6,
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

    /// The registry's kind with this number (the numbers are frozen; kinds registered
    /// later are chosen by name, `controller.kind`, through `auvpf_config_set_text`).
    pub fn kind(self) -> ControllerKind {
        match self {
            Self::EsoNtdBackstepping => ControllerKind::EsoNtdBackstepping,
            Self::Backstepping => ControllerKind::Backstepping,
            Self::FuzzySmc => ControllerKind::FuzzySmc,
            Self::PidDepth => ControllerKind::PidDepth,
        }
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

    /// The registry's preset with this number, with its defaults.
    pub fn preset(self) -> VehicleConfig {
        match self {
            Self::Paper => VehicleConfig::Paper(PaperVehicle::default()),
            Self::Remus100 => VehicleConfig::Remus100(Remus100Vehicle::default()),
        }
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

    /// The guidance law's kind in the core (`controller.guidance.kind`).
    pub fn core(self) -> GuidanceKind {
        match self {
            Self::Los => GuidanceKind::Los,
            Self::Ilos => GuidanceKind::Ilos,
            Self::Alos => GuidanceKind::Alos,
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
    /// Every kind, in number order.
    pub fn all() -> [Self; 5] {
        [
            Self::Step,
            Self::Tanh,
            Self::Sine,
            Self::Line,
            Self::Waypoints,
        ]
    }

    /// The kind with number `n`, if there is one.
    pub fn from_u32(n: u32) -> Option<Self> {
        Self::all().into_iter().find(|k| *k as u32 == n)
    }

    /// The registry's path kind with this number, with its defaults (the paper's).
    pub fn path(self) -> PathConfig {
        match self {
            Self::Step => PathConfig::Step(Default::default()),
            Self::Tanh => PathConfig::Tanh(Default::default()),
            Self::Sine => PathConfig::Sine(Default::default()),
            Self::Line => PathConfig::Line(Default::default()),
            Self::Waypoints => PathConfig::Waypoints(Default::default()),
        }
    }
}

/// The controller's nominal vehicle model (Table 2, SPEC §2): each member is the key
/// `vehicle.<member>` (`b` is `vehicle.B`, `l` is `vehicle.L`), SI units.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfVehicle {
    pub m11: f64, pub m22: f64, pub m33: f64, pub d11: f64, pub d22: f64, pub d33: f64,
    pub du2: f64, pub du3: f64, pub dw2: f64, pub dw3: f64, pub dq2: f64, pub dq3: f64,
    pub b: f64, pub l: f64,
}

/// Force and torque limits: `f_u` is `vehicle.limits.F_u` (N), `f_q` is
/// `vehicle.limits.F_q` (N·m).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfLimits { pub f_u: f64, pub f_q: f64 }

/// The gains every controller shares (Tables 3 and 4): each member is
/// `controller.<member>`: u_d (m/s), delta (m), k1 … k4 (1/s).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfGains { pub u_d: f64, pub delta: f64, pub k1: f64, pub k2: f64, pub k3: f64, pub k4: f64 }

/// ESO bandwidths (Eq. 6), rad/s: `controller.eso.omega1` … `omega4` (Controller 1).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfEso { pub omega1: f64, pub omega2: f64, pub omega3: f64, pub omega4: f64 }

/// NTD parameters (Eq. 15): `controller.ntd.r` (rad/s³), `controller.ntd.h` (s).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfNtd { pub r: f64, pub h: f64 }

/// Fuzzy sliding-mode parameters (SPEC §6, Controller 3): each member is
/// `controller.smc.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfSmc {
    pub eta_u: f64, pub eta_q: f64, pub phi_u: f64, pub phi_q: f64,
    pub phi_dot_u: f64, pub phi_dot_q: f64, pub lambda: f64,
}

/// Propeller and stern-plane dynamics and limits (SPEC §10), a vehicle with actuators
/// only: `t_n` is `vehicle.actuators.T_n` (s), `t_delta` is `vehicle.actuators.T_delta`
/// (s), the others `vehicle.actuators.<member>` (rad, rad/s, rad/s).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfActuators {
    pub t_n: f64, pub t_delta: f64, pub delta_max: f64, pub delta_rate_max: f64, pub n_max: f64,
}

/// The guidance law (SPEC §12): `kind` is an `AuvpfGuidanceKind`
/// (`controller.guidance.kind`), `reserved` must be 0, every number is
/// `controller.guidance.<member>`. Only the chosen law's members are read and checked.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfGuidance {
    pub kind: u32, pub reserved: u32,
    pub kappa: f64, pub z_int0: f64, pub gamma: f64, pub bound: f64, pub alpha_hat0: f64,
    pub gamma_delta: f64, pub delta_min: f64, pub delta_max: f64,
}

/// `pid-depth` gains (SPEC §13): `reference_filter` (non-zero: true) is
/// `controller.pid.reference_filter`, `reserved` must be 0, every number is
/// `controller.pid.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfPid {
    pub reference_filter: u32, pub reserved: u32,
    pub omega_ref: f64, pub k_pz: f64, pub t_z: f64, pub k_ptheta: f64, pub k_dtheta: f64,
    pub k_itheta: f64, pub delta_max: f64, pub k_pu: f64, pub k_iu: f64,
    pub fin_effectiveness: f64,
}

/// Everything a controller is made of except its path. Fill it with
/// `auvpf_config_default()` (the paper's vehicle) or
/// `auvpf_config_default_for_vehicle()`, then change what differs. For parameters this
/// struct has no member for, build from a scenario instead (`auvpf_scenario_new`,
/// `auvpf_config_set`, `auvpf_controller_from_scenario`).
///
/// `struct_size` makes the struct extensible: fields are only ever appended, the
/// library reads `struct_size` bytes and takes the defaults for the rest, so a program
/// compiled against an older `auvpf.h` keeps working with a newer library. The first
/// header's struct ended with `smc` (312 bytes); `actuators`, `guidance` and `pid` were
/// appended in the second (512 bytes): an older program gets those of
/// `auvpf_config_default`, so plain LOS guidance on the paper's vehicle.
///
/// `controller` is an `AuvpfControllerKind` (key `controller.kind`), `vehicle_kind` an
/// `AuvpfVehicleKind` (`vehicle.preset`), `reserved` must be 0, `sample_time` is the
/// sample period T (s), `omega0` the path parameter at the first sample
/// (`initial.omega`). `eso` and `ntd` are read by Controller 1 only, `smc` by
/// Controller 3, `pid` by `pid-depth`, `actuators` on a vehicle with actuators only;
/// `limits` saturate every command (before the allocation on a vehicle with actuators).
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfConfig {
    pub struct_size: u32,
    pub controller: u32,
    pub vehicle_kind: u32,
    pub reserved: u32,
    pub sample_time: f64,
    pub omega0: f64,
    pub vehicle: AuvpfVehicle,
    pub limits: AuvpfLimits,
    pub gains: AuvpfGains,
    pub eso: AuvpfEso,
    pub ntd: AuvpfNtd,
    pub smc: AuvpfSmc,
    /// Second header version.
    pub actuators: AuvpfActuators,
    /// Second header version.
    pub guidance: AuvpfGuidance,
    /// Second header version.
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

/// A number of a frozen struct: its member (`gains.delta`), its scenario key
/// (`controller.delta`) and where it is.
#[derive(Clone, Copy)]
pub(crate) struct Member<T> {
    /// The member as C writes it, from the struct (`gains.delta`).
    pub(crate) member: &'static str,
    /// The scenario key.
    pub(crate) key: &'static str,
    /// The member in a struct.
    pub(crate) at: fn(&mut T) -> &mut f64,
}

/// Members of one nested struct `$s` of `$t` under the key prefix `$prefix`: each
/// member name is its key's last segment, or `member as "Key"`.
macro_rules! members {
    ($t:ty, $s:ident => $prefix:literal: $( $m:ident $(as $k:literal)? ),* $(,)?) => {
        [$( Member::<$t> {
            member: concat!(stringify!($s), ".", stringify!($m)),
            key: concat!($prefix, ".", members!(@key $m $($k)?)),
            at: |c| &mut c.$s.$m,
        } ),*]
    };
    (@key $m:ident $k:literal) => { $k };
    (@key $m:ident) => { stringify!($m) };
}

/// Every number of [`AuvpfConfig`] with its key: the whole shim between the frozen
/// struct and the scenario (the kinds, `reserved` and the flags are converted in
/// [`to_scenario`] and [`AuvpfConfig::from_scenario`]).
pub(crate) fn config_members() -> Vec<Member<AuvpfConfig>> {
    let mut m = vec![
        Member::<AuvpfConfig> {
            member: "sample_time",
            key: "sample_time",
            at: |c| &mut c.sample_time,
        },
        Member {
            member: "omega0",
            key: "initial.omega",
            at: |c| &mut c.omega0,
        },
    ];
    m.extend(
        members!(AuvpfConfig, vehicle => "vehicle": m11, m22, m33, d11, d22, d33, du2,
        du3, dw2, dw3, dq2, dq3, b as "B", l as "L"),
    );
    m.extend(members!(AuvpfConfig, limits => "vehicle.limits": f_u as "F_u", f_q as "F_q"));
    m.extend(members!(AuvpfConfig, gains => "controller": u_d, delta, k1, k2, k3, k4));
    m.extend(members!(AuvpfConfig, eso => "controller.eso": omega1, omega2, omega3, omega4));
    m.extend(members!(AuvpfConfig, ntd => "controller.ntd": r, h));
    m.extend(
        members!(AuvpfConfig, smc => "controller.smc": eta_u, eta_q, phi_u, phi_q,
        phi_dot_u, phi_dot_q, lambda),
    );
    m.extend(
        members!(AuvpfConfig, actuators => "vehicle.actuators": t_n as "T_n",
        t_delta as "T_delta", delta_max, delta_rate_max, n_max),
    );
    m.extend(
        members!(AuvpfConfig, guidance => "controller.guidance": kappa, z_int0, gamma,
        bound, alpha_hat0, gamma_delta, delta_min, delta_max),
    );
    m.extend(
        members!(AuvpfConfig, pid => "controller.pid": omega_ref, k_pz, t_z, k_ptheta,
        k_dtheta, k_itheta, delta_max, k_pu, k_iu, fin_effectiveness),
    );
    m
}

/// The `AuvpfConfig` member (from the struct: `gains.delta`) that holds `key`, if any.
pub(crate) fn config_member(key: &str) -> Option<&'static str> {
    match key {
        "controller.kind" => Some("controller"),
        "vehicle.preset" => Some("vehicle_kind"),
        "controller.guidance.kind" => Some("guidance.kind"),
        "controller.pid.reference_filter" => Some("pid.reference_filter"),
        _ => config_members()
            .into_iter()
            .find(|m| m.key == key)
            .map(|m| m.member),
    }
}

impl AuvpfConfig {
    /// Table 4 (the scenarios' default gains), the Table 2 vehicle, T = 1 ms, the SPEC
    /// §6 sliding-mode defaults, for `controller`.
    pub fn default_for(controller: AuvpfControllerKind) -> Self {
        Self::default_for_vehicle(controller, AuvpfVehicleKind::Paper)
    }

    /// The defaults of a scenario on `vehicle` (the simulator's `Scenario::on_vehicle`)
    /// for `controller`. A member the vehicle has no key for (`actuators` on the paper's
    /// vehicle) takes the value of the first vehicle that has one (SPEC §10's actuators).
    pub fn default_for_vehicle(controller: AuvpfControllerKind, vehicle: AuvpfVehicleKind) -> Self {
        let mut s = Scenario::on_vehicle(vehicle.preset());
        s.controller.kind = controller.kind();
        let mut c = Self::from_scenario(&s);
        c.controller = controller as u32;
        c.vehicle_kind = vehicle as u32;
        c
    }

    /// The struct of scenario `s`: each member from its key; a member `s` has no key for
    /// from the first vehicle preset that has one. The controller and vehicle numbers
    /// are those of `s`'s kinds if they have one, else 0 (the caller sets them).
    pub(crate) fn from_scenario(s: &Scenario) -> Self {
        let tables: Vec<toml::Table> = std::iter::once(s.clone())
            .chain(
                AuvpfVehicleKind::all()
                    .into_iter()
                    .map(|v| Scenario::on_vehicle(v.preset())),
            )
            .map(|s| table_of(&s))
            .collect();
        let number = |key: &str| {
            tables
                .iter()
                .find_map(|t| auvpf_sim::keys::get(t, key).and_then(toml::Value::as_float))
                .unwrap_or(0.0)
        };
        let mut c = Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            controller: AuvpfControllerKind::all()
                .into_iter()
                .find(|k| k.kind() == s.controller.kind)
                .map_or(0, |k| k as u32),
            vehicle_kind: AuvpfVehicleKind::all()
                .into_iter()
                .find(|v| v.preset().preset() == s.vehicle.preset())
                .map_or(0, |v| v as u32),
            reserved: 0,
            sample_time: 0.0,
            omega0: 0.0,
            vehicle: AuvpfVehicle::default(),
            limits: AuvpfLimits::default(),
            gains: AuvpfGains::default(),
            eso: AuvpfEso::default(),
            ntd: AuvpfNtd::default(),
            smc: AuvpfSmc::default(),
            actuators: AuvpfActuators::default(),
            guidance: AuvpfGuidance {
                kind: AuvpfGuidanceKind::all()
                    .into_iter()
                    .find(|k| k.core() == s.controller.guidance.kind)
                    .map_or(0, |k| k as u32),
                ..AuvpfGuidance::default()
            },
            pid: AuvpfPid {
                reference_filter: u32::from(s.controller.pid.reference_filter),
                ..AuvpfPid::default()
            },
        };
        for m in config_members() {
            *(m.at)(&mut c) = number(m.key);
        }
        c
    }
}

impl Default for AuvpfConfig {
    fn default() -> Self {
        Self::default_for(AuvpfControllerKind::EsoNtdBackstepping)
    }
}

/// The resolved scenario `s` as a TOML table (every key with its value).
pub(crate) fn table_of(s: &Scenario) -> toml::Table {
    match toml::Value::try_from(s) {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    }
}

/// Eq. (33): `z_before`, `z_after`, `omega_step` (m), keys `path.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfStepPath { pub z_before: f64, pub z_after: f64, pub omega_step: f64 }

/// Eq. (36): z_F = z0[1 + amplitude·tanh((ω − center)/width)]; keys `path.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfTanhPath { pub z0: f64, pub amplitude: f64, pub center: f64, pub width: f64 }

/// §5.3: z_F = z0 + amplitude·sin(wavenumber·ω); keys `path.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfSinePath { pub z0: f64, pub amplitude: f64, pub wavenumber: f64 }

/// A straight line through (x0, z0) m with elevation γ rad (positive climbing); keys
/// `path.<member>`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfLinePath { pub x0: f64, pub z0: f64, pub gamma: f64 }

/// One waypoint (earth frame, z down), m: an element `[x, z]` of `path.points`.
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfWaypoint { pub x: f64, pub z: f64 }

/// A path through `count` waypoints at `points` (key `path.points`; at least 2,
/// consecutive ones distinct, at most `AUVPF_MAX_WAYPOINTS`), parameterised by chord
/// length; `smooth` non-zero fits a natural cubic spline, 0 joins straight legs
/// (`path.smooth`); `reserved` must be 0. The library copies the points when the
/// controller is created; the array may be freed afterwards.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfWaypoints {
    pub points: *const AuvpfWaypoint,
    pub count: usize,
    pub smooth: u32,
    pub reserved: u32,
}

/// A path description: `kind` (an `AuvpfPathKind`, key `path.kind`) says which member
/// is read; the others are ignored. Fill it with `auvpf_path_default()` (the paper's
/// parameters), then change what differs. `struct_size` works as in `AuvpfConfig`.
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvpfPath {
    pub struct_size: u32,
    pub kind: u32,
    pub step: AuvpfStepPath,
    pub tanh: AuvpfTanhPath,
    pub sine: AuvpfSinePath,
    pub line: AuvpfLinePath,
    pub waypoints: AuvpfWaypoints,
}

/// `sizeof(AuvpfPath)` of the first version of the header, which ends with
/// `waypoints` (its size depends on the pointer width); the least `struct_size`
/// accepted.
pub(crate) const AUVPF_PATH_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfPath, waypoints) + core::mem::size_of::<AuvpfWaypoints>()) as u32;

/// The members of each path kind's struct with their keys (`path.<member>`).
pub(crate) fn path_members(kind: AuvpfPathKind) -> Vec<Member<AuvpfPath>> {
    match kind {
        AuvpfPathKind::Step => {
            members!(AuvpfPath, step => "path": z_before, z_after, omega_step).to_vec()
        }
        AuvpfPathKind::Tanh => {
            members!(AuvpfPath, tanh => "path": z0, amplitude, center, width).to_vec()
        }
        AuvpfPathKind::Sine => {
            members!(AuvpfPath, sine => "path": z0, amplitude, wavenumber).to_vec()
        }
        AuvpfPathKind::Line => members!(AuvpfPath, line => "path": x0, z0, gamma).to_vec(),
        AuvpfPathKind::Waypoints => Vec::new(),
    }
}

impl AuvpfPath {
    /// Every kind's default parameters (the registry's: the paper's), `kind` selected;
    /// no waypoints, smooth.
    pub fn default_for(kind: AuvpfPathKind) -> Self {
        let mut p = Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            kind: kind as u32,
            step: AuvpfStepPath::default(),
            tanh: AuvpfTanhPath::default(),
            sine: AuvpfSinePath::default(),
            line: AuvpfLinePath::default(),
            waypoints: AuvpfWaypoints {
                points: core::ptr::null(),
                count: 0,
                smooth: 1,
                reserved: 0,
            },
        };
        for k in AuvpfPathKind::all() {
            let table = match toml::Value::try_from(k.path()) {
                Ok(toml::Value::Table(t)) => t,
                _ => toml::Table::new(),
            };
            for m in path_members(k) {
                let key = m.key.trim_start_matches("path.");
                *(m.at)(&mut p) = table
                    .get(key)
                    .and_then(toml::Value::as_float)
                    .unwrap_or(0.0);
            }
        }
        p
    }
}

impl Default for AuvpfPath {
    fn default() -> Self {
        Self::default_for(AuvpfPathKind::Tanh)
    }
}

/// What the vehicle measures at one sample (SPEC §1 conventions): x (m, forward), z
/// (m, depth, positive down), theta (rad, nose-up), u, w (m/s, body), q (rad/s).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfMeasurement { pub x: f64, pub z: f64, pub theta: f64, pub u: f64, pub w: f64, pub q: f64 }

impl From<AuvpfMeasurement> for Measurement {
    fn from(m: AuvpfMeasurement) -> Self {
        Self::from_values([m.x, m.z, m.theta, m.u, m.w, m.q])
    }
}

impl From<Measurement> for AuvpfMeasurement {
    fn from(m: Measurement) -> Self {
        let [x, z, theta, u, w, q] = m.values();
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
