//! The plant in a calm sea, the paper's idealised world: no current, no waves, forces
//! applied as commanded. Kept apart from the at-sea integration so every Part I result
//! stays bit for bit what it was.

use super::state::{Actuators, PlantState, PlantStep, TrueUncertainty};
use crate::disturbance::{DisturbanceTime, Kind, SampleNoise};
use crate::rk4::{self, StepSize};
use auvpf_core::allocation::FinPropellerParams;
use auvpf_core::math::sin_cos;
use auvpf_core::model::{kinematics_with, Accel, Dynamics};
use auvpf_core::remus100::Remus100Dynamics;
use auvpf_core::state::State;

/// The paper's vehicle during one sample: Eq. (1)–(2) with the true parameters plus the
/// disturbance of kind `K`, inputs held (compiled once per kind: see [`Kind`]).
pub(super) struct Paper<'a, K> {
    pub(super) dynamics: &'a Dynamics,
    pub(super) disturbance: K,
    pub(super) noise: &'a SampleNoise,
    /// One RK4 step (T / `substeps`) and its fractions.
    pub(super) step_size: &'a StepSize,
    pub(super) substeps: u32,
}

impl<K: Kind> Paper<'_, K> {
    #[inline]
    pub(super) fn step(
        &self,
        t: f64,
        s: &PlantState,
        f: (f64, f64),
        nominal: &Dynamics,
    ) -> PlantStep {
        let v = &s.vehicle;
        let (rates, uncertainty) = self.rates_and_uncertainty(nominal, t, v, f);
        PlantStep {
            uncertainty,
            next: PlantState {
                vehicle: self.integrate_from(t, v, &rates, f),
                ..PlantState::default()
            },
        }
    }

    /// The paper vehicle's accelerations at `time` = `disturbance.at(t)`, with
    /// (sin θ, cos θ) of `s.theta`.
    #[inline]
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &State,
        sin_cos_theta: (f64, f64),
        f_u: f64,
        f_q: f64,
    ) -> Accel {
        let body = s.body();
        let model = self
            .dynamics
            .accel_with_sin(&body, sin_cos_theta.0, f_u, f_q);
        let extra = self
            .disturbance
            .accel_at(time, &body, sin_cos_theta, self.noise);
        Accel {
            u: model.u + extra.u,
            w: model.w + extra.w,
            q: model.q + extra.q,
        }
    }

    /// The rates ẏ = (ẋ, ż, θ̇, u̇, ẇ, q̇) at `time` (Eq. 1, Eq. 2 with the true
    /// parameters, plus the disturbance), in the order of [`State::NAMES`], with
    /// (sin θ, cos θ): θ enters Eq. (1), (2) and (35) only through them.
    #[inline]
    fn derivative_at(
        &self,
        time: &DisturbanceTime,
        s: &State,
        (sin, cos): (f64, f64),
        f: (f64, f64),
    ) -> [f64; 6] {
        let a = self.accel_at(time, s, (sin, cos), f.0, f.1);
        let (xd, zd) = kinematics_with(sin, cos, s.u, s.w);
        [xd, zd, s.q, a.u, a.w, a.q]
    }

    /// The rates at t_k (RK4's first stage) and the true uncertainties against the
    /// controller's `nominal` model, sharing one evaluation of sin θ and cos θ.
    #[inline]
    fn rates_and_uncertainty(
        &self,
        nominal: &Dynamics,
        t: f64,
        s: &State,
        f: (f64, f64),
    ) -> ([f64; 6], TrueUncertainty) {
        let trig = sin_cos(s.theta);
        let rates = self.derivative_at(&self.disturbance.at(t), s, trig, f);
        let truth = Accel {
            u: rates[3],
            w: rates[4],
            q: rates[5],
        };
        (rates, TrueUncertainty::of(&truth, nominal, s, trig.0, f))
    }

    /// Integrates from `t` over one sample period with the plant's RK4 sub-steps, inputs
    /// held, given `rates` at (`t`, `s`), which are the first RK4 stage.
    ///
    /// One call of [`rk4::step_split`] for every sub-step, the first included (its first
    /// stage is `rates`): with a second call for the first sub-step the step stayed out of
    /// line, its arguments and its result through memory (issue 31).
    fn integrate_from(&self, t: f64, s: &State, rates: &[f64; 6], f: (f64, f64)) -> State {
        let size = self.step_size;
        let h = size.h;
        let at = |tt: f64| self.disturbance.at(tt);
        let rhs = |time: &DisturbanceTime, yy: &[f64; 6]| {
            let s = State::from_values(*yy);
            self.derivative_at(time, &s, sin_cos(s.theta), f)
        };
        let (mut y, mut k1) = (s.values(), *rates);
        for i in 0..self.substeps.max(1) {
            let ti = if i == 0 { t } else { t + f64::from(i) * h };
            if i > 0 {
                k1 = rhs(&at(ti), &y);
            }
            y = rk4::step_split_sized(at, rhs, ti, &y, &k1, size);
        }
        State::from_values(y)
    }
}

/// The REMUS 100 during one sample: its state y = (x, z, θ, u, w, q, n, δ) follows
/// ẏ = (R(θ)(u, w), q, M⁻¹τ + disturbance, ṅ, δ̇) with the actuator commands held,
/// the disturbance of kind `K` (compiled once per kind: see [`Kind`]).
pub(super) struct Remus<'a, K> {
    pub(super) dynamics: &'a Remus100Dynamics,
    pub(super) actuators: &'a FinPropellerParams,
    /// (n_cmd rad/s, δ_cmd rad), held over the sample.
    pub(super) command: (f64, f64),
    pub(super) disturbance: K,
    pub(super) noise: &'a SampleNoise,
}

impl<K: Kind> Remus<'_, K> {
    /// The rates at `y`, with (sin θ, cos θ) of its θ = y[2] given.
    #[inline]
    fn derivative(&self, time: &DisturbanceTime, y: &[f64; 8], trig: (f64, f64)) -> [f64; 8] {
        let [_, _, theta, u, w, q, n, delta] = *y;
        let s = auvpf_core::state::BodyState { theta, u, w, q };
        let a = self.dynamics.accel(&s, trig, n, delta);
        let d = self.disturbance.accel_at(time, &s, trig, self.noise);
        let (xd, zd) = kinematics_with(trig.0, trig.1, u, w);
        [
            xd,
            zd,
            q,
            a.u + d.u,
            a.w + d.w,
            a.q + d.q,
            self.actuators.n_rate(n, self.command.0),
            self.actuators.delta_rate(delta, self.command.1),
        ]
    }

    pub(super) fn step(
        &self,
        t: f64,
        s: &PlantState,
        f: (f64, f64),
        nominal: &Dynamics,
        size: &StepSize,
        substeps: u32,
    ) -> PlantStep {
        let a = s.fins().unwrap_or_default();
        let v = s.vehicle.values();
        let y0 = [v[0], v[1], v[2], v[3], v[4], v[5], a.n, a.delta];
        let at = |tt: f64| self.disturbance.at(tt);
        let rhs = |time: &DisturbanceTime, y: &[f64; 8]| self.derivative(time, y, sin_cos(y[2]));
        // One sin θ, cos θ at t_k for the first stage and the true uncertainties (issue
        // 31: the uncertainties evaluated them a second time).
        let trig = sin_cos(v[2]);
        let k1 = self.derivative(&at(t), &y0, trig);
        let truth = Accel {
            u: k1[3],
            w: k1[4],
            q: k1[5],
        };
        let uncertainty = TrueUncertainty::of(&truth, nominal, &s.vehicle, trig.0, f);
        let h = size.h;
        // One call of the step for every sub-step (see `Paper::integrate_from`).
        let (mut y, mut k) = (y0, k1);
        for i in 0..substeps.max(1) {
            let ti = if i == 0 { t } else { t + f64::from(i) * h };
            if i > 0 {
                k = rhs(&at(ti), &y);
            }
            y = rk4::step_split_sized(at, rhs, ti, &y, &k, size);
        }
        PlantStep {
            uncertainty,
            next: PlantState::with_fins(
                State::from_values([y[0], y[1], y[2], y[3], y[4], y[5]]),
                Actuators {
                    n: y[6],
                    delta: y[7],
                },
            ),
        }
    }
}
