use super::ilos::LineOfSight;

/// Adaptive LOS (Fossen & Aguiar 2024, Automatica 163, 111556; vertical law of SPEC §12,
/// signs as MSS `ALOS3D.m`): v_LOS = atan(z_e/Δ) + α̂ with
/// α̂̇ = γ Δ z_e/√(Δ² + z_e²), projected onto |α̂| ≤ M.
///
/// α̂ estimates the constant course offset a current imposes. The projection stops the
/// adaptation at the bound when it would push further out; the forward-Euler step that
/// follows is clipped to ±M, so |α̂| ≤ M holds at every sample (MSS's projection can
/// overshoot by one step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alos {
    /// Adaptation gain γ, rad/(m·s).
    pub gamma: f64,
    /// Projection bound M, rad.
    pub bound: f64,
}

impl Alos {
    /// For cross-track error `z_e` (m) and its rate (m/s), estimate `alpha_hat` (rad),
    /// look-ahead Δ (m) and dΔ/dz_e: v_LOS, the analytic v̇_LOS including α̂̇, and α̂̇.
    #[inline]
    pub fn line_of_sight(
        &self,
        z_e: f64,
        z_e_dot: f64,
        alpha_hat: f64,
        (delta, d_delta): (f64, f64),
    ) -> LineOfSight {
        let den = delta * delta + z_e * z_e;
        let raw = self.gamma * delta * z_e / crate::elementary::sqrt(den);
        let outward = alpha_hat.abs() >= self.bound && alpha_hat * raw > 0.0;
        let alpha_hat_dot = if outward { 0.0 } else { raw };
        LineOfSight {
            angle: crate::elementary::atan(z_e / delta) + alpha_hat,
            rate: z_e_dot * (delta - z_e * d_delta) / den + alpha_hat_dot,
            state_rate: alpha_hat_dot,
        }
    }

    /// One forward-Euler step of α̂ over `sample_time` s, kept within ±M.
    #[inline]
    pub fn advance(&self, alpha_hat: f64, rate: f64, sample_time: f64) -> f64 {
        (alpha_hat + sample_time * rate).clamp(-self.bound, self.bound)
    }
}

crate::signals! {
    /// The ALOS law's state, recorded after `omega`.
    pub struct AlosSignals {
        /// ALOS estimate α̂ used at t_k, rad.
        alpha_hat: "rad",
    }
}
