//! # auvpf-sim
//!
//! Simulation layer of auvpf: the true plant (RK4, zero-order hold), the paper's
//! disturbances, scenario files, the closed-loop run, recording and metrics.
//!
//! ```
//! use auvpf_sim::{builtin, recorder::MemorySink, run, Scenario};
//!
//! let source = builtin::resolve("uncertain").unwrap();
//! let (scenario, _warnings) = Scenario::load(&source, &["duration=2".into()]).unwrap();
//! let mut sink = MemorySink::default();
//! let out = run::simulate(&scenario, 100, &mut sink).unwrap();
//! assert_eq!(out.samples, 2001);
//! assert_eq!(sink.len(), 21); // t = 0, 0.1, …, 2.0
//! ```

pub mod actuators;
pub mod admissible;
pub mod batch;
pub mod build;
pub mod builtin;
pub mod controllers;
pub mod disturbance;
pub mod elementary;
pub mod error;
pub mod external;
pub mod external3d;
pub mod faults;
pub mod gauss_markov;
pub mod groups;
pub mod keys;
pub mod load;
pub mod metrics;
pub mod named;
pub mod navigation;
pub mod navigation3d;
pub mod ocean;
pub mod paths;
pub mod plant;
pub mod recorder;
pub mod rk4;
pub mod rng;
pub mod run;
pub mod scale;
pub mod scenario;
pub mod sensors;
pub mod three_d;
pub mod vehicles;

pub use error::ScenarioError;
pub use scenario::Scenario;
