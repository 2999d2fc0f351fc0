//! The 6-DOF REMUS 100 of SPEC §17 as a plant: the vehicle's twelve states and its
//! propeller, stern plane and rudder, y = (x, y, z, φ, θ, ψ, u, v, w, p, q, r, n, δ_s, δ_r),
//! ẏ = (J(η)ν, M⁻¹τ, ṅ, δ̇_s, δ̇_r), integrated with classic RK4 (one or more steps per
//! sample) with the actuator commands held over the sample (zero-order hold, SPEC §5).
//!
//! The zyx Euler angles are singular at θ = ±90°: a step that starts or ends with
//! |θ| > 80° is refused as a failure naming θ (SPEC §17), as is any non-finite state.
//!
//! Usable on its own, one [`SixDofPlant::step`] per sample:
//! ```
//! use auvpf_core::remus100_6dof::Remus100SixDof;
//! use auvpf_core::state3d::{Fins, State3d};
//! use auvpf_sim::plant::{SixDofPlant, SixDofPlantState};
//!
//! let dynamics = Remus100SixDof::PRESTERO.dynamics().unwrap();
//! let trim = dynamics.level_trim(1.5).unwrap();
//! let plant = SixDofPlant::new(dynamics, Default::default(), 0.001, 1).unwrap();
//! let mut s = SixDofPlantState::at_trim(&trim, 10.0);
//! for k in 0..1000 {
//!     s = plant.step(k, &s, &trim.fins).unwrap().next;
//! }
//! assert!((s.vehicle.x - 1.5 * trim.theta.cos()).abs() < 0.01); // flew 1.5 m in 1 s
//! ```

use crate::rk4;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::euler::{kinematics, EulerTrig};
use auvpf_core::remus100_6dof::{Remus100SixDofDynamics, Trim};
use auvpf_core::state3d::{Fins, State3d};
use auvpf_core::ParamError;

/// The largest |θ| a 6-DOF run may reach, rad (80°, SPEC §17).
pub const PITCH_LIMIT: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// The plant's full state: the vehicle's and its actuators'.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SixDofPlantState {
    /// Position, attitude and body velocities over ground.
    pub vehicle: State3d,
    /// Propeller speed and fin angles.
    pub fins: Fins,
}

impl SixDofPlantState {
    /// The trim `trim` at depth `z` (m), heading +x from the origin.
    pub fn at_trim(trim: &Trim, z: f64) -> Self {
        Self {
            vehicle: State3d {
                z,
                phi: trim.phi,
                theta: trim.theta,
                u: trim.u,
                v: trim.v,
                w: trim.w,
                ..State3d::default()
            },
            fins: trim.fins,
        }
    }

    fn to_array(self) -> [f64; 15] {
        let v = self.vehicle.values();
        let a = self.fins.values();
        core::array::from_fn(|i| if i < 12 { v[i] } else { a[i - 12] })
    }

    fn from_array(y: &[f64; 15]) -> Self {
        Self {
            vehicle: State3d::from_values(core::array::from_fn(|i| y[i])),
            fins: Fins {
                n: y[12],
                delta_s: y[13],
                delta_r: y[14],
            },
        }
    }
}

/// Why a step was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SixDofFailure {
    /// |θ| beyond [`PITCH_LIMIT`], where the Euler angles become singular.
    #[error(
        "theta = {theta_deg:.2}° at t = {t} s: |theta| > 80°, where the zyx Euler angles \
         of the 6-DOF model become singular (at ±90°)"
    )]
    PitchLimit {
        /// Time of the offending state, s.
        t: f64,
        /// θ there, degrees.
        theta_deg: f64,
    },
    /// A state variable became NaN or infinite.
    #[error("the plant diverged at t = {t} s: {variables} not finite")]
    NonFinite {
        /// Time of the offending state, s.
        t: f64,
        /// The variables, comma-separated.
        variables: String,
    },
}

/// What one [`SixDofPlant::step`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SixDofStep {
    /// The body accelerations ν̇ at t_k (m/s², rad/s², in the order u v w p q r), RK4's
    /// first stage: the truth against which a controller's nominal model is judged.
    pub accel: [f64; 6],
    /// The state at t_{k+1}.
    pub next: SixDofPlantState,
}

/// The 6-DOF REMUS 100 with its actuators and integrator.
#[derive(Debug, Clone)]
pub struct SixDofPlant {
    dynamics: Remus100SixDofDynamics,
    actuators: SixDofActuatorParams,
    /// Sample period T, s.
    sample_time: f64,
    /// RK4 steps per sample (≥ 1).
    substeps: u32,
}

impl SixDofPlant {
    /// The vehicle of `dynamics` with `actuators`, sampled every `sample_time` s and
    /// integrated with `substeps` RK4 steps per sample; refuses bad actuator parameters
    /// and a non-positive sample time by key.
    pub fn new(
        dynamics: Remus100SixDofDynamics,
        actuators: SixDofActuatorParams,
        sample_time: f64,
        substeps: u32,
    ) -> Result<Self, ParamError> {
        actuators.validate()?;
        if !(sample_time.is_finite() && sample_time > 0.0) {
            return Err(ParamError::new(
                "sample_time",
                sample_time,
                auvpf_core::Violation::NotPositive,
            ));
        }
        Ok(Self {
            dynamics,
            actuators,
            sample_time,
            substeps: substeps.max(1),
        })
    }

    /// The vehicle's model.
    pub fn dynamics(&self) -> &Remus100SixDofDynamics {
        &self.dynamics
    }

    /// The actuators.
    pub fn actuators(&self) -> &SixDofActuatorParams {
        &self.actuators
    }

    /// ẏ at `y` with the actuator commands `cmd` held, in an irrotational current of
    /// earth-frame velocity `v_c` (m/s, held over the sample; Fossen 2021, Property 8.1,
    /// as MSS `remus100.m`): the hydrodynamics see ν_r = ν − (Rᵀv_c, 0), the state keeps ν
    /// over ground, ν̇ = ν̇_r + (−ω × Rᵀv_c, 0).
    #[inline]
    fn derivative(&self, y: &[f64; 15], cmd: &Fins, v_c: Option<&[f64; 3]>) -> [f64; 15] {
        let trig = EulerTrig::new(y[3], y[4], y[5]);
        let nu: [f64; 6] = core::array::from_fn(|i| y[6 + i]);
        let fins = Fins {
            n: y[12],
            delta_s: y[13],
            delta_r: y[14],
        };
        let eta_dot = kinematics(&trig, &nu);
        let nu_dot = match v_c {
            None => self.dynamics.accel(&nu, &trig, &fins),
            Some(v_c) => {
                let c = trig.to_body(*v_c);
                let nu_r: [f64; 6] =
                    core::array::from_fn(|i| if i < 3 { nu[i] - c[i] } else { nu[i] });
                let a = self.dynamics.accel(&nu_r, &trig, &fins);
                let (p, q, r) = (nu[3], nu[4], nu[5]);
                // −ω × c
                let dc = [
                    r * c[1] - q * c[2],
                    p * c[2] - r * c[0],
                    q * c[0] - p * c[1],
                ];
                core::array::from_fn(|i| if i < 3 { a[i] + dc[i] } else { a[i] })
            }
        };
        let a_dot = self.actuators.rates(&fins, cmd);
        core::array::from_fn(|i| match i {
            0..6 => eta_dot[i],
            6..12 => nu_dot[i - 6],
            _ => a_dot[i - 12],
        })
    }

    /// One sample from (t_k = k·T, `s`) with the actuator commands `cmd` held: the
    /// accelerations at t_k and the state at t_{k+1}; refuses a state beyond the pitch
    /// limit or not finite, naming it.
    #[inline]
    pub fn step(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
    ) -> Result<SixDofStep, SixDofFailure> {
        self.step_in(k, s, cmd, None)
    }

    /// [`SixDofPlant::step`] in a current of earth-frame velocity `v_c` (m/s: x, y, z),
    /// held over the sample; `None` is calm water (bit for bit `step`).
    #[inline]
    pub fn step_in(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
        v_c: Option<&[f64; 3]>,
    ) -> Result<SixDofStep, SixDofFailure> {
        let t = k as f64 * self.sample_time;
        check(t, s)?;
        let y0 = s.to_array();
        let rhs = |_: &(), y: &[f64; 15]| self.derivative(y, cmd, v_c);
        let k1 = rhs(&(), &y0);
        let h = self.sample_time / f64::from(self.substeps);
        let mut y = rk4::step_split(|_| (), rhs, t, &y0, &k1, h);
        for _ in 1..self.substeps {
            let k = rhs(&(), &y);
            y = rk4::step_split(|_| (), rhs, t, &y, &k, h);
        }
        let next = SixDofPlantState::from_array(&y);
        check(t + self.sample_time, &next)?;
        Ok(SixDofStep {
            accel: core::array::from_fn(|i| k1[6 + i]),
            next,
        })
    }
}

/// Refuses a state beyond the pitch limit or not finite.
#[inline]
fn check(t: f64, s: &SixDofPlantState) -> Result<(), SixDofFailure> {
    let finite = s.vehicle.is_finite() && s.fins.values().iter().all(|v| v.is_finite());
    if !finite {
        return Err(non_finite(t, s));
    }
    if s.vehicle.theta.abs() > PITCH_LIMIT {
        return Err(SixDofFailure::PitchLimit {
            t,
            theta_deg: s.vehicle.theta.to_degrees(),
        });
    }
    Ok(())
}

#[cold]
fn non_finite(t: f64, s: &SixDofPlantState) -> SixDofFailure {
    let names = State3d::NAMES.iter().chain(&Fins::NAMES);
    let values = s.vehicle.values().into_iter().chain(s.fins.values());
    let bad: Vec<&str> = names
        .zip(values)
        .filter(|(_, v)| !v.is_finite())
        .map(|(n, _)| *n)
        .collect();
    SixDofFailure::NonFinite {
        t,
        variables: bad.join(", "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auvpf_core::remus100_6dof::Remus100SixDof;

    fn plant() -> SixDofPlant {
        let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
        SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.001, 1).unwrap()
    }

    #[test]
    fn the_trim_is_an_equilibrium() {
        let p = plant();
        let trim = p.dynamics().level_trim(1.5).unwrap();
        let s0 = SixDofPlantState::at_trim(&trim, 10.0);
        let step = p.step(0, &s0, &trim.fins).unwrap();
        assert!(
            step.accel.iter().all(|a| a.abs() < 1e-13),
            "{:?}",
            step.accel
        );
        let (a, b) = (s0.vehicle.values(), step.next.vehicle.values());
        // Only x and y move (y by the sideslip and the roll: the course is not ψ).
        for i in 2..12 {
            assert!((b[i] - a[i]).abs() < 1e-15, "{} moved", State3d::NAMES[i]);
        }
        assert!(b[0] > 0.0014);
    }

    #[test]
    fn refuses_the_pitch_limit_and_non_finite_states_by_name() {
        let p = plant();
        let mut s = SixDofPlantState::default();
        s.vehicle.theta = 81f64.to_radians();
        let e = p.step(3, &s, &Fins::default()).unwrap_err();
        assert!(matches!(e, SixDofFailure::PitchLimit { .. }));
        let text = e.to_string();
        assert!(
            text.contains("theta") && text.contains("81.00") && text.contains("t = 0.003"),
            "{text}"
        );
        s.vehicle.theta = 0.0;
        s.fins.delta_r = f64::NAN;
        let e = p.step(0, &s, &Fins::default()).unwrap_err();
        assert!(e.to_string().contains("delta_r not finite"), "{e}");
        assert_eq!(
            SixDofPlant::new(*p.dynamics(), SixDofActuatorParams::REMUS100, 0.0, 1)
                .unwrap_err()
                .key,
            "sample_time"
        );
    }

    #[test]
    fn substeps_converge() {
        let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
        // Over 0.5 s at T = 0.05 s the error of n RK4 steps per sample falls as n⁻⁴ where
        // the right-hand side is smooth; the drag terms v|v|, p|p|, … are only C¹ where a
        // velocity passes zero (the roll rate does, here), which costs some of an order.
        let with = |n| SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.05, n).unwrap();
        let s = SixDofPlantState {
            vehicle: State3d {
                u: 1.5,
                v: 0.1,
                w: 0.05,
                p: 0.1,
                q: 0.05,
                r: -0.2,
                phi: 0.2,
                theta: -0.1,
                psi: 1.0,
                ..State3d::default()
            },
            fins: Fins {
                n: 160.0,
                delta_s: 0.1,
                delta_r: -0.1,
            },
        };
        // Commands the lags reach without meeting the rate limits (smooth right-hand side).
        let cmd = Fins {
            n: 150.0,
            delta_s: 0.102,
            delta_r: -0.098,
        };
        let end = |n| {
            let p = with(n);
            let mut x = s;
            for k in 0..10 {
                x = p.step(k, &x, &cmd).unwrap().next;
            }
            x.vehicle.values()
        };
        let exact = end(64);
        let error = |n| {
            let e = end(n);
            (0..12).map(|i| (e[i] - exact[i]).abs()).fold(0.0, f64::max)
        };
        let errors = [error(1), error(2), error(4), error(8)];
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 3.3, "observed order {order} ({errors:?})");
        }
        assert!(errors[3] < 1e-7, "{errors:?}");
    }
}
