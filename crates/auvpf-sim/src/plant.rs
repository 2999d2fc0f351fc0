//! The true plant: Eq. (1)–(2) with the true parameters plus disturbances, integrated
//! with classic RK4 under a zero-order hold on the inputs (SPEC §5).

use crate::disturbance::{Disturbance, DisturbanceTime, SampleNoise};
use auvpf_core::controller::Measurement;
use auvpf_core::math::{attack_rate, sin_cos};
use auvpf_core::model::{kinematics_with, Accel, BodyState, Dynamics, VehicleParams};

/// Plant state at one instant (x, z m; θ rad; u, w m/s; q rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// x, m.
    pub x: f64,
    /// Depth z, m (down).
    pub z: f64,
    /// Pitch θ, rad.
    pub theta: f64,
    /// Surge u, m/s.
    pub u: f64,
    /// Heave w, m/s.
    pub w: f64,
    /// Pitch rate q, rad/s.
    pub q: f64,
}

impl State {
    /// Variable names, in the order of [`State::values`].
    pub const NAMES: [&'static str; 6] = ["x", "z", "theta", "u", "w", "q"];

    /// Values in the order of [`State::NAMES`].
    pub fn values(&self) -> [f64; 6] {
        [self.x, self.z, self.theta, self.u, self.w, self.q]
    }

    fn from_values(v: [f64; 6]) -> Self {
        Self {
            x: v[0],
            z: v[1],
            theta: v[2],
            u: v[3],
            w: v[4],
            q: v[5],
        }
    }

    /// The variables that are not finite, comma-separated (None if all are finite).
    #[inline]
    pub fn non_finite(&self) -> Option<String> {
        // The closed loop asks every sample: keep the usual answer cheap.
        if self.values().iter().all(|v| v.is_finite()) {
            None
        } else {
            self.name_non_finite()
        }
    }

    #[cold]
    fn name_non_finite(&self) -> Option<String> {
        let names = Self::NAMES.iter().zip(self.values());
        let bad: Vec<&str> = names
            .filter(|(_, v)| !v.is_finite())
            .map(|(n, _)| *n)
            .collect();
        (!bad.is_empty()).then(|| bad.join(", "))
    }

    /// A perfect measurement of this state.
    pub fn measure(&self) -> Measurement {
        Measurement {
            x: self.x,
            z: self.z,
            theta: self.theta,
            u: self.u,
            w: self.w,
            q: self.q,
        }
    }

    fn body(&self) -> BodyState {
        BodyState {
            theta: self.theta,
            u: self.u,
            w: self.w,
            q: self.q,
        }
    }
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

/// True vehicle plus disturbance.
#[derive(Debug, Clone)]
pub struct Plant {
    /// True parameters (nominal × `plant.scale`).
    params: VehicleParams,
    /// The same, prepared for evaluation.
    dynamics: Dynamics,
    /// External disturbance.
    pub disturbance: Disturbance,
}

impl Plant {
    /// The true vehicle `params` under `disturbance`.
    pub fn new(params: VehicleParams, disturbance: Disturbance) -> Self {
        Self {
            params,
            dynamics: params.dynamics(),
            disturbance,
        }
    }

    /// True parameters (nominal × `plant.scale`).
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// True accelerations at time `t` for applied inputs (F_u N, F_q N·m).
    pub fn accel(&self, t: f64, s: &State, f_u: f64, f_q: f64, noise: &SampleNoise) -> Accel {
        let time = self.disturbance.at(t);
        self.accel_at(&time, s, sin_cos(s.theta), f_u, f_q, noise)
    }

    /// [`Plant::accel`] at `time` = `disturbance.at(t)`, with (sin θ, cos θ) of `s.theta`.
    #[inline]
    fn accel_at(
        &self,
        time: &DisturbanceTime,
        s: &State,
        sin_cos_theta: (f64, f64),
        f_u: f64,
        f_q: f64,
        noise: &SampleNoise,
    ) -> Accel {
        let model = self
            .dynamics
            .accel_with_sin(&s.body(), sin_cos_theta.0, f_u, f_q);
        let extra = self.disturbance.accel_at(time, s, sin_cos_theta, noise);
        Accel {
            u: model.u + extra.u,
            w: model.w + extra.w,
            q: model.q + extra.q,
        }
    }

    /// The plant's rates ẏ = (ẋ, ż, θ̇, u̇, ẇ, q̇) at time `t` (Eq. 1, Eq. 2 with the true
    /// parameters, plus the disturbance), in the order of [`State::NAMES`].
    pub fn derivative(&self, t: f64, s: &State, f: (f64, f64), noise: &SampleNoise) -> [f64; 6] {
        let time = self.disturbance.at(t);
        self.derivative_at(&time, s, sin_cos(s.theta), f, noise)
    }

    /// [`Plant::derivative`] at `time` = `disturbance.at(t)`, with (sin θ, cos θ): θ enters
    /// Eq. (1), (2) and (35) only through them.
    #[inline]
    fn derivative_at(
        &self,
        time: &DisturbanceTime,
        s: &State,
        (sin, cos): (f64, f64),
        f: (f64, f64),
        noise: &SampleNoise,
    ) -> [f64; 6] {
        let a = self.accel_at(time, s, (sin, cos), f.0, f.1, noise);
        let (xd, zd) = kinematics_with(sin, cos, s.u, s.w);
        [xd, zd, s.q, a.u, a.w, a.q]
    }

    /// The plant at t_k, as the closed loop needs it: the rates ([`Plant::derivative`],
    /// RK4's first stage) and the true uncertainties against the controller's `nominal`
    /// model ([`Plant::uncertainty`]), sharing one evaluation of sin θ and cos θ.
    #[inline]
    pub fn rates_and_uncertainty(
        &self,
        nominal: &Dynamics,
        t: f64,
        s: &State,
        f: (f64, f64),
        noise: &SampleNoise,
    ) -> ([f64; 6], TrueUncertainty) {
        let trig = sin_cos(s.theta);
        let rates = self.derivative_at(&self.disturbance.at(t), s, trig, f, noise);
        let truth = Accel {
            u: rates[3],
            w: rates[4],
            q: rates[5],
        };
        let model = nominal.accel_with_sin(&s.body(), trig.0, f.0, f.1);
        let d = TrueUncertainty {
            d_u: truth.u - model.u,
            d_w: truth.w - model.w,
            d_q: truth.q - model.q,
            d_v: attack_rate(s.u, s.w, truth.u, truth.w),
        };
        (rates, d)
    }

    /// Integrates from `t` over `dt` s with `substeps` classic RK4 steps, inputs held.
    pub fn integrate(
        &self,
        t: f64,
        s: &State,
        f: (f64, f64),
        noise: &SampleNoise,
        dt: f64,
        substeps: u32,
    ) -> State {
        let rates = self.derivative(t, s, f, noise);
        self.integrate_from(t, s, &rates, f, noise, dt, substeps)
    }

    /// [`Plant::integrate`] given `rates` = [`Plant::derivative`] at (`t`, `s`), which is
    /// the first RK4 stage: a caller that needed the rates anyway saves evaluating them
    /// twice (the closed loop gets the true uncertainties from them). `substeps` ≥ 1.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate_from(
        &self,
        t: f64,
        s: &State,
        rates: &[f64; 6],
        f: (f64, f64),
        noise: &SampleNoise,
        dt: f64,
        substeps: u32,
    ) -> State {
        let h = dt / f64::from(substeps.max(1));
        let at = |tt: f64| self.disturbance.at(tt);
        let rhs = |time: &DisturbanceTime, yy: &[f64; 6]| {
            let s = State::from_values(*yy);
            self.derivative_at(time, &s, sin_cos(s.theta), f, noise)
        };
        let mut y = rk4_step_split(at, rhs, t, &s.values(), rates, h);
        for i in 1..substeps {
            let ti = t + f64::from(i) * h;
            let k1 = rhs(&at(ti), &y);
            y = rk4_step_split(at, rhs, ti, &y, &k1, h);
        }
        State::from_values(y)
    }

    /// True lumped uncertainties at t_k (SPEC §8): true acceleration minus the
    /// controller's nominal model with the applied inputs; d_v = α̇ from the true rates.
    pub fn uncertainty(
        &self,
        nominal: &VehicleParams,
        t: f64,
        s: &State,
        f: (f64, f64),
        noise: &SampleNoise,
    ) -> TrueUncertainty {
        self.rates_and_uncertainty(&nominal.dynamics(), t, s, f, noise)
            .1
    }
}

/// One classic fourth-order Runge–Kutta step of ẏ = f(t, y).
pub fn rk4_step<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let k1 = f(t, y);
    rk4_step_split(|t| t, |t, y| f(*t, y), t, y, &k1, h)
}

/// [`rk4_step`] for ẏ = f(g(t), y), with the first stage k1 already known: `at` = g
/// turns a stage time into what `f` needs of it (e.g. a disturbance's time profile), and
/// is evaluated once per stage time, t + h/2 serving both k2 and k3.
#[inline]
pub fn rk4_step_split<const N: usize, G>(
    at: impl Fn(f64) -> G,
    f: impl Fn(&G, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> [f64; N] {
    let axpy = |a: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        core::array::from_fn(|i| a[i] + c * k[i])
    };
    let mid = at(t + h / 2.0);
    let k2 = f(&mid, &axpy(y, k1, h / 2.0));
    let k3 = f(&mid, &axpy(y, &k2, h / 2.0));
    let k4 = f(&at(t + h), &axpy(y, &k3, h));
    core::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order() {
        // ẏ = −y: local error ~h⁵, global error ~h⁴.
        let solve = |h: f64| {
            let n = (1.0 / h).round() as usize;
            let mut y = [1.0];
            for k in 0..n {
                y = rk4_step(|_, y: &[f64; 1]| [-y[0]], k as f64 * h, &y, h);
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (solve(0.1), solve(0.05));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.15, "observed order {order}");
    }

    #[test]
    fn substeps_converge_to_the_same_trajectory() {
        let plant = Plant::new(VehicleParams::table2(), Disturbance::Case1);
        let s0 = State {
            x: 0.0,
            z: 10.0,
            theta: 0.1,
            u: 1.5,
            w: 0.2,
            q: 0.05,
        };
        let a = plant.integrate(0.0, &s0, (500.0, -300.0), &[0.0; 6], 0.01, 1);
        let b = plant.integrate(0.0, &s0, (500.0, -300.0), &[0.0; 6], 0.01, 8);
        for (x, y) in a.values().iter().zip(b.values()) {
            assert!((x - y).abs() < 1e-10, "{x} vs {y}");
        }
    }

    #[test]
    fn uncertainty_of_exact_model_is_zero() {
        let p = VehicleParams::table2();
        let plant = Plant::new(p, Disturbance::None);
        let s = State {
            x: 0.0,
            z: 10.0,
            theta: 0.1,
            u: 1.5,
            w: 0.2,
            q: 0.05,
        };
        let d = plant.uncertainty(&p, 0.0, &s, (100.0, 50.0), &[0.0; 6]);
        assert_eq!((d.d_u, d.d_w, d.d_q), (0.0, 0.0, 0.0));
        // d_v is α̇ of the (exact) model, not zero.
        let a = p.accel(&s.body(), 100.0, 50.0);
        assert!((d.d_v - (1.5 * a.w - 0.2 * a.u) / (1.5f64 * 1.5 + 0.04)).abs() < 1e-15);
    }
}
