//! `vehicle.preset = "remus100-6dof"`: the REMUS 100 in six degrees of freedom (Prestero
//! 2001, SPEC §17), with a propeller, stern plane and rudder behind their lags and limits.
//!
//! Its runs go through the 6-DOF plant ([`crate::plant::SixDofPlant`]) and the 3-D
//! controllers ([`crate::three_d`]); the [`VehicleSpec`] it gives the vertical-plane
//! layers is its vertical-plane nominal model (§10's paper form at 1.5 m/s), which the
//! 3-D controllers use for their vertical plane, and it refuses the vertical-plane plant.

use super::VehicleSpec;
use crate::controllers::ControllerConfig;
use crate::disturbance::Disturbance;
use crate::error::ScenarioError;
use crate::ocean::HullGeometry;
use crate::plant::{Plant, SixDofPlant};
use crate::scale::{scale_error, Scale};
use auvpf_core::allocation3d::{FinsAllocation, SixDofActuatorParams};
use auvpf_core::controller::PidGains;
use auvpf_core::controller3d::{HeadingSmcGains, HorizontalParams};
use auvpf_core::horizontal::HorizontalModel;
use auvpf_core::model::VehicleParams;
use auvpf_core::remus100::Remus100;
use auvpf_core::remus100_6dof::Remus100SixDof;
use auvpf_core::saturation::Limits;
use serde::{Deserialize, Serialize};

/// `preset = "remus100-6dof"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Remus100SixDofVehicle {
    /// The controller's vertical-plane nominal model, flattened into `[vehicle]`; by
    /// default the paper form of Prestero's coefficients at 1.5 m/s (SPEC §10, §17).
    #[serde(flatten)]
    pub model: VehicleParams,
    /// A clip on F_u and F_q before the allocation (never binding by default).
    pub limits: Limits,
    /// Propeller, stern-plane and rudder dynamics and limits (`vehicle.actuators.*`, the
    /// rudder's `rudder_T_delta`, `rudder_delta_max`, `rudder_delta_rate_max` default to
    /// the stern plane's).
    pub actuators: SixDofActuatorParams,
    /// Hull length and diameter (`[vehicle.geometry]`; Prestero's 1.33 m × 0.191 m).
    pub geometry: HullGeometry,
}

impl Default for Remus100SixDofVehicle {
    fn default() -> Self {
        let a = SixDofActuatorParams::REMUS100;
        let r = a.rudder();
        Self {
            model: Remus100SixDof::PRESTERO.nominal_vertical(Remus100::NOMINAL_SPEED),
            limits: Limits::DEFAULT,
            // Stated, so that the keys exist in a scenario file.
            actuators: SixDofActuatorParams {
                rudder_t_delta: Some(r.t_delta),
                rudder_delta_max: Some(r.delta_max),
                rudder_delta_rate_max: Some(r.delta_rate_max),
                ..a
            },
            geometry: HullGeometry {
                length: 1.33,
                diameter: 0.191,
            },
        }
    }
}

impl Remus100SixDofVehicle {
    /// The true coefficients: Prestero's × `plant.scale.*`.
    pub fn coefficients(&self, scale: &Scale) -> Result<Remus100SixDof, ScenarioError> {
        scale.apply_checked(&Remus100SixDof::PRESTERO, |c| c.dynamics().map(|_| ()))
    }

    /// The true 6-DOF plant, sampled every `sample_time` s with `substeps` RK4 steps.
    pub fn six_dof_plant(
        &self,
        scale: &Scale,
        sample_time: f64,
        substeps: u32,
    ) -> Result<SixDofPlant, ScenarioError> {
        let dynamics = self.coefficients(scale)?.dynamics().map_err(scale_error)?;
        Ok(SixDofPlant::new(
            dynamics,
            self.actuators,
            sample_time,
            substeps,
        )?)
    }

    /// The controller's allocation (the nominal, Prestero, coefficients).
    pub fn allocation(&self) -> Result<FinsAllocation, ScenarioError> {
        Ok(FinsAllocation::new(
            &Remus100SixDof::PRESTERO,
            &self.actuators,
        )?)
    }

    /// The controller's horizontal-plane nominal model at u_d (SPEC §17).
    pub fn horizontal_model(&self, u_d: f64) -> HorizontalModel {
        HorizontalModel::of(&Remus100SixDof::PRESTERO, u_d)
    }
}

impl VehicleSpec for Remus100SixDofVehicle {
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

    /// Prestero's 6-DOF coefficients: `plant.scale.W`, …, `K_Q`.
    fn scale(&self) -> Scale {
        Scale::ones(&Remus100SixDof::PRESTERO)
    }

    fn true_model(&self, _: &Scale) -> Result<Option<VehicleParams>, ScenarioError> {
        Ok(None)
    }

    /// The vertical-plane plant does not exist for this vehicle.
    fn plant(&self, _: &Scale, _: Disturbance, _: f64, _: u32) -> Result<Plant, ScenarioError> {
        Err(ScenarioError::invalid(
            "vehicle.preset",
            "remus100-6dof runs on the 6-DOF plant (SPEC §17), not the vertical-plane one",
        ))
    }

    /// `remus-tanh`'s gains in both planes (u_d = 1.5 m/s, Δ = 3.2 m, k1 = 1, k4 = 0.5),
    /// the surge observer at 5 rad/s (`EsoNtd3dParams::REMUS100_OMEGA1`: Table 4's 20
    /// pumps the roll through the propeller torque), MSS's `pid-depth` gains and
    /// PythonVehicleSimulator's heading gains; the horizontal gains stated equal to the
    /// vertical plane's defaults.
    fn controller_defaults(&self, c: &mut ControllerConfig) {
        let common = auvpf_core::controller3d::CommonParams3d::remus100();
        c.gains = common.gains;
        c.guidance.delta_min = Remus100::LENGTH;
        c.guidance.delta_max = 4.0 * Remus100::LENGTH;
        c.eso = auvpf_core::controller3d::EsoNtd3dParams::remus100().eso;
        c.pid = PidGains::MSS_REMUS100;
        let g = &c.gains;
        c.horizontal = Some(HorizontalParams {
            k5: Some(g.k1),
            k6: Some(g.k4),
            delta: Some(g.delta),
            eso: auvpf_core::controller3d::HorizontalEsoParams {
                omega_r: Some(c.eso.omega3),
                omega_beta: Some(c.eso.omega4),
                omega_v: Some(c.eso.omega2),
            },
            ntd: auvpf_core::controller3d::HorizontalNtdParams {
                r: Some(c.ntd.r),
                h: Some(c.ntd.h),
            },
        });
        c.heading = Some(HeadingSmcGains::PVS_REMUS100);
    }

    fn pitch_authority(&self, u: f64) -> f64 {
        let u = u.max(0.5);
        let fins = Remus100SixDof::PRESTERO.M_uudelta_s.abs() * u * u * self.actuators.delta_max;
        fins.min(self.limits.f_q)
    }

    fn surge_authority(&self) -> f64 {
        let n_max = self.actuators.n_max;
        (Remus100SixDof::PRESTERO.K_T * n_max * n_max).min(self.limits.f_u)
    }
}
