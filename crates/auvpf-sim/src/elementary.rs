//! The simulator's elementary functions (sin, cos, exp, ln, …) in one place: the
//! disturbances, the random normals, the Gauss–Markov coefficients and the sea call these,
//! never `f64::sin` and its kin directly.
//!
//! By default they are the standard library's, i.e. the platform's C libm (glibc on
//! Linux), which is what every result of this project was computed with. With the
//! `portable-math` feature, and always on `wasm32`, they are the `libm` crate's (a pure
//! Rust port of musl's), the same functions the core uses: the results are then the same
//! bits on every platform, the browser playground (`crates/auvpf-web`) included. The two
//! differ in the last bit of a few per cent of the arguments, so a trajectory computed
//! with one drifts from the other's in the last digits (README, "In the browser"); `sqrt`,
//! `floor`, `round` are correctly rounded everywhere and are not switched.

/// Whether this build computes with the `libm` crate (portable) rather than the
/// platform's libm: `portable-math` or `wasm32`.
pub const PORTABLE: bool = cfg!(any(feature = "portable-math", target_arch = "wasm32"));

macro_rules! elementary {
    ($(#[$doc:meta] $name:ident($($arg:ident),+) => $libm:ident, $std:ident;)+) => {$(
        #[$doc]
        #[inline]
        pub fn $name($($arg: f64),+) -> f64 {
            #[cfg(any(feature = "portable-math", target_arch = "wasm32"))]
            {
                libm::$libm($($arg),+)
            }
            #[cfg(not(any(feature = "portable-math", target_arch = "wasm32")))]
            {
                elementary!(@std $std $($arg),+)
            }
        }
    )+};
    (@std $std:ident $x:ident) => { $x.$std() };
    (@std $std:ident $x:ident, $y:ident) => { $x.$std($y) };
}

elementary! {
    /// sin x.
    sin(x) => sin, sin;
    /// cos x.
    cos(x) => cos, cos;
    /// eˣ.
    exp(x) => exp, exp;
    /// eˣ − 1, accurate near 0.
    exp_m1(x) => expm1, exp_m1;
    /// Natural logarithm ln x.
    ln(x) => log, ln;
    /// xʸ.
    powf(x, y) => pow, powf;
    /// √(x² + y²) without intermediate overflow.
    hypot(x, y) => hypot, hypot;
    /// sinh x.
    sinh(x) => sinh, sinh;
    /// cosh x.
    cosh(x) => cosh, cosh;
}

/// (sin x, cos x), bit for bit [`sin`] and [`cos`] (in portable builds `libm::sincos`,
/// which the core's `math::sin_cos` also uses).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(any(feature = "portable-math", target_arch = "wasm32"))]
    {
        libm::sincos(x)
    }
    #[cfg(not(any(feature = "portable-math", target_arch = "wasm32")))]
    {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each function is the one it names, from whichever library this build uses: checked
    /// against the other library to a few ulps (they differ in the last bit at most), so a
    /// wrong mapping (`exp` to `expm1`, `sinh` to `cosh`) cannot pass.
    #[test]
    fn each_function_is_what_it_names() {
        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1e-300);
        let mut x = -7.3;
        while x < 7.3 {
            assert!(
                close(sin(x), libm::sin(x)) && close(sin(x), x.sin()),
                "sin {x}"
            );
            assert!(close(cos(x), libm::cos(x)), "cos {x}");
            assert_eq!(sin_cos(x), (sin(x), cos(x)), "sin_cos {x}");
            assert!(close(exp(x), libm::exp(x)), "exp {x}");
            assert!(close(exp_m1(x), libm::expm1(x)), "exp_m1 {x}");
            assert!(close(sinh(x), libm::sinh(x)) && close(cosh(x), libm::cosh(x)));
            assert!(close(hypot(x, 2.0), libm::hypot(x, 2.0)));
            if x > 0.0 {
                assert!(close(ln(x), libm::log(x)), "ln {x}");
                assert!(close(powf(x, 1.7), libm::pow(x, 1.7)), "powf {x}");
            }
            x += 0.0137;
        }
        assert_eq!(exp_m1(1e-20), 1e-20);
    }
}
