//! The fmi2 C functions called as an importer calls them: instantiation from
//! `resources/` (GUID checked), the logger receiving errors that name the key, the
//! status codes FMI prescribes.
#![allow(unsafe_code)]

use auvpf_fmi::model::{Model, Role};
use auvpf_fmi::*;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

static LOG: Mutex<Vec<(c_int, String)>> = Mutex::new(Vec::new());

/// The logger, without the variadic tail (as FMPy's ctypes logger): the FMU passes
/// messages as formats with no conversions, so no variadic argument is ever read.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes a NUL-terminated message.
    let m = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push((status, m));
}

fn callbacks() -> Fmi2CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
    // SAFETY: on x86-64 and AArch64 Linux a variadic call with only the fixed arguments
    // is ABI-compatible with this non-variadic function (what every ctypes importer
    // relies on).
    let l = unsafe { std::mem::transmute::<Fixed, Fmi2Logger>(logger as Fixed) };
    Fmi2CallbackFunctions {
        logger: Some(l),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }
}

/// An unzipped FMU of `uncertain` (description, resources) in a temporary directory.
fn unzipped(role: Role) -> (tempfile::TempDir, String, Model) {
    let source = auvpf_sim::builtin::resolve("uncertain").unwrap();
    let text = auvpf_sim::Scenario::load(&source, &[]).unwrap().0.to_toml();
    let m = Model::new(role, &text).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("resources");
    std::fs::create_dir_all(&res).unwrap();
    std::fs::write(res.join("scenario.toml"), &text).unwrap();
    std::fs::write(
        res.join("auvpf-fmu.toml"),
        format!("role = \"{}\"\n", role.name()),
    )
    .unwrap();
    let uri = format!("file://{}", res.display());
    (dir, uri, m)
}

fn messages() -> Vec<(c_int, String)> {
    std::mem::take(&mut *LOG.lock().unwrap())
}

#[test]
fn instantiate_step_and_refuse_as_fmi_requires() {
    let (_dir, uri, m) = unzipped(Role::Controller);
    let cb = callbacks();
    let name = c"ctrl";
    let uri = CString::new(uri).unwrap();
    let guid = CString::new(m.guid()).unwrap();
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    // SAFETY: every pointer is a live NUL-terminated string or the callbacks above; the
    // component is used by this thread only and freed once.
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()), c"2.0");
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()), c"default");
        let _ = messages();
        let none = fmi2Instantiate(name.as_ptr(), 1, wrong.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(none.is_null());
        let none_me = fmi2Instantiate(name.as_ptr(), 0, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(none_me.is_null());
        let log = messages();
        assert!(
            log.iter()
                .any(|(s, m)| *s == FMI2_ERROR && m.contains("fmuGUID")),
            "{log:?}"
        );
        assert!(
            log.iter().any(|(_, m)| m.contains("Co-Simulation only")),
            "{log:?}"
        );

        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(!c.is_null());
        let omega1 = m
            .variables
            .iter()
            .find(|v| v.name == "controller.eso.omega1")
            .unwrap()
            .vr;
        let bad = -2.0;
        assert_eq!(fmi2SetReal(c, &omega1, 1, &bad), FMI2_ERROR);
        let log = messages();
        assert_eq!(log.len(), 1);
        assert!(log[0].1.contains("controller.eso.omega1"), "{log:?}");
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
        let nan = f64::NAN;
        let w = 4;
        assert_eq!(fmi2SetReal(c, &w, 1, &nan), FMI2_ERROR);
        assert!(messages()[0].1.contains("input w"));
        assert_eq!(fmi2DoStep(c, 0.0, 0.001, 1), FMI2_OK);
        let mut out = [0.0; 2];
        let vrs = [6, 7];
        assert_eq!(fmi2GetReal(c, vrs.as_ptr(), 2, out.as_mut_ptr()), FMI2_OK);
        // The primer's first command (auvpf-c docs): the pitch torque starts saturated.
        assert_eq!(out[1], 2000.0);
        // While stepping: a fixed parameter is refused, logged naming it; a tunable one
        // is taken for the next sample.
        let vr = |name: &str| m.variables.iter().find(|v| v.name == name).unwrap().vr;
        let one = 1.0;
        let _ = messages();
        assert_eq!(
            fmi2SetReal(c, &vr("controller.guidance.z_int0"), 1, &one),
            FMI2_ERROR
        );
        let log = messages();
        assert!(
            log.len() == 1
                && log[0].0 == FMI2_ERROR
                && log[0].1.contains("controller.guidance.z_int0")
                && log[0].1.contains("fixed"),
            "{log:?}"
        );
        let k4 = 2.0;
        assert_eq!(fmi2SetReal(c, &vr("controller.k4"), 1, &k4), FMI2_OK);
        assert_eq!(fmi2DoStep(c, 0.001, 0.001, 1), FMI2_OK);
        assert_eq!(
            fmi2GetReal(c, vrs.as_ptr(), 2, std::ptr::null_mut()),
            FMI2_ERROR
        );
        let mut state = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), FMI2_ERROR);
        assert!(messages().iter().any(|(_, m)| m.contains("not supported")));
        assert_eq!(
            fmi2GetString(c, std::ptr::null(), 0, std::ptr::null_mut()),
            FMI2_OK
        );
        assert_eq!(fmi2Terminate(c), FMI2_OK);
        assert_eq!(fmi2Reset(c), FMI2_OK);
        fmi2FreeInstance(c);
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.001, 1), FMI2_ERROR);
    }
}
