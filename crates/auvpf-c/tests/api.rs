//! The C API as C sees it: every entry point called through its `extern "C"` symbol,
//! with the contracts of the header (statuses, messages naming the key, NULLs, non-finite
//! input, struct sizes) and bit-for-bit agreement with the core it wraps.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use auvpf_c::*;
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, EsoNtdBackstepping, EsoNtdParams, FuzzySmc, FuzzySmcParams,
    PidDepth, PidDepthParams, PidGains,
};
use auvpf_core::path::{
    fit_waypoints, CubicSegment, LinePath, Path, SinePath, SplinePath, StepPath, TanhPath,
};
use core::mem::size_of;
use core::ptr;
use std::ffi::CStr;

use crate::common::*;

/// Every controller kind.
fn kinds() -> [AuvpfControllerKind; 4] {
    AuvpfControllerKind::all()
}

/// Every f64 member of `AuvpfConfig`: its C name, its core key, and where it is.
type Member = (&'static str, &'static str, fn(&mut AuvpfConfig) -> &mut f64);

fn config_members() -> Vec<Member> {
    vec![
        ("sample_time", "sample_time", |c| &mut c.sample_time),
        ("omega0", "initial.omega", |c| &mut c.omega0),
        ("vehicle.m11", "vehicle.m11", |c| &mut c.vehicle.m11),
        ("vehicle.m22", "vehicle.m22", |c| &mut c.vehicle.m22),
        ("vehicle.m33", "vehicle.m33", |c| &mut c.vehicle.m33),
        ("vehicle.d11", "vehicle.d11", |c| &mut c.vehicle.d11),
        ("vehicle.d22", "vehicle.d22", |c| &mut c.vehicle.d22),
        ("vehicle.d33", "vehicle.d33", |c| &mut c.vehicle.d33),
        ("vehicle.du2", "vehicle.du2", |c| &mut c.vehicle.du2),
        ("vehicle.du3", "vehicle.du3", |c| &mut c.vehicle.du3),
        ("vehicle.dw2", "vehicle.dw2", |c| &mut c.vehicle.dw2),
        ("vehicle.dw3", "vehicle.dw3", |c| &mut c.vehicle.dw3),
        ("vehicle.dq2", "vehicle.dq2", |c| &mut c.vehicle.dq2),
        ("vehicle.dq3", "vehicle.dq3", |c| &mut c.vehicle.dq3),
        ("vehicle.b", "vehicle.B", |c| &mut c.vehicle.b),
        ("vehicle.l", "vehicle.L", |c| &mut c.vehicle.l),
        ("limits.f_u", "vehicle.limits.F_u", |c| &mut c.limits.f_u),
        ("limits.f_q", "vehicle.limits.F_q", |c| &mut c.limits.f_q),
        ("gains.u_d", "controller.u_d", |c| &mut c.gains.u_d),
        ("gains.delta", "controller.delta", |c| &mut c.gains.delta),
        ("gains.k1", "controller.k1", |c| &mut c.gains.k1),
        ("gains.k2", "controller.k2", |c| &mut c.gains.k2),
        ("gains.k3", "controller.k3", |c| &mut c.gains.k3),
        ("gains.k4", "controller.k4", |c| &mut c.gains.k4),
        ("eso.omega1", "controller.eso.omega1", |c| &mut c.eso.omega1),
        ("eso.omega2", "controller.eso.omega2", |c| &mut c.eso.omega2),
        ("eso.omega3", "controller.eso.omega3", |c| &mut c.eso.omega3),
        ("eso.omega4", "controller.eso.omega4", |c| &mut c.eso.omega4),
        ("ntd.r", "controller.ntd.r", |c| &mut c.ntd.r),
        ("ntd.h", "controller.ntd.h", |c| &mut c.ntd.h),
        ("smc.eta_u", "controller.smc.eta_u", |c| &mut c.smc.eta_u),
        ("smc.eta_q", "controller.smc.eta_q", |c| &mut c.smc.eta_q),
        ("smc.phi_u", "controller.smc.phi_u", |c| &mut c.smc.phi_u),
        ("smc.phi_q", "controller.smc.phi_q", |c| &mut c.smc.phi_q),
        ("smc.phi_dot_u", "controller.smc.phi_dot_u", |c| {
            &mut c.smc.phi_dot_u
        }),
        ("smc.phi_dot_q", "controller.smc.phi_dot_q", |c| {
            &mut c.smc.phi_dot_q
        }),
        ("smc.lambda", "controller.smc.lambda", |c| &mut c.smc.lambda),
        // The second header version's members.
        ("actuators.t_n", "vehicle.actuators.T_n", |c| {
            &mut c.actuators.t_n
        }),
        ("actuators.t_delta", "vehicle.actuators.T_delta", |c| {
            &mut c.actuators.t_delta
        }),
        ("actuators.delta_max", "vehicle.actuators.delta_max", |c| {
            &mut c.actuators.delta_max
        }),
        (
            "actuators.delta_rate_max",
            "vehicle.actuators.delta_rate_max",
            |c| &mut c.actuators.delta_rate_max,
        ),
        ("actuators.n_max", "vehicle.actuators.n_max", |c| {
            &mut c.actuators.n_max
        }),
        ("guidance.kappa", "controller.guidance.kappa", |c| {
            &mut c.guidance.kappa
        }),
        ("guidance.z_int0", "controller.guidance.z_int0", |c| {
            &mut c.guidance.z_int0
        }),
        ("guidance.gamma", "controller.guidance.gamma", |c| {
            &mut c.guidance.gamma
        }),
        ("guidance.bound", "controller.guidance.bound", |c| {
            &mut c.guidance.bound
        }),
        (
            "guidance.alpha_hat0",
            "controller.guidance.alpha_hat0",
            |c| &mut c.guidance.alpha_hat0,
        ),
        (
            "guidance.gamma_delta",
            "controller.guidance.gamma_delta",
            |c| &mut c.guidance.gamma_delta,
        ),
        ("guidance.delta_min", "controller.guidance.delta_min", |c| {
            &mut c.guidance.delta_min
        }),
        ("guidance.delta_max", "controller.guidance.delta_max", |c| {
            &mut c.guidance.delta_max
        }),
        ("pid.omega_ref", "controller.pid.omega_ref", |c| {
            &mut c.pid.omega_ref
        }),
        ("pid.k_pz", "controller.pid.k_pz", |c| &mut c.pid.k_pz),
        ("pid.t_z", "controller.pid.t_z", |c| &mut c.pid.t_z),
        ("pid.k_ptheta", "controller.pid.k_ptheta", |c| {
            &mut c.pid.k_ptheta
        }),
        ("pid.k_dtheta", "controller.pid.k_dtheta", |c| {
            &mut c.pid.k_dtheta
        }),
        ("pid.k_itheta", "controller.pid.k_itheta", |c| {
            &mut c.pid.k_itheta
        }),
        ("pid.delta_max", "controller.pid.delta_max", |c| {
            &mut c.pid.delta_max
        }),
        ("pid.k_pu", "controller.pid.k_pu", |c| &mut c.pid.k_pu),
        ("pid.k_iu", "controller.pid.k_iu", |c| &mut c.pid.k_iu),
        (
            "pid.fin_effectiveness",
            "controller.pid.fin_effectiveness",
            |c| &mut c.pid.fin_effectiveness,
        ),
    ]
}

/// A named change to a configuration.
type SetUp = (&'static str, fn(&mut AuvpfConfig));

/// The guidance set-ups under which each guidance member is read: plain LOS, ILOS,
/// ALOS, and LOS with the error-dependent look-ahead.
fn guidance_variants() -> [SetUp; 4] {
    [
        ("los", |_| {}),
        ("ilos", |c| c.guidance.kind = AuvpfGuidanceKind::Ilos as u32),
        ("alos", |c| c.guidance.kind = AuvpfGuidanceKind::Alos as u32),
        ("lookahead", |c| c.guidance.gamma_delta = 0.1),
    ]
}

/// Whether a controller of `kind` on `vehicle` with guidance `variant` reads `member`.
fn reads(
    member: &str,
    kind: AuvpfControllerKind,
    vehicle: AuvpfVehicleKind,
    variant: &str,
) -> bool {
    match member.split_once('.').map_or(member, |(group, _)| group) {
        "eso" | "ntd" => kind == AuvpfControllerKind::EsoNtdBackstepping,
        "smc" => kind == AuvpfControllerKind::FuzzySmc,
        "pid" => kind == AuvpfControllerKind::PidDepth,
        "actuators" => vehicle == AuvpfVehicleKind::Remus100,
        "guidance" => match member {
            "guidance.kappa" | "guidance.z_int0" => variant == "ilos",
            "guidance.gamma" | "guidance.bound" | "guidance.alpha_hat0" => variant == "alos",
            "guidance.delta_min" | "guidance.delta_max" => variant == "lookahead",
            _ => true, // gamma_delta decides whether the look-ahead varies
        },
        _ => true,
    }
}

#[test]
fn every_config_member_that_a_controller_reads_is_checked_and_named() {
    // 8 u32 and 60 f64: the list above is every float member.
    assert_eq!(
        config_members().len() * 8 + 32,
        size_of::<AuvpfConfig>(),
        "a member is missing from config_members()"
    );
    let p = path(AuvpfPathKind::Tanh);
    let mut refusals = 0;
    for vehicle in AuvpfVehicleKind::all() {
        for kind in kinds() {
            for (variant, set_up) in guidance_variants() {
                let mut base = config_on(kind, vehicle);
                set_up(&mut base);
                assert!(Handle::new(&base, &p).is_ok(), "{kind:?} {variant}");
                for (member, key, at) in config_members() {
                    let reads = reads(member, kind, vehicle, variant);
                    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                        let mut cfg = base;
                        *at(&mut cfg) = bad;
                        let what = format!("{kind:?} on {vehicle:?}, {variant}, {member}");
                        // A member the kind does not read is ignored, whatever its
                        // value, unless it is not a number at all: the scenario the
                        // struct describes refuses every non-finite number, as a
                        // scenario file does (a member the vehicle has no key for, the
                        // paper's `actuators`, is not part of it).
                        if !reads {
                            let mut finite = base;
                            *at(&mut finite) = -1e9;
                            assert!(Handle::new(&finite, &p).is_ok(), "{what} is ignored");
                        }
                        if !reads
                            && vehicle == AuvpfVehicleKind::Paper
                            && member.starts_with("actuators.")
                        {
                            assert!(Handle::new(&cfg, &p).is_ok(), "{what} is not a key");
                            continue;
                        }
                        let (status, k, msg) = refused(&cfg, &p);
                        assert_eq!(status, AuvpfStatus::InvalidArgument, "{what}");
                        assert_eq!(k, key, "{what}: {msg}");
                        assert!(
                            msg.starts_with(&format!("AuvpfConfig.{member}: `{key}`: ")),
                            "{what}: {msg}"
                        );
                        assert!(msg.contains("must be a finite number"), "{msg}");
                        refusals += 1;
                    }
                }
            }
        }
    }
    // Each member is read somewhere: none escapes the check by never being read.
    for (member, ..) in config_members() {
        assert!(
            AuvpfVehicleKind::all()
                .iter()
                .any(|v| kinds().iter().any(|k| {
                    guidance_variants()
                        .iter()
                        .any(|(g, _)| reads(member, *k, *v, g))
                })),
            "{member} is never read"
        );
    }
    assert!(refusals > 3000, "{refusals}");
}

#[test]
fn out_of_range_parameters_give_the_cores_reason() {
    let p = path(AuvpfPathKind::Tanh);
    let eso = AuvpfControllerKind::EsoNtdBackstepping;
    type Case = (fn(&mut AuvpfConfig), &'static str, &'static str);
    let cases: [Case; 6] = [
        (
            |c| c.eso.omega2 = 2500.0,
            "controller.eso.omega2",
            "use a bandwidth below 2000 rad/s",
        ),
        (|c| c.gains.delta = -1.0, "controller.delta", "must be > 0"),
        (|c| c.vehicle.m33 = 0.0, "vehicle.m33", "must be > 0"),
        (|c| c.vehicle.dw2 = -1.0, "vehicle.dw2", "must be >= 0"),
        (|c| c.sample_time = 0.0, "sample_time", "must be > 0"),
        (|c| c.ntd.h = -0.01, "controller.ntd.h", "must be > 0"),
    ];
    for (set, key, reason) in cases {
        let mut cfg = config(eso);
        set(&mut cfg);
        let (status, k, msg) = refused(&cfg, &p);
        assert_eq!((status, k.as_str()), (AuvpfStatus::InvalidArgument, key));
        assert!(msg.contains(reason), "{msg}");
    }
    let mut cfg = config(AuvpfControllerKind::FuzzySmc);
    cfg.smc.phi_q = 0.0;
    assert_eq!(refused(&cfg, &p).1, "controller.smc.phi_q");
    // The second header version's members: the core's reasons, under their keys.
    let remus = config_on(eso, AuvpfVehicleKind::Remus100);
    let pid = AuvpfControllerKind::PidDepth;
    type Later = (
        AuvpfConfig,
        fn(&mut AuvpfConfig),
        &'static str,
        &'static str,
    );
    let later: [Later; 8] = [
        (
            remus,
            |c| c.actuators.delta_max = 2.0,
            "vehicle.actuators.delta_max",
            "must be < π/2 rad",
        ),
        (
            remus,
            |c| c.actuators.t_delta = 0.0,
            "vehicle.actuators.T_delta",
            "must be > 0",
        ),
        (
            config(eso),
            |c| {
                c.guidance.kind = AuvpfGuidanceKind::Alos as u32;
                c.guidance.alpha_hat0 = 0.5;
            },
            "controller.guidance.alpha_hat0",
            "must lie within ±controller.guidance.bound",
        ),
        (
            config(eso),
            |c| {
                c.guidance.kind = AuvpfGuidanceKind::Ilos as u32;
                c.guidance.kappa = -0.5;
            },
            "controller.guidance.kappa",
            "must be >= 0",
        ),
        (
            remus,
            |c| {
                c.guidance.gamma_delta = 0.2;
                c.guidance.delta_max = 1.0;
            },
            "controller.guidance.delta_max",
            "must be >= controller.guidance.delta_min",
        ),
        (
            config(pid),
            |c| c.pid.t_z = 0.0,
            "controller.pid.t_z",
            "must be > 0",
        ),
        (
            config_on(pid, AuvpfVehicleKind::Remus100),
            |c| c.pid.omega_ref = -0.02,
            "controller.pid.omega_ref",
            "must be >= 0",
        ),
        (
            config_on(pid, AuvpfVehicleKind::Remus100),
            |c| c.pid.delta_max = 0.0,
            "controller.pid.delta_max",
            "must be > 0",
        ),
    ];
    for (base, set, key, reason) in later {
        let mut cfg = base;
        assert!(Handle::new(&cfg, &p).is_ok(), "{key}: the base is valid");
        set(&mut cfg);
        let (status, k, msg) = refused(&cfg, &p);
        assert_eq!(
            (status, k.as_str()),
            (AuvpfStatus::InvalidArgument, key),
            "{msg}"
        );
        assert!(msg.contains(reason), "{msg}");
    }
    // Gains outside the paper's stability conditions are legal (the core warns only).
    let mut cfg = config(eso);
    cfg.gains.k1 = 0.1;
    assert!(Handle::new(&cfg, &p).is_ok());
}

#[test]
fn kinds_reserved_fields_and_struct_sizes_are_checked() {
    let p = path(AuvpfPathKind::Tanh);
    let base = config(AuvpfControllerKind::EsoNtdBackstepping);

    let cfg = AuvpfConfig {
        controller: 4,
        ..base
    };
    let (s, k, msg) = refused(&cfg, &p);
    assert_eq!(
        (s, k.as_str()),
        (AuvpfStatus::InvalidArgument, "controller.kind")
    );
    assert!(
        msg.contains("AuvpfConfig.controller") && msg.contains("= 4"),
        "{msg}"
    );
    assert!(msg.contains("3 pid-depth"), "{msg}");

    // Vehicle kinds after the REMUS 100 are refused as ones this version cannot serve.
    let cfg = AuvpfConfig {
        vehicle_kind: 2,
        ..base
    };
    let (s, k, msg) = refused(&cfg, &p);
    assert_eq!(
        (s, k.as_str()),
        (AuvpfStatus::Unsupported, "vehicle.preset")
    );
    assert!(msg.contains("AUVPF_VEHICLE_KIND_REMUS100 (1)"), "{msg}");
    let cfg = AuvpfConfig {
        vehicle_kind: AuvpfVehicleKind::Remus100 as u32,
        ..base
    };
    assert!(Handle::new(&cfg, &p).is_ok(), "the REMUS 100 is kind 1");

    let cfg = AuvpfConfig {
        reserved: 1,
        ..base
    };
    assert_eq!(refused(&cfg, &p).1, "config.reserved");

    let mut cfg = base;
    cfg.guidance.kind = 3;
    let (s, k, msg) = refused(&cfg, &p);
    assert_eq!(
        (s, k.as_str()),
        (AuvpfStatus::InvalidArgument, "controller.guidance.kind")
    );
    assert!(
        msg.starts_with("AuvpfConfig.guidance.kind (`controller.guidance.kind`) = 3"),
        "{msg}"
    );
    let mut cfg = base;
    cfg.guidance.reserved = 1;
    assert_eq!(refused(&cfg, &p).1, "controller.guidance.reserved");
    // pid.reserved is read, like the other pid members, by pid-depth only.
    let mut cfg = base;
    cfg.pid.reserved = 1;
    assert!(Handle::new(&cfg, &p).is_ok());
    cfg.controller = AuvpfControllerKind::PidDepth as u32;
    assert_eq!(refused(&cfg, &p).1, "controller.pid.reserved");
    // Any non-zero reference_filter is true, as for AuvpfWaypoints.smooth.
    cfg.pid.reserved = 0;
    cfg.pid.reference_filter = 7;
    assert!(Handle::new(&cfg, &p).is_ok());

    let q = AuvpfPath { kind: 9, ..p };
    let (s, k, _) = refused(&base, &q);
    assert_eq!((s, k.as_str()), (AuvpfStatus::InvalidArgument, "path.kind"));

    // A struct that was never filled in, sizes no header version has (between the
    // versions, or cutting a member), and one from a newer header.
    for (size, status) in [
        (0, AuvpfStatus::InvalidArgument),
        (311, AuvpfStatus::InvalidArgument),
        (320, AuvpfStatus::InvalidArgument),
        (511, AuvpfStatus::InvalidArgument),
        (520, AuvpfStatus::Unsupported),
    ] {
        let cfg = AuvpfConfig {
            struct_size: size,
            ..base
        };
        let (s, k, msg) = refused(&cfg, &p);
        assert_eq!((s, k.as_str()), (status, "config.struct_size"), "{msg}");
        assert!(
            msg.contains(&format!("AuvpfConfig.struct_size = {size}")),
            "{msg}"
        );
        if status == AuvpfStatus::InvalidArgument {
            assert!(msg.contains("(312 or 512)"), "{msg}");
        }
    }
    let q = AuvpfPath {
        struct_size: 1000,
        ..p
    };
    assert_eq!(refused(&base, &q).0, AuvpfStatus::Unsupported);

    // The default functions refuse unknown kinds and a wrong size, and write nothing.
    let mut cfg = base;
    // SAFETY: a live local; the sizes passed are at most its size.
    unsafe {
        assert_eq!(
            auvpf_config_default(&mut cfg, size_of::<AuvpfConfig>(), 7),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "controller.kind");
        assert_eq!(
            auvpf_config_default(&mut cfg, 8, 0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "config.struct_size");
        let mut q = p;
        assert_eq!(
            auvpf_path_default(&mut q, size_of::<AuvpfPath>(), 5),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "path.kind");
        assert_eq!(q, p);
        assert_eq!(
            auvpf_config_default_for_vehicle(&mut cfg, size_of::<AuvpfConfig>(), 0, 2),
            AuvpfStatus::Unsupported
        );
        assert_eq!(last_key(), "vehicle.preset");
        assert_eq!(
            auvpf_config_default_for_vehicle(&mut cfg, size_of::<AuvpfConfig>(), 4, 1),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "controller.kind");
    }
    assert_eq!(cfg, base);
}

#[test]
fn path_members_are_checked_and_named() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    type PathMember = (
        AuvpfPathKind,
        &'static str,
        &'static str,
        fn(&mut AuvpfPath) -> &mut f64,
    );
    let members: [PathMember; 13] = [
        (AuvpfPathKind::Step, "step.z_before", "path.z_before", |p| {
            &mut p.step.z_before
        }),
        (AuvpfPathKind::Step, "step.z_after", "path.z_after", |p| {
            &mut p.step.z_after
        }),
        (
            AuvpfPathKind::Step,
            "step.omega_step",
            "path.omega_step",
            |p| &mut p.step.omega_step,
        ),
        (AuvpfPathKind::Tanh, "tanh.z0", "path.z0", |p| {
            &mut p.tanh.z0
        }),
        (
            AuvpfPathKind::Tanh,
            "tanh.amplitude",
            "path.amplitude",
            |p| &mut p.tanh.amplitude,
        ),
        (AuvpfPathKind::Tanh, "tanh.center", "path.center", |p| {
            &mut p.tanh.center
        }),
        (AuvpfPathKind::Tanh, "tanh.width", "path.width", |p| {
            &mut p.tanh.width
        }),
        (AuvpfPathKind::Sine, "sine.z0", "path.z0", |p| {
            &mut p.sine.z0
        }),
        (
            AuvpfPathKind::Sine,
            "sine.amplitude",
            "path.amplitude",
            |p| &mut p.sine.amplitude,
        ),
        (
            AuvpfPathKind::Sine,
            "sine.wavenumber",
            "path.wavenumber",
            |p| &mut p.sine.wavenumber,
        ),
        (AuvpfPathKind::Line, "line.x0", "path.x0", |p| {
            &mut p.line.x0
        }),
        (AuvpfPathKind::Line, "line.z0", "path.z0", |p| {
            &mut p.line.z0
        }),
        (AuvpfPathKind::Line, "line.gamma", "path.gamma", |p| {
            &mut p.line.gamma
        }),
    ];
    for (kind, member, key, at) in members {
        let mut p = path(kind);
        *at(&mut p) = f64::NAN;
        let (s, k, msg) = refused(&cfg, &p);
        assert_eq!(
            (s, k.as_str()),
            (AuvpfStatus::InvalidArgument, key),
            "{msg}"
        );
        assert!(
            msg.starts_with(&format!(
                "AuvpfPath.{member}: `{key}`: must be a finite number"
            )),
            "{msg}"
        );
        // Another kind's members are not read.
        let other = if kind == AuvpfPathKind::Line {
            AuvpfPathKind::Step
        } else {
            AuvpfPathKind::Line
        };
        p.kind = other as u32;
        assert!(
            Handle::new(&cfg, &p).is_ok(),
            "{member} is ignored by {other:?}"
        );
    }
    let mut p = path(AuvpfPathKind::Tanh);
    p.tanh.width = 0.0;
    let (_, k, msg) = refused(&cfg, &p);
    assert_eq!(k, "path.width");
    assert!(msg.contains("must be > 0"), "{msg}");
}

#[test]
fn the_headers_waypoint_limit_is_the_simulators() {
    assert_eq!(AUVPF_MAX_WAYPOINTS, auvpf_sim::build::MAX_WAYPOINTS);
}

#[test]
fn bad_waypoints_are_refused_naming_path_points() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    let with = |pts: &[AuvpfWaypoint], count: usize| {
        let mut p = path(AuvpfPathKind::Waypoints);
        p.waypoints.points = if pts.is_empty() {
            ptr::null()
        } else {
            pts.as_ptr()
        };
        p.waypoints.count = count;
        p
    };
    let w = |x, z| AuvpfWaypoint { x, z };
    let one = [w(0.0, 10.0)];
    let (s, k, msg) = refused(&cfg, &with(&one, 1));
    assert_eq!(
        (s, k.as_str()),
        (AuvpfStatus::InvalidArgument, "path.points")
    );
    assert!(msg.contains("need at least 2 waypoints, got 1"), "{msg}");
    assert!(refused(&cfg, &with(&[], 0)).2.contains("got 0"));
    let same = [w(0.0, 10.0), w(0.0, 10.0)];
    assert!(refused(&cfg, &with(&same, 2))
        .2
        .contains("waypoints 0 and 1 coincide"));
    let nan = [w(0.0, 10.0), w(5.0, 10.0), w(f64::NAN, 1.0)];
    let (_, k, msg) = refused(&cfg, &with(&nan, 3));
    assert_eq!(k, "path.points[2][0]", "{msg}");
    assert!(
        msg.starts_with("AuvpfPath.waypoints: `path.points[2][0]`: must be a finite number"),
        "{msg}"
    );
    let (s, k, _) = refused(&cfg, &with(&[], 3));
    assert_eq!(
        (s, k.as_str()),
        (AuvpfStatus::NullPointer, "path->waypoints.points")
    );
    let (s, _, msg) = refused(&cfg, &with(&one, AUVPF_MAX_WAYPOINTS + 1));
    assert_eq!(s, AuvpfStatus::InvalidArgument);
    assert!(msg.contains("at most 100000"), "{msg}");
    let mut p = with(&same, 2);
    p.waypoints.reserved = 1;
    assert_eq!(
        refused(&cfg, &p).2,
        "AuvpfPath.waypoints.reserved (`path.points`) = 1: reserved, must be 0"
    );
}

#[test]
fn null_pointers_are_refused_naming_the_argument() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    let p = path(AuvpfPathKind::Tanh);
    let mut h = ptr::null_mut();
    let m = measurement(0);
    let mut cmd = AuvpfCommand { f_u: 1.0, f_q: 1.0 };
    let mut t = AuvpfTelemetry::default();
    let expect = |s: AuvpfStatus, arg: &str| {
        assert_eq!(s, AuvpfStatus::NullPointer, "{arg}");
        assert_eq!(last_key(), arg);
        assert_eq!(last_error(), format!("`{arg}` is NULL"));
    };
    let live = Handle::new(&cfg, &p).unwrap();
    // SAFETY: every non-NULL pointer is a live local or handle.
    unsafe {
        expect(
            auvpf_config_default(ptr::null_mut(), size_of::<AuvpfConfig>(), 0),
            "config",
        );
        expect(
            auvpf_path_default(ptr::null_mut(), size_of::<AuvpfPath>(), 0),
            "path",
        );
        expect(auvpf_controller_new(ptr::null(), &p, &mut h), "config");
        expect(auvpf_controller_new(&cfg, ptr::null(), &mut h), "path");
        expect(auvpf_controller_new(&cfg, &p, ptr::null_mut()), "out");
        expect(
            auvpf_controller_step(ptr::null_mut(), &m, &mut cmd),
            "controller",
        );
        assert_eq!(
            (cmd.f_u, cmd.f_q),
            (0.0, 0.0),
            "the command is zeroed on failure"
        );
        expect(
            auvpf_controller_step(live.0, ptr::null(), &mut cmd),
            "measurement",
        );
        expect(
            auvpf_controller_step(live.0, &m, ptr::null_mut()),
            "command",
        );
        expect(
            auvpf_controller_telemetry(ptr::null(), &mut t, size_of::<AuvpfTelemetry>()),
            "controller",
        );
        expect(
            auvpf_controller_telemetry(live.0, ptr::null_mut(), size_of::<AuvpfTelemetry>()),
            "telemetry",
        );
        expect(auvpf_controller_reset(ptr::null_mut(), 0.0), "controller");
        assert!(auvpf_controller_name(ptr::null()).is_null());
        assert_eq!(last_key(), "controller");
        auvpf_controller_free(ptr::null_mut()); // allowed, like free(NULL)
    }
    assert!(h.is_null());
}

#[test]
fn non_finite_measurement_is_named_zeroes_the_command_and_changes_nothing() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    let p = path(AuvpfPathKind::Tanh);
    let mut a = Handle::new(&cfg, &p).unwrap();
    let mut b = Handle::new(&cfg, &p).unwrap();
    for k in 0..50 {
        assert_eq!(a.step(&measurement(k)), b.step(&measurement(k)));
    }
    let before = a.telemetry();
    let fields = ["x", "z", "theta", "u", "w", "q"];
    for (i, field) in fields.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut m = measurement(50);
            let slot = match i {
                0 => &mut m.x,
                1 => &mut m.z,
                2 => &mut m.theta,
                3 => &mut m.u,
                4 => &mut m.w,
                _ => &mut m.q,
            };
            *slot = bad;
            let (s, cmd) = a.step(&m);
            assert_eq!(s, AuvpfStatus::NonFiniteMeasurement);
            assert_eq!((cmd.f_u, cmd.f_q), (0.0, 0.0));
            assert_eq!(last_key(), format!("measurement.{field}"));
            assert!(
                last_error().contains("the command is zero"),
                "{}",
                last_error()
            );
        }
    }
    assert_eq!(
        a.telemetry(),
        before,
        "a refused sample leaves the telemetry as it was"
    );
    // ... and the state: both controllers go on identically.
    for k in 50..200 {
        let (ra, rb) = (a.step(&measurement(k)), b.step(&measurement(k)));
        assert_eq!(ra.0, AuvpfStatus::Ok);
        assert_eq!(ra.1.f_u.to_bits(), rb.1.f_u.to_bits());
        assert_eq!(ra.1.f_q.to_bits(), rb.1.f_q.to_bits());
    }
}

#[test]
fn every_controller_on_every_path_kind_is_the_core_bit_for_bit() {
    let pts = [
        AuvpfWaypoint { x: 0.0, z: 11.0 },
        AuvpfWaypoint { x: 20.0, z: 12.0 },
        AuvpfWaypoint { x: 45.0, z: 9.0 },
        AuvpfWaypoint { x: 70.0, z: 11.0 },
    ];
    for kind in kinds() {
        for pk in [
            AuvpfPathKind::Step,
            AuvpfPathKind::Tanh,
            AuvpfPathKind::Sine,
            AuvpfPathKind::Line,
            AuvpfPathKind::Waypoints,
        ] {
            for smooth in [true, false] {
                if pk != AuvpfPathKind::Waypoints && !smooth {
                    continue;
                }
                let mut cfg = config(kind);
                // Non-default parameters, so the test sees that they reach the core.
                cfg.gains.k1 = 3.0;
                cfg.omega0 = 0.5;
                cfg.limits.f_q = 1500.0;
                let mut p = path(pk);
                p.tanh.z0 = 9.0;
                p.line.gamma = 0.05;
                p.waypoints.points = pts.as_ptr();
                p.waypoints.count = pts.len();
                p.waypoints.smooth = u32::from(smooth);
                let h = Handle::new(&cfg, &p).unwrap();
                let what = format!("{kind:?} on {pk:?} (smooth {smooth})");
                let mut common = auvpf_core::controller::CommonParams::table4();
                common.gains.k1 = 3.0;
                common.limits.f_q = 1500.0;
                let core_path: Box<dyn Path> = match pk {
                    AuvpfPathKind::Step => Box::new(StepPath::paper()),
                    AuvpfPathKind::Tanh => Box::new(TanhPath {
                        z0: 9.0,
                        ..TanhPath::paper()
                    }),
                    AuvpfPathKind::Sine => Box::new(SinePath::paper()),
                    AuvpfPathKind::Line => Box::new(LinePath {
                        gamma: 0.05,
                        ..LinePath::default()
                    }),
                    AuvpfPathKind::Waypoints => {
                        let xz: Vec<_> = pts.iter().map(|w| (w.x, w.z)).collect();
                        let mut segs = vec![CubicSegment::default(); 3];
                        let mut work = vec![0.0; 12];
                        fit_waypoints(&xz, smooth, &mut segs, &mut work).unwrap();
                        Box::new(SplinePath::new(segs).unwrap())
                    }
                };
                match kind {
                    AuvpfControllerKind::EsoNtdBackstepping => {
                        let params = EsoNtdParams {
                            common,
                            ..EsoNtdParams::table4()
                        };
                        let mut c = EsoNtdBackstepping::new(params, &*core_path, 0.5).unwrap();
                        same_as_core(h, &mut c, 3000, &what);
                    }
                    AuvpfControllerKind::Backstepping => {
                        let params = BacksteppingParams { common };
                        let mut c = Backstepping::new(params, &*core_path, 0.5).unwrap();
                        same_as_core(h, &mut c, 3000, &what);
                    }
                    AuvpfControllerKind::FuzzySmc => {
                        let params = FuzzySmcParams {
                            common,
                            ..FuzzySmcParams::table4()
                        };
                        let mut c = FuzzySmc::new(params, &*core_path, 0.5).unwrap();
                        same_as_core(h, &mut c, 3000, &what);
                    }
                    AuvpfControllerKind::PidDepth => {
                        let params = PidDepthParams {
                            common,
                            pid: PidGains::paper_vehicle(),
                        };
                        let mut c = PidDepth::new(params, &*core_path, 0.5).unwrap();
                        same_as_core(h, &mut c, 3000, &what);
                    }
                }
            }
        }
    }
}

#[test]
fn waypoints_are_copied_at_creation() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    let mut pts = vec![
        AuvpfWaypoint { x: 0.0, z: 11.0 },
        AuvpfWaypoint { x: 30.0, z: 13.0 },
        AuvpfWaypoint { x: 60.0, z: 10.0 },
    ];
    let mut p = path(AuvpfPathKind::Waypoints);
    p.waypoints.points = pts.as_ptr();
    p.waypoints.count = pts.len();
    let mut a = Handle::new(&cfg, &p).unwrap();
    let mut b = Handle::new(&cfg, &p).unwrap();
    // Overwrite, then free, the caller's array: the handles must not notice.
    pts.iter_mut().for_each(|w| {
        *w = AuvpfWaypoint {
            x: f64::NAN,
            z: f64::NAN,
        }
    });
    drop(pts);
    for k in 0..500 {
        let (sa, ca) = a.step(&measurement(k));
        assert_eq!(sa, AuvpfStatus::Ok);
        assert!(ca.f_u.is_finite() && ca.f_q.is_finite());
        assert_eq!(ca, b.step(&measurement(k)).1);
    }
}

#[test]
fn reset_starts_over_like_a_new_controller() {
    for kind in kinds() {
        let cfg = config(kind);
        let p = path(AuvpfPathKind::Sine);
        let mut a = Handle::new(&cfg, &p).unwrap();
        for k in 0..300 {
            a.step(&measurement(k + 1000));
        }
        // SAFETY: a live handle.
        assert_eq!(unsafe { auvpf_controller_reset(a.0, 0.0) }, AuvpfStatus::Ok);
        assert_eq!(a.telemetry().omega, 0.0);
        let mut b = Handle::new(&cfg, &p).unwrap();
        for k in 0..300 {
            assert_eq!(a.step(&measurement(k)), b.step(&measurement(k)), "{kind:?}");
        }
        // SAFETY: a live handle.
        let s = unsafe { auvpf_controller_reset(a.0, f64::NAN) };
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::InvalidArgument, "initial.omega")
        );
        assert!(last_error().starts_with("omega0: `initial.omega` = NaN"));
    }
}

#[test]
fn telemetry_sizes_names_and_versions() {
    let cfg = config(AuvpfControllerKind::Backstepping);
    let mut h = Handle::new(&cfg, &path(AuvpfPathKind::Tanh)).unwrap();
    assert_eq!(
        h.telemetry(),
        AuvpfTelemetry {
            struct_size: 184,
            ..Default::default()
        }
    );
    h.step(&AuvpfMeasurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    });
    let t = h.telemetry();
    assert_eq!((t.has_observer, t.d_u_hat, t.q_c), (0, 0.0, 0.0));
    assert_eq!(t.f_u_cmd, 596.25, "the hand-computed first surge force");
    let mut small = AuvpfTelemetry::default();
    // SAFETY: a live handle and a local at least `size` bytes long.
    unsafe {
        assert_eq!(
            auvpf_controller_telemetry(h.0, &mut small, 100),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "telemetry.struct_size");
        assert_eq!(small, AuvpfTelemetry::default(), "nothing written");
        let name = CStr::from_ptr(auvpf_controller_name(h.0));
        assert_eq!(name.to_str().unwrap(), "backstepping");
        assert_eq!(
            CStr::from_ptr(auvpf_version()).to_str().unwrap(),
            env!("CARGO_PKG_VERSION")
        );
        assert_eq!(
            CStr::from_ptr(auvpf_status_name(4)).to_str().unwrap(),
            "AUVPF_STATUS_NON_FINITE_MEASUREMENT"
        );
        assert_eq!(
            CStr::from_ptr(auvpf_status_name(99)).to_str().unwrap(),
            "AUVPF_STATUS_UNKNOWN"
        );
    }
    // A caller compiled against a newer, longer AuvpfTelemetry gets this version's part.
    #[repr(C)]
    struct Newer {
        t: AuvpfTelemetry,
        appended: [f64; 2],
    }
    let mut newer = Newer {
        t: AuvpfTelemetry::default(),
        appended: [7.0, 8.0],
    };
    // SAFETY: a live handle and a local of the size passed.
    let s = unsafe { auvpf_controller_telemetry(h.0, &mut newer.t, size_of::<Newer>()) };
    assert_eq!(s, AuvpfStatus::Ok);
    assert_eq!(newer.t, t);
    assert_eq!(
        newer.appended,
        [7.0, 8.0],
        "nothing written beyond this version"
    );
    let c1 = Handle::new(
        &config(AuvpfControllerKind::EsoNtdBackstepping),
        &path(AuvpfPathKind::Tanh),
    );
    let mut c1 = c1.unwrap();
    c1.step(&measurement(0));
    assert_eq!(c1.telemetry().has_observer, 1);
}

#[test]
fn the_last_error_belongs_to_its_thread() {
    let cfg = AuvpfConfig {
        controller: 42,
        ..config(AuvpfControllerKind::EsoNtdBackstepping)
    };
    let _ = refused(&cfg, &path(AuvpfPathKind::Tanh));
    assert_eq!(last_key(), "controller.kind");
    std::thread::spawn(|| {
        assert_eq!(last_key(), "");
        assert_eq!(last_error(), "");
        let mut cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
        cfg.gains.k2 = f64::NAN;
        let _ = refused(&cfg, &path(AuvpfPathKind::Tanh));
        assert_eq!(last_key(), "controller.k2");
    })
    .join()
    .unwrap();
    assert_eq!(
        last_key(),
        "controller.kind",
        "the other thread's error stays there"
    );
}

#[test]
fn hold_depth_moves_the_target_to_a_level_line_and_nan_releases_it() {
    for kind in kinds() {
        let cfg = config(kind);
        let p = path(AuvpfPathKind::Sine);
        let mut a = Handle::new(&cfg, &p).unwrap();
        for k in 0..100 {
            a.step(&measurement(k));
        }
        let free = a.telemetry().z_f;
        // SAFETY: a live handle.
        assert_eq!(
            unsafe { auvpf_controller_hold_depth(a.0, 14.0) },
            AuvpfStatus::Ok
        );
        a.step(&measurement(100));
        assert_eq!(a.telemetry().z_f, 14.0, "{kind:?}");
        assert_ne!(free, 14.0);
        // SAFETY: a live handle.
        assert_eq!(
            unsafe { auvpf_controller_hold_depth(a.0, f64::NAN) },
            AuvpfStatus::Ok
        );
        a.step(&measurement(101));
        assert_ne!(a.telemetry().z_f, 14.0, "{kind:?}: released");
        // SAFETY: a live handle.
        let s = unsafe { auvpf_controller_hold_depth(a.0, f64::INFINITY) };
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::InvalidArgument, "depth")
        );
    }
    // SAFETY: NULL is refused, not dereferenced.
    let s = unsafe { auvpf_controller_hold_depth(ptr::null_mut(), 1.0) };
    assert_eq!(s, AuvpfStatus::NullPointer);
}
