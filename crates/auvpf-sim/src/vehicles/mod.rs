//! The vehicles a scenario can name (`vehicle.preset`): each one file with its spec (the
//! `[vehicle]` keys: the controller's nominal model, limits, hull, actuators) and what
//! it gives the rest of the simulation through [`VehicleSpec`]: the true plant, the
//! controller's allocation, its defaults for `[controller]`. The list of presets is
//! [`registry`].

pub mod paper;
pub mod registry;
pub mod remus100;
pub mod remus100_6dof;

use crate::controllers::ControllerConfig;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::ocean::HullGeometry;
use crate::plant::Plant;
use crate::scale::Scale;
use auvpf_core::allocation::{FinPropeller, FinPropellerParams};
use auvpf_core::model::VehicleParams;
use auvpf_core::saturation::Limits;

/// What a vehicle preset is to the simulation.
pub trait VehicleSpec {
    /// The controller's nominal model (the paper's form of Eq. 2).
    fn model(&self) -> &VehicleParams;
    /// The controller's nominal model, to change it.
    fn model_mut(&mut self) -> &mut VehicleParams;
    /// The force limits applied to every command.
    fn limits(&self) -> &Limits;
    /// The force limits, to change them.
    fn limits_mut(&mut self) -> &mut Limits;
    /// The hull's length and diameter (wave loads, the free surface).
    fn geometry(&self) -> &HullGeometry;
    /// The propeller and stern planes, on a vehicle that has them.
    fn actuators(&self) -> Option<&FinPropellerParams> {
        None
    }
    /// Multiplier 1 for every coefficient of the true plant: the `plant.scale.*` keys.
    fn scale(&self) -> Scale;
    /// The true plant's coefficients in the paper's form (Eq. 2), when the true plant
    /// has that form: Eq. 35's forces are defined by them.
    fn true_model(&self, scale: &Scale) -> Result<Option<VehicleParams>, ScenarioError>;
    /// The true plant with `disturbance`, sampled every `sample_time` s with `substeps`
    /// RK4 steps per sample.
    fn plant(
        &self,
        scale: &Scale,
        disturbance: Disturbance,
        sample_time: f64,
        substeps: u32,
    ) -> Result<Plant, ScenarioError>;
    /// The controller's force → actuator allocation (None for a force-actuated vehicle).
    fn allocation(&self) -> Result<Option<FinPropeller>, ScenarioError> {
        Ok(None)
    }
    /// What this vehicle changes in `[controller]`'s defaults (speed, look-ahead, gains).
    fn controller_defaults(&self, _: &mut ControllerConfig) {}
    /// The most pitch torque the controller can command at surge speed `u`, N·m: the
    /// limit `vehicle.limits.F_q`, or less where the actuators give less.
    fn pitch_authority(&self, u: f64) -> f64;
    /// The most surge force the controller can command, N: the limit
    /// `vehicle.limits.F_u`, or less where the propeller gives less (K_T n_max², SPEC §10).
    fn surge_authority(&self) -> f64 {
        self.limits().f_u
    }
}
