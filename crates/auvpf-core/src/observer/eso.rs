use crate::error::{positive, ParamError, Violation};

/// Eq. (6a–d): a first-order reduced-order ESO.
///
/// For a measured signal with ẏ = b + f, where b is the known part and f the lumped
/// unknown, the estimate f̂ = ω y + p with ṗ = −ω p − ω² y − ω b obeys
/// df̂/dt = ω (f − f̂). With the constant-rate bound |ḟ| ≤ D the error settles into
/// |f − f̂| ≤ D/ω (the dimensionally consistent reading of Eq. 7).
///
/// Eq. (6a) is `y = u`, `b = F11 + F_u/m11`; (6b) `y = w`, `b = F12`; (6c) `y = q`,
/// `b = F13 − B L sinθ/m33 + F_q/m33`; (6d) `y = v_e`, `b = q − c_c ṡ` and
/// d̂_v = −f̂, since v̇_e = q − c_c ṡ − d_v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedOrderEso {
    /// Bandwidth ω_i, rad/s.
    omega: f64,
    /// Sample period T, s.
    sample_time: f64,
    /// Auxiliary state p_i (unit of f).
    p: f64,
}

impl ReducedOrderEso {
    /// `key` names ω in errors (e.g. `"controller.eso.omega1"`). Refuses ω ≤ 0, T ≤ 0
    /// and ω T ≥ 2, where the forward-Euler observer would diverge.
    pub fn new(key: &'static str, omega: f64, sample_time: f64) -> Result<Self, ParamError> {
        positive(key, omega)?;
        positive("sample_time", sample_time)?;
        let product = omega * sample_time;
        if product >= 2.0 {
            let limit = 2.0 / sample_time;
            return Err(ParamError::new(
                key,
                omega,
                Violation::EsoDiverges { product, limit },
            ));
        }
        Ok(Self {
            omega,
            sample_time,
            p: 0.0,
        })
    }

    /// Bandwidth ω_i, rad/s.
    pub fn bandwidth(&self) -> f64 {
        self.omega
    }

    /// The auxiliary state p (unit of f).
    #[inline]
    pub fn state(&self) -> f64 {
        self.p
    }

    /// Sets the auxiliary state p back to a value [`ReducedOrderEso::state`] gave (a
    /// refused sample put back).
    #[inline]
    pub fn set_state(&mut self, p: f64) {
        self.p = p;
    }

    /// Sets p so that the estimate is 0 for the current measurement y.
    #[inline]
    pub fn initialise(&mut self, y: f64) {
        self.p = -self.omega * y;
    }

    /// f̂ = ω y + p.
    #[inline]
    pub fn estimate(&self, y: f64) -> f64 {
        self.omega * y + self.p
    }

    /// Forward Euler p ← p + T(−ω p − ω² y − ω b).
    #[inline]
    pub fn advance(&mut self, y: f64, b: f64) {
        let w = self.omega;
        self.p += self.sample_time * (-w * self.p - w * w * y - w * b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Toy plant ẏ = b(t) + f(t), integrated exactly enough with tiny Euler sub-steps.
    fn run(f: impl Fn(f64) -> f64, omega: f64, t_end: f64) -> (f64, f64) {
        let t_s = 1e-3;
        let mut eso = ReducedOrderEso::new("omega", omega, t_s).unwrap();
        let b = |t: f64| libm::cos(t);
        let mut y = 0.3;
        eso.initialise(y);
        let (mut t, mut worst_late, mut err) = (0.0, 0.0f64, 0.0);
        while t < t_end {
            err = f(t) - eso.estimate(y);
            if t > t_end / 2.0 {
                worst_late = worst_late.max(err.abs());
            }
            eso.advance(y, b(t));
            for j in 0..10 {
                let tj = t + j as f64 * t_s / 10.0;
                y += t_s / 10.0 * (b(tj) + f(tj));
            }
            t += t_s;
        }
        (worst_late, err)
    }

    #[test]
    fn constant_disturbance_is_recovered() {
        let (worst, last) = run(|_| 0.7, 20.0, 4.0);
        // The initial error decays like e^{-20 t}. What remains is sampling: the observer
        // holds b(t_k) over a period while the plant sees b(t) = cos t, an apparent extra
        // disturbance of at most T·max|ḃ|/2 = 5e-4.
        assert!(worst < 5e-4, "{worst}");
        assert!(
            worst > 1e-4,
            "{worst}: sampling error vanished, the test lost its teeth"
        );
        assert!(last.abs() < 5e-4);
    }

    #[test]
    fn sinusoid_error_within_rate_bound() {
        // f = A sin(ν t): |ḟ| ≤ A ν, so |f − f̂| ≤ A ν/ω (Eq. 7 with the rate bound).
        for (omega, nu) in [(20.0, 1.0), (5.0, 0.5), (50.0, 3.0)] {
            let a = 0.4;
            let (worst, _) = run(|t| a * libm::sin(nu * t), omega, 20.0);
            let bound = a * nu / omega;
            // The exact steady amplitude is A ν/√(ω² + ν²) < bound.
            let exact = a * nu / libm::sqrt(omega * omega + nu * nu);
            assert!(worst <= bound, "ω={omega}: {worst} > {bound}");
            assert!(
                worst > 0.9 * exact,
                "ω={omega}: {worst} ≪ {exact}; the test lost its teeth"
            );
        }
    }

    #[test]
    fn refuses_unstable_discretisation() {
        let e = ReducedOrderEso::new("controller.eso.omega3", 2000.0, 1e-3).unwrap_err();
        assert_eq!(e.key, "controller.eso.omega3");
        assert_eq!(
            e.violation,
            Violation::EsoDiverges {
                product: 2.0,
                limit: 2000.0
            }
        );
        assert!(ReducedOrderEso::new("omega1", 0.0, 1e-3).is_err());
        assert!(ReducedOrderEso::new("omega1", 1999.0, 1e-3).is_ok());
    }
}
