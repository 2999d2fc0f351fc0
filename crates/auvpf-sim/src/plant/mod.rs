//! The true plant, integrated with classic RK4 under a zero-order hold on the inputs
//! (SPEC §5): the paper's vehicle, Eq. (1)–(2) with the true parameters, or the
//! REMUS 100 of SPEC §10 with its propeller and stern-plane states; plus the paper's
//! disturbances and, at sea (SPEC §11, §14), a current, waves (their loads and, with
//! `ocean.waves.kinematics`, their orbital motion), force-level actuators and a floating
//! hull's buoyancy.
//!
//! The closed loop needs one call per sample, [`Plant::step`]: it draws the sample's
//! noise, current and wave loads (all held over the sample), evaluates the true
//! uncertainties at t_k (SPEC §8) and integrates to t_{k+1}, reusing the rates at t_k
//! as RK4's first stage. In a calm sea it is exactly the paper's plant.

mod calm;
mod sea;
mod six_dof;
mod state;

pub use six_dof::{
    SixDofFailure, SixDofOcean, SixDofPlant, SixDofPlantState, SixDofSea, SixDofStep, PITCH_LIMIT,
};
use state::Vehicle;
pub use state::{
    ActuatorState, Actuators, Forces, PlantState, PlantStep, SeaSample, TrueUncertainty,
};

use crate::actuators::Actuators as ForceLags;
use crate::disturbance::{Disturbance, ForKind, Kind, SampleNoise};
use crate::ocean::{Current, HullGeometry, SurfaceMode, WaveField};
use crate::rk4::StepSize;
use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::controller::Command;
use auvpf_core::model::{Dynamics, VehicleParams};
use auvpf_core::remus100::Remus100Dynamics;
pub use auvpf_core::state::State;

/// The current and the waves (each absent when off), and the free surface.
#[derive(Debug, Clone, Default)]
pub struct Sea {
    /// The current.
    pub current: Option<Current>,
    /// The waves.
    pub waves: Option<WaveField>,
    /// What the hull does at the surface (`ocean.surface`); the plant acts on `float`.
    pub surface: SurfaceMode,
    /// The hull (for the paper vehicle's added mass and a floating hull's emerged volume).
    pub hull: HullGeometry,
}

/// True vehicle plus disturbance and sea, with its integrator.
#[derive(Debug, Clone)]
pub struct Plant {
    vehicle: Vehicle,
    /// External disturbance (and its noise generator).
    disturbance: Disturbance,
    sea: Sea,
    /// The current and wave loads of the last sample (none in a calm sea).
    last_sea: SeaSample,
    /// Force-level actuators (paper vehicle), when they are on.
    lags: Option<ForceLags>,
    /// No current, no waves, no force lags, no floating: the paper's plant exactly.
    calm: bool,
    /// A `current_step` fault's earth-frame (ΔV_x, ΔV_z), m/s, added to the current while
    /// it is on (SPEC §16); None leaves the current untouched.
    current_step: Option<(f64, f64)>,
    /// The true vehicle's added-mass matrix M_A (u, w, q), for the waves' diffraction
    /// force; zero until [`Plant::at_sea`].
    added_mass: [[f64; 3]; 3],
    /// The hull's semi-axes (m) when it floats at the surface (`ocean.surface = "float"`).
    float: Option<(f64, f64)>,
    /// Sample period T, s.
    sample_time: f64,
    /// RK4 steps per sample period (≥ 1).
    substeps: u32,
    /// One RK4 step's size T / `substeps` and its fractions, worked out once (the calm
    /// sea's steps: see [`StepSize`]).
    step_size: StepSize,
}

impl Plant {
    /// The paper's vehicle with the true parameters `params` under `disturbance`,
    /// sampled every `sample_time` s and integrated with `substeps` RK4 steps per sample.
    pub fn new(
        params: VehicleParams,
        disturbance: Disturbance,
        sample_time: f64,
        substeps: u32,
    ) -> Self {
        Self {
            vehicle: Vehicle::Paper {
                inverse_masses: [1.0 / params.m11, 1.0 / params.m22, 1.0 / params.m33],
                dynamics: params.dynamics(),
                buoyancy: params.b,
            },
            disturbance,
            sea: Sea::default(),
            last_sea: SeaSample::default(),
            lags: None,
            calm: true,
            current_step: None,
            added_mass: [[0.0; 3]; 3],
            float: None,
            sample_time,
            substeps: substeps.max(1),
            step_size: StepSize::new(sample_time / f64::from(substeps.max(1))),
        }
    }

    /// The REMUS 100 with the true coefficients of `dynamics` and `actuators`, under
    /// `disturbance` (its accelerations are added to M⁻¹τ).
    pub fn remus100(
        dynamics: Remus100Dynamics,
        actuators: FinPropellerParams,
        disturbance: Disturbance,
        sample_time: f64,
        substeps: u32,
    ) -> Self {
        Self {
            vehicle: Vehicle::Remus100 {
                dynamics,
                actuators,
            },
            disturbance,
            sea: Sea::default(),
            last_sea: SeaSample::default(),
            lags: None,
            calm: true,
            current_step: None,
            added_mass: [[0.0; 3]; 3],
            float: None,
            sample_time,
            substeps: substeps.max(1),
            step_size: StepSize::new(sample_time / f64::from(substeps.max(1))),
        }
    }

    /// The same plant at sea: with `sea`'s current and waves, and (paper vehicle only)
    /// force-level actuators `lags`. Parts that are off (`is_off`, `is_calm`) are left out.
    /// The waves' diffraction force uses the true vehicle's added mass: REMUS 100's
    /// Prestero coefficients (−X_u̇, −Z_ẇ, −Z_q̇, −M_ẇ, −M_q̇), the paper vehicle's hull
    /// spheroid by Lamb (its Table 2 gives no added mass apart from the rigid body).
    pub fn at_sea(mut self, sea: Sea, lags: Option<ForceLags>) -> Self {
        self.added_mass = match &self.vehicle {
            Vehicle::Remus100 { dynamics, .. } => {
                let c = dynamics.coefficients();
                [
                    [-c.X_udot, 0.0, 0.0],
                    [0.0, -c.Z_wdot, -c.Z_qdot],
                    [0.0, -c.M_wdot, -c.M_qdot],
                ]
            }
            Vehicle::Paper { .. } => {
                let a = sea.hull.added_mass();
                [
                    [a.surge, 0.0, 0.0],
                    [0.0, a.heave, 0.0],
                    [0.0, 0.0, a.pitch],
                ]
            }
        };
        self.float = (sea.surface == SurfaceMode::Float).then(|| sea.hull.semi_axes());
        self.sea = Sea {
            current: sea.current.filter(|c| !c.is_off()),
            waves: sea.waves.filter(|w| !w.is_calm()),
            ..sea
        };
        self.lags = lags.filter(|l| !l.is_off());
        self.calm = self.sea.current.is_none()
            && self.sea.waves.is_none()
            && self.lags.is_none()
            && self.float.is_none();
        self
    }

    /// Adds (ΔV_x, ΔV_z) m/s to the current from the next step on (None: no more), for a
    /// `current_step` fault; a plant without a current ignores it (the fault's check
    /// refuses such a scenario).
    pub fn step_current(&mut self, step: Option<(f64, f64)>) {
        self.current_step = step;
    }

    /// The waves' dynamic pressure head at the hull centre at sample `k` for the state `s`
    /// (m; 0 without waves): what a pressure depth cell adds to z. Evaluates the sample's
    /// waves, which [`Plant::step`] then reuses.
    #[inline]
    pub fn pressure_head(&mut self, k: u64, s: &State) -> f64 {
        self.sea.waves.as_mut().map_or(0.0, |w| {
            w.sample_vertical_plane(k, s.x, s.z)
                .kinematics
                .pressure_head
        })
    }

    /// Whether the plant has propeller and stern-plane states.
    pub fn has_actuators(&self) -> bool {
        matches!(self.vehicle, Vehicle::Remus100 { .. })
    }

    /// Whether force-level actuators lag the commands.
    pub fn has_force_lags(&self) -> bool {
        self.lags.is_some()
    }

    /// The current and wave loads of the last [`Plant::step`] (none in a calm sea).
    pub fn sea_sample(&self) -> &SeaSample {
        &self.last_sea
    }

    /// Which parts of the sea are on: (current, waves).
    pub fn sea_parts(&self) -> (bool, bool) {
        (self.sea.current.is_some(), self.sea.waves.is_some())
    }

    /// Whether the waves' orbital motion reaches the hydrodynamics.
    pub fn has_orbital_motion(&self) -> bool {
        self.sea
            .waves
            .as_ref()
            .is_some_and(WaveField::kinematics_on)
    }

    /// One sample from (t_k = k·T, `s`) with the `applied` inputs held: the true
    /// uncertainties at t_k against the controller's `nominal` model, and the state at
    /// t_k + T. Draws this sample's noise, current and wave loads once (SPEC §5, §11).
    /// On a vehicle with actuators the plant follows `applied.actuators` (held), and the
    /// uncertainties are taken against the forces `applied` says they produce.
    /// Inlined always (one call a sample): measured 1–2 % less CPU time per run (issue 31).
    #[inline(always)]
    pub fn step(
        &mut self,
        k: u64,
        s: &PlantState,
        applied: &Command,
        nominal: &Dynamics,
    ) -> PlantStep {
        let t = k as f64 * self.sample_time;
        let noise = self.disturbance.draw_noise();
        if self.calm {
            // One match on the disturbance's kind for the whole sample: the step is
            // compiled once per kind (`disturbance::Kind`).
            return self.disturbance.with_kind(CalmStep {
                vehicle: &self.vehicle,
                noise: &noise,
                step_size: &self.step_size,
                substeps: self.substeps,
                t,
                s,
                applied,
                nominal,
            });
        }
        let v = &s.vehicle;
        let (waves, orbital) = match self.sea.waves.as_mut() {
            Some(w) if w.kinematics_on() => {
                let sample = w.sample_vertical_plane(k, v.x, v.z);
                (Some(sample.loads), Some(sample.kinematics))
            }
            Some(w) => (Some(w.loads(k, v.x, v.z)), None),
            None => (None, None),
        };
        self.last_sea = SeaSample {
            current: self.sea.current.as_mut().map(|c| {
                let mut sample = c.sample_at(v.z);
                if let Some((dx, dz)) = self.current_step {
                    sample.vx += dx;
                    sample.vz += dz;
                }
                sample
            }),
            waves,
            orbital,
        };
        let buoyancy = match &self.vehicle {
            Vehicle::Paper { buoyancy, .. } => *buoyancy,
            Vehicle::Remus100 { dynamics, .. } => dynamics.coefficients().B,
        };
        sea::AtSea {
            vehicle: &self.vehicle,
            disturbance: &self.disturbance,
            noise: &noise,
            sea: &self.last_sea,
            lags: self.lags.as_ref(),
            command: applied,
            added_mass: &self.added_mass,
            float: self.float.map(|axes| (axes, buoyancy)),
        }
        .step(t, s, nominal, self.sample_time, self.substeps)
    }
}

/// One calm-sea sample of [`Plant::step`], run with the disturbance's kind.
struct CalmStep<'a> {
    vehicle: &'a Vehicle,
    noise: &'a SampleNoise,
    step_size: &'a StepSize,
    substeps: u32,
    t: f64,
    s: &'a PlantState,
    applied: &'a Command,
    nominal: &'a Dynamics,
}

impl ForKind for CalmStep<'_> {
    type Out = PlantStep;

    #[inline(always)]
    fn run<K: Kind>(self, disturbance: K) -> PlantStep {
        let f = (self.applied.f_u, self.applied.f_q);
        match self.vehicle {
            Vehicle::Paper { dynamics, .. } => calm::Paper {
                dynamics,
                disturbance,
                noise: self.noise,
                step_size: self.step_size,
                substeps: self.substeps,
            }
            .step(self.t, self.s, f, self.nominal),
            Vehicle::Remus100 {
                dynamics,
                actuators,
            } => {
                let command = self.applied.actuators.unwrap_or_default();
                calm::Remus {
                    dynamics,
                    actuators,
                    command: (command.n, command.delta),
                    disturbance,
                    noise: self.noise,
                }
                .step(
                    self.t,
                    self.s,
                    f,
                    self.nominal,
                    self.step_size,
                    self.substeps,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(vehicle: State) -> PlantState {
        PlantState {
            vehicle,
            ..PlantState::default()
        }
    }

    fn moving() -> State {
        State {
            x: 0.0,
            z: 10.0,
            theta: 0.1,
            u: 1.5,
            w: 0.2,
            q: 0.05,
        }
    }

    #[test]
    fn substeps_converge_to_the_same_trajectory() {
        let params = VehicleParams::table2();
        let nominal = params.dynamics();
        let applied = Command::forces(500.0, -300.0);
        let mut one = Plant::new(params, Disturbance::Case1, 0.01, 1);
        let mut eight = Plant::new(params, Disturbance::Case1, 0.01, 8);
        let a = one
            .step(0, &paper(moving()), &applied, &nominal)
            .next
            .vehicle;
        let b = eight
            .step(0, &paper(moving()), &applied, &nominal)
            .next
            .vehicle;
        for (x, y) in a.values().iter().zip(b.values()) {
            assert!((x - y).abs() < 1e-10, "{x} vs {y}");
        }
        assert_ne!(a, moving(), "the state did not move");
    }

    #[test]
    fn uncertainty_of_exact_model_is_zero() {
        let p = VehicleParams::table2();
        let mut plant = Plant::new(p, Disturbance::None, 0.001, 1);
        let applied = Command::forces(100.0, 50.0);
        let s = moving();
        let d = plant
            .step(0, &paper(s), &applied, &p.dynamics())
            .uncertainty;
        assert_eq!((d.d_u, d.d_w, d.d_q), (0.0, 0.0, 0.0));
        // d_v is α̇ of the (exact) model, not zero.
        let a = p.dynamics().accel(&s.body(), 100.0, 50.0);
        assert!((d.d_v - (1.5 * a.w - 0.2 * a.u) / (1.5f64 * 1.5 + 0.04)).abs() < 1e-15);
    }

    #[test]
    fn uncertainty_is_the_disturbance_against_the_true_model() {
        // Case 1 before 75 s adds 0.03 sin(0.1 t − 0.1) to u̇; with nominal = true
        // parameters that is exactly d_u.
        let p = VehicleParams::table2();
        let mut plant = Plant::new(p, Disturbance::Case1, 0.001, 1);
        let d = plant
            .step(10_000, &paper(moving()), &Command::default(), &p.dynamics())
            .uncertainty;
        assert!((d.d_u - 0.03 * 0.9f64.sin()).abs() < 1e-15, "{}", d.d_u);
    }
}
