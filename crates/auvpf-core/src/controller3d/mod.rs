//! Path-following controllers in 3-D (SPEC §17), for the 6-DOF REMUS 100: one sampling
//! frame, [`PathFollower3d`], around a [`Law3d`], as the vertical-plane controllers are
//! built around their [`crate::controller::Law`].
//!
//! - [`EsoNtd3d`]: Controller 1 in both planes (the paper's method, decoupled).
//! - [`PidDepthHeading`]: §13's depth loop plus the heading loop of PythonVehicleSimulator's
//!   REMUS 100 `depthHeadingAutopilot`, its course from LOS as MSS `SIMremus100.m`.
//!
//! Each is sampled every T: `step(&Measurement3d) -> Command3d` (the 12-state
//! measurement; the commanded propeller speed and fin angles and the forces they give),
//! then read-only telemetry: the frame's [`FrameSignals`] and the law's own, each declared
//! once with its names and units ([`crate::signal`]).

mod common;
mod eso_ntd;
mod frame;
mod hold;
mod interface;
mod pid_depth_heading;

pub use common::{CommonParams3d, HorizontalEsoParams, HorizontalNtdParams, HorizontalParams};
pub use interface::{Controller3d, FrameSignals};

pub use eso_ntd::{EsoNtd3d, EsoNtd3dLaw, EsoNtd3dParams, EsoNtd3dSignals};
pub use frame::{Demand3d, Law3d, Nominal3d, PathFollower3d, Sample3d};
pub use hold::DepthHeadingHold;
pub use pid_depth_heading::{
    HeadingSmcGains, PidDepthHeading, PidDepthHeadingLaw, PidDepthHeadingParams,
    PidDepthHeadingSignals,
};

pub use crate::state3d::{Command3d, Fins, Measurement3d};
