//! # auvpf-c
//!
//! The C ABI of the auvpf path-following controllers, for vehicle software written in C
//! or C++ (DUNE tasks, MOOS-IvP apps, ROS 2 nodes, bare-metal firmware). It wraps
//! `auvpf-core` — the paper's Controller 1 (reduced-order ESOs + Han's NTD +
//! back-stepping + LOS guidance), the two baseline reconstructions and MSS's
//! `pid-depth` autopilot, with the LOS, ILOS and ALOS guidance laws, on the paper's
//! force-actuated vehicle or on the REMUS 100 with its propeller/stern-plane
//! allocation — in opaque handles made from plain C structs; and the 3-D controllers of
//! SPEC §17 (Controller 1 in 3-D, `pid-depth-heading`) on the 6-DOF REMUS 100 with the
//! 12-state measurement and the rudder, in [`AuvpfController3d`] (module `three_d`).
//! The header is `include/auvpf.h`, generated from this crate by cbindgen
//! (`tests/header.rs` fails when it drifts); the library is `libauvpf_c.a` (static) or
//! `libauvpf_c.so` (shared).
//!
//! ## Conventions (those of the core, SPEC §1)
//! - Earth frame: `x` forward (m), `z` **down** (depth, m). Pitch `θ` positive nose-up
//!   (rad); body velocities `u` surge, `w` heave (m/s), `q` pitch rate (rad/s).
//! - Commands: surge force `f_u` (N) and pitch torque `f_q` (N·m), saturated to
//!   `AuvpfConfig.limits`; on a vehicle with actuators also the propeller speed `n_cmd`
//!   (rad/s) and stern-plane angle `delta_cmd` (rad) of `auvpf_controller_step2`, the
//!   forces then being what those produce. SI units everywhere.
//! - Discrete time: one `auvpf_controller_step` per sample period T
//!   (`AuvpfConfig.sample_time`), reading the measurement at t_k and returning the
//!   input to hold (zero-order hold) until t_{k+1} (SPEC §5).
//!
//! ## Rules of the boundary
//! - Every function returns an [`AuvpfStatus`] (or a value whose failure is NULL); on
//!   failure `auvpf_last_error()` names the parameter — its C member and the core's
//!   configuration key (`controller.eso.omega1`, the key a scenario file uses) — its
//!   value and the reason, and `auvpf_last_error_key()` the key alone. Both are
//!   per-thread buffers of fixed size: recording an error allocates nothing.
//! - No panic crosses into C: every entry point runs under `catch_unwind` and turns a
//!   panic into `AUVPF_STATUS_PANIC` (the core does not panic on finite input; this
//!   is the last line of defence).
//! - NULL pointers and non-finite numbers are refused, naming the argument or field.
//! - A measurement the controller cannot use is refused and changes nothing: a NaN or
//!   infinite field (`AUVPF_STATUS_NON_FINITE_MEASUREMENT`, key `measurement.u`), or a
//!   finite one that would make a command or an internal state non-finite
//!   (`AUVPF_STATUS_UNUSABLE_MEASUREMENT`, key the signal: `F_u_cmd`, `d_u_hat`); the
//!   command is zero and the controller is exactly as before the call.
//! - Allocation: `auvpf_controller_new` allocates the handle (and, for waypoints, the
//!   fitted spline segments); step, telemetry and reset never allocate.
//!   `auvpf_navigator_from_scenario` allocates the navigator and its history; its
//!   reset, update, estimate, step and signals never allocate.
//! - Extensible without breaking: `AuvpfConfig`, `AuvpfPath`, `AuvpfTelemetry` and
//!   `AuvpfCommand2` start with `struct_size`, members are only ever appended, and the
//!   library reads or writes only the bytes the caller's version has, taking
//!   `auvpf_config_default`'s values for the rest. The second header version appended
//!   `actuators`, `guidance`, `pid` to `AuvpfConfig` (312 → 512 bytes) and the guidance
//!   state and actuator commands to `AuvpfTelemetry` (152 → 184 bytes); a program built
//!   against the first keeps the paper's vehicle with plain LOS.
//!
//! ## Layout
//! | module | what |
//! |---|---|
//! | `keys` | the primary interface: scenarios and controllers by dotted key (`auvpf_config_set`), signals by name |
//! | `frozen` | the C structs and enums of header versions 1 and 2, frozen, each member paired with its key once |
//! | `shim` | a frozen struct to a scenario and back, through that table |
//! | `api` | the `extern "C"` functions (re-exported at the root) |
//! | `error` | failures, the last-error buffers, the panic guard |
//! | `handle` | the opaque [`AuvpfController`] and the path and controller dispatch |
//! | `navigator` | the opaque [`AuvpfNavigator`]: SPEC §15's estimator from a scenario's keys |
//! | `three_d` | the opaque [`AuvpfController3d`]: SPEC §17's 3-D controllers with the 12-state measurement |
//!
//! ## Example: Controller 1 from C
//! ```c
//! #include "auvpf.h"
//! AuvpfConfig cfg;
//! AuvpfPath path;
//! AuvpfController *ctrl = NULL;
//! auvpf_config_default(&cfg, sizeof cfg, AUVPF_CONTROLLER_KIND_ESO_NTD_BACKSTEPPING);
//! auvpf_path_default(&path, sizeof path, AUVPF_PATH_KIND_TANH);
//! if (auvpf_controller_new(&cfg, &path, &ctrl) != AUVPF_STATUS_OK) {
//!     fprintf(stderr, "auvpf: %s\n", auvpf_last_error());
//!     return 1;
//! }
//! for (;;) {                                  /* every cfg.sample_time seconds */
//!     AuvpfMeasurement m = read_sensors();
//!     AuvpfCommand cmd;
//!     auvpf_controller_step(ctrl, &m, &cmd);  /* cmd is zero on any failure */
//!     apply_and_hold(cmd.f_u, cmd.f_q);
//! }
//! auvpf_controller_free(ctrl);
//! ```
//!
//! The same from Rust, checking the first command by hand (the core's primer):
//! ```
//! use auvpf_c::*;
//! let mut cfg = AuvpfConfig::default();
//! let mut path = AuvpfPath::default();
//! let mut ctrl = core::ptr::null_mut();
//! let kind = AuvpfControllerKind::EsoNtdBackstepping as u32;
//! let m = AuvpfMeasurement { x: 2.0, z: 11.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 };
//! let mut cmd = AuvpfCommand::default();
//! // SAFETY: every pointer is to a live local of the right type and size.
//! unsafe {
//!     assert_eq!(auvpf_config_default(&mut cfg, size_of_val(&cfg), kind), AuvpfStatus::Ok);
//!     auvpf_path_default(&mut path, size_of_val(&path), AuvpfPathKind::Tanh as u32);
//!     assert_eq!(auvpf_controller_new(&cfg, &path, &mut ctrl), AuvpfStatus::Ok);
//!     assert_eq!(auvpf_controller_step(ctrl, &m, &mut cmd), AuvpfStatus::Ok);
//!     auvpf_controller_free(ctrl);
//! }
//! // Surge: F_u = m11[-k3(u - u_d) - d̂_u - F11] = 1116·0.5 + 25.5·1.5 = 596.25 N.
//! assert!((cmd.f_u - 596.25).abs() < 1e-9);
//! assert_eq!(cmd.f_q, 2000.0); // the pitch torque starts saturated
//! ```
//!
//! On the REMUS 100 the same call of `auvpf_controller_step2` also gives the propeller
//! and stern-plane commands:
//! ```
//! use auvpf_c::*;
//! let mut cfg = AuvpfConfig::default();
//! let path = AuvpfPath::default();
//! let mut ctrl = core::ptr::null_mut();
//! let (kind, remus) = (AuvpfControllerKind::EsoNtdBackstepping, AuvpfVehicleKind::Remus100);
//! let m = AuvpfMeasurement { x: 2.0, z: 11.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 };
//! let mut cmd = AuvpfCommand2::default();
//! // SAFETY: every pointer is to a live local of the right type and size.
//! unsafe {
//!     let size = size_of_val(&cfg);
//!     auvpf_config_default_for_vehicle(&mut cfg, size, kind as u32, remus as u32);
//!     assert_eq!(auvpf_controller_new(&cfg, &path, &mut ctrl), AuvpfStatus::Ok);
//!     let s = auvpf_controller_step2(ctrl, &m, &mut cmd, size_of_val(&cmd));
//!     assert_eq!(s, AuvpfStatus::Ok);
//!     auvpf_controller_free(ctrl);
//! }
//! // At u = u_d = 1.5 m/s the surge law asks for the drag, −X_uu u² = 1.62·2.25 =
//! // 3.645 N, which the propeller gives at n = √(3.645/K_T) = 152.4 rad/s (1455 rpm).
//! assert_eq!(cmd.has_actuators, 1);
//! assert!((cmd.n_cmd - (3.645f64 / 1.5698e-4).sqrt()).abs() < 1e-9);
//! assert!((cmd.f_u - 3.645).abs() < 1e-12);
//! ```
// The crate exists to cross the C boundary: `#[no_mangle]` and raw pointers are its
// job. Every unsafe block states why it is sound; unsafe functions document their
// contract under `# Safety`.
#![allow(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]
#![deny(missing_docs, clippy::missing_safety_doc)]

mod api;
mod error;
pub mod frozen;
mod handle;
mod keys;
mod navigator;
mod shim;
mod three_d;

pub use api::*;
pub use frozen::*;
pub use handle::{AuvpfController, AUVPF_MAX_WAYPOINTS};
pub use keys::*;
pub use navigator::*;
pub use three_d::*;
