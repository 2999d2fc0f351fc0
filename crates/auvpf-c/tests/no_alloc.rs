//! Only `auvpf_controller_new` allocates (the handle, a waypoint path's segments, also
//! when it then fails): stepping, telemetry, reset and their failures (whose message
//! goes into a fixed thread-local buffer) allocate nothing.
#![allow(unsafe_code)] // These tests call the C entry points.

use auvpf_c::*;
use core::mem::size_of;
use core::ptr;
#[global_allocator]
static GLOBAL: auvpf_testkit::alloc::Counting = auvpf_testkit::alloc::Counting;

use auvpf_testkit::alloc::thread_allocations as allocations;

#[test]
fn only_creation_allocates() {
    let pts = [
        AuvpfWaypoint { x: 0.0, z: 11.0 },
        AuvpfWaypoint { x: 40.0, z: 12.0 },
        AuvpfWaypoint { x: 90.0, z: 10.0 },
    ];
    for (kind, vehicle) in (0..4).flat_map(|k| [(k, 0), (k, 1)]) {
        for path_kind in [AuvpfPathKind::Tanh, AuvpfPathKind::Waypoints] {
            let mut cfg = AuvpfConfig::default();
            let mut path = AuvpfPath::default();
            let mut h = ptr::null_mut();
            let before = allocations();
            // SAFETY: live locals of the sizes passed; `pts` outlives the handle's creation.
            unsafe {
                let size = size_of::<AuvpfConfig>();
                assert_eq!(
                    auvpf_config_default_for_vehicle(&mut cfg, size, kind, vehicle),
                    AuvpfStatus::Ok
                );
                cfg.guidance.kind = AuvpfGuidanceKind::Ilos as u32;
                auvpf_path_default(&mut path, size_of::<AuvpfPath>(), path_kind as u32);
                path.waypoints.points = pts.as_ptr();
                path.waypoints.count = pts.len();
                assert_eq!(auvpf_controller_new(&cfg, &path, &mut h), AuvpfStatus::Ok);
            }
            // The counter has teeth: creating the handle does allocate.
            assert!(allocations() > before, "creation allocated nothing?");

            // Rust's `AuvpfConfig::default()` builds the registry's defaults (a C caller
            // never calls it): made before the counted part.
            let mut small = AuvpfConfig::default();
            let before = allocations();
            let mut cmd = AuvpfCommand::default();
            let mut cmd2 = AuvpfCommand2::default();
            let mut t = AuvpfTelemetry::default();
            // SAFETY: a live handle and locals.
            unsafe {
                for k in 0..5_000 {
                    let s = k as f64 * 0.001;
                    let m = AuvpfMeasurement {
                        x: 2.0 + 2.0 * s,
                        z: 11.0,
                        theta: 0.01,
                        u: 1.5,
                        w: 0.01,
                        q: 0.0,
                    };
                    let s = if k % 2 == 0 {
                        auvpf_controller_step(h, &m, &mut cmd)
                    } else {
                        auvpf_controller_step2(h, &m, &mut cmd2, size_of::<AuvpfCommand2>())
                    };
                    assert_eq!(s, AuvpfStatus::Ok);
                    assert_eq!(
                        auvpf_controller_telemetry(h, &mut t, size_of::<AuvpfTelemetry>()),
                        AuvpfStatus::Ok
                    );
                }
                // Failures record their message without allocating.
                let bad = AuvpfMeasurement {
                    w: f64::NAN,
                    ..AuvpfMeasurement::default()
                };
                assert_eq!(
                    auvpf_controller_step(h, &bad, &mut cmd),
                    AuvpfStatus::NonFiniteMeasurement
                );
                assert_eq!(
                    auvpf_controller_step(h, ptr::null(), &mut cmd),
                    AuvpfStatus::NullPointer
                );
                assert_eq!(
                    auvpf_controller_step2(h, &bad, &mut cmd2, size_of::<AuvpfCommand2>()),
                    AuvpfStatus::NonFiniteMeasurement
                );
                assert_eq!(
                    auvpf_controller_step2(h, &bad, &mut cmd2, 3),
                    AuvpfStatus::InvalidArgument
                );
                assert_eq!(
                    auvpf_controller_reset(h, f64::NAN),
                    AuvpfStatus::InvalidArgument
                );
                assert_eq!(auvpf_controller_reset(h, 0.0), AuvpfStatus::Ok);
                assert_eq!(
                    auvpf_config_default(&mut small, 4, kind),
                    AuvpfStatus::InvalidArgument
                );
                assert_eq!(
                    auvpf_config_default_for_vehicle(&mut small, 4, kind, vehicle),
                    AuvpfStatus::InvalidArgument
                );
                assert!(!auvpf_last_error().is_null());
            }
            assert_eq!(
                allocations() - before,
                0,
                "controller {kind} on vehicle {vehicle}, {path_kind:?}"
            );
            // SAFETY: made by auvpf_controller_new.
            unsafe { auvpf_controller_free(h) };
        }
    }
}

/// The navigator: only its creation allocates (the handle and its history); reset,
/// update, estimate, specific force, step, the signals and their failures allocate
/// nothing.
#[test]
fn navigator_steps_do_not_allocate() {
    let name = std::ffi::CString::new("ocean-nav").unwrap();
    let (mut s, mut nav) = (ptr::null_mut(), ptr::null_mut());
    let first = AuvpfMeasurement {
        x: 2.0,
        z: 11.0,
        theta: 0.0,
        u: 1.5,
        w: 0.0,
        q: 0.0,
    };
    // SAFETY: live out-pointers, a NUL-terminated name; the handles are freed once.
    unsafe {
        assert_eq!(auvpf_scenario_new(name.as_ptr(), &mut s), AuvpfStatus::Ok);
        assert_eq!(auvpf_navigator_from_scenario(s, &mut nav), AuvpfStatus::Ok);
        let before = allocations();
        assert_eq!(auvpf_navigator_reset(nav, &first), AuvpfStatus::Ok);
        let mut e = AuvpfMeasurement::default();
        let mut values = [0.0; 24];
        for k in 1..2000u32 {
            if k.is_multiple_of(20) {
                auvpf_navigator_update(nav, AuvpfChannel::Q as u32, 0.001, 0);
                auvpf_navigator_update(nav, AuvpfChannel::Theta as u32, 0.0, 0);
            }
            if k.is_multiple_of(143) {
                auvpf_navigator_update(nav, AuvpfChannel::U as u32, 1.5, 100);
            }
            // Refusals too: an unknown channel, a reading older than the history.
            auvpf_navigator_update(nav, 9, 0.0, 0);
            auvpf_navigator_update(nav, AuvpfChannel::Z as u32, 11.0, 100_000);
            auvpf_navigator_estimate(nav, &mut e);
            auvpf_navigator_signals(nav, values.as_mut_ptr(), values.len());
            // The accelerometers' reading, and a refused one.
            auvpf_navigator_specific_force(nav, 0.01, -9.81);
            auvpf_navigator_specific_force(nav, f64::NAN, -9.81);
            auvpf_navigator_step(nav, 300.0, -100.0);
        }
        assert_eq!(allocations() - before, 0);
        assert!(e.z.is_finite());
        auvpf_navigator_free(nav);
        auvpf_scenario_free(s);
    }
}

/// The 3-D supervised step: only the handles' creation allocates; the step (nominal,
/// degraded on a stale heading, then its refusals) allocates nothing.
#[test]
fn supervised_3d_steps_do_not_allocate() {
    let name = std::ffi::CString::new("fault-remus3d-heading-dropout").unwrap();
    let (mut s, mut c, mut sup) = (ptr::null_mut(), ptr::null_mut(), ptr::null_mut());
    // SAFETY: a live C string, writable out pointers, handles freed once below.
    unsafe {
        assert_eq!(auvpf_scenario_new(name.as_ptr(), &mut s), AuvpfStatus::Ok);
        assert_eq!(auvpf_controller3d_from_scenario(s, &mut c), AuvpfStatus::Ok);
        assert_eq!(auvpf_supervisor_from_scenario(s, &mut sup), AuvpfStatus::Ok);
        auvpf_scenario_free(s);
    }
    let mut cmd = AuvpfCommand3d::default();
    let (mut mode, mut reason) = (0, 0);
    let n = size_of::<AuvpfCommand3d>();
    let before = allocations();
    // SAFETY: live handles and locals of the sizes passed.
    unsafe {
        for k in 0..3_000 {
            let t = k as f64 * 0.001;
            let m = AuvpfMeasurement3d {
                x: 1.5 * t,
                z: 10.0,
                u: 1.5,
                ..AuvpfMeasurement3d::default()
            };
            let mut ages = [0.0; 12];
            ages[5] = if k >= 1_000 { 1.5 } else { 0.0 };
            let st = auvpf_controller3d_step_supervised(
                c,
                sup,
                t,
                &m,
                ages.as_ptr(),
                &mut cmd,
                n,
                &mut mode,
                &mut reason,
            );
            assert_eq!(st, AuvpfStatus::Ok);
        }
        assert_eq!((mode, reason), (1, 32), "degraded, stale_psi");
        let m = AuvpfMeasurement3d::default();
        let st = auvpf_controller3d_step_supervised(
            c,
            sup,
            3.0,
            &m,
            ptr::null(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::NullPointer);
        let bad = AuvpfMeasurement3d { psi: f64::NAN, ..m };
        let st = auvpf_controller3d_step_supervised(
            c,
            sup,
            3.0,
            &bad,
            [0.0; 12].as_ptr(),
            &mut cmd,
            n,
            &mut mode,
            &mut reason,
        );
        assert_eq!(st, AuvpfStatus::NonFiniteMeasurement);
    }
    assert_eq!(allocations() - before, 0);
    // SAFETY: made above, freed once.
    unsafe {
        auvpf_controller3d_free(c);
        auvpf_supervisor_free(sup);
    }
}
