//! The primary C interface, a scenario by its keys, and the frozen structs as a shim
//! over it: a controller made from `AuvpfConfig`/`AuvpfPath` is the controller made from
//! the same keys, bit for bit, and every key a scenario file has is reachable from C with
//! the scenario file's refusals.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::*;
use auvpf_c::*;
use core::ptr;
use std::ffi::{CStr, CString};

/// An owned scenario.
struct Scn(*mut AuvpfScenario);

impl Drop for Scn {
    fn drop(&mut self) {
        // SAFETY: made by auvpf_scenario_new/from_toml, freed once.
        unsafe { auvpf_scenario_free(self.0) }
    }
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

fn scenario(name: Option<&str>) -> Scn {
    let name = name.map(c);
    let mut out = ptr::null_mut();
    // SAFETY: a NUL-terminated name or NULL, a live out-pointer.
    let s =
        unsafe { auvpf_scenario_new(name.as_ref().map_or(ptr::null(), |n| n.as_ptr()), &mut out) };
    assert_eq!(s, AuvpfStatus::Ok, "{}", last_error());
    Scn(out)
}

fn set(s: &Scn, key: &str, value: f64) -> AuvpfStatus {
    // SAFETY: a live scenario and a NUL-terminated key.
    unsafe { auvpf_config_set(s.0, c(key).as_ptr(), value) }
}

fn set_text(s: &Scn, key: &str, value: &str) -> AuvpfStatus {
    // SAFETY: as above.
    unsafe { auvpf_config_set_text(s.0, c(key).as_ptr(), c(value).as_ptr()) }
}

fn get(s: &Scn, key: &str) -> Result<f64, String> {
    let mut v = f64::NAN;
    // SAFETY: as above, and a live out-value.
    match unsafe { auvpf_config_get(s.0, c(key).as_ptr(), &mut v) } {
        AuvpfStatus::Ok => Ok(v),
        _ => Err(last_error()),
    }
}

fn controller(s: &Scn) -> Result<Handle, String> {
    let mut h = ptr::null_mut();
    // SAFETY: a live scenario and out-pointer.
    match unsafe { auvpf_controller_from_scenario(s.0, &mut h) } {
        AuvpfStatus::Ok => Ok(Handle(h)),
        _ => {
            assert!(h.is_null());
            Err(last_error())
        }
    }
}

/// Steps `a` and `b` on the same measurements; every command (actuators included) and
/// every signal bit for bit.
fn same_steps(a: &mut Handle, b: &mut Handle, steps: usize, what: &str) {
    for k in 0..steps {
        let m = measurement(k);
        let (sa, ca) = a.step2(&m);
        let (sb, cb) = b.step2(&m);
        assert_eq!((sa, sb), (AuvpfStatus::Ok, AuvpfStatus::Ok), "{what}");
        assert_eq!(
            [ca.f_u, ca.f_q, ca.n_cmd, ca.delta_cmd].map(f64::to_bits),
            [cb.f_u, cb.f_q, cb.n_cmd, cb.delta_cmd].map(f64::to_bits),
            "{what}, step {k}"
        );
        assert_eq!(signals(a), signals(b), "{what}, step {k}");
    }
}

/// Every signal's name and value bits.
fn signals(h: &Handle) -> Vec<(String, u64)> {
    let mut n = 0;
    // SAFETY: a live handle and out-count.
    assert_eq!(
        unsafe { auvpf_controller_signal_count(h.0, &mut n) },
        AuvpfStatus::Ok
    );
    let mut values = vec![0.0; n];
    // SAFETY: `n` writable doubles.
    assert_eq!(
        unsafe { auvpf_controller_signals(h.0, values.as_mut_ptr(), n) },
        AuvpfStatus::Ok
    );
    (0..n)
        .map(|i| {
            // SAFETY: i < n: a NUL-terminated name owned by the handle.
            let name = unsafe { CStr::from_ptr(auvpf_controller_signal_name(h.0, i)) };
            (name.to_string_lossy().into_owned(), values[i].to_bits())
        })
        .collect()
}

/// The frozen structs are a shim over the keys: for every controller of the frozen
/// numbering, both vehicles, every guidance law and a changed member of each group, the
/// controller of `auvpf_controller_new` is the controller of the same keys set with
/// `auvpf_config_set` on the same defaults.
#[test]
fn the_frozen_structs_build_the_controller_of_their_keys() {
    let kinds = [
        (
            AuvpfControllerKind::EsoNtdBackstepping,
            "eso-ntd-backstepping",
        ),
        (AuvpfControllerKind::Backstepping, "backstepping"),
        (AuvpfControllerKind::FuzzySmc, "fuzzy-smc"),
        (AuvpfControllerKind::PidDepth, "pid-depth"),
    ];
    let vehicles = [
        (AuvpfVehicleKind::Paper, "paper"),
        (AuvpfVehicleKind::Remus100, "remus100"),
    ];
    let laws = [
        (AuvpfGuidanceKind::Los, "los"),
        (AuvpfGuidanceKind::Ilos, "ilos"),
        (AuvpfGuidanceKind::Alos, "alos"),
    ];
    let mut compared = 0;
    for (kind, kind_name) in kinds {
        for (vehicle, preset) in vehicles {
            for (law, law_name) in laws {
                let mut cfg = config_on(kind, vehicle);
                cfg.guidance.kind = law as u32;
                cfg.gains.k1 = 4.5;
                cfg.eso.omega2 = 15.0;
                cfg.smc.eta_q = 0.4;
                cfg.pid.k_pz = 0.12;
                cfg.guidance.gamma = 0.01;
                cfg.guidance.kappa = 0.3;
                cfg.actuators.t_delta = 0.12;
                cfg.sample_time = 0.002;
                cfg.omega0 = 1.5;
                let mut p = path(AuvpfPathKind::Sine);
                p.sine.amplitude = 1.5;
                let mut shim = Handle::new(&cfg, &p).unwrap();
                let s = scenario(None);
                assert_eq!(set_text(&s, "vehicle.preset", preset), AuvpfStatus::Ok);
                assert_eq!(set_text(&s, "controller.kind", kind_name), AuvpfStatus::Ok);
                assert_eq!(
                    set_text(&s, "controller.guidance.kind", law_name),
                    AuvpfStatus::Ok
                );
                assert_eq!(set_text(&s, "path.kind", "sine"), AuvpfStatus::Ok);
                for (key, value) in [
                    ("controller.k1", 4.5),
                    ("controller.eso.omega2", 15.0),
                    ("controller.smc.eta_q", 0.4),
                    ("controller.pid.k_pz", 0.12),
                    ("controller.guidance.gamma", 0.01),
                    ("controller.guidance.kappa", 0.3),
                    ("sample_time", 0.002),
                    ("initial.omega", 1.5),
                    ("path.amplitude", 1.5),
                ] {
                    assert_eq!(
                        set(&s, key, value),
                        AuvpfStatus::Ok,
                        "{key}: {}",
                        last_error()
                    );
                }
                if vehicle == AuvpfVehicleKind::Remus100 {
                    assert_eq!(set(&s, "vehicle.actuators.T_delta", 0.12), AuvpfStatus::Ok);
                }
                let mut keys = controller(&s).unwrap();
                let what = format!("{kind_name} on {preset} with {law_name}");
                same_steps(&mut shim, &mut keys, 400, &what);
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 24);
}

#[test]
fn every_key_is_reachable_and_refused_as_a_scenario_file_refuses_it() {
    let s = scenario(Some("uncertain"));
    assert_eq!(get(&s, "controller.eso.omega1"), Ok(20.0));
    assert_eq!(get(&s, "plant.scale.m33"), Ok(0.9));
    assert_eq!(set(&s, "controller.eso.omega1", 25.0), AuvpfStatus::Ok);
    assert_eq!(get(&s, "controller.eso.omega1"), Ok(25.0));
    // A key no frozen struct has a member for: the sea, the sensors, the plant.
    assert_eq!(set(&s, "ocean.current.speed", 0.2), AuvpfStatus::Ok);
    assert_eq!(get(&s, "ocean.current.speed"), Ok(0.2));
    // Integer keys take integral doubles.
    assert_eq!(set(&s, "rk4_substeps", 2.0), AuvpfStatus::Ok);
    assert_eq!(get(&s, "rk4_substeps"), Ok(2.0));
    assert_eq!(set(&s, "rk4_substeps", 2.5), AuvpfStatus::InvalidArgument);
    // An unknown key: named, with the closest one, and the scenario unchanged.
    assert_eq!(
        set(&s, "controller.eso.omega5", 1.0),
        AuvpfStatus::InvalidArgument
    );
    let msg = last_error();
    assert!(
        msg.contains("controller.eso.omega5") && msg.contains("did you mean"),
        "{msg}"
    );
    assert_eq!(last_key(), "controller.eso.omega5");
    assert_eq!(
        set(&s, "controller.k1", f64::NAN),
        AuvpfStatus::InvalidArgument
    );
    assert_eq!(last_key(), "controller.k1");
    assert_eq!(
        get(&s, "controller.k1"),
        Ok(5.0),
        "a refused set changes nothing"
    );
    assert!(get(&s, "controller.kind")
        .unwrap_err()
        .contains("not a number"));
    // A value out of its domain is refused when the controller is made, by its key.
    assert_eq!(set(&s, "controller.eso.omega1", 2500.0), AuvpfStatus::Ok);
    let msg = controller(&s).unwrap_err();
    assert!(
        msg.contains("`controller.eso.omega1`") && msg.contains("diverge"),
        "{msg}"
    );
    assert_eq!(last_key(), "controller.eso.omega1");
    // Text keys and kinds by name, the registry's did-you-mean included.
    assert_eq!(
        set_text(&s, "controller.kind", "fuzy-smc"),
        AuvpfStatus::InvalidArgument
    );
    assert!(
        last_error().contains("did you mean `fuzzy-smc`"),
        "{}",
        last_error()
    );
    assert_eq!(set_text(&s, "path.kind", "waypoints"), AuvpfStatus::Ok);
    assert_eq!(
        set_text(&s, "path.points", "[[0, 10], [40, 12], [80, 11]]"),
        AuvpfStatus::Ok
    );
    assert_eq!(set(&s, "controller.eso.omega1", 20.0), AuvpfStatus::Ok);
    let mut h = controller(&s).unwrap();
    // SAFETY: a live handle: its name is a NUL-terminated string it owns.
    let name = unsafe { CStr::from_ptr(auvpf_controller_name(h.0)) };
    assert_eq!(name.to_str().unwrap(), "eso-ntd-backstepping");
    assert_eq!(h.step(&measurement(0)).0, AuvpfStatus::Ok);
    let names: Vec<String> = signals(&h).into_iter().map(|(n, _)| n).collect();
    assert_eq!(&names[..3], ["x_F", "z_F", "x_e"]);
    assert!(
        names.iter().any(|n| n == "d_v_hat") && names.len() == 18,
        "{names:?}"
    );
}

#[test]
fn a_scenario_text_and_its_toml_make_the_same_controller() {
    let s = scenario(Some("remus-tanh"));
    let mut needed = 0;
    // SAFETY: a live scenario; NULL buffer asks for the size.
    let st = unsafe { auvpf_scenario_to_toml(s.0, ptr::null_mut(), 0, &mut needed) };
    assert_eq!(st, AuvpfStatus::InvalidArgument);
    let mut buf = vec![0u8; needed];
    // SAFETY: `needed` writable bytes.
    let st = unsafe { auvpf_scenario_to_toml(s.0, buf.as_mut_ptr().cast(), needed, &mut needed) };
    assert_eq!(st, AuvpfStatus::Ok);
    let text = CStr::from_bytes_with_nul(&buf).unwrap();
    let mut from_text = ptr::null_mut();
    // SAFETY: a NUL-terminated text and a live out-pointer.
    let st = unsafe { auvpf_controller_from_toml(text.as_ptr(), &mut from_text) };
    assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
    let mut a = Handle(from_text);
    let mut b = controller(&s).unwrap();
    same_steps(&mut a, &mut b, 300, "remus-tanh");
    // Malformed text names the line.
    let mut out = ptr::null_mut();
    // SAFETY: as above.
    let st = unsafe { auvpf_controller_from_toml(c("[controller\nk1 = 2").as_ptr(), &mut out) };
    assert_eq!(st, AuvpfStatus::InvalidArgument);
    assert!(
        out.is_null() && last_error().contains("line 1"),
        "{}",
        last_error()
    );
}

#[test]
fn signals_before_the_first_step_are_zero_and_the_count_is_checked() {
    let s = scenario(None);
    let h = controller(&s).unwrap();
    let mut n = 0;
    // SAFETY: live handle and out-count.
    unsafe { auvpf_controller_signal_count(h.0, &mut n) };
    assert!(signals(&h).iter().all(|(_, bits)| *bits == 0));
    let mut short = vec![0.0; n - 1];
    // SAFETY: `n - 1` writable doubles, which the call refuses to overrun.
    let st = unsafe { auvpf_controller_signals(h.0, short.as_mut_ptr(), n - 1) };
    assert_eq!(st, AuvpfStatus::InvalidArgument);
    // SAFETY: a live handle; out-of-range index gives NULL.
    assert!(unsafe { auvpf_controller_signal_name(h.0, n) }.is_null());
    // SAFETY: as above.
    let unit = unsafe { CStr::from_ptr(auvpf_controller_signal_unit(h.0, 0)) };
    assert_eq!(unit.to_str().unwrap(), "m");
}
