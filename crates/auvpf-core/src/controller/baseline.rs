//! What the two reconstructed baselines (SPEC §6) share: the nominal attack-angle rate
//! α̇_m, the desired pitch rate q_d and its backward difference q̇_d, and the sampling
//! frame around the law (guidance, saturation, virtual target, telemetry).
//!
//! α̇_m = (u ẇ_m − w u̇_m)/max(U², 1e-9), u̇_m = F11 + F_u,prev/m11, ẇ_m = F12
//! q_d = c_c ṡ + v̇_LOS + α̇_m − k1 ṽ_e,  q̇_d,k = (q_d,k − q_d,k−1)/T (0 on the first sample)
//!
//! F_u,prev is the applied (saturated) F_u of the previous sample, 0 on the first.

use super::{Command, CommonParams, Measurement, Telemetry};
use crate::error::ParamError;
use crate::guidance::{Guidance, GuidanceState};
use crate::math::attack_rate;
use crate::model::{BodyState, Dynamics};
use crate::path::Path;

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
        let q_d = g.geometry.c_c * g.s_dot + g.v_los_dot + alpha_dot_m - c.k1 * g.v_e_tilde;
        PitchRateDemand {
            alpha_dot_m,
            q_d,
            q_d_dot: self.q_d.rate(q_d, c.sample_time),
        }
    }

    /// Remembers q_d,k and the applied F_u (N) of this sample.
    pub(crate) fn advance(&mut self, d: &PitchRateDemand, f_u: f64) {
        self.q_d.advance(d.q_d);
        self.f_u_prev = f_u;
    }
}

/// Everything a baseline law needs at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sample {
    /// θ, u, w, q.
    pub(crate) body: BodyState,
    /// Errors, ṡ, v_LOS, v̇_LOS, ṽ_e.
    pub(crate) g: GuidanceState,
    /// q_d and q̇_d.
    pub(crate) demand: PitchRateDemand,
}

/// The sampling frame of a baseline: SPEC §5 steps 1–2 and 4–5 around its law.
#[derive(Debug, Clone)]
pub(crate) struct Baseline<P> {
    /// The nominal model, `vehicle.dynamics()` of the parameters given to `new`.
    model: Dynamics,
    path: P,
    guidance: Guidance,
    rate: NominalRate,
    telemetry: Telemetry,
}

impl<P: Path> Baseline<P> {
    /// Validates `c` and starts the virtual target at ω = `omega0`.
    pub(crate) fn new(c: &CommonParams, path: P, omega0: f64) -> Result<Self, ParamError> {
        c.validate()?;
        Ok(Self {
            model: c.vehicle.dynamics(),
            path,
            guidance: c.guidance(omega0)?,
            rate: NominalRate::default(),
            telemetry: Telemetry::default(),
        })
    }

    /// Guidance and q_d for `m`; `None` for a non-finite measurement.
    pub(crate) fn sample(&self, c: &CommonParams, m: &Measurement) -> Option<Sample> {
        if !m.is_finite() {
            return None;
        }
        let body = m.body();
        let g = self.guidance.evaluate(&self.path, m);
        Some(Sample {
            body,
            g,
            demand: self.rate.demand(c, &self.model, &body, &g),
        })
    }

    /// Saturates the commands, advances q_d's memory and the virtual target, and
    /// records the telemetry.
    pub(crate) fn finish(
        &mut self,
        c: &CommonParams,
        s: &Sample,
        f_u_cmd: f64,
        f_q_cmd: f64,
    ) -> Command {
        let (f_u, f_q) = c.limits.apply(f_u_cmd, f_q_cmd);
        self.rate.advance(&s.demand, f_u);
        let omega = self.guidance.target.omega;
        self.guidance
            .target
            .advance(s.g.s_dot, s.g.geometry.domega_ds, c.sample_time);
        let e = s.g.errors;
        self.telemetry = Telemetry {
            x_f: s.g.geometry.x_f,
            z_f: s.g.geometry.z_f,
            x_e: e.x_e,
            z_e: e.z_e,
            v_e: e.v_e,
            v_los: s.g.v_los,
            f_u_cmd,
            f_q_cmd,
            f_u,
            f_q,
            q_d: s.demand.q_d,
            omega,
            observer: None,
        };
        Command { f_u, f_q }
    }

    /// The nominal model (Eq. 2 prepared for evaluation).
    pub(crate) fn model(&self) -> &Dynamics {
        &self.model
    }

    /// Telemetry of the last finished sample.
    pub(crate) fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    /// The path being followed.
    pub(crate) fn path(&self) -> &P {
        &self.path
    }

    /// Forgets q_d's memory and F_u,prev; the target restarts at ω = `omega0`.
    pub(crate) fn reset(&mut self, omega0: f64) {
        self.guidance.target.omega = omega0;
        self.rate = NominalRate::default();
        self.telemetry = Telemetry::default();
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
        rate.advance(&first, 1116.0);
        let second = rate.demand(&c, &model, &body, &g);
        // u̇_m grows by F_u,prev/m11 = 1 m/s² ⇒ α̇_m changes by −w·1/U².
        let change = -0.1 / (1.5 * 1.5 + 0.1 * 0.1);
        assert!((second.alpha_dot_m - first.alpha_dot_m - change).abs() < 1e-12);
        assert!((second.q_d_dot - change / c.sample_time).abs() < 1e-9);
        assert_eq!(first.q_d_dot, 0.0);
    }
}
