//! # auvpf-fmi
//!
//! The scenario's controller, and its true plant, as FMI 2.0 Co-Simulation FMUs
//! (`auvpf_controller.fmu`, `auvpf_plant.fmu`), for the co-simulation tools of the marine
//! world (FMPy, the Open Simulation Platform's libcosim, OpenModelica, Simulink). One
//! shared library serves both: `fmi2Instantiate` reads `resources/auvpf-fmu.toml` (the
//! role) and `resources/scenario.toml` (a resolved scenario, every default written out),
//! checks the GUID they make against `fmuGUID`, and builds through the simulator's
//! registry (`auvpf_sim::build`) exactly what `auvpf run` builds.
//!
//! - [`model`]: the variables of an FMU, from the controller's declared signals and the
//!   scenario's controller keys (no list of its own).
//! - [`xml`]: `modelDescription.xml` from those variables.
//! - [`instance`]: the FMI state machine, stepping and error behaviour, in safe Rust.
//! - [`reference`](mod@reference): the same loop in process, with a controller key retuned mid-run
//!   (`build::retune`), the bit-for-bit reference of an importer's retuned run.
//! - `abi`: the `fmi2…` C functions; no panic crosses them (`catch_unwind` → `fmi2Fatal`).
//! - The `auvpf-fmu` binary writes an FMU's description and resources;
//!   `scripts/build-fmu.sh` builds the library and zips the FMU.
//!
//! Errors follow FMI: a bad parameter, a non-finite input, a step that does not fit the
//! sample time, or a diverging model returns `fmi2Error` and logs, through the
//! importer's logger, a message naming the variable or key (`controller.eso.omega1 must
//! be > 0 (got -1)`, `input w must be finite, got NaN`).
// The crate exists to cross the C boundary: `#[no_mangle]` and raw pointers are its
// job. Every unsafe block states why it is sound; unsafe functions document their
// contract under `# Safety`.
#![allow(unsafe_code)]
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]
#![deny(missing_docs, clippy::missing_safety_doc)]

#[allow(non_snake_case)]
mod abi;
pub mod instance;
pub mod model;
pub mod reference;
pub mod xml;

pub use abi::*;
