//! Errors at the boundary: what failed, each thread's last-error buffer, and the guard
//! that every `extern "C"` entry point runs in, so that no panic crosses into C.
//!
//! Recording an error allocates nothing: the message is formatted straight into a
//! fixed, thread-local buffer (truncated at a character boundary if it is too long).

use crate::frozen::{self, AuvpfPathKind, AuvpfStatus};
use auvpf_core::ParamError;
use auvpf_sim::ScenarioError;
use core::fmt::{self, Write};
use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{self, AssertUnwindSafe};

/// Why a call failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Failure<'a> {
    /// A required pointer argument is NULL.
    Null(&'static str),
    /// The core refused a parameter given as this C expression (the `omega0` argument).
    Param(ParamError, &'static str),
    /// The scenario the call describes was refused, at `key`, for `reason`; `member` is
    /// the struct member that holds the key (`AuvpfConfig.gains.delta`), if any.
    Scenario {
        key: String,
        reason: String,
        member: Option<String>,
    },
    /// A kind number that names nothing, or a reserved field that is not 0.
    Unknown {
        key: &'static str,
        field: &'static str,
        value: u64,
        expected: &'static str,
    },
    /// A kind this library version does not serve yet.
    Unsupported {
        key: &'static str,
        field: &'static str,
        value: u64,
        why: &'static str,
    },
    /// `struct_size` not the size of any header version's struct (`sizes`, ascending).
    StructSize {
        key: &'static str,
        field: &'static str,
        value: u32,
        sizes: &'static [u32],
    },
    /// More waypoints than [`crate::handle::AUVPF_MAX_WAYPOINTS`].
    TooManyWaypoints(usize),
    /// A C string argument that is not UTF-8, or a buffer too small.
    Text {
        arg: &'static str,
        reason: &'static str,
    },
    /// A measurement field is not finite.
    Measurement(ParamError),
    /// The controller panicked in an earlier call.
    Poisoned,
    /// A panic caught at the boundary, with its message.
    Panic(&'a str),
}

impl Failure<'_> {
    /// A refused scenario, attributed to the struct member that holds its key: one of
    /// `AuvpfConfig`'s, or of `AuvpfPath`'s for a path of kind `path`.
    pub(crate) fn scenario(e: ScenarioError, path: Option<AuvpfPathKind>) -> Self {
        let (key, reason) = match e {
            ScenarioError::Invalid { key, reason } => (key, reason),
            other => (String::new(), other.to_string()),
        };
        let member = frozen::config_member(&key)
            .map(|m| format!("AuvpfConfig.{m}"))
            .or_else(|| {
                let kind = path?;
                match key.as_str() {
                    k if k.starts_with("path.points") => Some("AuvpfPath.waypoints".to_string()),
                    "path.smooth" => Some("AuvpfPath.waypoints.smooth".to_string()),
                    _ => frozen::path_members(kind)
                        .into_iter()
                        .find(|m| m.key == key)
                        .map(|m| format!("AuvpfPath.{}", m.member)),
                }
            });
        Failure::Scenario {
            key,
            reason,
            member,
        }
    }

    /// The status code C sees.
    pub(crate) fn status(&self) -> AuvpfStatus {
        match self {
            Failure::Null(_) => AuvpfStatus::NullPointer,
            Failure::Param(..)
            | Failure::Scenario { .. }
            | Failure::Unknown { .. }
            | Failure::Text { .. }
            | Failure::TooManyWaypoints(_) => AuvpfStatus::InvalidArgument,
            Failure::StructSize { value, sizes, .. } if sizes.iter().all(|s| value > s) => {
                AuvpfStatus::Unsupported
            }
            Failure::StructSize { .. } => AuvpfStatus::InvalidArgument,
            Failure::Unsupported { .. } => AuvpfStatus::Unsupported,
            Failure::Measurement(_) => AuvpfStatus::NonFiniteMeasurement,
            Failure::Poisoned | Failure::Panic(_) => AuvpfStatus::Panic,
        }
    }

    /// The key of the offending parameter: the configuration key where there is one
    /// (`controller.eso.omega1`, `path.points`, `measurement.w`), the argument's name
    /// for a NULL pointer, empty for a panic.
    pub(crate) fn key(&self) -> &str {
        match self {
            Failure::Null(arg) | Failure::Text { arg, .. } => arg,
            Failure::Param(e, _) | Failure::Measurement(e) => e.key,
            Failure::Scenario { key, .. } => key,
            Failure::Unknown { key, .. }
            | Failure::Unsupported { key, .. }
            | Failure::StructSize { key, .. } => key,
            Failure::TooManyWaypoints(_) => "path.points",
            Failure::Poisoned | Failure::Panic(_) => "",
        }
    }
}

impl fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Failure::Null(arg) => write!(f, "`{arg}` is NULL"),
            Failure::Param(e, name) => write!(f, "{name}: {e}"),
            Failure::Scenario {
                ref key,
                ref reason,
                ref member,
            } => {
                if let Some(m) = member {
                    write!(f, "{m}: ")?;
                }
                if key.is_empty() {
                    f.write_str(reason)
                } else {
                    write!(f, "`{key}`: {reason}")
                }
            }
            Failure::Text { arg, reason } => write!(f, "`{arg}`: {reason}"),
            Failure::Unknown {
                key,
                field,
                value,
                expected,
            } => write!(f, "{field} (`{key}`) = {value}: {expected}"),
            Failure::Unsupported {
                key,
                field,
                value,
                why,
            } => write!(
                f,
                "{field} (`{key}`) = {value}: {why} (auvpf {})",
                env!("CARGO_PKG_VERSION")
            ),
            Failure::StructSize {
                field,
                value,
                sizes,
                ..
            } => {
                let max = sizes.last().copied().unwrap_or(0);
                if value > max {
                    write!(
                        f,
                        "{field} = {value} is larger than this library's {max}: the \
                         program was compiled against a newer auvpf.h than the library \
                         it runs with (auvpf {})",
                        env!("CARGO_PKG_VERSION")
                    )
                } else {
                    write!(
                        f,
                        "{field} = {value}: must be the struct's sizeof in a version of auvpf.h ("
                    )?;
                    for (i, size) in sizes.iter().enumerate() {
                        let sep = if i == 0 {
                            ""
                        } else if i + 1 == sizes.len() {
                            " or "
                        } else {
                            ", "
                        };
                        write!(f, "{sep}{size}")?;
                    }
                    f.write_str(
                        "); fill the struct with its auvpf_*_default() function, or pass \
                         its sizeof",
                    )
                }
            }
            Failure::TooManyWaypoints(n) => write!(
                f,
                "AuvpfPath.waypoints.count (`path.points`) = {n}: at most {} waypoints \
                 are accepted",
                crate::handle::AUVPF_MAX_WAYPOINTS
            ),
            Failure::Measurement(e) => write!(
                f,
                "{e}; the command is zero and the controller's state is unchanged"
            ),
            Failure::Poisoned => f.write_str(
                "this controller panicked in an earlier call and refuses to step \
                 until auvpf_controller_reset() or auvpf_controller_free()",
            ),
            Failure::Panic(msg) => {
                write!(
                    f,
                    "internal error (a panic, caught at the C boundary): {msg}"
                )
            }
        }
    }
}

const KEY_LEN: usize = 96;
const MESSAGE_LEN: usize = 512;

/// One thread's last error, NUL-terminated.
struct LastError {
    key: [u8; KEY_LEN],
    message: [u8; MESSAGE_LEN],
}

thread_local! {
    static LAST: RefCell<LastError> = const {
        RefCell::new(LastError { key: [0; KEY_LEN], message: [0; MESSAGE_LEN] })
    };
}

/// Formats into a byte buffer, keeping the last byte for the NUL and cutting at a
/// character boundary when full.
struct Truncating<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl Write for Truncating<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.buf.len() - 1 - self.len;
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        self.buf[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
        self.len += n;
        Ok(())
    }
}

fn fill(buf: &mut [u8], what: impl fmt::Display) {
    buf.fill(0);
    let mut w = Truncating { buf, len: 0 };
    // Truncating never fails; a Display impl that does leaves what it wrote.
    let _ = write!(w, "{what}");
}

/// Records `failure` as this thread's last error and returns its status.
pub(crate) fn record(failure: &Failure<'_>) -> AuvpfStatus {
    // During thread teardown the buffer may be gone: the status still tells.
    let _ = LAST.try_with(|last| {
        if let Ok(mut last) = last.try_borrow_mut() {
            fill(&mut last.key, failure.key());
            fill(&mut last.message, failure);
        }
    });
    failure.status()
}

/// The last error's message (`key == false`) or key, as a C string valid until the
/// next failing call on this thread; `""` if there was none.
pub(crate) fn last(key: bool) -> *const c_char {
    LAST.try_with(|last| {
        let last = last.borrow();
        let buf: &[u8] = if key { &last.key } else { &last.message };
        buf.as_ptr().cast::<c_char>()
    })
    .unwrap_or(c"".as_ptr())
}

/// The message of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Runs an entry point's body: `Ok` becomes `AUVPF_STATUS_OK`, an error or a panic is
/// recorded and becomes its status. Every `extern "C"` function that returns a status
/// is this call and nothing else (checked by `tests/boundary.rs`).
pub(crate) fn guard(body: impl FnOnce() -> Result<(), Failure<'static>>) -> AuvpfStatus {
    match panic::catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => AuvpfStatus::Ok,
        Ok(Err(failure)) => record(&failure),
        Err(payload) => record(&Failure::Panic(panic_message(&*payload))),
    }
}

/// [`guard`] for an entry point that returns a value instead of a status: a panic is
/// recorded and `fallback` returned.
pub(crate) fn guard_value<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    panic::catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|payload| {
        record(&Failure::Panic(panic_message(&*payload)));
        fallback
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn last_message() -> String {
        // SAFETY: `last` returns a NUL-terminated buffer of this thread.
        unsafe { CStr::from_ptr(last(false)) }
            .to_str()
            .unwrap()
            .to_owned()
    }

    fn last_key() -> String {
        // SAFETY: as above.
        unsafe { CStr::from_ptr(last(true)) }
            .to_str()
            .unwrap()
            .to_owned()
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let status = guard(|| panic!("boom {}", 42));
        assert_eq!(status, AuvpfStatus::Panic);
        assert!(last_message().contains("boom 42"), "{}", last_message());
        assert_eq!(last_key(), "");
        let v = guard_value(7, || panic!("static message"));
        assert_eq!(v, 7);
        assert!(last_message().contains("static message"));
    }

    #[test]
    fn scenario_errors_name_the_key_and_the_c_member() {
        let e = ScenarioError::invalid("controller.k1", "must be a finite number (got NaN)");
        assert_eq!(
            guard(|| Err(Failure::scenario(e, None))),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(
            last_message(),
            "AuvpfConfig.gains.k1: `controller.k1`: must be a finite number (got NaN)"
        );
        assert_eq!(last_key(), "controller.k1");
        let member = |k: &str, path| match Failure::scenario(ScenarioError::invalid(k, "x"), path) {
            Failure::Scenario { member, .. } => member.unwrap_or_default(),
            _ => unreachable!(),
        };
        assert_eq!(member("vehicle.limits.F_q", None), "AuvpfConfig.limits.f_q");
        assert_eq!(member("vehicle.B", None), "AuvpfConfig.vehicle.b");
        assert_eq!(
            member("controller.eso.omega4", None),
            "AuvpfConfig.eso.omega4"
        );
        assert_eq!(
            member("controller.smc.phi_dot_u", None),
            "AuvpfConfig.smc.phi_dot_u"
        );
        assert_eq!(
            member("vehicle.actuators.T_delta", None),
            "AuvpfConfig.actuators.t_delta"
        );
        assert_eq!(
            member("controller.guidance.alpha_hat0", None),
            "AuvpfConfig.guidance.alpha_hat0"
        );
        assert_eq!(
            member("controller.pid.k_ptheta", None),
            "AuvpfConfig.pid.k_ptheta"
        );
        assert_eq!(member("initial.omega", None), "AuvpfConfig.omega0");
        assert_eq!(member("sample_time", None), "AuvpfConfig.sample_time");
        assert_eq!(
            member("path.width", Some(AuvpfPathKind::Tanh)),
            "AuvpfPath.tanh.width"
        );
        assert_eq!(
            member("path.z0", Some(AuvpfPathKind::Sine)),
            "AuvpfPath.sine.z0"
        );
        assert_eq!(
            member("path.points", Some(AuvpfPathKind::Waypoints)),
            "AuvpfPath.waypoints"
        );
        assert_eq!(member("ocean.waves.hs", None), "");
    }

    #[test]
    fn long_messages_are_cut_at_a_character_boundary() {
        let mut buf = [0xffu8; 8];
        fill(&mut buf, "abcdeωωω");
        // 7 bytes of room: "abcde" (5) + "ω" (2).
        assert_eq!(&buf, b"abcde\xcf\x89\0");
        fill(&mut buf, "abcdefω");
        assert_eq!(&buf[..7], b"abcdef\0", "the ω does not fit and is left out");
    }

    #[test]
    fn success_leaves_the_last_error_alone() {
        guard(|| Err(Failure::Null("config")));
        assert_eq!(guard(|| Ok(())), AuvpfStatus::Ok);
        assert_eq!(last_message(), "`config` is NULL");
        assert_eq!(last_key(), "config");
    }
}
