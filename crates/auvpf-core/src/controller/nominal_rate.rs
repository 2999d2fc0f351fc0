//! What the two reconstructed baselines (SPEC §6) share: the nominal attack-angle rate
//! α̇_m, the desired pitch rate q_d and its backward difference q̇_d.
//!
//! α̇_m = (u ẇ_m − w u̇_m)/max(U², 1e-9), u̇_m = F11 + F_u,prev/m11, ẇ_m = F12
//! q_d = c_c ṡ + v̇_LOS + α̇_m − k1 ṽ_e,  q̇_d,k = (q_d,k − q_d,k−1)/T (0 on the first sample)
//!
//! F_u,prev is the applied (saturated) F_u of the previous sample, 0 on the first.

use super::common::CommonParams;
use crate::guidance::GuidanceState;
use crate::model::{attack_rate, BodyState, Dynamics};

/// Backward difference ẋ_k ≈ (x_k − x_{k−1})/T, 0 on the first sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct BackwardDifference {
    previous: Option<f64>,
}

impl BackwardDifference {
    /// The rate at sample k for the value `x` = x_k, sample period `t_s` (s).
    pub(crate) fn rate(&self, x: f64, t_s: f64) -> f64 {
        self.previous.map_or(0.0, |prev| (x - prev) / t_s)
    }

    /// Remembers x_k for the next sample.
    pub(crate) fn advance(&mut self, x: f64) {
        self.previous = Some(x);
    }
}

/// The desired pitch rate of the baselines at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PitchRateDemand {
    /// α̇_m from the nominal model, rad/s.
    pub(crate) alpha_dot_m: f64,
    /// q_d, rad/s.
    pub(crate) q_d: f64,
    /// q̇_d by backward difference, rad/s².
    pub(crate) q_d_dot: f64,
}

/// State behind q_d: the previous q_d and the previous applied F_u.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct NominalRate {
    q_d: BackwardDifference,
    /// F_u,prev, N.
    f_u_prev: f64,
}

impl NominalRate {
    /// α̇_m, q_d and q̇_d for the body state and guidance of this sample.
    /// `model` is `c.vehicle.dynamics()`.
    pub(crate) fn demand(
        &self,
        c: &CommonParams,
        model: &Dynamics,
        body: &BodyState,
        g: &GuidanceState,
    ) -> PitchRateDemand {
        let u_dot_m = model.f11(body) + self.f_u_prev / c.vehicle.m11;
        let alpha_dot_m = attack_rate(body.u, body.w, u_dot_m, model.f12(body));
        let q_d = g.geometry.c_c * g.s_dot + g.v_los_dot + alpha_dot_m - c.gains.k1 * g.v_e_tilde;
        PitchRateDemand {
            alpha_dot_m,
            q_d,
            q_d_dot: self.q_d.rate(q_d, c.sample_time),
        }
    }

    /// Remembers q_d,k (rad/s) and the applied F_u (N) of this sample.
    pub(crate) fn advance(&mut self, q_d: f64, f_u: f64) {
        self.q_d.advance(q_d);
        self.f_u_prev = f_u;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backward_difference_is_zero_first_then_slope() {
        let mut d = BackwardDifference::default();
        assert_eq!(d.rate(3.0, 0.1), 0.0);
        d.advance(3.0);
        assert!((d.rate(3.5, 0.1) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn alpha_dot_uses_previous_applied_surge_force() {
        let c = CommonParams::table4();
        let body = BodyState {
            theta: 0.0,
            u: 1.5,
            w: 0.1,
            q: 0.0,
        };
        let g = GuidanceState::default();
        let mut rate = NominalRate::default();
        let model = c.vehicle.dynamics();
        let first = rate.demand(&c, &model, &body, &g);
        rate.advance(first.q_d, 1116.0);
        let second = rate.demand(&c, &model, &body, &g);
        // u̇_m grows by F_u,prev/m11 = 1 m/s² ⇒ α̇_m changes by −w·1/U².
        let change = -0.1 / (1.5 * 1.5 + 0.1 * 0.1);
        assert!((second.alpha_dot_m - first.alpha_dot_m - change).abs() < 1e-12);
        assert!((second.q_d_dot - change / c.sample_time).abs() < 1e-9);
        assert_eq!(first.q_d_dot, 0.0);
    }
}
