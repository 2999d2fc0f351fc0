//! The sea water's constants, shared by the loads, the kinematics and the surface.

/// Sea-water density ρ used by the wave loads, kg/m³ (the standard value of DNV-RP-C205).
pub const SEA_WATER_DENSITY: f64 = 1025.0;

/// Acceleration of gravity g, m/s² (the value of SPEC §10).
pub const GRAVITY: f64 = 9.81;
