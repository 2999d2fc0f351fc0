//! `vehicle.preset = "paper"`: the paper's force-actuated vehicle (Table 2, SPEC §2).

use super::VehicleSpec;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::ocean::HullGeometry;
use crate::plant::Plant;
use crate::scale::Scale;
use auvpf_core::model::VehicleParams;
use auvpf_core::saturation::Limits;
use serde::{Deserialize, Serialize};

/// `preset = "paper"`: forces act directly, within the limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PaperVehicle {
    /// The nominal model, flattened into `[vehicle]` (Table 2).
    #[serde(flatten)]
    pub model: VehicleParams,
    /// Force limits.
    pub limits: Limits,
    /// Hull length and diameter (`[vehicle.geometry]`; 5.56 m × 0.604 m).
    pub geometry: HullGeometry,
}

impl VehicleSpec for PaperVehicle {
    fn model(&self) -> &VehicleParams {
        &self.model
    }
    fn model_mut(&mut self) -> &mut VehicleParams {
        &mut self.model
    }
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn limits_mut(&mut self) -> &mut Limits {
        &mut self.limits
    }
    fn geometry(&self) -> &HullGeometry {
        &self.geometry
    }

    /// The true plant is the nominal model with multipliers: `plant.scale.m11` … `L`.
    fn scale(&self) -> Scale {
        Scale::ones(&self.model)
    }

    fn true_model(&self, scale: &Scale) -> Result<Option<VehicleParams>, ScenarioError> {
        scale
            .apply_checked(&self.model, VehicleParams::validate)
            .map(Some)
    }

    fn plant(
        &self,
        scale: &Scale,
        disturbance: Disturbance,
        sample_time: f64,
        substeps: u32,
    ) -> Result<Plant, ScenarioError> {
        let truth = scale.apply_checked(&self.model, VehicleParams::validate)?;
        Ok(Plant::new(truth, disturbance, sample_time, substeps))
    }

    fn pitch_authority(&self, _: f64) -> f64 {
        self.limits.f_q
    }
}
