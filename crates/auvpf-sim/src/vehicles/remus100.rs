//! `vehicle.preset = "remus100"`: the REMUS 100 in the vertical plane (Prestero 2001,
//! SPEC §10), with a propeller and stern planes behind their lags and limits.

use super::VehicleSpec;
use crate::controllers::ControllerConfig;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::ocean::HullGeometry;
use crate::plant::Plant;
use crate::scale::{scale_error, Scale};
use auvpf_core::allocation::{FinPropeller, FinPropellerParams};
use auvpf_core::controller::PidGains;
use auvpf_core::model::VehicleParams;
use auvpf_core::remus100::Remus100;
use auvpf_core::saturation::Limits;
use serde::{Deserialize, Serialize};

/// `preset = "remus100"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Remus100Vehicle {
    /// The controller's nominal model, flattened into `[vehicle]`; by default the paper
    /// form derived from Prestero's coefficients at 1.5 m/s (SPEC §10).
    #[serde(flatten)]
    pub model: VehicleParams,
    /// A clip on the force commands before the allocation (2000 N and 2000 N·m by
    /// default, so it never binds: the propeller and fin limits do).
    pub limits: Limits,
    /// Propeller and stern-plane dynamics and limits.
    pub actuators: FinPropellerParams,
    /// Hull length and diameter (`[vehicle.geometry]`; 1.6 m × 0.19 m).
    pub geometry: HullGeometry,
}

impl Default for Remus100Vehicle {
    fn default() -> Self {
        Self {
            model: Remus100::PRESTERO.nominal_model(Remus100::NOMINAL_SPEED),
            limits: Limits::DEFAULT,
            actuators: FinPropellerParams::REMUS100,
            geometry: HullGeometry::remus100(),
        }
    }
}

impl VehicleSpec for Remus100Vehicle {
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
    fn actuators(&self) -> Option<&FinPropellerParams> {
        Some(&self.actuators)
    }

    /// Prestero's coefficients: `plant.scale.W`, `B`, `I_yy`, `z_g`, `X_udot`, …, `K_T`.
    fn scale(&self) -> Scale {
        Scale::ones(&Remus100::PRESTERO)
    }

    /// Prestero's model is not the paper's form (its mass matrix is coupled).
    fn true_model(&self, _: &Scale) -> Result<Option<VehicleParams>, ScenarioError> {
        Ok(None)
    }

    fn plant(
        &self,
        scale: &Scale,
        disturbance: Disturbance,
        sample_time: f64,
        substeps: u32,
    ) -> Result<Plant, ScenarioError> {
        let coefficients = scale.apply_checked(&Remus100::PRESTERO, |_| Ok(()))?;
        let dynamics = coefficients.dynamics().map_err(scale_error)?;
        Ok(Plant::remus100(
            dynamics,
            self.actuators,
            disturbance,
            sample_time,
            substeps,
        ))
    }

    /// The nominal (Prestero) thrust and fin coefficients and the actuator limits.
    fn allocation(&self) -> Result<Option<FinPropeller>, ScenarioError> {
        Ok(Some(FinPropeller::new(
            &Remus100::PRESTERO,
            &self.actuators,
        )?))
    }

    /// u_d = 1.5 m/s, Δ = 2 hull lengths (1–4 for the error-dependent look-ahead), and
    /// MSS's published `pid-depth` gains.
    fn controller_defaults(&self, c: &mut ControllerConfig) {
        c.gains.u_d = Remus100::NOMINAL_SPEED;
        c.gains.delta = 2.0 * Remus100::LENGTH;
        c.guidance.delta_min = Remus100::LENGTH;
        c.guidance.delta_max = 4.0 * Remus100::LENGTH;
        c.pid = PidGains::MSS_REMUS100;
    }

    /// At most the fins' torque at `u` (at least 0.5 m/s), |M_uuδ| u² δ_max, and the limit.
    fn pitch_authority(&self, u: f64) -> f64 {
        let u = u.max(0.5);
        let fins = Remus100::PRESTERO.M_uudelta.abs() * u * u * self.actuators.delta_max;
        fins.min(self.limits.f_q)
    }

    fn surge_authority(&self) -> f64 {
        let n_max = self.actuators.n_max;
        (Remus100::PRESTERO.K_T * n_max * n_max).min(self.limits.f_u)
    }
}
