/// Integral LOS (Børhaug, Pavlov & Pettersen 2008; vertical form of SPEC §12):
/// v_LOS = atan((z_e + κ z_i)/Δ), ż_i = Δ z_e/(Δ² + (z_e + κ z_i)²).
///
/// The integral z_i removes the steady cross-track offset a constant disturbance (a
/// current) leaves under plain LOS; the denominator keeps its rate small far from the
/// path, so it does not wind up during the approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ilos {
    /// Integral gain κ (dimensionless, ≥ 0).
    pub kappa: f64,
}

/// v_LOS and its parts for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfSight {
    /// v_LOS, rad.
    pub angle: f64,
    /// The analytic v̇_LOS, rad/s.
    pub rate: f64,
    /// The rate of the law's own state (ż_i m/s, α̂̇ rad/s; 0 for plain LOS).
    pub state_rate: f64,
}

impl Ilos {
    /// For cross-track error `z_e` (m) and its rate `z_e_dot` (m/s), integral `z_i` (m),
    /// look-ahead Δ (m) and dΔ/dz_e: v_LOS, the analytic v̇_LOS including ż_i, and ż_i.
    #[inline]
    pub fn line_of_sight(
        &self,
        z_e: f64,
        z_e_dot: f64,
        z_i: f64,
        (delta, d_delta): (f64, f64),
    ) -> LineOfSight {
        let e = z_e + self.kappa * z_i;
        let den = delta * delta + e * e;
        let z_i_dot = delta * z_e / den;
        let e_dot = z_e_dot + self.kappa * z_i_dot;
        LineOfSight {
            angle: crate::elementary::atan(e / delta),
            rate: (delta * e_dot - e * d_delta * z_e_dot) / den,
            state_rate: z_i_dot,
        }
    }
}

crate::signals! {
    /// The ILOS law's state, recorded after `omega`.
    pub struct IlosSignals {
        /// ILOS integral z_i used at t_k, m.
        z_int: "m",
    }
}
