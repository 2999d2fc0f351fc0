//! The opaque controller handle: any controller the registry builds, with what the C
//! side keeps about its last step.

use auvpf_core::controller::{ActuatorCommand, Controller, Telemetry};
use auvpf_core::signal::Signals;
use auvpf_sim::build::AnyController;
use std::ffi::CString;

/// The most waypoints a path may have: the simulator's limit (a frozen constant of the
/// header; `tests/api.rs` checks it is the simulator's).
pub const AUVPF_MAX_WAYPOINTS: usize = 100_000;

/// An opaque controller: create it with `auvpf_controller_new` (from the frozen structs)
/// or `auvpf_controller_from_scenario` / `auvpf_controller_from_toml` (from scenario
/// keys), call `auvpf_controller_step` every sample period, free it with
/// `auvpf_controller_free`. One handle must not be used from two threads at once;
/// separate handles are independent.
pub struct AuvpfController {
    pub(crate) inner: AnyController,
    /// Set while the core steps; still set afterwards only if it panicked.
    pub(crate) poisoned: bool,
    /// The actuator commands of the last step (a vehicle with actuators), for the
    /// telemetry; None before the first step and after a reset.
    pub(crate) actuators: Option<ActuatorCommand>,
    /// Whether the controller has stepped since it was made or reset (the telemetry's
    /// `has_*` flags are 0 before).
    pub(crate) stepped: bool,
    /// The controller's name and every signal's name and unit as C strings, made once
    /// with the handle so that the accessors allocate nothing.
    pub(crate) names: Names,
}

/// C strings of a controller's declared names.
pub(crate) struct Names {
    /// The controller's machine name.
    pub(crate) controller: CString,
    /// Every signal (the frame's telemetry, then the controller's own): name, unit.
    pub(crate) signals: Vec<(CString, CString)>,
}

impl AuvpfController {
    /// A handle around `inner`.
    pub(crate) fn new(inner: AnyController) -> Self {
        let c = |s: &str| CString::new(s).unwrap_or_default();
        let names = Names {
            controller: c(inner.name()),
            signals: Telemetry::SIGNALS
                .iter()
                .chain(inner.signals().iter())
                .map(|s| (c(s.name), c(s.unit)))
                .collect(),
        };
        Self {
            inner,
            poisoned: false,
            actuators: None,
            stepped: false,
            names,
        }
    }
}
