//! Errors at the boundary: what failed, each thread's last-error buffer, and the guard
//! that every `extern "C"` entry point runs in, so that no panic crosses into C.
//!
//! Recording an error allocates nothing: the message is formatted straight into a
//! fixed, thread-local buffer (truncated at a character boundary if it is too long).

use crate::types::AuvpfStatus;
use auvpf_core::controller::Rejected;
use auvpf_core::path::WaypointError;
use auvpf_core::ParamError;
use core::fmt::{self, Write};
use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{self, AssertUnwindSafe};

/// Where a refused parameter lives on the C side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Field {
    /// A member of `AuvpfConfig`, named after the core's key (see [`config_field`]).
    Config,
    /// This C expression (`AuvpfPath.tanh.z0`, the `omega0` argument).
    Named(&'static str),
}

/// Why a call failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Failure<'a> {
    /// A required pointer argument is NULL.
    Null(&'static str),
    /// The core (or this crate, for a path member) refused a parameter.
    Param(ParamError, Field),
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
    /// The waypoints cannot make a path.
    Waypoints(WaypointError),
    /// More waypoints than [`crate::handle::AUVPF_MAX_WAYPOINTS`].
    TooManyWaypoints(usize),
    /// The core refused the measurement (a field not finite, or unusable).
    Measurement(Rejected),
    /// The controller panicked in an earlier call.
    Poisoned,
    /// A panic caught at the boundary, with its message.
    Panic(&'a str),
}

impl Failure<'_> {
    /// The status code C sees.
    pub(crate) fn status(&self) -> AuvpfStatus {
        match self {
            Failure::Null(_) => AuvpfStatus::NullPointer,
            Failure::Param(..)
            | Failure::Unknown { .. }
            | Failure::Waypoints(_)
            | Failure::TooManyWaypoints(_) => AuvpfStatus::InvalidArgument,
            Failure::StructSize { value, sizes, .. } if sizes.iter().all(|s| value > s) => {
                AuvpfStatus::Unsupported
            }
            Failure::StructSize { .. } => AuvpfStatus::InvalidArgument,
            Failure::Unsupported { .. } => AuvpfStatus::Unsupported,
            Failure::Measurement(Rejected::NonFinite { .. }) => AuvpfStatus::NonFiniteMeasurement,
            Failure::Measurement(Rejected::Unusable { .. }) => AuvpfStatus::UnusableMeasurement,
            Failure::Poisoned | Failure::Panic(_) => AuvpfStatus::Panic,
        }
    }

    /// The key of the offending parameter: the configuration key where there is one
    /// (`controller.eso.omega1`, `path.points`, `measurement.w`), the argument's name
    /// for a NULL pointer, empty for a panic.
    pub(crate) fn key(&self) -> &str {
        match self {
            Failure::Null(arg) => arg,
            Failure::Param(e, _) => e.key,
            Failure::Measurement(r) => r.key(),
            Failure::Unknown { key, .. }
            | Failure::Unsupported { key, .. }
            | Failure::StructSize { key, .. } => key,
            Failure::Waypoints(_) | Failure::TooManyWaypoints(_) => "path.points",
            Failure::Poisoned | Failure::Panic(_) => "",
        }
    }
}

impl fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Failure::Null(arg) => write!(f, "`{arg}` is NULL"),
            Failure::Param(e, Field::Config) => {
                f.write_str("AuvpfConfig.")?;
                config_field(e.key, f)?;
                write!(f, ": {e}")
            }
            Failure::Param(e, Field::Named(name)) => write!(f, "{name}: {e}"),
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
            Failure::Waypoints(e) => write!(f, "AuvpfPath.waypoints (`path.points`): {e}"),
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

/// Writes the `AuvpfConfig` member that holds the core's configuration `key`
/// (`controller.eso.omega1` → `eso.omega1`, `controller.k1` → `gains.k1`,
/// `vehicle.limits.F_u` → `limits.f_u`, `vehicle.actuators.T_n` → `actuators.t_n`,
/// `vehicle.B` → `vehicle.b`, `controller.guidance.kappa` → `guidance.kappa`,
/// `controller.pid.k_pz` → `pid.k_pz`, `initial.omega` → `omega0`).
pub(crate) fn config_field(key: &str, f: &mut impl Write) -> fmt::Result {
    const GAINS: [&str; 6] = ["u_d", "delta", "k1", "k2", "k3", "k4"];
    let lower = |s: &str, f: &mut dyn Write| -> fmt::Result {
        s.chars()
            .try_for_each(|c| f.write_char(c.to_ascii_lowercase()))
    };
    if key == "initial.omega" {
        f.write_str("omega0")
    } else if let Some(rest) = key.strip_prefix("vehicle.limits.") {
        f.write_str("limits.")?;
        lower(rest, f)
    } else if let Some(rest) = key.strip_prefix("vehicle.actuators.") {
        f.write_str("actuators.")?;
        lower(rest, f)
    } else if let Some(rest) = key.strip_prefix("vehicle.") {
        f.write_str("vehicle.")?;
        lower(rest, f)
    } else if let Some(rest) = key.strip_prefix("controller.") {
        if GAINS.contains(&rest) {
            f.write_str("gains.")?;
        }
        f.write_str(rest)
    } else {
        f.write_str(key)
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
    use auvpf_core::Violation;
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
    fn config_errors_name_the_key_and_the_c_member() {
        let e = ParamError::new("controller.k1", f64::NAN, Violation::NotFinite);
        assert_eq!(
            guard(|| Err(Failure::Param(e, Field::Config))),
            AuvpfStatus::InvalidArgument
        );
        assert_eq!(
            last_message(),
            "AuvpfConfig.gains.k1: `controller.k1` = NaN: must be a finite number"
        );
        assert_eq!(last_key(), "controller.k1");
        let field = |k: &str| {
            let mut s = String::new();
            config_field(k, &mut s).unwrap();
            s
        };
        assert_eq!(field("vehicle.limits.F_q"), "limits.f_q");
        assert_eq!(field("vehicle.B"), "vehicle.b");
        assert_eq!(field("controller.eso.omega4"), "eso.omega4");
        assert_eq!(field("controller.smc.phi_dot_u"), "smc.phi_dot_u");
        assert_eq!(field("vehicle.actuators.T_delta"), "actuators.t_delta");
        assert_eq!(field("vehicle.actuators.n_max"), "actuators.n_max");
        assert_eq!(
            field("controller.guidance.alpha_hat0"),
            "guidance.alpha_hat0"
        );
        assert_eq!(field("controller.pid.k_ptheta"), "pid.k_ptheta");
        assert_eq!(field("initial.omega"), "omega0");
        assert_eq!(field("sample_time"), "sample_time");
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
