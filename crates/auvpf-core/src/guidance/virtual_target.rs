use crate::error::{finite, ParamError};
use crate::frenet::FrenetErrors;
use crate::KeyedValue;

/// Eq. (9): virtual-target law ṡ = U cos v_e + k2 x_e, with ω̇ = ṡ·dω/ds (Eq. 34).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualTarget {
    /// Along-track gain k2, 1/s.
    pub k2: f64,
    /// Path parameter ω of the target (m for the built-in paths).
    pub omega: f64,
}

impl VirtualTarget {
    /// A target at ω = `omega0` with gain k2 (refusals name `k2`'s key and, for ω0,
    /// `initial.omega`: the simulator's initial state, which no core type holds).
    pub fn new(k2: KeyedValue, omega0: f64) -> Result<Self, ParamError> {
        let k2 = finite(k2.key, k2.value).map(|()| k2.value)?;
        finite("initial.omega", omega0)?;
        Ok(Self { k2, omega: omega0 })
    }

    /// ṡ = U cos v_e + k2 x_e, m/s.
    #[inline]
    pub fn s_dot(&self, speed: f64, e: &FrenetErrors) -> f64 {
        self.s_dot_with_cos(speed, e, crate::elementary::cos(e.v_e))
    }

    /// [`VirtualTarget::s_dot`] for a caller that already has `cos_v_e` = cos v_e.
    #[inline]
    pub fn s_dot_with_cos(&self, speed: f64, e: &FrenetErrors, cos_v_e: f64) -> f64 {
        speed * cos_v_e + self.k2 * e.x_e
    }

    /// Forward Euler ω ← ω + T ṡ dω/ds (SPEC §5 step 5).
    #[inline]
    pub fn advance(&mut self, s_dot: f64, domega_ds: f64, sample_time: f64) {
        self.omega += sample_time * s_dot * domega_ds;
    }
}
