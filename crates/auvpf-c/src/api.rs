//! The `extern "C"` entry points. Each one is a single call of [`guard`] (or
//! [`guard_value`]), which catches any panic and records every failure, so nothing but
//! a status, a value or a NULL comes back to C (`tests/boundary.rs` checks this).

use crate::error::{guard, guard_value, last, record, Failure};
use crate::frozen::{
    AuvpfCommand, AuvpfCommand2, AuvpfConfig, AuvpfMeasurement, AuvpfPath, AuvpfPathKind,
    AuvpfStatus, AuvpfTelemetry, AuvpfVehicleKind, AuvpfWaypoint, AUVPF_COMMAND2_SIZE_V1,
    AUVPF_CONFIG_SIZE_V1, AUVPF_CONFIG_SIZE_V2, AUVPF_PATH_SIZE_V1, AUVPF_TELEMETRY_SIZE_V1,
    AUVPF_TELEMETRY_SIZE_V2,
};
use crate::handle::{AuvpfController, AUVPF_MAX_WAYPOINTS};
use crate::shim;
use auvpf_core::controller::{Command, Controller, Measurement};
use auvpf_core::{ParamError, Violation};
use core::mem::size_of;
use core::ptr;
use std::ffi::{c_char, CStr};

/// The library's version, as C string.
const VERSION: &CStr =
    match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the package version contains a NUL"),
    };

/// Structs C passes by pointer whose bytes may be copied in part: every field is an
/// integer, a float or a raw pointer, so any bit pattern is a valid value.
///
/// # Safety
/// Implement only for `#[repr(C)]` structs made of such fields, whose first field is
/// `u32 struct_size`.
pub(crate) unsafe trait Versioned: Copy {
    /// `sizeof` of the struct in every header version, ascending; the last is this
    /// library's. A caller passes one of these (or, for an output, a larger one).
    const SIZES: &'static [u32];
    /// `AuvpfConfig.struct_size`, for messages.
    const FIELD: &'static str;
    /// `config.struct_size`, the key.
    const KEY: &'static str;
}

// SAFETY: u32, f64 and nested structs of them only.
unsafe impl Versioned for AuvpfConfig {
    const SIZES: &'static [u32] = &[AUVPF_CONFIG_SIZE_V1, AUVPF_CONFIG_SIZE_V2];
    const FIELD: &'static str = "AuvpfConfig.struct_size";
    const KEY: &'static str = "config.struct_size";
}

// SAFETY: u32, f64, usize and a raw pointer only.
unsafe impl Versioned for AuvpfPath {
    const SIZES: &'static [u32] = &[AUVPF_PATH_SIZE_V1];
    const FIELD: &'static str = "AuvpfPath.struct_size";
    const KEY: &'static str = "path.struct_size";
}

// SAFETY: u32 and f64 only.
unsafe impl Versioned for AuvpfTelemetry {
    const SIZES: &'static [u32] = &[AUVPF_TELEMETRY_SIZE_V1, AUVPF_TELEMETRY_SIZE_V2];
    const FIELD: &'static str = "AuvpfTelemetry.struct_size";
    const KEY: &'static str = "telemetry.struct_size";
}

// SAFETY: u32 and f64 only.
unsafe impl Versioned for AuvpfCommand2 {
    const SIZES: &'static [u32] = &[AUVPF_COMMAND2_SIZE_V1];
    const FIELD: &'static str = "AuvpfCommand2.struct_size";
    const KEY: &'static str = "command.struct_size";
}

/// Checks a struct size `size` against the versions of `T` this library knows: one of
/// them, never a size in between (which no header produces, and which would cut a
/// member in two).
fn check_size<T: Versioned>(size: usize) -> Result<usize, Failure<'static>> {
    debug_assert_eq!(T::SIZES.last().copied(), Some(size_of::<T>() as u32));
    if T::SIZES.iter().any(|s| *s as usize == size) {
        return Ok(size);
    }
    Err(Failure::StructSize {
        key: T::KEY,
        field: T::FIELD,
        value: u32::try_from(size).unwrap_or(u32::MAX),
        sizes: T::SIZES,
    })
}

/// For an output struct: a caller compiled against a newer, longer header gets this
/// version's part. A size no header can produce is refused (issue 20, item 8:
/// `SIZE_MAX` was taken for a newer header): a struct's size is a multiple of its
/// alignment and, being its `struct_size`, fits a `uint32_t`.
pub(crate) fn output_size<T: Versioned>(size: usize) -> Result<usize, Failure<'static>> {
    let possible = size.is_multiple_of(align_of::<T>()) && u32::try_from(size).is_ok();
    if size > size_of::<T>() && !possible {
        return Err(Failure::Unknown {
            key: T::KEY,
            field: "size",
            value: size as u64,
            expected: "no version of the struct has this size (a struct's size is a \
                       multiple of its alignment and fits a uint32_t): pass its sizeof",
        });
    }
    Ok(size.min(size_of::<T>()))
}

/// Reads the caller's `T`: its first `struct_size` bytes, and `default` for the members
/// a program compiled against an older header does not have.
///
/// # Safety
/// `ptr` is NULL or points to a readable `T` of at least its `struct_size` bytes.
unsafe fn read_sized<T: Versioned>(
    ptr: *const T,
    arg: &'static str,
    default: T,
) -> Result<T, Failure<'static>> {
    if ptr.is_null() {
        return Err(Failure::Null(arg));
    }
    // SAFETY: non-NULL, and every version of T starts with a u32.
    let size = unsafe { ptr.cast::<u32>().read_unaligned() } as usize;
    let size = check_size::<T>(size)?;
    let mut value = default;
    // SAFETY: `size` ≤ size_of::<T>() bytes are readable at `ptr` (the caller's struct
    // is at least that long) and writable in `value`; any bytes make a valid T (Versioned).
    unsafe { ptr::copy_nonoverlapping(ptr.cast::<u8>(), ptr::from_mut(&mut value).cast(), size) };
    Ok(value)
}

/// Writes the first `size` bytes of `value` to `out`, then `struct_size = size`.
///
/// # Safety
/// `out` is NULL or points to `size` writable bytes.
pub(crate) unsafe fn write_sized<T: Versioned>(
    out: *mut T,
    size: usize,
    arg: &'static str,
    value: &T,
) -> Result<(), Failure<'static>> {
    if out.is_null() {
        return Err(Failure::Null(arg));
    }
    let size = check_size::<T>(size)?;
    // SAFETY: `size` bytes are readable in `value` (size ≤ size_of::<T>()) and writable
    // at `out` (the caller's promise); the first four are struct_size.
    unsafe {
        ptr::copy_nonoverlapping(ptr::from_ref(value).cast::<u8>(), out.cast::<u8>(), size);
        out.cast::<u32>().write_unaligned(size as u32);
    }
    Ok(())
}

/// The library version, `"MAJOR.MINOR.PATCH"` (static storage).
#[no_mangle]
pub extern "C" fn auvpf_version() -> *const c_char {
    guard_value(c"".as_ptr(), || VERSION.as_ptr())
}

/// The name of a status code (`"AUVPF_STATUS_INVALID_ARGUMENT"`), static storage;
/// `"AUVPF_STATUS_UNKNOWN"` for a number that is none.
#[no_mangle]
pub extern "C" fn auvpf_status_name(status: u32) -> *const c_char {
    guard_value(c"".as_ptr(), || {
        let name = match status {
            0 => c"AUVPF_STATUS_OK",
            1 => c"AUVPF_STATUS_NULL_POINTER",
            2 => c"AUVPF_STATUS_INVALID_ARGUMENT",
            3 => c"AUVPF_STATUS_UNSUPPORTED",
            4 => c"AUVPF_STATUS_NON_FINITE_MEASUREMENT",
            5 => c"AUVPF_STATUS_PANIC",
            6 => c"AUVPF_STATUS_UNUSABLE_MEASUREMENT",
            _ => c"AUVPF_STATUS_UNKNOWN",
        };
        name.as_ptr()
    })
}

/// The message of the last call that failed on this thread: the C member, the
/// configuration key, the value and the reason, e.g.
/// ``AuvpfConfig.gains.delta: `controller.delta` = -1: must be > 0``. Valid until the
/// next failing call on this thread; `""` if none failed. A successful call leaves it
/// as it was (like `errno`).
#[no_mangle]
pub extern "C" fn auvpf_last_error() -> *const c_char {
    guard_value(c"".as_ptr(), || last(false))
}

/// The key of the parameter the last failing call on this thread refused: a
/// configuration key (`controller.eso.omega1`, `path.points`, `measurement.w`), the
/// name of a NULL argument (`config`), or `""` (a panic, or no failure yet). Same
/// lifetime as `auvpf_last_error()`.
#[no_mangle]
pub extern "C" fn auvpf_last_error_key() -> *const c_char {
    guard_value(c"".as_ptr(), || last(true))
}

/// Fills `*config` with the defaults for `controller` (an `AuvpfControllerKind`) on the
/// paper's vehicle: the Table 2 vehicle, the ±2000 N / N·m limits, T = 0.001 s, ω0 = 0,
/// Table 4 gains and ESO bandwidths, the NTD's r = 100, h = 0.01 s, the SPEC §6
/// sliding-mode defaults, plain LOS guidance and the `pid-depth` gains scaled to the
/// paper vehicle. `size` is `sizeof(AuvpfConfig)` as the caller compiled it.
///
/// # Safety
/// `config` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_config_default(
    config: *mut AuvpfConfig,
    size: usize,
    controller: u32,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        unsafe { config_default(config, size, controller, AuvpfVehicleKind::Paper as u32) }
    })
}

/// Fills `*config` with the defaults for `controller` on `vehicle` (an
/// `AuvpfVehicleKind`): those of a scenario on that vehicle. For
/// `AUVPF_VEHICLE_KIND_PAPER` as `auvpf_config_default`; for
/// `AUVPF_VEHICLE_KIND_REMUS100` the nominal model derived from Prestero's coefficients
/// at 1.5 m/s, SPEC §10's actuators (T_n = 1 s, T_δ = 0.1 s, δ_max = 15°,
/// δ̇_max = 30°/s, n_max = 2500 rpm), u_d = 1.5 m/s, Δ = 3.2 m (2 hull lengths) and
/// MSS's published `pid-depth` gains, the rest as on the paper's vehicle.
///
/// # Safety
/// `config` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_config_default_for_vehicle(
    config: *mut AuvpfConfig,
    size: usize,
    controller: u32,
    vehicle: u32,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        unsafe { config_default(config, size, controller, vehicle) }
    })
}

/// The body of the two `auvpf_config_default*` functions.
///
/// # Safety
/// `config` is NULL or points to `size` writable bytes.
unsafe fn config_default(
    config: *mut AuvpfConfig,
    size: usize,
    controller: u32,
    vehicle: u32,
) -> Result<(), Failure<'static>> {
    let kind = shim::controller_kind(controller, "controller")?;
    let Some(vehicle) = AuvpfVehicleKind::from_u32(vehicle) else {
        return Err(Failure::Unsupported {
            key: "vehicle.preset",
            field: "vehicle",
            value: vehicle.into(),
            why: "this library knows AUVPF_VEHICLE_KIND_PAPER (0) and \
                  AUVPF_VEHICLE_KIND_REMUS100 (1)",
        });
    };
    // Refused calls allocate nothing: the defaults are made only for a struct that can
    // take them.
    if config.is_null() {
        return Err(Failure::Null("config"));
    }
    check_size::<AuvpfConfig>(size)?;
    let value = AuvpfConfig::default_for_vehicle(kind, vehicle);
    // SAFETY: forwarded from the caller.
    unsafe { write_sized(config, size, "config", &value) }
}

/// Fills `*path` with the paper's parameters for every kind (step Eq. 33, tanh Eq. 36,
/// sine §5.3, a level line at 10 m, no waypoints, smooth) and selects `kind` (an
/// `AuvpfPathKind`). `size` is `sizeof(AuvpfPath)` as the caller compiled it.
///
/// # Safety
/// `path` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_path_default(
    path: *mut AuvpfPath,
    size: usize,
    kind: u32,
) -> AuvpfStatus {
    guard(|| {
        let kind = shim::path_kind(kind, "kind")?;
        // SAFETY: forwarded from the caller.
        unsafe { write_sized(path, size, "path", &AuvpfPath::default_for(kind)) }
    })
}

/// Creates a controller from `*config` and `*path` and stores it in `*out` (NULL on
/// failure): the scenario they describe (the registry's defaults for the vehicle, the
/// members written over them) is checked as a scenario file is, and a refused
/// parameter is named by `auvpf_last_error()` with its member and key. Waypoints are
/// copied: the array may be freed afterwards. Making a controller allocates; step,
/// telemetry and reset never do.
///
/// # Safety
/// `config` and `path` are NULL or point to structs filled as documented (for a
/// waypoint path, `points` to `count` waypoints); `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_new(
    config: *const AuvpfConfig,
    path: *const AuvpfPath,
    out: *mut *mut AuvpfController,
) -> AuvpfStatus {
    guard(|| {
        if out.is_null() {
            return Err(Failure::Null("out"));
        }
        // SAFETY: `out` is non-NULL and writable.
        unsafe { out.write(ptr::null_mut()) };
        // A first-version caller's struct ends with `smc`: the members it lacks are
        // those of auvpf_config_default (plain LOS; SPEC §10's actuators, which only a
        // vehicle kind the first header did not name would read; pid-depth's gains for
        // the paper vehicle, of which the REMUS 100 ignores the one that differs).
        // SAFETY: forwarded from the caller.
        let cfg = unsafe { read_sized(config, "config", AuvpfConfig::default()) }?;
        // SAFETY: forwarded from the caller.
        let path = unsafe { read_sized(path, "path", AuvpfPath::default()) }?;
        // SAFETY: the caller guarantees the waypoint array.
        let points = unsafe { waypoints(&path) }?;
        let scenario = shim::to_scenario(&cfg, &path, points)?;
        let kind = shim::path_kind(path.kind, "AuvpfPath.kind")?;
        scenario
            .validate()
            .map_err(|e| Failure::scenario(e, Some(kind)))?;
        let inner = auvpf_sim::build::controller(&scenario)
            .map_err(|e| Failure::scenario(e, Some(kind)))?;
        // SAFETY: as above.
        unsafe { out.write(Box::into_raw(Box::new(AuvpfController::new(inner)))) };
        Ok(())
    })
}

/// The waypoints of a waypoint path (none for any other kind).
///
/// # Safety
/// For `AUVPF_PATH_KIND_WAYPOINTS`, `p.waypoints.points` points to `p.waypoints.count`
/// readable waypoints (or is NULL with a count of 0).
unsafe fn waypoints(p: &AuvpfPath) -> Result<&[AuvpfWaypoint], Failure<'static>> {
    if p.kind != AuvpfPathKind::Waypoints as u32 {
        return Ok(&[]);
    }
    let w = &p.waypoints;
    if w.count > AUVPF_MAX_WAYPOINTS {
        return Err(Failure::TooManyWaypoints(w.count));
    }
    if w.count == 0 {
        Ok(&[])
    } else if w.points.is_null() {
        Err(Failure::Null("path->waypoints.points"))
    } else {
        // SAFETY: the caller guarantees `count` readable waypoints at `points`; count ≤
        // AUVPF_MAX_WAYPOINTS keeps the byte length far from isize::MAX.
        Ok(unsafe { core::slice::from_raw_parts(w.points, w.count) })
    }
}

/// Frees a controller. NULL is allowed and does nothing.
///
/// # Safety
/// `controller` is NULL or was returned by `auvpf_controller_new` and not freed yet.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_free(controller: *mut AuvpfController) {
    guard_value((), || {
        if !controller.is_null() {
            // SAFETY: made by Box::into_raw in auvpf_controller_new, freed once.
            drop(unsafe { Box::from_raw(controller) });
        }
    })
}

/// One sample: reads the measurement at t_k, writes the saturated command to hold
/// until t_{k+1}. Call it every `sample_time` seconds, also while the vehicle is still
/// (the observers and the path parameter advance by T per call). Never allocates.
/// On a vehicle with actuators the command is the force and torque the actuator
/// commands produce (the allocation mapped back); `auvpf_controller_step2` gives the
/// actuator commands themselves.
///
/// On any failure `*command` (if not NULL) is zero. A NaN or infinite measurement
/// field returns `AUVPF_STATUS_NON_FINITE_MEASUREMENT` naming it
/// (`measurement.theta`); a finite measurement that would make a command or an internal
/// state non-finite (u = 1e308) returns `AUVPF_STATUS_UNUSABLE_MEASUREMENT` naming the
/// signal (`F_u_cmd`, `d_u_hat`). Either way the controller is exactly as it was before
/// the call (observers, NTD, guidance, virtual target, telemetry), so the next good
/// sample continues as if the refused one never came; what to apply meanwhile (the
/// last command, zero) is yours to decide.
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call;
/// `measurement` is NULL or readable; `command` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_step(
    controller: *mut AuvpfController,
    measurement: *const AuvpfMeasurement,
    command: *mut AuvpfCommand,
) -> AuvpfStatus {
    guard(|| {
        if command.is_null() {
            return Err(Failure::Null("command"));
        }
        // SAFETY: non-NULL and writable.
        unsafe { command.write(AuvpfCommand::default()) };
        // SAFETY: forwarded from the caller.
        let cmd = unsafe { step(controller, measurement) }?;
        // SAFETY: non-NULL and writable (above).
        unsafe { command.write(cmd.into()) };
        Ok(())
    })
}

/// `auvpf_controller_step` that also returns the actuator commands: one sample, the
/// same controller state change, writing to `*command` the same F_u and F_q and, on a
/// vehicle with actuators (`has_actuators` = 1), the propeller speed `n_cmd` (rad/s) and
/// the stern-plane angle `delta_cmd` (rad) to send to the actuators. `size` is
/// `sizeof(AuvpfCommand2)` as the caller compiled it; on return
/// `command->struct_size` is the number of bytes filled, as for
/// `auvpf_controller_telemetry`. On any failure the command is zero (with its
/// `struct_size` set), unless `command` is NULL or `size` is no version's
/// `sizeof(AuvpfCommand2)`: then nothing is written and no step is taken. Never
/// allocates.
///
/// # Safety
/// As `auvpf_controller_step`; `command` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_step2(
    controller: *mut AuvpfController,
    measurement: *const AuvpfMeasurement,
    command: *mut AuvpfCommand2,
    size: usize,
) -> AuvpfStatus {
    guard(|| {
        let size = output_size::<AuvpfCommand2>(size)?;
        let zero = AuvpfCommand2::default();
        // SAFETY: forwarded from the caller (and size ≤ the caller's size).
        unsafe { write_sized(command, size, "command", &zero) }?;
        // SAFETY: forwarded from the caller.
        let cmd = unsafe { step(controller, measurement) }?;
        // SAFETY: as above; the write succeeded once, so it does again.
        unsafe { write_sized(command, size, "command", &cmd.into()) }
    })
}

/// The step both step functions share: checks, then the core's step.
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call;
/// `measurement` is NULL or readable.
unsafe fn step(
    controller: *mut AuvpfController,
    measurement: *const AuvpfMeasurement,
) -> Result<Command, Failure<'static>> {
    // SAFETY: a live handle, used by this thread only (the caller's promise).
    let c = unsafe { controller.as_mut() }.ok_or(Failure::Null("controller"))?;
    // SAFETY: readable if non-NULL.
    let m = unsafe { measurement.as_ref() }.ok_or(Failure::Null("measurement"))?;
    if c.poisoned {
        return Err(Failure::Poisoned);
    }
    let m = Measurement::from(*m);
    // Stays set if the core panics: the handle then refuses to step until reset.
    c.poisoned = true;
    let cmd = c.inner.step(&m);
    c.poisoned = false;
    let cmd = cmd.map_err(Failure::Measurement)?;
    c.actuators = cmd.actuators;
    c.stepped = true;
    Ok(cmd)
}

/// Writes what the last step computed (errors, LOS angle, commands before and after
/// saturation, q_d, ω, for Controller 1 the ESO estimates and NTD outputs, for ILOS and
/// ALOS the guidance state, on a vehicle with actuators n_cmd and δ_cmd) to
/// `*telemetry`; all zero before the first step. `size` is `sizeof(AuvpfTelemetry)`
/// as the caller compiled it; on return `telemetry->struct_size` is the number of
/// bytes filled: `size`, or this library's `sizeof(AuvpfTelemetry)` if the caller's
/// header is newer (the members beyond it are left as they were).
///
/// # Safety
/// `controller` is NULL or a live handle; `telemetry` is NULL or points to `size`
/// writable bytes.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_telemetry(
    controller: *const AuvpfController,
    telemetry: *mut AuvpfTelemetry,
    size: usize,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle if non-NULL.
        let c = unsafe { controller.as_ref() }.ok_or(Failure::Null("controller"))?;
        let t = AuvpfTelemetry::new(&c.inner, c.actuators, c.stepped);
        let size = output_size::<AuvpfTelemetry>(size)?;
        // SAFETY: forwarded from the caller (and size ≤ the caller's size).
        unsafe { write_sized(telemetry, size, "telemetry", &t) }
    })
}

/// Forgets all internal state (observers, NTD, filters); the next step initialises
/// again with the virtual target at path parameter `omega0`. Also revives a handle that
/// panicked.
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_reset(
    controller: *mut AuvpfController,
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
        c.actuators = None;
        c.stepped = false;
        Ok(())
    })
}

/// From the next step, holds `depth` m on a level line from the virtual target instead
/// of following the path, or, with `depth` NaN, follows the path again: what the
/// supervisor's degraded mode asks for (SPEC §16; `auvpf_supervisor_step` reports the
/// mode: call this with the depth it judged when it reports degraded, with NaN when it
/// does not). Asking again while a hold is in force keeps its line. An infinite `depth`
/// is refused (`AUVPF_STATUS_INVALID_ARGUMENT`, key `depth`).
///
/// # Safety
/// `controller` is NULL or a live handle not used by another thread during the call.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_hold_depth(
    controller: *mut AuvpfController,
    depth: f64,
) -> AuvpfStatus {
    guard(|| {
        // SAFETY: a live handle, used by this thread only.
        let c = unsafe { controller.as_mut() }.ok_or(Failure::Null("controller"))?;
        if depth.is_infinite() {
            return Err(Failure::Param(
                ParamError::new("depth", depth, Violation::NotFinite),
                "depth",
            ));
        }
        c.inner.hold_depth((!depth.is_nan()).then_some(depth));
        Ok(())
    })
}

/// The controller's machine name (`"eso-ntd-backstepping"`, `"backstepping"`,
/// `"fuzzy-smc"`, `"pid-depth"`, or any other registered kind), valid while the handle
/// lives; NULL (and a recorded error) for a NULL handle.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn auvpf_controller_name(
    controller: *const AuvpfController,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_controller_that_panicked_refuses_to_step_until_reset() {
        let cfg = AuvpfConfig::default();
        let path = AuvpfPath::default();
        let mut h = ptr::null_mut();
        let m = AuvpfMeasurement {
            x: 2.0,
            z: 11.0,
            u: 1.5,
            ..AuvpfMeasurement::default()
        };
        let mut cmd = AuvpfCommand::default();
        // SAFETY: live locals; `h` is made here and freed once.
        unsafe {
            assert_eq!(auvpf_controller_new(&cfg, &path, &mut h), AuvpfStatus::Ok);
            // What a panic inside the core's step leaves behind.
            (*h).poisoned = true;
            assert_eq!(auvpf_controller_step(h, &m, &mut cmd), AuvpfStatus::Panic);
            assert_eq!(cmd, AuvpfCommand::default());
            let msg = CStr::from_ptr(auvpf_last_error()).to_str().unwrap();
            assert!(msg.contains("panicked in an earlier call"), "{msg}");
            assert_eq!(auvpf_controller_reset(h, 0.0), AuvpfStatus::Ok);
            assert_eq!(auvpf_controller_step(h, &m, &mut cmd), AuvpfStatus::Ok);
            assert_eq!(cmd.f_u, 596.25);
            auvpf_controller_free(h);
        }
    }
}
