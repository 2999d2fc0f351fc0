//! What the second version of the header added, as C sees it: the REMUS 100 with its
//! allocation, `pid-depth`, the guidance laws, `auvpf_controller_step2` and the longer
//! telemetry, each bit for bit the core; and that a program compiled against the first
//! header (its smaller `struct_size`) keeps the paper's vehicle with plain LOS and has
//! nothing beyond its own bytes read or written.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::*;

use auvpf_c::*;
use auvpf_core::allocation::{FinPropeller, FinPropellerParams};
use auvpf_core::controller::{
    Backstepping, BacksteppingParams, CommonParams, Controller, EsoNtdBackstepping, EsoNtdParams,
    FuzzySmc, FuzzySmcParams, PidDepth, PidDepthParams, PidGains,
};
use auvpf_core::guidance::{GuidanceKind, GuidanceParams};
use auvpf_core::path::{fit_waypoints, CubicSegment, Path, SplinePath, StepPath, TanhPath};
use auvpf_core::remus100::Remus100;
use core::mem::size_of;
use core::ptr;

/// The core's shared parameters of a scenario on the REMUS 100 (SPEC §10), written out
/// independently of the C crate's defaults, with the allocation of `actuators`.
fn remus_common(actuators: &FinPropellerParams) -> CommonParams {
    let mut c = CommonParams::table4();
    c.vehicle = Remus100::PRESTERO.nominal_model(1.5);
    c.gains.u_d = 1.5;
    c.gains.delta = 3.2;
    c.guidance.delta_min = 1.6;
    c.guidance.delta_max = 6.4;
    c.allocation = Some(FinPropeller::new(&Remus100::PRESTERO, actuators).unwrap());
    c
}

/// The core controller of `kind` with `common`, the C defaults' own parameters
/// otherwise (`pid` for pid-depth), over `path`, from ω0 = 0.
fn core_controller<'p>(
    kind: AuvpfControllerKind,
    common: CommonParams,
    pid: PidGains,
    path: &'p dyn Path,
) -> Box<dyn Controller + 'p> {
    match kind {
        AuvpfControllerKind::EsoNtdBackstepping => Box::new(
            EsoNtdBackstepping::new(
                EsoNtdParams {
                    common,
                    ..EsoNtdParams::table4()
                },
                path,
                0.0,
            )
            .unwrap(),
        ),
        AuvpfControllerKind::Backstepping => {
            Box::new(Backstepping::new(BacksteppingParams { common }, path, 0.0).unwrap())
        }
        AuvpfControllerKind::FuzzySmc => Box::new(
            FuzzySmc::new(
                FuzzySmcParams {
                    common,
                    ..FuzzySmcParams::table4()
                },
                path,
                0.0,
            )
            .unwrap(),
        ),
        AuvpfControllerKind::PidDepth => {
            Box::new(PidDepth::new(PidDepthParams { common, pid }, path, 0.0).unwrap())
        }
    }
}

/// A `Controller` behind a box, for [`same_as_core`].
struct Boxed<'p>(Box<dyn Controller + 'p>);

impl Controller for Boxed<'_> {
    fn step(
        &mut self,
        m: &auvpf_core::controller::Measurement,
    ) -> Result<auvpf_core::controller::Command, auvpf_core::controller::Rejected> {
        self.0.step(m)
    }
    fn telemetry(&self) -> &auvpf_core::controller::Telemetry {
        self.0.telemetry()
    }
    fn reset(&mut self, omega0: f64) {
        self.0.reset(omega0)
    }
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn signals(&self) -> auvpf_core::controller::Signals {
        self.0.signals()
    }
    fn write_signals(&self, out: &mut [f64]) -> usize {
        self.0.write_signals(out)
    }
    fn hold_depth(&mut self, depth: Option<f64>) {
        self.0.hold_depth(depth)
    }
}

const STEPS: usize = 3000;

#[test]
fn remus_allocation_is_the_core_bit_for_bit() {
    // Tighter actuator limits than the defaults, so the test sees that they reach the
    // allocation (and the propeller and fin limits bind).
    let actuators = FinPropellerParams {
        delta_max: 10f64.to_radians(),
        n_max: 1200.0 * 2.0 * core::f64::consts::PI / 60.0,
        ..FinPropellerParams::REMUS100
    };
    let tanh = TanhPath::paper();
    for kind in AuvpfControllerKind::all() {
        let mut cfg = config_on(kind, AuvpfVehicleKind::Remus100);
        cfg.actuators.delta_max = actuators.delta_max;
        cfg.actuators.n_max = actuators.n_max;
        let h = Handle::new(&cfg, &path(AuvpfPathKind::Tanh)).unwrap();
        let mut c = Boxed(core_controller(
            kind,
            remus_common(&actuators),
            PidGains::MSS_REMUS100,
            &tanh,
        ));
        let what = format!("{kind:?} on the REMUS 100");
        assert_eq!(same_as_core(h, &mut c, STEPS, &what), STEPS, "{what}");
    }
    // The limits bound: Controller 1 asks for more pitch torque than 10° of fin gives
    // at the start, and for more thrust than 1200 rpm.
    let cfg = config_on(
        AuvpfControllerKind::EsoNtdBackstepping,
        AuvpfVehicleKind::Remus100,
    );
    let cfg = AuvpfConfig {
        actuators: AuvpfActuators {
            delta_max: actuators.delta_max,
            n_max: actuators.n_max,
            ..cfg.actuators
        },
        ..cfg
    };
    let mut h = Handle::new(&cfg, &path(AuvpfPathKind::Tanh)).unwrap();
    let (mut at_fin_stop, mut at_n_max) = (0, 0);
    for k in 0..STEPS {
        let (s, cmd) = h.step2(&measurement(k));
        assert_eq!(s, AuvpfStatus::Ok);
        at_fin_stop += usize::from(cmd.delta_cmd.abs() == actuators.delta_max);
        at_n_max += usize::from(cmd.n_cmd == actuators.n_max);
        // The forces are the allocation mapped back: K_T n|n| and M_uuδ max(u, 0.5)² δ.
        let u = measurement(k).u.max(0.5);
        assert_eq!(
            cmd.f_u,
            Remus100::PRESTERO.K_T * cmd.n_cmd * cmd.n_cmd.abs()
        );
        assert_eq!(
            cmd.f_q,
            Remus100::PRESTERO.M_uudelta * u * u * cmd.delta_cmd
        );
    }
    assert!(at_fin_stop > 0 && at_n_max > 0, "{at_fin_stop} {at_n_max}");
}

#[test]
fn pid_depth_on_both_vehicles_is_the_core_bit_for_bit() {
    let pts = [
        AuvpfWaypoint { x: 0.0, z: 11.0 },
        AuvpfWaypoint { x: 20.0, z: 12.5 },
        AuvpfWaypoint { x: 50.0, z: 10.0 },
    ];
    let xz: Vec<_> = pts.iter().map(|w| (w.x, w.z)).collect();
    let mut segs = vec![CubicSegment::default(); 2];
    let mut work = vec![0.0; 9];
    fit_waypoints(&xz, true, &mut segs, &mut work).unwrap();
    let spline = SplinePath::new(segs).unwrap();
    let step = StepPath::paper();
    let tanh = TanhPath::paper();
    let kind = AuvpfControllerKind::PidDepth;
    for vehicle in AuvpfVehicleKind::all() {
        for filter in [true, false] {
            for (pk, core_path) in [
                (AuvpfPathKind::Step, &step as &dyn Path),
                (AuvpfPathKind::Tanh, &tanh),
                (AuvpfPathKind::Waypoints, &spline),
            ] {
                let mut cfg = config_on(kind, vehicle);
                cfg.pid.reference_filter = u32::from(filter);
                cfg.pid.k_pz = 0.2; // not the default: the test sees it reach the core
                let mut p = path(pk);
                p.waypoints.points = pts.as_ptr();
                p.waypoints.count = pts.len();
                let (common, gains) = match vehicle {
                    AuvpfVehicleKind::Paper => (CommonParams::table4(), PidGains::paper_vehicle()),
                    AuvpfVehicleKind::Remus100 => (
                        remus_common(&FinPropellerParams::REMUS100),
                        PidGains::MSS_REMUS100,
                    ),
                };
                let gains = PidGains {
                    reference_filter: filter,
                    k_pz: 0.2,
                    ..gains
                };
                let mut c = Boxed(core_controller(kind, common, gains, core_path));
                let what = format!("pid-depth on {vehicle:?}, {pk:?}, filter {filter}");
                let h = Handle::new(&cfg, &p).unwrap();
                let actuated = same_as_core(h, &mut c, STEPS, &what);
                let want = if vehicle == AuvpfVehicleKind::Remus100 {
                    STEPS
                } else {
                    0
                };
                assert_eq!(actuated, want, "{what}");
            }
        }
    }
    let mut cfg = config(kind);
    let mut h = Handle::new(&cfg, &path(AuvpfPathKind::Tanh)).unwrap();
    h.step(&measurement(0));
    assert!(h.telemetry().q_d.is_nan(), "pid-depth has no q_d");
    // SAFETY: a live handle.
    let name = unsafe { std::ffi::CStr::from_ptr(auvpf_controller_name(h.0)) };
    assert_eq!(name.to_str().unwrap(), "pid-depth");
    cfg.pid.t_z = -1.0;
    assert_eq!(
        refused(&cfg, &path(AuvpfPathKind::Tanh)).1,
        "controller.pid.t_z"
    );
}

#[test]
fn guidance_laws_are_the_core_bit_for_bit() {
    let tanh = TanhPath::paper();
    type Law = (
        &'static str,
        fn(&mut AuvpfGuidance),
        fn(&mut GuidanceParams),
    );
    let laws: [Law; 4] = [
        (
            "ilos",
            |g| {
                g.kind = AuvpfGuidanceKind::Ilos as u32;
                (g.kappa, g.z_int0) = (0.7, 0.2);
            },
            |g| {
                g.kind = GuidanceKind::Ilos;
                (g.kappa, g.z_int0) = (0.7, 0.2);
            },
        ),
        (
            "alos",
            |g| {
                g.kind = AuvpfGuidanceKind::Alos as u32;
                (g.gamma, g.bound, g.alpha_hat0) = (0.05, 0.2, 0.01);
            },
            |g| {
                g.kind = GuidanceKind::Alos;
                (g.gamma, g.bound, g.alpha_hat0) = (0.05, 0.2, 0.01);
            },
        ),
        (
            "los with an error-dependent look-ahead",
            |g| (g.gamma_delta, g.delta_min, g.delta_max) = (0.1, 2.0, 8.0),
            |g| (g.gamma_delta, g.delta_min, g.delta_max) = (0.1, 2.0, 8.0),
        ),
        (
            "ilos with an error-dependent look-ahead",
            |g| {
                g.kind = AuvpfGuidanceKind::Ilos as u32;
                (g.gamma_delta, g.delta_min, g.delta_max) = (0.1, 2.0, 8.0);
            },
            |g| {
                g.kind = GuidanceKind::Ilos;
                (g.gamma_delta, g.delta_min, g.delta_max) = (0.1, 2.0, 8.0);
            },
        ),
    ];
    for vehicle in AuvpfVehicleKind::all() {
        for kind in AuvpfControllerKind::all() {
            for (name, set_c, set_core) in laws {
                let mut cfg = config_on(kind, vehicle);
                set_c(&mut cfg.guidance);
                let (mut common, pid) = match vehicle {
                    AuvpfVehicleKind::Paper => (CommonParams::table4(), PidGains::paper_vehicle()),
                    AuvpfVehicleKind::Remus100 => (
                        remus_common(&FinPropellerParams::REMUS100),
                        PidGains::MSS_REMUS100,
                    ),
                };
                set_core(&mut common.guidance);
                let initial = match common.guidance.kind {
                    GuidanceKind::Los => None,
                    GuidanceKind::Ilos => Some(common.guidance.z_int0),
                    GuidanceKind::Alos => Some(common.guidance.alpha_hat0),
                };
                let mut c = Boxed(core_controller(kind, common, pid, &tanh));
                let what = format!("{kind:?} on {vehicle:?} with {name}");
                let h = Handle::new(&cfg, &path(AuvpfPathKind::Tanh)).unwrap();
                same_as_core(h, &mut c, STEPS, &what);
                // The comparison saw a state that moved away from its initial value (the
                // telemetry reports the state used at t_k: at k = 0, `initial`).
                let mut values = [0.0; 16];
                let n = c.write_signals(&mut values);
                let last = (!c.signals().guidance.is_empty()).then(|| values[..n][0]);
                assert_eq!(last.is_some(), initial.is_some(), "{what}");
                if initial.is_some() {
                    assert_ne!(last, initial, "{what}: the state does not move");
                }
            }
        }
    }
}

/// Bytes as a program compiled against the first header has them: its struct, then
/// memory the library must neither read nor write (filled with 0xA5, which as a
/// `guidance.kind` would be refused and as an f64 is a tiny negative number).
#[repr(C, align(8))]
struct V1Bytes([u8; 640]);

const CANARY: u8 = 0xA5;

impl V1Bytes {
    fn new() -> Self {
        Self([CANARY; 640])
    }

    fn untouched_from(&self, offset: usize) -> bool {
        self.0[offset..].iter().all(|b| *b == CANARY)
    }
}

#[test]
fn a_first_version_caller_gets_the_paper_vehicle_with_plain_los() {
    const V1_CONFIG: usize = 312;
    const V1_TELEMETRY: usize = 152;
    let mut bytes = V1Bytes::new();
    let cfg = bytes.0.as_mut_ptr().cast::<AuvpfConfig>();
    let p = path(AuvpfPathKind::Tanh);
    let mut h = ptr::null_mut();
    // SAFETY: `bytes` is 8-aligned and longer than AuvpfConfig; every bit pattern is a
    // valid AuvpfConfig (integers and floats only).
    unsafe {
        let kind = AuvpfControllerKind::EsoNtdBackstepping as u32;
        assert_eq!(auvpf_config_default(cfg, V1_CONFIG, kind), AuvpfStatus::Ok);
        assert_eq!((*cfg).struct_size as usize, V1_CONFIG);
        assert!(
            bytes.untouched_from(V1_CONFIG),
            "written beyond a v1 config"
        );
        assert_eq!((*cfg).guidance.kind, u32::from_ne_bytes([CANARY; 4]));
        (*cfg).gains.k1 = 3.0; // a v1 program sets what it has
        assert_eq!(auvpf_controller_new(cfg, &p, &mut h), AuvpfStatus::Ok);
    }
    assert!(bytes.untouched_from(V1_CONFIG));
    let v1 = Handle(h);
    // It is Controller 1 with Table 4 (k1 = 3) on the paper vehicle, LOS, no allocation.
    let mut common = CommonParams::table4();
    common.gains.k1 = 3.0;
    assert_eq!(common.guidance, GuidanceParams::DEFAULT);
    let tanh = TanhPath::paper();
    let mut c = Boxed(core_controller(
        AuvpfControllerKind::EsoNtdBackstepping,
        common,
        PidGains::paper_vehicle(),
        &tanh,
    ));
    assert_eq!(same_as_core(v1, &mut c, STEPS, "a v1 config"), 0);

    // A v1 program's telemetry ends at q_c_dot: nothing written beyond, also on a
    // controller that has a guidance state and actuators.
    let mut cfg = config_on(
        AuvpfControllerKind::EsoNtdBackstepping,
        AuvpfVehicleKind::Remus100,
    );
    cfg.guidance.kind = AuvpfGuidanceKind::Ilos as u32;
    let mut h = Handle::new(&cfg, &p).unwrap();
    h.step(&measurement(0));
    let full = h.telemetry();
    assert_eq!((full.has_guidance_state, full.has_actuators), (1, 1));
    let mut bytes = V1Bytes::new();
    let t = bytes.0.as_mut_ptr().cast::<AuvpfTelemetry>();
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            auvpf_controller_telemetry(h.0, t, V1_TELEMETRY),
            AuvpfStatus::Ok
        );
        assert_eq!((*t).struct_size as usize, V1_TELEMETRY);
        assert_eq!((*t).f_q_cmd, full.f_q_cmd);
        assert_eq!((*t).q_c_dot, full.q_c_dot);
    }
    assert!(
        bytes.untouched_from(V1_TELEMETRY),
        "written beyond v1 telemetry"
    );
}

#[test]
fn a_first_version_config_on_the_remus_takes_its_defaults() {
    // A struct_size of 312 with vehicle_kind = 1 (which no first-version program sets,
    // but a newer one may pass its first 312 bytes): the members it lacks take their
    // defaults, SPEC §10's actuators and plain LOS, and it is the core's REMUS 100.
    for kind in AuvpfControllerKind::all() {
        let full = config_on(kind, AuvpfVehicleKind::Remus100);
        let mut bytes = V1Bytes::new();
        let cfg = bytes.0.as_mut_ptr().cast::<AuvpfConfig>();
        // SAFETY: as in the test above.
        let h = unsafe {
            // The first 312 bytes of the full defaults, as a v1 struct.
            ptr::copy_nonoverlapping(ptr::from_ref(&full).cast::<u8>(), cfg.cast::<u8>(), 312);
            (*cfg).struct_size = 312;
            let mut h = ptr::null_mut();
            assert_eq!(
                auvpf_controller_new(cfg, &path(AuvpfPathKind::Tanh), &mut h),
                AuvpfStatus::Ok,
                "{kind:?}"
            );
            Handle(h)
        };
        let tanh = TanhPath::paper();
        let mut c = Boxed(core_controller(
            kind,
            remus_common(&FinPropellerParams::REMUS100),
            PidGains::MSS_REMUS100,
            &tanh,
        ));
        assert_eq!(same_as_core(h, &mut c, 500, "v1 REMUS"), 500);
    }
}

#[test]
fn step2_reports_actuators_and_zeroes_its_command_on_failure() {
    let p = path(AuvpfPathKind::Tanh);
    let mut paper = Handle::new(&config(AuvpfControllerKind::EsoNtdBackstepping), &p).unwrap();
    let mut same = Handle::new(&config(AuvpfControllerKind::EsoNtdBackstepping), &p).unwrap();
    let remus = config_on(
        AuvpfControllerKind::EsoNtdBackstepping,
        AuvpfVehicleKind::Remus100,
    );
    let mut h = Handle::new(&remus, &p).unwrap();
    // The lib's primer: level at 1.5 m/s, 1 m below the tanh path's start.
    let m = AuvpfMeasurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    // The paper's vehicle: step2's forces are step's, with no actuators.
    let (s, c2) = paper.step2(&m);
    let (_, c1) = same.step(&m);
    assert_eq!(s, AuvpfStatus::Ok);
    assert_eq!(
        (c2.struct_size, c2.has_actuators, c2.n_cmd, c2.delta_cmd),
        (40, 0, 0.0, 0.0)
    );
    assert_eq!((c2.f_u, c2.f_q), (c1.f_u, c1.f_q));
    assert_eq!(c2.f_u, 596.25, "the hand-computed first surge force");
    // The REMUS: actuator commands within their limits.
    let (s, c) = h.step2(&m);
    assert_eq!((s, c.has_actuators), (AuvpfStatus::Ok, 1));
    assert!(c.n_cmd.abs() <= remus.actuators.n_max && c.n_cmd != 0.0);
    assert!(c.delta_cmd.abs() <= remus.actuators.delta_max);

    let dirty = AuvpfCommand2 {
        struct_size: 1,
        has_actuators: 2,
        f_u: 3.0,
        f_q: 4.0,
        n_cmd: 5.0,
        delta_cmd: 6.0,
    };
    let zero = AuvpfCommand2 {
        struct_size: 40,
        ..AuvpfCommand2::default()
    };
    let bad = AuvpfMeasurement {
        theta: f64::NAN,
        ..m
    };
    let before = h.telemetry();
    // SAFETY: live handles and locals at least `size` bytes long.
    unsafe {
        let mut out = dirty;
        let s = auvpf_controller_step2(h.0, &bad, &mut out, size_of::<AuvpfCommand2>());
        assert_eq!(s, AuvpfStatus::NonFiniteMeasurement);
        assert_eq!(last_key(), "measurement.theta");
        assert_eq!(out, zero, "zero on failure");
        assert_eq!(h.telemetry(), before, "a refused sample changes nothing");
        let mut out = dirty;
        let s = auvpf_controller_step2(ptr::null_mut(), &m, &mut out, 40);
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::NullPointer, "controller")
        );
        assert_eq!(out, zero);
        let mut out = dirty;
        let s = auvpf_controller_step2(h.0, ptr::null(), &mut out, 40);
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::NullPointer, "measurement")
        );
        assert_eq!(out, zero);
        let s = auvpf_controller_step2(h.0, &m, ptr::null_mut(), 40);
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::NullPointer, "command")
        );
        // A size that is no version's: refused, nothing written, no step taken.
        for size in [0, 8, 39] {
            let mut out = dirty;
            let s = auvpf_controller_step2(h.0, &m, &mut out, size);
            assert_eq!(s, AuvpfStatus::InvalidArgument, "{size}");
            assert_eq!(last_key(), "command.struct_size");
            assert_eq!(out, dirty, "{size}");
        }
        assert_eq!(h.telemetry(), before, "no step was taken");
        // A caller compiled against a newer, longer AuvpfCommand2 gets this version's.
        #[repr(C)]
        struct Newer {
            c: AuvpfCommand2,
            appended: [f64; 2],
        }
        let mut newer = Newer {
            c: dirty,
            appended: [7.0, 8.0],
        };
        let mut twin = Handle::new(&remus, &p).unwrap();
        twin.step(&m);
        let s = auvpf_controller_step2(h.0, &measurement(1), &mut newer.c, size_of::<Newer>());
        assert_eq!(s, AuvpfStatus::Ok);
        assert_eq!(newer.c, twin.step2(&measurement(1)).1);
        assert_eq!(
            newer.appended,
            [7.0, 8.0],
            "nothing written beyond this version"
        );
    }
}

#[test]
fn reset_forgets_the_actuator_commands_and_the_guidance_state() {
    for kind in AuvpfControllerKind::all() {
        let mut cfg = config_on(kind, AuvpfVehicleKind::Remus100);
        cfg.guidance.kind = AuvpfGuidanceKind::Alos as u32;
        cfg.guidance.gamma = 0.05;
        let p = path(AuvpfPathKind::Tanh);
        let mut a = Handle::new(&cfg, &p).unwrap();
        for k in 0..500 {
            a.step(&measurement(k + 2000));
        }
        assert_ne!(a.telemetry().guidance_state, 0.0, "{kind:?}");
        // SAFETY: a live handle.
        assert_eq!(unsafe { auvpf_controller_reset(a.0, 0.0) }, AuvpfStatus::Ok);
        assert_eq!(
            a.telemetry(),
            AuvpfTelemetry {
                struct_size: 184,
                ..AuvpfTelemetry::default()
            },
            "{kind:?}: telemetry after a reset is that before the first step"
        );
        let mut b = Handle::new(&cfg, &p).unwrap();
        for k in 0..500 {
            assert_eq!(
                a.step2(&measurement(k)),
                b.step2(&measurement(k)),
                "{kind:?}"
            );
            let (ta, tb) = (a.telemetry(), b.telemetry());
            assert_eq!(ta.guidance_state.to_bits(), tb.guidance_state.to_bits());
        }
    }
}
