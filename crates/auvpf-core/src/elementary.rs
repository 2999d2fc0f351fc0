//! The elementary functions the laws use, in one place (private: the switch between
//! `libm` and the standard library; [`crate::math`] holds the public helpers).
//!
//! Without the `std` feature they come from the `libm` crate (pure Rust, `no_std`; its
//! `arch` feature makes `sqrt` the hardware instruction). With it they are the standard
//! library's (the platform's C libm, glibc's on Linux). The two may differ in the last
//! bit of sin, cos, tanh, atan, atan2 and hypot; `sqrt` and `fmod` are correctly
//! rounded either way. On x86-64 Linux neither is faster for this crate's arguments.

/// sin x.
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sin()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sin(x)
    }
}

/// cos x.
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::cos(x)
    }
}

/// (sin x, cos x), bit for bit the same as `sin` and `cos` but cheaper together.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        x.sin_cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sincos(x)
    }
}

/// tanh x.
#[inline]
pub(crate) fn tanh(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.tanh()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::tanh(x)
    }
}

/// atan x, rad.
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.atan()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan(x)
    }
}

/// The angle of the vector (x, y), rad.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// √x.
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// √(x² + y²) without intermediate overflow.
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.hypot(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::hypot(x, y)
    }
}

/// The remainder of x/y with the sign of x (C's `fmod`).
#[inline]
pub(crate) fn fmod(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x % y
    }
    #[cfg(not(feature = "std"))]
    {
        libm::fmod(x, y)
    }
}

/// eˣ.
#[inline]
pub(crate) fn exp(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::exp(x)
    }
}

/// arccos x (3-D waypoint turns).
#[inline]
pub(crate) fn acos(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.acos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::acos(x)
    }
}

/// tan x (3-D waypoint turns).
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.tan()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::tan(x)
    }
}
