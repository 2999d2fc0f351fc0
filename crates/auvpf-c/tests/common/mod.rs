//! Helpers shared by the tests that call the C entry points: defaults through the C
//! functions, an owning handle, the last error, a measurement trajectory, and the
//! bit-for-bit comparison with a core controller.
#![allow(unsafe_code)] // These helpers call the C entry points.

use auvpf_c::*;
use auvpf_core::controller::{Controller, Measurement, Telemetry};
use auvpf_core::signal::Signals;
use core::mem::size_of;
use core::ptr;
use std::ffi::CStr;

/// `auvpf_config_default` for `kind` (the paper's vehicle).
pub fn config(kind: AuvpfControllerKind) -> AuvpfConfig {
    let mut cfg = AuvpfConfig::default();
    // SAFETY: a live local of the size passed.
    let s = unsafe { auvpf_config_default(&mut cfg, size_of::<AuvpfConfig>(), kind as u32) };
    assert_eq!(s, AuvpfStatus::Ok);
    cfg
}

/// `auvpf_config_default_for_vehicle` for `kind` on `vehicle`.
pub fn config_on(kind: AuvpfControllerKind, vehicle: AuvpfVehicleKind) -> AuvpfConfig {
    let mut cfg = AuvpfConfig::default();
    // SAFETY: a live local of the size passed.
    let s = unsafe {
        auvpf_config_default_for_vehicle(
            &mut cfg,
            size_of::<AuvpfConfig>(),
            kind as u32,
            vehicle as u32,
        )
    };
    assert_eq!(s, AuvpfStatus::Ok);
    cfg
}

/// `auvpf_path_default` for `kind`.
pub fn path(kind: AuvpfPathKind) -> AuvpfPath {
    let mut p = AuvpfPath::default();
    // SAFETY: a live local of the size passed.
    let s = unsafe { auvpf_path_default(&mut p, size_of::<AuvpfPath>(), kind as u32) };
    assert_eq!(s, AuvpfStatus::Ok);
    p
}

/// This thread's last error message.
pub fn last_error() -> String {
    // SAFETY: the library returns a NUL-terminated string of this thread.
    unsafe { CStr::from_ptr(auvpf_last_error()) }
        .to_string_lossy()
        .into_owned()
}

/// This thread's last error key.
pub fn last_key() -> String {
    // SAFETY: as above.
    unsafe { CStr::from_ptr(auvpf_last_error_key()) }
        .to_string_lossy()
        .into_owned()
}

/// An owned handle that frees itself.
#[derive(Debug)]
pub struct Handle(pub *mut AuvpfController);

impl Handle {
    /// `auvpf_controller_new`, or its status, key and message.
    pub fn new(cfg: &AuvpfConfig, p: &AuvpfPath) -> Result<Self, (AuvpfStatus, String, String)> {
        let mut h = ptr::null_mut();
        // SAFETY: live locals; the waypoint arrays of `p` outlive the call.
        match unsafe { auvpf_controller_new(cfg, p, &mut h) } {
            AuvpfStatus::Ok => {
                assert!(!h.is_null());
                Ok(Self(h))
            }
            s => {
                assert!(h.is_null(), "a failed create leaves *out NULL");
                Err((s, last_key(), last_error()))
            }
        }
    }

    /// `auvpf_controller_step` into a command that is not zero beforehand.
    pub fn step(&mut self, m: &AuvpfMeasurement) -> (AuvpfStatus, AuvpfCommand) {
        let mut cmd = AuvpfCommand {
            f_u: 123.0,
            f_q: 456.0,
        };
        // SAFETY: a live handle and locals.
        let s = unsafe { auvpf_controller_step(self.0, m, &mut cmd) };
        (s, cmd)
    }

    /// `auvpf_controller_step2` into a command that is not zero beforehand.
    pub fn step2(&mut self, m: &AuvpfMeasurement) -> (AuvpfStatus, AuvpfCommand2) {
        let mut cmd = AuvpfCommand2 {
            struct_size: 7,
            has_actuators: 9,
            f_u: 1.0,
            f_q: 2.0,
            n_cmd: 3.0,
            delta_cmd: 4.0,
        };
        // SAFETY: a live handle and locals of the size passed.
        let s = unsafe { auvpf_controller_step2(self.0, m, &mut cmd, size_of::<AuvpfCommand2>()) };
        (s, cmd)
    }

    /// `auvpf_controller_telemetry` of this version's size.
    pub fn telemetry(&self) -> AuvpfTelemetry {
        let mut t = AuvpfTelemetry::default();
        // SAFETY: a live handle and a local of the size passed.
        let s = unsafe { auvpf_controller_telemetry(self.0, &mut t, size_of::<AuvpfTelemetry>()) };
        assert_eq!(s, AuvpfStatus::Ok);
        t
    }
}

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: made by auvpf_controller_new, freed once.
        unsafe { auvpf_controller_free(self.0) }
    }
}

/// The status, key and message of a refused `auvpf_controller_new`.
pub fn refused(cfg: &AuvpfConfig, p: &AuvpfPath) -> (AuvpfStatus, String, String) {
    match Handle::new(cfg, p) {
        Ok(_) => panic!("accepted {cfg:?} / {p:?}"),
        Err(e) => e,
    }
}

/// A measurement trajectory that moves like a vehicle near the path, so every branch of
/// the laws (saturation, observers, NTD) is exercised.
pub fn measurement(k: usize) -> AuvpfMeasurement {
    let t = k as f64 * 0.001;
    AuvpfMeasurement {
        x: 2.0 + 1.8 * t,
        z: 11.0 - 0.3 * (0.7 * t).sin(),
        theta: 0.05 * (1.3 * t).sin(),
        u: 1.5 + 0.4 * (1.0 - (-t).exp()),
        w: 0.02 * (2.1 * t).cos(),
        q: 0.03 * (1.7 * t).cos(),
    }
}

fn bits(v: f64) -> u64 {
    v.to_bits()
}

/// Compares the C telemetry `t` with the core controller `core`'s (and the core's command
/// `cmd`), every value bit for bit: the frame's telemetry, and the declared signals the
/// frozen struct has members for.
pub fn same_telemetry(t: &AuvpfTelemetry, core: &dyn Controller, cmd_actuators: bool, at: &str) {
    let c = core.telemetry();
    let signals = core.signals();
    let mut values = [0.0; 64];
    let n = core.write_signals(&mut values);
    let signal = |name: &str| signals.position(name).map(|i| values[..n][i]);
    assert_eq!(t.struct_size as usize, size_of::<AuvpfTelemetry>());
    assert_eq!(
        t.has_observer,
        u32::from(signal("d_u_hat").is_some()),
        "{at}"
    );
    let ours = [
        t.x_f, t.z_f, t.x_e, t.z_e, t.v_e, t.v_los, t.f_u_cmd, t.f_q_cmd, t.f_u, t.f_q, t.q_d,
        t.omega,
    ];
    let mut frame = [0.0; 12];
    c.write(&mut frame);
    for ((a, b), col) in ours.iter().zip(frame).zip(Telemetry::SIGNALS) {
        assert_eq!(bits(*a), bits(b), "{at}, {}", col.name);
    }
    let obs = [t.d_u_hat, t.d_w_hat, t.d_q_hat, t.d_v_hat, t.q_c, t.q_c_dot];
    let names = ["d_u_hat", "d_w_hat", "d_q_hat", "d_v_hat", "q_c", "q_c_dot"];
    for (a, name) in obs.iter().zip(names) {
        assert_eq!(bits(*a), bits(signal(name).unwrap_or(0.0)), "{at}, {name}");
    }
    let guidance = signals.guidance.first().and_then(|s| signal(s.name));
    assert_eq!(t.has_guidance_state, u32::from(guidance.is_some()), "{at}");
    assert_eq!(
        bits(t.guidance_state),
        bits(guidance.unwrap_or(0.0)),
        "{at}, guidance state"
    );
    assert_eq!(t.has_actuators, u32::from(cmd_actuators), "{at}");
}

/// Steps the C handle and the core controller side by side and compares every command
/// (actuator commands included) and telemetry value bit for bit. Even samples go
/// through `auvpf_controller_step`, odd ones through `auvpf_controller_step2`: both
/// advance the same state. Returns how many samples commanded actuators.
pub fn same_as_core<C: Controller>(mut h: Handle, core: &mut C, steps: usize, what: &str) -> usize {
    let mut actuated = 0;
    for k in 0..steps {
        let m = measurement(k);
        let want = core
            .step(&Measurement::from(m))
            .expect("a usable measurement");
        let at = format!("{what}, step {k}");
        if k % 2 == 0 {
            let (s, cmd) = h.step(&m);
            assert_eq!(s, AuvpfStatus::Ok, "{at}");
            assert_eq!(
                (bits(cmd.f_u), bits(cmd.f_q)),
                (bits(want.f_u), bits(want.f_q)),
                "{at}"
            );
        } else {
            let (s, cmd) = h.step2(&m);
            assert_eq!(s, AuvpfStatus::Ok, "{at}");
            let a = want.actuators.unwrap_or_default();
            assert_eq!(cmd.struct_size as usize, size_of::<AuvpfCommand2>());
            assert_eq!(
                cmd.has_actuators,
                u32::from(want.actuators.is_some()),
                "{at}"
            );
            assert_eq!(
                [cmd.f_u, cmd.f_q, cmd.n_cmd, cmd.delta_cmd].map(bits),
                [want.f_u, want.f_q, a.n, a.delta].map(bits),
                "{at}"
            );
        }
        let t = h.telemetry();
        same_telemetry(&t, core, want.actuators.is_some(), &at);
        let a = want.actuators.unwrap_or_default();
        assert_eq!(
            [t.n_cmd, t.delta_cmd].map(bits),
            [a.n, a.delta].map(bits),
            "{at}, actuators"
        );
        actuated += usize::from(want.actuators.is_some());
    }
    actuated
}

/// The scenario handle of built-in `name` with `sets` (`key`, TOML literal) applied.
pub fn scenario(name: &str, sets: &[(&str, &str)]) -> *mut AuvpfScenario {
    let name = std::ffi::CString::new(name).unwrap();
    let mut s = ptr::null_mut();
    // SAFETY: live C strings and a writable out pointer.
    unsafe {
        assert_eq!(auvpf_scenario_new(name.as_ptr(), &mut s), AuvpfStatus::Ok);
        for (k, v) in sets {
            let (k, v) = (
                std::ffi::CString::new(*k).unwrap(),
                std::ffi::CString::new(*v).unwrap(),
            );
            let st = auvpf_config_set_text(s, k.as_ptr(), v.as_ptr());
            assert_eq!(st, AuvpfStatus::Ok, "{}", last_error());
        }
    }
    s
}

/// The same scenario as the simulator loads it (`auvpf run NAME --set K=V`).
pub fn rust_scenario(name: &str, sets: &[(&str, &str)]) -> auvpf_sim::Scenario {
    let source = auvpf_sim::builtin::resolve(name).unwrap();
    let sets: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
    auvpf_sim::Scenario::load(&source, &sets).unwrap().0
}
