//! The registry: every kind a scenario can choose (controllers today; paths, vehicles,
//! guidance laws and sensor models as they join), each declared once beside its
//! implementation and listed once here. Front ends (the scenario file, `--set`, Python,
//! the C ABI) build every kind through it, never through a copy.

pub mod controllers;
pub mod groups;
pub mod paths;
pub mod vehicles;
