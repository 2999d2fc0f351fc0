use crate::error::{positive, ParamError, Violation};
use crate::KeyedValue;

/// Eq. (8): line-of-sight law v_LOS = atan(z_e/Δ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Los {
    /// Look-ahead distance Δ, m (> 0; the paper recommends 1.5–2.5 vehicle lengths).
    pub delta: f64,
}

impl Los {
    /// Default Δ = 2 × 5.56 m vehicle length.
    pub const DEFAULT_DELTA: f64 = 11.12;

    /// The usable look-ahead distances, m: Δ² must be a positive normal number, since
    /// v̇_LOS = Δ ż_e/(Δ² + z_e²) is 0/0 at z_e = 0 when Δ² underflows and ∞/∞ when it
    /// overflows.
    pub const RANGE: (f64, f64) = (1.4916681462400413e-154, 1.3407807929942596e154);

    /// Validates Δ within [`Los::RANGE`]; refusals name `delta`'s key
    /// (`controller.delta`, or `controller.horizontal.delta` in 3-D).
    pub fn new(delta: KeyedValue) -> Result<Self, ParamError> {
        let (key, delta) = (delta.key, delta.value);
        positive(key, delta)?;
        if !(Self::RANGE.0..=Self::RANGE.1).contains(&delta) {
            return Err(ParamError::new(
                key,
                delta,
                Violation::Other(
                    "must lie within [1.5e-154, 1.3e154] m: v_LOS's rate divides by the square of it",
                ),
            ));
        }
        Ok(Self { delta })
    }

    /// v_LOS = atan(z_e/Δ), rad.
    #[inline]
    pub fn angle(&self, z_e: f64) -> f64 {
        crate::elementary::atan(z_e / self.delta)
    }

    /// v̇_LOS = Δ ż_e/(Δ² + z_e²), rad/s: the exact derivative of [`Los::angle`].
    #[inline]
    pub fn rate(&self, z_e: f64, z_e_dot: f64) -> f64 {
        self.delta * z_e_dot / (self.delta * self.delta + z_e * z_e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_is_derivative_of_angle() {
        let los = Los::new(KeyedValue::new("controller.delta", 11.12)).unwrap();
        for z in [-20.0, -1.0, 0.0, 0.3, 5.0] {
            let h = 1e-6;
            let fd = (los.angle(z + h) - los.angle(z - h)) / (2.0 * h);
            assert!((los.rate(z, 1.0) - fd).abs() < 1e-8);
        }
        assert!((los.angle(11.12) - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }

    #[test]
    fn refuses_non_positive_delta() {
        assert_eq!(
            Los::new(KeyedValue::new("controller.delta", 0.0))
                .unwrap_err()
                .key,
            "controller.delta"
        );
        assert!(Los::new(KeyedValue::new("controller.delta", f64::NAN)).is_err());
    }
}
