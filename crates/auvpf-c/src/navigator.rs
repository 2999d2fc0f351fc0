//! The navigator (SPEC §15) from C: the core's multi-rate EKF with latency compensation,
//! made from a scenario's `[navigation]` and `[sensors]` keys exactly as the simulator
//! makes it (every "from `[sensors]`" key resolved, the history sized to the largest
//! latency), fed one reading at a time at each sensor's own rate.
//!
//! ```c
//! AuvpfScenario *s = NULL;
//! AuvpfNavigator *nav = NULL;
//! auvpf_scenario_new("ocean-nav", &s);             /* navigation.kind = "ekf" */
//! auvpf_navigator_from_scenario(s, &nav);
//! auvpf_navigator_reset(nav, &first_readings);
//! for (;;) {                                        /* every sample period T */
//!     if (dvl_ping) {                               /* taken 0.1 s = 100 samples ago */
//!         auvpf_navigator_update(nav, AUVPF_CHANNEL_U, dvl_u, 100);
//!         auvpf_navigator_update(nav, AUVPF_CHANNEL_W, dvl_w, 100);
//!     }
//!     AuvpfMeasurement estimate;
//!     auvpf_navigator_estimate(nav, &estimate);     /* give it to the controller */
//!     auvpf_controller_step(ctrl, &estimate, &cmd);
//!     /* navigation.prediction = "inertial" only: the accelerometers' sample, m/s² */
//!     auvpf_navigator_specific_force(nav, acc_u, acc_w);
//!     auvpf_navigator_step(nav, cmd.f_u, cmd.f_q);  /* the inputs held until t_{k+1} */
//! }
//! ```
//!
//! With `navigation.prediction = "inertial"` (SPEC §15) u and w are predicted from the
//! accelerometers' specific force instead of the nominal model: give each sample's
//! reading with `auvpf_navigator_specific_force` before `auvpf_navigator_step`, as the
//! simulator does. A step of an inertial navigator that has had none since its reset is
//! refused (key `specific_force`).

use crate::error::{guard, guard_value, record, Failure};
use crate::frozen::AuvpfMeasurement;
use crate::keys::{give, text, AuvpfScenario};
use auvpf_core::navigation::{Channel, Entry, NavError, NavSignals, Navigator, Reading};
use auvpf_core::signal::Signals;
use auvpf_core::state::State;
use auvpf_sim::load::Source;
use auvpf_sim::navigation::NavigationKind;
use auvpf_sim::Scenario;
use core::ptr;
use std::ffi::{c_char, CString};

/// `channel` of `auvpf_navigator_update`: which state a reading measures (passed as
/// `uint32_t`; another number is refused).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuvpfChannel {
    /// Position x, m (reading x + b_x).
    X = 0,
    /// Depth z, m (reading z + b_z).
    Z = 1,
    /// Pitch θ, rad (reading θ + b_θ).
    Theta = 2,
    /// Surge velocity u, m/s (DVL).
    U = 3,
    /// Heave velocity w, m/s (DVL).
    W = 4,
    /// Pitch rate q, rad/s (reading q + b_q).
    Q = 5,
}

/// An opaque navigator: make it with `auvpf_navigator_from_scenario` or
/// `auvpf_navigator_from_toml`, start it with `auvpf_navigator_reset`, free it with
/// `auvpf_navigator_free`. Each sample: `auvpf_navigator_update` with every reading that
/// arrived, `auvpf_navigator_estimate`, then (with the inertial prediction,
/// `auvpf_navigator_specific_force` with the accelerometers' reading and)
/// `auvpf_navigator_step` with the inputs applied until the next sample. Update,
/// specific force, estimate, step and the signals never allocate.
pub struct AuvpfNavigator {
    nav: Navigator<Vec<Entry>>,
    /// Every signal's name and unit as C strings, made once.
    names: Vec<(CString, CString)>,
}

/// The navigator of a scenario with `navigation.kind = "ekf"`, validated as a scenario
/// file is.
fn navigator(s: &Scenario) -> Result<AuvpfNavigator, Failure<'static>> {
    s.validate().map_err(|e| Failure::scenario(e, None))?;
    if s.navigation.kind != NavigationKind::Ekf {
        return Err(Failure::Scenario {
            key: "navigation.kind".into(),
            reason: "is \"none\": a navigator needs `navigation.kind = \"ekf\"`".into(),
            member: None,
        });
    }
    let sensors = auvpf_sim::build::sensors(s).map_err(|e| Failure::scenario(e, None))?;
    let (params, history) = s
        .navigation
        .resolve(
            s.sample_time,
            s.vehicle.model(),
            &sensors,
            &auvpf_sim::build::navigation_sea(s, &sensors),
        )
        .map_err(|e| Failure::scenario(e, None))?;
    let nav = Navigator::new(params, vec![Entry::EMPTY; history])
        .map_err(|e| Failure::scenario(e.into(), None))?;
    let c = |s: &str| CString::new(s).unwrap_or_default();
    Ok(AuvpfNavigator {
        nav,
        names: NavSignals::SIGNALS
            .iter()
            .map(|s| (c(s.name), c(s.unit)))
            .collect(),
    })
}

/// A core refusal as a failure naming what was refused.
fn refused(e: NavError) -> Failure<'static> {
    let (key, reason) = match e {
        // The core's refusal of an inertial step with no accelerometer sample yet.
        NavError::NonFinite("specific force") => (
            "specific_force",
            "has not been given since the reset: navigation.prediction = \"inertial\" \
             needs auvpf_navigator_specific_force(navigator, f_u, f_w) before \
             auvpf_navigator_step",
        ),
        NavError::NonFinite(name) => (name, "is not a finite number"),
        NavError::NotStarted => (
            "navigator",
            "has no initial state yet: call auvpf_navigator_reset first",
        ),
        NavError::TooOld { .. } => (
            "age",
            "is older than the navigator's history (navigation.history)",
        ),
        NavError::Duplicate(_) => ("channel", "already has a reading for that sample"),
        NavError::Diverged => (
            "navigator",
            "prediction is not finite (inputs or state far outside any vehicle's range)",
        ),
    };
    Failure::Text { arg: key, reason }
}

/// Makes the navigator of the scenario's `[navigation]` (which must have `kind =
/// "ekf"`) and `[sensors]` keys, its sample time and its vehicle's nominal model, and
/// stores it in `*out` (NULL on failure).
///
/// # Safety
/// `scenario` is NULL or a live scenario; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_from_scenario(
    scenario: *const AuvpfScenario,
    out: *mut *mut AuvpfNavigator,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live scenario if non-NULL.
        let s = unsafe { scenario.as_ref() }.ok_or(Failure::Null("scenario"))?;
        // SAFETY: forwarded from the caller.
        unsafe { give(out, || navigator(&s.resolve()?)) }
    })
}

/// `auvpf_navigator_from_scenario` of the scenario TOML text `toml`.
///
/// # Safety
/// `toml` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_from_toml(
    toml: *const c_char,
    out: *mut *mut AuvpfNavigator,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let text = unsafe { text(toml, "toml") }?;
        let source = Source {
            origin: "auvpf_navigator_from_toml".into(),
            text: text.into(),
        };
        // SAFETY: forwarded from the caller.
        unsafe {
            give(out, || {
                let (s, _warnings) =
                    Scenario::load(&source, &[]).map_err(|e| Failure::scenario(e, None))?;
                navigator(&s)
            })
        }
    })
}

/// Frees a navigator (NULL is ignored).
///
/// # Safety
/// `navigator` is NULL or a live navigator, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_free(navigator: *mut AuvpfNavigator) {
    guard_value((), || {
        if !navigator.is_null() {
            // SAFETY: made by Box::into_raw in `give`, freed once (the caller's promise).
            drop(unsafe { Box::from_raw(navigator) });
        }
    })
}

/// The live navigator behind `p`.
///
/// # Safety
/// `p` is NULL or a live navigator.
unsafe fn live<'a>(p: *mut AuvpfNavigator) -> Result<&'a mut AuvpfNavigator, Failure<'static>> {
    // SAFETY: a live navigator if non-NULL.
    unsafe { p.as_mut() }.ok_or(Failure::Null("navigator"))
}

/// Starts (again) from the state `first` (the first readings): sample 0, the biases,
/// disturbances and current at 0, the initial covariance, an empty history.
///
/// # Safety
/// `navigator` is NULL or a live navigator; `first` is NULL or readable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_reset(
    navigator: *mut AuvpfNavigator,
    first: *const AuvpfMeasurement,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        // SAFETY: readable if non-NULL.
        let m = unsafe { first.as_ref() }.ok_or(Failure::Null("first"))?;
        n.nav.reset(&State::from(*m)).map_err(refused)
    })
}

/// A reading of `channel` (`AuvpfChannel`) that arrived now, describing the sample `age`
/// samples ago (the sensor's latency over T; 0: this sample). Fused, gated and counted
/// by the next estimate or step. A reading older than the history is refused (key
/// `age`) and counted as dropped.
///
/// # Safety
/// `navigator` is NULL or a live navigator.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_update(
    navigator: *mut AuvpfNavigator,
    channel: u32,
    value: f64,
    age: u32,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        let channel = Channel::from_index(channel as usize).ok_or(Failure::Unknown {
            key: "channel",
            field: "channel",
            value: channel.into(),
            expected: "an AuvpfChannel: 0 x, 1 z, 2 theta, 3 u, 4 w, 5 q",
        })?;
        n.nav
            .update(Reading {
                channel,
                value,
                age,
            })
            .map_err(refused)
    })
}

/// Writes to `*estimate` the estimate at the current sample, every reading given so far
/// fused, through the output stage: what the controller should get now.
///
/// # Safety
/// `navigator` is NULL or a live navigator; `estimate` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_estimate(
    navigator: *mut AuvpfNavigator,
    estimate: *mut AuvpfMeasurement,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        if estimate.is_null() {
            return Err(Failure::Null("estimate"));
        }
        let m = AuvpfMeasurement::from(n.nav.estimate());
        // SAFETY: non-NULL and writable.
        unsafe { estimate.write(m) };
        Ok(())
    })
}

/// The accelerometers' latest sample, the specific force (`f_u`, `f_w`) in body axes,
/// m/s² (x forward, z down: (0, −g) ≈ (0, −9.81) at rest and level; the acceleration
/// relative to inertial space minus gravity, f = ν̇ + ω × ν − Rᵀ(θ)(0, g)), for the
/// inertial prediction (`navigation.prediction = "inertial"`, SPEC §15). Call it each
/// sample a new accelerometer reading arrived, before `auvpf_navigator_step`: the
/// prediction holds the latest sample until the next, and a step of an inertial
/// navigator with none since its reset is refused (key `specific_force`). With the
/// model's prediction (the default) the call is accepted and changes nothing. Refused:
/// a NULL navigator, one not reset yet (key `navigator`), a NaN or infinite `f_u` or
/// `f_w` (named); a refusal leaves the navigator as it was.
///
/// # Safety
/// `navigator` is NULL or a live navigator.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_specific_force(
    navigator: *mut AuvpfNavigator,
    f_u: f64,
    f_w: f64,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        n.nav.specific_force(f_u, f_w).map_err(refused)
    })
}

/// Advances to the next sample with the inputs (F_u N, F_q N·m) applied until then. A
/// refused step (non-finite input or prediction; with the inertial prediction, no
/// `auvpf_navigator_specific_force` since the reset) leaves the navigator as it was.
///
/// # Safety
/// `navigator` is NULL or a live navigator.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_step(
    navigator: *mut AuvpfNavigator,
    f_u: f64,
    f_q: f64,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        n.nav.step(f_u, f_q).map_err(refused)
    })
}

/// Writes to `*stale` 1 when `channel` has had no accepted reading for longer than
/// `navigation.timeout`, else 0.
///
/// # Safety
/// `navigator` is NULL or a live navigator; `stale` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_stale(
    navigator: *mut AuvpfNavigator,
    channel: u32,
    stale: *mut i32,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: forwarded from the caller.
        let n = unsafe { live(navigator) }?;
        if stale.is_null() {
            return Err(Failure::Null("stale"));
        }
        let c = n
            .nav
            .telemetry()
            .channels
            .get(channel as usize)
            .ok_or(Failure::Unknown {
                key: "channel",
                field: "channel",
                value: channel.into(),
                expected: "an AuvpfChannel: 0 x, 1 z, 2 theta, 3 u, 4 w, 5 q",
            })?;
        // SAFETY: non-NULL and writable.
        unsafe { stale.write(i32::from(c.stale)) };
        Ok(())
    })
}

/// The number of the navigator's signals (24: `x_nav` … `q_nav`, `P_x` … `P_q`,
/// `nis_x` … `nis_q`, `rejected_x` … `rejected_q`, the trajectory columns of a run with
/// `[navigation]`).
#[no_mangle]
pub extern "C" fn auvpf_navigator_signal_count() -> usize {
    guard_value(0, || NavSignals::SIGNALS.len())
}

/// The name (`unit == 0`) or SI unit (`unit != 0`) of signal `index`, valid while the
/// navigator lives; NULL (and a recorded error) for a NULL navigator or an index out of
/// range.
///
/// # Safety
/// `navigator` is NULL or a live navigator.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_signal_name(
    navigator: *const AuvpfNavigator,
    index: usize,
    unit: i32,
) -> *const c_char {
    guard_value(ptr::null(), || {
        // SAFETY: a live navigator if non-NULL.
        let Some(n) = (unsafe { navigator.as_ref() }) else {
            record(&Failure::Null("navigator"));
            return ptr::null();
        };
        match n.names.get(index) {
            Some((name, u)) => if unit == 0 { name } else { u }.as_ptr(),
            None => {
                record(&Failure::Text {
                    arg: "index",
                    reason: "is not below auvpf_navigator_signal_count()",
                });
                ptr::null()
            }
        }
    })
}

/// Writes the signals' values as of the last call to `values` (`count` doubles, at least
/// `auvpf_navigator_signal_count()`), in the order of `auvpf_navigator_signal_name`.
///
/// # Safety
/// `navigator` is NULL or a live navigator; `values` is NULL or `count` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn auvpf_navigator_signals(
    navigator: *const AuvpfNavigator,
    values: *mut f64,
    count: usize,
) -> crate::AuvpfStatus {
    guard(|| {
        // SAFETY: a live navigator if non-NULL.
        let n = unsafe { navigator.as_ref() }.ok_or(Failure::Null("navigator"))?;
        if values.is_null() {
            return Err(Failure::Null("values"));
        }
        if count < NavSignals::SIGNALS.len() {
            return Err(Failure::Text {
                arg: "count",
                reason: "is less than auvpf_navigator_signal_count()",
            });
        }
        // SAFETY: `count` writable doubles (the caller's promise).
        let out = unsafe { core::slice::from_raw_parts_mut(values, count) };
        n.nav.telemetry().signals().write(out);
        Ok(())
    })
}
