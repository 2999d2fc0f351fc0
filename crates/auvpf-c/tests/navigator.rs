//! The navigator through the C ABI (SPEC §15): made from a scenario's `[navigation]`
//! and `[sensors]` keys it is the core's `Navigator` with the simulator's resolution of
//! those keys, bit for bit; every refusal names its key; the signals are the
//! trajectory columns; a silent DVL is reported stale. With the inertial prediction the
//! accelerometers' specific force reaches it through `auvpf_navigator_specific_force`,
//! bit for bit as through the core's `Navigator::specific_force`.

// Calling the C entry points is the point of these tests.
#![allow(unsafe_code)]

use crate::common::*;
use auvpf_c::*;
use auvpf_core::navigation::{Channel, Entry, Navigator, Reading};
use auvpf_core::signal::Signals;
use auvpf_core::state::State;
use core::ptr;
use std::ffi::{CStr, CString};

/// An owned navigator.
struct Nav(*mut AuvpfNavigator);

impl Drop for Nav {
    fn drop(&mut self) {
        // SAFETY: made by auvpf_navigator_from_*, freed once.
        unsafe { auvpf_navigator_free(self.0) }
    }
}

fn from_scenario(name: &str, sets: &[(&str, &str)]) -> Result<Nav, (AuvpfStatus, String)> {
    let name = CString::new(name).unwrap();
    let mut s = ptr::null_mut();
    // SAFETY: a NUL-terminated name and a live out-pointer.
    assert_eq!(
        unsafe { auvpf_scenario_new(name.as_ptr(), &mut s) },
        AuvpfStatus::Ok
    );
    for (k, v) in sets {
        let (k, v) = (CString::new(*k).unwrap(), CString::new(*v).unwrap());
        // SAFETY: a live scenario, NUL-terminated strings.
        let st = unsafe { auvpf_config_set_text(s, k.as_ptr(), v.as_ptr()) };
        assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
    }
    let mut out = ptr::null_mut();
    // SAFETY: a live scenario and out-pointer.
    let st = unsafe { auvpf_navigator_from_scenario(s, &mut out) };
    // SAFETY: made above, freed once.
    unsafe { auvpf_scenario_free(s) };
    if st == AuvpfStatus::Ok {
        Ok(Nav(out))
    } else {
        assert!(out.is_null());
        Err((st, last_key()))
    }
}

/// The core navigator of built-in scenario `name` with `sets`, resolved as the simulator
/// resolves `[navigation]` (an independent construction, not through the C crate).
fn core_navigator(name: &str, sets: &[(&str, &str)]) -> Navigator<Vec<Entry>> {
    let sets: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let source = auvpf_sim::load::Source {
        origin: name.into(),
        text: auvpf_sim::builtin::builtin(name).unwrap().into(),
    };
    let s = auvpf_sim::Scenario::load(&source, &sets).unwrap().0;
    let sensors = auvpf_sim::build::sensors(&s).unwrap();
    let (params, history) = s
        .navigation
        .resolve(
            s.sample_time,
            s.vehicle.model(),
            &sensors,
            &auvpf_sim::build::navigation_sea(&s, &sensors),
        )
        .unwrap();
    Navigator::new(params, vec![Entry::EMPTY; history]).unwrap()
}

const FIRST: AuvpfMeasurement = AuvpfMeasurement {
    x: 2.0,
    z: 11.0,
    theta: 0.0,
    u: 1.5,
    w: 0.0,
    q: 0.0,
};

/// The readings of sample `k` on the typical sensors' schedule: (channel, value, age).
fn readings(k: u64) -> Vec<(Channel, f64, u32)> {
    let t = k as f64 * 1e-3;
    let wobble = (7.0 * t).sin();
    let mut r = Vec::new();
    if k.is_multiple_of(20) {
        r.push((Channel::X, 2.0 + 1.5 * t + 0.05 * wobble, 0));
        r.push((Channel::Theta, -0.02 + 0.003 * wobble, 0));
        r.push((Channel::Q, 0.001 * wobble, 0));
    }
    if k.is_multiple_of(100) {
        r.push((Channel::Z, 11.0 + 0.01 * t + 0.01 * wobble, 0));
    }
    if k.is_multiple_of(143) && k >= 100 {
        r.push((Channel::U, 1.5 + 0.02 * wobble, 100));
        r.push((Channel::W, 0.01 * wobble, 100));
    }
    r
}

fn estimate(n: &Nav) -> AuvpfMeasurement {
    let mut e = AuvpfMeasurement::default();
    // SAFETY: a live navigator and out-value.
    assert_eq!(
        unsafe { auvpf_navigator_estimate(n.0, &mut e) },
        AuvpfStatus::Ok
    );
    e
}

/// The accelerometers' reading of sample `k` (f_u, f_w), m/s², on a 50 Hz schedule
/// (every 20th sample from the first, held between): gravity at the pitch the readings
/// give (f = (g sin θ, −g cos θ) for u̇ = ẇ = q = 0) plus a small wobbling surge and
/// heave acceleration.
fn specific_force(k: u64) -> Option<(f64, f64)> {
    let t = k as f64 * 1e-3;
    let theta = -0.02 + 0.003 * (7.0 * t).sin();
    (k % 20 == 1).then(|| {
        (
            9.81 * theta.sin() + 0.01 * (3.0 * t).sin(),
            -9.81 * theta.cos() + 0.01 * (5.0 * t).cos(),
        )
    })
}

/// Who gets the accelerometers' readings in [`same_as_core`].
#[derive(Clone, Copy, PartialEq)]
enum Feed {
    /// Neither navigator.
    Neither,
    /// Both, the same readings; the C one also gets refused (NaN, ∞) calls between,
    /// which must change nothing.
    Both,
    /// The C navigator only (the model's prediction ignores them).
    COnly,
}

/// Drives the C navigator and the core's on the same readings and inputs (and the
/// accelerometers' readings as `feed` says); every estimate and every signal bit for
/// bit.
fn same_as_core(scenario: &str, sets: &[(&str, &str)]) -> AuvpfMeasurement {
    same_as_core_fed(scenario, sets, Feed::Neither, 3000)
}

fn same_as_core_fed(
    scenario: &str,
    sets: &[(&str, &str)],
    feed: Feed,
    samples: u64,
) -> AuvpfMeasurement {
    let n = from_scenario(scenario, sets).unwrap();
    let mut core = core_navigator(scenario, sets);
    // SAFETY: a live navigator and measurement.
    assert_eq!(
        unsafe { auvpf_navigator_reset(n.0, &FIRST) },
        AuvpfStatus::Ok
    );
    core.reset(&State::from_values([2.0, 11.0, 0.0, 1.5, 0.0, 0.0]))
        .unwrap();
    let mut last = FIRST;
    for k in 1..samples {
        for (c, v, age) in readings(k) {
            // SAFETY: a live navigator.
            let s = unsafe { auvpf_navigator_update(n.0, c as u32, v, age) };
            assert_eq!(s, AuvpfStatus::Ok, "{}", last_error());
            core.update(Reading {
                channel: c,
                value: v,
                age,
            })
            .unwrap();
        }
        let (e, want) = (estimate(&n), core.estimate().values());
        assert_eq!(
            [e.x, e.z, e.theta, e.u, e.w, e.q].map(f64::to_bits),
            want.map(f64::to_bits),
            "sample {k}"
        );
        last = e;
        if let (Some((a_u, a_w)), true) = (specific_force(k), feed != Feed::Neither) {
            // SAFETY: a live navigator.
            let s = unsafe { auvpf_navigator_specific_force(n.0, a_u, a_w) };
            assert_eq!(s, AuvpfStatus::Ok, "{}", last_error());
            if feed == Feed::Both {
                core.specific_force(a_u, a_w).unwrap();
                // Refused readings leave the C navigator as it was.
                // SAFETY: a live navigator.
                unsafe {
                    let s = auvpf_navigator_specific_force(n.0, f64::NAN, a_w);
                    assert_eq!(s, AuvpfStatus::InvalidArgument);
                    let s = auvpf_navigator_specific_force(n.0, a_u, f64::NEG_INFINITY);
                    assert_eq!(s, AuvpfStatus::InvalidArgument);
                }
            }
        }
        let (f_u, f_q) = (300.0 + 10.0 * (k as f64 * 1e-3).cos(), -150.0);
        // SAFETY: a live navigator.
        assert_eq!(
            unsafe { auvpf_navigator_step(n.0, f_u, f_q) },
            AuvpfStatus::Ok,
            "{}",
            last_error()
        );
        core.step(f_u, f_q).unwrap();
        let mut values = [0.0; 24];
        // SAFETY: a live navigator and 24 writable doubles.
        let s = unsafe { auvpf_navigator_signals(n.0, values.as_mut_ptr(), values.len()) };
        assert_eq!(s, AuvpfStatus::Ok);
        let mut want = [0.0; 24];
        core.telemetry().signals().write(&mut want);
        assert_eq!(
            values.map(f64::to_bits),
            want.map(f64::to_bits),
            "sample {k}"
        );
    }
    last
}

/// `ocean-nav` with both accelerometers at the AHRS's 50 Hz (the `typical` preset's
/// MTi-300) and the inertial prediction.
const INERTIAL: [(&str, &str); 3] = [
    ("sensors.acc_u.rate", "50"),
    ("sensors.acc_w.rate", "50"),
    ("navigation.prediction", "inertial"),
];

#[test]
fn an_inertial_navigator_is_the_cores_bit_for_bit() {
    let inertial = same_as_core_fed("ocean-nav", &INERTIAL, Feed::Both, 600);
    // The specific force drives u: the same readings with the model's prediction give
    // another estimate.
    let model = same_as_core_fed("ocean-nav", &INERTIAL[..2], Feed::Both, 600);
    assert_ne!(inertial.u.to_bits(), model.u.to_bits());
    // It follows the readings (u = 1.5 ± 0.02 m/s from the DVL, the accelerometers
    // consistent with them to 0.01 m/s²).
    assert!((inertial.u - 1.5).abs() < 0.05, "{}", inertial.u);
    assert!(inertial.w.abs() < 0.05, "{}", inertial.w);
}

#[test]
fn with_the_models_prediction_the_specific_force_changes_nothing() {
    // The C navigator fed the accelerometers, the core's not: bit for bit all the same.
    same_as_core_fed("ocean-nav", &INERTIAL[..2], Feed::COnly, 600);
}

#[test]
fn the_specific_force_refusals_name_their_argument() {
    let n = from_scenario("ocean-nav", &INERTIAL).unwrap();
    // SAFETY: a live navigator (and NULL where NULL is being tested).
    unsafe {
        assert_eq!(
            auvpf_navigator_specific_force(ptr::null_mut(), 0.0, -9.81),
            AuvpfStatus::NullPointer
        );
        assert_eq!(last_key(), "navigator");
        assert_eq!(
            auvpf_navigator_specific_force(n.0, 0.0, -9.81),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "navigator", "before reset: {}", last_error());
        assert!(
            last_error().contains("auvpf_navigator_reset"),
            "{}",
            last_error()
        );
        assert_eq!(auvpf_navigator_reset(n.0, &FIRST), AuvpfStatus::Ok);
        // An inertial step with no accelerometer sample since the reset: refused, named,
        // and the navigator is still at sample 0.
        assert_eq!(
            auvpf_navigator_step(n.0, 300.0, 0.0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "specific_force", "{}", last_error());
        assert!(
            last_error().contains("auvpf_navigator_specific_force"),
            "{}",
            last_error()
        );
        for (f_u, f_w, key) in [
            (f64::NAN, -9.81, "f_u"),
            (f64::INFINITY, -9.81, "f_u"),
            (0.0, f64::NAN, "f_w"),
            (0.0, f64::NEG_INFINITY, "f_w"),
        ] {
            assert_eq!(
                auvpf_navigator_specific_force(n.0, f_u, f_w),
                AuvpfStatus::InvalidArgument
            );
            assert_eq!(last_key(), key, "({f_u}, {f_w}): {}", last_error());
            assert!(last_error().contains("finite"), "{}", last_error());
        }
        // Refused readings are not a sample: the step is still refused.
        assert_eq!(
            auvpf_navigator_step(n.0, 300.0, 0.0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "specific_force");
        assert_eq!(
            auvpf_navigator_specific_force(n.0, 0.0, -9.81),
            AuvpfStatus::Ok
        );
        assert_eq!(auvpf_navigator_step(n.0, 300.0, 0.0), AuvpfStatus::Ok);
        // A new reset forgets the sample.
        assert_eq!(auvpf_navigator_reset(n.0, &FIRST), AuvpfStatus::Ok);
        assert_eq!(
            auvpf_navigator_step(n.0, 300.0, 0.0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "specific_force");
    }
    // Level at rest but for u, reading (0, −g): after one step u and w are as they were;
    // reading (0.5, −g): u gains T · 0.5 (no bias at the reset, θ = q = w = 0).
    for (a_u, want_u) in [(0.0, 1.5), (0.5, 1.5 + 1e-3 * 0.5)] {
        let n = from_scenario("ocean-nav", &INERTIAL).unwrap();
        let mut values = [0.0; 24];
        // SAFETY: a live navigator and 24 writable doubles.
        unsafe {
            assert_eq!(auvpf_navigator_reset(n.0, &FIRST), AuvpfStatus::Ok);
            assert_eq!(
                auvpf_navigator_specific_force(n.0, a_u, -9.81),
                AuvpfStatus::Ok
            );
            assert_eq!(auvpf_navigator_step(n.0, 300.0, 0.0), AuvpfStatus::Ok);
            let s = auvpf_navigator_signals(n.0, values.as_mut_ptr(), values.len());
            assert_eq!(s, AuvpfStatus::Ok);
        }
        // u_nav, w_nav: the estimate (the output stage follows the prediction).
        assert!((values[3] - want_u).abs() < 1e-12, "{a_u}: {}", values[3]);
        assert!(values[4].abs() < 1e-12, "{a_u}: {}", values[4]);
    }
}

#[test]
fn a_scenario_navigator_is_the_cores_bit_for_bit() {
    let default = same_as_core("ocean-nav", &[]);
    // A `[navigation]` key reaches the navigator: a noisier depth channel gives another
    // estimate, the core's with the same key.
    let noisy = same_as_core("ocean-nav", &[("navigation.noise.z", "0.5")]);
    assert_ne!(default.z.to_bits(), noisy.z.to_bits());
    // The estimate follows the readings (the last depth reading is 11.03 m).
    assert!((default.z - 11.03).abs() < 0.05, "{}", default.z);
    assert!((default.u - 1.5).abs() < 0.1, "{}", default.u);
}

#[test]
fn refusals_name_the_key() {
    // `ocean` has no [navigation] table: kind = "none".
    let (s, key) = from_scenario("ocean", &[]).err().unwrap();
    assert_eq!(
        (s, key.as_str()),
        (AuvpfStatus::InvalidArgument, "navigation.kind")
    );
    assert!(last_error().contains("ekf"), "{}", last_error());
    // A history that cannot hold the DVL's 100-sample latency.
    let (_, key) = from_scenario("ocean-nav", &[("navigation.history", "5")])
        .err()
        .unwrap();
    assert_eq!(key, "navigation.history");
    let n = from_scenario("ocean-nav", &[]).unwrap();
    // SAFETY: a live navigator (and NULL where NULL is being tested).
    unsafe {
        assert_eq!(
            auvpf_navigator_update(n.0, 3, 1.5, 0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "navigator", "before reset: {}", last_error());
        assert_eq!(auvpf_navigator_reset(n.0, &FIRST), AuvpfStatus::Ok);
        assert_eq!(
            auvpf_navigator_update(n.0, 6, 1.0, 0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "channel");
        assert_eq!(
            auvpf_navigator_update(n.0, 3, f64::NAN, 0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "u");
        assert_eq!(
            auvpf_navigator_update(n.0, 3, 1.5, 5000),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "age");
        assert_eq!(
            auvpf_navigator_step(n.0, f64::INFINITY, 0.0),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(last_key(), "F_u");
        assert_eq!(
            auvpf_navigator_reset(ptr::null_mut(), &FIRST),
            AuvpfStatus::NullPointer
        );
        assert_eq!(last_key(), "navigator");
        assert_eq!(
            auvpf_navigator_estimate(n.0, ptr::null_mut()),
            AuvpfStatus::NullPointer
        );
        assert_eq!(last_key(), "estimate");
        let mut few = [0.0; 3];
        let s = auvpf_navigator_signals(n.0, few.as_mut_ptr(), few.len());
        assert_eq!(
            (s, last_key().as_str()),
            (AuvpfStatus::InvalidArgument, "count")
        );
    }
}

#[test]
fn signals_are_the_trajectory_columns_and_a_silent_dvl_is_stale() {
    let n = from_scenario("ocean-nav", &[]).unwrap();
    assert_eq!(auvpf_navigator_signal_count(), 24);
    let columns: Vec<&str> = auvpf_sim::navigation::columns().copied().collect();
    for (i, want) in columns.iter().enumerate() {
        // SAFETY: a live navigator; the strings live as long as it.
        let (name, unit) = unsafe {
            (
                CStr::from_ptr(auvpf_navigator_signal_name(n.0, i, 0)),
                CStr::from_ptr(auvpf_navigator_signal_name(n.0, i, 1)),
            )
        };
        assert_eq!(name.to_str().unwrap(), *want);
        assert!(!unit.to_bytes().is_empty());
    }
    // SAFETY: a live navigator.
    assert!(unsafe { auvpf_navigator_signal_name(n.0, 24, 0) }.is_null());
    // 1.5 s of gyro and pitch readings only: the DVL (timeout 1 s) goes stale, the gyro
    // does not.
    // SAFETY: a live navigator and out-values.
    unsafe {
        assert_eq!(auvpf_navigator_reset(n.0, &FIRST), AuvpfStatus::Ok);
        for k in 1..1500u64 {
            if k.is_multiple_of(20) {
                auvpf_navigator_update(n.0, AuvpfChannel::Q as u32, 0.0, 0);
                auvpf_navigator_update(n.0, AuvpfChannel::Theta as u32, 0.0, 0);
            }
            auvpf_navigator_step(n.0, 0.0, 0.0);
        }
        let (mut u, mut q) = (-1, -1);
        assert_eq!(
            auvpf_navigator_stale(n.0, AuvpfChannel::U as u32, &mut u),
            AuvpfStatus::Ok
        );
        assert_eq!(
            auvpf_navigator_stale(n.0, AuvpfChannel::Q as u32, &mut q),
            AuvpfStatus::Ok
        );
        assert_eq!((u, q), (1, 0));
    }
}
