//! The primary interface: a scenario by its keys. An [`AuvpfScenario`] holds the keys a
//! scenario file states (a built-in scenario, TOML text, or nothing: every default),
//! `auvpf_config_set` changes one dotted key as `--set` does, and the controller is built
//! from it by the simulator's registry, so every parameter of every registered kind is
//! reachable from C, refused exactly as a scenario file is refused (the message names the
//! key), with no C code of its own.
//!
//! ```c
//! AuvpfScenario *s = NULL;
//! AuvpfController *ctrl = NULL;
//! auvpf_scenario_new("uncertain", &s);                  /* or NULL for the defaults */
//! auvpf_config_set(s, "controller.eso.omega1", 20.0);
//! auvpf_config_set_text(s, "controller.kind", "pid-depth");
//! if (auvpf_controller_from_scenario(s, &ctrl) != AUVPF_STATUS_OK)
//!     fprintf(stderr, "auvpf: %s\n", auvpf_last_error());
//! auvpf_scenario_free(s);
//! ```

use crate::error::{guard, guard_value, record, Failure};
use crate::frozen::{AuvpfCommand2, AuvpfMeasurement, AUVPF_COMMAND2_SIZE_V1};
use crate::handle::AuvpfController;
use auvpf_core::controller::{ActuatorCommand, Command, Controller, Measurement, Telemetry};
use auvpf_core::signal::Signals;
use auvpf_core::supervisor::{CommandLimits, Inputs, Reason, Supervisor};
use auvpf_sim::load::{apply_overrides, Source};
use auvpf_sim::Scenario;
use core::ptr;
use std::ffi::{c_char, CStr};

/// The largest scenario text accepted, as for scenario files (1 MiB).
const MAX_TEXT: usize = 1 << 20;

/// An opaque scenario: the keys set so far (a built-in scenario's, a TOML text's, or
/// none), every other key at its default. Make it with `auvpf_scenario_new` or
/// `auvpf_scenario_from_toml`, free it with `auvpf_scenario_free`.
pub struct AuvpfScenario {
    /// The keys stated (a partial scenario table).
    table: toml::Table,
}

impl AuvpfScenario {
    /// The scenario the keys describe, every default filled in (not yet validated).
    pub(crate) fn resolve(&self) -> Result<Scenario, Failure<'static>> {
        Scenario::from_table(self.table.clone()).map_err(|e| Failure::scenario(e, None))
    }

    /// Applies `key=literal` as `--set` does, keeping the keys as they were if the result
    /// is not a scenario (an unknown key, a wrong type).
    fn set(&mut self, key: &str, literal: &str) -> Result<(), Failure<'static>> {
        let mut table = self.table.clone();
        apply_overrides(&mut table, &[format!("{key}={literal}")])
            .map_err(|e| Failure::scenario(e, None))?;
        Scenario::from_table(table.clone()).map_err(|e| Failure::scenario(e, None))?;
        self.table = table;
        Ok(())
    }
}

/// `arg` as a UTF-8 string.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub(crate) unsafe fn text<'a>(
    p: *const c_char,
    arg: &'static str,
) -> Result<&'a str, Failure<'static>> {
    if p.is_null() {
        return Err(Failure::Null(arg));
    }
    // SAFETY: NUL-terminated (the caller's promise).
    let s = unsafe { CStr::from_ptr(p) };
    if s.to_bytes().len() > MAX_TEXT {
        return Err(Failure::Text {
            arg,
            reason: "longer than 1 MiB, the limit of a scenario",
        });
    }
    s.to_str().map_err(|_| Failure::Text {
        arg,
        reason: "is not UTF-8",
    })
}

/// Parses scenario TOML text into its table.
fn parse(text: &str, origin: &str) -> Result<toml::Table, Failure<'static>> {
    text.parse::<toml::Table>().map_err(|e| {
        Failure::scenario(
            auvpf_sim::ScenarioError::Syntax {
                origin: origin.into(),
                message: e.to_string(),
            },
            None,
        )
    })
}

/// Stores a new handle in `*out` (which is NULL on failure).
///
/// # Safety
/// `out` is NULL or writable.
pub(crate) unsafe fn give<T>(
    out: *mut *mut T,
    make: impl FnOnce() -> Result<T, Failure<'static>>,
) -> Result<(), Failure<'static>> {
    if out.is_null() {
        return Err(Failure::Null("out"));
    }
    // SAFETY: non-NULL and writable.
    unsafe { out.write(ptr::null_mut()) };
    let value = make()?;
    // SAFETY: as above.
    unsafe { out.write(Box::into_raw(Box::new(value))) };
    Ok(())
}

/// Makes a scenario and stores it in `*out` (NULL on failure): the built-in scenario or
/// `.toml` file `name` (`"uncertain"`, `"remus-tanh"`, `"my-dive.toml"`), or, for NULL
/// or `""`, every key at its default (the paper's vehicle, Table 4, the tanh path).
///
/// # Safety
/// `name` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_scenario_new(
    name: *const c_char,
    out: *mut *mut AuvpfScenario,
) -> crate::AuvpfStatus {
    guard(|| {
        let name = if name.is_null() {
            ""
        } else {
            // SAFETY: forwarded from the caller.
            unsafe { text(name, "name") }?
        };
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let table = if name.is_empty() {
                    toml::Table::new()
                } else {
                    let source = auvpf_sim::builtin::resolve(name)
                        .map_err(|e| Failure::scenario(e, None))?;
                    parse(&source.text, &source.origin)?
                };
                let s = AuvpfScenario { table };
                s.resolve()?;
                Ok(s)
            })
        }
    })
}

/// Makes a scenario from TOML text (the format of a scenario file: only the keys that
/// differ from the defaults need be stated) and stores it in `*out` (NULL on failure).
///
/// # Safety
/// `toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_scenario_from_toml(
    toml: *const c_char,
    out: *mut *mut AuvpfScenario,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let text = unsafe { text(toml, "toml") }?;
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let s = AuvpfScenario {
                    table: parse(text, "auvpf_scenario_from_toml")?,
                };
                s.resolve()?;
                Ok(s)
            })
        }
    })
}

/// Frees a scenario. NULL is allowed and does nothing.
///
/// # Safety
/// `scenario` is NULL or was made by `auvpf_scenario_new`/`auvpf_scenario_from_toml` and
/// not freed yet.
#[no_mangle]
pub unsafe extern "C" fn auvpf_scenario_free(scenario: *mut AuvpfScenario) {
    guard_value((), || {
        if !scenario.is_null() {
            // SAFETY: made by Box::into_raw, freed once.
            drop(unsafe { Box::from_raw(scenario) });
        }
    })
}

/// Sets the number at dotted `key` (`"controller.eso.omega1"`, `"vehicle.limits.F_q"`,
/// `"sample_time"`) to `value`, as `--set key=value` does: an unknown key (with the
/// closest valid one suggested), a key that is not a number, or a non-integral value for
/// an integer key (`rk4_substeps`, a seed) is refused and the scenario is unchanged.
/// Values are checked when a controller is made from the scenario.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `key` is NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn auvpf_config_set(
    scenario: *mut AuvpfScenario,
    key: *const c_char,
    value: f64,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario, used by this thread only.
        let s = unsafe { scenario.as_mut() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        let key = unsafe { text(key, "key") }?;
        if !value.is_finite() {
            return Err(Failure::scenario(
                auvpf_sim::ScenarioError::invalid(
                    key,
                    format!("must be a finite number, got {value}"),
                ),
                None,
            ));
        }
        let integer = matches!(
            auvpf_sim::keys::get(&crate::frozen::table_of(&s.resolve()?), key),
            Some(toml::Value::Integer(_))
        );
        // `{:?}` is the shortest text that parses back to the same f64.
        let literal = if integer && value.fract() == 0.0 && value.abs() < 9.0e15 {
            format!("{}", value as i64)
        } else {
            format!("{value:?}")
        };
        s.set(key, &literal)?;
        Ok(())
    })
}

/// Sets dotted `key` to `value`, a TOML literal (`"[[0, 10], [50, 12]]"`, `"true"`,
/// `"1.5"`) or else a bare string (`"pid-depth"`, `"remus100"`), exactly as `--set
/// key=value` does: `controller.kind`, `vehicle.preset`, `path.kind` (which drops the
/// old kind's keys), `path.points`, `controller.guidance.kind`, … The scenario is
/// unchanged if the result is refused.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `key` and `value` are NULL or NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn auvpf_config_set_text(
    scenario: *mut AuvpfScenario,
    key: *const c_char,
    value: *const c_char,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario, used by this thread only.
        let s = unsafe { scenario.as_mut() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        let (key, value) = unsafe { (text(key, "key")?, text(value, "value")?) };
        s.set(key, value)
    })
}

/// Writes the number at dotted `key` of the scenario (every default filled in) to
/// `*value`: a float, an integer (as a double) or a boolean (0 or 1). A key that does
/// not exist or is not a number is refused, naming it.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `key` is NULL or NUL-terminated; `value` is
/// NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_config_get(
    scenario: *const AuvpfScenario,
    key: *const c_char,
    value: *mut f64,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        let key = unsafe { text(key, "key") }?;
        if value.is_null() {
            return Err(Failure::Null("value"));
        }
        let table = crate::frozen::table_of(&s.resolve()?);
        let number = match auvpf_sim::keys::get(&table, key) {
            Some(toml::Value::Float(f)) => *f,
            Some(toml::Value::Integer(i)) => *i as f64,
            Some(toml::Value::Boolean(b)) => f64::from(u8::from(*b)),
            found => {
                let reason = if found.is_some() {
                    "is not a number (a text key or a table)"
                } else {
                    "is not a key of this scenario"
                };
                return Err(Failure::scenario(
                    auvpf_sim::ScenarioError::invalid(key, reason),
                    None,
                ));
            }
        };
        // SAFETY: non-NULL and writable (the caller's promise).
        unsafe { value.write(number) };
        Ok(())
    })
}

/// Writes the scenario as a complete TOML file (every default written out, as a run's
/// `scenario.toml`: `auvpf run` of it runs the same controller) into `buffer`, NUL
/// included, and its length with the NUL to `*needed`. If `buffer` is NULL or `size` is
/// less than `*needed`, nothing is written to it and the status is
/// `AUVPF_STATUS_INVALID_ARGUMENT`: call again with a buffer of `*needed` bytes.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `buffer` is NULL or `size` writable bytes;
/// `needed` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_scenario_to_toml(
    scenario: *const AuvpfScenario,
    buffer: *mut c_char,
    size: usize,
    needed: *mut usize,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        if needed.is_null() {
            return Err(Failure::Null("needed"));
        }
        let text = s.resolve()?.to_toml();
        let n = text.len() + 1;
        // SAFETY: non-NULL and writable.
        unsafe { needed.write(n) };
        if buffer.is_null() || size < n {
            return Err(Failure::Text {
                arg: "size",
                reason: "is smaller than the text: *needed holds the size to pass",
            });
        }
        // SAFETY: `n` ≤ `size` writable bytes at `buffer`.
        unsafe {
            ptr::copy_nonoverlapping(text.as_ptr(), buffer.cast::<u8>(), text.len());
            buffer.add(text.len()).write(0);
        }
        Ok(())
    })
}

/// Makes the controller of the scenario (its `controller.kind`, path, vehicle, sample
/// time and `initial.omega`), checked as a scenario file is, and stores it in `*out`
/// (NULL on failure). A 3-D scenario (`vehicle.preset = "remus100-6dof"`) is refused
/// (`AUVPF_STATUS_INVALID_ARGUMENT`, key `vehicle.preset`): its controller takes the
/// 12-state measurement, `auvpf_controller3d_from_scenario` makes it.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_from_scenario(
    scenario: *const AuvpfScenario,
    out: *mut *mut AuvpfController,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        unsafe { give(out, || controller(&s.resolve()?)) }
    })
}

/// `auvpf_controller_from_scenario` of the scenario TOML text `toml` (a scenario file's
/// contents).
///
/// # Safety
/// `toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_from_toml(
    toml: *const c_char,
    out: *mut *mut AuvpfController,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let text = unsafe { text(toml, "toml") }?;
        let source = Source {
            origin: "auvpf_controller_from_toml".into(),
            text: text.into(),
        };
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let (s, _warnings) =
                    Scenario::load(&source, &[]).map_err(|e| Failure::scenario(e, None))?;
                controller(&s)
            })
        }
    })
}

/// The validated scenario's controller in a handle; a 3-D scenario is refused, naming
/// `vehicle.preset` and the constructor that makes its controller.
fn controller(s: &Scenario) -> Result<AuvpfController, Failure<'static>> {
    if auvpf_sim::three_d::is_3d(s) {
        return Err(Failure::scenario(
            auvpf_sim::ScenarioError::invalid(
                "vehicle.preset",
                "remus100-6dof is 3-D (SPEC §17): its controller takes the 12-state \
                 measurement; make it with auvpf_controller3d_from_scenario or \
                 auvpf_controller3d_from_toml",
            ),
            None,
        ));
    }
    s.validate().map_err(|e| Failure::scenario(e, None))?;
    let inner = auvpf_sim::build::controller(s).map_err(|e| Failure::scenario(e, None))?;
    Ok(AuvpfController::new(inner))
}

/// Writes to `*count` how many signals the controller reports: the frame's telemetry
/// (`x_F` … `omega`), then its guidance law's and control law's declared signals
/// (`z_int`, `d_u_hat`, …), in the order of `auvpf_controller_signals`.
///
/// # Safety
/// `controller` is NULL or a live handle; `count` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_signal_count(
    controller: *const AuvpfController,
    count: *mut usize,
) -> crate::AuvpfStatus {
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

/// The name of signal `index` (the trajectory column: `"z_e"`, `"d_u_hat"`), valid while
/// the handle lives; NULL (and a recorded error) for a NULL handle or an index out of
/// range.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_signal_name(
    controller: *const AuvpfController,
    index: usize,
) -> *const c_char {
    guard_value(ptr::null(), || {
        // SAFETY: forwarded from the caller.
        unsafe { signal_text(controller, index, |(name, _)| name.as_ptr()) }
    })
}

/// The SI unit of signal `index` (`"m"`, `"rad/s²"`, `"N·m"`, UTF-8), as
/// `auvpf_controller_signal_name`.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_signal_unit(
    controller: *const AuvpfController,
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
    controller: *const AuvpfController,
    index: usize,
    pick: impl FnOnce(&(std::ffi::CString, std::ffi::CString)) -> *const c_char,
) -> *const c_char {
    // SAFETY: a live handle if non-NULL.
    let Some(c) = (unsafe { controller.as_ref() }) else {
        record(&Failure::Null("controller"));
        return ptr::null();
    };
    names_signal_text(
        &c.names,
        index,
        "is not below auvpf_controller_signal_count()",
        pick,
    )
}

/// `pick` of signal `index`'s (name, unit) in `names`, or NULL with a recorded error
/// saying the index is not below `count` (the C function that gives the count). Shared by
/// the vertical and the 3-D handle; it lives here, not on `Names`, because `error`
/// already imports `handle`.
pub(crate) fn names_signal_text(
    names: &crate::handle::Names,
    index: usize,
    count: &'static str,
    pick: impl FnOnce(&(std::ffi::CString, std::ffi::CString)) -> *const c_char,
) -> *const c_char {
    match names.signals.get(index) {
        Some(pair) => pick(pair),
        None => {
            record(&Failure::Text {
                arg: "index",
                reason: count,
            });
            ptr::null()
        }
    }
}

/// Writes every signal's value at the last step (0 before the first) to `values`, in
/// the order of `auvpf_controller_signal_name`; `count` is the array's length and must
/// be at least `auvpf_controller_signal_count()`. Never allocates.
///
/// # Safety
/// `controller` is NULL or a live handle; `values` is NULL or `count` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_signals(
    controller: *const AuvpfController,
    values: *mut f64,
    count: usize,
) -> crate::AuvpfStatus {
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
                reason: "is less than auvpf_controller_signal_count()",
            });
        }
        // SAFETY: `count` ≥ n writable doubles (the caller's promise).
        let out = unsafe { core::slice::from_raw_parts_mut(values, n) };
        out.fill(0.0);
        if c.stepped {
            let frame = c.inner.telemetry().write(out);
            c.inner.write_signals(&mut out[frame..]);
        }
        debug_assert_eq!(Telemetry::SIGNALS.len() + c.inner.signals().len(), n);
        Ok(())
    })
}

/// An opaque supervisor (SPEC §16): the scenario's `[supervisor]` (its defaults when the
/// scenario has none) and its vehicle's actuator limits. Make it with
/// `auvpf_supervisor_from_scenario`, call `auvpf_supervisor_step` every sample after the
/// controller, apply the command it returns, free it with `auvpf_supervisor_free`.
///
/// ```c
/// AuvpfSupervisor *sup = NULL;
/// auvpf_config_set(s, "supervisor.depth_max", 30.0);
/// auvpf_supervisor_from_scenario(s, &sup);
/// // every sample:
/// auvpf_controller_step2(ctrl, &m, &cmd, sizeof cmd);
/// auvpf_supervisor_step(sup, t, &m, ages, &cmd, &applied, &mode, &reason);
/// if (mode == 2) fprintf(stderr, "abort: %s\n", auvpf_supervisor_reason_name(reason));
/// ```
pub struct AuvpfSupervisor {
    pub(crate) inner: Supervisor,
    pub(crate) limits: CommandLimits,
    /// The rudder's |δ_r| bound, rad, of a 3-D scenario's vehicle (None in the vertical
    /// plane, whose supervisor `auvpf_controller3d_step_supervised` refuses).
    pub(crate) rudder_max: Option<f64>,
}

/// Builds the supervisor of the scenario's keys (validated as a scenario file is) into
/// `*out` (NULL on failure). Of a 3-D scenario (`vehicle.preset = "remus100-6dof"`) it
/// judges with the 6-DOF vehicle's propeller, stern-plane and rudder limits, for
/// `auvpf_controller3d_step_supervised`.
///
/// # Safety
/// `scenario` is NULL or a live scenario; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_supervisor_from_scenario(
    scenario: *const AuvpfScenario,
    out: *mut *mut AuvpfSupervisor,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let s = s.resolve()?;
                s.validate().map_err(|e| Failure::scenario(e, None))?;
                let inner = Supervisor::new(s.supervisor.unwrap_or_default())
                    .map_err(|e| Failure::scenario(e.into(), None))?;
                let (limits, rudder_max) = if auvpf_sim::three_d::is_3d(&s) {
                    let (limits, rudder) = auvpf_sim::three_d::supervisor_limits(&s)
                        .map_err(|e| Failure::scenario(e, None))?;
                    (limits, Some(rudder))
                } else {
                    (auvpf_sim::build::command_limits(&s), None)
                };
                Ok(AuvpfSupervisor {
                    inner,
                    limits,
                    rudder_max,
                })
            })
        }
    })
}

/// Frees a supervisor (NULL is ignored).
///
/// # Safety
/// `supervisor` is NULL or a handle from `auvpf_supervisor_from_scenario`, not used again.
#[no_mangle]
pub unsafe extern "C" fn auvpf_supervisor_free(supervisor: *mut AuvpfSupervisor) {
    guard_value((), || {
        if !supervisor.is_null() {
            // SAFETY: made by Box::into_raw in auvpf_supervisor_from_scenario, freed once.
            drop(unsafe { Box::from_raw(supervisor) });
        }
    })
}

/// One sample at `t` s: the measurement the controller saw, `ages[6]` (the age of each
/// channel's newest sample, x z θ u w q, s; all 0 for fresh sensors), the controller's
/// `command`; writes the command to apply to `*applied` (this library's
/// `sizeof(AuvpfCommand2)`, `struct_size` set), the mode (0 nominal, 1 degraded,
/// 2 abort) to `*mode` and the reason code to `*reason` (`auvpf_supervisor_reason_name`).
/// Never allocates.
///
/// # Safety
/// `supervisor` is NULL or a live handle used by this thread only; `measurement`,
/// `command` NULL or readable, `ages` NULL or 6 readable doubles; `applied`, `mode`,
/// `reason` NULL or writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn auvpf_supervisor_step(
    supervisor: *mut AuvpfSupervisor,
    t: f64,
    measurement: *const AuvpfMeasurement,
    ages: *const f64,
    command: *const AuvpfCommand2,
    applied: *mut AuvpfCommand2,
    mode: *mut u32,
    reason: *mut u32,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle used by this thread only (the caller's promise).
        let sup = unsafe { supervisor.as_mut() }.ok_or(Failure::Null("supervisor"))?;
        // SAFETY: readable if non-NULL.
        let m = unsafe { measurement.as_ref() }.ok_or(Failure::Null("measurement"))?;
        // SAFETY: readable if non-NULL.
        let c = unsafe { command.as_ref() }.ok_or(Failure::Null("command"))?;
        if ages.is_null() {
            return Err(Failure::Null("ages"));
        }
        if applied.is_null() || mode.is_null() || reason.is_null() {
            return Err(Failure::Null(if applied.is_null() {
                "applied"
            } else if mode.is_null() {
                "mode"
            } else {
                "reason"
            }));
        }
        if c.struct_size != AUVPF_COMMAND2_SIZE_V1 {
            return Err(Failure::StructSize {
                key: "command.struct_size",
                field: "AuvpfCommand2.struct_size",
                value: c.struct_size,
                sizes: &[AUVPF_COMMAND2_SIZE_V1],
            });
        }
        // SAFETY: 6 readable doubles (the caller's promise).
        let ages: [f64; 6] = unsafe { ages.cast::<[f64; 6]>().read_unaligned() };
        let m = Measurement::from(*m);
        let cmd = Command {
            f_u: c.f_u,
            f_q: c.f_q,
            actuators: (c.has_actuators != 0).then_some(ActuatorCommand {
                n: c.n_cmd,
                delta: c.delta_cmd,
            }),
        };
        let d = sup.inner.step(&Inputs {
            t,
            measurement: &m,
            estimate: None,
            ages: &ages,
            command: &cmd,
            limits: &sup.limits,
        });
        // SAFETY: non-NULL and writable (the caller's promise).
        unsafe {
            applied.write(d.command.into());
            mode.write(d.mode as u32);
            reason.write(u32::from(d.reason.code()));
        }
        Ok(())
    })
}

/// The name of a supervisor mode code (`"nominal"`, `"degraded"`, `"abort"`), or NULL
/// for a code that is none.
#[no_mangle]
pub extern "C" fn auvpf_supervisor_mode_name(mode: u32) -> *const c_char {
    guard_value(ptr::null(), || {
        let name: &CStr = match mode {
            0 => c"nominal",
            1 => c"degraded",
            2 => c"abort",
            _ => return ptr::null(),
        };
        name.as_ptr()
    })
}

/// The name of a reason code (`"none"`, `"depth_max"`, `"stale_z"`, `"frozen_theta"`, …,
/// the `mode_reason` of the trajectory; a 3-D run's stale channels 30–35 `"stale_y"`,
/// `"stale_phi"`, `"stale_psi"`, `"stale_v"`, `"stale_p"`, `"stale_r"`), or NULL for a
/// code that is none.
#[no_mangle]
pub extern "C" fn auvpf_supervisor_reason_name(reason: u32) -> *const c_char {
    guard_value(ptr::null(), || {
        let Some(r) = u8::try_from(reason).ok().and_then(Reason::from_code) else {
            return ptr::null();
        };
        let name: &CStr = match r {
            Reason::None => c"none",
            Reason::DepthMin => c"depth_min",
            Reason::DepthMax => c"depth_max",
            Reason::Pitch => c"pitch_max",
            Reason::DepthRate => c"depth_rate_max",
            Reason::NonFinite => c"non_finite",
            Reason::Saturation => c"saturation",
            Reason::Stale(0) => c"stale_x",
            Reason::Stale(1) => c"stale_z",
            Reason::Stale(2) => c"stale_theta",
            Reason::Stale(3) => c"stale_u",
            Reason::Stale(4) => c"stale_w",
            Reason::Stale(5) => c"stale_q",
            Reason::Stale(6) => c"stale_y",
            Reason::Stale(7) => c"stale_phi",
            Reason::Stale(8) => c"stale_psi",
            Reason::Stale(9) => c"stale_v",
            Reason::Stale(10) => c"stale_p",
            Reason::Stale(_) => c"stale_r",
            Reason::Frozen(1) => c"frozen_z",
            Reason::Frozen(_) => c"frozen_theta",
        };
        debug_assert_eq!(name.to_str().ok(), Some(r.name()));
        name.as_ptr()
    })
}
