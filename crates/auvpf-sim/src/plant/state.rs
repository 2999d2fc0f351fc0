//! The plant's state and what one step gives: the vehicle's rigid-body state with its
//! actuator states, the true uncertainties, the sea over a sample; shared by the
//! calm-sea and at-sea integrators ([`super::calm`], [`super::sea`]) and the plant.

use crate::ocean::{CurrentSample, WaveKinematics, WaveLoads};
use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::model::{attack_rate, Accel, Dynamics};
use auvpf_core::remus100::Remus100Dynamics;
use auvpf_core::state::State;

/// The propeller and stern-plane states of a vehicle that has them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuators {
    /// Propeller speed n, rad/s.
    pub n: f64,
    /// Stern-plane angle δ, rad.
    pub delta: f64,
}

impl Actuators {
    /// Trajectory column names of the states, in the order of [`Actuators::values`].
    pub const COLUMNS: [&'static str; 2] = ["n", "delta"];
    /// Trajectory column names of the commands.
    pub const COMMAND_COLUMNS: [&'static str; 2] = ["n_cmd", "delta_cmd"];

    /// Values in the order of [`Actuators::COLUMNS`].
    pub fn values(&self) -> [f64; 2] {
        [self.n, self.delta]
    }
}

/// The forces a force-level actuator delivers (first-order lag behind the command).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Surge force the plant feels, N.
    pub f_u: f64,
    /// Pitch torque the plant feels, N·m.
    pub f_q: f64,
}

impl Forces {
    /// Trajectory column names, in the order of [`Forces::values`].
    pub const COLUMNS: [&'static str; 2] = ["F_u_act", "F_q_act"];

    /// Values in the order of [`Forces::COLUMNS`].
    pub fn values(&self) -> [f64; 2] {
        [self.f_u, self.f_q]
    }
}

/// The actuator states a plant integrates besides the vehicle's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ActuatorState {
    /// None: the forces act as commanded.
    #[default]
    None,
    /// Propeller and stern plane (REMUS 100).
    FinPropeller(Actuators),
    /// Force-level actuators lagging the commands (`[actuators]`).
    ForceLags(Forces),
}

/// The plant's full state: the vehicle's, and its actuators' if it has any.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantState {
    /// Position, pitch and body velocities over ground.
    pub vehicle: State,
    /// The actuators' states.
    pub actuators: ActuatorState,
}

impl PlantState {
    /// The vehicle's state with its propeller and stern plane.
    pub fn with_fins(vehicle: State, fins: Actuators) -> Self {
        Self {
            vehicle,
            actuators: ActuatorState::FinPropeller(fins),
        }
    }

    /// Propeller and stern plane, on a vehicle with them.
    #[inline]
    pub fn fins(&self) -> Option<Actuators> {
        match self.actuators {
            ActuatorState::FinPropeller(a) => Some(a),
            _ => None,
        }
    }

    /// The lagged forces, when force-level actuators are on.
    #[inline]
    pub fn forces(&self) -> Option<Forces> {
        match self.actuators {
            ActuatorState::ForceLags(f) => Some(f),
            _ => None,
        }
    }

    /// The names of the variables that are not finite, comma-separated, if any.
    #[inline]
    pub fn non_finite(&self) -> Option<String> {
        // The closed loop asks every sample: keep the usual answer cheap.
        let extra = match self.actuators {
            ActuatorState::None => true,
            ActuatorState::FinPropeller(a) => a.n.is_finite() && a.delta.is_finite(),
            ActuatorState::ForceLags(f) => f.f_u.is_finite() && f.f_q.is_finite(),
        };
        if self.vehicle.is_finite() && extra {
            None
        } else {
            self.name_non_finite()
        }
    }

    #[cold]
    pub(super) fn name_non_finite(&self) -> Option<String> {
        let a = self.fins().unwrap_or_default();
        let f = self.forces().unwrap_or_default();
        let names = State::NAMES
            .iter()
            .chain(&Actuators::COLUMNS)
            .chain(&Forces::COLUMNS);
        let values = self
            .vehicle
            .values()
            .into_iter()
            .chain(a.values())
            .chain(f.values());
        let bad: Vec<&str> = names
            .zip(values)
            .filter(|(_, v)| !v.is_finite())
            .map(|(n, _)| *n)
            .collect();
        Some(bad.join(", "))
    }
}

/// The vehicle's equations of motion.
#[derive(Debug, Clone)]
pub(super) enum Vehicle {
    /// Eq. (2) with the true parameters (nominal × `plant.scale`).
    Paper {
        /// 1/m11, 1/m22, 1/m33 of the true plant, turning wave loads into accelerations.
        inverse_masses: [f64; 3],
        dynamics: Dynamics,
        /// Buoyancy B of the true plant, N (for a floating hull).
        buoyancy: f64,
    },
    /// SPEC §10, with the actuators' dynamics.
    Remus100 {
        dynamics: Remus100Dynamics,
        actuators: FinPropellerParams,
    },
}

/// The lumped uncertainties of Eq. (2) and (5) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrueUncertainty {
    /// d_u, m/s².
    pub d_u: f64,
    /// d_w, m/s².
    pub d_w: f64,
    /// d_q, rad/s².
    pub d_q: f64,
    /// d_v = α̇, rad/s.
    pub d_v: f64,
}

impl TrueUncertainty {
    /// Trajectory column names (SPEC §8), in the order of [`TrueUncertainty::values`].
    pub const COLUMNS: [&'static str; 4] = ["d_u", "d_w", "d_q", "d_v"];

    /// The true accelerations `truth` at state `s` minus the `nominal` model's with the
    /// applied inputs `f` (sin θ given); d_v = α̇ from the true accelerations.
    #[inline]
    pub(super) fn of(
        truth: &Accel,
        nominal: &Dynamics,
        s: &State,
        sin_theta: f64,
        f: (f64, f64),
    ) -> Self {
        let model = nominal.accel_with_sin(&s.body(), sin_theta, f.0, f.1);
        Self {
            d_u: truth.u - model.u,
            d_w: truth.w - model.w,
            d_q: truth.q - model.q,
            d_v: attack_rate(s.u, s.w, truth.u, truth.w),
        }
    }

    /// The true accelerations back from these uncertainties: the `nominal` model's at
    /// state `s` with the applied inputs `f` plus (d_u, d_w, d_q), the inverse of
    /// `TrueUncertainty::of` (to rounding): what an accelerometer senses of the plant's
    /// derivative at t_k (RK4's first stage) without a second evaluation of the plant.
    pub fn accel(&self, nominal: &Dynamics, s: &State, f: (f64, f64)) -> Accel {
        let sin = crate::elementary::sin_cos(s.theta).0;
        let model = nominal.accel_with_sin(&s.body(), sin, f.0, f.1);
        Accel {
            u: model.u + self.d_u,
            w: model.w + self.d_w,
            q: model.q + self.d_q,
        }
    }

    /// Values in the order of [`TrueUncertainty::COLUMNS`].
    pub fn values(&self) -> [f64; 4] {
        [self.d_u, self.d_w, self.d_q, self.d_v]
    }
}

/// The sea during one sample: the current and the wave loads, held over it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SeaSample {
    /// The current, when there is one.
    pub current: Option<CurrentSample>,
    /// The wave loads in earth axes at the mean attitude, when there are waves.
    pub waves: Option<WaveLoads>,
    /// The waves' orbital motion at the hull centre, when it reaches the hydrodynamics
    /// (`ocean.waves.kinematics`).
    pub orbital: Option<WaveKinematics>,
}

impl SeaSample {
    /// Trajectory column names of the current.
    pub const CURRENT_COLUMNS: [&'static str; 2] = ["V_cx", "V_cz"];
    /// Trajectory column names of the wave loads.
    pub const WAVE_COLUMNS: [&'static str; 3] = ["X_wave", "Z_wave", "M_wave"];
    /// Trajectory column names of the orbital velocity (earth axes, m/s).
    pub const ORBITAL_COLUMNS: [&'static str; 2] = ["V_wx", "V_wz"];
}

/// What one [`Plant::step`](super::Plant::step) gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantStep {
    /// The true uncertainties at t_k with the applied inputs.
    pub uncertainty: TrueUncertainty,
    /// The state at t_{k+1}.
    pub next: PlantState,
}
