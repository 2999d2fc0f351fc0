//! Issue 20 through the C ABI: a huge but finite measurement (item 3), finite parameters
//! that give a non-finite command at t = 0 (item 4), and `auvpf_controller_step2` with a
//! size no header produces (item 8).

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::*;
use auvpf_c::*;
use core::mem::size_of;
use std::ffi::CStr;

/// Item 3: five good steps, u = 1e308, 10 000 good steps gave (0, 0) commands and NaN
/// telemetry with status OK; z = 1e308 stuck at (2000, 0). Now the huge sample is
/// refused with its own status naming the signal, the command is zero, and the next
/// 10 000 commands are bit for bit those of a controller that never saw it.
#[test]
fn a_huge_measurement_is_refused_and_leaves_no_trace() {
    for (field, kind) in [
        ("u", AuvpfControllerKind::EsoNtdBackstepping),
        ("z", AuvpfControllerKind::EsoNtdBackstepping),
        ("u", AuvpfControllerKind::FuzzySmc),
    ] {
        let cfg = config(kind);
        let p = path(AuvpfPathKind::Tanh);
        let (mut a, mut b) = (
            Handle::new(&cfg, &p).unwrap(),
            Handle::new(&cfg, &p).unwrap(),
        );
        for k in 0..5 {
            assert_eq!(a.step(&measurement(k)), b.step(&measurement(k)));
        }
        let before = a.telemetry();
        let mut m = measurement(5);
        match field {
            "u" => m.u = 1e308,
            _ => m.z = 1e308,
        }
        let (s, cmd) = a.step(&m);
        assert_eq!(
            s,
            AuvpfStatus::UnusableMeasurement,
            "{field}: {}",
            last_error()
        );
        assert_eq!((cmd.f_u, cmd.f_q), (0.0, 0.0));
        assert!(!last_key().is_empty() && !last_key().starts_with("measurement."));
        assert!(last_error().contains("would make"), "{}", last_error());
        assert_eq!(
            a.telemetry(),
            before,
            "a refused sample leaves the telemetry"
        );
        for k in 5..10_005 {
            let (ra, rb) = (a.step(&measurement(k)), b.step(&measurement(k)));
            assert_eq!(ra.0, AuvpfStatus::Ok, "{field} at {k}");
            assert_eq!(ra.1.f_u.to_bits(), rb.1.f_u.to_bits(), "{field} at {k}");
            assert_eq!(ra.1.f_q.to_bits(), rb.1.f_q.to_bits(), "{field} at {k}");
        }
        let t = a.telemetry();
        assert!(t.f_u.is_finite() && t.q_c.is_finite() && t.d_u_hat.is_finite());
    }
    // SAFETY: a static string.
    let name = unsafe { CStr::from_ptr(auvpf_status_name(6)) };
    assert_eq!(name.to_str().unwrap(), "AUVPF_STATUS_UNUSABLE_MEASUREMENT");
}

/// Item 4: through the C ABI these returned OK and then (0, 2000).
#[test]
fn parameters_that_give_a_non_finite_command_are_refused_naming_the_key() {
    let p = path(AuvpfPathKind::Tanh);
    type Set = fn(&mut AuvpfConfig);
    let cases: [(&str, Set); 5] = [
        ("vehicle.m11", |c| c.vehicle.m11 = 5e-324),
        ("controller.k1", |c| c.gains.k1 = 1e300),
        ("controller.k3", |c| c.gains.k3 = 1e300),
        ("controller.ntd.r", |c| c.ntd.r = 1e300),
        ("controller.ntd.h", |c| c.ntd.h = 1e-300),
    ];
    for (key, set) in cases {
        let mut cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
        set(&mut cfg);
        let (s, got, msg) = refused(&cfg, &p);
        assert_eq!(s, AuvpfStatus::InvalidArgument, "{key}: {msg}");
        assert_eq!(got, key, "{msg}");
    }
}

/// Item 8: `SIZE_MAX` returned OK although the header says a size that is no version's
/// `sizeof(AuvpfCommand2)` writes nothing; and it must not take a step either.
#[test]
fn step2_with_a_size_no_header_produces_writes_nothing_and_takes_no_step() {
    let cfg = config(AuvpfControllerKind::EsoNtdBackstepping);
    let p = path(AuvpfPathKind::Tanh);
    let (mut a, mut b) = (
        Handle::new(&cfg, &p).unwrap(),
        Handle::new(&cfg, &p).unwrap(),
    );
    a.step(&measurement(0));
    b.step(&measurement(0));
    for size in [usize::MAX, size_of::<AuvpfCommand2>() + 1, 1 << 40] {
        let mut cmd = AuvpfCommand2 {
            struct_size: 7,
            ..AuvpfCommand2::default()
        };
        // SAFETY: a live handle; with these sizes nothing may be written (the test).
        let s = unsafe { auvpf_controller_step2(a.0, &measurement(1), &mut cmd, size) };
        assert_eq!(s, AuvpfStatus::InvalidArgument, "size {size}");
        assert_eq!(last_key(), "command.struct_size");
        assert_eq!(cmd.struct_size, 7, "nothing written for size {size}");
        let mut t = AuvpfTelemetry::default();
        // SAFETY: as above.
        let s = unsafe { auvpf_controller_telemetry(a.0, &mut t, size) };
        assert_eq!(s, AuvpfStatus::InvalidArgument, "telemetry size {size}");
    }
    // A newer header's larger struct (a multiple of its alignment) is still served.
    let newer = size_of::<AuvpfCommand2>() + 8;
    let mut buf = [0u64; 16];
    // SAFETY: `buf` has 128 writable bytes, more than `newer`.
    let s = unsafe { auvpf_controller_step2(a.0, &measurement(1), buf.as_mut_ptr().cast(), newer) };
    assert_eq!(s, AuvpfStatus::Ok);
    let (_, cmd_b) = b.step2(&measurement(1));
    // SAFETY: filled by the library with this version's AuvpfCommand2.
    let cmd_a: AuvpfCommand2 = unsafe { buf.as_ptr().cast::<AuvpfCommand2>().read() };
    assert_eq!(
        cmd_a.f_u.to_bits(),
        cmd_b.f_u.to_bits(),
        "no step was taken before"
    );
}
