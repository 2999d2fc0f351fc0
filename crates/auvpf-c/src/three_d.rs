//! The 3-D controllers from C (SPEC §17): Controller 1 in 3-D (`eso-ntd-backstepping`)
//! and `pid-depth-heading` on the 6-DOF REMUS 100 (`vehicle.preset = "remus100-6dof"`),
//! made from a scenario's keys exactly as `auvpf run` makes them
//! (`auvpf_sim::three_d::controller`), stepped with the 12-state measurement, returning
//! the surge force, pitch and yaw torques and the propeller, stern-plane and rudder
//! commands as the 3-D run loop applies them.
//!
//! A 3-D controller is its own handle, [`AuvpfController3d`], with its own measurement
//! and command structs, rather than a mode of [`crate::AuvpfController`]: a C compiler
//! then refuses a 6-state measurement given to a 3-D controller (and the reverse) at
//! build time, where one handle could only refuse it with a status at run time, and
//! every frozen function of the vertical plane keeps its meaning. A scenario of the
//! wrong kind is refused when the handle is made: a vertical-plane scenario given to
//! `auvpf_controller3d_from_scenario`, or a 3-D one given to
//! `auvpf_controller_from_scenario`, returns `AUVPF_STATUS_INVALID_ARGUMENT` with key
//! `vehicle.preset`.
//!
//! ```c
//! AuvpfScenario *s = NULL;
//! AuvpfController3d *ctrl = NULL;
//! auvpf_scenario_new("remus-helix", &s);
//! if (auvpf_controller3d_from_scenario(s, &ctrl) != AUVPF_STATUS_OK)
//!     fprintf(stderr, "auvpf: %s\n", auvpf_last_error());
//! auvpf_scenario_free(s);
//! for (;;) {                                   /* every sample_time seconds */
//!     AuvpfMeasurement3d m = read_navigation();  /* x y z phi theta psi u v w p q r */
//!     AuvpfCommand3d cmd;
//!     auvpf_controller3d_step(ctrl, &m, &cmd, sizeof cmd);
//!     apply_and_hold(cmd.n_cmd, cmd.delta_s_cmd, cmd.delta_r_cmd);
//! }
//! auvpf_controller3d_free(ctrl);
//! ```

use crate::api::{output_size, write_sized, Versioned};
use crate::error::{guard, guard_value, record, Failure};
use crate::frozen::AuvpfStatus;
use crate::handle::Names;
use crate::keys::{give, text, AuvpfScenario, AuvpfSupervisor};
use auvpf_core::controller::Rejected;
use auvpf_core::controller3d::Controller3d;
use auvpf_core::signal::Signal;
use auvpf_core::state3d::{Command3d, Measurement3d, State3d};
use auvpf_core::{ParamError, Violation};
use auvpf_sim::controllers::AnyController3d;
use auvpf_sim::load::Source;
use auvpf_sim::paths::AnyPath3;
use auvpf_sim::{Scenario, ScenarioError};
use core::ptr;
use std::ffi::{c_char, CString};

/// What the vehicle measures at one sample in 3-D (SPEC §17, the columns of a 3-D
/// `trajectory.csv`): position x, y, z (m, earth frame, z down), the zyx Euler angles
/// phi (roll), theta (pitch, nose-up), psi (yaw) (rad), body velocities u, v, w (m/s)
/// and rates p, q, r (rad/s).
#[rustfmt::skip]
#[allow(missing_docs)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfMeasurement3d {
    pub x: f64, pub y: f64, pub z: f64, pub phi: f64, pub theta: f64, pub psi: f64,
    pub u: f64, pub v: f64, pub w: f64, pub p: f64, pub q: f64, pub r: f64,
}

impl From<AuvpfMeasurement3d> for Measurement3d {
    fn from(m: AuvpfMeasurement3d) -> Self {
        Self::from_values([
            m.x, m.y, m.z, m.phi, m.theta, m.psi, m.u, m.v, m.w, m.p, m.q, m.r,
        ])
    }
}

/// What `auvpf_controller3d_step` writes: the inputs to apply now and hold until the
/// next sample. `struct_size` works as in `AuvpfCommand2`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AuvpfCommand3d {
    /// The number of bytes the library filled: the caller's `sizeof(AuvpfCommand3d)`, or
    /// the library's if that is smaller (a library older than the caller's header).
    pub struct_size: u32,
    /// Reserved, written 0.
    pub reserved: u32,
    /// Surge force F_u, N (column `F_u`): the force n_cmd produces, K_T n_cmd|n_cmd|,
    /// which the observers see.
    pub f_u: f64,
    /// Pitch torque F_q, N·m (column `F_q`): what δ_s_cmd produces.
    pub f_q: f64,
    /// Yaw torque F_r, N·m (column `F_r`): what δ_r_cmd produces.
    pub f_r: f64,
    /// Propeller speed command n_cmd, rad/s (column `n_cmd`), within ±n_max.
    pub n_cmd: f64,
    /// Stern-plane angle command δ_s, rad (column `delta_cmd`; positive pitches the nose
    /// down), within ±δ_max.
    pub delta_s_cmd: f64,
    /// Rudder angle command δ_r, rad (column `delta_r_cmd`; positive turns the nose to
    /// port, SPEC §17), within ±δ_r,max.
    pub delta_r_cmd: f64,
}

/// `sizeof(AuvpfCommand3d)` of its first version (this one), ending with `delta_r_cmd`.
pub(crate) const AUVPF_COMMAND3D_SIZE_V1: u32 =
    (core::mem::offset_of!(AuvpfCommand3d, delta_r_cmd) + core::mem::size_of::<f64>()) as u32;

// SAFETY: u32 and f64 only.
unsafe impl Versioned for AuvpfCommand3d {
    const SIZES: &'static [u32] = &[AUVPF_COMMAND3D_SIZE_V1];
    const FIELD: &'static str = "AuvpfCommand3d.struct_size";
    const KEY: &'static str = "command.struct_size";
}

impl From<Command3d> for AuvpfCommand3d {
    fn from(c: Command3d) -> Self {
        Self {
            struct_size: core::mem::size_of::<Self>() as u32,
            reserved: 0,
            f_u: c.f_u,
            f_q: c.f_q,
            f_r: c.f_r,
            n_cmd: c.fins.n,
            delta_s_cmd: c.fins.delta_s,
            delta_r_cmd: c.fins.delta_r,
        }
    }
}

/// An opaque 3-D controller: make it with `auvpf_controller3d_from_scenario` or
/// `auvpf_controller3d_from_toml` (a `remus100-6dof` scenario), call
/// `auvpf_controller3d_step` every sample period, free it with
/// `auvpf_controller3d_free`. One handle must not be used from two threads at once.
pub struct AuvpfController3d {
    inner: AnyController3d<AnyPath3>,
    /// The scenario's `initial.omega`, for messages.
    omega0: f64,
    /// Set while the core steps; still set afterwards only if it panicked.
    poisoned: bool,
    /// Set when a step made a non-finite command or signal: the law's state may hold it,
    /// so the handle refuses to step until reset.
    spoiled: bool,
    /// Whether the controller has stepped since it was made or reset.
    stepped: bool,
    /// Every signal's name and unit (the frame's, then the law's), as C strings.
    names: Names,
}

impl AuvpfController3d {
    fn new(inner: AnyController3d<AnyPath3>, omega0: f64) -> Self {
        let c = |s: &str| CString::new(s).unwrap_or_default();
        let names = Names {
            controller: c(inner.name()),
            signals: inner
                .signal_list()
                .iter()
                .flat_map(|list| list.iter())
                .map(|s: &Signal| (c(s.name), c(s.unit)))
                .collect(),
        };
        Self {
            inner,
            omega0,
            poisoned: false,
            spoiled: false,
            stepped: false,
            names,
        }
    }
}

/// The validated 3-D scenario's controller in a handle; a vertical-plane scenario is
/// refused, naming `vehicle.preset`.
fn controller3d(s: &Scenario) -> Result<AuvpfController3d, Failure<'static>> {
    if !auvpf_sim::three_d::is_3d(s) {
        return Err(Failure::scenario(
            ScenarioError::invalid(
                "vehicle.preset",
                format!(
                    "\"{}\" is a vertical-plane vehicle: its controller takes the 6-state \
                     measurement (auvpf_controller_from_scenario); the 3-D controller \
                     needs vehicle.preset = \"remus100-6dof\" (SPEC §17)",
                    s.vehicle.preset()
                ),
            ),
            None,
        ));
    }
    s.validate().map_err(|e| Failure::scenario(e, None))?;
    let inner = auvpf_sim::three_d::controller(s).map_err(|e| Failure::scenario(e, None))?;
    Ok(AuvpfController3d::new(inner, s.initial.omega))
}

/// Makes the 3-D controller of the scenario (a `vehicle.preset = "remus100-6dof"` one:
/// its `controller.kind`, `eso-ntd-backstepping` or `pid-depth-heading`, path, vehicle,
/// sample time and `initial.omega`), checked as a scenario file is, and stores it in
/// `*out` (NULL on failure). A vertical-plane scenario is refused
/// (`AUVPF_STATUS_INVALID_ARGUMENT`, key `vehicle.preset`).
///
/// # Safety
/// `scenario` is NULL or a live scenario; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_from_scenario(
    scenario: *const AuvpfScenario,
    out: *mut *mut AuvpfController3d,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        unsafe { give(out, || controller3d(&s.resolve()?)) }
    })
}

/// `auvpf_controller3d_from_scenario` of the scenario TOML text `toml` (a scenario
/// file's contents, as `auvpf run` reads it).
///
/// # Safety
/// `toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_from_toml(
    toml: *const c_char,
    out: *mut *mut AuvpfController3d,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let text = unsafe { text(toml, "toml") }?;
        let source = Source {
            origin: "auvpf_controller3d_from_toml".into(),
            text: text.into(),
        };
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let (s, _warnings) =
                    Scenario::load(&source, &[]).map_err(|e| Failure::scenario(e, None))?;
                controller3d(&s)
            })
        }
    })
}

/// Frees a 3-D controller. NULL is allowed and does nothing.
///
/// # Safety
/// `controller` is NULL or was made by `auvpf_controller3d_from_scenario` /
/// `auvpf_controller3d_from_toml` and not freed yet.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_free(controller: *mut AuvpfController3d) {
    guard_value((), || {
        if !controller.is_null() {
            // SAFETY: made by Box::into_raw in `give`, freed once.
            drop(unsafe { Box::from_raw(controller) });
        }
    })
}

/// One sample: reads the 12-state measurement at t_k, writes the commands to hold until
/// t_{k+1} (the forces they produce and the propeller, stern-plane and rudder
/// commands), the same as the 3-D run loop of `auvpf run` applies. `size` is
/// `sizeof(AuvpfCommand3d)` as the caller compiled it (`struct_size` as for
/// `auvpf_controller_step2`). Never allocates.
///
/// On any failure the command is zero (with its `struct_size` set), unless `command` is
/// NULL or `size` is no version's `sizeof(AuvpfCommand3d)`: then nothing is written and
/// no step is taken. A NaN or infinite field returns
/// `AUVPF_STATUS_NON_FINITE_MEASUREMENT` naming it (`measurement.psi`), and the
/// controller is exactly as before the call. A finite measurement that makes a command
/// or a signal non-finite (u = 1e308) returns `AUVPF_STATUS_UNUSABLE_MEASUREMENT`
/// naming the signal; unlike the vertical-plane controller, the 3-D laws have then
/// already taken the sample in, so the handle refuses every further step
/// (`AUVPF_STATUS_INVALID_ARGUMENT`, key `controller`) until `auvpf_controller3d_reset`.
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call;
/// `measurement` is NULL or readable; `command` is NULL or points to `size` writable
/// bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_step(
    controller: *mut AuvpfController3d,
    measurement: *const AuvpfMeasurement3d,
    command: *mut AuvpfCommand3d,
    size: usize,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let (cmd, size) = unsafe { step(controller, measurement, command, size) }?;
        // SAFETY: as in `step`; the write succeeded once, so it does again.
        unsafe { write_sized(command, size, "command", &cmd.into()) }
    })
}

/// `auvpf_controller3d_step` up to its command: checks, the zero command written, the
/// step taken; returns the command and the size to write it with.
///
/// # Safety
/// As `auvpf_controller3d_step`'s.
unsafe fn step(
    controller: *mut AuvpfController3d,
    measurement: *const AuvpfMeasurement3d,
    command: *mut AuvpfCommand3d,
    size: usize,
) -> Result<(Command3d, usize), Failure<'static>> {
    let size = output_size::<AuvpfCommand3d>(size)?;
    let zero = AuvpfCommand3d::default();
    // SAFETY: forwarded from the caller (and size ≤ the caller's size).
    unsafe { write_sized(command, size, "command", &zero) }?;
    // SAFETY: a live handle, used by this thread only (the caller's promise).
    let c = unsafe { controller.as_mut() }.ok_or(Failure::Null("controller"))?;
    // SAFETY: readable if non-NULL.
    let m = unsafe { measurement.as_ref() }.ok_or(Failure::Null("measurement"))?;
    if c.poisoned {
        return Err(Failure::Poisoned);
    }
    if c.spoiled {
        return Err(Failure::Text {
            arg: "controller",
            reason: "made a non-finite command at an earlier step and refuses to \
                     step until auvpf_controller3d_reset()",
        });
    }
    let m = Measurement3d::from(*m);
    if let Some((key, value)) = State3d::MEASUREMENT_KEYS
        .iter()
        .zip(m.values())
        .find(|(_, v)| !v.is_finite())
    {
        return Err(Failure::Measurement(Rejected::NonFinite { key, value }));
    }
    c.poisoned = true;
    let cmd = c.inner.step(&m);
    c.poisoned = false;
    c.stepped = true;
    if let Some((signal, value)) = first_non_finite(&c.inner) {
        c.spoiled = true;
        return Err(Failure::Measurement(Rejected::Unusable { signal, value }));
    }
    Ok((cmd, size))
}

/// One supervised sample of a 3-D vehicle (SPEC §16 in 3-D), in the order of the 3-D run
/// loop of `auvpf run`: `auvpf_controller3d_step` on the measurement at `t` s, then the
/// supervisor `supervisor` (`auvpf_supervisor_from_scenario` of the same 3-D scenario)
/// judges it with `ages[12]` (the age of each channel's newest sample, s, in the
/// measurement's order x y z φ θ ψ u v w p q r; all 0 for fresh sensors) and the rudder
/// in its command check, and the command to apply is written to `*command` (the
/// controller's in nominal, its surge reduced in degraded, the emergency ascent with F_r 0
/// and the rudder centred in abort), the mode (0 nominal, 1 degraded, 2 abort) to
/// `*mode` and the reason code to `*reason` (`auvpf_supervisor_reason_name`: 30–35 are
/// the 3-D channels' `stale_y` … `stale_r`). In degraded mode the controller holds the
/// depth and heading measured when it began, from the next sample, as the run does.
/// Never allocates.
///
/// Failures are those of `auvpf_controller3d_step` (the supervisor then does not step),
/// and a vertical-plane supervisor (`AUVPF_STATUS_INVALID_ARGUMENT`, key `supervisor`).
///
/// # Safety
/// `controller` and `supervisor` are NULL or live handles not used by another thread
/// during the call; `measurement` is NULL or readable, `ages` NULL or 12 readable
/// doubles; `command` is NULL or points to `size` writable bytes; `mode` and `reason`
/// NULL or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn auvpf_controller3d_step_supervised(
    controller: *mut AuvpfController3d,
    supervisor: *mut AuvpfSupervisor,
    t: f64,
    measurement: *const AuvpfMeasurement3d,
    ages: *const f64,
    command: *mut AuvpfCommand3d,
    size: usize,
    mode: *mut u32,
    reason: *mut u32,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle, used by this thread only (the caller's promise).
        let sup = unsafe { supervisor.as_mut() }.ok_or(Failure::Null("supervisor"))?;
        if ages.is_null() {
            return Err(Failure::Null("ages"));
        }
        if mode.is_null() || reason.is_null() {
            return Err(Failure::Null(if mode.is_null() {
                "mode"
            } else {
                "reason"
            }));
        }
        let Some(rudder_max) = sup.rudder_max else {
            return Err(Failure::Text {
                arg: "supervisor",
                reason: "is a vertical-plane vehicle's: make it with \
                         auvpf_supervisor_from_scenario of the 3-D scenario",
            });
        };
        if !t.is_finite() {
            return Err(Failure::Text {
                arg: "t",
                reason: "must be a finite time in s",
            });
        }
        // SAFETY: forwarded from the caller.
        let (mut cmd, size) = unsafe { step(controller, measurement, command, size) }?;
        // SAFETY: the step above succeeded, so both are non-NULL, live and readable.
        let (c, m) = unsafe { (&mut *controller, Measurement3d::from(*measurement)) };
        // SAFETY: 12 readable doubles (the caller's promise).
        let ages: [f64; 12] = unsafe { ages.cast::<[f64; 12]>().read_unaligned() };
        let (d, hold) = auvpf_sim::three_d::supervise(
            &mut sup.inner,
            &sup.limits,
            rudder_max,
            t,
            &m,
            &ages,
            &mut cmd,
        );
        c.inner.hold(hold);
        // SAFETY: non-NULL and writable (the caller's promise); the command as above.
        unsafe {
            mode.write(d.mode as u32);
            reason.write(u32::from(d.reason.code()));
            write_sized(command, size, "command", &cmd.into())
        }
    })
}

/// The first signal of the last step (frame, then law) that is not finite.
fn first_non_finite(c: &AnyController3d<AnyPath3>) -> Option<(&'static str, f64)> {
    let mut found = None;
    c.visit_signals(&mut |s, v| {
        if found.is_none() && !v.is_finite() {
            found = Some((s.name, v));
        }
    });
    found
}

/// Forgets all internal state (observers, NTDs, reference models, guidance); the next
/// step initialises again with the virtual target at path parameter `omega0` (the
/// scenario's is `initial.omega`). Also revives a handle that panicked or made a
/// non-finite command.
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_reset(
    controller: *mut AuvpfController3d,
    omega0: f64,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle, used by this thread only.
        let c = unsafe { controller.as_mut() }.ok_or(Failure::Null("controller"))?;
        if !omega0.is_finite() {
            return Err(Failure::Param(
                ParamError::new("initial.omega", omega0, Violation::NotFinite),
                "omega0",
            ));
        }
        c.inner.reset(omega0);
        c.poisoned = false;
        c.spoiled = false;
        c.stepped = false;
        Ok(())
    })
}

/// The path parameter the controller was made to start at (`initial.omega`, m): what
/// `auvpf_controller3d_reset` takes to start over as made. NaN (and a recorded error)
/// for a NULL handle.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_initial_omega(
    controller: *const AuvpfController3d,
) -> f64 {
    guard_value(f64::NAN, || {
        // SAFETY: a live handle if non-NULL.
        match unsafe { controller.as_ref() } {
            Some(c) => c.omega0,
            None => {
                record(&Failure::Null("controller"));
                f64::NAN
            }
        }
    })
}

/// The controller's machine name (`"eso-ntd-backstepping"`, `"pid-depth-heading"`),
/// valid while the handle lives; NULL (and a recorded error) for a NULL handle.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_name(
    controller: *const AuvpfController3d,
) -> *const c_char {
    guard_value(ptr::null(), || {
        // SAFETY: a live handle if non-NULL.
        match unsafe { controller.as_ref() } {
            Some(c) => c.names.controller.as_ptr(),
            None => {
                record(&Failure::Null("controller"));
                ptr::null()
            }
        }
    })
}

/// Writes to `*count` how many signals the 3-D controller reports: the frame's
/// (`x_F y_F z_F x_e y_e z_e v_e v_los chi_e chi_los F_u_cmd F_q_cmd F_r_cmd F_u F_q F_r
/// omega`), then its law's (`d_u_hat`, `r_c`, …), the columns of a 3-D `trajectory.csv`
/// between the states and the actuators.
///
/// # Safety
/// `controller` is NULL or a live handle; `count` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_signal_count(
    controller: *const AuvpfController3d,
    count: *mut usize,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle if non-NULL.
        let c = unsafe { controller.as_ref() }.ok_or(Failure::Null("controller"))?;
        if count.is_null() {
            return Err(Failure::Null("count"));
        }
        // SAFETY: non-NULL and writable.
        unsafe { count.write(c.names.signals.len()) };
        Ok(())
    })
}

/// The name of signal `index` (the trajectory column: `"y_e"`, `"d_r_hat"`), valid while
/// the handle lives; NULL (and a recorded error) for a NULL handle or an index out of
/// range.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_signal_name(
    controller: *const AuvpfController3d,
    index: usize,
) -> *const c_char {
    guard_value(ptr::null(), || {
        // SAFETY: forwarded from the caller.
        unsafe { signal_text(controller, index, |(name, _)| name.as_ptr()) }
    })
}

/// The SI unit of signal `index` (`"m"`, `"rad/s"`, `"N·m"`, UTF-8), as
/// `auvpf_controller3d_signal_name`.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_signal_unit(
    controller: *const AuvpfController3d,
    index: usize,
) -> *const c_char {
    guard_value(ptr::null(), || {
        // SAFETY: forwarded from the caller.
        unsafe { signal_text(controller, index, |(_, unit)| unit.as_ptr()) }
    })
}

/// A name or unit of a signal, or NULL with a recorded error.
///
/// # Safety
/// `controller` is NULL or a live handle.
unsafe fn signal_text(
    controller: *const AuvpfController3d,
    index: usize,
    pick: impl FnOnce(&(CString, CString)) -> *const c_char,
) -> *const c_char {
    // SAFETY: a live handle if non-NULL.
    let Some(c) = (unsafe { controller.as_ref() }) else {
        record(&Failure::Null("controller"));
        return ptr::null();
    };
    crate::keys::names_signal_text(
        &c.names,
        index,
        "is not below auvpf_controller3d_signal_count()",
        pick,
    )
}

/// Writes every signal's value at the last step (0 before the first) to `values`, in
/// the order of `auvpf_controller3d_signal_name`; `count` is the array's length and
/// must be at least `auvpf_controller3d_signal_count()`. Never allocates.
///
/// # Safety
/// `controller` is NULL or a live handle; `values` is NULL or `count` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller3d_signals(
    controller: *const AuvpfController3d,
    values: *mut f64,
    count: usize,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle if non-NULL.
        let c = unsafe { controller.as_ref() }.ok_or(Failure::Null("controller"))?;
        if values.is_null() {
            return Err(Failure::Null("values"));
        }
        let n = c.names.signals.len();
        if count < n {
            return Err(Failure::Text {
                arg: "count",
                reason: "is less than auvpf_controller3d_signal_count()",
            });
        }
        // SAFETY: `count` ≥ n writable doubles (the caller's promise).
        let out = unsafe { core::slice::from_raw_parts_mut(values, n) };
        out.fill(0.0);
        if c.stepped {
            let mut i = 0;
            c.inner.visit_signals(&mut |_, v| {
                if let Some(slot) = out.get_mut(i) {
                    *slot = v;
                }
                i += 1;
            });
            debug_assert_eq!(i, n);
        }
        Ok(())
    })
}
