//! # auvpf-core
//!
//! Discrete-time path-following controllers for underactuated AUVs in the vertical
//! plane, after *"Robust Path-Following Control of Underactuated AUVs with Multiple
//! Uncertainties in the Vertical Plane"* (J. Mar. Sci. Eng. 2022, 10(2), 238).
//! Equation numbers `Eq. (N)` refer to that paper.
//!
//! The crate is `#![no_std]`, uses `libm` for its math, never allocates, performs no
//! I/O and does not panic on finite input. It never knows whether it is simulated.
//! Every parameter set validates itself in its constructor and names the offending
//! parameter by its configuration key ([`ParamError`]); with the optional `serde`
//! feature the parameter sets are the scenario file's own types.
//! The optional `std` feature (off by default) takes sin, cos, tanh, atan, atan2, … from
//! the standard library (the platform's C libm) instead; results may differ in the last
//! bit.
//!
//! ## Conventions
//! - Earth frame {I}: `x` forward (m), `z` **down** (depth, m).
//! - Pitch `θ` positive nose-up (rad); body velocities `u` surge, `w` heave (m/s),
//!   `q` pitch rate (rad/s).
//! - Only the surge force `F_u` (N) and pitch torque `F_q` (N·m) are actuated.
//! - Attack angle `α = atan2(w, u)` (0 at rest), speed `U = √(u² + w²)`, course angle
//!   `v = θ − α`. Every angle difference is wrapped into (−π, π].
//! - Path elevation `v_F = −atan2(z_F′, x_F′)`: a path that rises (z decreasing)
//!   has positive elevation, like a nose-up pitch.
//! - The errors (x_e, z_e) are the vehicle's position in the path's Serret–Frenet frame,
//!   the earth frame rotated by v_F (Eq. 3). For a path heading +x, z_e > 0 means the
//!   vehicle is below the path. For a path heading −x (x_F′ < 0, |v_F| > π/2) the frame
//!   is turned over, so z_e > 0 means *above* the path: the sign is the opposite of MSS
//!   `crosstrackWpt3D`, which separates azimuth from elevation and keeps its vertical
//!   error positive down. In this vertical-plane model a vehicle can follow such a path
//!   only upside down (θ ≈ π) or reversing (u < 0); the paper's paths all head +x.
//!
//! ## Layout
//! | module | concept | equations |
//! |---|---|---|
//! | [`state`] | state, measurement and command shared by every layer | |
//! | [`model`] | 3-DOF vertical-plane model, attack angle | Eq. (1), (2), Remark 2 |
//! | [`path`] | parametric paths and their curvature | Eq. (33), (34), (36), Remark 9 |
//! | [`frenet`] | Serret–Frenet path-following errors | Eq. (3), (4) |
//! | [`guidance`] | LOS angle and virtual target | Eq. (8), (9) |
//! | [`observer`] | reduced-order ESO | Eq. (6a–d), (7) |
//! | [`differentiator`] | Han's `fhan` and the NTD | Eq. (15) |
//! | [`controller`] | one sampling frame; Controller 1 and the baselines as its laws | Eq. (12), (17), (19), (20) |
//! | [`saturation`] | actuator limits | SPEC §2 |
//! | [`remus100`] | REMUS 100 vertical-plane model and its paper-form nominal model | SPEC §10 |
//! | [`allocation`] | forces → propeller speed and stern-plane angle | SPEC §10 |
//! | [`navigation`] | multi-rate EKF with latency compensation between sensors and controller | SPEC §15 |
//! | [`navigation3d`] | the same for the 6-DOF vehicle: η, ν and nine channel biases | SPEC §15, §17 |
//! | [`state3d`], [`euler`] | 6-DOF state, zyx Euler kinematics η̇ = J(η)ν | SPEC §17 |
//! | [`remus100_6dof`], [`horizontal`] | REMUS 100 in 6-DOF; the nominal horizontal-plane model | SPEC §17 |
//! | [`path3`] | 3-D paths (helix, line, waypoints, lawnmower), path angles π_h, π_v | SPEC §17 |
//! | [`frenet3`] | 3-D errors (x_e, y_e, z_e) = R_y(π_v)ᵀR_z(π_h)ᵀ(p − p_F) and their dynamics | SPEC §17 |
//! | [`allocation3d`] | rudder actuator; F_u, F_q, F_r → n, δ_s, δ_r | SPEC §17 |
//! | [`guidance3d`] | course errors, ṡ, LOS/ILOS/ALOS in both planes | SPEC §17, §12 |
//! | [`controller3d`] | the 3-D frame; Controller 1 in both planes, `pid-depth-heading` | SPEC §17 |
//! | [`supervisor`] | envelope, stale-channel and command watchdog; nominal → degraded → abort | SPEC §16 |
//! | [`signal`] | telemetry declared once (name, unit, value): `signals!` | |
//!
//! ## Example: one step of Controller 1
//! ```
//! use auvpf_core::controller::{Controller, EsoNtdBackstepping, EsoNtdParams, Measurement};
//! use auvpf_core::path::TanhPath;
//!
//! let params = EsoNtdParams::table4();
//! let mut ctrl = EsoNtdBackstepping::new(params, TanhPath::paper(), 0.0).unwrap();
//! let m = Measurement { x: 2.0, z: 11.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 };
//! let cmd = ctrl.step(&m).expect("a usable measurement");
//! // Surge: F_u = m11[-k3(u - u_d) - d̂_u - F11] = 1116·0.5 + 25.5·1.5 = 596.25 N.
//! assert!((cmd.f_u - 596.25).abs() < 1e-9);
//! assert!(cmd.f_q.abs() <= params.common.limits.f_q);
//! ```
//!
//! ## Measurements the controller cannot use
//! [`Controller::step`](controller::Controller::step) returns
//! `Result<Command, Rejected>`. A measurement is refused ([`controller::Rejected`]) when
//! a field is NaN or ±∞ (`Rejected::NonFinite`, naming `measurement.u` …) or when it is
//! finite but would make a command or an internal state non-finite
//! (`Rejected::Unusable`, naming the signal: `F_u_cmd`, `d_u_hat`, `omega`, …). A
//! refused step changes nothing: the law, the guidance, the virtual target and the
//! telemetry are exactly as before the call, so the next usable measurement continues
//! as if the refused one never came. What to apply meanwhile is the caller's choice.
//! A finite outlier that keeps every signal finite is used (gate outliers upstream).
//! The check allocates nothing and is a few sums (a finite sum proves every term
//! finite; only a non-finite one is looked at value by value): `scripts/step-cost.sh`
//! measures its cost (README, Performance).
//! ```
//! # use auvpf_core::controller::{Controller, EsoNtdBackstepping, EsoNtdParams, Measurement, Rejected};
//! # use auvpf_core::path::TanhPath;
//! let mut ctrl = EsoNtdBackstepping::new(EsoNtdParams::table4(), TanhPath::paper(), 0.0).unwrap();
//! let good = Measurement { x: 2.0, z: 11.0, theta: 0.0, u: 1.5, w: 0.0, q: 0.0 };
//! ctrl.step(&good).unwrap();
//! let before = *ctrl.telemetry();
//! let huge = Measurement { u: 1e308, ..good };   // u|u| overflows in the surge damping
//! let r = ctrl.step(&huge).unwrap_err();
//! assert!(matches!(r, Rejected::Unusable { signal: "F_u_cmd", .. }), "{r}");
//! assert_eq!(*ctrl.telemetry(), before);         // nothing changed
//! assert!(ctrl.step(&good).unwrap().f_u.is_finite());
//! ```
#![no_std]
#![deny(missing_docs)]

#[cfg(any(feature = "std", test))]
extern crate std;

pub mod allocation;
pub mod controller;
pub mod differentiator;
mod elementary;
pub mod frenet;
pub mod guidance;
pub mod math;
pub mod model;
pub mod navigation;
pub mod observer;
pub mod param;
pub mod path;
pub mod remus100;
pub mod saturation;
pub mod signal;
pub mod state;
pub mod supervisor;

// 3-D (SPEC §17): the 6-DOF REMUS 100, 3-D paths and errors, controllers in both planes.
pub mod allocation3d;
pub mod controller3d;
pub mod euler;
pub mod frenet3;
pub mod guidance3d;
pub mod horizontal;
pub mod navigation3d;
pub mod path3;
pub mod remus100_6dof;

pub mod state3d;

mod error;
pub mod key;
pub use error::{ParamError, Shown, Violation};
pub use key::KeyedValue;
