//! The true plant: Eq. (1)–(2) with the true parameters plus disturbances, integrated
//! with classic RK4 under a zero-order hold on the inputs (SPEC §5).

use crate::disturbance::{Disturbance, SampleNoise};
use auvpf_core::controller::Measurement;
use auvpf_core::math::attack_rate;
use auvpf_core::model::{kinematics, Accel, BodyState, VehicleParams};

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
    pub fn non_finite(&self) -> Option<String> {
        let names = Self::NAMES.iter().zip(self.values());
        let bad: Vec<&str> = names.filter(|(_, v)| !v.is_finite()).map(|(n, _)| *n).collect();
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
    pub params: VehicleParams,
    /// External disturbance.
    pub disturbance: Disturbance,
}

impl Plant {
    /// True accelerations at time `t` for applied inputs (F_u N, F_q N·m).
    pub fn accel(&self, t: f64, s: &State, f_u: f64, f_q: f64, noise: &SampleNoise) -> Accel {
        let model = self.params.accel(&s.body(), f_u, f_q);
        let extra = self.disturbance.accel(t, s, noise);
        Accel {
            u: model.u + extra.u,
            w: model.w + extra.w,
            q: model.q + extra.q,
        }
    }

    fn derivative(&self, t: f64, s: &State, f: (f64, f64), noise: &SampleNoise) -> [f64; 6] {
        let a = self.accel(t, s, f.0, f.1, noise);
        let (xd, zd) = kinematics(s.theta, s.u, s.w);
        [xd, zd, s.q, a.u, a.w, a.q]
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
        let h = dt / f64::from(substeps);
        let mut y = s.values();
        for i in 0..substeps {
            let ti = t + f64::from(i) * h;
            y = rk4_step(
                |tt, yy| self.derivative(tt, &State::from_values(*yy), f, noise),
                ti,
                &y,
                h,
            );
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
        let truth = self.accel(t, s, f.0, f.1, noise);
        let model = nominal.accel(&s.body(), f.0, f.1);
        TrueUncertainty {
            d_u: truth.u - model.u,
            d_w: truth.w - model.w,
            d_q: truth.q - model.q,
            d_v: attack_rate(s.u, s.w, truth.u, truth.w),
        }
    }
}

/// One classic fourth-order Runge–Kutta step of ẏ = f(t, y).
pub fn rk4_step<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let axpy = |a: &[f64; N], k: &[f64; N], c: f64| -> [f64; N] {
        core::array::from_fn(|i| a[i] + c * k[i])
    };
    let k1 = f(t, y);
    let k2 = f(t + h / 2.0, &axpy(y, &k1, h / 2.0));
    let k3 = f(t + h / 2.0, &axpy(y, &k2, h / 2.0));
    let k4 = f(t + h, &axpy(y, &k3, h));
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
        let plant = Plant {
            params: VehicleParams::table2(),
            disturbance: Disturbance::Case1,
        };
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
        let plant = Plant {
            params: p,
            disturbance: Disturbance::None,
        };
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
