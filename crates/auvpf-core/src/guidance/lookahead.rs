use crate::error::{non_negative, positive, ParamError, Violation};
use crate::KeyedValue;

/// The LOS look-ahead Δ: fixed (Eq. 8) or shrinking with the cross-track error
/// (SPEC §12): Δ(z_e) = (Δ_max − Δ_min) e^{−γ_Δ z_e²} + Δ_min, so the vehicle turns
/// harder towards a path it is far from and settles gently near it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LookAhead {
    /// A constant Δ, m.
    Fixed(f64),
    /// Δ(z_e) between `min` and `max` (m), with rate `gamma` (1/m²).
    ErrorDependent {
        /// Δ_min, m: the look-ahead far from the path.
        min: f64,
        /// Δ_max, m: the look-ahead on the path.
        max: f64,
        /// γ_Δ, 1/m².
        gamma: f64,
    },
}

impl LookAhead {
    /// An error-dependent look-ahead; refuses Δ_min ≤ 0, Δ_max < Δ_min and γ_Δ < 0,
    /// naming each value's key.
    pub fn error_dependent(
        min: KeyedValue,
        max: KeyedValue,
        gamma: KeyedValue,
    ) -> Result<Self, ParamError> {
        let max_key = max.key;
        let (min, max, gamma) = (
            positive(min.key, min.value).map(|()| min.value)?,
            positive(max.key, max.value).map(|()| max.value)?,
            non_negative(gamma.key, gamma.value).map(|()| gamma.value)?,
        );
        if max < min {
            return Err(ParamError::new(
                max_key,
                max,
                Violation::Other("must be >= controller.guidance.delta_min"),
            ));
        }
        Ok(Self::ErrorDependent { min, max, gamma })
    }

    /// (Δ, dΔ/dz_e) at cross-track error `z_e` (m): m and dimensionless.
    #[inline]
    pub fn at(&self, z_e: f64) -> (f64, f64) {
        match *self {
            LookAhead::Fixed(delta) => (delta, 0.0),
            LookAhead::ErrorDependent { min, max, gamma } => {
                let shrink = (max - min) * crate::elementary::exp(-gamma * z_e * z_e);
                (shrink + min, -2.0 * gamma * z_e * shrink)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Δ_min, Δ_max, γ_Δ under their `controller.guidance.*` keys.
    fn error_dependent(min: f64, max: f64, gamma: f64) -> Result<LookAhead, ParamError> {
        LookAhead::error_dependent(
            KeyedValue::new("controller.guidance.delta_min", min),
            KeyedValue::new("controller.guidance.delta_max", max),
            KeyedValue::new("controller.guidance.gamma_delta", gamma),
        )
    }

    #[test]
    fn shrinks_with_the_error_and_its_slope_is_the_derivative() {
        let l = error_dependent(2.0, 10.0, 0.1).unwrap();
        assert_eq!(l.at(0.0), (10.0, 0.0));
        assert!((l.at(100.0).0 - 2.0).abs() < 1e-12);
        for z in [-3.0, -0.5, 0.7, 4.0] {
            let h = 1e-6;
            let fd = (l.at(z + h).0 - l.at(z - h).0) / (2.0 * h);
            assert!((l.at(z).1 - fd).abs() < 1e-8, "z = {z}");
        }
        assert_eq!(LookAhead::Fixed(3.2).at(5.0), (3.2, 0.0));
    }

    #[test]
    fn refuses_inverted_bounds() {
        let e = error_dependent(5.0, 4.0, 1.0).unwrap_err();
        assert_eq!(e.key, "controller.guidance.delta_max");
        assert_eq!(
            error_dependent(0.0, 4.0, 1.0).unwrap_err().key,
            "controller.guidance.delta_min"
        );
    }
}
