//! The supervisor through C (SPEC §16): made from a scenario's keys, it decides what the
//! core's `Supervisor` decides, bit for bit, reports its mode and reason as codes with
//! names, and refuses bad keys and NULLs with a status.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::*;
use auvpf_c::*;
use auvpf_core::controller::{ActuatorCommand, Command, Measurement};
use auvpf_core::supervisor::{CommandLimits, Inputs, Supervisor, SupervisorParams};
use core::ptr;
use std::ffi::{CStr, CString};

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// A scenario (built-in `name`) with `sets`, and its supervisor (or the refusal).
fn supervisor(name: &str, sets: &[(&str, f64)]) -> Result<*mut AuvpfSupervisor, AuvpfStatus> {
    let mut s = ptr::null_mut();
    // SAFETY: a NUL-terminated name, a live out-pointer.
    assert_eq!(
        unsafe { auvpf_scenario_new(c(name).as_ptr(), &mut s) },
        AuvpfStatus::Ok
    );
    for (k, v) in sets {
        // SAFETY: a live scenario, a NUL-terminated key.
        let st = unsafe { auvpf_config_set(s, c(k).as_ptr(), *v) };
        if st != AuvpfStatus::Ok {
            // SAFETY: made above, freed once.
            unsafe { auvpf_scenario_free(s) };
            return Err(st);
        }
    }
    let mut out = ptr::null_mut();
    // SAFETY: a live scenario and out-pointer.
    let st = unsafe { auvpf_supervisor_from_scenario(s, &mut out) };
    // SAFETY: made above, freed once.
    unsafe { auvpf_scenario_free(s) };
    if st == AuvpfStatus::Ok {
        Ok(out)
    } else {
        assert!(out.is_null());
        Err(st)
    }
}

fn step(
    sup: *mut AuvpfSupervisor,
    t: f64,
    m: &AuvpfMeasurement,
    ages: &[f64; 6],
    cmd: &AuvpfCommand2,
) -> (AuvpfStatus, AuvpfCommand2, u32, u32) {
    let (mut out, mut mode, mut reason) = (AuvpfCommand2::default(), 9, 99);
    // SAFETY: a live handle, readable inputs, writable outputs.
    let st = unsafe {
        auvpf_supervisor_step(
            sup,
            t,
            m,
            ages.as_ptr(),
            cmd,
            &mut out,
            &mut mode,
            &mut reason,
        )
    };
    (st, out, mode, reason)
}

fn name(p: *const std::ffi::c_char) -> Option<String> {
    // SAFETY: NULL or a static NUL-terminated name.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string())
}

const LEVEL: AuvpfMeasurement = AuvpfMeasurement {
    x: 0.0,
    z: 10.0,
    theta: 0.0,
    u: 1.5,
    w: 0.0,
    q: 0.0,
};

fn fins(n: f64, delta: f64) -> AuvpfCommand2 {
    AuvpfCommand2 {
        struct_size: core::mem::size_of::<AuvpfCommand2>() as u32,
        has_actuators: 1,
        f_u: 10.0,
        f_q: -5.0,
        n_cmd: n,
        delta_cmd: delta,
    }
}

#[test]
fn the_c_supervisor_decides_as_the_core_does() {
    let sup = supervisor(
        "fault-remus-sensor-dropout",
        &[("supervisor.stale_abort", 3.0)],
    )
    .unwrap();
    // The core's twin: the scenario's keys, REMUS's limits.
    let p = SupervisorParams {
        depth_min: 2.0,
        depth_max: 25.0,
        stale_abort: 3.0,
        ..SupervisorParams::default()
    };
    let mut twin = Supervisor::new(p).unwrap();
    let limits = CommandLimits {
        f_u: 2000.0,
        f_q: 2000.0,
        actuators: Some((
            auvpf_core::allocation::FinPropellerParams::REMUS100.n_max,
            auvpf_core::allocation::FinPropellerParams::REMUS100.delta_max,
        )),
    };
    let mut modes = Vec::new();
    for k in 0..600 {
        let t = k as f64 * 0.01;
        // The depth channel stops at 1 s: stale (degraded) after 2 s, abort after 4 s.
        let mut ages = [0.0; 6];
        ages[1] = (t - 1.0).max(0.0);
        let m = AuvpfMeasurement {
            x: 1.5 * t,
            ..LEVEL
        };
        let cmd = fins(150.0, 0.01 * (k % 7) as f64);
        let (st, out, mode, reason) = step(sup, t, &m, &ages, &cmd);
        assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
        let core_cmd = Command {
            f_u: cmd.f_u,
            f_q: cmd.f_q,
            actuators: Some(ActuatorCommand {
                n: cmd.n_cmd,
                delta: cmd.delta_cmd,
            }),
        };
        let d = twin.step(&Inputs {
            t,
            measurement: &Measurement::from_values([m.x, m.z, m.theta, m.u, m.w, m.q]),
            estimate: None,
            ages: &ages,
            command: &core_cmd,
            limits: &limits,
        });
        assert_eq!((mode, reason), (d.mode as u32, u32::from(d.reason.code())));
        let a = d.command.actuators.unwrap();
        assert_eq!(
            [out.f_u, out.f_q, out.n_cmd, out.delta_cmd].map(f64::to_bits),
            [d.command.f_u, d.command.f_q, a.n, a.delta].map(f64::to_bits)
        );
        modes.push(mode);
    }
    // Nominal, then degraded from t > 2 s, abort from t > 4 s: each transition once.
    let changes: Vec<(usize, u32)> = modes
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] != w[1])
        .map(|(i, w)| (i + 1, w[1]))
        .collect();
    assert_eq!(changes, [(201, 1), (401, 2)]);
    // SAFETY: made by auvpf_supervisor_from_scenario, freed once.
    unsafe { auvpf_supervisor_free(sup) };
}

#[test]
fn codes_have_names() {
    assert_eq!(
        name(auvpf_supervisor_mode_name(2)).as_deref(),
        Some("abort")
    );
    assert_eq!(name(auvpf_supervisor_mode_name(3)), None);
    assert_eq!(
        name(auvpf_supervisor_reason_name(11)).as_deref(),
        Some("stale_z")
    );
    assert_eq!(
        name(auvpf_supervisor_reason_name(22)).as_deref(),
        Some("frozen_theta")
    );
    assert_eq!(name(auvpf_supervisor_reason_name(7)), None);
    assert_eq!(name(auvpf_supervisor_reason_name(u32::MAX)), None);
    // A 3-D run's stale channels (codes 30–35, the trajectory's `mode_reason`) have
    // their own names, not the last vertical channel's.
    let three_d: Vec<_> = (30..=36)
        .map(|code| name(auvpf_supervisor_reason_name(code)))
        .collect();
    let want = [
        "stale_y",
        "stale_phi",
        "stale_psi",
        "stale_v",
        "stale_p",
        "stale_r",
    ];
    assert_eq!(three_d[..6], want.map(|w| Some(w.to_string())));
    assert_eq!(three_d[6], None);
    assert_eq!(
        name(auvpf_supervisor_reason_name(15)).as_deref(),
        Some("stale_q")
    );
    // Every code, C's name is the core's (the run's `mode_reason` name), or none for both.
    for code in 0..=255u8 {
        let core = auvpf_core::supervisor::Reason::from_code(code).map(|r| r.name());
        assert_eq!(
            name(auvpf_supervisor_reason_name(u32::from(code))).as_deref(),
            core,
            "code {code}"
        );
    }
}

#[test]
fn bad_keys_and_nulls_are_refused_with_a_status() {
    assert_eq!(
        supervisor("remus-tanh", &[("supervisor.depth_max", -1.0)]),
        Err(AuvpfStatus::InvalidArgument)
    );
    assert!(
        last_error().contains("supervisor.depth_max"),
        "{}",
        last_error()
    );
    // Without [supervisor] the defaults serve.
    let sup = supervisor("remus-tanh", &[]).unwrap();
    let cmd = fins(0.0, 0.0);
    let mut out = AuvpfCommand2::default();
    let (mut mode, mut reason) = (0, 0);
    // SAFETY: a NULL measurement is refused before anything is read.
    let st = unsafe {
        auvpf_supervisor_step(
            sup,
            0.0,
            ptr::null(),
            [0.0; 6].as_ptr(),
            &cmd,
            &mut out,
            &mut mode,
            &mut reason,
        )
    };
    assert_eq!(st, AuvpfStatus::NullPointer);
    assert_eq!(last_key(), "measurement");
    let bad = AuvpfCommand2 {
        struct_size: 3,
        ..cmd
    };
    assert_eq!(
        step(sup, 0.0, &LEVEL, &[0.0; 6], &bad).0,
        AuvpfStatus::InvalidArgument
    );
    assert_eq!(step(sup, 0.0, &LEVEL, &[0.0; 6], &cmd).0, AuvpfStatus::Ok);
    // SAFETY: made above, freed once; NULL is ignored.
    unsafe {
        auvpf_supervisor_free(sup);
        auvpf_supervisor_free(ptr::null_mut());
    }
}
