//! The operating system's real-time services (Linux, through `libc`): the monotonic clock,
//! an absolute-deadline sleep on it, SCHED_FIFO and mlockall. Every call that can be
//! refused returns the refusal as an [`OsError`] (the caller warns and goes on); none
//! panics.
//!
//! Times are nanoseconds of CLOCK_MONOTONIC (i64: 292 years from boot).

// The one module of the workspace's real-time loop that calls into libc.
#![allow(unsafe_code)]

use std::fmt;

/// A refused system call: which one, and errno's text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OsError {
    /// The call, with its arguments as the user gave them (`sched_setscheduler(SCHED_FIFO, 50)`).
    pub call: String,
    /// errno.
    pub errno: i32,
}

impl fmt::Display for OsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = std::io::Error::from_raw_os_error(self.errno);
        let sched = self.call.starts_with("sched_");
        let hint = match self.errno {
            libc::EPERM if sched => " (SCHED_FIFO needs root or CAP_SYS_NICE)",
            libc::EPERM => " (mlockall needs root, CAP_IPC_LOCK or a nonzero `ulimit -l`)",
            libc::EINVAL if sched => {
                " (the priority must be within sched_get_priority_min..max, 1..99 on Linux)"
            }
            libc::ENOMEM => " (the process is larger than `ulimit -l`)",
            _ => "",
        };
        write!(f, "{} refused: {text}{hint}", self.call)
    }
}

fn errno() -> i32 {
    std::io::Error::last_os_error().raw_os_error().unwrap_or(0)
}

/// CLOCK_MONOTONIC now, ns.
pub fn now_ns() -> i64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec * 1_000_000_000 + ts.tv_nsec
}

/// Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (clock_nanosleep, TIMER_ABSTIME:
/// no drift from the time spent computing; a signal's interruption resumes the same
/// deadline). Returns at once when the deadline has passed.
pub fn sleep_until_ns(deadline_ns: i64) {
    let ts = libc::timespec {
        tv_sec: deadline_ns.div_euclid(1_000_000_000),
        tv_nsec: deadline_ns.rem_euclid(1_000_000_000),
    };
    loop {
        // SAFETY: `ts` is a valid timespec, the remainder pointer may be null with
        // TIMER_ABSTIME.
        let rc = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        if rc != libc::EINTR {
            return;
        }
    }
}

/// The calling thread's scheduling policy and priority, to restore afterwards.
#[derive(Debug, Clone, Copy)]
pub struct Scheduling {
    policy: i32,
    priority: i32,
}

/// Puts the calling thread under SCHED_FIFO at `priority`; returns what it had before.
pub fn set_fifo(priority: i32) -> Result<Scheduling, OsError> {
    let mut old = libc::sched_param { sched_priority: 0 };
    // SAFETY: pid 0 is the calling thread; `old` is a valid, writable sched_param.
    let policy = unsafe { libc::sched_getscheduler(0) };
    // SAFETY: as above.
    unsafe { libc::sched_getparam(0, &mut old) };
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: pid 0 is the calling thread; `param` is a valid sched_param.
    if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } != 0 {
        return Err(OsError {
            call: format!("sched_setscheduler(SCHED_FIFO, {priority})"),
            errno: errno(),
        });
    }
    Ok(Scheduling {
        policy: policy.max(0),
        priority: old.sched_priority,
    })
}

/// Gives the calling thread back the scheduling [`set_fifo`] found.
pub fn restore(s: Scheduling) {
    let param = libc::sched_param {
        sched_priority: s.priority,
    };
    // SAFETY: pid 0 is the calling thread; `param` is a valid sched_param. Going back to
    // the policy the thread had is always permitted.
    unsafe { libc::sched_setscheduler(0, s.policy, &param) };
}

/// Locks every page of the process in RAM, now and to come (mlockall MCL_CURRENT |
/// MCL_FUTURE): no page fault to the disk inside the loop.
pub fn lock_memory() -> Result<(), OsError> {
    // SAFETY: mlockall takes flags only.
    if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } != 0 {
        return Err(OsError {
            call: "mlockall(MCL_CURRENT | MCL_FUTURE)".into(),
            errno: errno(),
        });
    }
    Ok(())
}

/// Undoes [`lock_memory`].
pub fn unlock_memory() {
    // SAFETY: munlockall takes no argument.
    unsafe { libc::munlockall() };
}
