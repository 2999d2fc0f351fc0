//! Discrete-time path-following controllers with one interface.
//!
//! Every controller is one sampling frame, [`PathFollower`], around a control [`Law`]:
//! the frame does what all of them share (SPEC §5: finiteness check, guidance and
//! Serret–Frenet errors, saturation, the virtual-target advance, telemetry) and the law
//! only its own equations. Each is sampled every T seconds:
//! `step(&Measurement) -> Result<Command, Rejected>`, then read-only [`Telemetry`]
//! describing that sample. A refused sample ([`Rejected`]) leaves the controller exactly
//! as it was (see [`rejected`]).
//!
//! - [`EsoNtdBackstepping`]: Controller 1, the paper's controller (Eq. 20).
//! - [`Backstepping`]: Controller 2, a reconstruction of the paper's back-stepping baseline (SPEC §6).
//! - [`FuzzySmc`]: Controller 3, a reconstruction of the paper's fuzzy sliding-mode baseline (SPEC §6).
//! - [`EsoBackstepping`]: Controller 1 without the NTD, the ablation that isolates it.
//! - [`PidDepth`]: the successive-loop depth autopilot of Fossen's MSS REMUS 100 example (SPEC §13).
//! - [`OpenLoop`]: a schedule of forces or actuator commands, for step responses and manoeuvres.
//! - [`fuzzy_switch`]: the fuzzy switching function Φ(a, b) used by [`FuzzySmc`].

mod backstepping;
mod common;
mod eso_backstepping;
mod eso_ntd;
mod frame;
mod fuzzy;
mod fuzzy_smc;
pub mod hold;
mod interface;
mod nominal_rate;
mod observers;
mod open_loop;
mod pid_depth;
pub mod rejected;
mod telemetry;

pub use crate::state::{ActuatorCommand, Command, Measurement};
pub use backstepping::{Backstepping, BacksteppingLaw, BacksteppingParams};
pub use common::{CommonParams, Gains, StabilityWarning};
pub use eso_backstepping::{
    EsoBackstepping, EsoBacksteppingLaw, EsoBacksteppingParams, EsoBacksteppingSignals,
};
pub use eso_ntd::{EsoNtdBackstepping, EsoNtdLaw, EsoNtdParams, EsoNtdSignals, NtdParams};
pub use frame::{Demand, Law, PathFollower, Sample};
pub use fuzzy::fuzzy_switch;
pub use fuzzy_smc::{FuzzySmc, FuzzySmcLaw, FuzzySmcParams, SmcParams};
pub use interface::{Controller, Signals};
pub use observers::EsoParams;
pub use open_loop::{OpenLoop, OpenLoopLaw, OpenLoopParams, Schedule, ScheduleRow, Schedules};
pub use pid_depth::{PidDepth, PidDepthLaw, PidDepthParams, PidGains};
pub use rejected::Rejected;
pub use telemetry::Telemetry;
