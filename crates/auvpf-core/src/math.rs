//! Public numeric helpers shared by every law and by callers that want to compute
//! exactly what the laws compute: angle wrapping, Han's sign, and sin/cos from the same
//! elementary functions (the private `elementary` module picks `libm` or `std`).

use core::f64::consts::PI;

/// Wraps an angle into (−π, π], rad.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let two_pi = 2.0 * PI;
    let mut r = crate::elementary::fmod(a + PI, two_pi);
    if r <= 0.0 {
        r += two_pi;
    }
    r - PI
}

/// Sign with `sign(0) = 0`, as Han's synthesis function requires.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// (sin x, cos x) from the same elementary functions as every law (`libm`, or the
/// standard library's with the `std` feature): for a caller, such as a simulator, that
/// wants its trigonometry to agree with the controllers'.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    crate::elementary::sin_cos(x)
}

/// Whether the laws' elementary functions ([`sin_cos`], [`tanh`], [`atan`], [`atan2`])
/// are the `libm` crate's (this crate without its `std` feature): a lane-by-lane port of
/// `libm`'s algorithms (the simulator's batched runs) then equals them bit for bit.
pub const ELEMENTARY_IS_LIBM: bool = cfg!(not(feature = "std"));

/// tanh x from the laws' elementary functions (see [`sin_cos`]): for the simulator's
/// batched runs, which must evaluate the tanh path exactly as the controllers do.
#[inline]
pub fn tanh(x: f64) -> f64 {
    crate::elementary::tanh(x)
}

/// atan x from the laws' elementary functions (see [`tanh`]).
#[inline]
pub fn atan(x: f64) -> f64 {
    crate::elementary::atan(x)
}

/// atan2(y, x) from the laws' elementary functions (see [`tanh`]).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    crate::elementary::atan2(y, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_angle(-2.0 * PI - 0.1) + 0.1).abs() < 1e-12);
        assert_eq!(wrap_angle(0.3), 0.3);
    }

    #[test]
    fn sin_cos_is_sin_and_cos() {
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos(x);
            assert_eq!(s.to_bits(), crate::elementary::sin(x).to_bits(), "sin {x}");
            assert_eq!(c.to_bits(), crate::elementary::cos(x).to_bits(), "cos {x}");
            x += 0.000_731;
        }
        for x in [0.0, -0.0, 1e-300, 1e-9, -1e-9, 1e6, 1e300] {
            assert_eq!(
                sin_cos(x),
                (crate::elementary::sin(x), crate::elementary::cos(x))
            );
        }
    }

    #[test]
    fn sign_of_zero_is_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(2.0), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
    }
}
