//! The `fmi2…` C functions of FMI 2.0 Co-Simulation (the types of the standard's
//! `fmi2FunctionTypes.h`): argument checks, the logger, and `catch_unwind` around every
//! call, over [`crate::instance::Instance`]. What FMI lets an FMU decline (FMU state,
//! directional and output derivatives, asynchronous steps) returns `fmi2Error` with a
//! logged "not supported", as the capability flags of `modelDescription.xml` announce.

use crate::instance::{Failure, Instance};
use crate::model::{Model, Role};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// `fmi2Status`.
pub type Fmi2Status = c_int;
/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2CoSimulation` (`fmi2Type`).
pub const FMI2_COSIMULATION: c_int = 1;

/// `fmi2CallbackLogger`: `(componentEnvironment, instanceName, status, category,
/// message, ...)`, the message a printf format.
pub type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct Fmi2CallbackFunctions {
    /// The logger (may be NULL).
    pub logger: Option<Fmi2Logger>,
    /// `allocateMemory` (unused: this FMU allocates with Rust's allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    /// Passed back to the logger.
    pub component_environment: *mut c_void,
}

/// What an `fmi2Component` points to.
pub struct Component {
    inst: Instance,
    name: CString,
    logger: Option<Fmi2Logger>,
    env: *mut c_void,
    debug: bool,
}

impl Component {
    /// Logs `message` with `status` (errors always, the rest with debug logging on).
    fn log(&self, status: Fmi2Status, message: &str) {
        if status < FMI2_ERROR && !self.debug {
            return;
        }
        log_with(self.logger, self.env, &self.name, status, message);
    }

    /// The status of `r`, logging a failure.
    fn status(&self, r: Result<(), Failure>) -> Fmi2Status {
        match r {
            Ok(()) => FMI2_OK,
            Err(f) => {
                let status = if f.fatal { FMI2_FATAL } else { FMI2_ERROR };
                self.log(status, &f.message);
                status
            }
        }
    }
}

/// Calls `logger`, the message escaped as a printf format (no arguments follow).
fn log_with(
    logger: Option<Fmi2Logger>,
    env: *mut c_void,
    name: &CStr,
    status: Fmi2Status,
    message: &str,
) {
    let Some(logger) = logger else { return };
    let category = match status {
        FMI2_OK => c"logAll",
        FMI2_WARNING => c"logStatusWarning",
        _ => c"logStatusError",
    };
    let text = message.replace('%', "%%").replace('\0', " ");
    let Ok(text) = CString::new(text) else { return };
    // SAFETY: the importer's logger, called with NUL-terminated strings; the message
    // is a format without conversions, so no variadic argument is read.
    unsafe { logger(env, name.as_ptr(), status, category.as_ptr(), text.as_ptr()) };
}

/// Runs `f` on the component `c`, turning a NULL component into fmi2Error and a panic
/// into fmi2Fatal (logged): no panic crosses the ABI.
fn with(c: *mut c_void, f: impl FnOnce(&mut Component) -> Fmi2Status) -> Fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    // SAFETY: a non-NULL component is one fmi2Instantiate returned and not yet freed,
    // used by one thread at a time (FMI's rule).
    let comp = unsafe { &mut *c.cast::<Component>() };
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(s) => s,
        Err(_) => {
            // The component may be half-updated: log without touching its instance.
            log_with(
                comp.logger,
                comp.env,
                &comp.name,
                FMI2_FATAL,
                "internal error: the FMU panicked (caught at the fmi2 boundary)",
            );
            FMI2_FATAL
        }
    }
}

/// Reads a C string argument.
///
/// # Safety
/// `p` is NULL or NUL-terminated.
unsafe fn text<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: NUL-terminated (the caller's promise).
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// The directory of a `fmuResourceLocation` URI (`file:///abs/resources`,
/// `file:/abs/resources`, `file://localhost/abs`), percent-escapes decoded.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("fmuResourceLocation `{uri}` is not a file: URI"))?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        let slash = r.find('/').unwrap_or(r.len());
        let host = &r[..slash];
        if !host.is_empty() && host != "localhost" {
            return Err(format!("fmuResourceLocation `{uri}` is on another host"));
        }
        &r[slash..]
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 3 <= bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).unwrap_or("");
            if let Ok(b) = u8::from_str_radix(hex, 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let path = String::from_utf8(out)
        .map_err(|_| format!("fmuResourceLocation `{uri}` is not UTF-8 once decoded"))?;
    Ok(PathBuf::from(path))
}

/// The model in `resources/`: `auvpf-fmu.toml` names the role, `scenario.toml` is the
/// scenario; the GUID must be the one they make.
fn load(resources: &str, guid: &str) -> Result<Model, String> {
    let dir = resource_dir(resources)?;
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map_err(|e| format!("reading {}: {e}", dir.join(name).display()))
    };
    let meta: toml::Table = read("auvpf-fmu.toml")?
        .parse()
        .map_err(|e| format!("resources/auvpf-fmu.toml: {e}"))?;
    let role = meta
        .get("role")
        .and_then(toml::Value::as_str)
        .and_then(Role::parse)
        .ok_or("resources/auvpf-fmu.toml: role must be \"controller\" or \"plant\"")?;
    let scenario = read("scenario.toml")?;
    let expected = crate::model::guid(role, &scenario);
    if guid != expected {
        return Err(format!(
            "fmuGUID {guid} is not this FMU's ({expected}): modelDescription.xml and \
             resources/ are from different builds"
        ));
    }
    Model::new(role, &scenario).map_err(|e| format!("resources/scenario.toml: {e}"))
}

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: loads `resources/` (the scenario, checked against `fmuGUID`) and
/// returns the instance, or NULL with a logged reason. Co-simulation only.
///
/// # Safety
/// Strings are NULL or NUL-terminated; `functions` is NULL or a valid
/// `fmi2CallbackFunctions` whose logger outlives the instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    // SAFETY: NULL or a valid struct (the caller's promise).
    let cb = unsafe { functions.as_ref() };
    let logger = cb.and_then(|f| f.logger);
    let env = cb.map_or(std::ptr::null_mut(), |f| f.component_environment);
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: forwarded from the caller.
        let name = unsafe { text(instance_name, "instanceName") }.unwrap_or("auvpf");
        let cname = CString::new(name).unwrap_or_default();
        let fail = |m: String| {
            log_with(logger, env, &cname, FMI2_ERROR, &m);
            std::ptr::null_mut()
        };
        if fmu_type != FMI2_COSIMULATION {
            return fail(format!(
                "fmuType {fmu_type}: this FMU is Co-Simulation only (fmi2CoSimulation = 1)"
            ));
        }
        // SAFETY: forwarded from the caller.
        let guid = match unsafe { text(fmu_guid, "fmuGUID") } {
            Ok(g) => g,
            Err(m) => return fail(m),
        };
        // SAFETY: forwarded from the caller.
        let res = match unsafe { text(fmu_resource_location, "fmuResourceLocation") } {
            Ok(r) => r,
            Err(m) => return fail(m),
        };
        match load(res, guid) {
            Ok(model) => Box::into_raw(Box::new(Component {
                inst: Instance::new(model),
                name: cname.clone(),
                logger,
                env,
                debug: logging_on != 0,
            }))
            .cast::<c_void>(),
            Err(m) => fail(m),
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`. NULL is allowed.
///
/// # Safety
/// `c` is NULL or an instance not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: made by Box::into_raw in fmi2Instantiate, freed once.
            drop(unsafe { Box::from_raw(c.cast::<Component>()) });
        }));
    }
}

/// `fmi2SetDebugLogging`: on or off for every category (the categories are accepted
/// whatever they are).
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    with(c, |comp| {
        comp.debug = logging_on != 0;
        FMI2_OK
    })
}

/// `fmi2SetupExperiment`: the start time (tolerance and stop time are not used).
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Fmi2Status {
    with(c, |comp| {
        let r = comp.inst.setup_experiment(start_time);
        comp.status(r)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, |comp| {
        let r = comp.inst.enter_initialization();
        comp.status(r)
    })
}

/// `fmi2ExitInitializationMode`: builds the controller or plant with the parameters set.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, |comp| {
        let r = comp.inst.exit_initialization();
        comp.status(r)
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    with(c, |comp| {
        let r = comp.inst.terminate();
        comp.status(r)
    })
}

/// `fmi2Reset`: back to the state after `fmi2Instantiate`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    with(c, |comp| {
        comp.inst.reset();
        FMI2_OK
    })
}

/// The arrays of a get/set call, checked.
///
/// # Safety
/// `vr` and `value` are NULL or `n` elements.
unsafe fn arrays<'a, T>(
    vr: *const c_uint,
    n: usize,
    value: *const T,
) -> Result<(&'a [c_uint], *const T), Failure> {
    if n == 0 {
        return Ok((&[], value));
    }
    if vr.is_null() || value.is_null() {
        return Err(Failure {
            fatal: false,
            message: "vr[] or value[] is NULL with nvr > 0".into(),
        });
    }
    // SAFETY: `n` elements (the caller's promise).
    Ok((unsafe { std::slice::from_raw_parts(vr, n) }, value))
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $t:ty, $get:ident, $conv:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is NULL or a live instance; `vr` and `value` are NULL or `n` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: *mut c_void,
            vr: *const c_uint,
            n: usize,
            value: *mut $t,
        ) -> Fmi2Status {
            with(c, |comp| {
                let r = (|| {
                    // SAFETY: forwarded from the caller.
                    let (refs, out) = unsafe { arrays(vr, n, value.cast_const()) }?;
                    let out = out.cast_mut();
                    for (i, r) in refs.iter().enumerate() {
                        let v = comp.inst.$get(*r)?;
                        // SAFETY: `i` < `n` writable elements.
                        unsafe { out.add(i).write($conv(v)) };
                    }
                    Ok(())
                })();
                comp.status(r)
            })
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $t:ty, $set:ident, $conv:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is NULL or a live instance; `vr` and `value` are NULL or `n` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: *mut c_void,
            vr: *const c_uint,
            n: usize,
            value: *const $t,
        ) -> Fmi2Status {
            with(c, |comp| {
                let r = (|| {
                    // SAFETY: forwarded from the caller.
                    let (refs, vals) = unsafe { arrays(vr, n, value) }?;
                    for (i, r) in refs.iter().enumerate() {
                        // SAFETY: `i` < `n` readable elements.
                        let v = unsafe { vals.add(i).read() };
                        comp.inst.$set(*r, $conv(v))?;
                    }
                    Ok(())
                })();
                comp.status(r)
            })
        }
    };
}

getter!(
    /// `fmi2GetReal`: inputs, outputs and real parameters.
    fmi2GetReal, f64, get_real, |v: f64| v
);
getter!(
    /// `fmi2GetInteger`: integer parameters.
    fmi2GetInteger, c_int, get_integer, |v: i64| v.clamp(c_int::MIN as i64, c_int::MAX as i64) as c_int
);
getter!(
    /// `fmi2GetBoolean`: boolean parameters.
    fmi2GetBoolean, c_int, get_boolean, |v: bool| c_int::from(v)
);
setter!(
    /// `fmi2SetReal`: inputs (finite) and, before the end of initialization, real
    /// parameters (checked as a scenario file is: the message names the key).
    fmi2SetReal, f64, set_real, |v: f64| v
);
setter!(
    /// `fmi2SetInteger`: integer parameters.
    fmi2SetInteger, c_int, set_integer, |v: c_int| i64::from(v)
);
setter!(
    /// `fmi2SetBoolean`: boolean parameters.
    fmi2SetBoolean, c_int, set_boolean, |v: c_int| v != 0
);

/// `fmi2GetString`: this FMU has no string variables; any reference is refused.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    no_strings(c, n)
}

/// `fmi2SetString`: as `fmi2GetString`.
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    no_strings(c, n)
}

fn no_strings(c: *mut c_void, n: usize) -> Fmi2Status {
    with(c, |comp| {
        if n == 0 {
            return FMI2_OK;
        }
        comp.status(Err(Failure {
            fatal: false,
            message: "this FMU has no String variables".into(),
        }))
    })
}

/// `fmi2DoStep`: advances from `t` by `h` s (see [`crate::instance`] for the sampling).
///
/// # Safety
/// `c` is NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    t: f64,
    h: f64,
    _no_set_state_prior: c_int,
) -> Fmi2Status {
    with(c, |comp| {
        let r = comp.inst.do_step(t, h);
        comp.status(r)
    })
}

fn unsupported(c: *mut c_void, what: &str) -> Fmi2Status {
    with(c, |comp| {
        comp.status(Err(Failure {
            fatal: false,
            message: format!("{what} is not supported by this FMU (see modelDescription.xml)"),
        }))
    })
}

macro_rules! not_supported {
    ($(#[$doc:meta])* $name:ident ( $($arg:ident : $t:ty),* )) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is NULL or a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: *mut c_void, $($arg: $t),*) -> Fmi2Status {
            $(let _ = $arg;)*
            unsupported(c, stringify!($name))
        }
    };
}

not_supported!(
    /// Not supported (`canGetAndSetFMUstate="false"`).
    fmi2GetFMUstate(state: *mut *mut c_void)
);
not_supported!(
    /// Not supported (`canGetAndSetFMUstate="false"`).
    fmi2SetFMUstate(state: *mut c_void)
);
not_supported!(
    /// Not supported (`canGetAndSetFMUstate="false"`).
    fmi2FreeFMUstate(state: *mut *mut c_void)
);
not_supported!(
    /// Not supported (`canSerializeFMUstate="false"`).
    fmi2SerializedFMUstateSize(state: *mut c_void, size: *mut usize)
);
not_supported!(
    /// Not supported (`canSerializeFMUstate="false"`).
    fmi2SerializeFMUstate(state: *mut c_void, bytes: *mut c_char, size: usize)
);
not_supported!(
    /// Not supported (`canSerializeFMUstate="false"`).
    fmi2DeSerializeFMUstate(bytes: *const c_char, size: usize, state: *mut *mut c_void)
);
not_supported!(
    /// Not supported (`providesDirectionalDerivative="false"`).
    fmi2GetDirectionalDerivative(
        unknown: *const c_uint,
        n_unknown: usize,
        known: *const c_uint,
        n_known: usize,
        dv_known: *const f64,
        dv_unknown: *mut f64
    )
);
not_supported!(
    /// Not supported (`canInterpolateInputs="false"`).
    fmi2SetRealInputDerivatives(vr: *const c_uint, n: usize, order: *const c_int, value: *const f64)
);
not_supported!(
    /// Not supported (`maxOutputDerivativeOrder="0"`).
    fmi2GetRealOutputDerivatives(vr: *const c_uint, n: usize, order: *const c_int, value: *mut f64)
);
not_supported!(
    /// Not supported: steps are synchronous, there is nothing to cancel.
    fmi2CancelStep()
);

macro_rules! no_status {
    ($(#[$doc:meta])* $name:ident, $t:ty) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is NULL or a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: *mut c_void, _kind: c_int, _value: *mut $t) -> Fmi2Status {
            with(c, |comp| {
                comp.log(FMI2_DISCARD, "no asynchronous step status: steps are synchronous");
                FMI2_DISCARD
            })
        }
    };
}

no_status!(
    /// `fmi2Discard`: steps are synchronous (FMI's answer when a status is not available).
    fmi2GetStatus, Fmi2Status
);
no_status!(
    /// As `fmi2GetStatus`.
    fmi2GetRealStatus, f64
);
no_status!(
    /// As `fmi2GetStatus`.
    fmi2GetIntegerStatus, c_int
);
no_status!(
    /// As `fmi2GetStatus`.
    fmi2GetBooleanStatus, c_int
);
no_status!(
    /// As `fmi2GetStatus`.
    fmi2GetStringStatus, *const c_char
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_is_caught_at_the_boundary_as_fmi2_fatal() {
        let source = auvpf_sim::builtin::resolve("uncertain").unwrap();
        let text = auvpf_sim::Scenario::load(&source, &[]).unwrap().0.to_toml();
        let comp = Box::into_raw(Box::new(Component {
            inst: Instance::new(Model::new(Role::Plant, &text).unwrap()),
            name: CString::new("p").unwrap(),
            logger: None,
            env: std::ptr::null_mut(),
            debug: false,
        }))
        .cast::<c_void>();
        assert_eq!(with(comp, |_| panic!("a bug")), FMI2_FATAL);
        // The instance is still there to be freed (and answers).
        assert_eq!(with(comp, |_| FMI2_OK), FMI2_OK);
        // SAFETY: made by Box::into_raw above, freed once.
        unsafe { fmi2FreeInstance(comp) };
    }

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(resource_dir("file:/x/y").unwrap(), PathBuf::from("/x/y"));
        assert_eq!(
            resource_dir("file://localhost/x").unwrap(),
            PathBuf::from("/x")
        );
        assert!(resource_dir("http://h/x").is_err());
        assert!(resource_dir("file://elsewhere/x").is_err());
        assert_eq!(resource_dir("file:///a%2").unwrap(), PathBuf::from("/a%2"));
    }
}
